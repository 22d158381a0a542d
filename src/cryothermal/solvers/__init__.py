"""Solvers of the plant model: stationary (:mod:`.stationary`) and time integration (:mod:`.dynamic`)."""

from .dynamic import PlantODE, Schedule, SimulationStopped, Trajectory, integrate
from .stationary import StationaryResult, solve_stationary

__all__ = ["PlantODE", "Schedule", "SimulationStopped", "StationaryResult", "Trajectory", "integrate",
           "solve_stationary"]
