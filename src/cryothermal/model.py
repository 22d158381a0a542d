"""The 12-state model of the Cryo-thermal plant (paper, section 3 and appendix).

One model, two solvers: :meth:`CryothermalModel.evaluate` computes, for a
state vector and the inputs, every auxiliary variable of the blocks and the
time derivatives of the 12 states; the stationary solver
(:mod:`cryothermal.solvers.stationary`) finds the zero of the same equations
and the integrators (:mod:`cryothermal.solvers.dynamic`) integrate them.

States (SI, speeds in rpm):

== ========= ===================================================== =========
#  symbol    equation                                              unit
== ========= ===================================================== =========
1  n         engine shaft (1.1)                                    rpm
2  p_b       OMM mass (2.1)                                        Pa
3  T_b       OMM energy (2.2)                                      K
4  g_sox     OMM O2 (2.3)                                          -
5  p_c       WS gas mass (3.1)                                     Pa
6  n_c       compressor shaft (7.1)                                rpm
7  T_sc      cold-system energy (9.1)                              K
8  p_sc      CO2-vessel vapour-space mass (11.1)                   Pa
9  p_so      LOX-vessel vapour mass (10.1)                         Pa
10 z_ox      O2 PID integral state (OCV opening)                   -
11 z_f       O2 PID derivative filter state (filtered g_sox)       -
12 z_n       speed PI integral state (rack)                        -
== ========= ===================================================== =========

Time-domain details (none of them changes a stationary point):

* **Engine map outside its speed range.**  During transients the speed may
  leave the tabulated range; the full-load torque and the fuel per cycle are
  then held at their values at the nearest end of the map.  The integrators
  stop the run (a clear message) when the speed leaves the map by more than
  :data:`SPEED_MARGIN`.
* **Compressor at low speed.**  Its load torque is computed as work per
  revolution, ``C_rc = eta_vol rho_in V_sw w / (2 pi eta_mech)``, which does
  not depend on the speed, so ``n_c -> 0`` is regular.  The reciprocating
  machine does not turn backwards: at ``n_c <= 0`` with a motor torque below
  the load, ``dn_c/dt = 0``; it delivers no gas at ``n_c <= 0``, and with no
  compressed gas (below :data:`M_DE_MIN`) the OSH has no duty and the O2 leaves
  it as it came.  (With a small but finite gas flow and the O2 flowing, the
  OSH would cool the gas below the CO2 triple point: the model then stops the
  run with that reason.)
* **O2 line.**  The OCV flow, the OSH outlet temperature ``T_3`` and the O2-side
  pressure drop depend on each other; they are iterated to a relative 1e-11 on
  ``m_ox`` (:data:`TOL_M_OX`, with the tolerance chain; Newton steps on ``m -
  G(m)`` with a secant slope kept across evaluations; from ``warm``, the
  previous evaluation in time, 2 OSH solutions an evaluation in transients and
  1 in most Jacobian columns and at steady state) or from ``m_ox_guess``.  A closed OCV (``m_ox -> 0``) is
  regular: the OSH is computed with at least :data:`M_OX_MIN` on its cold side.
* **LOX vessel.**  Its pressure equation uses the analytic slope of the
  saturated vapour density, the property path's own (:func:`cryothermal.plant.lox_vessel.saturation`),
  so that the vapour mass the on/off cycle moves in and out of the ullage
  (about 5 g a half cycle) balances.
* **Vent loop VI** (P on ``p_sc``, set point ``p_sc,set = p_sat,CO2(T_sc) /
  (1 - y_iox*)``).  Two ways of fixing ``y_iox*`` and the valve bias ``x0``:

  - ``Inputs.f_set = None`` (what the stationary solver returns): constants.
    The stationary solver returns the ``y_iox*`` (eq. 3 for the chosen f) and
    the bias ``x0_VI`` (the valve opening at that point) that make the chosen
    f stationary at *that* operating point.  At another operating point the
    P loop settles with an offset and the plant runs at another f.
  - ``Inputs.f_set = f`` (the default of the time-domain simulation): the set
    point is scheduled on the measured O2 fraction of the compressor delivery,
    ``g_iox* = f g_deox / (f - 1 + g_deox)`` (eq. 3), and the bias is the
    feed-forward opening that passes the vent flow eq. 3 calls for,
    ``x0 = m_de g_deox / g_iox* / (A_VI G(p_sc, p_b, T_sc))`` with ``G`` the
    valve's mass flux.  Every steady state then has ``p_sc = p_sc,set`` (no
    offset) and ``f`` exactly the chosen value; at the point the stationary
    solver computed, both laws give the same opening.
* **LOX valve VLOX** (on/off with hysteresis on ``p_so``).  ``Inputs.lox_valve =
  "given"`` uses ``Inputs.vlox`` as it is: 1 open, 0 shut (the integrators
  switch it as a discrete state at events), or a duty cycle.
  ``"average"`` represents the valve by its time average: the duty cycle is
  the equivalent control that holds ``p_so`` (the duty at which the O2 boiled
  off equals ``m_ox``, the sliding-mode average of the on/off loop) plus a
  correction that brings ``p_so`` back to its set point, full open or shut at
  the band edges: ``d = clip(d_eq + (p_so,set - p_so) / (band / 2), 0, 1)``.
  Its fixed points are the stationary solver's (``p_so = p_so,set``, duty
  ``d_eq``); use it for runs of hours, where the on/off valve would switch
  every few seconds, and to compare with stationary points.
* **Water separator.**  Its gas follows the inlet composition and
  temperature (the paper's simplification), so the dry-gas inventory
  ``M_ws(p_c, g_deox, T_ws)`` also changes when ``g_deox`` or ``T_e`` do; the
  pressure equation accounts for that, ``dM_ws/dt = m_e1,in - m_e1``, so that
  the gas mass is conserved.  ``dg_deox/dt`` is the derivative of the engine
  outlet composition along the state derivatives; the input rates
  ``Inputs.dn_set_dt`` and ``Inputs.dT_e_dt`` (ramps) enter it; a *step* of
  ``T_e`` moves the separator temperature at once and so its gas mass at the
  pressure it has (give sea-water changes as ramps).  This is the paper's own
  formulation: its state is the gas mass ``M_gsc`` and ``p_c`` follows from it.
  The O2 the instantaneous composition change adds to the separator,
  ``M_ws dg_deox/dt`` (and takes from its CO2), is reported as
  ``O2_ws_defect``: it is the size of the simplification.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from . import auxiliaries as outputs
from . import kernel_cache, o2_line, wiring, wiring_kernel
from .errors import OperatingPointError
from .events import SPEED_MARGIN  # noqa: F401 - re-exported (the run's stall margin)
from .inputs import ACTUATORS, LOX_VALVE_MODES, Inputs, actuator_range, check_actuators
from .o2_line import M_OX_MIN, TOL_M_OX, WARM_KEYS  # noqa: F401 - re-exported
from .parameters import Parameters
from .plant import (
    bypass,
    co2_vessel,
    compressor,
    controllers,
    engine,
    engine_kernel,
    lox_vessel,
    motor,
    omm,
    osh,
    separator,
    valves,
)
from .properties import Fluids, Fuel, default_fluids
from .properties import mixtures as mx
from .states import EQUATIONS, N_STATES, STATE_UNITS, STATES, as_dict
from .units import RPM
from .wiring import M_DE_MIN


class CryothermalModel:
    """The plant model: parameters, property backend and the equations.

    Parameters
    ----------
    params : Parameters
        Parameter set.
    fluids : Fluids or str, optional
        Property backend, or the name of a property path: ``"tables"`` (the
        default: Hermite tables of CoolProp's HEOS) or ``"exact"`` (HEOS itself).
    """

    def __init__(self, params: Parameters, fluids: Fluids | str | None = None):
        self.p = params
        self.fl = default_fluids(fluids) if fluids is None or isinstance(fluids, str) else fluids
        f = params.fuel
        # LHV from the HHV and the water enthalpy of vaporisation at 25 degC
        # (reference: ideal gas at 25 degC, so h_fg = -h_liquid)
        h_liq = self.fl.saturation_T("H2O", 298.15, "liquid", "fuel").h
        self.fuel = Fuel(f.x_C, f.y_H, 0.0)
        self.fuel = Fuel(f.x_C, f.y_H, f.HHV + self.fuel.c_H2O * h_liq)
        self.T_triple_CO2 = self.fl.T_triple["CO2"]
        if getattr(self.fl, "mixture_args", None) is not None:
            kernel_cache.announce()  # the command line's note of a first compile

    # -----------------------------------------------------------------------------
    def default_inputs(self, n_set: float, C_r: float, **changes) -> Inputs:
        """Inputs with the parameter set's set points and environment."""
        sp, env = self.p.setpoints, self.p.environment
        base = Inputs(n_set, C_r, env.T_e, sp.g_sox, sp.p_c, sp.p_so, 0.4, 0.5, 1.0)
        return replace(base, **changes)

    def actuator_range(self, name: str) -> tuple[float, float]:
        """Allowed range of the actuator `name` of :data:`ACTUATORS` (SI)."""
        return actuator_range(self, name)

    def _engine_fuel(self, n: float, g_r: float) -> float:
        """Fuel flow [kg/s] at speed `n` [rpm] and rack `g_r`, map held at its speed ends."""
        return wiring.engine_fuel(self, n, g_r)

    def evaluate(self, x, u: Inputs, m_ox_guess: float | None = None,
                 warm: dict | None = None) -> dict:
        """All auxiliaries and the 12 state derivatives at state `x` and inputs `u`.

        Parameters
        ----------
        x : array_like
            The 12 states (order of :data:`STATES`; SI, speeds in rpm).
        u : Inputs
            Inputs, set points and controller biases.
        m_ox_guess : float, optional
            First guess of the O2 flow [kg/s] for the O2-line iteration (e.g.
            the value of the previous evaluation).
        warm : dict, optional
            The result of a previous evaluation at a nearby state (at least its
            :data:`WARM_KEYS`): its O2 flow, temperature, O2-side pressure drop
            and iteration slope give the first guess of the O2 flow (then
            `m_ox_guess` is not used), its hot-side pressure drop the start of
            the compressor's fixed point.  The result is the same with or
            without it to the inner tolerances (:data:`TOL_M_OX`).

        Returns
        -------
        dict
            Symbols to values (SI), with ``"dxdt"`` the derivative vector and
            ``"balances"`` the scaled residual of each named balance.
        """
        P = self.p
        (n, p_b, T_b, g_sox, p_c, n_c, T_sc, p_sc, p_so, z_ox, z_f, z_n) = [float(v) for v in x]
        c = P.controllers
        act = check_actuators(self, u.actuators) if u.actuators is not None else {}
        # ---- engine + speed PI (map held at its speed ends) ------------------------
        e_n = u.n_set - n
        g_r, sat_n = controllers.pi_output(c.Kp_n, e_n, z_n, 0.0, 1.0)
        rack_clipped = g_r != c.Kp_n * e_n + z_n
        if "g_r" in act:  # open loop: the rack given, the PI frozen
            g_r, sat_n, rack_clipped = act["g_r"], True, True
        eng = wiring.engine_step(self, n, g_r, p_b, T_b, g_sox, p_c)
        # ---- separator and recirculation ---------------------------------------------
        sep = wiring.separator_step(self, eng.ex, p_c, u.T_e)
        m_r = bypass.pipe_flow(p_c - p_b, sep.rho_r, P.recirculation.D, P.recirculation.K)
        # ---- LOX vessel, CO2 vessel gas, compressor and motor -------------------------
        ce = wiring.cold_end(self, p_so, T_sc)
        gas = wiring.vessel_gas(self, T_sc, p_sc)
        cp = self._compressor(n_c, p_c, p_sc, sep, u, act, warm)
        # ---- O2 line and vent valve ---------------------------------------------------
        ox = self._o2_line(g_sox, z_ox, z_f, p_b, p_so, cp, sep.g_deox, ce.so, u, act,
                           m_ox_guess, warm)
        vent = self._vent(p_sc, p_b, T_sc, gas, cp["m_de"], sep.g_deox, u, act)
        # ---- vessels, OMM, shafts, controllers, separator pressure ---------------------
        return self._derivatives(x, u, act, eng, sep, m_r, ce, gas, cp, ox, vent,
                                 e_n, g_r, sat_n, rack_clipped)

    def _compressor(self, n_c: float, p_c: float, p_sc: float, sep, u: Inputs, act: dict,
                    warm: dict | None = None, compiled: bool = True) -> dict:
        """Compressor, motor and post-cooler at shaft speed `n_c` [rpm] (eqs. 4-8).

        The delivered flow and the OSH hot-side pressure drop depend on each
        other (weakly: a contraction factor of order 1e-5): fixed point on the
        delivery pressure to 1e-12 relative, started from the drop of `warm`
        (one or two iterations then) or from no drop.  On the property tables
        (`compiled`) the step runs in :mod:`cryothermal.plant.compressor_kernel`
        (the same operations); the Python below is the reference.
        """
        P, fl = self.p, self.fl
        g_deox, T_ws = sep.g_deox, sep.T_ws
        dp_w = warm.get("dp_osh_hot") if warm is not None else None
        if compiled and getattr(fl, "mixture_args", None) is not None:
            pk = self.__dict__.get("_compressor_pack")
            if pk is None or pk[0] is not P:  # packed once per parameter set
                pk = self._compressor_pack = (P, *compressor.pack(P, M_DE_MIN))
            cp = compressor.step_compiled(fl, pk[1], pk[2], n_c, p_c, p_sc, g_deox, T_ws, u.T_e,
                                          u.p_c_set, act.get("V_c"), dp_w)
            if cp is not None:
                return cp
        T_1 = wiring.post_cooler_outlet(self, u.T_e)
        n_c_run = max(n_c, 0.0)
        p_out = p_sc + P.post_cooler.dp + (dp_w if dp_w is not None and math.isfinite(dp_w) else 0.0)
        for _ in range(20):
            m_de = compressor.delivered_flow(fl, P.compressor, n_c_run, p_c, T_ws, p_out, g_deox,
                                                  cmap=P.compressor_map)
            dp_hot = osh.hot_side_dp(fl, P.osh, max(m_de, 1e-9), p_sc, T_1, g_deox)
            p_new = p_sc + dp_hot + P.post_cooler.dp
            if abs(p_new - p_out) <= 1e-12 * p_out:
                break  # m_de is the flow at p_out
            p_out = p_new
        else:
            m_de = compressor.delivered_flow(fl, P.compressor, n_c_run, p_c, T_ws, p_out, g_deox,
                                             cmap=P.compressor_map)
        p_1 = p_sc + dp_hot
        # work per revolution: the load torque does not depend on the speed
        m_ref = max(m_de, M_DE_MIN)
        comp = compressor.compress(fl, P.compressor, m_ref, p_c, T_ws, p_out, g_deox, u.T_e,
                                   cmap=P.compressor_map, compiled=compiled)
        omega_c = n_c_run * RPM
        c = P.controllers
        if "V_c" in act:
            V_c = act["V_c"]
        else:
            V_c = controllers.p_output(c.V0_c, c.Kp_c, p_c - u.p_c_set, 0.0, P.motor.V_max)
        C_mc, P_comp = motor.torque(P.motor.k_t, P.motor.R_a, P.motor.I_0, V_c, omega_c)
        h_1 = mx.gas(fl, T_1, p_1, mx.dry(g_deox), "post-cooler").h
        return dict(T_1=T_1, m_de=m_de, dp_hot=dp_hot, p_1=p_1, m_ref=m_ref, comp=comp,
                    C_rc=comp.C_rc, P_shaft=comp.C_rc * omega_c, V_c=V_c, C_mc=C_mc,
                    P_comp=P_comp, h_1=h_1, Q_pc=m_de * (comp.h_out - h_1))

    def _o2_line(self, g_sox, z_ox, z_f, p_b, p_so, cp, g_deox, so, u, act, m_ox_guess, warm):
        """O2 PID and OCV opening, then the O2 line's fixed point (:func:`cryothermal.o2_line.solve`)."""
        c = self.p.controllers
        e_ox = u.g_sox_set - g_sox
        D = -c.Kd_ox * (g_sox - z_f) / c.Tf_ox
        x_ocv, sat_ox = controllers.pi_output(c.Kp_ox, e_ox, z_ox + D, 0.0, 1.0)
        if "x_OCV" in act:  # open loop: the opening given, the PID frozen
            x_ocv, sat_ox = act["x_OCV"], True
        ox = o2_line.solve(self, x_ocv, p_b, p_so, cp, g_deox, so, m_ox_guess, warm)
        ox.update(e_ox=e_ox, x_ocv=x_ocv, sat_ox=sat_ox)
        return ox

    def _vent(self, p_sc, p_b, T_sc, gas, m_de, g_deox, u: Inputs, act: dict) -> dict:
        """Vent loop VI: set point law, bias and valve flow (see the module docstring).

        With a vapour space from the compiled path on the property tables, in the
        compiled kernel (:func:`cryothermal.plant.co2_vessel.vent_compiled`, the same numbers).
        """
        P, fl = self.p, self.fl
        if gas.k is not None:
            r = co2_vessel.vent_compiled(fl, gas, p_sc, p_b, T_sc, m_de, g_deox, u.f_set,
                                         u.y_iox_set, u.x0_VI, act.get("x_VI"), P.valves.A_VI,
                                         P.controllers.Kp_sc)
            if r is not None:
                return r
        if u.f_set is None:
            y_set, x0_vi = u.y_iox_set, u.x0_VI
        else:
            # the generalised eq. 3 with the liquid now in equilibrium (co2_vessel)
            g_set, m_i_set = co2_vessel.stationary_vent(u.f_set, m_de, g_deox, gas.w_l)
            y_set = mx.mass_to_mole_ox(fl, g_set)
            G_vi = valves.mass_flux(p_sc, p_b, T_sc, gas.R, gas.gamma)
            x0_vi = m_i_set / (P.valves.A_VI * G_vi) if G_vi > 0.0 else 1.0
        p_sc_set = co2_vessel.set_pressure(gas, T_sc, y_set)
        if "x_VI" in act:
            x_vi = act["x_VI"]
        else:
            x_vi = controllers.p_output(x0_vi, P.controllers.Kp_sc, p_sc - p_sc_set, 0.0, 1.0)
        m_i = valves.flow(x_vi, P.valves.A_VI, p_sc, p_b, T_sc, gas.R, gas.gamma)
        return dict(y_set=y_set, x0_vi=x0_vi, p_sc_set=p_sc_set, x_vi=x_vi, m_i=m_i)

    def _derivatives(self, x, u, act, eng, sep, m_r, ce, gas, cp, ox, vent, e_n, g_r, sat_n,
                     rack_clipped) -> dict:
        """Vessels, OMM, shafts, controller states and separator pressure: the 12 derivatives."""
        P, fl = self.p, self.fl
        c = P.controllers
        (n, p_b, T_b, g_sox, p_c, n_c, T_sc, p_sc, p_so, z_ox, z_f, z_n) = [float(v) for v in x]
        so, sh, ws = ce.so, ox["sh"], sep.ws
        m_ox, m_de, m_i, g_deox = ox["m_ox"], cp["m_de"], vent["m_i"], sep.g_deox
        # ---- evaporator, vessels ---------------------------------------------------------
        if "vlox" in act:
            vlox = act["vlox"]
        elif u.lox_valve == "average":
            d_eq = (m_ox * so.h_fg - ce.Q_ox_s) / ce.Q_ev_open
            vlox = controllers.clip(d_eq + (u.p_so_set - p_so) / (0.5 * c.dp_so_band), 0.0, 1.0)
        elif u.lox_valve == "given":
            vlox = u.vlox
        else:
            raise ValueError(f"Inputs.lox_valve = {u.lox_valve!r}; allowed {LOX_VALVE_MODES}")
        Q_ev = vlox * ce.Q_ev_open
        E = wiring.cold_system_energy(m_de, sh.h_cs, m_i, gas.h_4, Q_ev, ce.Q_cd_s)
        A_CO2 = m_de * (1.0 - g_deox) - m_i * (1.0 - gas.g_iox)
        A_O2 = m_de * g_deox - m_i * gas.g_iox
        dT_sc, dp_sc, m_lcd = co2_vessel.derivatives(fl, P.co2_vessel, T_sc, p_sc, gas, E, A_CO2, A_O2)
        m_O2l = co2_vessel.dissolved_O2(gas, m_lcd)  # O2 stored with the liquid (real VLE)
        m_ox_evap = lox_vessel.evaporation(Q_ev, ce.Q_ox_s, so.h_fg)
        dp_so = lox_vessel.pressure_derivative(m_ox_evap, m_ox, P.lox_vessel.V_v, so.drho_v_dp)
        # ---- OMM ---------------------------------------------------------------------------
        dM, dU, dMox = omm.balances(m_ox, sh.h_3, m_i, gas.g_iox, gas.h_4, m_r, g_deox, ws.h_e1,
                                    eng.m_s, g_sox, eng.st_b.h)
        dp_b, dT_b, dg = omm.state_derivatives(fl, p_b, T_b, g_sox, P.omm.V_b, dM, dU, dMox)
        # ---- shafts and controller states ----------------------------------------------------
        dn = engine.shaft_derivative(P.engine.J, eng.C_m, u.C_r)
        dn_c = compressor.shaft_derivative(P.compressor.J_c, cp["C_mc"], cp["C_rc"])
        if n_c <= 0.0 and dn_c < 0.0:
            dn_c = 0.0  # the compressor does not turn backwards
        open_ox = "x_OCV" in act  # open loop: the PID's states frozen
        dz_ox = 0.0 if ox["sat_ox"] else c.Ki_ox * ox["e_ox"]
        dz_f = 0.0 if open_ox else (g_sox - z_f) / c.Tf_ox
        dz_n = 0.0 if sat_n else c.Ki_n * e_n
        # ---- separator pressure: dry-gas mass with the composition it follows ----------------
        m_e1 = m_r + m_de
        dMws = ws.m_e1 - m_e1
        dg_deox = self._g_deox_rate(n, g_r, 0.0 if rack_clipped else c.Kp_n * (u.dn_set_dt - dn) + dz_n,
                                    eng.m_s, g_sox, eng.m_fuel, dn, dM / (eng.st_b.rho * P.omm.V_b), dg)
        dp_c, Mws0 = self._separator_pressure_rate(p_c, sep, dMws, dg_deox, u.dT_e_dt)
        dxdt = np.array([dn, dp_b, dT_b, dg, dp_c, dn_c, dT_sc, dp_sc, dp_so, dz_ox, dz_f, dz_n])
        flows = dict(g_deox=g_deox, vlox=vlox, Q_ev=Q_ev, E=E, A_CO2=A_CO2, A_O2=A_O2, m_lcd=m_lcd,
                     m_O2l=m_O2l,
                     m_ox_evap=m_ox_evap, dM=dM, dU=dU, dMox=dMox, m_e1=m_e1, dMws=dMws,
                     dg_deox=dg_deox, Mws0=Mws0)
        a = outputs.record(self, x, u, eng, sep, m_r, ce, gas, cp, ox, vent, g_r, flows)
        a["balances"] = outputs.balances(self, x, u, eng, cp, ox, gas, flows, sat_n)
        a["dxdt"] = dxdt
        return a

    def _separator_pressure_rate(self, p_c: float, sep, dMws: float, dg_deox: float,
                                 dT_e_dt: float) -> tuple[float, float]:
        """dp_c/dt [Pa/s] from the dry-gas mass balance, and that mass M_ws [kg] (eq. 3.1):
        :func:`.plant.separator.pressure_rate` (compiled on the tables)."""
        return separator.pressure_rate(self.fl, p_c, sep.T_ws, sep.g_deox, sep.ws.p_w,
                                       self.p.separator.V_ws, dMws, dg_deox, dT_e_dt)

    def _g_deox_rate(self, n: float, g_r: float, dg_r: float, m_s: float, g_sox: float,
                     m_fuel: float, dn: float, drho_rel: float, dg_sox: float,
                     compiled: bool = True) -> float:
        """Time derivative of the O2 mass fraction of the dry exhaust g_deox [1/s].

        ``g_deox = (g_sox m_s - a_O2 m_fuel) / (m_s + (1 - c_H2O) m_fuel)``
        differentiated along the state derivatives: the intake flow changes
        with the manifold density (``drho_rel = d ln rho_b / dt``, exact from the
        OMM mass balance) and the speed, the fuel flow with speed and rack
        (rack rate `dg_r`).  On the tables the compiled twin
        (:func:`.plant.engine_kernel.g_deox_rate`) runs; `compiled` False runs this Python.
        """
        if compiled and getattr(self.fl, "mixture_args", None) is not None:
            r, st = engine_kernel.g_deox_rate(wiring.engine_buffer(self), n, g_r, dg_r, m_s, g_sox,
                                              m_fuel, dn, drho_rel, dg_sox)
            if st == 0:
                return r
        fu, em = self.fuel, self.p.engine_map
        den = m_s + (1.0 - fu.c_H2O) * m_fuel
        g = (g_sox * m_s - fu.a_O2 * m_fuel) / den
        # intake: m_s = eta_v(n) rho V_d n / 120; fuel: directional derivative along (dn, dg_r).
        # Differences are taken in the direction of motion, so that at a node of the engine
        # map they follow the branch the state is moving onto.
        dm_s = m_s * drho_rel
        dm_f = 0.0
        if dn != 0.0 or dg_r != 0.0:
            eps = min(1e-3 / abs(dn) if dn else math.inf, 1e-7 / abs(dg_r) if dg_r else math.inf)
            if dn != 0.0:
                m1 = engine.intake_flow(em, n + eps * dn, 1.0)
                dm_s += m_s * (m1 / engine.intake_flow(em, n, 1.0) - 1.0) / eps
            dm_f = (wiring.engine_fuel(self, n + eps * dn, g_r + eps * dg_r, compiled=compiled)
                    - m_fuel) / eps
        return ((g_sox - g) * dm_s + m_s * dg_sox - (fu.a_O2 + g * (1.0 - fu.c_H2O)) * dm_f) / den

    def inventories(self, x, aux: dict) -> dict:
        """Gas inventories of the volumes at state `x` [kg].

        Parameters
        ----------
        x : array_like
            The 12 states.
        aux : dict
            :meth:`evaluate` at `x` (for the separator composition).

        Returns
        -------
        dict
            ``M_b`` OMM gas, ``M_box`` O2 in the OMM, ``M_ws`` separator dry gas,
            ``M_vox`` O2 and ``M_vcd`` CO2 in the CO2 vessel's vapour space,
            ``M_oxg`` O2 vapour in the LOX vessel's ullage; ``O2_gas`` and
            ``CO2_gas``, the O2 and CO2 in all these volumes.
        """
        P, fl = self.p, self.fl
        s = as_dict(x[:N_STATES])
        p_b, T_b, g_sox, T_sc, p_sc, p_so = (s[k] for k in ("p_b", "T_b", "g_sox", "T_sc", "p_sc", "p_so"))
        M_b = mx.gas(fl, T_b, p_b, mx.dry(g_sox), "OMM").rho * P.omm.V_b
        g_deox = aux["g_deox"]
        M_ws = aux["M_ws"]
        M_vox, M_vcd = co2_vessel.inventory(fl, P.co2_vessel, T_sc, p_sc, P.co2_vessel.co2_vle)
        M_oxg = fl.saturation_p("O2", p_so, "vapour", lox_vessel.BLOCK).rho * P.lox_vessel.V_v
        return dict(M_b=M_b, M_box=g_sox * M_b, M_ws=M_ws, M_vox=M_vox, M_vcd=M_vcd, M_oxg=M_oxg,
                    O2_gas=g_sox * M_b + g_deox * M_ws + M_vox,
                    CO2_gas=(1.0 - g_sox) * M_b + (1.0 - g_deox) * M_ws + M_vcd)

    # -----------------------------------------------------------------------------
    def _u_o2(self, T: float, p: float) -> float:
        st = self.fl.gas("O2", T, p, "CO2 vessel")
        return st.h - p / st.rho

    def rhs(self, t: float, x, u: Inputs) -> np.ndarray:
        """Time derivatives of the 12 states (for the integrators): on the tables from the
        compiled right-hand side (:mod:`cryothermal.wiring_kernel`, the same numbers), else
        (and for what it leaves to the Python) from :meth:`evaluate`."""
        c = wiring_kernel.CompiledRHS.for_model(self)
        r = c(x, u) if c is not None else None
        if r is not None:
            return r[0][:N_STATES]
        return self.evaluate(x, u)["dxdt"]

    def check_point(self, n: float, C_r: float) -> None:
        """Raise :class:`OperatingPointError` if (n, C_r) is outside the engine map."""
        engine.check_speed(self.p.engine_map, n)
        engine.check_torque(self.p.engine_map, n, C_r)


__all__ = ["ACTUATORS", "CryothermalModel", "EQUATIONS", "Inputs", "OperatingPointError", "STATES",
           "STATE_UNITS", "WARM_KEYS", "check_actuators"]
