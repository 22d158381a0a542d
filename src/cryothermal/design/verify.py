"""Verification of a design: its mission re-flown in time and the sensitivity of its mass.

:func:`verify` writes the design's parameter set (the file every command reads with
``--params``) and runs its mission with :func:`cryothermal.missions.run.run_mission`
(the full time-domain plant, with the design's loads), then sets the quasi-static
figures beside the dynamic ones.  :func:`sensitivity` differentiates the optimum's
mass by finite differences, one variable at a time.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from .evaluate import Problem, params_for


def write_params(problem: Problem, ev: dict, path: str | Path) -> Path:
    """The design's parameter set as a TOML file (loadable by every ``--params``)."""
    p = params_for(problem, ev["values"])
    notes = {}
    for name, value in ev["values"].items():
        sec, key = name.split(".", 1)
        if hasattr(p, sec):
            notes[(sec, key)] = f"cryothermal design: optimum of '{problem.mission.name}' ({value!r})"
    for sec, var in (("lox_vessel", "insulation.t_lox"), ("co2_vessel", "insulation.t_co2")):
        notes[(sec, "UA_leak")] = (f"cryothermal design: {ev['values'][var] * 1e3:.1f} mm of MLI "
                                   f"(design.mass_models)")
    p = replace(p, notes={**p.notes, **notes})
    return p.to_toml(path)


def verify(problem: Problem, ev: dict, mission_path: str | Path, progress=None) -> dict:
    """Run the design's mission file (:func:`write_mission_file`) in time and compare with the
    quasi-static figures.

    Returns
    -------
    dict
        ``rows``: ``quantity, unit, quasi_static, dynamic, difference, relative``;
        ``status``, ``reason`` and ``wall_time`` [s] of the run.
    """
    from ..missions.run import run_mission
    bar = {"always": True, "never": False, "auto": None}.get(progress, progress)
    res = run_mission(mission_path, progress=bar)
    f, d = res.final, res.data
    dyn = {"E_useful": float(f["E_useful"]), "M_fuel_used": float(f["M_fuel_burnt"]),
           "M_lox_used": float(f["M_ox_evap"] + f["M_lox_vented"]), "M_co2": float(f["M_co2_stored"]),
           "M_H2O": float(f["M_H2O"]), "p_sc_max": float(d["p_sc"].max()), "T_sc_min": float(d["T_sc"].min()),
           "P_comp_max": float(d["P_comp"].max())}
    qs = {"E_useful": problem.mission.E_useful, "M_fuel_used": ev["M_fuel_used"],
          "M_lox_used": ev["M_lox_used"],
          "M_co2": ev["M_co2"], "M_H2O": ev["M_H2O"], "p_sc_max": max(leg["p_sc"] for leg in ev["legs"]),
          "T_sc_min": min(leg["T_sc"] for leg in ev["legs"]),
          "P_comp_max": max(leg["P_comp"] for leg in ev["legs"])}
    units = {"E_useful": "J", "M_fuel_used": "kg", "M_lox_used": "kg", "M_co2": "kg", "M_H2O": "kg",
             "p_sc_max": "Pa", "T_sc_min": "K", "P_comp_max": "W"}
    rows = [{"quantity": k, "unit": units[k], "quasi_static": qs[k], "dynamic": dyn[k],
             "difference": dyn[k] - qs[k], "relative": (dyn[k] - qs[k]) / qs[k] if qs[k] else np.nan}
            for k in qs]
    events: dict = {}
    for sim in res.sims:
        for e in sim.trajectory.events:
            events[e.kind] = events.get(e.kind, 0) + 1
    return {"rows": rows, "status": res.status, "reason": res.reason, "wall_time": res.wall_time,
            "fuel_left": float(f["M_fuel_left"]), "lox_left": float(f["M_lox_left"]), "events": events}


