"""Solvers of the plant model: stationary (:mod:`.stationary`) and time integration
(:mod:`.dynamic`, integrators in :mod:`.integrators`).

Names are loaded on first use, so that the integrator registry can be read
without importing the model.
"""

import importlib

_WHERE = {"PlantODE": ".dynamic", "Schedule": ".dynamic", "SimulationStopped": ".dynamic",
          "Trajectory": ".dynamic", "integrate": ".dynamic", "StationaryResult": ".stationary",
          "solve_stationary": ".stationary"}


def __getattr__(name):
    if name in _WHERE:
        return getattr(importlib.import_module(_WHERE[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["PlantODE", "Schedule", "SimulationStopped", "StationaryResult", "Trajectory", "integrate",
           "solve_stationary"]
