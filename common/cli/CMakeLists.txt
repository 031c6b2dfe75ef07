# The `interpose` command-line tool. Each sub-command lives in its own
# cmd_*.cpp and registers itself (command.h); they are compiled straight into
# the executable so static registration is never dropped by the linker.
file(GLOB INTERPOSE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(interpose ${INTERPOSE_CLI_SOURCES})
target_link_libraries(interpose PRIVATE interpose::motion Boost::program_options)
# Modules that exist link in; each cmd_*.cpp only uses what it includes.
foreach(_lib interpose::reach interpose::bvh interpose::motions interpose::synthesis interpose::writing interpose::catalog)
  if(TARGET ${_lib})
    target_link_libraries(interpose PRIVATE ${_lib})
  endif()
endforeach()
