"""The whole right-hand side compiled: the plant's wiring (:mod:`.wiring`) in one kernel.

:func:`rhs` chains the compiled blocks in the order of
:meth:`cryothermal.model.CryothermalModel.evaluate` (engine and speed PI, separator,
recirculation pipe, cold end, CO2 vessel's vapour space, compressor, O2 PID and the
O2 line, vent loop, vessels, OMM, shafts, controller states and the separator
pressure, eqs. 1.1-11.1) and returns the 12 state derivatives, the 14 integrands of
:data:`cryothermal.events.QUADRATURES`, the O2 line's warm start for the next
evaluation (:data:`cryothermal.o2_line.WARM_KEYS`) and a status.  Each block is its
own kernel, called and not copied: :mod:`.plant.engine_kernel`,
:mod:`.plant.separator_kernel`, :mod:`.plant.evaporator_kernel`,
:mod:`.plant.co2_vessel_kernel`, :mod:`.plant.compressor_kernel`,
:mod:`.o2_line_kernel` (with :mod:`.plant.osh_kernel`) and :mod:`.plant.omm_kernel`;
the glue between them repeats the Python's operations in its order, so that the
numbers are the Python's (``tests/test_wiring_kernel.py``).

The time series' rows take their auxiliaries from the same kernel: with an `aux`
array it also hands on what each block computed (:data:`AUX_NAMES`), and
:func:`aux_dict` gives those to the same :func:`cryothermal.auxiliaries.record` as
``evaluate`` (every key in its order, the same numbers: ``tests/test_rows_compiled.py``);
the integrators' calls pass an empty array and pay nothing for it.

The open-loop actuator override (``Inputs.actuators``: the rack, the O2 control valve,
the compressor motor's voltage, the vent valve, the LOX valve) is an input like the others.
What it does not cover goes to the Python ``evaluate``, which stays the reference: the
exact-property path, and every non-zero status (a state outside a table, a case the Python
raises on: the O2 excess ratio, CO2 saturated or freezing in the OSH, ...), which
:func:`CompiledRHS.__call__` answers with ``None``.

Cost: the two warm-started OSH solutions of the O2 line bound it (measured figures and their
history: ``benchmarks/README.md``).

Compiled code is cached by :mod:`cryothermal.kernel_cache`, keyed on this file and every
module it imports: a change to any of them recompiles it, nothing to clear by hand.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from . import auxiliaries as outputs
from . import o2_line_kernel as OL
from .inputs import check_actuators
from .o2_line import WARM_KEYS
from .plant import co2_vessel_kernel as VK
from .plant import compressor, engine_kernel, omm_kernel, separator_kernel
from .plant import compressor_kernel as CK
from .plant import evaporator_kernel as EK
from .properties.kernels import njit
from .wiring_layout import (
    _NO_AUX,
    A_COLD,
    A_COMP,
    A_ENG,
    A_FLOWS,
    A_GAS,
    A_LINE,
    A_M_R,
    A_OSH,
    A_SEP,
    A_STATUS,
    A_VENT,
    AUX_NAMES,
    N_AUX,
    N_Q,
    N_WARM,
    N_X,
    P_A_VI,
    P_BAND,
    P_C_WALL,
    P_D_R,
    P_DT_WS,
    P_J,
    P_J_C,
    P_K_R,
    P_KD_OX,
    P_KI_N,
    P_KI_OX,
    P_KP_N,
    P_KP_OX,
    P_KP_SC,
    P_M_L,
    P_REAL,
    P_T_AMB,
    P_TF_OX,
    P_UA_CD,
    P_UA_OX,
    P_V_B,
    P_V_G,
    P_V_V,
    P_V_WS,
    ST_COLD,
    ST_COMPRESSOR,
    ST_ENGINE,
    ST_G_DEOX,
    ST_GAS,
    ST_O2_LINE,
    ST_OMM,
    ST_PIPE,
    ST_SEPARATOR,
    ST_VENT,
    ST_VESSEL,
    ST_WS_PRESSURE,
    U_ACT_G_R,
    U_ACT_V_C,
    U_ACT_VLOX,
    U_ACT_X_OCV,
    U_ACT_X_VI,
    U_AVERAGE,
    U_C_R,
    U_DN_SET_DT,
    U_DT_E_DT,
    U_F_SET,
    U_G_SOX_SET,
    U_N_SET,
    U_P_C_SET,
    U_P_SO_SET,
    U_T_E,
    U_VLOX,
    U_X0_VI,
    U_Y_IOX_SET,
    pack_inputs,
    pack_parameters,
    pack_warm,
)

#: the integrators use the compiled right-hand side (False: the Python evaluate everywhere,
#: e.g. to time or check the reference)
ENABLED = True
#: the time series' rows take their auxiliaries from the kernel too (:func:`aux_dict`; False:
#: from the Python evaluate, e.g. to time or check them)
ROWS = True
@njit(cache=True)
def _clip(u, lo, hi):
    return lo if u < lo else hi if u > hi else u


@njit(cache=True)
def _fail(st):
    return np.zeros(N_X + N_Q), np.full(N_WARM, math.nan), st


@njit(cache=True)
def _speed_pi(par, u, n, z_n):
    """The speed PI's rack (eq. 1's governor; the rack given in open loop): the error [rpm],
    the rack g_r [-], whether the integral is held (saturated) and whether the rack is clipped."""
    Kp_n = par[P_KP_N]
    e_n = u[U_N_SET] - n
    g_u = Kp_n * e_n + z_n
    sat_n = (g_u >= 1.0 and e_n > 0) or (g_u <= 0.0 and e_n < 0)
    g_r = _clip(g_u, 0.0, 1.0)
    rack_clipped = g_r != Kp_n * e_n + z_n
    if u[U_ACT_G_R] == u[U_ACT_G_R]:  # open loop: the rack given, the PI frozen
        g_r, sat_n, rack_clipped = u[U_ACT_G_R], True, True
    return e_n, g_r, sat_n, rack_clipped


@njit(cache=True)
def _o2_pid(par, u, g_sox, z_ox, z_f):
    """The O2 PID's OCV opening (filtered derivative; given in open loop): the error [-], the
    opening x_OCV [-] and whether the integral is held."""
    e_ox = u[U_G_SOX_SET] - g_sox
    D = -par[P_KD_OX] * (g_sox - z_f) / par[P_TF_OX]
    x_u = par[P_KP_OX] * e_ox + (z_ox + D)
    sat_ox = (x_u >= 1.0 and e_ox > 0) or (x_u <= 0.0 and e_ox < 0)
    x_ocv = _clip(x_u, 0.0, 1.0)
    if u[U_ACT_X_OCV] == u[U_ACT_X_OCV]:  # open loop: the opening given, the PID frozen
        x_ocv, sat_ox = u[U_ACT_X_OCV], True
    return e_ox, x_ocv, sat_ox


@njit(cache=True)
def _lox_valve(par, u, m_ox, h_fg, Q_ox_s, Q_ev_open, p_so):
    """The LOX valve's duty [-]: given (open loop), averaged (the duty that evaporates the O2
    drawn, with the pressure band's correction) or the on/off state of the inputs."""
    if u[U_ACT_VLOX] == u[U_ACT_VLOX]:
        return u[U_ACT_VLOX]
    if u[U_AVERAGE] != 0.0:
        d_eq = (m_ox * h_fg - Q_ox_s) / Q_ev_open
        return _clip(d_eq + (u[U_P_SO_SET] - p_so) / (0.5 * par[P_BAND]), 0.0, 1.0)
    return u[U_VLOX]


