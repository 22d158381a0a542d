"""CO2-O2 vapour-liquid equilibrium of the CO2 vessel: a smooth table of a mixture model.

Model
-----
The binary CO2-O2 is described by CoolProp's multi-fluid Helmholtz mixture model
(HEOS): Span & Wagner (1996) for CO2, Schmidt & Wagner (1985) for O2 and the
Kunz-Wagner (GERG-2008) reducing functions with the binary parameters CoolProp
holds for this pair, ``beta_T = 1, gamma_T = 1.031986, beta_v = 1,
gamma_v = 1.08446`` and no departure function (``F = 0``), which CoolProp cites
as Gernert's thesis (Ruhr-Universitaet Bochum, 2013; the EOS-CG model,
Gernert & Span, J. Chem. Thermodyn. 93 (2016) 274), as printed by
``CoolProp.CoolProp.get_mixture_binary_pair_data("124-38-9", "7782-44-7", key)``.

Published VLE data of the binary at the vessel's temperatures: Fredenslund &
Sather, J. Chem. Eng. Data 15 (1970) 17; Muirbrook & Prausnitz, AIChE J. 11
(1965) 1092; Westman et al., Fluid Phase Equilib. 421 (2016) 67 (218-298 K,
mole fractions within 0.0005 away from the critical region), who write that
their data call for revised parameters of the existing models.  None of these
tables is shipped with the package, so the model is not checked against them
here; its equilibrium compositions carry that model uncertainty.

A binary in two-phase equilibrium has two degrees of freedom, so at the
vessel's (T_sc, p_sc) the vapour O2 mole fraction ``y``, the liquid O2 mole
fraction ``x`` and the phase properties are fixed.

Table
-----
``data/co2_o2_vle.npz``, built by ``scripts/build_vle_table.py`` from
:func:`flash`, holds on nodes of ``T`` (1 K steps from 5 K below the CO2 triple
point, metastable liquid there, to 266.6 K)
and ``s = ln(p / p_sat(T)) / ln(p_max / p_sat(T))`` (``p_sat``: pure CO2's
saturation pressure, ``s = 0`` is pure CO2 at saturation, ``s = 1`` is
``p_max``): ``y, x``, the phase densities ``rho_v, rho_l`` [kg/m3], enthalpies
``h_v, h_l`` [J/kg, each species' ideal gas at 298.15 K = 0, as in
:mod:`cryothermal.properties.fluids`] and the vapour's ``cp_v``.  They are
interpolated by bicubic interpolating splines (continuous second derivatives),
``ln p_sat(T)`` by a cubic spline.  Loading the table needs NumPy and SciPy,
not CoolProp.  Outside its range a call raises
:class:`~cryothermal.errors.PropertyDomainError`: it never extrapolates.

:meth:`VLETable.state` evaluates the splines with SciPy (the reference);
:attr:`VLETable.buffer` holds them for the compiled look-up of
:mod:`cryothermal.properties.vle_kernel` (the same numbers), which the CO2
vessel's kernels (:mod:`cryothermal.plant.co2_vessel_kernel`) use on the
property tables.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache, cached_property
from importlib import resources

import numpy as np

from ..errors import PropertyDomainError

#: the shipped table file
TABLE_FILE = "co2_o2_vle.npz"
#: the quantities tabulated, in this order
QUANTITIES = ("y", "x", "rho_v", "rho_l", "h_v", "h_l", "cp_v")
#: molar masses of CO2 and O2 [kg/mol] (CoolProp's, as the pure-fluid backends)
M_CO2, M_O2 = 0.0440098, 0.0319988
#: position of each quantity in QUANTITIES
_INDEX = {q: i for i, q in enumerate(QUANTITIES)}
FLUID = "CO2&O2"


@dataclass(frozen=True)
class VLEState:
    """Vapour-liquid equilibrium of CO2-O2 at (T, p), with first derivatives.

    Attributes
    ----------
    T, p : float
        Temperature [K] and pressure [Pa].
    p_sat : float
        Saturation pressure of pure CO2 at T [Pa].
    v : dict[str, float]
        Values of :data:`QUANTITIES` (mole fractions [-], densities [kg/m3],
        enthalpies [J/kg], cp [J/(kg K)]).
    dT, dp : dict[str, float]
        Their derivatives along T at constant p [1/K] and along p at constant T [1/Pa].
    """

    T: float
    p: float
    p_sat: float
    v: dict
    dT: dict
    dp: dict


def mass_fraction(y: float) -> float:
    """O2 mass fraction [-] of a CO2-O2 phase of O2 mole fraction `y` [-]."""
    a = y * M_O2
    return a / (a + (1.0 - y) * M_CO2)


def dmass_fraction(y: float) -> float:
    """Derivative of :func:`mass_fraction` with respect to the mole fraction [-]."""
    return M_O2 * M_CO2 / (y * M_O2 + (1.0 - y) * M_CO2) ** 2


class VLETable:
    """The CO2-O2 equilibrium table (see the module docstring).

    Parameters
    ----------
    data : mapping
        Arrays ``T`` [K], ``s`` [-], ``lnps`` (ln p_sat at the T nodes), ``p_max``
        [Pa] and one (nT, ns) array per quantity of :data:`QUANTITIES`.
    """

    def __init__(self, data):
        from scipy.interpolate import CubicSpline, RectBivariateSpline
        self.T_nodes = np.asarray(data["T"], float)
        self.s_nodes = np.asarray(data["s"], float)
        self.p_max = float(data["p_max"])
        self.T_min, self.T_max = float(self.T_nodes[0]), float(self.T_nodes[-1])
        self._lnps = CubicSpline(self.T_nodes, np.asarray(data["lnps"], float))
        self._dlnps = self._lnps.derivative()
        self._spl = {q: RectBivariateSpline(self.T_nodes, self.s_nodes, np.asarray(data[q], float),
                                            kx=3, ky=3, s=0) for q in QUANTITIES}

    @cached_property
    def buffer(self) -> np.ndarray:
        """The splines as one flat buffer for :mod:`cryothermal.properties.vle_kernel`."""
        from . import vle_kernel
        return vle_kernel.pack(self)

    def p_sat(self, T: float, compiled: bool = False) -> float:
        """Saturation pressure of pure CO2 [Pa] at `T` [K] (the table's own; `compiled`: from
        :mod:`.vle_kernel` inside the table's T range, the same number)."""
        if compiled and self.T_min <= T <= self.T_max:
            from . import vle_kernel
            return math.exp(vle_kernel.ln_p_sat(self.buffer, float(T))[0])
        return math.exp(float(self._lnps(T)))

    def _coordinate(self, T: float, p: float, block: str) -> tuple[float, float, float, float]:
        """s, ds/dT [1/K], ds/dp [1/Pa] and p_sat [Pa] at (T, p); raises outside the table."""
        state = f"T={T:.6g} K, p={p:.6g} Pa"
        if not (self.T_min <= T <= self.T_max):
            raise PropertyDomainError(FLUID, state, block, f"T outside the equilibrium table's "
                                      f"[{self.T_min:.3f}, {self.T_max:.3f}] K")
        L = float(self._lnps(T))
        Lm = math.log(self.p_max)
        if not (p > 0.0 and math.log(p) >= L - 1e-12 and p <= self.p_max):
            raise PropertyDomainError(FLUID, state, block, f"p outside the equilibrium table's "
                                      f"[p_sat,CO2(T) = {math.exp(L):.6g}, {self.p_max:.6g}] Pa")
        s = max((math.log(p) - L) / (Lm - L), 0.0)
        return s, -float(self._dlnps(T)) * (1.0 - s) / (Lm - L), 1.0 / (p * (Lm - L)), math.exp(L)

    def state(self, T: float, p: float, block: str = "CO2 vessel",
              quantities: tuple[str, ...] = QUANTITIES, compiled: bool = False) -> VLEState:
        """Equilibrium at `T` [K], `p` [Pa] with derivatives (the asked `quantities`).

        With `compiled`, from :mod:`.vle_kernel` (the same numbers; outside the
        table this method's own error).
        """
        if compiled:
            from . import vle_kernel
            nq = max(_INDEX[q] for q in quantities) + 1
            out = np.empty(vle_kernel.PER_Q * nq)
            ps, status = vle_kernel.state(self.buffer, float(T), float(p), nq, out)
            if status == vle_kernel.OK:
                o = out.tolist()
                return VLEState(T, p, ps, {q: o[3 * _INDEX[q]] for q in quantities},
                                {q: o[3 * _INDEX[q] + 1] for q in quantities},
                                {q: o[3 * _INDEX[q] + 2] for q in quantities})
        s, s_T, s_p, ps = self._coordinate(T, p, block)
        v, dT, dp = {}, {}, {}
        for q in quantities:
            spl = self._spl[q]
            f_s = float(spl.ev(T, s, dy=1))
            v[q] = float(spl.ev(T, s))
            dT[q] = float(spl.ev(T, s, dx=1)) + f_s * s_T
            dp[q] = f_s * s_p
        return VLEState(T, p, ps, v, dT, dp)

    def y(self, T: float, p: float, block: str = "CO2 vessel", compiled: bool = False) -> float:
        """Vapour O2 mole fraction [-] at `T` [K], `p` [Pa] (`compiled`: as :meth:`state`)."""
        if compiled:
            from . import vle_kernel
            y, status = vle_kernel.y(self.buffer, float(T), float(p))
            if status == vle_kernel.OK:
                return y
        s = self._coordinate(T, p, block)[0]
        return float(self._spl["y"].ev(T, s))

    def pressure(self, T: float, residual, block: str = "CO2 vessel", compiled: bool = False) -> float:
        """Pressure [Pa] in (p_sat(T), p_max] where ``residual(state)`` changes sign (increasing).

        ``residual`` takes a :class:`VLEState` with ``y`` and ``x`` and must grow
        with p; raises :class:`PropertyDomainError` if it has no zero in the table.
        `compiled`: the states as :meth:`state` with `compiled` (the same root).
        """
        from scipy.optimize import brentq
        if not (self.T_min <= T <= self.T_max):
            self._coordinate(T, self.p_max, block)
        lo, hi = self.p_sat(T, compiled), self.p_max

        def g(p):
            return residual(self.state(T, p, block, ("y", "x"), compiled))

        g_lo, g_hi = g(lo), g(hi)
        if g_lo > 0.0 or g_hi < 0.0:
            raise PropertyDomainError(FLUID, f"T={T:.6g} K", block, f"no equilibrium pressure "
                                      f"between p_sat,CO2 = {lo:.6g} Pa and {hi:.6g} Pa gives the "
                                      f"vapour composition asked")
        return brentq(g, lo, hi, xtol=1e-9, rtol=4.0 * np.finfo(float).eps, maxiter=200)


@cache
def default_table() -> VLETable:
    """The shipped table (loaded once)."""
    with resources.files("cryothermal.properties").joinpath("data", TABLE_FILE).open("rb") as fh:
        with np.load(fh) as z:
            return VLETable({k: z[k] for k in z.files})


# -- the mixture model itself (CoolProp; for the table's build and its tests) -----------------
def flash(T: float, p: float) -> dict:
    """Direct two-phase flash of CO2-O2 at `T` [K], `p` [Pa] with CoolProp's HEOS mixture.

    Returns
    -------
    dict
        The :data:`QUANTITIES` (enthalpies on the package's reference); at
        ``p = p_sat,CO2(T)`` pure CO2's saturated phases.
    """
    import CoolProp.CoolProp as CP
    co2 = _pure("CO2")
    co2.update(CP.QT_INPUTS, 1.0, T)
    ps = co2.p()
    if p <= ps * (1.0 + 1e-12):
        v = _phase(T, 0.0, co2.rhomolar(), CP.iphase_gas)
        co2.update(CP.QT_INPUTS, 0.0, T)
        l_ = _phase(T, 0.0, co2.rhomolar(), CP.iphase_liquid)
        return _result(0.0, 0.0, v, l_)
    mix = _mixture()
    y_ideal = 1.0 - ps / p
    for frac in (0.3, 0.5, 0.15, 0.7, 0.05, 0.85):  # a feed between liquid and vapour
        z = frac * y_ideal
        mix.set_mole_fractions([1.0 - z, z])
        try:
            mix.update(CP.PT_INPUTS, p, T)
        except ValueError:
            continue
        if 0.0 < mix.Q() < 1.0:
            break
    else:
        raise PropertyDomainError(FLUID, f"T={T:.6g} K, p={p:.6g} Pa", "VLE flash",
                                  "no two-phase solution found")
    x, y = mix.mole_fractions_liquid()[1], mix.mole_fractions_vapor()[1]
    rl, rv = mix.saturated_liquid_keyed_output(CP.iDmolar), mix.saturated_vapor_keyed_output(CP.iDmolar)
    return _result(y, x, _phase(T, y, rv, CP.iphase_gas), _phase(T, x, rl, CP.iphase_liquid))


def _result(y, x, v, l_) -> dict:
    return dict(y=y, x=x, rho_v=v["rho"], rho_l=l_["rho"], h_v=v["h"], h_l=l_["h"], cp_v=v["cp"],
                p_v=v["p"], p_l=l_["p"])


@cache
def _pure(name: str):
    import CoolProp.CoolProp as CP
    return CP.AbstractState("HEOS", name)


@cache
def _mixture():
    import CoolProp.CoolProp as CP
    return CP.AbstractState("HEOS", "CO2&O2")


@cache
def _h_ref() -> tuple[float, float]:
    """Enthalpies [J/kg] of CO2 and O2 as ideal gases at 298.15 K (the package's zero)."""
    import CoolProp.CoolProp as CP

    from .fluids import P_IDEAL, T_REF
    out = []
    for name in ("CO2", "O2"):
        st = _pure(name)
        st.update(CP.PT_INPUTS, P_IDEAL, T_REF)
        out.append(st.hmass())
    return tuple(out)


def _phase(T: float, z: float, rhomolar: float, phase: int) -> dict:
    """Properties of one phase of O2 mole fraction `z` at (T, molar density) [mixture HEOS]."""
    import CoolProp.CoolProp as CP
    if z > 0.0:
        st = CP.AbstractState("HEOS", "CO2&O2")
        st.set_mole_fractions([1.0 - z, z])
    else:
        st = CP.AbstractState("HEOS", "CO2")
    st.specify_phase(phase)
    st.update(CP.DmolarT_INPUTS, rhomolar, T)
    w = mass_fraction(z)
    h0 = (1.0 - w) * _h_ref()[0] + w * _h_ref()[1]
    return dict(rho=st.rhomass(), h=st.hmass() - h0, cp=st.cpmass(), p=st.p())


__all__ = ["FLUID", "QUANTITIES", "TABLE_FILE", "VLEState", "VLETable", "default_table", "flash",
           "mass_fraction"]
