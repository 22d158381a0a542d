"""The O2 line's fixed point: OCV flow, OSH outlet temperature and O2-side pressure drop.

The flow through the O2 control valve depends on the O2 temperature at the
OSH outlet ``T_3`` and on the O2-side pressure drop, both of which depend on
that flow: ``m_ox = G(m_ox)`` with ``G(m)`` the valve's flow (paper, eqs. for
the OCV and blocks 12-15) at the ``T_3`` and drop the OSH gives with ``m`` on
its cold side.  ``dG/dm`` is about 0.05 (the O2 leaves the OSH colder at a
larger flow), so Newton steps on ``m - G(m)`` with an estimated slope converge
in one or two OSH solutions from a good first guess.

Tolerance chain, outer to inner.  The integrators hold the states to ``rtol``
(1e-6 by default; BDF's Newton iteration to about 1e-3 of that).  Their
finite-difference Jacobians step each state by 1e-6 of its scale, so a
right-hand side that is deterministic to :data:`TOL_M_OX` = 1e-11 of ``m_ox``
gives columns good to about 1e-5 and a Jacobian that stays valid over many
steps.  The OSH's own root searches (its coarse pass and ``T_cs``, 1e-10 K,
polished to rounding on the tables, about 1e-13 of ``T_3``) are finer still.  The
stationary solver checks its balances to 1e-8.  Every OSH solution but a cold
start's first starts both its root searches from a nearby solution's roots
(:func:`_osh`: the previous solution's in the fixed point, the previous
evaluation's for the first), which gives the same result to rounding from about
a fifth of the residuals (:func:`cryothermal.plant.osh.solve_osh_near`).

Warm start.  The previous evaluation (in time: the last accepted or trial
state) hands over its flow, ``T_3``, drop and slope, and the OSH's two roots
(``T_cs``, ``T_cs_coarse``; :data:`WARM_KEYS`); the
first guess is the fixed point of the valve equation linearised about it,
``m_0 = (V_w - s m_w) / (1 - s)``, which is converged after one OSH solution
when only states the OSH does not see have changed.  After two OSH solutions
the secant slope of those two is exact to second order; when the Newton step
it gives is so short that the OSH's outputs interpolated linearly between the
two solutions are good to :data:`TOL_M_OX` (the error of the interpolation is
``|G''| |m - m_0| |m - m_1| / 2``, bounded with ``m^2 |G''| / G <= 2``, the
curvature of a power law ``m^-a`` with ``a <= 1``), the step is taken without a
third solution.  The result depends on the start by less than the tolerance
(tested: with and without the warm start).  Without a warm start or a guess of
the flow, the first guess is the valve's flow with the O2 :data:`DT_3_GUESS`
below the gas inlet and no drop, with the slope :data:`SLOPE_GUESS`: 3-4 OSH
solutions instead of 5.
"""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np

from . import wiring
from .plant import osh, valves
from .properties import mixtures as mx

#: smallest O2 flow the OSH is computed with [kg/s] (0.03 % of the rated flow)
M_OX_MIN = 1.0e-6
#: relative tolerance of the fixed point on m_ox [-] (module docstring: the tolerance chain)
TOL_M_OX = 1.0e-11
#: absolute floor of that tolerance [kg/s] (a closed OCV)
TOL_M_OX_ABS = 1.0e-13
#: a secant slope is taken only over steps above this fraction of m_ox [-] (smaller steps
#: would measure the OSH's noise, about 1e-12 of T_3)
SECANT_MIN = 1.0e-8
#: first guess of dG/dm without a warm start [-] (measured: 0.048 at 2400 rpm and 65 % load,
#: 0.076 at 3000 rpm near full load, 0.001 at light loads, where the O2 leaves at T_1)
SLOPE_GUESS = 0.05
#: first guess of T_1 - T_3 without a warm start [K] (measured: 6.6 K at 2400 rpm and 65 % load,
#: 0.1-20 K from light to full load)
DT_3_GUESS = 7.0
#: what an evaluation hands the next one as its warm start
WARM_KEYS = ("m_ox", "T_3", "dp_osh_cold", "ox_slope", "dp_osh_hot", "T_cs", "T_cs_coarse")
#: an OSH solution's root search starts from the previous one's outlet when the flows differ
#: by less than this fraction [-] (the outlet moves by about 10 K per unit of it)
NEAR = 1.0e-3
_O2 = {"O2": 1.0}


