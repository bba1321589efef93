#!/usr/bin/env python3
"""An animation of a simulation (`dribble animate RESULT_DIR [--out FILE]`).

Usage: dribble_animate.py --out FILE [--frames N] -- RESULT_DIR_OR_TRAJECTORY_CSV

Reads the trajectory.csv that `dribble simulate --out DIR` writes and draws a
side view (x, z): the floor, the ball, the hand (the finger's clamp) and the
finger, a cantilever bending by its static shape under a point load at the
contact point, w(s) = d s^2 (3a - s) / (2 a^3) for s <= a (linear beyond),
where d is the CSV's deflection_m when positive (the ball pressing into the
finger) and a its arc_length_m; an arrow of the finger force, the time and
the contact state (the CSV's mode). Frames are evenly spaced in time (at
least 50). Writes FILE (a GIF, through Pillow) and FILE's name with
.frames.json: per frame the time, the ball's height in metres and its centre
in pixels of the frame image (x right, y down)
and its radius in pixels, the tip deflection and the state.

Exit codes: 0 written, 1 the animation failed, 2 bad input (the message
names the path), 3 matplotlib or Pillow missing.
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
EXIT_MISSING_MODULE = 3

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Circle, FancyArrow, Rectangle
    import PIL  # noqa: F401  (PillowWriter needs it; say so before drawing)
except ImportError as error:
    sys.stderr.write("dribble animate: %s\n" % error)
    sys.exit(EXIT_MISSING_MODULE)

matplotlib.rcParams["text.parse_math"] = False

REQUIRED = ("time_s", "mode", "ball_x_m", "ball_z_m", "hand_x_m", "hand_z_m",
            "hand_normal_x", "hand_normal_z", "finger_force_x_N", "finger_force_z_N",
            "arc_length_m", "deflection_m")
FORCE_SCALE = 0.001  # m of arrow per N
FRAME_DPI = 80
FIGURE_SIZE = (5.0, 6.0)  # inches


class BadInput(Exception):
    pass


def read_trajectory(path):
    try:
        with open(path, encoding="utf-8", newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            missing = [c for c in REQUIRED if c not in header]
            if missing:
                raise BadInput("%s: not a trajectory.csv of dribble simulate (no column %s)"
                               % (path, ", ".join(missing)))
            rows = []
            for n, row in enumerate(reader, start=2):
                try:
                    rows.append({k: (row[k] if k == "mode" else float(row[k])) for k in REQUIRED})
                except (TypeError, ValueError):
                    raise BadInput("%s: line %d: not a number where one is expected" % (path, n))
    except OSError as e:
        raise BadInput("%s: cannot read (%s)" % (path, e.strerror))
    if len(rows) < 2:
        raise BadInput("%s: fewer than two samples, nothing to animate" % path)
    return rows


def sample_at(rows, t):
    """The row at time t: the nearest sample at or before it (modes do not interpolate)."""
    lo, hi = 0, len(rows) - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if rows[mid]["time_s"] <= t:
            lo = mid
        else:
            hi = mid - 1
    return rows[lo]


def ball_radius(row):
    """From the first sample: the hand-ball distance along the finger's normal, less the gap."""
    nx, nz = row["hand_normal_x"], row["hand_normal_z"]
    along = (row["hand_x_m"] - row["ball_x_m"]) * -nx + (row["hand_z_m"] - row["ball_z_m"]) * -nz
    return along + row["deflection_m"]


def finger_shape(row, length, points=40):
    """The finger as a polyline: clamped at the hand, bent by the tip load's cubic."""
    a = max(row["arc_length_m"], 1e-6)
    d = max(row["deflection_m"], 0.0)
    # Along the finger: from the clamp (the hand position less the contact
    # distance) in +x, deflected against the normal (the ball pushes it up).
    clamp_x = row["hand_x_m"] - a
    xs, zs = [], []
    for i in range(points + 1):
        s = length * i / points
        if s <= a:
            w = d * s * s * (3 * a - s) / (2 * a ** 3)
        else:
            w = d + d * 3 * (s - a) / (2 * a)  # slope at a: 3d/(2a), straight beyond
        xs.append(clamp_x + s)
        zs.append(row["hand_z_m"] - row["hand_normal_z"] * w)
    return xs, zs


