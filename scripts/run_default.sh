#!/usr/bin/env bash
# The main job: install what is missing, build, then on the default study:
# optimise the finger (journal in store-<study hash>.sqlite), export the optimum as a part
# (with the orbit re-checked at the stock gauge), analyse the cycle of the
# study's design and simulate a few of its cycles, then draw the figures and
# write the report on all of it. Prints where the results and the report are.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
dribble="${BUILD_DIR:-$here/build}/cli/dribble"  # the folder scripts/build.sh built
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
# Redrawn on every run; the report shows what plots/plots.json lists, so a
# figure left from an older run is not shown.
"$dribble" plot "$out" --out "$out/plots"
"$dribble" report "$out"
echo "results written to $out: optimization_result.json, $(basename "$store"), finger.{json,csv,svg,dxf,stl}, poincare_default_design.json, simulation/, plots/"
echo "report: $out/report.html (Markdown: $out/report.md)"
