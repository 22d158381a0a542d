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
  explanation of Figs 10, 11 and 13).
* wall and condensation: the Colburn-Hougen wet-wall method at every node
  (:mod:`cryothermal.plant.osh_wall`): CO2 condenses wherever the wall is
  below the local dew point, also where the bulk gas is still above ``T_dew``,
  and the flux, the wall temperature and the hot-side coefficient follow from
  both sides at that node (solved in the profile, for each trial outlet).
  Simplification: the bulk gas follows the equilibrium curve ``H(T)`` (dry
  gas of the inlet composition above ``T_dew``, saturated below) and the
  wet-wall method gives only the transfer.  The CO2 the wall condenses from a
  bulk above ``T_dew`` is booked as sensible heat of the gas and the bulk keeps
  its dew point: the duty and the outlet state are exact for an outlet in
  equilibrium, the profile between is approximate where the wall condenses
  from a superheated bulk: that latent heat is 9-15 % of the duty at the three
  design points (the real bulk would be warmer there and leaner in CO2
  downstream, effects of opposite sign on the area needed).
* U referred to the inner-tube inner area with the tube-wall conduction.

Pressure drops (Darcy, Blasius friction factor) are computed for each side
at the inlet state and used by the neighbouring blocks; along the exchanger
the hot-side pressure is taken constant (its drop is about 1 % of p_sc).

The outlet ``T_cs`` is the root of the transfer equation, found by
bracketing, first on a coarse grid of half the sections, then on the full grid
from just below the coarse root; both roots to rounding (the fine grid depends
on the coarse root, which must not depend on where its search started).  The
states at the outlets are exact property evaluations, so the
energy balance closes to rounding whatever the section count.

