"""Block 11 (with block 9) - the CO2 condenser and storage vessel (SC).

The compressed gas leaves the OSH partly condensed at ``T_cs`` and finishes
condensing on the LOX evaporator coil.  Liquid and vapour space are in
equilibrium at ``T_sc`` and the total pressure ``p_sc``; the vent gas (``m_i``,
O2 mass fraction ``g_iox``, enthalpy ``h_4``) is the vapour-space gas.  Two
descriptions of that equilibrium (parameter ``[co2_vessel] co2_vle``):

* ``"ideal"`` (the paper's): the CO2 partial pressure is ``p_pcd = p_sat,CO2(T_sc)``,
  O2 (not dissolving in the liquid) fills the rest, ``y_iox = 1 - p_pcd / p_sc``;
  each species' own equation of state at its partial pressure.
* ``"real"``: the CO2-O2 vapour-liquid equilibrium of a mixture equation of
  state (:mod:`cryothermal.properties.vle`): vapour O2 mole fraction ``y_iox``,
  liquid O2 mole fraction ``x_l`` (mass fraction ``w_l``, 1.2-1.9 mol % at
  the design points), phase densities and enthalpies.  ``p_pcd = (1 - y_iox)
  p_sc`` is then the reported CO2 partial pressure of the vapour.

Stored liquid.  The liquid that condenses carries the O2 dissolved at the
vessel's equilibrium: a stream ``m_lcd`` of CO2 and ``m_O2l = m_lcd w_l /
(1 - w_l)`` of O2 leaves the balances of the vapour space at the liquid's
enthalpy ``h_l``.  The liquid already stored is not re-equilibrated when
T_sc or p_sc move (the pool is quiescent: O2 diffuses about 2 mm into it in an
hour at D ~ 1e-9 m2/s, so its bulk keeps the composition it condensed with);
its heat capacity ``M_l cp_l + C_wall`` is pure CO2's (1-2 mol % O2 changes
it by about 1 %).

Balances of the vessel contents (vapour space of fixed volume ``V_g``):

* O2 (11.1):  ``dM_vO2/dt = m_de g_deox - m_i g_iox - m_O2l``
* CO2:        ``dM_vCO2/dt = m_de (1 - g_deox) - m_i (1 - g_iox) - m_lcd``
* energy:     ``C dT_sc/dt + dU_v/dt = H_in - m_i h_4 - (m_lcd + m_O2l) h_l - Q_ev + Q_cd_s``

In ideal mode ``M_vO2 = rho_O2(T_sc, p_sc - p_pcd) V_g`` and the vapour
space's internal energy enters the transient term only through its CO2
condensing (about 2 % of the vessel's heat capacity neglected); in real mode
``M_v = rho_v(T_sc, p_sc) V_g`` and ``U_v = M_v u_v`` with every term kept.

The balances are divided by the analytic slopes of these inventories (:func:`derivatives`).
Ideal mode: ``drho_v,sat/dT`` and ``dp_sat/dT`` along CO2's saturation line
(:func:`saturation_T_slopes`) and the O2 gas's ``drho/dp``, ``drho/dT``
(``Fluids.gas_slopes``), so ``dM_vO2/dT = V_g (drho/dT - drho/dp dp_sat/dT)`` at
constant ``p_sc`` (``p_O2 = p_sc - p_sat(T_sc)``); on the tables the derivatives of the
tables' interpolants (consistent with the values they give), on the exact path
CoolProp's analytic derivatives of HEOS.  Central differences (steps 1e-4 T_sc, 1e-4
p_O2) were used before (``tests/test_slopes.py`` compares the two).  Real mode: the
equilibrium table's analytic slopes (:func:`vessel_matrix`).

At steady state the two species balances with ``m_de = f m_lcd / (1 - g_deox)``
(eqs. 1-2 with ``m_lcd`` the CO2 formed) give the generalised eq. 3::

    g_iox / (1 - g_iox) = (f g_deox / (1 - g_deox) - w_l / (1 - w_l)) / (f - 1)

which is the paper's ``g_iox = f g_deox / (f - 1 + g_deox)`` for ``w_l = 0``.
The O2 the plant takes from the LOX is then the O2 burnt plus ``m_O2l``.  The
liquid level rise (vapour space shrinking by the stored volume) is not
modelled, as in the paper: it would add about 2 % to the stored CO2 rate
through condensation of the displaced vapour.

Compiled path.  On the property tables (a backend with ``buffers``,
:class:`~cryothermal.properties.tables.TableFluids`) :func:`vapour_space`,
:func:`derivatives`, :func:`set_pressure`, :func:`inventory` and the vent loop
(:func:`vent_compiled`) run the compiled copies of their equations in
:mod:`cryothermal.plant.co2_vessel_kernel` (same operations, same numbers); the
Python here stays the reference and the exact-property path, and answers
whenever a kernel reports a state outside a table or a case it leaves to the
Python (so fall-backs and error messages are the Python's).  The small
formulas (:func:`dissolved_O2`, :func:`stationary_vent`, the valve's) stay
Python here, where a compiled call would cost more than it saves; their
compiled twins serve the compiled vent loop and later compiled callers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..properties import Fluids, SatState, vle
from ..properties import mixtures as mx
from . import co2_vessel_kernel as kernel

BLOCK = "CO2 vessel"
#: the equilibrium descriptions of parameter ``co2_vle``
VLE_MODES = ("real", "ideal")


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
        Enthalpy of the liquid stored [J/kg].
    R, gamma : float
        Gas constant [J/(kg K)] and ratio of specific heats of the vent gas.
    x_l, w_l : float
        O2 mole and mass fraction of the liquid [-] (0 in ideal mode).
    eq : VLEState or None
        The mixture equilibrium with its slopes (real mode).
    k : numpy.ndarray or None
        The same numbers as the compiled kernels' vapour-space array
        (:mod:`~cryothermal.plant.co2_vessel_kernel`; None on the Python path).
    """

    p_pcd: float
    y_iox: float
    g_iox: float
    h_4: float
    h_l: float
    R: float
    gamma: float
    x_l: float = 0.0
    w_l: float = 0.0
    eq: object = None
    k: object = field(default=None, compare=False, repr=False)


