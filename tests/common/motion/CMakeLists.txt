interpose_add_test(interpose_motion_tests
  SOURCES
    math_test.cpp
    grid_test.cpp
    sample_lookup_test.cpp
    skeleton_test.cpp
    kinematics_test.cpp
    pyramid_test.cpp
    database_test.cpp
  LIBS interpose::motion)

# Replaces the global operator new to count allocations, so it gets its own
# executable: the counting must not interfere with the other tests.
interpose_add_test(interpose_motion_alloc_tests
  SOURCES allocation_test.cpp
  LIBS interpose::motion interpose::test_allocation_counter)
