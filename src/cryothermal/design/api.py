"""``cryothermal.design.optimise``: from a mission to the lightest plant, in one call."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from .cache import EvaluationCache, problem_key
from .constraints import Limits
from .evaluate import evaluate
from .optimise import (
    MAXITER,
    POPSIZE,
    SEED,
    Evaluator,
    InfeasibleDesign,
    baseline_values,
    infeasible_message,
    make_problem,
    pareto,
    solve,
)
from .result import DesignResult
from .verify import sensitivity, verify, write_mission_file, write_params

#: file name of the best design's parameter set in the output folder
PARAMS_FILE = "design_params.toml"
#: file name of the mission with the best design's loads, naming :data:`PARAMS_FILE`
MISSION_FILE = "design_mission.toml"


def _baseline(problem) -> dict:
    """The design case on the mission, its loops checked whatever its other margins."""
    from dataclasses import replace

    from .constraints import describe, margins, scaled_violation
    ev = evaluate(replace(problem, loops=False), baseline_values(problem))
    if ev.get("legs") and problem.loops:
        from .evaluate import _legs, _loops, params_for
        params = params_for(problem, ev["values"])
        legs, points, models = _legs(problem, params, ev["values"])
        ev["loops"] = _loops(problem, legs, points, models)
        ev["margins"] = margins(ev, problem.limits)
        ev["violation"] = scaled_violation(ev["margins"])
        ev["feasible"] = ev["violation"] == 0.0
        ev["message"] = describe(ev["margins"])
    return ev


def optimise(mission, depth: float, *, objective: str = "mass", pareto_kind: str | None = None,
             params=None, fixed: dict | None = None, bounds: dict | None = None, limits: Limits | None = None,
             out_dir: str | Path | None = None, resume: bool = False, executor=None, progress=None,
             verify_design: bool = True, with_sensitivity: bool = True, loops: bool = True,
             popsize: int = POPSIZE, maxiter: int = MAXITER, seed: int = SEED) -> DesignResult:
    """The lightest (``objective="mass"``) or smallest (``"volume"``) plant that flies `mission`.

    Parameters
    ----------
    mission : Mission, str or Path
        The mission, its TOML file or a shipped mission's name.
    depth : float
        Rating depth of the vessels [m]; 0: rated for the atmosphere inside a pressure hull.
    pareto_kind : {"depth", "energy"}, optional
        Also an epsilon-constraint Pareto front: mass against the depth rating or the useful energy.
    params : Parameters, str or Path, optional
        The base plant (default: the mission's parameter set, the design case).
    fixed, bounds : dict, optional
        Variables held at a value, or given narrower bounds (SI; :mod:`.variables`).
    limits : Limits, optional
        The constraints' limits (:class:`.constraints.Limits`).
    out_dir : str or Path, optional
        Where the checkpoints (and the best design's parameter file) go; needed for `resume`.
    resume : bool
        Read back the evaluations a run of the same problem left in `out_dir`.
    executor : Executor, str or int, optional
        :func:`cryothermal.studies.executor.make_executor` (default: a process pool on every core).
    progress : bool or str, optional
        Progress bar: ``"auto"`` (a terminal), ``"always"``, ``"never"``.
    verify_design : bool
        Re-fly the best design's mission in time (:func:`.verify.verify`, about a minute).
    with_sensitivity : bool
        Finite-difference sensitivity of the optimum's mass to each free variable.
    loops : bool
        Check the loops' stability margins (at every leg's operating point).
    popsize, maxiter, seed : int
        Differential evolution's population per free variable, generations and seed.

    Raises
    ------
    InfeasibleDesign
        No design satisfies every constraint: the message names the binding one(s) and by how much.
    """
    problem = make_problem(mission, depth, objective=objective, params=params, fixed=fixed, bounds=bounds,
                           limits=limits, loops=loops)
    base = _baseline(problem)
    r = solve(problem, out_dir=out_dir, resume=resume, executor=executor, progress=progress,
              popsize=popsize, maxiter=maxiter, seed=seed)
    best = r["best"]
    if not best.get("feasible"):
        raise InfeasibleDesign(infeasible_message(problem, best))
    run = {k: r[k] for k in ("message", "nit", "computed", "reused", "loaded", "wall_time")}
    res = DesignResult(problem, best, base, np.asarray(r["x"]), run, r["evaluations"])
    if with_sensitivity:
        from ..studies.executor import make_executor
        path = None if out_dir is None else Path(out_dir) / "sensitivity.jsonl"
        ex = make_executor(executor)
        ev = Evaluator(problem, EvaluationCache(path, problem_key(problem), resume), ex)
        try:
            res.sensitivity_rows = sensitivity(ev, res.x, best)
        finally:
            if ex is not executor:
                ex.close()
    if pareto_kind:
        res.pareto_rows = pareto(problem, pareto_kind, out_dir=out_dir, resume=resume, executor=executor,
                                 progress=progress, seed=seed)
    folder = Path(out_dir) if out_dir is not None else Path(tempfile.mkdtemp(prefix="design-"))
    res.params_file = str(write_params(problem, best, folder / PARAMS_FILE))
    res.mission_file = str(write_mission_file(problem, best, res.params_file, folder / MISSION_FILE))
    if verify_design:
        res.verification = verify(problem, best, res.mission_file, progress=progress)
    return res


__all__ = ["InfeasibleDesign", "optimise"]