def _steps(v, z: float) -> list[float]:
    """Perturbed values of one variable: +-2 % of its range (one side at a bound), +-1 for an int."""
    if v.kind == "choice":
        return [float(i) for i in range(int(v.lo), int(v.hi) + 1) if i != int(round(z))]
    h = max(1.0, round(0.02 * (v.hi - v.lo))) if v.kind == "int" else 0.02 * (v.hi - v.lo)
    return [x for x in (z - h, z + h) if v.lo <= x <= v.hi]


def sensitivity(evaluator, z_best: np.ndarray, ev_best: dict) -> list[dict]:
    """Mass of the optimum against each free variable, by finite differences.

    A step of a plant variable moves p_sc, T_sc and the reactants used, so the sizing-only
    variables (:data:`.optimise.SLACK`) are set again at their least feasible values for the
    stepped design (:func:`.optimise.tightened`): the change is that of a design re-sized for
    the step.  A step of a sizing-only variable itself is taken as it is.

    Returns one row per perturbation: ``variable, unit, value, perturbed, dM`` [kg],
    ``dM_dx`` [kg per unit] (real and int variables), ``feasible`` and what it violates.
    """
    from .optimise import SLACK, tightened
    sp = evaluator.problem.space
    plan = []
    for j, v in enumerate(sp.free):
        for x in _steps(v, float(z_best[j])):
            z = np.array(z_best, float)
            z[j] = x
            plan.append((j, v, z))
    evs = evaluator.batch(np.array([z for _, _, z in plan])) if plan else []
    again = [k for k, (_, v, _) in enumerate(plan) if v.name not in SLACK and evs[k].get("legs")]
    if again:
        for (j, v, z), k in zip([plan[k] for k in again], again):
            plan[k] = (j, v, tightened(evaluator.problem, evs[k], z))
        for k, ev in zip(again, evaluator.batch(np.array([plan[k][2] for k in again]))):
            evs[k] = ev
    M0 = ev_best["M_system"]
    rows = []
    for (j, v, z), ev in zip(plan, evs):
        dx = z[j] - z_best[j]
        dM = ev["M_system"] - M0
        rows.append({"variable": v.name, "unit": v.unit, "value": v.decode(z_best[j]),
                     "perturbed": v.decode(z[j]),
                     "dM": dM, "dM_dx": dM / dx if v.kind != "choice" else np.nan,
                     "feasible": bool(ev.get("feasible")), "violates": "" if ev.get("feasible")
                     else ev.get("message", "")})
    return rows


def write_mission_file(problem: Problem, ev: dict, params_path: str | Path, path: str | Path) -> Path:
    """The mission with the design's loads and rating, naming the design's parameter file."""
    from ..io import atomic_write_text
    m = problem.mission
    q = json.dumps
    lines = ["# written by cryothermal design: the mission with the best design's loads", "[mission]",
             f"name = {q(m.name + ' (designed)')}", f"description = {q(m.description)}",
             f"parameters = {q(Path(params_path).name)}", f"ramp = {m.ramp!r}", ""]
    for leg in m.legs:
        lines += ["[[legs]]", f"name = {q(leg.name)}", f"duration = {leg.duration!r}",
                  f"P_useful = {leg.P_useful!r}", f"depth = {leg.depth!r}", f"T_e = {leg.T_e!r}", ""]
    rating = max(leg.depth for leg in m.legs) if problem.depth is None else problem.depth
    lines += ["[inventories]", f"M_lox0 = {float(ev['M_lox0'])!r}", f"M_fuel0 = {float(ev['M_fuel0'])!r}",
              f"M_co2_0 = {m.M_co2_0!r}", "", "[vessels]", f"depth_rating = {float(rating)!r}",
              f"material = {q(ev['values']['vessels.material'])}", ""]
    s = m.solver
    if s.time_steps is None:  # an adaptive method (fixed steps: the solver's defaults)
        lines += ["[solver]", f"method = {q(s.method)}", f"rtol = {s.rtol!r}", f"max_step = {s.max_step!r}"]
        if s.output_interval is not None:
            lines.append(f"output_interval = {s.output_interval!r}")
    return atomic_write_text(Path(path), "\n".join(lines) + "\n")
