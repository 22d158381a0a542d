"""The energy system's mass and specific energy, for the two ratings of the paper's R12.

:func:`size_system` takes what a mission needs (:class:`Needs`: reactants
loaded, products stored, the highest pressures, the machinery's ratings, the
useful energy delivered) and returns the vessels (:mod:`.sizing`), the
machinery's masses from the scaling laws of :data:`EQUIPMENT`, the mass
breakdown, the displaced water (buoyancy) and the specific energies.
"""

from __future__ import annotations

from dataclasses import dataclass

from .sizing import MATERIALS, P_ATM, RHO_SEA, Material, pressure_at, vessel

#: ullage of the LOX dewar, fraction of the liquid volume [-]: cryogenic tanks are filled to
#: about 90 % to leave room for the liquid's expansion and flash (10 %, assumed from practice)
ULLAGE_LOX = 0.10
#: ullage of the fuel and water tanks [-] (5 %, assumed)
ULLAGE_LIQUID = 0.05
#: design pressure / highest pressure reached in the run [-]: the relief valve's set pressure
#: sits 10 % above the operating maximum (ASME VIII-1 UG-134 allows up to the MAWP)
P_MARGIN = 1.10
#: gap between a dewar's inner vessel and its vacuum jacket [m]: 25 mm of multilayer insulation
MLI_GAP = 0.025
#: internal design pressure of the (vented) fuel and water tanks, absolute [Pa] (assumed)
P_TANK = 2.0e5
#: packing density of the machinery inside its pressure enclosure [kg/m3] (assumed: engine,
#: compressor, exchangers and electronics fill about a third of a box at ~2 t/m3)
PACKING = 600.0

#: machinery masses: (kg per unit, basis of the unit, source or reasoning)
EQUIPMENT = {
    "engine": (5.0, "kg per kW of rated shaft power",
               "small twin-cylinder water-cooled Diesels of 8-15 kW weigh 4-6 kg/kW dry (makers' data "
               "sheets of the class, e.g. 50-65 kg at 10-13 kW); assumed 5"),
    "generator": (1.5, "kg per kW of rated shaft power",
                  "permanent-magnet alternator with rectifier, 1-2 kg/kW at 3000 rpm; assumed 1.5"),
    "compressor and motor": (20.0, "kg per kW of the highest compressor power",
                             "two-stage reciprocating gas compressor with its electric motor, "
                             "15-25 kg/kW at 1 kW; assumed 20"),
    "exchangers and separator": (40.0, "kg (fixed)",
                                 "post-cooler, OSH, evaporator coil, spray separator, OMM and piping "
                                 "for ~13 kW; assumed 40 kg"),
    "electronics": (1.0, "kg per kW of rated shaft power",
                    "control computer and power conversion beyond the generator's rectifier, "
                    "~1 kg/kW; assumed"),
}


@dataclass(frozen=True)
class Needs:
    """What a mission asks of the vessels and machinery (SI).

    Attributes
    ----------
    E_useful : float
        Useful energy delivered [J].
    M_fuel0, M_lox0 : float
        Fuel and liquid O2 loaded [kg].
    M_co2 : float
        Liquid CO2 stored at the end [kg].
    M_H2O : float
        Water drained and stored at the end [kg].
    rho_fuel, rho_lox, rho_co2 : float
        Densities: fuel at sea temperature, LOX saturated at the vessel pressure,
        liquid CO2 at the vessel's final temperature [kg/m3].
    p_so_max, p_sc_max : float
        Highest LOX and CO2 vessel pressures of the run, absolute [Pa].
    V_g : float
        Vapour space of the CO2 vessel [m3].
    P_rated : float
        Engine rated shaft power [W].
    P_comp_max : float
        Highest compressor electric power [W].
    """

    E_useful: float
    M_fuel0: float
    M_lox0: float
    M_co2: float
    M_H2O: float
    rho_fuel: float
    rho_lox: float
    rho_co2: float
    p_so_max: float
    p_sc_max: float
    V_g: float
    P_rated: float
    P_comp_max: float

    @property
    def reactants(self) -> float:
        """Reactants loaded [kg]."""
        return self.M_fuel0 + self.M_lox0


def equipment_masses(needs: Needs) -> dict[str, float]:
    """Machinery masses [kg] by the scaling laws of :data:`EQUIPMENT`."""
    basis = {"engine": needs.P_rated / 1e3, "generator": needs.P_rated / 1e3,
             "compressor and motor": needs.P_comp_max / 1e3, "exchangers and separator": 1.0,
             "electronics": needs.P_rated / 1e3}
    return {k: EQUIPMENT[k][0] * basis[k] for k in EQUIPMENT}


