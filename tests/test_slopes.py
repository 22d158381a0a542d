"""The inventories' analytic slopes (OMM, separator, LOX and CO2 vessels) against central differences.

The plant's pressure and temperature equations divide the balances by the slopes of
its inventories (``plant/omm.py``, ``plant/separator.py``, ``plant/lox_vessel.py``,
``plant/co2_vessel.py`` in ideal mode);
they are the analytic slopes of each property path (the tables' interpolants, HEOS's
partial derivatives).  Here they are compared, on both paths, with central differences
of the same path's inventories, to the differences' truncation error: relative steps of
1e-4 (1e-6 in a mass fraction) on functions whose scale of variation is the state itself
(ln p, T over a few hundred K) leave an error of order 1e-8 relative, rounding of order
eps / 1e-4 = 2e-12, the limit 1e-6 keeps a margin for the tables' cell boundaries (where
the second derivative jumps; the difference then errs by its step times that jump).
The CO2 vessel's saturated vapour varies faster: ``rho_v,sat`` on a scale ``T^2 / B`` of
about 25 K (``B = L / R`` of about 2000 K, Clausius-Clapeyron), a tenth of T, so the
difference of step 1e-4 T errs by about ``(1e-3)^2 / 6 = 2e-7`` relative, inside the same limit.
"""

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.plant import co2_vessel, lox_vessel, omm, omm_kernel, separator
from cryothermal.properties import mixtures as mx

RTOL = 1e-6


@pytest.fixture(scope="module", params=["tables", "exact"])
def model(request):
    return ct.CryothermalModel(ct.design_case(), request.param)


def _omm_inventory(fl, p, T, g, V):
    """(M_b, U_b, M_ox) [kg, J, kg] of the manifold's dry gas."""
    st = mx.gas(fl, T, p, mx.dry(g))
    M = st.rho * V
    return np.array([M, M * (st.h - p / st.rho), g * M])


def _omm_differences(fl, p, T, g, V, bal):
    """The OMM's (dp/dt, dT/dt, dg/dt) by central differences of its inventories (the former
    method: steps 1e-4 p, 1e-4 T, 1e-6 in g)."""
    x0, steps = np.array([p, T, g]), np.array([1e-4 * p, 1e-4 * T, 1e-6])
    J = np.empty((3, 3))
    for k in range(3):
        hi, lo = x0.copy(), x0.copy()
        hi[k] += steps[k]
        lo[k] -= steps[k]
        J[:, k] = (_omm_inventory(fl, *hi, V) - _omm_inventory(fl, *lo, V)) / (2.0 * steps[k])
    return np.linalg.solve(J, bal)


@pytest.mark.parametrize("p, T, g", [(1.1e5, 305.0, 0.28), (0.95e5, 290.0, 0.1), (1.25e5, 330.0, 0.6)])
def test_omm_rates_match_central_differences(model, p, T, g):
    fl, V = model.fl, model.p.omm.V_b
    bal = np.array([1e-3, 300.0, 2e-4])
    ref = _omm_differences(fl, p, T, g, V, bal)
    for compiled in (True, False):
        got = omm.state_derivatives(fl, p, T, g, V, *bal, compiled=compiled)
        np.testing.assert_allclose(got, ref, rtol=RTOL)


@pytest.mark.parametrize("p_c, T_ws, g", [(1.1e5, 295.0, 0.28), (1.02e5, 288.0, 0.1)])
def test_separator_rate_matches_central_differences(model, p_c, T_ws, g):
    fl, V_ws = model.fl, model.p.separator.V_ws
    p_w = fl.p_sat("H2O", T_ws)

    def M(p_c, T_ws, g):
        """Dry-gas mass [kg] in the separator, the water vapour at saturation."""
        return mx.gas(fl, T_ws, p_c - fl.p_sat("H2O", T_ws), mx.dry(g)).rho * V_ws

    d = (M(p_c * (1 + 1e-5), T_ws, g) - M(p_c * (1 - 1e-5), T_ws, g)) / (2e-5 * p_c)
    dg = (M(p_c, T_ws, g + 1e-6) - M(p_c, T_ws, g - 1e-6)) / 2e-6
    dT = (M(p_c, T_ws + 1e-3, g) - M(p_c, T_ws - 1e-3, g)) / 2e-3
    for compiled in (True, False):
        rate, Mws = separator.pressure_rate(fl, p_c, T_ws, g, p_w, V_ws, 1e-3, 2e-4, 0.01,
                                            compiled=compiled)
        assert Mws == pytest.approx(M(p_c, T_ws, g), rel=1e-14)
        assert rate == pytest.approx((1e-3 - dg * 2e-4 - dT * 0.01) / d, rel=RTOL)


