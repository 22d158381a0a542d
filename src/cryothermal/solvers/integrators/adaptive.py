"""Adaptive stiff integrators of scipy (BDF, LSODA, Radau) with error control, driven step by
step so that events are located on the dense output between steps and the run restarts at a
valve switch or an input discontinuity."""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import BDF, LSODA, Radau
from scipy.optimize import brentq

from ...errors import CryothermalError
from ...events import I_PSO
from .common import Event, Recorder, Trajectory, Watch, segments, stop_message

if TYPE_CHECKING:
    from ..dynamic import PlantODE

ADAPTIVE = {"bdf": BDF, "lsoda": LSODA, "radau": Radau}
#: first step after a valve switch, as a fraction of the last step before it (None: the
#: integrator's own choice)
RESTART_STEP = None


class _JacCache:
    """Jacobian for the adaptive integrators; after a restart the last one is offered first."""

    def __init__(self, ode: PlantODE, scale):
        self.ode, self.scale = ode, scale
        self.J = None
        self.offer_cached = False
        self.valve, self.left = True, False

    def __call__(self, t, y):
        if self.offer_cached and self.J is not None:
            self.offer_cached = False
            return self.J
        self.offer_cached = False
        self.J = self.ode.jacobian(t, y, self.valve, self.left, self.scale)
        return self.J


