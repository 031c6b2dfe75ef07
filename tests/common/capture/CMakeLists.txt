interpose_add_test(interpose_capture_tests
  SOURCES capture_clip_test.cpp capture_gait_test.cpp
  LIBS interpose::capture interpose::motions interpose::synthesis)
# Reads ../shared/mocap (skips when absent); each file parsed once per binary.
interpose_add_test(interpose_capture_real_tests
  SOURCES capture_real_test.cpp
  LIBS interpose::capture interpose::motions interpose::synthesis)
