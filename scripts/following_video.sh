#!/usr/bin/env bash
# One command for the overlay video of a closed-loop speaker-following run (issue 9):
#   scripts/following_video.sh [SCENE] [OUT_DIR]
# (default config/scenes/following_step.yaml, out/following_<scene>). Simulates the scene's recording
# folder (truth, camera calibration) once, runs pipelines/speaker_following.yaml with its overlay
# variant, and leaves OUT_DIR/overlay.mp4 beside the run's CSVs.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-config/scenes/following_step.yaml}
name=$(basename "$scene" .yaml)
out=${2:-out/$name}
percept=build/bin/percept
[ -x "$percept" ] || { echo "following_video: no $percept; run scripts/setup.sh first" >&2; exit 2; }
[ -f "$out/recording/truth.csv" ] || "$percept" simulate "$scene" --out "$out/recording"
duration=$(awk '/^duration:/ { print $2 }' "$scene")
[ -n "$duration" ] || { echo "following_video: $scene has no top-level duration:" >&2; exit 2; }
"$percept" run pipelines/speaker_following.yaml --variant overlay --set scene="$scene" --set input="$out/recording" \
  --set duration="$duration" --out "$out"
echo "the following run's video: $out/overlay.mp4 (pan and truth: $out/pointing.csv)"
