"""The command line's shared conventions: progress options, defaults, --out, tidy rows and numbers."""

from __future__ import annotations

import json

import pytest

from cryothermal.cli import build_parser
from cryothermal.studies.defaults import F_COUNT, F_MAX, F_MIN, REPORT_F_COUNT
from cryothermal.text import tidy_numbers


@pytest.mark.parametrize("cmd", [["sweep-f"], ["map"], ["report", "--out", "r"], ["robustness", "--out", "r"],
                                 ["simulate", "torque_step"], ["linear-report"]])
def test_every_long_command_takes_progress_and_no_progress(cmd):
    parser = build_parser()
    assert parser.parse_args(cmd + ["--no-progress"]).progress == "never"
    assert parser.parse_args(cmd + ["--progress"]).progress == "always"
    assert parser.parse_args(cmd + ["--progress", "never"]).progress == "never"
    assert parser.parse_args(cmd).progress == "auto"


def test_sweep_and_report_share_a_grid_of_round_f_values():
    assert REPORT_F_COUNT == F_COUNT
    step = (F_MAX - F_MIN) / (F_COUNT - 1)
    assert step * 100 == pytest.approx(round(step * 100), abs=1e-9)


def test_out_refuses_a_file_name(tmp_path, run):
    p = run("map", "--out", str(tmp_path / "map.csv"), "--speeds", "2400", "--torque-count", "2")
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "looks like a file name" in lines[0]
    assert not (tmp_path / "map.csv").exists()


def test_engine_rows_and_json_numbers(run):
    p = run("engine")
    assert p.returncode == 0, p.stderr
    assert "rated" not in p.stdout and p.stdout.count("max_power") == 1
    p = run("engine", "--json")
    text = p.stdout
    assert "000000000" not in text and "99999999" not in text
    d = json.loads(text)
    assert d["C_min"][0] == pytest.approx(0.1 * d["C_max"][0])   # the map's lowest load, 0.1 C_max
    assert tidy_numbers(42.300000000000004) == 42.3 and tidy_numbers([0.1 + 0.2]) == [0.3]


def test_point_below_the_mission_minimum_warns(run):
    p = run("point", "--speed", "2400", "--torque", "5")
    assert p.returncode == 0, p.stderr
    assert "below the mission's minimum continuous power" in p.stderr and "2.5 kW" in p.stderr
    p = run("point", "--speed", "3000", "--torque", "43.2")
    assert "warning" not in p.stderr


def test_simulate_end_line_says_whether_the_difference_matters():
    from cryothermal.cli.simulate import settling_verdict
    assert settling_verdict(2e-4).startswith("settled")
    text = settling_verdict(5.2e-2)
    assert text.startswith("not settled") and "hours" in text and "CO2 vessel" in text


def test_linear_report_builds_its_executor():
    # it shares the studies' executor helper, which needs --executor and --scheduler to exist
    from cryothermal.cli.studies import _executor
    args = build_parser().parse_args(["linear-report", "--workers", "1"])
    with _executor(args) as ex:
        assert ex is not None