def check_mode(mode: str) -> str:
    """`mode` if it is one of :data:`VLE_MODES`, else :class:`InputError`."""
    if mode not in VLE_MODES:
        raise InputError(f"[co2_vessel] co2_vle = {mode!r} is not allowed; allowed {VLE_MODES}")
    return mode


def vapour_space(fl: Fluids, T_sc: float, p_sc: float, mode: str = "ideal",
                 compiled: bool = True) -> VesselGas:
    """State of the vapour space at temperature `T_sc` [K] and total pressure `p_sc` [Pa].

    With `compiled` on the property tables, from the compiled kernel (the same
    numbers, the record with its kernel array ``k``); False runs the Python (the reference).
    """
    real = check_mode(mode) == "real"
    if compiled and getattr(fl, "buffers", None) is not None:
        gas = _vapour_space_compiled(fl, T_sc, p_sc, real)
        if gas is not None:
            return gas
    if real:
        return _vapour_space_real(fl, T_sc, p_sc)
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


def _vapour_space_real(fl: Fluids, T_sc: float, p_sc: float) -> VesselGas:
    """:func:`vapour_space` from the CO2-O2 mixture equilibrium table."""
    eq = vle.default_table().state(T_sc, p_sc, BLOCK)
    v = eq.v
    y, x = v["y"], v["x"]
    if y <= 0.0:
        raise ArithmeticError(f"{BLOCK}: total pressure {p_sc:.4g} Pa at the CO2 saturation "
                              f"pressure {eq.p_sat:.4g} Pa: no O2 in the vapour")
    g_iox = vle.mass_fraction(y)
    R = mx.gas_constant(fl, mx.dry(g_iox))
    cp = v["cp_v"]
    return VesselGas((1.0 - y) * p_sc, y, g_iox, v["h_v"], v["h_l"], R, cp / (cp - R), x,
                     vle.mass_fraction(x), eq)


