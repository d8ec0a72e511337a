#!/usr/bin/env bash
# tools/check_circles.sh itself: it passes on this build, and on a made-up build of two
# libraries it finds the circle of three files that call each other round a ring (naming the
# files and the function of each step), and no circle when the ring is cut.
#   tests/layers/check_circles_test.sh REPOSITORY BUILD_DIR
set -euo pipefail
repo=$1
build=$2
check=$repo/tools/check_circles.sh
fake=$(mktemp -d /tmp/formation_check_circles.XXXXXX)
trap 'rm -rf "$fake"' EXIT
fail() { echo "check_circles_test: $*" >&2; exit 1; }

"$check" "$build" || fail "the project's own libraries call each other round a circle"

make_build() {  # the body of c.cc's function
  rm -rf "${fake:?}"/*
  mkdir -p "$fake/CMakeFiles" "$fake/src"
  printf '%s\n' "$fake/src/CMakeFiles/formation_a.dir" "$fake/src/CMakeFiles/formation_b.dir" \
    > "$fake/CMakeFiles/TargetDirectories.txt"
  printf 'int Second(int);\nint First(int n) { return Second(n) + 1; }\n' > "$fake/a.cc"
  printf 'int Third(int);\nint Second(int n) { return Third(n) * 2; }\n' > "$fake/b.cc"
  printf 'int First(int);\nint Third(int n) { %s }\n' "$1" > "$fake/c.cc"
  for file in a b c; do c++ -c "$fake/$file.cc" -o "$fake/$file.cc.o"; done
  ar rcs "$fake/src/libformation_a.a" "$fake/a.cc.o" "$fake/b.cc.o"
  ar rcs "$fake/src/libformation_b.a" "$fake/c.cc.o"
  # A library of an earlier configuration, no target now: not read.
  cp "$fake/src/libformation_b.a" "$fake/src/libformation_stale.a"
}

make_build 'return n > 0 ? First(n - 1) : 0;'
if output=$("$check" "$fake" 2>&1); then fail "a ring of three files passed: $output"; fi
for fragment in "these files call each other: formation_a:a.cc, formation_a:b.cc, formation_b:c.cc" \
                "formation_a:a.cc uses Second(int) of formation_a:b.cc" \
                "formation_b:c.cc uses First(int) of formation_a:a.cc"; do
  [[ $output == *"$fragment"* ]] || fail "\"$output\" lacks \"$fragment\""
done
[[ $output != *stale* ]] || fail "read a library that is no target: $output"

make_build 'return n;'
output=$("$check" "$fake" 2>&1) || fail "a chain without a circle failed: $output"
[[ $output == *"3 files, 2 calls between them, no circle"* ]] || fail "unexpected: $output"
echo "check_circles_test: ok"
