"""The plant's wiring: each block's step as a function of its inputs, in one place.

Both solvers go through these steps: the time derivatives
(:meth:`cryothermal.model.CryothermalModel.evaluate`) and the stationary
residuals (:mod:`cryothermal.solvers.stationary`).  They differ only in what
closes the loop: in time the flows follow from the valves and the shafts, at
steady state the species balances of the whole plant fix them and the
stationary solver zeroes the remaining balances, built from the same steps.

A step takes the model (parameters and property backend) and the inputs of
its block (states, flows, the upstream blocks' results) and returns a small
record; no step calls another block's physics.  Adding a block means one
module in :mod:`cryothermal.plant`, one step here and its call in the model's
evaluation (see CONTRIBUTING.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .plant import (
    co2_vessel,
    engine,
    engine_kernel,
    evaporator,
    heat_leaks,
    lox_vessel,
    osh,
    post_cooler,
    separator,
    separator_kernel,
)
from .properties import mixtures as mx
from .properties.fluids import GasState
from .units import RPM

#: smallest compressor flow the OSH is computed with as a two-stream exchanger [kg/s]
M_DE_MIN = 1.0e-6


@dataclass(frozen=True)
class EngineStep:
    """Engine with its intake (eq. 1): torque, power, fuel, intake and exhaust."""

    n_map: float  # speed the map is read at (held at its ends) [rpm]
    C_m: float  # engine torque [N m]
    P_engine: float  # shaft power [W]
    m_fuel: float  # fuel flow [kg/s]
    st_b: object  # OMM gas state (intake)
    m_s: float  # intake flow [kg/s]
    ex: object  # exhaust (engine.exhaust result)


def _record(cls, values: dict):
    """A frozen record of class `cls` with the field values `values` (without the cost of the
    frozen dataclass's ``__init__``; the same object: fields, equality, immutability)."""
    r = object.__new__(cls)
    r.__dict__.update(values)
    return r


def engine_buffer(model) -> np.ndarray:
    """The engine kernel's parameter buffer of `model` (:func:`.plant.engine_kernel.pack`),
    packed once per parameter set and fuel."""
    c = model.__dict__.get("_engine_kernel_buffer")
    P = model.p
    if c is None or c[0] is not P or c[1] is not model.fuel:
        c = (P, model.fuel, engine_kernel.pack(P.engine_map, model.fuel, P.engine.lambda_min,
                                               P.separator.dp_ex))
        model._engine_kernel_buffer = c
    return c[2]


def engine_fuel(model, n: float, g_r: float, compiled: bool = True) -> float:
    """Fuel flow [kg/s] at speed `n` [rpm] and rack `g_r`, map held at its speed ends.

    On the tables the compiled twin (:func:`.plant.engine_kernel.engine_fuel`) runs;
    `compiled` False runs the Python reference.
    """
    if compiled and getattr(model.fl, "mixture_args", None) is not None \
            and math.isfinite(n) and math.isfinite(g_r):
        return engine_kernel.engine_fuel(engine_buffer(model), float(n), float(g_r))
    em = model.p.engine_map
    if g_r <= 0.0 or n <= 0.0:
        return 0.0
    lo, hi = engine.speed_range(em)
    n_map = min(max(n, lo), hi)
    return engine.fuel_flow(em, n_map, g_r * engine.C_max(em, n_map)) * (n / n_map)


def engine_step(model, n: float, g_r: float, p_b: float, T_b: float, g_sox: float,
                p_c: float, compiled: bool = True) -> EngineStep:
    """The engine at speed `n` [rpm] and rack `g_r` [-], drawing from the OMM at
    (`p_b` [Pa], `T_b` [K], `g_sox` [-]) into the separator at `p_c` [Pa].

    On the tables the compiled twin (:func:`.plant.engine_kernel.step`) runs; `compiled`
    False (or a state the kernel leaves to Python) runs the Python reference.
    """
    P, fl = model.p, model.fl
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        v, st = engine_kernel.step(engine_buffer(model), *a, float(n), float(g_r), float(p_b),
                                   float(T_b), float(g_sox), float(p_c))
        if st == 0:
            (n_map, C_m, P_engine, m_fuel, h_s, s_s, rho_s, cp_s, m_s, m_e, wO, wC, wW, T_ex, h_ex,
             Q_cool, lam) = v.tolist()
            st_b = _record(GasState, {"h": h_s, "s": s_s, "rho": rho_s, "cp": cp_s})
            ex = _record(engine.Exhaust, {"m_e": m_e, "w": {"O2": wO, "CO2": wC, "H2O": wW},
                                          "g_eox": wO, "T_ex": T_ex, "h_ex": h_ex,
                                          "Q_cool": Q_cool, "lambda_ox": lam})
            return _record(EngineStep, {"n_map": n_map, "C_m": C_m, "P_engine": P_engine,
                                        "m_fuel": m_fuel, "st_b": st_b, "m_s": m_s, "ex": ex})
    em = P.engine_map
    n_lo, n_hi = engine.speed_range(em)
    n_map = min(max(n, n_lo), n_hi)
    C_m = engine.torque(em, n_map, g_r)
    P_engine = C_m * n * RPM
    m_fuel = engine_fuel(model, n, g_r, compiled=False)
    st_b = mx.gas(fl, T_b, p_b, mx.dry(g_sox), "OMM")
    m_s = engine.intake_flow(em, n, st_b.rho)
    ex = engine.exhaust(fl, em, model.fuel, m_s, g_sox, st_b.h, m_fuel, P_engine,
                        p_c + P.separator.dp_ex, P.engine.lambda_min, g_r=g_r)
    return EngineStep(n_map, C_m, P_engine, m_fuel, st_b, m_s, ex)


@dataclass(frozen=True)
class SeparatorStep:
    """Spray cooler and water separator (eq. 3), with the recirculated gas density."""

    T_ws: float  # separator temperature [K]
    ws: object  # separator.separate result
    g_deox: float  # O2 mass fraction of the dry gas [-]
    rho_r: float  # density of the recirculated gas [kg/m3]


def separator_step(model, ex, p_c: float, T_e: float, compiled: bool = True) -> SeparatorStep:
    """The separator at `p_c` [Pa] cooled by sea water at `T_e` [K], fed by exhaust `ex`.

    On the tables the compiled twin (:func:`.plant.separator_kernel.step`) runs; `compiled`
    False (or a state the kernel leaves to Python) runs the Python reference.
    """
    P, fl = model.p, model.fl
    T_ws = T_e + P.separator.dT_ws
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        w = ex.w
        g, m_e1, m_H2O, m_dh, h_e1, Q_wc, p_w, rho_r, st = separator_kernel.step(
            *a, float(ex.m_e), float(w["O2"]), float(w["H2O"]), float(ex.h_ex), float(p_c),
            float(T_ws))
        if st == 0:
            ws = _record(separator.SeparatorResult, {
                "T_ws": T_ws, "g_deox": g, "m_e1": m_e1, "m_H2O": m_H2O, "m_H2O_dh": m_dh,
                "h_e1": h_e1, "Q_wc": Q_wc, "p_w": p_w})
            return _record(SeparatorStep, {"T_ws": T_ws, "ws": ws, "g_deox": g, "rho_r": rho_r})
    ws = separator.separate(fl, ex.m_e, ex.w, ex.h_ex, p_c, T_ws, compiled=False)
    rho_r = mx.gas(fl, T_ws, p_c, mx.dry(ws.g_deox), "recirculation").rho
    return SeparatorStep(T_ws, ws, ws.g_deox, rho_r)


@dataclass(frozen=True)
class ColdEnd:
    """LOX vessel saturation, heat leaks and the open evaporator's duty."""

    so: object  # LOX vessel saturation (lox_vessel.saturation)
    Q_ox_s: float  # heat leak into the LOX vessel [W]
    Q_cd_s: float  # heat leak into the CO2 vessel [W]
    Q_ev_open: float  # evaporator duty with the LOX valve open [W]
    coil: object  # the open coil (evaporator.coil result: wall temperatures, films)


def cold_end(model, p_so: float, T_sc: float, compiled: bool = True) -> ColdEnd:
    """The vessels' thermal boundary at LOX pressure `p_so` [Pa] and CO2 temperature `T_sc` [K].

    On the tables (a backend with ``buffers``) and with `compiled`, the whole step is one
    compiled kernel (:func:`.plant.evaporator_kernel.cold_end`, the same operations); the
    blocks' Python below is the reference and the path of the exact properties and of
    states outside the tables.
    """
    P, fl = model.p, model.fl
    b = getattr(fl, "buffers", None) if compiled else None
    if b is not None:
        geo = P.evaporator
        (T_so, h_v, h_l, h_fg, drho, Q_ox_s, Q_cd_s, Q, T_wo, T_wi, h_o, h_i, n_range,
         st) = evaporator.kernel.cold_end(b["O2"], b["CO2"], evaporator.coil_parameters(fl, geo),
                                          float(p_so), float(T_sc), P.lox_vessel.UA_leak,
                                          P.co2_vessel.UA_leak, P.environment.ambient())
        if st == evaporator.kernel.OK:
            coil = evaporator.coil_record(Q, T_wo, T_wi, h_o, h_i, n_range)
            so = lox_vessel.state_record(T_so, h_v, h_l, h_fg, drho)
            ce = object.__new__(ColdEnd)  # the frozen record without its field-by-field __init__
            ce.__dict__.update(so=so, Q_ox_s=Q_ox_s, Q_cd_s=Q_cd_s, Q_ev_open=Q, coil=coil)
            return ce
    so = lox_vessel.saturation(fl, p_so, compiled=False)
    T_amb = P.environment.ambient()
    Q_ox_s = heat_leaks.heat_leak(P.lox_vessel.UA_leak, T_amb, so.T_so)
    Q_cd_s = heat_leaks.heat_leak(P.co2_vessel.UA_leak, T_amb, T_sc)
    coil = evaporator.coil(fl, P.evaporator, T_sc, p_so, so.T_so, compiled=False)
    return ColdEnd(so, Q_ox_s, Q_cd_s, coil.Q, coil)


def vessel_gas(model, T_sc: float, p_sc: float):
    """The CO2 vessel's vapour space at `T_sc` [K], `p_sc` [Pa] (co2_vessel.vapour_space),
    with the parameter set's equilibrium (``[co2_vessel] co2_vle``)."""
    return co2_vessel.vapour_space(model.fl, T_sc, p_sc, model.p.co2_vessel.co2_vle)


def post_cooler_outlet(model, T_e: float) -> float:
    """Gas temperature at the OSH inlet [K] with sea water at `T_e` [K]."""
    return post_cooler.outlet_temperature(T_e, model.p.post_cooler.dT_pc)


def osh_step(model, m_de: float, g_deox: float, T_1: float, p_1: float, h_1: float, m_osh: float,
             p_so: float, so) -> osh.OSHResult:
    """The O2 superheater with gas `m_de` [kg/s] at (`T_1` [K], `p_1` [Pa], `h_1` [J/kg]) and
    O2 `m_osh` [kg/s] from the LOX vessel at `p_so` [Pa] (saturation `so`).

    With no compressed gas (below :data:`M_DE_MIN`, compressor stopped) it has
    no duty and the O2 leaves as it came (the wall, with no heat flux, at the O2's temperature).
    """
    if m_de > M_DE_MIN:
        return osh.solve_osh(model.fl, model.p.osh, m_de, g_deox, T_1, p_1, m_osh, p_so, so.T_so,
                             so.h_v, model.T_triple_CO2)
    T_dew = mx.dew_point_CO2(model.fl, p_1, g_deox, osh.BLOCK)
    return osh.OSHResult(0.0, so.T_so, so.h_v, T_1, h_1, 0.0, T_dew, np.array([T_1, T_1]),
                         np.array([so.T_so, so.T_so]), T_1 - so.T_so, so.T_so, 0.0,
                         T_wall=np.array([so.T_so, so.T_so]), h_hot=np.zeros(2))


def cold_system_energy(m_de: float, h_cs: float, m_i: float, h_4: float, Q_ev: float, Q_cd_s: float,
                       H_liquid: float = 0.0) -> float:
    """Energy inflow of the CO2 vessel (eq. 9.1) [W]: the OSH outlet in, the vent gas out,
    the evaporator's cold and the heat leak; `H_liquid` [W] the enthalpy flow of the
    liquid stored (zero where the vessel's equations take it)."""
    return m_de * h_cs - m_i * h_4 - H_liquid - Q_ev + Q_cd_s
