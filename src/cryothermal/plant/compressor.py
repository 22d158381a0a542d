"""Block 7 - the two-stage liquefaction-loop compressor (LLC) with intercooler.

A two-stage reciprocating compressor driven at variable speed ``n_c``:

* delivered flow, set by the first stage:
  ``m_de = eta_vol rho_in V_sw n_c / 60`` with the clearance volumetric
  efficiency ``eta_vol = 1 - c (r^(1/gamma) - 1)``, ``r = sqrt(p_out / p_in)``
  (equal stage pressure ratios, the minimum-work split for equal inlet
  temperatures).
* each stage adiabatic with isentropic efficiency ``eta_is``, real-gas
  (Dalton) enthalpy and entropy: ``h_2 = h_1 + (h_2s - h_1)/eta_is``.
* intercooler to ``T_e + dT_ic``; the post-cooler is its own block.
* shaft: ``P_shaft = m_de (w_1 + w_2) / eta_mech``, ``C_rc = P_shaft / omega_c``;
  dynamics (7.1) ``dn_c/dt = 60/(2 pi J_c) (C_mc - C_rc)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..properties import Fluids
from ..properties import mixtures as mx
from ..units import rpm_to_rad_s, shaft_rate

BLOCK = "compressor"


@dataclass(frozen=True)
class CompressorResult:
    """Compressor operating state.

    Attributes
    ----------
    n_c : float
        Speed [rpm].
    eta_vol : float
        Volumetric efficiency [-].
    p_mid : float
        Intermediate pressure [Pa].
    T_2, T_ic, T_out : float
        1st-stage outlet, intercooler outlet and 2nd-stage outlet temperatures [K].
    h_out : float
        Enthalpy at the 2nd-stage outlet [J/kg].
    P_shaft : float
        Shaft power [W].
    C_rc : float
        Load torque on the motor [N m].
    Q_ic : float
        Intercooler duty [W].
    w_iso : float
        Reversible isothermal work at the inlet temperature [J/kg].
    """

    n_c: float
    eta_vol: float
    p_mid: float
    T_2: float
    T_ic: float
    T_out: float
    h_out: float
    P_shaft: float
    C_rc: float
    Q_ic: float
    w_iso: float


def _suction(fl: Fluids, clearance: float, T_in: float, p_in: float, p_out: float, w: dict):
    """Suction state, its ideal-gas gamma and the 1st-stage volumetric efficiency."""
    st_in = mx.gas(fl, T_in, p_in, w, BLOCK)
    gam = st_in.cp / (st_in.cp - mx.gas_constant(fl, w))
    eta_vol = 1.0 - clearance * (math.sqrt(p_out / p_in) ** (1.0 / gam) - 1.0)
    return st_in, gam, eta_vol


def _stage(fl: Fluids, st_in, gam: float, T_in: float, p_in: float, p_out: float, w: dict,
           eta_is: float):
    """Outlet enthalpy and temperature of one adiabatic stage from the suction state `st_in`."""
    T_guess = T_in * (p_out / p_in) ** ((gam - 1.0) / gam)
    _, st_s = mx.T_isentropic(fl, st_in.s, p_out, w, T_guess, BLOCK)
    h_out = st_in.h + (st_s.h - st_in.h) / eta_is
    return h_out, mx.T_from_h(fl, h_out, p_out, w, T_guess, BLOCK)


def compress(fl: Fluids, par, m_de: float, p_in: float, T_in: float, p_out: float,
             g_deox: float, T_e: float) -> CompressorResult:
    """Operating state of the compressor delivering `m_de` [kg/s] from `p_in` to `p_out`."""
    w = mx.dry(g_deox)
    p_mid = math.sqrt(p_in * p_out)
    st_in, gam, eta_vol = _suction(fl, par.clearance, T_in, p_in, p_out, w)
    h_2, T_2 = _stage(fl, st_in, gam, T_in, p_in, p_mid, w, par.eta_is)
    T_ic = T_e + par.dT_ic
    st_ic, gam_ic, _ = _suction(fl, 0.0, T_ic, p_mid, p_out, w)
    h_out, T_out = _stage(fl, st_ic, gam_ic, T_ic, p_mid, p_out, w, par.eta_is)
    n_c = m_de / (eta_vol * st_in.rho * par.V_sw) * 60.0
    P_shaft = m_de * ((h_2 - st_in.h) + (h_out - st_ic.h)) / par.eta_mech
    omega = rpm_to_rad_s(n_c)
    st_iso = mx.gas(fl, T_in, p_out, w, BLOCK)
    w_iso = (st_iso.h - st_in.h) - T_in * (st_iso.s - st_in.s)
    return CompressorResult(n_c, eta_vol, p_mid, T_2, T_ic, T_out, h_out, P_shaft,
                            P_shaft / omega, m_de * (h_2 - st_ic.h), w_iso)


def delivered_flow(fl: Fluids, par, n_c: float, p_in: float, T_in: float, p_out: float,
                   g_deox: float) -> float:
    """Mass flow [kg/s] delivered at speed `n_c` [rpm] (used by the dynamic model)."""
    st_in, _, eta_vol = _suction(fl, par.clearance, T_in, p_in, p_out, mx.dry(g_deox))
    return eta_vol * st_in.rho * par.V_sw * n_c / 60.0


def shaft_derivative(J_c: float, C_mc: float, C_rc: float) -> float:
    """dn_c/dt [rpm/s], eq. 7.1."""
    return shaft_rate(J_c, C_mc - C_rc)
