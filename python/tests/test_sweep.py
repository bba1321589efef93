"""dribble.sweep: the sweep of `dribble sweep`, in Python."""
import csv
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import dribble
from conftest import run_cli

AMPLITUDE = "model.hand.trajectory.amplitude"
THICKNESS = "model.finger.thickness"
# A 20 x 20 stability map: hand amplitude x strip thickness around the
# default (0.10 m, 2.34 mm).
GRID = {"first": (AMPLITUDE, 0.08, 0.12, 20), "second": (THICKNESS, 2.1e-3, 2.5e-3, 20)}


def read_sweep_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_one_axis_bifurcation_is_the_cli_s(default_study, default_study_path, tmp_path):
    # The README's sweep: a period doubling between 0.13 and 0.14.
    run_cli("sweep", default_study_path, "--param", AMPLITUDE, "--from", 0.07, "--to", 0.2,
            "--steps", 14, "--out", tmp_path)
    summary = json.loads((tmp_path / "sweep_summary.json").read_text())
    result = dribble.sweep(default_study, AMPLITUDE, np.linspace(0.07, 0.2, 14))
    assert result.spectral_radius.shape == (14,)
    assert [b["kind"] for b in result.bifurcations] == \
        [b["kind"] for b in summary["bifurcations"]] == ["period_doubling"]
    # Same code, same bisection: 1e-12 relative is the JSON round trip's room.
    assert result.bifurcations[0]["value"] == pytest.approx(summary["bifurcations"][0]["value"],
                                                            rel=1e-12)
    rows = read_sweep_csv(tmp_path / "sweep.csv")
    np.testing.assert_allclose(result.spectral_radius,
                               [float(r["spectral_radius"]) for r in rows], rtol=1e-12)
    assert list(result.stable) == [r["stable"] == "1" for r in rows]


@pytest.fixture(scope="module")
def stability_map(default_study):
    (p1, a1, b1, n1), (p2, a2, b2, n2) = GRID["first"], GRID["second"]
    start = time.monotonic()
    result = dribble.sweep(default_study, p1, np.linspace(a1, b1, n1),
                           second=(p2, np.linspace(a2, b2, n2)), threads=2)
    return result, time.monotonic() - start


def test_stability_map_matches_the_cli(stability_map, default_study, tmp_path):
    result, seconds = stability_map
    (p1, a1, b1, n1), (p2, a2, b2, n2) = GRID["first"], GRID["second"]
    assert result.spectral_radius.shape == (n2, n1)
    assert seconds < 30.0  # the brief's budget for the map
    # The CLI's 2-D sweep comes from a study's sweep section.
    document = default_study.to_dict()
    document["sweep"] = {"param": p1, "from": a1, "to": b1, "steps": n1,
                         "second": {"param": p2, "from": a2, "to": b2, "steps": n2}}
    study_file = tmp_path / "map.json"
    study_file.write_text(json.dumps(document))
    run_cli("sweep", study_file, "--threads", 2, "--out", tmp_path)
    rows = read_sweep_csv(tmp_path / "sweep.csv")
    assert len(rows) == n1 * n2
    # sweep.csv is row-major with the second parameter outer, as the arrays.
    cli_radius = np.array([float(r["spectral_radius"]) if r["spectral_radius"] else np.nan
                           for r in rows]).reshape(n2, n1)
    np.testing.assert_allclose(result.values, [float(r[p1]) for r in rows[:n1]], rtol=0, atol=0)
    # The brief's 1e-10: the same code gives the same bits; 1e-10 is room
    # for nothing but formatting (sweep.csv prints 17 digits).
    np.testing.assert_allclose(result.spectral_radius, cli_radius, rtol=1e-10, equal_nan=True)
    assert result.status.tolist() == np.array([r["status"] for r in rows]).reshape(n2, n1).tolist()
    # The map is not trivial: the spectral radius varies over the grid.
    assert np.nanmax(result.spectral_radius) - np.nanmin(result.spectral_radius) > 1e-3


def test_map_points_agree_with_with_values_and_find_orbit(stability_map, default_study):
    result, _ = stability_map
    (p1, *_), (p2, *_) = GRID["first"], GRID["second"]
    for i, j in [(0, 0), (7, 12), (19, 19)]:
        point = default_study.with_values({p1: float(result.values[j]),
                                           p2: float(result.second_values[i])})
        orbit = dribble.find_orbit(point)
        # Another start (the study's initial state, not the neighbour's
        # orbit): Newton stops within poincare.tolerance 1e-10 of the fixed
        # point from either, which moves the multipliers by ~1e-9 of them;
        # 1e-7 relative leaves two orders of margin.
        assert orbit.spectral_radius == pytest.approx(result.spectral_radius[i, j], rel=1e-7)


def test_any_monotone_list_of_values_is_swept_as_given(default_study):
    values = [0.08, 0.09, 0.11, 0.115]  # neither evenly spaced nor in log
    swept = dribble.sweep(default_study, AMPLITUDE, values, bifurcations=False)
    assert list(swept.values) == values
    for value, rho in zip(values, swept.spectral_radius):
        orbit = dribble.find_orbit(default_study.with_values({AMPLITUDE: value}))
        # As in the stability map's check: another start moves the
        # multipliers by ~1e-9 of them; 1e-7 relative leaves the margin.
        assert orbit.spectral_radius == pytest.approx(rho, rel=1e-7)
    logs = dribble.sweep(default_study, "model.finger.youngs_modulus",
                         np.geomspace(1.5e11, 2.5e11, 3), bifurcations=False)
    assert logs.values[-1] == 2.5e11  # recognised as a log-spaced axis


def test_a_list_out_of_order_is_a_study_error_naming_the_value(default_study):
    with pytest.raises(dribble.StudyError) as raised:
        dribble.sweep(default_study, AMPLITUDE, [0.08, 0.11, 0.09])
    assert "values[2]" in str(raised.value) and "increasing" in str(raised.value)


def test_bad_parameter_is_a_study_error(default_study):
    with pytest.raises(dribble.StudyError) as raised:
        dribble.sweep(default_study, "model.finger.colour", [1.0, 2.0])
    assert raised.value.problems and "colour" in str(raised.value)


def test_ctrl_c_stops_a_sweep(default_study):
    # 5000 points: about 7 s of orbit solves on this 1-DoF model (1.4 ms each).
    values = np.linspace(0.08, 0.12, 5000)
    start = time.monotonic()
    full = None
    # The signal arrives while the sweep runs with the GIL released; the
    # project's handler (InterruptScope) stops it between points.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        full = dribble.sweep(default_study, AMPLITUDE, values, bifurcations=False)
    timer.join()
    assert full is None
    # Stopping between points takes one orbit solve after the signal at
    # 0.3 s; a signal left to Python's own handler would only be seen after
    # the whole sweep (several seconds).
    assert time.monotonic() - start < 2.0