@njit(cache=True)
def _shafts_and_controllers(par, u, n_c, g_sox, z_f, C_m, C_mc, C_rc, e_n, sat_n, e_ox, sat_ox):
    """The shafts' speed rates (eqs. 1.1, 7.1) [rpm/s] and the controller states' rates: the
    O2 PID's integral and filter, the speed PI's integral (held when saturated or open)."""
    dn = 60.0 / (2.0 * math.pi * par[P_J]) * (C_m - u[U_C_R])
    dn_c = 60.0 / (2.0 * math.pi * par[P_J_C]) * (C_mc - C_rc)
    if n_c <= 0.0 and dn_c < 0.0:
        dn_c = 0.0
    dz_ox = 0.0 if sat_ox else par[P_KI_OX] * e_ox
    open_ox = u[U_ACT_X_OCV] == u[U_ACT_X_OCV]  # the PID frozen in open loop
    dz_f = 0.0 if open_ox else (g_sox - z_f) / par[P_TF_OX]
    dz_n = 0.0 if sat_n else par[P_KI_N] * e_n
    return dn, dn_c, dz_ox, dz_f, dz_n


@njit(cache=True)
def _fill_aux(aux, ev, sep, m_r, cold, gas, cv, line, vent, flows):
    """Write what each block returned into `aux` (:data:`AUX_NAMES`; its status 0): the engine
    step's and the vapour space's arrays, the compressor step's, and the tuples of the
    separator, the cold end, the O2 line, the vent valve and the flows, in their orders."""
    aux[A_STATUS] = 0.0
    aux[A_ENG:A_SEP] = ev[:17]
    for k in range(8):
        aux[A_SEP + k] = sep[k]
    aux[A_M_R] = m_r
    for k in range(13):
        aux[A_COLD + k] = cold[k]
    aux[A_GAS:A_COMP] = gas[:9]
    aux[A_COMP:A_LINE] = cv[:CK.N_STEP]
    for k in range(10):
        aux[A_LINE + k] = line[k]
    for k in range(5):
        aux[A_VENT + k] = vent[k]
    for k in range(16):
        aux[A_FLOWS + k] = flows[k]


