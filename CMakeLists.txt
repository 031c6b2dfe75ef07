cmake_minimum_required(VERSION 3.25)
project(interpose VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INTERPOSE_WERROR "Treat warnings as errors" OFF)
option(INTERPOSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INTERPOSE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INTERPOSE_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(INTERPOSE_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Warnings and floating point policy for every target of the project.
# -ffp-contract=off: no fused multiply-add, so every dispatch path and every
# machine computes bit-identical poses (clients must agree, see pyramid.h).
add_compile_options(-Wall -Wextra -Wshadow -ffp-contract=off)
if(INTERPOSE_WERROR)
  add_compile_options(-Werror)
endif()
if(INTERPOSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Protobuf REQUIRED)
find_package(OpenSSL REQUIRED)

# Every module folder with a CMakeLists.txt is added; targets may reference each
# other regardless of order.
macro(interpose_add_module_dirs parent)
  file(GLOB _children LIST_DIRECTORIES true RELATIVE ${parent} ${parent}/*)
  list(SORT _children)
  foreach(_child IN LISTS _children)
    if(IS_DIRECTORY ${parent}/${_child} AND EXISTS ${parent}/${_child}/CMakeLists.txt)
      add_subdirectory(${parent}/${_child})
    endif()
  endforeach()
endmacro()

add_subdirectory(common)
if(EXISTS ${PROJECT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/client/CMakeLists.txt)
  add_subdirectory(client)
endif()

if(INTERPOSE_BUILD_TESTS OR INTERPOSE_BUILD_BENCHMARKS OR INTERPOSE_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
