#!/usr/bin/env bash
# The README's default job: the speaker localizer end to end on a short simulated scene.
#   scripts/demo.sh [OUT_DIR]   (default out/speaker_demo)
# Simulates config/scenes/speaker_demo.yaml into OUT_DIR/recording (once; it is kept), runs
# pipelines/speaker_localization.yaml with its overlay on it, and scores the run against the scene's
# truth, leaving the annotated video, the estimates and the plots in OUT_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/speaker_demo}
percept=build/bin/percept
[ -x "$percept" ] || { echo "demo: no $percept; run scripts/setup.sh first" >&2; exit 2; }
if [ ! -f "$out/recording/truth.csv" ]; then
  "$percept" simulate config/scenes/speaker_demo.yaml --out "$out/recording"
fi
"$percept" run pipelines/speaker_localization.yaml --variant overlay --set input="$out/recording" --out "$out"
"$percept" eval "$out" --truth "$out/recording" --out "$out/eval"
cat <<DONE

The speaker localizer ran on $out/recording (a simulated scene: config/scenes/speaker_demo.yaml):
  $out/overlay.mp4          the head camera with the estimate and the three histograms
  $out/estimates.csv        one fused estimate per second (head and body frame, confidence, evidence)
  $out/eval/                the scores against the truth (metrics.md) and the plots (*.png)
DONE
