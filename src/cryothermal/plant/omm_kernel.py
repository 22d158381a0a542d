"""Compiled OMM block and the slopes of a dry O2/CO2 gas: :mod:`.omm` in machine code.

The functions repeat, operation for operation, the Python of
:mod:`cryothermal.plant.omm` (``balances``, ``state_derivatives`` and
``dry_gas_slopes``), with the species' table buffers ``bO, bC, bW`` and molar
masses ``MO, MC, MW`` as arguments (the leading arguments of
:mod:`cryothermal.properties.mixture_kernels`), so that the tables path returns
the same numbers (``tests/test_engine_kernel.py``).  The OMM's state derivatives
(eqs. 2.1-2.3) are solved with the analytic slopes of its inventories: the
derivatives of the tables' interpolants (:func:`cryothermal.properties.kernels.gas_slopes`,
as ``TableFluids.gas_slopes``) combined by Dalton's rule, so that
the slopes are those of the very densities and enthalpies the tables give.  A status
is returned last: 0 ok, not 0 when a state is outside the tables or is a case the
Python treats itself (a pure gas, ``g`` not strictly between 0 and 1); the caller
then runs the Python reference.
"""

from __future__ import annotations

import math

from ..properties import kernels as K
from ..properties.kernels import njit

#: status: the Python reference handles the case (a pure gas, or an input that is not finite)
ST_PYTHON = 4


@njit(cache=True)
def dry_gas_slopes(bO, bC, MO, MC, T, p, g):
    """A dry O2/CO2 gas of O2 mass fraction `g` [-] at `T` [K], `p` [Pa] (Dalton) and its slopes.

    Returns rho [kg/m3], h [J/kg], drho/dp [kg/(m3 Pa)], drho/dT [kg/(m3 K)],
    drho/dg [kg/m3], dh/dp [J/(kg Pa)], dh/dT [J/(kg K)], dh/dg [J/kg], status.
    ``d/dg`` moves the mole fractions, so the partial pressures, with the mass fractions.
    """
    if not (g > 0.0 and g < 1.0 and p > 0.0 and math.isfinite(T) and math.isfinite(p)):
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, ST_PYTHON
    wO, wC = g, 1.0 - g
    nO = wO / MO
    nC = wC / MC
    tot = nO + nC
    yO, yC = nO / tot, nC / tot
    dy = (nC / MO + nO / MC) / (tot * tot)       # d y_O2 / dg = - d y_CO2 / dg
    hO, _, rO, _, hTO, hpO, rTO, rpO, st = K.gas_slopes(bO, T, yO * p)
    if st != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    hC, _, rC, _, hTC, hpC, rTC, rpC, st = K.gas_slopes(bC, T, yC * p)
    if st != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    h = 0.0 + wO * hO + wC * hC
    rho = 0.0 + rO + rC
    rho_p = yO * rpO + yC * rpC
    rho_T = rTO + rTC
    rho_g = p * dy * (rpO - rpC)
    h_p = wO * yO * hpO + wC * yC * hpC
    h_T = wO * hTO + wC * hTC
    h_g = hO - hC + p * dy * (wO * hpO - wC * hpC)
    return rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g, 0


@njit(cache=True)
def balances(m_ox, h_3, m_i, g_iox, h_4, m_r, g_deox, h_r, m_s, g_sox, h_s):
    """Right-hand sides of eqs. 2.1-2.3: dM_b/dt [kg/s], dU_b/dt [W], dM_ox/dt [kg/s]."""
    dM = m_ox + m_i + m_r - m_s
    dU = m_ox * h_3 + m_i * h_4 + m_r * h_r - m_s * h_s
    dMox = m_ox + g_iox * m_i + g_deox * m_r - g_sox * m_s
    return dM, dU, dMox


@njit(cache=True)
def solve_rates(g, V, rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g, dM, dU, dMox):
    """dp/dt [Pa/s], dT/dt [K/s], dg/dt [1/s] of a volume `V` [m3] of dry gas from its mass,
    energy and O2 balances, given the gas's state and slopes (:func:`dry_gas_slopes`).

    ``M = rho V``, ``U = V (rho h - p)``, ``M_ox = g M``: the O2 row is ``g`` times the
    mass row plus ``M`` in its ``g`` column, so ``dg/dt = (dM_ox/dt - g dM/dt) / M`` and
    (dp/dt, dT/dt) solve the 2x2 system of the mass and energy rows (Cramer's rule).
    """
    M = rho * V
    a11, a12, a13 = V * rho_p, V * rho_T, V * rho_g
    a21 = V * (rho_p * h + rho * h_p - 1.0)
    a22 = V * (rho_T * h + rho * h_T)
    a23 = V * (rho_g * h + rho * h_g)
    dg = (dMox - g * dM) / M
    r1 = dM - a13 * dg
    r2 = dU - a23 * dg
    det = a11 * a22 - a12 * a21
    return (r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det, dg


@njit(cache=True)
def state_derivatives(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox, V_b, dM, dU, dMox):
    """dp_b/dt [Pa/s], dT_b/dt [K/s], dg_sox/dt [1/s] from the balances with the slopes of
    :func:`dry_gas_slopes` (:func:`solve_rates`), and the status (`bW`, `MW` unused: the
    leading arguments of the mixture kernels)."""
    if not (math.isfinite(p_b) and math.isfinite(T_b) and math.isfinite(g_sox)):
        return 0.0, 0.0, 0.0, ST_PYTHON
    rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g, st = dry_gas_slopes(bO, bC, MO, MC, T_b, p_b, g_sox)
    if st != 0:
        return 0.0, 0.0, 0.0, st
    dp, dT, dg = solve_rates(g_sox, V_b, rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g,
                             dM, dU, dMox)
    return dp, dT, dg, 0
