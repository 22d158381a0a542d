"""Stationary solver: the zero of the 12-state model at given n, C_r and f.

At steady state the integral controllers hold their set points exactly
(n = n_set, g_sox = g_sox,set), the on/off LOX valve holds p_so at the centre
of its band with a duty cycle d, and the species balances of the whole plant
fix the flows (all O2 fed is burnt, all CO2 formed is liquefied):

* ``m_ox = a_O2 m_fuel``, ``m_lcd = Bf m_ox``,
* ``m_de = f Bf m_ox / (1 - g_deox)`` (eqs. 1-2), ``g_iox`` from eq. 3,
  ``m_i = m_de g_deox / g_iox``, ``m_r = m_e1 - m_de``.

What is left is solved by Newton iteration on four unknowns with their four
balances: first Newton steps with Broyden updates of a Jacobian computed once
per model at a point fixed by its parameters (:func:`_reference_jacobian`;
about 7-9 residual calls a point instead of 10-11), and where those do not
converge MINPACK's hybrid method (forward-difference Jacobian at the guess,
then from the cold-balance scan of :func:`first_guess`).  Both stop at a
relative step of 1e-12 with every scaled residual below 1e-9, so they give the
same point to the solver's tolerance.  The unknowns and balances:

=========  =====================================================
unknown    equation
=========  =====================================================
``p_b``    recirculation pipe momentum, ``p_c - p_b = dp(m_r)``
``T_b``    OMM energy (2.2)
``p_c``    compressor P loop with the motor at torque balance (7.1, 8)
``T_sc``   cold-system energy (9.1) with the OSH and the evaporator
=========  =====================================================

The first guess is derived from the physics (a dry-air-like intake at the
set-point pressure, the vessel at the CO2 temperature that balances the cold
available from the O2 against the condensation load).  The solution is then
put back into the full dynamic right-hand side
(:meth:`cryothermal.model.CryothermalModel.evaluate`) with the controller
states and biases that make it stationary (valve openings from the valve
equations, the vent set point from eq. 3); every scaled balance must vanish
there, otherwise :class:`~cryothermal.errors.ConvergenceError` names the
equations that do not.
"""

from __future__ import annotations

import math
import weakref

import numpy as np
from scipy.optimize import brentq, root

from .. import wiring
from ..errors import ConvergenceError, CryothermalError, InputError, OperatingPointError, as_number
from ..model import STATES, CryothermalModel
from ..plant import bypass, co2_vessel, compressor, engine, motor, omm, osh
from ..units import RPM
from .stationary_result import TOLERANCE as TOLERANCE  # re-exported from its old place
from .stationary_result import StationaryResult, _assemble, _infeasible_reason, _typical_guess

UNKNOWNS = ("p_b", "T_b", "p_c", "T_sc")
REDUCED_EQUATIONS = ("recirculation pipe (p_b)", "OMM energy (2.2)", "compressor P loop (p_c)",
                     "cold-system energy (9.1)")
