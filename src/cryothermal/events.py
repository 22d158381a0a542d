"""The model's events: every limit of the plant declared once, with its condition and message.

Each :class:`Limit` has a condition, an event function positive beyond the
limit, and the message the run reports when it is reached.  The integrators
only locate the zeros (:mod:`cryothermal.solvers.dynamic`); what a limit means
and says lives here.  The conditions read the run's state vector `y` (the 12
states, then the quadratures of :data:`QUADRATURES`) through a context `ode`
with ``ode.model`` (parameters), ``ode.schedule`` (inputs over time) and the
engine-map speed limits ``ode.n_stall`` and ``ode.n_over``.

Adding a limit: one :class:`Limit` row (and a ``[limits]`` key in the
scenario files follows from :data:`LIMITS`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .plant import engine, evaporator
from .states import N_STATES, index

#: quadratures integrated with the states: (symbol, auxiliary integrated, unit, meaning, gross
#: flow of the same quantity, whose size sets the error weight of the quadrature)
QUADRATURES = (
    ("M_fuel", "m_fuel", "kg", "fuel burnt since the start", "m_fuel"),
    ("M_ox_fed", "m_ox", "kg", "O2 sent from the LOX vessel to the OMM since the start", "m_ox"),
    ("M_ox_evap", "m_ox_evap", "kg", "liquid O2 evaporated in the LOX vessel since the start", "m_ox"),
    ("M_lcd", "m_lcd", "kg", "liquid CO2 stored since the start", "m_de"),
    ("M_H2O", "m_H2O", "kg", "water drained since the start", "m_fuel"),
    ("I_b", "dM_b_dt", "kg", "integral of the OMM net gas inflow", "m_s"),
    ("I_box", "dM_box_dt", "kg", "integral of the OMM net O2 inflow", "m_s"),
    ("I_ws", "dM_ws_dt", "kg", "integral of the separator net dry-gas inflow", "m_e1"),
    ("I_vox", "dM_vox_dt", "kg", "integral of the CO2 vessel net O2 inflow", "m_de"),
    ("I_vcd", "dM_vcd_dt", "kg", "integral of the CO2 vessel net CO2 vapour inflow", "m_de"),
    ("I_oxg", "dM_oxg_dt", "kg", "integral of the LOX vessel net vapour inflow", "m_ox"),
    ("I_ws_defect", "O2_ws_defect", "kg", "O2 added to the separator by its instantaneous composition",
     "m_e1"),
    ("E_engine", "P_engine", "J", "engine shaft work since the start", "P_engine"),
    ("E_comp", "P_comp", "J", "compressor electric energy since the start", "P_comp"),
)
QUAD_NAMES = tuple(q[0] for q in QUADRATURES)
I_Q_EVAP = N_STATES + QUAD_NAMES.index("M_ox_evap")
I_Q_LCD = N_STATES + QUAD_NAMES.index("M_lcd")
I_N, I_PSO, I_NC, I_TSC = index("n"), index("p_so"), index("n_c"), index("T_sc")
I_GSOX, I_ZOX, I_ZF = index("g_sox"), index("z_ox"), index("z_f")
#: the run stops when the engine speed leaves the map's range by more than this fraction
SPEED_MARGIN = 0.10


@dataclass(frozen=True)
class Limit:
    """A limit of the plant watched during a run.

    Attributes
    ----------
    name : str
        Key (scenario ``[limits]``, event kind).
    condition : callable
        ``condition(ode, y, t) -> float``, positive beyond the limit (its unit in `unit`).
    message : callable
        ``message(ode, t, y) -> str``, what the run says when it is reached.
    unit : str
        Unit of the condition.
    physical : bool
        A physical limit of the plant, which a scenario may only warn about; False
        for the engine leaving its map, which always ends the run.
    """

    name: str
    condition: Callable
    message: Callable
    unit: str
    physical: bool = True


def _ocv_demand(ode, y, t: float) -> float:
    """Unclipped output of the O2 PID [-] at state `y`."""
    c = ode.model.p.controllers
    g_set = ode.schedule.at(t).g_sox_set
    return (c.Kp_ox * (g_set - y[I_GSOX]) + y[I_ZOX]
            - c.Kd_ox * (y[I_GSOX] - y[I_ZF]) / c.Tf_ox)


def _stall_message(ode, t: float, y) -> str:
    em = ode.model.p.engine_map
    lo, hi = engine.speed_range(em)
    u = ode.schedule.at(t, left=True)
    cmax = engine.C_max(em, min(max(u.n_set, lo), hi))
    extra = ""
    if u.C_r > cmax:
        extra = (f": the load torque C_r = {u.C_r:.4g} N m is more than the engine can give "
                 f"(C_max = {cmax:.4g} N m at the set speed {u.n_set:g} rpm, "
                 f"{engine.C_max(em, lo):.4g} N m at {lo:g} rpm)")
    return (f"the engine stalled at t = {t:.6g} s: its speed fell to {y[I_N]:.0f} rpm, "
            f"{SPEED_MARGIN:.0%} below the engine map's lowest speed {lo:g} rpm{extra}")


def _overspeed_message(ode, t: float, y) -> str:
    hi = engine.speed_range(ode.model.p.engine_map)[1]
    u = ode.schedule.at(t, left=True)
    return (f"the engine oversped at t = {t:.6g} s: its speed rose to {y[I_N]:.0f} rpm, "
            f"{SPEED_MARGIN:.0%} above the engine map's highest speed {hi:g} rpm "
            f"(load torque C_r = {u.C_r:.4g} N m, set speed {u.n_set:g} rpm)")


def coil_wall(ode, y) -> float:
    """Outer wall temperature of the open LOX evaporator coil [K] at state `y`."""
    model = ode.model
    p_so = y[I_PSO]
    T_so = model.fl.T_sat("O2", p_so, "evaporator")
    return evaporator.coil(model.fl, model.p.evaporator, y[I_TSC], p_so, T_so).T_wo


def _frost_message(ode, t: float, y) -> str:
    return (f"the LOX evaporator coil's outer wall reached the CO2 triple point at t = {t:.6g} s: "
            f"T_wall_coil = {coil_wall(ode, y) - 273.15:.2f} degC with T_sc = {y[I_TSC] - 273.15:.2f} "
            f"degC; CO2 would freeze on the coil (a longer coil or a thicker wall, [evaporator])")


#: every limit, in the order they are watched
LIMIT_TABLE: tuple[Limit, ...] = (
    Limit("stall", lambda o, y, t: o.n_stall - y[I_N], _stall_message, "rpm", physical=False),
    Limit("overspeed", lambda o, y, t: y[I_N] - o.n_over, _overspeed_message, "rpm", physical=False),
    Limit("lox_exhausted", lambda o, y, t: y[I_Q_EVAP] - o.model.p.lox_vessel.M_lox0,
          lambda o, t, y: (f"the LOX is exhausted at t = {t:.6g} s: the {o.model.p.lox_vessel.M_lox0:g} "
                           f"kg of liquid O2 in the vessel at the start ([lox_vessel] M_lox0) have "
                           f"evaporated"), "kg"),
    Limit("co2_full", lambda o, y, t: o.model.p.co2_vessel.M_l + y[I_Q_LCD] - o.model.p.co2_vessel.M_max,
          lambda o, t, y: (f"the CO2 vessel is full at t = {t:.6g} s: {o.model.p.co2_vessel.M_max:g} kg "
                           f"of liquid CO2 stored ([co2_vessel] M_max, {o.model.p.co2_vessel.M_l:g} kg "
                           f"at the start)"), "kg"),
    Limit("co2_freeze", lambda o, y, t: o.model.T_triple_CO2 - y[I_TSC],
          lambda o, t, y: (f"the CO2 vessel reached the CO2 triple point at t = {t:.6g} s: T_sc = "
                           f"{y[I_TSC] - 273.15:.2f} degC; CO2 would freeze on the evaporator coil"), "K"),
    Limit("coil_frost", lambda o, y, t: o.model.T_triple_CO2 - coil_wall(o, y), _frost_message, "K"),
    Limit("compressor_limit", lambda o, y, t: y[I_NC] - o.model.p.compressor.n_c_max,
          lambda o, t, y: (f"the compressor reached its speed limit at t = {t:.6g} s: n_c = "
                           f"{y[I_NC]:.0f} rpm ([compressor] n_c_max = "
                           f"{o.model.p.compressor.n_c_max:g} rpm)"), "rpm"),
    Limit("ocv_saturated", lambda o, y, t: _ocv_demand(o, y, t) - 1.0,
          lambda o, t, y: (f"the O2 control valve OCV saturated at t = {t:.6g} s: the O2 loop asks for "
                           f"more than fully open ([valves] A_OCV = {o.model.p.valves.A_OCV:g} m2); "
                           f"g_sox = {y[I_GSOX]:.4f} falls below its set point"), "-"),
)
LIMITS_BY_NAME = {lim.name: lim for lim in LIMIT_TABLE}
#: physical limits watched during a run: each stops it (default) or is reported and passed
LIMITS = tuple(lim.name for lim in LIMIT_TABLE if lim.physical)
#: the stops that always end a run: the engine leaves its map
ENGINE_STOPS = tuple(lim.name for lim in LIMIT_TABLE if not lim.physical)
#: what a physical limit does when reached: end the run, or be reported and passed
LIMIT_ACTIONS = ("stop", "warn")
#: the discrete events of the on/off LOX valve at its band edges
VALVE_EVENTS = ("vlox_open", "vlox_shut")


def valve_edge(ode, y, t: float, valve: bool, left: bool = False) -> float:
    """Event function of the on/off LOX valve [Pa]: zero where it switches, positive beyond.

    Open, the valve shuts when ``p_so`` rises to ``p_so,set + band/2``; shut, it
    opens when ``p_so`` falls to ``p_so,set - band/2``.
    """
    p_set = ode.schedule.at(t, left).p_so_set
    if valve:
        return y[I_PSO] - (p_set + 0.5 * ode.band)
    return (p_set - 0.5 * ode.band) - y[I_PSO]


def conditions(ode, y, t: float = 0.0) -> dict:
    """Every limit's event function at `y`, `t` (positive beyond the limit)."""
    return {lim.name: lim.condition(ode, y, t) for lim in LIMIT_TABLE}


def message(ode, kind: str, t: float, y) -> str:
    """What the run says when limit `kind` is reached at `t` [s] in state `y`."""
    return LIMITS_BY_NAME[kind].message(ode, t, y)
