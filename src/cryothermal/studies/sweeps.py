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
* With ``checkpoint=PATH`` every finished point is kept on disk at once;
  ``resume=True`` reuses the points of that file computed with the same
  parameters and computes only the others (:mod:`~cryothermal.studies.checkpoint`).
* Bad arguments raise :class:`~cryothermal.studies.validate.StudyInputError`
  (an :class:`~cryothermal.errors.InputError`) naming the argument, the value
  and the allowed range, before any point is computed.

Several plans can run as one batch (:func:`run_plans`), which keeps every
core busy across studies; the report does so.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from ..parameters import Parameters, design_case
from ..plant import engine
from ..progress import ProgressBar
from ..units import rpm_to_rad_s
from . import validate as check
from .checkpoint import Checkpoint, ResumeStats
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
from .tables import build_frame

DESIGN_POINTS = ("min_power", "max_power", "average_power", "rated")


# ----------------------------------------------------------------------------- grids
#: the quantity each grid value is, in messages
F_WHAT = "compressor flow coefficient f"


def _f_value(argument: str, v, what: str = F_WHAT) -> float:
    return check.number(argument, v, what, lo=1.0, lo_open=True)


def f_grid(f_min: float = F_MIN, f_max: float = F_MAX, f_count: int = F_COUNT,
           values: Sequence[float] | None = None) -> list[float]:
    """Values of f: `values` if given, else `f_count` evenly spaced from `f_min` to `f_max`.

    Every f must be finite and above 1 (:class:`~cryothermal.studies.validate.StudyInputError`
    otherwise, naming the argument: ``f``, ``f_min``, ``f_max`` or ``f_count``).
    """
    if values is None:
        lo = _f_value("f_min", f_min, "lowest f of the sweep f_min")
        hi = _f_value("f_max", f_max, "highest f of the sweep f_max")
        k = check.count("f_count", f_count, "number of f values", 2)
        if not lo < hi:
            raise check.StudyInputError(("f_min", "f_max"), f"f range [{lo:g}, {hi:g}] is empty; "
                                                            f"f_min must be below f_max")
        values = np.round(np.linspace(lo, hi, k), 12)  # 1.15, not 1.1500000000000001
    return list(dict.fromkeys(_f_value("f", v) for v in check.items("f", _listed(values), "f values")))


def _listed(values):
    # a single number (or its text) stands for a list of one
    if isinstance(values, (str, bytes, int, float, np.number)):
        return [values]
    return values


def speed_grid(params: Parameters, speeds: Sequence[float] | None = None,
               speed_count: int | None = None) -> list[float]:
    """Engine speeds of the map: `speeds`, or `speed_count` evenly spaced over the
    engine's range, or (default) the speeds tabulated in its engine map."""
    lo, hi = engine.speed_range(params.engine_map)
    if speeds is None:
        if speed_count is None:
            return [float(v) for v in params.engine_map.n]
        k = check.count("speed_count", speed_count, "number of speeds", 1)
        return [float(v) for v in np.linspace(lo, hi, k)] if k > 1 else [float(hi)]
    out = [check.number("speeds", v, "engine speed n", lo=lo, hi=hi, unit="rpm",
                        fault="is outside the engine map")
           for v in check.items("speeds", _listed(speeds), "speeds")]
    return sorted(set(out))


def _fraction(params: Parameters, argument: str, v, what: str) -> float:
    # from the engine map's lowest tabulated load to full load
    lowest = float(params.engine_map.load[0])
    return check.number(argument, v, what, note="(the engine map's lowest load to full load)",
                        lo=lowest * (1 - 1e-12), hi=1.0)


