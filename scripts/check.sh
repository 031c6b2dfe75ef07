#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite:
#  1. Release build with warnings as errors, every ctest test;
#  2. AddressSanitizer + UBSan build, the unit and integration tests;
#  3. the libFuzzer targets, briefly (when any exist).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --with-fuzz

cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DINTERPOSE_WERROR=ON
cmake --build build/release
ctest --test-dir build/release --output-on-failure --timeout 300 -j "$(nproc)"

cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINTERPOSE_WERROR=ON \
  -DINTERPOSE_SANITIZE=ON -DINTERPOSE_BUILD_BENCHMARKS=OFF
cmake --build build/sanitize
ctest --test-dir build/sanitize --output-on-failure --timeout 600 -j "$(nproc)" -LE slow

if [[ -f tests/fuzz/CMakeLists.txt ]]; then
  scripts/fuzz.sh 30
fi