@njit(cache=True)
def _vessels(bO, bC, par, gas, T_sc, p_sc, E, A_CO2, A_O2, Q_ev, Q_ox_s, h_fg, m_ox, drho_v):
    """The CO2 vessel's rates (eqs. 9.1, 11.1: :func:`.plant.co2_vessel_kernel.derivatives`)
    and the LOX vessel's vapour mass (eq. 10.1): dT_sc [K/s], dp_sc [Pa/s], the CO2 stored and
    the O2 dissolved in it [kg/s], the O2 evaporated [kg/s], dp_so [Pa/s] and a status."""
    dT_sc, dp_sc, m_lcd, st = VK.derivatives(bO, bC, par[P_V_G], par[P_M_L], par[P_C_WALL], T_sc,
                                             p_sc, gas, E, A_CO2, A_O2)
    if st != 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, st
    m_O2l = VK.dissolved_O2(gas[VK.G_W], m_lcd)
    m_ox_evap = (Q_ev + Q_ox_s) / h_fg
    dp_so = (m_ox_evap - m_ox) / (par[P_V_V] * drho_v)
    return dT_sc, dp_sc, m_lcd, m_O2l, m_ox_evap, dp_so, 0


@njit(cache=True)
def _derivative_vector(dx, q):
    """The 12 state derivatives `dx` then the 14 integrands `q` of
    :data:`cryothermal.events.QUADRATURES` (``auxiliaries.record``'s values) as one array."""
    y = np.empty(N_X + N_Q)
    for k in range(N_X):
        y[k] = dx[k]
    for k in range(N_Q):
        y[N_X + k] = q[k]
    return y


