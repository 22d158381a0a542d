"""A mission's results: sizing for every material and rating, figures, HTML report, CSV tables.

:func:`evaluate` sizes the energy system of a :class:`~.run.MissionResult`
for each vessel material, rated for the atmosphere and for the mission's
depth rating, the specific energy against the rating 0-6000 m and R12.
:func:`write_mission` writes into a folder:

=======================  ===============================================
``report.html``          self-contained report (figures embedded)
``timeseries.csv``       the run's time series (SI; units in ``units.csv``)
``inventories.csv``      inventories and energies against time
``masses.csv``           mass breakdown, per material and rating
``vessels.csv``          every vessel: volume, radius, walls, mass
``specific_energy.csv``  specific energy against the depth rating
``comparison.csv``       this system against R12 and the alternatives
``claim_R12.csv``        R12 judged
``units.csv``            every column: SI unit, display unit, meaning
``summary.json``         the run's and the sizing's figures
``figures/*.png``
=======================  ===============================================
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..io import atomic_write_bytes, atomic_write_text
from ..properties.fluids import default_fluids
from .claim import ALTERNATIVES, E_ATMOSPHERE, E_DEPTH, ClaimRecord
from .sizing import MATERIALS
from .system import Needs, depth_curve, size_system

#: columns of the mission's tables that are not model symbols: (unit, meaning)
COLUMNS = {
    "M_fuel_burnt": ("kg", "fuel burnt since the start"), "M_fuel_left": ("kg", "fuel left in the tank"),
    "M_ox_evap": ("kg", "liquid O2 evaporated since the start"), "M_lox_left": ("kg", "liquid O2 left"),
    "M_co2_stored": ("kg", "liquid CO2 in the vessel (heel included)"),
    "M_lox_vented": ("kg", "liquid O2 boiled off and vented while the plant was stopped"),
    "P_comp": ("W", "compressor electric power"),
    "M_lox_leak": ("kg", "liquid O2 evaporated by the LOX vessel's heat leak (part of M_ox_evap)"),
    "M_H2O": ("kg", "water drained and stored"), "E_engine": ("J", "engine shaft work"),
    "E_comp": ("J", "compressor electric energy"), "E_useful": ("J", "useful electric energy delivered"),
    "P_demand": ("W", "useful power the profile asks for"), "P_useful": ("W", "useful power delivered"),
    "material": ("", "vessel material"), "rating": ("", "atmosphere or depth rating"),
    "item": ("", "component"), "mass": ("kg", "mass"), "vessel": ("", "vessel"),
    "V": ("m3", "inside volume"), "R": ("m", "inside radius"), "t_cyl": ("m", "cylinder wall"),
    "t_head": ("m", "head wall"), "V_out": ("m3", "outside volume"), "governs": ("", "what set the wall"),
    "depth_rating": ("m", "depth the vessels are rated for"), "M_system": ("kg", "energy system mass"),
    "e_system": ("Wh/kg", "useful energy per kg of the energy system"),
    "e_reactants": ("Wh/kg", "useful energy per kg of reactants loaded"),
    "buoyancy": ("kg", "displaced sea water less the mass (positive floats)"),
    "system": ("", "energy system"), "e_low": ("Wh/kg", "specific energy, low end"),
    "e_high": ("Wh/kg", "specific energy, high end"), "source": ("", "source"),
    "id": ("", "claim"), "statement": ("", "the paper's words"), "value": ("", "model value"),
    "verdict": ("", "holds, partly, not reproduced or not evaluable"), "kind": ("", "emergent, calibrated "
                                                                                  "or identity"),
    "note": ("", "what drives the result"),
}
DEPTHS = np.arange(0.0, 6001.0, 500.0)


def rho_fuel(T: float) -> float:
    """Density of liquid n-dodecane at 1 atm [kg/m3], the fuel surrogate ([fuel] x_C = 12).

    A line through CoolProp's n-dodecane equation of state (Lemmon and Huber 2004) at 1 atm:
    753.15 kg/m3 at 288.15 K, -0.7438 kg/(m3 K); within 0.02 % of it from 273 to 313 K (the
    range of sea temperatures); it spares importing CoolProp, which the tabulated property
    path does not load.
    """
    return 753.15 - 0.7438 * (T - 288.15)


def needs_of(res) -> Needs:
    """What the mission's run asks of the vessels (densities from CoolProp)."""
    d, p = res.data, res.params
    fl = res.fluids or default_fluids()
    f = res.final
    rho_lox = fl.saturation_p("O2", float(d["p_so"].max()), "liquid").rho
    rho_co2 = fl.saturation_T("CO2", float(d["T_sc"].iloc[-1]), "liquid").rho
    T_e = max(leg.T_e for leg in res.mission.legs)
    em = p.engine_map
    from ..plant import engine
    P_rated = max(engine.C_max(em, float(n)) * float(n) * np.pi / 30.0 for n in em.n)
    return Needs(E_useful=float(f["E_useful"]), M_fuel0=res.mission.M_fuel0, M_lox0=res.mission.M_lox0,
                 M_co2=float(f["M_co2_stored"]), M_H2O=float(f["M_H2O"]), rho_fuel=rho_fuel(T_e),
                 rho_lox=float(rho_lox), rho_co2=float(rho_co2), p_so_max=float(d["p_so"].max()),
                 p_sc_max=float(d["p_sc"].max()), V_g=p.co2_vessel.V_g, P_rated=P_rated,
                 P_comp_max=float(d["P_comp"].max()))


