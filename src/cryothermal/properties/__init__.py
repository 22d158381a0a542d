"""Property layer: pure fluids (tables of CoolProp's HEOS, or HEOS itself), mixtures (Dalton),
combustion of the fuel."""

from . import mixtures
from .combustion import Fuel
from .fluids import (
           PATHS,
           SPECIES,
           CoolPropFluids,
           Fluids,
           GasState,
           SatState,
           default_fluids,
           default_path,
           make_fluids,
           set_default_path,
)

__all__ = ["PATHS", "SPECIES", "CoolPropFluids", "Fluids", "Fuel", "GasState", "SatState",
           "default_fluids", "default_path", "make_fluids", "mixtures", "set_default_path"]
