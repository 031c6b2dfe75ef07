interpose_add_test(interpose_wire_test SOURCES wire_test.cpp LIBS interpose::wire interpose::server)
interpose_add_test(interpose_server_test SOURCES server_test.cpp LIBS interpose::server LABEL integration)
interpose_add_test(interpose_server_limits_test SOURCES limits_test.cpp LIBS interpose::server LABEL integration)
interpose_add_test(interpose_server_validation_test SOURCES validation_test.cpp LIBS interpose::server interpose::catalog)
