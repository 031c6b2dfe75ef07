interpose_add_test(interpose_reach_tests
  SOURCES synthetic_actor_test.cpp reach_builder_test.cpp reach_query_test.cpp
  LIBS interpose::reach_builder interpose::reach GTest::gmock)
# Separate executable: it replaces the global operator new to count allocations.
interpose_add_test(interpose_reach_alloc_tests
  SOURCES reach_alloc_test.cpp
  LIBS interpose::reach_builder interpose::reach GTest::gmock)
