"""The lightest (or smallest) design: SciPy's differential evolution on the quasi-static mission.

Why :func:`scipy.optimize.differential_evolution` and not pymoo's NSGA-II:

* no new dependency (SciPy is one already);
* bounds, integer and categorical variables (``integrality``) and nonlinear
  constraints (``NonlinearConstraint``, Lampinen's feasibility rules: a
  feasible design beats an infeasible one, two infeasible ones compare by
  their violation) out of the box;
* deterministic for a seed, which is what makes ``--resume`` exact: the run
  started again asks for the same vectors in the same order, and the
  checkpoint (:mod:`.cache`) answers every one it holds;
* its population is evaluated in batches (``vectorized=True``, one batch per
  generation), which map onto the studies' executors
  (:mod:`cryothermal.studies.executor`: a process pool, Dask), and the
  constraints of a batch come from the same evaluations as the objective.
  DE's own ``workers=`` would parallelise the objective only and evaluate the
  constraints again in this process; the batch does both at once.

A Pareto front (mass against the depth rating or against the useful energy)
is an epsilon-constraint sweep (:func:`pareto`): one single-objective run per
level, each started from the previous level's best.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..missions.mission import MAX_DEPTH, Mission, load_mission
from ..parameters import Parameters, load_parameters
from ..text import range_text
from .cache import EvaluationCache, problem_key
from .constraints import CONSTRAINTS, Limits, describe
from .evaluate import Problem, evaluate, objective_value, reference_areas
from .variables import by_name, design_space

#: the shipped run: population per free variable, generations, convergence tolerance, seed.
#: 4 x 17 = 68 designs a generation and 10 generations (~750 evaluations) fit the 5-minute goal
#: on two cores at ~0.25 s an evaluation
POPSIZE, MAXITER, TOL, SEED = 4, 10, 0.005, 1
OBJECTIVES = ("mass", "volume")
#: value given to DE for a design whose mission could not be evaluated (no operating point)
BIG = 1.0e9


class InfeasibleDesign(InputError):
    """No design of the space satisfies every constraint; the message names the binding one."""


def _task(item):
    """One evaluation in a worker: ``(problem, values) -> evaluation``."""
    problem, values = item
    return evaluate(problem, values)


class Evaluator:
    """Evaluates design vectors in batches on an executor, through the cache.

    Parameters
    ----------
    problem : Problem
    cache : EvaluationCache
    executor : Executor
    progress : ProgressBar or None
    """

    def __init__(self, problem: Problem, cache: EvaluationCache, executor, progress=None):
        self.problem, self.cache, self.executor, self.progress = problem, cache, executor, progress
        self.own = False

    def batch(self, Z: np.ndarray) -> list[dict]:
        """The evaluations of the rows of `Z` (S, N), computing only those not cached."""
        Z = np.atleast_2d(Z)
        out: list = [self.cache.get(z) for z in Z]
        todo = [i for i, ev in enumerate(out) if ev is None]
        uniq: dict = {}
        from .cache import vector_key
        for i in todo:
            uniq.setdefault(vector_key(Z[i]), i)
        items = [(self.problem, self.problem.space.values(Z[i])) for i in uniq.values()]
        rows = list(uniq.values())
        for done in self.executor.imap_unordered(_task, items):
            if done.error is not None:
                raise done.error
            self.cache.put(Z[rows[done.index]], done.result)
        return [self.cache.store[vector_key(z)] for z in Z]

    def objective(self, X: np.ndarray) -> np.ndarray:
        """DE's vectorised objective: X (N, S) -> (S,)."""
        evs = self.batch(np.asarray(X).T)
        return np.array([min(objective_value(self.problem, ev), BIG) for ev in evs])

    def constraints(self, X: np.ndarray) -> np.ndarray:
        """DE's vectorised constraints: X (N, S) -> (M, S) scaled margins (>= 0 holds)."""
        evs = self.batch(np.asarray(X).T)
        out = np.zeros((len(CONSTRAINTS), len(evs)))
        for j, ev in enumerate(evs):
            m = ev.get("margins", {})
            for i, c in enumerate(CONSTRAINTS):
                v = m.get(c.name, 0.0)
                out[i, j] = 0.0 if v is None or math.isnan(v) else max(v / c.scale, -1e6)
        return out


