"""dribble.simulate: the run of `dribble simulate` as numpy arrays."""
import csv
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import dribble
from conftest import cli_json, run_cli

CYCLES = 5


@pytest.fixture(scope="module")
def run(default_study):
    return dribble.simulate(default_study, cycles=CYCLES)


def test_shapes(run):
    n = run.t.shape[0]
    assert n > 200 * CYCLES  # one sample per period / 200, plus the events
    for name in ("ball_position", "ball_velocity", "ball_angular_velocity", "hand_position",
                 "hand_velocity", "finger_force", "floor_force"):
        assert getattr(run, name).shape == (n, 3), name
    for name in ("finger_normal_force", "floor_normal_force", "hand_power", "deflection",
                 "clamp_stress"):
        assert getattr(run, name).shape == (n,), name
    assert len(run.mode) == len(run.at_event) == n


def test_time_is_monotone_and_spans_the_cycles(run, default_study):
    assert run.ok and run.outcome == "completed"
    assert run.periods_completed == CYCLES
    assert np.all(np.diff(run.t) >= 0.0)
    assert run.t[0] == 0.0  # the default initial_state.time
    # Samples every period / 200 from the start, as trajectory.csv: the last
    # one lies within one interval before the end of the last cycle.
    interval = run.period / 200
    assert CYCLES * run.period - interval - 1e-12 <= run.t[-1] < CYCLES * run.period
    assert run.period == 0.45


def test_arrays_are_trajectory_csv(run, default_study_path, tmp_path):
    run_cli("simulate", default_study_path, "--cycles", CYCLES, "--out", tmp_path)
    with open(tmp_path / "trajectory.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == run.t.shape[0]
    column = lambda name: np.array([float(r[name]) for r in rows])  # noqa: E731
    # trajectory.csv prints 17 significant digits: it reads back exactly.
    np.testing.assert_array_equal(run.t, column("time_s"))
    np.testing.assert_array_equal(run.ball_position[:, 2], column("ball_z_m"))
    np.testing.assert_array_equal(run.hand_position[:, 2], column("hand_z_m"))
    np.testing.assert_array_equal(run.finger_force[:, 2], column("finger_force_z_N"))
    np.testing.assert_array_equal(run.floor_normal_force, column("floor_normal_force_N"))
    np.testing.assert_array_equal(run.clamp_stress, column("clamp_stress_Pa"))


def test_ball_stays_above_the_floor_penetration_bound(run, default_study):
    model = default_study.to_dict()["model"]
    m, r, k, g = model["ball"]["mass"], model["ball"]["radius"], model["floor"]["stiffness"], 9.81
    v = np.max(np.abs(run.ball_velocity[:, 2]))
    # Hunt-Crossley pushes back with at least K d while compressing, so the
    # impact's kinetic energy and gravity bound the penetration:
    # K d^2 / 2 <= m v^2 / 2 + m g d  ->  d <= (m g + sqrt((m g)^2 + K m v^2)) / K.
    bound = (m * g + math.sqrt((m * g) ** 2 + k * m * v * v)) / k
    assert np.min(run.ball_position[:, 2]) >= r - bound
    # ... and the ball does reach the floor (the bound is not vacuous).
    assert np.min(run.ball_position[:, 2]) < r
    # The floor pushes only while the ball overlaps it (normal force in N).
    apart = run.ball_position[:, 2] > r
    assert np.all(run.floor_force[apart, 2] == 0.0)
    assert np.max(run.floor_normal_force) > 100.0  # the 743 N peak of the README's table
    np.testing.assert_array_equal(run.floor_force[:, 2], run.floor_normal_force)


def test_metrics_and_events_are_the_cli_s(run, default_study_path):
    summary = cli_json("simulate", default_study_path, "--cycles", CYCLES, "--json")
    assert run.outcome == summary["outcome"]
    assert len(run.metrics) == len(summary["cycles"]) == CYCLES
    for mine, theirs in zip(run.metrics, summary["cycles"]):
        assert mine.keys() == theirs.keys()
        for key in ("contact_time_hand", "peak_power", "energy_per_cycle", "max_stress"):
            assert mine[key] == pytest.approx(theirs[key], rel=1e-12), key  # same code
    assert run.events and set(run.events[0]) == {
        "time", "guard", "direction", "action", "contact", "mode_before", "mode_after"}
    assert all(run.events[i]["time"] <= run.events[i + 1]["time"]
               for i in range(len(run.events) - 1))


def test_cycles_out_of_range(default_study):
    with pytest.raises(dribble.StudyError) as raised:
        dribble.simulate(default_study, cycles=0)
    assert raised.value.problems[0][0] == "cycles"


def test_ctrl_c_stops_a_long_simulation(default_study):
    # A million cycles would take about half an hour (1.8 ms per period of
    # this 1-DoF model); the project's handler ends the run within one
    # integrator step of the signal at 0.3 s, with the GIL released.
    start = time.monotonic()
    run = None
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        run = dribble.simulate(default_study, cycles=1000000)
    timer.join()
    assert run is None
    assert time.monotonic() - start < 2.0
