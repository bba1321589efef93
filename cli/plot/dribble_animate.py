#!/usr/bin/env python3
"""An animation of a simulation (`dribble animate RESULT_DIR [--out FILE]`).

Usage: dribble_animate.py --out FILE [--frames N] [--finger-width M]
       [--finger-length M] [--setpoint X,Y] -- RESULT_DIR_OR_TRAJECTORY_CSV

Reads the trajectory.csv that `dribble simulate --out DIR` writes and draws a
side view along the finger (y, z; the finger's axis is the world's +y in the
nominal pose, docs/model.md): the floor, the ball, the hand (the finger's
clamp) and the finger, a cantilever bending by its static shape under a
point load at the contact point, w(s) = d s^2 (3a - s) / (2 a^3) for s <= a
(linear beyond), where d is the CSV's deflection_m when positive (the ball
pressing into the finger) and a its arc_length_m; an arrow of the finger
force, the time and the contact state (the CSV's mode). When the ball moves
sideways (3- and 6-DoF) a top view (x, y) is drawn beside it: the ball's
outline, the finger's footprint (a strip of --finger-width, or a line
without it, from the clamp along +y), the contact point, the ball's path so
far, and the controller's set-point (--setpoint, closed loop). Frames are
evenly spaced in time (at least 50). Writes FILE, a GIF through Pillow, or
an MP4 (H.264) through ffmpeg when FILE ends in .mp4, and FILE's name with
.frames.json: per frame the time, the ball's position in metres and its
centre in pixels of the frame image (x right, y down) in each view, its
radius in pixels, the tip deflection and the state.

Exit codes: 0 written, 1 the animation failed (or ffmpeg missing for an
MP4), 2 bad input (the message names the path), 3 matplotlib or Pillow
missing.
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
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
    from matplotlib.patches import Circle, FancyArrow, Rectangle
    import PIL  # noqa: F401  (PillowWriter needs it; say so before drawing)
except ImportError as error:
    sys.stderr.write("dribble animate: %s\n" % error)
    sys.exit(EXIT_MISSING_MODULE)

matplotlib.rcParams["text.parse_math"] = False

REQUIRED = ("time_s", "mode", "ball_x_m", "ball_y_m", "ball_z_m", "hand_x_m", "hand_y_m",
            "hand_z_m", "hand_normal_x", "hand_normal_y", "hand_normal_z", "finger_force_x_N",
            "finger_force_y_N", "finger_force_z_N", "arc_length_m", "deflection_m")
FORCE_SCALE = 0.001  # m of arrow per N
FRAME_DPI = 80
VIEW_SIZE = (5.0, 6.0)  # inches per view; even pixel counts at 80 dpi (H.264 needs them)
# Sideways motion below this is no motion (1-DoF rows hold exact zeros).
LATERAL_MOTION = 1e-9  # m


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
    along = sum((row["hand_%s_m" % k] - row["ball_%s_m" % k]) * -row["hand_normal_%s" % k]
                for k in "xyz")
    return along + row["deflection_m"]


def finger_shape(row, length, points=40):
    """The finger in the side view (y, z) as a polyline: clamped at the hand
    origin, along +y, bent by the tip load's cubic."""
    a = max(row["arc_length_m"], 1e-6)
    d = max(row["deflection_m"], 0.0)
    ys, zs = [], []
    for i in range(points + 1):
        s = length * i / points
        if s <= a:
            w = d * s * s * (3 * a - s) / (2 * a ** 3)
        else:
            w = d + d * 3 * (s - a) / (2 * a)  # slope at a: 3d/(2a), straight beyond
        ys.append(row["hand_y_m"] + s)
        zs.append(row["hand_z_m"] - row["hand_normal_z"] * w)  # the ball pushes it up
    return ys, zs


def moves_sideways(rows):
    return any(max(r[c] for r in rows) - min(r[c] for r in rows) > LATERAL_MOTION
               for c in ("ball_x_m", "ball_y_m"))


def pixel(ax, fig, x, y):
    """Data (x, y) of `ax` as pixels of the frame image, rows from the top."""
    px, py = ax.transData.transform((x, y))
    return [float(px), float(fig.canvas.get_width_height()[1] - py)]


def writer_for(out, fps):
    if out.lower().endswith(".mp4"):
        if not FFMpegWriter.isAvailable():
            raise MissingTool("ffmpeg is not on PATH: an MP4 needs it (a .gif needs only Pillow)")
        return FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    return PillowWriter(fps=fps)


