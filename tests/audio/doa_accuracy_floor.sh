#!/bin/sh
# The CI floor of the acoustic branch (scripts/doa_accuracy.py --check) on two quick simulated audio
# data sets (seeds 1 and 2, 160 recordings over every T60 × SNR cell, all splits: nothing is trained).
#   doa_accuracy_floor.sh PERCEPT_CLI WORK_DIR
# (The data sets go to a fresh WORK_DIR.XXXXXX, removed afterwards: two test runs in one build
# folder must not simulate into each other's.)
set -eu
percept=$1
mkdir -p "$(dirname "$2")"
work=$(mktemp -d "$2.XXXXXX")
trap 'rm -rf "$work"' EXIT
root=$(cd "$(dirname "$0")/../.." && pwd)
data=$root/../shared/data
if [ ! -f "$data/audio/noise/doing_the_dishes.wav" ] || [ ! -d "$data/audio/speech" ]; then
  echo "skipped: the shared speech and noise recordings are not at $data (../shared/data/README.md)"
  exit 77
fi
for seed in 1 2; do
  "$percept" simulate --dataset audio --quick --seed "$seed" --data "$data" --out "$work/seed$seed" > /dev/null
done
python3 "$root/scripts/doa_accuracy.py" "$work/seed1" "$work/seed2" --splits train,val,test --percept "$percept" --check
