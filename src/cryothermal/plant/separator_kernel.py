"""Compiled separator block and recirculation pipe: :mod:`.separator` and :mod:`.bypass`
in machine code.

The functions repeat, operation for operation, the Python of
:func:`cryothermal.plant.separator.separate`, of the separator step of
:mod:`cryothermal.wiring` (with the recirculated gas density), of
:func:`cryothermal.plant.separator.pressure_rate` (the separator pressure
equation 3.1 with the analytic slopes of its dry-gas inventory: the derivatives of
the tables' interpolants, :func:`.omm_kernel.dry_gas_slopes` and the water
saturation line's :func:`cryothermal.properties.kernels.saturation_slopes`) and of
:func:`cryothermal.plant.bypass.pipe_flow`, so that the tables path returns the
same numbers (``tests/test_engine_kernel.py``).  Arguments ``bO, bC, bW`` and
``MO, MC, MW``: the species' table buffers and molar masses.  A status is
returned last: 0 ok, 1 a state outside the tables, :data:`ST_PYTHON` a case the
Python treats itself (a division by zero, an input that is not finite); the
caller then runs the Python reference, which falls back to the exact path or
raises its own error.
"""

from __future__ import annotations

import math

from ..properties import kernels as K
from ..properties import mixture_kernels as MK
from ..properties.kernels import njit
from .omm_kernel import dry_gas_slopes

#: status: the Python reference handles the case
ST_PYTHON = 4


@njit(cache=True)
def separate(bO, bC, bW, MO, MC, MW, m_e, w_O2, w_H2O, h_ex, p_c, T_ws):
    """The separator (:func:`.separator.separate`) fed `m_e` [kg/s] of exhaust of O2 and H2O
    mass fractions `w_O2`, `w_H2O` [-] and enthalpy `h_ex` [J/kg], at `p_c` [Pa] and `T_ws` [K].

    Returns g_deox [-], m_e1 [kg/s], m_H2O [kg/s], m_H2O_dh [kg/s], h_e1 [J/kg], Q_wc [W],
    p_w [Pa] and the status.
    """
    if not (math.isfinite(m_e) and math.isfinite(w_O2) and math.isfinite(w_H2O)
            and math.isfinite(h_ex) and math.isfinite(p_c) and math.isfinite(T_ws)):
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ST_PYTHON
    m_H2O = w_H2O * m_e
    m_dry = m_e - m_H2O
    if m_dry == 0.0 or p_c == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ST_PYTHON
    g_deox = w_O2 * m_e / m_dry
    lp = K.sat_first(bW, K.H_SATT, T_ws)
    if lp != lp:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    p_w = math.exp(lp)
    y_w = p_w / p_c
    M_dry, st = MK.molar_mass(g_deox, 1.0 - g_deox, 0.0, MO, MC, MW)
    if st != 0 or y_w == 1.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ST_PYTHON
    m_dh = m_dry * y_w / (1.0 - y_w) * MW / M_dry
    h_e1, _, _, _, st = MK.gas(bO, bC, bW, MO, MC, MW, g_deox, 1.0 - g_deox, 0.0, T_ws, p_c - p_w)
    if st != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, st
    h_w, _, _, _, st = K.liquid(bW, T_ws, p_c)
    if st != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, st
    Q_wc = m_e * h_ex - m_dry * h_e1 - m_H2O * h_w
    return g_deox, m_dry, m_H2O, m_dh, h_e1, Q_wc, p_w, 0


@njit(cache=True)
def step(bO, bC, bW, MO, MC, MW, m_e, w_O2, w_H2O, h_ex, p_c, T_ws):
    """The separator step (:func:`cryothermal.wiring.separator_step`): :func:`separate`'s
    results (g_deox, m_e1, m_H2O, m_H2O_dh, h_e1, Q_wc, p_w), then the density [kg/m3] of
    the recirculated gas at (`T_ws`, `p_c`), and the status."""
    g, m_e1, m_H2O, m_dh, h_e1, Q_wc, p_w, st = separate(bO, bC, bW, MO, MC, MW, m_e, w_O2, w_H2O,
                                                         h_ex, p_c, T_ws)
    if st != 0:
        return g, m_e1, m_H2O, m_dh, h_e1, Q_wc, p_w, 0.0, st
    _, _, rho_r, _, st = MK.gas(bO, bC, bW, MO, MC, MW, g, 1.0 - g, 0.0, T_ws, p_c)
    return g, m_e1, m_H2O, m_dh, h_e1, Q_wc, p_w, rho_r, st


@njit(cache=True)
def _rate(bO, bC, bW, MO, MC, p_c, T_ws, g_deox, p_w, V_ws, dMws, dg_deox, dT_ws_dt):
    """:func:`pressure_rate` past its checks of the inputs."""
    rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g, st = dry_gas_slopes(bO, bC, MO, MC, T_ws,
                                                                    p_c - p_w, g_deox)
    if st != 0:
        return 0.0, 0.0, st
    Mws0 = rho * V_ws
    dMws_dp = rho_p * V_ws
    rate_other = 0.0
    if dg_deox != 0.0:
        rate_other += rho_g * V_ws * dg_deox
    if dT_ws_dt != 0.0:
        if not p_w > 0.0:
            return 0.0, 0.0, ST_PYTHON
        dTdp, _, _, st = K.saturation_slopes(bW, math.log(p_w), False)
        if st != 0:
            return 0.0, 0.0, st
        rate_other += (rho_T - rho_p / dTdp) * V_ws * dT_ws_dt
    return (dMws - rate_other) / dMws_dp, Mws0, 0


@njit(cache=True)
def pressure_rate(bO, bC, bW, MO, MC, MW, p_c, T_ws, g_deox, p_w, V_ws, dMws, dg_deox, dT_ws_dt):
    """dp_c/dt [Pa/s] of the separator (eq. 3.1, :func:`.separator.pressure_rate`, with the
    analytic slopes of its inventory), its dry-gas mass M_ws [kg] and the status."""
    if not (math.isfinite(dMws) and math.isfinite(dg_deox) and math.isfinite(dT_ws_dt)
            and math.isfinite(V_ws) and math.isfinite(p_w) and math.isfinite(p_c)
            and math.isfinite(T_ws) and math.isfinite(g_deox)):
        return 0.0, 0.0, ST_PYTHON
    return _rate(bO, bC, bW, MO, MC, p_c, T_ws, g_deox, p_w, V_ws, dMws, dg_deox, dT_ws_dt)


@njit(cache=True)
def pipe_flow(dp, rho, D, Kp):
    """Mass flow [kg/s] driven by `dp` [Pa] through the pipe (:func:`.bypass.pipe_flow`), status."""
    if not (rho >= 0.0 and Kp != 0.0 and math.isfinite(dp)):
        return 0.0, ST_PYTHON
    A = math.pi * D * D / 4.0
    a = 2.0 * rho * abs(dp) / Kp
    if a < 0.0:
        return 0.0, ST_PYTHON
    return math.copysign(A * math.sqrt(a), dp), 0
