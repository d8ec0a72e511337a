#!/usr/bin/env bash
# Installs the Debian packages the testbed needs (only those missing), then configures and
# builds it (Release) in build/ (or $FORMATION_BUILD_DIR). Safe to run again: it only does
# what is left to do.
#   tools/setup.sh [extra cmake -D options...]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ make cmake pkg-config libyaml-cpp-dev libyaml-dev libmuparser-dev libcli11-dev
          libgtest-dev libbenchmark-dev libbullet-dev libode-dev libmujoco-dev libtinyobjloader-dev libeigen3-dev
          liburdfdom-dev libtinyxml-dev
          libgl-dev libegl-dev libegl1 libegl-mesa0 libgl1-mesa-dri
          libstb-dev libpng-dev python3-matplotlib libjs-three
          python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-venv
          python3-wheel)
# tools/test.sh also needs a browser: the report tests open pages in headless Chromium.
[ "${FORMATION_SETUP_TESTS:-}" = 1 ] && packages+=(chromium)
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for package in "${packages[@]}"; do
  installed "$package" || missing+=("$package")
done
# OSMesa is one of the renderer's two GL contexts. Mesa 25.1 and later no longer have it; the
# renderer then uses EGL alone (render/gl_context.h), so it is installed only where it exists.
optional=()
installed libosmesa6 || optional+=(libosmesa6)
if [ ${#missing[@]} -gt 0 ] || [ ${#optional[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q >/dev/null
  for package in "${optional[@]}"; do
    if apt-cache show "$package" >/dev/null 2>&1; then
      missing+=("$package")
    else
      echo "setup: $package is not in this distribution; frames will be rendered with EGL" >&2
    fi
  done
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
build_dir=${FORMATION_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
