"""How robust each claim is to what we do not know: ``cryothermal robustness``.

The parameters of ours that the paper does not give (the uncertain ones of
:data:`cryothermal.studies.calibration.PARAMETERS`: compressor efficiency,
engine heat rejection, OSH length and heat-transfer multiplier, the vessels'
heat-leak conductances, the separator's approach, the sea-water temperature,
the engine's closed-cycle derate) are drawn together over their plausible
ranges by a Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube`, its seed
recorded).  Each sample goes through the whole claims evaluation
(:func:`cryothermal.studies.claims.evaluate_claims`): an f sweep at the min-
and max-power points, the operating map and the paper's variant's map, on a
grid coarser than the report's (:data:`GRID`).  The result, per claim, is the
fraction of samples in which it holds (and is partly / not reproduced / not
evaluable); for the key outputs (full-load and minimum-power CLF, the range
of T_sc and of p_sc over the map, LOX used per kWh of useful energy), their
spread and the parameters that drive it (Spearman rank correlations,
:func:`scipy.stats.spearmanr`).

All the points of all samples run as one batch on the studies' executor
(:mod:`cryothermal.studies.executor`) with a checkpoint
(:mod:`cryothermal.studies.checkpoint`), so an interrupted run resumes where
it stopped (``resume=True``, ``--resume``).
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import qmc, spearmanr

from ..parameters import Parameters, design_case
from . import validate as check
from .calibration import apply, sampled
from .claim_tools import VERDICTS
from .claims import evaluate_claims
from .defaults import DEFAULT_VARIANT
from .defaults import ROBUSTNESS_GRID as GRID
from .defaults import ROBUSTNESS_SAMPLES as SAMPLES
from .defaults import ROBUSTNESS_SEED as SEED
from .executor import Executor
from .sweeps import f_grid, plan_map, plan_sweep_f, run_plans, speed_grid
from .tables import ok

#: the key outputs: name, SI unit, display unit, factor to it, meaning
OUTPUTS = (
    ("CLF_full", "-", "%", 100.0, "CLF at the maximum-power point (full load, rated speed), f of the case"),
    ("CLF_min_power", "-", "%", 100.0, "CLF at the minimum-power point (2.5 kW useful), f of the case"),
    ("T_sc_lo", "K", "degC", None, "lowest T_sc over the map"),
    ("T_sc_hi", "K", "degC", None, "highest T_sc over the map"),
    ("p_sc_lo", "Pa", "bar", 1e-5, "lowest p_sc over the map"),
    ("p_sc_hi", "Pa", "bar", 1e-5, "highest p_sc over the map"),
    ("LOX_per_E_max", "kg/J", "kg/kWh", 3.6e6, "LOX used per useful energy at maximum power"),
    ("LOX_per_E_min", "kg/J", "kg/kWh", 3.6e6, "LOX used per useful energy at minimum power"),
)
CLAIM_IDS = tuple(f"R{i}" for i in range(1, 12))


@dataclass
class RobustnessResult:
    """Samples, their verdicts and outputs, and the summaries."""

    samples: pd.DataFrame  # one row per sample: parameters, verdict per claim, key outputs
    claims: pd.DataFrame  # per claim: fraction of samples per verdict
    outputs: pd.DataFrame  # per output: spread and Spearman correlation with each parameter
    points: pd.DataFrame  # every point of every sample
    seed: int = SEED
    grid: dict = field(default_factory=dict)
    seconds: float = 0.0
    checkpoint: dict | None = None

    @property
    def interrupted(self) -> bool:
        return bool(self.points.attrs.get("interrupted", False))


def draw_samples(count: int = SAMPLES, seed: int = SEED) -> pd.DataFrame:
    """`count` Latin-hypercube samples of the uncertain parameters (columns by path, SI units)."""
    count = check.count("samples", count, "number of samples", 2)
    seed = check.count("seed", seed, "seed of the Latin hypercube", 0, 2**32 - 1)
    us = sampled()
    unit = qmc.LatinHypercube(d=len(us), seed=seed).random(count)
    x = qmc.scale(unit, [u.lo for u in us], [u.hi for u in us])
    df = pd.DataFrame(x, columns=[u.path for u in us])
    df.insert(0, "sample", np.arange(count))
    return df


def _rows(draws: pd.DataFrame):
    """(sample number, {path: value}) of each sample."""
    paths = [c for c in draws.columns if c != "sample"]
    for i, vals in zip(draws["sample"], draws[paths].to_numpy(float)):
        yield int(i), dict(zip(paths, (float(v) for v in vals)))


def _plans(params: Parameters, draws: pd.DataFrame, grid: dict) -> dict[str, list]:
    plans: dict[str, list] = {}
    f = sorted(set(grid["f"]) | {params.case.f})
    for i, values in _rows(draws):
        p = apply(params, values)
        tag = f"sample {i}"
        plans[f"{tag}|sweep"] = plan_sweep_f(p, f, case=tag)
        plans[f"{tag}|map"] = plan_map(p, list(grid["speeds"]), torque_count=grid["torque_count"], case=tag)
        var = p.replace(**{k: dict(v) for k, v in DEFAULT_VARIANT.items()})
        plans[f"{tag}|variant"] = plan_map(var, list(grid["speeds"]), torque_count=grid["torque_count"],
                                           case=f"{tag} variant")
    return plans


def _at(sweep: pd.DataFrame, point: str, f: float) -> pd.Series | None:
    g = ok(sweep)
    g = g[(g["point"] == point) & np.isclose(g["f_set"], f)]
    return None if len(g) == 0 else g.iloc[0]


def key_outputs(params: Parameters, sweep: pd.DataFrame, map_df: pd.DataFrame) -> dict[str, float]:
    """The key outputs of one sample (SI units; NaN where the point did not solve)."""
    out = dict.fromkeys((o[0] for o in OUTPUTS), np.nan)
    eta = params.mission.eta_gen
    for point, sfx in (("max_power", "full"), ("min_power", "min_power")):
        r = _at(sweep, point, params.case.f)
        if r is not None:
            out[f"CLF_{sfx}"] = float(r["CLF"])
            out["LOX_per_E_max" if point == "max_power" else "LOX_per_E_min"] = float(
                r["m_ox"] / (r["P_engine"] * eta))
    g = ok(map_df)
    if len(g):
        out.update(T_sc_lo=float(g["T_sc"].min()), T_sc_hi=float(g["T_sc"].max()),
                   p_sc_lo=float(g["p_sc"].min()), p_sc_hi=float(g["p_sc"].max()))
    return out


def failing(note: str) -> str:
    """The parts of a claim's note that are not reproduced ('' if none)."""
    m = re.search(r"not reproduced: (.*?)(?:\. |\.$|$)", note or "")
    return m.group(1) if m else ""