def _best_index(evs: list, problem: Problem) -> int:
    """The feasible evaluation of least objective, else the least violating one."""
    feas = [i for i, ev in enumerate(evs) if ev.get("feasible")]
    if feas:
        return min(feas, key=lambda i: objective_value(problem, evs[i]))
    return min(range(len(evs)), key=lambda i: evs[i].get("violation", math.inf))


def run_de(ev: Evaluator, popsize: int = POPSIZE, maxiter: int = MAXITER, seed: int = SEED,
           x0: np.ndarray | None = None) -> dict:
    """One differential-evolution run of the problem; returns the best evaluation and DE's record."""
    from scipy.optimize import NonlinearConstraint, differential_evolution
    sp = ev.problem.space
    if not sp.free:
        best = ev.batch(np.zeros((1, 0)))[0]
        return {"best": best, "x": np.zeros(0), "message": "every variable fixed: one evaluation",
                "nit": 0}
    nlc = NonlinearConstraint(ev.constraints, 0.0, np.inf)
    gen = [0]

    def tick(*_a, **_k):
        gen[0] += 1
        if ev.progress is not None:
            ev.progress.set(gen[0], f"generation {gen[0]}/{maxiter}, {ev.cache.computed} computed, "
                                    f"{ev.cache.reused} reused")
        return False

    lo = np.array([b[0] for b in sp.bounds()])
    hi = np.array([b[1] for b in sp.bounds()])
    x0 = sp.default_vector() if x0 is None else np.clip(x0, lo, hi)
    res = differential_evolution(ev.objective, sp.bounds(), constraints=(nlc,), integrality=sp.integrality(),
                                 vectorized=True, updating="deferred", rng=seed, popsize=popsize,
                                 maxiter=maxiter, tol=TOL, polish=False, x0=x0, init="latinhypercube",
                                 callback=tick)
    # the best of every design evaluated (DE's own answer is among them)
    keys = list(ev.cache.store)
    evs = [ev.cache.store[k] for k in keys]
    i = _best_index(evs, ev.problem)
    z = np.array([float(x) for x in keys[i].split(",")]) if keys[i] else np.zeros(0)
    return {"best": evs[i], "x": z, "message": str(res.message), "nit": int(res.nit)}


#: the variables that change only the sizing (not the plant): their least feasible value is known
SLACK = ("margins.lox", "margins.fuel", "margins.co2_ullage", "vessels.p_sc_rating")


def tightened(problem: Problem, ev: dict, z: np.ndarray) -> np.ndarray:
    """`z` with the free sizing-only variables (:data:`SLACK`) at their least feasible values.

    The reactant margins at the reserve, the CO2 ullage that just holds the final liquid at the
    warmest leg's T_sc, the CO2 vessel rating at 1.1 x the highest p_sc (each inside its bounds,
    a hair above the limit so the margin is not negative by round-off).  These variables leave
    the plant's points unchanged, so the tightened design differs only in its vessels and loads;
    differential evolution gets close to these values only slowly.
    """
    sp, lim = problem.space, problem.limits
    z = np.array(z, float)
    if not ev.get("legs"):
        return z
    V_g = problem.params.co2_vessel.V_g
    want = {"margins.lox": lim.reserve + 1e-9, "margins.fuel": lim.reserve + 1e-9,
            "vessels.p_sc_rating": 1.10 * max(leg["p_sc"] for leg in ev["legs"]) * (1.0 + 1e-9)}
    u = ev["values"].get("margins.co2_ullage") or 0.0
    # V_co2 - V_g = (1 + u) V_end (the final liquid at the last leg's T_sc); the need is V_warm
    # (at the warmest leg's): the least u is V_warm / V_end - 1
    V_end = (ev["V_co2"] - V_g) / (1.0 + u)
    want["margins.co2_ullage"] = (ev["V_co2_needed"] - V_g) / V_end * (1.0 + 1e-9) - 1.0
    for j, v in enumerate(sp.free):
        if v.name in want:
            z[j] = float(np.clip(want[v.name], v.lo, v.hi))
    return z