def evaluate(res) -> dict:
    """Sizing for every material at both ratings, the depth curve and R12."""
    needs = needs_of(res)
    rating = res.mission.depth_rating
    systems = {m: {"atmosphere": size_system(needs, m, None), "depth": size_system(needs, m, rating)}
               for m in MATERIALS}
    curve = {m: depth_curve(needs, m, DEPTHS) for m in MATERIALS}
    if rating == 6000.0:
        r12_systems = systems
    else:
        r12_systems = {m: {"atmosphere": systems[m]["atmosphere"], "depth": size_system(needs, m, 6000.0)}
                       for m in MATERIALS}
    return {"needs": needs, "systems": systems, "curve": curve, "claim": r12_claim(needs, r12_systems)}


def r12_claim(needs: Needs, systems: dict) -> ClaimRecord:
    """R12 of a mission, judged as the stationary report judges it
    (:func:`cryothermal.studies.claim_r12.claim_R12`: the paper's reading of "about", the
    machinery the sizing leaves out booked, the CO2 vessel rated for at least 32 bar) for the
    materials of `systems`."""
    from ..studies.claim_checks import claim_R12
    c = claim_R12(needs, materials=list(systems))
    return ClaimRecord("R12", c.statement, c.value, c.verdict, c.kind or "emergent", c.note)


def tables(res, ev: dict) -> dict[str, pd.DataFrame]:
    """The CSV tables (SI)."""
    masses, vessels = [], []
    for m, by in ev["systems"].items():
        for s in by.values():
            for item, v in s["masses"].items():
                masses.append({"material": m, "rating": s["rating"], "item": item, "mass": v})
            masses.append({"material": m, "rating": s["rating"], "item": "total", "mass": s["M_system"]})
            for v in s["vessels"]:
                vessels.append({"material": m, "rating": s["rating"], "vessel": v.name, "V": v.V, "R": v.R,
                                "t_cyl": v.t_cyl, "t_head": v.t_head, "mass": v.mass, "V_out": v.V_out,
                                "governs": v.governs})
    curve = [{"material": m, **row} for m, rows in ev["curve"].items() for row in rows]
    comp = [{"system": f"cryothermal, {s['rating']}, {m} vessels", "e_low": s["e_system"],
             "e_high": s["e_system"], "source": "this model"}
            for m, by in ev["systems"].items() for s in by.values()]
    comp += [{"system": "paper R12, atmosphere", "e_low": E_ATMOSPHERE, "e_high": E_ATMOSPHERE,
              "source": "paper, introduction"},
             {"system": "paper R12, 6000 m", "e_low": E_DEPTH, "e_high": E_DEPTH,
              "source": "paper, introduction"}]
    comp += [{"system": a[0], "e_low": a[1], "e_high": a[2], "source": a[4]} for a in ALTERNATIVES]
    c = ev["claim"]
    claim = pd.DataFrame([{"id": c.id, "statement": c.statement, "value": c.value, "verdict": c.verdict,
                           "kind": c.kind, "note": c.note}])
    return {"inventories": res.inventories.reset_index(), "masses": pd.DataFrame(masses),
            "vessels": pd.DataFrame(vessels), "specific_energy": pd.DataFrame(curve),
            "comparison": pd.DataFrame(comp), "claim_R12": claim}


def summary(res, ev: dict) -> dict:
    """The run's and the sizing's figures as plain data."""
    out = res.summary()
    out["sizing"] = {m: {k: {"M_system": s["M_system"], "e_system": s["e_system"],
                             "e_reactants": s["e_reactants"], "buoyancy": s["buoyancy"]}
                         for k, s in by.items()} for m, by in ev["systems"].items()}
    c = ev["claim"]
    out["R12"] = {"verdict": c.verdict, "value": c.value, "note": c.note}
    return _no_nan(out)


def _no_nan(v):
    """NaN (a quantity that does not apply, e.g. buoyancy inside a hull) as null in JSON."""
    if isinstance(v, dict):
        return {k: _no_nan(x) for k, x in v.items()}
    if isinstance(v, float) and v != v:
        return None
    return v


def write_mission(res, out_dir: str | Path, ev: dict | None = None, table_format: str = "csv") -> list[Path]:
    """Write the report, tables and figures of a mission run (see the module docstring).

    `ev` is :func:`evaluate`'s result, computed here if not given.  The tables are written in
    `table_format` (``csv``, ``parquet`` or ``netcdf``: :mod:`cryothermal.table_formats`), their
    units in ``units.csv`` in every format.
    """
    from ..simulation.result import EXTRA_COLUMNS
    from ..studies.tables import write_units
    from ..table_formats import check_format, write_table
    from .figures import render, report_html
    table_format = check_format(table_format, "table_format")
    out = Path(out_dir)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    ev = ev or evaluate(res)
    extra = {**EXTRA_COLUMNS, **COLUMNS}
    files = []
    ts = res.data.reset_index()
    files.append(write_table(ts, out / "timeseries.csv", table_format, extra=extra))
    tabs = tables(res, ev)
    for name, df in tabs.items():
        files.append(write_table(df, out / f"{name}.csv", table_format, extra=extra))
    cols = list(ts.columns) + [c for df in tabs.values() for c in df.columns]
    files.append(write_units(cols, out / "units.csv", extra=extra))
    figs = render(res, ev)
    for f in figs:
        files.append(atomic_write_bytes(out / "figures" / f"{f.key}.png", f.png))
    files.append(atomic_write_text(out / "summary.json", json.dumps(summary(res, ev), indent=2, default=str,
                                                                        allow_nan=False)))
    files.append(atomic_write_text(out / "report.html", report_html(res, ev, tabs, figs)))
    return files
