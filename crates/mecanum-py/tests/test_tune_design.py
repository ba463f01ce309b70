"""tune and design against `mecanum tune` and `mecanum design`: the same best.json and
gains.json, the same refusals."""

import json

import numpy as np
import pytest

import mecanum
from conftest import PAPER_CIRCLE, REPO

CIRCLE = PAPER_CIRCLE.relative_to(REPO)
INFINITY = REPO / "fixtures" / "scenarios" / "paper-infinity.toml"


@pytest.fixture(autouse=True)
def in_repo(monkeypatch):
    monkeypatch.chdir(REPO)


def test_design_gives_the_command_lines_gains(tmp_path, mecanum_cli):
    out = tmp_path / "gains.json"
    done = mecanum_cli("design", CIRCLE, "--out", out)
    assert done.returncode == 0, done.stderr
    gains_file = json.loads(out.read_text())
    design = mecanum.design(CIRCLE)
    assert design["gains"] == gains_file
    assert np.array_equal(design["K"], np.array(gains_file["k"]))
    assert np.array_equal(design["V"], np.array(gains_file["v"]))
    assert np.array_equal(design["kinematic_gain"], [5.0, 5.0, 5.0])
    assert design["feedforward"] is False and design["sample_period"] is None


def test_design_refuses_an_open_loop_scenario_as_the_command_line_does(tmp_path, mecanum_cli):
    path = REPO / "fixtures" / "scenarios" / "open-loop.toml"
    done = mecanum_cli("design", path.relative_to(REPO), "--out", tmp_path / "g.json")
    assert done.returncode == 2
    with pytest.raises(ValueError) as raised:
        mecanum.design(path.relative_to(REPO))
    assert "error: " + str(raised.value) + "\n" == done.stderr


def test_tune_gives_the_command_lines_best_json(tmp_path, mecanum_cli):
    options = {"ants": 4, "iterations": 3, "seed": 11, "horizon": 1.0}
    done = mecanum_cli(
        "tune", CIRCLE, INFINITY.relative_to(REPO), "--ants", "4", "--iterations", "3",
        "--seed", "11", "--horizon", "1", "--out", tmp_path,
    )
    assert done.returncode == 0, done.stderr
    best = json.loads((tmp_path / "best.json").read_text())
    result = mecanum.tune([CIRCLE, INFINITY.relative_to(REPO)], **options)
    history = result.pop("history")
    assert result == best
    csv = np.genfromtxt(tmp_path / "history.csv", delimiter=",", names=True)
    for name in csv.dtype.names:
        assert np.array_equal(history[name], csv[name], equal_nan=True), name
    assert history["evaluations"][-1] == 12


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"ants": 0}, "ants = 0"),
        ({"method": "simplex"}, "method = \"simplex\""),
        ({"objective": "paper", "effort_weight": 1.0}, "effort_weight = 1"),
        ({"objective": "torque-bound"}, "requires torque_bound"),
        ({"horizon": 100.0}, "horizon = 100"),
    ],
)
def test_tune_refuses_bad_settings(kwargs, words):
    with pytest.raises(ValueError) as raised:
        mecanum.tune(CIRCLE, iterations=1, **kwargs)
    assert words in str(raised.value)
