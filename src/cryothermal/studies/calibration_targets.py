"""What the joint calibration fits (:mod:`cryothermal.studies.joint_calibration`): the
unknown parameters with their plausible ranges, the paper's statements with their sigmas
and how the model gives each, and the claims used and held out.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pandas as pd

from ..parameters import Parameters
from .calibration import PARAMETERS
from .claims import T0, limit


class FitParameter(NamedTuple):
    """A parameter the fit may move: its path, plausible range and why that range."""

    path: str
    lo: float
    hi: float
    unit: str
    source: str


def _range(path: str) -> tuple[float, float, str, str]:
    u = next(u for u in PARAMETERS if u.path == path)
    return u.lo, u.hi, u.unit, u.source


#: the genuinely unknown parameters; ranges from :data:`calibration.PARAMETERS` (the same as in
#: design_case.toml), except the heat leaks' absolute level (see below)
FIT_PARAMETERS: tuple[FitParameter, ...] = (
    FitParameter("co2_vessel.UA_leak", 0.015, 0.090, "W/K",
                 "insulation conductance: design_case.toml's 0.015-0.045 W/K is an MLI estimate on "
                 "the bare surface; supports, piping and penetrations of small dewars commonly double "
                 "it (boil-off of small vacuum-insulated LOX tanks is quoted at about 0.5-1.5 %/day, "
                 "0.09 W/K giving ~1 %/day here), so the fit may go to 0.09"),
    FitParameter("lox_vessel.UA_leak", 0.020, 0.100, "W/K",
                 "as the CO2 vessel's, with its cryogenic penetrations (range widened the same way; "
                 "0.1 W/K is ~1.1 %/day of the mission's LOX)"),
    FitParameter("osh.L", *_range("osh.L")),
    FitParameter("osh.htc_mult", *_range("osh.htc_mult")),
    FitParameter("engine_map.x_cool", *_range("engine_map.x_cool")),
    FitParameter("engine_map.derate", *_range("engine_map.derate")),
    FitParameter("compressor.eta_is_scale", *_range("compressor.eta_is_scale")),
)

#: the map grid of the fit, fixed before fitting: the engine map's tabulated speeds, five torques
#: from its lowest tabulated load to full load (the report's map at a coarser torque step)
GRID = {"speeds": None, "torque_count": 5}


class Statement(NamedTuple):
    """One number of the paper: the claim it is from, its value, sigma and how the model gives it."""

    name: str
    claim: str
    paper: float
    sigma: float
    unit: str
    model: Callable[[pd.DataFrame, Parameters], float]
    text: str


def _T_sc_median(g, p):
    return float(np.median(g["T_sc"])) - T0


def _p_lo(g, p):
    return float(g["p_sc"].min()) / 1e5


def _p_hi(g, p):
    return float(g["p_sc"].max()) / 1e5


def _ratio(g):
    return (g["Q_ox_s"] / g["Q_cd_s"]).to_numpy(float)


def _r_lo(g, p):
    return float(_ratio(g).min())


def _r_hi(g, p):
    return float(_ratio(g).max())


def _T_ex_top(g, p):
    return float(g.loc[g["P_engine"].idxmax(), "T_ex"]) - T0


def _P_useful_peak(g, p):
    return float(g["P_engine"].max()) * p.mission.eta_gen / 1e3


def _half(v: float) -> float:
    from .claim_tools import half_unit
    return half_unit(v)


_p2, _r8 = limit("R2", "p_sc"), limit("R8", "ratio")
#: the paper's statements the fit uses (sigma: half a unit of the paper's rounding)
STATEMENTS: tuple[Statement, ...] = (
    Statement("T_sc", "R1", limit("R1", "T_sc"), 2.5, "degC", _T_sc_median,
              "CO2 condenses at about -45 degC: the map's median T_sc (rounded to 5 K: sigma 2.5 K)"),
    Statement("p_sc_low", "R2", _p2[0], _half(_p2[0]), "bar", _p_lo,
              "p_sc between 13 and 32 bar: the map's lowest p_sc"),
    Statement("p_sc_high", "R2", _p2[1], _half(_p2[1]), "bar", _p_hi,
              "p_sc between 13 and 32 bar: the map's highest p_sc"),
    Statement("ratio_low", "R8", _r8[0], _half(_r8[0]), "-", _r_lo,
              "heat leak ratio 3.2 to 3.7: the map's lowest Q_ox_s/Q_cd_s"),
    Statement("ratio_high", "R8", _r8[1], _half(_r8[1]), "-", _r_hi,
              "heat leak ratio 3.2 to 3.7: the map's highest Q_ox_s/Q_cd_s"),
    Statement("T_ex", "R10", limit("R10", "T_ex"), 25.0, "degC", _T_ex_top,
              "exhaust about 450 degC: T_ex at the map's maximum power (rounded to 50 K: sigma 25 K)"),
    Statement("P_useful_peak", "Table 1", 12.0, 0.5, "kW", _P_useful_peak,
              "useful peak power 12 kW: the map's highest P_engine times eta_gen (whole kW)"),
)

#: the claims the fit uses and those it leaves to judge (emergent)
FITTED_CLAIMS = ("R1", "R2", "R8", "R10")
HELD_OUT = ("R3", "R4", "R5", "R6", "R7", "R9", "R11")
