"""Quasi-static evaluation of a design on its mission.

Each leg's useful power is put on the operating line of the design's plant
(:func:`cryothermal.missions.operating.torque_for_power`, the stationary
solver of the plant); the leg's flows times its duration give the mission's
fuel, LOX and CO2 and water; those with the design's margins are the loads,
which the mission sizing (:func:`cryothermal.missions.system.size_system`,
vessel walls against the rating depth) turns into vessels and masses, with
the insulation and exchanger masses of :mod:`.mass_models`.  Every
constraint of :mod:`.constraints` is then a margin of the result.

Quasi-static means: the ramps between legs, the LOX valve's on/off cycle and
the start-up transients are left out, the useful energy is the one the legs
ask for.  The verification (:func:`.verify.verify`) re-flies a design in time
and gives the difference.

The operating line: among the engine map's tabulated speeds the one of least
fuel, as :func:`~cryothermal.missions.operating.operating_point` picks, but the
search stops at the second speed that reaches the power: on the design case's
map the fuel flow at a given power rises with speed from the lowest speed that
reaches it (in the shipped mission's legs by 1-5 % per 300 rpm step), so the
two lowest speeds hold the best; this halves the cost of a point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import CryothermalError
from ..missions.mission import Mission
from ..missions.run import boil_off_rate
from ..missions.system import P_MARGIN, PACKING, Needs, size_system
from ..parameters import Parameters
from . import mass_models as mm
from .constraints import Limits, margins, scaled_violation
from .variables import COIL_WALL, OSH_WALL, DesignSpace

#: the quantities of a stationary point a leg keeps
LEG_KEYS = ("n", "C_r", "T_sc", "T_wall_min_osh", "T_wall_coil", "p_sc", "n_c", "V_c", "P_comp",
            "P_engine", "m_fuel", "m_ox", "m_lcd", "m_H2O", "m_H2O_dh", "CLF", "T_3")


@dataclass(frozen=True)
class Problem:
    """A design problem: the mission, the base parameter set, the rating, the space and limits.

    Attributes
    ----------
    mission : Mission
    params : Parameters
        The plant the design variables change (the design case by default).
    depth : float or None
        Rating depth of the vessels [m]; None: rated for the atmosphere inside a pressure hull.
    space : DesignSpace
    objective : str
        ``"mass"`` or ``"volume"``.
    limits : Limits
    loops : bool
        Check the loops' stability margins (at every leg's operating point).
    areas : tuple of float
        Inside areas of the LOX dewar and CO2 vessel [m2] that the insulation's conductance
        is computed on (the reference sizing of the mission, :func:`reference_areas`).
    """

    mission: Mission
    params: Parameters
    depth: float | None
    space: DesignSpace
    objective: str = "mass"
    limits: Limits = field(default_factory=Limits)
    loops: bool = True
    areas: tuple = (3.4, 3.5)


def reference_areas(m: Mission, rho_lox: float = 1140.0, rho_co2: float = 1150.0) -> tuple[float, float]:
    """Inside areas [m2] of the mission's LOX dewar (its M_lox0 with the sizing's 10 % ullage) and
    CO2 vessel (the CO2 of that LOX's combustion, ``Bf`` = 0.892 kg per kg O2, plus the design
    case's 0.05 m3 vapour space); densities of saturated LOX at 1.5 bar and liquid CO2 near -50 degC."""
    V_lox = m.M_lox0 / rho_lox * 1.10
    V_co2 = (m.M_co2_0 + 0.892 * m.M_lox0) / rho_co2 + 0.05
    return mm.inside_area(V_lox), mm.inside_area(V_co2)


def params_for(problem: Problem, v: dict) -> Parameters:
    """The plant's parameter set of the design values `v`."""
    p = problem.params
    ch: dict = {}
    for name, value in v.items():
        sec, key = name.split(".", 1)
        if hasattr(p, sec) and sec not in ("mission",):
            ch.setdefault(sec, {})[key] = value
    if "osh" in ch and "D_i" in ch["osh"]:
        ch["osh"]["D_o"] = ch["osh"]["D_i"] + 2.0 * OSH_WALL
    if "evaporator" in ch and "D_i" in ch["evaporator"]:
        ch["evaporator"]["D_o"] = ch["evaporator"]["D_i"] + 2.0 * COIL_WALL
    A_lox, A_co2 = problem.areas
    ch.setdefault("lox_vessel", {})["UA_leak"] = mm.insulation_UA(A_lox, v["insulation.t_lox"], True)
    ch.setdefault("co2_vessel", {})["UA_leak"] = mm.insulation_UA(A_co2, v["insulation.t_co2"], False)
    return p.replace(**ch)


def leg_point(model, P: float, f: float) -> dict:
    """The operating point of useful power `P` [W] (see the module docstring); raises if none."""
    from ..missions.operating import torque_for_power
    best, found = None, 0
    for n in model.p.engine_map.n:
        hit = torque_for_power(model, float(n), P, f)
        if hit is None:
            continue
        found += 1
        if best is None or hit[1]["m_fuel"] < best[1]["m_fuel"]:
            best = hit
        if found == 2:
            break
    if best is None:
        raise CryothermalError(f"useful power {P:g} W is out of the plant's reach at every tabulated speed")
    r = best[1]
    out = {k: float(r[k]) for k in LEG_KEYS}
    mo = model.p.motor
    out["I_c"] = float(r["C_mc"]) / mo.k_t + mo.I_0
    # the liquid the separator drains: the water formed less the vapour of its saturated gas
    out["m_H2O_liquid"] = out["m_H2O"] - out["m_H2O_dh"]
    return out, r


def _legs(problem: Problem, params: Parameters, v: dict) -> tuple[list, list, dict]:
    """Every running leg's point (a failure is a leg with its message), and the models by T_e."""
    from ..model import CryothermalModel
    cache, legs, models = {}, [], {}
    for leg in problem.mission.legs:
        if leg.P_useful <= 0.0:
            continue
        key = (round(leg.P_useful, 6), leg.T_e)
        if key not in cache:
            if leg.T_e not in models:
                models[leg.T_e] = CryothermalModel(params.replace(environment={"T_e": leg.T_e}))
            try:
                cache[key] = leg_point(models[leg.T_e], leg.P_useful, v["case.f"])
            except (CryothermalError, ArithmeticError, ValueError) as exc:
                # a design whose plant has no point here is infeasible, not an error of the run
                cache[key] = ({"error": f"leg '{leg.name}' ({leg.P_useful:g} W): {exc}"}, None)
        legs.append({"name": leg.name, "duration": leg.duration, "P_useful": leg.P_useful, "T_e": leg.T_e,
                     **cache[key][0]})
    points = {k: r for k, (_, r) in cache.items()}
    return legs, points, models


def _inventories(problem: Problem, params: Parameters, legs: list, fl) -> dict:
    """Fuel, LOX, CO2 and water of the mission [kg] from the legs' flows (idle legs boil LOX off)."""
    m = problem.mission
    fuel = sum(leg["m_fuel"] * leg["duration"] for leg in legs)
    lox = sum(leg["m_ox"] * leg["duration"] for leg in legs)
    lox += sum(boil_off_rate(params, leg.T_e, fl) * leg.duration for leg in m.legs if leg.P_useful <= 0.0)
    co2 = m.M_co2_0 + sum(leg["m_lcd"] * leg["duration"] for leg in legs)
    h2o = sum(leg["m_H2O"] * leg["duration"] for leg in legs)
    return {"M_fuel_used": fuel, "M_lox_used": lox, "M_co2": co2, "M_H2O": h2o}


def _rated_power(params: Parameters) -> float:
    from ..plant import engine
    em = params.engine_map
    return max(engine.C_max(em, float(n)) * float(n) * np.pi / 30.0 for n in em.n)


def _size(problem: Problem, params: Parameters, v: dict, legs: list, inv: dict, fl) -> dict:
    """Loads, vessels, masses, volume and specific energy of the design."""
    m, sp = problem.mission, params.setpoints
    ml, mf = v.get("margins.lox"), v.get("margins.fuel")
    M_lox0 = m.M_lox0 if ml is None else (1.0 + ml) * inv["M_lox_used"]
    M_fuel0 = m.M_fuel0 if mf is None else (1.0 + mf) * inv["M_fuel_used"]
    rho_lox = float(fl.saturation_p("O2", sp.p_so + 0.5 * params.controllers.dp_so_band, "liquid").rho)
    rho_co2_end = float(fl.saturation_T("CO2", legs[-1]["T_sc"], "liquid").rho)
    rho_co2_warm = float(fl.saturation_T("CO2", max(leg["T_sc"] for leg in legs), "liquid").rho)
    p_sc_max = max(leg["p_sc"] for leg in legs)
    rating = v.get("vessels.p_sc_rating") or P_MARGIN * p_sc_max
    V_liq = inv["M_co2"] / rho_co2_end
    V_g = params.co2_vessel.V_g + (v.get("margins.co2_ullage") or 0.0) * V_liq
    needs = Needs(E_useful=m.E_useful, M_fuel0=M_fuel0, M_lox0=M_lox0, M_co2=inv["M_co2"], M_H2O=inv["M_H2O"],
                  rho_fuel=753.15 - 0.7438 * (max(leg.T_e for leg in m.legs) - 288.15), rho_lox=rho_lox,
                  rho_co2=rho_co2_end, p_so_max=sp.p_so + 0.5 * params.controllers.dp_so_band,
                  p_sc_max=rating / P_MARGIN, V_g=V_g, P_rated=_rated_power(params),
                  P_comp_max=max(leg["P_comp"] for leg in legs))
    gaps = (v["insulation.t_lox"], v["insulation.t_co2"])
    s = size_system(needs, v["vessels.material"], problem.depth, gaps)
    masses = dict(s["masses"])
    masses["compressor and motor"] *= params.compressor.V_sw / problem.params.compressor.V_sw
    masses["exchangers and separator"] += mm.exchanger_delta(params, problem.params)
    ves = {x.name: x for x in s["vessels"]}
    for name, t in (("LOX dewar", gaps[0]), ("CO2 vessel", gaps[1])):
        masses[f"insulation, {name}"] = mm.insulation_mass(mm.inside_area(ves[f"{name} (inner)"].V), t)
    M = sum(masses.values())
    V_out = sum(x.V_out for x in s["vessels"] if "inner" not in x.name)
    if problem.depth is None:  # the machinery inside the hull at the sizing's packing density
        V_out += sum(masses[k] for k in ("engine", "generator", "compressor and motor",
                                         "exchangers and separator", "electronics")) / PACKING
    return {"M_lox0": M_lox0, "M_fuel0": M_fuel0, "p_sc_design": rating, "V_co2": ves["CO2 vessel (inner)"].V,
            "V_co2_needed": params.co2_vessel.V_g + inv["M_co2"] / rho_co2_warm, "masses": masses,
            "M_system": M, "V_system": V_out, "e_system": m.E_useful / 3600.0 / M,
            "vessels": [{"vessel": x.name, "V": x.V, "R": x.R, "t_cyl": x.t_cyl, "t_head": x.t_head,
                         "mass": x.mass, "V_out": x.V_out, "governs": x.governs} for x in s["vessels"]]}


def _loops(problem: Problem, legs: list, points: dict, models: dict) -> dict:
    """Least gain and phase margins of the five loops over the mission's operating points (each
    distinct running leg's point, linearised once), with the leg and the loop of the least."""
    from ..analysis.loops import GM_TARGET_DB, loops
    cap = 60.0  # a margin above 60 dB or 180 deg is as good as infinite here
    found, seen = [], set()
    for leg in legs:
        key = (round(leg["P_useful"], 6), leg["T_e"])
        if key in seen or points.get(key) is None:
            continue
        seen.add(key)
        ls = loops(models[leg["T_e"]], points[key])
        gm = min(min(lp.gm_db, -lp.gm_low_db if lp.gm_low > 0 else cap) for lp in ls.loops)
        pm = min(lp.pm for lp in ls.loops)
        worst = min(ls.loops, key=lambda lp: (min(lp.gm_db, cap) - GM_TARGET_DB, lp.pm))
        found.append({"gm_db": min(gm, cap), "pm_deg": min(pm, 180.0), "leg": leg["name"],
                      "worst_loop": worst.name})
    least = min(found, key=lambda r: (r["gm_db"] - GM_TARGET_DB, r["pm_deg"]))
    return {**least, "gm_db": min(r["gm_db"] for r in found),
            "pm_deg": min(r["pm_deg"] for r in found), "points": len(found)}


def evaluate(problem: Problem, v: dict) -> dict:
    """Evaluate the design values `v` (every variable by name) on the problem's mission.

    Returns
    -------
    dict
        Plain data: ``values``, ``legs`` (each running leg's point), the inventories
        [kg], loads [kg], ``masses`` {item: kg}, ``M_system`` [kg], ``V_system`` [m3],
        ``e_system`` [Wh/kg], ``margins`` {constraint: margin}, ``violation`` (scaled sum,
        0 if feasible), ``feasible``, ``message``.
    """
    params = params_for(problem, v)
    legs, points, models = _legs(problem, params, v)
    failed = [leg["error"] for leg in legs if "error" in leg]
    ev: dict = {"values": dict(v), "n_failed": len(failed)}
    if failed:
        ev.update(legs=[], margins={"operating_points": -float(len(failed))}, violation=1e3 * len(failed),
                  feasible=False, message="; ".join(dict.fromkeys(failed)), M_system=math.inf,
                  V_system=math.inf, e_system=0.0)
        return ev
    fl = next(iter(models.values())).fl
    ev["legs"] = legs
    inv = _inventories(problem, params, legs, fl)
    ev.update(inv)
    ev.update(_size(problem, params, v, legs, inv, fl))
    ev.update(n_c_max=params.compressor.n_c_max, V_max=params.motor.V_max)
    pre = margins(ev, problem.limits)
    if problem.loops and all(not x < 0.0 for x in pre.values() if not math.isnan(x)):
        try:
            ev["loops"] = _loops(problem, legs, points, models)
        except (CryothermalError, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
            ev["loops"] = {"gm_db": -math.inf, "pm_deg": -math.inf, "error": str(exc)}
    ev["margins"] = margins(ev, problem.limits)
    ev["violation"] = scaled_violation(ev["margins"])
    ev["feasible"] = ev["violation"] == 0.0
    from .constraints import describe
    ev["message"] = describe(ev["margins"])
    return ev


def objective_value(problem: Problem, ev: dict) -> float:
    """The objective of an evaluation: system mass [kg] or volume [m3]."""
    return float(ev["M_system"] if problem.objective == "mass" else ev["V_system"])


def values_of(space: DesignSpace, z) -> dict:
    """Every design value for the optimiser's vector `z`."""
    return space.values(z)
