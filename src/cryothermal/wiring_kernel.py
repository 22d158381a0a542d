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

What it does not cover goes to the Python ``evaluate``, which stays the reference:
the actuator override ``Inputs.actuators``, the exact-property path, and every
non-zero status (a state outside a table, a case the Python raises on: the O2
excess ratio, CO2 saturated or freezing in the OSH, ...), which
:func:`CompiledRHS.__call__` answers with ``None``.

Cost (measured at the design point of maximum power, warm-started one state step away,
CPU time, min of interleaved old-new runs, with the table kernels of this commit):
``evaluate`` 0.33 ms, this kernel 0.18 ms (0.33 ms before the OSH's root searches started
from the warm start's roots): two OSH solutions of about 80 us each, both warm-started
(the first from the previous evaluation's roots, the second from the first's and on the
first's grids that do not depend on the O2 flow; one solution when the warm start is at
the same state), and 12 us for the rest of the right-hand side; the OSH bounds it (of a
warm solution: its grids, about 32 us, 5-7 residuals, the outlet states and profile).
In a simulated hour after a torque step 94 % of the O2-line solutions take two OSH
solutions.  One simulated hour with CVODE, old and new alternated on a loaded machine:
new/old 0.52-1.27 in ten pairs, median about 0.8 (0.351 vs 0.387 s, 0.292 vs 0.465 s on
the least loaded).  This kernel against the Python ``evaluate`` when it came (before
the warm roots): one simulated hour BDF 0.594 -> 0.518 s, CVODE 0.504 -> 0.457 s (min of
4; the time series' rows, which call ``evaluate``, are about half of it); a 240 h
mission: BDF 66.2 -> 46.1 s, CVODE 31.3 -> 23.8 s, with the same counts of evaluations.

Numba's cache checks the source of this file only: after a change to any block
kernel, clear this file's cache (in its ``__pycache__``).
"""

from __future__ import annotations

import math

import numpy as np

from . import o2_line_kernel as OL
from .o2_line import WARM_KEYS
from .plant import co2_vessel_kernel as VK
from .plant import compressor, engine_kernel, evaporator, omm, omm_kernel, separator, separator_kernel
from .plant import compressor_kernel as CK
from .plant import evaporator_kernel as EK
from .properties import vle
from .properties.kernels import njit
from .wiring import M_DE_MIN, engine_buffer

#: the integrators use the compiled right-hand side (False: the Python evaluate everywhere,
#: e.g. to time or check the reference)
ENABLED = True
#: number of state derivatives and of quadrature integrands
N_X, N_Q = 12, 14
N_WARM = len(WARM_KEYS)

# -- the inputs array (pack_inputs) --------------------------------------------------------
(U_N_SET, U_C_R, U_T_E, U_G_SOX_SET, U_P_C_SET, U_P_SO_SET, U_Y_IOX_SET, U_X0_VI, U_VLOX, U_F_SET,
 U_AVERAGE, U_DN_SET_DT, U_DT_E_DT) = range(13)
N_U = 13

# -- the scalar parameters (pack_parameters) -----------------------------------------------
(P_KP_N, P_KI_N, P_KP_OX, P_KI_OX, P_KD_OX, P_TF_OX, P_KP_SC, P_BAND, P_J, P_J_C, P_V_B, P_DT_WS,
 P_V_WS, P_D_R, P_K_R, P_V_G, P_M_L, P_C_WALL, P_REAL, P_V_V, P_UA_OX, P_UA_CD, P_T_AMB, P_A_VI,
 P_ANALYTIC, P_OMM_ANALYTIC) = range(26)
N_P = 26

#: statuses: each block's own status plus its offset (the block named in a failure)
ST_ENGINE, ST_SEPARATOR, ST_PIPE, ST_COLD, ST_GAS, ST_COMPRESSOR = 100, 200, 300, 400, 500, 600
ST_O2_LINE, ST_VENT, ST_VESSEL, ST_OMM, ST_G_DEOX, ST_WS_PRESSURE = 700, 800, 900, 1000, 1100, 1200


def pack_parameters(model) -> tuple:
    """Everything :func:`rhs` needs of `model` but the states and inputs, packed once.

    Returns
    -------
    tuple
        (scalar parameters, engine buffer, compressor parameters, compressor map, coil
        parameters, equilibrium table buffer, OSH geometry tuple, O2 line array); the
        block kernels' own packers make their parts.
    """
    P, fl = model.p, model.fl
    c = P.controllers
    par = np.zeros(N_P)
    par[P_KP_N], par[P_KI_N] = c.Kp_n, c.Ki_n
    par[P_KP_OX], par[P_KI_OX], par[P_KD_OX], par[P_TF_OX] = c.Kp_ox, c.Ki_ox, c.Kd_ox, c.Tf_ox
    par[P_KP_SC], par[P_BAND] = c.Kp_sc, c.dp_so_band
    par[P_J], par[P_J_C], par[P_V_B] = P.engine.J, P.compressor.J_c, P.omm.V_b
    par[P_DT_WS], par[P_V_WS] = P.separator.dT_ws, P.separator.V_ws
    par[P_D_R], par[P_K_R] = P.recirculation.D, P.recirculation.K
    cv = P.co2_vessel
    par[P_V_G], par[P_M_L], par[P_C_WALL] = cv.V_g, cv.M_l, cv.C_wall
    par[P_REAL] = 1.0 if cv.co2_vle == "real" else 0.0
    par[P_V_V], par[P_UA_OX], par[P_UA_CD] = P.lox_vessel.V_v, P.lox_vessel.UA_leak, cv.UA_leak
    par[P_T_AMB], par[P_A_VI] = P.environment.ambient(), P.valves.A_VI
    par[P_ANALYTIC] = 1.0 if separator.ANALYTIC_SLOPES else 0.0
    par[P_OMM_ANALYTIC] = 1.0 if omm.ANALYTIC_SLOPES else 0.0
    cpar, cmap = compressor.pack(P, M_DE_MIN)
    geo, lp = OL.pack(P.osh, P.valves.A_OCV, model.T_triple_CO2, M_DE_MIN)
    vb = vle.default_table().buffer if cv.co2_vle == "real" else np.zeros(1)
    return (par, engine_buffer(model), cpar, cmap, evaporator.coil_parameters(fl, P.evaporator),
            vb, geo, lp)


def pack_inputs(u) -> np.ndarray | None:
    """The inputs array of :func:`rhs` from :class:`~cryothermal.inputs.Inputs` `u`; None for
    what the kernel does not cover (an actuator override, an unknown LOX valve mode)."""
    if u.actuators is not None or u.lox_valve not in ("given", "average"):
        return None
    return np.array([u.n_set, u.C_r, u.T_e, u.g_sox_set, u.p_c_set, u.p_so_set, u.y_iox_set,
                     u.x0_VI, u.vlox, math.nan if u.f_set is None else u.f_set,
                     1.0 if u.lox_valve == "average" else 0.0, u.dn_set_dt, u.dT_e_dt], float)


def pack_warm(warm: dict | None) -> np.ndarray | None:
    """The warm-start vector (:data:`WARM_KEYS`; NaN where absent) of the dict `warm`; None
    for a warm start the kernel does not take (its ``T_3`` not finite)."""
    w = np.full(N_WARM, math.nan)
    if warm is None or "T_3" not in warm:
        return w
    for k, key in enumerate(WARM_KEYS):
        v = warm.get(key)
        if v is not None:
            w[k] = v
    if not math.isfinite(w[1]):
        return None
    return w


@njit(cache=True)
def _clip(u, lo, hi):
    return lo if u < lo else hi if u > hi else u


@njit(cache=True)
def _fail(st):
    return np.zeros(N_X + N_Q), np.full(N_WARM, math.nan), st


@njit(cache=True)
def rhs(bO, bC, bW, MO, MC, MW, par, eb, cpar, cmap, coil, vb, geo, lp, x, u, warm):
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

    Returns
    -------
    (ndarray, ndarray, int)
        dx/dt then the quadratures' integrands (26 numbers, SI per second), the warm start
        of this evaluation (:data:`WARM_KEYS`), the status (0 ok).
    """
    n, p_b, T_b, g_sox, p_c, n_c = x[0], x[1], x[2], x[3], x[4], x[5]
    T_sc, p_sc, p_so, z_ox, z_f, z_n = x[6], x[7], x[8], x[9], x[10], x[11]
    # ---- engine + speed PI (map held at its speed ends) ----------------------------------
    Kp_n = par[P_KP_N]
    e_n = u[U_N_SET] - n
    g_u = Kp_n * e_n + z_n
    sat_n = (g_u >= 1.0 and e_n > 0) or (g_u <= 0.0 and e_n < 0)
    g_r = _clip(g_u, 0.0, 1.0)
    rack_clipped = g_r != Kp_n * e_n + z_n
    ev, st = engine_kernel.step(eb, bO, bC, bW, MO, MC, MW, n, g_r, p_b, T_b, g_sox, p_c)
    if st != 0:
        return _fail(ST_ENGINE + st)
    C_m, P_engine, m_fuel, h_s, rho_s, m_s = ev[1], ev[2], ev[3], ev[4], ev[6], ev[8]
    # ---- separator and recirculation -------------------------------------------------------
    T_ws = u[U_T_E] + par[P_DT_WS]
    g_deox, m_e1_ws, m_H2O, _, h_e1, _, p_w, rho_r, st = separator_kernel.step(
        bO, bC, bW, MO, MC, MW, ev[9], ev[10], ev[12], ev[14], p_c, T_ws)
    if st != 0:
        return _fail(ST_SEPARATOR + st)
    m_r, st = separator_kernel.pipe_flow(p_c - p_b, rho_r, par[P_D_R], par[P_K_R])
    if st != 0:
        return _fail(ST_PIPE + st)
    # ---- LOX vessel, CO2 vessel gas, compressor and motor ------------------------------------
    (T_so, h_v, _, h_fg, drho_v, Q_ox_s, Q_cd_s, Q_ev_open, _, _, _, _, _, st) = EK.cold_end(
        bO, bC, coil, p_so, T_sc, par[P_UA_OX], par[P_UA_CD], par[P_T_AMB])
    if st != 0:
        return _fail(ST_COLD + st)
    gas, st = VK.vapour_space(bO, bC, MO, MC, MW, vb, T_sc, p_sc, par[P_REAL] != 0.0)
    if st != 0:
        return _fail(ST_GAS + st)
    cv, st = CK.step(bO, bC, bW, MO, MC, MW, cpar, cmap, n_c, p_c, p_sc, g_deox, T_ws, u[U_T_E],
                     u[U_P_C_SET], math.nan, warm[4])
    if st != 0:
        return _fail(ST_COMPRESSOR + st)
    T_1, m_de, dp_hot, p_1, h_1 = cv[CK.S_T_1], cv[CK.S_M_DE], cv[CK.S_DP_HOT], cv[CK.S_P_1], cv[CK.S_H_1]
    # ---- O2 PID, the O2 line and the vent valve ---------------------------------------------
    Kd, Tf = par[P_KD_OX], par[P_TF_OX]
    e_ox = u[U_G_SOX_SET] - g_sox
    D = -Kd * (g_sox - z_f) / Tf
    x_u = par[P_KP_OX] * e_ox + (z_ox + D)
    sat_ox = (x_u >= 1.0 and e_ox > 0) or (x_u <= 0.0 and e_ox < 0)
    x_ocv = _clip(x_u, 0.0, 1.0)
    has_warm = warm[1] == warm[1]
    m_ox, _, _, T_3, h_3, h_cs, dp_cold, slope, T_cs, T_co, st = OL.solve(
        bO, bC, bW, MO, MC, MW, geo, lp, x_ocv, p_b, p_so, m_de, T_1, p_1, h_1, g_deox, T_so, h_v,
        has_warm, warm[0], warm[1], warm[2], warm[3], math.nan, warm[5], warm[6])
    if st != 0:
        return _fail(ST_O2_LINE + st)
    _, _, _, _, m_i, st = VK.vent(vb, MO, MC, gas, p_sc, p_b, T_sc, m_de, g_deox, u[U_F_SET],
                                  u[U_Y_IOX_SET], u[U_X0_VI], math.nan, par[P_A_VI], par[P_KP_SC])
    if st != 0:
        return _fail(ST_VENT + st)
    # ---- evaporator, vessels ------------------------------------------------------------------
    if u[U_AVERAGE] != 0.0:
        d_eq = (m_ox * h_fg - Q_ox_s) / Q_ev_open
        vlox = _clip(d_eq + (u[U_P_SO_SET] - p_so) / (0.5 * par[P_BAND]), 0.0, 1.0)
    else:
        vlox = u[U_VLOX]
    Q_ev = vlox * Q_ev_open
    g_iox, h_4 = gas[VK.G_G], gas[VK.G_H4]
    E = m_de * h_cs - m_i * h_4 - 0.0 - Q_ev + Q_cd_s      # wiring.cold_system_energy
    A_CO2 = m_de * (1.0 - g_deox) - m_i * (1.0 - g_iox)
    A_O2 = m_de * g_deox - m_i * g_iox
    dT_sc, dp_sc, m_lcd, st = VK.derivatives(bO, bC, par[P_V_G], par[P_M_L], par[P_C_WALL], T_sc,
                                             p_sc, gas, E, A_CO2, A_O2)
    if st != 0:
        return _fail(ST_VESSEL + st)
    m_O2l = VK.dissolved_O2(gas[VK.G_W], m_lcd)
    m_ox_evap = (Q_ev + Q_ox_s) / h_fg
    dp_so = (m_ox_evap - m_ox) / (par[P_V_V] * drho_v)
    # ---- OMM -------------------------------------------------------------------------------------
    dM, dU, dMox = omm_kernel.balances(m_ox, h_3, m_i, g_iox, h_4, m_r, g_deox, h_e1, m_s, g_sox,
                                       h_s)
    dp_b, dT_b, dg, st = omm_kernel.state_derivatives(bO, bC, bW, MO, MC, MW, p_b, T_b, g_sox,
                                                      par[P_V_B], dM, dU, dMox,
                                                      par[P_OMM_ANALYTIC] != 0.0)
    if st != 0:
        return _fail(ST_OMM + st)
    # ---- shafts and controller states ---------------------------------------------------------
    dn = 60.0 / (2.0 * math.pi * par[P_J]) * (C_m - u[U_C_R])
    dn_c = 60.0 / (2.0 * math.pi * par[P_J_C]) * (cv[CK.S_C_MC] - cv[CK.S_C_RC])
    if n_c <= 0.0 and dn_c < 0.0:
        dn_c = 0.0
    dz_ox = 0.0 if sat_ox else par[P_KI_OX] * e_ox
    dz_f = (g_sox - z_f) / Tf
    dz_n = 0.0 if sat_n else par[P_KI_N] * e_n
    # ---- separator pressure: dry-gas mass with the composition it follows ----------------------
    m_e1 = m_r + m_de
    dMws = m_e1_ws - m_e1
    dg_r = 0.0 if rack_clipped else Kp_n * (u[U_DN_SET_DT] - dn) + dz_n
    dg_deox, st = engine_kernel.g_deox_rate(eb, n, g_r, dg_r, m_s, g_sox, m_fuel, dn,
                                            dM / (rho_s * par[P_V_B]), dg)
    if st != 0:
        return _fail(ST_G_DEOX + st)
    dp_c, Mws0, st = separator_kernel.pressure_rate(bO, bC, bW, MO, MC, MW, p_c, T_ws, g_deox, p_w,
                                                    par[P_V_WS], dMws, dg_deox, u[U_DT_E_DT],
                                                    par[P_ANALYTIC] != 0.0)
    if st != 0:
        return _fail(ST_WS_PRESSURE + st)
    y = np.empty(N_X + N_Q)
    y[0], y[1], y[2], y[3], y[4], y[5] = dn, dp_b, dT_b, dg, dp_c, dn_c
    y[6], y[7], y[8], y[9], y[10], y[11] = dT_sc, dp_sc, dp_so, dz_ox, dz_f, dz_n
    # the integrands of events.QUADRATURES (auxiliaries.record's values)
    y[12], y[13], y[14], y[15], y[16] = m_fuel, m_ox, m_ox_evap, m_lcd, m_H2O
    y[17], y[18], y[19] = dM, dMox, dMws
    y[20], y[21], y[22] = A_O2 - m_O2l, A_CO2 - m_lcd, m_ox_evap - m_ox
    y[23], y[24], y[25] = Mws0 * dg_deox, P_engine, cv[CK.S_P_COMP]
    w = np.empty(N_WARM)
    w[0], w[1], w[2], w[3], w[4], w[5], w[6] = m_ox, T_3, dp_cold, slope, dp_hot, T_cs, T_co
    return y, w, 0


class CompiledRHS:
    """The compiled right-hand side of one model, its parameters packed once.

    ``CompiledRHS(model)(x, u, warm)`` is :func:`rhs` on the model's tables, or None
    where the Python ``evaluate`` is to answer (not the tables, an actuator override,
    a non-zero status); ``for_model`` returns None on the exact properties.
    """

    def __init__(self, model):
        self.p = model.p
        self.args = model.fl.mixture_args
        self.packed = pack_parameters(model)
        self.status = 0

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

    def __call__(self, x, u, warm: dict | None = None) -> tuple[np.ndarray, np.ndarray] | None:
        """(dx/dt and the quadratures' integrands, the warm vector), or None (the Python's case)."""
        uu = pack_inputs(u)
        w = pack_warm(warm)
        if uu is None or w is None:
            self.status = -1
            return None
        xx = np.asarray(x, dtype=float)[:N_X]
        if xx.shape[0] != N_X:
            self.status = -1
            return None
        y, w_new, st = rhs(*self.args, *self.packed, np.ascontiguousarray(xx), uu, w)
        self.status = st
        if st != 0:
            return None
        return y, w_new


def warm_dict(w: np.ndarray) -> dict:
    """The warm start as the dict of :data:`WARM_KEYS` that ``evaluate`` takes."""
    return dict(zip(WARM_KEYS, w.tolist()))
