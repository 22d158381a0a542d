"""Combustion of the diesel surrogate: stoichiometry and heating value.

The surrogate is a hydrocarbon C_x H_y burnt completely,
``C_x H_y + (x + y/4) O2 -> x CO2 + (y/2) H2O``.  n-Dodecane (C12H26) gives
Bf = 0.892 kg of CO2 per kg of O2, the paper's value for Diesel fuel
(section 4, eq. 2).  Masses per kg of fuel follow from the atomic masses
(IUPAC 2013 conventional values).
"""

from __future__ import annotations

from dataclasses import dataclass

#: Atomic masses [kg/mol], IUPAC conventional values.
M_C = 12.011e-3
M_H = 1.008e-3
M_O = 15.999e-3


@dataclass(frozen=True)
class Fuel:
    """A C_x H_y fuel.

    Parameters
    ----------
    x_C : float
        Carbon atoms per molecule [-].
    y_H : float
        Hydrogen atoms per molecule [-].
    LHV : float
        Lower heating value at 25 degC, water as vapour [J/kg].
    """

    x_C: float
    y_H: float
    LHV: float

    @property
    def M(self) -> float:
        """Molar mass [kg/mol]."""
        return self.x_C * M_C + self.y_H * M_H

    @property
    def a_O2(self) -> float:
        """kg of O2 burnt per kg of fuel."""
        return (self.x_C + self.y_H / 4.0) * 2 * M_O / self.M

    @property
    def b_CO2(self) -> float:
        """kg of CO2 formed per kg of fuel."""
        return self.x_C * (M_C + 2 * M_O) / self.M

    @property
    def c_H2O(self) -> float:
        """kg of H2O formed per kg of fuel."""
        return self.y_H / 2.0 * (2 * M_H + M_O) / self.M

    @property
    def Bf(self) -> float:
        """kg of CO2 formed per kg of O2 burnt (the paper's Bf, eq. 2)."""
        return self.b_CO2 / self.a_O2
