interpose_add_test(interpose_actions_tests
  SOURCES reach_motion_builder_test.cpp reach_motion_test.cpp path_motion_test.cpp
  LIBS interpose::actions interpose::actions_builder interpose::reach_builder interpose::writing)
# Separate executable: it replaces the global operator new to count allocations.
interpose_add_test(interpose_actions_alloc_tests
  SOURCES allocation_test.cpp
  LIBS interpose::actions interpose::actions_builder interpose::reach_builder interpose::writing)
