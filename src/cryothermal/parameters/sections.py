"""The sections of a parameter set: one frozen dataclass per TOML section.

Each field's metadata holds its allowed ``range`` (``(lo, hi, kind)``, see
:mod:`.checks`) and its SI ``unit``; loading (:mod:`.loading`) checks every value
against them and :mod:`cryothermal.parameter_reference` documents them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
DESIGN_CASE = HERE / "design_case.toml"

__all__ = ["HERE", "DESIGN_CASE", "POS", "NONNEG", "FRACTION", "EFFICIENCY", "Case", "Mission", "Environment",
           "Setpoints", "FuelData", "EngineData", "OMM", "Separator", "Recirculation", "Compressor", "Motor",
           "PostCooler", "OSH", "Evaporator", "CO2Vessel", "LOXVessel", "Valves", "Controllers", "EngineMap"]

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
    #: temperature outside the cryogenic insulation; optional: absent (None), it follows the
    #: sea water, T_e + dT_amb (:meth:`ambient`)
    T_amb: float | None = field(default=None, metadata={"range": (200.0, 330.0, False), "unit": "K"})
    #: offset of the default T_amb above T_e (optional)
    dT_amb: float = field(default=0.0, metadata={"range": (-20.0, 40.0, False), "unit": "K diff"})

    def ambient(self) -> float:
        """Temperature around the vessels [K]: T_amb if given, else T_e + dT_amb."""
        return self.T_e + self.dT_amb if self.T_amb is None else self.T_amb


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
    map: str = field(metadata={"range": None, "unit": ""})
    V_sw: float = _f(unit="m3")
    eta_mech: float = _f(EFFICIENCY)
    dT_ic: float = _f(NONNEG, "K diff")
    J_c: float = _f(unit="kg m2")
    n_c_max: float = _f(unit="rpm")
    #: multiplier of the map's isentropic efficiencies (1: the map as built); optional in a
    #: parameter file, for studies of the map's uncertainty; the scaled efficiency must stay
    #: below 1 (checked where it is used)
    eta_is_scale: float = field(default=1.0, metadata={"range": (0.0, 1.1, True), "unit": "-"})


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
    D_i: float = _f(unit="m")
    D_o: float = _f(unit="m")
    L: float = _f(unit="m")
    k_wall: float = _f(unit="W/(m K)")


@dataclass(frozen=True)
class CO2Vessel:
    V_g: float = _f(unit="m3")
    M_l: float = _f(unit="kg")
    M_max: float = _f(unit="kg")
    C_wall: float = _f(NONNEG, "J/K")
    UA_leak: float = _f(NONNEG, "W/K")
    #: CO2-O2 equilibrium: "real" (mixture equation of state) or "ideal" (the paper's)
    co2_vle: str = field(default="ideal", metadata={"range": None, "unit": "",
                                                     "choices": ("real", "ideal")})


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
    #: relative loads of the heat-rejection table and x_cool(load) / x_cool(1) there
    cool_load: np.ndarray = field(default_factory=lambda: np.array([1.0]))
    cool_rel: np.ndarray = field(default_factory=lambda: np.array([1.0]))
    source: str = ""



_SECTION_TYPES = {
    "case": Case, "mission": Mission, "environment": Environment, "setpoints": Setpoints,
    "fuel": FuelData, "engine": EngineData, "omm": OMM, "separator": Separator,
    "recirculation": Recirculation, "compressor": Compressor, "motor": Motor,
    "post_cooler": PostCooler, "osh": OSH, "evaporator": Evaporator,
    "co2_vessel": CO2Vessel, "lox_vessel": LOXVessel, "valves": Valves,
    "controllers": Controllers,
}

