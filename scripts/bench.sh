#!/usr/bin/env bash
# Builds (Release) and runs the benchmark suite: 5 repetitions, medians shown.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
"$here/build/bench/dribble_bench" --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true "$@"
