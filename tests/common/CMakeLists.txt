interpose_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
