"""The unknown parameters fitted jointly to the paper's quantitative statements.

The paper states numbers the model must meet but gives none of the plant data
that decide them (insulation, exchanger size, engine heat rejection, machine
losses).  Instead of setting one parameter per claim by hand
(:mod:`cryothermal.studies.calibration`), :func:`fit` solves the inverse
problem: the parameters of :data:`~.calibration_targets.FIT_PARAMETERS`, each within its plausible
range, are chosen by bounded least squares (``scipy.optimize.least_squares``,
trust-region reflective) so that the statements of :data:`~.calibration_targets.STATEMENTS` are met
as closely as the model allows, over one map grid fixed before the fit
(:data:`~.calibration_targets.GRID`).

Each residual is ``(model - paper) / sigma``, sigma half a unit of the
paper's rounding of that number (the rule of :func:`claim_tools.half_unit`;
R1's "about -45 degC" and R10's "about 450 degC" half their rounding steps of
5 and 50 K), so a residual of 1 is a miss by the paper's own precision and
the cost ``0.5 sum r^2`` compares statements of different units.  The
parameters are fitted in units of their ranges, ``u = (v - lo)/(hi - lo)`` in
[0, 1].

**Identifiability** (:func:`identifiability`) comes from the Jacobian ``J``
of the residuals in those units at the solution: its singular values, the
parameter covariance ``(J^T J)^+`` and correlations, and the sensitivity of
every statement to every parameter over its whole range.  A parameter whose
standard deviation is above half its range (or whose column of ``J`` is
zero) is *undetermined*: the paper's numbers do not fix it, and it stays at
the design value; a pair correlated beyond 0.95 is determined only in
combination.  The covariance is ``V diag(var_k) V^T`` from the singular
vectors, ``var_k = min(1/s_k^2, reach_k^2)``: a direction the statements do
not see moves the parameters only until one leaves its range (``reach_k =
1/max|v_k|`` in range units), so a near-null direction between two
parameters does not make a third, which it barely touches, undetermined.

Statements used to fit: R1's -45 degC, R2's 13 and 32 bar, R8's 3.2 and 3.7,
R10's 450 degC and Table 1's 12 kW useful peak.  Held out (emergent, judged
on the fitted set): R3 (CLF), R4 (f sweep), R5 (minima over torque), R6, R7,
R9 (the variant), R11 (identities), R1's triple-point margin, R8's constancy
of Q_ox_s and R10's T_ws (which is T_e + dT_ws by construction).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from ..errors import CryothermalError, InputError
from ..parameters import DESIGN_CASE, Parameters
from .calibration import apply, value_of
from .calibration_targets import (
    FIT_PARAMETERS,
    FITTED_CLAIMS,
    GRID,
    HELD_OUT,
    STATEMENTS,
    FitParameter,
    Statement,
)
from .tables import ok

#: cap on the residual evaluations of one fit (each is one map; scipy does not count the maps of
#: each finite-difference Jacobian, one per parameter, so a fit costs up to MAX_NFEV (1 + n) maps)
MAX_NFEV = 20
#: residual of a statement the model could not evaluate (no solved point) [sigma]
FAILED_RESIDUAL = 20.0


# ----------------------------------------------------------------------------- the model's side
def run_map(params: Parameters, grid: dict | None = None, executor=None) -> pd.DataFrame:
    """The fit's map (:data:`GRID`) of a parameter set, serially unless an executor is given."""
    from .executor import SerialExecutor
    from .sweeps import operating_map
    g = dict(GRID if grid is None else grid)
    return operating_map(params, g.get("speeds"), torque_count=g.get("torque_count", 5),
                         torque_fractions=g.get("torque_fractions"),
                         executor=SerialExecutor() if executor is None else executor, progress="never")


def with_values(params: Parameters, values: dict[str, float]) -> Parameters:
    """A copy of `params` with the values given by path (``section.key`` or ``engine_map.key``)."""
    return apply(params, values)


