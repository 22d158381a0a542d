"""The result of a design run: the best design, the paper's case beside it, the front, the checks."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pandas as pd

from .constraints import CONSTRAINTS
from .evaluate import Problem
from .variables import by_name

#: a constraint is active when its margin is below this many of its scales
ACTIVE = 0.05


@dataclass
class DesignResult:
    """A design run.

    Attributes
    ----------
    problem : Problem
    best : dict
        The best design's evaluation (:func:`.evaluate.evaluate`): ``values``, ``masses``,
        ``M_system`` [kg], ``V_system`` [m3], ``e_system`` [Wh/kg], ``margins``, ``legs``.
    baseline : dict
        The paper's design case sized for the same mission and rating.
    x : numpy.ndarray
        The best design's vector of free variables.
    run : dict
        The optimiser's record: ``message``, ``nit``, ``computed``, ``reused``, ``loaded``,
        ``wall_time`` [s].
    evaluations : list of dict
        Every design evaluated.
    sensitivity_rows, pareto_rows : list of dict
    verification : dict or None
        The time-domain re-flight (:func:`.verify.verify`).
    params_file, mission_file : str or None
        The best design's parameter set, and its mission with the design's loads, as TOML.
    """

    problem: Problem
    best: dict
    baseline: dict
    x: object
    run: dict
    evaluations: list = field(default_factory=list, repr=False)
    sensitivity_rows: list = field(default_factory=list, repr=False)
    pareto_rows: list = field(default_factory=list, repr=False)
    verification: dict | None = None
    params_file: str | None = None
    mission_file: str | None = None

    @property
    def pareto(self) -> pd.DataFrame:
        """The Pareto front (one row per level of the sweep; empty if none was asked)."""
        return pd.DataFrame(self.pareto_rows)

    @property
    def sensitivity(self) -> pd.DataFrame:
        """Finite-difference sensitivity of the optimum's mass to each free variable."""
        return pd.DataFrame(self.sensitivity_rows)

    def design_table(self) -> pd.DataFrame:
        """The best design's variables: value, unit, bounds, design case, fixed, at a bound."""
        table, sp, base = by_name(), self.problem.space, self.baseline["values"]
        free = {v.name: v for v in sp.free}
        rows = []
        for name, value in self.best["values"].items():
            v = free.get(name, table[name])
            at = ""
            if name in free and v.kind != "choice":
                at = "lower" if value <= v.lo + 1e-9 * abs(v.hi - v.lo) else \
                    "upper" if value >= v.hi - 1e-9 * abs(v.hi - v.lo) else ""
            rows.append({"variable": name, "value": value, "unit": v.unit, "lo": v.lo, "hi": v.hi,
                         "design_case": base.get(name), "fixed": name in sp.fixed, "at_bound": at})
        return pd.DataFrame(rows)

    def constraint_table(self) -> pd.DataFrame:
        """Every constraint's margin for the best design and for the design case, and whether active."""
        rows = []
        for c in CONSTRAINTS:
            mb = self.best["margins"].get(c.name, math.nan)
            m0 = self.baseline.get("margins", {}).get(c.name, math.nan)
            rows.append({"constraint": c.name, "unit": c.unit, "margin": mb, "margin_design_case": m0,
                         "active": bool(c.name != "operating_points" and mb == mb and mb < ACTIVE * c.scale),
                         "meaning": c.meaning})
        return pd.DataFrame(rows)

    def mass_table(self) -> pd.DataFrame:
        """Mass breakdown [kg] of the best design and of the design case."""
        items = list(dict.fromkeys(list(self.best["masses"]) + list(self.baseline["masses"])))
        rows = [{"item": k, "best": self.best["masses"].get(k, 0.0),
                 "design_case": self.baseline["masses"].get(k, 0.0)} for k in items]
        rows.append({"item": "total", "best": self.best["M_system"],
                     "design_case": self.baseline["M_system"]})
        return pd.DataFrame(rows)

    def active(self) -> list[str]:
        """The best design's active constraints (margin below 5 % of its scale)."""
        t = self.constraint_table()
        return list(t[t["active"]]["constraint"])

    @property
    def rating(self) -> str:
        d = self.problem.depth
        return "atmosphere (inside a pressure hull)" if d is None else f"{d:g} m"

    def summary(self) -> str:
        """The result in a few lines of text."""
        b, c = self.best, self.baseline
        gain = 100.0 * (1.0 - b["M_system"] / c["M_system"])
        lines = [f"design of '{self.problem.mission.name}' rated for {self.rating}, objective "
                 f"{self.problem.objective}",
                 f"  best: {b['M_system']:.0f} kg, {b['V_system']:.3g} m3, {b['e_system']:.0f} Wh/kg "
                 f"({b['values']['vessels.material']} vessels)",
                 f"  paper's design case sized for the same mission: {c['M_system']:.0f} kg, "
                 f"{c['e_system']:.0f} Wh/kg ({c['values']['vessels.material']}); "
                 f"{'lighter by' if gain >= 0 else 'HEAVIER by'} {abs(gain):.1f} %",
                 f"  design case's constraints: {c.get('message', '')}",
                 f"  active constraints: {', '.join(self.active()) or 'none'}",
                 f"  optimiser: {self.run.get('message', '')}; {self.run.get('computed', 0)} evaluations "
                 f"computed, {self.run.get('loaded', 0)} read from the checkpoint, "
                 f"{self.run.get('wall_time', 0.0):.1f} s"]
        if self.verification:
            v = self.verification
            rel = {r["quantity"]: r["relative"] for r in v["rows"]}
            why = f" ({v['reason']})" if v["reason"] else ""
            lines.append(f"  re-flown in time: {v['status']}{why}; "
                         f"LOX {100 * rel['M_lox_used']:+.2f} %, fuel {100 * rel['M_fuel_used']:+.2f} %, "
                         f"energy {100 * rel['E_useful']:+.2f} % against the quasi-static figures")
        return "\n".join(lines)

    def __repr__(self) -> str:
        b = self.best
        return (f"<DesignResult {self.problem.mission.name!r} at {self.rating}: {b['M_system']:.0f} kg, "
                f"{b['e_system']:.0f} Wh/kg against the design case's {self.baseline['M_system']:.0f} kg>")

    def plot(self):
        """The Pareto front if there is one, else the mass breakdown against the design case (a Figure)."""
        from .report import figure_masses, figure_pareto
        return figure_pareto(self, True) if self.pareto_rows else figure_masses(self, True)
