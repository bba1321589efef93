#!/usr/bin/env python3
"""Figures of dribble's result files, as PNG and SVG (`dribble plot`, docs/plots.md).

Usage: dribble_plot.py RESULT_OR_DIR --out DIR

RESULT_OR_DIR is one result file (a JSON or CSV that `dribble` wrote) or a
folder; a folder is searched for results itself and in its immediate
subfolders. Every figure is written as DIR/NAME.png and DIR/NAME.svg, the
list of figures as DIR/plots.json (what `dribble report` captions them with),
and each file written is printed as "wrote PATH".

Exit codes: 0 written, 1 a figure failed, 2 bad input (nothing to plot, a
malformed result file: the message names the path), 3 matplotlib or numpy
missing (the C++ command turns this into the Debian package to install).
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys
import tempfile

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3

try:
    import matplotlib

    matplotlib.use("Agg")  # no display: files only
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Patch, Rectangle
    import numpy as np
except ImportError as error:  # the C++ side names the package to install
    sys.stderr.write("dribble plot: %s\n" % error)
    sys.exit(EXIT_NO_MATPLOTLIB)

# Same input, same SVG bytes: fixed element ids, no date in the metadata.
matplotlib.rcParams["svg.hashsalt"] = "dribble"
# Text is shown verbatim: a study named "finger $\\alpha$ v2" is not mathtext.
matplotlib.rcParams["text.parse_math"] = False
matplotlib.rcParams["figure.dpi"] = 100
matplotlib.rcParams["axes.grid"] = True
matplotlib.rcParams["grid.alpha"] = 0.3
# Nearly constant metrics (a periodic run, a flat sweep) would otherwise get
# an offset axis that makes 1e-5 wiggles look like the whole signal.
matplotlib.rcParams["axes.formatter.useoffset"] = False
# No layout engine: matplotlib's constrained layout measures every tick
# label by laying the figure out once more before each format is drawn, and
# that was 30-40 % of the main job's plotting time. fixed_layout() below
# sets the margins from the label texts instead (bench/plot_bench.py).
matplotlib.rcParams["figure.constrained_layout.use"] = False
# Text as <text> elements in the SVG, not as glyph paths: a third of the
# time of drawing the main job's figures went into glyph outlines.
matplotlib.rcParams["svg.fonttype"] = "none"
# Long lines are simplified to what the pixels show (matplotlib's own
# path simplification, on by default, made a little coarser).
matplotlib.rcParams["path.simplify_threshold"] = 0.5

HAND_CONTACT_COLOR = "tab:orange"
FLOOR_CONTACT_COLOR = "tab:blue"
STABLE_COLOR = "tab:green"

# Files with a fixed meaning; any other *.json is looked at for a poincare result.
KNOWN_JSON = {"summary.json", "sweep_summary.json", "optimization_result.json",
              "pareto.json", "finger.json", "plots.json"}


class BadInput(Exception):
    """A result file that cannot be read; the message starts with its path."""


# ---------------------------------------------------------------- reading

def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise BadInput("%s: cannot read (%s)" % (path, e.strerror))
    except json.JSONDecodeError as e:
        raise BadInput("%s: not JSON (%s)" % (path, e))


def read_csv(path):
    """Columns by header name: numpy float arrays where every cell is a
    number, lists of strings otherwise."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise BadInput("%s: cannot read (%s)" % (path, e.strerror))
    if not rows:
        raise BadInput("%s: empty file, expected a header line" % path)
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if r]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise BadInput("%s:%d: expected %d fields as in the header, got %d"
                           % (path, number, len(header), len(row)))
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        try:
            columns[name] = np.array([float(c) for c in cells])
        except ValueError:
            columns[name] = cells
    return columns


def numeric(columns, name):
    """The column as floats, or None when it is absent or not numeric."""
    value = columns.get(name)
    return value if isinstance(value, np.ndarray) else None


def steady_limits(ax, values, axis="y"):
    """Shows values that differ by less than 1 % as the flat line they are
    (a periodic run, a collapsed front), instead of zooming into their last
    digits with unreadable tick labels."""
    finite = [float(v) for v in values if v is not None and math.isfinite(v)]
    if not finite:
        return
    lo, hi = min(finite), max(finite)
    middle = 0.5 * (lo + hi)
    if hi - lo <= 0.01 * abs(middle):
        half = 0.05 * abs(middle) or 1.0
        (ax.set_ylim if axis == "y" else ax.set_xlim)(middle - half, middle + half)


# A time series longer than this many points per axis is cut down before it
# is drawn: a 9 in axis at 120 dpi is about 1000 pixel columns wide.
PIXEL_COLUMNS = 1000


def decimated(t, y, columns=PIXEL_COLUMNS):
    """(t, y) cut down to what `columns` pixel columns show: in each column
    the first and last sample and the smallest and largest, in time order,
    so every peak and every step survives (a contact force's crest is a
    maximum of its column). Short series and series with gaps (NaN: drawn
    as markers) are returned as they are."""
    n = len(t)
    if n <= 4 * columns or not np.all(np.isfinite(y)):
        return t, y
    edges = np.linspace(t[0], t[-1], columns + 1)
    column = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, columns - 1)
    starts = np.flatnonzero(np.r_[True, column[1:] != column[:-1]])
    ends = np.r_[starts[1:], n]
    keep = np.zeros(n, dtype=bool)
    keep[starts] = True
    keep[ends - 1] = True
    for a, b in zip(starts, ends):
        keep[a + np.argmin(y[a:b])] = True
        keep[a + np.argmax(y[a:b])] = True
    return t[keep], y[keep]


def varies(values):
    return values is not None and len(values) > 0 and np.ptp(values) > 1e-12


# ---------------------------------------------------------------- units

# Metric name -> (label, unit shown, factor from SI to the unit shown).
METRICS = {
    "contact_time_hand": ("hand contact time", "ms", 1e3),
    "contact_time_floor": ("floor contact time", "ms", 1e3),
    "peak_power": ("peak hand power", "W", 1.0),
    "min_power": ("minimum hand power", "W", 1.0),
    "energy_per_cycle": ("energy injected per cycle", "J", 1.0),
    "peak_finger_energy": ("peak finger energy", "J", 1.0),
    "peak_hand_force": ("peak finger force", "N", 1.0),
    "peak_floor_force": ("peak floor force", "N", 1.0),
    "apex_height": ("apex height", "m", 1.0),
    "peak_deflection": ("peak deflection", "mm", 1e3),
    "deflection_ratio": ("deflection ratio d/a", "1", 1.0),
    "max_stress": ("max. clamp stress", "MPa", 1e-6),
    "stress_safety_factor": ("stress safety factor", "1", 1.0),
    "spectral_radius": ("spectral radius", "1", 1.0),
    "finger_mass": ("finger mass", "g", 1e3),
    "first_natural_frequency": ("first natural frequency", "Hz", 1.0),
    "stiffness_at_contact": ("stiffness at the contact", "N/m", 1.0),
    "clamp_moment": ("clamp moment", "N m", 1.0),
}


def metric_label(name):
    label, unit, _ = METRICS.get(name, (name, "SI", 1.0))
    return "%s [%s]" % (label, unit)


def metric_scale(name):
    return METRICS.get(name, (name, "SI", 1.0))[2]


# Sweepable parameter (path without "model.") -> unit (README, Sweepable parameters).
PARAMETER_UNITS = {
    "gravity": "m/s²", "lost_radius": "m", "ball.mass": "kg", "ball.radius": "m",
    "ball.inertia": "kg m²", "floor.stiffness": "N/m", "floor.damping": "N s/m²",
    "floor.exponent": "1", "friction.sigma0": "1/m", "friction.sigma1": "s/m",
    "friction.sigma2": "s/m", "friction.mu_c": "1", "friction.mu_s": "1",
    "friction.v_s": "m/s", "youngs_modulus": "Pa", "material.density": "kg/m³",
    "material.yield_strength": "Pa", "finger.width": "m", "finger.thickness": "m",
    "finger.length": "m", "finger.contact_position": "m", "finger.damping": "N s/m²",
    "finger.ball_stiffness": "N/m", "mount[0]": "m", "mount[1]": "m",
    "trajectory.center": "m", "trajectory.amplitude": "m", "trajectory.period": "s",
    "trajectory.phase": "rad", "impedance.mass": "kg", "impedance.stiffness": "N/m",
    "impedance.damping": "N s/m",
}


