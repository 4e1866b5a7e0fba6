#!/usr/bin/env bash
# The speaker localizer's real-time factor (issue 8) on a 10-minute recording (stereo 16 kHz audio +
# 640×480 MJPG video at 30 fps, decoding included), one core, one worker thread:
#   - the default fused pipeline (no face detector, no overlay writer),
#   - the face-detector baseline (OpenCV's Haar cascade, the seed's peer) in its place,
#   - the default with the overlay writer (the annotated MP4) added.
#   bash bench/run_speaker_bench.sh [BUILD_DIR]
# PERCEPT_BENCH_VARIANTS replaces that list (space-separated; `base` is the default pipeline), e.g.
#   PERCEPT_BENCH_VARIANTS="base with_faces+faces_at_10hz with_faces+attended_faces" bash bench/run_speaker_bench.sh
# The recording is simulated once from config/scenes/bench_speaker_10min.yaml into
# $PERCEPT_BENCH_SPEAKER (default /tmp/percept_bench_speaker_10min, ~600 MB) and kept.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
percept="$build/bin/percept"
[ -x "$percept" ] || { echo "run_speaker_bench: no $percept; build it first" >&2; exit 2; }
rec=${PERCEPT_BENCH_SPEAKER:-/tmp/percept_bench_speaker_10min}
if [ ! -f "$rec/truth.csv" ]; then
  echo "simulating the 10-minute bench recording into $rec (once)"
  "$percept" simulate config/scenes/bench_speaker_10min.yaml --out "$rec"
fi
pin=()
command -v taskset > /dev/null && pin=(taskset -c 0)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
seconds=$(awk -F, 'NR > 1 { t = $1 } END { print t }' "$rec/truth.csv")
# CPU seconds (user + system) of one run, from bash's `times` in a subshell.
cpu_of() {
  local variant=$1
  local args=(run pipelines/speaker_localization.yaml --set "input=$rec" --out "$out/$variant" --threads 1 --quiet)
  [ "$variant" != base ] && args+=(--variant "$variant")
  local start end
  start=$(date +%s.%N)
  /usr/bin/env TIMEFORMAT='%U %S' bash -c 'time "$@" > /dev/null' _ "${pin[@]}" "$percept" "${args[@]}" 2> "$out/$variant.time"
  end=$(date +%s.%N)
  read -r user sys < <(tail -1 "$out/$variant.time")
  awk -v u="$user" -v s="$sys" -v t0="$start" -v t1="$end" -v len="$seconds" -v name="$variant" \
    'BEGIN { w = t1 - t0; printf "| %-26s | %8.1f s | %8.1f s | %7.1f× | %7.1f× |\n", name, u + s, w, len / (u + s), len / w }'
}
echo "recording: $rec ($seconds s); $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| variant                    | CPU time   | wall time  | RTF (CPU) | RTF (wall) |"
echo "|----------------------------|-----------:|-----------:|----------:|-----------:|"
for v in ${PERCEPT_BENCH_VARIANTS:-base face_baseline overlay}; do cpu_of "$v"; done
