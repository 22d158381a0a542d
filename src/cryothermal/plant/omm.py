"""Block 2 - the oxygen mixing manifold (OMM, with the ROCM).

Three inflows - superheated O2 (m_ox, h_3), vent gas (m_i, g_iox, h_4) and
recirculated gas (m_r, g_deox, h_r) - and one outflow to the engine (m_s,
g_sox, h_s).  Balances (paper eqs. 2.1-2.3):

* ``dM_b/dt  = m_ox + m_i + m_r - m_s``
* ``dU_b/dt  = m_ox h_3 + m_i h_4 + m_r h_r - m_s h_s``
* ``dM_ox/dt = m_ox + g_iox m_i + g_deox m_r - g_sox m_s``

with ``M_b = rho(p_b, T_b, g_sox) V_b``, ``U_b = M_b (h - p/rho)`` (Dalton
mixture, real gases) and ``M_ox = g_sox M_b``.  The three time derivatives of
(p_b, T_b, g_sox) follow from these through the 3x3 Jacobian of
(M_b, U_b, M_ox) with respect to (p_b, T_b, g_sox).
"""

from __future__ import annotations

import numpy as np

from ..properties import Fluids
from ..properties import mixtures as mx

BLOCK = "OMM"


def balances(m_ox: float, h_3: float, m_i: float, g_iox: float, h_4: float,
             m_r: float, g_deox: float, h_r: float, m_s: float, g_sox: float,
             h_s: float) -> tuple[float, float, float]:
    """Right-hand sides of eqs. 2.1-2.3: dM_b/dt [kg/s], dU_b/dt [W], dM_ox/dt [kg/s]."""
    dM = m_ox + m_i + m_r - m_s
    dU = m_ox * h_3 + m_i * h_4 + m_r * h_r - m_s * h_s
    dMox = m_ox + g_iox * m_i + g_deox * m_r - g_sox * m_s
    return dM, dU, dMox


def _inventory(fl: Fluids, p: float, T: float, g: float, V: float) -> np.ndarray:
    st = mx.gas(fl, T, p, mx.dry(g), BLOCK)
    M = st.rho * V
    return np.array([M, M * (st.h - p / st.rho), g * M])


def state_derivatives(fl: Fluids, p_b: float, T_b: float, g_sox: float, V_b: float,
                      dM: float, dU: float, dMox: float) -> tuple[float, float, float]:
    """dp_b/dt [Pa/s], dT_b/dt [K/s], dg_sox/dt [1/s] from the balances."""
    x0 = np.array([p_b, T_b, g_sox])
    steps = np.array([1e-4 * p_b, 1e-4 * T_b, 1e-6])
    Jm = np.empty((3, 3))
    for k in range(3):  # central differences
        hi, lo = x0.copy(), x0.copy()
        hi[k] += steps[k]
        lo[k] -= steps[k]
        Jm[:, k] = (_inventory(fl, *hi, V_b) - _inventory(fl, *lo, V_b)) / (2.0 * steps[k])
    return tuple(np.linalg.solve(Jm, np.array([dM, dU, dMox])))
