"""dribble.optimize and dribble.export: `dribble optimize` and `export`."""
import math
import pathlib

import pytest

import dribble
from conftest import cli_json


@pytest.fixture(scope="module")
def optimum(default_study, tmp_path_factory):
    calls = []
    out = tmp_path_factory.mktemp("opt")
    result = dribble.optimize(default_study, out=str(out),
                              progress=lambda n, best: calls.append((n, best)))
    return result, calls, out


def test_optimum_is_the_cli_s(optimum, default_study_path):
    result, _, _ = optimum
    cli = cli_json("optimize", default_study_path, "--json")
    assert result.feasible and cli["feasible"]
    assert result.design.keys() == cli["design"].keys() == {"width", "thickness",
                                                             "contact_position"}
    # Same optimiser from the same start: the same evaluations bit for bit;
    # 1e-12 relative is the JSON round trip's room.
    for name, value in cli["design"].items():
        assert result.design[name] == pytest.approx(value, rel=1e-12)
    assert result.objective == pytest.approx(cli["objective"], rel=1e-12)
    assert [c["constraint"] for c in result.constraints] == \
        [c["constraint"] for c in cli["constraints"]]
    assert all(c["satisfied"] for c in result.constraints)
    assert result.metrics["spectral_radius"] < 0.9


def test_progress_reports_every_evaluation(optimum):
    result, calls, _ = optimum
    assert [n for n, _ in calls] == list(range(1, result.evaluations + 1))
    bests = [b for _, b in calls if not math.isnan(b)]
    assert bests and bests[-1] == pytest.approx(result.objective, rel=1e-12)


def test_a_raising_callback_stops_the_optimiser(default_study):
    seen = []

    def stop(n, best):
        seen.append(n)
        if n == 5:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        dribble.optimize(default_study, progress=stop)
    # It stops at the next evaluation (a few more may finish in the same step).
    assert seen[-1] == 5


def test_export_of_the_optimum(optimum, tmp_path):
    result, _, out = optimum
    assert pathlib.Path(result.result_path) == out / "optimization_result.json"
    finger = dribble.export(result, formats="json,svg", out=str(tmp_path))
    assert finger["status"] == "ok"  # a stock part meets every constraint (README example)
    assert (tmp_path / "finger.json").exists() and (tmp_path / "finger.svg").exists()
    assert str(tmp_path / "finger.svg") in finger["files"]
    assert finger["chosen"]["spectral_radius"] < 1.0


def test_optimize_without_section_is_bad_input(default_study):
    document = default_study.to_dict()
    del document["optimize"]
    with pytest.raises(dribble.StudyError):
        dribble.optimize(dribble.Study.from_dict(document))
