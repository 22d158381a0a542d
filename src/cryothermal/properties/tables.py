"""Tabulated properties: the fast path behind the :class:`~.fluids.Fluids` interface.

The tables (``data/fluid_tables.npz``, shipped with the package) are cubic
Hermite interpolants of CoolProp's HEOS, built by
``scripts/build_property_tables.py``; loading them needs NumPy only, not CoolProp.

* Gas of CO2, O2, H2O: ``h, s, ln rho, cp, mu, k`` on ``u = ln p`` and
  ``y = T - T_b(u)``, with ``T_b`` the saturation temperature of the table (continued
  linearly in ln p past its ends), so the nodes follow the dew line and are finest
  next to it (0.25 K from 3 K below to 10 K above it).  ``ln rho`` rather than
  ``rho`` because it is nearly linear in ``u``.
* Saturation against T and against ln p; CO2's continues below its triple point
  (metastable liquid), as HEOS does.
* Liquid water for the separator's drain.

Values and first derivatives are continuous everywhere (Hermite interpolation
shares node values and slopes between cells).  Accuracy against HEOS is checked
by ``tests/test_property_tables.py`` (limits there: |dh| <= 0.1 J/kg, rho and cp
within 1e-5 relative).

Outside a table (or in a cell with a node HEOS could not compute) a call falls
back to the exact path, which imports CoolProp then; each fall-back is counted
in :attr:`TableFluids.fallbacks`.  With ``strict=True`` it raises
:class:`~cryothermal.errors.PropertyDomainError` naming fluid, state and block.
"""

from __future__ import annotations

import math
from collections import Counter
from importlib import resources

import numpy as np

from ..errors import PropertyDomainError
from .fluids import P_IDEAL, R_UNIVERSAL, SPECIES, GasState, SatState
from .hermite import Grid1D, Grid2D, basis

#: the shipped table file
TABLE_FILE = "fluid_tables.npz"
#: ln of the pressure of the ideal-gas entropy table
U_IDEAL = math.log(P_IDEAL)


def base_temperature(satp: Grid1D, join_u: float, u: float) -> tuple[float, float]:
    """Base temperature ``T_b(u)`` [K] of the gas grid and its slope dT_b/du [K].

    The saturation temperature of the table ``satp`` between its first node and
    ``join_u``, continued as a straight line in ``u = ln p`` on either side (C1).
    """
    if u < satp.x0:
        T0, s0 = satp.eval(satp.x0, slope=True)[:, 0]
        return T0 + s0 * (u - satp.x0), s0
    if u > join_u:
        T0, s0 = satp.eval(join_u, slope=True)[:, 0]
        return T0 + s0 * (u - join_u), s0
    T0, s0 = satp.eval(u, slope=True)[:, 0]
    return T0, s0


