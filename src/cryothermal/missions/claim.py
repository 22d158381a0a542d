"""The paper's claim R12 judged on a mission, and the alternatives' specific energies.

R12 (the paper's introduction): "The specific energy achievable with this
system is 350 Wh/kg with the equipment designed for the atmospheric
environment.  If the systems induce pressure resistant vessels for the
engine, the reactants and the combustion products suitable for 6000 m water
depth, the specific energy is reduced to ca. 100 Wh/Kg".

A mission's R12 is judged by :func:`cryothermal.studies.claim_r12.claim_R12`, with the
stationary claims' reading of "about" and the machinery the sizing leaves out booked
(:func:`cryothermal.missions.report.r12_claim`); this module keeps the paper's words and
figures, the claim's record and the alternatives.
"""

from __future__ import annotations

from dataclasses import dataclass

#: the paper's R12 sentences, quoted
STATEMENT = ("\"The specific energy achievable with this system is 350 Wh/kg with the equipment designed "
             "for the atmospheric environment. If the systems induce pressure resistant vessels for the "
             "engine, the reactants and the combustion products suitable for 6000 m water depth, the "
             "specific energy is reduced to ca. 100 Wh/Kg\" (paper, introduction)")
#: the paper's figures [Wh/kg]
E_ATMOSPHERE, E_DEPTH = 350.0, 100.0

#: alternatives: (name, low, high [Wh/kg], basis, source); figures of whole packs or systems as
#: the cited reviews give them (rounded)
ALTERNATIVES = (
    ("lithium-ion pack (rechargeable)", 100.0, 150.0, "pack in a pressure housing or oil-compensated",
     "Bradley et al., IEEE J. Oceanic Eng. 26(4), 2001, 526-538 (144 Wh/kg); Hasvold et al., "
     "J. Power Sources 162, 2006, 935-942"),
    ("primary lithium (Li/SOCl2)", 300.0, 400.0, "pack", "Bradley et al. 2001 (375 Wh/kg)"),
    ("silver-zinc (rechargeable)", 100.0, 120.0, "pack", "Bradley et al. 2001"),
    ("PEM fuel cell, O2 and H2 stored as gases", 100.0, 200.0, "system with its gas cylinders",
     "Hasvold et al. 2006 (order of magnitude of the reviewed AUV fuel-cell systems)"),
)


@dataclass(frozen=True)
class ClaimRecord:
    """One claim judged: what the claims table shows.

    Attributes
    ----------
    id, statement, value, verdict, kind, note : str
        ``verdict`` is "holds", "partly", "not reproduced" or "not evaluable";
        ``kind`` is "emergent", "calibrated" or "identity".
    """

    id: str
    statement: str
    value: str
    verdict: str
    kind: str
    note: str
    basis: str = ("machinery masses from scaling laws with assumed coefficients (missions/system.py "
                  "EQUIPMENT); vessel walls from the cited code formulas and material data")

    def to_claim(self):
        """The record as a :class:`cryothermal.studies.claims.Claim` (for the claims table)."""
        from ..studies.claims import Claim
        return Claim(self.id, self.statement, self.value, self.verdict, self.note, self.kind, self.basis)


def evaluate_r12(mission: str = "design") -> ClaimRecord:
    """R12 on a mission (by default the shipped design mission, about a minute): run, size, judge.

    The one call a claims table needs; the record's fields are those of the other claims.
    """
    from .report import evaluate
    from .run import run_mission
    return evaluate(run_mission(mission, progress=False))["claim"]