def parameter_label(path):
    short = path[len("model."):] if path.startswith("model.") else path
    unit = "SI"
    for suffix, u in PARAMETER_UNITS.items():
        if short == suffix or short.endswith("." + suffix):
            unit = u
            break
    return "%s [%s]" % (short, unit)


# ---------------------------------------------------------------- output

# A figure's title shows at most this many characters of a study name (the
# full name is kept in plots.json): a 5000-character name cannot fit a figure.
MAX_TITLE_NAME = 80


def shown_name(study):
    return study if len(study) <= MAX_TITLE_NAME else study[:MAX_TITLE_NAME - 1] + "\u2026"


class Figures:
    """Saves each figure as PNG and SVG and remembers it for plots.json.

    The files are drawn into a staging folder beside the output folder and
    moved into it only when every figure was drawn (commit), each by an
    atomic rename, plots.json last: a failed run leaves the output folder as
    it was (not created, or with the earlier figures), never half-written."""

    def __init__(self, out_dir, source_root):
        self.out_dir = out_dir
        self.source_root = source_root  # "source" entries are relative to it
        self.entries = []
        parent = os.path.dirname(os.path.abspath(out_dir))
        os.makedirs(parent, exist_ok=True)
        self.stage_dir = tempfile.mkdtemp(prefix=".%s.staging-" % os.path.basename(
            os.path.abspath(out_dir)), dir=parent)
        self.written = []

    def save(self, fig, name, title, study, source, data=None):
        """`data`: what the figure shows, in numbers (SI units unless the key
        says otherwise), kept in plots.json for the tests and the report."""
        fig.suptitle("%s: %s" % (shown_name(study), title))
        # Every axis label drawn, for the check that each names a quantity
        # and its unit ("finger force F_h [N]", never a bare "[N]").
        self.labels = [label for ax in fig.get_axes() if ax.get_visible() and ax.axison
                       for label in (ax.get_xlabel(), ax.get_ylabel()) if label]
        self.labels += [ax.get_ylabel() for ax in fig.get_axes() if ax.get_label() == "<colorbar>"
                        and ax.get_ylabel() and ax.get_ylabel() not in self.labels]
        files = []
        fixed_layout(fig)
        for ext in ("png", "svg"):
            filename = "%s.%s" % (name, ext)
            metadata = {"Date": None} if ext == "svg" else {"Software": None}
            # zlib level 1: a slightly larger PNG, a sixth of the encoding time.
            extra = {"pil_kwargs": {"compress_level": 1}} if ext == "png" else {}
            fig.savefig(os.path.join(self.stage_dir, filename), dpi=120, metadata=metadata,
                        **extra)
            files.append(filename)
        plt.close(fig)
        self.written += files
        entry = {"name": name, "title": title, "study": study,
                 "source": source, "png": files[0], "svg": files[1],
                 "axis_labels": self.labels}
        if data is not None:
            entry["data"] = data
        self.entries.append(entry)

    def commit(self):
        """Writes plots.json and moves every file into the output folder."""
        with open(os.path.join(self.stage_dir, "plots.json"), "w", encoding="utf-8") as f:
            json.dump({"figures": plain(self.entries)}, f, indent=2, allow_nan=False)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.makedirs(self.out_dir, exist_ok=True)
        for filename in self.written + ["plots.json"]:
            os.replace(os.path.join(self.stage_dir, filename),
                       os.path.join(self.out_dir, filename))
            print("wrote %s" % os.path.join(self.out_dir, filename))
        self.discard()

    def discard(self):
        shutil.rmtree(self.stage_dir, ignore_errors=True)


# ---------------------------------------------------------------- layout

POINT = 1.0 / 72.0  # inch
# DejaVu Sans, matplotlib's default font: digits and most lower-case letters
# are 0.55-0.64 em wide; 0.62 em per character bounds a tick label or a
# name from above without measuring it.
CHAR_EM = 0.62
PAD = 6 * POINT  # tick length and label pads, together


def _size(fontsize):
    return matplotlib.font_manager.FontProperties(size=fontsize).get_size_in_points()


def _tick_texts(axis):
    """The major tick labels the axis will show, without drawing it."""
    if not axis.get_visible():
        return []
    locs = [v for v in axis.get_majorticklocs()
            if min(axis.get_view_interval()) - 1e-12 <= v <= max(axis.get_view_interval()) + 1e-12]
    try:
        return [t for t in axis.get_major_formatter().format_ticks(locs) if t]
    except Exception:  # a formatter that needs a drawn axis: assume 8 characters
        return ["0" * 8]


def _labels_on(axis, side):
    kw = axis._major_tick_kw  # what tick_params set (label1On: left/bottom)
    return kw.get("label1On" if side == 1 else "label2On", side == 1)


def _needs(ax):
    """Inches of text beside the axes box: left, right, bottom, top."""
    tick_size = _size(matplotlib.rcParams["ytick.labelsize"])
    label_size = _size(matplotlib.rcParams["axes.labelsize"])
    need = {"left": 0.0, "right": 0.0, "bottom": 0.0, "top": 0.0}
    if not ax.axison:
        title = ax.get_title("left") or ax.get_title() or ax.get_title("right")
        need["top"] = (1.6 * _size(matplotlib.rcParams["axes.titlesize"]) * POINT) if title else 0
        return need
    width = max([len(t) for t in _tick_texts(ax.yaxis)] + [0]) * CHAR_EM * tick_size * POINT
    height = 1.4 * tick_size * POINT
    side = "right" if ax.yaxis.get_label_position() == "right" else "left"
    y_ticks = _labels_on(ax.yaxis, 1) or _labels_on(ax.yaxis, 2)
    need[side] = (PAD + width if y_ticks else 0) + (
        1.5 * label_size * POINT if ax.get_ylabel() else 0) + 2 * POINT
    x_ticks = _labels_on(ax.xaxis, 1) and bool(_tick_texts(ax.xaxis))
    need["bottom"] = (PAD + height if x_ticks else 0) + (
        1.5 * label_size * POINT if ax.get_xlabel() else 0) + 2 * POINT
    if any(ax.get_title(loc) for loc in ("left", "center", "right")):
        need["top"] = 1.8 * _size(matplotlib.rcParams["axes.titlesize"]) * POINT
    legend = ax.get_legend()
    if legend is not None and legend.get_bbox_to_anchor().y0 >= ax.bbox.y1 - 1:
        rows = math.ceil(len(legend.get_texts()) / max(1, legend._ncols))
        need["top"] += rows * 1.8 * _size(legend.get_texts()[0].get_fontsize()) * POINT
    return need


def fixed_layout(fig):
    """Margins and gaps between panels from what each axes shows beside it
    (tick label widths from their characters, label and title heights from
    the font sizes), in one pass and without drawing: what matplotlib's
    constrained layout finds by measuring, within a few points."""
    axes = [ax for ax in fig.get_axes() if ax.get_visible()]
    specs = [(ax, ax.get_subplotspec()) for ax in axes]
    specs = [(ax, s) for ax, s in specs if s is not None]
    if not specs:
        return
    gridspec = specs[0][1].get_topmost_subplotspec().get_gridspec()
    rows, cols = gridspec.get_geometry()
    w, h = fig.get_size_inches()
    margin = {"left": 0.1, "right": 0.1, "bottom": 0.1, "top": 0.1}
    gap_h, gap_w = 0.15, 0.15
    for ax, spec in specs:
        top_spec = spec.get_topmost_subplotspec()
        need = _needs(ax)
        r0, r1 = top_spec.rowspan.start, top_spec.rowspan.stop
        c0, c1 = top_spec.colspan.start, top_spec.colspan.stop
        colorbar = ax.get_label() == "<colorbar>"
        if c0 == 0 and not colorbar:
            margin["left"] = max(margin["left"], need["left"] + 0.08)
        else:
            gap_w = max(gap_w, need["left"] + 0.1)
        if c1 == cols:
            margin["right"] = max(margin["right"], need["right"] + 0.08)
        else:
            gap_w = max(gap_w, need["right"] + 0.1)
        if r1 == rows:
            margin["bottom"] = max(margin["bottom"], need["bottom"] + 0.06)
        else:
            gap_h = max(gap_h, need["bottom"] + 0.1)
        if r0 == 0:
            margin["top"] = max(margin["top"], need["top"] + 0.06)
        else:
            gap_h = max(gap_h, need["top"] + 0.1)
    if fig._suptitle is not None and fig._suptitle.get_text():
        margin["top"] += 1.7 * _size(fig._suptitle.get_fontsize()) * POINT
    inner_w = max(w - margin["left"] - margin["right"], 0.2 * w)
    inner_h = max(h - margin["top"] - margin["bottom"], 0.2 * h)
    panel_w = max((inner_w - (cols - 1) * gap_w) / cols, 0.1)
    panel_h = max((inner_h - (rows - 1) * gap_h) / rows, 0.1)
    fig.subplots_adjust(left=margin["left"] / w, right=1 - margin["right"] / w,
                        bottom=margin["bottom"] / h, top=1 - margin["top"] / h,
                        wspace=gap_w / panel_w, hspace=gap_h / panel_h)


