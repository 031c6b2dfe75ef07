interpose_add_test(interpose_motions_tests
  SOURCES clip_test.cpp walker_test.cpp gait_builder_test.cpp gait_playback_test.cpp turning_gait_test.cpp
  LIBS interpose::motions interpose::synthesis)
