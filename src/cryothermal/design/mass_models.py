"""Mass models the design adds to the mission sizing (:mod:`cryothermal.missions.system`).

* **Insulation** of the two dewars: a multilayer-insulation (MLI) blanket of
  thickness ``t`` between the inner vessel and its vacuum jacket.  Its
  conductance is ``UA = k_eff A / t (1 + f_pen)`` and its mass ``rho_MLI A t``.
  The effective conductivity is the design case's: ``[co2_vessel] UA_leak`` =
  0.03 W/K through the sizing's 25 mm gap (``MLI_GAP``) on the design mission's
  CO2 vessel (3.5 m2 inside) gives k_eff = 2.1e-4 W/(m K).  That is 2-10 times
  the blanket alone in the laboratory (0.02-0.1 mW/(m K) at high vacuum for
  30-60 layers: Fesmire and Johnson, Cryogenics 89, 2018, 58-75): the design
  case books its supports and piping in the same conductance, and so does this
  model, which therefore over-states the gain of a thicker blanket a little.
* **Exchangers**: the OSH tubes (AISI 304) and the evaporator coil (PTFE)
  change mass with their geometry; the sizing's fixed 40 kg of "exchangers and
  separator" holds the design case's, so the difference is booked.
* **Compressor**: the sizing books 20 kg per kW of the highest compressor power;
  at a given power a machine of larger swept volume is a larger frame of the
  same family, so that mass is scaled by ``V_sw / V_sw,case``.
"""

from __future__ import annotations

import math

from ..missions.sizing import _SHAPE
from ..missions.system import MLI_GAP

#: effective conductivity of the as-built insulation with supports and piping [W/(m K)]:
#: the design case's 0.03 W/K x 25 mm / 3.52 m2 (see the module docstring)
K_EFF = 0.03 * MLI_GAP / 3.52
#: extra conductance of the LOX dewar's four cryogenic penetrations against the CO2 vessel's two [-]:
#: the design case's 0.0337 / 0.03 - 1 ([lox_vessel] UA_leak note)
F_PEN_LOX = 0.0337 / 0.03 - 1.0
#: bulk density of the MLI blanket [kg/m3]: double-aluminised polyester film 6.4 um (8.9 g/m2 at
#: 1.39 g/cm3) with a polyester net spacer (~6 g/m2) at 24 layers/cm is 15 g/m2 x 2400 layers/m
#: = 36 kg/m3; 50 with the blanket's stand-offs and jacketing (assumed)
RHO_MLI = 50.0
#: AISI 304 density [kg/m3] (ASM handbook: 8.0 g/cm3)
RHO_STEEL = 8000.0
#: PTFE density [kg/m3] (2.2 g/cm3, typical of sintered PTFE)
RHO_PTFE = 2200.0
#: wall of the OSH's outer tube [m] (assumed equal to the inner tube's 0.5 mm)
OSH_SHELL_WALL = 0.5e-3


def inside_area(V: float) -> float:
    """Inside area [m2] of the sizing's vessel (cylinder L = D between hemispheres) of volume `V` [m3]."""
    R = (V / _SHAPE) ** (1.0 / 3.0)
    return 8.0 * math.pi * R * R


def insulation_UA(A: float, t: float, lox: bool) -> float:
    """Heat-leak conductance [W/K] of a dewar of inside area `A` [m2] with `t` [m] of MLI."""
    return K_EFF * A / t * (1.0 + (F_PEN_LOX if lox else 0.0))


def insulation_mass(A: float, t: float) -> float:
    """Mass [kg] of `t` [m] of MLI on `A` [m2] (outer area growth neglected: t << R)."""
    return RHO_MLI * A * t


def osh_mass(osh) -> float:
    """Tube mass of the OSH [kg]: inner tubes and outer (annulus) tubes of AISI 304."""
    ring = (osh.D_o ** 2 - osh.D_i ** 2) + ((osh.D_s + 2 * OSH_SHELL_WALL) ** 2 - osh.D_s ** 2)
    return RHO_STEEL * osh.n_tubes * osh.L * math.pi / 4.0 * ring


def coil_mass(ev) -> float:
    """Mass of the evaporator coil's PTFE tube [kg]."""
    return RHO_PTFE * ev.L * math.pi / 4.0 * (ev.D_o ** 2 - ev.D_i ** 2)


def exchanger_delta(params, case) -> float:
    """Mass of the OSH and coil of `params` less those of the design case `case` [kg]."""
    new = osh_mass(params.osh) + coil_mass(params.evaporator)
    return new - osh_mass(case.osh) - coil_mass(case.evaporator)
