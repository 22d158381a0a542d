"""The stationary point once found: its result, its assembly into the full model, and
why none exists when the solver finds none.

:func:`~cryothermal.solvers.stationary.solve_stationary` finds the zero of the
reduced residuals; :func:`_assemble` puts it back into the full dynamic
right-hand side and checks every balance (:data:`TOLERANCE`), and
:func:`_infeasible_reason` names the physical reason when Newton fails.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import states
from ..auxiliaries import useful_power
from ..errors import ConvergenceError, CryothermalError, OperatingPointError
from ..model import CryothermalModel, Inputs
from ..plant import bypass, co2_vessel, engine, osh, valves
from ..properties import mixtures as mx

#: tolerance on every scaled balance of the full model at the solution
TOLERANCE = 1e-8


@dataclass
class StationaryResult:
    """A stationary operating point.

    Attributes
    ----------
    values : dict[str, float]
        Every symbol (SI units, speeds in rpm).
    x : ndarray
        The 12 states.
    inputs : Inputs
        Inputs (with the controller biases) that make `x` stationary.
    balances : dict[str, float]
        Scaled residual of each balance of the full model at `x`.
    profiles : dict
        OSH temperature profiles (hot gas, O2 and the hot-side wall, cold end first) [K].
    """

    values: dict
    x: np.ndarray
    inputs: Inputs
    balances: dict
    profiles: dict = field(default_factory=dict)

    def __getitem__(self, key: str) -> float:
        return self.values[key]

    @property
    def states(self) -> dict[str, float]:
        """The 12 states by name (SI units, speeds in rpm); ``x`` is the same as an array."""
        return states.as_dict(self.x)

    def plot(self):
        """The point's OSH temperature profile (:func:`cryothermal.plots.plot_point`): a Figure."""
        from ..plots import plot_point
        return plot_point(self)

    def to_series(self):
        """Every reported symbol as a :class:`pandas.Series` in SI units.

        Returns
        -------
        pandas.Series
            Indexed by symbol; ``attrs["units"]`` maps each symbol to its SI unit.
        """
        from ..result_views import point_series
        return point_series(self.values)

    def __repr__(self) -> str:
        from ..result_views import point_repr
        return point_repr(self.values)

    def _repr_html_(self) -> str:
        from ..result_views import point_html
        return point_html(self.values)


def _typical_guess(model: CryothermalModel, n: float) -> np.ndarray:
    """Cheap first guess: set-point pressures, pipe loss of the intake flow, T_sc at -45 degC.

    The paper's design condenses at about -45 degC; the full scan of
    :func:`first_guess` is the fall-back when Newton fails from here.
    """
    P, fl = model.p, model.fl
    sp = P.setpoints
    T_ws = P.environment.T_e + P.separator.dT_ws
    rho = sp.p_c / (mx.gas_constant(fl, mx.dry(sp.g_sox)) * T_ws)
    m_s = engine.intake_flow(P.engine_map, n, rho)
    p_b = sp.p_c - bypass.pipe_dp(0.8 * m_s, rho, P.recirculation.D, P.recirculation.K)
    return np.array([p_b, T_ws - 4.0, sp.p_c, 228.15])


def _infeasible_reason(model: CryothermalModel, n: float, C_r: float, f: float) -> str:
    """Why no stationary point exists, when Newton found none: "" if no physical reason shows.

    The cold-system balance is looked at with the CO2 vessel just above the CO2
    triple point, the coldest it may be.  If even there the plant has more cold
    than the condensation needs, the vessel would settle below the triple point
    (CO2 freezes).  If the vessel pressure there is already beyond what the
    compressed gas can hold as a gas (a small f sends a vent gas of nearly pure
    O2, so ``p_sc = p_sat / (1 - y_iox)`` grows without bound as f -> 1), the
    gas would condense before the OSH, or CO2 is asked above its critical point.
    """
    u = _typical_guess(model, n)
    u[3] = model.T_triple_CO2 + 0.5
    T_tp = model.T_triple_CO2 - 273.15
    try:
        r = _residuals(model, u, n, C_r, f)
    except (CryothermalError, ArithmeticError, ValueError) as exc:
        try:
            g_deox = _deox_at(model, u, n, C_r)
        except (CryothermalError, ArithmeticError, ValueError):
            return ""
        g_iox = f * g_deox / (f - 1.0 + g_deox)
        p_sc = co2_vessel.total_pressure(model.fl, u[3], g_iox)
        return (f"no stationary state at f = {f:g}: the vent gas would be {g_iox:.1%} O2 and the CO2 "
                f"vessel at p_sc = {p_sc / 1e5:.0f} bar even at the CO2 triple point ({T_tp:.2f} degC), "
                f"where the compressed gas cannot stay a gas ({' '.join(str(exc).split())[:160]}); "
                f"raise f")
    if r[3] < 0.0:
        return (f"the CO2 vessel would settle below the CO2 triple point ({T_tp:.2f} degC) at "
                f"f = {f:g}: even there the plant has more cold than the condensation needs, so CO2 "
                f"would freeze on the evaporator coil (raise f or shorten the OSH)")
    return ""


