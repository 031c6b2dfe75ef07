interpose_add_test(interpose_reach_tests
  SOURCES synthetic_actor_test.cpp reach_builder_test.cpp reach_query_test.cpp
  LIBS interpose::reach_builder interpose::reach GTest::gmock)
# Separate executable: it replaces the global operator new to count allocations.
interpose_add_test(interpose_reach_alloc_tests
  SOURCES reach_alloc_test.cpp
  LIBS interpose::test_allocation_counter interpose::reach_builder interpose::reach GTest::gmock)
# The command-line tool end to end: `interpose eval reach` and `figures reach`.
if(TARGET interpose)
  interpose_add_test(interpose_reach_cli_tests SOURCES reach_cli_test.cpp LIBS GTest::gmock LABEL integration)
  add_dependencies(interpose_reach_cli_tests interpose)
  target_compile_definitions(interpose_reach_cli_tests PRIVATE INTERPOSE_CLI_PATH="$<TARGET_FILE:interpose>")
endif()
