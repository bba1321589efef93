#!/usr/bin/env bash
# The main job: install what is missing, build, then on the study (default
# studies/default.json): optimise the finger (journal in
# store-<study hash>.sqlite; writes optimization_result.json and
# optimized_study.json, the study with the optimum applied and its initial
# state on the optimum's orbit), export the part at the stock gauge that
# meets every constraint, analyse and simulate the optimum and, beside it,
# the study's own design as the baseline, animate the optimum's dribble,
# then draw the figures and write
# the report on all of it. Prints where the results and the report are.
# DRIBBLE=path/to/dribble uses that executable and skips the installation
# and the build (the test of the main job runs it so).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -z "${DRIBBLE:-}" ]; then
  "$here/scripts/install_deps.sh"
  "$here/scripts/build.sh"
fi
dribble="${DRIBBLE:-${BUILD_DIR:-$here/build}/cli/dribble}"  # default: the folder scripts/build.sh built
study="${STUDY:-$here/studies/default.json}"
out="${OUT_DIR:-$here/results/$(basename "$study" .json)}"
cycles="${CYCLES:-5}"
mkdir -p "$out"
# One store per study content: an edited study starts a new journal instead
# of being refused by the old one.
hash=$("$dribble" validate "$study" | sed -n 's/.*hash \([0-9a-f]*\)).*/\1/p')
store="$out/store-${hash:-unknown}.sqlite"
"$dribble" optimize "$study" --store "$store" --out "$out"
"$dribble" export "$out/optimization_result.json" --out "$out"
# The optimum and the baseline, each analysed and simulated: the report
# shows them side by side (they are told apart by their study hashes).
"$dribble" poincare "$out/optimized_study.json" --json > "$out/poincare_optimum.json"
# The baseline is context: a study design without a periodic orbit (exit 1)
# is reported as such instead of stopping the job.
"$dribble" poincare "$study" --json > "$out/poincare_baseline.json" ||
  echo "warning: the study's own design has no periodic orbit (see poincare_baseline.json)" >&2
"$dribble" simulate "$out/optimized_study.json" --cycles "$cycles" --out "$out/simulation_optimum"
"$dribble" simulate "$study" --cycles "$cycles" --out "$out/simulation_baseline" ||
  echo "warning: the study's own design does not dribble for $cycles cycles" >&2
# The optimum's dribble as a GIF (the report embeds it); --study gives the
# finger's true length and width (and a closed loop's set-point).
"$dribble" animate "$out/simulation_optimum" --study "$out/optimized_study.json"
# Redrawn on every run; the report shows what plots/plots.json lists, so a
# figure left from an older run is not shown.
"$dribble" plot "$out" --out "$out/plots"
"$dribble" report "$out"
echo "results written to $out: optimization_result.json, optimized_study.json, $(basename "$store"), finger.{json,csv,svg,dxf,stl}, poincare_{optimum,baseline}.json, simulation_{optimum,baseline}/, simulation_optimum/animation.gif, plots/"
echo "report: $out/report.html (Markdown: $out/report.md)"
