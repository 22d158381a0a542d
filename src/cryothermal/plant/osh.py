"""Blocks 12-15 (part) - the OSH: O2 superheater and 1st-stage CO2 condenser.

A counter-flow exchanger of ``n_tubes`` parallel coiled tube-in-tube
elements (the small-channel, laminar-flow construction of cryogenic
recuperators): the compressed O2/CO2 gas (``m_de``, O2 mass fraction
``g_deox``) flows in the inner tubes from ``T_1`` down to ``T_cs``; O2 vapour
from the LOX vessel (``m_ox``, saturated at ``p_so``) flows in the annuli
from ``T_so`` up to ``T_3``.  Heat-exchanger
storage is neglected (quasi-static, as in the paper).

Equations, for the exchanger computed in sections along the hot stream:

* energy:   ``Q = m_de (h_1 - h_cs) = m_ox (h_3 - h_v,so)``           (exact)
* transfer: ``A = pi D_i L = integral dQ / (U (T_h - T_c))``            (sections)
* hot side: gas above the CO2 dew point ``T_dew`` (CO2 partial pressure =
  saturation pressure); below it the gas is in equilibrium with the
  condensate (:func:`cryothermal.properties.mixtures.condensing_stream`).
* coefficients: Gnielinski's (2013) laminar-turbulent interpolation on both
  sides (:func:`_nu`), with the circular-tube laminar value inside and the
  annulus value (:func:`nu_annulus`) outside, real transport properties along the exchanger.  With laminar
  O2 flow the coefficient does not grow with flow, so the exchanger's NTU
  falls as 1/m_ox and its effectiveness drops at high load (the paper's
  explanation of Figs 10, 11 and 13).  In the condensing sections the Silver-Bell-Ghaly method
  (Bell & Ghaly, AIChE Symp. Ser. 69, 1973): ``1/h_eff = 1/h_film + Z/h_gas``
  with ``Z = m_gas cp_gas dT / dH`` the sensible fraction of the heat released.
* U referred to the inner-tube inner area with the tube-wall conduction.

Pressure drops (Darcy, Blasius friction factor) are computed for each side
at the inlet state and used by the neighbouring blocks; along the exchanger
the hot-side pressure is taken constant (its drop is about 1 % of p_sc).

The outlet ``T_cs`` is the root of the transfer equation, found by
bracketing; the states at the outlets are exact property evaluations, so the
energy balance closes to rounding whatever the section count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..errors import OperatingPointError
from ..properties import Fluids, fluids
from ..properties import mixtures as mx
from ..properties.kernels import njit

BLOCK = "OSH"


@dataclass(frozen=True)
class OSHResult:
    """Solution of the OSH.

    Attributes
    ----------
    Q : float
        Heat duty [W].
    T_3, h_3 : float
        O2 outlet temperature [K] and enthalpy [J/kg].
    T_cs, h_cs : float
        Hot-side outlet temperature [K] (end of the 1st condensation stage) and
        enthalpy [J/kg of stream].
    x_liq : float
        Liquid CO2 mass fraction of the hot stream at the outlet [-].
    T_dew : float
        CO2 dew point of the compressed gas at the OSH inlet [K].
    T_hot, T_cold : ndarray
        Section-boundary temperatures of both streams, cold end first [K].
    dT_min : float
        Smallest hot-cold temperature difference [K].
    T_wall_min : float
        Lowest hot-side wall temperature [K] (where CO2 frost would form first).
    UA : float
        Conductance achieved [W/K].
    n_range : int
        Nodes of both streams where a coefficient was used outside its range.
    """

    Q: float
    T_3: float
    h_3: float
    T_cs: float
    h_cs: float
    x_liq: float
    T_dew: float
    T_hot: np.ndarray
    T_cold: np.ndarray
    dT_min: float
    T_wall_min: float
    UA: float
    n_range: int = 0


#: Gnielinski's laminar-turbulent interpolation range of the Reynolds number [-]
RE_LAM, RE_TURB = 2300.0, 1.0e4
#: Prandtl-number range of the turbulent correlation (Gnielinski 2013) [-]
PR_RANGE = (0.1, 1000.0)


def _nu_turb(Re: np.ndarray, Pr: np.ndarray) -> np.ndarray:
    """Gnielinski's turbulent Nusselt number, fully developed (1e4 < Re < 1e6, 0.1 < Pr < 1000)."""
    f = (1.8 * np.log10(Re) - 1.5) ** -2
    return (f / 8.0) * Re * Pr / (1.0 + 12.7 * np.sqrt(f / 8.0) * (Pr ** (2.0 / 3.0) - 1.0))