def model_values(df: pd.DataFrame, params: Parameters,
                 statements: Sequence[Statement] = STATEMENTS) -> np.ndarray:
    """The model's value of every statement on a map table (nan where it has no solved point)."""
    g = ok(df)
    out = np.full(len(statements), math.nan)
    if len(g) == 0:
        return out
    for i, s in enumerate(statements):
        try:
            out[i] = s.model(g, params)
        except (KeyError, ValueError):
            pass
    return out


class Fit(NamedTuple):
    """What :func:`fit` returns; values in SI by path, residuals in sigma."""

    parameters: tuple[FitParameter, ...]
    statements: tuple[Statement, ...]
    start: dict[str, float]
    values: dict[str, float]
    model_start: np.ndarray
    model_fit: np.ndarray
    residuals: np.ndarray
    cost: float
    jacobian: np.ndarray
    nfev: int
    status: str
    params: Parameters
    params_start: Parameters | None = None


def _paper(statements) -> np.ndarray:
    return np.array([s.paper for s in statements], float)


def _sigma(statements) -> np.ndarray:
    return np.array([s.sigma for s in statements], float)


def fit(params: Parameters, parameters: Sequence[FitParameter] = FIT_PARAMETERS,
        statements: Sequence[Statement] = STATEMENTS, grid: dict | None = None,
        targets: Sequence[float] | None = None, start: dict[str, float] | None = None,
        max_nfev: int = MAX_NFEV, executor=None, log: Callable[[str], None] | None = None) -> Fit:
    """Fit `parameters` to `statements` by bounded least squares.

    Parameters
    ----------
    params : Parameters
        The set the fit starts from (its values are the start unless `start` gives others).
    parameters, statements : sequences
        What is fitted, and to what (:data:`FIT_PARAMETERS`, :data:`STATEMENTS`).
    grid : dict, optional
        The map grid (:data:`GRID`): ``speeds``, ``torque_count`` or ``torque_fractions``.
    targets : sequence of float, optional
        Values to fit instead of the paper's (a synthetic test: the model's own values).
    start : dict, optional
        Start values by path.
    max_nfev : int
        Cap on the model evaluations (maps), the Jacobian's included.
    executor, log
        Where the maps run; a function told of each evaluation.
    """
    from scipy.optimize import least_squares
    pars, sts = tuple(parameters), tuple(statements)
    lo = np.array([p.lo for p in pars])
    hi = np.array([p.hi for p in pars])
    x0 = np.array([(start or {}).get(p.path, value_of(params, p.path)) for p in pars], float)
    if np.any(x0 < lo) or np.any(x0 > hi):
        bad = [f"{p.path} = {v:g} (range {p.lo:g}-{p.hi:g} {p.unit})" for p, v in zip(pars, x0)
               if not p.lo <= v <= p.hi]
        raise InputError("calibration start outside the fit's range: " + "; ".join(bad))
    paper = _paper(sts) if targets is None else np.asarray(targets, float)
    sigma = _sigma(sts)
    cache: dict[tuple, np.ndarray] = {}
    count = [0]

    def values_at(u: np.ndarray) -> np.ndarray:
        key = tuple(np.round(u, 12))
        if key not in cache:
            v = lo + u * (hi - lo)
            p = with_values(params, {q.path: float(x) for q, x in zip(pars, v)})
            cache[key] = model_values(run_map(p, grid, executor), p, sts)
            count[0] += 1
            if log:
                log(f"evaluation {count[0]}: " + ", ".join(f"{q.path} {x:.4g}" for q, x in zip(pars, v)))
        return cache[key]

    def resid(u):
        r = (values_at(u) - paper) / sigma
        return np.where(np.isfinite(r), r, FAILED_RESIDUAL)

    u0 = (x0 - lo) / (hi - lo)
    m0 = values_at(u0)
    sol = least_squares(resid, u0, bounds=(np.zeros_like(u0), np.ones_like(u0)), method="trf",
                        diff_step=0.02, x_scale=1.0, max_nfev=max_nfev, xtol=1e-4, ftol=1e-4, gtol=1e-6)
    u = np.clip(sol.x, 0.0, 1.0)
    v = lo + u * (hi - lo)
    vals = {p.path: float(x) for p, x in zip(pars, v)}
    fitted = with_values(params, vals)
    mf = values_at(u)
    r = resid(u)
    return Fit(pars, sts, {p.path: float(x) for p, x in zip(pars, x0)}, vals, m0, mf, r,
               float(0.5 * np.sum(r ** 2)), np.asarray(sol.jac, float), count[0], sol.message, fitted,
               params)


