"""One grammar for every command, derived from the argument parser and checked command by command.

Every command is classified below by what it does (writes tables, runs long, prints a result,
runs the model); a command the classification does not know fails the first test, so that a new
command is given the options of its kind.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pandas as pd
import pytest

from cryothermal.cli import build_parser
from cryothermal.errors import InputError
from cryothermal.table_formats import FORMATS

#: commands that write tables into their --out folder
WRITES_TABLES = {"sweep-f", "map", "report", "robustness", "simulate", "mission", "linearize",
                 "linear-report", "calibrate", "design"}
#: commands with an --out that write no table, and what they write instead
OUT_WITHOUT_TABLES = {"fmu": "one FMU file", "params export": "one parameter file"}
#: commands that run long enough for a progress bar
LONG = {"sweep-f", "map", "report", "robustness", "simulate", "mission", "linear-report", "calibrate",
        "warm-up", "design"}
#: commands that print a result (a summary, a table, a verdict) on stdout
PRINTS_RESULT = {"point", "engine", "sweep-f", "map", "report", "robustness", "simulate", "mission",
                 "linearize", "calibrate", "params show", "params diff", "design"}
#: commands that print no result, and what they print instead
NO_RESULT = {"linear-report": "the report's path", "fmu": "the FMU's path, on stderr",
             "warm-up": "nothing on stdout", "params export": "the file's path"}
#: commands that run the model on a parameter set
RUNS_MODEL = {"point", "engine", "sweep-f", "map", "report", "robustness", "simulate", "mission",
              "linearize", "linear-report", "fmu", "calibrate", "design"}
#: commands that read no parameter set, and why
NO_PARAMS = {"warm-up": "compiles the kernels, which hold no parameter",
             "params show": "takes the set as its argument", "params diff": "takes two sets as arguments",
             "params export": "takes the set as its argument"}


def _commands(parser: argparse.ArgumentParser, prefix: str = ""):
    """(name, parser) of every leaf command, nested ones as ``"params show"``."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield prefix, parser
        return
    for name, p in subs[0].choices.items():
        yield from _commands(p, f"{prefix} {name}".strip())


COMMANDS = dict(_commands(build_parser()))


def _option(p: argparse.ArgumentParser, flag: str) -> argparse.Action | None:
    return next((a for a in p._actions if flag in a.option_strings), None)


def test_every_command_is_classified():
    names = set(COMMANDS)
    assert names, "no command found"
    for what, known in (("result", PRINTS_RESULT | set(NO_RESULT)),
                        ("parameters", RUNS_MODEL | set(NO_PARAMS))):
        assert names == known, f"classify the commands by {what}: {sorted(names ^ known)}"
    with_out = {n for n, p in COMMANDS.items() if _option(p, "--out")}
    assert with_out == WRITES_TABLES | set(OUT_WITHOUT_TABLES), sorted(with_out ^ (WRITES_TABLES
                                                                                   | set(OUT_WITHOUT_TABLES)))
    assert LONG <= names


@pytest.mark.parametrize("name", sorted(WRITES_TABLES | set(OUT_WITHOUT_TABLES)))
def test_out_is_a_folder(name):
    out = _option(COMMANDS[name], "--out")
    assert out is not None and out.metavar == "DIR", f"{name} --out must name a folder (metavar DIR)"
    assert "folder" in out.help or "directory" in out.help, out.help


@pytest.mark.parametrize("name", sorted(WRITES_TABLES))
def test_table_writers_take_the_same_formats(name):
    fmt = _option(COMMANDS[name], "--format")
    assert fmt is not None, f"{name} has no --format"
    assert tuple(fmt.choices) == FORMATS == ("csv", "parquet", "netcdf")
    assert fmt.default == "csv"


@pytest.mark.parametrize("name", sorted(LONG))
def test_long_commands_take_progress_auto_always_never(name):
    p = COMMANDS[name]
    prog = _option(p, "--progress")
    assert prog is not None and tuple(prog.choices) == ("auto", "always", "never") and prog.default == "auto"
    needed = {"report": ["--out", "r"], "robustness": ["--out", "r"], "calibrate": ["--out", "c"],
              "simulate": ["torque_step"], "design": ["design", "--depth", "0"]}
    argv = name.split() + needed.get(name, [])
    parser = build_parser()
    for extra, want in (([], "auto"), (["--progress"], "always"), (["--progress", "never"], "never"),
                        (["--no-progress"], "never")):
        assert parser.parse_args(argv + extra).progress == want, (name, extra)


@pytest.mark.parametrize("name", sorted(PRINTS_RESULT))
def test_result_printing_commands_take_json(name):
    js = _option(COMMANDS[name], "--json")
    assert js is not None and isinstance(js, argparse._StoreTrueAction), f"{name} has no --json flag"


@pytest.mark.parametrize("name", sorted(RUNS_MODEL))
def test_model_running_commands_take_params(name):
    par = _option(COMMANDS[name], "--params")
    assert par is not None and par.default is None, f"{name} has no --params"


