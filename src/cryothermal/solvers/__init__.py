"""Solvers of the plant model: stationary (and, later, time integration)."""

from .stationary import StationaryResult, solve_stationary

__all__ = ["StationaryResult", "solve_stationary"]
