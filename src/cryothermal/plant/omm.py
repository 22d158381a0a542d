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
(M_b, U_b, M_ox) with respect to (p_b, T_b, g_sox), written with the analytic
slopes of the gas (:func:`dry_gas_slopes`: the species' ``Fluids.gas_slopes``
combined by Dalton's rule).  Its O2 row is ``g_sox`` times the mass row plus
``M_b`` in its ``g_sox`` column, so ``dg_sox/dt`` comes first and (dp_b/dt,
dT_b/dt) solve the 2x2 system of the mass and energy rows by Cramer's rule
(:func:`solve_rates`).

The slopes are each path's own: on the tables the derivatives of the tables'
interpolants (so the integrated inventories stay consistent with the densities
and enthalpies the tables give), on the exact path CoolProp's analytic partial
derivatives of HEOS.  Central differences of the inventories (steps 1e-4 p_b,
1e-4 T_b, 1e-6 in g_sox) were used before; the tests compare the two
(``tests/test_slopes.py``).  The change (with the separator's and the LOX vessel's)
moved the stored reference (``tests/data/reference_outputs.json``, written again)
by the differences' truncation error: its stationary points by rounding (below
7e-13: slopes do not enter a stationary balance), its short run's states by at most
4e-9 of their scales and its OMM O2 quadrature ``I_box``, a net amount of 9e-8 kg,
by 7.7e-6 of itself (7e-13 kg).

On the tables (:class:`~cryothermal.properties.tables.TableFluids`) the
functions call their compiled twins in :mod:`.omm_kernel` (the same operations:
within 1e-12 relative); the Python here is the reference and the exact-property path.
"""

from __future__ import annotations

from ..properties import Fluids
from ..properties.fluids import P_IDEAL
from . import omm_kernel as kernel

BLOCK = "OMM"


def balances(m_ox: float, h_3: float, m_i: float, g_iox: float, h_4: float,
             m_r: float, g_deox: float, h_r: float, m_s: float, g_sox: float,
             h_s: float) -> tuple[float, float, float]:
    """Right-hand sides of eqs. 2.1-2.3: dM_b/dt [kg/s], dU_b/dt [W], dM_ox/dt [kg/s]."""
    dM = m_ox + m_i + m_r - m_s
    dU = m_ox * h_3 + m_i * h_4 + m_r * h_r - m_s * h_s
    dMox = m_ox + g_iox * m_i + g_deox * m_r - g_sox * m_s
    return dM, dU, dMox


def dry_gas_slopes(fl: Fluids, T: float, p: float, g: float, where: str = BLOCK) -> tuple:
    """A dry O2/CO2 gas of O2 mass fraction `g` [-] (0 <= g <= 1) at `T` [K], `p` [Pa] and its slopes.

    Dalton's rule on the species' states at their partial pressures ``y_i p``
    (as :func:`cryothermal.properties.mixtures.gas`), differentiated with the
    species' analytic slopes (``Fluids.gas_slopes``).  A species absent from the
    gas (`g` 0 or 1) enters the ``d/dg`` slopes by its zero-pressure limit, its
    ``drho/dp`` and ``h`` taken at ``P_IDEAL`` (1 Pa: an ideal gas within 1e-7).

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
    hO, rO, hTO, hpO, rTO, rpO = _species(fl, "O2", T, yO * p, where)
    hC, rC, hTC, hpC, rTC, rpC = _species(fl, "CO2", T, yC * p, where)
    h = 0.0 + wO * hO + wC * hC
    rho = 0.0 + rO + rC
    rho_p = yO * rpO + yC * rpC
    rho_T = rTO + rTC
    rho_g = p * dy * (rpO - rpC)
    h_p = wO * yO * hpO + wC * yC * hpC
    h_T = wO * hTO + wC * hTC
    h_g = hO - hC + p * dy * (wO * hpO - wC * hpC)
    return rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g


def _species(fl: Fluids, sp: str, T: float, p_i: float, where: str) -> tuple:
    """h, rho, dh/dT, dh/dp, drho/dT, drho/dp of species `sp` at its partial pressure `p_i`;
    at ``p_i = 0`` the zero-pressure limit: rho and drho/dT 0, h and drho/dp (the ideal gas's
    1/(R_i T) of the species' equation of state) at P_IDEAL (within 1e-7 of the limit)."""
    if p_i > 0.0:
        s, hT, hp, rT, rp = fl.gas_slopes(sp, T, p_i, where)
        return s.h, s.rho, hT, hp, rT, rp
    s, _, _, _, rp = fl.gas_slopes(sp, T, P_IDEAL, where)
    return s.h, 0.0, 0.0, 0.0, 0.0, rp


#: dp/dt, dT/dt, dg/dt of a dry-gas volume from its balances and slopes: arithmetic only, so
#: the compiled function serves both paths (:func:`.omm_kernel.solve_rates`)
solve_rates = kernel.solve_rates


def state_derivatives(fl: Fluids, p_b: float, T_b: float, g_sox: float, V_b: float,
                      dM: float, dU: float, dMox: float,
                      compiled: bool = True) -> tuple[float, float, float]:
    """dp_b/dt [Pa/s], dT_b/dt [K/s], dg_sox/dt [1/s] from the balances (eqs. 2.1-2.3).

    The inventories' analytic slopes (:func:`dry_gas_slopes`) and :func:`solve_rates`.
    `compiled` False runs the Python reference on the tables too.
    """
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        dp, dT, dg, st = kernel.state_derivatives(*a, p_b, T_b, g_sox, V_b, dM, dU, dMox)
        if st == 0:
            return dp, dT, dg
    s = dry_gas_slopes(fl, T_b, p_b, g_sox, BLOCK)
    return solve_rates(g_sox, V_b, *s, dM, dU, dMox)