def torque_fraction_grid(params: Parameters, min_fraction: float | None = TORQUE_MIN_FRACTION,
                         count: int = TORQUE_COUNT,
                         fractions: Sequence[float] | None = None) -> list[float]:
    """Torques as fractions of C_max(n): `fractions`, or `count` evenly spaced from
    `min_fraction` (None: the engine map's lowest tabulated load) to 1 (full load)."""
    if fractions is None:
        if min_fraction is None:
            min_fraction = float(params.engine_map.load[0])
        lo = _fraction(params, "torque_min_fraction", min_fraction,
                       "lowest torque as a fraction of C_max(n)")
        k = check.count("torque_count", count, "number of torque levels", 2)
        return sorted({float(v) for v in np.linspace(lo, 1.0, k)})
    out = [_fraction(params, "torque_fractions", v, "torque fraction of C_max(n)")
           for v in check.items("torque_fractions", _listed(fractions), "torque fractions")]
    return sorted(set(out))


def design_point(params: Parameters, point: str | Mapping) -> dict:
    """A named design point (``min_power``, ``max_power``, ...) or a dict with n and C_r."""
    if isinstance(point, Mapping):
        missing = [k for k in ("n", "C_r") if k not in point]
        if missing:
            raise check.StudyInputError("points", f"an operating point needs 'n' and 'C_r'; missing "
                                                  f"{', '.join(repr(k) for k in missing)}")
        d = {"n": check.number("points", point["n"], "engine speed n of the point"),
             "C_r": check.number("points", point["C_r"], "load torque C_r of the point")}
        d["point"] = str(point.get("point", point.get("name", f"{d['n']:g} rpm, {d['C_r']:.4g} N m")))
        return d
    if point not in DESIGN_POINTS:
        raise check.StudyInputError("points", f"unknown design point '{point}'; allowed: "
                                              f"{', '.join(DESIGN_POINTS)}")
    d = operating_range(params)[point]
    return {"n": float(d["n"]), "C_r": float(d["C_r"]), "point": point}


def design_points(params: Parameters, points: Sequence[str | Mapping]) -> list[dict]:
    """The operating points of an f sweep (each once, in the order given)."""
    if isinstance(points, (str, Mapping)):
        points = [points]
    seen: dict[str, dict] = {}
    for p in check.items("points", points, "design points"):
        d = design_point(params, p)
        seen.setdefault(d["point"], d)
    return list(seen.values())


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
    pts = design_points(params, points)
    key = params_key(params)
    tasks = []
    for p in pts:
        cmax = _c_max(params, p["n"])
        for v in fv:
            tasks.append(PointTask(len(tasks), params, key, p["n"], p["C_r"], v,
                                   {"case": case, "study": "sweep_f", "point": p["point"],
                                    "C_max": cmax}))
    return check.study_size(tasks, ("f", "f_count", "points"))


def min_useful_torque(params: Parameters, n: float) -> float:
    """Torque [N m] of the mission's minimum continuous useful power at speed `n` [rpm]."""
    P_shaft = params.mission.P_useful_min / params.mission.eta_gen
    return P_shaft / rpm_to_rad_s(n)


