#!/usr/bin/env bash
# Per-packet overhead per hop: Percept's executor (10 tee nodes) beside GStreamer (10 identity
# elements), N buffers each, in the same run. Needs gstreamer1.0-tools.
#   N=20000 bash bench/run_overhead_bench.sh [BUILD_DIR]   (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${N:-20000}
build=${1:-build}
"$build/bin/bench_executor" --benchmark_format=console 2>/dev/null | grep -E "BM_|time_per_hop" || true
if ! command -v gst-launch-1.0 >/dev/null; then echo "gst-launch-1.0 not found: apt-get install gstreamer1.0-tools"; exit 0; fi
chain="fakesrc num-buffers=$N"
for _ in $(seq 10); do chain="$chain ! identity"; done
empty="fakesrc num-buffers=$N ! fakesink sync=false"
threaded="fakesrc num-buffers=$N"
for _ in $(seq 10); do threaded="$threaded ! queue ! identity"; done
time_of() { local s e; s=$(date +%s.%N); gst-launch-1.0 -q $1 > /dev/null; e=$(date +%s.%N); echo "$e - $s" | bc -l; }
base=$(time_of "$empty")
one=$(time_of "$chain ! fakesink sync=false")
many=$(time_of "$threaded ! fakesink sync=false")
echo "gstreamer: in-thread identity hop $(echo "($one - $base) * 1000000000 / ($N * 10)" | bc -l | cut -c1-6) ns;" \
     "queue+identity hop (thread per queue) $(echo "($many - $base) * 1000000000 / ($N * 10)" | bc -l | cut -c1-6) ns"