def _residuals(model: CryothermalModel, u, n: float, C_r: float, f: float, out: dict | None = None,
               memo: dict | None = None):
    """Reduced residuals at u = (p_b, T_b, p_c, T_sc) scaled; fills `out` with the point.

    The blocks are the model's own steps (:mod:`cryothermal.wiring`); what is
    stationary here is the closure: the flows from the species balances (module
    docstring) instead of the valves and shafts.  `memo` (a dict kept over the
    calls of one solution) keeps the cold end, which depends on ``T_sc`` alone:
    three of the four finite-difference columns of the Jacobian do not move
    ``T_sc`` and reuse it (the same function of the same number).
    """
    P, fu = model.p, model.fuel
    p_b, T_b, p_c, T_sc = (float(v) for v in u)
    em, sp = P.engine_map, P.setpoints
    T_e = P.environment.T_e
    g_sox = sp.g_sox
    g_r = C_r / engine.C_max(em, n)
    eng = wiring.engine_step(model, n, g_r, p_b, T_b, g_sox, p_c)
    sep = wiring.separator_step(model, eng.ex, p_c, T_e)
    ws, g_deox, T_ws = sep.ws, sep.g_deox, sep.T_ws
    m_burnt = fu.a_O2 * eng.m_fuel
    m_de = f * fu.Bf * m_burnt / (1.0 - g_deox)
    m_r = ws.m_e1 - m_de
    if m_r <= 0.0:
        raise OperatingPointError(
            f"the compressor would take m_de = {m_de * 1e3:.3f} g/s, more than the "
            f"{ws.m_e1 * 1e3:.3f} g/s the separator delivers (f = {f:g}); lower f")
    # the vessel at the pressure of the generalised eq. 3 (co2_vessel: O2 stored in the liquid)
    p_sc, _ = co2_vessel.stationary_pressure(model.fl, T_sc, f, g_deox, P.co2_vessel.co2_vle)
    gas = wiring.vessel_gas(model, T_sc, p_sc)
    g_iox, m_i = co2_vessel.stationary_vent(f, m_de, g_deox, gas.w_l)
    m_lcd = m_de - m_i
    m_O2l = co2_vessel.dissolved_O2(gas, m_de * (1.0 - g_deox) / f)
    m_lcd = m_lcd - m_O2l  # the CO2 stored (= Bf m_burnt)
    m_ox = m_burnt + m_O2l  # O2 from the LOX: burnt and stored
    ce = memo.get(("cold_end", T_sc)) if memo is not None else None
    if ce is None:
        ce = wiring.cold_end(model, sp.p_so, T_sc)
        if memo is not None:
            memo.clear()  # only the latest T_sc is asked again
            memo[("cold_end", T_sc)] = ce
    T_1 = wiring.post_cooler_outlet(model, T_e)
    dp_hot = osh.hot_side_dp(model.fl, P.osh, m_de, p_sc, T_1, g_deox)
    p_1 = p_sc + dp_hot
    p_out = p_1 + P.post_cooler.dp
    comp = compressor.compress(model.fl, P.compressor, m_de, p_c, T_ws, p_out, g_deox, T_e,
                               cmap=P.compressor_map)
    V_c, P_comp = motor.voltage_for(P.motor.k_t, P.motor.R_a, P.motor.I_0, comp.C_rc, comp.n_c * RPM)
    c = P.controllers
    so = ce.so
    sh = wiring.osh_step(model, m_de, g_deox, T_1, p_1, math.nan, m_ox, sp.p_so, so)
    Q_ev = m_ox * so.h_fg - ce.Q_ox_s
    E_cd = wiring.cold_system_energy(m_de, sh.h_cs, m_i, gas.h_4, Q_ev, ce.Q_cd_s,
                                     (m_lcd + m_O2l) * gas.h_l)
    dp_pipe = bypass.pipe_dp(m_r, sep.rho_r, P.recirculation.D, P.recirculation.K)
    _, dU, _ = omm.balances(m_ox, sh.h_3, m_i, g_iox, gas.h_4, m_r, g_deox, ws.h_e1, eng.m_s,
                            g_sox, eng.st_b.h)
    r = np.array([
        (p_c - p_b - dp_pipe) / sp.p_c,
        dU / (eng.m_s * 3.0e5),
        (V_c - (c.V0_c + c.Kp_c * (p_c - sp.p_c))) / P.motor.V_max,
        E_cd / (m_lcd * 3.0e5),
    ])
    if out is not None:
        out.update(dict(g_r=g_r, m_fuel=eng.m_fuel, m_ox=m_ox, m_O2l=m_O2l, m_de=m_de, m_i=m_i, m_r=m_r,
                        p_sc=p_sc, gas=gas, comp=comp, V_c=V_c, P_comp=P_comp, so=so, sh=sh,
                        Q_ev=Q_ev, Q_ev_open=ce.Q_ev_open, g_deox=g_deox, g_iox=g_iox, p_1=p_1,
                        dp_hot=dp_hot, T_ws=T_ws))
    return r