def plan_map(params: Parameters, speeds: Sequence[float] | None = None, *,
             speed_count: int | None = None, torque_min_fraction: float | None = TORQUE_MIN_FRACTION,
             torque_count: int = TORQUE_COUNT, torque_fractions: Sequence[float] | None = None,
             torques: Sequence[float] | None = None, f: float | None = None,
             case: str = "design", mission_floor: bool = False) -> list[PointTask]:
    """The tasks of the operating map: curves of constant speed over torque.

    At each speed `torque_count` torques run evenly from the lowest torque of
    the engine map (``torque_min_fraction C_max(n)``; None: the map's lowest
    tabulated load) to the full-load torque C_max(n), so the map spans the
    paper's whole torque-speed diagram.  Every point below the mission's
    minimum continuous power (2.5 kW useful, the paper's Table 1,
    :func:`min_useful_torque`) is computed and marked ``below_min_power = 1``
    in the table.  With `mission_floor` the lowest torque is instead raised to
    that power where it is higher.  With `torque_fractions` the torques are
    those fractions of C_max(n); with `torques`, the same absolute torques
    [N m] at every speed (points outside the map then fail and are recorded
    as such).
    """
    ns = speed_grid(params, speeds, speed_count)
    f = params.case.f if f is None else _f_value("f", f)
    mission_floor = check.flag("mission_floor", mission_floor)
    if torques is None:
        fr = torque_fraction_grid(params, torque_min_fraction, torque_count, torque_fractions)
    else:
        tq = sorted({check.number("torques", v, "load torque C_r", unit="N m")
                     for v in check.items("torques", _listed(torques), "torques")})
    key = params_key(params)
    tasks = []
    for n in ns:
        cmax = engine.C_max(params.engine_map, n)
        if torques is not None:
            levels = tq
        elif torque_fractions is None and mission_floor:
            # the mission's minimum continuous power (paper Table 1) or the fraction asked,
            # whichever is higher
            c_low = max(fr[0] * cmax, min_useful_torque(params, n))
            levels = list(np.linspace(c_low, cmax, len(fr)))
        else:
            levels = [x * cmax for x in fr]
        c_mission = min_useful_torque(params, n)
        for C in levels:
            tasks.append(PointTask(len(tasks), params, key, n, C, f,
                                   {"case": case, "study": "map", "point": f"{n:g} rpm", "C_max": cmax,
                                    "below_min_power": float(C < c_mission * (1 - 1e-9))}))
    return check.study_size(tasks, ("speeds", "speed_count", "torque_count"))


# ----------------------------------------------------------------------------- running
def open_checkpoint(checkpoint: str | Path | Checkpoint | None, resume: bool = False,
                    retry_failed: bool = False) -> Checkpoint | None:
    """The checkpoint of a run (None: no checkpoint), see :mod:`~cryothermal.studies.checkpoint`."""
    if isinstance(checkpoint, Checkpoint):
        return checkpoint
    resume, retry_failed = check.flag("resume", resume), check.flag("retry_failed", retry_failed)
    if checkpoint is None:
        if resume or retry_failed:
            raise check.StudyInputError("resume", "resuming needs the checkpoint of the earlier run: "
                                                  "give checkpoint=PATH (on the command line, --out DIR)")
        return None
    return Checkpoint(checkpoint, resume, retry_failed)


def run_tasks(tasks: Sequence[PointTask], executor: Executor | str | int | None = None,
              progress: bool | str | None = None, label: str = "points",
              checkpoint: Checkpoint | None = None, fn=solve_task,
              on_result: Callable[[int, PointResult], None] | None = None) -> tuple[list, bool]:
    """Solve every task; returns (results aligned with `tasks`, None where not computed; interrupted).

    A KeyboardInterrupt stops the run and is reported as ``interrupted = True``
    instead of being raised.  If the executor itself breaks down, the points
    it did not deliver are recorded as failed with its error.  With a
    `checkpoint`, the points it holds are reused (if it resumes) and every
    point is recorded in it as soon as it is finished; ``checkpoint.stats``
    then counts the points reused and computed.  `fn` computes one task (a
    picklable module-level function returning a PointResult; default
    :func:`~cryothermal.studies.executor.solve_task`).  `on_result(position,
    result)` is called in this thread with every result as it is in (those
    reused from the checkpoint first); it must not raise.
    """
    tasks = list(tasks)
    results: list[PointResult | None] = [None] * len(tasks)
    ProgressBar.check(progress)
    own = not isinstance(executor, Executor)
    ex = make_executor(executor)
    try:
        if checkpoint is not None:
            results = checkpoint.start(tasks)
        todo = [i for i, r in enumerate(results) if r is None]
        if on_result is not None:
            for i, r in enumerate(results):
                if r is not None:
                    on_result(i, r)
        if not todo:
            return results, False
        items = [tasks[i] for i in todo]
        reused = len(tasks) - len(todo)
        bar = ProgressBar(len(items), label + (f" ({reused} reused)" if reused else ""), progress)
        interrupted = False
        try:
            ex.prepare(items)
            it = ex.imap_unordered(fn, items)
            try:
                for c in it:
                    pos = todo[c.index]
                    t = tasks[pos]
                    if c.error is not None:
                        r = PointResult(t.index, FAILED, None,
                                        f"lost by the executor: {type(c.error).__name__}: {c.error}",
                                        type(c.error).__name__, transient=True)
                    else:
                        r = c.result
                    results[pos] = r
                    if checkpoint is not None:
                        checkpoint.record(t, r)
                    bar.update(r.status != OK)
                    if on_result is not None:
                        on_result(pos, r)
            finally:
                close = getattr(it, "close", None)
                if close is not None:
                    close()
        except KeyboardInterrupt:
            interrupted = True
        except Exception as exc:  # noqa: BLE001 (the executor broke down: keep what it delivered)
            msg = (f"not computed: the executor stopped ({type(exc).__name__}: "
                   f"{' '.join(str(exc).split())})")
            for i, t in enumerate(tasks):
                if results[i] is None:
                    results[i] = PointResult(t.index, FAILED, None, msg, type(exc).__name__,
                                             transient=True)
        finally:
            bar.close()
    finally:
        if own:
            ex.close()
    return results, interrupted


