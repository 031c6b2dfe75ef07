interpose_add_test(interpose_catalog_tests SOURCES default_database_test.cpp LIBS interpose::catalog interpose::reach)