def animate(rows, out, frames):
    t0, t1 = rows[0]["time_s"], rows[-1]["time_s"]
    radius = ball_radius(rows[0])
    if not (radius > 0):
        raise BadInput("the first sample gives no positive ball radius")
    length = 1.3 * max(r["arc_length_m"] for r in rows)
    times = [t0 + (t1 - t0) * i / (frames - 1) for i in range(frames)]
    top = max(max(r["hand_z_m"] for r in rows), max(r["ball_z_m"] for r in rows) + radius) + 0.08
    xmid = rows[0]["ball_x_m"]
    half = max(0.35, length + radius)

    fig, ax = plt.subplots(figsize=FIGURE_SIZE, dpi=FRAME_DPI)
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.09, top=0.93)
    ax.set_xlim(xmid - half, xmid + half)
    ax.set_ylim(-0.05, top)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("horizontal position x [m]")
    ax.set_ylabel("height z [m]")
    ax.add_patch(Rectangle((xmid - 2 * half, -0.05), 4 * half, 0.05, color="0.55"))
    ball = Circle((rows[0]["ball_x_m"], rows[0]["ball_z_m"]), radius, color="tab:orange", zorder=3)
    ax.add_patch(ball)
    hand, = ax.plot([], [], "s", color="0.2", markersize=10, zorder=4)
    finger, = ax.plot([], [], "-", color="tab:blue", linewidth=3, zorder=4)
    label = ax.text(0.03, 0.97, "", transform=ax.transAxes, va="top", fontsize=10)
    arrow = [None]
    records = []

    def draw(i):
        row = sample_at(rows, times[i])
        ball.center = (row["ball_x_m"], row["ball_z_m"])
        xs, zs = finger_shape(row, length)
        finger.set_data(xs, zs)
        hand.set_data([xs[0]], [zs[0]])
        if arrow[0] is not None:
            arrow[0].remove()
            arrow[0] = None
        fx, fz = row["finger_force_x_N"], row["finger_force_z_N"]
        if math.hypot(fx, fz) > 1e-9:  # the force on the ball, from the contact point
            base_x = row["hand_x_m"]
            base_z = row["ball_z_m"] + radius
            arrow[0] = ax.add_patch(FancyArrow(base_x, base_z, fx * FORCE_SCALE, fz * FORCE_SCALE,
                                               width=0.006, color="tab:red", zorder=5))
        label.set_text("t = %.3f s   %s   F = %.0f N" % (row["time_s"], row["mode"],
                                                     math.hypot(fx, fz)))
        fig.canvas.draw()
        cx, cy = ax.transData.transform((row["ball_x_m"], row["ball_z_m"]))
        _, top_y = ax.transData.transform((row["ball_x_m"], row["ball_z_m"] + radius))
        height = fig.canvas.get_width_height()[1]
        records.append({"frame": i, "t": times[i], "sample_time": row["time_s"],
                        "mode": row["mode"], "ball_x_m": row["ball_x_m"],
                        "ball_z_m": row["ball_z_m"],
                        "ball_px": [float(cx), float(height - cy)],  # image rows from the top
                        "ball_radius_px": float(top_y - cy),
                        "tip_deflection_m": max(row["deflection_m"], 0.0)})
        return ball, finger, hand, label

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    fps = max(5, min(25, round(frames / max(t1 - t0, 1e-9) / 4)))
    anim.save(out, writer=PillowWriter(fps=fps), dpi=FRAME_DPI)
    plt.close(fig)
    # FuncAnimation may call draw once more for its first frame: keep the last of each index.
    by_frame = {}
    for r in records:
        by_frame[r["frame"]] = r
    return [by_frame[i] for i in sorted(by_frame)], radius, fps


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--frames", type=int, default=90)
    parser.add_argument("input")
    args = parser.parse_args()
    path = args.input
    if os.path.isdir(path):
        path = os.path.join(path, "trajectory.csv")
    frames = max(50, args.frames)
    try:
        rows = read_trajectory(path)
        records, radius, fps = animate(rows, args.out, frames)
    except BadInput as e:
        sys.stderr.write("dribble animate: %s\n" % e)
        return EXIT_BAD_INPUT
    except Exception as e:
        sys.stderr.write("dribble animate: %s: %s\n" % (args.out, e))
        return EXIT_FAILED
    meta = {"source": path, "animation": args.out, "frames": len(records), "fps": fps,
            "ball_radius_m": radius, "initial_ball_z_m": rows[0]["ball_z_m"],
            "frame_data": records}
    meta_path = os.path.splitext(args.out)[0] + ".frames.json"
    with open(meta_path, "w", encoding="utf-8") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    print("wrote %s" % args.out)
    print("wrote %s" % meta_path)
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
