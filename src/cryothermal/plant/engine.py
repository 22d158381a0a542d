"""Block 1 - the Diesel engine: torque, fuel, intake, combustion and exhaust.

Equations (paper appendix, block 1):

* shaft balance ``dn/dt = 60/(2 pi J) (C_m(n, g_r) - C_r)``            (1.1)
* torque ``C_m = g_r C_max(n)``, ``C_max = derate * C_max,air(n)``: the rack
  (regulation ratio) ``g_r`` is the fraction of full-load torque.
* fuel flow from the bsfc map: fuel per cycle is interpolated linearly in
  torque between map points (a piecewise Willans line) and linearly in speed.
* intake ``m_s = eta_v(n) rho_b V_d n / 120`` (four-stroke), at the OMM state.
* complete combustion of C_x H_y (see :mod:`cryothermal.properties.combustion`).
* exhaust energy balance (open system, fuel at 25 degC, LHV basis):
  ``m_e h_e(T_ex) = m_s h_s + m_fuel LHV - P_engine - Q_cool`` with
  ``Q_cool = x_cool(g_r) m_fuel LHV``: the fraction of the fuel energy rejected
  to coolant, oil and surroundings as a function of the relative load, from
  the map's ``[heat_rejection]`` table (``x_cool`` at full load times the
  table's ratio, interpolated linearly in load and held at the table's ends).

The compiled twin of these functions (and of the engine step of
:mod:`cryothermal.wiring`) is :mod:`.engine_kernel`, which the step runs on the
tables; the Python here is the reference and the exact-property path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import OperatingPointError
from ..parameters import EngineMap
from ..properties import Fluids, Fuel
from ..properties import mixtures as mx
from ..units import RPM, shaft_rate

OMEGA_PER_RPM = RPM


def speed_range(emap: EngineMap) -> tuple[float, float]:
    """Lowest and highest tabulated speed [rpm]."""
    return float(emap.n[0]), float(emap.n[-1])


def C_max(emap: EngineMap, n: float) -> float:
    """Full-load torque on the CO2/O2 charge at speed `n` [rpm] -> [N m]."""
    check_speed(emap, n)
    return emap.derate * float(np.interp(n, emap.n, emap.C_max_air))


def C_min(emap: EngineMap, n: float) -> float:
    """Lowest torque of the map at speed `n` (its lowest tabulated load) [N m]."""
    return float(emap.load[0]) * C_max(emap, n)


def check_speed(emap: EngineMap, n: float) -> None:
    lo, hi = speed_range(emap)
    if not (math.isfinite(n) and lo <= n <= hi):
        raise OperatingPointError(
            f"engine speed n = {n:g} rpm is outside the engine map; allowed [{lo:g}, {hi:g}] rpm")


def check_torque(emap: EngineMap, n: float, C: float) -> None:
    """Raise :class:`OperatingPointError` unless C_min(n) <= C <= C_max(n)."""
    cmax, cmin = C_max(emap, n), C_min(emap, n)
    if not (math.isfinite(C) and cmin * (1 - 1e-12) <= C <= cmax * (1 + 1e-12)):
        raise OperatingPointError(
            f"load torque C_r = {C:g} N m is outside the engine map at n = {n:g} rpm; "
            f"allowed [{cmin:.4g}, {cmax:.4g}] N m")


def torque(emap: EngineMap, n: float, g_r: float) -> float:
    """Engine torque C_m(n, g_r) [N m] for rack position `g_r` in [0, 1]."""
    return g_r * C_max(emap, n)


def fuel_flow(emap: EngineMap, n: float, C_m: float) -> float:
    """Fuel mass flow [kg/s] at speed `n` [rpm] and torque `C_m` [N m].

    Fuel per cycle at each tabulated speed is ``bsfc * P / (n/120)``; it is
    interpolated linearly in relative load (extrapolated linearly below the
    lowest tabulated load, the Willans line) and linearly in speed.
    """
    load = emap.load
    # fuel per cycle at the table points [kg/cycle]
    P_tab = emap.C_max_air[:, None] * emap.derate * load[None, :] * emap.n[:, None] * OMEGA_PER_RPM
    q_tab = emap.bsfc_air / emap.derate * P_tab / (emap.n[:, None] / 120.0)
    q_load = np.array([np.interp(n, emap.n, q_tab[:, j]) for j in range(len(load))])
    x = C_m / C_max(emap, n)
    if x < load[0]:
        q = q_load[0] + (x - load[0]) * (q_load[1] - q_load[0]) / (load[1] - load[0])
    else:
        q = float(np.interp(x, load, q_load))
    return q * n / 120.0


def intake_flow(emap: EngineMap, n: float, rho_b: float) -> float:
    """Engine intake mass flow m_s [kg/s] at speed `n` and manifold density `rho_b`."""
    return float(np.interp(n, emap.n, emap.eta_v)) * rho_b * emap.V_d * n / 120.0


@dataclass(frozen=True)
class Exhaust:
    """Engine outlet state.

    Attributes
    ----------
    m_e : float
        Exhaust mass flow [kg/s].
    w : dict
        Exhaust mass fractions of O2, CO2, H2O [-].
    g_eox : float
        O2 mass fraction of the exhaust [-].
    T_ex : float
        Exhaust temperature [K].
    h_ex : float
        Exhaust enthalpy [J/kg].
    Q_cool : float
        Heat rejected to cooling water, oil and surroundings [W].
    lambda_ox : float
        O2 excess ratio (O2 fed over O2 burnt) [-].
    """

    m_e: float
    w: dict
    g_eox: float
    T_ex: float
    h_ex: float
    Q_cool: float
    lambda_ox: float


def x_cool(emap: EngineMap, g_r: float) -> float:
    """Fraction [-] of the fuel's LHV rejected to coolant, oil and surroundings at relative load `g_r`."""
    return emap.x_cool * float(np.interp(g_r, emap.cool_load, emap.cool_rel))


