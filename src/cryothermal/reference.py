"""A small, readable reference model of the stationary plant (textbook level).

It recomputes a stationary point from the engine's fuel flow with the
shortest chain of balances and ideal-gas, constant-property thermodynamics,
so that the full model (real gases, sectioned OSH, valves, controllers) can
be checked against something a reader can verify by hand:

1. species: ``m_ox = a_O2 m_fuel``, ``m_lcd = Bf m_ox`` (all O2 fed is burnt,
   all CO2 formed is liquefied), ``m_de = f Bf m_ox / (1 - g_deox)`` (eqs. 1-2),
   ``g_iox`` from eq. 3, ``m_i = m_de - m_lcd``;
2. CO2 vessel: ``p_sc = p_pcd / (1 - y_iox)`` with the Clausius-Clapeyron
   vapour pressure through the triple point;
3. compressor: ideal-gas isothermal work ``R T ln(p_sc / p_c)``;
4. cold balance (LOX vessel + OSH + CO2 vessel, one control volume): the O2
   enters as saturated liquid and leaves at the full model's ``T_3``; the
   compressed gas enters at ``T_1`` and leaves as vent gas at ``T_sc`` and
   liquid CO2 at ``T_sc``; constant cp and latent heats.  Solved for T_sc.

The intake state (``g_deox``) is taken from the full model, the rest is
computed here.  Expected agreement is a few per cent (constant properties).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

R_U = 8.314462618  # [J/(mol K)]
M_O2, M_CO2 = 31.999e-3, 44.010e-3  # [kg/mol]
# constant properties (NIST webbook values, rounded)
CP_O2_GAS = 0.92e3  # [J/(kg K)] O2 gas, 100-300 K at 1.5 bar
CP_CO2_GAS = 0.83e3  # [J/(kg K)] CO2 gas, 220-300 K
H_FG_O2 = 212.0e3  # [J/kg] O2 at 1.5 bar
H_CC_CO2 = 381.0e3  # [J/kg] effective Clausius-Clapeyron heat of CO2 over 217-240 K: the
#                     latent heat (about 340 kJ/kg) times Z_vapour^-1 (about 1.12), fitted
#                     to the vapour pressure at -45 degC
H_FG_CO2_TP = 348.0e3  # [J/kg] CO2 vaporisation at the triple point
DH_FG_CO2_DT = -1.9e3  # [J/(kg K)] slope of the CO2 latent heat above the triple point
T_TP, P_TP = 216.59, 5.18e5  # [K], [Pa] CO2 triple point


def co2_vapour_pressure(T: float) -> float:
    """CO2 saturation pressure [Pa] by Clausius-Clapeyron from the triple point."""
    return P_TP * math.exp(-H_CC_CO2 * M_CO2 / R_U * (1.0 / T - 1.0 / T_TP))


def y_from_g(g_ox: float) -> float:
    """O2 mole fraction of a dry O2/CO2 gas of O2 mass fraction g_ox."""
    return (g_ox / M_O2) / (g_ox / M_O2 + (1.0 - g_ox) / M_CO2)


def stationary(m_fuel: float, a_O2: float, Bf: float, f: float, g_deox: float,
               p_c: float, T_1: float, T_3: float, T_so: float, Q_leaks: float) -> dict:
    """Reference stationary point (SI); see the module docstring for the chain."""
    m_ox = a_O2 * m_fuel
    m_lcd = Bf * m_ox
    m_de = f * Bf * m_ox / (1.0 - g_deox)
    g_iox = f * g_deox / (f - 1.0 + g_deox)
    m_i = m_de - m_lcd
    y_iox = y_from_g(g_iox)
    # cold available from the O2: liquid at T_so -> gas at T_3
    cold = m_ox * (H_FG_O2 + CP_O2_GAS * (T_3 - T_so))

    def balance(T_sc: float) -> float:
        h_fg = H_FG_CO2_TP + DH_FG_CO2_DT * (T_sc - T_TP)
        gas_cooling = (m_de * g_deox * CP_O2_GAS + m_de * (1.0 - g_deox) * CP_CO2_GAS) * (T_1 - T_sc)
        need = gas_cooling + m_lcd * h_fg
        return cold - need - Q_leaks

    T_sc = brentq(balance, T_TP + 0.01, 280.0)
    p_pcd = co2_vapour_pressure(T_sc)
    p_sc = p_pcd / (1.0 - y_iox)
    M_de = 1.0 / (g_deox / M_O2 + (1.0 - g_deox) / M_CO2)
    w_iso = R_U / M_de * T_1 * math.log(p_sc / p_c)
    return {"m_ox": m_ox, "m_lcd": m_lcd, "m_de": m_de, "g_iox": g_iox, "m_i": m_i,
            "T_sc": T_sc, "p_pcd": p_pcd, "p_sc": p_sc, "P_iso": m_de * w_iso}
