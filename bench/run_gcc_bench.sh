#!/usr/bin/env bash
# GCC-PHAT side by side: bench_gcc (C++, one core) and bench/gcc_phat_numpy.py over the same windows,
# then the audio branch's real-time factor on a 60-minute file. Prints a table and the ratios.
#   bash bench/run_gcc_bench.sh [BUILD_DIR]      (default build/; the file goes to /tmp, ~230 MB)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bench="$build/bin/bench_gcc"
[ -x "$bench" ] || { echo "run_gcc_bench: no $bench; build it first (cmake --build $build --target bench_gcc)" >&2; exit 2; }
py=/usr/bin/python3
"$py" -c "import numpy" 2>/dev/null || { echo "run_gcc_bench: $py has no NumPy: apt-get install python3-numpy" >&2; exit 2; }
wav=${PERCEPT_BENCH_WAV:-/tmp/percept_bench_60min_stereo_16k_v2.wav}
export PERCEPT_BENCH_WAV=$wav
# Both on the same single core when taskset is there (util-linux).
pin=()
command -v taskset > /dev/null && pin=(taskset -c 0)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"${pin[@]}" "$bench" --benchmark_filter=BM_GccPhatWindow --benchmark_format=json > "$out/cpp.json"
for f in 1 16; do "${pin[@]}" "$py" bench/gcc_phat_numpy.py "$wav" --factor "$f" --batch > "$out/numpy_$f.json"; done
"${pin[@]}" "$bench" --benchmark_filter=BM_BranchRealTimeFactor60min --benchmark_format=json > "$out/branch.json"

"$py" - "$out" <<'PY'
import json, sys, os
d = sys.argv[1]
cpp = {b["name"]: b for b in json.load(open(os.path.join(d, "cpp.json")))["benchmarks"]}
ctx = json.load(open(os.path.join(d, "cpp.json")))["context"]
branch = {b["name"]: b for b in json.load(open(os.path.join(d, "branch.json")))["benchmarks"]}
print(f"machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz, build {ctx.get('library_build_type')}")
print("GCC-PHAT per window, CPU time (Google Benchmark's default; NumPy: time.process_time), one core:")
print(f"{'factor':>6} {'C++ win/s':>12} {'C++ us/win':>10} {'NumPy win/s':>12} {'NumPy us/win':>12} {'ratio':>7} {'NumPy 2-D us/win':>16} {'mean lag C++/NumPy':>20}")
for f in (1, 16):
    c = cpp[f"BM_GccPhatWindow/{f}/min_time:2.000"]
    n = json.load(open(os.path.join(d, f"numpy_{f}.json")))
    cw = c["windows_per_s"]
    print(f"{f:>6} {cw:>12.0f} {1e6 / cw:>10.2f} {n['windows_per_s']:>12.0f} {n['us_per_window']:>12.2f} {cw / n['windows_per_s']:>6.1f}x"
          f" {n['batch_us_per_window']:>16.2f} {c['mean_lag']:>10.4f}/{n['mean_lag']:.4f}")
for f in (1, 16):
    b = branch[f"BM_BranchRealTimeFactor60min/{f}/iterations:1"]
    print(f"branch wav_source -> gcc_phat -> energy_gate -> doa_histogram, factor {f:>2}: {b['realtime_factor_cpu']:.0f}x real time"
          f" in CPU time, {b['realtime_factor']:.0f}x in wall time ({3600 / b['realtime_factor_cpu']:.2f} s CPU for 60 min,"
          f" {b['windows']:.0f} windows, {b['histograms']:.0f} histograms)")
PY
