#!/bin/sh
# The law SDK as a user gets it: `cmake --install` into a fresh prefix, the plug-in examples
# configured and built out of tree with find_package(formation), loaded by the formation command
# and run: the kanayama plug-in must give the built-in law's trajectory to the byte.
#   plugin_sdk_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/formation_sdk.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/include/formation/law_api.h"
cmake -S "$source/examples/plugin_law" -B "$work/laws" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/laws" >/dev/null
scene=$source/scenes/baseline_square.yaml
"$build/formation" run "$scene" --duration 5 -q --out "$work/built_in"
"$build/formation" run "$scene" --duration 5 -q --out "$work/plugin" \
  --plugin "$work/laws/libkanayama_plugin.so" --set controller.law=kanayama_plugin
cmp "$work/built_in/trajectory.csv" "$work/plugin/trajectory.csv"
"$build/formation" run "$scene" --duration 5 -q --out "$work/pursuit" \
  --plugin "$work/laws/libpure_pursuit.so" --set controller.law=pure_pursuit
grep -q '"law": "pure_pursuit"' "$work/pursuit/summary.json"
echo "plugin_sdk_test: the installed SDK builds both examples; kanayama_plugin equals the built-in law"
