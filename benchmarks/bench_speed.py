"""Exact property path (CoolProp HEOS) against the fast one (tables), side by side.

Run: ``python benchmarks/bench_speed.py [--repeat N] [--mission-hours H] [--only NAME ...]``.
Prints one row per case: the exact path's time, the tables', their ratio and the
goal for the fast path.  All measured in this one run; the machine is shared, so
compare the ratios.  Wall-clock times (``--clock cpu``: the process's CPU time for
the in-process cases); the stationary points and evaluations are medians of
``--repeat`` runs on a warm model.

Cases: a stationary point at each design point, one right-hand-side evaluation (the
model's full ``evaluate``, cold and warm-started, and on the tables the integrators'
compiled right-hand side, :mod:`cryothermal.wiring_kernel`, warm-started),
``cryothermal report`` (design case and variant, all cores), one simulated hour after
a torque step and a mission profile of ``--mission-hours`` (average LOX valve, with
each integrator of ``--methods``: scipy's BDF and SUNDIALS CVODE by default), and the
start of the command line (``cryothermal --version``).  For the runs a second table
gives each integrator's time, its count of right-hand-side evaluations (the
integrator's own, without the output rows' evaluations) and the ratio BDF / CVODE.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace

import cryothermal as ct
from cryothermal.experiments import Scenario, Signal
from cryothermal.model import WARM_KEYS
from cryothermal.simulation import simulate
from cryothermal.states import index
from cryothermal.studies.design_points import operating_range
from cryothermal.wiring_kernel import CompiledRHS

PATHS = ("exact", "tables")
#: integrators timed on the runs
METHODS = ("bdf", "cvode")
#: the clock of the in-process cases (``--clock``); the command-line cases are timed on the wall
CLOCK = [time.perf_counter]
#: goals of the fast path [s]
GOALS = {"point": 10e-3, "evaluation": 50e-6, "report": 6.0, "hour": 0.5, "mission": 15.0,
         "version": 0.5}


def _median(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = CLOCK[0]()
        fn()
        times.append(CLOCK[0]() - t0)
    return statistics.median(times)


def bench_points(path: str, repeat: int) -> dict[str, float]:
    params = ct.design_case()
    model = ct.CryothermalModel(params, path)
    d = operating_range(params)
    out = {}
    for key in ("max_power", "min_power", "average_power"):
        n, C = d[key]["n"], d[key]["C_r"]
        ct.solve_stationary(model, n, C)  # warm-up (numba kernels loaded from their cache)
        out[f"point {key}"] = _median(lambda n=n, C=C: ct.solve_stationary(model, n, C), repeat)
    r = ct.solve_stationary(model, d["max_power"]["n"], d["max_power"]["C_r"])
    out["evaluation"] = _median(lambda: model.rhs(0.0, r.x, r.inputs), 10 * repeat)
    # as in a run: warm-started from the evaluation at a state 1e-4 away (the compressor's
    # pressures moved, so the OSH sees the change)
    x1 = r.x.copy()
    for k in ("p_c", "p_sc"):
        x1[index(k)] *= 1.0 + 1e-4
    a = model.evaluate(x1, r.inputs)
    warm = {k: a[k] for k in WARM_KEYS}
    out["evaluation, warm start"] = _median(lambda: model.evaluate(r.x, r.inputs, warm=warm),
                                            10 * repeat)
    # the integrators' right-hand side (PlantODE.f): on the tables the whole evaluation in one
    # compiled kernel (wiring_kernel), warm-started the same way; on the exact path the Python
    rhs = CompiledRHS.for_model(model)
    if rhs is not None and rhs(r.x, r.inputs, warm) is not None:
        out["right-hand side, compiled, warm"] = _median(lambda: rhs(r.x, r.inputs, warm),
                                                         10 * repeat)
    return out


def _cli(args: list[str]) -> float:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "cryothermal", *args], check=True, env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def bench_report(path: str) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        return _cli(["report", "--out", tmp, "--properties", path, "--progress", "never"])


def _run(path: str, sc: Scenario, method: str = "bdf") -> tuple[float, int]:
    """Wall time [s] of the run and its integrator's count of right-hand-side evaluations.

    A 10 s run of the same scenario first, not timed: the compiled kernels are loaded from
    numba's cache once per process, and that load is not the run's cost.
    """
    model = ct.CryothermalModel(ct.design_case(), path)
    sc = replace(sc, solver=replace(sc.solver, method=method))
    simulate(replace(sc, duration=10.0), model=model, progress=False)
    t0 = CLOCK[0]()
    res = simulate(sc, model=model, progress=False)
    dt = CLOCK[0]() - t0
    if res.status != "completed":
        print(f"  ({path}, {method}: {sc.name} ended early: {res.message})", file=sys.stderr)
    return dt, int(res.trajectory.stats["n_eval"])


def torque_step_hour() -> Scenario:
    """One hour after a torque step 30 -> 33 N m at 2400 rpm."""
    return Scenario(name="hour", duration=3600.0,
                    inputs={"n_set": Signal.constant(2400.0),
                            "C_r": Signal.from_changes(30.0, steps=[(10.0, 33.0)])},
                    lox_valve="average")


def mission(hours: float) -> Scenario:
    """A daily cycle of the paper's powers (Table 1): 12 h at 2.5 kW, 8 h at 7.5 kW, 4 h at
    12 kW useful (the design points of the shipped auv_profile), one-minute ramps.

    Limits are warnings: the shipped LOX and CO2 vessels are sized for less than 240 h.
    """
    levels = [(0.0, 1500.0, 17.30), (12.0, 2250.0, 34.60), (20.0, 3000.0, 41.50)]
    n_ramps, C_ramps = [], []
    for day in range(int(hours // 24.0) + 1):
        for h, n, C in levels:
            t = (day * 24.0 + h) * 3600.0
            if 0.0 < t < hours * 3600.0 - 60.0:
                n_ramps.append((t, t + 60.0, n))
                C_ramps.append((t, t + 60.0, C))
    limits = dict.fromkeys(("lox_exhausted", "co2_full", "co2_freeze", "coil_frost", "compressor_limit",
                            "ocv_saturated"), "warn")
    return Scenario(name="mission", duration=hours * 3600.0,
                    inputs={"n_set": Signal.from_changes(1500.0, ramps=n_ramps),
                            "C_r": Signal.from_changes(17.30, ramps=C_ramps)},
                    lox_valve="average", limits=limits)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--mission-hours", type=float, default=240.0)
    ap.add_argument("--paths", nargs="*", default=list(PATHS), choices=PATHS,
                    help="property paths to time (a ratio needs both)")
    ap.add_argument("--only", nargs="*", default=None,
                    help="some of: point evaluation report hour mission version")
    ap.add_argument("--methods", nargs="*", default=list(METHODS), choices=METHODS,
                    help="integrators for the hour and mission runs (a ratio needs both)")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                    help="time the in-process cases on the wall clock or as this process's CPU "
                         "time (steadier on a shared machine)")
    a = ap.parse_args()
    if a.clock == "cpu":
        CLOCK[0] = time.process_time
    want = set(a.only or GOALS)
    rows: dict[str, dict[str, float]] = {}
    runs: dict[tuple[str, str], dict[str, tuple[float, int]]] = {}
    for path in a.paths:
        if want & {"point", "evaluation"}:
            for k, v in bench_points(path, a.repeat).items():
                _record(rows, k, path, v)
        if "report" in want:
            _record(rows, "report (design + variant)", path, bench_report(path))
        cases = []
        if "hour" in want:
            cases.append(("1 h after a torque step", torque_step_hour()))
        if "mission" in want:
            cases.append((f"{a.mission_hours:g} h mission", mission(a.mission_hours)))
        for name, sc in cases:
            for method in a.methods:
                t, n_eval = _run(path, sc, method)
                runs.setdefault((name, path), {})[method] = (t, n_eval)
                _record(rows, f"{name} [{method}]", path, t)
    if "version" in want:
        for p in a.paths:
            _record(rows, "cryothermal --version", p, _cli(["--version"]))
    goal_of = {"point": "point", "evaluation": "evaluation", "right-hand side": "evaluation",
               "report": "report",
               "1 h": "hour", "mission": "mission", "cryothermal": "version"}
    print(f"{'case':<34} {'exact':>10} {'tables':>10} {'ratio':>7} {'goal':>9}")
    for name, t in rows.items():
        goal = next((GOALS[g] for k, g in goal_of.items() if name.startswith(k) or k in name), None)
        e, f = t.get("exact"), t.get("tables")
        ratio = f"{e / f:6.1f}x" if e and f else ""
        print(f"{name:<34} {_fmt(e):>10} {_fmt(f):>10} {ratio:>7} {_fmt(goal):>9}")
    if runs:
        _print_runs(runs, a.methods)


def _print_runs(runs: dict, methods: list[str]) -> None:
    """The integrators side by side: wall time, right-hand-side evaluations, ratio to the last."""
    print()
    head = "".join(f" {m + ' time':>11} {m + ' evals':>11}" for m in methods)
    ratio = f" {methods[0] + '/' + methods[-1]:>12}" if len(methods) > 1 else ""
    print(f"{'run':<34} {'path':>6}{head}{ratio}")
    for (name, path), by in runs.items():
        cells = "".join(f" {_fmt(by[m][0]):>11} {by[m][1]:>11d}" for m in methods)
        r = ""
        if len(methods) > 1:
            (t0, n0), (t1, n1) = by[methods[0]], by[methods[-1]]
            r = f" {t0 / t1:5.2f}x {n0 / n1:4.2f}x"
        print(f"{name:<34} {path:>6}{cells}{r}")


def _record(rows: dict, name: str, path: str, t: float) -> None:
    """Keep a time and print it on stderr at once (a long run shows its progress)."""
    rows.setdefault(name, {})[path] = t
    print(f"  {name} [{path}]: {_fmt(t)}", file=sys.stderr, flush=True)


def _fmt(s: float | None) -> str:
    if s is None:
        return ""
    if s < 1e-3:
        return f"{s * 1e6:.0f} us"
    if s < 1.0:
        return f"{s * 1e3:.1f} ms"
    return f"{s:.2f} s"


if __name__ == "__main__":
    main()
