"""Pure-fluid properties: the one interface between the plant and an equation of state.

Every plant block asks for fluid properties only through a :class:`Fluids`
object, so a faster backend (a tabulated one, say) can replace the default
without touching the plant code.  The default wraps CoolProp's Helmholtz
equations of state: Span & Wagner (1996) for CO2, Schmidt & Wagner (1985) for
O2 and IAPWS-95 for H2O.

Enthalpy reference
------------------
Each species' enthalpy is shifted so that it is zero for the **ideal gas at
298.15 K**.  With that common reference the lower heating value of the fuel
(water as vapour, 25 degC) closes the engine energy balance, and every energy
balance written with these enthalpies is independent of CoolProp's own
per-fluid reference states.  Entropies are CoolProp's (only differences at
fixed composition are used).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..errors import InputError, PropertyDomainError

#: CoolProp's module, imported by the first :class:`CoolPropFluids` (importing it takes seconds)
CP = None

#: Species the plant handles.
SPECIES = ("O2", "CO2", "H2O")
#: Universal gas constant [J/(kmol K)]: CODATA 2018.
R_UNIVERSAL = 8314.462618
#: Temperature of the enthalpy reference (ideal gas) [K].
T_REF = 298.15
#: Pressure low enough to stand for the ideal-gas limit [Pa].
P_IDEAL = 1.0


#: the reason of the PropertyDomainError of a non-physical input (both property paths)
NON_PHYSICAL = "non-physical input (T <= 0 K, p <= 0 Pa or not a number)"


def physical(positive: tuple = (), finite: tuple = ()) -> bool:
    """Whether a property call's inputs are physical: each of `positive` (temperatures [K],
    pressures [Pa]) a positive finite number, each of `finite` (enthalpies [J/kg]) finite.

    A solver's trial step can ask for T <= 0 K, p <= 0 Pa or NaN: no equation of state has
    such a state, and both property paths raise :class:`PropertyDomainError` for it (CoolProp
    itself answers some of them with numbers: saturation at T <= 0 K, liquid at p < 0 Pa).
    """
    return all(0.0 < v < math.inf for v in positive) and all(-math.inf < v < math.inf for v in finite)


@dataclass(frozen=True)
class GasState:
    """Single-phase properties at (T, p) from one equation-of-state update.

    Attributes
    ----------
    h : float
        Specific enthalpy (ideal gas at 298.15 K = 0) [J/kg].
    s : float
        Specific entropy [J/(kg K)].
    rho : float
        Density [kg/m3].
    cp : float
        Isobaric specific heat [J/(kg K)].
    """

    h: float
    s: float
    rho: float
    cp: float


@dataclass(frozen=True)
class SatState:
    """Saturated liquid or vapour at a given temperature.

    Attributes
    ----------
    T : float
        Temperature [K].
    p : float
        Saturation pressure [Pa].
    h : float
        Specific enthalpy (ideal gas at 298.15 K = 0) [J/kg].
    rho : float
        Density [kg/m3].
    cp : float
        Isobaric specific heat [J/(kg K)].
    """

    T: float
    p: float
    h: float
    rho: float
    cp: float


class Fluids(Protocol):
    """What the plant needs from an equation of state (all SI)."""

    M: dict[str, float]

    def gas(self, fluid: str, T: float, p: float, where: str = "") -> GasState: ...

    def transport(self, fluid: str, T: float, p: float, where: str = "") -> tuple[float, float]: ...

    def liquid(self, fluid: str, T: float, p: float, where: str = "") -> GasState: ...

    def saturation_T(self, fluid: str, T: float, phase: str, where: str = "") -> SatState: ...

    def saturation_p(self, fluid: str, p: float, phase: str, where: str = "") -> SatState: ...

    def p_sat(self, fluid: str, T: float, where: str = "") -> float: ...

    def T_sat(self, fluid: str, p: float, where: str = "") -> float: ...

    def h_gas_from_h(self, fluid: str, h: float, p: float, where: str = "") -> float: ...


class CoolPropFluids:
    """:class:`Fluids` on CoolProp's AbstractState.

    Parameters
    ----------
    backend : str
        CoolProp backend, ``"HEOS"`` (default, full equations of state) or a
        tabulated one such as ``"BICUBIC&HEOS"`` (about 25 times faster, tables
        built once and cached by CoolProp).
    """

    def __init__(self, backend: str = "HEOS"):
        global CP
        import CoolProp.CoolProp as CP
        self.backend = backend
        self._as = {sp: CP.AbstractState(backend, sp) for sp in SPECIES}
        # the reference is always taken from the full equation of state, so
        # that switching backend does not move the reference
        ref = {sp: CP.AbstractState("HEOS", sp) for sp in SPECIES}
        self._h0 = {}
        for sp, st in ref.items():
            st.update(CP.PT_INPUTS, P_IDEAL, T_REF)
            self._h0[sp] = st.hmass()
        self.M = {sp: st.molar_mass() for sp, st in ref.items()}
        self.T_triple = {sp: st.Ttriple() for sp, st in ref.items()}
        self.T_crit = {sp: st.T_critical() for sp, st in ref.items()}
        self.p_crit = {sp: st.p_critical() for sp, st in ref.items()}

    # -- helpers ---------------------------------------------------------------
    def _update(self, fluid: str, inputs: int, a: float, b: float, where: str, state: tuple,
                phase: int | None = None, positive: tuple = (), finite: tuple = ()):
        """Update the state of `fluid`; `state` is (format, *values) of its description, formatted
        only for the error (formatting on every call costs more than the update).  A non-physical
        input (see :func:`physical`: `positive`, `finite`) raises before CoolProp is asked."""
        if not physical(positive, finite):
            raise PropertyDomainError(fluid, state[0].format(*state[1:]), where or "property layer",
                                      NON_PHYSICAL)
        st = self._as[fluid]
        try:
            if phase is None:
                st.unspecify_phase()
            else:
                st.specify_phase(phase)
            st.update(inputs, a, b)
        except ValueError as exc:
            st.unspecify_phase()
            raise PropertyDomainError(fluid, state[0].format(*state[1:]), where or "property layer",
                                      str(exc)) from None
        return st

    # -- single phase ------------------------------------------------------------
    def gas(self, fluid: str, T: float, p: float, where: str = "") -> GasState:
        """Gas (or supercritical) state at temperature `T` [K] and pressure `p` [Pa]."""
        st = self._update(fluid, CP.PT_INPUTS, p, T, where, ("T={:.6g} K, p={:.6g} Pa", T, p),
                          CP.iphase_gas, (T, p))
        return GasState(st.hmass() - self._h0[fluid], st.smass(), st.rhomass(), st.cpmass())

    def gas_slopes(self, fluid: str, T: float, p: float, where: str = "") -> tuple:
        """Gas state and its slopes at (`T` [K], `p` [Pa]).

        Returns
        -------
        (GasState, dh_dT [J/(kg K)], dh_dp [J/(kg Pa)], drho_dT [kg/(m3 K)], drho_dp [kg/(m3 Pa)])
        """
        g = self.gas(fluid, T, p, where)
        st = self._as[fluid]
        d = st.first_partial_deriv
        return (g, g.cp, d(CP.iHmass, CP.iP, CP.iT), d(CP.iDmass, CP.iT, CP.iP),
                d(CP.iDmass, CP.iP, CP.iT))

    def liquid(self, fluid: str, T: float, p: float, where: str = "") -> GasState:
        """Compressed-liquid state at `T` [K] and `p` [Pa]."""
        st = self._update(fluid, CP.PT_INPUTS, p, T, where,
                          ("T={:.6g} K, p={:.6g} Pa (liquid)", T, p), CP.iphase_liquid, (T, p))
        return GasState(st.hmass() - self._h0[fluid], st.smass(), st.rhomass(), st.cpmass())

    def transport(self, fluid: str, T: float, p: float, where: str = "") -> tuple[float, float]:
        """Dynamic viscosity [Pa s] and thermal conductivity [W/(m K)] of the gas at (T, p).

        Transport properties always come from the full equation of state
        (tabulated backends do not carry them).
        """
        if not physical((T, p)):
            raise PropertyDomainError(fluid, f"T={T:.6g} K, p={p:.6g} Pa", where or "transport",
                                      NON_PHYSICAL)
        st = self._tr(fluid)
        try:
            st.specify_phase(CP.iphase_gas)
            st.update(CP.PT_INPUTS, p, T)
            return st.viscosity(), st.conductivity()
        except ValueError as exc:
            raise PropertyDomainError(fluid, f"T={T:.6g} K, p={p:.6g} Pa", where or "transport",
                                      str(exc)) from None

    def _tr(self, fluid: str):
        if not hasattr(self, "_tr_as"):
            self._tr_as = {sp: CP.AbstractState("HEOS", sp) for sp in SPECIES}
        return self._tr_as[fluid]

    # -- saturation --------------------------------------------------------------
    def _sat(self, st, fluid: str) -> SatState:
        return SatState(st.T(), st.p(), st.hmass() - self._h0[fluid], st.rhomass(), st.cpmass())

    def saturation_T(self, fluid: str, T: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at temperature `T` [K]."""
        q = 0.0 if phase == "liquid" else 1.0
        st = self._update(fluid, CP.QT_INPUTS, q, T, where, ("saturated {} at T={:.6g} K", phase, T),
                          positive=(T,))
        return self._sat(st, fluid)

    def saturation_p(self, fluid: str, p: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at pressure `p` [Pa]."""
        q = 0.0 if phase == "liquid" else 1.0
        st = self._update(fluid, CP.PQ_INPUTS, p, q, where, ("saturated {} at p={:.6g} Pa", phase, p),
                          positive=(p,))
        return self._sat(st, fluid)

    def saturation_p_slopes(self, fluid: str, p: float, phase: str, where: str = "") -> tuple:
        """Saturated ``phase`` at `p` [Pa] and dT/dp [K/Pa], dh/dp [J/(kg Pa)], drho/dp
        [kg/(m3 Pa)] along the saturation line (CoolProp's saturation derivatives)."""
        sat = self.saturation_p(fluid, p, phase, where)
        st = self._as[fluid]
        d = st.first_saturation_deriv
        return sat, d(CP.iT, CP.iP), d(CP.iHmass, CP.iP), d(CP.iDmass, CP.iP)

    def p_sat(self, fluid: str, T: float, where: str = "") -> float:
        """Saturation pressure [Pa] at `T` [K]."""
        return self._update(fluid, CP.QT_INPUTS, 1.0, T, where, ("saturation at T={:.6g} K", T),
                            positive=(T,)).p()

    def T_sat(self, fluid: str, p: float, where: str = "") -> float:
        """Saturation temperature [K] at `p` [Pa]."""
        return self._update(fluid, CP.PQ_INPUTS, p, 1.0, where, ("saturation at p={:.6g} Pa", p),
                            positive=(p,)).T()

    def h_gas_from_h(self, fluid: str, h: float, p: float, where: str = "") -> float:
        """Temperature [K] of the gas with enthalpy `h` [J/kg] at pressure `p` [Pa]."""
        st = self._update(fluid, CP.HmassP_INPUTS, h + self._h0[fluid], p, where,
                          ("h={:.6g} J/kg, p={:.6g} Pa", h, p), positive=(p,), finite=(h,))
        return st.T()


def _row(st) -> tuple:
    """(h, s, rho, cp) of a GasState, (p, h, rho, cp) of a SatState."""
    if isinstance(st, SatState):
        return st.p, st.h, st.rho, st.cp
    return st.h, st.s, st.rho, st.cp


def gas_array(fl: Fluids, fluid: str, T, p, where: str = "") -> np.ndarray:
    """h, s, rho, cp (rows, arrays) of the gas at each (T[i] [K], p[i] [Pa]).

    One compiled call on the tables; one call per state on a backend without
    ``gas_array``.
    """
    if hasattr(fl, "gas_array"):
        return fl.gas_array(fluid, T, p, where)
    T, p = np.broadcast_arrays(np.asarray(T, float), np.asarray(p, float))
    return np.array([_row(fl.gas(fluid, a, b, where)) for a, b in zip(T, p)]).reshape(-1, 4).T


def transport_array(fl: Fluids, fluid: str, T, p, where: str = "") -> np.ndarray:
    """mu [Pa s], k [W/(m K)] (rows) of the gas at each (T[i], p[i]); see :func:`gas_array`."""
    if hasattr(fl, "transport_array"):
        return fl.transport_array(fluid, T, p, where)
    T, p = np.broadcast_arrays(np.asarray(T, float), np.asarray(p, float))
    return np.array([fl.transport(fluid, a, b, where) for a, b in zip(T, p)]).reshape(-1, 2).T


def saturation_T_array(fl: Fluids, fluid: str, T, phase: str, where: str = "") -> np.ndarray:
    """p, h, rho, cp (rows) of the saturated ``phase`` at each T[i] [K]; see :func:`gas_array`."""
    if hasattr(fl, "saturation_T_array"):
        return fl.saturation_T_array(fluid, T, phase, where)
    return np.array([_row(fl.saturation_T(fluid, a, phase, where))
                     for a in np.asarray(T, float)]).reshape(-1, 4).T


#: the two property paths: ``"tables"`` (Hermite tables, the default) and ``"exact"`` (HEOS)
PATHS = ("tables", "exact")
_DEFAULT: dict[str, Fluids] = {}
#: environment variable naming the default path (read at import; set by ``set_default_path``,
#: so spawned worker processes follow the parent)
PATH_VARIABLE = "CRYOTHERMAL_PROPERTIES"
#: the path :func:`default_fluids` gives without an argument (``set_default_path`` changes it)
_DEFAULT_PATH = [os.environ.get(PATH_VARIABLE) or "tables"]


def _check_path(path: str) -> str:
    if path not in PATHS and path not in ("HEOS",) and "&" not in path:
        raise InputError(f"property path {path!r} is unknown; allowed: {', '.join(PATHS)}")
    return "exact" if path == "HEOS" else path


def make_fluids(path: str = "tables") -> Fluids:
    """A new property backend: ``"tables"`` (:class:`.tables.TableFluids`) or ``"exact"``.

    ``"exact"`` is CoolProp's HEOS (:class:`CoolPropFluids`); a CoolProp backend
    string such as ``"BICUBIC&HEOS"`` gives that backend.
    """
    path = _check_path(path)
    if path == "tables":
        from .tables import TableFluids
        return TableFluids()
    return CoolPropFluids("HEOS" if path == "exact" else path)


def set_default_path(path: str) -> None:
    """Make ``path`` (``"tables"`` or ``"exact"``) what :func:`default_fluids` gives.

    The command line's ``--properties`` calls it; worker processes forked
    afterwards inherit it.
    """
    _DEFAULT_PATH[0] = _check_path(path)
    os.environ[PATH_VARIABLE] = _DEFAULT_PATH[0]


def default_path() -> str:
    """The property path models get when none is given (``"tables"`` unless changed)."""
    return _DEFAULT_PATH[0]


def default_fluids(backend: str | None = None) -> Fluids:
    """The shared backend of a property path (created once per process).

    ``None`` is the current default path (:func:`set_default_path`); ``"HEOS"`` is
    the exact path, as before.
    """
    path = _check_path(backend or _check_path(_DEFAULT_PATH[0]))
    key = backend if backend and "&" in backend else path
    if key not in _DEFAULT:
        _DEFAULT[key] = make_fluids(key)
    return _DEFAULT[key]