def _vapour_space_compiled(fl, T_sc: float, p_sc: float, real: bool) -> VesselGas | None:
    """:func:`vapour_space` from the kernel on the table buffers of `fl`; None when the kernel
    leaves the state to the Python (outside a table, or a case the Python raises on)."""
    b, a = fl.buffers, fl.mixture_args
    g, status = kernel.vapour_space(b["O2"], b["CO2"], a[3], a[4], a[5], vle.default_table().buffer,
                                    float(T_sc), float(p_sc), real)
    if status != kernel.OK:
        return None
    v = g.tolist()
    eq = None
    if real:
        e = v[kernel.G_EQ:]
        eq = vle.VLEState(T_sc, p_sc, v[kernel.G_PSAT], dict(zip(vle.QUANTITIES, e[0::3])),
                          dict(zip(vle.QUANTITIES, e[1::3])), dict(zip(vle.QUANTITIES, e[2::3])))
    return VesselGas(*v[:kernel.G_PSAT], eq, g)


def dissolved_O2(gas: VesselGas, m_lcd: float) -> float:
    """O2 [kg/s] stored dissolved with liquid CO2 stored at `m_lcd` [kg/s] (0 in ideal mode)."""
    if gas.w_l == 0.0:
        return 0.0
    return m_lcd * gas.w_l / (1.0 - gas.w_l)


def vent_fraction(f: float, g_deox: float, w_l: float = 0.0) -> float:
    """O2 mass fraction of the vent gas at steady state [-]: the generalised eq. 3.

    ``g_iox / (1 - g_iox) = (f g_deox / (1 - g_deox) - w_l / (1 - w_l)) / (f - 1)``
    with the liquid's O2 mass fraction `w_l`; for ``w_l = 0`` the paper's
    ``g_iox = f g_deox / (f - 1 + g_deox)`` (evaluated as written there).
    """
    if w_l == 0.0:
        return f * g_deox / (f - 1.0 + g_deox)
    G = (f * g_deox / (1.0 - g_deox) - w_l / (1.0 - w_l)) / (f - 1.0)
    return G / (1.0 + G)


def stationary_vent(f: float, m_de: float, g_deox: float, w_l: float = 0.0) -> tuple[float, float]:
    """Steady-state vent O2 fraction g_iox [-] and vent flow m_i [kg/s].

    The CO2 balance with ``m_de (1 - g_deox) = f m_lcd`` fixes the stored CO2,
    the liquid's O2 mass fraction `w_l` [-] the O2 stored with it and the O2
    balance the vent flow.
    """
    g_iox = vent_fraction(f, g_deox, w_l)
    m_O2l = 0.0 if w_l == 0.0 else m_de * (1.0 - g_deox) / f * w_l / (1.0 - w_l)
    return g_iox, (m_de * g_deox - m_O2l) / g_iox


def stationary_pressure(fl: Fluids, T_sc: float, f: float, g_deox: float,
                        mode: str = "ideal") -> tuple[float, float]:
    """Total pressure p_sc [Pa] and vent O2 fraction g_iox [-] of the steady state at `T_sc` [K].

    The pressure at which the vapour in equilibrium at `T_sc` has the vent
    composition of the generalised eq. 3 (:func:`vent_fraction`) for the
    liquid in equilibrium with it (a root in p on the table in real mode).
    """
    if check_mode(mode) == "ideal":
        g_iox = vent_fraction(f, g_deox)
        return total_pressure(fl, T_sc, g_iox), g_iox
    D = f * g_deox / (1.0 - g_deox)

    def residual(st):
        g, w = vle.mass_fraction(st.v["y"]), vle.mass_fraction(st.v["x"])
        return g / (1.0 - g) - (D - w / (1.0 - w)) / (f - 1.0)

    compiled = getattr(fl, "buffers", None) is not None  # the table look-ups compiled (same numbers)
    p_sc = vle.default_table().pressure(T_sc, residual, BLOCK, compiled)
    return p_sc, vle.mass_fraction(vle.default_table().y(T_sc, p_sc, BLOCK, compiled))


