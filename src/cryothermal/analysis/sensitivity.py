"""Normalised sensitivities of the stationary outputs to every numeric parameter.

``S_yp = d ln y / d ln p = (p / y) dy/dp`` at a design point (n and C_r held),
by the implicit function theorem on the stationary equations: the
12-state model's ``dx/dt = F(x, p) = 0`` with the vent loop scheduled on
the chosen f (``Inputs.f_set``: every steady state then has that f, as the
stationary solver's) and the LOX valve averaged (steady state at
``p_so = p_so,set``), so that ``F = 0`` is the stationary solver's point:

    dx/dp = -F_x^-1 F_p,      dy/dp = y_x dx/dp + y_p

with ``F_x`` from :func:`~cryothermal.analysis.linearize.jacobians` (at the
rack limit of the full-load point the loop is taken working, as there) and
``F_p``, ``y_p`` central differences of one evaluation per parameter.  The
parameters are every float of the parameter set's sections (:data:`SKIP`
aside), the engine map's scalars (``derate``, ``x_cool``, ``V_d``; its tables
are data, not constants) and f.  Parameters that are zero (no logarithm) and
those that do not enter a stationary point at given n and C_r (the mission's
powers and energy, the vessels' inventories) are left out; the controller
gains stay in (they give zero, except the P loops' biases and gains which set
the offsets).

At a point where an actuator sits on a limit (the rack at full load at the
maximum-power point) the model has a kink there; the linear path then
disagrees with whole stationary solutions for the parameters that move the
rack (the closed-cycle derate: d ln CLF / d ln p -11.5 against -0.61), because
the stationary equations are nearly singular along the CO2 vessel's slow mode
(hours) and the one-sided Jacobian is not accurate enough there.  At such
points :func:`sensitivities` uses differences of whole stationary solutions
instead (``method`` column), one-sided where one side is not a feasible point.

Outputs :data:`SENSITIVITY_OUTPUTS`: ``CLF``, ``P_comp``, ``T_sc``, ``p_sc``,
``LOX_per_kWh`` (the O2 used per useful energy, ``m_ox / P_useful`` [kg/J]) and
``T_3``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import replace

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..errors import CryothermalError
from ..model import ACTUATORS, CryothermalModel, Inputs
from ..parameters import Parameters
from ..solvers.stationary import StationaryResult, solve_stationary
from .linearize import CLOSED_INPUTS, jacobians

SENSITIVITY_OUTPUTS = ("CLF", "P_comp", "T_sc", "p_sc", "LOX_per_kWh", "T_3")
#: (section, name) left out: no effect on a stationary point at given n and C_r
SKIP = {("mission", "P_useful_peak"), ("mission", "P_useful_average"), ("mission", "P_useful_min"),
        ("mission", "E_useful"), ("lox_vessel", "M_lox0"), ("co2_vessel", "M_l"),
        ("co2_vessel", "M_max"), ("case", "f")}
ENGINE_MAP_SCALARS = ("derate", "x_cool", "V_d")
#: parameters the model reads through its inputs (``default_inputs``), with the Inputs field
AS_INPUTS = {("setpoints", "g_sox"): "g_sox_set", ("setpoints", "p_c"): "p_c_set",
             ("setpoints", "p_so"): "p_so_set", ("environment", "T_e"): "T_e"}
#: relative step of a parameter
REL_STEP = 1.0e-4


def numeric_parameters(p: Parameters) -> list[tuple[str, str, float]]:
    """Every (section, name, value) of the numeric, non-zero parameters (see the module docstring)."""
    out = []
    for f in dataclasses.fields(p):
        sec = getattr(p, f.name)
        if f.name == "engine_map":
            out += [(f.name, k, float(getattr(sec, k))) for k in ENGINE_MAP_SCALARS]
            continue
        if not dataclasses.is_dataclass(sec):
            continue
        for g in dataclasses.fields(sec):
            v = getattr(sec, g.name)
            if isinstance(v, float) and v != 0.0 and (f.name, g.name) not in SKIP:
                out.append((f.name, g.name, v))
    return out


def with_parameter(p: Parameters, section: str, name: str, value: float) -> Parameters:
    """A copy of `p` with one parameter changed."""
    if section == "engine_map":
        return dataclasses.replace(p, engine_map=dataclasses.replace(p.engine_map, **{name: value}))
    return p.replace(**{section: {name: value}})


#: the model's outputs the sensitivities are built from (LOX per kWh is composed from them)
PRIMITIVES = ("CLF", "P_comp", "T_sc", "p_sc", "T_3", "m_ox", "P_engine")


def output_values(a: dict, p: Parameters) -> np.ndarray:
    """The sensitivity outputs from an evaluation `a` of the model with parameters `p`."""
    P_useful = a["P_engine"] * p.mission.eta_gen - a["P_comp"]
    vals = dict(a, LOX_per_kWh=a["m_ox"] / P_useful)
    return np.array([vals[k] for k in SENSITIVITY_OUTPUTS])


def _normalised(y: dict, dy: dict, p: float, eta_gen: float, d_eta: float) -> dict:
    """``p dy/dp / y`` of the outputs from the primitives' values `y` and derivatives `dy`.

    LOX per useful energy ``m_ox / (eta_gen P_engine - P_comp)`` by the chain rule,
    so that it is as accurate as its parts (`d_eta`: d eta_gen / dp).
    """
    P_u = eta_gen * y["P_engine"] - y["P_comp"]
    dP_u = eta_gen * dy["P_engine"] + d_eta * y["P_engine"] - dy["P_comp"]
    out = {k: p * dy[k] / y[k] for k in SENSITIVITY_OUTPUTS if k in dy}
    out["LOX_per_kWh"] = p * (dy["m_ox"] / y["m_ox"] - dP_u / P_u)
    return {k: float(out[k]) for k in SENSITIVITY_OUTPUTS}


def stationary_inputs(point: StationaryResult) -> Inputs:
    """Inputs whose fixed points are the stationary solver's at the point's f."""
    return replace(point.inputs, f_set=point.values["f_set"], lox_valve="average")


def _evaluate(model: CryothermalModel, x, u: Inputs, m_ox: float) -> tuple[np.ndarray, np.ndarray]:
    a = model.evaluate(x, u, m_ox_guess=m_ox)
    return a["dxdt"], np.array([a[k] for k in PRIMITIVES])


def at_actuator_limit(model: CryothermalModel, point: StationaryResult) -> list[str]:
    """The actuators that sit on a limit at `point` (e.g. the rack at full load)."""
    out = []
    for k in ACTUATORS:
        lo, hi = model.actuator_range(k)
        if not lo < point.values[k] < hi:
            out.append(k)
    return out


def finite_row(model: CryothermalModel, point: StationaryResult, sec: str, name: str, v: float,
               rel: float = 1e-4) -> dict:
    """Normalised sensitivities from whole stationary solutions at ``p (1 +- rel)`` (central;
    one-sided where one side is not a feasible point, e.g. below full load's torque)."""
    n, C = point["n"], point["C_r"]
    y0 = {**point.values, "LOX_per_kWh": point["m_ox"] / point["P_useful"]}
    ys = {}
    for sgn in (1.0, -1.0):
        p = with_parameter(model.p, sec, name, v * (1.0 + sgn * rel))
        try:
            r = solve_stationary(CryothermalModel(p, model.fl), n, C, point.values["f_set"])
        except CryothermalError:
            continue
        ys[sgn] = {**r.values, "LOX_per_kWh": r["m_ox"] / r["P_useful"]}
    if not ys:
        return {k: float("nan") for k in SENSITIVITY_OUTPUTS}
    hi, lo = ys.get(1.0, y0), ys.get(-1.0, y0)
    width = 2 * rel if len(ys) == 2 else rel
    return {k: float((hi[k] - lo[k]) / (width * y0[k])) for k in SENSITIVITY_OUTPUTS}


def sensitivities(model: CryothermalModel, point: StationaryResult,
                  parameters: list[tuple[str, str, float]] | None = None,
                  method: str = "auto") -> pd.DataFrame:
    """Normalised sensitivities ``d ln y / d ln p`` at `point` (implicit function theorem).

    Parameters
    ----------
    model : CryothermalModel
        The plant (its parameters are the base).
    point : StationaryResult
        The stationary point.
    parameters : list of (section, name, value), optional
        The parameters (default: :func:`numeric_parameters`).
    method : {"auto", "linear", "finite"}
        ``"linear"``: the implicit function theorem; ``"finite"``: differences of
        whole stationary solutions (:func:`finite_row`); ``"auto"``: linear unless an
        actuator sits on a limit at the point (then finite, see the module docstring).

    Returns
    -------
    DataFrame
        One row per parameter (``section``, ``name``, ``value``), one column per
        output of :data:`SENSITIVITY_OUTPUTS`, and ``max_abs``; largest first.
    """
    p0 = model.p
    params = numeric_parameters(p0) if parameters is None else parameters
    if method == "auto":
        method = "finite" if at_actuator_limit(model, point) else "linear"
    if method == "finite":
        rows = [{"section": sec, "name": name, "value": v, **finite_row(model, point, sec, name, v)}
                for sec, name, v in params]
        return _ranked(pd.DataFrame(rows), method)
    u = stationary_inputs(point)
    x0 = np.asarray(point.x, float)
    m_ox = point.values["m_ox"]
    mats, _ = jacobians(model, point, u, CLOSED_INPUTS[:1], ("n",))
    F_x = mats["A"]
    # outputs' state derivatives, central differences on the states' scales
    y0 = _evaluate(model, x0, u, m_ox)[1]
    h = 1e-5 * mats["x_scale"]
    Y_x = np.column_stack([(_evaluate(model, x0 + h[j] * e, u, m_ox)[1]
                            - _evaluate(model, x0 - h[j] * e, u, m_ox)[1]) / (2 * h[j])
                           for j, e in enumerate(np.eye(len(x0)))])
    rows = []
    for sec, name, v in params:
        d = REL_STEP * abs(v)
        field = AS_INPUTS.get((sec, name))
        fy = []
        for val in (v + d, v - d):
            u_p = u if field is None else replace(u, **{field: val})
            fy.append(_evaluate(CryothermalModel(with_parameter(p0, sec, name, val), model.fl), x0, u_p,
                                m_ox))
        (fp, yp), (fm, ym) = fy
        F_p, y_p = (fp - fm) / (2 * d), (yp - ym) / (2 * d)
        dx = -np.linalg.solve(F_x, F_p)
        dy = dict(zip(PRIMITIVES, Y_x @ dx + y_p))
        d_eta = 1.0 if (sec, name) == ("mission", "eta_gen") else 0.0
        rows.append({"section": sec, "name": name, "value": v,
                     **_normalised(dict(zip(PRIMITIVES, y0)), dy, v, p0.mission.eta_gen, d_eta)})
    return _ranked(pd.DataFrame(rows), method)


def _ranked(df: pd.DataFrame, method: str) -> pd.DataFrame:
    df["max_abs"] = df[list(SENSITIVITY_OUTPUTS)].abs().max(axis=1)
    df["method"] = method
    return df.sort_values("max_abs", ascending=False, ignore_index=True)


def tornado_figure(df: pd.DataFrame, outputs=SENSITIVITY_OUTPUTS, top: int = 12,
                   title: str = "") -> Figure:
    """Tornado charts: the `top` largest sensitivities of each output, one panel per output."""
    cols = 3
    rows = -(-len(outputs) // cols)
    fig = Figure(figsize=(13.0, 0.28 * top * rows + 1.5))
    axes = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    for ax, out in zip(axes, outputs):
        d = df.reindex(df[out].abs().sort_values(ascending=False).index).head(top)[::-1]
        ax.barh([f"{s}.{n}" for s, n in zip(d["section"], d["name"])], d[out],
                color=["tab:red" if v < 0 else "tab:blue" for v in d[out]])
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_title(f"d ln {out} / d ln p", fontsize=9)
        ax.tick_params(axis="both", labelsize=7)
    for ax in axes[len(outputs):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


__all__ = ["SENSITIVITY_OUTPUTS", "at_actuator_limit", "finite_row", "numeric_parameters",
           "output_values", "sensitivities", "stationary_inputs", "tornado_figure", "with_parameter"]
