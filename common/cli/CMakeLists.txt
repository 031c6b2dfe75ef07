# The `interpose` command-line tool. Each sub-command lives in its own
# cmd_*.cpp and registers itself (command.h); they are compiled straight into
# the executable so static registration is never dropped by the linker.
file(GLOB INTERPOSE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(interpose ${INTERPOSE_CLI_SOURCES})
target_link_libraries(interpose PRIVATE interpose::motion Boost::program_options)
# Modules that exist link in; each cmd_*.cpp only uses what it includes.
# Deferred to the end of the top-level directory: common/ modules sorting after
# cli/ (reach, synthesis, ...) do not exist yet when this file is processed.
function(interpose_cli_link_modules)
  foreach(_lib interpose::reach interpose::reach_builder interpose::bvh interpose::motions interpose::synthesis interpose::writing interpose::catalog interpose::capture interpose::actions interpose::actions_builder)
    if(TARGET ${_lib})
      target_link_libraries(interpose PRIVATE ${_lib})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL interpose_cli_link_modules)