class _Fluid:
    """The tables of one species."""

    def __init__(self, z, sp: str):
        self.M, self.T_triple, self.T_crit, self.p_crit = (float(v) for v in z[f"{sp}/const"])
        self.R = R_UNIVERSAL / 1000.0 / self.M
        self.ideal = Grid1D(*z[f"{sp}/ideal/x"], z[f"{sp}/ideal/D"])
        self.satT = Grid1D(*z[f"{sp}/satT/x"], z[f"{sp}/satT/D"])
        self.satp = Grid1D(*z[f"{sp}/satp/x"], z[f"{sp}/satp/D"])
        self.join_u = float(z[f"{sp}/gas/join_u"][0])
        self.gas = self._grid2(z, f"{sp}/gas")
        self.liquid = self._grid2(z, f"{sp}/liquid") if f"{sp}/liquid/D_values" in z else None

    @staticmethod
    def _grid2(z, key: str) -> Grid2D:
        # values are stored in float64, slopes in float32 (their rounding moves a value by
        # less than 1e-10 of it; the interpolant stays C1 since the cells share them)
        D = z[f"{key}/D_slopes"].astype(float)
        D[:, :, 0, 0] = z[f"{key}/D_values"]
        return Grid2D(z[f"{key}/u"], z[f"{key}/y"], D)

    def coords(self, T: float, p: float) -> tuple[float, float, float]:
        """Grid coordinates (u, y) of (T, p) and dT_b/du."""
        u = math.log(p)
        Tb, sb = base_temperature(self.satp, self.join_u, u)
        return u, T - Tb, sb

    def thermo(self, grid: Grid2D, T: float, p: float, u: float, y: float):
        """GasState from the departure table `grid` and the ideal-gas table, or None."""
        if not (grid.contains(u, y) and self.ideal.contains(T)):
            return None
        dh, ds, lz, dcp = grid.eval(u, y)[:4].tolist()
        h0, s0, cp0 = self.ideal.eval(T).tolist()
        if dh != dh or dcp != dcp:
            return None
        return GasState(h0 + dh, s0 + ds - self.R * (u - U_IDEAL), p * math.exp(lz) / (self.R * T),
                        cp0 + dcp)

    def slopes(self, T: float, p: float):
        """Gas state and dh/dT, dh/dp, drho/dT, drho/dp (see TableFluids.gas_slopes), or None."""
        u, y, sb = self.coords(T, p)
        if not (self.gas.contains(u, y) and self.ideal.contains(T)):
            return None
        (dh, ds, lz, dcp), (hu, _, lzu, _), (hy, _, lzy, _) = self.gas.eval(u, y, True)[:, :4].tolist()
        (h0, s0, cp0), (h0T, _, _) = self.ideal.eval(T, True).tolist()
        if _nan((dh, dcp, hu, hy)):
            return None
        rho = p * math.exp(lz) / (self.R * T)
        g = GasState(h0 + dh, s0 + ds - self.R * (u - U_IDEAL), rho, cp0 + dcp)
        # d/dT at fixed p is d/dy; d/dp at fixed T is (d/du - T_b' d/dy) / p
        return (g, h0T + hy, (hu - sb * hy) / p, rho * (lzy - 1.0 / T),
                rho * (1.0 + lzu - sb * lzy) / p)


def _nan(values) -> bool:
    return any(v != v for v in values)


