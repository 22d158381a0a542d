"""Compiled engine block: :mod:`.engine`'s map look-ups and exhaust in machine code.

The functions here repeat, operation for operation, the Python of
:mod:`cryothermal.plant.engine` and of the engine steps of
:mod:`cryothermal.wiring` (``engine_fuel``, ``engine_step``) and of the model's
``_g_deox_rate``, so that the tables path returns the same numbers to the last
digit (``tests/test_engine_kernel.py``).  Linear interpolation is numpy's
``interp`` written out (the same operations: the slope of the cell times the
distance from its left node, the node's value at a node, held at the ends).

Arguments: ``eb`` the engine buffer of :func:`pack` (the map, the fuel and the
engine's parameters in one ``float64`` array), ``bO, bC, bW`` and ``MO, MC, MW``
the species' table buffers and molar masses (the leading arguments of
:mod:`cryothermal.properties.mixture_kernels`).  Every function that can fail
returns a status last: 0 ok; :data:`ST_PYTHON` for a case the Python treats
itself (a speed or rack that is not finite, a state outside the tables, an O2
excess ratio below its minimum: the Python reference then falls back to the
exact path or raises its own error).
"""

from __future__ import annotations

import math

import numpy as np

from ..parameters import EngineMap
from ..properties import Fuel
from ..properties import mixture_kernels as MK
from ..properties.kernels import njit
from ..units import RPM

#: status: the Python reference handles the case (raises, or falls back to the exact path)
ST_PYTHON = 4
#: status: the O2 excess ratio is below its minimum (the Python raises OperatingPointError)
ST_LAMBDA = 5

# scalar slots of the engine buffer, then the arrays (offsets in the slots)
E_NN, E_NL, E_NC, E_DERATE, E_VD, E_XCOOL = 0, 1, 2, 3, 4, 5
E_AO2, E_BCO2, E_CH2O, E_LHV, E_LMIN, E_DPEX = 6, 7, 8, 9, 10, 11
E_N, E_CMAX, E_ETA, E_LOAD, E_Q, E_CL, E_CR = 12, 13, 14, 15, 16, 17, 18
E_HEADER = 20


def pack(emap: EngineMap, fuel: Fuel, lambda_min: float, dp_ex: float) -> np.ndarray:
    """The engine buffer: map `emap` (:class:`~cryothermal.parameters.EngineMap`), `fuel`
    (:class:`~cryothermal.properties.Fuel`), the smallest O2 excess ratio `lambda_min` [-]
    and the exhaust pressure drop `dp_ex` [Pa], in one flat ``float64`` array.

    The fuel per cycle at the map's points [kg/cycle] is tabulated here with the
    operations of :func:`.engine.fuel_flow` (the same numbers).
    """
    load = emap.load
    P_tab = emap.C_max_air[:, None] * emap.derate * load[None, :] * emap.n[:, None] * RPM
    q_tab = emap.bsfc_air / emap.derate * P_tab / (emap.n[:, None] / 120.0)
    arrays = [emap.n, emap.C_max_air, emap.eta_v, load, q_tab.ravel(), emap.cool_load, emap.cool_rel]
    head = np.zeros(E_HEADER)
    head[E_NN], head[E_NL], head[E_NC] = len(emap.n), len(load), len(emap.cool_load)
    head[E_DERATE], head[E_VD], head[E_XCOOL] = emap.derate, emap.V_d, emap.x_cool
    head[E_AO2], head[E_BCO2], head[E_CH2O], head[E_LHV] = fuel.a_O2, fuel.b_CO2, fuel.c_H2O, fuel.LHV
    head[E_LMIN], head[E_DPEX] = lambda_min, dp_ex
    off = E_HEADER
    for slot, a in zip(range(E_N, E_CR + 1), arrays):
        head[slot] = off
        off += a.size
    return np.ascontiguousarray(np.concatenate([head] + [np.asarray(a, float).ravel() for a in arrays]))


@njit(cache=True)
def interp(x, xp, fp, o, n, stride):
    """numpy's ``interp(x, xp, f)`` with ``f[k] = fp[o + k * stride]`` (`n` nodes; x finite)."""
    if x > xp[n - 1]:
        return fp[o + (n - 1) * stride]
    if x < xp[0] or n == 1:
        return fp[o]
    if x == xp[n - 1]:
        return fp[o + (n - 1) * stride]
    lo, hi = 0, n - 1           # xp[lo] <= x < xp[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    f0 = fp[o + lo * stride]
    if xp[lo] == x:
        return f0
    f1 = fp[o + hi * stride]
    slope = (f1 - f0) / (xp[hi] - xp[lo])
    r = slope * (x - xp[lo]) + f0
    if r != r:
        r = slope * (x - xp[hi]) + f1
        if r != r and f0 == f1:
            r = f0
    return r