On the property tables :func:`solve_osh` runs the same solution compiled
(:mod:`cryothermal.plant.osh_kernel`); the Python here is the reference (and
the exact-property path), and the two agree to rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..errors import OperatingPointError
from ..properties import Fluids, fluids
from ..properties import mixtures as mx
from . import osh_kernel as kernel
from . import osh_wall as wall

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
    T_wall : ndarray
        Hot-side wall temperature at the section boundaries, cold end first [K]
        (wet-wall model, :mod:`cryothermal.plant.osh_wall`); `T_wall_min` is its minimum.
    h_hot : ndarray
        Hot-side coefficient at the same nodes, heat flux over ``T_hot - T_wall``
        [W/(m2 K)]: the gas's where the wall is dry, with the condensation where wet.
    T_coarse : float
        Root of the first (coarse) pass [K]: the fine grid starts 0.5 K below it; a
        nearby solution's root search starts there (:func:`solve_osh_near`).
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
    T_wall: np.ndarray = field(default_factory=lambda: np.empty(0))
    h_hot: np.ndarray = field(default_factory=lambda: np.empty(0))
    T_coarse: float = math.nan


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
              T_floor: float, compiled: bool = True) -> OSHResult:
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
    compiled : bool
        On the property tables, solve in the compiled kernel
        (:mod:`cryothermal.plant.osh_kernel`, the same equations and numbers); False
        runs this function's Python (the reference; always so on the exact path).

    Raises
    ------
    OperatingPointError
        If the hot stream would have to leave below `T_floor` (CO2 would
        freeze in the exchanger).
    """
    if compiled and getattr(fl, "buffers", None) is not None:
        r = _solve_compiled(fl, geo, m_h, g_ox, T_1, p_1, m_c, p_so, T_so, h_c_in, T_floor)
        if r is not None:
            return r
    N = geo.n_sections
    T_dew = mx.dew_point_CO2(fl, p_1, g_ox, BLOCK)
    if T_dew >= T_1:
        raise _saturated(T_dew, T_1, p_1)
    T_lo = max(T_floor, T_so + 0.5)
    ex = _Exchanger(geo, m_h, m_c, h_c_in, p_1, T_dew,
                    (1.0 - mx.mass_to_mole_ox(fl, g_ox)) * p_1, fl.M["CO2"],
                    cold_side(fl, geo, m_c, p_so, T_so, T_1, h_c_in),
                    _saturation_grid(fl, T_floor, T_dew))
    T_hi = T_1 - 1e-6 * T_1
    coarse = hot_grid(fl, geo, m_h, g_ox, p_1, T_1, T_dew, T_lo, max(4, N // 2))
    if ex.resid(T_lo, coarse) <= 0.0:
        raise _freezes(T_lo, T_floor)
    # to rounding: the fine grid depends on this root (osh_kernel.solve starts it warm)
    T_est = brentq(ex.resid, T_lo, T_hi, args=(coarse,), xtol=1e-10, rtol=1e-12)
    # second pass: all N sections between (just below) the outlet and the inlet
    T_a = max(T_lo, T_est - 0.5)
    fine = hot_grid(fl, geo, m_h, g_ox, p_1, T_1, T_dew, T_a, N)
    if T_a > T_lo and ex.resid(T_a, fine) <= 0.0:
        T_a, fine = T_lo, coarse
    # the root within 0.5 K of the first pass's unless the fine grid moves it further
    T_b = min(T_hi, T_est + 0.5)
    if T_b < T_hi and ex.resid(T_b, fine) > 0.0:
        T_b = T_hi
    T_cs = brentq(ex.resid, T_a, T_b, args=(fine,), xtol=1e-10, rtol=1e-12)
    # exact outlet states; the profile once more with the outlet's exact enthalpy, so that
    # every section's two streams exchange the same heat (the root search interpolated it)
    out = mx.condensing_stream(fl, T_cs, p_1, g_ox, T_dew, BLOCK)
    H_in = mx.condensing_stream(fl, T_1, p_1, g_ox, T_dew, BLOCK).h
    Q = m_h * (H_in - out.h)
    h_3 = h_c_in + Q / m_c
    T_3 = fl.h_gas_from_h("O2", h_3, p_so, BLOCK)
    Th_s, Tc_s, T_wall, flux, _, q = ex.profile(T_cs, fine, out.h)
    Tc_s = Tc_s.copy()
    Tc_s[-1] = T_3
    dT = Th_s - Tc_s
    return OSHResult(Q, T_3, h_3, T_cs, out.h, out.x_liq, T_dew, Th_s, Tc_s, float(dT.min()),
                     float(T_wall.min()), Q / _lmtd_like(dT, q), fine[-1] + ex.cold[-1],
                     T_wall, flux / (Th_s - T_wall), T_est)


def _saturated(T_dew: float, T_1: float, p_1: float) -> OperatingPointError:
    return OperatingPointError(
        f"compressed gas enters the OSH already saturated: dew point {T_dew - 273.15:.1f} degC "
        f"above T_1 = {T_1 - 273.15:.1f} degC at p = {p_1 / 1e5:.2f} bar")


def _freezes(T_lo: float, T_floor: float) -> OperatingPointError:
    return OperatingPointError(
        f"the OSH would cool the compressed gas below {T_lo - 273.15:.1f} degC "
        f"(CO2 triple point {T_floor - 273.15:.1f} degC): CO2 would freeze in the exchanger")


def solve_osh_near(fl: Fluids, geo, m_h: float, g_ox: float, T_1: float, p_1: float, m_c: float,
                   p_so: float, T_so: float, h_c_in: float, T_floor: float,
                   T_near: float, T_near_coarse: float = math.nan) -> OSHResult:
    """:func:`solve_osh` with the hot outlet `T_near` [K] and the first pass's root
    `T_near_coarse` [K] (:attr:`OSHResult.T_coarse`) of a solution at nearby inputs.

    On the property tables the kernel's root searches start there
    (:func:`cryothermal.plant.osh_kernel.near_root`: the same roots to rounding, from
    2-3 residuals each instead of brentq's 10-17; NaN: that search from its bracket);
    elsewhere, or where a search fails, :func:`solve_osh` as it is.
    """
    if getattr(fl, "buffers", None) is not None and (math.isfinite(T_near)
                                                     or math.isfinite(T_near_coarse)):
        r = _solve_compiled(fl, geo, m_h, g_ox, T_1, p_1, m_c, p_so, T_so, h_c_in, T_floor, T_near,
                            T_near_coarse)
        if r is not None:
            return r
    return solve_osh(fl, geo, m_h, g_ox, T_1, p_1, m_c, p_so, T_so, h_c_in, T_floor)


def _solve_compiled(fl, geo, m_h: float, g_ox: float, T_1: float, p_1: float, m_c: float,
                    p_so: float, T_so: float, h_c_in: float, T_floor: float,
                    T_near: float = math.nan, T_near_coarse: float = math.nan) -> OSHResult | None:
    """:func:`solve_osh` in the compiled kernel on the table buffers of `fl`; None when a
    state is outside the tables (the reference then falls back or raises as it does).
    `T_near`, `T_near_coarse`: :func:`solve_osh_near`."""
    b = fl.buffers
    g = (float(geo.n_sections), float(geo.n_tubes), geo.D_i, geo.D_o, geo.D_s, geo.L, geo.h_film,
         geo.k_wall, geo.htc_mult, nu_annulus(geo.D_o / geo.D_s))
    status, v, n_range, T_hot, T_cold, T_wall, h_hot = kernel.solve(
        b["O2"], b["CO2"], g, fl.M["O2"], fl.M["CO2"], float(m_h), float(g_ox), float(T_1),
        float(p_1), float(m_c), float(p_so), float(T_so), float(h_c_in), float(T_floor),
        float(T_near), float(T_near_coarse))
    if status == kernel.SATURATED:
        raise _saturated(v[6], T_1, p_1)
    if status == kernel.FREEZE:
        raise _freezes(v[10], T_floor)
    if status != kernel.OK:
        return None
    Q, T_3, h_3, T_cs, h_cs, x_liq, T_dew, dT_min, T_wall_min, UA = (float(x) for x in v[:10])
    return OSHResult(Q, T_3, h_3, T_cs, h_cs, x_liq, T_dew, T_hot, T_cold, dT_min, T_wall_min, UA,
                     int(n_range), T_wall, h_hot, float(v[11]))


def cold_side(fl: Fluids, geo, m_c: float, p_so: float, T_so: float, T_1: float,
              h_c_in: float) -> tuple:
    """The O2 side on its fixed grid: temperatures [K], enthalpies [J/kg], cp [J/(kg K)],
    film coefficient [W/(m2 K)] and the nodes outside the correlation's range.

    Quadratic spacing from `T_so` to `T_1`, dense at the cold end where h(T) of the
    vapour near saturation is most curved (cubic Hermite in T between the nodes: 3e-5 K).
    """
    N = geo.n_sections
    Tc = T_so + (T_1 - T_so) * np.linspace(0.0, 1.0, N + 1) ** 2
    Tc[0] = T_so * (1 + 1e-9) + 1e-6
    hc, _, _, cp_c = fluids.gas_array(fl, "O2", Tc, p_so, BLOCK)
    # transport properties are smooth in T: evaluated at every third node, interpolated
    sub = _subset(len(Tc))
    mu_s, k_s = fluids.transport_array(fl, "O2", Tc[sub], p_so, BLOCK)
    mu_c = np.interp(Tc, Tc[sub], mu_s)
    k_c = np.interp(Tc, Tc[sub], k_s)
    hc[0] = h_c_in
    A_c = math.pi / 4.0 * (geo.D_s**2 - geo.D_o**2)
    Dh_c = geo.D_s - geo.D_o
    Re_c = m_c / geo.n_tubes * Dh_c / (A_c * mu_c)
    Pr_c = cp_c * mu_c / k_c
    # htc_mult scales both sides' film coefficients: the correlations' uncertainty (default 1)
    h_cold = geo.htc_mult * _nu(Re_c, Pr_c, nu_annulus(geo.D_o / geo.D_s)) * k_c / Dh_c
    return Tc, hc, cp_c, h_cold, out_of_range(Re_c, Pr_c)


def hot_grid(fl: Fluids, geo, m_h: float, g_ox: float, p_1: float, T_1: float, T_dew: float,
             T_a: float, n: int) -> tuple:
    """The hot stream on `n` sections from `T_a` to `T_1` (half of them below the dew point
    when `T_a` is): temperatures [K], enthalpies [J/kg of stream], gas coefficient
    [W/(m2 K)], molar mass-transfer conductance [mol/(m2 s)] (analogy ``Sh = Nu(Re, Sc)``,
    :mod:`~cryothermal.plant.osh_wall`), gas cp [J/(kg K)] and the nodes out of range."""
    if T_dew > T_a:
        n_c = n // 2
        Th = np.concatenate([np.linspace(T_a, T_dew, n_c + 1)[:-1],
                             np.linspace(T_dew, T_1, n - n_c + 1)])
        j_dew = n_c
    else:
        Th = np.linspace(T_a, T_1, n + 1)
        j_dew = 0
    st = mx.condensing_streams(fl, Th, p_1, g_ox, T_dew, BLOCK)
    sub = np.union1d(_subset(len(Th)), [j_dew])
    mu_s, k_s = mx.transport_array(fl, Th[sub], p_1, st.g_ox_gas[sub], BLOCK)
    mu_h = np.interp(Th, Th[sub], mu_s)
    k_h = np.interp(Th, Th[sub], k_s)
    A_i = math.pi / 4.0 * geo.D_i**2
    Re_h = m_h / geo.n_tubes * st.m_gas * geo.D_i / (A_i * mu_h)
    Pr_h = st.cp_gas * mu_h / k_h
    h_gas = geo.htc_mult * _nu(Re_h, Pr_h) * k_h / geo.D_i
    M_v, M_o = fl.M["CO2"], fl.M["O2"]
    M_gas = 1.0 / (st.g_ox_gas / M_o + (1.0 - st.g_ox_gas) / M_v)
    cD = wall.c_diffusivity(Th, M_v, M_o)
    g_m = geo.htc_mult * _nu(Re_h, mu_h / (M_gas * cD)) * cD / geo.D_i
    return Th, st.h, h_gas, g_m, st.cp_gas, out_of_range(Re_h, Pr_h)


@dataclass(frozen=True)
class _Exchanger:
    """What the transfer equation of one OSH solve holds fixed: flows, cold side, saturation."""

    geo: object
    m_h: float
    m_c: float
    h_c_in: float
    p_1: float
    T_dew: float
    p_dry: float     # CO2 partial pressure of the dry gas [Pa]
    M_v: float
    cold: tuple      # cold_side()
    sat: tuple       # _saturation_grid()

    def profile(self, T_out: float, grid, H_out: float = math.nan):
        """Profiles, wall and required area for a hot outlet `T_out` (:func:`osh_wall.profile`)."""
        g = self.geo
        Th, H, h_gas, g_m, cp_g, _ = grid
        Tc, hc, cp_c, h_cold, _ = self.cold
        return wall.profile(T_out, H_out, Th, H, self.T_dew, h_gas, g_m, cp_g, hc, Tc, cp_c, h_cold,
                            self.m_h, self.m_c, self.h_c_in,
                            g.D_i * math.log(g.D_o / g.D_i) / (2.0 * g.k_wall), g.D_i / g.D_o,
                            self.p_1, self.p_dry, g.htc_mult * g.h_film, self.M_v, *self.sat)

    def resid(self, T_out: float, grid) -> float:
        """Area required for the outlet `T_out` less the exchanger's, relative [-]."""
        g = self.geo
        area = g.n_tubes * math.pi * g.D_i * g.L
        return (min(self.profile(T_out, grid)[4], 1e3 * area) - area) / area


def _saturation_grid(fl: Fluids, T_floor: float, T_dew: float, n: int = 25):
    """CO2 saturation nodes for the wall model: T [K] from `T_floor` (the triple point) to the
    dew point, ln p_sat [ln Pa] and h_fg [J/kg] (osh_wall.ln_psat interpolates in 1/T)."""
    T = np.linspace(T_floor, max(T_dew, T_floor + 1.0), n)
    p_v, h_v = fluids.saturation_T_array(fl, "CO2", T, "vapour", BLOCK)[:2]
    h_l = fluids.saturation_T_array(fl, "CO2", T, "liquid", BLOCK)[1]
    return T, np.log(p_v), h_v - h_l


def _lmtd_like(dT: np.ndarray, q: np.ndarray) -> float:
    """Duty-weighted mean temperature difference of the sections [K]."""
    inv = np.sum(0.5 * (1.0 / dT[1:] + 1.0 / dT[:-1]) * np.diff(q))
    return float(q[-1] / inv) if inv > 0 else float("nan")
