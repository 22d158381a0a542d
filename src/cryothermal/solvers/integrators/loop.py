"""The one event loop every integrator runs: step, locate, stop or switch, restart.

An integrator is a *stepper* (:class:`Stepper`): it advances the plant one
step at a time within a segment between input discontinuities and knows how
to find a zero inside its last step (its own interpolant).  The loop here
does the rest, the same for all: it asks the model's events
(:mod:`cryothermal.events`) whether the LOX valve's band edge or a limit was
crossed in the step, takes the earliest, records it, reports a limit set to
"warn" and goes on, ends the run at a stop, or switches the valve and lets
the stepper restart from the event.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ...errors import CryothermalError
from ...events import I_PSO, VALVE_EVENTS
from .common import Event, Recorder, Trajectory, Watch, failure_message, stop_message


class Stopped(Exception):
    """The run ends here (a stop, or the integrator cannot go on).

    Parameters
    ----------
    message : str
        Why.
    t : float
        Time [s] the run ended at.
    failure : bool
        The integrator failed (a ``"failure"`` event is recorded).
    """

    def __init__(self, message: str, t: float, failure: bool = False):
        super().__init__(message)
        self.message, self.t, self.failure = message, t, failure


@dataclass
class Step:
    """One accepted step from (`t_old`, `y_old`) to (`t_new`, `y_new`); `left` says the inputs
    at `t_new` are the left limits (the step ends at a discontinuity)."""

    t_old: float
    y_old: np.ndarray
    t_new: float
    y_new: np.ndarray
    left: bool


class Stepper:
    """What an integrator provides to :func:`run` (see :mod:`.fixed`, :mod:`.adaptive`)."""

    #: True: a limit counts as crossed only if its event function was <= 0 at the step start
    limits_from_start = True

    def start(self, ode, rec: Recorder, y, t0: float, valve: bool, stats: dict) -> None:
        """First row of the run at `t0` (and whatever the stepper sets up)."""
        raise NotImplementedError

    def segments(self, t0: float, t_end: float) -> list:
        """The integration segments between the inputs' discontinuities."""
        raise NotImplementedError

    def enter(self, seg, t: float, y, valve: bool) -> float:
        """Start segment `seg` from (`t`, `y`); returns the time the segment starts at."""
        raise NotImplementedError

    def advance(self, t: float, y, valve: bool) -> Step | None:
        """The next accepted step in the segment, None at its end (raises :class:`Stopped`)."""
        raise NotImplementedError

    def valve_root(self, step: Step, valve: bool, g0: float, g1: float) -> float:
        """Time [s] in the step where the valve's event function crosses zero."""
        raise NotImplementedError

    def limit_root(self, step: Step, kind: str, g0: float, g1: float) -> float:
        """Time [s] in the step where limit `kind` is reached."""
        raise NotImplementedError

    def state_at(self, step: Step, t: float, stop: bool):
        """State at time `t` inside the step (`stop`: an event's state, else a warning's)."""
        raise NotImplementedError

    def rows_before(self, step: Step, t_stop: float, found: bool, valve: bool) -> None:
        """Output rows of the step up to `t_stop` (an event's time, or the step end)."""

    def event_row(self, t: float, y, valve: bool) -> None:
        """The row at an event, with the valve as it was."""
        raise NotImplementedError

    def switched(self, step: Step, t: float, y, valve: bool) -> tuple[float, np.ndarray]:
        """The valve switched at (`t`, `y`): restart; returns where the run now is."""
        raise NotImplementedError

    def accepted(self, step: Step, t: float, y, valve: bool) -> None:
        """The step is taken (its end, or the valve switch, is the run's new state)."""

    def leave(self, seg, t: float, y, valve: bool, t_end: float) -> None:
        """Rows and restart at the end of segment `seg` (an input discontinuity)."""

    def finish(self, t: float, y, valve: bool, t_end: float) -> None:
        """Last row of a completed run."""

    def failure_text(self, exc: BaseException, t: float) -> str:
        """The message of a run the model's domain ended."""
        return failure_message(exc, t)

    def final_stats(self, ode) -> dict:
        """Counts added to the run's statistics at its end."""
        return {"n_eval": ode.n_eval}


