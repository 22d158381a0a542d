"""The 12-state model of the Cryo-thermal plant (paper, section 3 and appendix).

One model, two solvers: :meth:`CryothermalModel.evaluate` computes, for a
state vector and the inputs, every auxiliary variable of the blocks and the
time derivatives of the 12 states; the stationary solver finds the zero of
the same equations and the dynamic integrators integrate them.

States (SI, speeds in rpm):

== ========= ===================================================== =========
#  symbol    equation                                              unit
== ========= ===================================================== =========
1  n         engine shaft (1.1)                                    rpm
2  p_b       OMM mass (2.1)                                        Pa
3  T_b       OMM energy (2.2)                                      K
4  g_sox     OMM O2 (2.3)                                          -
5  p_c       WS gas mass (3.1)                                     Pa
6  n_c       compressor shaft (7.1)                                rpm
7  T_sc      cold-system energy (9.1)                              K
8  p_sc      CO2-vessel vapour-space mass (11.1)                   Pa
9  p_so      LOX-vessel vapour mass (10.1)                         Pa
10 z_ox      O2 PID integral state (OCV opening)                   -
11 z_f       O2 PID derivative filter state (filtered g_sox)       -
12 z_n       speed PI integral state (rack)                        -
== ========= ===================================================== =========
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .errors import OperatingPointError
from .parameters import Parameters
from .plant import (
    bypass,
    co2_vessel,
    compressor,
    controllers,
    engine,
    evaporator,
    heat_leaks,
    lox_vessel,
    motor,
    omm,
    osh,
    post_cooler,
    separator,
    valves,
)
from .properties import Fluids, Fuel, default_fluids
from .properties import mixtures as mx

STATES = ("n", "p_b", "T_b", "g_sox", "p_c", "n_c", "T_sc", "p_sc", "p_so", "z_ox", "z_f", "z_n")
STATE_UNITS = ("rpm", "Pa", "K", "-", "Pa", "rpm", "K", "Pa", "Pa", "-", "-", "-")
#: name of the balance behind each state's derivative
EQUATIONS = ("engine shaft (1.1)", "OMM mass (2.1)", "OMM energy (2.2)", "OMM O2 (2.3)",
             "WS gas mass (3.1)", "compressor shaft (7.1)", "cold-system energy (9.1)",
             "CO2 vessel O2 (11.1)", "LOX vapour mass (10.1)", "O2 PID integral",
             "O2 PID filter", "speed PI integral")
RPM = 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class Inputs:
    """Inputs of the model that are not states.

    Attributes
    ----------
    n_set : float
        Engine speed set point [rpm].
    C_r : float
        Load torque [N m].
    T_e : float
        Cooling (sea) water temperature [K].
    g_sox_set, p_c_set, p_so_set : float
        Set points of the O2, closed-loop pressure and LOX pressure loops.
    y_iox_set : float
        O2 mole fraction of the vent-loop set point law (see controllers).
    x0_VI : float
        Bias of the vent P loop [-].
    vlox : float
        LOX valve: 1 open, 0 shut (dynamic); the duty cycle in [0, 1] at steady state.
    """

    n_set: float
    C_r: float
    T_e: float
    g_sox_set: float
    p_c_set: float
    p_so_set: float
    y_iox_set: float
    x0_VI: float
    vlox: float


class CryothermalModel:
    """The plant model: parameters, property backend and the equations.

    Parameters
    ----------
    params : Parameters
        Parameter set.
    fluids : Fluids, optional
        Property backend (CoolProp HEOS by default).
    """

    def __init__(self, params: Parameters, fluids: Fluids | None = None):
        self.p = params
        self.fl = fluids if fluids is not None else default_fluids()
        f = params.fuel
        # LHV from the HHV and the water enthalpy of vaporisation at 25 degC
        # (reference: ideal gas at 25 degC, so h_fg = -h_liquid)
        h_liq = self.fl.saturation_T("H2O", 298.15, "liquid", "fuel").h
        self.fuel = Fuel(f.x_C, f.y_H, 0.0)
        self.fuel = Fuel(f.x_C, f.y_H, f.HHV + self.fuel.c_H2O * h_liq)
        self.T_triple_CO2 = self.fl.T_triple["CO2"]

    # -----------------------------------------------------------------------------
    def default_inputs(self, n_set: float, C_r: float, **changes) -> Inputs:
        """Inputs with the parameter set's set points and environment."""
        sp, env = self.p.setpoints, self.p.environment
        base = Inputs(n_set, C_r, env.T_e, sp.g_sox, sp.p_c, sp.p_so, 0.4, 0.5, 1.0)
        return replace(base, **changes)

    def evaluate(self, x, u: Inputs, m_ox_guess: float | None = None) -> dict:
        """All auxiliaries and the 12 state derivatives at state `x` and inputs `u`.

        Returns
        -------
        dict
            Symbols to values (SI), with ``"dxdt"`` the derivative vector and
            ``"balances"`` the scaled residual of each named balance.
        """
        P, fl = self.p, self.fl
        (n, p_b, T_b, g_sox, p_c, n_c, T_sc, p_sc, p_so, z_ox, z_f, z_n) = [float(v) for v in x]
        em, c = P.engine_map, P.controllers
        a: dict = {}
        # ---- engine + speed PI --------------------------------------------------
        e_n = u.n_set - n
        g_r, sat_n = controllers.pi_output(c.Kp_n, e_n, z_n, 0.0, 1.0)
        C_m = engine.torque(em, n, g_r)
        P_engine = C_m * n * RPM
        m_fuel = engine.fuel_flow(em, n, C_m) if g_r > 0 else 0.0
        st_b = mx.gas(fl, T_b, p_b, mx.dry(g_sox), "OMM")
        m_s = engine.intake_flow(em, n, st_b.rho)
        ex = engine.exhaust(fl, em, self.fuel, m_s, g_sox, st_b.h, m_fuel, P_engine,
                            p_c + P.separator.dp_ex, P.engine.lambda_min)
        # ---- separator ----------------------------------------------------------
        T_ws = u.T_e + P.separator.dT_ws
        ws = separator.separate(fl, ex.m_e, ex.w, ex.h_ex, p_c, T_ws)
        g_deox = ws.g_deox
        rho_r = mx.gas(fl, T_ws, p_c, mx.dry(g_deox), "recirculation").rho
        m_r = bypass.pipe_flow(p_c - p_b, rho_r, P.recirculation.D, P.recirculation.K)
        # ---- LOX vessel -----------------------------------------------------------
        so = lox_vessel.saturation(fl, p_so)
        # ---- CO2 vessel gas ---------------------------------------------------------
        gas = co2_vessel.vapour_space(fl, T_sc, p_sc)
        # ---- compressor and motor ---------------------------------------------------
        T_1 = post_cooler.outlet_temperature(u.T_e, P.post_cooler.dT_pc)
        g_prev = m_ox_guess
        # delivered flow and OSH pressure drop depend on each other (weakly): fixed point
        p_out = p_sc + P.post_cooler.dp
        for _ in range(20):
            m_de = compressor.delivered_flow(fl, P.compressor, n_c, p_c, T_ws, p_out, g_deox)
            dp_hot = osh.hot_side_dp(fl, P.osh, max(m_de, 1e-9), p_sc, T_1, g_deox)
            p_new = p_sc + dp_hot + P.post_cooler.dp
            if abs(p_new - p_out) <= 1e-12 * p_out:
                break
            p_out = p_new
        m_de = compressor.delivered_flow(fl, P.compressor, n_c, p_c, T_ws, p_out, g_deox)
        p_1 = p_sc + dp_hot
        comp = compressor.compress(fl, P.compressor, m_de, p_c, T_ws, p_out, g_deox, u.T_e)
        V_c = controllers.p_output(c.V0_c, c.Kp_c, p_c - u.p_c_set, 0.0, P.motor.V_max)
        C_mc, P_comp = motor.torque(P.motor.k_t, P.motor.R_a, P.motor.I_0, V_c, n_c * RPM)
        h_1 = mx.gas(fl, T_1, p_1, mx.dry(g_deox), "post-cooler").h
        Q_pc = m_de * (comp.h_out - h_1)
        # ---- O2 line: OCV <-> OSH (fixed point on m_ox through T_3) -----------------
        e_ox = u.g_sox_set - g_sox
        D = -c.Kd_ox * (g_sox - z_f) / c.Tf_ox
        x_ocv, sat_ox = controllers.pi_output(c.Kp_ox, e_ox, z_ox + D, 0.0, 1.0)
        R_O2 = mx.gas_constant(fl, {"O2": 1.0})
        dp_cold = osh.cold_side_dp(fl, P.osh, max(g_prev or 1e-3, 1e-6), p_so, so.T_so)
        m_ox = g_prev if g_prev is not None else 1e-3
        for _ in range(30):
            sh = osh.solve_osh(fl, P.osh, m_de, g_deox, T_1, p_1, m_ox, p_so, so.T_so, so.h_v,
                               self.T_triple_CO2)
            gam = mx.gamma_ideal(fl, sh.T_3, p_so, {"O2": 1.0}, "OCV")
            m_new = valves.flow(x_ocv, P.valves.A_OCV, p_so - dp_cold, p_b, sh.T_3, R_O2, gam)
            if abs(m_new - m_ox) <= 1e-12 + 1e-11 * m_ox:
                m_ox = m_new
                break
            m_ox = m_new
        # ---- vent valve ---------------------------------------------------------------
        p_sc_set = gas.p_pcd / (1.0 - u.y_iox_set)
        x_vi = controllers.p_output(u.x0_VI, c.Kp_sc, p_sc - p_sc_set, 0.0, 1.0)
        m_i = valves.flow(x_vi, P.valves.A_VI, p_sc, p_b, T_sc, gas.R, gas.gamma)
        # ---- evaporator, heat leaks, vessels --------------------------------------------
        Q_ev_open = evaporator.duty(P.evaporator.UA, T_sc, so.T_so)
        Q_ev = u.vlox * Q_ev_open
        Q_ox_s = heat_leaks.heat_leak(P.lox_vessel.UA_leak, P.environment.T_amb, so.T_so)
        Q_cd_s = heat_leaks.heat_leak(P.co2_vessel.UA_leak, P.environment.T_amb, T_sc)
        E = m_de * sh.h_cs - m_i * gas.h_4 - Q_ev + Q_cd_s
        A_CO2 = m_de * (1.0 - g_deox) - m_i * (1.0 - gas.g_iox)
        A_O2 = m_de * g_deox - m_i * gas.g_iox
        dT_sc, dp_sc, m_lcd = co2_vessel.derivatives(fl, P.co2_vessel, T_sc, p_sc, gas, E, A_CO2, A_O2)
        m_ox_evap = lox_vessel.evaporation(Q_ev, Q_ox_s, so.h_fg)
        dp_so = lox_vessel.pressure_derivative(m_ox_evap, m_ox, P.lox_vessel.V_v, so.drho_v_dp)
        # ---- OMM ---------------------------------------------------------------------------
        h_r = ws.h_e1
        dM, dU, dMox = omm.balances(m_ox, sh.h_3, m_i, gas.g_iox, gas.h_4, m_r, g_deox, h_r,
                                    m_s, g_sox, st_b.h)
        dp_b, dT_b, dg = omm.state_derivatives(fl, p_b, T_b, g_sox, P.omm.V_b, dM, dU, dMox)
        # ---- separator pressure ------------------------------------------------------------
        m_e1 = m_r + m_de
        dMws = ws.m_e1 - m_e1  # dry-gas balance (water drained quasi-statically)
        Mws0 = separator.inventory(fl, p_c, T_ws, g_deox, ws.p_w, P.separator.V_ws)
        Mws1 = separator.inventory(fl, p_c * (1 + 1e-5), T_ws, g_deox, ws.p_w, P.separator.V_ws)
        dp_c = dMws / ((Mws1 - Mws0) / (1e-5 * p_c))
        # ---- shafts and controller states ----------------------------------------------------
        dn = engine.shaft_derivative(P.engine.J, C_m, u.C_r)
        dn_c = compressor.shaft_derivative(P.compressor.J_c, C_mc, comp.C_rc)
        dz_ox = 0.0 if sat_ox else c.Ki_ox * e_ox
        dz_f = (g_sox - z_f) / c.Tf_ox
        dz_n = 0.0 if sat_n else c.Ki_n * e_n
        dxdt = np.array([dn, dp_b, dT_b, dg, dp_c, dn_c, dT_sc, dp_sc, dp_so, dz_ox, dz_f, dz_n])
        # ---- bookkeeping -------------------------------------------------------------------
        m_de_min = self.fuel.Bf * m_ox / (1.0 - g_deox)
        a.update(
            n=n, n_set=u.n_set, C_r=u.C_r, C_m=C_m, g_r=g_r, P_engine=P_engine, m_fuel=m_fuel,
            p_b=p_b, T_b=T_b, g_sox=g_sox, m_s=m_s, h_s=st_b.h, lambda_ox=ex.lambda_ox,
            m_e=ex.m_e, T_ex=ex.T_ex, g_eox=ex.g_eox, Q_cool=ex.Q_cool,
            p_c=p_c, T_ws=T_ws, g_deox=g_deox, m_e1=m_e1, m_H2O=ws.m_H2O, m_H2O_dh=ws.m_H2O_dh,
            Q_wc=ws.Q_wc, m_r=m_r, h_r=h_r, m_de=m_de, m_de_min=m_de_min,
            f=m_de / m_de_min if m_de_min > 0 else math.nan,
            n_c=n_c, V_c=V_c, C_mc=C_mc, C_rc=comp.C_rc, P_shaft_comp=comp.P_shaft, P_comp=P_comp,
            CLF=P_comp / P_engine if P_engine > 0 else math.nan, eta_vol=comp.eta_vol,
            p_mid=comp.p_mid, T_2=comp.T_2, T_ic=comp.T_ic, T_out_comp=comp.T_out, Q_ic=comp.Q_ic,
            Q_pc=Q_pc, w_iso=comp.w_iso, P_iso=m_de * comp.w_iso,
            p_1=p_1, T_1=T_1, h_1=h_1, T_dew=sh.T_dew, T_cs=sh.T_cs, h_cs=sh.h_cs,
            x_liq_osh=sh.x_liq, Q_osh=sh.Q, UA_osh=sh.UA, dT_min_osh=sh.dT_min,
            T_wall_min_osh=sh.T_wall_min, T_3=sh.T_3, h_3=sh.h_3, dp_osh_hot=dp_hot,
            dp_osh_cold=dp_cold,
            m_ox=m_ox, x_OCV=x_ocv, p_sc=p_sc, T_sc=T_sc, p_pcd=gas.p_pcd, g_iox=gas.g_iox,
            y_iox=gas.y_iox, h_4=gas.h_4, h_lcd=gas.h_l, m_i=m_i, x_VI=x_vi, p_sc_set=p_sc_set,
            m_lcd=m_lcd, Q_ev=Q_ev, Q_ev_open=Q_ev_open, vlox=u.vlox,
            p_so=p_so, T_so=so.T_so, h_v_so=so.h_v, h_l_so=so.h_l, h_fg_so=so.h_fg,
            m_ox_evap=m_ox_evap, Q_ox_s=Q_ox_s, Q_cd_s=Q_cd_s, T_e=u.T_e,
            z_ox=z_ox, z_f=z_f, z_n=z_n,
        )
        cmax = engine.C_max(em, n)
        h_scale = max(abs(self.fuel.b_CO2 * m_fuel), 1e-6) * 3.0e5
        a["balances"] = {
            EQUATIONS[0]: (C_m - u.C_r) / cmax,
            EQUATIONS[1]: dM / m_s,
            EQUATIONS[2]: dU / (m_s * 3.0e5),
            EQUATIONS[3]: dMox / m_s,
            EQUATIONS[4]: dMws / ex.m_e,
            EQUATIONS[5]: (C_mc - comp.C_rc) / max(comp.C_rc, 1e-3),
            EQUATIONS[6]: (E - gas.h_l * A_CO2 - self._u_o2(T_sc, p_sc - gas.p_pcd) * A_O2) / h_scale,
            EQUATIONS[7]: A_O2 / max(m_de * g_deox, 1e-9),
            EQUATIONS[8]: (m_ox_evap - m_ox) / max(m_ox, 1e-9),
            EQUATIONS[9]: 0.0 if sat_ox else e_ox / u.g_sox_set,
            EQUATIONS[10]: (g_sox - z_f) / u.g_sox_set,
            EQUATIONS[11]: 0.0 if sat_n else e_n / u.n_set,
        }
        a["dxdt"] = dxdt
        return a

    # -----------------------------------------------------------------------------
    def _u_o2(self, T: float, p: float) -> float:
        st = self.fl.gas("O2", T, p, "CO2 vessel")
        return st.h - p / st.rho

    def rhs(self, t: float, x, u: Inputs) -> np.ndarray:
        """Time derivatives of the 12 states (for the integrators)."""
        return self.evaluate(x, u)["dxdt"]

    def check_point(self, n: float, C_r: float) -> None:
        """Raise :class:`OperatingPointError` if (n, C_r) is outside the engine map."""
        engine.check_speed(self.p.engine_map, n)
        engine.check_torque(self.p.engine_map, n, C_r)


__all__ = ["CryothermalModel", "Inputs", "STATES", "STATE_UNITS", "EQUATIONS", "OperatingPointError"]
