interpose_add_benchmark(interpose_bench_motion SOURCES pyramid_bench.cpp LIBS interpose::motion)
