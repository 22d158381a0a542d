"""Block 10 - the liquid-oxygen vessel (SO).

Liquid and vapour O2 in equilibrium at ``p_so`` (so ``T_so = T_sat(p_so)``).
O2 vapour is produced by the heat the evaporator coil draws from the CO2
vessel (VLOX open) and by the heat leak, and leaves to the OSH:

* vapour mass (10.1): ``dM_oxg/dt = m_ox_evap - m_ox``, ``M_oxg = rho_v,sat(p_so) V_v``
* ``m_ox_evap = (Q_ev + Q_ox_s) / h_fg(p_so)``.

so ``dp_so/dt = (m_ox_evap - m_ox) / (V_v drho_v,sat/dp)``, with the analytic slope
of the saturated vapour density along the saturation line
(``Fluids.saturation_p_slopes``): on the tables the derivative of the tables'
interpolant of ``ln rho_v(ln p)`` (consistent with the density they give), on the
exact path CoolProp's saturation derivative of HEOS (Clausius-Clapeyron).  A
central difference of the density (step 1e-4 p_so) was used before.

As for the CO2 vessel, the ullage volume is fixed (the liquid level fall over
a mission is not modelled; it would lower the vapour produced per unit of
heat by rho_v/rho_l = 0.5 %).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..properties import Fluids
from . import evaporator_kernel as kernel

BLOCK = "LOX vessel"


@dataclass(frozen=True)
class LOXState:
    """Saturation state of the LOX vessel.

    Attributes
    ----------
    T_so : float
        Temperature [K].
    h_v, h_l : float
        Saturated vapour and liquid enthalpies [J/kg].
    h_fg : float
        Enthalpy of vaporisation [J/kg].
    drho_v_dp : float
        Derivative of the saturated vapour density with pressure [kg/(m3 Pa)].
    """

    T_so: float
    h_v: float
    h_l: float
    h_fg: float
    drho_v_dp: float


_new = object.__new__


def state_record(T_so: float, h_v: float, h_l: float, h_fg: float, drho_v_dp: float) -> LOXState:
    """A :class:`LOXState` built without the frozen dataclass's field-by-field ``__init__``."""
    r = _new(LOXState)
    r.__dict__.update(T_so=T_so, h_v=h_v, h_l=h_l, h_fg=h_fg, drho_v_dp=drho_v_dp)
    return r


def saturation(fl: Fluids, p_so: float, compiled: bool = True) -> LOXState:
    """LOX vessel state at pressure `p_so` [Pa].

    On the tables (`fl` with ``buffers``) and with `compiled`, from the compiled
    :func:`.evaporator_kernel.lox_saturation` (the same operations); the Python below
    is the reference, and the path for the exact properties and states outside the tables.
    ``drho_v_dp`` is the analytic slope of the saturated vapour's density.
    """
    if compiled and getattr(fl, "buffers", None) is not None:
        T_so, h_v, h_l, h_fg, drho, _, _, st = kernel.lox_saturation(fl.buffers["O2"], float(p_so))
        if st == kernel.OK:
            return state_record(T_so, h_v, h_l, h_fg, drho)
    v, _, _, drho = fl.saturation_p_slopes("O2", p_so, "vapour", BLOCK)
    l_ = fl.saturation_p("O2", p_so, "liquid", BLOCK)
    return LOXState(v.T, v.h, l_.h, v.h - l_.h, drho)


def evaporation(Q_ev: float, Q_ox_s: float, h_fg: float) -> float:
    """O2 vapour produced [kg/s] by the coil duty and the heat leak."""
    return (Q_ev + Q_ox_s) / h_fg


def pressure_derivative(m_ox_evap: float, m_ox: float, V_v: float, drho_v_dp: float) -> float:
    """dp_so/dt [Pa/s], eq. 10.1."""
    return (m_ox_evap - m_ox) / (V_v * drho_v_dp)
