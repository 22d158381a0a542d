"""Hostile user files: every file the package reads (parameter file, engine map, scenario, a
parameter file named by a scenario) with bytes that are not UTF-8 text, binary content, deep
nesting, and numbers no parameter can hold. Each must give one line on stderr, exit status 2 and
no traceback on the command line, and an InputError with the same sentence in the API."""

import re
from pathlib import Path

import pytest

import cryothermal as ct
from cryothermal.experiments import load_scenario
from cryothermal.experiments.scenario import EXAMPLES
from cryothermal.parameters import DESIGN_CASE, HERE

CASE = DESIGN_CASE.read_text()
MAP = (HERE / "engine_map.toml").read_text()
SCENARIO = (EXAMPLES / "torque_step.toml").read_text()

# how to spoil a file's text, and a part of the sentence that must name the fault
BYTES = [
    ("latin-1 byte", lambda s: s.encode() + "# caf\xe9\n".encode("latin-1"), "is not UTF-8 text (byte 0xe9"),
    ("utf-16", lambda s: s.encode("utf-16"), "is UTF-16 text; save it as UTF-8"),
    ("binary", lambda s: bytes(range(256)) * 4, "is a binary file, not TOML text"),
    ("deep nesting", lambda s: ("x = " + "[" * 5000 + "]" * 5000 + "\n" + s).encode(), "nests arrays or tables too deeply"),
    ("not TOML", lambda s: b"this is = = not toml\n", "is not valid TOML"),
]
NUMBERS = [
    ("inf count", (r"n_tubes = \d+", "n_tubes = inf"), "[osh] n_tubes must be an integer, got inf"),
    ("nan count", (r"n_tubes = \d+", "n_tubes = nan"), "[osh] n_tubes must be an integer, got nan"),
    ("huge integer", (r"n_tubes = \d+", "n_tubes = " + "9" * 400), "n_tubes is a 400-digit integer"),
    ("huge integer float field", (r"J = 0\.30", "J = " + "9" * 400), "[engine] J is a 400-digit integer"),
    ("nan float", (r"J = 0\.30", "J = nan"), "[engine] J = nan kg m2 is out of range"),
]
MAP_NUMBERS = [
    ("nan speed", ("n = [1500.0", "n = [nan"), "[air] n must hold finite numbers"),
    ("inf speed", ("3000.0]", "inf]"), "[air] n must hold finite numbers"),
    ("huge torque", ("C_max = [", "C_max = [" + "9" * 400 + ", "), "engine map has a non-numeric entry"),
]


def _check_cli(run, args, part):
    r = run(*args)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("cryothermal: error: "), r.stderr
    assert part in lines[0], lines[0]
    assert "Traceback" not in r.stderr


def _case(tmp: Path, text: str | bytes, map_text: str | bytes = MAP) -> Path:
    (tmp / "engine_map.toml").write_bytes(map_text if isinstance(map_text, bytes) else map_text.encode())
    f = tmp / "case.toml"
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    return f


@pytest.mark.parametrize("name, spoil, part", BYTES, ids=[b[0] for b in BYTES])
def test_parameter_file_bytes(tmp_path, run, name, spoil, part):
    f = _case(tmp_path, spoil(CASE))
    with pytest.raises(ct.InputError, match=re.escape(part)):
        ct.load_parameters(f)
    _check_cli(run, ["point", "--params", str(f)], part)
    _check_cli(run, ["engine", "--params", str(f)], part)


@pytest.mark.parametrize("name, spoil, part", BYTES, ids=[b[0] for b in BYTES])
def test_engine_map_bytes(tmp_path, run, name, spoil, part):
    f = _case(tmp_path, CASE, spoil(MAP))
    with pytest.raises(ct.InputError, match=re.escape(part)):
        ct.load_parameters(f)
    _check_cli(run, ["point", "--params", str(f)], part)


@pytest.mark.parametrize("name, spoil, part", BYTES, ids=[b[0] for b in BYTES])
def test_scenario_bytes(tmp_path, run, name, spoil, part):
    f = tmp_path / "sc.toml"
    f.write_bytes(spoil(SCENARIO))
    with pytest.raises(ct.InputError, match=re.escape(part)):
        load_scenario(f)
    _check_cli(run, ["simulate", str(f), "--out", str(tmp_path / "o")], part)


def test_parameter_file_named_by_scenario(tmp_path, run):
    _case(tmp_path, "# caf\xe9\n".encode("latin-1") + CASE.encode())
    f = tmp_path / "sc.toml"
    text = SCENARIO.replace("[scenario]\n", '[scenario]\nparameters = "case.toml"\n', 1)
    assert text != SCENARIO
    f.write_text(text)
    part = "is not UTF-8 text"
    with pytest.raises(ct.InputError, match=part):
        load_scenario(f).load_params()
    _check_cli(run, ["simulate", str(f), "--out", str(tmp_path / "o")], part)


@pytest.mark.parametrize("name, edit, part", NUMBERS, ids=[n[0] for n in NUMBERS])
def test_parameter_numbers(tmp_path, run, name, edit, part):
    text, k = re.subn(edit[0], edit[1], CASE, count=1)
    assert k == 1, edit
    f = _case(tmp_path, text)
    with pytest.raises(ct.InputError, match=re.escape(part)):
        ct.load_parameters(f)
    _check_cli(run, ["point", "--params", str(f)], part)


@pytest.mark.parametrize("name, edit, part", MAP_NUMBERS, ids=[n[0] for n in MAP_NUMBERS])
def test_engine_map_numbers(tmp_path, run, name, edit, part):
    assert edit[0] in MAP, edit
    f = _case(tmp_path, CASE, MAP.replace(edit[0], edit[1], 1))
    with pytest.raises(ct.InputError, match=re.escape(part)):
        ct.load_parameters(f)
    _check_cli(run, ["point", "--params", str(f)], part)


def test_scenario_huge_number(tmp_path, run):
    text, k = re.subn(r"duration = [0-9.e+]+", "duration = " + "9" * 400, SCENARIO, count=1)
    assert k == 1
    f = tmp_path / "sc.toml"
    f.write_text(text)
    part = "duration is a 400-digit integer"
    with pytest.raises(ct.InputError, match=part):
        load_scenario(f)
    _check_cli(run, ["simulate", str(f), "--out", str(tmp_path / "o")], part)
