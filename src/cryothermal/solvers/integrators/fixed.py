"""Fixed-step integrators: RK4 and Milne's predictor-corrector (RK4-started), through a
user-given vector of time steps; events located inside a step (Hermite interpolant for the
valve, linear for the slow limits)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np

from ...errors import CryothermalError
from ...events import I_PSO
from ...states import N_STATES
from .common import (
    Event,
    Recorder,
    Trajectory,
    Watch,
    failure_message,
    hermite_root,
    refine,
    step_grid,
    stop_message,
)

if TYPE_CHECKING:
    from ..dynamic import PlantODE

#: a Milne run stops when its error estimate (relative to the states' scales) exceeds this
MILNE_LIMIT = 1e-3


def _rk4_step(ode: PlantODE, t, y, h, k1, valve, left_end):
    k2 = ode.f(t + 0.5 * h, y + 0.5 * h * k1, valve)
    k3 = ode.f(t + 0.5 * h, y + 0.5 * h * k2, valve)
    k4 = ode.f(t + h, y + h * k3, valve, left_end)
    return y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def integrate_fixed(ode: PlantODE, y0, t0: float, t_end: float, time_steps, method: str = "rk4",
                    valve0: bool = True, output_interval: float | None = None) -> Trajectory:
    """Integrate with RK4 or Milne through a vector of time steps.

    Parameters
    ----------
    ode : PlantODE
        The plant.
    y0 : array_like
        Initial states (12) or states and quadratures.
    t0, t_end : float
        Start and end times [s].
    time_steps : float or array_like
        Steps, see :func:`step_grid`.
    method : {"rk4", "milne"}
        Integrator.
    valve0 : bool
        Initial LOX valve state (True open); the on/off law is applied to it first.
    output_interval : float, optional
        Time between output rows [s] (at the first grid point past each
        multiple); every grid point if None.

    Returns
    -------
    Trajectory
        The run; ``status == "stopped"`` with a message if it ended early.
    """
    if method not in ("rk4", "milne"):
        raise ValueError(f"method {method!r}: allowed 'rk4', 'milne'")
    wall = time.perf_counter()
    y = np.zeros(ode.size)
    y[:len(y0)] = y0
    valve = ode.valve_for(t0, y[I_PSO], valve0)
    rec = Recorder(ode.lox_valve)
    watch = Watch(ode, rec)
    grids = refine(step_grid(t0, t_end, time_steps), ode.schedule.breakpoints())
    stats = {"method": method, "n_steps": 0, "n_restarts": 0, "milne_error_max": 0.0,
             "warnings": watch.warnings}
    next_out = t0 + (output_interval or 0.0)
    status, message = "completed", ""
    t = t0
    try:
        a = ode.evaluate(t, y, valve)
        scale = ode.scales(y, a)
        rec.add(t, y, valve, False, a)
        f_cur = a["dydt"]
        for grid in grids:
            seg_end = grid[-1]
            t = grid[0]
            # Milne history: (y, f) at equally spaced times ending at t, spacing h_hist
            hist, h_hist = [(y, f_cur)], None
            for k in range(len(grid) - 1):
                t_next = grid[k + 1]
                h = t_next - t
                at_end = k + 1 == len(grid) - 1
                if h_hist is None or abs(h - h_hist) > 1e-9 * h:
                    hist, h_hist = [(y, f_cur)], h
                if method == "milne" and len(hist) >= 4:
                    (y3, _), (_, f2), (y1, f1), (_, f0) = hist[-4:]
                    y_p = y3 + 4.0 * h / 3.0 * (2.0 * f0 - f1 + 2.0 * f2)
                    f_p = ode.f(t_next, y_p, valve, at_end)
                    y_new = y1 + h / 3.0 * (f_p + 4.0 * f0 + f1)
                    err = np.max(np.abs(y_new[:N_STATES] - y_p[:N_STATES]) / scale[:N_STATES]) / 29.0
                    stats["milne_error_max"] = max(stats["milne_error_max"], float(err))
                    if not err <= MILNE_LIMIT:
                        status = "stopped"
                        message = (f"Milne's method became unstable at t = {t:.6g} s: its error estimate "
                                   f"reached {err:.1e} (relative; limit {MILNE_LIMIT:g}); it is weakly "
                                   f"unstable on the plant's damped modes, whatever the step - use rk4 "
                                   f"or bdf for runs longer than a second or two")
                        rec.events.append(Event(t, "failure"))
                        raise StopIteration
                else:
                    y_new = _rk4_step(ode, t, y, h, f_cur, valve, at_end)
                if not np.all(np.isfinite(y_new)):
                    raise FloatingPointError("the solution became non-finite (step too large?)")
                a_new = ode.evaluate(t_next, y_new, valve, at_end)
                f_new = a_new["dydt"]
                # ---- events inside the step: the first zero of the Hermite interpolant ------
                ev = None
                if ode.lox_valve == "on_off":
                    g0, g1 = ode.valve_event(t, y, valve), ode.valve_event(t_next, y_new, valve, at_end)
                    if g0 <= 0.0 < g1:
                        sgn = 1.0 if valve else -1.0
                        th = hermite_root(g0, g1, sgn * f_cur[I_PSO], sgn * f_new[I_PSO], h)
                        ev = (th, "vlox_shut" if valve else "vlox_open")
                e0, e1 = ode.stop_events(y, t), ode.stop_events(y_new, t_next)
                for kind in watch.kinds():
                    g0, g1 = e0[kind], e1[kind]
                    if g0 <= 0.0 < g1:
                        th = g0 / (g0 - g1)  # linear in the step: the limits move slowly
                        if not watch.stops(kind):  # a warning: recorded, the run goes on
                            watch.warn(kind, t + th * h, y + th * (y_new - y))
                        elif ev is None or th < ev[0]:
                            ev = (th, kind)
                restart = False
                if ev is not None:
                    th, kind = ev
                    t_e = t + th * h
                    y_e = _rk4_step(ode, t, y, th * h, f_cur, valve, False) if th > 0 else y
                    rec.events.append(Event(t_e, kind))
                    rec.add(t_e, y_e, valve, False, ode.evaluate(t_e, y_e, valve))
                    if kind not in ("vlox_open", "vlox_shut"):
                        t, y = t_e, y_e
                        status, message = "stopped", stop_message(ode, kind, t_e, y_e)
                        raise StopIteration
                    valve = not valve
                    stats["n_restarts"] += 1
                    a_e = ode.evaluate(t_e, y_e, valve)
                    rec.add(t_e, y_e, valve, False, a_e)
                    # the rest of the grid step by RK4 with the valve switched; Milne restarts
                    y_new = _rk4_step(ode, t_e, y_e, t_next - t_e, a_e["dydt"], valve, at_end)
                    a_new = ode.evaluate(t_next, y_new, valve, at_end)
                    f_new = a_new["dydt"]
                    restart = True
                # ---- accept ---------------------------------------------------------------
                stats["n_steps"] += 1
                t, y, f_cur = t_next, y_new, f_new
                if restart:
                    hist = [(y, f_cur)]
                else:
                    hist = (hist + [(y, f_cur)])[-4:]
                if ode.progress is not None:
                    ode.progress(t)
                if at_end or output_interval is None or t >= next_out - 1e-9 * output_interval:
                    rec.add(t, y, valve, at_end and t < t_end, a_new)
                    if output_interval:
                        while next_out <= t + 1e-9 * output_interval:
                            next_out += output_interval
            if seg_end < t_end:
                # inputs jump at the segment end: restart from the right limit
                stats["n_restarts"] += 1
                a = ode.evaluate(seg_end, y, valve)
                rec.add(seg_end, y, valve, False, a)
                f_cur = a["dydt"]
    except StopIteration:
        pass
    except (CryothermalError, ArithmeticError, ValueError) as exc:
        status, message = "stopped", failure_message(exc, t)
        if method == "milne" and stats["milne_error_max"] > 1e-5:
            message += (f" (Milne's error estimate had reached {stats['milne_error_max']:.1e}: the "
                        f"method may have gone unstable; try rk4 or bdf)")
        rec.events.append(Event(t, "failure"))
    stats.update(n_eval=ode.n_eval, wall_time=time.perf_counter() - wall, t_end=t)
    return rec.result(status, message, stats)
