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
(M_b, U_b, M_ox) with respect to (p_b, T_b, g_sox): central differences of the
inventories (solved by LAPACK here, by Gaussian elimination with partial
pivoting written out in the compiled twin, :func:`~.omm_kernel.solve3`: the two
agree to rounding), or with ``analytic=True`` its analytic form from the
property slopes of the two species (:func:`dry_gas_slopes`), where the O2 row is
``g_sox`` times the mass row plus ``M_b`` in its ``g_sox`` column: ``dg_sox/dt``
first, then a 2x2 by Cramer's rule.  The differences stay the default
(:data:`ANALYTIC_SLOPES`): the analytic slopes move the stored reference run by
at most 2.5e-8 of a quadrature's scale (its states by 6e-10 at most), but they
call ``Fluids.gas_slopes``, a property call that the tables-vs-HEOS test of the
recorded calls (``tests/test_property_tables.py``) does not know yet (there
dh/dp of the near-ideal O2 differs by 1e-3 relative between the two paths).

On the tables (:class:`~cryothermal.properties.tables.TableFluids`) the
functions call their compiled twins in :mod:`.omm_kernel` (the same operations,
the 3x3 solve apart: within 1e-12 relative); the Python here is the reference and
the exact-property path.
"""

from __future__ import annotations

import numpy as np

from ..properties import Fluids
from ..properties import mixtures as mx
from . import omm_kernel as kernel

BLOCK = "OMM"
#: the OMM's state derivatives from the analytic slopes of its inventories (else differences)
ANALYTIC_SLOPES = False


def balances(m_ox: float, h_3: float, m_i: float, g_iox: float, h_4: float,
             m_r: float, g_deox: float, h_r: float, m_s: float, g_sox: float,
             h_s: float) -> tuple[float, float, float]:
    """Right-hand sides of eqs. 2.1-2.3: dM_b/dt [kg/s], dU_b/dt [W], dM_ox/dt [kg/s]."""
    dM = m_ox + m_i + m_r - m_s
    dU = m_ox * h_3 + m_i * h_4 + m_r * h_r - m_s * h_s
    dMox = m_ox + g_iox * m_i + g_deox * m_r - g_sox * m_s
    return dM, dU, dMox


def dry_gas_slopes(fl: Fluids, T: float, p: float, g: float, where: str = BLOCK) -> tuple:
    """A dry O2/CO2 gas of O2 mass fraction `g` [-] (0 < g < 1) at `T` [K], `p` [Pa] and its slopes.

    Dalton's rule on the species' states at their partial pressures ``y_i p``
    (as :func:`cryothermal.properties.mixtures.gas`), differentiated with the
    species' analytic slopes (``Fluids.gas_slopes``).

    Returns
    -------
    tuple
        rho [kg/m3], h [J/kg], drho/dp [kg/(m3 Pa)], drho/dT [kg/(m3 K)], drho/dg [kg/m3],
        dh/dp [J/(kg Pa)], dh/dT [J/(kg K)], dh/dg [J/kg] (``d/dg`` moves the mole
        fractions, so the partial pressures, with the mass fractions).
    """
    MO, MC = fl.M["O2"], fl.M["CO2"]
    wO, wC = g, 1.0 - g
    nO = wO / MO
    nC = wC / MC
    tot = nO + nC
    yO, yC = nO / tot, nC / tot
    dy = (nC / MO + nO / MC) / (tot * tot)       # d y_O2 / dg = - d y_CO2 / dg
    sO, hTO, hpO, rTO, rpO = fl.gas_slopes("O2", T, yO * p, where)
    sC, hTC, hpC, rTC, rpC = fl.gas_slopes("CO2", T, yC * p, where)
    hO, hC = sO.h, sC.h
    h = 0.0 + wO * hO + wC * hC
    rho = 0.0 + sO.rho + sC.rho
    rho_p = yO * rpO + yC * rpC
    rho_T = rTO + rTC
    rho_g = p * dy * (rpO - rpC)
    h_p = wO * yO * hpO + wC * yC * hpC
    h_T = wO * hTO + wC * hTC
    h_g = hO - hC + p * dy * (wO * hpO - wC * hpC)
    return rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g


#: dp/dt, dT/dt, dg/dt of a dry-gas volume from its balances and slopes: arithmetic only, so
#: the compiled function serves both paths (:func:`.omm_kernel.solve_rates`)
solve_rates = kernel.solve_rates


def _inventory(fl: Fluids, p: float, T: float, g: float, V: float) -> np.ndarray:
    st = mx.gas(fl, T, p, mx.dry(g), BLOCK)
    M = st.rho * V
    return np.array([M, M * (st.h - p / st.rho), g * M])


def state_derivatives(fl: Fluids, p_b: float, T_b: float, g_sox: float, V_b: float,
                      dM: float, dU: float, dMox: float, compiled: bool = True,
                      analytic: bool | None = None) -> tuple[float, float, float]:
    """dp_b/dt [Pa/s], dT_b/dt [K/s], dg_sox/dt [1/s] from the balances.

    Central differences of the inventories, or their analytic slopes with `analytic`
    (default :data:`ANALYTIC_SLOPES`; a pure gas, ``g_sox`` not strictly between 0 and
    1, takes the differences).  `compiled` False runs the Python reference on the tables too.
    """
    if analytic is None:
        analytic = ANALYTIC_SLOPES
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        dp, dT, dg, st = kernel.state_derivatives(*a, p_b, T_b, g_sox, V_b, dM, dU, dMox,
                                                  analytic)
        if st == 0:
            return dp, dT, dg
    if analytic and 0.0 < g_sox < 1.0:
        s = dry_gas_slopes(fl, T_b, p_b, g_sox, BLOCK)
        return solve_rates(g_sox, V_b, *s, dM, dU, dMox)
    x0 = np.array([p_b, T_b, g_sox])
    steps = np.array([1e-4 * p_b, 1e-4 * T_b, 1e-6])
    Jm = np.empty((3, 3))
    for k in range(3):  # central differences
        hi, lo = x0.copy(), x0.copy()
        hi[k] += steps[k]
        lo[k] -= steps[k]
        Jm[:, k] = (_inventory(fl, *hi, V_b) - _inventory(fl, *lo, V_b)) / (2.0 * steps[k])
    return tuple(float(v) for v in np.linalg.solve(Jm, np.array([dM, dU, dMox])))
