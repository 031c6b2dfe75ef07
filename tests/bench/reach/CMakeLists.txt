interpose_add_benchmark(interpose_bench_reach
  SOURCES reach_bench.cpp
  LIBS interpose::reach_builder interpose::reach)
