add_library(interpose_catalog src/default_database.cpp)
add_library(interpose::catalog ALIAS interpose_catalog)
target_include_directories(interpose_catalog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(interpose_catalog PUBLIC interpose::motion interpose::reach_builder interpose::motions interpose::actions_builder)