def plain(value):
    """JSON-safe: numpy scalars and arrays as Python numbers and lists, a
    NaN or infinity as null (strict JSON readers refuse NaN)."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [plain(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def plain_log_ticks(ax, axis="y"):
    """Log-axis tick labels as plain numbers ("10", "0.1"): matplotlib's
    default ones are mathtext ("$\\mathdefault{10^{1}}$"), which is off
    here (text.parse_math) and would be shown as that source text."""
    formatter = matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v)
    target = ax.yaxis if axis == "y" else ax.xaxis
    target.set_major_formatter(formatter)
    target.set_minor_formatter(matplotlib.ticker.NullFormatter())


def equal_span(first, second):
    """Gives two y axes the same span (each centred on its own data): one
    millimetre is as tall on both, so a 6 mm hand motion is not drawn as
    large as a 30 mm ball offset. Returns the common span."""
    lo1, hi1 = first.get_ylim()
    lo2, hi2 = second.get_ylim()
    span = max(hi1 - lo1, hi2 - lo2)
    for ax, lo, hi in ((first, lo1, hi1), (second, lo2, hi2)):
        middle = 0.5 * (lo + hi)
        ax.set_ylim(middle - span / 2, middle + span / 2)
    return span


def note(message):
    sys.stderr.write("dribble plot: %s\n" % message)


# ---------------------------------------------------------------- contact phases

def mode_intervals(times, modes, contact):
    """[t0, t1] intervals whose mode includes `contact` ("finger" or "floor").
    A sample's mode holds until the next sample: the recorder writes the mode
    after the event at an event row, so the edges are the event times."""
    intervals = []
    start = None
    for i, mode in enumerate(modes):
        inside = contact in mode.split("+")
        if inside and start is None:
            start = times[i]
        elif not inside and start is not None:
            intervals.append((start, times[i]))
            start = None
    if start is not None:
        intervals.append((start, times[-1]))
    return intervals


def flag_intervals(times, flags):
    return mode_intervals(times, ["on" if f > 0.5 else "off" for f in flags], "on")


def shade(ax, intervals, color, alpha=0.18):
    for t0, t1 in intervals:
        ax.axvspan(t0, t1, color=color, alpha=alpha, linewidth=0)


def contact_legend_handles(has_hand, has_floor):
    handles = []
    if has_hand:
        handles.append(Patch(color=HAND_CONTACT_COLOR, alpha=0.3, label="hand contact"))
    if has_floor:
        handles.append(Patch(color=FLOOR_CONTACT_COLOR, alpha=0.3, label="floor contact"))
    return handles


def legend_with(ax, extra):
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + extra, loc="best", fontsize="small")


# ---------------------------------------------------------------- simulate

def simulation_study(directory):
    path = os.path.join(directory, "summary.json")
    if os.path.isfile(path):
        summary = read_json(path)
        return summary, summary.get("study") or "unnamed study"
    return {}, "study of %s" % os.path.basename(os.path.abspath(directory))


def plot_trajectory(directory, prefix, figures):
    path = os.path.join(directory, "trajectory.csv")
    _, study = simulation_study(directory)
    data = read_csv(path)
    t = numeric(data, "time_s")
    if t is None:
        raise BadInput("%s: no numeric time_s column" % path)
    if len(t) < 2:
        note("%s: fewer than two samples, nothing to plot" % path)
        return
    modes = data.get("mode") if isinstance(data.get("mode"), list) else ["flight"] * len(t)
    hand = mode_intervals(t, modes, "finger")
    floor = mode_intervals(t, modes, "floor")
    phases = contact_legend_handles(bool(hand), bool(floor))
    source = os.path.relpath(path, figures.source_root)

    # Positions (the seed's Figs. 11-12): heights, and the lateral axes that move.
    lateral = [axis for axis in ("x", "y")
               if varies(numeric(data, "ball_%s_m" % axis))
               or varies(numeric(data, "hand_%s_m" % axis))]
    fig, axes = plt.subplots(1 + len(lateral), 1, sharex=True,
                             figsize=(9, 3.2 + 2.4 * len(lateral)), squeeze=False)
    rows = ["z"] + lateral
    spans = {}  # lateral axis -> [ball axis span, hand axis span] [m]
    for ax, axis in zip(axes[:, 0], rows):
        ball = numeric(data, "ball_%s_m" % axis)
        hand_pos = numeric(data, "hand_%s_m" % axis)
        if ball is not None:
            ax.plot(*decimated(t, ball), color="tab:red", label="ball centre %s" % axis)
        shade(ax, hand, HAND_CONTACT_COLOR)
        shade(ax, floor, FLOOR_CONTACT_COLOR)
        if axis == "z":
            if hand_pos is not None:
                ax.plot(*decimated(t, hand_pos), color="black", label="hand frame origin z")
            ax.set_ylabel("height z [m]")
            legend_with(ax, phases)
            continue
        # Sideways the hand origin sits at the clamp, a finger length away
        # from the ball: on one scale the ball's millimetres would vanish.
        ax.set_ylabel("ball centre %s [m]" % axis, color="tab:red")
        steady_limits(ax, ball if ball is not None else [])
        if hand_pos is not None:
            twin = ax.twinx()
            twin.plot(*decimated(t, hand_pos), color="black", label="hand frame origin %s" % axis)
            twin.set_ylabel("hand origin %s [m], same scale" % axis)
            twin.grid(False)
            steady_limits(twin, hand_pos)
            equal_span(ax, twin)
            spans[axis] = [float(np.diff(ax.get_ylim())[0]), float(np.diff(twin.get_ylim())[0])]
    axes[-1, 0].set_xlabel("time t [s]")
    figures.save(fig, prefix + "trajectory_positions",
                 "ball and hand positions, contact phases shaded", study, source,
                 data={"twin_axis_spans_m": spans})

    # Contact forces: normal forces, then the finger force's world components.
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.4))
    for name, label, color in (("floor_normal_force_N", "floor normal force", FLOOR_CONTACT_COLOR),
                               ("finger_normal_force_N", "finger normal force",
                                HAND_CONTACT_COLOR)):
        values = numeric(data, name)
        if values is not None:
            top.plot(*decimated(t, values), color=color, label=label)
    for axis in ("x", "y"):
        values = numeric(data, "floor_tangential_%s_N" % axis)
        if varies(values):
            top.plot(*decimated(t, values), linestyle="--", label="floor friction %s" % axis)
    shade(top, hand, HAND_CONTACT_COLOR, 0.1)
    shade(top, floor, FLOOR_CONTACT_COLOR, 0.1)
    top.set_ylabel("normal force F_n [N]")
    legend_with(top, phases)
    plotted = 0
    for axis, color in (("x", "tab:purple"), ("y", "tab:brown"), ("z", "tab:orange")):
        values = numeric(data, "finger_force_%s_N" % axis)
        if varies(values):
            bottom.plot(*decimated(t, values), color=color,
                        label="finger force on ball, %s" % axis)
            plotted += 1
    if plotted == 0:
        bottom.text(0.5, 0.5, "no finger force in this run", transform=bottom.transAxes,
                    ha="center")
    else:
        bottom.legend(loc="best", fontsize="small")
    shade(bottom, hand, HAND_CONTACT_COLOR, 0.1)
    bottom.set_ylabel("finger force on the ball F_h [N]")
    bottom.set_xlabel("time t [s]")
    figures.save(fig, prefix + "trajectory_forces", "contact forces", study, source)
    plot_contact_zoom(directory, prefix, figures, data, t, modes, hand, study, source)


# The zoom's window reaches this fraction of the contact time beyond each
# edge, so both the rise from zero and the release are seen.
ZOOM_MARGIN = 0.15


def whole_contacts(intervals, times):
    """The hand contacts that begin and end inside the run (a contact cut by
    the run's start or end is not whole)."""
    return [(a, b) for a, b in intervals if a > times[0] and b < times[-1]]


def plot_contact_zoom(directory, prefix, figures, data, t, modes, hand, study, source):
    """The paper's Fig. 11 at the scale of one contact: finger and floor
    normal force, hand power and finger deflection over the window of the
    last whole hand contact, against time in ms from its start."""
    contacts = whole_contacts(hand, t)
    force = numeric(data, "finger_normal_force_N")
    if not contacts or force is None:
        return
    t0, t1 = contacts[-1]
    duration = t1 - t0
    lo, hi = t0 - ZOOM_MARGIN * duration, t1 + ZOOM_MARGIN * duration
    inside = (t >= lo) & (t <= hi)
    ms = (t[inside] - t0) * 1e3
    summary, _ = simulation_study(directory)
    cycle = next((c for c in summary.get("cycles") or []
                  if c.get("t_start", -math.inf) <= t0 < c.get("t_end", math.inf)), {})
    panels = [("force", [("finger_normal_force_N", "finger force F_h", HAND_CONTACT_COLOR, 1.0),
                         ("floor_normal_force_N", "floor force F_f", FLOOR_CONTACT_COLOR, 1.0)],
               "normal force F [N]"),
              ("power", [("hand_power_W", "hand power P_h", "tab:green", 1.0)],
               "hand power P_h [W]"),
              ("deflection", [("deflection_m", "finger deflection w(a)", "tab:purple", 1e3)],
               "finger deflection w(a) [mm] (< 0: gap)")]
    panels = [(key, [c for c in cols if numeric(data, c[0]) is not None], label)
              for key, cols, label in panels]
    panels = [p for p in panels if p[1]]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 2.3 * len(panels) + 1),
                             squeeze=False)
    shown = {"contact_start_s": t0, "contact_end_s": t1, "window_s": [lo, hi],
             "cycle": cycle.get("cycle"), "samples": int(np.count_nonzero(inside))}
    for ax, (key, columns, label) in zip(axes[:, 0], panels):
        for column, name, color, scale in columns:
            values = numeric(data, column)[inside] * scale
            ax.plot(ms, values, color=color, marker=".", markersize=3, label=name)
            shown["sampled_max_" + column] = float(np.max(values)) / scale
        ax.axvspan(0.0, duration * 1e3, color=HAND_CONTACT_COLOR, alpha=0.12, linewidth=0)
        ax.set_ylabel(label)
        ax.legend(loc="upper right", fontsize="small")
    # The summary's peaks come from the integrator's steps, not the output
    # samples: drawn as lines so a coarse sampling does not hide the peak.
    peaks = [("peak_hand_force", 0, 1.0), ("peak_power", 1, 1.0), ("peak_deflection", 2, 1e3)]
    for name, row, scale in peaks:
        if name in cycle and row < len(panels):
            axes[row, 0].axhline(cycle[name] * scale, color="black", linestyle=":", linewidth=1,
                                 label="%s (summary) %.4g" % (name, cycle[name] * scale))
            axes[row, 0].legend(loc="upper right", fontsize="small")
            shown[name] = cycle[name]
    axes[-1, 0].set_xlabel("time from the contact's start t − t_c [ms]")
    figures.save(fig, prefix + "trajectory_contact_zoom",
                 "one hand contact (%.4g ms, from t = %.4g s)" % (duration * 1e3, t0), study,
                 source, data=shown)


