"""The OSH's wet wall: condensation starts where the wall, not the bulk gas, is below the dew point."""

import dataclasses
import math

import numpy as np
import pytest

from cryothermal.plant import osh, osh_wall
from cryothermal.properties import fluids as F
from cryothermal.properties import mixtures as mx


def _inputs(model, point):
    v = point.values
    return (v["m_de"], v["g_deox"], v["T_1"], v["p_1"], v["m_ox"], v["p_so"], v["T_so"], v["h_v_so"],
            model.T_triple_CO2)


def _solve(model, point, **geo):
    return osh.solve_osh(model.fl, dataclasses.replace(model.p.osh, **geo), *_inputs(model, point))


@pytest.fixture(scope="module")
def max_osh(model, max_point):
    return _solve(model, max_point)


def test_each_section_the_two_streams_and_the_wall_carry_the_same_heat(model, max_point, max_osh):
    m_h, g_ox, T_1, p_1, m_c, p_so, _, h_c_in, _ = _inputs(model, max_point)
    r, geo = max_osh, model.p.osh
    H = mx.condensing_streams(model.fl, r.T_hot, p_1, g_ox, r.T_dew).h
    h_c = np.concatenate([[h_c_in], F.gas_array(model.fl, "O2", r.T_cold[1:], p_so)[0]])
    released, absorbed = m_h * np.diff(H), m_c * np.diff(h_c)
    np.testing.assert_allclose(absorbed, released, rtol=1e-5)
    assert m_h * (H[-1] - H[0]) == pytest.approx(r.Q, rel=1e-12)
    assert m_c * (h_c[-1] - h_c[0]) == pytest.approx(r.Q, rel=1e-9)
    # the heat crossing the wall, integral dQ / q with the wall model's flux, needs the OSH's area
    flux = r.h_hot * (r.T_hot - r.T_wall)
    area = np.sum(0.5 * (1.0 / flux[1:] + 1.0 / flux[:-1]) * np.diff(m_h * (H - H[0])))
    assert area == pytest.approx(geo.n_tubes * math.pi * geo.D_i * geo.L, rel=1e-4)


def test_wall_lies_between_the_two_streams_at_every_node(model, max_osh, min_point):
    for r in (max_osh, _solve(model, min_point)):
        assert np.all((r.T_cold < r.T_wall) & (r.T_wall < r.T_hot))
        assert r.T_wall_min == r.T_wall.min()


def test_wall_minimum_converges_under_grid_refinement(model, max_point):
    T_w = {n: _solve(model, max_point, n_sections=n).T_wall_min for n in (12, 24, 48, 96)}
    assert abs(T_w[48] - T_w[96]) < 0.2
    assert abs(T_w[12] - T_w[96]) < 0.2


def test_condensation_starts_upstream_of_the_dew_point_and_the_dew_node_is_wet(max_osh):
    r = max_osh
    wet = r.T_wall < r.T_dew        # below the local dew point (saturated bulk: T_wall < T_hot)
    assert wet[0] and not wet[-1]
    # the wall is wet before the bulk gas reaches its dew point, and the dew node is wet
    assert np.any(wet & (r.T_hot > r.T_dew))
    j_dew = int(np.argmin(np.abs(r.T_hot - r.T_dew)))
    assert r.T_hot[j_dew] == pytest.approx(r.T_dew, abs=1e-9) and wet[j_dew]
    # condensing nodes have a higher coefficient than any dry one, and no wall minimum sits at the
    # dew node: the wall warms monotonically from the cold end
    assert r.h_hot[wet].min() > r.h_hot[~wet].max()
    assert r.h_hot[j_dew] > 10.0 * r.h_hot[-1]
    assert np.all(np.diff(r.T_wall) > 0.0)


def test_node_coefficient_is_continuous_across_the_wet_dry_switch(model, max_point, max_osh):
    """Sweep the O2 temperature at a node above the dew point across the onset of condensation."""
    _, g_ox, _, p_1, *_ = _inputs(model, max_point)
    fl, geo, r = model.fl, model.p.osh, max_osh
    T_sat, ln_p, h_fg = osh._saturation_grid(fl, model.T_triple_CO2, r.T_dew)
    p_dry = (1.0 - mx.mass_to_mole_ox(fl, g_ox)) * p_1
    T_h, h_g, R_wc = r.T_dew + 10.0, 20.0, 0.05
    g_m = 3.66 * osh_wall.c_diffusivity(T_h, fl.M["CO2"], fl.M["O2"]) / geo.D_i
    T_c = np.linspace(T_h - 30.0, T_h - 10.0, 4001)
    res = np.array([osh_wall.wall_node(T_h, t, h_g, g_m, p_1, p_dry, 1000.0, R_wc, geo.h_film,
                                       fl.M["CO2"], T_sat, ln_p, h_fg) for t in T_c])
    q, T_w, q_lat = res.T
    wet = q_lat > 1e-9 * q      # (the two saturation tables' rounding can leave a vanishing flux)
    assert wet[0] and not wet[-1]                                # the switch is inside the sweep
    assert np.all(np.diff(wet.astype(int)) <= 0)
    h_eff = q / (T_h - T_w)
    assert np.abs(np.diff(h_eff)).max() < 2e-3 * h_g             # no jump at the switch
    assert np.abs(np.diff(T_w)).max() < 2.0 * (T_c[1] - T_c[0])


