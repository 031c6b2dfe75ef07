# tests/ mirrors the source tree; bench/ holds the Google Benchmarks, fuzz/ the
# libFuzzer targets. support/ is the shared assertion helper header.

# The small synthetic fixture database (support/demo_database.h) for tests,
# fuzzers and benchmarks alike, hence outside the tests-only block.
add_library(interpose_test_demo_database STATIC support/demo_database.cpp)
add_library(interpose::test_demo_database ALIAS interpose_test_demo_database)
target_include_directories(interpose_test_demo_database PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(interpose_test_demo_database PUBLIC interpose::motion)

if(INTERPOSE_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  add_library(interpose_test_support INTERFACE)
  add_library(interpose::test_support ALIAS interpose_test_support)
  target_include_directories(interpose_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  # The fixture database comes with it: net_test_support.h (used by the
  # server and client tests) serves it; a static library, so only tests that
  # call it link its code.
  target_link_libraries(interpose_test_support INTERFACE interpose::motion interpose::test_demo_database
                        GTest::gtest GTest::gtest_main)
  # Tests that read ../shared find it relative to the project root.
  target_compile_definitions(interpose_test_support INTERFACE
    INTERPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Replaces the global operator new to count allocations: link it only into
  # executables whose tests assert that a hot path does not allocate.
  add_library(interpose_test_allocation_counter OBJECT support/allocation_counter.cpp)
  add_library(interpose::test_allocation_counter ALIAS interpose_test_allocation_counter)
  target_include_directories(interpose_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

  # interpose_add_test(name sources... LIBS libs...): one executable, its
  # cases discovered by ctest with the given label.
  function(interpose_add_test name)
    cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE interpose::test_support ${ARG_LIBS})
    if(NOT ARG_LABEL)
      set(ARG_LABEL unit)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
  endfunction()

  foreach(_dir common server client)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
      add_subdirectory(${_dir})
    endif()
  endforeach()
endif()
if(INTERPOSE_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(INTERPOSE_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
