"""Block 7 - the two-stage liquefaction-loop compressor (LLC) with intercooler.

A two-stage reciprocating compressor driven at variable speed ``n_c`` (the
paper's "two stage electric compressor"; its data are not in the paper):

* efficiencies from the compressor map (``parameters/compressor_map.toml``),
  functions of the speed ``n_c`` and the overall pressure ratio
  ``r = p_out / p_in``: the isentropic efficiency ``eta_is(n_c, r)`` of each
  stage and the 1st-stage volumetric efficiency ``eta_vol(n_c, r)`` (clearance
  re-expansion, valve throttling, suction heating and leakage; the map's
  header gives the loss model and its sources).  Between grid points a bicubic
  spline; outside the grid the speed and the ratio are clamped to it (the
  value at the nearest edge).
* delivered flow, set by the first stage: ``m_de = eta_vol rho_in V_sw n_c / 60``;
  the stages share the ratio ``sqrt(r)`` (the minimum-work split for equal
  inlet temperatures).  Given ``m_de``, the speed solves this equation by a
  fixed point (``eta_vol`` changes by under 0.2 % per 1 % of speed, so it
  contracts fast).
* each stage adiabatic, real-gas (Dalton) enthalpy and entropy:
  ``h_2 = h_1 + (h_2s - h_1)/eta_is``.
* intercooler to ``T_e + dT_ic``; the post-cooler is its own block.
* shaft: ``P_shaft = m_de (w_1 + w_2) / eta_mech``, ``C_rc = P_shaft / omega_c``;
  dynamics (7.1) ``dn_c/dt = 60/(2 pi J_c) (C_mc - C_rc)``.

On the property tables the model's compressor step (delivered flow, OSH
hot-side drop, compression, motor, post-cooler) runs compiled
(:mod:`cryothermal.plant.compressor_kernel`, through :func:`step_compiled`);
the Python here is the reference and the exact-property path, and the two
agree to rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from scipy.interpolate import RectBivariateSpline

from ..errors import InputError
from ..parameters.maps import CompressorMap
from ..properties import Fluids
from ..properties import mixtures as mx
from ..units import rpm_to_rad_s, shaft_rate
from . import compressor_kernel as kernel

BLOCK = "compressor"


@dataclass(frozen=True)
class CompressorResult:
    """Compressor operating state.

    Attributes
    ----------
    n_c : float
        Speed [rpm].
    eta_vol : float
        Volumetric efficiency [-].
    p_mid : float
        Intermediate pressure [Pa].
    T_2, T_ic, T_out : float
        1st-stage outlet, intercooler outlet and 2nd-stage outlet temperatures [K].
    h_out : float
        Enthalpy at the 2nd-stage outlet [J/kg].
    P_shaft : float
        Shaft power [W].
    C_rc : float
        Load torque on the motor [N m].
    Q_ic : float
        Intercooler duty [W].
    w_iso : float
        Reversible isothermal work at the inlet temperature [J/kg].
    eta_is : float
        Isentropic efficiency of each stage at this speed and ratio [-].
    """

    n_c: float
    eta_vol: float
    p_mid: float
    T_2: float
    T_ic: float
    T_out: float
    h_out: float
    P_shaft: float
    C_rc: float
    Q_ic: float
    w_iso: float
    eta_is: float


_FIELDS = tuple(f.name for f in fields(CompressorResult))


def _result(values) -> CompressorResult:
    """The :class:`CompressorResult` of the field values in their order, built without the
    frozen dataclass's ``__init__`` (one ``object.__setattr__`` a field): the same object at
    half the cost, for the compiled path."""
    res = object.__new__(CompressorResult)
    res.__dict__.update(zip(_FIELDS, values))
    return res


_SPLINES: dict[int, tuple[CompressorMap, RectBivariateSpline, RectBivariateSpline]] = {}


def _splines(cmap: CompressorMap) -> tuple[RectBivariateSpline, RectBivariateSpline]:
    """Bicubic splines of the map's eta_is and eta_vol, built once per map."""
    hit = _SPLINES.get(id(cmap))
    if hit is None or hit[0] is not cmap:
        hit = (cmap, RectBivariateSpline(cmap.n_c, cmap.r, cmap.eta_is),
               RectBivariateSpline(cmap.n_c, cmap.r, cmap.eta_vol))
        _SPLINES[id(cmap)] = hit
    return hit[1], hit[2]


_PACKED: dict[int, tuple[CompressorMap, np.ndarray]] = {}


