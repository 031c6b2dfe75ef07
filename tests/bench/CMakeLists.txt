# One benchmark executable per module folder (tests/bench/<module>/), named
# interpose_bench_<module>. Run with --benchmark_format=json for scripts.
find_package(benchmark CONFIG REQUIRED)
function(interpose_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main ${ARG_LIBS})
endfunction()
interpose_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
