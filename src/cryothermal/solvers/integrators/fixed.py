"""Fixed-step integrators: RK4 and Milne's predictor-corrector (RK4-started), through a
user-given vector of time steps.  Events are located inside a step (the cubic Hermite
interpolant for the valve, linear for the slowly moving limits) by the one event loop
(:mod:`.loop`); after a valve switch the rest of the step is taken by RK4 and Milne restarts."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...events import I_PSO
from ...states import N_STATES
from .common import Trajectory, hermite_root, refine, step_grid
from .loop import Step, Stepper, Stopped, run

if TYPE_CHECKING:
    from ..dynamic import PlantODE

#: a Milne run stops when its error estimate (relative to the states' scales) exceeds this
MILNE_LIMIT = 1e-3


def _rk4_step(ode: PlantODE, t, y, h, k1, valve, left_end):
    k2 = ode.f(t + 0.5 * h, y + 0.5 * h * k1, valve)
    k3 = ode.f(t + 0.5 * h, y + 0.5 * h * k2, valve)
    k4 = ode.f(t + h, y + h * k3, valve, left_end)
    return y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class _FixedStep(Step):
    """A grid step with what event location and acceptance need."""

    def __init__(self, t, y, t_new, y_new, at_end, h, f_old, a_new, valve):
        super().__init__(t, y, t_new, y_new, at_end)
        self.h, self.f_old, self.a_new, self.f_new = h, f_old, a_new, a_new["dydt"]
        self.valve, self.restart = valve, False
        self.theta: dict[float, float] = {}  # event time -> its fraction of the step

    def at(self, theta: float) -> float:
        t = self.t_old + theta * self.h
        self.theta[t] = theta
        return t


class FixedStepper(Stepper):
    """RK4 (``method="rk4"``) or Milne PECE started by RK4 (``"milne"``) on a grid of times."""

    limits_from_start = True

    def __init__(self, method: str, grids: list, t_end: float, output_interval: float | None):
        self.method, self.grids, self.t_end, self.out_int = method, grids, t_end, output_interval

    def start(self, ode, rec, y, t0, valve, stats):
        self.ode, self.rec, self.stats = ode, rec, stats
        self.next_out = t0 + (self.out_int or 0.0)
        a = ode.evaluate(t0, y, valve)
        self.scale = ode.scales(y, a)
        rec.add(t0, y, valve, False, a)
        self.f_cur = a["dydt"]

    def segments(self, t0, t_end):
        return self.grids

    def enter(self, grid, t, y, valve):
        self.grid, self.k = grid, 0
        # Milne history: (y, f) at equally spaced times ending at t, spacing h_hist
        self.hist, self.h_hist = [(y, self.f_cur)], None
        return grid[0]

    def advance(self, t, y, valve):
        grid, k, ode = self.grid, self.k, self.ode
        if k >= len(grid) - 1:
            return None
        self.k += 1
        t_next = grid[k + 1]
        h = t_next - t
        at_end = k + 1 == len(grid) - 1
        if self.h_hist is None or abs(h - self.h_hist) > 1e-9 * h:
            self.hist, self.h_hist = [(y, self.f_cur)], h
        if self.method == "milne" and len(self.hist) >= 4:
            y_new = self._milne(t, t_next, h, valve, at_end)
        else:
            y_new = _rk4_step(ode, t, y, h, self.f_cur, valve, at_end)
        if not np.all(np.isfinite(y_new)):
            raise FloatingPointError("the solution became non-finite (step too large?)")
        a_new = ode.evaluate(t_next, y_new, valve, at_end)
        return _FixedStep(t, y, t_next, y_new, at_end, h, self.f_cur, a_new, valve)

    def _milne(self, t, t_next, h, valve, at_end):
        """Milne's 4-step predictor, Simpson's-rule corrector; stops when it goes unstable."""
        (y3, _), (_, f2), (y1, f1), (_, f0) = self.hist[-4:]
        y_p = y3 + 4.0 * h / 3.0 * (2.0 * f0 - f1 + 2.0 * f2)
        f_p = self.ode.f(t_next, y_p, valve, at_end)
        y_new = y1 + h / 3.0 * (f_p + 4.0 * f0 + f1)
        err = np.max(np.abs(y_new[:N_STATES] - y_p[:N_STATES]) / self.scale[:N_STATES]) / 29.0
        self.stats["milne_error_max"] = max(self.stats["milne_error_max"], float(err))
        if not err <= MILNE_LIMIT:
            raise Stopped(f"Milne's method became unstable at t = {t:.6g} s: its error estimate "
                          f"reached {err:.1e} (relative; limit {MILNE_LIMIT:g}); it is weakly "
                          f"unstable on the plant's damped modes, whatever the step - use rk4 "
                          f"or bdf for runs longer than a second or two", t, failure=True)
        return y_new

    def valve_root(self, step, valve, g0, g1):
        sgn = 1.0 if valve else -1.0
        return step.at(hermite_root(g0, g1, sgn * step.f_old[I_PSO], sgn * step.f_new[I_PSO], step.h))

    def limit_root(self, step, kind, g0, g1):
        return step.at(g0 / (g0 - g1))  # linear in the step: the limits move slowly

    def state_at(self, step, t, stop):
        th = step.theta[t]
        if not stop:
            return step.y_old + th * (step.y_new - step.y_old)
        if th > 0:
            return _rk4_step(self.ode, step.t_old, step.y_old, th * step.h, step.f_old, step.valve, False)
        return step.y_old

    def event_row(self, t, y, valve):
        self.rec.add(t, y, valve, False, self.ode.evaluate(t, y, valve))

    def switched(self, step, t, y, valve):
        ode = self.ode
        a_e = ode.evaluate(t, y, valve)
        self.rec.add(t, y, valve, False, a_e)
        # the rest of the grid step by RK4 with the valve switched; Milne restarts
        step.y_new = _rk4_step(ode, t, y, step.t_new - t, a_e["dydt"], valve, step.left)
        step.a_new = ode.evaluate(step.t_new, step.y_new, valve, step.left)
        step.f_new, step.restart = step.a_new["dydt"], True
        return step.t_new, step.y_new

    def accepted(self, step, t, y, valve):
        self.stats["n_steps"] += 1
        self.f_cur = step.f_new
        self.hist = [(y, self.f_cur)] if step.restart else (self.hist + [(y, self.f_cur)])[-4:]
        if self.ode.progress is not None:
            self.ode.progress(t)
        oi = self.out_int
        if step.left or oi is None or t >= self.next_out - 1e-9 * oi:
            self.rec.add(t, y, valve, step.left and t < self.t_end, step.a_new)
            if oi:
                while self.next_out <= t + 1e-9 * oi:
                    self.next_out += oi

    def leave(self, grid, t, y, valve, t_end):
        seg_end = grid[-1]
        if seg_end < t_end:
            # inputs jump at the segment end: restart from the right limit
            self.stats["n_restarts"] += 1
            a = self.ode.evaluate(seg_end, y, valve)
            self.rec.add(seg_end, y, valve, False, a)
            self.f_cur = a["dydt"]

    def failure_text(self, exc, t):
        message = super().failure_text(exc, t)
        err = self.stats.get("milne_error_max", 0.0)
        if self.method == "milne" and err > 1e-5:
            message += (f" (Milne's error estimate had reached {err:.1e}: the "
                        f"method may have gone unstable; try rk4 or bdf)")
        return message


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
    grids = refine(step_grid(t0, t_end, time_steps), ode.schedule.breakpoints())
    stats = {"method": method, "n_steps": 0, "n_restarts": 0, "milne_error_max": 0.0,
             "warnings": None}
    return run(ode, FixedStepper(method, grids, t_end, output_interval), y0, t0, t_end, valve0, stats)
