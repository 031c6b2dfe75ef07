interpose_add_benchmark(interpose_bench_actions SOURCES actions_bench.cpp
  LIBS interpose::actions interpose::actions_builder interpose::reach_builder interpose::writing)
target_include_directories(interpose_bench_actions PRIVATE ${PROJECT_SOURCE_DIR}/tests/common/actions)
