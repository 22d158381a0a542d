"""The engine's operating range and the design points of the paper's AUV case.

* **rated** point: the map's maximum shaft power, ``max_n C_max(n) n``.
* **max_power** point: the rated point (full load at rated speed); its useful
  power is the paper's 12 kW peak (Table 1) within the map's accuracy.
* **min_power** point: the paper's minimum continuous power (2.5 kW useful,
  Table 1) at the lowest map speed, where the engine is most efficient at
  part load: shaft power ``P_useful_min / eta_gen``.
* **average_power** point: 7.5 kW useful (Table 1) at the speed midway in the map.
"""

from __future__ import annotations

import numpy as np

from ..parameters import Parameters
from ..plant import engine
from ..units import RPM


def _point_at_power(p: Parameters, n: float, P_shaft: float) -> dict:
    C = P_shaft / (n * RPM)
    engine.check_torque(p.engine_map, n, C)
    return {"n": n, "C_r": C, "P_engine": P_shaft}


def operating_range(p: Parameters) -> dict:
    """Speeds, full-load torques and the design points (rpm, N m, W).

    Returns
    -------
    dict
        ``n``, ``C_max``, ``C_min``, ``P_max`` lists over the tabulated speeds, and
        ``rated``, ``max_power``, ``min_power``, ``average_power`` points.
    """
    em = p.engine_map
    n = [float(v) for v in em.n]
    C_max = [engine.C_max(em, v) for v in n]
    C_min = [engine.C_min(em, v) for v in n]
    P_max = [c * v * RPM for c, v in zip(C_max, n)]
    k = int(np.argmax(P_max))
    rated = {"n": n[k], "C_r": C_max[k], "P_engine": P_max[k]}
    eta = p.mission.eta_gen
    mid = 0.5 * (n[0] + n[-1])
    return {
        "n": n, "C_max": C_max, "C_min": C_min, "P_max": P_max,
        "derate": em.derate, "V_d": em.V_d, "map": em.source,
        "rated": rated,
        "max_power": dict(rated),
        "min_power": _point_at_power(p, n[0], p.mission.P_useful_min / eta),
        "average_power": _point_at_power(p, mid, p.mission.P_useful_average / eta),
    }


def paper_variant(p: Parameters) -> Parameters:
    """The design case turned into the paper's R9 variant (see defaults.PAPER_VARIANT_CHANGES)."""
    from .defaults import DEFAULT_VARIANT
    return p.replace(case={"name": "paper variant: f 1.12, closed loop at 2 bar", **DEFAULT_VARIANT["case"]},
                     **{k: v for k, v in DEFAULT_VARIANT.items() if k != "case"})