def _valve(model, x_ocv: float, p_b: float, p_so: float, dp_cold: float, T_3: float) -> float:
    """OCV flow [kg/s] with the O2 at `T_3` [K] and `p_so - dp_cold` [Pa] upstream."""
    fl = model.fl
    gam = mx.gamma_ideal(fl, T_3, p_so, _O2, "OCV")
    return valves.flow(x_ocv, model.p.valves.A_OCV, p_so - dp_cold, p_b, T_3,
                       mx.gas_constant(fl, _O2), gam)


def first_guess(model, x_ocv: float, p_b: float, p_so: float, m_ox_guess: float | None,
                warm: dict | None, T_3_guess: float) -> tuple[float, float]:
    """First guess of m_ox [kg/s] and of the slope dG/dm [-] (module docstring); without
    `warm` and `m_ox_guess`, the valve's flow with the O2 at `T_3_guess` [K] and no drop."""
    if warm is None or "T_3" not in warm:
        if m_ox_guess is not None and math.isfinite(m_ox_guess) and m_ox_guess >= 0.0:
            return m_ox_guess, SLOPE_GUESS
        return _valve(model, x_ocv, p_b, p_so, 0.0, T_3_guess), SLOPE_GUESS
    slope = warm.get("ox_slope", 0.0)
    if not (math.isfinite(slope) and abs(slope) < 0.9):
        slope = 0.0
    m_v = _valve(model, x_ocv, p_b, p_so, warm["dp_osh_cold"], warm["T_3"])
    m_w = warm.get("m_ox")
    if m_w is None or not math.isfinite(m_w):
        return m_v, slope
    # G(m) = m_v + s (m - m_w), linearised about the previous solution
    m_0 = (m_v - slope * m_w) / (1.0 - slope)
    return (m_0 if m_0 >= 0.0 else m_v), slope


def _interpolate(a, b, w: float):
    """The OSH result between solutions `a` (w = 0) and `b` (w = 1), field by field."""
    out = {}
    for f in fields(a):
        va, vb = getattr(a, f.name), getattr(b, f.name)
        if isinstance(va, float):
            out[f.name] = va + w * (vb - va)
        elif isinstance(va, np.ndarray) and va.shape == vb.shape:
            out[f.name] = va + w * (vb - va)
        else:
            out[f.name] = vb if w >= 0.5 else va
    return replace(a, **out)


def solve(model, x_ocv: float, p_b: float, p_so: float, cp: dict, g_deox: float, so,
          m_ox_guess: float | None = None, warm: dict | None = None) -> dict:
    """The O2 line at OCV opening `x_ocv`, OMM pressure `p_b` [Pa], LOX pressure `p_so` [Pa].

    Parameters
    ----------
    model : CryothermalModel
        The plant.
    x_ocv : float
        OCV opening [-].
    p_b, p_so : float
        Downstream (OMM) and LOX-vessel pressures [Pa].
    cp : dict
        The compressor's result (``m_de`` [kg/s], ``T_1`` [K], ``p_1`` [Pa], ``h_1`` [J/kg]).
    g_deox : float
        O2 mass fraction of the compressed gas [-].
    so : object
        LOX-vessel saturation (``T_so`` [K], ``h_v`` [J/kg]).
    m_ox_guess : float, optional
        First guess of the flow [kg/s] (without `warm`).
    warm : dict, optional
        The previous evaluation's :data:`WARM_KEYS`.

    Returns
    -------
    dict
        ``m_ox`` [kg/s], ``m_osh`` (the flow the OSH was solved with) [kg/s],
        ``sh`` the OSH result, ``dp_cold`` [Pa], ``slope`` [-].
    """
    m_de, T_1, p_1, h_1 = cp["m_de"], cp["T_1"], cp["p_1"], cp["h_1"]
    # without a warm start: the O2 leaves the OSH a few kelvin below the gas inlet, or as it
    # came if the OSH has no duty
    T_3_guess = T_1 - DT_3_GUESS if m_de > wiring.M_DE_MIN else so.T_so
    m, slope = first_guess(model, x_ocv, p_b, p_so, m_ox_guess, warm, T_3_guess)
    prev = None  # (m, G(m), OSH result, drop) of the previous OSH solution
    hint = math.nan, math.nan  # the previous evaluation's OSH roots (T_cs, T_cs_coarse)
    if warm is not None and "T_3" in warm:
        hint = warm.get("T_cs", math.nan), warm.get("T_cs_coarse", math.nan)
    for _ in range(40):
        m_osh = max(m, M_OX_MIN)
        dp_cold = osh.cold_side_dp(model.fl, model.p.osh, m_osh, p_so, so.T_so)
        sh = _osh(model, m_de, g_deox, T_1, p_1, h_1, m_osh, p_so, so, prev, hint)
        G = _valve(model, x_ocv, p_b, p_so, dp_cold, sh.T_3)
        if abs(G - m) <= TOL_M_OX_ABS + TOL_M_OX * m:
            return dict(m_ox=G, m_osh=m_osh, sh=sh, dp_cold=dp_cold, slope=slope)
        if prev is not None and abs(m - prev[0]) > SECANT_MIN * m_osh:
            s_new = (G - prev[1]) / (m - prev[0])  # secant slope of G
            if math.isfinite(s_new) and abs(s_new) < 0.9:
                slope = s_new
                done = _between(model, x_ocv, p_b, p_so, so, prev, (m, G, sh, dp_cold), slope)
                if done is not None:
                    return done
        prev = (m, G, sh, dp_cold)
        nxt = m + (G - m) / (1.0 - slope)  # Newton step on m - G(m) with the estimated slope
        m = nxt if nxt >= 0.0 else G
    return dict(m_ox=G, m_osh=m_osh, sh=sh, dp_cold=dp_cold, slope=slope)