def exhaust(fl: Fluids, emap: EngineMap, fuel: Fuel, m_s: float, g_sox: float, h_s: float,
            m_fuel: float, P_engine: float, p_ex: float, lambda_min: float,
            g_r: float = 1.0) -> Exhaust:
    """Combustion products and exhaust temperature from the engine energy balance.

    `g_r` is the relative load C_m / C_max(n) [-], which sets the heat rejected
    (:func:`x_cool`).
    """
    O2_in = g_sox * m_s
    O2_burnt = fuel.a_O2 * m_fuel
    lam = O2_in / O2_burnt if O2_burnt > 0 else math.inf
    if lam < lambda_min:
        raise OperatingPointError(
            f"O2 excess ratio {lam:.3f} at the engine is below its minimum {lambda_min:g}: "
            f"the intake (g_sox = {g_sox:.3f}, m_s = {m_s * 1e3:.2f} g/s) cannot burn "
            f"{m_fuel * 1e3:.3f} g/s of fuel")
    m_e = m_s + m_fuel
    m_O2 = O2_in - O2_burnt
    m_CO2 = (1.0 - g_sox) * m_s + fuel.b_CO2 * m_fuel
    m_H2O = fuel.c_H2O * m_fuel
    w = {"O2": m_O2 / m_e, "CO2": m_CO2 / m_e, "H2O": m_H2O / m_e}
    Q_cool = x_cool(emap, g_r) * m_fuel * fuel.LHV
    h_ex = (m_s * h_s + m_fuel * fuel.LHV - P_engine - Q_cool) / m_e
    T_ex = mx.T_from_h(fl, h_ex, p_ex, w, 700.0, "engine exhaust")
    return Exhaust(m_e, w, w["O2"], T_ex, h_ex, Q_cool, lam)


def shaft_derivative(J: float, C_m: float, C_r: float) -> float:
    """dn/dt [rpm/s] of the engine shaft, eq. 1.1."""
    return shaft_rate(J, C_m - C_r)
