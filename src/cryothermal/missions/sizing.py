"""Vessels and masses of the energy system, from a mission's inventories.

Wall thickness of each vessel (a cylinder of length L = D between two
hemispherical heads):

* internal pressure: ASME Boiler and Pressure Vessel Code, Section VIII
  Division 1, UG-27: cylinder (circumferential stress)
  ``t = P R / (S E - 0.6 P)``, sphere (hemispherical head)
  ``t = P R / (2 S E - 0.2 P)``, R the inside radius, S the allowable stress,
  E the joint efficiency;
* external pressure, sphere: elastic buckling (Zoelly 1915; Timoshenko and
  Gere, *Theory of Elastic Stability*, 2nd ed. 1961, sec. 11.7)
  ``p_cr = 2 E (t/R)^2 / sqrt(3 (1 - nu^2))`` times a knock-down factor, and
  membrane yield ``p_y = 2 sigma_y t / R``;
* external pressure, cylinder: von Mises' collapse in the approximation of
  Windenburg and Trilling (Trans. ASME 56, 1934, 819-825)
  ``p_cr = 2.42 E (t/D)^2.5 / ((1 - nu^2)^0.75 (L/D - 0.45 (t/D)^0.5))``, not
  below the long-tube value of Bresse ``2 E (t/D)^3 / (1 - nu^2)``, times a
  knock-down factor, and hoop yield ``p_y = sigma_y t / R``.

Under external pressure the collapse pressure must reach the safety factor
times the pressure at the rating depth.  The two designs of the paper (R12):

(a) equipment rated for the atmosphere inside a pressure hull: the vessels
    carry their internal pressure only (a vacuum jacket carries 1 atm);
(b) vessels rated for the depth: each vessel, and one enclosure around the
    machinery, also carries the sea pressure at the rating depth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

#: gravity [m/s2] and sea water density [kg/m3] (UNESCO 1981 at 35 psu, 2 degC and ~300 bar
#: averages 1040; at the surface 1027; we take 1030 for the pressure and the buoyancy)
G = 9.80665
RHO_SEA = 1030.0
P_ATM = 101325.0


@dataclass(frozen=True)
class Material:
    """A vessel material (SI).  ``S`` is the allowable stress for internal pressure."""

    name: str
    rho: float
    E: float
    nu: float
    sigma_y: float
    sigma_u: float
    S: float
    source: str


def _asme_S(sigma_y: float, sigma_u: float) -> float:
    """Allowable stress on the ASME VIII-1 basis (since 1999): min(UTS/3.5, 2/3 yield) [Pa]."""
    return min(sigma_u / 3.5, 2.0 * sigma_y / 3.0)


MATERIALS = {
    "Ti-6Al-4V": Material("Ti-6Al-4V", 4430.0, 113.8e9, 0.342, 880e6, 950e6, _asme_S(880e6, 950e6),
                          "grade 5 annealed: ASM Aerospace Specification Metals data sheet "
                          "(also MMPDS): rho 4.43 g/cm3, E 113.8 GPa, nu 0.342, yield 880, UTS 950 MPa"),
    "HY-100": Material("HY-100", 7850.0, 207e9, 0.30, 689.5e6, 793e6, _asme_S(689.5e6, 793e6),
                       "quenched and tempered submarine-hull steel, MIL-S-16216: yield >= 100 ksi "
                       "(689.5 MPa); UTS 115 ksi typical; E 207 GPa, nu 0.30, 7.85 g/cm3 of steel"),
    # No ASME Division 1 rules cover composites; Section X (fibre-reinforced plastic
    # vessels) uses a design factor of 5 on the ultimate strength, used here for S.
    "CFRP": Material("CFRP", 1550.0, 55e9, 0.30, 500e6, 500e6, 500e6 / 5.0,
                     "carbon/epoxy (T700-class fibre) filament-wound, quasi-isotropic in the shell: "
                     "rho 1.55 g/cm3, E 55 GPa, compressive strength 500 MPa (typical, 400-700; "
                     "Graham, Composite Structures 32, 1995, 331-343, composite pressure hulls)"),
}

#: knock-down on the classical buckling pressure of a sphere [-]: machined near-perfect
#: spheres reach 0.7-0.9 of it (Krenzke and Kiernan, AIAA J. 1(12), 1963); we take 0.7
KD_SPHERE = 0.7
#: knock-down on the Windenburg-Trilling pressure of a cylinder [-]: the external-pressure
#: charts of ASME VIII-1 (UG-28) rest on 80 % of the theoretical elastic collapse pressure
KD_CYLINDER = 0.8
#: collapse pressure / pressure at the rating depth [-]: deep submersibles are designed for a
#: collapse depth 1.5 times the operating depth (1.25-2 across rules and navies)
SF_COLLAPSE = 1.5
#: joint efficiency of UG-27 [-]: seamless or fully radiographed butt welds (UW-12)
E_JOINT = 1.0
#: least wall [m]: UG-16(b), 1/16 in (1.6 mm) for shells and heads
T_MIN = 1.6e-3
#: nozzles, flanges, supports and fittings as a fraction of the shell's mass [-] (assumed, 10-25 %)
FITTINGS = 0.15


def pressure_at(depth: float) -> float:
    """Absolute sea pressure at `depth` [m] [Pa] (hydrostatic, constant density)."""
    return P_ATM + RHO_SEA * G * depth


def t_cylinder_internal(P: float, R: float, S: float, E: float = E_JOINT) -> float:
    """UG-27(c)(1): cylinder wall [m] for internal gauge pressure `P` [Pa], inside radius `R` [m].

    Valid for P <= 0.385 S E (thin shells); beyond it the code sends to Appendix 1-2.
    """
    if P > 0.385 * S * E:
        raise InputError(f"internal pressure {P:g} Pa is beyond UG-27(c)(1)'s range; allowed "
                         f"<= 0.385 S E = {0.385 * S * E:g} Pa")
    return P * R / (S * E - 0.6 * P)


def t_sphere_internal(P: float, R: float, S: float, E: float = E_JOINT) -> float:
    """UG-27(d): spherical shell or hemispherical head wall [m] for internal gauge pressure `P` [Pa].

    Valid for P <= 0.665 S E; beyond it the code sends to Appendix 1-3.
    """
    if P > 0.665 * S * E:
        raise InputError(f"internal pressure {P:g} Pa is beyond UG-27(d)'s range; allowed "
                         f"<= 0.665 S E = {0.665 * S * E:g} Pa")
    return P * R / (2.0 * S * E - 0.2 * P)


def p_sphere_buckling(E: float, nu: float, t: float, R: float, kd: float = KD_SPHERE) -> float:
    """Elastic buckling pressure of a sphere [Pa] (Zoelly; Timoshenko and Gere 11.7), knocked down."""
    return kd * 2.0 * E * (t / R) ** 2 / math.sqrt(3.0 * (1.0 - nu * nu))


def p_cylinder_buckling(E: float, nu: float, t: float, D: float, L: float, kd: float = KD_CYLINDER) -> float:
    """Collapse pressure of a cylinder between stiff ends [Pa] (Windenburg-Trilling, Bresse), knocked down."""
    r = t / D
    wt = 2.42 * E * r ** 2.5 / ((1.0 - nu * nu) ** 0.75 * (L / D - 0.45 * math.sqrt(r)))
    long = 2.0 * E * r ** 3 / (1.0 - nu * nu)
    return kd * max(wt, long)


def _solve_t(ok, t_hi: float) -> float:
    """Least wall [m] in [T_MIN, t_hi] for which ``ok(t)`` holds (bisection to 1e-7 m)."""
    lo, hi = T_MIN, t_hi
    if ok(lo):
        return lo
    while not ok(hi):
        hi *= 2.0
    while hi - lo > 1e-7:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


def t_sphere_external(p: float, R: float, mat: Material, sf: float = SF_COLLAPSE) -> float:
    """Sphere wall [m] that collapses (buckling or yield) at `sf` times the external pressure `p` [Pa]."""
    return _solve_t(lambda t: min(p_sphere_buckling(mat.E, mat.nu, t, R),
                                  2.0 * mat.sigma_y * t / R) >= sf * p, 0.01 * R)


def t_cylinder_external(p: float, R: float, L: float, mat: Material, sf: float = SF_COLLAPSE) -> float:
    """Cylinder wall [m] that collapses (buckling or yield) at `sf` times the external pressure `p` [Pa]."""
    return _solve_t(lambda t: min(p_cylinder_buckling(mat.E, mat.nu, t, 2.0 * R, L),
                                  mat.sigma_y * t / R) >= sf * p, 0.01 * R)


@dataclass(frozen=True)
class Vessel:
    """A sized vessel: cylinder of length L = D between hemispherical heads.

    Attributes
    ----------
    name : str
    V : float
        Inside volume [m3].
    R : float
        Inside radius [m].
    t_cyl, t_head : float
        Walls of the cylinder and the heads [m].
    mass : float
        Shell mass with fittings [kg].
    V_out : float
        Outside (displaced) volume [m3].
    governs : str
        What set the wall ("internal", "external", "minimum").
    """

    name: str
    V: float
    R: float
    t_cyl: float
    t_head: float
    mass: float
    V_out: float
    governs: str


#: inside volume of the vessel shape per R^3: cylinder L = 2R (2 pi R^3) and a sphere (4/3 pi R^3)
_SHAPE = 2.0 * math.pi + 4.0 / 3.0 * math.pi


def vessel(name: str, V: float, mat: Material, p_int: float = 0.0, p_ext: float = 0.0) -> Vessel:
    """Size a vessel of inside volume `V` [m3] for internal and external gauge pressures [Pa].

    The wall is the larger of the UG-27 wall for `p_int` and the collapse wall
    for `p_ext` (an empty vessel at depth, or a vacuum jacket), separately for
    the cylinder and the heads; never below UG-16(b)'s minimum.
    """
    R = (V / _SHAPE) ** (1.0 / 3.0)
    L = 2.0 * R
    t_ci = t_cylinder_internal(p_int, R, mat.S) if p_int > 0 else 0.0
    t_hi = t_sphere_internal(p_int, R, mat.S) if p_int > 0 else 0.0
    t_ce = t_cylinder_external(p_ext, R, L, mat) if p_ext > 0 else 0.0
    t_he = t_sphere_external(p_ext, R, mat) if p_ext > 0 else 0.0
    t_c, t_h = max(t_ci, t_ce, T_MIN), max(t_hi, t_he, T_MIN)
    governs = ("minimum" if max(t_ci, t_ce) < T_MIN else "external" if t_ce > t_ci else "internal")
    Ro_c, Ro_h = R + t_c, R + t_h
    shell = (math.pi * (Ro_c ** 2 - R ** 2) * L + 4.0 / 3.0 * math.pi * (Ro_h ** 3 - R ** 3))
    V_out = math.pi * Ro_c ** 2 * L + 4.0 / 3.0 * math.pi * Ro_h ** 3
    return Vessel(name, V, R, t_c, t_h, shell * mat.rho * (1.0 + FITTINGS), V_out, governs)