def _osh(model, m_de: float, g_deox: float, T_1: float, p_1: float, h_1: float, m_osh: float,
         p_so: float, so, prev, hint: tuple[float, float] = (math.nan, math.nan)) -> osh.OSHResult:
    """The OSH at O2 flow `m_osh` [kg/s] (:func:`cryothermal.wiring.osh_step`).

    Its two root searches start from the roots (hot outlet and first pass's root) of a
    solution at nearby inputs (:func:`.osh.solve_osh_near`: the same result to rounding,
    about 1e-13 of T_3, from a fifth of the residuals): after a first solution `prev`
    (m, G, result, drop) at a flow within :data:`NEAR` of it, that solution's; for the
    first solution, the previous evaluation's `hint` (T_cs, T_cs_coarse) [K] (NaN: none).
    """
    if m_de > wiring.M_DE_MIN:
        T_near, T_near_coarse = math.nan, math.nan
        if prev is not None:
            if prev[0] > M_OX_MIN and abs(m_osh - prev[0]) <= NEAR * prev[0]:
                T_near, T_near_coarse = prev[2].T_cs, prev[2].T_coarse
        else:
            T_near, T_near_coarse = hint
        if math.isfinite(T_near) or math.isfinite(T_near_coarse):
            return osh.solve_osh_near(model.fl, model.p.osh, m_de, g_deox, T_1, p_1, m_osh, p_so,
                                      so.T_so, so.h_v, model.T_triple_CO2, T_near, T_near_coarse)
    return wiring.osh_step(model, m_de, g_deox, T_1, p_1, h_1, m_osh, p_so, so)


def _between(model, x_ocv, p_b, p_so, so, a, b, slope) -> dict | None:
    """The Newton step from two OSH solutions `a`, `b` = (m, G, sh, dp), taken without a third
    solution if the interpolated OSH is good to the tolerance there (module docstring); None if
    not."""
    m_a, m_b = a[0], b[0]
    m = b[0] + (b[1] - b[0]) / (1.0 - slope)
    if not (m > M_OX_MIN and m_a > M_OX_MIN and m_b > M_OX_MIN):
        return None
    if abs(m - m_a) * abs(m - m_b) > TOL_M_OX * m * m:
        return None
    w = (m - m_a) / (m_b - m_a)
    sh = _interpolate(a[2], b[2], w)
    sh = replace(sh, h_3=so.h_v + sh.Q / m)  # the energy balance exact at the flow taken
    dp_cold = a[3] + w * (b[3] - a[3])
    G = _valve(model, x_ocv, p_b, p_so, dp_cold, sh.T_3)
    if abs(G - m) > TOL_M_OX_ABS + TOL_M_OX * m:
        return None
    return dict(m_ox=G, m_osh=m, sh=sh, dp_cold=dp_cold, slope=slope)
