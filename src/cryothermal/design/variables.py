"""Design variables: one table with their bounds, units and the reasoning behind each bound.

A variable is either a parameter of the plant (``"osh.L"`` is ``[osh] L`` of the
parameter set) or a quantity of the energy system that the sizing uses
(insulation thickness, vessel material, CO2 vessel rating, reactant margins).
Each has a default (the paper's design case, so the default vector is the
design case) and bounds; a user narrows the bounds or fixes a value, in the API
(``fixed={"osh.n_tubes": 80}``) or in a TOML ``[design]`` section::

    [design]
    objective = "mass"            # mass | volume
    [design.fixed]
    "vessels.material" = "HY-100"
    "osh.n_tubes" = 80
    [design.bounds]
    "osh.L" = [0.5, 1.0]          # SI units, those of the table

Everything is SI (m, Pa, m3/rev); the display unit is used only in messages.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..text import range_text, suggest

#: wall of the OSH's inner tube [m]: the design case's 0.5 mm (D_o = D_i + 1 mm), held when D_i changes
OSH_WALL = 0.5e-3
#: PTFE wall of the evaporator coil [m]: the design case's 2 mm (D_o = D_i + 4 mm)
COIL_WALL = 2.0e-3


@dataclass(frozen=True)
class Variable:
    """One design variable.

    Attributes
    ----------
    name : str
        ``"block.key"``; a parameter of the plant if `block` is a parameter section.
    lo, hi : float
        Bounds (SI); for a choice, indices into `choices`.
    unit : str
        SI unit.
    default : float or str
        The paper's design case.
    kind : str
        ``"real"``, ``"int"`` or ``"choice"``.
    choices : tuple of str
        The allowed values of a choice.
    why : str
        Reasoning behind the bounds.
    """

    name: str
    lo: float
    hi: float
    unit: str
    default: float | str
    kind: str = "real"
    choices: tuple = ()
    why: str = ""

    def encode(self, value) -> float:
        """The optimiser's number for `value` (a choice's index)."""
        return float(self.choices.index(value)) if self.kind == "choice" else float(value)

    def decode(self, z: float):
        """The value of the optimiser's number `z` (rounded for int and choice)."""
        if self.kind == "choice":
            return self.choices[int(np.clip(round(z), 0, len(self.choices) - 1))]
        if self.kind == "int":
            return int(round(z))
        return float(z)


def _materials() -> tuple:
    from ..missions.sizing import MATERIALS
    return tuple(MATERIALS)


def _table() -> tuple[Variable, ...]:
    mats = _materials()
    return (
        Variable("case.f", 1.10, 1.60, "-", 1.3, why="paper's f sweep 1.1-1.5 (Figs 6-8); the compressor's "
                 "rated flow allows f up to 1.6 ([compressor] V_sw note)"),
        Variable("setpoints.p_c", 1.0e5, 2.0e5, "Pa", 1.05e5, why="paper: 1.05 bar design case, 2 bar in "
                 "its low-CLF variant (R9)"),
        Variable("setpoints.p_so", 1.3e5, 3.0e5, "Pa", 1.5e5, why="above p_c plus the OSH and OCV drops; a "
                 "warmer LOX (higher p_so) gives less cold per kg"),
        Variable("osh.L", 0.40, 1.50, "m", 0.70, why="around the design case's 0.7 m, wider than its "
                 "plausible 0.7-1.1 m so the optimiser sees both sides"),
        Variable("osh.n_tubes", 40, 160, "-", 80, "int", why="design case's plausible range 40-160"),
        Variable("osh.D_i", 2.0e-3, 4.0e-3, "m", 3.0e-3, why="small-bore tube-in-tube; D_o = D_i + 1 mm"),
        Variable("osh.D_s", 5.5e-3, 9.0e-3, "m", 6.0e-3, why="annulus outer wall: above the largest D_o "
                 "(5 mm) by 0.5 mm"),
        Variable("evaporator.L", 1.5, 6.0, "m", 3.45, why="coil of 4-17 turns of 0.14 m around the design "
                 "case's 8"),
        Variable("evaporator.D_i", 4.0e-3, 10.0e-3, "m", 6.0e-3, why="coil bore; D_o = D_i + 4 mm "
                 "(2 mm PTFE)"),
        Variable("compressor.V_sw", 40e-6, 120e-6, "m3/rev", 69e-6, why="first-stage swept volume around "
                 "the design case's 69 cm3"),
        Variable("insulation.t_lox", 0.010, 0.060, "m", 0.025, why="MLI blanket of 10-60 mm (the sizing's "
                 "25 mm is the design case)"),
        Variable("insulation.t_co2", 0.010, 0.060, "m", 0.025, why="as the LOX dewar's"),
        Variable("vessels.material", 0, len(mats) - 1, "", "Ti-6Al-4V", "choice", mats,
                 why="the materials of missions/sizing.py"),
        Variable("vessels.p_sc_rating", 15e5, 40e5, "Pa", 0.0, why="CO2 vessel design pressure; 0 in the "
                 "design case means 'the highest p_sc plus 10 %' as the mission sizing does"),
        Variable("margins.lox", 0.0, 0.30, "-", 0.0, why="LOX loaded above what the mission uses"),
        Variable("margins.fuel", 0.0, 0.30, "-", 0.0, why="fuel loaded above what the mission burns"),
        Variable("margins.co2_ullage", 0.0, 0.30, "-", 0.0, why="CO2 vessel volume above the final "
                 "liquid's (at the last leg's T_sc)"),
    )


