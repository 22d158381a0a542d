"""Linear analysis over the operating map: modes, loop margins and a SIMC gain schedule.

The grid is the operating map's (:func:`~cryothermal.studies.sweeps.plan_map`);
each point is computed by :func:`linear_task` on any executor, with the
checkpoints of the other studies (:func:`~cryothermal.studies.sweeps.run_plans`).
A point's row holds the eigenvalues of the closed-loop A (``eig_re_i``,
``eig_im_i``, slowest first), the slowest and the least-damped mode, each loop's
upper and lower gain margins [dB], phase margin [deg] and gain crossover [rad/s],
whether it is below the targets (6 dB, 30 deg; ``flag_<actuator>``), the SIMC
gains of :mod:`cryothermal.analysis.tuning` and the margins with those gains
(``sched_*``).  The closed-loop time constants the schedule keeps are the
design gains' at the maximum-power point.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..analysis.loops import GM_TARGET_DB, LOOPS, PM_TARGET_DEG, loops
from ..analysis.modes import least_damped, modes, slowest
from ..analysis.tuning import design_tau_c, schedule_gains
from ..errors import CryothermalError
from ..parameters import Parameters, design_case
from ..solvers import solve_stationary
from .design_points import operating_range
from .executor import FAILED, OK, Executor, PointResult, PointTask, model_for
from .sweeps import plan_map, run_plans

ACTS = tuple(act for _, act, _ in LOOPS)


def _loop_values(ls, prefix: str = "") -> dict:
    out = {}
    for lp in ls.loops:
        a = lp.actuator
        out.update({f"{prefix}gm_db_{a}": lp.gm_db, f"{prefix}gm_low_db_{a}": lp.gm_low_db,
                    f"{prefix}pm_{a}": lp.pm, f"{prefix}w_gc_{a}": lp.w_gc,
                    f"{prefix}flag_{a}": float(lp.flagged)})
    return out


def analyse_point(model, n: float, C_r: float, f: float, tau_c: dict) -> dict:
    """Every value of one point of the linear map (see the module docstring)."""
    point = solve_stationary(model, n, C_r, f)
    ls = loops(model, point)
    ms = modes(ls.closed.sys)
    v = {"P_engine": point["P_engine"], "agreement": ls.closed.agreement}
    for i, m in enumerate(sorted((m for m in ms for _ in range(1 + (m.eigenvalue.imag != 0))),
                                 key=lambda m: -m.eigenvalue.real)):
        v[f"eig_re_{i}"], v[f"eig_im_{i}"] = m.eigenvalue.real, m.eigenvalue.imag
    s, ld = slowest(ms), least_damped(ms)
    v.update(slow_re=s.eigenvalue.real, slow_tau=s.time_constant, ld_damping=ld.damping,
             ld_re=ld.eigenvalue.real, ld_im=ld.eigenvalue.imag)
    v.update(_loop_values(ls))
    gains = schedule_gains(ls, tau_c)
    v.update(gains)
    tuned = model_for(model.p.replace(controllers=gains))
    v.update(_loop_values(loops(tuned, solve_stationary(tuned, n, C_r, f)), "sched_"))
    return {k: float(x) for k, x in v.items()}


def linear_task(task: PointTask) -> PointResult:
    """One point of the linear map (a failure is returned with its reason, never raised)."""
    import time
    t0 = time.perf_counter()
    try:
        tau_c = {k[6:]: float(x) for k, x in task.tags.items() if k.startswith("tau_c_")}
        values = analyse_point(model_for(task.params, task.params_key), task.n, task.C_r, task.f, tau_c)
        return PointResult(task.index, OK, values, seconds=time.perf_counter() - t0)
    except (CryothermalError, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        return PointResult(task.index, FAILED, None, " ".join(str(exc).split()), type(exc).__name__,
                           time.perf_counter() - t0)


def reference_tau_c(params: Parameters) -> dict:
    """Closed-loop time constants of the design gains at the maximum-power point [s]."""
    d = operating_range(params)["max_power"]
    model = model_for(params)
    return design_tau_c(loops(model, solve_stationary(model, d["n"], d["C_r"])))


def linear_map(params: Parameters | None = None, speeds: Sequence[float] | None = None, *,
               torque_count: int = 4, executor: Executor | str | int | None = None,
               progress: bool | str | None = None, checkpoint: str | Path | None = None,
               resume: bool = False, retry_failed: bool = False) -> pd.DataFrame:
    """The linear map study: one row per operating point (see the module docstring).

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (design case by default).
    speeds : sequence of float, optional
        Engine speeds [rpm] (default: the engine map's).
    torque_count : int
        Torques per speed, from the mission's lowest useful torque to full load.
    executor, progress, checkpoint, resume, retry_failed
        As in :func:`~cryothermal.studies.sweeps.operating_map`.
    """
    params = design_case() if params is None else params
    tau_c = {f"tau_c_{k}": v for k, v in reference_tau_c(params).items()}
    tasks = [PointTask(t.index, t.params, t.params_key, t.n, t.C_r, t.f,
                       {**t.tags, "study": "linear_map", **tau_c})
             for t in plan_map(params, speeds, torque_count=torque_count, case="design")]
    return run_plans({"linear_map": tasks}, executor, progress, "linear map", checkpoint=checkpoint,
                     resume=resume, retry_failed=retry_failed, fn=linear_task)["linear_map"]


def flagged(df: pd.DataFrame, prefix: str = "") -> pd.DataFrame:
    """The points and loops whose margins are below the targets."""
    rows = []
    for _, r in df[df["status"] == OK].iterrows():
        for name, act, _ in LOOPS:
            if r.get(f"{prefix}flag_{act}", 0.0) > 0.5:
                rows.append({"n": r["n"], "C_r": r["C_r"], "loop": name,
                             "gm_db": r[f"{prefix}gm_db_{act}"], "gm_low_db": r[f"{prefix}gm_low_db_{act}"],
                             "pm": r[f"{prefix}pm_{act}"]})
    return pd.DataFrame(rows, columns=["n", "C_r", "loop", "gm_db", "gm_low_db", "pm"])


def _by_speed(ax, df: pd.DataFrame, y: str, scale=lambda v: v, flag: str | None = None) -> None:
    for n, g in df.groupby("n"):
        g = g.sort_values("C_r")
        ax.plot(g["C_r"], scale(g[y]), marker="o", ms=3, label=f"{n:.0f} rpm")
        if flag is not None:
            bad = g[g[flag] > 0.5]
            ax.plot(bad["C_r"], scale(bad[y]), "x", color="red", ms=8)


def mode_figure(df: pd.DataFrame) -> Figure:
    """Slowest mode's time constant and least-damped mode's damping against torque, per speed."""
    ok = df[df["status"] == OK]
    fig = Figure(figsize=(8.0, 3.6))
    a1, a2 = fig.subplots(1, 2)
    _by_speed(a1, ok, "slow_tau", lambda v: v / 3600.0)
    a1.set_ylabel("slowest mode time constant [h]")
    _by_speed(a2, ok, "ld_damping")
    a2.set_ylabel("least damping ratio [-]")
    for a in (a1, a2):
        a.set_xlabel("load torque C_r [N m]")
        a.grid(True, lw=0.3)
    a1.legend(fontsize=7)
    fig.tight_layout()
    return fig


def margin_figure(df: pd.DataFrame, prefix: str = "") -> Figure:
    """Each loop's phase margin and lower gain margin against torque, per speed; flags in red."""
    ok = df[df["status"] == OK]
    fig = Figure(figsize=(11.0, 5.2))
    axes = fig.subplots(2, len(LOOPS))
    for j, (name, act, _) in enumerate(LOOPS):
        _by_speed(axes[0, j], ok, f"{prefix}pm_{act}", flag=f"{prefix}flag_{act}")
        axes[0, j].axhline(PM_TARGET_DEG, color="k", lw=0.6, ls="--")
        axes[0, j].set_title(name, fontsize=8)
        low = ok[f"{prefix}gm_low_db_{act}"].replace(-math.inf, np.nan)
        _by_speed(axes[1, j], ok.assign(_low=low), "_low", flag=f"{prefix}flag_{act}")
        axes[1, j].axhline(-GM_TARGET_DB, color="k", lw=0.6, ls="--")
        axes[1, j].set_xlabel("C_r [N m]", fontsize=8)
        for a in axes[:, j]:
            a.tick_params(labelsize=7)
            a.grid(True, lw=0.3)
    axes[0, 0].set_ylabel("phase margin [deg]")
    axes[1, 0].set_ylabel("lower gain margin [dB]\n(upper: infinite)")
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    return fig


__all__ = ["analyse_point", "flagged", "linear_map", "linear_task", "margin_figure", "mode_figure",
           "reference_tau_c"]