# ----------------------------------------------------------------------------- behaviour
def test_unknown_option_shows_the_subcommand_usage():
    p = subprocess.run([sys.executable, "-m", "cryothermal", "map", "--speedz", "2400"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and p.stdout == ""
    assert p.stderr.startswith("usage: cryothermal map ")
    last = p.stderr.strip().splitlines()[-1]
    assert "unrecognized arguments: --speedz 2400" in last and "see 'cryothermal map --help'" in last


@pytest.mark.parametrize("argv, sub", [(["params", "show", "--bogus"], "params show"),
                                       (["simulate", "torque_step", "--format", "xlsx"], "simulate"),
                                       (["mission", "--progress", "sometimes"], "mission")])
def test_bad_arguments_name_their_subcommand(run, argv, sub):
    r = run(*argv)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.startswith(f"usage: cryothermal {sub} ")
    assert f"(see 'cryothermal {sub} --help')" in r.stderr.strip().splitlines()[-1]


def test_params_is_refused_alike_by_every_command(run, tmp_path):
    missing = str(tmp_path / "no_such_case.toml")
    errors = {}
    for argv in (["point"], ["simulate", "torque_step", "--out", str(tmp_path / "s")],
                 ["mission", "design", "--out", str(tmp_path / "m")]):
        r = run(*argv, "--params", missing)
        assert r.returncode == 2, (argv, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "no_such_case.toml" in lines[0], r.stderr
        errors[argv[0]] = lines[0]
    assert len(set(errors.values())) == 1, errors
    assert not (tmp_path / "s").exists() and not (tmp_path / "m").exists()


def test_engine_json_is_the_only_stdout(run):
    r = run("engine", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["max_power"]["P_engine"] > 1e3   # W, not kW


def test_sweep_json_and_parquet_round_trip_with_units(run, tmp_path):
    pytest.importorskip("pyarrow")
    from cryothermal.studies.tables import read_table
    from cryothermal.table_formats import read_parquet
    grid = ["--f", "1.3", "--points", "max_power", "--workers", "1"]
    r = run("sweep-f", *grid, "--json", "--out", str(tmp_path / "pq"), "--format", "parquet")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["study"] == "sweep_f" and d["units"]["p_sc"] == "Pa" and d["units"]["T_sc"] == "K"
    assert len(d["rows"]) == 1 and d["rows"][0]["status"] == "ok"
    assert not (tmp_path / "pq" / "sweep_f.csv").exists()
    df = read_parquet(tmp_path / "pq" / "sweep_f.parquet")
    assert df.attrs["units"]["p_sc"] == "Pa" and df.attrs["units"]["P_comp"] == "W"
    import pyarrow.parquet as pq
    field = pq.read_schema(tmp_path / "pq" / "sweep_f.parquet").field("T_sc")
    assert field.metadata[b"unit"] == b"K" and field.metadata[b"meaning"]
    r = run("sweep-f", *grid, "--out", str(tmp_path / "csv"))
    assert r.returncode == 0, r.stderr
    csv = read_table(tmp_path / "csv" / "sweep_f.csv")
    num = [c for c in csv.columns if pd.api.types.is_float_dtype(csv[c]) and c != "seconds"]
    assert len(num) > 40
    pd.testing.assert_frame_equal(df[num], csv[num], rtol=1e-9)   # the CSV keeps ten digits


def test_parquet_round_trips_any_table_with_its_units(tmp_path):
    pytest.importorskip("pyarrow")
    from cryothermal.table_formats import read_parquet, write_table
    df = pd.DataFrame({"t": [0.0, 0.5], "p_sc": [2e6, 2.1e6], "label": ["a", None], "x": [1, 2]})
    path = write_table(df, tmp_path / "t.csv", "parquet", units={"t": "s"}, extra={"x": ("kg", "a mass")})
    assert path.name == "t.parquet"
    back = read_parquet(path)
    assert back.attrs["units"] == {"t": "s", "p_sc": "Pa", "label": "", "x": "kg"}
    assert list(back["label"]) == ["a", ""] and back["p_sc"].tolist() == [2e6, 2.1e6]


def test_a_missing_pyarrow_is_one_line_naming_the_extra(monkeypatch, run, tmp_path):
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    from cryothermal.table_formats import check_format
    with pytest.raises(InputError, match=r"pip install 'cryothermal\[parquet\]'"):
        check_format("parquet")
    r = run("map", "--format", "parquet", "--out", str(tmp_path / "m"), "--speeds", "2400")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "cryothermal[parquet]" in lines[0], r.stderr


def test_fmu_out_is_a_folder(tmp_path):
    from cryothermal.cli.fmu import fmu_path
    assert fmu_path(str(tmp_path / "f"), None, None) == tmp_path / "f" / "cryothermal.fmu"
    assert (tmp_path / "f").is_dir()
    assert fmu_path(str(tmp_path / "f"), None, "cases/my_case.toml").name == "cryothermal-my_case.fmu"
    assert fmu_path(str(tmp_path / "f"), "plant", None).name == "plant.fmu"
    assert fmu_path(str(tmp_path / "old.fmu"), None, None) == tmp_path / "old.fmu"   # still accepted
    with pytest.raises(InputError, match="--name 'a/b' must be a file name"):
        fmu_path(str(tmp_path / "f"), "a/b", None)
    with pytest.raises(InputError, match="--name 'x'"):
        fmu_path(str(tmp_path / "old.fmu"), "x", None)