class TableFluids:
    """:class:`~.fluids.Fluids` on the shipped Hermite tables (the default).

    Parameters
    ----------
    strict : bool
        Raise :class:`PropertyDomainError` outside the tables instead of falling
        back to CoolProp's HEOS.
    path : str, optional
        Another table file (e.g. one just built by the script).
    """

    backend = "tables"

    def __init__(self, strict: bool = False, path: str | None = None):
        self.strict = strict
        if path is None:
            with resources.files(__package__).joinpath("data", TABLE_FILE).open("rb") as fh:
                z = dict(np.load(fh))
        else:
            z = dict(np.load(path))
        self._t = {sp: _Fluid(z, sp) for sp in SPECIES}
        self.M = {sp: t.M for sp, t in self._t.items()}
        self.T_triple = {sp: t.T_triple for sp, t in self._t.items()}
        self.T_crit = {sp: t.T_crit for sp, t in self._t.items()}
        self.p_crit = {sp: t.p_crit for sp, t in self._t.items()}
        self.fallbacks: Counter = Counter()
        self._exact = None

    # -- outside the tables ------------------------------------------------------
    def _outside(self, kind: str, fluid: str, state: str, where: str):
        if self.strict:
            raise PropertyDomainError(fluid, state, where or "property tables",
                                      f"outside the {kind} table")
        self.fallbacks[(fluid, kind)] += 1
        if self._exact is None:
            from .fluids import default_fluids
            self._exact = default_fluids("HEOS")
        return self._exact

    # -- single phase ------------------------------------------------------------
    def gas(self, fluid: str, T: float, p: float, where: str = "") -> GasState:
        """Gas state at `T` [K] and `p` [Pa] (see :meth:`.fluids.CoolPropFluids.gas`)."""
        t = self._t[fluid]
        u, y, _ = t.coords(T, p) if p > 0.0 else (0.0, -1e300, 0.0)
        g = t.thermo(t.gas, T, p, u, y)
        if g is not None:
            return g
        return self._outside("gas", fluid, f"T={T:.6g} K, p={p:.6g} Pa", where).gas(
            fluid, T, p, where)

    def gas_slopes(self, fluid: str, T: float, p: float, where: str = "") -> tuple:
        """Gas state and its slopes at (`T` [K], `p` [Pa]).

        Returns
        -------
        (GasState, dh_dT [J/(kg K)], dh_dp [J/(kg Pa)], drho_dT [kg/(m3 K)], drho_dp [kg/(m3 Pa)])
            Analytic derivatives of the interpolant (continuous).
        """
        r = self._t[fluid].slopes(T, p) if p > 0.0 else None
        if r is not None:
            return r
        return self._outside("gas", fluid, f"T={T:.6g} K, p={p:.6g} Pa", where).gas_slopes(
            fluid, T, p, where)

    def liquid(self, fluid: str, T: float, p: float, where: str = "") -> GasState:
        """Compressed-liquid state at `T` [K] and `p` [Pa]."""
        t = self._t[fluid]
        g = t.thermo(t.liquid, T, p, math.log(p), T) if t.liquid and p > 0.0 else None
        if g is not None:
            return g
        return self._outside("liquid", fluid, f"T={T:.6g} K, p={p:.6g} Pa (liquid)",
                             where).liquid(fluid, T, p, where)

    def transport(self, fluid: str, T: float, p: float, where: str = "") -> tuple[float, float]:
        """Dynamic viscosity [Pa s] and thermal conductivity [W/(m K)] of the gas."""
        t = self._t[fluid]
        u, y, _ = t.coords(T, p) if p > 0.0 else (0.0, -1e300, 0.0)
        if t.gas.contains(u, y):
            mu, k = t.gas.eval(u, y)[4:].tolist()
            if not (mu != mu or k != k):
                return mu, k
        return self._outside("transport", fluid, f"T={T:.6g} K, p={p:.6g} Pa",
                             where).transport(fluid, T, p, where)

    # -- saturation --------------------------------------------------------------
    def saturation_T(self, fluid: str, T: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at temperature `T` [K]."""
        g = self._t[fluid].satT
        if g.contains(T):
            lp, hl, hv, rl, rv, cl, cv = g.eval(T).tolist()
            if phase == "liquid":
                return SatState(T, math.exp(lp), hl, math.exp(rl), cl)
            return SatState(T, math.exp(lp), hv, math.exp(rv), cv)
        return self._outside("saturation", fluid, f"saturated {phase} at T={T:.6g} K",
                             where).saturation_T(fluid, T, phase, where)

    def saturation_p(self, fluid: str, p: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at pressure `p` [Pa]."""
        g = self._t[fluid].satp
        u = math.log(p) if p > 0.0 else -1e300
        if g.contains(u):
            T, hl, hv, rl, rv, cl, cv = g.eval(u).tolist()
            if phase == "liquid":
                return SatState(T, p, hl, math.exp(rl), cl)
            return SatState(T, p, hv, math.exp(rv), cv)
        return self._outside("saturation", fluid, f"saturated {phase} at p={p:.6g} Pa",
                             where).saturation_p(fluid, p, phase, where)

    def p_sat(self, fluid: str, T: float, where: str = "") -> float:
        """Saturation pressure [Pa] at `T` [K]."""
        g = self._t[fluid].satT
        if g.contains(T):
            i, t = g.cell(T)
            return math.exp(float(np.dot(basis(t, g.dx)[0], g._cells[i, :, 0])))
        return self._outside("saturation", fluid, f"saturation at T={T:.6g} K", where).p_sat(
            fluid, T, where)

    def T_sat(self, fluid: str, p: float, where: str = "") -> float:
        """Saturation temperature [K] at `p` [Pa]."""
        g = self._t[fluid].satp
        u = math.log(p) if p > 0.0 else -1e300
        if g.contains(u):
            i, t = g.cell(u)
            return float(np.dot(basis(t, g.dx)[0], g._cells[i, :, 0]))
        return self._outside("saturation", fluid, f"saturation at p={p:.6g} Pa", where).T_sat(
            fluid, p, where)

    def h_gas_from_h(self, fluid: str, h: float, p: float, where: str = "") -> float:
        """Temperature [K] of the gas with enthalpy `h` [J/kg] at `p` [Pa] (Newton on cp)."""
        T = 298.15 + h / self.gas(fluid, 298.15, p, where).cp
        for _ in range(50):
            st = self.gas(fluid, T, p, where)
            dT = (h - st.h) / st.cp
            T += dT
            if abs(dT) < 1e-12 * T:
                return T
        raise PropertyDomainError(fluid, f"h={h:.6g} J/kg, p={p:.6g} Pa", where or "tables",
                                  "temperature from enthalpy did not converge")
