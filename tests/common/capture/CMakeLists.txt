interpose_add_test(interpose_capture_tests
  SOURCES capture_clip_test.cpp capture_gait_test.cpp
  LIBS interpose::capture interpose::motions interpose::synthesis)
