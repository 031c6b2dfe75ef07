# libFuzzer targets (clang only; scripts/fuzz.sh builds them in build/fuzz with
# -fsanitize=fuzzer-no-link,address,undefined on every target so the libraries
# they exercise are instrumented too).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "INTERPOSE_BUILD_FUZZERS needs clang; fuzz targets skipped")
  return()
endif()
function(interpose_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE interpose::server interpose::client interpose::test_demo_database)
endfunction()
interpose_add_fuzzer(interpose_fuzz_frames fuzz_frames.cpp)
interpose_add_fuzzer(interpose_fuzz_database fuzz_database.cpp)
interpose_add_fuzzer(interpose_fuzz_synthesis fuzz_synthesis.cpp)
target_link_libraries(interpose_fuzz_synthesis PRIVATE interpose::catalog)
