"""Time of the design mission (80 h of running, 600 kWh) and of its sizing.

    PYTHONPATH=src python benchmarks/bench_mission.py [MISSION]

Prints the wall time of the run and of the sizing, the integrator's counts
and the mission's main figures.
"""

from __future__ import annotations

import sys
import time

from cryothermal.missions.report import evaluate
from cryothermal.missions.run import run_mission


def main(name: str = "design") -> None:
    t0 = time.perf_counter()
    res = run_mission(name, progress=False)
    t1 = time.perf_counter()
    ev = evaluate(res)
    t2 = time.perf_counter()
    st, f = res.sims[0].trajectory.stats, res.final
    print(f"mission '{res.mission.name}': {res.status}, {res.t_end / 3600:.4g} h simulated")
    print(f"  run {t1 - t0:.1f} s ({st.get('method')}, {st.get('n_steps')} steps, {st.get('n_eval')} "
          f"evaluations), sizing {t2 - t1:.2f} s")
    print(f"  useful {f['E_useful'] / 3.6e6:.2f} kWh, fuel {f['M_fuel_burnt']:.1f} kg, "
          f"LOX {f['M_ox_evap']:.1f} kg")
    for mat, by in ev["systems"].items():
        print(f"  {mat:<10} {by['atmosphere']['e_system']:.0f} Wh/kg (atmosphere), "
              f"{by['depth']['e_system']:.0f} Wh/kg ({by['depth']['rating']})")
    print(f"  R12: {ev['claim'].verdict}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
