"""Missions and sizing: a whole AUV mission in time, the vessels and masses it needs,
and the energy system's specific energy (the paper's claim R12).

* :mod:`.mission`: mission files (legs, inventories, vessel rating), the loader;
* :mod:`.operating`: a useful power on the engine's operating line (speed, torque);
* :mod:`.run`: the mission as a scenario, run in time; inventories and energies;
* :mod:`.sizing`: vessels (pressure-vessel code and buckling), equipment masses,
  specific energy against depth rating;
* :mod:`.claim`: R12 judged, and the alternatives' specific energies;
* :mod:`.report`: the HTML report and CSV tables of a mission.
"""

from .mission import Leg, Mission, example_names, load_mission, mission_from_dict


def __getattr__(name):
    # the run and the sizing import the model (CoolProp) only when asked for
    if name in ("run_mission", "MissionResult", "mission_scenario"):
        from . import run
        return getattr(run, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["Leg", "Mission", "MissionResult", "example_names", "load_mission", "mission_from_dict",
           "mission_scenario", "run_mission"]
