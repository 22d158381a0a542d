"""Faults of the environment: a worker process killed in the middle of a study (as the
out-of-memory killer would), runaway work asked for by a typing mistake. Nothing computed is
lost, the study completes or names what it lost, and a mistake is refused before any work."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import cryothermal as ct
from cryothermal.studies import sweeps
from cryothermal.studies.executor import MAX_LOSSES, ProcessExecutor, WorkerLost
from cryothermal.studies.tables import read_table
from cryothermal.studies.validate import MAX_ITEMS, MAX_POINTS, StudyInputError


def _die_once(item):
    """Square `item`; the first call for item 2 kills its own worker (SIGKILL)."""
    value, marker = item
    if value == 2 and not os.path.exists(marker):
        Path(marker).write_text("killed")
        os.kill(os.getpid(), signal.SIGKILL)
    return value * value


def _die_always(item):
    value, _ = item
    if value == 3:
        os.kill(os.getpid(), signal.SIGKILL)
    return value * value


def test_pool_survives_a_killed_worker(tmp_path):
    marker = str(tmp_path / "marker")
    with ProcessExecutor(2) as ex:
        got = {c.index: c for c in ex.imap_unordered(_die_once, [(v, marker) for v in range(8)])}
    assert Path(marker).exists()                     # a worker was killed
    assert sorted(got) == list(range(8))             # every item reported once
    assert all(c.error is None for c in got.values())
    assert [got[i].result for i in range(8)] == [v * v for v in range(8)]


def test_a_point_that_kills_every_worker_is_named_lost():
    with ProcessExecutor(2) as ex:
        got = {c.index: c for c in ex.imap_unordered(_die_always, [(v, "") for v in range(6)])}
    assert sorted(got) == list(range(6))
    assert isinstance(got[3].error, WorkerLost)
    assert f"died {MAX_LOSSES + 1} times" in str(got[3].error)
    assert all(got[i].result == i * i for i in range(6) if i != 3)


def test_map_completes_when_a_worker_is_killed(tmp_path):
    """The CLI's map, one worker killed with SIGKILL mid-study: every point, exit 0."""
    out = tmp_path / "map"
    args = [sys.executable, "-m", "cryothermal", "map", "--speed-count", "2", "--torque-count", "10",
            "--workers", "2", "--out", str(out), "--progress", "never"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    cp = out / "map.checkpoint.jsonl"
    killed = None
    t_end = time.monotonic() + 120
    while killed is None and proc.poll() is None and time.monotonic() < t_end:
        if cp.exists() and cp.read_text().count("\n") >= 2:
            kids = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
            pids = [int(p) for p in kids.stdout.split()]
            if pids:
                os.kill(pids[0], signal.SIGKILL)
                killed = pids[0]
        time.sleep(0.02)
    stdout, stderr = proc.communicate(timeout=300)
    assert killed is not None, "the study ended before a worker could be killed"
    assert proc.returncode == 0, stderr
    df = read_table(out / "map.csv")
    assert len(df) == 20
    assert (df["status"] == "ok").all(), df[df["status"] != "ok"][["n", "C_r", "error"]]


@pytest.mark.parametrize("kwargs, part", [
    ({"torque_count": 10**9}, f"torque levels 1000000000 is out of range; allowed [2, {MAX_ITEMS}]"),
    ({"speed_count": 5000}, f"number of speeds 5000 is out of range; allowed [1, {MAX_ITEMS}]"),
    ({"speed_count": 200, "torque_count": 200}, f"would compute 40000 points; allowed at most {MAX_POINTS}"),
    ({"torques": list(range(1, 2000))}, f"has more than {MAX_ITEMS} entries"),
])
def test_grids_refused_before_any_work(params, kwargs, part):
    t0 = time.process_time()
    with pytest.raises(StudyInputError, match=part.replace("[", r"\[").replace("]", r"\]")):
        sweeps.plan_map(params, **kwargs)
    assert time.process_time() - t0 < 30  # refused, not computed (a loose guard against runaway)


def test_cli_refuses_runaway(run, tmp_path):
    r = run("map", "--torque-count", "1000000000", "--out", str(tmp_path / "m"))
    assert r.returncode == 2 and "--torque-count: number of torque levels" in r.stderr
    r = run("map", "--workers", "1000", "--out", str(tmp_path / "m"))
    assert r.returncode == 2 and "--workers: number of worker processes 1000 is out of range" in r.stderr
    assert not (tmp_path / "m" / "map.csv").exists()


@pytest.mark.parametrize("args, part", [
    (["--rtol", "1"], "--rtol = 1 is out of range; allowed [1e-12, 0.01]"),
    (["--rtol", "1e-300"], "--rtol = 1e-300 is out of range"),
    (["--method", "rk4", "--dt", "100"], "--dt = 100 s is out of range; allowed (0, 1] s"),
    (["--method", "rk4"], "--method = 'rk4' needs --dt"),
    (["--output-interval", "1e-300"], "--output-interval = 1e-300 s would write"),
])
def test_simulate_options_checked_as_the_file_is(run, tmp_path, args, part):
    r = run("simulate", "torque_step", "--out", str(tmp_path / "s"), *args)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and part in r.stderr, r.stderr
    assert not (tmp_path / "s").exists()


def test_late_changes_are_said(tmp_path):
    sc = ct.load_scenario("torque_step").replace(duration=2.0)
    notes = sc.late_changes()
    assert len(notes) == 1 and "C_r changes at t = 5 s, after the end of the run" in notes[0]
    assert ct.load_scenario("torque_step").late_changes() == []


def test_exit_status_says_a_point_was_lost(run, tmp_path, monkeypatch):
    """A point lost by the executor (not a failure of the model): tables written, exit 1."""
    from fakes import Losing

    import cryothermal.studies.executor as ex_mod
    monkeypatch.setattr(ex_mod, "make_executor", lambda spec=None: Losing(1))
    r = run("map", "--speeds", "3000", "--torque-count", "3", "--out", str(tmp_path / "m"))
    assert r.returncode == 1, r.stderr
    assert "1 points failed for a reason outside the model" in r.stderr
    df = read_table(tmp_path / "m" / "map.csv")
    assert (df["status"] == "ok").sum() == 2 and len(df) == 3
