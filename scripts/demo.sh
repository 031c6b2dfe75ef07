#!/usr/bin/env bash
# Installs what is missing, builds (Release), and runs the demo on the embedded
# default database.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release --target interpose
exec build/release/common/cli/interpose demo "$@"
