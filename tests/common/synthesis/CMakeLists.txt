interpose_add_test(interpose_synthesis_tests
  SOURCES motion_synthesis_test.cpp gait_playback_test.cpp allocation_test.cpp
  LIBS interpose::synthesis interpose::test_allocation_counter)
