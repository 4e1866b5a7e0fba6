#!/usr/bin/env bash
# Runs tests under AddressSanitizer + UndefinedBehaviorSanitizer (a build of `scripts/setup.sh
# --sanitize`): scripts/test_sanitized.sh [BUILD_DIR] [ctest args...]
#
# GCC 12's LeakSanitizer on this glibc sometimes crashes in its own tracer at a test's exit, after
# the test has passed: it walks a bogus dynamic-TLS entry ("DTLS 14 at 0x3db0…", then "Tracer caught
# signal 11" and "LeakSanitizer has encountered a fatal error"; google/sanitizers#1353). Which test
# trips it depends on the process's library and TLS layout, not on the test, and it repeats for that
# test in every run. So a test that fails with exactly that signature, and whose own output says it
# passed with no sanitizer report, is run again without leak detection (AddressSanitizer and UBSan
# still on); any other failure fails.
set -uo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-asan}
shift || true
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
bash scripts/test.sh "$build_dir" "$@" && exit 0

failed="$build_dir/Testing/Temporary/LastTestsFailed.log"
[ -s "$failed" ] || exit 1
status=0
while IFS=: read -r _ name; do
  pattern="^$(printf '%s' "$name" | sed 's/[][\.*^$/+?(){}|]/\\&/g')\$"
  out=$(ctest --test-dir "$build_dir" -R "$pattern" --output-on-failure 2>&1)
  if grep -q "Tracer caught signal 11" <<<"$out" && grep -q "LeakSanitizer has encountered a fatal error" <<<"$out" &&
    grep -q "\[  PASSED  \] 1 test\." <<<"$out" && ! grep -qE "ERROR: (Address|Leak)Sanitizer|runtime error:" <<<"$out"; then
    echo "test_sanitized: $name passed, then LeakSanitizer's tracer crashed at exit; running it again without leak detection"
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --test-dir "$build_dir" -R "$pattern" --output-on-failure ||
      status=1
  else
    printf '%s\n' "$out"
    status=1
  fi
done <"$failed"
exit $status