# A panel with two metrics is labelled with what they have in common.
PANEL_QUANTITY = {"contact_time_hand": "contact time", "peak_hand_force": "peak force"}


def plot_cycle_metrics(directory, prefix, figures):
    summary, study = simulation_study(directory)
    cycles = summary.get("cycles") or []
    if len(cycles) < 3:
        return  # a trend needs a few cycles; one or two are read off the summary
    index = [c.get("cycle", i) for i, c in enumerate(cycles)]
    panels = [("contact_time_hand", "contact_time_floor"), ("peak_hand_force", "peak_floor_force"),
              ("peak_power",), ("energy_per_cycle",), ("apex_height",), ("max_stress",)]
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
    for ax, names in zip(axes.flat, panels):
        shown = []
        for name in names:
            values = [c.get(name) for c in cycles]
            values = [math.nan if v is None else v * metric_scale(name) for v in values]
            ax.plot(index, values, marker="o", label=METRICS[name][0])
            shown += [v for v in values if math.isfinite(v)]
        steady_limits(ax, shown)
        ax.set_ylabel(metric_label(names[0]) if len(names) == 1
                      else "%s [%s]" % (PANEL_QUANTITY.get(names[0], names[0]),
                                        METRICS[names[0]][1]))
        if len(names) > 1:
            ax.legend(fontsize="small")
    for ax in axes[-1]:
        ax.set_xlabel("cycle k [1]")
    figures.save(fig, prefix + "cycle_metrics", "metrics per cycle", study,
                 os.path.relpath(os.path.join(directory, "summary.json"), figures.source_root))


def plot_controller(directory, prefix, figures):
    path = os.path.join(directory, "controller.csv")
    _, study = simulation_study(directory)
    data = read_csv(path)
    t = numeric(data, "time_s")
    if t is None or len(t) < 2:
        note("%s: no time_s column or fewer than two samples, nothing to plot" % path)
        return
    contact = numeric(data, "in_contact")  # 0 flight, 1 contact, 2 contact located (eq. 18)
    phases = flag_intervals(t, contact) if contact is not None else []
    handles = contact_legend_handles(bool(phases), False)
    source = os.path.relpath(path, figures.source_root)

    # The force filters start from rest at t = 0 and ring (about -210 N in
    # the 6-DoF study) before the first contact; the true force is zero
    # then. The force axes are scaled on the samples from the first contact
    # on, so the start-up does not set the scale (it runs off the axis).
    first_contact = (float(t[np.argmax(contact > 0.5)])
                     if contact is not None and np.any(contact > 0.5) else float(t[0]))

    def panel_figure(series, name, title, ylabel_of, exclude_startup=False):
        """One row per axis that has any of its columns; skipped if none has."""
        rows = [(axis, [(label, style, numeric(data, column % axis))
                        for label, style, column in series])
                for axis in ("x", "y", "z")]
        rows = [(axis, [s for s in lines if s[2] is not None]) for axis, lines in rows]
        rows = [(axis, lines) for axis, lines in rows if lines]
        if not rows:
            return
        # An axis the model does not move along (x in 3 DoF) is a flat line:
        # leave it out when another axis has something to show.
        moving = [(axis, lines) for axis, lines in rows if any(varies(v) for _, _, v in lines)]
        rows = moving or rows
        fig, axes = plt.subplots(len(rows), 1, sharex=True, figsize=(9, 2.6 * len(rows) + 1),
                                 squeeze=False)
        shown = {"axes": [axis for axis, _ in rows], "located_samples": {}, "ylim": {},
                 "autoscale_from_s": first_contact if exclude_startup else float(t[0]),
                 "min_before_autoscale": {}}
        late = t >= first_contact if exclude_startup else np.ones_like(t, dtype=bool)
        for ax, (axis, lines) in zip(axes[:, 0], rows):
            scaled = []
            for label, style, values in lines:
                style = dict(style)
                if style.pop("located_only", False) and contact is not None:
                    # The located position is held between locations: show
                    # only the samples where eq. (18) located it (in_contact 2).
                    values = np.where(contact > 1.5, values, np.nan)
                    shown["located_samples"][axis] = int(np.count_nonzero(np.isfinite(values)))
                ax.plot(*decimated(t, values), label=label, **style)
                finite = values[late & np.isfinite(values)]
                if finite.size:
                    scaled.append((float(finite.min()), float(finite.max())))
                early = values[~late & np.isfinite(values)]
                if early.size:
                    shown["min_before_autoscale"][axis] = min(
                        shown["min_before_autoscale"].get(axis, math.inf), float(early.min()))
            if exclude_startup and scaled:
                lo = min(a for a, _ in scaled)
                hi = max(b for _, b in scaled)
                pad = 0.05 * (hi - lo) or 1.0
                ax.set_ylim(lo - pad, hi + pad)
            shade(ax, phases, HAND_CONTACT_COLOR)
            ax.set_ylabel(ylabel_of(axis))
            shown["ylim"][axis] = list(ax.get_ylim())
            legend_with(ax, handles)
        if exclude_startup and first_contact > t[0]:
            axes[0, 0].text(0.01, 0.97, "scaled from the first contact (t ≥ %.3g s): the "
                            "filter start-up before it runs off the axis" % first_contact,
                            transform=axes[0, 0].transAxes, va="top", fontsize="small")
        axes[-1, 0].set_xlabel("time t [s]")
        figures.save(fig, prefix + name, title, study, source, data=shown)

    # The seed's Fig. 13/15 pair: what the observer believes against the truth.
    panel_figure([("true", {"color": "black"}, "true_ball_%s_m"),
                  ("located from the wrench (eq. 18)",
                   {"color": "tab:green", "marker": "o", "linestyle": "none", "markersize": 3.5,
                    "markeredgecolor": "darkgreen", "zorder": 4, "located_only": True},
                   "meas_ball_%s_m"),
                  ("estimated", {"color": "tab:red", "linestyle": "--"}, "est_ball_%s_m"),
                  ("estimated, filtered (PT3)", {"color": "tab:blue", "linestyle": ":"},
                   "est_filtered_ball_%s_m")],
                 "controller_ball_estimate", "estimated and true ball position",
                 lambda axis: "ball position %s [m]" % axis)
    panel_figure([("true contact force", {"color": "black"}, "true_force_%s_N"),
                  ("measured", {"color": "tab:gray", "alpha": 0.7, "linewidth": 0.8},
                   "meas_force_%s_N"),
                  ("filtered", {"color": "tab:blue"}, "filt_force_%s_N"),
                  ("filtered, inertia compensated", {"color": "tab:green", "linestyle": "--"},
                   "comp_force_%s_N")],
                 "controller_forces", "true, measured and filtered forces (hand frame)",
                 lambda axis: "hand-frame force F_%s [N]" % axis, exclude_startup=True)
    commands = [(c, unit) for c, unit in (("cmd_hand_x_m", "m"), ("cmd_hand_y_m", "m"),
                                          ("cmd_phi_rad", "rad"), ("cmd_beta_rad", "rad"),
                                          ("cmd_gamma_rad", "rad"))
                if numeric(data, c) is not None]
    if commands:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(9, 5.5))
        for column, unit in commands:
            ax = axes[0] if unit == "m" else axes[1]
            ax.plot(*decimated(t, numeric(data, column)),
                    label=column[len("cmd_"):column.rfind("_")])
        for ax, unit in zip(axes, ("m", "rad")):
            ax.set_ylabel(("hand position command [%s]" if unit == "m"
                           else "hand angle command [%s]") % unit)
            shade(ax, phases, HAND_CONTACT_COLOR)
            if ax.lines:
                legend_with(ax, handles)
        axes[-1].set_xlabel("time t [s]")
        figures.save(fig, prefix + "controller_commands", "hand position and angle commands",
                     study, source)


