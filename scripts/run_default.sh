#!/usr/bin/env bash
# The main job: install what is missing, build, run the default study.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
out="${OUT_DIR:-$here/results/default}"
"$here/build/cli/dribble" simulate "$here/studies/default.json" --out "$out"
echo "results written to $out"
