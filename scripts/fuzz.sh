#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang in build/fuzz and runs
# each for $1 seconds (default 30); the corpus grows in build/fuzz/corpus/<target>,
# starting from tests/fuzz/seeds/<name> where a target has seeds (valid
# messages made with protoc --encode, see tests/fuzz/seeds/README).
# INTERPOSE_FUZZ_SOURCE_DIR overrides the source tree (default: this checkout).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
src="${INTERPOSE_FUZZ_SOURCE_DIR:-.}"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
cmake -S "$src" -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" \
  -DINTERPOSE_BUILD_FUZZERS=ON -DINTERPOSE_BUILD_TESTS=OFF -DINTERPOSE_BUILD_BENCHMARKS=OFF >/dev/null
targets=(interpose_fuzz_frames interpose_fuzz_database interpose_fuzz_synthesis)
cmake --build build/fuzz --target "${targets[@]}"
for t in "${targets[@]}"; do
  corpus="build/fuzz/corpus/$t"
  mkdir -p "$corpus"
  echo "fuzz: $t for ${seconds}s"
  seeds="$src/tests/fuzz/seeds/${t#interpose_fuzz_}"  # checked-in seed inputs, when the target has some
  [[ -d "$seeds" ]] || seeds=""
  "build/fuzz/tests/fuzz/$t" -max_total_time="$seconds" -max_len=8192 -print_final_stats=1 "$corpus" $seeds 2>&1 | tail -n 12
done