def total_pressure(fl: Fluids, T_sc: float, g_iox: float) -> float:
    """Total pressure [Pa] at which vent gas of O2 mass fraction `g_iox` is in equilibrium at `T_sc`
    (ideal mode)."""
    y = mx.mass_to_mole_ox(fl, g_iox)
    return fl.p_sat("CO2", T_sc, BLOCK) / (1.0 - y)


def set_pressure(gas: VesselGas, T_sc: float, y_set: float) -> float:
    """Total pressure [Pa] at which the vapour at `T_sc` [K] has O2 mole fraction `y_set`
    (the vent loop's set-point law; `gas` the vapour space now)."""
    if gas.k is not None:  # the compiled Newton steps (the same numbers); else the Python's
        p, status = kernel.set_pressure(vle.default_table().buffer, gas.k, float(T_sc), float(y_set))
        if status == kernel.OK:
            return p
    if gas.eq is None:
        return gas.p_pcd / (1.0 - y_set)
    tab, p = vle.default_table(), gas.eq.p
    for _ in range(12):  # Newton from the present pressure (the set point is usually near it)
        st = tab.state(T_sc, p, BLOCK, ("y",))
        step = (y_set - st.v["y"]) / st.dp["y"]
        if not (st.dp["y"] > 0.0 and st.p_sat < p + step <= tab.p_max):
            break
        p += step
        if abs(step) <= 1e-14 * p:
            return p
    return tab.pressure(T_sc, lambda st: st.v["y"] - y_set, BLOCK, gas.k is not None)


def vent_compiled(fl: Fluids, gas: VesselGas, p_sc: float, p_b: float, T_sc: float, m_de: float,
                  g_deox: float, f_set: float | None, y_iox_set: float, x0_VI: float,
                  x_VI: float | None, A_VI: float, Kp_sc: float) -> dict | None:
    """The vent loop VI of :meth:`cryothermal.model.CryothermalModel._vent` in the compiled kernel.

    `gas` from the compiled path (``gas.k``), the O2 and CO2 molar masses of `fl`'s
    tables; `f_set` the scheduled separation factor (None: the set point `y_iox_set` [-]
    and bias `x0_VI` [-] as given), `x_VI` the opening given (None: the P loop's).
    Returns the method's record (``y_set, x0_vi, p_sc_set, x_vi, m_i``), or None when
    the Python is to answer (no tables, a NaN input, or a status from the kernel).
    """
    a = getattr(fl, "mixture_args", None)
    if gas.k is None or a is None:
        return None
    nan = math.nan
    if f_set is None:
        f, y_set, x0 = nan, float(y_iox_set), float(x0_VI)
    else:
        f, y_set, x0 = float(f_set), nan, nan
        if f != f:
            return None
    x_given = nan if x_VI is None else float(x_VI)
    if x_VI is not None and x_given != x_given:
        return None
    *r, status = kernel.vent(vle.default_table().buffer, a[3], a[4], gas.k, float(p_sc), float(p_b),
                             float(T_sc), float(m_de), float(g_deox), f, y_set, x0, x_given,
                             float(A_VI), float(Kp_sc))
    if status != kernel.OK:
        return None
    return dict(zip(("y_set", "x0_vi", "p_sc_set", "x_vi", "m_i"), r))


