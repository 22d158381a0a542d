"""The model's reported auxiliaries and scaled balances (tables of one evaluation).

:func:`record` names every quantity one evaluation of
:meth:`cryothermal.model.CryothermalModel.evaluate` computed (symbols of
:mod:`cryothermal.nomenclature`); :func:`balances` scales the residual of each
state's balance (keys: the equations of :data:`cryothermal.states.STATE_TABLE`)
so that the stationary solver can check that every one vanishes.
"""

from __future__ import annotations

import math

from .plant import co2_vessel, engine
from .properties import mixtures as mx
from .states import EQUATION_OF


def useful_power(params, P_engine: float, P_comp: float) -> float:
    """Useful electric power [W]: the generator's output less the compressor's (mission)."""
    return P_engine * params.mission.eta_gen - P_comp


def record(model, x, u, eng, sep, m_r, ce, gas, cp, ox, vent, g_r, fl: dict) -> dict:
    """Every auxiliary of one evaluation by symbol (SI)."""
    fu = model.fuel
    (n, p_b, T_b, g_sox, p_c, n_c, T_sc, p_sc, p_so, z_ox, z_f, z_n) = [float(v) for v in x]
    ex, ws, so, sh, comp = eng.ex, sep.ws, ce.so, ox["sh"], cp["comp"]
    m_ox, m_de, m_fuel, g_deox = ox["m_ox"], cp["m_de"], eng.m_fuel, sep.g_deox
    P_engine, P_comp = eng.P_engine, cp["P_comp"]
    # eq. 2 on the O2 burnt: the O2 fed less what is stored dissolved in the liquid CO2
    m_de_min = fu.Bf * (m_ox - fl["m_O2l"]) / (1.0 - g_deox)
    # the filter dries the gas at T_ws: its partial pressure p_c - p_w becomes p_c (enthalpy change
    # of the real gas, given to the cooling water); the drained water leaves as liquid at T_ws
    Q_dh = m_de * (ws.h_e1 - mx.gas(model.fl, sep.T_ws, p_c, mx.dry(g_deox), "recirculation").h)
    h_H2O = model.fl.liquid("H2O", sep.T_ws, p_c, "water separator").h
    return dict(
        n=n, n_set=u.n_set, C_r=u.C_r, C_m=eng.C_m, g_r=g_r, P_engine=P_engine, m_fuel=m_fuel,
        p_b=p_b, T_b=T_b, g_sox=g_sox, m_s=eng.m_s, h_s=eng.st_b.h, lambda_ox=ex.lambda_ox,
        m_e=ex.m_e, T_ex=ex.T_ex, g_eox=ex.g_eox, Q_cool=ex.Q_cool,
        p_c=p_c, T_ws=sep.T_ws, g_deox=g_deox, m_e1=fl["m_e1"], m_H2O=ws.m_H2O,
        m_H2O_dh=ws.m_H2O_dh, Q_wc=ws.Q_wc, Q_dh=Q_dh, h_H2O=h_H2O,
        m_r=m_r, h_r=ws.h_e1, m_de=m_de, m_de_min=m_de_min,
        f=m_de / m_de_min if m_de_min > 0 else math.nan,
        n_c=n_c, V_c=cp["V_c"], C_mc=cp["C_mc"], C_rc=cp["C_rc"], P_shaft_comp=cp["P_shaft"],
        P_comp=P_comp, CLF=P_comp / P_engine if P_engine > 0 else math.nan, eta_vol=comp.eta_vol,
        p_mid=comp.p_mid, T_2=comp.T_2, T_ic=comp.T_ic, T_out_comp=comp.T_out,
        Q_ic=comp.Q_ic * m_de / cp["m_ref"],
        Q_pc=cp["Q_pc"], w_iso=comp.w_iso, P_iso=m_de * comp.w_iso,
        p_1=cp["p_1"], T_1=cp["T_1"], h_1=cp["h_1"], T_dew=sh.T_dew, T_cs=sh.T_cs, h_cs=sh.h_cs,
        T_cs_coarse=sh.T_coarse,
        x_liq_osh=sh.x_liq, Q_osh=sh.Q * m_ox / ox["m_osh"], UA_osh=sh.UA, dT_min_osh=sh.dT_min,
        T_wall_min_osh=sh.T_wall_min, T_3=sh.T_3, h_3=sh.h_3, dp_osh_hot=cp["dp_hot"],
        dp_osh_cold=ox["dp_cold"],
        m_ox=m_ox, x_OCV=ox["x_ocv"], p_sc=p_sc, T_sc=T_sc, p_pcd=gas.p_pcd, g_iox=gas.g_iox,
        y_iox=gas.y_iox, h_4=gas.h_4, h_lcd=gas.h_l, m_i=vent["m_i"], x_VI=vent["x_vi"],
        p_sc_set=vent["p_sc_set"], y_iox_set=vent["y_set"], x0_VI=vent["x0_vi"],
        ox_slope=ox["slope"],
        m_lcd=fl["m_lcd"], m_O2l=fl["m_O2l"], x_O2l=gas.x_l, w_O2l=gas.w_l,
        O2_stored_frac=fl["m_O2l"] / m_ox if m_ox > 0.0 else 0.0,
        Q_ev=fl["Q_ev"], Q_ev_open=ce.Q_ev_open, vlox=fl["vlox"],
        T_wall_coil=ce.coil.T_wo, T_wall_coil_in=ce.coil.T_wi, h_coil_cond=ce.coil.h_o,
        h_coil_boil=ce.coil.h_i, n_range=ce.coil.n_range + sh.n_range,
        p_so=p_so, T_so=so.T_so, h_v_so=so.h_v, h_l_so=so.h_l, h_fg_so=so.h_fg,
        m_ox_evap=fl["m_ox_evap"], Q_ox_s=ce.Q_ox_s, Q_cd_s=ce.Q_cd_s, T_e=u.T_e,
        z_ox=z_ox, z_f=z_f, z_n=z_n,
        # net inflows of the gas volumes and plant-wide species rates [kg/s]
        dM_b_dt=fl["dM"], dM_box_dt=fl["dMox"], dM_ws_dt=fl["dMws"], dM_vox_dt=fl["A_O2"] - fl["m_O2l"],
        dM_vcd_dt=fl["A_CO2"] - fl["m_lcd"], dM_oxg_dt=fl["m_ox_evap"] - m_ox,
        m_O2_burnt=fu.a_O2 * m_fuel, m_CO2_formed=fu.b_CO2 * m_fuel, M_ws=fl["Mws0"],
        dg_deox_dt=fl["dg_deox"], O2_ws_defect=fl["Mws0"] * fl["dg_deox"],
    )