@njit(cache=True)
def _arr(eb, slot, n):
    o = int(eb[slot])
    return eb[o:o + n]


@njit(cache=True)
def speed_range(eb):
    """Lowest and highest tabulated speed [rpm]."""
    nn = int(eb[E_NN])
    o = int(eb[E_N])
    return eb[o], eb[o + nn - 1]


@njit(cache=True)
def c_max(eb, n):
    """Full-load torque [N m] at speed `n` [rpm] inside the map (:func:`.engine.C_max`)."""
    nn = int(eb[E_NN])
    cm = _arr(eb, E_CMAX, nn)
    return eb[E_DERATE] * interp(n, _arr(eb, E_N, nn), cm, 0, nn, 1)


@njit(cache=True)
def fuel_flow(eb, n, C_m):
    """Fuel flow [kg/s] at speed `n` [rpm] inside the map and torque `C_m` [N m]
    (:func:`.engine.fuel_flow`)."""
    nn, nl = int(eb[E_NN]), int(eb[E_NL])
    xn = _arr(eb, E_N, nn)
    load = _arr(eb, E_LOAD, nl)
    q_tab = _arr(eb, E_Q, nn * nl)
    x = C_m / c_max(eb, n)
    if x < load[0]:
        q0 = interp(n, xn, q_tab, 0, nn, nl)
        q1 = interp(n, xn, q_tab, 1, nn, nl)
        q = q0 + (x - load[0]) * (q1 - q0) / (load[1] - load[0])
    else:
        q_load = np.empty(nl)
        for j in range(nl):
            q_load[j] = interp(n, xn, q_tab, j, nn, nl)
        q = interp(x, load, q_load, 0, nl, 1)
    return q * n / 120.0


@njit(cache=True)
def engine_fuel(eb, n, g_r):
    """Fuel flow [kg/s] at speed `n` [rpm] and rack `g_r` [-], the map held at its speed ends
    (:func:`cryothermal.wiring.engine_fuel`; `n`, `g_r` finite)."""
    if g_r <= 0.0 or n <= 0.0:
        return 0.0
    lo, hi = speed_range(eb)
    n_map = min(max(n, lo), hi)
    return fuel_flow(eb, n_map, g_r * c_max(eb, n_map)) * (n / n_map)


@njit(cache=True)
def intake_flow(eb, n, rho_b):
    """Intake mass flow [kg/s] at speed `n` [rpm] and manifold density `rho_b` [kg/m3]."""
    nn = int(eb[E_NN])
    eta = interp(n, _arr(eb, E_N, nn), _arr(eb, E_ETA, nn), 0, nn, 1)
    return eta * rho_b * eb[E_VD] * n / 120.0


@njit(cache=True)
def x_cool(eb, g_r):
    """Fraction [-] of the fuel's LHV rejected to coolant, oil and surroundings at load `g_r`."""
    nc = int(eb[E_NC])
    return eb[E_XCOOL] * interp(g_r, _arr(eb, E_CL, nc), _arr(eb, E_CR, nc), 0, nc, 1)


@njit(cache=True)
def exhaust(eb, bO, bC, bW, MO, MC, MW, m_s, g_sox, h_s, m_fuel, P_engine, p_ex, g_r):
    """Combustion products and exhaust temperature (:func:`.engine.exhaust`).

    Returns m_e [kg/s], w_O2, w_CO2, w_H2O [-], T_ex [K], h_ex [J/kg], Q_cool [W],
    lambda_ox [-] and the status (:data:`ST_LAMBDA` below the smallest excess ratio).
    """
    O2_in = g_sox * m_s
    O2_burnt = eb[E_AO2] * m_fuel
    lam = O2_in / O2_burnt if O2_burnt > 0 else math.inf
    if lam < eb[E_LMIN]:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, lam, ST_LAMBDA
    m_e = m_s + m_fuel
    if m_e == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, lam, ST_PYTHON
    m_O2 = O2_in - O2_burnt
    m_CO2 = (1.0 - g_sox) * m_s + eb[E_BCO2] * m_fuel
    m_H2O = eb[E_CH2O] * m_fuel
    wO, wC, wW = m_O2 / m_e, m_CO2 / m_e, m_H2O / m_e
    LHV = eb[E_LHV]
    Q_cool = x_cool(eb, g_r) * m_fuel * LHV
    h_ex = (m_s * h_s + m_fuel * LHV - P_engine - Q_cool) / m_e
    T_ex, st = MK.T_from_h(bO, bC, bW, MO, MC, MW, wO, wC, wW, h_ex, p_ex, 700.0, 1e-9)
    return m_e, wO, wC, wW, T_ex, h_ex, Q_cool, lam, st


