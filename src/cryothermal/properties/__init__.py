"""Property layer: pure fluids (CoolProp), mixtures (Dalton), combustion of the fuel."""

from . import mixtures
from .combustion import Fuel
from .fluids import SPECIES, CoolPropFluids, Fluids, GasState, SatState, default_fluids

__all__ = ["SPECIES", "CoolPropFluids", "Fluids", "Fuel", "GasState", "SatState",
           "default_fluids", "mixtures"]
