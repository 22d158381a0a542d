"""The paper's stationary studies: the f sweep (Figs 6-8) and the operating map (Figs 9-19).

Each study is a grid of independent stationary points.  A study first makes
its *plan* — a list of :class:`~cryothermal.studies.executor.PointTask` — then
runs it through an executor (a local process pool by default; see
:mod:`cryothermal.studies.executor`) and returns a pandas DataFrame, one row
per point, columns named by symbol in SI units (:mod:`cryothermal.studies.tables`).

* A point that fails (outside the map, infeasible, not converged) does not
  stop the study: its row has ``status = "failed"`` and the reason in ``error``.
* An interrupt (Ctrl-C) stops handing out points; the study returns the rows
  computed so far, the others with ``status = "interrupted"``, and sets
  ``df.attrs["interrupted"] = True`` so that callers can still write a
  complete table and report and then stop.

Several plans can run as one batch (:func:`run_plans`), which keeps every
core busy across studies; the report does so.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..errors import InputError
from ..parameters import Parameters, design_case
from ..plant import engine
from .defaults import F_COUNT, F_MAX, F_MIN, SWEEP_POINTS, TORQUE_COUNT, TORQUE_MIN_FRACTION
from .design_points import operating_range
from .executor import (
    FAILED,
    OK,
    Executor,
    PointResult,
    PointTask,
    make_executor,
    params_key,
    solve_task,
)
from .progress import ProgressBar
from .tables import build_frame

DESIGN_POINTS = ("min_power", "max_power", "average_power", "rated")


# ----------------------------------------------------------------------------- grids
def f_grid(f_min: float = F_MIN, f_max: float = F_MAX, f_count: int = F_COUNT,
           values: Sequence[float] | None = None) -> list[float]:
    """Values of f: `values` if given, else `f_count` evenly spaced from `f_min` to `f_max`."""
    if values is None:
        if not (isinstance(f_count, (int, np.integer)) and f_count >= 2):
            raise InputError(f"number of f values {f_count} is out of range; allowed >= 2")
        if not (math.isfinite(f_min) and math.isfinite(f_max) and f_min < f_max):
            raise InputError(f"f range [{f_min:g}, {f_max:g}] is empty; f_min must be below f_max")
        values = np.linspace(f_min, f_max, int(f_count))
    out = [float(v) for v in values]
    if not out:
        raise InputError("the list of f values is empty")
    for v in out:
        if not (math.isfinite(v) and v > 1.0):
            raise InputError(f"compressor flow coefficient f = {v:g} is out of range; allowed (1, inf)")
    return out


def speed_grid(params: Parameters, speeds: Sequence[float] | None = None,
               speed_count: int | None = None) -> list[float]:
    """Engine speeds of the map: `speeds`, or `speed_count` evenly spaced over the
    engine's range, or (default) the speeds tabulated in its engine map."""
    lo, hi = engine.speed_range(params.engine_map)
    if speeds is None:
        if speed_count is None:
            speeds = [float(v) for v in params.engine_map.n]
        else:
            if not (isinstance(speed_count, (int, np.integer)) and speed_count >= 1):
                raise InputError(f"number of speeds {speed_count} is out of range; allowed >= 1")
            speeds = list(np.linspace(lo, hi, int(speed_count))) if speed_count > 1 else [hi]
    out = sorted({float(v) for v in speeds})
    if not out:
        raise InputError("the list of speeds is empty")
    for v in out:
        if not (math.isfinite(v) and lo <= v <= hi):
            raise InputError(f"engine speed n = {v:g} rpm is outside the engine map; "
                             f"allowed [{lo:g}, {hi:g}] rpm")
    return out


def torque_fraction_grid(params: Parameters, min_fraction: float = TORQUE_MIN_FRACTION,
                         count: int = TORQUE_COUNT,
                         fractions: Sequence[float] | None = None) -> list[float]:
    """Torques as fractions of C_max(n): `fractions`, or `count` evenly spaced from
    `min_fraction` to 1 (full load)."""
    lowest = float(params.engine_map.load[0])
    if fractions is None:
        if not (isinstance(count, (int, np.integer)) and count >= 2):
            raise InputError(f"number of torque levels {count} is out of range; allowed >= 2")
        fractions = np.linspace(min_fraction, 1.0, int(count))
    out = sorted({float(v) for v in fractions})
    if not out:
        raise InputError("the list of torque fractions is empty")
    for v in out:
        if not (math.isfinite(v) and lowest * (1 - 1e-12) <= v <= 1.0):
            raise InputError(f"torque fraction {v:g} of C_max(n) is out of range; allowed "
                             f"[{lowest:g}, 1] (the engine map's lowest load to full load)")
    return out


