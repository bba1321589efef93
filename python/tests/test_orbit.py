"""dribble.find_orbit: the orbit and multipliers of `dribble poincare`."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import dribble
from conftest import SOURCE_DIR, cli_json


@pytest.fixture(scope="module")
def cli_orbit(default_study_path):
    return cli_json("poincare", default_study_path, "--json")


@pytest.fixture(scope="module")
def orbit(default_study):
    return dribble.find_orbit(default_study)


def test_spectral_radius_is_the_cli_s(orbit, cli_orbit):
    # Same code, same numbers: 1e-12 relative leaves only the 17-digit JSON
    # round trip (which is exact) and nothing else.
    assert orbit.ok and orbit.status == cli_orbit["status"] == "converged"
    assert orbit.spectral_radius == pytest.approx(cli_orbit["spectral_radius"], rel=1e-12)
    assert orbit.stable == cli_orbit["stable"]


def test_fixed_point_monodromy_and_multipliers_are_the_cli_s(orbit, cli_orbit):
    assert orbit.coordinates == cli_orbit["coordinates"]
    expected = [cli_orbit["fixed_point"][name] for name in orbit.coordinates]
    np.testing.assert_allclose(orbit.fixed_point, expected, rtol=1e-12)  # same code
    np.testing.assert_allclose(orbit.monodromy, np.array(cli_orbit["monodromy"]), rtol=1e-12)
    cli_multipliers = np.array([complex(re, im) for re, im in cli_orbit["multipliers"]])
    np.testing.assert_allclose(orbit.multipliers, cli_multipliers, rtol=1e-12)
    assert orbit.source == cli_orbit["orbit_source"]
    assert orbit.metrics["contact_time_hand"] == pytest.approx(cli_orbit["contact_time_hand"],
                                                               rel=1e-12)


def test_shapes_and_the_multipliers_are_the_monodromy_s_eigenvalues(orbit):
    n = len(orbit.coordinates)
    assert orbit.fixed_point.shape == (n,)
    assert orbit.monodromy.shape == (n, n)
    assert orbit.multipliers.dtype == np.complex128
    # numpy's LAPACK against Eigen's eigensolver on a 2 x 2 matrix: both
    # backward stable, so they agree to a few ulps of |M| (1e-12 absolute).
    eig = sorted(np.linalg.eigvals(orbit.monodromy), key=lambda z: (-abs(z), z.imag))
    got = sorted(orbit.multipliers, key=lambda z: (-abs(z), z.imag))
    np.testing.assert_allclose(got, eig, atol=1e-12)
    assert orbit.spectral_radius == pytest.approx(max(abs(m) for m in orbit.multipliers),
                                                  rel=1e-15)


def test_without_initial_state_the_orbit_is_discovered(default_study):
    document = default_study.to_dict()
    del document["initial_state"]
    orbit = dribble.find_orbit(dribble.Study.from_dict(document))
    assert orbit.source == "discovery"
    assert orbit.ok
    # The same stable dribble: the default initial state lies near it, and
    # Newton ends at poincare.tolerance 1e-10 either way; 1e-6 leaves room
    # for the two starts converging to it from different sides.
    reference = dribble.find_orbit(default_study)
    assert orbit.spectral_radius == pytest.approx(reference.spectral_radius, rel=1e-6)


def test_bad_jacobian_is_refused(default_study):
    with pytest.raises(ValueError):
        dribble.find_orbit(default_study, jacobian="magic")


def test_ctrl_c_stops_an_orbit_search():
    # The 6-DoF closed loop's orbit: Newton with finite-difference
    # monodromies over its controller states, each column two period
    # simulations (seconds in all); the signal at 0.3 s ends the map's
    # simulations within one integrator step.
    study = dribble.Study.load(str(SOURCE_DIR / "studies" / "paper_6dof_closed_loop.json"))
    start = time.monotonic()
    orbit = None
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        orbit = dribble.find_orbit(study)
    timer.join()
    assert orbit is None
    assert time.monotonic() - start < 2.0
