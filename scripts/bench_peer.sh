#!/usr/bin/env bash
# Issue 3/6: the 1-DoF "fixed point + monodromy from a guess near the orbit"
# in C++ (build/bench/dribble_bench, BM_FixedPointAndMonodromy1Dof, rtol 1e-10)
# against the independent SciPy peer (bench/peer/return_map_1dof.py, same
# equations, same tolerances), in one run. Prints one table: the C++ median,
# the Python median, their ratio and the agreement of the Floquet multipliers.
# Not part of the test suite. PYTHON (default /usr/bin/python3, Debian's, which
# has python3-scipy) and PEER_METHOD (default DOP853) may be set; extra
# arguments go to the peer.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
py="${PYTHON:-/usr/bin/python3}"
method="${PEER_METHOD:-DOP853}"
build="$here/build"

if ! "$py" -c 'import scipy.integrate, numpy' 2>/dev/null; then
  echo "bench_peer.sh: $py has no scipy; install it with" >&2
  echo "  sudo apt-get install -y python3-scipy" >&2
  exit 2
fi
if [[ ! -x "$build/bench/dribble_bench" ]]; then
  cmake --build "$build" --target dribble_bench -j2
fi
if [[ ! -x "$build/cli/dribble" ]]; then
  cmake --build "$build" --target dribble -j2
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
study="$here/studies/paper_1dof.json"

# The study at the benchmark's tolerances (bench/return_map_bench.cpp: rtol
# 1e-10, atol 1e-12), for a like-for-like comparison of the multipliers.
"$py" - "$study" "$tmp/paper_1dof_rtol1e-10.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d.pop("$schema", None)
d["solver"].update(rtol=1e-10, atol=1e-12, atol_bristle=1e-13)
json.dump(d, open(sys.argv[2], "w"))
PYEOF

cut -d' ' -f1-3 /proc/loadavg > "$tmp/load_before"
DRIBBLE_SOURCE_DIR="$here" "$build/bench/dribble_bench" \
  --benchmark_filter='^BM_FixedPointAndMonodromy1Dof$' \
  --benchmark_repetitions=5 --benchmark_format=json > "$tmp/cpp.json"
"$py" "$here/bench/peer/return_map_1dof.py" --study "$study" --method "$method" \
  --repetitions 5 "$@" > "$tmp/py.json"
"$build/cli/dribble" poincare "$study" --json > "$tmp/cli_1e-8.json"
"$build/cli/dribble" poincare "$tmp/paper_1dof_rtol1e-10.json" --json > "$tmp/cli_1e-10.json"
"$build/cli/dribble" poincare "$tmp/paper_1dof_rtol1e-10.json" --json --jacobian fd \
  > "$tmp/cli_1e-10_fd.json"
cut -d' ' -f1-3 /proc/loadavg > "$tmp/load_after"

"$py" - "$tmp" <<'PYEOF'
import json, sys
tmp = sys.argv[1]
load = lambda n: json.load(open(f"{tmp}/{n}"))
cpp, py = load("cpp.json"), load("py.json")
med = next(b for b in cpp["benchmarks"] if b.get("aggregate_name") == "median")
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[med["time_unit"]]
t_cpp = med["real_time"] * scale
t_py = py["wall_time_median_s"]
c_cpp = med["cpu_time"] * scale
c_py = py["cpu_time_median_s"]
mp = [complex(*m) for m in py["multipliers"]]

def agreement(name):
    d = load(name)
    mc = [complex(*m) for m in d["multipliers"]]
    key = lambda c: (-abs(c), -c.imag)
    diff = max(abs(a - b) for a, b in zip(sorted(mp, key=key), sorted(mc, key=key)))
    fp = max(abs(py["fixed_point"][k] - d["fixed_point"][k]) for k in d["fixed_point"])
    return diff, fp, mc

print("1-DoF fixed point + monodromy from a guess near the orbit (paper_1dof, rtol 1e-10, atol 1e-12)")
print(f"{'':34} {'wall [ms]':>10} {'cpu [ms]':>10}  (medians of 5)")
print(f"{'C++ (ERKStep, sensitivities)':34} {t_cpp*1e3:10.3f} {c_cpp*1e3:10.3f}  BM_FixedPointAndMonodromy1Dof, {int(med.get('newton_iterations', 0))} Newton iterations")
print(f"{'Python (solve_ivp ' + py['method'] + ', FD)':34} {t_py*1e3:10.3f} {c_py*1e3:10.3f}  "
      f"{py['newton_iterations']} Newton iterations, {py['map_evaluations']} map evaluations, "
      f"{py['rhs_calls']} rhs calls")
print(f"{'ratio Python / C++':34} {t_py/t_cpp:10.1f} {c_py/c_cpp:10.1f}  "
      f"load average {open(tmp + '/load_before').read().split()[0]} -> "
      f"{open(tmp + '/load_after').read().split()[0]} ({__import__('os').cpu_count()} CPUs)")
print()
print("multipliers, Python peer: " + ", ".join(f"{c.real:+.8f}{c.imag:+.8f}i" for c in mp))
print(f"{'against dribble poincare':44} {'max |dm|':>10} {'max |dy*|':>10}")
for label, name in [("paper_1dof.json as shipped (rtol 1e-8)", "cli_1e-8.json"),
                    ("at rtol 1e-10, sensitivity monodromy", "cli_1e-10.json"),
                    ("at rtol 1e-10, --jacobian fd", "cli_1e-10_fd.json")]:
    diff, fp, _ = agreement(name)
    print(f"  {label:42} {diff:10.2e} {fp:10.2e}   {'ok' if diff < 1e-5 else 'DIFFERS'} (target 1e-5)")
PYEOF