@pytest.mark.parametrize("p_so", [1.2e5, 1.5e5, 3.0e5])
def test_lox_vapour_density_slope_matches_central_difference(model, p_so):
    fl = model.fl
    dp = 1e-4 * p_so
    ref = (fl.saturation_p("O2", p_so + dp, "vapour").rho
           - fl.saturation_p("O2", p_so - dp, "vapour").rho) / (2.0 * dp)
    for compiled in (True, False):
        assert lox_vessel.saturation(fl, p_so, compiled=compiled).drho_v_dp == pytest.approx(
            ref, rel=RTOL)


CO2_STATES = [(218.0, 9e5), (230.0, 20e5), (250.3, 30e5), (262.0, 45e5)]


@pytest.mark.parametrize("T_sc", [t for t, _ in CO2_STATES])
def test_co2_saturation_slopes_match_central_differences(model, T_sc):
    fl, dT = model.fl, 1e-4 * T_sc
    hi, lo = (fl.saturation_T("CO2", T_sc + s, "vapour") for s in (dT, -dT))
    drho, dp = co2_vessel.saturation_T_slopes(fl, T_sc, fl.saturation_T("CO2", T_sc, "vapour"))
    assert drho == pytest.approx((hi.rho - lo.rho) / (2.0 * dT), rel=RTOL)
    assert dp == pytest.approx((hi.p - lo.p) / (2.0 * dT), rel=RTOL)


def _co2_vessel_differences(fl, par, T, p, E, A_CO2, A_O2):
    """Ideal mode's (dT_sc/dt, dp_sc/dt, m_lcd) by central differences of the vessel's inventory
    (the former method: steps 1e-4 T_sc, 1e-4 p_O2 (1e-4 p_sc here, the same order))."""
    def inv(T, p):
        return np.array(co2_vessel.inventory(fl, par, T, p, "ideal", compiled=False))

    dT, dp = 1e-4 * T, 1e-4 * p
    M_T = (inv(T + dT, p) - inv(T - dT, p)) / (2.0 * dT)      # (dM_O2/dT, dM_CO2/dT) at p_sc
    M_p = (inv(T, p + dp) - inv(T, p - dp)) / (2.0 * dp)
    sat_v, sat_l = (fl.saturation_T("CO2", T, ph) for ph in ("vapour", "liquid"))
    p_O2 = p - sat_v.p
    o2 = fl.gas("O2", T, p_O2)
    u_v, u_O2 = sat_v.h - sat_v.p / sat_v.rho, o2.h - p_O2 / o2.rho
    C = par.M_l * sat_l.cp + par.C_wall
    dTdt = (E - sat_l.h * A_CO2 - u_O2 * A_O2) / (C + (u_v - sat_l.h) * M_T[1])
    return dTdt, (A_O2 - M_T[0] * dTdt) / M_p[0], A_CO2 - M_T[1] * dTdt


@pytest.mark.parametrize("T_sc, p_sc", CO2_STATES)
def test_co2_vessel_ideal_rates_match_central_differences(model, T_sc, p_sc):
    fl, par = model.fl, model.p.co2_vessel
    E, A_CO2, A_O2 = 3e3, 0.02, 0.004
    ref = _co2_vessel_differences(fl, par, T_sc, p_sc, E, A_CO2, A_O2)
    for compiled in (True, False):
        gas = co2_vessel.vapour_space(fl, T_sc, p_sc, "ideal", compiled=compiled)
        got = co2_vessel.derivatives(fl, par, T_sc, p_sc, gas, E, A_CO2, A_O2)
        np.testing.assert_allclose(got, ref, rtol=RTOL)


def test_pure_gas_takes_the_limit_of_the_mixture(model):
    """A pure gas (g 0 or 1: the compiled kernel leaves it to the Python) gets the limits of the
    mixture's slopes: the absent species as an ideal gas at zero partial pressure."""
    fl, V = model.fl, model.p.omm.V_b
    p, T = 1.1e5, 305.0
    bal = np.array([1e-3, 300.0, 2e-4])
    a = getattr(fl, "mixture_args", None)
    for g, step in ((1.0, -1e-5), (0.0, 1e-5)):
        if a is not None:
            assert omm_kernel.state_derivatives(*a, p, T, g, V, *bal)[-1] == omm_kernel.ST_PYTHON
        pure = np.array(omm.dry_gas_slopes(fl, T, p, g))
        # the mixture's slopes at g + step and g + 2 step extrapolated (linearly) to g: the
        # error of order step^2 (1e-10 relative); dh/dg, a difference of the species'
        # enthalpies, also by the absent species' departure at P_IDEAL (1 Pa: ~0.01 J/kg)
        s1, s2 = (np.array(omm.dry_gas_slopes(fl, T, p, g + k * step)) for k in (1, 2))
        limit = 2.0 * s1 - s2
        np.testing.assert_allclose(pure[:7], limit[:7], rtol=1e-6, atol=0.0)
        assert abs(pure[7] - limit[7]) <= 0.05
        rates = omm.state_derivatives(fl, p, T, g, V, *bal)
        np.testing.assert_allclose(rates, omm.state_derivatives(fl, p, T, g + step, V, *bal),
                                   rtol=1e-4)