@njit(cache=True)
def step(eb, bO, bC, bW, MO, MC, MW, n, g_r, p_b, T_b, g_sox, p_c):
    """The engine step (:func:`cryothermal.wiring.engine_step`) at speed `n` [rpm], rack
    `g_r` [-], OMM state (`p_b` [Pa], `T_b` [K], `g_sox` [-]), separator pressure `p_c` [Pa].

    Returns an array (n_map, C_m, P_engine, m_fuel, h_s, s_s, rho_s, cp_s, m_s, m_e, w_O2,
    w_CO2, w_H2O, T_ex, h_ex, Q_cool, lambda_ox) and the status.
    """
    out = np.empty(17)
    if not (math.isfinite(n) and math.isfinite(g_r) and math.isfinite(p_b) and math.isfinite(T_b)
            and math.isfinite(g_sox) and math.isfinite(p_c)):
        return out, ST_PYTHON
    lo, hi = speed_range(eb)
    n_map = min(max(n, lo), hi)
    C_m = g_r * c_max(eb, n_map)
    P_engine = C_m * n * RPM
    m_fuel = engine_fuel(eb, n, g_r)
    h_s, s_s, rho_s, cp_s, st = MK.gas(bO, bC, bW, MO, MC, MW, g_sox, 1.0 - g_sox, 0.0, T_b, p_b)
    if st != 0:
        return out, st
    m_s = intake_flow(eb, n, rho_s)
    m_e, wO, wC, wW, T_ex, h_ex, Q_cool, lam, st = exhaust(
        eb, bO, bC, bW, MO, MC, MW, m_s, g_sox, h_s, m_fuel, P_engine, p_c + eb[E_DPEX], g_r)
    out[0], out[1], out[2], out[3] = n_map, C_m, P_engine, m_fuel
    out[4], out[5], out[6], out[7], out[8] = h_s, s_s, rho_s, cp_s, m_s
    out[9], out[10], out[11], out[12] = m_e, wO, wC, wW
    out[13], out[14], out[15], out[16] = T_ex, h_ex, Q_cool, lam
    return out, st


@njit(cache=True)
def g_deox_rate(eb, n, g_r, dg_r, m_s, g_sox, m_fuel, dn, drho_rel, dg_sox):
    """Time derivative [1/s] of the dry exhaust's O2 mass fraction (the model's
    ``_g_deox_rate``: the same directional differences of the map); status."""
    if not (math.isfinite(n) and math.isfinite(g_r) and math.isfinite(dn) and math.isfinite(dg_r)):
        return 0.0, ST_PYTHON
    a_O2, c_H2O = eb[E_AO2], eb[E_CH2O]
    den = m_s + (1.0 - c_H2O) * m_fuel
    g = (g_sox * m_s - a_O2 * m_fuel) / den
    dm_s = m_s * drho_rel
    dm_f = 0.0
    if dn != 0.0 or dg_r != 0.0:
        e1 = 1e-3 / abs(dn) if dn else math.inf
        e2 = 1e-7 / abs(dg_r) if dg_r else math.inf
        eps = min(e1, e2)
        if dn != 0.0:
            m1 = intake_flow(eb, n + eps * dn, 1.0)
            dm_s += m_s * (m1 / intake_flow(eb, n, 1.0) - 1.0) / eps
        n1, g1 = n + eps * dn, g_r + eps * dg_r
        if not (math.isfinite(n1) and math.isfinite(g1)):
            return 0.0, ST_PYTHON
        dm_f = (engine_fuel(eb, n1, g1) - m_fuel) / eps
    return ((g_sox - g) * dm_s + m_s * dg_sox - (a_O2 + g * (1.0 - c_H2O)) * dm_f) / den, 0
