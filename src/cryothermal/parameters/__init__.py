"""Parameter sets: plain data read from TOML files.

A parameter set is one TOML file (``design_case.toml`` is the paper's design
case) whose sections map one-to-one onto the dataclasses below, plus an engine
map file it names.  Every value carries its source or reasoning as a comment
next to it in the file.  Loading checks every key (unknown keys get a
"did you mean"), every type and every range, and names file, key, value and
allowed range in its error.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError

HERE = Path(__file__).parent
DESIGN_CASE = HERE / "design_case.toml"

POS = (0.0, None, True)  # > 0
NONNEG = (0.0, None, False)  # >= 0
FRACTION = (0.0, 1.0, True)  # in (0, 1)
EFFICIENCY = (0.0, 1.0, "eff")  # in (0, 1]


def _f(rng=POS, unit: str = ""):
    return field(metadata={"range": rng, "unit": unit})


@dataclass(frozen=True)
class Case:
    name: str = field(metadata={"range": None, "unit": ""})
    f: float = _f((1.0, None, True))


@dataclass(frozen=True)
class Mission:
    P_useful_peak: float = _f(unit="W")
    P_useful_average: float = _f(unit="W")
    P_useful_min: float = _f(unit="W")
    E_useful: float = _f(unit="J")
    eta_gen: float = _f(EFFICIENCY)


@dataclass(frozen=True)
class Environment:
    T_e: float = _f((273.15, 313.15, False), "K")
    T_amb: float = _f((200.0, 330.0, False), "K")


@dataclass(frozen=True)
class Setpoints:
    g_sox: float = _f(FRACTION)
    p_c: float = _f((0.5e5, 5.0e5, False), "Pa")
    p_so: float = _f((1.1e5, 40.0e5, False), "Pa")


@dataclass(frozen=True)
class FuelData:
    x_C: float = _f()
    y_H: float = _f()
    HHV: float = _f((30e6, 60e6, False), "J/kg")


@dataclass(frozen=True)
class EngineData:
    map: str = field(metadata={"range": None, "unit": ""})
    J: float = _f(unit="kg m2")
    lambda_min: float = _f((1.0, None, False))


@dataclass(frozen=True)
class OMM:
    V_b: float = _f(unit="m3")


@dataclass(frozen=True)
class Separator:
    V_ws: float = _f(unit="m3")
    dT_ws: float = _f(NONNEG, "K diff")
    dp_ex: float = _f(NONNEG, "Pa")


@dataclass(frozen=True)
class Recirculation:
    D: float = _f(unit="m")
    K: float = _f(unit="-")


@dataclass(frozen=True)
class Compressor:
    V_sw: float = _f(unit="m3")
    clearance: float = _f((0.0, 0.5, False))
    eta_is: float = _f(EFFICIENCY)
    eta_mech: float = _f(EFFICIENCY)
    dT_ic: float = _f(NONNEG, "K diff")
    J_c: float = _f(unit="kg m2")
    n_c_max: float = _f(unit="rpm")


@dataclass(frozen=True)
class Motor:
    k_t: float = _f(unit="N m/A")
    R_a: float = _f(unit="ohm")
    I_0: float = _f(NONNEG, "A")
    V_max: float = _f(unit="V")


@dataclass(frozen=True)
class PostCooler:
    dT_pc: float = _f(NONNEG, "K diff")
    dp: float = _f(NONNEG, "Pa")


@dataclass(frozen=True)
class OSH:
    n_tubes: int = _f((1, 10000, False))
    D_i: float = _f(unit="m")
    D_o: float = _f(unit="m")
    D_s: float = _f(unit="m")
    L: float = _f(unit="m")
    h_film: float = _f(unit="W/(m2 K)")
    k_wall: float = _f(unit="W/(m K)")
    n_sections: int = _f((4, 400, False))
    #: multiplier of both sides' heat-transfer coefficients (1: the correlations as published);
    #: optional in a parameter file, for studies of the correlations' uncertainty
    htc_mult: float = field(default=1.0, metadata={"range": POS, "unit": "-"})


@dataclass(frozen=True)
class Evaporator:
    UA: float = _f(unit="W/K")


@dataclass(frozen=True)
class CO2Vessel:
    V_g: float = _f(unit="m3")
    M_l: float = _f(unit="kg")
    M_max: float = _f(unit="kg")
    C_wall: float = _f(NONNEG, "J/K")
    UA_leak: float = _f(NONNEG, "W/K")


@dataclass(frozen=True)
class LOXVessel:
    V_v: float = _f(unit="m3")
    M_lox0: float = _f(NONNEG, "kg")
    UA_leak: float = _f(NONNEG, "W/K")


@dataclass(frozen=True)
class Valves:
    A_OCV: float = _f(unit="m2")
    A_VI: float = _f(unit="m2")


@dataclass(frozen=True)
class Controllers:
    Kp_n: float = _f(NONNEG, "1/rpm")
    Ki_n: float = _f(NONNEG, "1/(rpm s)")
    Kp_ox: float = _f(NONNEG)
    Ki_ox: float = _f(NONNEG, "1/s")
    Kd_ox: float = _f(NONNEG, "s")
    Tf_ox: float = _f(unit="s")
    V0_c: float = _f(NONNEG, "V")
    Kp_c: float = _f(unit="V/Pa")
    Kp_sc: float = _f(unit="1/Pa")
    dp_so_band: float = _f(unit="Pa")


@dataclass(frozen=True)
class EngineMap:
    """Engine characteristics on air, with the closed-cycle factors (see engine_map.toml)."""

    n: np.ndarray
    C_max_air: np.ndarray
    load: np.ndarray
    bsfc_air: np.ndarray  # [kg/J]
    eta_v: np.ndarray
    V_d: float
    derate: float
    x_cool: float
    source: str = ""


@dataclass(frozen=True)
class Parameters:
    """A complete parameter set."""

    case: Case
    mission: Mission
    environment: Environment
    setpoints: Setpoints
    fuel: FuelData
    engine: EngineData
    omm: OMM
    separator: Separator
    recirculation: Recirculation
    compressor: Compressor
    motor: Motor
    post_cooler: PostCooler
    osh: OSH
    evaporator: Evaporator
    co2_vessel: CO2Vessel
    lox_vessel: LOXVessel
    valves: Valves
    controllers: Controllers
    engine_map: EngineMap
    source: str = ""

    def replace(self, **sections: dict[str, Any]) -> Parameters:
        """A copy with some values changed: ``p.replace(case={"f": 1.15})``."""
        new = {}
        for sec, changes in sections.items():
            cur = getattr(self, sec, None)
            if cur is None or sec == "engine_map":
                raise InputError(f"unknown parameter section '{sec}'")
            data = dataclasses.asdict(cur)
            data.update(changes)
            new[sec] = _build_section(type(cur), sec, data, "(replace)")
        return dataclasses.replace(self, **new)


_SECTION_TYPES = {
    "case": Case, "mission": Mission, "environment": Environment, "setpoints": Setpoints,
    "fuel": FuelData, "engine": EngineData, "omm": OMM, "separator": Separator,
    "recirculation": Recirculation, "compressor": Compressor, "motor": Motor,
    "post_cooler": PostCooler, "osh": OSH, "evaporator": Evaporator,
    "co2_vessel": CO2Vessel, "lox_vessel": LOXVessel, "valves": Valves,
    "controllers": Controllers,
}


#: units a value may be written in, as a string "<number> <unit>", per SI unit:
#: factor (and offset) to SI.  A plain number is SI.
UNITS: dict[str, dict[str, tuple[float, float]]] = {
    "Pa": {"Pa": (1.0, 0.0), "kPa": (1e3, 0.0), "MPa": (1e6, 0.0), "bar": (1e5, 0.0),
           "mbar": (1e2, 0.0)},
    "K": {"K": (1.0, 0.0), "degC": (1.0, 273.15), "°C": (1.0, 273.15)},
    "K diff": {"K": (1.0, 0.0)},
    "m": {"m": (1.0, 0.0), "cm": (1e-2, 0.0), "mm": (1e-3, 0.0)},
    "m2": {"m2": (1.0, 0.0), "cm2": (1e-4, 0.0), "mm2": (1e-6, 0.0)},
    "m3": {"m3": (1.0, 0.0), "L": (1e-3, 0.0), "dm3": (1e-3, 0.0), "cm3": (1e-6, 0.0)},
    "W": {"W": (1.0, 0.0), "kW": (1e3, 0.0)},
    "J": {"J": (1.0, 0.0), "kJ": (1e3, 0.0), "MJ": (1e6, 0.0), "kWh": (3.6e6, 0.0)},
    "J/kg": {"J/kg": (1.0, 0.0), "kJ/kg": (1e3, 0.0), "MJ/kg": (1e6, 0.0)},
    "J/K": {"J/K": (1.0, 0.0), "kJ/K": (1e3, 0.0)},
    "kg": {"kg": (1.0, 0.0), "g": (1e-3, 0.0)},
    "rpm": {"rpm": (1.0, 0.0)},
}


def _parse_quantity(text: str, unit: str, where: str) -> float:
    """SI value of a string ``"<number> <unit>"`` for a field whose SI unit is `unit`."""
    parts = text.strip().split(None, 1)
    try:
        number = float(parts[0])
    except (ValueError, IndexError):
        raise InputError(f"{where} must be a number or '<number> <unit>', got {text!r}") from None
    allowed = UNITS.get(unit, {unit: (1.0, 0.0)} if unit and unit != "-" else {})
    if len(parts) == 1:
        return number
    u = parts[1].strip()
    if u not in allowed:
        names = ", ".join(allowed) or "none (dimensionless)"
        raise InputError(f"{where} = {text!r} has unit '{u}', which is not allowed here; "
                         f"allowed units: {names}")
    k, off = allowed[u]
    return number * k + off


def _suggest(name: str, choices) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _range_text(rng) -> str:
    lo, hi, kind = rng
    if kind == "eff":
        return "(0, 1]"
    left = "(" if kind is True else "["
    right = ")" if kind is True else "]"
    return f"{left}{lo:g}, {'inf' if hi is None else format(hi, 'g')}{right}"


def _check_range(value: float, rng, where: str, unit: str) -> None:
    lo, hi, kind = rng
    ok = math.isfinite(value)
    if ok and kind == "eff":
        ok = 0.0 < value <= 1.0
    elif ok:
        ok = (value > lo) if kind is True else (value >= lo)
        if hi is not None:
            ok = ok and ((value < hi) if kind is True else (value <= hi))
    if not ok:
        shown = "K" if unit == "K diff" else unit
        u = f" {shown}" if shown and shown != "-" else ""
        raise InputError(f"{where} = {value:g}{u} is out of range; allowed {_range_text(rng)}{u}")


def _build_section(cls, sec: str, data: dict, src: str):
    fields = {f.name: f for f in dataclasses.fields(cls)}
    for key in data:
        if key not in fields:
            raise InputError(f"{src}: unknown key '{key}' in [{sec}]{_suggest(key, fields)}")
    values = {}
    for name, fdef in fields.items():
        where = f"{src}: [{sec}] {name}"
        if name not in data and fdef.default is not dataclasses.MISSING:
            values[name] = fdef.default  # an optional key
            continue
        if name not in data:
            raise InputError(f"{where} is missing")
        v = data[name]
        rng = fdef.metadata.get("range")
        if rng is None:
            if not isinstance(v, str):
                raise InputError(f"{where} must be a string, got {v!r}")
            values[name] = v
            continue
        if isinstance(v, str):
            v = _parse_quantity(v, fdef.metadata.get("unit", ""), where)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise InputError(f"{where} must be a number, got {v!r}")
        if fdef.type in (int, "int"):
            if float(v) != int(v):
                raise InputError(f"{where} must be an integer, got {v!r}")
            v = int(v)
        else:
            v = float(v)
        _check_range(v, rng, where, fdef.metadata.get("unit", ""))
        values[name] = v
    return cls(**values)


def _read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(f"parameter file '{path}' not found") from None
    except IsADirectoryError:
        raise InputError(f"parameter file '{path}' is a directory") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"parameter file '{path}' is not valid TOML: {exc}") from None


def load_engine_map(path: Path) -> EngineMap:
    """Read an engine map file (layout of ``engine_map.toml``)."""
    d = _read_toml(path)
    src = str(path)
    try:
        air, geo, cc = d["air"], d["geometry"], d["closed_cycle"]
        n = np.asarray(air["n"], float)
        C = np.asarray(air["C_max"], float)
        load = np.asarray(air["load"], float)
        rows = air["bsfc"]
        if not isinstance(rows, list) or len(rows) != len(n) or any(
                not isinstance(r, list) or len(r) != len(load) for r in rows):
            raise InputError(f"{src}: [air] bsfc must be {len(n)} rows of {len(load)} values "
                             f"(one row per speed, one value per load)")
        bsfc = np.asarray(rows, float) / 3.6e9  # g/kWh -> kg/J
        eta_v = np.asarray(air["eta_v"], float)
        V_d, derate, x_cool = float(geo["V_d"]), float(cc["derate"]), float(cc["x_cool"])
    except KeyError as exc:
        raise InputError(f"{src}: engine map lacks key {exc}") from None
    except (TypeError, ValueError) as exc:
        raise InputError(f"{src}: engine map has a non-numeric entry ({exc})") from None
    if n.ndim != 1 or len(n) < 2 or np.any(np.diff(n) <= 0):
        raise InputError(f"{src}: [air] n must be at least 2 increasing speeds")
    for name, arr in (("C_max", C), ("eta_v", eta_v)):
        if arr.shape != n.shape:
            raise InputError(f"{src}: [air] {name} needs {len(n)} values (one per speed)")
    if load.ndim != 1 or np.any(np.diff(load) <= 0) or load[0] <= 0 or load[-1] != 1.0:
        raise InputError(f"{src}: [air] load must increase within (0, 1] and end at 1.0")
    if bsfc.shape != (len(n), len(load)):
        raise InputError(f"{src}: [air] bsfc must be {len(n)} rows of {len(load)} values")
    for name, arr, rng in (("C_max", C, POS), ("bsfc", bsfc, POS), ("eta_v", eta_v, EFFICIENCY)):
        for v in np.ravel(arr):
            _check_range(float(v), rng, f"{src}: [air] {name} entry", "")
    _check_range(V_d, POS, f"{src}: [geometry] V_d", "m3")
    _check_range(derate, EFFICIENCY, f"{src}: [closed_cycle] derate", "")
    _check_range(x_cool, FRACTION, f"{src}: [closed_cycle] x_cool", "")
    return EngineMap(n, C, load, bsfc, eta_v, V_d, derate, x_cool, src)


def load_parameters(path: str | Path | None = None) -> Parameters:
    """Load a parameter set; the design case when `path` is None.

    Parameters
    ----------
    path : str or Path, optional
        TOML parameter file.  Its ``[engine] map`` is read relative to the file.

    Raises
    ------
    InputError
        Unknown, missing, mistyped or out-of-range value, naming file, key,
        value and allowed range.
    """
    p = Path(path) if path is not None else DESIGN_CASE
    d = _read_toml(p)
    src = str(p)
    for sec in d:
        if sec not in _SECTION_TYPES:
            hint = _suggest(sec, _SECTION_TYPES).replace(" '", " [").replace("'?", "]?")
            raise InputError(f"{src}: unknown section [{sec}]{hint}")
    secs = {}
    for sec, cls in _SECTION_TYPES.items():
        if sec not in d:
            raise InputError(f"{src}: section [{sec}] is missing")
        if not isinstance(d[sec], dict):
            raise InputError(f"{src}: [{sec}] must be a table")
        secs[sec] = _build_section(cls, sec, d[sec], src)
    map_path = Path(secs["engine"].map)
    if not map_path.is_absolute():
        map_path = p.parent / map_path
    emap = load_engine_map(map_path)
    _check_consistency(secs, src)
    return Parameters(**secs, engine_map=emap, source=src)


def _check_consistency(secs: dict, src: str) -> None:
    osh = secs["osh"]
    if not osh.D_i < osh.D_o < osh.D_s:
        raise InputError(f"{src}: [osh] needs D_i < D_o < D_s, got {osh.D_i:g} m, "
                         f"{osh.D_o:g} m, {osh.D_s:g} m")
    cd = secs["co2_vessel"]
    if not cd.M_l < cd.M_max:
        raise InputError(f"{src}: [co2_vessel] needs M_l < M_max (liquid held below the capacity), "
                         f"got M_l = {cd.M_l:g} kg, M_max = {cd.M_max:g} kg")
    env = secs["environment"]
    if env.T_e + secs["post_cooler"].dT_pc >= 330.0:
        raise InputError(f"{src}: [environment] T_e = {env.T_e:g} K leaves no cooling margin")


def design_case() -> Parameters:
    """The paper's design case (Tables 1-2 and our calibrated plant data)."""
    return load_parameters(None)
