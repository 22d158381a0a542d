"""Scenarios of the time-domain simulation: input signals, TOML files, shipped examples.

``load_scenario("torque_step")`` reads a shipped example by name;
``load_scenario("my_run.toml")`` reads a file.  The file layout is in
:mod:`cryothermal.experiments.scenario`.
"""

from .scenario import (
    EXAMPLES,
    INPUTS,
    Scenario,
    SolverOptions,
    example_names,
    example_path,
    load_scenario,
    scenario_from_dict,
)
from .signals import Signal

__all__ = ["EXAMPLES", "INPUTS", "Scenario", "Signal", "SolverOptions", "example_names",
           "example_path", "load_scenario", "scenario_from_dict"]
