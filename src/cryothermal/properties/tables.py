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
by ``tests/test_property_tables.py`` (limits there: ``|dh| <= 0.1 J/kg``, rho and cp
within 1e-5 relative).

Outside a table (or in a cell with a node HEOS could not compute) a call falls
back to the exact path, which imports CoolProp then; each fall-back is counted
in :attr:`TableFluids.fallbacks`.  With ``strict=True`` it raises
:class:`~cryothermal.errors.PropertyDomainError` naming fluid, state and block.
A non-physical input (T <= 0 K, p <= 0 Pa, NaN) raises that error on either
setting, without loading the exact path, whose equation of state rejects it alike.
"""

from __future__ import annotations

import math
from collections import Counter
from importlib import resources

import numpy as np

from ..errors import PropertyDomainError
from . import kernels as K
from .fluids import NON_PHYSICAL, R_UNIVERSAL, SPECIES, GasState, SatState, _row, physical

#: the shipped table file
TABLE_FILE = "fluid_tables.npz"



def _cells1(D: np.ndarray) -> np.ndarray:
    """Cells (n - 1, 4, q) of a 1-D table D[i, k, q]: left value, left slope, right ..."""
    return np.concatenate([D[:-1], D[1:]], axis=1)


def _cells2(z, key: str) -> np.ndarray:
    """Cells (nu - 1, ny - 1, 16, q) of a 2-D table, node numbers ordered (a, ku, b, ky)."""
    # values are stored in float64, slopes in float32 (their rounding moves a value by less
    # than 1e-10 of it; the interpolant stays C1 since neighbouring cells share them)
    D = z[f"{key}/D_slopes"].astype(float)
    D[:, :, 0, 0] = z[f"{key}/D_values"]
    nu, ny, q = D.shape[0], D.shape[1], D.shape[-1]
    c = np.stack([D[:-1, :-1], D[:-1, 1:], D[1:, :-1], D[1:, 1:]], axis=2)
    c = c.reshape(nu - 1, ny - 1, 2, 2, 2, 2, q).transpose(0, 1, 2, 4, 3, 5, 6)
    return c.reshape(nu - 1, ny - 1, 16, q)


def pack(z, sp: str) -> np.ndarray:
    """The flat buffer of one species' tables for :mod:`cryothermal.properties.kernels` (layout there)."""
    head = np.zeros(K.HEADER)
    parts = [head]
    size = [K.HEADER]

    def put(a):
        parts.append(np.ravel(a).astype(float))
        size[0] += parts[-1].size
        return size[0] - parts[-1].size

    for h, key in ((K.H_SATP, "satp"), (K.H_SATT, "satT"), (K.H_IDEAL, "ideal")):
        x0, dx = z[f"{sp}/{key}/x"]
        D = z[f"{sp}/{key}/D"]
        head[h:h + 4] = D.shape[0], x0, dx, 0
        head[h + 3] = put(_cells1(D))
    head[K.H_JOIN] = z[f"{sp}/gas/join_u"][0]
    head[K.H_R] = R_UNIVERSAL / 1000.0 / z[f"{sp}/const"][0]
    for h, key in ((K.H_GAS, "gas"), (K.H_LIQ, "liquid")):
        if f"{sp}/{key}/D_values" not in z:
            continue
        u, y = z[f"{sp}/{key}/u"], z[f"{sp}/{key}/y"]
        cells = _cells2(z, f"{sp}/{key}")
        head[h:h + 2] = len(u), len(y)
        head[h + 2] = put(u)
        head[h + 3] = put(y)
        head[h + 4] = put(cells)
        head[h + 5] = cells.shape[-1]
    return np.concatenate(parts)


def load_tables(path: str | None = None) -> dict:
    """The table file's arrays (the shipped one by default)."""
    if path is None:
        with resources.files(__package__).joinpath("data", TABLE_FILE).open("rb") as fh:
            return dict(np.load(fh))
    return dict(np.load(path))


def _pair(T, p) -> tuple[np.ndarray, np.ndarray]:
    """Contiguous float arrays of `T` and `p` (a scalar `p` repeated); no copy of an array
    that already is one (the kernels only read them)."""
    T = np.ascontiguousarray(T, dtype=float)
    p = np.asarray(p, float)
    if p.shape == T.shape:
        return T, np.ascontiguousarray(p)
    return T, np.full(T.shape, p)


