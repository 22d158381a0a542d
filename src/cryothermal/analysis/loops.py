"""The five control loops broken one at a time at their actuators, the others closed.

For loop k the plant is linearised with every actuator given (the override
``Inputs.actuators``, :func:`~cryothermal.analysis.linearize.linearize` with
``open_loop``), ``dx/dt = A_o x + B_o u``, and with every controller working, which
gives each controller's command as a function of the states, ``u_j = K_j x``
(the rows of the closed-loop C for the actuator outputs), and the closed-loop
``A_cl``.  Loop k is cut at its actuator, the other four stay closed:

    dx/dt = A_br x + B_ok u_k,   A_br = A_cl - B_ok K_k,   u_k,cmd = K_k x,

and its loop transfer function (negative-feedback convention, closed loop
``1 / (1 + L)``) is ``L_k(s) = -K_k (sI - A_br)^-1 B_ok``.  The other loops keep
every term of their closed-loop equations, among them the separator
composition's dependence on the rack's rate, which the open-loop plant does not
have (an input has no rate in the model): :func:`consistency` gives its size
(2 % of the largest scaled entry of A, in dp_c/dn, at the maximum-power point).
The O2 and speed loops' integral states keep integrating their errors in the
broken loop (they belong to the controller, whose output alone is cut).

The LOX loop is the averaged model of the on/off valve (its duty cycle from
the equivalent control plus the correction across the band, see
:mod:`cryothermal.model`); the on/off valve itself has a limit cycle, not a
margin.  Margins are python-control's :func:`control.stability_margins`:
gain margin (factor and dB) at the phase crossover, phase margin at the gain
crossover.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from ..model import ACTUATORS, STATES, CryothermalModel
from ..solvers.stationary import StationaryResult
from .linearize import CONTROLLER_STATES, OUTPUTS, Linearization, linearize

#: (loop name, actuator, measured variable)
LOOPS = (("speed", "g_r", "n"), ("O2", "x_OCV", "g_sox"), ("closed-loop pressure", "V_c", "p_c"),
         ("vent", "x_VI", "p_sc"), ("LOX (averaged)", "vlox", "p_so"))
#: margin targets below which a loop is flagged
GM_TARGET_DB = 6.0
PM_TARGET_DEG = 30.0
#: gain margins above this factor (120 dB) are phase crossings at round-off level: infinite
GM_ROUNDOFF = 1.0e6


@dataclass
class Loop:
    """One broken loop.

    Attributes
    ----------
    name, actuator, measured : str
        Loop, its actuator and its measured variable.
    L : control.StateSpace
        Loop transfer function (actuator input -> controller command, sign so
        that the loop closes as ``1 / (1 + L)``).
    gm : float
        Upper gain margin [-]: the factor on the loop gain that makes the loop
        unstable (inf if the phase never crosses -180 deg above ``|L| = 1``).
    gm_low : float
        Lower gain margin [-] of a conditionally stable loop (a loop with an
        unstable open-loop pole needs a gain above this); 0 if none.
    pm : float
        Phase margin [deg] (inf if ``|L|`` never crosses 1).
    w_pc, w_gc : float
        Phase and gain crossover frequencies [rad/s] (nan if none).
    unstable_poles : int
        Poles of L in the right half plane (the margins then read with Nyquist's count).
    """

    name: str
    actuator: str
    measured: str
    L: control.StateSpace
    gm: float
    gm_low: float
    pm: float
    w_pc: float
    w_gc: float
    unstable_poles: int

    @property
    def gm_db(self) -> float:
        return 20.0 * math.log10(self.gm) if 0.0 < self.gm < math.inf else math.inf

    @property
    def gm_low_db(self) -> float:
        return 20.0 * math.log10(self.gm_low) if self.gm_low > 0.0 else -math.inf

    @property
    def flagged(self) -> bool:
        """Whether a margin is below the targets (:data:`GM_TARGET_DB`, :data:`PM_TARGET_DEG`;
        a lower gain margin above -6 dB counts too)."""
        return self.gm_db < GM_TARGET_DB or self.gm_low_db > -GM_TARGET_DB or self.pm < PM_TARGET_DEG


@dataclass
class LoopSet:
    """The five broken loops at one point, with the linearisations they come from."""

    loops: list
    closed: Linearization
    open: Linearization
    consistency: float
    consistency_at: str

    def __getitem__(self, actuator: str) -> Loop:
        return next(lp for lp in self.loops if lp.actuator == actuator)


def _margins(L: control.StateSpace) -> tuple:
    """Upper and lower gain margins, phase margin and crossovers from every crossing."""
    gms, pms, _, w_pcs, w_gcs, _ = control.stability_margins(L, returnall=True)
    gms, w_pcs = np.atleast_1d(gms), np.atleast_1d(w_pcs)
    # a crossing where |L| is below 1e-6 (margin above 120 dB) is round-off, not a margin
    up = [(g, w) for g, w in zip(gms, w_pcs) if 1.0 < g < GM_ROUNDOFF]
    lo = [(g, w) for g, w in zip(gms, w_pcs) if 0.0 < g < 1.0]
    gm, w_pc = min(up) if up else (math.inf, math.nan)
    gm_lo = max(lo)[0] if lo else 0.0
    pms, w_gcs = np.atleast_1d(pms), np.atleast_1d(w_gcs)
    if len(pms):
        i = int(np.argmin(np.abs(pms)))
        pm, w_gc = float(abs(pms[i])), float(w_gcs[i])
    else:
        pm, w_gc = math.inf, math.nan
    return float(gm), float(gm_lo), pm, float(w_pc), w_gc


def broken_loop(closed: Linearization, opened: Linearization, actuator: str) -> control.StateSpace:
    """The loop transfer function with loop `actuator` cut (see the module docstring).

    ``A_br = A_cl - B_ok K_k``: the closed-loop A without loop k's feedback, so
    that the other loops keep every term of their closed-loop equations (the
    separator composition follows the rack's rate, which an actuator given as
    an input does not have: :func:`consistency` measures that term).
    """
    acts = list(ACTUATORS)
    k = acts.index(actuator)
    K = closed.full["C"][[closed.full["outputs"].index(actuator)]]
    B = opened.full["B"][:, [k]]
    A = closed.full["A"] - B @ K
    return control.ss(A, B, -K, 0.0, states=list(STATES), inputs=[actuator],
                      outputs=[f"{actuator}_cmd"], name=f"L {actuator}")


def consistency(closed: Linearization, opened: Linearization) -> tuple[float, str]:
    """Scaled difference between the closed-loop A and the open-loop plant closed by the commands.

    ``A_o + sum_j B_oj K_j`` (controller rows from the closed loop) against ``A_cl``,
    relative to the largest scaled entry of ``A_cl``; and the entry where it is
    largest.  Two linearisations of the same model, so they agree but for the
    actuator rates the open-loop plant does not see (the rack rate in the
    separator-composition term of the ``p_c`` equation).
    """
    acts = list(ACTUATORS)
    K = closed.full["C"][[closed.full["outputs"].index(a) for a in acts]]
    A = opened.full["A"] + opened.full["B"][:, :len(acts)] @ K
    ctrl = [STATES.index(s) for s in CONTROLLER_STATES]
    A[ctrl] = closed.full["A"][ctrl]
    s = closed.full["x_scale"]
    D = (A - closed.full["A"]) * s[None, :] / s[:, None]
    ref = np.max(np.abs(closed.full["A"] * s[None, :] / s[:, None]))
    i, j = np.unravel_index(np.argmax(np.abs(D)), D.shape)
    return float(np.max(np.abs(D)) / ref), f"d{STATES[i]}/d{STATES[j]}"


def loops(model: CryothermalModel, point: StationaryResult,
          closed: Linearization | None = None, opened: Linearization | None = None) -> LoopSet:
    """The five loops of `point` broken at their actuators, with margins and crossovers."""
    closed = linearize(model, point) if closed is None else closed
    opened = linearize(model, point, open_loop=True) if opened is None else opened
    out = []
    for name, act, meas in LOOPS:
        L = broken_loop(closed, opened, act)
        n_rhp = int(np.sum(np.linalg.eigvals(np.asarray(L.A)).real > 1e-9))
        out.append(Loop(name, act, meas, L, *_margins(L), unstable_poles=n_rhp))
    return LoopSet(out, closed, opened, *consistency(closed, opened))


def frequency_response(L: control.StateSpace, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Magnitude [-] and phase [deg] of a loop transfer function at `omega` [rad/s]."""
    r = control.frequency_response(L, omega)
    mag = np.squeeze(r.magnitude)
    phase = np.degrees(np.unwrap(np.squeeze(r.phase)))
    return mag, phase


def format_loops(ls: LoopSet) -> str:
    """A table of the loops' margins and crossovers."""
    lines = [f"  {'loop':<22} {'actuator':<8} {'GM [dB]':>8} {'GM low':>8} {'PM [deg]':>9} "
             f"{'w_gc [rad/s]':>13} {'w_pc [rad/s]':>13}  notes"]
    for lp in ls.loops:
        flag = "BELOW TARGET" if lp.flagged else ""
        if lp.unstable_poles:
            flag += f" {lp.unstable_poles} unstable pole(s) of L"
        lines.append(f"  {lp.name:<22} {lp.actuator:<8} {lp.gm_db:8.3g} {lp.gm_low_db:8.3g} "
                     f"{lp.pm:9.3g} {lp.w_gc:13.3g} {lp.w_pc:13.3g}  {flag.strip()}")
    return "\n".join(lines)


__all__ = ["GM_TARGET_DB", "LOOPS", "Loop", "LoopSet", "OUTPUTS", "PM_TARGET_DEG", "broken_loop",
           "format_loops", "frequency_response", "loops"]
