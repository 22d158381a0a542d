"""What every integrator shares: the run's record, segments, step grids, event location and
the limits watched (:class:`Watch`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ... import events
from ...events import QUAD_NAMES
from ...states import STATES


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


class Recorder:
    """Rows and events of a run as they come."""

    def __init__(self, lox_mode: str, sink=None):
        self.t, self.y, self.valve, self.left, self.aux = [], [], [], [], []
        self.events: list[Event] = []
        self.avg = lox_mode == "average"
        #: called with each row as it is recorded (``sink(rec, k)``): a run that streams
        #: its time series to disk (:mod:`cryothermal.simulation.stream`)
        self.sink = sink

    def add(self, t, y, valve, left=False, aux=None):
        self.t.append(float(t))
        self.y.append(np.array(y, float))
        self.valve.append(math.nan if self.avg else (1.0 if valve else 0.0))
        self.left.append(bool(left))
        self.aux.append(aux)
        if self.sink is not None:
            self.sink(self, len(self.t) - 1)

    def result(self, status, message, stats) -> Trajectory:
        return Trajectory(np.array(self.t), np.array(self.y), np.array(self.valve),
                          np.array(self.left), self.aux, self.events, status, message, stats)


def segments(t0: float, t_end: float, breakpoints) -> list[tuple[float, float]]:
    """[t0, t_end] cut at the breakpoints inside it."""
    cuts = sorted({float(b) for b in breakpoints if t0 < b < t_end})
    pts = [t0] + cuts + [t_end]
    return list(zip(pts[:-1], pts[1:]))


class Watch:
    """The limits a run watches, and the warnings it gave (one per limit set to "warn").

    Parameters
    ----------
    ode : PlantODE
        The plant (its limits and actions).
    rec : Recorder
        Where the events go.
    """

    def __init__(self, ode, rec: Recorder):
        self.ode, self.rec = ode, rec
        self.warned: set = set()
        self.warnings: list[str] = []

    def kinds(self) -> tuple:
        """The stops and limits still to watch (a warned limit is not watched again)."""
        return self.ode.watched(self.warned)

    def stops(self, kind: str) -> bool:
        """Whether reaching `kind` ends the run."""
        return self.ode.stops_run(kind)

    def warn(self, kind: str, t: float, y) -> None:
        """Record limit `kind` reached at `t` [s] in state `y` as a warning; the run goes on."""
        self.rec.events.append(Event(t, kind))
        self.warned.add(kind)
        self.warnings.append(events.message(self.ode, kind, t, y))


def stop_message(ode, kind: str, t: float, y) -> str:
    """The message of the stop `kind` at `t` [s], state `y` (the model's events)."""
    return events.message(ode, kind, t, y)


def failure_message(exc: BaseException, t: float) -> str:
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


def refine(grid: np.ndarray, breakpoints) -> list[np.ndarray]:
    """Split a grid into one grid per segment between breakpoints (breakpoints added)."""
    t0, t_end = grid[0], grid[-1]
    out = []
    for a, b in segments(t0, t_end, breakpoints):
        inner = grid[(grid > a + 1e-12 * max(1, abs(a))) & (grid < b - 1e-12 * max(1, abs(b)))]
        g = np.concatenate([[a], inner, [b]])
        # a sliver step shorter than 1 % of its neighbour is merged into it
        if len(g) > 2 and (g[-1] - g[-2]) < 0.01 * (g[-2] - g[-3] if len(g) > 3 else g[-1] - g[0]):
            g = np.delete(g, -2)
        out.append(g)
    return out


def hermite_root(g0: float, g1: float, dg0: float, dg1: float, h: float) -> float:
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
