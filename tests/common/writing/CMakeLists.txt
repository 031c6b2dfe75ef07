interpose_add_test(interpose_writing_tests
  SOURCES alphabet_test.cpp layout_test.cpp text_error_test.cpp
  LIBS interpose::test_allocation_counter interpose::writing)