def animate(rows, out, frames, finger_width=None, finger_length=None, setpoint=None):
    t0, t1 = rows[0]["time_s"], rows[-1]["time_s"]
    radius = ball_radius(rows[0])
    if not (radius > 0):
        raise BadInput("the first sample gives no positive ball radius")
    length = finger_length or 1.3 * max(r["arc_length_m"] for r in rows)
    times = [t0 + (t1 - t0) * i / (frames - 1) for i in range(frames)]
    top = max(max(r["hand_z_m"] for r in rows), max(r["ball_z_m"] for r in rows) + radius) + 0.08
    ymid = rows[0]["ball_y_m"]
    half = max(0.35, length + radius)
    top_view = moves_sideways(rows)

    views = 2 if top_view else 1
    fig = plt.figure(figsize=(VIEW_SIZE[0] * views, VIEW_SIZE[1]), dpi=FRAME_DPI)
    side = fig.add_axes([0.14 / views, 0.09, 0.83 / views, 0.84])
    side.set_xlim(ymid - half, ymid + half)
    side.set_ylim(-0.05, top)
    side.set_aspect("equal", adjustable="box")
    side.set_xlabel("position along the finger y [m]")
    side.set_ylabel("height z [m]")
    side.set_title("side view", fontsize=10)
    side.add_patch(Rectangle((ymid - 2 * half, -0.05), 4 * half, 0.05, color="0.55"))
    ball = Circle((rows[0]["ball_y_m"], rows[0]["ball_z_m"]), radius, color="tab:orange",
                  zorder=3)
    side.add_patch(ball)
    hand, = side.plot([], [], "s", color="0.2", markersize=10, zorder=4)
    finger, = side.plot([], [], "-", color="tab:blue", linewidth=3, zorder=4)
    label = fig.text(0.02, 0.985, "", va="top", fontsize=10)
    arrow = [None]
    records = []

    if top_view:
        plan = fig.add_axes([0.5 + 0.12 / views, 0.09, 0.85 / views, 0.84])
        xs = [r["ball_x_m"] for r in rows] + [r["hand_x_m"] for r in rows]
        ys = [r["ball_y_m"] for r in rows] + [r["hand_y_m"] for r in rows]
        if setpoint is not None:
            xs.append(setpoint[0])
            ys.append(setpoint[1])
        pad = radius + 0.03
        ylo, yhi = min(ys) - pad, max(max(ys), min(r["hand_y_m"] for r in rows) + length) + pad
        xc = 0.5 * (min(xs) + max(xs))
        xhalf = max(0.5 * (max(xs) - min(xs)) + pad, 0.5 * (yhi - ylo) * 5.0 / 6.0)
        plan.set_xlim(xc - xhalf, xc + xhalf)
        plan.set_ylim(ylo, yhi)
        plan.set_aspect("equal", adjustable="datalim")
        plan.set_xlabel("position across the finger x [m]")
        plan.set_ylabel("position along the finger y [m]")
        plan.set_title("top view", fontsize=10)
        width = finger_width or 0.0
        strip = Rectangle((rows[0]["hand_x_m"] - width / 2, rows[0]["hand_y_m"]), width, length,
                          facecolor="lightsteelblue", edgecolor="tab:blue", zorder=2,
                          visible=width > 0)
        plan.add_patch(strip)
        axis_line, = plan.plot([], [], "-", color="tab:blue", linewidth=2 if width else 4,
                               zorder=2)
        plan_hand, = plan.plot([], [], "s", color="0.2", markersize=9, zorder=4)
        plan_ball = Circle((rows[0]["ball_x_m"], rows[0]["ball_y_m"]), radius, facecolor="none",
                           edgecolor="tab:orange", linewidth=2, zorder=3)
        plan.add_patch(plan_ball)
        centre, = plan.plot([], [], "o", color="tab:orange", markersize=4, zorder=3)
        path, = plan.plot([], [], "-", color="tab:orange", linewidth=1, alpha=0.6, zorder=3)
        contact, = plan.plot([], [], "o", color="tab:red", markersize=5, zorder=5)
        if setpoint is not None:
            plan.plot([setpoint[0]], [setpoint[1]], "+", color="black", markersize=14,
                      markeredgewidth=2, zorder=6, label="set-point")
            plan.legend(loc="upper right", fontsize=8)
        history = []

    def draw(i):
        row = sample_at(rows, times[i])
        ball.center = (row["ball_y_m"], row["ball_z_m"])
        ys_, zs = finger_shape(row, length)
        finger.set_data(ys_, zs)
        hand.set_data([ys_[0]], [zs[0]])
        if arrow[0] is not None:
            arrow[0].remove()
            arrow[0] = None
        fy, fz = row["finger_force_y_N"], row["finger_force_z_N"]
        force = math.sqrt(row["finger_force_x_N"] ** 2 + fy ** 2 + fz ** 2)
        if force > 1e-9:  # the force on the ball, from the contact point
            arrow[0] = side.add_patch(FancyArrow(row["ball_y_m"], row["ball_z_m"] + radius,
                                                 fy * FORCE_SCALE, fz * FORCE_SCALE,
                                                 width=0.006, color="tab:red", zorder=5))
        label.set_text("t = %.3f s   %s   F = %.0f N" % (row["time_s"], row["mode"], force))
        artists = [ball, finger, hand, label]
        if top_view:
            hx, hy = row["hand_x_m"], row["hand_y_m"]
            strip.set_xy((hx - width / 2, hy))
            axis_line.set_data([hx, hx], [hy, hy + length])
            plan_hand.set_data([hx], [hy])
            plan_ball.center = (row["ball_x_m"], row["ball_y_m"])
            centre.set_data([row["ball_x_m"]], [row["ball_y_m"]])
            history.append((row["ball_x_m"], row["ball_y_m"]))
            path.set_data([p[0] for p in history], [p[1] for p in history])
            a = row["arc_length_m"]
            on = "finger" in row["mode"].split("+")  # the contact point, while there is one
            contact.set_data([hx] if on else [], [hy + a] if on else [])
            artists += [plan_ball, centre, path, contact, plan_hand, axis_line, strip]
        fig.canvas.draw()
        record = {"frame": i, "t": times[i], "sample_time": row["time_s"],
                  "mode": row["mode"], "ball_x_m": row["ball_x_m"], "ball_y_m": row["ball_y_m"],
                  "ball_z_m": row["ball_z_m"],
                  "ball_px": pixel(side, fig, row["ball_y_m"], row["ball_z_m"]),
                  "ball_radius_px": float(side.transData.transform((0, radius))[1]
                                          - side.transData.transform((0, 0))[1]),
                  "tip_deflection_m": max(row["deflection_m"], 0.0)}
        if top_view:
            record["ball_top_px"] = pixel(plan, fig, row["ball_x_m"], row["ball_y_m"])
            record["ball_top_radius_px"] = float(plan.transData.transform((radius, 0))[0]
                                                 - plan.transData.transform((0, 0))[0])
        records.append(record)
        return artists

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    fps = max(5, min(25, round(frames / max(t1 - t0, 1e-9) / 4)))
    anim.save(out, writer=writer_for(out, fps), dpi=FRAME_DPI)
    plt.close(fig)
    # FuncAnimation may call draw once more for its first frame: keep the last of each index.
    by_frame = {}
    for r in records:
        by_frame[r["frame"]] = r
    views_drawn = ["side", "top"] if top_view else ["side"]
    return [by_frame[i] for i in sorted(by_frame)], radius, fps, views_drawn


