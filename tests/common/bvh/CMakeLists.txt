interpose_add_test(interpose_bvh_tests
  SOURCES parse_test.cpp convert_test.cpp export_test.cpp
  LIBS interpose::bvh)
# Reads ../shared/mocap; every case skips with a message when it is absent.
interpose_add_test(interpose_bvh_real_data_tests
  SOURCES real_data_test.cpp
  LIBS interpose::bvh
  LABEL integration)
