#!/usr/bin/env bash
# Runs the whole test suite of a build (default build/): scripts/test.sh [BUILD_DIR] [ctest args...]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
shift || true
[ -d "$build_dir" ] || { echo "test: no build in $build_dir/; run scripts/setup.sh first" >&2; exit 2; }
cmake --build "$build_dir" -j "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "$@"
