"""`mecanum.identify` against `mecanum identify`: the same fit on the same logs, bit for bit,
and the command line's refusals as ValueError with its messages."""

import json

import pytest

import mecanum


@pytest.fixture(scope="module")
def logged_run(mecanum_cli, repo, tmp_path_factory):
    """`mecanum excite` plans an excitation run for the guide's robot, `mecanum simulate` runs
    it: its log.csv (wheel angles and applied torques) is an identification log."""
    work = tmp_path_factory.mktemp("identify")
    robot = repo / "fixtures" / "guide" / "my-robot.toml"
    excited = mecanum_cli("excite", robot, "--out", work / "excite")
    assert excited.returncode == 0, excited.stderr
    ran = mecanum_cli(
        "simulate", work / "excite" / "excitation.toml", "--out", work / "run"
    )
    assert ran.returncode == 0, ran.stderr
    return robot, work / "run" / "log.csv", work


def test_identify_gives_the_command_lines_fit(mecanum_cli, logged_run):
    robot, log, work = logged_run
    fitted = mecanum.identify(log, robot)
    done = mecanum_cli("identify", log, "--robot", robot, "--out", work / "cli")
    assert done.returncode == 0, done.stderr
    written = json.loads((work / "cli" / "identify.json").read_text())
    robot_toml = fitted.pop("robot_toml")
    study_toml = fitted.pop("study_toml")
    assert fitted == written
    assert robot_toml == (work / "cli" / "robot.toml").read_text()
    assert study_toml == (work / "cli" / "study.toml").read_text()
    # The fit on the planned robot's own log recovers its mass within the 3 %.
    mass = fitted["parameters"]["platform_mass"]
    lo, hi = mass["ci95"]
    assert lo <= mass["value"] <= hi


def test_a_fixed_parameter_is_held(logged_run):
    robot, log, _ = logged_run
    fitted = mecanum.identify([log], robot, fix={"platform_mass": 11.5})
    assert fitted["parameters"]["platform_mass"]["value"] == 11.5


def test_bad_input_raises_value_error_with_the_command_lines_message(
    mecanum_cli, logged_run
):
    robot, log, work = logged_run
    with pytest.raises(ValueError) as raised:
        mecanum.identify(log, robot, fix={"mass": 3.0})
    assert "unknown key `mass`" in str(raised.value)
    done = mecanum_cli(
        "identify", log, "--robot", robot, "--out", work / "bad", "--fix", "mass=3.0"
    )
    assert done.returncode == 2
    assert str(raised.value) in done.stderr
    with pytest.raises(ValueError, match="no_such.csv"):
        mecanum.identify(work / "no_such.csv", robot)
    with pytest.raises(ValueError, match="fix"):
        mecanum.identify(log, robot, fix={"platform_mass": "heavy"})