def integrate_adaptive(ode: PlantODE, y0, t0: float, t_end: float, method: str = "bdf",
                       valve0: bool = True, rtol: float = 1e-6, atol=None,
                       max_step: float = math.inf, output_interval: float | None = None,
                       first_step: float | None = None) -> Trajectory:
    """Integrate with an adaptive stiff integrator of scipy (BDF, LSODA, Radau).

    Parameters
    ----------
    ode : PlantODE
        The plant.
    y0 : array_like
        Initial states (12) or states and quadratures.
    t0, t_end : float
        Start and end times [s].
    method : {"bdf", "lsoda", "radau"}
        Integrator.
    valve0 : bool
        Initial LOX valve state (True open); the on/off law is applied to it first.
    rtol : float
        Relative tolerance [-].
    atol : float or array_like, optional
        Absolute tolerances in the states' units; ``rtol`` times each
        component's typical magnitude (:meth:`PlantODE.scales`) by default.
    max_step : float
        Largest step [s].
    output_interval : float, optional
        Time between output rows [s] (dense output); the accepted steps if None.
    first_step : float, optional
        First step [s] (the integrator chooses if None).

    Returns
    -------
    Trajectory
        The run; ``status == "stopped"`` with a message if it ended early.
    """
    cls = ADAPTIVE.get(method)
    if cls is None:
        raise ValueError(f"method {method!r}: allowed {tuple(ADAPTIVE)}")
    wall = time.perf_counter()
    y = np.zeros(ode.size)
    y[:len(y0)] = y0
    valve = ode.valve_for(t0, y[I_PSO], valve0)
    rec = Recorder(ode.lox_valve)
    watch = Watch(ode, rec)
    a0 = ode.evaluate(t0, y, valve)
    scale = ode.scales(y, a0)
    if atol is None:
        atol = rtol * scale
    rec.add(t0, y, valve, False, a0)
    jac = _JacCache(ode, scale)
    stats = {"method": method, "n_steps": 0, "n_restarts": 0, "n_failed_evals": 0,
             "warnings": watch.warnings}
    last_exc: list = []
    status, message = "completed", ""
    t = t0
    next_out = t0 + output_interval if output_interval else None

    for a, b in segments(t0, t_end, ode.schedule.breakpoints()):
        h_next = first_step
        while t < b and status == "completed":
            v_now = valve

            def fun(tt, yy, _v=v_now, _b=b):
                try:
                    return ode.f(tt, yy, _v, tt >= _b)
                except (CryothermalError, ArithmeticError, ValueError) as exc:
                    last_exc[:] = [exc]
                    stats["n_failed_evals"] += 1
                    return np.full(ode.size, np.nan)

            jac.valve, jac.left = v_now, False
            jac.offer_cached = jac.J is not None
            kw = dict(rtol=rtol, atol=atol, max_step=min(max_step, b - a))
            if h_next is not None:
                kw["first_step"] = min(h_next, b - t)
            try:
                solver = cls(fun, t, y, b, jac=jac, **kw)
            except TypeError:  # LSODA accepts no callable jac in older scipy
                solver = cls(fun, t, y, b, **kw)
            g_old = ode.valve_event(t, y, valve) if ode.lox_valve == "on_off" else None
            restarted = False
            while solver.status == "running":
                msg = solver.step()
                if solver.status == "failed":
                    why = f"{last_exc[0]}" if last_exc else msg
                    status = "stopped"
                    message = (f"the simulation could not continue past t = {solver.t:.6g} s "
                               f"({msg}): {why}")
                    rec.events.append(Event(solver.t, "failure"))
                    t, y = solver.t, solver.y
                    break
                stats["n_steps"] += 1
                t_old, t_new, y_new = solver.t_old, solver.t, solver.y
                dense = None
                # events, earliest first
                found = []
                if ode.lox_valve == "on_off":
                    g_new = ode.valve_event(t_new, y_new, valve, t_new >= b)
                    if g_old <= 0.0 < g_new:
                        dense = dense or solver.dense_output()
                        te = brentq(lambda s, d=dense, v=valve, e=b: ode.valve_event(s, d(s), v, s >= e),
                                    t_old, t_new,
                                    xtol=1e-12 * max(1.0, abs(t_new)), rtol=4 * np.finfo(float).eps)
                        found.append((te, "vlox_shut" if valve else "vlox_open"))
                    g_old = g_new
                e_new = ode.stop_events(y_new, t_new)
                for kind in watch.kinds():
                    if e_new[kind] > 0.0:
                        dense = dense or solver.dense_output()
                        te = brentq(lambda s, k=kind, d=dense: ode.stop_events(d(s), s)[k], t_old, t_new,
                                    xtol=1e-10 * max(1.0, abs(t_new)))
                        if watch.stops(kind):
                            found.append((te, kind))
                        else:  # a warning: recorded, the run goes on
                            watch.warn(kind, te, dense(te))
                t_stop = min(found)[0] if found else t_new
                # output rows up to the event (or the step end)
                if output_interval:
                    while next_out is not None and next_out < t_stop - 1e-9 * output_interval:
                        dense = dense or solver.dense_output()
                        rec.add(next_out, dense(next_out), valve)
                        next_out += output_interval
                elif not found and t_new < b:
                    rec.add(t_new, y_new, valve)
                if ode.progress is not None:
                    ode.progress(t_stop)
                if found:
                    te, kind = min(found)
                    dense = dense or solver.dense_output()
                    ye = dense(te)
                    rec.events.append(Event(te, kind))
                    rec.add(te, ye, valve)
                    t, y = te, ye
                    if kind not in ("vlox_open", "vlox_shut"):
                        status, message = "stopped", stop_message(ode, kind, te, ye)
                        break
                    valve = not valve
                    rec.add(te, ye, valve)
                    stats["n_restarts"] += 1
                    h_next = RESTART_STEP * solver.step_size if RESTART_STEP else None
                    restarted = True
                    break
                t, y = t_new, y_new
            if status != "completed" or restarted:
                continue
            h_next = solver.step_size if solver.step_size else None
        if status != "completed":
            break
        if b < t_end:
            # row at the segment end with the inputs before the discontinuity, and after it
            rec.add(b, y, valve, True)
            rec.add(b, y, valve, False)
            stats["n_restarts"] += 1
            if output_interval:
                while next_out is not None and next_out <= b + 1e-9 * output_interval:
                    next_out += output_interval
    if status == "completed" and (not rec.t or rec.t[-1] < t_end):
        rec.add(t_end, y, valve)
    stats.update(n_eval=ode.n_eval, n_jac=ode.n_jac, wall_time=time.perf_counter() - wall, t_end=t)
    return rec.result(status, message, stats)