def _nu(Re: np.ndarray, Pr: np.ndarray, Nu_lam: float = 3.66) -> np.ndarray:
    """Nusselt number of fully developed flow, laminar, transitional and turbulent.

    V. Gnielinski, "On heat transfer in tubes", Int. J. Heat Mass Transfer 63
    (2013) 134-140: laminar ``Nu_lam`` below Re = 2300, the turbulent
    correlation (:func:`_nu_turb`) above Re = 1e4 and, between them, the linear
    interpolation ``Nu = (1 - gamma) Nu_lam(2300) + gamma Nu_turb(1e4)`` with
    ``gamma = (Re - 2300) / (1e4 - 2300)`` (his eqs 11-12).  `Nu_lam` is the
    laminar value of the channel: 3.66 for a circular tube with constant wall
    temperature, :func:`nu_annulus` for the annulus.  Range: Re up to 1e6,
    0.1 < Pr < 1000 (:func:`out_of_range` counts the nodes outside it).
    """
    Re = np.asarray(Re, float)
    Pr = np.asarray(Pr, float)
    gamma = np.clip((Re - RE_LAM) / (RE_TURB - RE_LAM), 0.0, 1.0)
    Nu_t = _nu_turb(np.maximum(Re, RE_TURB), Pr)
    Nu_10 = _nu_turb(np.full_like(Re, RE_TURB), Pr)
    return np.where(Re < RE_TURB, (1.0 - gamma) * Nu_lam + gamma * Nu_10, Nu_t)


def nu_annulus(D_ratio: float) -> float:
    """Fully developed laminar Nusselt number of an annulus, inner wall heated, outer insulated.

    VDI Heat Atlas, 2nd ed. (2010), G2 section 3.1 eq. 26 (after Shah & London,
    *Laminar Flow Forced Convection in Ducts*, 1978, table 79):
    ``Nu_i = 3.66 + 1.2 (D_i/D_o)^-0.8`` with the hydraulic diameter
    ``D_o - D_i``; valid 0 < D_i/D_o <= 1 (Shah & London's exact values to
    about 2 %).  About 5.3 at the OSH's 4/6 mm annulus.
    """
    if not 0.0 < D_ratio <= 1.0:
        raise ValueError(f"annulus diameter ratio {D_ratio:g} outside (0, 1]")
    return 3.66 + 1.2 * D_ratio**-0.8


def out_of_range(Re: np.ndarray, Pr: np.ndarray) -> int:
    """Nodes whose (Re, Pr) lie outside the range of :func:`_nu` (Re > 1e6 or Pr outside 0.1-1000)."""
    Re, Pr = np.asarray(Re, float), np.asarray(Pr, float)
    return int(np.count_nonzero((Re > 1.0e6) | (Pr < PR_RANGE[0]) | (Pr > PR_RANGE[1])))


def _subset(n: int, step: int = 3) -> np.ndarray:
    """Indices 0, step, 2 step, ... and the last of a grid of `n` nodes."""
    return np.union1d(np.arange(0, n, step), [n - 1])


def darcy_dp(m: float, rho: float, mu: float, D_h: float, A_flow: float, L: float) -> float:
    """Friction pressure drop [Pa]: Darcy with 64/Re laminar, Blasius turbulent."""
    Re = m * D_h / (A_flow * mu)
    f = 64.0 / Re if Re < 2300.0 else 0.316 * Re**-0.25
    v = m / (rho * A_flow)
    return f * L / D_h * rho * v * v / 2.0


def cold_side_dp(fl: Fluids, geo, m_c: float, p_so: float, T_so: float) -> float:
    """O2-side pressure drop [Pa], at the mean of inlet and a 0 degC outlet (design-level)."""
    A_c = math.pi / 4.0 * (geo.D_s**2 - geo.D_o**2)
    Dh = geo.D_s - geo.D_o
    T_m = 0.5 * (T_so + 273.15)
    st = fl.gas("O2", T_m, p_so, BLOCK)
    mu, _ = fl.transport("O2", T_m, p_so, BLOCK)
    return darcy_dp(m_c / geo.n_tubes, st.rho, mu, Dh, A_c, geo.L)


def hot_side_dp(fl: Fluids, geo, m_h: float, p: float, T: float, g_ox: float) -> float:
    """Compressed-gas-side pressure drop [Pa] at the inlet state."""
    w = mx.dry(g_ox)
    st = mx.gas(fl, T, p, w, BLOCK)
    mu, _ = mx.transport(fl, T, p, w, BLOCK)
    A = math.pi / 4.0 * geo.D_i**2
    return darcy_dp(m_h / geo.n_tubes, st.rho, mu, geo.D_i, A, geo.L)


