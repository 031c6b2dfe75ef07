interpose_add_benchmark(interpose_bench_net SOURCES net_bench.cpp LIBS interpose::server interpose::client interpose::test_demo_database)
# Plain POSIX sockets, no project code: the kernel's loopback TCP fan-out floor.
interpose_add_benchmark(interpose_bench_loopback SOURCES loopback_bench.cpp LIBS Threads::Threads)
