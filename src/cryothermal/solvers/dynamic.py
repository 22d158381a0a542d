"""Time integration of the 12-state model.

The integrators share one right-hand side, :class:`PlantODE` (the 12 states
of :mod:`cryothermal.model` plus quadratures of the plant's flows):

* ``"rk4"``: classical 4th-order Runge-Kutta stepping through a user-given
  vector of time steps, as the paper's program does;
* ``"milne"``: Milne's predictor-corrector (PECE: Milne's 4-step predictor,
  Simpson's-rule corrector), started and restarted by RK4;
* ``"bdf"`` / ``"lsoda"`` / ``"radau"``: scipy's adaptive stiff integrators with
  error control, driven step by step here so that events are handled between
  steps;
* ``"cvode"``: SUNDIALS CVODE (scikit-sundae), stepped the same way
  (:mod:`.integrators.cvode`).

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
from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from .. import events, wiring_kernel
from ..errors import CryothermalError
from ..events import ENGINE_STOPS, LIMITS, QUAD_NAMES, QUADRATURES, SPEED_MARGIN
from ..model import WARM_KEYS, CryothermalModel, Inputs
from ..plant import engine
from ..states import N_STATES, SCALE_FLOORS, index
from ..wiring_kernel import CompiledRHS
from .integrators import FIXED_STEP, METHODS, get
from .integrators.adaptive import ADAPTIVE, RESTART_STEP, integrate_adaptive
from .integrators.common import Event, Trajectory, step_grid
from .integrators.common import refine as _refine  # noqa: F401 - the old private name
from .integrators.fixed import MILNE_LIMIT, integrate_fixed

I_N, I_PSO, I_NC, I_TSC = index("n"), index("p_so"), index("n_c"), index("T_sc")
LOX_MODES = ("on_off", "average")
#: the quadratures' error weight is what their gross flow passes in this time [s]: small
#: enough for the inventories to close to 1e-7 of the throughput at rtol = 1e-7, large
#: against the rounding noise of the net flows (about 1e-11 of the gross flow)
QUAD_TIME = 0.1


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
        #: the last inputs asked for: ((t, valve, left), Inputs); the schedule is a function of t
        self._inputs_at: tuple = (None, None)
        self.lox_valve = lox_valve
        self.progress = progress
        self.band = model.p.controllers.dp_so_band
        self.n_eval = 0
        self.n_jac = 0
        self.warm: dict | None = None
        #: the time of the last right-hand side and the warm start it began with (:meth:`_warm_at`)
        self._warm_t, self._warm_base = math.nan, None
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
        key = (t, valve, left)
        if key == self._inputs_at[0]:   # the Jacobian's columns and the events ask again at one t
            return self._inputs_at[1]
        u = self.schedule.at(t, left)
        if self.lox_valve == "average":
            u = replace(u, lox_valve="average")
        else:
            u = replace(u, lox_valve="given", vlox=1.0 if valve else 0.0)
        self._inputs_at = (key, u)
        return u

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
            self.warm = {k: a[k] for k in WARM_KEYS}
        a["dydt"] = np.concatenate([a["dxdt"], [a[q[1]] for q in QUADRATURES]])
        return a

    def f(self, t: float, y, valve: bool, left: bool = False) -> np.ndarray:
        """Right-hand side: derivatives of states and quadratures (see :meth:`evaluate`).

        On the tables from the compiled right-hand side (:mod:`cryothermal.wiring_kernel`,
        the same numbers and warm start); what it leaves to the Python goes to :meth:`evaluate`.
        """
        warm = self._warm_at(t)   # every call at one time from the warm start it began with
        c = CompiledRHS.for_model(self.model)
        if c is not None:
            r = c(y, self.inputs(t, valve, left), warm)
            if r is not None:
                return self._compiled(c, r)
        self.warm = warm
        return self.evaluate(t, y, valve, left)["dydt"]

    def _warm_at(self, t: float) -> dict | None:
        """The warm start for a call at time `t` [s]: the latest, except that every call at the
        time of the previous call starts from the warm start that time began with.

        An integrator's Newton iteration evaluates one time at nearby states; from a warm start
        that each call hands the next, the answers at one state differ by the O2 line's and
        the OSH's tolerances (1e-16 to 1e-13 relative), which from an exactly stationary state
        (the first correction itself at that level) stalls scipy BDF's Newton iteration (its
        convergence rate reads 1: measured, 1000 Jacobians in the first second of a run).
        From one warm start, one time's answers are a smooth function of the state.
        """
        if t != self._warm_t:
            self._warm_t, self._warm_base = t, self.warm
        return self._warm_base

    def _compiled(self, c: CompiledRHS, r: tuple):
        """The value of a compiled call's result `r` (value, warm vector), counted as an
        evaluation, its warm start kept for the next one (as :meth:`evaluate` does)."""
        self.n_eval += 1
        value, w = r
        if math.isfinite(w[0]) and math.isfinite(w[1]):
            self.warm = c.warm_of(w)
        return value

    def auxiliaries(self, t: float, y, valve: bool, left: bool = False) -> dict:
        """:meth:`evaluate`'s auxiliaries for a row of the time series, with its warm start.

        On the tables (and :data:`cryothermal.wiring_kernel.ROWS`) from the compiled
        right-hand side (:meth:`~cryothermal.wiring_kernel.CompiledRHS.auxiliaries`: the same
        keys and numbers, the same warm start handed on); where it has not every auxiliary,
        and for what it leaves to the Python, :meth:`evaluate` itself.
        """
        c = CompiledRHS.for_model(self.model) if wiring_kernel.ROWS else None
        if c is not None:
            r = c.auxiliaries(self.model, y, self.inputs(t, valve, left), self.warm)
            if r is not None:
                return self._compiled(c, r)
        return self.evaluate(t, y, valve, left)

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
        zero (they do not feed back).  Costs 13 model evaluations, each column
        warm-started as every call at time `t` is (:meth:`_warm_at`).  The 12 columns cannot be grouped: the
        OMM's balances and the CO2 vessel's energy depend on every state
        (found by perturbation at the design points), so every pair of
        columns shares a row.
        """
        f0 = self.f(t, y, valve, left)
        base = self.warm     # what the next time starts from: the unperturbed state's
        J = np.zeros((self.size, self.size))
        for j in range(N_STATES):
            d = 1e-6 * scale[j]
            yj = np.array(y, float)
            yj[j] += d
            J[:, j] = (self.f(t, yj, valve, left) - f0) / d
        self.warm = base
        self.n_jac += 1
        return J


def integrate(ode: PlantODE, y0, t0: float, t_end: float, method: str = "bdf", **kw) -> Trajectory:
    """Integrate with any integrator of the registry (:data:`METHODS`; see
    :func:`integrate_fixed`, :func:`integrate_adaptive` for the keywords)."""
    integ = get(method)
    if integ.fixed_step and "time_steps" not in kw:
        raise ValueError(f"method {method!r} needs time_steps")
    return integ.run(ode, y0, t0, t_end, **kw)


__all__ = ["ADAPTIVE", "Event", "FIXED_STEP", "LOX_MODES", "METHODS", "MILNE_LIMIT", "PlantODE",
           "QUADRATURES", "QUAD_NAMES", "RESTART_STEP", "Schedule", "SimulationStopped", "Trajectory",
           "integrate", "integrate_adaptive", "integrate_fixed", "step_grid"]
