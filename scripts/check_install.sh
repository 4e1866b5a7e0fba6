#!/usr/bin/env bash
# Checks the installable SDK: installs a build (default build/) into a temporary prefix, builds the
# out-of-tree example plugin (examples/out_of_tree) against it with find_package(Percept), and runs the
# installed `percept` with that plugin: inspect, a pipeline that records, info, and a replay whose CSV
# must match the original run's byte for byte; then builds the same plugin against the build folder
# itself (-DCMAKE_PREFIX_PATH=build) and runs it with the build tree's `percept`.
#   [JOBS=n] scripts/check_install.sh [BUILD_DIR]   (JOBS: build jobs, default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
[ -d "$build_dir" ] || { echo "check_install: no build in $build_dir/; run scripts/setup.sh first" >&2; exit 2; }
start=$(date +%s)
work=$(mktemp -d "${TMPDIR:-/tmp}/percept_install.XXXXXX")
trap 'rm -rf "$work"' EXIT
trap 'echo "check_install: failed at line $LINENO: $BASH_COMMAND" >&2' ERR
prefix=$work/prefix

cmake --build "$build_dir" -j "${JOBS:-$(nproc)}" > /dev/null
cmake --install "$build_dir" --prefix "$prefix" > /dev/null
percept=$prefix/bin/percept
# The installed tree must stand alone: its CLI links the installed core and loads the installed plugins.
core=$(ldd "$percept" | awk '/libpercept_core/ {print $3}')
[ -n "$core" ] && [ "$(realpath "$core")" = "$(realpath "$prefix/lib")/$(basename "$core")" ] \
  || { echo "check_install: $percept links '$core', not the core installed in $prefix/lib" >&2; exit 1; }

cmake -S examples/out_of_tree -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_PREFIX_PATH="$prefix" -DLOUDNESS_BUILD_TESTS=ON \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" > /dev/null
cmake --build "$work/build" > /dev/null
ctest --test-dir "$work/build" --output-on-failure > "$work/ctest.txt" || { cat "$work/ctest.txt" >&2; exit 1; }
cmake --install "$work/build" --prefix "$work/plugin_prefix" > /dev/null
test -f "$work/plugin_prefix/lib/percept/libpercept_loudness.so"

export PERCEPT_PLUGIN_PATH=$work/build/lib/percept
"$percept" inspect loudness > "$work/inspect.txt"
grep -q "level .*Loudness" "$work/inspect.txt" || { cat "$work/inspect.txt" >&2; exit 1; }
grep -q "Library: percept_loudness 1.0.0 ($work/build/lib/percept/" "$work/inspect.txt"
"$percept" inspect recorder | grep -q "($prefix/lib/percept/libpercept_io.so)" \
  || { echo "check_install: the installed percept does not load its own plugins from $prefix/lib/percept" >&2; exit 1; }

"$percept" run examples/out_of_tree/pipeline.yaml --out "$work/run" --quiet
"$percept" info "$work/run/levels.prec" | tee "$work/info.txt"
grep -Eq "^ *1 +level +Loudness +1 +10 " "$work/info.txt"
"$percept" run examples/out_of_tree/replay.yaml --set recording="$work/run/levels.prec" --out "$work/replay" --quiet
cmp "$work/run/levels.csv" "$work/replay/levels.csv"

# The build folder is a package too: the same plugin builds against it without installing, and the
# build tree's `percept` loads it.
build_abs=$(realpath "$build_dir")
cmake -S examples/out_of_tree -B "$work/build_tree" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_PREFIX_PATH="$build_abs" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" > /dev/null
cmake --build "$work/build_tree" > /dev/null
PERCEPT_PLUGIN_PATH=$work/build_tree/lib/percept "$build_abs/bin/percept" run examples/out_of_tree/pipeline.yaml --out "$work/run_build_tree" --quiet
cmp "$work/run/levels.csv" "$work/run_build_tree/levels.csv"
echo "check_install: installed into a temporary prefix, built and ran the out-of-tree plugin against it and against the build tree in $(( $(date +%s) - start )) s"
