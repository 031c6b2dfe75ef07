interpose_add_benchmark(interpose_bench_synthesis SOURCES synthesis_bench.cpp
  LIBS interpose::synthesis interpose::motions)
target_include_directories(interpose_bench_synthesis PRIVATE ${PROJECT_SOURCE_DIR}/tests/common/synthesis)
