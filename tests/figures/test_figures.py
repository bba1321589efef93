"""The figures of issue 17 item 2 and the self-contained report of item 4,
produced from the shipped studies by the built executable and checked on
the numbers each figure drew (the `data` that cli/plot/dribble_plot.py
keeps per figure in plots/plots.json) against the result files.

Run by CTest (tests/CMakeLists.txt: figures_pytest) with DRIBBLE_EXE and
DRIBBLE_SOURCE_DIR set."""
import base64
import csv
import json
import math
import os
import re
import subprocess
import time

import pytest

EXE = os.environ.get("DRIBBLE_EXE", "dribble")
SOURCE = os.environ.get("DRIBBLE_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
# Summary numbers are printed with %.17g by the C++ side and read back by
# Python's json: they round-trip exactly, so "the same number" is equality
# to a few ulps (the plot multiplies by 1e3 for mm and back).
ROUND_TRIP = 1e-12


def run(*args, env=None):
    done = subprocess.run(args, capture_output=True, text=True, env=env)
    assert done.returncode == 0, "%s failed:\n%s\n%s" % (args, done.stdout, done.stderr)
    return done


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def figures_of(plots):
    return {f["name"]: f for f in load(os.path.join(plots, "plots.json"))["figures"]}


@pytest.fixture(scope="module")
def main_job(tmp_path_factory):
    """The main job (scripts/run_default.sh) on the default study, with this
    build's executable; then `dribble plot` once more, timed."""
    out = str(tmp_path_factory.mktemp("main_job") / "default")
    env = dict(os.environ, DRIBBLE=EXE, OUT_DIR=out)
    run("bash", os.path.join(SOURCE, "scripts", "run_default.sh"), env=env)
    start = time.monotonic()
    run(EXE, "plot", out, "--out", os.path.join(out, "plots"))
    seconds = time.monotonic() - start
    print("\nmain job: dribble plot drew %d figures in %.2f s"
          % (len(figures_of(os.path.join(out, "plots"))), seconds))
    return out


CLOSED_LOOP_STUDY = os.path.join(SOURCE, "studies", "paper_6dof_closed_loop.json")


@pytest.fixture(scope="module")
def closed_loop(tmp_path_factory):
    """The shipped 6-DoF closed-loop study, 5 cycles and its periodic orbit,
    animated, plotted and reported."""
    out = str(tmp_path_factory.mktemp("closed_loop"))
    sim = os.path.join(out, "simulation")
    run(EXE, "simulate", CLOSED_LOOP_STUDY, "--cycles", "5", "--out", sim)
    orbit = run(EXE, "poincare", CLOSED_LOOP_STUDY, "--json")
    with open(os.path.join(out, "poincare_closed_loop.json"), "w", encoding="utf-8") as f:
        f.write(orbit.stdout)
    run(EXE, "animate", sim, "--frames", "50", "--study", CLOSED_LOOP_STUDY)
    run(EXE, "plot", out)
    run(EXE, "report", out)
    return out


def last_whole_finger_contact(trajectory):
    """[t0, t1] of the last hand contact that starts and ends inside the run,
    from the mode column (the recorder writes a row at each event)."""
    t = [float(r["time_s"]) for r in trajectory]
    inside = ["finger" in r["mode"].split("+") for r in trajectory]
    contacts, start = [], None
    for i, on in enumerate(inside):
        if on and start is None:
            start = t[i]
        elif not on and start is not None:
            contacts.append((start, t[i]))
            start = None
    contacts = [(a, b) for a, b in contacts if a > t[0] and b < t[-1]]
    assert contacts, "no whole hand contact in the run"
    return contacts[-1]


@pytest.mark.parametrize("run_name", ["simulation_optimum", "simulation_baseline"])
def test_contact_zoom_holds_one_whole_contact_and_the_summarys_peak(main_job, run_name):
    figure = figures_of(os.path.join(main_job, "plots"))[run_name + "_trajectory_contact_zoom"]
    data = figure["data"]
    trajectory = rows(os.path.join(main_job, run_name, "trajectory.csv"))
    t0, t1 = last_whole_finger_contact(trajectory)
    assert data["contact_start_s"] == t0 and data["contact_end_s"] == t1
    lo, hi = data["window_s"]
    assert lo < t0 and t1 < hi, "the window must hold the whole contact"
    # One contact only: the window is shorter than the flight between contacts.
    assert hi - lo < 2 * (t1 - t0)
    summary = load(os.path.join(main_job, run_name, "summary.json"))
    cycle = next(c for c in summary["cycles"] if c["t_start"] <= t0 < c["t_end"])
    assert data["cycle"] == cycle["cycle"]
    assert data["peak_hand_force"] == cycle["peak_hand_force"]
    assert data["peak_power"] == cycle["peak_power"]
    # The drawn samples peak at most at the summary's peak (taken over the
    # integrator's steps) and below it by no more than the sampling of a
    # half-sine pulse F sin(pi t / T_c) allows: a sample at most dt/2 from
    # the crest reads 1 - cos(pi dt / (2 T_c)) low.
    window = [r for r in trajectory if lo <= float(r["time_s"]) <= hi]
    times = [float(r["time_s"]) for r in window]
    dt = max(b - a for a, b in zip(times, times[1:]))
    bound = 1.0 - math.cos(math.pi * dt / (2.0 * (t1 - t0)))
    sampled = data["sampled_max_finger_normal_force_N"]
    assert sampled == max(float(r["finger_normal_force_N"]) for r in window)
    assert sampled <= cycle["peak_hand_force"] * (1 + ROUND_TRIP)
    assert sampled >= cycle["peak_hand_force"] * (1.0 - bound), (sampled, bound)
    assert any(label.endswith("[ms]") for label in figure["axis_labels"])


def test_six_dof_twin_axes_have_equal_scales(closed_loop):
    spans = figures_of(os.path.join(closed_loop, "plots"))[
        "simulation_trajectory_positions"]["data"]["twin_axis_spans_m"]
    assert set(spans) == {"x", "y"}, "the 6-DoF ball moves along x and y"
    for axis, (ball, hand) in spans.items():
        assert ball > 0 and abs(ball - hand) <= ROUND_TRIP * ball, (axis, ball, hand)


def test_forces_autoscale_leaves_out_the_filter_start_up(closed_loop):
    data = figures_of(os.path.join(closed_loop, "plots"))["simulation_controller_forces"]["data"]
    controller = rows(os.path.join(closed_loop, "simulation", "controller.csv"))
    first_contact = next(float(r["time_s"]) for r in controller if float(r["in_contact"]) > 0.5)
    assert data["autoscale_from_s"] == first_contact
    # The start-up transient (issue 17: about -210 N) lies below the scale ...
    assert data["min_before_autoscale"]["z"] < data["ylim"]["z"][0]
    # ... while every true contact force after it is on the axis.
    for axis in data["axes"]:
        late = [float(r["true_force_%s_N" % axis]) for r in controller
                if float(r["time_s"]) >= first_contact]
        lo, hi = data["ylim"][axis]
        assert lo <= min(late) and max(late) <= hi, axis


def test_estimate_figure_shows_every_wrench_located_sample(closed_loop):
    data = figures_of(os.path.join(closed_loop, "plots"))[
        "simulation_controller_ball_estimate"]["data"]
    controller = rows(os.path.join(closed_loop, "simulation", "controller.csv"))
    located = sum(1 for r in controller if float(r["in_contact"]) > 1.5)
    assert located > 0
    for axis in data["axes"]:
        assert data["located_samples"][axis] == located, axis


def test_closed_loop_errors_are_the_summarys_per_cycle_errors(closed_loop):
    figure = figures_of(os.path.join(closed_loop, "plots"))["simulation_closed_loop_errors"]
    cycles = load(os.path.join(closed_loop, "simulation", "summary.json"))["closed_loop"]["cycles"]
    data = figure["data"]
    assert data["cycle"] == [c["cycle"] for c in cycles]
    for key in ("lateral_error_start", "max_estimate_error", "estimate_error_end"):
        for drawn, c in zip(data[key + "_mm"], cycles):
            assert drawn == pytest.approx(c[key] * 1e3, rel=ROUND_TRIP)
    assert "log scale" in figure["axis_labels"][-1]
    # The controller centres the ball: the lateral error shrinks.
    assert data["lateral_error_start_mm"][-1] < data["lateral_error_start_mm"][0]


def test_stock_part_margins_beside_the_designed_parts(main_job):
    data = figures_of(os.path.join(main_job, "plots"))["finger_constraint_margins"]["data"]
    part = load(os.path.join(main_job, "finger.json"))
    for key in ("designed", "chosen"):
        constraints = part[key]["constraints"]
        assert data["constraints"] == [c["constraint"] for c in constraints]
        for drawn, c in zip(data[key]["margins"], constraints):
            scale = abs(c["bound"]) or 1.0
            margin = ((c["value"] - c["bound"]) if ">=" in c["constraint"]
                      else (c["bound"] - c["value"])) / scale
            assert drawn == pytest.approx(margin, rel=ROUND_TRIP, abs=1e-15)
        assert data[key]["satisfied"] == [c["satisfied"] for c in constraints]
    # The exported part meets every constraint (that is why it was chosen).
    assert all(data["chosen"]["satisfied"])


# A quantity, then its unit in brackets: "finger force F_h [N]".
QUANTITY_AND_UNIT = re.compile(r"^[^\[\]]*[A-Za-zμρ‖][^\[\]]*\[[^\[\]]+\]")


@pytest.mark.parametrize("which", ["main_job", "closed_loop"])
def test_every_axis_label_names_a_quantity_and_a_unit(which, request):
    folder = request.getfixturevalue(which)
    figures = figures_of(os.path.join(folder, "plots"))
    assert figures
    for name, figure in figures.items():
        assert figure["axis_labels"], name
        for label in figure["axis_labels"]:
            assert QUANTITY_AND_UNIT.match(label), "%s: %r" % (name, label)
        # Mathtext is off (names are verbatim), so a mathtext tick label
        # such as matplotlib's default log ticks would show as its source.
        with open(os.path.join(folder, "plots", figure["svg"]), encoding="utf-8") as f:
            assert "mathdefault" not in f.read(), name + ": a mathtext tick label"


def image_sources(html):
    return re.findall(r'src="([^"]*)"', html)


@pytest.mark.parametrize("which", ["main_job", "closed_loop"])
def test_report_html_stands_alone_with_every_listed_figure(which, request):
    folder = request.getfixturevalue(which)
    with open(os.path.join(folder, "report.html"), encoding="utf-8") as f:
        html = f.read()
    sources = image_sources(html)
    assert sources
    for src in sources:
        assert src.startswith("data:image/"), "report.html points at a file: " + src[:80]
    figures = figures_of(os.path.join(folder, "plots"))
    for name, figure in figures.items():
        with open(os.path.join(folder, "plots", figure["png"]), "rb") as f:
            uri = "data:image/png;base64," + base64.b64encode(f.read()).decode("ascii")
        assert uri in sources, name + " is not inlined in report.html"


def test_report_has_the_comparison_and_stock_part_check(main_job):
    with open(os.path.join(main_job, "report.md"), encoding="utf-8") as f:
        md = f.read()
    assert "## Optimum and baseline" in md
    assert "### Stock part: constraint check" in md
    assert "The stock part meets all 5 constraints of the study" in md


def test_report_has_the_closed_loop_results(closed_loop):
    with open(os.path.join(closed_loop, "report.md"), encoding="utf-8") as f:
        md = f.read()
    assert "### Closed loop" in md
    cycles = load(os.path.join(closed_loop, "simulation", "summary.json"))["closed_loop"]["cycles"]
    lines = table_rows(section(md, "### Closed loop"))
    assert len(lines) == len(cycles)
    columns = [("lateral_error_start", 1e3), ("max_estimate_error", 1e3),
               ("estimate_error_end", 1e3), ("peak_normal_force", 1.0),
               ("peak_measured_normal_force", 1.0), ("peak_filtered_normal_force", 1.0)]
    for cells, c in zip(lines, cycles):
        assert int(cells[0]) == c["cycle"]
        # Shown with 4 significant digits (FormatShort(…, 4)): half a unit
        # of the 4th digit is at most 5e-4 of the value.
        for cell, (key, scale) in zip(cells[1:], columns):
            assert float(cell) == pytest.approx(c[key] * scale, rel=5e-4), key


def section(md, heading):
    """The Markdown from `heading` to the next heading."""
    start = md.index(heading + "\n")
    rest = md[start + len(heading) + 1:]
    end = re.search(r"^#{1,3} ", rest, re.M)
    return rest[:end.start()] if end else rest


def table_rows(text):
    """The cells of each table row after the header's separator line."""
    rows, body = [], False
    for line in text.splitlines():
        if line.startswith("|---"):
            body = True
        elif body and line.startswith("| "):
            rows.append([x.strip() for x in line.strip().strip("|").split("|")])
        elif body:
            body = False
    return rows


def test_report_has_the_closed_loop_multipliers_of_the_poincare_output(closed_loop):
    with open(os.path.join(closed_loop, "report.md"), encoding="utf-8") as f:
        md = f.read()
    orbit = load(os.path.join(closed_loop, "poincare_closed_loop.json"))
    assert orbit["status"] == "converged"
    text = section(md, "### Closed-loop multipliers (poincare\\_closed\\_loop.json)")
    # The CLI's rule (cli/multiplier_output.h kZeroMultiplier): below 1e-10
    # a multiplier is a restarted state's zero, counted, not listed.
    listed = sorted((m for m in orbit["multipliers"] if math.hypot(*m) >= 1e-10),
                    key=lambda m: -math.hypot(*m))
    rows = table_rows(text)
    assert len(rows) == len(listed) and len(rows) < len(orbit["multipliers"])
    for cells, (re_, im) in zip(rows, listed):
        # 6 significant digits (FormatShort(…, 6)): within 5e-6 of each value.
        assert float(cells[0]) == pytest.approx(re_, rel=5e-6, abs=1e-300)
        assert float(cells[1]) == pytest.approx(im, rel=5e-6, abs=1e-300)
        assert float(cells[2]) == pytest.approx(math.hypot(re_, im), rel=5e-6)
    assert ("%d below it" % (len(orbit["multipliers"]) - len(listed))) in text
    radius = re.search(r"spectral radius ([0-9.eE+-]+)", text)
    assert float(radius.group(1)) == pytest.approx(orbit["spectral_radius"], rel=5e-6)
    assert ("**stable**" if orbit["stable"] else "**UNSTABLE**") in text
    for n in orbit["neutral"]:
        assert "neutral: " + n["meaning"] in text.replace("\\", "")


@pytest.mark.parametrize("which,folder", [("main_job", "simulation_optimum"),
                                          ("closed_loop", "simulation")])
def test_report_html_inlines_the_animation(which, folder, request):
    root = request.getfixturevalue(which)
    with open(os.path.join(root, folder, "animation.gif"), "rb") as f:
        uri = "data:image/gif;base64," + base64.b64encode(f.read()).decode("ascii")
    with open(os.path.join(root, "report.html"), encoding="utf-8") as f:
        assert uri in image_sources(f.read()), "the animation is not inlined in report.html"
    frames = load(os.path.join(root, folder, "animation.frames.json"))
    # 3- and 6-DoF get the top view beside the side view; 1-DoF does not.
    assert frames["views"] == (["side", "top"] if which == "closed_loop" else ["side"])


CHROMIUM = next((p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser")
                 if os.access(p, os.X_OK)), None)
HEADLESS = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]