def first_event(ode, watch: Watch, stepper: Stepper, step: Step, valve: bool):
    """The earliest valve switch or stop in `step` as ``(t, kind)``, or None.

    Limits set to "warn" found in the step are reported on the way (and not
    watched again).  On equal times the valve comes first, then the limits in
    the order of :data:`cryothermal.events.LIMIT_TABLE`.
    """
    ev = None
    if ode.lox_valve == "on_off":
        g0 = ode.valve_event(step.t_old, step.y_old, valve)
        g1 = ode.valve_event(step.t_new, step.y_new, valve, step.left)
        if g0 <= 0.0 < g1:
            ev = (stepper.valve_root(step, valve, g0, g1), "vlox_shut" if valve else "vlox_open")
    e1 = ode.stop_events(step.y_new, step.t_new)
    e0 = ode.stop_events(step.y_old, step.t_old) if stepper.limits_from_start else None
    for kind in watch.kinds():
        g1 = e1[kind]
        g0 = e0[kind] if e0 is not None else None
        if (g0 <= 0.0 < g1) if e0 is not None else g1 > 0.0:
            te = stepper.limit_root(step, kind, g0, g1)
            if not watch.stops(kind):  # a warning: recorded, the run goes on
                watch.warn(kind, te, stepper.state_at(step, te, stop=False))
            elif ev is None or te < ev[0]:
                ev = (te, kind)
    return ev


def run(ode, stepper: Stepper, y0, t0: float, t_end: float, valve0: bool, stats: dict) -> Trajectory:
    """Integrate `ode` from `y0` at `t0` to `t_end` [s] with `stepper`, locating every event.

    Returns
    -------
    Trajectory
        ``status == "stopped"`` with a message if the run ended early.
    """
    wall = time.perf_counter()
    y = np.zeros(ode.size)
    y[:len(y0)] = y0
    valve = ode.valve_for(t0, y[I_PSO], valve0)
    rec = Recorder(ode.lox_valve, getattr(ode, "row_sink", None))
    watch = Watch(ode, rec)
    stats["warnings"] = watch.warnings
    status, message = "completed", ""
    t = t0
    try:
        stepper.start(ode, rec, y, t0, valve, stats)
        for seg in stepper.segments(t0, t_end):
            t = stepper.enter(seg, t, y, valve)
            while (step := stepper.advance(t, y, valve)) is not None:
                ev = first_event(ode, watch, stepper, step, valve)
                stepper.rows_before(step, ev[0] if ev else step.t_new, ev is not None, valve)
                if ev is None:
                    t, y = step.t_new, step.y_new
                else:
                    te, kind = ev
                    ye = stepper.state_at(step, te, stop=True)
                    rec.events.append(Event(te, kind))
                    stepper.event_row(te, ye, valve)
                    if kind not in VALVE_EVENTS:
                        t, y = te, ye
                        raise Stopped(stop_message(ode, kind, te, ye), te)
                    valve = not valve
                    stats["n_restarts"] += 1
                    t, y = stepper.switched(step, te, ye, valve)
                stepper.accepted(step, t, y, valve)
            stepper.leave(seg, t, y, valve, t_end)
        stepper.finish(t, y, valve, t_end)
    except Stopped as stop:
        status, message = "stopped", stop.message
        if stop.failure:
            t = stop.t
            rec.events.append(Event(stop.t, "failure"))
    except (CryothermalError, ArithmeticError, ValueError) as exc:
        status, message = "stopped", stepper.failure_text(exc, t)
        rec.events.append(Event(t, "failure"))
    stats.update(stepper.final_stats(ode), wall_time=time.perf_counter() - wall, t_end=t)
    return rec.result(status, message, stats)