@njit(cache=True)
def rhs(bO, bC, bW, MO, MC, MW, par, eb, cpar, cmap, coil, vb, geo, lp, x, u, warm, aux):
    """The 12 state derivatives and the 14 quadrature integrands at state `x` and inputs `u`.

    Parameters
    ----------
    bO, bC, bW, MO, MC, MW
        The species' table buffers and molar masses [kg/mol] (``TableFluids.mixture_args``).
    par, eb, cpar, cmap, coil, vb, geo, lp
        :func:`pack_parameters` of the model.
    x : ndarray
        The 12 states (SI, speeds in rpm).
    u : ndarray
        :func:`pack_inputs`.
    warm : ndarray
        :func:`pack_warm`: the O2 line's and the compressor's warm start (NaN where absent).
    aux : ndarray
        Empty (the integrators), or :data:`N_AUX` long: filled with the blocks' numbers of
        :data:`AUX_NAMES` (:func:`aux_dict` makes ``evaluate``'s auxiliaries of them), its
        first entry the auxiliaries' status.

    Returns
    -------
    (ndarray, ndarray, int)
        dx/dt then the quadratures' integrands (26 numbers, SI per second), the warm start
        of this evaluation (:data:`WARM_KEYS`), the status (0 ok).
    """
    n, p_b, T_b, g_sox, p_c, n_c = x[0], x[1], x[2], x[3], x[4], x[5]
    T_sc, p_sc, p_so, z_ox, z_f, z_n = x[6], x[7], x[8], x[9], x[10], x[11]
    # ---- engine + speed PI (map held at its speed ends) ----------------------------------
    e_n, g_r, sat_n, rack_clipped = _speed_pi(par, u, n, z_n)
    ev, st = engine_kernel.step(eb, bO, bC, bW, MO, MC, MW, n, g_r, p_b, T_b, g_sox, p_c)
    if st != 0:
        return _fail(ST_ENGINE + st)
    C_m, P_engine, m_fuel, h_s, rho_s, m_s = ev[1], ev[2], ev[3], ev[4], ev[6], ev[8]
    # ---- separator and recirculation -------------------------------------------------------
    T_ws = u[U_T_E] + par[P_DT_WS]
    g_deox, m_e1_ws, m_H2O, m_dh, h_e1, Q_wc, p_w, rho_r, st = separator_kernel.step(
        bO, bC, bW, MO, MC, MW, ev[9], ev[10], ev[12], ev[14], p_c, T_ws)
    if st != 0:
        return _fail(ST_SEPARATOR + st)
    m_r, st = separator_kernel.pipe_flow(p_c - p_b, rho_r, par[P_D_R], par[P_K_R])
    if st != 0:
        return _fail(ST_PIPE + st)
    # ---- LOX vessel, CO2 vessel gas, compressor and motor ------------------------------------
    (T_so, h_v, h_l, h_fg, drho_v, Q_ox_s, Q_cd_s, Q_ev_open, T_wo, T_wi, h_o, h_i, n_rc,
     st) = EK.cold_end(
        bO, bC, coil, p_so, T_sc, par[P_UA_OX], par[P_UA_CD], par[P_T_AMB])
    if st != 0:
        return _fail(ST_COLD + st)
    gas, st = VK.vapour_space(bO, bC, MO, MC, MW, vb, T_sc, p_sc, par[P_REAL] != 0.0)
    if st != 0:
        return _fail(ST_GAS + st)
    cv, st = CK.step(bO, bC, bW, MO, MC, MW, cpar, cmap, n_c, p_c, p_sc, g_deox, T_ws, u[U_T_E],
                     u[U_P_C_SET], u[U_ACT_V_C], warm[4])
    if st != 0:
        return _fail(ST_COMPRESSOR + st)
    T_1, m_de, dp_hot, p_1, h_1 = cv[CK.S_T_1], cv[CK.S_M_DE], cv[CK.S_DP_HOT], cv[CK.S_P_1], cv[CK.S_H_1]
    # ---- O2 PID, the O2 line and the vent valve ---------------------------------------------
    e_ox, x_ocv, sat_ox = _o2_pid(par, u, g_sox, z_ox, z_f)
    has_warm = warm[1] == warm[1]
    m_ox, m_osh, Q_osh, T_3, h_3, h_cs, dp_cold, slope, T_cs, T_co, st = OL.solve(
        bO, bC, bW, MO, MC, MW, geo, lp, x_ocv, p_b, p_so, m_de, T_1, p_1, h_1, g_deox, T_so, h_v,
        has_warm, warm[0], warm[1], warm[2], warm[3], math.nan, warm[5], warm[6],
        aux[A_OSH:A_VENT])
    if st != 0:
        return _fail(ST_O2_LINE + st)
    y_set, x0_vi, p_sc_set, x_vi, m_i, st = VK.vent(vb, MO, MC, gas, p_sc, p_b, T_sc, m_de, g_deox,
                                                    u[U_F_SET], u[U_Y_IOX_SET], u[U_X0_VI], u[U_ACT_X_VI],
                                                    par[P_A_VI], par[P_KP_SC])
    if st != 0:
        return _fail(ST_VENT + st)
    # ---- evaporator, vessels ------------------------------------------------------------------
    vlox = _lox_valve(par, u, m_ox, h_fg, Q_ox_s, Q_ev_open, p_so)
    Q_ev = vlox * Q_ev_open
    g_iox, h_4 = gas[VK.G_G], gas[VK.G_H4]
    E = m_de * h_cs - m_i * h_4 - 0.0 - Q_ev + Q_cd_s      # wiring.cold_system_energy
    A_CO2 = m_de * (1.0 - g_deox) - m_i * (1.0 - g_iox)
    A_O2 = m_de * g_deox - m_i * g_iox
    dT_sc, dp_sc, m_lcd, m_O2l, m_ox_evap, dp_so, st = _vessels(
        bO, bC, par, gas, T_sc, p_sc, E, A_CO2, A_O2, Q_ev, Q_ox_s, h_fg, m_ox, drho_v)
    if st != 0:
        return _fail(ST_VESSEL + st)
    # ---- OMM -------------------------------------------------------------------------------------
    dM, dU, dMox = omm_kernel.balances(m_ox, h_3, m_i, g_iox, h_4, m_r, g_deox, h_e1, m_s, g_sox,
                                       h_s)
    dp_b, dT_b, dg, st = omm_kernel.state_derivatives(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox,
                                                      par[P_V_B], dM, dU, dMox)
    if st != 0:
        return _fail(ST_OMM + st)
    # ---- shafts and controller states ---------------------------------------------------------
    dn, dn_c, dz_ox, dz_f, dz_n = _shafts_and_controllers(par, u, n_c, g_sox, z_f, C_m,
                                                          cv[CK.S_C_MC], cv[CK.S_C_RC],
                                                          e_n, sat_n, e_ox, sat_ox)
    # ---- separator pressure: dry-gas mass with the composition it follows ----------------------
    m_e1 = m_r + m_de
    dMws = m_e1_ws - m_e1
    dg_r = 0.0 if rack_clipped else par[P_KP_N] * (u[U_DN_SET_DT] - dn) + dz_n
    dg_deox, st = engine_kernel.g_deox_rate(eb, n, g_r, dg_r, m_s, g_sox, m_fuel, dn,
                                            dM / (rho_s * par[P_V_B]), dg)
    if st != 0:
        return _fail(ST_G_DEOX + st)
    dp_c, Mws0, st = separator_kernel.pressure_rate(bO, bC, bW, MO, MC, MW, p_c, T_ws, g_deox, p_w,
                                                    par[P_V_WS], dMws, dg_deox, u[U_DT_E_DT])
    if st != 0:
        return _fail(ST_WS_PRESSURE + st)
    y = _derivative_vector((dn, dp_b, dT_b, dg, dp_c, dn_c, dT_sc, dp_sc, dp_so, dz_ox, dz_f, dz_n),
                           (m_fuel, m_ox, m_ox_evap, m_lcd, m_H2O, dM, dMox, dMws, A_O2 - m_O2l,
                            A_CO2 - m_lcd, m_ox_evap - m_ox, Mws0 * dg_deox, P_engine,
                            cv[CK.S_P_COMP]))
    w = np.empty(N_WARM)
    w[0], w[1], w[2], w[3], w[4], w[5], w[6] = m_ox, T_3, dp_cold, slope, dp_hot, T_cs, T_co
    if aux.shape[0] < N_AUX:
        return y, w, 0
    _fill_aux(aux, ev, (g_deox, m_e1_ws, m_H2O, m_dh, h_e1, Q_wc, p_w, rho_r), m_r,
              (T_so, h_v, h_l, h_fg, drho_v, Q_ox_s, Q_cd_s, Q_ev_open, T_wo, T_wi, h_o, h_i,
               float(n_rc)),
              gas, cv, (x_ocv, m_ox, m_osh, Q_osh, T_3, h_3, h_cs, dp_cold, slope, T_co),
              (y_set, x0_vi, p_sc_set, x_vi, m_i),
              (g_r, vlox, Q_ev, E, A_CO2, A_O2, m_lcd, m_O2l, m_ox_evap, dM, dU, dMox, m_e1, dMws,
               dg_deox, Mws0))
    return y, w, 0


