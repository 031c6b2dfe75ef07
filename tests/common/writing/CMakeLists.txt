interpose_add_test(interpose_writing_tests
  SOURCES alphabet_test.cpp layout_test.cpp
  LIBS interpose::writing)
