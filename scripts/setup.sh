#!/usr/bin/env bash
# Installs every Debian package Percept needs (idempotent) and builds it into build/.
#   scripts/setup.sh [--sanitize]    (--sanitize: AddressSanitizer + UBSan build in build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake ninja-build g++ pkg-config ccache git
  libboost-dev libyaml-cpp-dev libfmt-dev libcli11-dev
  libopencv-dev opencv-data libeigen3-dev
  opencv-doc python3-skimage gstreamer1.0-plugins-good  # photos for simulated scenes and tests; GStreamer video
  libsndfile1-dev libfftw3-dev libasound2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev            # libFuzzer targets (scripts/fuzz.sh)
  espeak-ng                           # synthesized voices for simulated scenes
  python3-numpy gstreamer1.0-tools bc # the peers the benchmarks run beside
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=build
extra=()
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  extra=(-DPERCEPT_SANITIZE=ON -DPERCEPT_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug)
fi
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${extra[@]}" > /dev/null
cmake --build "$build_dir" -j "$(nproc)"
echo "setup: built into $build_dir/ (the CLI is $build_dir/bin/percept)"