# Appended to a copy of the page: after the load event, how many images
# the browser failed to decode (not complete, or no natural width).
IMAGE_PROBE = ('<script>window.addEventListener("load",function(){var b=0,n=document.images'
               '.length;for(var i=0;i<n;i++){var m=document.images[i];if(!m.complete||'
               'm.naturalWidth===0)b++;}var d=document.createElement("pre");d.id="probe";'
               'd.textContent="images "+n+" broken "+b;document.body.appendChild(d);});</script>')


def test_report_renders_in_headless_chromium(main_job, tmp_path):
    """The mailed page alone: copied away from its folder (so no relative
    path could resolve), every image decodes and the screenshot is not blank.
    Debian's chromium comes with scripts/install_deps.sh: without it this fails."""
    assert CHROMIUM is not None, "chromium is not installed (scripts/install_deps.sh installs it)"
    with open(os.path.join(main_job, "report.html"), encoding="utf-8") as f:
        html = f.read()
    alone = tmp_path / "report.html"
    alone.write_text(html.replace("</body>", IMAGE_PROBE + "</body>"), encoding="utf-8")
    dom = subprocess.run([CHROMIUM] + HEADLESS + ["--virtual-time-budget=10000", "--dump-dom",
                                                  alone.as_uri()],
                         capture_output=True, text=True, timeout=180).stdout
    found = re.search(r"images (\d+) broken (\d+)", dom)
    assert found, "the probe did not run"
    images, broken = int(found.group(1)), int(found.group(2))
    assert images == len(image_sources(html)) and images > 0
    assert broken == 0, "%d of %d images did not decode" % (broken, images)
    shot = tmp_path / "shot.png"
    subprocess.run([CHROMIUM] + HEADLESS + ["--window-size=1200,6000",
                                            "--screenshot=%s" % shot, alone.as_uri()],
                   capture_output=True, timeout=180)
    import matplotlib.image
    pixels = matplotlib.image.imread(str(shot))[..., :3]
    # Not blank: a page of text, tables and figures has many distinct
    # colours; a white or single-colour page has one.
    assert pixels.std() > 0.05
    assert len({tuple(p) for p in pixels[::7, ::7].reshape(-1, 3).tolist()}) > 50