def _pattern(part: str) -> str:
    """A failing part without the sample's own numbers: value groups dropped, lone numbers as '#'.

    The paper's numbers stay: ``(paper: ...)`` groups, ranges ``a-b`` and limits written ``13%``.
    """
    text = re.sub(r"\((?!paper)[^)]*\)", "", part)
    bits = re.split(r"(\(paper:[^)]*\))", text)
    num = r"(?<![\d.-])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\d%.-])"
    return " ".join("".join(b if b.startswith("(paper") else re.sub(num, "#", b) for b in bits).split())


def _most_often(texts: pd.Series) -> str:
    """The failing part seen most often over the samples, and in how many."""
    parts = [_pattern(p) for t in texts if t for p in re.split(r"; (?=[a-zA-Z_])", t)]
    if not parts:
        return ""
    c = pd.Series(parts).value_counts()
    return f"{c.index[0]} ({int(c.iloc[0])} of {len(texts)} samples)"


def _summaries(samples: pd.DataFrame, paths: Sequence[str]) -> tuple[pd.DataFrame, pd.DataFrame]:
    rows = []
    for cid in CLAIM_IDS:
        v = samples[cid]
        rows.append({"claim": cid, **{k.replace(" ", "_"): float((v == k).mean()) for k in VERDICTS},
                     "samples": int(len(v)),
                     "most_often_not_reproduced": _most_often(samples[f"{cid} fails"])})
    claims = pd.DataFrame(rows)
    rows = []
    for name, unit, *_ in OUTPUTS:
        y = samples[name].to_numpy(float)
        good = np.isfinite(y)
        row = {"output": name, "unit": unit, "solved": int(good.sum())}
        if good.sum() >= 3:
            row.update(p5=np.percentile(y[good], 5), p50=np.median(y[good]), p95=np.percentile(y[good], 95),
                       min=y[good].min(), max=y[good].max())
            for p in paths:
                rho = spearmanr(samples[p].to_numpy(float)[good], y[good]).statistic
                row[f"rho {p}"] = float(rho)
        rows.append(row)
    return claims, pd.DataFrame(rows)