def first_guess(model: CryothermalModel, n: float, C_r: float, f: float) -> np.ndarray:
    """Physically derived first guess of (p_b, T_b, p_c, T_sc).

    ``p_c`` at its set point; ``p_b`` below it by the pipe loss of the
    recirculated flow (about 80 % of the intake); ``T_b`` a few kelvin below
    the separator outlet (the vent gas and O2 arrive colder); ``T_sc`` where
    the cold-system energy balance changes sign on a coarse scan of CO2
    temperatures between the triple point and -20 degC, with the other
    three at their guesses.
    """
    p_b, T_b, p_c, T_sc = _typical_guess(model, n)
    T_scan = np.linspace(model.T_triple_CO2 + 3.0, 253.15, 6)
    r = []
    for T in T_scan:
        try:
            r.append(_residuals(model, (p_b, T_b, p_c, T), n, C_r, f)[3])
        except (CryothermalError, ArithmeticError, ValueError):
            r.append(math.nan)
    r = np.array(r)
    for k in range(len(T_scan) - 1):
        if np.isfinite(r[k]) and np.isfinite(r[k + 1]) and r[k] * r[k + 1] <= 0.0:
            T_sc = T_scan[k] - r[k] * (T_scan[k + 1] - T_scan[k]) / (r[k + 1] - r[k])
            break
    return np.array([p_b, T_b, p_c, T_sc])


def solve_stationary(model: CryothermalModel, n: float, C_r: float, f: float | None = None,
                     x0: np.ndarray | None = None) -> StationaryResult:
    """Stationary state of the plant at speed `n` [rpm], load `C_r` [N m] and flow coefficient `f`.

    Parameters
    ----------
    model : CryothermalModel
        The plant.
    n : float
        Engine speed (set point) [rpm].
    C_r : float
        Load torque [N m].
    f : float, optional
        Compressor mass flow coefficient [-], > 1; the parameter set's by default.
    x0 : ndarray, optional
        First guess of (p_b, T_b, p_c, T_sc), e.g. a neighbouring solution.

    Raises
    ------
    OperatingPointError
        Point outside the engine map or physically infeasible (named reason).
    ConvergenceError
        Newton iteration failed; names the equations with the largest residuals.
    """
    n = as_number("engine speed n", n, "rpm")
    C_r = as_number("load torque C_r", C_r, "N m")
    f = model.p.case.f if f is None else as_number("compressor flow coefficient f", f)
    if not f > 1.0:
        raise InputError(f"compressor flow coefficient f = {f:g} is out of range; allowed (1, inf)")
    model.check_point(n, C_r)
    sp = model.p.setpoints
    if sp.p_so <= sp.p_c:
        raise OperatingPointError(
            f"O2 cannot flow from the LOX vessel at p_so = {sp.p_so / 1e5:.3g} bar into the "
            f"closed loop at p_c = {sp.p_c / 1e5:.3g} bar: the LOX pressure set point must be "
            f"above the closed-loop one")
    fl = model.fl
    if getattr(fl, "strict", True):
        return _solve(model, n, C_r, f, x0)
    # trial steps outside the property tables are refused (a failed step, as a non-physical
    # one is) instead of being answered by HEOS, which would load CoolProp (about 2.7 s of
    # CPU in a fresh process) for a state no solution has; only a point not found so, and
    # not shown infeasible by the plant's own limits (OperatingPointError, final), is solved
    # again with the tables falling back to HEOS
    fl.strict = True
    try:
        return _solve(model, n, C_r, f, x0)
    except OperatingPointError:
        raise
    except CryothermalError:
        pass
    finally:
        fl.strict = False
    return _solve(model, n, C_r, f, x0)