def _exchanger(model, point):
    """The reference's exchanger and fine hot grid at a design point (osh._Exchanger)."""
    m_h, g_ox, T_1, p_1, m_c, p_so, T_so, h_c_in, T_floor = _inputs(model, point)
    fl, geo = model.fl, model.p.osh
    T_dew = mx.dew_point_CO2(fl, p_1, g_ox)
    ex = osh._Exchanger(geo, m_h, m_c, h_c_in, p_1, T_dew, (1.0 - mx.mass_to_mole_ox(fl, g_ox)) * p_1,
                        fl.M["CO2"], osh.cold_side(fl, geo, m_c, p_so, T_so, T_1, h_c_in),
                        osh._saturation_grid(fl, T_floor, T_dew))
    r = osh.solve_osh(fl, geo, *_inputs(model, point))
    grid = osh.hot_grid(fl, geo, m_h, g_ox, p_1, T_1, T_dew, r.T_cs - 0.4, geo.n_sections)
    return ex, grid, r


def test_interp1_is_numpy_interp():
    rng = np.random.default_rng(3)
    xp = np.sort(rng.uniform(90.0, 300.0, 25))
    fp = rng.uniform(-1e5, 1e5, 25)
    x = np.concatenate([rng.uniform(80.0, 310.0, 200), xp, [xp[0], xp[-1], 80.0, 310.0]])
    got = np.array([osh_wall.interp1(v, xp, fp) for v in x])
    assert np.array_equal(got, np.interp(x, xp, fp))


def test_hermite_from_any_start_is_the_same_root(model, max_point):
    ex, _, r = _exchanger(model, max_point)
    Tc, hc, cp_c, _, _ = ex.cold
    h = np.linspace(hc[0], hc[-1], 101)
    ref = np.array([osh_wall.hermite_T(v, hc, Tc, cp_c) for v in h])
    for shift in (0.0, 1e-6, 0.3, -2.0, math.nan):
        got = np.array([osh_wall.hermite_T_from(v, hc, Tc, cp_c, t + shift) for v, t in zip(h, ref)])
        np.testing.assert_allclose(got, ref, rtol=1e-13, atol=0.0)


def test_wall_node_from_any_start_is_the_same_root(model, max_point, max_osh):
    ex, grid, r = _exchanger(model, max_point)
    geo, fl = model.p.osh, model.fl
    T_sat, ln_p, h_fg = ex.sat
    R_wall = geo.D_i * math.log(geo.D_o / geo.D_i) / (2.0 * geo.k_wall)
    h_film = geo.htc_mult * geo.h_film
    Th, _, h_gas, g_m, cp_g, _ = grid
    n_wet = 0
    for j, T_h in enumerate(Th):
        p_b = min(ex.p_dry, math.exp(osh_wall.ln_psat(T_h, T_sat, ln_p)[0]))
        for T_c in (T_h - 40.0, T_h - 15.0, T_h - 3.0):
            args = (T_h, T_c, h_gas[j], g_m[j], ex.p_1, p_b, cp_g[j], R_wall + 2e-3, h_film,
                    fl.M["CO2"], T_sat, ln_p, h_fg)
            q, T_w, q_lat = osh_wall.wall_node(*args)
            T_i = osh_wall.wall_node_from(*args, math.nan)[3]
            n_wet += q_lat > 0.0
            for guess in (T_i, T_i + 1e-7, T_i - 0.5, T_w + 1e-3, T_h - 1e-3, math.nan):
                q2, T_w2, q_lat2, _, _ = osh_wall.wall_node_from(*args, guess)
                assert T_w2 == pytest.approx(T_w, abs=1e-10)
                assert q2 == pytest.approx(q, rel=1e-11)
                assert q_lat2 == pytest.approx(q_lat, rel=1e-9, abs=1e-9 * q)
    assert n_wet > 10


def test_profile_from_a_root_search_gives_the_fresh_profile(model, max_point):
    """One work array carried over a sequence of trial outlets (as in a root search): the same
    profiles and area as each computed afresh."""
    ex, grid, r = _exchanger(model, max_point)
    geo = model.p.osh
    Th, H, h_gas, g_m, cp_g, _ = grid
    Tc, hc, cp_c, h_cold, _ = ex.cold
    args = (Th, H, ex.T_dew, h_gas, g_m, cp_g, hc, Tc, cp_c, h_cold, ex.m_h, ex.m_c, ex.h_c_in,
            geo.D_i * math.log(geo.D_o / geo.D_i) / (2.0 * geo.k_wall), geo.D_i / geo.D_o, ex.p_1,
            ex.p_dry, geo.htc_mult * geo.h_film, ex.M_v, *ex.sat)
    work = osh_wall.work_array(len(Th))
    trials = [Th[0] + 0.1, Th[-1] - 5.0, r.T_cs + 0.2, r.T_cs - 0.01, r.T_cs + 1e-4, r.T_cs + 1e-7,
              r.T_cs, r.T_cs, Th[3] + 1e-9]
    for T_out in trials:
        fresh = osh_wall.profile(T_out, math.nan, *args)
        warm = osh_wall.profile_from(T_out, math.nan, *args, work)
        assert warm[4] == pytest.approx(fresh[4], rel=1e-12)
        for a, b in zip(warm[:4], fresh[:4]):
            np.testing.assert_allclose(a, b, rtol=1e-11, atol=0.0)
        np.testing.assert_array_equal(warm[5], fresh[5])