def design_point(params: Parameters, point: str | Mapping) -> dict:
    """A named design point (``min_power``, ``max_power``, ...) or a dict with n and C_r."""
    if isinstance(point, Mapping):
        try:
            d = {"n": float(point["n"]), "C_r": float(point["C_r"])}
        except KeyError as exc:
            raise InputError(f"an operating point needs 'n' and 'C_r'; missing {exc}") from None
        d["point"] = str(point.get("point", point.get("name", f"{d['n']:g} rpm, {d['C_r']:.4g} N m")))
        return d
    if point not in DESIGN_POINTS:
        raise InputError(f"unknown design point '{point}'; allowed: {', '.join(DESIGN_POINTS)}")
    d = operating_range(params)[point]
    return {"n": float(d["n"]), "C_r": float(d["C_r"]), "point": point}


# ----------------------------------------------------------------------------- plans
def _c_max(params: Parameters, n: float) -> float:
    try:
        return engine.C_max(params.engine_map, n)
    except InputError:
        return math.nan


def plan_sweep_f(params: Parameters, f: Sequence[float] | None = None, *,
                 f_min: float = F_MIN, f_max: float = F_MAX, f_count: int = F_COUNT,
                 points: Sequence[str | Mapping] = SWEEP_POINTS, case: str = "design") -> list[PointTask]:
    """The tasks of an f sweep: every f at every operating point."""
    fv = f_grid(f_min, f_max, f_count, f)
    pts = [design_point(params, p) for p in points]
    if not pts:
        raise InputError("the f sweep needs at least one operating point")
    key = params_key(params)
    tasks = []
    for p in pts:
        cmax = _c_max(params, p["n"])
        for v in fv:
            tasks.append(PointTask(len(tasks), params, key, p["n"], p["C_r"], v,
                                   {"case": case, "study": "sweep_f", "point": p["point"],
                                    "C_max": cmax}))
    return tasks


def min_useful_torque(params: Parameters, n: float) -> float:
    """Torque [N m] of the mission's minimum continuous useful power at speed `n` [rpm]."""
    P_shaft = params.mission.P_useful_min / params.mission.eta_gen
    return P_shaft / (n * 2.0 * math.pi / 60.0)


def plan_map(params: Parameters, speeds: Sequence[float] | None = None, *,
             speed_count: int | None = None, torque_min_fraction: float = TORQUE_MIN_FRACTION,
             torque_count: int = TORQUE_COUNT, torque_fractions: Sequence[float] | None = None,
             torques: Sequence[float] | None = None, f: float | None = None,
             case: str = "design", mission_floor: bool = True) -> list[PointTask]:
    """The tasks of the operating map: curves of constant speed over torque.

    At each speed `torque_count` torques run evenly from the lowest useful
    torque to the full-load torque C_max(n).  The lowest useful torque is
    ``torque_min_fraction C_max(n)`` or, if higher and `mission_floor` is set,
    the torque of the mission's minimum continuous power (2.5 kW useful in the
    paper's Table 1, :func:`min_useful_torque`).  With `torque_fractions` the
    torques are those fractions of C_max(n); with `torques`, the same absolute
    torques [N m] at every speed (points outside the map then fail and are
    recorded as such).
    """
    ns = speed_grid(params, speeds, speed_count)
    f = params.case.f if f is None else float(f_grid(values=[f])[0])
    if torques is None:
        fr = torque_fraction_grid(params, torque_min_fraction, torque_count, torque_fractions)
    else:
        tq = sorted({float(v) for v in torques})
        if not tq or not all(math.isfinite(v) for v in tq):
            raise InputError("the list of torques must hold finite numbers [N m]")
    key = params_key(params)
    tasks = []
    for n in ns:
        cmax = engine.C_max(params.engine_map, n)
        if torques is not None:
            levels = tq
        elif torque_fractions is None and mission_floor:
            # lowest useful torque: the mission's minimum continuous power (paper Table 1),
            # below which the plant does not run, or the fraction asked, whichever is higher
            c_low = max(fr[0] * cmax, min_useful_torque(params, n))
            levels = list(np.linspace(c_low, cmax, len(fr)))
        else:
            levels = [x * cmax for x in fr]
        for C in levels:
            tasks.append(PointTask(len(tasks), params, key, n, C, f,
                                   {"case": case, "study": "map", "point": f"{n:g} rpm", "C_max": cmax}))
    return tasks


# ----------------------------------------------------------------------------- running
def run_tasks(tasks: Sequence[PointTask], executor: Executor | str | int | None = None,
              progress: bool | str | None = None, label: str = "points") -> tuple[list, bool]:
    """Solve every task; returns (results aligned with `tasks`, None where not computed; interrupted).

    A KeyboardInterrupt stops the run and is reported as ``interrupted = True``
    instead of being raised.  If the executor itself breaks down, the points
    it did not deliver are recorded as failed with its error.
    """
    tasks = list(tasks)
    results: list[PointResult | None] = [None] * len(tasks)
    if not tasks:
        return results, False
    own = not isinstance(executor, Executor)
    ex = make_executor(executor)
    bar = ProgressBar(len(tasks), label, progress)
    interrupted = False
    try:
        ex.prepare(tasks)
        it = ex.imap_unordered(solve_task, tasks)
        try:
            for c in it:
                t = tasks[c.index]
                if c.error is not None:
                    r = PointResult(t.index, FAILED, None,
                                    f"lost by the executor: {type(c.error).__name__}: {c.error}",
                                    type(c.error).__name__)
                else:
                    r = c.result
                results[c.index] = r
                bar.update(r.status != OK)
        finally:
            close = getattr(it, "close", None)
            if close is not None:
                close()
    except KeyboardInterrupt:
        interrupted = True
    except Exception as exc:  # noqa: BLE001 (the executor broke down: keep what it delivered)
        msg = f"not computed: the executor stopped ({type(exc).__name__}: {' '.join(str(exc).split())})"
        for i, t in enumerate(tasks):
            if results[i] is None:
                results[i] = PointResult(t.index, FAILED, None, msg, type(exc).__name__)
    finally:
        bar.close()
        if own:
            ex.close()
    return results, interrupted