# ----------------------------------------------------------------------------- identifiability
def identifiability(f: Fit, std_limit: float = 0.5, corr_limit: float = 0.95) -> dict[str, pd.DataFrame]:
    """Singular values, parameter standard deviations and correlations, sensitivities.

    Returns
    -------
    dict
        ``singular`` (index, singular value, the parameter with the largest share of its right
        singular vector), ``parameters`` (path, standard deviation in units of the range and in the
        parameter's unit, the statement that pins it most, determined or why not),
        ``correlations`` (matrix) and ``sensitivity`` (d residual / d u: how many sigma each
        statement moves over each parameter's whole range).
    """
    J = f.jacobian
    names = [p.path for p in f.parameters]
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    singular = pd.DataFrame({"k": np.arange(1, s.size + 1), "singular_value": s,
                             "mostly": [names[int(np.argmax(np.abs(v)))] for v in Vt],
                             "direction": [", ".join(f"{c:+.2f} {n}" for c, n in zip(v, names)
                                                     if abs(c) >= 0.2) for v in Vt]})
    # covariance (J^T J)^-1 = V diag(1/s^2) V^T with no truncation: a direction the statements
    # hardly see (small s) gives its parameters a large spread instead of vanishing from it
    s_floor = np.maximum(s, 1e-9 * max(float(s.max(initial=0.0)), 1e-300))
    if s.size < len(names):  # fewer statements than parameters: the missing directions are free
        _, _, Vt = np.linalg.svd(J, full_matrices=True)
        s_floor = np.concatenate([s_floor, np.full(len(names) - s.size, s_floor.min() * 1e-3)])
    # a direction can move the parameters only until one leaves its range (the box [0, 1]): along
    # right singular vector v_k at most 1/max|v_k|, so its variance is capped at that squared
    reach = 1.0 / np.max(np.abs(Vt), axis=1)
    var_k = np.minimum(1.0 / s_floor ** 2, reach ** 2)
    cov = (Vt.T * var_k) @ Vt
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    col = np.linalg.norm(J, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    corr[~np.isfinite(corr)] = 0.0
    rows = []
    for i, p in enumerate(f.parameters):
        partners = [names[j] for j in range(len(names)) if j != i and abs(corr[i, j]) > corr_limit]
        if col[i] < 1e-6:
            why = "undetermined: no statement the fit uses depends on it"
        elif sd[i] > std_limit and partners:
            why = (f"undetermined alone (the statements allow it over more than {std_limit:.0%} of its "
                   f"range), determined in combination with {', '.join(partners)}: shipped as fitted")
        elif sd[i] > std_limit:
            why = f"undetermined: the statements allow it over more than {std_limit:.0%} of its range"
        elif partners:
            why = f"determined only in combination with {', '.join(partners)}"
        else:
            why = "determined"
        k = int(np.argmax(np.abs(J[:, i])))
        u_fit = (f.values[p.path] - p.lo) / (p.hi - p.lo)
        rows.append({"parameter": p.path, "sd_range": sd[i] if col[i] >= 1e-6 else math.inf,
                     "sd": sd[i] * (p.hi - p.lo) if col[i] >= 1e-6 else math.inf, "unit": p.unit,
                     "pinned_by": "" if why.startswith("undetermined:") else f.statements[k].name,
                     "at_bound": "low" if u_fit <= 1e-3 else "high" if u_fit >= 1 - 1e-3 else "",
                     "identifiability": why})
    return {"singular": singular, "parameters": pd.DataFrame(rows),
            "correlations": pd.DataFrame(corr, index=names, columns=names),
            "sensitivity": pd.DataFrame(J, index=[s.name for s in f.statements], columns=names)}


def determined(f: Fit, ident: dict[str, pd.DataFrame]) -> dict[str, float]:
    """The fitted values of the parameters the statements determine, alone or in combination.

    A parameter no statement fixes keeps the design value (it is not in the result); one fixed
    only together with another (e.g. the OSH's length and heat-transfer multiplier, which act
    through its conductance) keeps its fitted value, so that the combination the fit found is
    the one shipped.
    """
    t = ident["parameters"]
    keep = set(t.loc[~t["identifiability"].str.startswith("undetermined:"), "parameter"])
    return {k: v for k, v in f.values.items() if k in keep}


# ----------------------------------------------------------------------------- design points
#: the design-point outputs compared between the two sets (symbol, SI unit)
OUTPUTS = (("C_r", "N m"), ("P_engine", "W"), ("m_fuel", "kg/s"), ("m_ox", "kg/s"), ("T_ex", "K"),
           ("g_eox", "-"), ("g_deox", "-"), ("m_de", "kg/s"), ("p_sc", "Pa"), ("p_pcd", "Pa"),
           ("T_sc", "K"), ("T_cs", "K"), ("T_3", "K"), ("g_iox", "-"), ("Q_ox_s", "W"), ("Q_cd_s", "W"),
           ("P_comp", "W"), ("CLF", "-"))


def design_point_differences(design: Parameters, calibrated: Parameters,
                             points: Sequence[str] = ("max_power", "average_power", "min_power")
                             ) -> pd.DataFrame:
    """Every output of :data:`OUTPUTS` at the design points of both sets, and their difference.

    Each set at its own design points (:func:`design_points.operating_range`: the engine derate
    moves the full-load torque of the maximum-power point).  Columns: point, symbol, unit (SI),
    design, calibrated, difference (calibrated - design), relative difference.
    """
    from ..model import CryothermalModel
    from ..solvers.stationary import solve_stationary
    from .design_points import operating_range
    rows = []
    res = {}
    for tag, p in (("design", design), ("calibrated", calibrated)):
        model, rng = CryothermalModel(p), operating_range(p)
        for name in points:
            pt = rng[name]
            res[tag, name] = solve_stationary(model, pt["n"], pt["C_r"])
    for name in points:
        a, b = res["design", name], res["calibrated", name]
        for sym, unit in OUTPUTS:
            va, vb = float(a[sym]), float(b[sym])
            rows.append({"point": name, "symbol": sym, "unit": unit, "design": va, "calibrated": vb,
                         "difference": vb - va, "relative": (vb - va) / abs(va) if va else math.nan})
    return pd.DataFrame(rows)


# ----------------------------------------------------------------------------- tables and files
def fit_tables(f: Fit, ident: dict[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """``fitted`` (values against ranges) and ``residuals`` (per statement) tables."""
    t = ident["parameters"].set_index("parameter")
    fitted = pd.DataFrame([{"parameter": p.path, "unit": p.unit, "design": f.start[p.path],
                            "fitted": f.values[p.path], "range_lo": p.lo, "range_hi": p.hi,
                            "at_bound": t.loc[p.path, "at_bound"],
                            "identifiability": t.loc[p.path, "identifiability"],
                            "shipped": not t.loc[p.path, "identifiability"].startswith("undetermined:"),
                            "range_source": p.source} for p in f.parameters])
    res = pd.DataFrame([{"statement": s.name, "claim": s.claim, "unit": s.unit, "paper": s.paper,
                         "sigma": s.sigma, "design": m0, "fitted": m1, "residual_sigma": r, "what": s.text}
                        for s, m0, m1, r in zip(f.statements, f.model_start, f.model_fit, f.residuals)])
    return {"fitted": fitted, "residuals": res}


_ENGINE_KEYS = {"x_cool", "derate"}


def _set_key(text: str, section: str, key: str, value: float, comment: str) -> str:
    """`text` (a TOML file) with `key` of `[section]` set to `value`, a comment line after it."""
    head = re.search(rf"^\[{re.escape(section)}\]\s*$", text, re.M)
    if head is None:
        raise InputError(f"calibration: no section [{section}] in the parameter file")
    nxt = re.search(r"^\[", text[head.end():], re.M)
    end = head.end() + (nxt.start() if nxt else len(text) - head.end())
    body = text[head.end():end]
    m = re.search(rf"^({re.escape(key)}\s*=\s*)([^#\n]*?)(\s*#.*)?$", body, re.M)
    if m is None:
        raise InputError(f"calibration: no key {key} in [{section}]")
    pad = " " * len(m.group(1))
    line = f"{m.group(1)}{value:.6g}".ljust(len(m.group(1)) + len(m.group(2)))
    new = f"{line}{m.group(3) or ''}\n{pad}# {comment}"
    body = body[:m.start()] + new + body[m.end():]
    return text[:head.end()] + body + text[end:]


def calibrated_toml(values: dict[str, float], fitted_tbl: pd.DataFrame, cost: float,
                    base: Path = DESIGN_CASE, engine_map_name: str = "engine_map_paper_calibrated.toml"
                    ) -> tuple[str, str]:
    """The paper-calibrated parameter file and its engine map, as text.

    The design case's files with the fitted values of `values` set in place, each with a
    comment: calibrated jointly to the paper, its range, what pins it.
    """
    from ..io import read_toml
    text = base.read_text()
    emap_path = base.parent / read_toml(base, "parameter file")["engine"]["map"]
    etext = emap_path.read_text()
    info = fitted_tbl.set_index("parameter")
    for path, v in values.items():
        sec, key = path.split(".", 1)
        row = info.loc[path]
        note = (f"CALIBRATED jointly to the paper (cryothermal calibrate, cost {cost:.3g}): design "
                f"{row['design']:.4g}, range {row['range_lo']:g}-{row['range_hi']:g}; "
                f"{row['identifiability']}")
        if sec == "engine_map":
            etext = _set_key(etext, "closed_cycle", key, v, note)
        else:
            text = _set_key(text, sec, key, v, note)
    text = re.sub(r'^(map\s*=\s*)"engine_map\.toml"', rf'\1"{engine_map_name}"', text, count=1, flags=re.M)
    text = re.sub(r'^(name\s*=\s*)"[^"]*"', r'\1"paper-calibrated design case"', text, count=1, flags=re.M)
    header = ("# The design case with its unknown parameters fitted jointly to the paper's quantitative\n"
              "# statements (R1 -45 degC, R2 13-32 bar, R8 3.2-3.7, R10 450 degC, Table 1 12 kW) by\n"
              "# bounded least squares: `cryothermal calibrate --out DIR` writes this file again.  Only\n"
              "# the parameters the statements determine are changed; the others keep the design case's\n"
              "# values.  Claims R3-R7, R9, R11 were not used to fit (emergent).  The comment after a\n"
              "# changed value is the design case's reasoning for its own value; the CALIBRATED line\n"
              "# under it gives the fitted value's basis.\n")
    eheader = "# The engine map of the paper-calibrated case (paper_calibrated.toml); see its header.\n"
    return header + text, eheader + etext


def write_calibration(out: Path, f: Fit, ident: dict[str, pd.DataFrame], ship: Path | None = None,
                      table_format: str = "csv") -> dict:
    """Write the fit's tables and the paper-calibrated files into `out` (and `ship`, if given).

    The tables are in `table_format` (``csv``, ``parquet`` or ``netcdf``:
    :mod:`cryothermal.table_formats`); the returned dict maps each table's CSV name
    (``fitted.csv``, ...) to the file written.
    """
    from ..io import atomic_write_text
    from ..table_formats import check_format, write_table
    fmt = check_format(table_format, "table_format")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    tbl = fit_tables(f, ident)
    files = {}

    def csv(name, df, index=False):
        if fmt == "csv":
            atomic_write_text(out / name, df.to_csv(index=index, lineterminator="\n"))
            files[name] = out / name
        else:
            files[name] = write_table(df.reset_index() if index else df, out / name, fmt)

    csv("fitted.csv", tbl["fitted"])
    csv("residuals.csv", tbl["residuals"])
    csv("singular_values.csv", ident["singular"])
    csv("identifiability.csv", ident["parameters"])
    csv("correlations.csv", ident["correlations"], index=True)
    csv("sensitivity.csv", ident["sensitivity"], index=True)
    keep = determined(f, ident)
    main, emap = calibrated_toml(keep, tbl["fitted"], f.cost)
    for d in [out] + ([Path(ship)] if ship is not None else []):
        atomic_write_text(d / "paper_calibrated.toml", main)
        atomic_write_text(d / "engine_map_paper_calibrated.toml", emap)
    files["paper_calibrated.toml"] = out / "paper_calibrated.toml"
    try:
        from ..parameters import load_parameters
        cal = load_parameters(out / "paper_calibrated.toml")
        csv("design_points.csv", design_point_differences(f.params_start, cal))
    except CryothermalError as exc:  # a design point that does not solve: the fit is kept
        atomic_write_text(out / "design_points.txt", f"design points not compared: {exc}\n")
    atomic_write_text(out / "calibration.txt", summary(f, ident))
    files["calibration.txt"] = out / "calibration.txt"
    return files


def summary(f: Fit, ident: dict[str, pd.DataFrame]) -> str:
    """The fit as plain text: values against ranges, residuals, cost, identifiability."""
    tbl = fit_tables(f, ident)
    lines = [f"joint calibration: cost {f.cost:.4g} (0.5 sum of squared residuals in sigma) after "
             f"{f.nfev} model evaluations ({f.status})",
             f"fitted to: {', '.join(FITTED_CLAIMS)} and Table 1; held out (emergent): {', '.join(HELD_OUT)}",
             "", "parameter                     design      fitted      range             identifiability"]
    for r in tbl["fitted"].itertuples(index=False):
        lines.append(f"{r.parameter:<28} {r.design:<11.4g} {r.fitted:<11.4g} {r.range_lo:g}-{r.range_hi:g} "
                     f"{r.unit:<5} {r.at_bound and '(at ' + r.at_bound + ' bound) '}{r.identifiability}")
    lines += ["", "statement        claim    paper      design     fitted     residual [sigma]"]
    for r in tbl["residuals"].itertuples(index=False):
        lines.append(f"{r.statement:<16} {r.claim:<8} {r.paper:<10.4g} {r.design:<10.4g} {r.fitted:<10.4g} "
                     f"{r.residual_sigma:+.2f}")
    lines += ["", "singular values of the Jacobian: "
              + ", ".join(f"{v:.3g} ({m})" for v, m in zip(ident["singular"]["singular_value"],
                                                         ident["singular"]["mostly"]))]
    return "\n".join(lines) + "\n"


def calibrate(params: Parameters | None = None, max_nfev: int = MAX_NFEV, grid: dict | None = None,
              executor=None, log=None) -> tuple[Fit, dict[str, pd.DataFrame]]:
    """Fit the design case (or `params`) to the paper: the fit and its identifiability."""
    from ..parameters import design_case
    params = design_case() if params is None else params
    f = fit(params, max_nfev=max_nfev, grid=grid, executor=executor, log=log)
    return f, identifiability(f)


def load_paper_calibrated() -> Parameters:
    """The shipped paper-calibrated parameter set (``paper_calibrated.toml``)."""
    from ..parameters import load_parameters
    return load_parameters(DESIGN_CASE.parent / "paper_calibrated.toml")


__all__ = ["FITTED_CLAIMS", "FIT_PARAMETERS", "GRID", "HELD_OUT", "OUTPUTS", "STATEMENTS", "Fit",
           "FitParameter", "Statement", "calibrate", "calibrated_toml", "design_point_differences",
           "determined", "fit", "fit_tables", "identifiability", "load_paper_calibrated", "model_values",
           "run_map", "summary", "with_values", "write_calibration"]
