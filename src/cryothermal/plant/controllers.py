"""Blocks R1-R3 - the five control loops.

=================== ======== ============= ===========================================
controlled          law      actuator      equations
=================== ======== ============= ===========================================
g_sox (OMM)         PID      OCV opening   ``x = Kp e + z_i + Kd (e_f' )``; ``dz_i/dt = Ki e``;
                                           filtered derivative on the measurement:
                                           ``dz_f/dt = (g_sox - z_f)/Tf``,
                                           ``D = -Kd (g_sox - z_f)/Tf``; ``e = g_set - g_sox``
p_c (WS)            P        motor volts   ``V = V0 + Kp (p_c - p_c,set)``
p_sc (CO2 vessel)   P        VI opening    ``x = x0 + Kp (p_sc - p_sc,set(T_sc))``
p_so (LOX vessel)   on/off   VLOX          open below ``p_set - band/2``, shut above ``+band/2``
n (engine)          PI       fuel rack     ``g_r = Kp e + z_n``; ``dz_n/dt = Ki e``; ``e = n_set - n``
=================== ======== ============= ===========================================

Actuators saturate at their limits; the integrators stop integrating while
their actuator is saturated in the direction of the error (conditional
integration anti-windup).  At steady state the integral loops hold their set
points exactly; the P loops keep an offset.

The vent loop's set point ``p_sc,set(T_sc) = p_sat,CO2(T_sc) / (1 - y_iox*)`` is
the total pressure at which vent gas of O2 mole fraction ``y_iox*`` is in
equilibrium with liquid CO2 at T_sc; ``y_iox*`` follows from eq. 3 for the
chosen f.  The stationary solver returns the ``y_iox*`` and the bias ``x0``
that make the chosen f a steady state.
"""

from __future__ import annotations


def clip(u: float, lo: float, hi: float) -> float:
    return lo if u < lo else hi if u > hi else u


def pi_output(Kp: float, e: float, z: float, lo: float, hi: float) -> tuple[float, bool]:
    """Output of a PI (or the P+I part of a PID) and whether it saturates against `e`."""
    u = Kp * e + z
    sat = (u >= hi and e > 0) or (u <= lo and e < 0)
    return clip(u, lo, hi), sat


def p_output(u0: float, Kp: float, error: float, lo: float, hi: float) -> float:
    """Output of a proportional controller with bias `u0`."""
    return clip(u0 + Kp * error, lo, hi)


def on_off(state: bool, p: float, p_set: float, band: float) -> bool:
    """Next state of the LOX valve (True = open) from the LOX vessel pressure."""
    if p < p_set - band / 2.0:
        return True
    if p > p_set + band / 2.0:
        return False
    return state