class TableFluids:
    """:class:`~.fluids.Fluids` on the shipped Hermite tables (the default).

    Parameters
    ----------
    strict : bool
        Raise :class:`PropertyDomainError` outside the tables instead of falling
        back to CoolProp's HEOS.
    path : str, optional
        Another table file (e.g. one just built by the script).

    Attributes
    ----------
    buffers : dict
        The flat table buffer of each species (for compiled plant code).
    fallbacks : Counter
        Calls answered by HEOS because they were outside the tables, by (fluid, kind).
    """

    backend = "tables"

    def __init__(self, strict: bool = False, path: str | None = None):
        self.strict = strict
        z = load_tables(path)
        self.buffers = {sp: pack(z, sp) for sp in SPECIES}
        const = {sp: [float(v) for v in z[f"{sp}/const"]] for sp in SPECIES}
        self.M = {sp: c[0] for sp, c in const.items()}
        self.T_triple = {sp: c[1] for sp, c in const.items()}
        self.T_crit = {sp: c[2] for sp, c in const.items()}
        self.p_crit = {sp: c[3] for sp, c in const.items()}
        #: the O2, CO2, H2O buffers and molar masses, the leading arguments of the mixture kernels
        self.mixture_args = (*(self.buffers[sp] for sp in ("O2", "CO2", "H2O")),
                             *(self.M[sp] for sp in ("O2", "CO2", "H2O")))
        self.fallbacks: Counter = Counter()
        self._exact = None

    def _outside(self, kind: str, fluid: str, state: str, where: str, positive: tuple = (),
                 finite: tuple = ()):
        """The exact path for a call outside the tables (or PropertyDomainError when strict).

        A non-physical input (a temperature [K] or pressure [Pa] in `positive` that is not
        a positive number, or a NaN or infinite value in `finite`, such as a solver's trial
        step can ask for) raises PropertyDomainError on both paths alike, without loading
        the exact path: no equation of state has such a state.
        """
        if not physical(positive, finite):
            raise PropertyDomainError(fluid, state, where or "property tables", NON_PHYSICAL)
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
        h, s, rho, cp, st = K.gas(self.buffers[fluid], T, p)
        if st == 0:
            return GasState(h, s, rho, cp)
        return self._outside("gas", fluid, f"T={T:.6g} K, p={p:.6g} Pa", where,
                             (T, p)).gas(fluid, T, p, where)

    def gas_slopes(self, fluid: str, T: float, p: float, where: str = "") -> tuple:
        """Gas state and its slopes at (`T` [K], `p` [Pa]).

        Returns
        -------
        (GasState, dh_dT [J/(kg K)], dh_dp [J/(kg Pa)], drho_dT [kg/(m3 K)], drho_dp [kg/(m3 Pa)])
            Analytic derivatives of the interpolant (continuous).
        """
        h, s, rho, cp, hT, hp, rT, rp, st = K.gas_slopes(self.buffers[fluid], T, p)
        if st == 0:
            return GasState(h, s, rho, cp), hT, hp, rT, rp
        return self._outside("gas", fluid, f"T={T:.6g} K, p={p:.6g} Pa", where,
                             (T, p)).gas_slopes(fluid, T, p, where)

    def liquid(self, fluid: str, T: float, p: float, where: str = "") -> GasState:
        """Compressed-liquid state at `T` [K] and `p` [Pa]."""
        h, s, rho, cp, st = K.liquid(self.buffers[fluid], T, p)
        if st == 0:
            return GasState(h, s, rho, cp)
        return self._outside("liquid", fluid, f"T={T:.6g} K, p={p:.6g} Pa (liquid)",
                             where, (T, p)).liquid(fluid, T, p, where)

    def transport(self, fluid: str, T: float, p: float, where: str = "") -> tuple[float, float]:
        """Dynamic viscosity [Pa s] and thermal conductivity [W/(m K)] of the gas."""
        mu, k, st = K.transport(self.buffers[fluid], T, p)
        if st == 0:
            return mu, k
        return self._outside("transport", fluid, f"T={T:.6g} K, p={p:.6g} Pa",
                             where, (T, p)).transport(fluid, T, p, where)

    # -- many states at once ---------------------------------------------------------
    def _many(self, res, st, scalar):
        """Rows outside the tables answered one by one by `scalar(i)` (exact path or error)."""
        if st.any():
            for i in np.flatnonzero(st):
                res[i] = scalar(i)
        return res.T

    def gas_array(self, fluid: str, T: np.ndarray, p: np.ndarray, where: str = "") -> np.ndarray:
        """h, s, rho, cp (rows) of the gas at each (T[i] [K], p[i] [Pa])."""
        T, p = _pair(T, p)
        res, st = K.gas_many(self.buffers[fluid], T, p)
        return self._many(res, st, lambda i: _row(self.gas(fluid, T[i], p[i], where)))

    def transport_array(self, fluid: str, T: np.ndarray, p: np.ndarray,
                        where: str = "") -> np.ndarray:
        """mu [Pa s], k [W/(m K)] (rows) of the gas at each (T[i], p[i])."""
        T, p = _pair(T, p)
        res, st = K.transport_many(self.buffers[fluid], T, p)
        return self._many(res, st, lambda i: self.transport(fluid, T[i], p[i], where))

    def saturation_T_array(self, fluid: str, T: np.ndarray, phase: str,
                           where: str = "") -> np.ndarray:
        """p, h, rho, cp (rows) of the saturated ``phase`` at each T[i] [K]."""
        T = np.ascontiguousarray(T, dtype=float)
        res, st = K.saturation_many(self.buffers[fluid], T, phase == "liquid")
        return self._many(res, st, lambda i: _row(self.saturation_T(fluid, T[i], phase, where)))

    # -- saturation --------------------------------------------------------------
    def saturation_T(self, fluid: str, T: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at temperature `T` [K]."""
        lp, h, rho, cp, st = K.saturation(self.buffers[fluid], K.H_SATT, T, phase == "liquid")
        if st == 0:
            return SatState(T, math.exp(lp), h, rho, cp)
        return self._outside("saturation", fluid, f"saturated {phase} at T={T:.6g} K",
                             where, (T,)).saturation_T(fluid, T, phase, where)

    def saturation_p(self, fluid: str, p: float, phase: str, where: str = "") -> SatState:
        """Saturated ``phase`` (``"liquid"`` or ``"vapour"``) at pressure `p` [Pa]."""
        if p > 0.0:
            T, h, rho, cp, st = K.saturation(self.buffers[fluid], K.H_SATP, math.log(p),
                                             phase == "liquid")
            if st == 0:
                return SatState(T, p, h, rho, cp)
        return self._outside("saturation", fluid, f"saturated {phase} at p={p:.6g} Pa",
                             where, (p,)).saturation_p(fluid, p, phase, where)

    def saturation_p_slopes(self, fluid: str, p: float, phase: str, where: str = "") -> tuple:
        """Saturated ``phase`` at `p` [Pa] and the slopes dT/dp [K/Pa], dh/dp [J/(kg Pa)],
        drho/dp [kg/(m3 Pa)] along the saturation line (analytic, continuous)."""
        sat = self.saturation_p(fluid, p, phase, where)
        dT, dh, drho, st = K.saturation_slopes(self.buffers[fluid], math.log(p),
                                               phase == "liquid")
        if st == 0:
            return sat, dT, dh, drho
        return self._outside("saturation", fluid, f"saturated {phase} at p={p:.6g} Pa",
                             where, (p,)).saturation_p_slopes(fluid, p, phase, where)

    def p_sat(self, fluid: str, T: float, where: str = "") -> float:
        """Saturation pressure [Pa] at `T` [K]."""
        lp = K.sat_first(self.buffers[fluid], K.H_SATT, T)
        if lp == lp:
            return math.exp(lp)
        return self._outside("saturation", fluid, f"saturation at T={T:.6g} K", where,
                             (T,)).p_sat(fluid, T, where)

    def T_sat(self, fluid: str, p: float, where: str = "") -> float:
        """Saturation temperature [K] at `p` [Pa]."""
        T = K.sat_first(self.buffers[fluid], K.H_SATP, math.log(p)) if p > 0.0 else math.nan
        if T == T:
            return T
        return self._outside("saturation", fluid, f"saturation at p={p:.6g} Pa", where,
                             (p,)).T_sat(fluid, p, where)

    def h_gas_from_h(self, fluid: str, h: float, p: float, where: str = "") -> float:
        """Temperature [K] of the gas with enthalpy `h` [J/kg] at `p` [Pa] (Newton on cp)."""
        buf = self.buffers[fluid]
        T0 = 298.15 + h / K.gas(buf, 298.15, p)[3] if p > 0.0 else math.nan
        T, st = K.T_from_h(buf, h, p, T0) if T0 == T0 else (T0, 1)
        if st == 0:
            return T
        return self._outside("gas", fluid, f"h={h:.6g} J/kg, p={p:.6g} Pa", where,
                             (p,), (h,)).h_gas_from_h(fluid, h, p, where)