class CompiledRHS:
    """The compiled right-hand side of one model, its parameters packed once.

    ``CompiledRHS(model)(x, u, warm)`` is :func:`rhs` on the model's tables (with the
    inputs' actuator override, checked as ``evaluate`` checks it), or None where the Python
    ``evaluate`` is to answer (not the tables, a non-zero status); ``for_model`` returns
    None on the exact properties.
    """

    def __init__(self, model):
        self.p = model.p
        self.args = model.fl.mixture_args
        self.packed = pack_parameters(model)
        self.status = 0
        # the last inputs packed and the last warm start handed out (:meth:`warm_of`), with
        # their arrays: a run asks again with the same Inputs (the Jacobian's columns at one
        # t) and with the warm start the previous call returned (both immutable in use)
        self._u, self._uu = None, None
        self._warm, self._w = None, None
        self.aux_status = 0

    @staticmethod
    def for_model(model) -> CompiledRHS | None:
        """The model's compiled right-hand side (kept on the model, packed again when its
        parameter set changes); None on the exact properties or with :data:`ENABLED` False."""
        if not ENABLED or getattr(model.fl, "mixture_args", None) is None:
            return None
        c = model.__dict__.get("_compiled_rhs")
        if c is None or c.p is not model.p or c.args is not model.fl.mixture_args:
            c = model._compiled_rhs = CompiledRHS(model)
        return c

    def _packed(self, u, warm: dict | None) -> tuple:
        """:func:`pack_inputs` of `u` and :func:`pack_warm` of `warm`, each reused when it is the
        object of the last call (the Inputs are frozen; a warm dict of :meth:`warm_of` is not
        changed by its users)."""
        if u is not self._u:
            act = check_actuators(self, u.actuators) if u.actuators is not None else None
            self._u, self._uu = u, pack_inputs(u, act)
        w = self._w if (warm is self._warm and warm is not None) else pack_warm(warm)
        return self._uu, w

    def warm_of(self, w: np.ndarray) -> dict:
        """The warm start `w` of a call as :func:`warm_dict` gives it, remembered with its array
        (the next call with this dict does not pack it again)."""
        self._warm, self._w = warm_dict(w), w
        return self._warm

    def __call__(self, x, u, warm: dict | None = None) -> tuple[np.ndarray, np.ndarray] | None:
        """(dx/dt and the quadratures' integrands, the warm vector), or None (the Python's case)."""
        uu, w = self._packed(u, warm)
        if uu is None or w is None:
            self.status = -1
            return None
        xx = np.asarray(x, dtype=float)[:N_X]
        if xx.shape[0] != N_X:
            self.status = -1
            return None
        y, w_new, st = rhs(*self.args, *self.packed, np.ascontiguousarray(xx), uu, w, _NO_AUX)
        self.status = st
        if st != 0:
            return None
        return y, w_new

    def auxiliaries(self, model, x, u, warm: dict | None = None) -> tuple[dict, np.ndarray] | None:
        """(``evaluate``'s auxiliaries from the kernel, :func:`aux_dict`; the warm vector) at
        state `x` and inputs `u` of `model`, or None where ``evaluate`` is to answer: the
        Python's case (:attr:`status`) or a row the kernel has not every auxiliary of
        (:attr:`aux_status` non-zero)."""
        uu, w = self._packed(u, warm)
        xx = np.asarray(x, dtype=float)[:N_X]
        if uu is None or w is None or xx.shape[0] != N_X:
            self.status = -1
            return None
        aux = np.empty(N_AUX)
        xx = np.ascontiguousarray(xx)
        y, w_new, st = rhs(*self.args, *self.packed, xx, uu, w, aux)
        self.status = st
        self.aux_status = int(aux[A_STATUS]) if st == 0 else -1
        if st != 0 or self.aux_status != 0:
            return None
        return aux_dict(model, xx.tolist(), u, aux.tolist(), y), w_new


