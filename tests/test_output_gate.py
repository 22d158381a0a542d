"""One output-folder gate for every command that writes, applied before any computing.

Each writer checks its output (a folder, not a file name; writable; no links or special files
in it) and takes the folder's lock before it computes anything, so a mistake costs nothing and
two runs never write into one folder. Tables sharing a folder share its ``units.csv``: each
adds its rows, none removes another's.
"""

import os

import pandas as pd
import pytest

from cryothermal.io import FolderLock, write_units_table
from cryothermal.studies.tables import write_units


@pytest.fixture
def no_computing(monkeypatch):
    """Make every computing entry point of the writers fail loudly if it is reached."""
    def reached(*a, **k):
        raise AssertionError("computed before the output was checked")
    from cryothermal import parameters
    from cryothermal.cli import point
    from cryothermal.studies import linear_report
    monkeypatch.setattr(point, "solve_point", reached)
    monkeypatch.setattr(linear_report, "operating_range", reached)
    monkeypatch.setattr(parameters, "load_parameters", reached)


def _refused(r, part):
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and part in lines[0], r.stderr


def test_linear_report_takes_the_lock(run, tmp_path, no_computing):
    out = tmp_path / "lr"
    out.mkdir()
    with FolderLock(out):
        _refused(run("linear-report", "--out", str(out)), "is in use by another cryothermal run")
    assert sorted(p.name for p in out.iterdir()) == []


@pytest.mark.parametrize("cmd", [["linear-report"], ["linearize"]])
def test_a_file_name_as_output_folder_is_refused(run, tmp_path, no_computing, cmd):
    out = tmp_path / "lr.csv"
    _refused(run(*cmd, "--out", str(out)), "looks like a file name (.csv)")
    assert not out.exists()
    f = tmp_path / "afile"
    f.write_text("mine")
    _refused(run(*cmd, "--out", str(f)), "is a file; give a folder")
    assert f.read_text() == "mine"


def test_linearize_checks_and_locks_before_computing(run, tmp_path, no_computing):
    out = tmp_path / "lin"
    out.mkdir()
    with FolderLock(out):
        _refused(run("linearize", "--out", str(out)), "is in use by another cryothermal run")
    os.mkfifo(out / "A.csv")
    _refused(run("linearize", "--out", str(out)), "not a regular file")


def test_a_read_only_output_is_refused_before_computing(run, tmp_path, no_computing):
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o500)
    try:
        _refused(run("linearize", "--out", str(out)), "is not writable")
        _refused(run("linear-report", "--out", str(out)), "is not writable")
        _refused(run("fmu", "--out", str(out / "p.fmu")), "is not writable")
    finally:
        out.chmod(0o700)


def test_fmu_checks_its_file_before_computing(run, tmp_path, no_computing):
    pytest.importorskip("pythonfmu")
    (tmp_path / "dir.fmu").mkdir()
    _refused(run("fmu", "--out", str(tmp_path / "dir.fmu")), "is a folder; give the FMU file")
    _refused(run("fmu", "--out", str(tmp_path / "plant.zip")), "looks like a file name")
    (tmp_path / "target.fmu").write_text("mine")
    os.symlink(tmp_path / "target.fmu", tmp_path / "link.fmu")
    _refused(run("fmu", "--out", str(tmp_path / "link.fmu")), "is a symbolic link")
    os.mkfifo(tmp_path / "pipe.fmu")
    _refused(run("fmu", "--out", str(tmp_path / "pipe.fmu")), "not a regular file")
    (tmp_path / "f").write_text("a file")
    _refused(run("fmu", "--out", str(tmp_path / "f" / "p.fmu")), "is a file; give a folder")
    assert (tmp_path / "target.fmu").read_text() == "mine"


def test_tables_sharing_a_folder_keep_each_others_units(tmp_path):
    units = tmp_path / "units.csv"
    write_units(["case", "n", "C_r", "p_sc", "T_sc"], units)                 # a map
    write_units(["t", "M_lox", "p_sc"], units, extra={"M_lox": ("kg", "LOX in its vessel")})  # a mission
    u = pd.read_csv(units, dtype=str, keep_default_na=False)
    assert list(u["symbol"]) == ["case", "n", "C_r", "p_sc", "T_sc", "t", "M_lox"]
    assert u.set_index("symbol").loc["M_lox", "unit"] == "kg"
    assert u.set_index("symbol").loc["p_sc", "unit"] == "Pa"
    # the time series' units file (no display_unit column) merges the same way
    write_units_table(units, pd.DataFrame([{"symbol": "t", "unit": "s", "meaning": "time"},
                                           {"symbol": "x", "unit": "m", "meaning": "a length"}]))
    u = pd.read_csv(units, dtype=str, keep_default_na=False)
    assert list(u["symbol"]) == ["case", "n", "C_r", "p_sc", "T_sc", "t", "M_lox", "x"]
    assert u.set_index("symbol").loc["T_sc", "display_unit"] != ""        # the map's rows whole
    # a file there that is not a units table is replaced, not merged
    units.write_text("garbage\x00\n")
    write_units(["n"], units)
    assert list(pd.read_csv(units)["symbol"]) == ["n"]


def test_a_map_then_a_simulation_in_one_folder_keep_all_units(run, tmp_path):
    from cryothermal.experiments.scenario import EXAMPLES
    out = tmp_path / "both"
    r = run("map", "--speeds", "3000", "--torque-count", "2", "--workers", "1", "--out", str(out),
            "--progress", "never")
    assert r.returncode == 0, r.stderr
    map_rows = set(pd.read_csv(out / "units.csv")["symbol"])
    assert {"n", "C_r", "p_sc", "status"} <= map_rows
    sc = tmp_path / "sc.toml"
    sc.write_text((EXAMPLES / "torque_step.toml").read_text().replace("duration = 60.0", "duration = 1.0"))
    r = run("simulate", str(sc), "--out", str(out), "--no-plots", "--no-progress")
    assert r.returncode == 0, r.stderr
    rows = set(pd.read_csv(out / "units.csv")["symbol"])
    assert map_rows <= rows and {"t", "M_fuel"} <= rows
    assert (out / "map.csv").is_file() and (out / "timeseries.csv").is_file()


@pytest.mark.parametrize("kind", ["link", "fifo"])
def test_a_study_checkpoint_that_is_not_a_regular_file_is_refused(params, tmp_path, kind):
    """The API's checkpoint file: a link is never written through, a FIFO never opened."""
    from cryothermal.studies import sweeps
    from cryothermal.studies.validate import StudyInputError
    cp = tmp_path / "sw.checkpoint.jsonl"
    if kind == "link":
        (tmp_path / "elsewhere").write_text("mine")
        os.symlink(tmp_path / "elsewhere", cp)
        part = "is a symbolic link"
    else:
        os.mkfifo(cp)
        part = "is not a regular file"
    with pytest.raises(StudyInputError, match=part):
        sweeps.sweep_f(params, f=[1.3], points=["max_power"], checkpoint=cp, resume=True, progress="never")
    if kind == "link":
        assert (tmp_path / "elsewhere").read_text() == "mine"
