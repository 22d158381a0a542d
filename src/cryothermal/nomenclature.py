"""Nomenclature: every symbol the model reports, its meaning, SI unit and display unit.

The model computes in SI (speeds in rpm); this table converts at the edges
(CLI text, reports, plots).  ``display`` gives the engineering unit and the
conversion ``value_display = value_SI * scale + offset``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Symbol:
    """One reported quantity."""

    name: str
    meaning: str
    unit: str  # SI unit used in files
    display: str  # engineering unit for people
    scale: float = 1.0
    offset: float = 0.0
    group: str = ""

    def to_display(self, v: float) -> float:
        return v * self.scale + self.offset


def _K(name, meaning, group):
    return Symbol(name, meaning, "K", "degC", 1.0, -273.15, group)


def _Pa(name, meaning, group):
    return Symbol(name, meaning, "Pa", "bar", 1e-5, 0.0, group)


def _kgs(name, meaning, group):
    return Symbol(name, meaning, "kg/s", "g/s", 1e3, 0.0, group)


def _W(name, meaning, group, display="kW"):
    return Symbol(name, meaning, "W", display, 1e-3 if display == "kW" else 1.0, 0.0, group)


def _one(name, meaning, group, display="-", scale=1.0):
    return Symbol(name, meaning, "-", display, scale, 0.0, group)


E, O, W, C, X, V, L, H = ("engine", "OMM", "water separator", "compressor", "OSH",
                          "CO2 vessel", "LOX vessel", "heat and balances")

SYMBOLS: dict[str, Symbol] = {s.name: s for s in [
    Symbol("n", "engine speed", "rpm", "rpm", group=E),
    Symbol("C_r", "load torque", "N m", "N m", group=E),
    Symbol("C_m", "engine torque", "N m", "N m", group=E),
    _one("g_r", "fuel rack (regulation ratio)", E),
    _W("P_engine", "engine shaft power", E),
    _W("P_useful", "useful electric power (generator output less P_comp)", E),
    _kgs("m_fuel", "fuel flow", E),
    _one("lambda_ox", "O2 excess ratio at the engine", E),
    _kgs("m_s", "gas flow into the engine", E),
    _kgs("m_e", "exhaust gas flow", E),
    _K("T_ex", "exhaust temperature at the engine outlet", E),
    _one("g_eox", "O2 mass fraction in the exhaust", E, "%", 100.0),
    _W("Q_cool", "heat to engine cooling water, oil and surroundings", E),
    _Pa("p_b", "OMM pressure", O),
    _K("T_b", "OMM temperature", O),
    _one("g_sox", "O2 mass fraction at the engine inlet", O, "%", 100.0),
    _kgs("m_ox", "O2 flow from the LOX vessel to the OMM", O),
    _one("x_OCV", "O2 control valve opening", O),
    _kgs("m_r", "recirculated gas flow to the OMM", O),
    _Pa("p_c", "closed-loop (water separator) pressure", W),
    _K("T_ws", "gas temperature leaving the water separator", W),
    _one("g_deox", "O2 mass fraction of the dehydrated gas / compressor delivery", W, "%", 100.0),
    _kgs("m_e1", "dry gas flow leaving the separator", W),
    _kgs("m_H2O", "water drained", W),
    _W("Q_wc", "heat removed by the exhaust spray cooler", W),
    _one("f", "compressor mass flow coefficient m_de / m_de_min (eq. 1)", C),
    _kgs("m_de", "gas flow delivered by the compressor", C),
    _kgs("m_de_min", "theoretical minimum of the compressor delivery m_de (eq. 2)", C),
    Symbol("n_c", "compressor speed", "rpm", "rpm", group=C),
    Symbol("V_c", "compressor motor voltage", "V", "V", group=C),
    _W("P_comp", "compressor electric power", C),
    _W("P_iso", "reversible isothermal compression power", C),
    _one("CLF", "compression loss factor P_comp / P_engine", C, "%", 100.0),
    _Pa("p_mid", "compressor intermediate pressure", C),
    _K("T_2", "1st-stage outlet temperature", C),
    _K("T_out_comp", "2nd-stage outlet temperature", C),
    _W("Q_ic", "intercooler duty", C),
    _W("Q_pc", "post-cooler duty", C),
    _Pa("p_1", "compressed gas pressure at the OSH inlet", X),
    _K("T_1", "compressed gas temperature at the OSH inlet", X),
    _K("T_dew", "CO2 dew point of the compressed gas (condensation start)", X),
    _K("T_cs", "CO2 condensation temperature of the 1st stage (OSH hot outlet)", X),
    _one("x_liq_osh", "CO2 liquefied in the OSH, per kg of compressed gas", X),
    _K("T_3", "O2 temperature at the OSH outlet", X),
    _W("Q_osh", "OSH duty", X, "W"),
    _K("T_wall_min_osh", "lowest OSH hot-side wall temperature (wet wall)", X),
    _Pa("p_sc", "CO2 vessel total pressure", V),
    _K("T_sc", "CO2 vessel temperature (2nd-stage condensation)", V),
    _Pa("p_pcd", "CO2 partial pressure in the CO2 vessel", V),
    _one("g_iox", "O2 mass fraction of the vent gas", V, "%", 100.0),
    _kgs("m_i", "vent gas flow to the OMM", V),
    _one("x_VI", "vent valve opening", V),
    _kgs("m_lcd", "CO2 liquefied", V),
    _kgs("m_O2l", "O2 stored dissolved in the liquid CO2", "internal"),
    _one("O2_stored_frac", "fraction of the O2 fed stored dissolved in the liquid CO2", "internal",
         "%", 100.0),
    _W("Q_ev", "LOX evaporator duty (time average)", V, "W"),
    _one("vlox", "LOX valve duty cycle", V),
    _K("T_wall_coil", "LOX evaporator coil outer wall temperature, VLOX open", V),
    _Pa("p_so", "LOX vessel pressure", L),
    _K("T_so", "LOX vessel temperature", L),
    _kgs("m_ox_evap", "O2 vapour produced in the LOX vessel", L),
    _W("Q_ox_s", "heat leak into the LOX vessel", L, "W"),
    _W("Q_cd_s", "heat leak into the CO2 vessel", L, "W"),
    _K("T_e", "cooling (sea) water temperature", H),
    # auxiliaries reported in files, not in the readable table
    Symbol("n_set", "engine speed set point", "rpm", "rpm", group="internal"),
    Symbol("C_mc", "compressor motor torque", "N m", "N m", group="internal"),
    Symbol("C_rc", "compressor load torque", "N m", "N m", group="internal"),
    _W("P_shaft_comp", "compressor shaft power", "internal"),
    _one("eta_vol", "compressor 1st-stage volumetric efficiency", "internal"),
    _K("T_ic", "intercooler outlet temperature", "internal"),
    Symbol("w_iso", "reversible isothermal compression work", "J/kg", "kJ/kg", 1e-3, group="internal"),
    Symbol("UA_osh", "OSH conductance", "W/K", "W/K", group="internal"),
    Symbol("dT_min_osh", "smallest OSH hot-cold temperature difference", "K", "K", group="internal"),
    _Pa("dp_osh_hot", "OSH pressure drop, compressed-gas side", "internal"),
    _Pa("dp_osh_cold", "OSH pressure drop, O2 side", "internal"),
    _one("y_iox", "O2 mole fraction of the vent gas", "internal"),
    _one("x_O2l", "O2 mole fraction of the liquid CO2 (real equilibrium)", "internal"),
    _one("w_O2l", "O2 mass fraction of the liquid CO2 (real equilibrium)", "internal"),
    _Pa("p_sc_set", "vent P loop set point", "internal"),
    _W("Q_ev_open", "LOX evaporator duty with VLOX open", "internal", "W"),
    _W("Q_dh", "heat given off as the dehydrating filter brings the dry gas to p_c at T_ws",
       "internal", "W"),
    Symbol("h_H2O", "enthalpy of the drained water (liquid at T_ws)", "J/kg", "kJ/kg", 1e-3,
           group="internal"),
    _K("T_wall_coil_in", "LOX evaporator coil inner wall temperature, VLOX open", "internal"),
    Symbol("h_coil_cond", "CO2 condensing film coefficient on the coil (Nusselt)", "W/(m2 K)",
           "W/(m2 K)", group="internal"),
    Symbol("h_coil_boil", "O2 boiling film coefficient in the coil (Cooper)", "W/(m2 K)",
           "W/(m2 K)", group="internal"),
    Symbol("n_range", "correlations used outside their range at this point (coil and OSH)", "-",
           "-", group="internal"),
    _kgs("m_H2O_dh", "water removed as vapour by the de-hydrating filter", "internal"),
    _one("z_ox", "O2 PID integral state", "internal"),
    _one("z_f", "O2 PID filter state", "internal"),
    _one("z_n", "speed PI integral state", "internal"),
    _one("Bf", "kg CO2 formed per kg O2 burnt", "internal"),
    _one("f_set", "requested compressor mass flow coefficient", "internal"),
    _one("y_iox_set", "O2 mole fraction of the vent-loop set point law", "internal"),
    _one("x0_VI", "bias (feed-forward opening) of the vent P loop", "internal"),
    _one("ox_slope", "slope of the O2-line fixed-point iteration", "internal"),
    _K("T_cs_coarse", "OSH hot outlet of the first (coarse-grid) root search", "internal"),
    _kgs("dM_b_dt", "OMM net gas inflow", "internal"),
    _kgs("dM_box_dt", "OMM net O2 inflow", "internal"),
    _kgs("dM_ws_dt", "separator net dry-gas inflow", "internal"),
    _kgs("dM_vox_dt", "CO2 vessel net O2 inflow", "internal"),
    _kgs("dM_vcd_dt", "CO2 vessel net CO2 vapour inflow", "internal"),
    _kgs("dM_oxg_dt", "LOX vessel net vapour inflow", "internal"),
    _kgs("m_O2_burnt", "O2 burnt in the engine", "internal"),
    _kgs("m_CO2_formed", "CO2 formed in the engine", "internal"),
    Symbol("M_ws", "dry gas in the water separator", "kg", "kg", group="internal"),
    Symbol("dg_deox_dt", "rate of change of the dry exhaust O2 mass fraction", "1/s", "1/s",
           group="internal"),
    _kgs("O2_ws_defect", "O2 the separator's instantaneous composition adds to it", "internal"),
] + [Symbol(h, meaning, "J/kg", "kJ/kg", 1e-3, group="internal") for h, meaning in [
    ("h_s", "enthalpy of the engine intake gas"), ("h_r", "enthalpy of the recirculated gas"),
    ("h_1", "enthalpy of the compressed gas at the OSH inlet"),
    ("h_cs", "enthalpy of the OSH hot outlet (gas + liquid)"),
    ("h_3", "enthalpy of the superheated O2"), ("h_4", "enthalpy of the vent gas"),
    ("h_lcd", "enthalpy of the stored liquid CO2"), ("h_v_so", "saturated O2 vapour enthalpy"),
    ("h_l_so", "saturated LOX enthalpy"), ("h_fg_so", "O2 enthalpy of vaporisation")]]}


def unit_of(name: str) -> str:
    """SI unit of a symbol ('' if not in the table; see :func:`cryothermal.units.unit_of`)."""
    from .units import unit_of as _unit_of
    return _unit_of(name)