def _solve(model: CryothermalModel, n: float, C_r: float, f: float,
           x0: np.ndarray | None) -> StationaryResult:
    """:func:`solve_stationary` after its checks: Broyden, then MINPACK's hybrid method."""
    guess = _typical_guess(model, n) if x0 is None else np.asarray(x0, float)
    scale = np.array([1e5, 100.0, 1e5, 100.0])

    memo: dict = {}
    # the latest evaluations: scipy's shape check and MINPACK's first call are at the same guess,
    # and the solution MINPACK returns is a point it has evaluated (one residual call saved each)
    seen: dict = {}

    def F(z, out=None):
        key = np.asarray(z, float).tobytes()
        hit = seen.get(key)
        if hit is None:
            blocks: dict = {}
            try:
                r = _residuals(model, z * scale, n, C_r, f, blocks, memo)
            except OperatingPointError:
                raise
            except (CryothermalError, ArithmeticError, ValueError):
                r, blocks = np.full(4, 1e3), {}
            if len(seen) >= 8:
                seen.pop(next(iter(seen)))
            hit = seen[key] = (r, blocks)
        if out is not None:
            out.update(hit[1])
        return hit[0].copy()

    point: dict = {}  # the blocks at the solution, for _assemble (one residual call for both)
    z = _broyden(F, guess / scale, _reference_jacobian(model, scale)) if x0 is None else None
    if z is not None:
        F(z, point)  # the last point Broyden evaluated: its blocks
        return _assemble(model, z * scale, n, C_r, f, point)
    sol = root(F, guess / scale, method="hybr", options={"xtol": 1e-12})
    r = F(sol.x, point)
    if not np.all(np.abs(r) < 1e-9) and x0 is None:
        # second try from the guess of the cold-balance scan
        sol = root(F, first_guess(model, n, C_r, f) / scale, method="hybr", options={"xtol": 1e-12})
        point.clear()
        r = F(sol.x, point)
    if not np.all(np.abs(r) < 1e-9):
        reason = _infeasible_reason(model, n, C_r, f)
        if reason:
            raise OperatingPointError(reason)
        raise ConvergenceError(
            f"stationary solver did not converge at n = {n:g} rpm, C_r = {C_r:g} N m, f = {f:g} "
            f"({sol.message.strip()})", dict(zip(REDUCED_EQUATIONS, r)))
    return _assemble(model, sol.x * scale, n, C_r, f, point)


#: the reference Jacobian of each model (:func:`_reference_jacobian`; None: not available)
_JACOBIANS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
#: Broyden iterations from the reference Jacobian before MINPACK's hybrid method takes over
BROYDEN_ITERATIONS = 12


def _reference_jacobian(model: CryothermalModel, scale: np.ndarray) -> np.ndarray | None:
    """Forward-difference Jacobian of the scaled reduced residuals at the rated point's first guess.

    Computed once per model (4 + 1 residual calls) at a point fixed by the
    parameters alone (full load at the map speed of the highest power, the
    cheap first guess there, the parameter set's f), so every solution of
    :func:`solve_stationary` depends on its own inputs only, not on what was
    solved before.  The steps are MINPACK's (square root of the machine
    epsilon, relative).  None if the residuals cannot be computed there.
    """
    if model in _JACOBIANS:
        return _JACOBIANS[model]
    J = None
    em = model.p.engine_map
    speeds = [float(v) for v in em.n]
    n = max(speeds, key=lambda v: engine.C_max(em, v) * v)
    C_r, f = engine.C_max(em, n), model.p.case.f
    z = _typical_guess(model, n) / scale
    try:
        r0 = _residuals(model, z * scale, n, C_r, f)
        J = np.empty((4, 4))
        for j in range(4):
            h = math.sqrt(np.finfo(float).eps) * (abs(z[j]) or 1.0)
            zj = z.copy()
            zj[j] += h
            J[:, j] = (_residuals(model, zj * scale, n, C_r, f) - r0) / h
        if not np.all(np.isfinite(J)) or np.linalg.cond(J) > 1e12:
            J = None
    except (CryothermalError, ArithmeticError, ValueError):
        J = None
    _JACOBIANS[model] = J
    return J


