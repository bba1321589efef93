#!/usr/bin/python3
"""Draws the effective (steady sliding) friction coefficient of the LuGre law
for the default parameters, docs/figures/lugre_effective_mu.{png,svg}
(docs/model.md section 3.3):

    mu_ss(v) = g(v) + sigma2 v,   g(v) = mu_c + (mu_s - mu_c) exp(-(v / v_s)^alpha)

the steady state ds/dt = 0 of seed eqs. 5-7, against the band measured for
rubber on sports hardwood and the previous defaults. Needs Debian's
python3-matplotlib. Usage: scripts/plot_friction.py [OUT_DIR]
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# model/physics/lugre.h (LuGreParams); keep in step with it.
DEFAULTS = {"mu_c": 0.8, "mu_s": 0.9, "v_s": 0.1, "alpha": 1.0, "sigma1": 0.2, "sigma2": 0.03}
PREVIOUS = dict(DEFAULTS, sigma1=2.0, sigma2=0.25)
BAND = (0.5, 1.0)        # measured rubber on finished sports hardwood (docs/model.md 3.3)
SPEED_RANGE = 6.0        # m/s over which the defaults keep mu_ss in the band
SHIPPED_SLIP = 0.15      # m/s, largest slip of the shipped 3-/6-DoF studies (measured)
FIBA_IMPACT = 5.94       # m/s, the ball at the floor from the FIBA drop height 1.8 m


def steady_mu(p, v):
    return p["mu_c"] + (p["mu_s"] - p["mu_c"]) * math.exp(-((v / p["v_s"]) ** p["alpha"])) \
        + p["sigma2"] * v


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "docs", "figures")
    os.makedirs(out_dir, exist_ok=True)
    speeds = [8.0 * i / 4000 for i in range(4001)]
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(9.5, 4.0), gridspec_kw={"width_ratios": [3, 2]})
    for axis, top in ((ax, 8.0), (zoom, 0.5)):
        v = [s for s in speeds if s <= top] if top >= 1 else [top * i / 1000 for i in range(1001)]
        axis.axhspan(*BAND, color="tab:green", alpha=0.12, label="measured band 0.5-1.0")
        axis.plot(v, [steady_mu(DEFAULTS, s) for s in v], color="tab:blue",
                  label="defaults: $\\sigma_2$ = 0.03 s/m")
        axis.plot(v, [steady_mu(PREVIOUS, s) for s in v], color="tab:red", linestyle="--",
                  label="previous: $\\sigma_2$ = 0.25 s/m")
        axis.axvline(SHIPPED_SLIP, color="gray", linestyle=":", linewidth=1)
        axis.set_xlabel("slip speed v [m/s]")
        axis.grid(alpha=0.3)
    ax.axvline(SPEED_RANGE, color="black", linestyle="-.", linewidth=1)
    ax.annotate("speed range 0-6 m/s\n(FIBA drop impact %.2f m/s)" % FIBA_IMPACT,
                (SPEED_RANGE - 0.1, 1.35), ha="right", fontsize=8)
    ax.annotate("shipped studies slip\n$\\leq$ %.2f m/s" % SHIPPED_SLIP, (SHIPPED_SLIP + 0.1, 0.2),
                fontsize=8, color="dimgray")
    ax.set_ylim(0.0, 2.6)
    ax.set_ylabel("steady coefficient $\\mu_{ss} = g(v) + \\sigma_2 v$")
    ax.set_title("LuGre steady sliding, $\\mu_c$ 0.8, $\\mu_s$ 0.9, $v_s$ 0.1 m/s", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    zoom.set_ylim(0.7, 1.05)
    zoom.set_title("the Stribeck dip (0-0.5 m/s)", fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, "lugre_effective_mu." + ext)
        # No date in the files, and a fixed SVG id salt: the same figure
        # gives the same bytes.
        plt.rcParams["svg.hashsalt"] = "lugre"
        fig.savefig(path, dpi=120, metadata={"Date": None} if ext == "svg" else {"Software": None})
        print(path)


if __name__ == "__main__":
    main()