class MissingTool(Exception):
    pass


def point(text):
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError("expected X,Y in metres, got %r" % text)
    return x, y


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--frames", type=int, default=90)
    parser.add_argument("--finger-width", type=float, default=None)
    parser.add_argument("--finger-length", type=float, default=None)
    parser.add_argument("--setpoint", type=point, default=None)
    parser.add_argument("input")
    args = parser.parse_args()
    path = args.input
    if os.path.isdir(path):
        path = os.path.join(path, "trajectory.csv")
    frames = max(50, args.frames)
    try:
        rows = read_trajectory(path)
        records, radius, fps, views = animate(rows, args.out, frames, args.finger_width,
                                              args.finger_length, args.setpoint)
    except BadInput as e:
        sys.stderr.write("dribble animate: %s\n" % e)
        return EXIT_BAD_INPUT
    except MissingTool as e:
        sys.stderr.write("dribble animate: %s: %s\n" % (args.out, e))
        return EXIT_FAILED
    except Exception as e:
        sys.stderr.write("dribble animate: %s: %s\n" % (args.out, e))
        return EXIT_FAILED
    meta = {"source": path, "animation": args.out, "frames": len(records), "fps": fps,
            "format": "mp4" if args.out.lower().endswith(".mp4") else "gif", "views": views,
            "setpoint_m": list(args.setpoint) if args.setpoint else None,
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
