#!/usr/bin/env bash
# Configures and builds dribble. BUILD_DIR (default build) and BUILD_TYPE
# (default Release) may be set; SANITIZE=ON gives the ASan+UBSan build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build_dir" \
  -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
  -DDRIBBLE_SANITIZE="${SANITIZE:-OFF}" > "$build_dir.configure.log" 2>&1 \
  || { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" -j "${JOBS:-2}"
