#!/usr/bin/python3
"""Draws the closed-loop stiffness x noise sweep (studies/closed_loop_stiffness_sweep.json)
as docs/figures/closed_loop_stiffness_sweep.{png,svg} (docs/controller.md 10.11):
against the finger's contact stiffness 3EI/a^3, one line per force-noise
level, (a) the share of noise seeds that lost the ball, (b) the worst
seed's lateral contraction per cycle, (c) the worst seed's steady lateral
error, (d) the largest finger force.

Usage: scripts/plot_stiffness_sweep.py SWEEP_CSV [OUT_DIR]
(SWEEP_CSV from `dribble sweep studies/closed_loop_stiffness_sweep.json --out DIR`).
Needs Debian's python3-matplotlib.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THICKNESS = "model.finger.thickness"
NOISE = "model.controller.sensor.force_noise"
PANELS = (("ball_lost_fraction", "seeds that lost the ball [share]", 1.0, "linear"),
          ("lateral_convergence_rate", "lateral contraction per cycle, worst seed [1]", 1.0, "linear"),
          ("steady_lateral_error", "steady lateral error, worst seed [mm]", 1e3, "log"),
          ("peak_finger_force", "peak finger force, worst seed [N]", 1.0, "linear"))


def number(text):
    return float(text) if text != "" else float("nan")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out_dir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "docs", "figures")
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    levels = sorted({number(r[NOISE]) for r in rows})
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for (metric, label, factor, scale), ax in zip(PANELS, axes.flat):
        for level in levels:
            line = sorted((number(r["stiffness_at_contact"]), number(r[metric]) * factor)
                          for r in rows if number(r[NOISE]) == level)
            ax.plot([p[0] for p in line], [p[1] for p in line], marker="o",
                    label="force noise %.2f N" % level)
        ax.set_ylabel(label)
        ax.set_xscale("log")
        ax.set_yscale(scale)
        ax.grid(alpha=0.3, which="both")
    for ax in axes[1]:
        ax.set_xlabel("finger stiffness at the contact 3EI/a$^3$ [N/m]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("6-DoF blind closed loop, 20 cycles, 10 noise seeds per point, torque noise 5 mN m",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(out_dir, exist_ok=True)
    plt.rcParams["svg.hashsalt"] = "stiffness_sweep"
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "closed_loop_stiffness_sweep." + ext)
        fig.savefig(path, dpi=110, metadata={"Date": None} if ext == "svg" else {"Software": None})
        print(path)


if __name__ == "__main__":
    main()
