interpose_add_benchmark(interpose_bench_net SOURCES net_bench.cpp LIBS interpose::server interpose::client interpose::test_demo_database)
