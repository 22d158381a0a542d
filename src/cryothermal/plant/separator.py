"""Block 3 - exhaust gas cooler, water condenser and separator (WC and WS).

The exhaust is spray-cooled by fresh water (itself cooled by sea water) to
``T_ws = T_e + dT_ws``; the gas leaving is saturated with water vapour.  The
model treats the whole gas sent on (``m_e1``, both to the OMM and to the
compressor) as the dry O2/CO2 mixture of O2 mass fraction ``g_deox``: all
combustion water is drained (``m_H2O``, of which ``m_H2O_dh`` is the vapour the
saturated gas carries).

Simplification, stated: the paper's plant dries only the compressor branch
(its de-hydrating filter DH sits downstream of the compressor), so the gas
recirculated to the OMM carries the vapour, 2.2-2.4 mol % at 20 degC and
1.05 bar.  ``scripts/estimate_recirculated_water.py`` estimates what carrying it
would change at the three design points: 0.15-0.24 g/s of vapour loops through
the engine (1.8-2.1 mol % of its feed, at or slightly above saturation at T_b:
a light mist at maximum power); the exhaust is 0.5-1.4 K hotter (water has a
lower molar heat capacity than the CO2 it displaces); the compressor turns
2.3-2.4 % faster and needs 1.4 % more power (CLF 7.85 -> 7.96 % at maximum
power), its intercooler draining 0.01-0.03 g/s; T_sc, p_sc and m_ox are
unchanged to first order (the DH still delivers dry gas to the cold end).

Composition and temperature follow the inlet (the
paper's simplification, its footnote 2); the only state is the pressure:

* mass (3.1): ``dM_gsc/dt = m_e - m_e1 - m_H2O``, with the dry-gas inventory
  ``M_gsc = rho(T_ws, p_c - p_w, g_deox) V_ws`` (Dalton, water vapour at its
  saturation pressure p_w).
* energy (quasi-static): ``Q_wc = m_e h_ex - m_e1 h_e1 - m_H2O h_w,liq``.

The pressure equation (:func:`pressure_rate`) needs the slopes of the inventory
``M_gsc(p_c, g_deox, T_ws)``: its analytic slopes, the species' property slopes
by Dalton's rule (:func:`cryothermal.plant.omm.dry_gas_slopes`) and the slope of
the water saturation line (``Fluids.saturation_p_slopes``).  On the tables these
are the derivatives of the tables' interpolants (consistent with the densities
the tables give), on the exact path CoolProp's analytic derivatives of HEOS.
One-sided differences of the inventory (steps 1e-5 p_c, 1e-6 in g_deox, 1e-3 K)
were used before; ``tests/test_slopes.py`` compares the two, and the change
moved the stored reference run (``tests/data/reference_outputs.json``, written
again with it) by the differences' truncation error (:mod:`.omm`).  On the tables
(:class:`~cryothermal.properties.tables.TableFluids`) the functions call their
compiled twins in :mod:`.separator_kernel` (the same operations); the Python
here is the reference and the exact-property path.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..properties import Fluids
from ..properties import mixtures as mx
from . import separator_kernel as kernel
from .omm import dry_gas_slopes

BLOCK = "water separator"


@dataclass(frozen=True)
class SeparatorResult:
    """Separator outlet.

    Attributes
    ----------
    T_ws : float
        Gas temperature leaving the separator [K].
    g_deox : float
        O2 mass fraction of the dry gas [-].
    m_e1 : float
        Dry gas leaving [kg/s] (m_e - m_H2O at steady state).
    m_H2O : float
        Water drained [kg/s].
    m_H2O_dh : float
        Part of it removed as vapour by the de-hydrating filter [kg/s].
    h_e1 : float
        Enthalpy of the dry gas [J/kg].
    Q_wc : float
        Heat removed by the spray cooler [W].
    p_w : float
        Water vapour partial pressure [Pa].
    """

    T_ws: float
    g_deox: float
    m_e1: float
    m_H2O: float
    m_H2O_dh: float
    h_e1: float
    Q_wc: float
    p_w: float


def separate(fl: Fluids, m_e: float, w_e: dict, h_ex: float, p_c: float, T_ws: float,
             compiled: bool = True) -> SeparatorResult:
    """Cool the exhaust to `T_ws` [K], condense and drain all its water (quasi-static).

    `m_e` [kg/s] of exhaust of mass fractions `w_e` and enthalpy `h_ex` [J/kg] at `p_c` [Pa];
    `compiled` False runs the Python reference on the tables too.
    """
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        *r, st = kernel.separate(*a, m_e, w_e["O2"], w_e["H2O"], h_ex, p_c, T_ws)
        if st == 0:
            return SeparatorResult(T_ws, *r)
    m_H2O = w_e["H2O"] * m_e
    m_dry = m_e - m_H2O
    g_deox = w_e["O2"] * m_e / m_dry
    p_w = fl.p_sat("H2O", T_ws, BLOCK)
    y_w = p_w / p_c
    # vapour carried by the saturated gas: n_w / n_dry = y_w / (1 - y_w)
    M_dry = mx.molar_mass(fl, mx.dry(g_deox))
    m_dh = m_dry * y_w / (1.0 - y_w) * fl.M["H2O"] / M_dry
    h_e1 = mx.gas(fl, T_ws, p_c - p_w, mx.dry(g_deox), BLOCK).h
    h_w = fl.liquid("H2O", T_ws, p_c, BLOCK).h
    Q_wc = m_e * h_ex - m_dry * h_e1 - m_H2O * h_w
    return SeparatorResult(T_ws, g_deox, m_dry, m_H2O, m_dh, h_e1, Q_wc, p_w)


def pressure_rate(fl: Fluids, p_c: float, T_ws: float, g_deox: float, p_w: float, V_ws: float,
                  dMws: float, dg_deox: float, dT_ws_dt: float,
                  compiled: bool = True) -> tuple[float, float]:
    """dp_c/dt [Pa/s] from the dry-gas mass balance (eq. 3.1), and that mass M_ws [kg].

    ``dM_ws/dt = dMws`` [kg/s] with the inventory ``M_ws = rho(T_ws, p_c - p_w(T_ws), g_deox)
    V_ws`` moving also with its composition (rate `dg_deox` [1/s]) and temperature
    (rate `dT_ws_dt` [K/s], the water vapour at its saturation pressure p_w [Pa]):
    ``dp_c/dt = (dMws - dM/dg dg_deox/dt - dM/dT dT_ws/dt) / (dM/dp_c)``, with the analytic
    slopes of the inventory (``dM/dT`` along the water's saturation line, ``dp_w/dT =
    1 / (dT_sat/dp)``).  `compiled` False runs the Python reference on the tables too.
    """
    a = getattr(fl, "mixture_args", None)
    if compiled and a is not None:
        rate, Mws0, st = kernel.pressure_rate(*a, p_c, T_ws, g_deox, p_w, V_ws, dMws, dg_deox,
                                              dT_ws_dt)
        if st == 0:
            return rate, Mws0
    rho, h, rho_p, rho_T, rho_g, h_p, h_T, h_g = dry_gas_slopes(fl, T_ws, p_c - p_w, g_deox, BLOCK)
    Mws0 = rho * V_ws
    dMws_dp = rho_p * V_ws
    rate_other = 0.0
    if dg_deox != 0.0:
        rate_other += rho_g * V_ws * dg_deox
    if dT_ws_dt != 0.0:
        dTdp = fl.saturation_p_slopes("H2O", p_w, "vapour", BLOCK)[1]
        rate_other += (rho_T - rho_p / dTdp) * V_ws * dT_ws_dt
    return (dMws - rate_other) / dMws_dp, Mws0
