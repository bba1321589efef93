#!/usr/bin/env bash
# The main job: install what is missing, build, then on the default study:
# optimise the finger, analyse the optimum's cycle, export the part, and
# simulate a few cycles of the default design. Prints where the results are.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
dribble="$here/build/cli/dribble"
study="${STUDY:-$here/studies/default.json}"
out="${OUT_DIR:-$here/results/default}"
mkdir -p "$out"
"$dribble" optimize "$study" --store "$out/store.sqlite" --out "$out"
"$dribble" export "$out/optimization_result.json" --out "$out"
"$dribble" poincare "$study" --json > "$out/poincare_default_design.json"
"$dribble" simulate "$study" --cycles 5 --out "$out/simulation"
echo "results written to $out: optimization_result.json, finger.{json,csv,svg,dxf,stl}, poincare_default_design.json, simulation/"