def _packed_map(cmap: CompressorMap) -> np.ndarray:
    """The map's splines packed for the kernels (:func:`.compressor_kernel.pack_map`), once per map."""
    hit = _PACKED.get(id(cmap))
    if hit is None or hit[0] is not cmap:
        hit = (cmap, kernel.pack_map(cmap, *_splines(cmap)))
        _PACKED[id(cmap)] = hit
    return hit[1]


def efficiencies(cmap: CompressorMap, n_c: float, r: float, eta_is_scale: float = 1.0
                 ) -> tuple[float, float]:
    """Isentropic and volumetric efficiency [-] at speed `n_c` [rpm] and overall ratio `r` [-].

    Speed and ratio are clamped to the map's grid (the value at the nearest edge).
    `eta_is_scale` multiplies the isentropic efficiency.
    """
    s_is, s_vol = _splines(cmap)
    n = float(np.clip(n_c, cmap.n_c[0], cmap.n_c[-1]))
    x = float(np.clip(r, cmap.r[0], cmap.r[-1]))
    eta_is = eta_is_scale * float(s_is(n, x)[0, 0])
    if eta_is >= 1.0:
        raise InputError(f"[compressor] eta_is_scale = {eta_is_scale:g} makes the isentropic efficiency "
                         f"{eta_is:.4f} at n_c = {n:g} rpm, r = {x:g}; it must stay below 1")
    return eta_is, float(s_vol(n, x)[0, 0])


def _suction(fl: Fluids, T_in: float, p_in: float, w: dict):
    """Suction state and its ideal-gas gamma."""
    st_in = mx.gas(fl, T_in, p_in, w, BLOCK)
    return st_in, st_in.cp / (st_in.cp - mx.gas_constant(fl, w))


def _stage(fl: Fluids, st_in, gam: float, T_in: float, p_in: float, p_out: float, w: dict,
           eta_is: float):
    """Outlet enthalpy and temperature of one adiabatic stage from the suction state `st_in`."""
    T_guess = T_in * (p_out / p_in) ** ((gam - 1.0) / gam)
    _, st_s = mx.T_isentropic(fl, st_in.s, p_out, w, T_guess, BLOCK)
    h_out = st_in.h + (st_s.h - st_in.h) / eta_is
    return h_out, mx.T_from_h(fl, h_out, p_out, w, T_guess, BLOCK)


def speed_for(cmap: CompressorMap, m_de: float, rho_in: float, V_sw: float, r: float) -> float:
    """Speed [rpm] at which the 1st stage delivers `m_de` [kg/s] (fixed point on eta_vol)."""
    n_c = m_de / (0.85 * rho_in * V_sw) * 60.0  # start from a mid-map eta_vol
    for _ in range(60):
        n_new = m_de / (efficiencies(cmap, n_c, r)[1] * rho_in * V_sw) * 60.0
        if abs(n_new - n_c) <= 1e-13 * n_new:
            return n_new
        n_c = n_new
    return n_c


def compress(fl: Fluids, par, m_de: float, p_in: float, T_in: float, p_out: float,
             g_deox: float, T_e: float, *, cmap: CompressorMap, compiled: bool = True
             ) -> CompressorResult:
    """Operating state of the compressor delivering `m_de` [kg/s] from `p_in` to `p_out`.

    `par` is the ``[compressor]`` section, `cmap` its efficiency map.  On the property
    tables (`compiled`) it runs in :func:`.compressor_kernel.compress` (the same numbers);
    False runs the Python below (the reference; always so on the exact path).
    """
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        *v, st = kernel.compress(*a, _packed_map(cmap), float(par.V_sw), float(par.eta_is_scale),
                                 float(par.dT_ic), float(par.eta_mech), float(m_de), float(p_in),
                                 float(T_in), float(p_out), float(g_deox), float(T_e))
        if st == 0:
            return _result(v)
    w = mx.dry(g_deox)
    p_mid = math.sqrt(p_in * p_out)
    r = p_out / p_in
    st_in, gam = _suction(fl, T_in, p_in, w)
    n_c = speed_for(cmap, m_de, st_in.rho, par.V_sw, r)
    eta_is, eta_vol = efficiencies(cmap, n_c, r, par.eta_is_scale)
    h_2, T_2 = _stage(fl, st_in, gam, T_in, p_in, p_mid, w, eta_is)
    T_ic = T_e + par.dT_ic
    st_ic, gam_ic = _suction(fl, T_ic, p_mid, w)
    h_out, T_out = _stage(fl, st_ic, gam_ic, T_ic, p_mid, p_out, w, eta_is)
    P_shaft = m_de * ((h_2 - st_in.h) + (h_out - st_ic.h)) / par.eta_mech
    omega = rpm_to_rad_s(n_c)
    st_iso = mx.gas(fl, T_in, p_out, w, BLOCK)
    w_iso = (st_iso.h - st_in.h) - T_in * (st_iso.s - st_in.s)
    return CompressorResult(n_c, eta_vol, p_mid, T_2, T_ic, T_out, h_out, P_shaft,
                            P_shaft / omega, m_de * (h_2 - st_ic.h), w_iso, eta_is)