def run_robustness(params: Parameters | None = None, samples: int = SAMPLES, seed: int = SEED, *,
                   grid: dict | None = None, executor: Executor | str | int | None = None,
                   progress: bool | str | None = None, checkpoint: str | Path | None = None,
                   resume: bool = False, retry_failed: bool = False) -> RobustnessResult:
    """The robustness study: every sample through the whole claims evaluation.

    Parameters
    ----------
    params : Parameters, optional
        The parameter set whose uncertain values are drawn (design case by default).
    samples, seed : int
        Number of Latin-hypercube samples and the seed of the hypercube.
    grid : dict, optional
        ``f`` (sweep values), ``speeds`` [rpm] and ``torque_count`` of each sample (:data:`GRID`).
    executor, progress, checkpoint, resume, retry_failed
        As in :func:`cryothermal.studies.sweeps.run_plans`.
    """
    t0 = time.perf_counter()
    params = design_case() if params is None else params
    grid = {**GRID, **(grid or {})}
    grid = {"f": tuple(f_grid(values=grid["f"])), "speeds": tuple(speed_grid(params, grid["speeds"])),
            "torque_count": check.count("torque_count", grid["torque_count"], "number of torque levels", 3)}
    draws = draw_samples(samples, seed)
    plans = _plans(params, draws, grid)
    tables = run_plans(plans, executor, progress, "robustness", checkpoint=checkpoint, resume=resume,
                       retry_failed=retry_failed)
    paths = [c for c in draws.columns if c != "sample"]
    rows = []
    for i, values in _rows(draws):
        tag = f"sample {i}"
        sw, mp, vm = (tables[f"{tag}|{k}"] for k in ("sweep", "map", "variant"))
        cs = evaluate_claims(sw, mp, vm, None)
        p = apply(params, values)
        rows.append({"sample": i, **values,
                     **{c.id: c.verdict for c in cs}, **{f"{c.id} fails": failing(c.note) for c in cs},
                     **key_outputs(p, sw, mp),
                     "points_ok": int(sum(len(ok(t)) for t in (sw, mp, vm))),
                     "points": int(sum(len(t) for t in (sw, mp, vm)))})
    sdf = pd.DataFrame(rows)
    claims, outputs = _summaries(sdf, paths)
    points = pd.concat(list(tables.values()), ignore_index=True)
    points.attrs["interrupted"] = any(t.attrs.get("interrupted") for t in tables.values())
    first = next(iter(tables.values()))
    return RobustnessResult(sdf, claims, outputs, points, seed, grid, time.perf_counter() - t0,
                            first.attrs.get("checkpoint"))


__all__ = ["CLAIM_IDS", "GRID", "OUTPUTS", "SAMPLES", "SEED", "RobustnessResult", "draw_samples",
           "key_outputs", "run_robustness"]
