#!/usr/bin/env python3
"""The optimisation history of a study store (`dribble plot STORE.sqlite`).

Usage: dribble_store_plot.py --out DIR -- HISTORY_CSV

HISTORY_CSV is what `dribble store export STORE --csv FILE` writes (dribble
plot writes it as DIR/optimization_history.csv first). Draws the stored
objective against the evaluation index (rows in run, sequence order):
feasible evaluations, evaluations that ran but violate a constraint, and
failed ones (no objective: drawn on the lower edge), the best feasible
objective so far, and the start of each run. Writes
DIR/optimization_history.png and .svg, and DIR/optimization_history.json
(the counts and the best point drawn, for tests and scripts); prints
"wrote PATH" for each.

Exit codes: 0 written, 1 a figure failed, 2 bad input (the message names the
path), 3 matplotlib missing.
"""
import argparse
import csv
import json
import math
import os
import sys

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as error:
    sys.stderr.write("dribble plot: %s\n" % error)
    sys.exit(EXIT_NO_MATPLOTLIB)

matplotlib.rcParams["svg.hashsalt"] = "dribble"
matplotlib.rcParams["text.parse_math"] = False
matplotlib.rcParams["axes.grid"] = True
matplotlib.rcParams["grid.alpha"] = 0.3
matplotlib.rcParams["axes.formatter.useoffset"] = False
matplotlib.rcParams["figure.constrained_layout.use"] = True

REQUIRED = ("run", "sequence", "outcome", "objective", "feasible")


def read_history(path):
    try:
        with open(path, encoding="utf-8", newline="") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else []
    except OSError as e:
        raise ValueError("%s: cannot read (%s)" % (path, e.strerror))
    for column in REQUIRED:
        if rows and column not in header:
            raise ValueError("%s: no column '%s' (not a store export)" % (path, column))
    points = []
    for i, row in enumerate(rows):
        try:
            objective = float(row["objective"]) if row["objective"] else math.nan
            points.append({"index": i, "run": int(row["run"]), "sequence": int(row["sequence"]),
                           "outcome": row["outcome"], "objective": objective,
                           "feasible": row["feasible"] == "1"})
        except ValueError:
            raise ValueError("%s: row %d: not a number where one is expected" % (path, i + 2))
    return points


def classify(p):
    if p["feasible"]:
        return "feasible"
    if p["outcome"] == "ok" and math.isfinite(p["objective"]):
        return "infeasible"
    return "failed"


def draw(points, out_dir, source):
    groups = {"feasible": [], "infeasible": [], "failed": []}
    for p in points:
        groups[classify(p)].append(p)
    finite = [p["objective"] for p in points if math.isfinite(p["objective"])]
    low, high = (min(finite), max(finite)) if finite else (0.0, 1.0)
    span = high - low if high > low else max(abs(high), 1.0)
    floor = low - 0.08 * span  # failed evaluations: no objective, drawn on the lower edge

    fig, ax = plt.subplots(figsize=(8, 4.5))
    runs = sorted({p["run"] for p in points})
    if len(runs) > 1:
        for run in runs[1:]:
            first = min(p["index"] for p in points if p["run"] == run)
            ax.axvline(first - 0.5, color="0.6", linestyle="--", linewidth=0.8)
    ax.scatter([p["index"] for p in groups["feasible"]],
               [p["objective"] for p in groups["feasible"]],
               marker="o", color="tab:green", s=22, zorder=3,
               label="feasible (%d)" % len(groups["feasible"]))
    ax.scatter([p["index"] for p in groups["infeasible"]],
               [p["objective"] for p in groups["infeasible"]],
               marker="^", facecolors="none", edgecolors="tab:orange", s=28, zorder=3,
               label="constraint violated (%d)" % len(groups["infeasible"]))
    ax.scatter([p["index"] for p in groups["failed"]], [floor] * len(groups["failed"]),
               marker="x", color="tab:red", s=24, zorder=3,
               label="failed, no objective (%d)" % len(groups["failed"]))
    best = None
    xs, ys = [], []
    for p in points:  # best feasible so far, over all runs
        if p["feasible"] and (best is None or p["objective"] < best["objective"]):
            best = p
        if best is not None:
            xs.append(p["index"])
            ys.append(best["objective"])
    if xs:
        ax.step(xs, ys, where="post", color="tab:blue", linewidth=1.2,
                label="best feasible so far")
    if best is not None:
        ax.annotate("best %.6g (run %d, #%d)" % (best["objective"], best["run"], best["sequence"]),
                    (best["index"], best["objective"]), textcoords="offset points",
                    xytext=(6, 8), fontsize=8)
    ax.set_xlabel("evaluation index (run, sequence order)")
    ax.set_ylabel("objective (as stored) [-]")
    ax.set_title("Optimisation history: %d evaluations" % len(points))
    ax.legend(loc="best", fontsize=8)
    written = []
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "optimization_history." + ext)
        fig.savefig(path, dpi=120, metadata={"Date": None} if ext == "svg" else None)
        written.append(path)
    plt.close(fig)
    summary = {"source": source, "evaluations": len(points),
               "feasible": len(groups["feasible"]), "infeasible": len(groups["infeasible"]),
               "failed": len(groups["failed"]), "runs": runs,
               "best": None if best is None else {k: best[k] for k in
                                                  ("index", "run", "sequence", "objective")}}
    path = os.path.join(out_dir, "optimization_history.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")
    written.append(path)
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("csv")
    args = parser.parse_args()
    try:
        points = read_history(args.csv)
    except ValueError as e:
        sys.stderr.write("dribble plot: %s\n" % e)
        return EXIT_BAD_INPUT
    if not points:
        sys.stderr.write("dribble plot: %s: the store holds no evaluation to plot\n" % args.csv)
        return EXIT_BAD_INPUT
    try:
        for path in draw(points, args.out, args.csv):
            print("wrote %s" % path)
    except Exception as e:  # a figure failed: report, exit 1
        sys.stderr.write("dribble plot: optimization_history: %s\n" % e)
        return EXIT_FAILED
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
