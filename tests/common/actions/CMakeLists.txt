interpose_add_test(interpose_actions_tests
  SOURCES reach_motion_builder_test.cpp reach_motion_test.cpp path_motion_test.cpp
  LIBS interpose::actions interpose::actions_builder interpose::reach_builder interpose::writing)
# Separate executable: it replaces the global operator new to count allocations.
interpose_add_test(interpose_actions_alloc_tests
  SOURCES allocation_test.cpp
  LIBS interpose::test_allocation_counter interpose::actions interpose::actions_builder interpose::reach_builder interpose::writing)
# The command-line tool end to end: synth reach|helix|write, figures motions.
if(TARGET interpose)
  interpose_add_test(interpose_actions_cli_tests SOURCES actions_cli_test.cpp LIBS GTest::gmock LABEL integration)
  add_dependencies(interpose_actions_cli_tests interpose)
  target_compile_definitions(interpose_actions_cli_tests PRIVATE INTERPOSE_CLI_PATH="$<TARGET_FILE:interpose>")
endif()
