interpose_add_benchmark(interpose_bench_bvh SOURCES bvh_bench.cpp LIBS interpose::bvh)
# Real files are read from ../shared/mocap next to the project root.
target_compile_definitions(interpose_bench_bvh PRIVATE INTERPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
