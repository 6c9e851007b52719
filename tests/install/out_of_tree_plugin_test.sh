#!/usr/bin/env bash
# Installs tracer into a scratch prefix, builds the example plugin in
# tests/fixtures/out_of_tree_plugin against the installed package, and checks
# that `tracer plugins --json` finds and loads it through TRACER_PLUGIN_PATH.
set -euo pipefail
SRC=$1
BUILD=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

cmake --install "$BUILD" --prefix "$WORK/prefix" >/dev/null
cmake -S "$SRC/tests/fixtures/out_of_tree_plugin" -B "$WORK/build" \
  -DCMAKE_PREFIX_PATH="$WORK/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$WORK/build" >/dev/null
test -f "$WORK/build/tracer_slow_walk.so" || { echo "FAIL: plugin not built"; exit 1; }

out=$(TRACER_PLUGIN_PATH="$WORK/build" "$WORK/prefix/bin/tracer" plugins --json)
# Here-strings, not `echo | grep -q`: grep -q stops reading at the first
# match, and under pipefail the echo's SIGPIPE on a long listing would fail
# the check.
grep -q '"name": "slow_walk"' <<<"$out" || { echo "FAIL: slow_walk not listed"; echo "$out"; exit 1; }
grep -q '"name": "top_speed_mps"' <<<"$out" || { echo "FAIL: parameter not listed"; exit 1; }
# The installed tracer also finds its own plugins in the install prefix.
grep -q '"name": "anchor"' <<<"$out" || { echo "FAIL: installed plugins not found"; exit 1; }
# Every shipped plugin loads from the install, including those linking the
# project's shared libraries (nmpc: libtracer_nmpc_ipopt_clock, libtracer_core):
# the installed plugins' run path must lead from lib/tracer/plugins to lib.
for name in anchor identity none history no_history constant explore policy joint_pd nmpc; do
  grep -q "\"name\": \"$name\"" <<<"$out" || { echo "FAIL: installed plugin $name not loaded"; exit 1; }
done
# Robot files are installed and found by name by the installed tracer, from
# a spec in a folder holding no robot file.
test -f "$WORK/prefix/share/tracer/robots/go2.urdf" || { echo "FAIL: robot files not installed"; exit 1; }
mkdir -p "$WORK/spec"
sed 's#"robot": *"[^"]*"#"robot": "go2"#' "$SRC/tests/fixtures/specs/valid_minimal.json" > "$WORK/spec/by_name.json"
grep -q '"robot": "go2"' "$WORK/spec/by_name.json" || { echo "FAIL: test spec not rewritten"; exit 1; }
"$WORK/prefix/bin/tracer" validate "$WORK/spec/by_name.json" >/dev/null || { echo "FAIL: robot by name not found"; exit 1; }
echo "out-of-tree plugin built against the installed package and loaded; robots found by name"