def plot_closed_loop_errors(directory, prefix, figures):
    """Per cycle of the closed loop (summary.json's closed_loop.cycles): the
    lateral error at the cycle's start and the observer's estimation error,
    on a log scale (the paper's Fig. 12 convergence)."""
    summary, study = simulation_study(directory)
    cycles = (summary.get("closed_loop") or {}).get("cycles") or []
    if len(cycles) < 2:
        return
    k = [c.get("cycle", i) for i, c in enumerate(cycles)]
    series = [("lateral_error_start", "lateral error at the cycle's start", "o", "-"),
              ("max_estimate_error", "observer error, largest in the cycle", "s", "--"),
              ("estimate_error_end", "observer error at the cycle's end", "^", ":"),
              ("max_filtered_error_late", "filtered estimate error, late in the cycle", "v",
               "-.")]
    fig, ax = plt.subplots(figsize=(8, 5))
    shown = {"cycle": k}
    for key, label, marker, style in series:
        values = np.array([c.get(key, math.nan) if c.get(key) is not None else math.nan
                           for c in cycles], dtype=float) * 1e3
        if not np.any(np.isfinite(values) & (values > 0)):
            continue
        ax.semilogy(k, np.where(values > 0, values, np.nan), marker=marker, linestyle=style,
                    label=label)
        shown[key + "_mm"] = list(values)
    ax.set_xlabel("cycle k [1]")
    ax.set_ylabel("position error |e| [mm] (log scale)")
    plain_log_ticks(ax)
    ax.set_xticks(k)
    ax.legend(fontsize="small")
    figures.save(fig, prefix + "closed_loop_errors",
                 "closed loop: lateral and observer error per cycle", study,
                 os.path.relpath(os.path.join(directory, "summary.json"), figures.source_root),
                 data=shown)


def plot_simulation(directory, prefix, figures):
    if os.path.isfile(os.path.join(directory, "trajectory.csv")):
        plot_trajectory(directory, prefix, figures)
        plot_cycle_metrics(directory, prefix, figures)
    if os.path.isfile(os.path.join(directory, "controller.csv")):
        plot_controller(directory, prefix, figures)
    if os.path.isfile(os.path.join(directory, "summary.json")):
        plot_closed_loop_errors(directory, prefix, figures)


# ---------------------------------------------------------------- poincare

def is_poincare(result):
    return isinstance(result, dict) and all(k in result for k in ("status", "coordinates",
                                                                  "fixed_point"))


def envelope_constant(errors, ratio):
    """C of the line C ratio^k that bounds the errors from above and touches
    one: a complex pair rotates the error, so only its envelope decays at
    the spectral radius."""
    return max(e / ratio ** k for k, e in enumerate(errors) if e > 0)


def plot_poincare(path, prefix, figures):
    result = read_json(path)
    study = result.get("study") or "unnamed study"
    stem = os.path.splitext(os.path.basename(path))[0]
    source = os.path.relpath(path, figures.source_root)
    multipliers = result.get("multipliers")
    if not multipliers:
        note("%s: status %s, no multipliers to plot" % (path, result.get("status")))
        return
    rho = result.get("spectral_radius")
    verdict = "stable" if result.get("stable") else "UNSTABLE"
    neutral = [complex(*n["multiplier"]) for n in result.get("neutral", [])]
    values = [complex(re, im) for re, im in multipliers]
    is_neutral = [any(abs(m - n) < 1e-9 for n in neutral) for m in values]

    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    phi = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(np.cos(phi), np.sin(phi), color="gray", linewidth=1, label="unit circle")
    if rho:
        ax.plot(rho * np.cos(phi), rho * np.sin(phi), color="tab:blue", linewidth=0.8,
                linestyle=":", label="spectral radius %.4g" % rho)
    counted = [m for m, n in zip(values, is_neutral) if not n]
    if counted:
        ax.scatter([m.real for m in counted], [m.imag for m in counted], color="tab:red",
                   zorder=3, label="multipliers")
    free = [m for m, n in zip(values, is_neutral) if n]
    if free:
        ax.scatter([m.real for m in free], [m.imag for m in free], marker="s",
                   facecolors="none", edgecolors="black", zorder=3,
                   label="neutral (symmetry), not counted")
    reach = max([1.0] + [abs(m) for m in values]) * 1.15
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.axhline(0, color="black", linewidth=0.5)
    ax.axvline(0, color="black", linewidth=0.5)
    ax.set_xlabel("Re μ [1]")
    ax.set_ylabel("Im μ [1]")
    ax.legend(loc="upper right", fontsize="small")
    figures.save(fig, prefix + stem + "_multipliers",
                 "Floquet multipliers (%s, spectral radius %.4g)" % (verdict, rho or math.nan),
                 study, source)

    evolution = result.get("error_evolution") or {}
    errors = [e for e in evolution.get("errors", []) if e is not None]
    if len(errors) < 2 or not any(e > 0 for e in errors):
        return
    k = np.arange(len(errors))
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.semilogy(k, errors, marker="o", color="black", label="error ‖x_k − x*‖")
    for key, label, style in (("predicted_ratio", "spectral radius predicts", "--"),
                              ("observed_ratio", "observed envelope", ":")):
        ratio = evolution.get(key)
        if ratio and ratio > 0:
            c = envelope_constant(errors, ratio)
            ax.semilogy(k, c * ratio ** k, linestyle=style,
                        label="%s: %.4g per period" % (label, ratio))
    status = evolution.get("status", "")
    if status and status != "completed":
        ax.text(0.02, 0.02, "error evolution: %s" % status, transform=ax.transAxes)
    ax.set_xlabel("period k [1]")
    ax.set_ylabel("deviation ‖x_k − x*‖ [SI, map coordinates]")
    plain_log_ticks(ax)
    ax.legend(fontsize="small")
    figures.save(fig, prefix + stem + "_error_evolution",
                 "error evolution against the spectral radius", study, source)


