"""Speed of ``cryothermal design``: evaluations per second and wall time of the shipped runs.

    PYTHONPATH=src python benchmarks/bench_design.py evals            # quasi-static evaluations / s
    PYTHONPATH=src python benchmarks/bench_design.py single DEPTH     # shipped single-objective run
    PYTHONPATH=src python benchmarks/bench_design.py single DEPTH Ti-6Al-4V   # the material held
    PYTHONPATH=src python benchmarks/bench_design.py pareto depth     # Pareto front (mass vs rating)

Goals on the 2-core machine: the single-objective design of the ``design`` mission within
5 minutes, the Pareto front within 30 (both resumable).  The single run prints the best
design's mass against the paper's design case sized for the same mission, its wall time and
the time-domain verification's figures.
"""

from __future__ import annotations

import sys
import tempfile
import time

import numpy as np


def evals(n: int = 40) -> None:
    """Serial evaluations of random designs (one process), warm."""
    from cryothermal.design.evaluate import evaluate
    from cryothermal.design.optimise import make_problem
    pb = make_problem("design", 6000.0)
    rng = np.random.default_rng(0)
    lo = np.array([b[0] for b in pb.space.bounds()])
    hi = np.array([b[1] for b in pb.space.bounds()])
    evaluate(pb, pb.space.values(pb.space.default_vector()))  # warm
    Z = lo + rng.random((n, len(lo))) * (hi - lo)
    t = time.perf_counter()
    feas = sum(bool(evaluate(pb, pb.space.values(z)).get("feasible")) for z in Z)
    dt = time.perf_counter() - t
    print(f"quasi-static mission: {n} random designs in {dt:.1f} s, {n / dt:.2f} evaluations/s in one "
          f"process ({feas} feasible)")


def single(depth: float, material: str | None = None) -> None:
    """The shipped single-objective run (with sensitivity and the time-domain verification)."""
    from cryothermal.design import optimise
    t = time.perf_counter()
    fixed = {"vessels.material": material} if material else None
    with tempfile.TemporaryDirectory() as d:
        res = optimise("design", depth, out_dir=d, progress=False, fixed=fixed)
    wall = time.perf_counter() - t
    print(res.summary())
    print(f"  wall: optimiser {res.run['wall_time']:.1f} s, whole call (baseline, sensitivity, "
          f"verification) {wall:.1f} s")


def pareto(kind: str) -> None:
    """The Pareto front of the design mission (no verification)."""
    from cryothermal.design import optimise
    t = time.perf_counter()
    with tempfile.TemporaryDirectory() as d:
        res = optimise("design", 6000.0, pareto_kind=kind, out_dir=d, progress=False, verify_design=False,
                       with_sensitivity=False)
    wall = time.perf_counter() - t
    print(res.pareto[["level", "M_system", "e_system", "material", "feasible", "wall_time"]].to_string())
    print(f"  wall: {wall:.1f} s")


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "evals"
    if what == "evals":
        evals()
    elif what == "single":
        single(float(sys.argv[2]) if len(sys.argv) > 2 else 6000.0,
               sys.argv[3] if len(sys.argv) > 3 else None)
    elif what == "pareto":
        pareto(sys.argv[2] if len(sys.argv) > 2 else "depth")
    else:
        sys.exit(f"bench_design: unknown case {what!r}; allowed: evals, single, pareto")
