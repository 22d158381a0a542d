"""The paper's claims R1-R11 (SPEC section 5) judged from computed study tables.

Each claim is judged against the paper's own words: the numbers are the
:data:`LIMITS` below, each written next to the sentence of the paper it comes
from, fixed before looking at what the model gives and never moved to make a
claim hold.  Every model value is computed from the tables of the f sweep and
the operating map (:mod:`cryothermal.studies.sweeps`); only solved rows
(``status == "ok"``) count, and every point a claim speaks of counts: the map
spans the paper's whole torque-speed diagram, the points below the mission's
minimum continuous power included.

A claim is made of parts (e.g. R3: CLF falls with torque; below 10 % in the
upper half; below 8 % at full load; at most 13 % everywhere; the highest
values at P_comp < 0.4 kW).  Its verdict (:func:`claim_tools.verdict`):

* **holds**: every part holds;
* **not reproduced**: no part holds (the note gives the model's value and,
  as far as it is known, the physical reason);
* **partly**: some parts hold, the note says which;
* **not evaluable**: the tables cannot decide it (no solved point, a grid
  without the points it needs, the variant not computed).  This is not a
  failure and is never shown as one.

Each claim also has a kind (:data:`KINDS`): **emergent**, **calibrated** (the
parameter set for it is named; :mod:`cryothermal.studies.calibration` lists
them with their values and plausible ranges) or **identity** (true by
construction).

How a referee reads the paper's numbers (rules fixed from its wording before
any model value was compared with them):

* **Ranges** ("between 13 and 32 bar", "about 3.2 to 3.7 times"): each end
  stands for every value that rounds to it, half a unit of its last written
  digit (:func:`claim_tools.half_unit`: 0.5 bar, 0.05).  The part *holds* when
  the model's range spans the paper's within that rounding, is *partly*
  reproduced when the model's range overlaps it without spanning it (the
  model's span is printed), and *not reproduced* when no model value lies in
  it (:func:`claim_tools.range_part`).  "Depending on engine working
  conditions" and "changes with CO2 temperature and engine load" say that the
  map covers the range, so a model range inside but narrower is not the claim.
* **About / ca.** of a single value: the tolerance written next to each limit
  (R1 5 K, R10 30 K and 1 K); a figure with no tolerance of its own (R12's
  specific energies) takes R10's relative band, 30 K of 450, the one "about"
  the paper attaches to a magnitude (:data:`ABOUT_BAND`).
* **Ambiguous words** (R4's "condensation start temperature"): the claim is
  split into its readings; each is judged, or is *not evaluable
  (definition)* with the reason, and the note names every reading.
* **Identities** (R11): judged as the paper writes them and in the
  generalised form the model's physics needs, both shown.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass, field

import pandas as pd

from ..properties import default_fluids
from .claim_tools import (
    HOLDS,
    NOT_EVALUABLE,
    failures,
    minimum,
    part_groups,
    shorten,
    verdict,
)

T0 = 273.15
#: CO2 triple point temperature [K], from the property layer (Span-Wagner equation of state)
T_TRIPLE_CO2 = default_fluids().T_triple["CO2"]


# ----------------------------------------------------------------------------- the paper's limits
@dataclass(frozen=True)
class Limit:
    """One number of a claim and where it comes from."""

    claim: str
    name: str
    value: float | tuple[float, float]
    unit: str
    sentence: str
    reading: str = ""


_R1_SENTENCE = ("On the other side CO2 starts condensating and completes the process (at ca -45 °C) "
                "within the low temperature condenser and storage tank; conclusions: CO2 condensates "
                "at temperatures around -45 °C")
_R3_HIGH = ("The highest values (max 13 %) can be tolerated as they are associated to low absolute "
            "power losses (less than 0.4 kW)")
_R4_SENTENCE = ("The minimum of condensation start temperature and corresponding total pressure, for "
                "f = 1.5 and 1.3 respectively can be seen")

LIMITS: tuple[Limit, ...] = (
    Limit("R1", "T_sc", -45.0, "degC", _R1_SENTENCE,
          "T_sc of every map point; 'ca' / 'around' read as within 5 K of -45 degC"),
    Limit("R1", "T_sc_tol", 5.0, "K", _R1_SENTENCE,
          "the paper rounds this temperature to 5 K; a value 5 K away would have been written "
          "-40 or -50"),
    Limit("R2", "p_sc", (13.0, 32.0), "bar",
          "the total pressure of the gas mixture is between 13 and 32 bar, depending on engine "
          "working conditions",
          "a range claim: the lowest and highest p_sc of the map round to 13 and 32 bar (whole bar, "
          "+-0.5); 'depending on engine working conditions' says the map spans that range, so a "
          "narrower range inside it is reproduced only in part"),
    Limit("R3", "CLF_upper", 0.10, "-",
          "below 10 % at medium to high torques",
          "medium to high torques: C_r >= C_max(n)/2, at every speed"),
    Limit("R3", "upper_fraction", 0.5, "-", "below 10 % at medium to high torques",
          "'medium to high' is the upper half of the torque range at each speed"),
    Limit("R3", "CLF_full", 0.08, "-",
          "The power lost due to excess gas compression is less than 10 % of the engine power for "
          "high torques, falling below 8 % at maximum torque conditions",
          "at C_r = C_max(n), every speed"),
    Limit("R3", "CLF_max", 0.13, "-", _R3_HIGH,
          "the largest CLF of the whole map (the paper's simulations span the whole torque-rpm "
          "diagram) is at most 13 %"),
    Limit("R3", "P_comp_high", 400.0, "W", _R3_HIGH,
          "the highest values, those at or above the 10 % the rest of the map stays below, come "
          "with P_comp < 0.4 kW"),
    Limit("R4", "f_p_sc", 1.3, "-", _R4_SENTENCE,
          "the p_sc minimum of both f sweeps (min and max power) within 0.1 of f = 1.3"),
    Limit("R4", "f_T_start", 1.5, "-", _R4_SENTENCE,
          "the minimum of the condensation start temperature of both sweeps within 0.1 of f = 1.5; "
          "the words have three readings (claim_checks.R4_READINGS), each judged or not evaluable"),
    Limit("R4", "f_tol", 0.1, "-", _R4_SENTENCE,
          "a minimum of a flat curve read off a figure drawn at steps of f of about 0.1"),
    Limit("R4", "f_P_comp", (1.1, 1.15), "-",
          "Accordingly the compressor power features a minimum for f = 1.1 ÷ 1.15",
          "the P_comp minimum of both sweeps within 1.1-1.15 as written"),
    Limit("R5", "min_interior", 1.0, "-",
          "the dependence with evident minima of the vapour pressure (p_pcd) and temperature (T_sc) "
          "in the CO2 pressure vessel vs the engine torque; ... the higher the rpm, the lower the "
          "torque of minimum",
          "an interior minimum over torque at every speed, for p_pcd and for T_sc, and its torque "
          "strictly lower at each higher speed"),
    Limit("R6", "intercept", 0.05, "-",
          "oxygen consumption is proportional to the torque for any given speed (Fig. 12)",
          "proportional: the straight line fitted to m_ox(C_r) at each speed passes within 5 % of "
          "the full-load flow of the origin (what a plotted line shows) and fits with R^2 >= 0.99"),
    Limit("R6", "R2", 0.99, "-",
          "oxygen consumption is proportional to the torque for any given speed (Fig. 12)",
          "a straight line: R^2 >= 0.99 at every speed"),
    Limit("R7", "upper_fraction", 0.5, "-",
          "This is evident from Fig.13 showing the decrease of oxygen exit temperature (T_3) at "
          "high torques",
          "at every speed T_3 falls from each torque level to the next over the upper half of the "
          "torque range (C_r >= C_max/2)"),
    Limit("R8", "ratio", (3.2, 3.7), "-",
          "The heat flow towards the cryogenic LOX vessel is about 3.2 to 3.7 times that exhibited "
          "by the CO2 vessel. The latter changes with CO2 temperature and engine load, while the "
          "former is constant",
          "a range claim: the lowest and highest Q_ox_s/Q_cd_s of the map round to 3.2 and 3.7 "
          "(+-0.05); Q_ox_s the same everywhere, Q_cd_s not"),
    Limit("R9", "f", (1.1, 1.15), "-",
          "Should the latter be set at ca 1.1 ÷ 1.15 and the former at 2 bar, providing the engine "
          "is suitable to supercharged pressure conditions, the Compressor Loss Factor (CLF) would "
          "be even lower, typically 30 % less",
          "the variant's f (the paper's variant uses 1.12, inside the range)"),
    Limit("R9", "p_c", 2.0, "bar", "and the former at 2 bar", "the variant's closed-loop set point"),
    Limit("R9", "reduction", 0.30, "-", "the Compressor Loss Factor (CLF) would be even lower, "
          "typically 30 % less",
          "'even lower': lower at every map point solved in both cases; 'typically 30 %': the "
          "median reduction within 5 points of 30 % (the paper gives it in tens)"),
    Limit("R9", "reduction_tol", 0.05, "-", "typically 30 % less",
          "a reduction given in tens of percent: 25-35 %"),
    Limit("R10", "T_ex", 450.0, "degC",
          "The engine exhausts are cooled from about 450°C down to ca 20 °C by secondary fresh water",
          "T_ex at the map's maximum-power point within 30 K of 450 degC"),
    Limit("R10", "T_ex_tol", 30.0, "K", "from about 450°C",
          "a temperature the paper rounds to 50 K"),
    Limit("R10", "T_ws", 20.0, "degC", "down to ca 20 °C",
          "T_ws at every point within 1 K of 20 degC (the paper's case: sea water at 15 degC)"),
    Limit("R10", "T_ws_tol", 1.0, "K", "down to ca 20 °C", ""),
    Limit("R10", "x_cool_top", 0.8, "-", "from about 450°C",
          "the heat to the coolant that sets T_ex is ours (engine_map.x_cool); a value in the top "
          "fifth of its plausible range is flagged in the note: the claim then rests on an "
          "assumption at the edge of what is plausible"),
    Limit("R11", "residual", 1e-6, "-",
          "(2) m_demin = Bf m_ox / (1 - g_deox); (3) g_iox = f g_deox / (f - 1 + g_deox)",
          "relative residual of eqs 1-3 and of the CO2 vessel's species balances at every point; "
          "eq. 3 judged twice: as the paper writes it (no O2 dissolved in the liquid) and in its "
          "generalised form (the O2 the liquid CO2 dissolves stored with it)"),
)


def limit(claim: str, name: str):
    """The number of a limit (a float or a (low, high) pair)."""
    for lim in LIMITS:
        if lim.claim == claim and lim.name == name:
            return lim.value
    raise KeyError(f"no limit {claim}.{name}")


#: the relative band of "about" for a figure the paper gives no tolerance for (R12): R10's 30 K
#: of 450 degC, the one "about" the paper attaches to a magnitude [-]
ABOUT_BAND = limit("R10", "T_ex_tol") / limit("R10", "T_ex")

#: what each claim is: ("emergent" | "calibrated" | "identity", the parameters set for it and why)
KINDS: dict[str, tuple[str, str]] = {
    "R1": ("calibrated", "osh.L was set toward T_sc = -45 degC at the maximum-power point (it sits "
                         "at the lower end of its plausible range, 0.70 m, and gives -47 degC); "
                         "its spread over the map is emergent"),
    "R2": ("emergent", ""),
    "R3": ("emergent", "the compressor's efficiencies come from its map (a loss model of valves, "
                       "suction heating, clearance and leakage; not fitted to CLF); the motor's "
                       "losses and the swept volume were chosen, not fitted either"),
    "R4": ("emergent", ""),
    "R5": ("calibrated", "osh.n_tubes was chosen for laminar flow at every load, so that the OSH's "
                         "effectiveness falls with load (the paper's second factor)"),
    "R6": ("calibrated", "the engine map's bsfc table was built so that the fuel flow is close to a "
                         "Willans line (m_ox follows the fuel flow by stoichiometry)"),
    "R7": ("calibrated", "osh.n_tubes (laminar OSH, as R5)"),
    "R8": ("calibrated", "lox_vessel.UA_leak was set relative to co2_vessel.UA_leak to give the "
                         "ratio; Q_ox_s is constant by construction (T_so is held by the set point)"),
    "R9": ("emergent", ""),
    "R10": ("calibrated", "the engine map's x_cool was set for T_ex = 450 degC at rated power; "
                          "T_ws = T_e + separator.dT_ws by construction, dT_ws = 5 K set for 20 degC"),
    "R11": ("identity", "the stationary solver imposes eqs 1-3 and the species balances; the check "
                        "confirms that the reported state is consistent with them"),
}

R11_TOL = limit("R11", "residual")


@dataclass
class Claim:
    """One claim of the paper and what the model gives.

    ``verdict`` is one of ``holds``, ``partly``, ``not reproduced``, ``not
    evaluable``; ``kind`` is ``emergent``, ``calibrated`` or ``identity`` and
    ``basis`` names what a calibrated or identity claim rests on.
    """

    id: str
    statement: str
    value: str
    verdict: str
    note: str = ""
    kind: str = field(default="")
    basis: str = field(default="")
    #: how many of its decided parts hold, hold in part, fail (what an attribution compares)
    score: tuple[int, int, int] = field(default=(0, 0, 0), compare=False)
    #: the note's parts by outcome, ``(("holds", (label, ...)), ...)``, and its other sentences
    #: (what the report shows as bullet lists; empty: the note is shown as it is)
    groups: tuple = field(default=(), compare=False, repr=False)
    remarks: tuple = field(default=(), compare=False, repr=False)

    def __post_init__(self):
        if not self.kind:
            self.kind, self.basis = KINDS.get(self.id, ("emergent", ""))

    @property
    def holds(self) -> bool:
        return self.verdict == HOLDS

    @property
    def evaluable(self) -> bool:
        return self.verdict != NOT_EVALUABLE


STATEMENTS = {
    "R1": "Condensation ends (T_sc) at about -45 degC, and T_sc stays above the CO2 triple point "
          "(-56.6 degC) over the whole map.",
    "R2": "The CO2 vessel total pressure p_sc lies between 13 and 32 bar, depending on the working "
          "conditions.",
    "R3": "CLF = P_comp/P_engine falls as torque rises at each speed; it is below 10 % at medium to "
          "high torque, below 8 % at maximum torque; its highest values (max 13 %) come with "
          "P_comp < 0.4 kW.",
    "R4": "In the f sweeps at the minimum- and maximum-power points, p_sc is lowest near f = 1.3, the "
          "condensation start temperature near f = 1.5, and compressor power at f = 1.1-1.15.",
    "R5": "p_pcd and T_sc have a minimum over torque at each speed; the higher the speed, the lower "
          "the torque of the minimum.",
    "R6": "The oxygen flow m_ox is proportional to torque at a given speed.",
    "R7": "The superheated O2 temperature T_3 falls at high torque.",
    "R8": "The heat leak into the LOX vessel is 3.2-3.7 times that into the CO2 vessel; the LOX one "
          "is constant, the CO2 one varies with T_sc and load.",
    "R9": "With f about 1.1-1.15 and the closed loop at 2 bar, CLF is even lower than in the design "
          "case, typically 30 % less.",
    "R10": "The exhaust is at about 450 degC before the cooler and the gas at about 20 degC after "
           "the separator.",
    "R11": "Eqs. 2 and 3 hold at every stationary point.",
}


def _claim(cid: str, value: str, parts, notes: Iterable[str] = (), df=None) -> Claim:
    v, which = verdict(parts)
    # the parts first ("holds: ...", "not reproduced: ..."), then the notes as sentences
    text = ". ".join([which] * bool(which) + [t[0].upper() + t[1:] for t in (*notes, failures(df)) if t])
    score = (sum(1 for _, x in parts if x is True), sum(1 for _, x in parts if isinstance(x, str)),
             sum(1 for _, x in parts if x is False))
    groups = tuple((mark, tuple(labels)) for mark, labels in part_groups(parts))
    remarks = tuple(t[0].upper() + t[1:] for t in (*notes, failures(df)) if t)
    return Claim(cid, STATEMENTS[cid], value, v, (text + ".") if text else "", score=score,
                 groups=groups, remarks=remarks)


def _not_evaluable(cid: str, why: str) -> Claim:
    return Claim(cid, STATEMENTS[cid], "not evaluable", NOT_EVALUABLE, f"not evaluable: {why}.",
                 groups=((NOT_EVALUABLE, (why,)),))


def evaluate_claims(sweep: pd.DataFrame | None = None, map: pd.DataFrame | None = None,  # noqa: A002
                    variant_map: pd.DataFrame | None = None,
                    variant_sweep: pd.DataFrame | None = None,
                    ours_map: pd.DataFrame | None = None, params=None) -> list[Claim]:
    """Claims R1-R11 from the study tables of the design case, the paper's variant and ours.

    `params`, the parameter set the tables were computed with, lets the notes name the
    assumptions a verdict rests on (R10's x_cool).
    """
    from .claim_checks import (
        claim_R1,
        claim_R2,
        claim_R3,
        claim_R4,
        claim_R5,
        claim_R6,
        claim_R7,
        claim_R8,
        claim_R9,
        claim_R10,
        claim_R11,
    )
    tables = {"sweep": sweep, "map": map, "variant_map": variant_map, "variant_sweep": variant_sweep,
              "ours_map": ours_map}
    cut = [k for k, df in tables.items() if _interrupted(df)]
    # a table the run did not finish is no evidence either way: its claims are not evaluated
    sweep, map, variant_map, variant_sweep, ours_map = (None if k in cut else df  # noqa: A001
                                                        for k, df in tables.items())
    claims = [
        claim_R1(map), claim_R2(map), claim_R3(map), claim_R4(sweep), claim_R5(map),
        claim_R6(map), claim_R7(map), claim_R8([map]), claim_R9(map, variant_map, ours_map),
        claim_R10(map, [sweep, map], None if params is None else params.engine_map),
        claim_R11([sweep, map, variant_sweep, variant_map]),
    ]
    if cut:
        for c in claims:
            if not c.evaluable:
                c.note = (f"not evaluated: the run was interrupted before the points of "
                          f"{', '.join(cut)} were all computed (--resume completes it). " + c.note).strip()
    return claims


def _interrupted(df: pd.DataFrame | None) -> bool:
    """Whether a study table has points its run did not reach."""
    return df is not None and "status" in df.columns and bool((df["status"] == "interrupted").any())


def headline(claims: Iterable[Claim]) -> str:
    """One line: how many claims hold, emergent ones apart, and the other verdicts."""
    cs = list(claims)
    ev = [c for c in cs if c.evaluable]
    em = [c for c in ev if c.kind == "emergent"]
    text = (f"{sum(c.holds for c in ev)} of {len(ev)} evaluable claims hold; of the emergent ones "
            f"{sum(c.holds for c in em)} of {len(em)}")
    other = {v: [c.id for c in cs if c.verdict == v] for v in ("partly", "not reproduced", "not evaluable")}
    bits = [f"{v}: {', '.join(ids)}" for v, ids in other.items() if ids]
    return text + (f" ({'; '.join(bits)})" if bits else "")


def headline_both(design: Iterable[Claim], calibrated: Iterable[Claim]) -> str:
    """One line for both parameter sets.

    "design case: a of b emergent claims hold; calibrated to the paper: c of d": a of the
    design case's evaluable emergent claims, and c of the calibrated set's evaluable claims
    the fit did not use (:data:`~cryothermal.studies.calibration_targets.HELD_OUT`, its emergent ones).
    """
    from .joint_calibration import HELD_OUT
    em = [c for c in design if c.evaluable and c.kind == "emergent"]
    held = [c for c in calibrated if c.evaluable and c.id in HELD_OUT]
    return (f"design case: {sum(c.holds for c in em)} of {len(em)} emergent claims hold; calibrated to "
            f"the paper: {sum(c.holds for c in held)} of {len(held)} (the claims not used to fit: "
            f"{', '.join(c.id for c in held)})")


def claims_frame(claims: Iterable[Claim]) -> pd.DataFrame:
    """The claims as a table: id, kind, basis, statement, value, verdict, holds, note."""
    cols = ["id", "kind", "basis", "statement", "value", "verdict", "holds", "note"]
    return pd.DataFrame([{**{k: v for k, v in asdict(c).items() if k != "score"}, "holds": c.holds}
                         for c in claims], columns=cols)


_CHECKS = {f"claim_R{i}" for i in range(1, 12)} | {"r11_residuals"}


def __getattr__(name: str):
    # the evaluation of each claim lives in claim_checks (it needs the limits above)
    if name in _CHECKS:
        from . import claim_checks
        return getattr(claim_checks, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["KINDS", "LIMITS", "STATEMENTS", "T_TRIPLE_CO2", "Claim", "Limit", "claims_frame",
           "evaluate_claims", "headline", "headline_both", "limit", "minimum", "shorten"]