# ---------------------------------------------------------------- sweep

def log_spaced(values):
    v = np.unique(values)
    if len(v) < 3 or np.any(v <= 0):
        return False
    return np.allclose(np.diff(np.log(v)), np.log(v[1] / v[0]), rtol=1e-6) and not np.allclose(
        np.diff(v), v[1] - v[0], rtol=1e-6)


def mark_stability(ax, summary, converged_values):
    for interval in summary.get("stable_intervals", []):
        a, b = interval["from"], interval["to"]
        if a == b:
            ax.axvline(a, color=STABLE_COLOR, alpha=0.4, linewidth=4)
        else:
            ax.axvspan(min(a, b), max(a, b), color=STABLE_COLOR, alpha=0.15, linewidth=0)
    for b in summary.get("bifurcations", []):
        ax.axvline(b["value"], color="tab:purple", linestyle="--", linewidth=1)
    if len(converged_values) and log_spaced(converged_values):
        ax.set_xscale("log")
        plain_log_ticks(ax, "x")


def plot_sweep(directory, prefix, figures):
    csv_path = os.path.join(directory, "sweep.csv")
    summary_path = os.path.join(directory, "sweep_summary.json")
    if not os.path.isfile(csv_path):
        note("%s: no sweep.csv beside it, nothing to plot" % summary_path)
        return
    summary = read_json(summary_path) if os.path.isfile(summary_path) else {}
    study = summary.get("study") or "unnamed study"
    data = read_csv(csv_path)
    header = list(data.keys())
    if "status" not in data or "spectral_radius" not in data:
        raise BadInput("%s: expected status and spectral_radius columns" % csv_path)
    axes_names = header[:header.index("status")]
    if len(axes_names) not in (1, 2):
        raise BadInput("%s: expected one or two parameter columns before status" % csv_path)
    for name in axes_names:
        if numeric(data, name) is None:
            raise BadInput("%s: parameter column %s is not numeric" % (csv_path, name))
    ok = np.array([s == "converged" for s in data["status"]])
    rho = np.where(ok, numeric(data, "spectral_radius"), np.nan)
    source = os.path.relpath(csv_path, figures.source_root)
    if len(axes_names) == 2:
        plot_stability_map(data, axes_names, ok, rho, summary, study, prefix, figures, source)
        return

    p = numeric(data, axes_names[0])
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.plot(p[ok], rho[ok], marker="o", color="black", label="spectral radius")
    for k in (0, 1):
        re = numeric(data, "multiplier%d_re" % k)
        im = numeric(data, "multiplier%d_im" % k)
        if re is not None and im is not None and np.any(ok):
            ax.plot(p[ok], np.hypot(re, im)[ok], linestyle=":", linewidth=1,
                    label="|multiplier %d|" % k)
    if np.any(~ok):
        ax.scatter(p[~ok], np.zeros(np.count_nonzero(~ok)), marker="x", color="tab:red",
                   label="no period-1 orbit")
    ax.axhline(1.0, color="tab:red", linewidth=1, label="ρ = 1")
    mark_stability(ax, summary, p[ok])
    for b in summary.get("bifurcations", []):
        ax.annotate(b["kind"], (b["value"], 1.0), xytext=(4, 8), textcoords="offset points",
                    rotation=90, fontsize="small", color="tab:purple")
    handles = [Patch(color=STABLE_COLOR, alpha=0.3, label="stable")]
    if summary.get("bifurcations"):
        handles.append(plt.Line2D([], [], color="tab:purple", linestyle="--",
                                  label="bifurcation"))
    legend_with(ax, handles)
    ax.set_xlabel(parameter_label(axes_names[0]))
    ax.set_ylabel("spectral radius ρ [1]")
    figures.save(fig, prefix + "sweep_spectral_radius",
                 "stability over %s" % axes_names[0], study, source)

    names = ["contact_time_hand", "contact_time_floor", "peak_power", "energy_per_cycle",
             "apex_height", "max_stress"]
    names = [n for n in names if numeric(data, n) is not None]
    if not names or not np.any(ok):
        return
    cols = 3
    rows = (len(names) + cols - 1) // cols
    fig, axs = plt.subplots(rows, cols, figsize=(12, 3.6 * rows), sharex=True, squeeze=False)
    for ax, name in zip(axs.flat, names):
        values = numeric(data, name)[ok] * metric_scale(name)
        ax.plot(p[ok], values, marker="o")
        steady_limits(ax, values)
        mark_stability(ax, summary, p[ok])
        ax.set_ylabel(metric_label(name))
    for ax in list(axs.flat)[len(names):]:
        ax.set_visible(False)
    for ax in axs[-1]:
        ax.set_xlabel(parameter_label(axes_names[0]))
    figures.save(fig, prefix + "sweep_metrics", "orbit metrics over %s" % axes_names[0],
                 study, source)


def plot_stability_map(data, names, ok, rho, summary, study, prefix, figures, source):
    p1, p2 = numeric(data, names[0]), numeric(data, names[1])
    u1, u2 = np.unique(p1), np.unique(p2)
    grid = np.full((len(u2), len(u1)), np.nan)
    for a, b, r in zip(p1, p2, rho):
        grid[np.searchsorted(u2, b), np.searchsorted(u1, a)] = r
    fig, ax = plt.subplots(figsize=(8, 6))
    finite = grid[np.isfinite(grid)]
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        if lo < 1.0 < hi:
            norm = matplotlib.colors.TwoSlopeNorm(vmin=lo, vcenter=1.0, vmax=hi)
        else:
            norm = matplotlib.colors.Normalize(vmin=lo, vmax=hi if hi > lo else lo + 1e-9)
        ax.grid(False)  # a grid over a colour map only hides cells
        cmap = plt.get_cmap("RdYlGn_r").copy()
        cmap.set_bad("lightgray")
        mesh = ax.pcolormesh(u1, u2, np.ma.masked_invalid(grid), shading="nearest",
                             cmap=cmap, norm=norm)
        fig.colorbar(mesh, ax=ax, label="spectral radius ρ [1]")
        if len(u1) > 1 and len(u2) > 1 and lo < 1.0 < hi:
            ax.contour(u1, u2, grid, levels=[1.0], colors="black", linewidths=1.5)
    stable = ok & (rho < 1.0)
    ax.scatter(p1[stable], p2[stable], marker="o", s=12, color="black", label="stable")
    ax.scatter(p1[ok & ~stable], p2[ok & ~stable], marker="^", s=14, color="black",
               label="unstable")
    if np.any(~ok):
        ax.scatter(p1[~ok], p2[~ok], marker="x", color="tab:red", label="no period-1 orbit")
    located = [b for b in summary.get("bifurcations", []) if "second" in b]
    if located:
        ax.scatter([b["value"] for b in located], [b["second"] for b in located], marker="*",
                   s=80, color="tab:purple", label="bifurcation (bisected)")
    if log_spaced(p1):
        ax.set_xscale("log")
        plain_log_ticks(ax, "x")
    if log_spaced(p2):
        ax.set_yscale("log")
        plain_log_ticks(ax, "y")
    ax.plot([], [], color="black", label="ρ = 1")
    ax.legend(fontsize="small", loc="best")
    ax.set_xlabel(parameter_label(names[0]))
    ax.set_ylabel(parameter_label(names[1]))
    figures.save(fig, prefix + "sweep_stability_map",
                 "stability map over %s and %s" % (names[0], names[1]), study, source)


# ---------------------------------------------------------------- optimize

def is_optimization(result):
    return isinstance(result, dict) and "design" in result and "constraints" in result


def constraint_margin(c):
    """Distance to the bound relative to it, positive on the allowed side:
    value / bound alone reads the wrong way for a lower bound."""
    value, bound = c["value"], c["bound"]
    scale = abs(bound) if bound else 1.0
    text = c.get("constraint", "")
    return (value - bound) / scale if ">=" in text else (bound - value) / scale


