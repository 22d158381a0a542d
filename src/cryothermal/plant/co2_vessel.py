"""Block 11 (with block 9) - the CO2 condenser and storage vessel (SC).

The compressed gas leaves the OSH partly condensed at ``T_cs`` and finishes
condensing on the LOX evaporator coil.  Liquid CO2 and the vapour space are
in CO2 liquid-vapour equilibrium at ``T_sc``: the CO2 partial pressure is
``p_pcd = p_sat,CO2(T_sc)`` and O2 (not dissolving in the liquid) fills the
rest of the total pressure ``p_sc``.  The vent gas (``m_i``, O2 mass fraction
``g_iox``, enthalpy ``h_4``) is the vapour-space gas.

Balances of the vessel contents (liquid CO2 of heat capacity
``M_l cp_l + C_wall`` and a vapour space of fixed volume ``V_g``):

* O2 (11.1):  ``dM_O2/dt = m_de g_deox - m_i g_iox``,
  ``M_O2 = rho_O2(T_sc, p_sc - p_pcd) V_g``
* CO2:        ``m_lcd = m_de (1 - g_deox) - m_i (1 - g_iox) - dM_vCO2/dt``
* energy:     ``C dT_sc/dt = H_in - m_i h_4 - m_lcd h_l - Q_ev + Q_cd_s``
  written with the stored species' own enthalpies so that it does not depend
  on the enthalpy references.  The internal energy of the vapour space
  (about 2 % of the vessel's heat capacity) is neglected in the transient
  term only.

At steady state these give the paper's eq. 3 and ``m_lcd = Bf m_ox``.  The
liquid level rise (vapour space shrinking by m_lcd / rho_l) is not modelled,
as in the paper: it would add about 2 % to the stored CO2 rate through
condensation of the displaced vapour.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..properties import Fluids
from ..properties import mixtures as mx

BLOCK = "CO2 vessel"


@dataclass(frozen=True)
class VesselGas:
    """Vapour space of the CO2 vessel.

    Attributes
    ----------
    p_pcd : float
        CO2 partial pressure [Pa].
    y_iox, g_iox : float
        O2 mole and mass fraction of the vent gas [-].
    h_4 : float
        Vent-gas enthalpy [J/kg].
    h_l : float
        Saturated liquid CO2 enthalpy [J/kg].
    R, gamma : float
        Gas constant [J/(kg K)] and ratio of specific heats of the vent gas.
    """

    p_pcd: float
    y_iox: float
    g_iox: float
    h_4: float
    h_l: float
    R: float
    gamma: float


def vapour_space(fl: Fluids, T_sc: float, p_sc: float) -> VesselGas:
    """State of the vapour space at temperature `T_sc` [K] and total pressure `p_sc` [Pa]."""
    sat_v = fl.saturation_T("CO2", T_sc, "vapour", BLOCK)
    sat_l = fl.saturation_T("CO2", T_sc, "liquid", BLOCK)
    p_pcd = sat_v.p
    y_iox = 1.0 - p_pcd / p_sc
    if y_iox <= 0.0:
        raise ArithmeticError(f"{BLOCK}: total pressure {p_sc:.4g} Pa below the CO2 "
                              f"saturation pressure {p_pcd:.4g} Pa")
    g_iox = mx.mole_to_mass_ox(fl, y_iox)
    o2 = fl.gas("O2", T_sc, p_sc - p_pcd, BLOCK)
    h_4 = g_iox * o2.h + (1.0 - g_iox) * sat_v.h
    cp = g_iox * o2.cp + (1.0 - g_iox) * sat_v.cp
    R = mx.gas_constant(fl, mx.dry(g_iox))
    return VesselGas(p_pcd, y_iox, g_iox, h_4, sat_l.h, R, cp / (cp - R))


def total_pressure(fl: Fluids, T_sc: float, g_iox: float) -> float:
    """Total pressure [Pa] at which vent gas of O2 mass fraction `g_iox` is in equilibrium at `T_sc`."""
    y = mx.mass_to_mole_ox(fl, g_iox)
    return fl.p_sat("CO2", T_sc, BLOCK) / (1.0 - y)


def derivatives(fl: Fluids, par, T_sc: float, p_sc: float, gas: VesselGas, E: float,
                A_CO2: float, A_O2: float) -> tuple[float, float, float]:
    """dT_sc/dt [K/s], dp_sc/dt [Pa/s] and the liquefaction rate m_lcd [kg/s].

    Parameters
    ----------
    E : float
        ``H_in - m_i h_4 - Q_ev + Q_cd_s`` [W].
    A_CO2, A_O2 : float
        Net CO2 and O2 inflows (in - vent) [kg/s].
    """
    V = par.V_g
    dT = 1e-4 * T_sc  # central differences: second-order accurate slopes
    rv0 = fl.saturation_T("CO2", T_sc, "vapour", BLOCK)
    rv_hi = fl.saturation_T("CO2", T_sc + dT, "vapour", BLOCK)
    rv_lo = fl.saturation_T("CO2", T_sc - dT, "vapour", BLOCK)
    drho_v = (rv_hi.rho - rv_lo.rho) / (2.0 * dT)
    sat_l = fl.saturation_T("CO2", T_sc, "liquid", BLOCK)
    u_v = rv0.h - rv0.p / rv0.rho
    p_O2 = p_sc - gas.p_pcd
    o2 = fl.gas("O2", T_sc, p_O2, BLOCK)
    u_O2 = o2.h - p_O2 / o2.rho
    C = par.M_l * sat_l.cp + par.C_wall
    dTdt = (E - gas.h_l * A_CO2 - u_O2 * A_O2) / (C + (u_v - gas.h_l) * V * drho_v)
    dp = 1e-4 * p_O2
    rho_p = (fl.gas("O2", T_sc, p_O2 + dp, BLOCK).rho - fl.gas("O2", T_sc, p_O2 - dp, BLOCK).rho)
    rho_T = (fl.gas("O2", T_sc + dT, p_sc - rv_hi.p, BLOCK).rho
             - fl.gas("O2", T_sc - dT, p_sc - rv_lo.p, BLOCK).rho)
    dM_dp = V * rho_p / (2.0 * dp)
    dM_dT = V * rho_T / (2.0 * dT)  # along constant p_sc (p_pcd moves with T)
    dpdt = (A_O2 - dM_dT * dTdt) / dM_dp
    m_lcd = A_CO2 - V * drho_v * dTdt
    return dTdt, dpdt, m_lcd