def run_plans(plans: Mapping[str, Sequence[PointTask]], executor: Executor | str | int | None = None,
              progress: bool | str | None = None, label: str = "points") -> dict[str, pd.DataFrame]:
    """Run several plans as one batch; one DataFrame per plan name.

    If the run is interrupted every table has ``attrs["interrupted"] = True``
    (a plan not reached at all has every row ``interrupted``).
    """
    names = list(plans)
    flat = [t for k in names for t in plans[k]]
    results, interrupted = run_tasks(flat, executor, progress, label)
    out, i = {}, 0
    for k in names:
        m = len(plans[k])
        df = build_frame(plans[k], results[i:i + m])
        df.attrs["interrupted"] = interrupted
        out[k] = df
        i += m
    return out


def sweep_f(params: Parameters | None = None, f: Sequence[float] | None = None, *,
            f_min: float = F_MIN, f_max: float = F_MAX, f_count: int = F_COUNT,
            points: Sequence[str | Mapping] = SWEEP_POINTS, case: str = "design",
            executor: Executor | str | int | None = None,
            progress: bool | str | None = None) -> pd.DataFrame:
    """The f sweep (paper's Figs 6-8) at the minimum- and maximum-power points.

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (design case by default).
    f : sequence of float, optional
        Values of f; else `f_count` values from `f_min` to `f_max`.
    points : sequence
        Design point names (``min_power``, ``max_power``, ``average_power``,
        ``rated``) or dicts ``{"point": label, "n": rpm, "C_r": N m}``.
    case : str
        Label of the parameter case in the table.
    executor : Executor, str or int, optional
        Where points are computed (see :func:`~cryothermal.studies.executor.make_executor`).
    progress : bool or str, optional
        Progress bar on stderr: ``"auto"`` (default: if a terminal), ``"always"``, ``"never"``.

    Returns
    -------
    DataFrame
        One row per (point, f), ordered as planned; see :mod:`cryothermal.studies.tables`.
    """
    params = design_case() if params is None else params
    tasks = plan_sweep_f(params, f, f_min=f_min, f_max=f_max, f_count=f_count, points=points, case=case)
    return run_plans({"sweep_f": tasks}, executor, progress, f"sweep-f {case}")["sweep_f"]


def operating_map(params: Parameters | None = None, speeds: Sequence[float] | None = None, *,
                  speed_count: int | None = None, torque_min_fraction: float = TORQUE_MIN_FRACTION,
                  torque_count: int = TORQUE_COUNT, torque_fractions: Sequence[float] | None = None,
                  torques: Sequence[float] | None = None, f: float | None = None,
                  case: str = "design", executor: Executor | str | int | None = None,
                  progress: bool | str | None = None, mission_floor: bool = True) -> pd.DataFrame:
    """The operating map (paper's Figs 9-19): curves of constant speed over torque.

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (design case by default).
    speeds : sequence of float, optional
        Engine speeds [rpm]; default the engine map's tabulated speeds, or
        `speed_count` evenly spaced over its range.
    torque_min_fraction, torque_count : float, int
        `torque_count` torques from `torque_min_fraction` C_max(n) to C_max(n).
        The lowest torque is raised to that of the mission's minimum continuous
        power where that is higher, unless `mission_floor` is False.
    torque_fractions : sequence of float, optional
        Explicit fractions of C_max(n).
    torques : sequence of float, optional
        Explicit absolute torques [N m], the same at every speed.
    f : float, optional
        Compressor mass flow coefficient; the parameter set's by default.
    case, executor, progress
        As in :func:`sweep_f`.
    """
    params = design_case() if params is None else params
    tasks = plan_map(params, speeds, speed_count=speed_count, torque_min_fraction=torque_min_fraction,
                     torque_count=torque_count, torque_fractions=torque_fractions, torques=torques,
                     f=f, case=case, mission_floor=mission_floor)
    return run_plans({"map": tasks}, executor, progress, f"map {case}")["map"]


__all__ = ["F_COUNT", "F_MAX", "F_MIN", "SWEEP_POINTS", "TORQUE_COUNT", "TORQUE_MIN_FRACTION",
           "design_point", "f_grid", "min_useful_torque", "operating_map", "plan_map",
           "plan_sweep_f", "run_plans", "run_tasks", "speed_grid", "sweep_f", "torque_fraction_grid"]