def variables() -> tuple[Variable, ...]:
    """Every design variable (the table of this module)."""
    return _table()


def by_name() -> dict[str, Variable]:
    """The variables by name."""
    return {v.name: v for v in _table()}


def _check_name(name: str, where: str) -> Variable:
    table = by_name()
    if name not in table:
        raise InputError(f"{where}: unknown design variable '{name}'{suggest(name, table)}; allowed: "
                         f"{', '.join(table)}")
    return table[name]


def _check_value(v: Variable, value, where: str):
    if v.kind == "choice":
        if value not in v.choices:
            raise InputError(f"{where}: {v.name} = {value!r} is not allowed; allowed: {', '.join(v.choices)}")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise InputError(f"{where}: {v.name} must be a number [{v.unit}], got {value!r}")
    if not v.lo <= value <= v.hi:
        raise InputError(f"{where}: {v.name} = {value:g} {v.unit} is out of range; allowed "
                         f"{range_text(v.lo, v.hi, unit=v.unit)}")
    return int(value) if v.kind == "int" else float(value)


@dataclass(frozen=True)
class DesignSpace:
    """The free variables with their bounds, and the fixed ones with their values.

    Attributes
    ----------
    free : tuple of Variable
    fixed : dict
        ``{name: value}`` of the variables held.
    """

    free: tuple
    fixed: dict

    @property
    def names(self) -> list[str]:
        return [v.name for v in self.free]

    def bounds(self) -> list[tuple[float, float]]:
        """Bounds of the optimiser's numbers."""
        return [(float(v.lo), float(v.hi)) for v in self.free]

    def integrality(self) -> np.ndarray:
        """Which of the optimiser's numbers are integers (int and choice variables)."""
        return np.array([v.kind != "real" for v in self.free])

    def values(self, z) -> dict:
        """Every variable's value (fixed and free) for the optimiser's vector `z`."""
        out = dict(self.fixed)
        out.update({v.name: v.decode(float(x)) for v, x in zip(self.free, np.atleast_1d(z))})
        return out

    def vector(self, values: dict) -> np.ndarray:
        """The optimiser's vector of `values` (a free variable missing takes its default)."""
        return np.array([v.encode(values.get(v.name, v.default)) for v in self.free])

    def default_vector(self) -> np.ndarray:
        """The design case, clipped into the bounds."""
        z = np.array([v.encode(v.default) for v in self.free], float)
        return np.clip(z, [v.lo for v in self.free], [v.hi for v in self.free])


def design_space(fixed: dict | None = None, bounds: dict | None = None, where: str = "design") -> DesignSpace:
    """The design space: every variable of :func:`variables`, some fixed, some with narrower bounds.

    Parameters
    ----------
    fixed : dict, optional
        ``{name: value}`` (SI; a material by name).
    bounds : dict, optional
        ``{name: (lo, hi)}`` inside the table's bounds (SI).
    where : str
        Where the settings come from, for messages.

    Raises
    ------
    InputError
        An unknown name, a value out of its range or bounds the wrong way round.
    """
    fixed = {k: _check_value(_check_name(k, where), v, where) for k, v in (fixed or {}).items()}
    free = []
    for v in _table():
        if v.name in fixed:
            continue
        if v.name in (bounds or {}):
            b = bounds[v.name]
            if v.kind == "choice":
                idx = sorted(v.choices.index(_check_value(v, c, where)) for c in b)
                v = replace(v, lo=idx[0], hi=idx[-1])
            else:
                if not (isinstance(b, (list, tuple)) and len(b) == 2):
                    raise InputError(f"{where}: bounds of {v.name} must be [lo, hi] [{v.unit}], got {b!r}")
                lo, hi = (_check_value(v, x, where) for x in b)
                if not lo < hi:
                    raise InputError(f"{where}: bounds of {v.name} = [{lo:g}, {hi:g}] must have lo < hi; "
                                     f"to hold it, fix it")
                v = replace(v, lo=lo, hi=hi)
        free.append(v)
    for k in bounds or {}:
        _check_name(k, where)
        if k in fixed:
            raise InputError(f"{where}: {k} is both fixed and given bounds; give one of them")
    return DesignSpace(tuple(free), fixed)


def load_design(path: str | Path) -> dict:
    """Read the ``[design]`` section of a TOML file: ``{"objective", "fixed", "bounds"}``."""
    from ..io import read_toml
    d = read_toml(Path(path), "design file")
    sec = d.get("design")
    where = f"{path}: [design]"
    if not isinstance(sec, dict):
        raise InputError(f"{path}: section [design] is missing")
    allowed = ("objective", "fixed", "bounds")
    for k in sec:
        if k not in allowed:
            raise InputError(f"{where}: unknown key '{k}'{suggest(k, allowed)}; allowed: "
                             f"{', '.join(allowed)}")
    out = {"objective": sec.get("objective", "mass"), "fixed": sec.get("fixed", {}),
           "bounds": sec.get("bounds", {})}
    design_space(out["fixed"], out["bounds"], where)  # checked here, with the file named
    return out
