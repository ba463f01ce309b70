"""simulate / simulate_toml against `mecanum simulate`: the same summary.json byte for byte,
the same log bit for bit, the same error messages."""

import json

import numpy as np
import pytest

import mecanum
from conftest import PAPER_CIRCLE, REPO

SHORT = '[robot]\npreset = "paper"\n[trajectory]\n[simulation]\nduration = 0.5\n'


@pytest.fixture(scope="module")
def paper_circle_cli(tmp_path_factory, mecanum_cli):
    """`mecanum simulate fixtures/scenarios/paper-circle.toml`'s summary.json and log.csv."""
    out = tmp_path_factory.mktemp("circle")
    done = mecanum_cli("simulate", PAPER_CIRCLE.relative_to(REPO), "--out", out)
    assert done.returncode == 0, done.stderr
    return (out / "summary.json").read_text(), (out / "log.csv").read_text()


@pytest.fixture(scope="module")
def paper_circle(monkeypatch_module):
    monkeypatch_module.chdir(REPO)
    return mecanum.simulate(PAPER_CIRCLE.relative_to(REPO))


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as patch:
        yield patch


def test_summary_is_the_command_lines_byte_for_byte(paper_circle, paper_circle_cli):
    summary_json, _ = paper_circle_cli
    assert paper_circle.summary_json == summary_json
    assert paper_circle.summary == json.loads(summary_json)
    assert paper_circle.summary["steps"] == 15708


def test_log_is_the_command_lines_bit_for_bit(paper_circle, paper_circle_cli):
    _, log_csv = paper_circle_cli
    lines = log_csv.splitlines()
    header = lines[0].split(",")
    # Every column of log.csv, in its order (also those that other work adds to the log).
    assert paper_circle.columns == header
    assert len(paper_circle) == len(lines) - 1 == 15709
    # The CSV holds each number in its shortest round-trip form: float() gives the same bits.
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    for i, name in enumerate(header):
        column = paper_circle[name]
        assert column.dtype == np.float64
        assert np.array_equal(column, table[:, i]), name
    assert np.array_equal(paper_circle.tau_1, paper_circle["tau_1"])
    assert list(paper_circle.to_dict()) == header


def test_simulate_toml_names_its_text_and_runs_the_same(paper_circle):
    text = PAPER_CIRCLE.read_text()
    same = mecanum.simulate_toml(text, "fixtures/scenarios/paper-circle.toml")
    assert same.summary_json == paper_circle.summary_json
    short = mecanum.simulate_toml(SHORT)
    assert short.summary["source"] == "<string>"
    assert short.summary["steps"] == 500
    metrics_only = mecanum.simulate_toml(SHORT, log=False)
    assert len(metrics_only) == 0
    assert metrics_only.summary_json == short.summary_json


def test_to_pandas_when_pandas_is_installed(paper_circle):
    pandas = pytest.importorskip("pandas")
    frame = paper_circle.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == paper_circle.columns
    assert np.array_equal(frame["e_theta"].to_numpy(), paper_circle.e_theta)


def cli_error(mecanum_cli, tmp_path, *args):
    """The message `mecanum` prints after `error: `, and its exit status."""
    done = mecanum_cli(*args, "--out", tmp_path / "out")
    assert done.stderr.startswith("error: "), done.stderr
    return done.stderr[len("error: "):].rstrip("\n"), done.returncode


@pytest.mark.parametrize(
    "text, file_and_key",
    [
        (SHORT.replace("duration = 0.5", "duration = -1"), "`simulation.duration`"),
        (SHORT + "[controller]\nr = [1, 1, 0, 1]\n", "`controller.r[2]`"),
        (SHORT.replace('preset = "paper"', 'preset = "paper"\nplatfrom_mass = 3'),
         "unknown key `robot.platfrom_mass`"),
        (SHORT + "[controller\n", "invalid TOML"),
    ],
)
def test_bad_input_raises_value_error_with_the_command_lines_message(
    tmp_path, mecanum_cli, text, file_and_key
):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    message, status = cli_error(mecanum_cli, tmp_path, "simulate", path)
    assert status == 2
    with pytest.raises(ValueError) as raised:
        mecanum.simulate(path)
    assert str(raised.value) == message
    assert str(path) in message and file_and_key in message
    with pytest.raises(ValueError) as raised:
        mecanum.simulate_toml(text, "my-scenario")
    assert str(raised.value).startswith("my-scenario: ")
    assert file_and_key in str(raised.value)


def test_a_missing_file_is_bad_input(tmp_path, mecanum_cli):
    path = tmp_path / "nothing.toml"
    message, status = cli_error(mecanum_cli, tmp_path, "simulate", path)
    assert status == 2
    with pytest.raises(ValueError) as raised:
        mecanum.simulate(path)
    assert str(raised.value) == message and "nothing.toml" in message


def test_a_diverging_run_raises_runtime_error(tmp_path, mecanum_cli):
    path = tmp_path / "diverge.toml"
    path.write_text(
        '[robot]\npreset = "paper"\n[trajectory]\n[controller]\nkind = "open-loop"\n'
        "torque = [1e300, -1e300, 1e300, -1e300]\n"
        "[simulation]\nduration = 0.5\nsettling_time = 0.25\n"
    )
    message, status = cli_error(mecanum_cli, tmp_path, "simulate", path)
    assert status == 1
    with pytest.raises(RuntimeError) as raised:
        mecanum.simulate(path)
    assert str(raised.value) == message and "diverged" in message


def test_a_log_longer_than_the_command_lines_is_refused_before_the_run():
    text = SHORT.replace("duration = 0.5", "duration = 6000.0")
    with pytest.raises(ValueError, match="logged steps"):
        mecanum.simulate_toml(text, "long.toml")