def _broyden(F, z: np.ndarray, J: np.ndarray | None) -> np.ndarray | None:
    """Newton steps with Broyden's ("good") rank-one updates of `J`, from `z`: the zero, or None.

    Converged when the step is at most 1e-12 of the unknowns (scaled; the
    ``xtol`` of the hybrid method) and every scaled residual below 1e-9 (the
    check after it).  None (the caller goes on with the hybrid method) if `J`
    is None, a residual cannot be computed, the residuals grow tenfold, or
    :data:`BROYDEN_ITERATIONS` do not converge.
    """
    if J is None:
        return None
    r = F(z)
    r_first = np.max(np.abs(r))
    for _ in range(BROYDEN_ITERATIONS):
        if not (np.all(np.isfinite(r)) and np.max(np.abs(r)) < max(10.0 * r_first, 1e-6)) or \
                np.max(np.abs(r)) >= 1e3:
            return None
        try:
            dz = -np.linalg.solve(J, r)
        except np.linalg.LinAlgError:
            return None
        z_new = z + dz
        r_new = F(z_new)
        J = J + np.outer(r_new - r - J @ dz, dz) / (dz @ dz)
        z, r = z_new, r_new
        if np.linalg.norm(dz) <= 1e-12 * np.linalg.norm(z) and np.max(np.abs(r)) < 1e-9:
            return z
    return None


def stationary_fixed_vent(model: CryothermalModel, n: float, C_r: float, y_iox_set: float,
                          x0_VI: float, f_guess: float) -> StationaryResult:
    """Stationary state with the vent loop's set point and bias held constant.

    With ``vent_law = "fixed"`` the flow coefficient is an outcome: the
    stationary state is the one at the f whose vent opening satisfies the P
    law with the given constants, ``x_VI = x0_VI + Kp_sc (p_sc - p_pcd / (1 -
    y_iox_set))``.  It is found by a root search on f, one stationary solution
    per trial.

    Parameters
    ----------
    model : CryothermalModel
        The plant (set points and environment of the point).
    n, C_r : float
        Speed [rpm] and load torque [N m].
    y_iox_set, x0_VI : float
        The vent loop's constants [-].
    f_guess : float
        Where to start the search [-].
    """
    Kp = model.p.controllers.Kp_sc
    cache: dict = {}

    def resid(f):
        r = solve_stationary(model, n, C_r, f)
        cache[f] = r
        # the set point law of the model's vent loop (with the vessel's equilibrium)
        gas = wiring.vessel_gas(model, r["T_sc"], r["p_sc"])
        law = x0_VI + Kp * (r["p_sc"] - co2_vessel.set_pressure(gas, r["T_sc"], y_iox_set))
        return r["x_VI"] - min(max(law, 0.0), 1.0)

    a = f_guess
    ra = resid(a)
    if ra == 0.0:
        return cache[a]
    step = 0.05
    for _ in range(40):
        b = a + (step if ra < 0 else -step)
        b = max(b, 1.0 + 1e-3)
        try:
            rb = resid(b)
        except CryothermalError:
            step /= 2.0
            continue
        if ra * rb <= 0.0:
            f_star = brentq(resid, min(a, b), max(a, b), xtol=1e-12, rtol=1e-12)
            return cache.get(f_star) or solve_stationary(model, n, C_r, f_star)
        a, ra = b, rb
        step *= 1.6
    raise OperatingPointError(f"no stationary state with the fixed vent-loop constants at n = {n:g} rpm, "
                              f"C_r = {C_r:g} N m (no flow coefficient f satisfies the P law)")


__all__ = ["StationaryResult", "solve_stationary", "first_guess", "stationary_fixed_vent", "STATES",
           "UNKNOWNS"]
