"""Time one stationary point (and one right-hand-side evaluation of the 12-state model).

Run: ``python benchmarks/bench_point.py [--repeat N] [--backend HEOS|BICUBIC&HEOS]``.
Prints the median time per point and per model evaluation, and their ratio,
all measured in this one run (the machines are shared: compare ratios).
"""

from __future__ import annotations

import argparse
import statistics
import time

import cryothermal as ct
from cryothermal.properties import CoolPropFluids
from cryothermal.studies.design_points import operating_range


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--backend", default="HEOS")
    a = ap.parse_args()
    params = ct.design_case()
    model = ct.CryothermalModel(params, CoolPropFluids(a.backend))
    d = operating_range(params)
    pts = [d["max_power"], d["min_power"], d["average_power"]]
    ct.solve_stationary(model, pts[0]["n"], pts[0]["C_r"])  # warm-up
    t_point = []
    for _ in range(a.repeat):
        for p in pts:
            t0 = time.perf_counter()
            r = ct.solve_stationary(model, p["n"], p["C_r"])
            t_point.append(time.perf_counter() - t0)
    t_eval = []
    for _ in range(a.repeat * 3):
        t0 = time.perf_counter()
        model.evaluate(r.x, r.inputs, m_ox_guess=r["m_ox"])
        t_eval.append(time.perf_counter() - t0)
    tp, te = statistics.median(t_point), statistics.median(t_eval)
    print(f"backend {a.backend}: stationary point {tp * 1e3:.1f} ms (median of {len(t_point)}), "
          f"model evaluation {te * 1e3:.1f} ms, ratio {tp / te:.1f} evaluations per point; "
          f"goal 20 ms per point")


if __name__ == "__main__":
    main()