def plot_constraints(path, prefix, figures):
    result = read_json(path)
    study = result.get("study") or "unnamed study"
    constraints = [c for c in result.get("constraints", [])
                   if c.get("value") is not None and c.get("bound") is not None]
    if not constraints:
        return
    fig, ax = plt.subplots(figsize=(9, 1.6 + 0.6 * len(constraints)))
    margins = [constraint_margin(c) for c in constraints]
    colors = ["tab:red" if not c.get("satisfied", True) else
              HAND_CONTACT_COLOR if c.get("active") else STABLE_COLOR for c in constraints]
    y = np.arange(len(constraints))
    ax.barh(y, margins, color=colors)
    # An active constraint has a bar of zero length: the dot still shows it.
    ax.scatter(margins, y, color=colors, edgecolors="black", zorder=3)
    ax.axvline(0.0, color="black", linewidth=1)
    ax.set_yticks(y, ["%s (value %.4g)" % (c.get("constraint", c.get("metric", "")), c["value"])
                      for c in constraints])
    ax.invert_yaxis()
    ax.set_xlabel("margin to the bound, (allowed side) / |bound| [1]")
    ax.legend(handles=[Patch(color=STABLE_COLOR, label="ok"),
                       Patch(color=HAND_CONTACT_COLOR, label="active"),
                       Patch(color="tab:red", label="violated")],
              loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize="small")
    figures.save(fig, prefix + "optimization_constraints",
                 "constraints at the optimum (%s, %s)" % (result.get("material", "?"),
                                                          result.get("termination", "?")),
                 study, os.path.relpath(path, figures.source_root))


def plot_pareto(directory, prefix, figures):
    json_path = os.path.join(directory, "pareto.json")
    csv_path = os.path.join(directory, "pareto.csv")
    front = read_json(json_path) if os.path.isfile(json_path) else {}
    study = front.get("study") or "unnamed study"
    points = front.get("pareto", [])
    table = read_csv(csv_path) if os.path.isfile(csv_path) else {}
    design = set(points[0].get("design", {})) if points else set()
    if table:
        # pareto.csv keeps the study's metric order (the JSON's keys are
        # sorted): design columns, then the metrics, then "dominated".
        metrics = [n for n in table if n != "dominated" and n not in design
                   and (design or n in METRICS)]
    else:
        metrics = list(points[0]["metrics"].keys()) if points else []
    if len(metrics) < 2:
        note("%s: fewer than two Pareto metrics, nothing to plot" % directory)
        return
    x_name, y_name = metrics[0], metrics[1]
    fig, ax = plt.subplots(figsize=(8, 6))
    dominated = numeric(table, "dominated")
    if dominated is not None and numeric(table, x_name) is not None:
        d = dominated > 0.5
        if np.any(d):
            ax.scatter(numeric(table, x_name)[d] * metric_scale(x_name),
                       numeric(table, y_name)[d] * metric_scale(y_name), color="lightgray",
                       edgecolors="gray", label="dominated")
    if not points and dominated is not None:
        # pareto.csv alone: its non-dominated rows are the front.
        keep = dominated < 0.5
        points = [{"metrics": {m: float(numeric(table, m)[i]) for m in metrics}}
                  for i in np.flatnonzero(keep)]
    xs = np.array([pt["metrics"][x_name] for pt in points]) * metric_scale(x_name)
    ys = np.array([pt["metrics"][y_name] for pt in points]) * metric_scale(y_name)
    every_x, every_y = list(xs), list(ys)
    if dominated is not None and numeric(table, x_name) is not None:
        every_x += list(numeric(table, x_name) * metric_scale(x_name))
        every_y += list(numeric(table, y_name) * metric_scale(y_name))
    steady_limits(ax, every_x, "x")
    steady_limits(ax, every_y, "y")
    if len(metrics) > 2:
        zs = np.array([pt["metrics"][metrics[2]] for pt in points]) * metric_scale(metrics[2])
        sc = ax.scatter(xs, ys, c=zs, cmap="viridis", zorder=3, label="non-dominated")
        fig.colorbar(sc, ax=ax, label=metric_label(metrics[2]))
    else:
        order = np.argsort(xs)
        ax.plot(xs[order], ys[order], marker="o", color="tab:blue", zorder=3,
                label="non-dominated")
    if len(points) == 1:
        ax.text(0.02, 0.02, "the front collapses to one design", transform=ax.transAxes)
    optimum_path = os.path.join(directory, "optimization_result.json")
    if os.path.isfile(optimum_path):
        optimum = read_json(optimum_path).get("metrics", {})
        if x_name in optimum and y_name in optimum:
            ax.scatter([optimum[x_name] * metric_scale(x_name)],
                       [optimum[y_name] * metric_scale(y_name)], marker="*", s=160,
                       color="tab:red", zorder=4, label="optimize result")
    ax.set_xlabel(metric_label(x_name))
    ax.set_ylabel(metric_label(y_name))
    ax.legend(fontsize="small")
    figures.save(fig, prefix + "pareto_front", "Pareto front, %s against %s" % (y_name, x_name),
                 study, os.path.relpath(json_path if front else csv_path, figures.source_root))


def cantilever_centreline(x, force, contact, ei):
    """Euler-Bernoulli cantilever under a point load at `contact`: cubic up
    to the load, straight beyond it (docs/model.md, finger)."""
    inside = force * x ** 2 * (3 * contact - x) / (6 * ei)
    tip = force * contact ** 2 * (2 * contact) / (6 * ei)
    slope = force * contact ** 2 / (2 * ei)
    return np.where(x <= contact, inside, tip + slope * (x - contact))


def finger_constraint_lines(ax, part):
    """The study's constraints at the part (finger.json), one line each
    under the views: ok in black, a violated one in red."""
    constraints = [c for c in part.get("constraints") or [] if isinstance(c, dict)]
    for i, c in enumerate(constraints):
        ok = bool(c.get("satisfied"))
        value = c.get("value")
        text = "%s  %s  (value %s)" % ("ok      " if ok else "VIOLATED", c.get("constraint", "?"),
                                        "%.5g" % value if isinstance(value, (int, float))
                                        else "none")
        ax.text(0.0, 1.0 - (i + 1) / (len(constraints) + 0.5), text, transform=ax.transAxes,
                fontsize="small",
                family="monospace", color="black" if ok else "tab:red",
                fontweight="normal" if ok else "bold")
    return len(constraints)


def plot_finger(path, prefix, figures):
    part_file = read_json(path)
    study = part_file.get("study") or "unnamed study"
    part = part_file.get("chosen")
    if part is None and part_file.get("status") == "no_stock_part":
        note("%s: no stock part meets every constraint, no part to draw" % path)
        return
    if not isinstance(part, dict):
        raise BadInput("%s: no 'chosen' part" % path)
    try:
        b, h = part["width"] * 1e3, part["thickness"] * 1e3
        length, clamp = part["free_length"] * 1e3, part.get("clamp_length", 0.0) * 1e3
        a = part["contact_position"] * 1e3
    except (KeyError, TypeError) as e:
        raise BadInput("%s: part without %s" % (path, e))
    listed = len([c for c in part.get("constraints") or [] if isinstance(c, dict)])
    # A third, empty panel below the views holds the constraint lines.
    fig, axes = plt.subplots(3 if listed else 2, 1, figsize=(10, 7.5 + 0.3 * listed),
                             gridspec_kw={"height_ratios": [1.3, 1] + ([0.12 * listed]
                                                                       if listed else [])})
    top, side = axes[0], axes[1]
    side.sharex(top)
    # Top view: the strip across its width, the clamp hatched, the contact point.
    top.add_patch(Rectangle((-clamp, -b / 2), clamp, b, facecolor="lightgray",
                            edgecolor="black", hatch="//", label="clamp"))
    top.add_patch(Rectangle((0, -b / 2), length, b, facecolor="lightsteelblue",
                            edgecolor="black", label="free strip"))
    top.plot([a], [0], marker="o", color="tab:red", label="contact point a = %.4g mm" % a)
    top.annotate("", (0, b / 2 + 0.12 * b), (length, b / 2 + 0.12 * b),
                 arrowprops={"arrowstyle": "<->"})
    top.text(length / 2, b / 2 + 0.16 * b, "L = %.4g mm" % length, ha="center")
    top.annotate("", (length + 0.04 * length, -b / 2), (length + 0.04 * length, b / 2),
                 arrowprops={"arrowstyle": "<->"})
    top.text(length + 0.06 * length, 0, "b = %.4g mm" % b, va="center")
    top.set_ylim(-b, b)
    # Room on the right for the width's dimension text.
    top.set_xlim(-1.1 * clamp, 1.25 * length)
    top.set_aspect("equal", adjustable="datalim")
    top.set_ylabel("across the strip y [mm]")
    top.set_title("top view", fontsize="medium")
    top.legend(loc="lower left", fontsize="small")

    # Side view at true scale, with the deflected centreline at the peak force.
    side.add_patch(Rectangle((-clamp, h / 2), clamp, 2.5 * h + 2, facecolor="lightgray",
                             edgecolor="black", hatch="//"))
    side.add_patch(Rectangle((-clamp, -h / 2 - 2.5 * h - 2), clamp, 2.5 * h + 2,
                             facecolor="lightgray", edgecolor="black", hatch="//"))
    side.add_patch(Rectangle((-clamp, -h / 2), clamp + length, h, facecolor="lightsteelblue",
                             edgecolor="black", label="strip, h = %.4g mm" % h))
    force = part.get("peak_force", 0.0)
    ei = part.get("youngs_modulus", 0.0) * part.get("area_moment", 0.0)
    if force > 0 and ei > 0:
        x = np.linspace(0.0, length, 200)
        w = cantilever_centreline(x * 1e-3, force, a * 1e-3, ei) * 1e3
        side.plot(x, w, linestyle="--", color="tab:red",
                  label="deflected at the peak force %.4g N" % force)
        side.annotate("", (a, w[np.searchsorted(x, a)]), (a, w[np.searchsorted(x, a)] - 15),
                      arrowprops={"arrowstyle": "->", "color": "tab:red"})
    side.plot([a], [0], marker="o", color="tab:red")
    side.set_aspect("equal", adjustable="datalim")
    side.set_xlabel("along the strip from the clamp edge x [mm]")
    side.set_ylabel("height z (deflection) [mm]")
    side.set_title("side view", fontsize="medium")
    side.legend(loc="upper left", fontsize="small")
    if listed:
        axes[2].axis("off")
        axes[2].set_title("constraints of the study at this part (its own orbit)",
                          fontsize="medium", loc="left")
        finger_constraint_lines(axes[2], part)
    title = "finger %s, %.4g × %.4g mm, a = %.4g mm" % (part.get("material", ""), b, h, a)
    figures.save(fig, prefix + "finger_views", title, study,
                 os.path.relpath(path, figures.source_root))
    plot_part_margins(part_file, path, prefix, figures, study)


