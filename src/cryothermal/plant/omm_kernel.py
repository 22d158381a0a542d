"""Compiled OMM block and the slopes of a dry O2/CO2 gas: :mod:`.omm` in machine code.

The functions repeat, operation for operation, the Python of
:mod:`cryothermal.plant.omm` (``balances``, ``state_derivatives`` and
``dry_gas_slopes``), with the species' table buffers ``bO, bC, bW`` and molar
masses ``MO, MC, MW`` as arguments (the leading arguments of
:mod:`cryothermal.properties.mixture_kernels`), so that the tables path returns
the same numbers (``tests/test_engine_kernel.py``).  The slopes are the analytic derivatives of
the tables' interpolants (:func:`cryothermal.properties.kernels.gas_state`)
combined by Dalton's rule.  A status is returned last: 0 ok, not 0 when a
state is outside the tables or is a case the Python treats itself (a pure gas,
``g`` not strictly between 0 and 1); the caller then runs the Python reference.
"""

from __future__ import annotations

import math

import numpy as np

from ..properties import kernels as K
from ..properties import mixture_kernels as MK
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
    out = np.empty(8)
    if K.gas_state(bO, T, yO * p, out) != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    hO, rO, hTO, hpO, rTO, rpO = out[0], out[2], out[4], out[5], out[6], out[7]
    if K.gas_state(bC, T, yC * p, out) != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    hC, rC, hTC, hpC, rTC, rpC = out[0], out[2], out[4], out[5], out[6], out[7]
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
def solve3(A, b):
    """x of ``A x = b`` (3x3) by Gaussian elimination with partial pivoting, written out;
    `A` and `b` are overwritten.  Returns x0, x1, x2 and the status (:data:`ST_PYTHON`
    for a zero pivot: a singular matrix)."""
    for k in range(3):
        piv = k
        for i in range(k + 1, 3):
            if abs(A[i, k]) > abs(A[piv, k]):
                piv = i
        if A[piv, k] == 0.0:
            return 0.0, 0.0, 0.0, ST_PYTHON
        if piv != k:
            for j in range(3):
                A[k, j], A[piv, j] = A[piv, j], A[k, j]
            b[k], b[piv] = b[piv], b[k]
        for i in range(k + 1, 3):
            f = A[i, k] / A[k, k]
            for j in range(k + 1, 3):
                A[i, j] -= f * A[k, j]
            b[i] -= f * b[k]
    x2 = b[2] / A[2, 2]
    x1 = (b[1] - A[1, 2] * x2) / A[1, 1]
    x0 = (b[0] - A[0, 1] * x1 - A[0, 2] * x2) / A[0, 0]
    return x0, x1, x2, 0


@njit(cache=True)
def _inventory(bO, bC, bW, MO, MC, MW, p, T, g, V, out):
    """(M, U, M_ox) of the volume `V` [m3] of dry gas at (`p`, `T`, `g`) into `out`; status."""
    h, s, rho, cp, st = MK.gas(bO, bC, bW, MO, MC, MW, g, 1.0 - g, 0.0, T, p)
    if st != 0:
        return st
    M = rho * V
    out[0], out[1], out[2] = M, M * (h - p / rho), g * M
    return 0


@njit(cache=True)
def _rates_differences(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox, V_b, dM, dU, dMox):
    """:func:`state_derivatives` with central differences of the inventories."""
    x0 = np.array([p_b, T_b, g_sox])
    steps = np.array([1e-4 * p_b, 1e-4 * T_b, 1e-6])
    Jm = np.empty((3, 3))
    hi_v, lo_v = np.empty(3), np.empty(3)
    for k in range(3):
        hi, lo = x0.copy(), x0.copy()
        hi[k] += steps[k]
        lo[k] -= steps[k]
        if (_inventory(bO, bC, bW, MO, MC, MW, hi[0], hi[1], hi[2], V_b, hi_v) != 0
                or _inventory(bO, bC, bW, MO, MC, MW, lo[0], lo[1], lo[2], V_b, lo_v) != 0):
            return 0.0, 0.0, 0.0, 1
        for i in range(3):
            Jm[i, k] = (hi_v[i] - lo_v[i]) / (2.0 * steps[k])
    return solve3(Jm, np.array([dM, dU, dMox]))


@njit(cache=True)
def state_derivatives(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox, V_b, dM, dU, dMox, analytic):
    """dp_b/dt [Pa/s], dT_b/dt [K/s], dg_sox/dt [1/s] from the balances, and the status;
    `analytic` the slopes of :func:`dry_gas_slopes` instead of central differences."""
    if not (math.isfinite(p_b) and math.isfinite(T_b) and math.isfinite(g_sox)):
        return 0.0, 0.0, 0.0, ST_PYTHON
    if not analytic:
        return _rates_differences(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox, V_b, dM, dU, dMox)
    rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g, st = dry_gas_slopes(bO, bC, MO, MC, T_b, p_b, g_sox)
    if st != 0:
        return 0.0, 0.0, 0.0, st
    dp, dT, dg = solve_rates(g_sox, V_b, rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g,
                             dM, dU, dMox)
    return dp, dT, dg, 0
