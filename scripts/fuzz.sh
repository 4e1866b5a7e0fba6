#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) in build-fuzz/ with clang, -fsanitize=fuzzer,address,undefined,
# and runs each for a bounded time on a copy of its seed corpus (tests/fuzz/corpus/<target>): a crash,
# a hang (10 s per input), a leak, undefined behaviour or an uncaught exception fails the script and
# leaves the reproducer in build-fuzz/fuzz-artifacts/.
#   [JOBS=n] scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60 s; JOBS: build jobs, default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build_dir=build-fuzz
command -v clang++ > /dev/null || { echo "fuzz: clang++ is missing (apt-get install clang libclang-rt-dev)" >&2; exit 2; }

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link" -DPERCEPT_SANITIZE=ON -DPERCEPT_BUILD_FUZZERS=ON \
  -DPERCEPT_BUILD_TESTS=OFF -DPERCEPT_BUILD_BENCH=OFF -DPERCEPT_WERROR=OFF > /dev/null
cmake --build "$build_dir" -j "${JOBS:-$(nproc)}" --target fuzz_pipeline_loader fuzz_recording_reader

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
failed=()
for target in pipeline_loader recording_reader; do
  case $target in
    pipeline_loader) seeds=tests/fuzz/corpus/pipeline max_len=8192 ;;
    recording_reader) seeds=tests/fuzz/corpus/recording max_len=16384 ;;
  esac
  corpus=$build_dir/fuzz-corpus/$target  # grows across runs; the seeds in the tree stay as they are
  artifacts=$build_dir/fuzz-artifacts
  log=$build_dir/fuzz-$target.log
  mkdir -p "$corpus" "$artifacts"
  if "$build_dir/bin/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
      -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "$corpus" "$seeds" > "$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz: $target: no finding in $seconds s ($runs runs, corpus of $(ls "$corpus" | wc -l) inputs)"
  else
    echo "fuzz: $target: FINDING; log $log, reproducer in $artifacts/:" >&2
    grep -E "ERROR|SUMMARY|Test unit written|uncaught" "$log" | head -5 >&2 || true
    failed+=("$target")
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
