"""dribble.Study: reading, editing and the errors of a study."""
import re

import pytest

import dribble
from conftest import run_cli


def test_hash_and_name_are_the_cli_s(default_study, default_study_path):
    # `dribble validate` prints "valid study 'NAME' (dof 1, hash HASH)".
    text = run_cli("validate", default_study_path).stdout
    name, hash_ = re.search(r"valid study '([^']+)' \(dof \d, hash ([0-9a-f]+)\)", text).groups()
    assert default_study.name == name
    assert default_study.content_hash == hash_
    assert default_study.path == str(default_study_path)


def test_dict_round_trip_keeps_the_hash(default_study):
    # The hash is of the canonical JSON: the same document gives the same hash.
    again = dribble.Study.from_dict(default_study.to_dict(), base_dir="")
    assert again.content_hash == default_study.content_hash
    assert again.path == ""  # not a file's content any more


def test_with_values_sets_the_parameter_and_leaves_the_original(default_study):
    thin = default_study.with_values({"model.finger.thickness": 2e-3})
    assert thin.to_dict()["model"]["finger"]["thickness"] == 2e-3
    assert default_study.to_dict()["model"]["finger"]["thickness"] == 0.00234
    assert thin.content_hash != default_study.content_hash
    thin.validate()  # a valid study: no exception


def test_with_values_alias_of_a_catalogue_material(default_study):
    # finger.youngs_modulus is finger.material.youngs_modulus; the catalogue
    # name "C75S" becomes {"name": "C75S", ...} (SetJsonParameter).
    soft = default_study.with_values({"finger.youngs_modulus": 1.5e11})
    material = soft.to_dict()["model"]["finger"]["material"]
    assert material == {"name": "C75S", "youngs_modulus": 1.5e11}


def test_negative_thickness_is_a_study_error_with_its_path(default_study):
    bad = default_study.with_values({"model.finger.thickness": -1})
    assert not bad.valid
    with pytest.raises(dribble.StudyError) as raised:
        bad.validate()
    paths = [p[0] for p in raised.value.problems]
    assert "model.finger.thickness" in paths
    path, rule, value = raised.value.problems[paths.index("model.finger.thickness")]
    assert rule.startswith("must be")
    assert value == "-1"
    assert isinstance(raised.value, ValueError)
    # Every computation checks first.
    with pytest.raises(dribble.StudyError):
        dribble.simulate(bad, cycles=1)
    with pytest.raises(dribble.StudyError):
        dribble.find_orbit(bad)


def test_unknown_key_and_unreadable_file(default_study, tmp_path):
    typo = default_study.with_values({"model.finger.thicknes": 2e-3})
    with pytest.raises(dribble.StudyError) as raised:
        typo.validate()
    assert any(p[0] == "model.finger.thicknes" for p in raised.value.problems)
    with pytest.raises(dribble.StudyError) as missing:
        dribble.Study.load(str(tmp_path / "none.json"))
    assert missing.value.problems[0][0] == str(tmp_path / "none.json")
    (tmp_path / "broken.json").write_text("{ not json")
    with pytest.raises(dribble.StudyError):
        dribble.Study.load(str(tmp_path / "broken.json"))


def test_from_dict_refuses_what_json_cannot_hold():
    with pytest.raises(TypeError):
        dribble.Study.from_dict({"name": object()})


def test_version_is_the_cli_s():
    # `dribble --version` prints "dribble 0.1.0"; __version__ is the number.
    assert run_cli("--version").stdout.split() == ["dribble", dribble.__version__]
