#!/usr/bin/env bash
# The main job: install what is missing, build, then on the default study:
# optimise the finger (journal in store-<study hash>.sqlite), export the optimum as a part
# (with the orbit re-checked at the stock gauge), analyse the cycle of the
# study's design and simulate a few of its cycles. Prints where the results are.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
dribble="$here/build/cli/dribble"
study="${STUDY:-$here/studies/default.json}"
out="${OUT_DIR:-$here/results/default}"
mkdir -p "$out"
# One store per study content: an edited study starts a new journal instead
# of being refused by the old one.
hash=$("$dribble" validate "$study" | sed -n 's/.*hash \([0-9a-f]*\)).*/\1/p')
store="$out/store-${hash:-unknown}.sqlite"
"$dribble" optimize "$study" --store "$store" --out "$out"
"$dribble" export "$out/optimization_result.json" --out "$out"
"$dribble" poincare "$study" --json > "$out/poincare_default_design.json"
"$dribble" simulate "$study" --cycles 5 --out "$out/simulation"
echo "results written to $out: optimization_result.json, $(basename "$store"), finger.{json,csv,svg,dxf,stl}, poincare_default_design.json, simulation/"