def check_depth(depth, m: Mission) -> float | None:
    """The rating of ``--depth``: 0 is the atmosphere (inside a pressure hull), else at least the
    deepest leg [m]."""
    from ..errors import as_number
    d = as_number("--depth", depth, "m")
    deepest = max(leg.depth for leg in m.legs)
    if d == 0.0:
        return None
    if not deepest <= d <= MAX_DEPTH:
        raise InputError(f"--depth = {d:g} m is out of range; allowed 0 (vessels inside a pressure hull) "
                         f"or {range_text(deepest, MAX_DEPTH, unit='m')} (the mission's deepest leg is "
                         f"{deepest:g} m)")
    return d


def make_problem(mission, depth: float, *, objective: str = "mass",
                 params: Parameters | str | Path | None = None,
                 fixed: dict | None = None, bounds: dict | None = None, limits: Limits | None = None,
                 loops: bool = True, check: bool = True) -> Problem:
    """The design problem of a mission (a Mission, a file or a shipped name) at the rating `depth` [m]."""
    m = mission if isinstance(mission, Mission) else load_mission(mission)
    if objective not in OBJECTIVES:
        raise InputError(f"--objective = {objective!r} is not allowed; allowed: {', '.join(OBJECTIVES)}")
    rating = check_depth(depth, m) if check else (None if depth == 0 else float(depth))
    p = params if isinstance(params, Parameters) else load_parameters(params or m.parameters)
    space = design_space(fixed or {}, bounds)
    return Problem(m, p, rating, space, objective, limits or Limits(), loops, reference_areas(m))


def baseline_values(problem: Problem) -> dict:
    """The paper's design case sized for the mission: the parameter set's plant, the mission's
    loads and material, the sizing's own CO2 rating (1.1 x the highest p_sc) and no CO2 ullage."""
    v = {x.name: x.default for x in by_name().values()}
    for name in v:
        sec, key = name.split(".", 1)
        if hasattr(problem.params, sec):
            v[name] = getattr(getattr(problem.params, sec), key)
    v.update({"margins.lox": None, "margins.fuel": None, "margins.co2_ullage": 0.0,
              "vessels.p_sc_rating": None, "vessels.material": problem.mission.material})
    return v


def infeasible_message(problem: Problem, ev: dict) -> str:
    """The statement of a problem with no feasible design: the least-violating design's constraints."""
    rating = "the atmosphere (pressure hull)" if problem.depth is None else f"{problem.depth:g} m"
    what = ev.get("message") if ev.get("n_failed") else describe(ev.get("margins", {}))
    return (f"no design flies the mission '{problem.mission.name}' rated for {rating}: the least-violating "
            f"design found has {what}")


def timed(fn, *a, **k):
    """``(result, wall time [s])`` of a call."""
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def scaled_mission(m: Mission, factor: float) -> Mission:
    """The mission with every leg's duration times `factor` (its useful energy too) and loads scaled."""
    legs = tuple(replace(leg, duration=leg.duration * factor) for leg in m.legs)
    return replace(m, legs=legs, M_lox0=m.M_lox0 * factor, M_fuel0=m.M_fuel0 * factor,
                   name=f"{m.name} x{factor:g}")


def _evaluator(problem: Problem, out_dir, stem: str, resume: bool, executor, progress, total: int):
    from ..progress import ProgressBar
    from ..studies.executor import make_executor
    path = None if out_dir is None else Path(out_dir) / f"{stem}.jsonl"
    cache = EvaluationCache(path, problem_key(problem), resume)
    bar = ProgressBar(total, f"design {stem}", progress)
    ev = Evaluator(problem, cache, make_executor(executor), bar)
    ev.own = ev.executor is not executor  # an executor given by the caller stays open
    return ev