def solve_osh(fl: Fluids, geo, m_h: float, g_ox: float, T_1: float, p_1: float,
              m_c: float, p_so: float, T_so: float, h_c_in: float,
              T_floor: float) -> OSHResult:
    """Solve the OSH for its outlet temperatures.

    Parameters
    ----------
    fl : Fluids
        Property backend.
    geo : parameters.OSH
        Geometry and coefficients.
    m_h : float
        Compressed gas flow m_de [kg/s].
    g_ox : float
        Its O2 mass fraction g_deox [-].
    T_1, p_1 : float
        Hot inlet temperature [K] and pressure [Pa].
    m_c : float
        O2 flow m_ox [kg/s].
    p_so, T_so, h_c_in : float
        O2 inlet pressure [Pa], temperature [K], enthalpy [J/kg] (saturated vapour).
    T_floor : float
        Lowest hot outlet temperature allowed (CO2 triple point) [K].

    Raises
    ------
    OperatingPointError
        If the hot stream would have to leave below `T_floor` (CO2 would
        freeze in the exchanger).
    """
    N = geo.n_sections
    T_dew = mx.dew_point_CO2(fl, p_1, g_ox, BLOCK)
    if T_dew >= T_1:
        raise OperatingPointError(
            f"compressed gas enters the OSH already saturated: dew point {T_dew - 273.15:.1f} degC "
            f"above T_1 = {T_1 - 273.15:.1f} degC at p = {p_1 / 1e5:.2f} bar")
    T_lo = max(T_floor, T_so + 0.5)
    # cold side: O2 vapour at p_so from T_so to T_1 (fixed grid, smooth properties)
    Tc_grid = np.linspace(T_so, T_1, N + 1)
    Tc_grid[0] = T_so * (1 + 1e-9) + 1e-6
    hc, _, _, cp_c = fluids.gas_array(fl, "O2", Tc_grid, p_so, BLOCK)
    # transport properties are smooth in T: evaluated at every third node, interpolated
    sub = _subset(len(Tc_grid))
    mu_s, k_s = fluids.transport_array(fl, "O2", Tc_grid[sub], p_so, BLOCK)
    mu_c = np.interp(Tc_grid, Tc_grid[sub], mu_s)
    k_c = np.interp(Tc_grid, Tc_grid[sub], k_s)
    hc[0] = h_c_in
    A_c = math.pi / 4.0 * (geo.D_s**2 - geo.D_o**2)
    Dh_c = geo.D_s - geo.D_o
    Re_c = m_c / geo.n_tubes * Dh_c / (A_c * mu_c)
    # htc_mult scales both sides' film coefficients: the correlations' uncertainty (default 1)
    Pr_c = cp_c * mu_c / k_c
    h_cold = geo.htc_mult * _nu(Re_c, Pr_c, nu_annulus(geo.D_o / geo.D_s)) * k_c / Dh_c
    R_wall = geo.D_i * math.log(geo.D_o / geo.D_i) / (2.0 * geo.k_wall)
    area = geo.n_tubes * math.pi * geo.D_i * geo.L
    A_i = math.pi / 4.0 * geo.D_i**2

    def hot_grid(T_a: float, n: int):
        """Hot-stream enthalpy and coefficient on `n` sections from T_a to T_1 (half condensing)."""
        if T_dew > T_a:
            n_c = n // 2
            Th = np.concatenate([np.linspace(T_a, T_dew, n_c + 1)[:-1],
                                 np.linspace(T_dew, T_1, n - n_c + 1)])
            j_dew = n_c
        else:
            Th = np.linspace(T_a, T_1, n + 1)
            j_dew = 0
        st = mx.condensing_streams(fl, Th, p_1, g_ox, T_dew, BLOCK)
        H, cp_g, m_gas = st.h, st.cp_gas, st.m_gas
        sub = np.union1d(_subset(len(Th)), [j_dew])
        mu_s, k_s = mx.transport_array(fl, Th[sub], p_1, st.g_ox_gas[sub], BLOCK)
        mu_h = np.interp(Th, Th[sub], mu_s)
        k_h = np.interp(Th, Th[sub], k_s)
        Re_h = m_h / geo.n_tubes * m_gas * geo.D_i / (A_i * mu_h)
        Pr_h = cp_g * mu_h / k_h
        h_gas = _nu(Re_h, Pr_h) * k_h / geo.D_i
        dHdT = np.gradient(H, Th)
        Z = np.clip(m_gas * cp_g / dHdT, 0.0, 1.0)
        h_hot = geo.htc_mult * np.where(Th < T_dew, 1.0 / (1.0 / geo.h_film + Z / h_gas), h_gas)
        return Th, H, h_hot, out_of_range(Re_h, Pr_h)

    def profile(T_out: float, grid):
        """Hot/cold temperature profile and required area for a hot outlet T_out."""
        Th, H, h_hot, _ = grid
        Th_s, Tc_s, A_req, q = _profile(T_out, Th, H, h_hot, hc, Tc_grid, h_cold, m_h, m_c,
                                        h_c_in, R_wall, geo.D_i / geo.D_o)
        return Th_s, (Tc_s if len(Tc_s) else None), A_req, q

    def resid(T_out: float, grid) -> float:
        A_req = profile(T_out, grid)[2]
        return (min(A_req, 1e3 * area) - area) / area

    T_hi = T_1 - 1e-6 * T_1
    coarse = hot_grid(T_lo, max(4, N // 2))
    if resid(T_lo, coarse) <= 0.0:
        raise OperatingPointError(
            f"the OSH would cool the compressed gas below {T_lo - 273.15:.1f} degC "
            f"(CO2 triple point {T_floor - 273.15:.1f} degC): CO2 would freeze in the exchanger")
    T_est = brentq(resid, T_lo, T_hi, args=(coarse,), xtol=1e-6)
    # second pass: all N sections between (just below) the outlet and the inlet
    T_a = max(T_lo, T_est - 0.5)
    fine = hot_grid(T_a, N)
    if T_a > T_lo and resid(T_a, fine) <= 0.0:
        T_a, fine = T_lo, coarse
    T_cs = brentq(resid, T_a, T_hi, args=(fine,), xtol=1e-10, rtol=1e-12)
    Th_s, Tc_s, A_req, q = profile(T_cs, fine)
    Th, H, h_hot, n_hot = fine
    # exact outlet states
    out = mx.condensing_stream(fl, T_cs, p_1, g_ox, T_dew, BLOCK)
    H_in = mx.condensing_stream(fl, T_1, p_1, g_ox, T_dew, BLOCK).h
    Q = m_h * (H_in - out.h)
    h_3 = h_c_in + Q / m_c
    T_3 = fl.h_gas_from_h("O2", h_3, p_so, BLOCK)
    Tc_s = Tc_s.copy()
    Tc_s[-1] = T_3
    dT = Th_s - Tc_s
    hh_s = np.interp(Th_s, Th, h_hot)
    hcold_s = np.interp(Tc_s, Tc_grid, h_cold)
    U = 1.0 / (1.0 / hh_s + R_wall + geo.D_i / (geo.D_o * hcold_s))
    T_wall = Th_s - U * dT / hh_s
    return OSHResult(Q, T_3, h_3, T_cs, out.h, out.x_liq, T_dew, Th_s, Tc_s, float(dT.min()),
                     float(T_wall.min()), Q / _lmtd_like(dT, q), n_hot + out_of_range(Re_c, Pr_c))


@njit(cache=True)
def _profile(T_out, Th, H, h_hot, hc, Tc_grid, h_cold, m_h, m_c, h_c_in, R_wall, Di_Do):
    """Temperature profiles and area required for a hot outlet `T_out` (compiled).

    The hot nodes above `T_out` with `T_out` itself; the cold temperatures from the
    energy balance of each section; the area ``integral dQ / (U (T_h - T_c))`` by the
    trapezoidal rule [m2].  Returns (T_hot, T_cold, A_req, q); ``A_req`` is inf and
    ``T_cold`` empty when the O2 would have to leave above the hot inlet, inf when the
    streams would cross.
    """
    H_out = np.interp(T_out, Th, H)
    sel = Th > T_out
    Th_s = np.concatenate((np.array([T_out]), Th[sel]))
    H_s = np.concatenate((np.array([H_out]), H[sel]))
    hh_s = np.concatenate((np.array([np.interp(T_out, Th, h_hot)]), h_hot[sel]))
    q = m_h * (H_s - H_out)  # heat released between outlet and each node [W]
    h_cold_node = h_c_in + q / m_c
    if h_cold_node[-1] > hc[-1]:
        return Th_s, np.empty(0), math.inf, q
    Tc_s = np.interp(h_cold_node, hc, Tc_grid)
    dT = Th_s - Tc_s
    if np.any(dT <= 0.0):
        return Th_s, Tc_s, math.inf, q
    hcold_s = np.interp(Tc_s, Tc_grid, h_cold)
    U = 1.0 / (1.0 / hh_s + R_wall + Di_Do / hcold_s)
    integrand = 1.0 / (U * dT)
    A_req = np.sum(0.5 * (integrand[1:] + integrand[:-1]) * (q[1:] - q[:-1]))
    return Th_s, Tc_s, A_req, q


def _lmtd_like(dT: np.ndarray, q: np.ndarray) -> float:
    """Duty-weighted mean temperature difference of the sections [K]."""
    inv = np.sum(0.5 * (1.0 / dT[1:] + 1.0 / dT[:-1]) * np.diff(q))
    return float(q[-1] / inv) if inv > 0 else float("nan")