def _deox_at(model: CryothermalModel, u, n: float, C_r: float) -> float:
    """O2 mass fraction of the gas the compressor takes, at the reduced state `u`."""
    d: dict = {}
    try:
        _residuals(model, u, n, C_r, 1.5, d)
    except (CryothermalError, ArithmeticError, ValueError):
        pass
    if "g_deox" not in d:
        raise ConvergenceError("no separator state", {})
    return d["g_deox"]


def _assemble(model: CryothermalModel, u, n: float, C_r: float, f: float,
              d: dict | None = None) -> StationaryResult:
    """Put the reduced solution into the full model and check every balance (`d`: the
    blocks at `u` if the residuals were evaluated there already)."""
    P, fl = model.p, model.fl
    sp = P.setpoints
    if not d:
        d = {}
        _residuals(model, u, n, C_r, f, d)
    p_b, T_b, p_c, T_sc = (float(v) for v in u)
    sh, gas, so = d["sh"], d["gas"], d["so"]
    if T_sc <= model.T_triple_CO2:
        raise OperatingPointError(
            f"the CO2 vessel would settle at T_sc = {T_sc - 273.15:.2f} degC, below the CO2 triple "
            f"point ({model.T_triple_CO2 - 273.15:.2f} degC): CO2 would freeze on the evaporator "
            f"coil; the plant has more cold than this point needs (raise f = {f:g} or shorten "
            f"the OSH)")
    duty = d["Q_ev"] / d["Q_ev_open"]
    if not 0.0 <= duty <= 1.0:
        raise OperatingPointError(
            f"the LOX evaporator would need a duty cycle of {duty:.3f} (allowed [0, 1]) to hold "
            f"p_so at {sp.p_so / 1e5:.3g} bar: its open duty {d['Q_ev_open']:.4g} W "
            f"(coil of {P.evaporator.L:g} m) is too "
            f"{'small' if duty > 1 else 'large for the heat leak'}")
    comp, mo = d["comp"], P.motor
    if d["V_c"] > mo.V_max:
        raise OperatingPointError(
            f"the compressor motor would need {d['V_c']:.1f} V at {comp.n_c:.0f} rpm, above its "
            f"supply V_max = {mo.V_max:g} V: the compressor cannot deliver m_de = "
            f"{d['m_de'] * 1e3:.2f} g/s (lower f = {f:g})")
    if comp.n_c > P.compressor.n_c_max:
        raise OperatingPointError(
            f"the compressor would run at n_c = {comp.n_c:.0f} rpm, above its limit "
            f"{P.compressor.n_c_max:g} rpm (lower f = {f:g})")
    R_O2 = mx.gas_constant(fl, {"O2": 1.0})
    gam_o2 = mx.gamma_ideal(fl, sh.T_3, sp.p_so, {"O2": 1.0}, "OCV")
    dp_cold = osh.cold_side_dp(fl, P.osh, d["m_ox"], sp.p_so, so.T_so)
    x_ocv = valves.opening(d["m_ox"], P.valves.A_OCV, sp.p_so - dp_cold, p_b, sh.T_3, R_O2, gam_o2)
    x_vi = valves.opening(d["m_i"], P.valves.A_VI, d["p_sc"], p_b, T_sc, gas.R, gas.gamma)
    for name, x, what in (("OCV", x_ocv, "O2 control valve"), ("VI", x_vi, "vent valve")):
        if not 0.0 < x <= 1.0:
            raise OperatingPointError(
                f"the {what} {name} would need an opening of {x:.3f} (allowed (0, 1]) at this "
                f"point: its fully-open area is too small")
    inputs = model.default_inputs(n, C_r, y_iox_set=gas.y_iox, x0_VI=x_vi, vlox=duty)
    x = states.vector(dict(n=n, p_b=p_b, T_b=T_b, g_sox=sp.g_sox, p_c=p_c, n_c=d["comp"].n_c,
                           T_sc=T_sc, p_sc=d["p_sc"], p_so=sp.p_so, z_ox=x_ocv, z_f=sp.g_sox,
                           z_n=d["g_r"]))
    # the O2 flow and the hot-side drop the reduced solution found start the inner fixed points
    full = model.evaluate(x, inputs, m_ox_guess=d["m_ox"], warm={"dp_osh_hot": d["dp_hot"]})
    bal = full.pop("balances")
    full.pop("dxdt")
    bad = {k: v for k, v in bal.items() if not abs(v) < TOLERANCE}
    if bad:
        raise ConvergenceError(
            f"stationary point at n = {n:g} rpm, C_r = {C_r:g} N m does not satisfy the full "
            f"model", bal)
    values = dict(full)
    values["Bf"] = model.fuel.Bf
    values["f_set"] = f
    values["P_useful"] = useful_power(P, values["P_engine"], values["P_comp"])
    prof = {"T_hot": sh.T_hot, "T_cold": sh.T_cold, "T_wall": sh.T_wall}
    return StationaryResult(values, x, inputs, bal, prof)


def _residuals(*args, **kwargs):
    """The reduced residuals of :mod:`cryothermal.solvers.stationary`, looked up there at each
    call (so that one definition serves, and a test that patches it there patches these too)."""
    from . import stationary
    return stationary._residuals(*args, **kwargs)
