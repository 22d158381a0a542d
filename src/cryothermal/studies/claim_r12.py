"""R12, the system's mass: the paper's energy per mass of the whole system, judged from a
mission's sizing (:mod:`cryothermal.missions.system`) with the machinery it leaves out booked
(:data:`R12_BOOKED`).  The stationary claims R1-R11 are in :mod:`.claim_checks`.
"""

from __future__ import annotations

from collections.abc import Iterable

from .claims import Claim, _claim, limit

#: machinery the mission's sizing (missions.system.EQUIPMENT) does not book, each as
#: (mass [kg], basis, source or reasoning).  The heat the plant rejects to the sea at rated power is
#: about 30 kW (the engine's coolant, x_cool ~ 0.4 of ~37 kW of fuel heat, plus the exhaust spray
#: cooler's ~10 kW and the compressor's post- and intercoolers).
R12_BOOKED = {
    "sea-water coolers": (30.0, "1 kg per kW of ~30 kW rejected to the sea",
                          "titanium plate or tube coolers with their frames for a 5-10 K approach; "
                          "assumed 1 kg/kW (U ~ 2 kW/(m2 K), ~2 m2 of surface at ~15 kg/m2 with frame)"),
    "pumps": (12.0, "sea-water and fresh-water (spray) pumps, ~0.3 kW each",
              "small magnetically coupled centrifugal pumps with motors, 5-7 kg each (assumed)"),
    "start battery": (7.0, "12 V, 20 Ah (240 Wh)",
                      "sealed lead-acid blocks store 30-40 Wh/kg (makers' data sheets, e.g. 12 V 40 Ah "
                      "in 16 kg, 35 Wh/kg), so 240 Wh weigh about 7 kg; it starts the engine and "
                      "carries the controls until the generator runs"),
    "controls and valves": (10.0, "OCV, VI, VLOX, O2 analyser, P and T transducers, wiring",
                            "assumed ~1-2 kg per valve or instrument and 3 kg of wiring"),
    "frames and structure": (0.15, "of the machinery and vessel mass",
                             "skids, brackets and vessel supports, 10-20 % of what they carry; "
                             "assumed 15 %"),
}


def claim_R12(needs, p_sc_rating: float | None = None, materials: Iterable[str] | None = None) -> Claim:
    """R12 judged from a mission's needs, with the machinery the sizing leaves out booked.

    Parameters
    ----------
    needs : missions.system.Needs
        What the mission asks of the vessels and machinery.
    p_sc_rating : float, optional
        Pressure [Pa] the CO2 vessel is rated for: at least the mission's highest p_sc, the
        paper's 32 bar (R2) and this value (e.g. the map's highest p_sc).
    materials : iterable of str, optional
        Vessel materials (missions.sizing.MATERIALS by default).

    Both of the paper's figures are judged with the same reading of "about" as the stationary
    claims (:data:`claims.ABOUT_BAND`, no band of its own): holds if one material reproduces both,
    partly if some figure is reproduced, not reproduced otherwise.
    """
    import dataclasses

    from ..missions.claim import E_ATMOSPHERE, E_DEPTH, STATEMENT
    from ..missions.sizing import MATERIALS
    from ..missions.system import size_system
    from .claims import ABOUT_BAND

    p_rate = max(float(needs.p_sc_max), limit("R2", "p_sc")[1] * 1e5,
                 float(p_sc_rating) if p_sc_rating is not None else 0.0)
    rated = dataclasses.replace(needs, p_sc_max=p_rate)
    mats = list(MATERIALS) if materials is None else list(materials)
    fixed = sum(v[0] for k, v in R12_BOOKED.items() if k != "frames and structure")
    frame = R12_BOOKED["frames and structure"][0]
    E_Wh = needs.E_useful / 3600.0
    e = {}
    for m in mats:
        for rating, depth in (("atmosphere", None), ("6000 m", 6000.0)):
            s = size_system(rated, m, depth)
            carried = s["M_system"] - needs.reactants + fixed
            e[m, rating] = E_Wh / (s["M_system"] + fixed + frame * carried)
    close = {k: abs(v - (E_ATMOSPHERE if k[1] == "atmosphere" else E_DEPTH))
             <= ABOUT_BAND * (E_ATMOSPHERE if k[1] == "atmosphere" else E_DEPTH) for k, v in e.items()}
    both = [m for m in mats if close[m, "atmosphere"] and close[m, "6000 m"]]
    parts = [(f"{E_ATMOSPHERE:g} Wh/kg with atmosphere-rated equipment (within {ABOUT_BAND:.1%}): "
              + ", ".join(f"{m} {e[m, 'atmosphere']:.0f}" for m in mats),
              any(close[m, "atmosphere"] for m in mats)),
             (f"{E_DEPTH:g} Wh/kg rated for 6000 m (within {ABOUT_BAND:.1%}): "
              + ", ".join(f"{m} {e[m, '6000 m']:.0f}" for m in mats),
              any(close[m, "6000 m"] for m in mats)),
             ("both figures with one material" + (f" ({', '.join(both)})" if both else ""), bool(both))]
    value = "; ".join(f"{r}: " + ", ".join(f"{m} {e[m, r]:.0f}" for m in mats) + " Wh/kg"
                      for r in ("atmosphere", "6000 m"))
    booked = "; ".join(f"{k} {v[0]:g}{' of the mass carried' if k == 'frames and structure' else ' kg'} "
                       f"({v[1]}: {v[2]})" for k, v in R12_BOOKED.items())
    given = f", the map's {p_sc_rating / 1e5:.3g} bar" if p_sc_rating is not None else ""
    notes = [f"the CO2 vessel rated for {p_rate / 1e5:.3g} bar (the highest of the mission's "
             f"{needs.p_sc_max / 1e5:.3g} bar, the paper's {limit('R2', 'p_sc')[1]:g} bar{given}), "
             f"not only the mission's",
             f"booked beside the sizing's machinery: {booked}",
             f"the band is the stationary claims' reading of 'about' (R10: {ABOUT_BAND:.1%}), fixed before "
             f"this sizing; the paper gives no breakdown of its masses, so the verdict rests on assumed "
             f"machinery coefficients"]
    out = _claim("R1", value, parts, notes)  # the text of the parts, then R12's own fields
    return Claim("R12", STATEMENT, value, out.verdict, out.note, "emergent",
                 "machinery masses from scaling laws with assumed coefficients (missions.system.EQUIPMENT "
                 "and R12_BOOKED); vessel walls from the cited code formulas", out.score)