def inventory(fl: Fluids, par, T_sc: float, p_sc: float, mode: str = "ideal",
              compiled: bool = True) -> tuple[float, float]:
    """O2 and CO2 [kg] in the vapour space at `T_sc` [K], `p_sc` [Pa] (with `compiled`, on the
    property tables, from the compiled kernel: the same numbers)."""
    real = check_mode(mode) == "real"
    if compiled and getattr(fl, "buffers", None) is not None:
        b = fl.buffers
        M_O2, M_CO2, status = kernel.inventory(b["O2"], b["CO2"], vle.default_table().buffer,
                                               float(par.V_g), float(T_sc), float(p_sc), real)
        if status == kernel.OK:
            return M_O2, M_CO2
    if real:
        v = vle.default_table().state(T_sc, p_sc, BLOCK, ("y", "rho_v")).v
        g = vle.mass_fraction(v["y"])
        return g * v["rho_v"] * par.V_g, (1.0 - g) * v["rho_v"] * par.V_g
    sat_v = fl.saturation_T("CO2", T_sc, "vapour", BLOCK)
    return fl.gas("O2", T_sc, p_sc - sat_v.p, BLOCK).rho * par.V_g, sat_v.rho * par.V_g


def derivatives(fl: Fluids, par, T_sc: float, p_sc: float, gas: VesselGas, E: float,
                A_CO2: float, A_O2: float) -> tuple[float, float, float]:
    """dT_sc/dt [K/s], dp_sc/dt [Pa/s] and the CO2 liquefaction rate m_lcd [kg/s].

    Parameters
    ----------
    E : float
        ``H_in - m_i h_4 - Q_ev + Q_cd_s`` [W].
    A_CO2, A_O2 : float
        Net CO2 and O2 inflows (in - vent) [kg/s].

    A vapour space from the compiled path (``gas.k``) on the property tables is
    continued in the compiled kernel (the same numbers).  Ideal mode (module docstring):
    ``C dT_sc/dt + (u_v - h_l) V_g drho_v,sat/dT dT_sc/dt = E - h_l A_CO2 - u_O2 A_O2``, then
    ``dp_sc/dt = (A_O2 - dM_vO2/dT dT_sc/dt) / (V_g drho_O2/dp)`` and ``m_lcd = A_CO2 -
    V_g drho_v,sat/dT dT_sc/dt``, with the analytic slopes; real mode: :func:`vessel_matrix`.
    """
    if gas.k is not None and getattr(fl, "buffers", None) is not None:
        b = fl.buffers
        r = kernel.derivatives(b["O2"], b["CO2"], float(par.V_g), float(par.M_l),
                               float(par.C_wall), float(T_sc),
                               float(p_sc), gas.k, float(E), float(A_CO2), float(A_O2))
        if r[3] == kernel.OK:
            return r[0], r[1], r[2]
    if gas.eq is not None:
        return _derivatives_real(fl, par, T_sc, gas, E, A_CO2, A_O2)
    V = par.V_g
    sat_v = fl.saturation_T("CO2", T_sc, "vapour", BLOCK)
    sat_l = fl.saturation_T("CO2", T_sc, "liquid", BLOCK)
    drho_v, dp_sat = saturation_T_slopes(fl, T_sc, sat_v)  # along the saturation line
    u_v = sat_v.h - sat_v.p / sat_v.rho
    p_O2 = p_sc - gas.p_pcd
    o2, _, _, rho_T, rho_p = fl.gas_slopes("O2", T_sc, p_O2, BLOCK)
    u_O2 = o2.h - p_O2 / o2.rho
    C = par.M_l * sat_l.cp + par.C_wall
    dTdt = (E - gas.h_l * A_CO2 - u_O2 * A_O2) / (C + (u_v - gas.h_l) * V * drho_v)
    dM_dp = V * rho_p
    dM_dT = V * (rho_T - rho_p * dp_sat)  # along constant p_sc (p_O2 = p_sc - p_sat(T_sc))
    dpdt = (A_O2 - dM_dT * dTdt) / dM_dp
    m_lcd = A_CO2 - V * drho_v * dTdt
    return dTdt, dpdt, m_lcd


