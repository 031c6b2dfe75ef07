interpose_add_benchmark(interpose_bench_client SOURCES client_bench.cpp LIBS interpose::client interpose::catalog)
