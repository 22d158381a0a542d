"""Gains from the SIMC tuning rules on the identified loop dynamics (a gain schedule).

Skogestad's SIMC rules (S. Skogestad, "Simple analytic rules for model
reduction and PID controller tuning", J. Process Control 13, 2003, 291-309):

* first-order process ``k e^(-theta s) / (tau1 s + 1)``: PI with
  ``Kc = tau1 / (k (tau_c + theta))``, ``tau_I = min(tau1, 4 (tau_c + theta))``;
  a P controller takes the same ``Kc``;
* integrating process ``k' e^(-theta s) / s``: ``Kc = 1 / (k' (tau_c + theta))``,
  ``tau_I = 4 (tau_c + theta)``.

The process each loop's controller sees is the linear plant from its actuator to
its measured variable with the other loops closed (the broken loop of
:mod:`cryothermal.analysis.loops` without the loop's own controller states).
First-order processes are identified from their step response by the two-point
method (``t_28``, ``t_63``: ``tau1 = 1.5 (t_63 - t_28)``, ``theta = t_63 - tau1``,
Smith 1972); the speed loop's process (shaft inertia; unstable at fixed rack
where the full-load torque rises with speed) is taken as integrating, with
``k'`` its initial slope ``C B``.  The closed-loop time constant ``tau_c`` of each
loop is the one the design gains give at the maximum-power point (``1 / w_gc``),
so that the schedule keeps the design's speed of response over the map.
A first-order process whose lag is more than :data:`LAG_DOMINANT` times
``tau_c + theta`` is taken as integrating for a PI (SIMC's lag-dominant rule), with ``k'`` the
initial slope ``C B`` of its step response: the O2 fraction's process has a fast
part (the manifold, 0.1 s) and a slow one (the O2 recirculated through the CO2
vessel, minutes), and the loop works on the fast one.  For a P controller the
first-order and the integrating rules give the same gain.  The O2 PID
becomes a PI (``Kd = 0``).  Not tuned: the vent P loop, whose design crossover
(hours) is slower than its process (the SIMC rule assumes the opposite), and the
LOX on/off loop (its parameter is the pressure band).
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..inputs import FROZEN_STATES
from ..model import STATES
from .loops import LoopSet

#: tuned loops: actuator -> (gain parameters of the controllers section, controller kind, sign of
#: the model's law relative to u = Kc (r - y))
TUNED = {"g_r": (("Kp_n", "Ki_n"), "integrating", 1.0), "x_OCV": (("Kp_ox", "Ki_ox"), "PI", 1.0),
         "V_c": (("Kp_c",), "P", -1.0)}
#: SIMC's lag-dominant rule: a first-order process with tau1 above this many (tau_c + theta)
#: is treated as integrating
LAG_DOMINANT = 8.0


@dataclass
class Process:
    """Identified dynamics of one loop's process: gain, lag, apparent delay."""

    k: float
    tau1: float
    theta: float


def process(ls: LoopSet, actuator: str) -> control.StateSpace:
    """The plant from `actuator` to its measured variable, the other loops closed."""
    lp = ls[actuator]
    keep = [i for i, s in enumerate(STATES) if s not in FROZEN_STATES[actuator]]
    A = np.asarray(lp.L.A)[np.ix_(keep, keep)]
    B = np.asarray(lp.L.B)[keep]
    C = np.zeros((1, len(keep)))
    C[0, keep.index(STATES.index(lp.measured))] = 1.0
    return control.ss(A, B, C, 0.0)


def identify(G: control.StateSpace, integrating: bool) -> Process:
    """First-order-plus-delay (or integrating) model of `G` (see the module docstring)."""
    A, B, C = np.asarray(G.A), np.asarray(G.B), np.asarray(G.C)
    if integrating:
        return Process(float((C @ B).item()), np.inf, 0.0)
    k = float(np.squeeze(control.dcgain(G)))
    lam = np.linalg.eigvals(A)
    t = np.logspace(np.log10(0.01 / np.max(np.abs(lam))), np.log10(20.0 / np.min(np.abs(lam))), 800)
    # modal step response: y(t) = C V diag((e^(lam t) - 1) / lam) V^-1 B
    w, V = np.linalg.eig(A)
    cv, vb = (C @ V).ravel(), np.linalg.solve(V, B).ravel()
    y = np.real(np.expm1(np.outer(t, w)) / w @ (cv * vb)) / k
    t28, t63 = np.interp(0.283, y, t), np.interp(0.632, y, t)
    tau1 = 1.5 * (t63 - t28)
    return Process(k, tau1, max(t63 - tau1, 0.0))


def _lag_dominant(G: control.StateSpace, proc: Process) -> Process:
    """The integrating process of a lag-dominant one: k' its initial slope ``C B`` (the
    process seen at the loop's time scale), or ``k / tau1`` if the slope is zero."""
    slope = float((np.asarray(G.C) @ np.asarray(G.B)).item())
    return Process(slope if slope != 0.0 else proc.k / proc.tau1, np.inf, proc.theta)


def simc(proc: Process, kind: str, tau_c: float) -> tuple[float, float]:
    """SIMC gain ``Kc`` and integral time ``tau_I`` [s] (inf for a P controller)."""
    if kind == "integrating":
        Kc = 1.0 / (proc.k * (tau_c + proc.theta))
        return Kc, 4.0 * (tau_c + proc.theta)
    Kc = proc.tau1 / (proc.k * (tau_c + proc.theta))
    if kind == "P":
        return Kc, np.inf
    return Kc, min(proc.tau1, 4.0 * (tau_c + proc.theta))


def schedule_gains(ls: LoopSet, tau_c: dict) -> dict:
    """Controller gains (the controllers section's names) of the SIMC rules at one point."""
    gains = {}
    for act, (names, kind, sign) in TUNED.items():
        G = process(ls, act)
        proc = identify(G, kind == "integrating")
        if kind == "PI" and proc.tau1 > LAG_DOMINANT * (tau_c[act] + proc.theta):
            kind, proc = "integrating", _lag_dominant(G, proc)
        Kc, tau_I = simc(proc, kind, tau_c[act])
        gains[names[0]] = sign * Kc
        if len(names) > 1:
            gains[names[1]] = sign * Kc / tau_I
    gains["Kd_ox"] = 0.0
    return gains


def design_tau_c(ls: LoopSet) -> dict:
    """Closed-loop time constants ``1 / w_gc`` [s] of the tuned loops at a point."""
    return {act: 1.0 / ls[act].w_gc for act in TUNED}


__all__ = ["Process", "TUNED", "design_tau_c", "identify", "process", "schedule_gains", "simc"]
