"""The layouts of the compiled right-hand side's arrays, and their packers.

:func:`cryothermal.wiring_kernel.rhs` takes the model as flat arrays: the inputs (:data:`N_U`
slots ``U_*``, the open-loop actuator override last), the scalar parameters (``P_*``), the
warm start (:data:`cryothermal.o2_line.WARM_KEYS`), and hands back what each block computed in
the auxiliaries (:data:`AUX_NAMES`, offsets ``A_*``); a non-zero status is a block's own plus
its offset (``ST_*``).  The packers make those arrays from a model, an
:class:`~cryothermal.inputs.Inputs` and a warm-start dict; nothing here is compiled.
"""

from __future__ import annotations

import math

import numpy as np

from . import o2_line_kernel as OL
from .o2_line import WARM_KEYS
from .plant import compressor, evaporator
from .plant import compressor_kernel as CK
from .properties import vle
from .wiring import M_DE_MIN, engine_buffer

#: number of state derivatives and of quadrature integrands
N_X, N_Q = 12, 14
N_WARM = len(WARM_KEYS)

# -- the inputs array (pack_inputs) --------------------------------------------------------
#: the last five: the open-loop actuator override (``Inputs.actuators``), NaN where not given
(U_N_SET, U_C_R, U_T_E, U_G_SOX_SET, U_P_C_SET, U_P_SO_SET, U_Y_IOX_SET, U_X0_VI, U_VLOX, U_F_SET,
 U_AVERAGE, U_DN_SET_DT, U_DT_E_DT, U_ACT_G_R, U_ACT_X_OCV, U_ACT_V_C, U_ACT_X_VI,
 U_ACT_VLOX) = range(18)
N_U = 18
#: the actuators of the override in their slots' order (:data:`cryothermal.inputs.ACTUATORS`)
ACTUATOR_SLOTS = ("g_r", "x_OCV", "V_c", "x_VI", "vlox")

# -- the scalar parameters (pack_parameters) -----------------------------------------------
(P_KP_N, P_KI_N, P_KP_OX, P_KI_OX, P_KD_OX, P_TF_OX, P_KP_SC, P_BAND, P_J, P_J_C, P_V_B, P_DT_WS,
 P_V_WS, P_D_R, P_K_R, P_V_G, P_M_L, P_C_WALL, P_REAL, P_V_V, P_UA_OX, P_UA_CD, P_T_AMB,
 P_A_VI) = range(24)
N_P = 24

#: statuses: each block's own status plus its offset (the block named in a failure)
ST_ENGINE, ST_SEPARATOR, ST_PIPE, ST_COLD, ST_GAS, ST_COMPRESSOR = 100, 200, 300, 400, 500, 600
ST_O2_LINE, ST_VENT, ST_VESSEL, ST_OMM, ST_G_DEOX, ST_WS_PRESSURE = 700, 800, 900, 1000, 1100, 1200

# -- the auxiliaries array (rhs's `aux`; aux_dict) ------------------------------------------
#: what each block's kernel returned, in the kernels' orders: the engine step's 17 numbers, the
#: separator's 8, the cold end's 13, the vapour space's first 9, the compressor step's 23, the
#: O2 line's and its OSH's profile figures (``o2_line_kernel.FIGURES``), the vent valve's and
#: the flows of the vessels, the OMM and the separator; the first entry is the status of the
#: auxiliaries (0: all there; else the row is ``evaluate``'s)
AUX_NAMES = (
    ("aux_status",)
    + ("n_map", "C_m", "P_engine", "m_fuel", "h_s", "s_s", "rho_s", "cp_s", "m_s", "m_e", "w_O2_ex",
       "w_CO2_ex", "w_H2O_ex", "T_ex", "h_ex", "Q_cool", "lambda_ox")
    + ("g_deox", "m_e1_ws", "m_H2O", "m_H2O_dh", "h_e1", "Q_wc", "p_w", "rho_r")
    + ("m_r",)
    + ("T_so", "h_v_so", "h_l_so", "h_fg_so", "drho_v_dp", "Q_ox_s", "Q_cd_s", "Q_ev_open",
       "T_wall_coil", "T_wall_coil_in", "h_coil_cond", "h_coil_boil", "n_range_coil")
    + ("p_pcd", "y_iox", "g_iox", "h_4", "h_lcd", "R_v", "gamma_v", "x_O2l", "w_O2l")
    + tuple(f"comp_{k}" for k in range(CK.N_STEP))
    + ("x_OCV", "m_ox", "m_osh", "Q_osh_line", "T_3", "h_3", "h_cs", "dp_osh_cold", "ox_slope",
       "T_cs_coarse")
    + ("T_cs", "x_liq_osh", "T_dew", "dT_min_osh", "T_wall_min_osh", "UA_osh", "n_range_osh")
    + ("y_iox_set", "x0_VI", "p_sc_set", "x_VI", "m_i")
    + ("g_r", "vlox", "Q_ev", "E", "A_CO2", "A_O2", "m_lcd", "m_O2l", "m_ox_evap", "dM", "dU", "dMox",
       "m_e1", "dMws", "dg_deox", "Mws0"))
N_AUX = len(AUX_NAMES)
A_STATUS, A_ENG = 0, 1
A_SEP = A_ENG + 17
A_M_R = A_SEP + 8
A_COLD = A_M_R + 1
A_GAS = A_COLD + 13
A_COMP = A_GAS + 9
A_LINE = A_COMP + CK.N_STEP
A_OSH = A_LINE + 10
A_VENT = A_OSH + 7
A_FLOWS = A_VENT + 5
#: the integrators' calls: no auxiliaries
_NO_AUX = np.empty(0)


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
    cpar, cmap = compressor.pack(P, M_DE_MIN)
    geo, lp = OL.pack(P.osh, P.valves.A_OCV, model.T_triple_CO2, M_DE_MIN)
    vb = vle.default_table().buffer if cv.co2_vle == "real" else np.zeros(1)
    return (par, engine_buffer(model), cpar, cmap, evaporator.coil_parameters(fl, P.evaporator),
            vb, geo, lp)


def pack_inputs(u, act: dict | None = None) -> np.ndarray | None:
    """The inputs array of :func:`rhs` from :class:`~cryothermal.inputs.Inputs` `u` and its
    actuator override `act` (checked: :func:`cryothermal.inputs.check_actuators`); None for
    an unknown LOX valve mode."""
    if u.lox_valve not in ("given", "average"):
        return None
    act = act or {}
    return np.array([u.n_set, u.C_r, u.T_e, u.g_sox_set, u.p_c_set, u.p_so_set, u.y_iox_set,
                     u.x0_VI, u.vlox, math.nan if u.f_set is None else u.f_set,
                     1.0 if u.lox_valve == "average" else 0.0, u.dn_set_dt, u.dT_e_dt,
                     *(act.get(k, math.nan) for k in ACTUATOR_SLOTS)], float)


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