def solve(problem: Problem, *, out_dir=None, stem: str = "checkpoint", resume: bool = False, executor=None,
          progress=None, popsize: int = POPSIZE, maxiter: int = MAXITER, seed: int = SEED,
          x0=None) -> dict:
    """Single-objective run of `problem`, checkpointed in ``out_dir/<stem>.jsonl``.

    Returns
    -------
    dict
        ``best`` (evaluation), ``x`` (vector), ``message``, ``nit``, ``computed``, ``reused``,
        ``loaded`` (evaluations read from the checkpoint), ``wall_time`` [s], ``evaluations``
        (every evaluation of the run).
    """
    ev = _evaluator(problem, out_dir, stem, resume, executor, progress, maxiter)
    t = time.perf_counter()
    try:
        out = run_de(ev, popsize, maxiter, seed, x0)
        if out["best"].get("legs") and len(out["x"]):
            z = tightened(problem, out["best"], out["x"])
            cand = ev.batch(z[None, :])[0]
            old = out["best"]
            better = cand.get("feasible") and (not old.get("feasible") or
                                               objective_value(problem, cand) < objective_value(problem, old))
            if better:
                out.update(best=cand, x=z, message=out["message"] + "; sizing margins tightened")
    finally:
        ev.progress.close()
        if ev.own:
            ev.executor.close()
    out.update(computed=ev.cache.computed, reused=ev.cache.reused, loaded=ev.cache.loaded,
               wall_time=time.perf_counter() - t, evaluations=list(ev.cache.store.values()))
    return out


#: levels of the epsilon-constraint sweeps: depth ratings [m] (0: inside a pressure hull) and
#: factors on the mission's leg durations (its useful energy)
PARETO_DEPTHS = (0.0, 2000.0, 4000.0, 6000.0, 8000.0)
PARETO_ENERGY = (0.5, 0.75, 1.0, 1.5, 2.0)
#: generations of each level (started from the neighbour's best, its sizing margins tightened):
#: five levels of 6 x 68 evaluations fit the 30-minute goal with the single run before them
PARETO_MAXITER = 5


def pareto(problem: Problem, kind: str, *, out_dir=None, resume: bool = False, executor=None,
           progress=None, levels=None, maxiter: int = PARETO_MAXITER, seed: int = SEED) -> list[dict]:
    """Epsilon-constraint sweep: the least mass at each depth rating or useful energy.

    ``kind = "depth"``: each level is a rating (the mission's legs' depths are then not binding:
    the front says what each rating costs); ``"energy"``: each level scales the legs' durations.
    Each level is a single-objective run (mass) started from the previous level's best.
    """
    if kind not in ("depth", "energy"):
        raise InputError(f"--pareto = {kind!r} is not allowed; allowed: depth, energy")
    levels = levels or (PARETO_DEPTHS if kind == "depth" else PARETO_ENERGY)
    rows, x0 = [], None
    for k, lv in enumerate(levels):
        if kind == "depth":
            pb = replace(problem, depth=None if lv == 0 else float(lv), objective="mass")
        else:
            m = scaled_mission(problem.mission, lv)
            pb = replace(problem, mission=m, areas=reference_areas(m), objective="mass")
        r = solve(pb, out_dir=out_dir, stem=f"pareto-{kind}-{k:02d}", resume=resume, executor=executor,
                  progress=progress, maxiter=maxiter, seed=seed, x0=x0)
        b = r["best"]
        x0 = r["x"] if b.get("feasible") else x0
        rows.append({"level": lv, "kind": kind, "depth_rating": 0.0 if pb.depth is None else pb.depth,
                     "E_useful": pb.mission.E_useful, "M_system": b.get("M_system"),
                     "V_system": b.get("V_system"), "e_system": b.get("e_system"),
                     "feasible": b.get("feasible"),
                     "material": b["values"].get("vessels.material"), "binding": b.get("message", ""),
                     "wall_time": r["wall_time"], "computed": r["computed"], "reused": r["reused"]})
    return rows