def run_plans(plans: Mapping[str, Sequence[PointTask]], executor: Executor | str | int | None = None,
              progress: bool | str | None = None, label: str = "points", *,
              checkpoint: str | Path | Checkpoint | None = None, resume: bool = False,
              retry_failed: bool = False, fn=solve_task,
              on_table: Callable[[str, pd.DataFrame], None] | None = None) -> dict[str, pd.DataFrame]:
    """Run several plans as one batch; one DataFrame per plan name.

    If the run is interrupted every table has ``attrs["interrupted"] = True``
    (a plan not reached at all has every row ``interrupted``).  With a
    `checkpoint` file every finished point is kept in it; with `resume` the
    points it already holds for the same parameters are reused and only the
    others computed (`retry_failed`: the failed ones too); see
    :mod:`~cryothermal.studies.checkpoint`.  What was reused and computed is in
    ``attrs["checkpoint"]`` (a dict of :class:`~cryothermal.studies.checkpoint.ResumeStats`).
    `on_table(name, table)` is called with the table of a plan as soon as its
    last point is in, while the other plans are still computed (the report
    draws its figures meanwhile); it must not raise.  The tables returned are
    built again at the end, with the same rows.
    """
    cp = open_checkpoint(checkpoint, resume, retry_failed)
    names = list(plans)
    flat = [t for k in names for t in plans[k]]
    hook = None if on_table is None else _table_hook(plans, on_table)
    results, interrupted = run_tasks(flat, executor, progress, label, cp, fn, hook)
    out, i = {}, 0
    for k in names:
        m = len(plans[k])
        df = build_frame(plans[k], results[i:i + m])
        df.attrs["interrupted"] = interrupted
        df.attrs["checkpoint"] = cp.stats.as_dict() if cp is not None else None
        out[k] = df
        i += m
    return out


def _table_hook(plans: Mapping[str, Sequence[PointTask]], on_table) -> Callable[[int, PointResult], None]:
    """An ``on_result`` for :func:`run_tasks` that calls ``on_table(name, table)`` when a plan is complete."""
    spans, start = [], 0
    for k, tasks in plans.items():
        spans.append((k, start, len(tasks)))
        start += len(tasks)
    owner = [j for j, (_, _, m) in enumerate(spans) for _ in range(m)]
    left = [m for _, _, m in spans]
    got: list[PointResult | None] = [None] * start

    def hook(pos: int, result: PointResult) -> None:
        got[pos] = result
        j = owner[pos]
        left[j] -= 1
        if left[j] == 0:
            k, i, m = spans[j]
            on_table(k, build_frame(plans[k], got[i:i + m]))

    return hook


def resume_stats(df: pd.DataFrame) -> ResumeStats | None:
    """What the run of a table did with its checkpoint (None: it had none)."""
    d = df.attrs.get("checkpoint")
    return ResumeStats(**d) if d else None