def saturation_T_slopes(fl: Fluids, T_sc: float, sat_v: SatState) -> tuple[float, float]:
    """drho_v,sat/dT [kg/(m3 K)] and dp_sat/dT [Pa/K] of CO2 along its saturation line at `T_sc` [K].

    `sat_v` is ``fl.saturation_T("CO2", T_sc, "vapour")``.  On the property tables the
    derivatives of the interpolants on T that give ``rho_v,sat`` and ``p_sat``
    (:func:`.co2_vessel_kernel.saturation_T_slopes`), consistent with the values the
    inventory takes; on the exact path (and outside the table) the backend's saturation
    slopes in p (``Fluids.saturation_p_slopes``, CoolProp's for HEOS: Clausius-Clapeyron)
    at ``p_sat``: ``drho/dT = (drho/dp) / (dT/dp)``, ``dp_sat/dT = 1 / (dT/dp)``.
    """
    b = getattr(fl, "buffers", None)
    if b is not None:
        dlp, dlr, status = kernel.saturation_T_slopes(b["CO2"], float(T_sc))
        if status == kernel.OK:
            return sat_v.rho * dlr, sat_v.p * dlp
    _, dTdp, _, drho = fl.saturation_p_slopes("CO2", sat_v.p, "vapour", BLOCK)
    return drho / dTdp, 1.0 / dTdp


def vessel_matrix(fl: Fluids, par, T_sc: float, gas: VesselGas) -> np.ndarray:
    """The real-mode balances as ``A @ (dT_sc/dt, dp_sc/dt, m_liq) = (A_O2, A_CO2, E)``.

    Rows: O2, CO2 and energy of the vapour space and the liquid pool (module
    docstring); ``m_liq = m_lcd + m_O2l`` the liquid stored [kg/s].
    """
    eq, V, w = gas.eq, par.V_g, gas.w_l
    v, dT, dp = eq.v, eq.dT, eq.dp
    rho, y, h = v["rho_v"], v["y"], v["h_v"]
    g, dg = vle.mass_fraction(y), vle.dmass_fraction(y)
    O2_T = dT["rho_v"] * g + rho * dg * dT["y"]          # d(rho_v g)/dT [kg/(m3 K)]
    O2_p = dp["rho_v"] * g + rho * dg * dp["y"]
    U_T = dT["rho_v"] * h + rho * dT["h_v"]              # d(rho_v u_v)/dT = d(rho_v h_v)/dT
    U_p = dp["rho_v"] * h + rho * dp["h_v"] - 1.0        # d(rho_v h_v - p)/dp
    C = par.M_l * fl.saturation_T("CO2", T_sc, "liquid", BLOCK).cp + par.C_wall
    return np.array([[V * O2_T, V * O2_p, w],
                     [V * (dT["rho_v"] - O2_T), V * (dp["rho_v"] - O2_p), 1.0 - w],
                     [C + V * U_T, V * U_p, gas.h_l]])


def _derivatives_real(fl: Fluids, par, T_sc: float, gas: VesselGas, E: float, A_CO2: float,
                      A_O2: float) -> tuple[float, float, float]:
    """:func:`derivatives` with the mixture equilibrium (all three balances solved together)."""
    dTdt, dpdt, m_liq = np.linalg.solve(vessel_matrix(fl, par, T_sc, gas), [A_O2, A_CO2, E])
    return float(dTdt), float(dpdt), float(m_liq) * (1.0 - gas.w_l)


def stationary_residuals(gas: VesselGas, E: float, A_CO2: float, A_O2: float) -> tuple[float, float]:
    """Real mode: O2 [kg/s] and energy [W] left over when the net inflows are stored as liquid.

    Both vanish exactly when dT_sc/dt = dp_sc/dt = 0: the net inflow has the
    liquid's composition and brings the liquid's enthalpy.
    """
    w = gas.w_l
    return A_O2 * (1.0 - w) - w * A_CO2, E - gas.h_l * (A_CO2 + A_O2)