def plot_part_margins(part_file, path, prefix, figures, study):
    """The study's constraints at the designed (optimum) part and at the
    stock part beside it, as margins to the bound on one shared axis: the
    rounding to a stock gauge moves every margin, and this shows by how much."""
    parts = [(key, label, color) for key, label, color in
             (("designed", "designed (optimum)", "tab:gray"),
              ("chosen", "stock part (exported)", "tab:blue"))
             if isinstance(part_file.get(key), dict) and part_file[key].get("constraints")]
    if not parts:
        return
    names = []
    for key, _, _ in parts:
        for c in part_file[key]["constraints"]:
            if c.get("constraint") not in names and c.get("bound") is not None:
                names.append(c.get("constraint"))
    if not names:
        return
    fig, ax = plt.subplots(figsize=(9, 1.8 + 0.75 * len(names)))
    height = 0.8 / len(parts)
    shown = {}
    for j, (key, label, color) in enumerate(parts):
        by_name = {c.get("constraint"): c for c in part_file[key]["constraints"]}
        margins, edges = [], []
        for name in names:
            c = by_name.get(name)
            ok = c is not None and c.get("value") is not None
            margins.append(constraint_margin(c) if ok else math.nan)
            edges.append("tab:red" if ok and not c.get("satisfied", True) else "black")
        y = np.arange(len(names)) + (j - (len(parts) - 1) / 2) * height
        ax.barh(y, np.nan_to_num(margins), height=height, color=color, edgecolor=edges,
                linewidth=[2 if e == "tab:red" else 0.5 for e in edges], label=label)
        shown[key] = {"margins": margins,
                      "satisfied": [bool(by_name.get(n, {}).get("satisfied", False))
                                    for n in names]}
    ax.axvline(0.0, color="black", linewidth=1)
    ax.set_yticks(np.arange(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlabel("margin to the bound m = (allowed side) / |bound| [1], < 0 violated")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, fontsize="small")
    shown["constraints"] = names
    figures.save(fig, prefix + "finger_constraint_margins",
                 "constraint margins, designed part against stock part", study,
                 os.path.relpath(path, figures.source_root), data=shown)


# ---------------------------------------------------------------- discovery

def results_in(directory):
    """(plot function, argument) for each result found in `directory`."""
    found = []
    names = set(os.listdir(directory))
    if "trajectory.csv" in names or "controller.csv" in names:
        found.append((plot_simulation, directory))
    if "sweep.csv" in names:
        found.append((plot_sweep, directory))
    if "optimization_result.json" in names:
        found.append((plot_constraints, os.path.join(directory, "optimization_result.json")))
    if "pareto.json" in names or "pareto.csv" in names:
        found.append((plot_pareto, directory))
    if "finger.json" in names:
        found.append((plot_finger, os.path.join(directory, "finger.json")))
    for name in sorted(names):
        path = os.path.join(directory, name)
        if name.endswith(".json") and name not in KNOWN_JSON and os.path.isfile(path):
            try:
                with open(path, encoding="utf-8") as f:
                    content = json.load(f)
            except (OSError, ValueError):
                continue  # not ours: a folder may hold other JSON files
            if is_poincare(content):
                found.append((plot_poincare, path))
    return found


def results_of_file(path):
    name = os.path.basename(path)
    directory = os.path.dirname(path) or "."
    if name in ("trajectory.csv", "events.csv", "summary.json", "controller.csv"):
        return [(plot_simulation, directory)]
    if name in ("sweep.csv", "sweep_summary.json"):
        return [(plot_sweep, directory)]
    if name in ("pareto.json", "pareto.csv"):
        return [(plot_pareto, directory)]
    if name.endswith(".json"):
        content = read_json(path)
        if is_optimization(content):
            # An optimize output comes with its Pareto front and export, if any.
            found = [(plot_constraints, path)]
            if any(os.path.isfile(os.path.join(directory, n)) for n in ("pareto.json",
                                                                         "pareto.csv")):
                found.append((plot_pareto, directory))
            if os.path.isfile(os.path.join(directory, "finger.json")):
                found.append((plot_finger, os.path.join(directory, "finger.json")))
            return found
        if isinstance(content, dict) and "chosen" in content:
            return [(plot_finger, path)]
        if is_poincare(content):
            return [(plot_poincare, path)]
    raise BadInput("%s: not a dribble result (expected a simulate, poincare --json, sweep, "
                   "optimize or export output)" % path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", help="result file or folder")
    parser.add_argument("--out", required=True, help="folder for the figures")
    args = parser.parse_args()
    source = os.path.normpath(args.input)
    out_dir = os.path.normpath(args.out)
    figures = None
    try:
        if os.path.isdir(source):
            jobs = [(fn, arg, "") for fn, arg in results_in(source)]
            for name in sorted(os.listdir(source)):
                sub = os.path.join(source, name)
                if (os.path.isdir(sub) and os.path.abspath(sub) != os.path.abspath(out_dir)
                        and name != "plots" and not name.startswith(".")):
                    jobs += [(fn, arg, name + "_") for fn, arg in results_in(sub)]
            root = source
        elif os.path.isfile(source):
            jobs = [(fn, arg, "") for fn, arg in results_of_file(source)]
            root = os.path.dirname(source) or "."
        else:
            raise BadInput("%s: no such file or folder" % source)
        if not jobs:
            raise BadInput("%s: no dribble result found (expected trajectory.csv, "
                           "controller.csv, sweep.csv, a poincare --json output, "
                           "optimization_result.json, pareto.json or finger.json, "
                           "there or one folder down)" % source)
        figures = Figures(out_dir, root)
        for fn, arg, prefix in jobs:
            fn(arg, prefix, figures)
        if not figures.entries:
            raise BadInput("%s: the results found hold nothing to plot" % source)
        figures.commit()
    except BadInput as e:
        sys.stderr.write("dribble plot: %s\n" % e)
        return EXIT_BAD_INPUT
    except Exception as e:  # a figure failed: report it, exit 1 as any computation
        import traceback
        traceback.print_exc()
        sys.stderr.write("dribble plot: failed: %s\n" % e)
        return EXIT_FAILED
    finally:
        if figures is not None:
            figures.discard()
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