def balances(model, x, u, eng, cp, ox, gas, fl: dict, sat_n: bool) -> dict:
    """Scaled residual of each state's balance, keyed by its equation."""
    fu = model.fuel
    (n, p_b, T_b, g_sox, p_c, n_c, T_sc, p_sc, p_so, z_ox, z_f, z_n) = [float(v) for v in x]
    cmax = engine.C_max(model.p.engine_map, eng.n_map)
    m_s, m_ox, m_de, C_rc = eng.m_s, ox["m_ox"], cp["m_de"], cp["C_rc"]
    h_scale = max(abs(fu.b_CO2 * eng.m_fuel), 1e-6) * 3.0e5
    if gas.eq is None:
        u_o2 = model._u_o2(T_sc, p_sc - gas.p_pcd)
        r_T = (fl["E"] - gas.h_l * fl["A_CO2"] - u_o2 * fl["A_O2"]) / h_scale
        r_p = fl["A_O2"] / max(m_de * fl["g_deox"], 1e-9)
    else:  # real equilibrium: what is not stored as liquid of the vessel's composition
        o2_left, e_left = co2_vessel.stationary_residuals(gas, fl["E"], fl["A_CO2"], fl["A_O2"])
        r_T, r_p = e_left / h_scale, o2_left / max(m_de * fl["g_deox"], 1e-9)
    r = {
        "n": (eng.C_m - u.C_r) / cmax,
        "p_b": fl["dM"] / m_s,
        "T_b": fl["dU"] / (m_s * 3.0e5),
        "g_sox": fl["dMox"] / m_s,
        "p_c": fl["dMws"] / eng.ex.m_e,
        "n_c": (cp["C_mc"] - C_rc) / max(C_rc, 1e-3),
        "T_sc": r_T,
        "p_sc": r_p,
        "p_so": (fl["m_ox_evap"] - m_ox) / max(m_ox, 1e-9),
        "z_ox": 0.0 if ox["sat_ox"] else ox["e_ox"] / u.g_sox_set,
        "z_f": (g_sox - z_f) / u.g_sox_set,
        "z_n": 0.0 if sat_n else (u.n_set - n) / u.n_set,
    }
    return {EQUATION_OF[k]: v for k, v in r.items()}