def _dewar(name: str, V: float, mat: Material, p_int: float, p_ext: float, gap: float = MLI_GAP) -> list:
    """Inner vessel for the internal pressure and its vacuum jacket for the outside pressure
    (`gap` [m]: the insulation between them)."""
    inner = vessel(f"{name} (inner)", V, mat, p_int=p_int)
    R_j = inner.R + max(inner.t_cyl, inner.t_head) + gap
    from .sizing import _SHAPE
    jacket = vessel(f"{name} (vacuum jacket)", _SHAPE * R_j ** 3, mat, p_ext=p_ext)
    return [inner, jacket]


def vessels_for(needs: Needs, mat: Material, depth: float | None,
                machinery_mass: float, gaps: tuple[float, float] = (MLI_GAP, MLI_GAP)) -> list:
    """Every vessel; `depth` None: rated for the atmosphere, else for that depth [m];
    `gaps` [m]: insulation of the LOX dewar and of the CO2 vessel."""
    p_out = P_ATM if depth is None else pressure_at(depth)
    dp_ext = p_out if depth is not None else 0.0
    V_lox = needs.M_lox0 / needs.rho_lox * (1.0 + ULLAGE_LOX)
    V_co2 = needs.M_co2 / needs.rho_co2 + needs.V_g
    V_fuel = needs.M_fuel0 / needs.rho_fuel * (1.0 + ULLAGE_LIQUID)
    V_h2o = needs.M_H2O / 1000.0 * (1.0 + ULLAGE_LIQUID)
    out = _dewar("LOX dewar", V_lox, mat, P_MARGIN * needs.p_so_max - P_ATM, p_out, gaps[0])
    out += _dewar("CO2 vessel", V_co2, mat, P_MARGIN * needs.p_sc_max - P_ATM, p_out, gaps[1])
    out.append(vessel("fuel tank", V_fuel, mat, p_int=P_TANK - P_ATM, p_ext=dp_ext))
    out.append(vessel("water tank", V_h2o, mat, p_int=P_TANK - P_ATM, p_ext=dp_ext))
    if depth is not None:
        out.append(vessel("machinery enclosure", machinery_mass / PACKING, mat, p_ext=dp_ext))
    return out


def size_system(needs: Needs, material: str = "Ti-6Al-4V", depth: float | None = None,
                gaps: tuple[float, float] = (MLI_GAP, MLI_GAP)) -> dict:
    """Mass breakdown, buoyancy and specific energy of the energy system.

    Parameters
    ----------
    needs : Needs
    material : str
        Vessel material (:data:`~.sizing.MATERIALS`).
    depth : float or None
        None: equipment rated for the atmosphere inside a pressure hull (a);
        a depth [m]: vessels rated for it (b).
    gaps : (float, float)
        Insulation between inner vessel and vacuum jacket of the LOX dewar and the
        CO2 vessel [m] (default :data:`MLI_GAP` each).

    Returns
    -------
    dict
        ``vessels`` (list of Vessel), ``masses`` {item: kg}, ``M_system`` [kg],
        ``V_displaced`` [m3] (outside volume of the depth-rated vessels; 0 for (a),
        whose buoyancy is the hull's), ``buoyancy`` [kg] (displaced water less mass,
        positive floats), ``e_system`` and ``e_reactants`` [Wh/kg].
    """
    mat = MATERIALS[material]
    eq = equipment_masses(needs)
    M_mach = sum(eq.values())
    ves = vessels_for(needs, mat, depth, M_mach, gaps)
    masses = {"fuel": needs.M_fuel0, "LOX": needs.M_lox0, **eq}
    masses.update({v.name: v.mass for v in ves})
    M = sum(masses.values())
    V_out = sum(v.V_out for v in ves if "inner" not in v.name) if depth is not None else 0.0
    E_Wh = needs.E_useful / 3600.0
    return {"vessels": ves, "masses": masses, "M_system": M, "V_displaced": V_out,
            "buoyancy": RHO_SEA * V_out - M if depth is not None else float("nan"),
            "e_system": E_Wh / M, "e_reactants": E_Wh / needs.reactants,
            "rating": "atmosphere" if depth is None else f"{depth:g} m", "material": material}


def depth_curve(needs: Needs, material: str, depths) -> list[dict]:
    """Specific energy of the depth-rated system against the rating depth [m]."""
    return [{"depth_rating": float(d), **{k: v for k, v in size_system(needs, material, float(d)).items()
                                           if k in ("M_system", "e_system", "buoyancy")}}
            for d in depths]
