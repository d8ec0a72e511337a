#!/usr/bin/env bash
# tools/check_layers.sh itself: it passes on this repository, and on a copy it fails for an
# upward include (naming the file, line, include and rule), for a folder that is no layer and
# for layers that form a circle.
#   tests/layers/check_layers_test.sh REPOSITORY
set -euo pipefail
repo=$1
check=$repo/tools/check_layers.sh
copy=$(mktemp -d /tmp/formation_check_layers.XXXXXX)
trap 'rm -rf "$copy"' EXIT
fail() { echo "check_layers_test: $*" >&2; exit 1; }

"$check" "$repo" || fail "the repository itself breaks its layers"

fresh() {
  rm -rf "${copy:?}"/*
  (cd "$repo" && find src render python \( -name '*.h' -o -name '*.cc' -o -name CMakeLists.txt \) \
     -print0 | tar --null -cf - -T -) | tar -xf - -C "$copy"
}
expect_failure() {  # what, then fragments the message must hold
  local what=$1
  shift
  local output
  if output=$("$check" "$copy" 2>&1); then fail "$what: passed"; fi
  for fragment in "$@"; do
    [[ $output == *"$fragment"* ]] || fail "$what: \"$output\" lacks \"$fragment\""
  done
}

fresh
"$check" "$copy" || fail "a plain copy breaks the layers"

fresh  # the scene reader including the step loop, two layers up
sed -i '0,/^#include </s//#include "sim\/simulator.h"\n#include </' "$copy/src/scene/scene.h"
expect_failure "an upward include" "src/scene/scene.h:" '#include "sim/simulator.h"' \
  "layer scene does not build on sim"

fresh  # the law SDK is standard library only
sed -i '0,/^#include </s//#include "common\/error.h"\n#include </' "$copy/src/formation/law_api.h"
expect_failure "the SDK including the project" "src/formation/law_api.h:" \
  "layer sdk does not build on common"

fresh
mkdir "$copy/src/extras" && echo '#include "common/error.h"' > "$copy/src/extras/x.cc"
expect_failure "a folder that is no layer" "src/extras/x.cc: its folder is no layer"

fresh
sed -i 's/^#   layer common: /#   layer common: app /' "$copy/src/CMakeLists.txt"
expect_failure "a circle" "the layers form a circle"
echo "check_layers_test: ok"