def aux_dict(model, x, u, aux, y: np.ndarray) -> dict:
    """``evaluate``'s auxiliaries (every scalar, in its order, with ``"dxdt"`` and ``"dydt"``)
    from the kernel's `aux` (:data:`AUX_NAMES`, a list) and derivatives `y` of :func:`rhs`.

    The blocks' records are built of the kernel's numbers and given to the same
    :func:`cryothermal.auxiliaries.record` as ``evaluate``'s (what it computes of them, with
    the two properties it reads, is that function's); the scaled ``"balances"`` are not
    made (the stationary solver's, not a time series').
    """
    ns = SimpleNamespace
    e = aux[A_ENG:A_SEP]
    eng = ns(C_m=e[1], P_engine=e[2], m_fuel=e[3], st_b=ns(h=e[4], rho=e[6]), m_s=e[8],
             ex=ns(m_e=e[9], g_eox=e[10], T_ex=e[13], Q_cool=e[15], lambda_ox=e[16]))
    s = aux[A_SEP:A_M_R]
    T_ws = u.T_e + model.p.separator.dT_ws
    sep = ns(T_ws=T_ws, g_deox=s[0], ws=ns(m_e1=s[1], m_H2O=s[2], m_H2O_dh=s[3], h_e1=s[4],
                                           Q_wc=s[5], p_w=s[6]))
    c = aux[A_COLD:A_GAS]
    ce = ns(so=ns(T_so=c[0], h_v=c[1], h_l=c[2], h_fg=c[3], drho_v_dp=c[4]), Q_ox_s=c[5],
            Q_cd_s=c[6], Q_ev_open=c[7],
            coil=ns(Q=c[7], T_wo=c[8], T_wi=c[9], h_o=c[10], h_i=c[11], n_range=int(c[12])))
    g = aux[A_GAS:A_COMP]
    gas = ns(p_pcd=g[0], y_iox=g[1], g_iox=g[2], h_4=g[3], h_l=g[4], R=g[5], gamma=g[6], x_l=g[7],
             w_l=g[8])
    v = aux[A_COMP:A_LINE]
    comp = compressor._result(v[CK.S_N_C:CK.S_P_SHAFT])
    cp = dict(T_1=v[CK.S_T_1], m_de=v[CK.S_M_DE], dp_hot=v[CK.S_DP_HOT], p_1=v[CK.S_P_1],
              m_ref=v[CK.S_M_REF], comp=comp, C_rc=comp.C_rc, P_shaft=v[CK.S_P_SHAFT],
              V_c=v[CK.S_V_C], C_mc=v[CK.S_C_MC], P_comp=v[CK.S_P_COMP], h_1=v[CK.S_H_1],
              Q_pc=v[CK.S_Q_PC])
    L, o = aux[A_LINE:A_OSH], aux[A_OSH:A_VENT]
    sh = ns(Q=L[3], T_3=L[4], h_3=L[5], h_cs=L[6], T_cs=o[0], x_liq=o[1], T_dew=o[2], dT_min=o[3],
            T_wall_min=o[4], UA=o[5], n_range=int(o[6]), T_coarse=L[9])
    ox = dict(m_ox=L[1], m_osh=L[2], sh=sh, dp_cold=L[7], slope=L[8], x_ocv=L[0])
    vent = dict(zip(("y_set", "x0_vi", "p_sc_set", "x_vi", "m_i"), aux[A_VENT:A_FLOWS]))
    fl = dict(zip(AUX_NAMES[A_FLOWS + 1:], aux[A_FLOWS + 1:]))
    fl["g_deox"] = s[0]
    a = outputs.record(model, x, u, eng, sep, aux[A_M_R], ce, gas, cp, ox, vent, aux[A_FLOWS], fl)
    a["dxdt"] = y[:N_X].copy()
    a["dydt"] = y
    return a


def warm_dict(w: np.ndarray) -> dict:
    """The warm start as the dict of :data:`WARM_KEYS` that ``evaluate`` takes."""
    return dict(zip(WARM_KEYS, w.tolist()))
