#!/usr/bin/env bash
# Builds (Release) and runs the benchmark suite: 5 repetitions, then one table
# of the medians against the issues' speed targets and the profile of where a
# return map's time goes (bench/bench_table.py). Extra arguments go to
# Google Benchmark (e.g. --benchmark_filter=FixedPoint). The raw JSON is kept
# in build/bench.json. The SciPy comparison is scripts/bench_peer.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/install_deps.sh"
"$here/scripts/build.sh"
"$here/build/bench/dribble_bench" --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true \
  --benchmark_out="$here/build/bench.json" --benchmark_out_format=json "$@"
echo
python3 "$here/bench/bench_table.py" "$here/build/bench.json"
