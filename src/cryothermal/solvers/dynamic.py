"""Time integration of the 12-state model.

Three integrators share one right-hand side, :class:`PlantODE` (the 12 states
of :mod:`cryothermal.model` plus quadratures of the plant's flows):

* ``"rk4"``: classical 4th-order Runge-Kutta stepping through a user-given
  vector of time steps, as the paper's program does;
* ``"milne"``: Milne's predictor-corrector (PECE: Milne's 4-step predictor,
  Simpson's-rule corrector), started and restarted by RK4;
* ``"bdf"`` / ``"lsoda"`` / ``"radau"``: scipy's adaptive stiff integrators with
  error control, driven step by step here so that events are handled between
  steps.

The on/off LOX valve VLOX is a discrete state, not part of the right-hand
side: each integrator watches the event function ``p_so - p_so,set - band/2``
(valve open) or ``p_so - p_so,set + band/2`` (valve shut), locates its zero,
integrates up to it, flips the valve and restarts (the adaptive integrators
from scratch, Milne from new RK4 starting steps).  Discontinuities of the
inputs (steps of a scenario, corners of ramps and tables) are integration
segment boundaries: no step straddles them, the inputs at a boundary are the
one-sided limits from inside the segment, and the multistep and adaptive
integrators restart there.  The run stops, with a message, when the engine
speed leaves the engine map by more than :data:`~cryothermal.model.SPEED_MARGIN`
(stall or overspeed), or when the plant leaves the domain of the model (a
:class:`~cryothermal.errors.CryothermalError` from the model at an accepted
state, e.g. CO2 freezing in the OSH).

Stiffness.  The plant's fastest mode is the compressor motor's
electromechanical time constant (``J_c R_a / k_t^2`` = 15 ms: eigenvalues near
-60 1/s), then the OMM gas and the O2 and speed loops (0.1-1 s), while the
CO2 vessel's temperature has a time constant of hours.  RK4 is stable for
``h |lambda| < 2.78``, i.e. steps below about 40 ms; use it (and Milne) for
short transients and BDF for long runs.

Milne's method is weakly stable: its corrector has a parasitic root near -1
which, for a damped mode ``lambda < 0`` and small ``z = lambda h``, grows like
``exp(|lambda| t / 3)`` whatever the step (in PECE mode it is damped only for
``-0.85 < z < -0.3``).  On this plant it is therefore accurate on transients
of a second or so; on longer runs its error grows until the run is
meaningless (with 10 ms steps, a torque step leaves the physical domain after
about 6 s).  The run records Milne's error estimate ``|y_c - y_p| / 29``
(relative to each state's scale) and stops, saying why, when it exceeds
:data:`MILNE_LIMIT`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import BDF, LSODA, Radau
from scipy.optimize import brentq

from .. import events
from ..errors import CryothermalError
from ..events import ENGINE_STOPS, LIMITS, QUAD_NAMES, QUADRATURES, SPEED_MARGIN
from ..model import CryothermalModel, Inputs
from ..plant import engine
from ..states import N_STATES, SCALE_FLOORS, STATES, index

I_N, I_PSO, I_NC, I_TSC = index("n"), index("p_so"), index("n_c"), index("T_sc")
METHODS = ("rk4", "milne", "bdf", "lsoda", "radau")
ADAPTIVE = {"bdf": BDF, "lsoda": LSODA, "radau": Radau}
LOX_MODES = ("on_off", "average")
#: first step after a valve switch, as a fraction of the last step before it (None: the
#: integrator's own choice)
RESTART_STEP = None
#: the quadratures' error weight is what their gross flow passes in this time [s]: small
#: enough for the inventories to close to 1e-7 of the throughput at rtol = 1e-7, large
#: against the rounding noise of the net flows (about 1e-11 of the gross flow)
QUAD_TIME = 0.1
#: a Milne run stops when its error estimate (relative to the states' scales) exceeds this
MILNE_LIMIT = 1e-3


class SimulationStopped(CryothermalError):
    """A run ended before its end time (stall, overspeed, the model's domain left).

    Attributes
    ----------
    t : float
        Time the run stopped at [s].
    """

    def __init__(self, message: str, t: float):
        self.t = t
        super().__init__(message)


# ---------------------------------------------------------------------------------
class Schedule:
    """Inputs as functions of time: the base inputs changed at given times.

    The simplest schedule, piecewise constant; :mod:`cryothermal.simulation`
    builds richer ones (ramps, tables) with the same interface.

    Parameters
    ----------
    base : Inputs
        Inputs at the start.
    changes : sequence of (float, dict)
        ``(t, {field: value})``: from time `t` [s] on, these fields of
        :class:`~cryothermal.model.Inputs` take these values.
    """

    def __init__(self, base: Inputs, changes: Sequence[tuple[float, dict]] = ()):
        self.base = base
        self.changes = sorted(((float(t), dict(c)) for t, c in changes), key=lambda tc: tc[0])
        self._cache: dict = {}

    def at(self, t: float, left: bool = False) -> Inputs:
        """Inputs at time `t` [s]; at a change, the value before it if `left`."""
        k = sum(1 for tc, _ in self.changes if (tc < t if left else tc <= t))
        u = self._cache.get(k)
        if u is None:
            u = self.base
            for _, c in self.changes[:k]:
                u = replace(u, **c)
            self._cache[k] = u
        return u

    def breakpoints(self) -> list[float]:
        """Times [s] at which the inputs jump or change slope."""
        return [t for t, _ in self.changes]


# ---------------------------------------------------------------------------------
class PlantODE:
    """The plant as an ODE: 12 states and the flow quadratures, with the discrete LOX valve.

    Parameters
    ----------
    model : CryothermalModel
        The plant.
    schedule : object
        ``schedule.at(t, left) -> Inputs`` and ``schedule.breakpoints() -> list``.
    lox_valve : {"on_off", "average"}
        The LOX valve as a discrete on/off state switched at events, or by its
        time average (see :mod:`cryothermal.model`).
    progress : callable, optional
        Called with the time [s] of each accepted step.
    limits : dict, optional
        ``{limit: "stop" | "warn"}`` for the physical limits of :data:`LIMITS`
        (default: every one stops the run).
    """

    def __init__(self, model: CryothermalModel, schedule, lox_valve: str = "on_off",
                 progress: Callable[[float], None] | None = None, limits: dict | None = None):
        if lox_valve not in LOX_MODES:
            raise ValueError(f"lox_valve = {lox_valve!r}; allowed {LOX_MODES}")
        self.limits = {k: "stop" for k in LIMITS}
        self.limits.update(limits or {})
        self.model = model
        self.schedule = schedule
        self.lox_valve = lox_valve
        self.progress = progress
        self.band = model.p.controllers.dp_so_band
        self.n_eval = 0
        self.n_jac = 0
        self.warm: dict | None = None
        self.size = N_STATES + len(QUADRATURES)
        lo, hi = engine.speed_range(model.p.engine_map)
        self.n_stall = lo * (1.0 - SPEED_MARGIN)
        self.n_over = hi * (1.0 + SPEED_MARGIN)

    def inputs(self, t: float, valve: bool, left: bool) -> Inputs:
        """Model inputs at time `t` [s] with the LOX valve `valve` (True open).

        Parameters
        ----------
        t : float
            Time [s].
        valve : bool
            State of the on/off valve (ignored with the averaged valve).
        left : bool
            At a discontinuity of the inputs, take the values before it.
        """
        u = self.schedule.at(t, left)
        if self.lox_valve == "average":
            return replace(u, lox_valve="average")
        return replace(u, lox_valve="given", vlox=1.0 if valve else 0.0)

    def evaluate(self, t: float, y, valve: bool, left: bool = False) -> dict:
        """The model's auxiliaries at time `t` [s] and state `y`.

        Parameters
        ----------
        t : float
            Time [s].
        y : array_like
            The 12 states (SI, speeds in rpm), then the quadratures (ignored).
        valve : bool
            State of the on/off LOX valve.
        left : bool
            Inputs before a discontinuity at `t`.

        Returns
        -------
        dict
            :meth:`CryothermalModel.evaluate`'s result, plus ``"dydt"``: the
            derivatives of the states and of the quadratures (the flows [kg/s]
            and powers [W] they integrate).
        """
        u = self.inputs(t, valve, left)
        a = self.model.evaluate(y[:N_STATES], u, warm=self.warm)
        self.n_eval += 1
        if math.isfinite(a["m_ox"]) and math.isfinite(a["T_3"]):
            self.warm = {k: a[k] for k in ("T_3", "dp_osh_cold", "ox_slope")}
        a["dydt"] = np.concatenate([a["dxdt"], [a[q[1]] for q in QUADRATURES]])
        return a

    def f(self, t: float, y, valve: bool, left: bool = False) -> np.ndarray:
        """Right-hand side: derivatives of states and quadratures (see :meth:`evaluate`)."""
        return self.evaluate(t, y, valve, left)["dydt"]

    # ---- events: valve switching, stall, overspeed -----------------------------------
    def valve_event(self, t: float, y, valve: bool, left: bool = False) -> float:
        """Event function of the on/off valve [Pa] (:func:`cryothermal.events.valve_edge`)."""
        return events.valve_edge(self, y, t, valve, left)

    def stop_events(self, y, t: float = 0.0) -> dict:
        """Event functions of the stops and limits, positive beyond each threshold
        (:data:`cryothermal.events.LIMIT_TABLE` declares each one)."""
        return events.conditions(self, y, t)

    def watched(self, warned: set) -> tuple:
        """The stops and limits still to watch (a warned limit is not watched again)."""
        return ENGINE_STOPS + tuple(k for k in LIMITS if k not in warned)

    def stops_run(self, kind: str) -> bool:
        """Whether the event `kind` ends the run."""
        return kind in ENGINE_STOPS or self.limits.get(kind, "stop") == "stop"

    def valve_for(self, t: float, p_so: float, valve: bool) -> bool:
        """The on/off law at LOX vessel pressure `p_so` [Pa], from state `valve`
        (used for the initial state of the valve)."""
        p_set = self.schedule.at(t).p_so_set
        if p_so < p_set - 0.5 * self.band:
            return True
        if p_so > p_set + 0.5 * self.band:
            return False
        return valve

    def scales(self, y0, aux0: dict) -> np.ndarray:
        """Typical magnitude of each component (error weights, Jacobian steps).

        Parameters
        ----------
        y0 : array_like
            Initial states.
        aux0 : dict
            :meth:`evaluate` at the initial state.

        Returns
        -------
        ndarray
            The states' magnitudes (with floors, in their units), then for each
            quadrature what its gross flow passes in :data:`QUAD_TIME` [kg] or [J].
        """
        s = np.abs(np.asarray(y0[:N_STATES], float))
        floor = SCALE_FLOORS
        q = [max(abs(aux0[qq[4]]), 1e-6 if qq[2] == "kg" else 1.0) * QUAD_TIME for qq in QUADRATURES]
        return np.concatenate([np.maximum(s, floor), q])

    def jacobian(self, t: float, y, valve: bool, left: bool, scale) -> np.ndarray:
        """Forward-difference Jacobian of :meth:`f` over the 12 states.

        Steps are 1e-6 of each state's scale; the quadratures' columns are
        zero (they do not feed back).  Costs 13 model evaluations.
        """
        f0 = self.f(t, y, valve, left)
        J = np.zeros((self.size, self.size))
        for j in range(N_STATES):
            d = 1e-6 * scale[j]
            yj = np.array(y, float)
            yj[j] += d
            J[:, j] = (self.f(t, yj, valve, left) - f0) / d
        self.n_jac += 1
        return J


@dataclass
class Event:
    """Something that happened during a run.

    Attributes
    ----------
    t : float
        Time [s].
    kind : str
        ``"vlox_open"``, ``"vlox_shut"``, ``"stall"``, ``"overspeed"``, ``"failure"``.
    """

    t: float
    kind: str


@dataclass
class Trajectory:
    """Raw result of an integration.

    Attributes
    ----------
    t : ndarray
        Output times [s] (a discontinuity - input step or valve switch - gives
        two rows at the same time, before and after).
    y : ndarray
        States and quadratures at those times, shape (len(t), 12 + len(QUADRATURES)).
    valve : ndarray
        LOX valve state at each row (1 open, 0 shut; NaN with the averaged valve).
    left : ndarray
        True where the row holds the inputs' left limit (the row before a step).
    aux : list
        Auxiliaries captured at each row by the fixed-step integrators (None where not).
    events : list of Event
        Valve switches and the stop, in time order.
    status : str
        ``"completed"`` or ``"stopped"``.
    message : str
        Why the run stopped ("" if completed).
    stats : dict
        Counts (model evaluations, steps, Jacobians, restarts), wall time [s] and,
        for Milne, the largest relative error estimate.
    """

    t: np.ndarray
    y: np.ndarray
    valve: np.ndarray
    left: np.ndarray
    aux: list
    events: list
    status: str
    message: str
    stats: dict = field(default_factory=dict)

    def state(self, name: str) -> np.ndarray:
        """Time series of a state or quadrature by symbol."""
        names = STATES + QUAD_NAMES
        return self.y[:, names.index(name)]


class _Recorder:
    def __init__(self, lox_mode: str):
        self.t, self.y, self.valve, self.left, self.aux = [], [], [], [], []
        self.events: list[Event] = []
        self.avg = lox_mode == "average"

    def add(self, t, y, valve, left=False, aux=None):
        self.t.append(float(t))
        self.y.append(np.array(y, float))
        self.valve.append(math.nan if self.avg else (1.0 if valve else 0.0))
        self.left.append(bool(left))
        self.aux.append(aux)

    def result(self, status, message, stats) -> Trajectory:
        return Trajectory(np.array(self.t), np.array(self.y), np.array(self.valve),
                          np.array(self.left), self.aux, self.events, status, message, stats)


def _segments(t0: float, t_end: float, breakpoints) -> list[tuple[float, float]]:
    """[t0, t_end] cut at the breakpoints inside it."""
    cuts = sorted({float(b) for b in breakpoints if t0 < b < t_end})
    pts = [t0] + cuts + [t_end]
    return list(zip(pts[:-1], pts[1:]))


def _stop_message(ode: PlantODE, kind: str, t: float, y) -> str:
    return events.message(ode, kind, t, y)


def _failure_message(exc: BaseException, t: float) -> str:
    return f"the simulation left the model's domain at t = {t:.6g} s: {exc}"


# ---------------------------------------------------------------------------------
def step_grid(t0: float, t_end: float, time_steps) -> np.ndarray:
    """Grid of times from a step specification.

    Parameters
    ----------
    t0, t_end : float
        Start and end [s].
    time_steps : float or array_like or sequence of (float, float)
        One step [s]; or the vector of the successive steps [s] (repeated
        from its last entry until `t_end`); or ``[(t_until, h), ...]``, the
        step `h` [s] used up to time `t_until` [s] (the last one to the end).

    Returns
    -------
    ndarray
        Increasing times from `t0` to `t_end`, the last step shortened to land on it.
    """
    spec = np.asarray(time_steps, float)
    if spec.ndim == 0:
        table = [(math.inf, float(spec))]
        vector = None
    elif spec.ndim == 2 and spec.shape[1] == 2:
        table = [(float(a), float(b)) for a, b in spec]
        vector = None
    elif spec.ndim == 1:
        vector = spec
        table = None
    else:
        raise ValueError("time_steps must be a step, a vector of steps or rows (t_until, step)")
    hs = spec[:, 1] if table is not None and spec.ndim == 2 else (vector if vector is not None
                                                                  else np.array([table[0][1]]))
    if np.any(~np.isfinite(hs)) or np.any(hs <= 0):
        raise ValueError("every time step must be positive and finite")
    n_max = 50_000_000
    out = [t0]
    t = t0
    k = 0
    run_t0, run_k, run_h = t0, 0, None  # runs of equal steps: t = run_t0 + run_k * h, exactly
    while t < t_end - 1e-12 * max(1.0, abs(t_end)):
        if vector is not None:
            h = float(vector[min(k, len(vector) - 1)])
        else:
            h = next((hh for until, hh in table if t < until - 1e-12), table[-1][1])
        k += 1
        if h != run_h:
            run_t0, run_k, run_h = t, 0, h
        run_k += 1
        t = run_t0 + run_k * h
        if t > t_end - 1e-9 * h:
            t = t_end
        out.append(t)
        if len(out) > n_max:
            raise ValueError(f"more than {n_max} time steps: use larger steps or the bdf method")
    return np.array(out)


def _refine(grid: np.ndarray, breakpoints) -> list[np.ndarray]:
    """Split a grid into one grid per segment between breakpoints (breakpoints added)."""
    t0, t_end = grid[0], grid[-1]
    out = []
    for a, b in _segments(t0, t_end, breakpoints):
        inner = grid[(grid > a + 1e-12 * max(1, abs(a))) & (grid < b - 1e-12 * max(1, abs(b)))]
        g = np.concatenate([[a], inner, [b]])
        # a sliver step shorter than 1 % of its neighbour is merged into it
        if len(g) > 2 and (g[-1] - g[-2]) < 0.01 * (g[-2] - g[-3] if len(g) > 3 else g[-1] - g[0]):
            g = np.delete(g, -2)
        out.append(g)
    return out


def _hermite_root(g0: float, g1: float, dg0: float, dg1: float, h: float) -> float:
    """Fraction theta in [0, 1] where the cubic Hermite interpolant of g has its first zero."""
    def H(th):
        h00 = 2 * th**3 - 3 * th**2 + 1
        h10 = th**3 - 2 * th**2 + th
        h01 = -2 * th**3 + 3 * th**2
        h11 = th**3 - th**2
        return h00 * g0 + h10 * h * dg0 + h01 * g1 + h11 * h * dg1
    ths = np.linspace(0.0, 1.0, 17)
    vals = [H(th) for th in ths]
    for k in range(16):
        if vals[k] <= 0.0 < vals[k + 1] or (vals[k] < 0.0 <= vals[k + 1]):
            return brentq(H, ths[k], ths[k + 1], xtol=1e-14, rtol=1e-14)
    return 1.0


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
    rec = _Recorder(ode.lox_valve)
    warned: set = set()  # limits already reported as warnings
    warnings: list = []
    grids = _refine(step_grid(t0, t_end, time_steps), ode.schedule.breakpoints())
    stats = {"method": method, "n_steps": 0, "n_restarts": 0, "milne_error_max": 0.0,
             "warnings": warnings}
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
                        th = _hermite_root(g0, g1, sgn * f_cur[I_PSO], sgn * f_new[I_PSO], h)
                        ev = (th, "vlox_shut" if valve else "vlox_open")
                e0, e1 = ode.stop_events(y, t), ode.stop_events(y_new, t_next)
                for kind in ode.watched(warned):
                    g0, g1 = e0[kind], e1[kind]
                    if g0 <= 0.0 < g1:
                        th = g0 / (g0 - g1)  # linear in the step: the limits move slowly
                        if not ode.stops_run(kind):  # a warning: recorded, the run goes on
                            t_w = t + th * h
                            rec.events.append(Event(t_w, kind))
                            warned.add(kind)
                            warnings.append(_stop_message(ode, kind, t_w, y + th * (y_new - y)))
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
                        status, message = "stopped", _stop_message(ode, kind, t_e, y_e)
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
        status, message = "stopped", _failure_message(exc, t)
        if method == "milne" and stats["milne_error_max"] > 1e-5:
            message += (f" (Milne's error estimate had reached {stats['milne_error_max']:.1e}: the "
                        f"method may have gone unstable; try rk4 or bdf)")
        rec.events.append(Event(t, "failure"))
    stats.update(n_eval=ode.n_eval, wall_time=time.perf_counter() - wall, t_end=t)
    return rec.result(status, message, stats)


# ---------------------------------------------------------------------------------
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
    rec = _Recorder(ode.lox_valve)
    warned: set = set()  # limits already reported as warnings
    warnings: list = []
    a0 = ode.evaluate(t0, y, valve)
    scale = ode.scales(y, a0)
    if atol is None:
        atol = rtol * scale
    rec.add(t0, y, valve, False, a0)
    jac = _JacCache(ode, scale)
    stats = {"method": method, "n_steps": 0, "n_restarts": 0, "n_failed_evals": 0,
             "warnings": warnings}
    last_exc: list = []
    status, message = "completed", ""
    t = t0
    next_out = t0 + output_interval if output_interval else None

    for a, b in _segments(t0, t_end, ode.schedule.breakpoints()):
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
                for kind in ode.watched(warned):
                    if e_new[kind] > 0.0:
                        dense = dense or solver.dense_output()
                        te = brentq(lambda s, k=kind, d=dense: ode.stop_events(d(s), s)[k], t_old, t_new,
                                    xtol=1e-10 * max(1.0, abs(t_new)))
                        if ode.stops_run(kind):
                            found.append((te, kind))
                        else:  # a warning: recorded, the run goes on
                            rec.events.append(Event(te, kind))
                            warned.add(kind)
                            warnings.append(_stop_message(ode, kind, te, dense(te)))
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
                        status, message = "stopped", _stop_message(ode, kind, te, ye)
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


def integrate(ode: PlantODE, y0, t0: float, t_end: float, method: str = "bdf", **kw) -> Trajectory:
    """Integrate with any method of :data:`METHODS` (see :func:`integrate_fixed`,
    :func:`integrate_adaptive` for the keywords)."""
    if method in ("rk4", "milne"):
        if "time_steps" not in kw:
            raise ValueError(f"method {method!r} needs time_steps")
        return integrate_fixed(ode, y0, t0, t_end, method=method, **kw)
    return integrate_adaptive(ode, y0, t0, t_end, method=method, **kw)


__all__ = ["ADAPTIVE", "Event", "LOX_MODES", "METHODS", "PlantODE", "QUADRATURES", "QUAD_NAMES",
           "Schedule", "SimulationStopped", "Trajectory", "integrate", "integrate_adaptive",
           "integrate_fixed", "step_grid"]
