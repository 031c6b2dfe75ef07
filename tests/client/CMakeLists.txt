interpose_add_test(interpose_client_synthesis_test SOURCES synthesis_test.cpp LIBS interpose::client interpose::test_demo_database)
interpose_add_test(interpose_client_test SOURCES client_test.cpp LIBS interpose::client interpose::server interpose::catalog
  LABEL integration)
interpose_add_test(interpose_client_load_test SOURCES load_generator_test.cpp LIBS interpose::client interpose::server LABEL integration)
interpose_add_test(interpose_client_avatar_synthesis_test SOURCES avatar_synthesis_test.cpp
  LIBS interpose::client interpose::catalog interpose::test_allocation_counter)
interpose_add_test(interpose_executables_test SOURCES executables_test.cpp LIBS interpose::bvh LABEL integration)
add_dependencies(interpose_executables_test interpose-server interpose-client)
target_compile_definitions(interpose_executables_test PRIVATE INTERPOSE_SERVER_PATH="$<TARGET_FILE:interpose-server>"
                                                              INTERPOSE_CLIENT_PATH="$<TARGET_FILE:interpose-client>")
interpose_add_test(interpose_client_shared_database_test SOURCES shared_database_test.cpp
  LIBS interpose::client interpose::server interpose::catalog LABEL integration)
