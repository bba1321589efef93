#!/usr/bin/env python3
"""CPU time of drawing a result folder's figures (issue 17: the main job's
figures in <= 2 s of CPU), for one or more versions of the plotting script
measured in the same run, alternating, so machine load hits each alike.

Usage: bench/plot_bench.py RESULT_DIR [--runs N] [--script LABEL=PATH ...]

Each run is `python3 SCRIPT --out=TMP -- RESULT_DIR` in a child process;
its CPU time (user + system, from getrusage of the children) is what is
reported, as the median and range over the runs, because the wall time of
a shared 2-core machine says more about the other jobs than about the
script. Without --script it measures cli/plot/dribble_plot.py. Example,
the script before and after a change:

  git show main:cli/plot/dribble_plot.py > /tmp/before.py
  bench/plot_bench.py results/default --script before=/tmp/before.py \\
      --script after=cli/plot/dribble_plot.py
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON = os.environ.get("DRIBBLE_PYTHON", "/usr/bin/python3")


def cpu_of_children():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def one_run(script, results):
    with tempfile.TemporaryDirectory() as out:
        before = cpu_of_children()
        done = subprocess.run([PYTHON, script, "--out=" + os.path.join(out, "plots"), "--",
                               results], capture_output=True, text=True)
        cpu = cpu_of_children() - before
        if done.returncode != 0:
            sys.exit("%s failed:\n%s" % (script, done.stderr))
        figures = sum(1 for f in os.listdir(os.path.join(out, "plots")) if f.endswith(".png"))
    return cpu, figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--script", action="append", default=[],
                        help="LABEL=PATH of a plotting script (repeatable)")
    args = parser.parse_args()
    scripts = [s.split("=", 1) for s in args.script] or [
        ["current", os.path.join(HERE, "..", "cli", "plot", "dribble_plot.py")]]
    times = {label: [] for label, _ in scripts}
    figures = {}
    for _ in range(args.runs):
        for label, path in scripts:
            cpu, figures[label] = one_run(path, args.results)
            times[label].append(cpu)
    print("%-12s %8s %8s %8s %8s" % ("script", "figures", "median", "min", "max"))
    for label, _ in scripts:
        t = times[label]
        print("%-12s %8d %7.2fs %7.2fs %7.2fs" % (label, figures[label], statistics.median(t),
                                                 min(t), max(t)))


if __name__ == "__main__":
    main()