def sweep_f(params: Parameters | None = None, f: Sequence[float] | None = None, *,
            f_min: float = F_MIN, f_max: float = F_MAX, f_count: int = F_COUNT,
            points: Sequence[str | Mapping] = SWEEP_POINTS, case: str = "design",
            executor: Executor | str | int | None = None,
            progress: bool | str | None = None, checkpoint: str | Path | None = None,
            resume: bool = False, retry_failed: bool = False) -> pd.DataFrame:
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
    checkpoint : str or Path, optional
        File in which every finished point is kept at once (JSON lines), so that
        an interrupted run can be resumed; see :mod:`~cryothermal.studies.checkpoint`.
    resume : bool
        Reuse the points of `checkpoint` computed with the same parameters and
        compute only the others.
    retry_failed : bool
        With `resume`, compute again the points recorded as failed.

    Returns
    -------
    DataFrame
        One row per (point, f), ordered as planned; see :mod:`cryothermal.studies.tables`.
        ``attrs["checkpoint"]`` counts the points reused and computed.
    """
    params = design_case() if params is None else params
    tasks = plan_sweep_f(params, f, f_min=f_min, f_max=f_max, f_count=f_count, points=points, case=case)
    return run_plans({"sweep_f": tasks}, executor, progress, f"sweep-f {case}", checkpoint=checkpoint,
                     resume=resume, retry_failed=retry_failed)["sweep_f"]


def operating_map(params: Parameters | None = None, speeds: Sequence[float] | None = None, *,
                  speed_count: int | None = None, torque_min_fraction: float | None = TORQUE_MIN_FRACTION,
                  torque_count: int = TORQUE_COUNT, torque_fractions: Sequence[float] | None = None,
                  torques: Sequence[float] | None = None, f: float | None = None,
                  case: str = "design", executor: Executor | str | int | None = None,
                  progress: bool | str | None = None, mission_floor: bool = False,
                  checkpoint: str | Path | None = None, resume: bool = False,
                  retry_failed: bool = False) -> pd.DataFrame:
    """The operating map (paper's Figs 9-19): curves of constant speed over torque.

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (design case by default).
    speeds : sequence of float, optional
        Engine speeds [rpm]; default the engine map's tabulated speeds, or
        `speed_count` evenly spaced over its range.
    torque_min_fraction, torque_count : float or None, int
        `torque_count` torques from `torque_min_fraction` C_max(n) (None: the
        engine map's lowest load) to C_max(n).  Points below the mission's
        minimum continuous power are marked ``below_min_power``; with
        `mission_floor` the lowest torque is raised to that power instead.
    torque_fractions : sequence of float, optional
        Explicit fractions of C_max(n).
    torques : sequence of float, optional
        Explicit absolute torques [N m], the same at every speed.
    f : float, optional
        Compressor mass flow coefficient; the parameter set's by default.
    case, executor, progress, checkpoint, resume, retry_failed
        As in :func:`sweep_f`.
    """
    params = design_case() if params is None else params
    tasks = plan_map(params, speeds, speed_count=speed_count, torque_min_fraction=torque_min_fraction,
                     torque_count=torque_count, torque_fractions=torque_fractions, torques=torques,
                     f=f, case=case, mission_floor=mission_floor)
    return run_plans({"map": tasks}, executor, progress, f"map {case}", checkpoint=checkpoint,
                     resume=resume, retry_failed=retry_failed)["map"]


__all__ = ["F_COUNT", "F_MAX", "F_MIN", "SWEEP_POINTS", "TORQUE_COUNT", "TORQUE_MIN_FRACTION",
           "design_point", "design_points", "f_grid", "min_useful_torque", "open_checkpoint",
           "operating_map", "plan_map", "plan_sweep_f", "resume_stats", "run_plans", "run_tasks",
           "speed_grid", "sweep_f", "torque_fraction_grid"]