def plot_module():
    import importlib.util
    path = os.path.join(SOURCE, "cli", "plot", "dribble_plot.py")
    spec = importlib.util.spec_from_file_location("dribble_plot", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_long_traces_are_cut_to_pixel_columns_keeping_every_peak():
    """decimated(): at most 4 points per pixel column (first, last, min, max),
    the series' extremes and ends kept exactly, time still increasing."""
    import numpy as np
    plot = plot_module()
    t = np.linspace(0.0, 10.0, 200001)
    y = np.sin(50.0 * t)
    y[123457] = 7.0   # a one-sample spike, as a contact force at full time scale
    y[98765] = -3.0
    td, yd = plot.decimated(t, y, columns=500)
    assert len(td) <= 4 * 500 and len(td) == len(yd)
    assert yd.max() == 7.0 and yd.min() == -3.0
    assert td[0] == t[0] and td[-1] == t[-1] and np.all(np.diff(td) > 0)
    # Within every column the drawn range is the data's range.
    edges = np.linspace(t[0], t[-1], 501)
    for k in (0, 123, 308, 499):
        last = k == 499  # the last column holds the series' end
        inside = (t >= edges[k]) & ((t <= edges[k + 1]) if last else (t < edges[k + 1]))
        drawn = (td >= edges[k]) & ((td <= edges[k + 1]) if last else (td < edges[k + 1]))
        assert yd[drawn].max() == y[inside].max() and yd[drawn].min() == y[inside].min()
    short = np.arange(100.0)
    assert plot.decimated(short, short, columns=500)[0] is short