def delivered_flow(fl: Fluids, par, n_c: float, p_in: float, T_in: float, p_out: float,
                   g_deox: float, *, cmap: CompressorMap) -> float:
    """Mass flow [kg/s] delivered at speed `n_c` [rpm] (used by the dynamic model)."""
    st_in, _ = _suction(fl, T_in, p_in, mx.dry(g_deox))
    return efficiencies(cmap, n_c, p_out / p_in)[1] * st_in.rho * par.V_sw * n_c / 60.0


def shaft_derivative(J_c: float, C_mc: float, C_rc: float) -> float:
    """dn_c/dt [rpm/s], eq. 7.1."""
    return shaft_rate(J_c, C_mc - C_rc)


def pack(P, m_de_min: float) -> tuple[np.ndarray, np.ndarray]:
    """The packed parameters and efficiency map of :func:`step_compiled` (build once per set).

    Parameters
    ----------
    P : Parameters
        The parameter set.
    m_de_min : float
        Smallest flow of the load torque's work per revolution [kg/s] (``wiring.M_DE_MIN``).

    Returns
    -------
    (ndarray, ndarray)
        :func:`.compressor_kernel.pack_parameters` and :func:`.compressor_kernel.pack_map`.
    """
    return kernel.pack_parameters(P, m_de_min), _packed_map(P.compressor_map)


def step_compiled(fl, par: np.ndarray, mp: np.ndarray, n_c: float, p_c: float, p_sc: float,
                  g_deox: float, T_ws: float, T_e: float, p_c_set: float, V_c: float | None,
                  dp_warm: float | None) -> dict | None:
    """The model's compressor step (eqs. 4-8) in the compiled kernel on the tables `fl`.

    Parameters
    ----------
    fl : TableFluids
        Property tables (their ``mixture_args``).
    par, mp : ndarray
        :func:`pack` of the parameter set.
    n_c, p_c, p_sc : float
        Compressor speed [rpm], separator and CO2-vessel pressures [Pa].
    g_deox, T_ws : float
        O2 mass fraction of the dry gas [-], separator temperature [K].
    T_e, p_c_set : float
        Sea-water temperature [K], separator pressure set point [Pa].
    V_c : float or None
        Motor voltage given [V] (open loop), None for the P law.
    dp_warm : float or None
        The OSH hot-side drop of a previous evaluation [Pa] (start of the fixed point).

    Returns
    -------
    dict or None
        The keys of ``CryothermalModel._compressor`` (``comp`` a :class:`CompressorResult`),
        or None when the kernel leaves the state to the Python reference (outside the
        tables, or a case the reference raises on).
    """
    if V_c is None:
        V_c = math.nan
    elif not math.isfinite(V_c):
        return None
    v, st = kernel.step(*fl.mixture_args, par, mp, float(n_c), float(p_c), float(p_sc),
                        float(g_deox), float(T_ws), float(T_e), float(p_c_set), float(V_c),
                        math.nan if dp_warm is None else float(dp_warm))
    if st != 0:
        return None
    v = v.tolist()
    T_1, m_de, dp_hot, p_1, m_ref = v[:kernel.S_N_C]
    P_shaft, V_c, C_mc, P_comp, h_1, Q_pc = v[kernel.S_P_SHAFT:]
    comp = _result(v[kernel.S_N_C:kernel.S_P_SHAFT])
    return dict(T_1=T_1, m_de=m_de, dp_hot=dp_hot, p_1=p_1, m_ref=m_ref, comp=comp, C_rc=comp.C_rc,
                P_shaft=P_shaft, V_c=V_c, C_mc=C_mc, P_comp=P_comp, h_1=h_1, Q_pc=Q_pc)
