"""The paper's claims (SPEC section 5) at the design case's max- and min-power points."""

import pytest

import cryothermal as ct
from cryothermal.plant import engine


@pytest.mark.parametrize("which", ["max_point", "min_point"])
def test_R1_R2_condensation_and_pressure(which, request, model):
    r = request.getfixturevalue(which)
    assert r["T_sc"] - 273.15 == pytest.approx(-45.0, abs=5.0)
    assert r["T_sc"] > model.T_triple_CO2
    assert 13e5 <= r["p_sc"] <= 32e5


def test_R3_clf(max_point, min_point):
    assert max_point["CLF"] < 0.08
    # lowest loads: at most about 13 %, with a compressor power under 0.4 kW
    assert min_point["P_comp"] < 400.0
    assert min_point["CLF"] <= 0.13


@pytest.mark.parametrize("which", ["max_point", "min_point"])
def test_R8_heat_leak_ratio(which, request):
    r = request.getfixturevalue(which)
    assert 3.2 <= r["Q_ox_s"] / r["Q_cd_s"] <= 3.7


def test_R8_lox_leak_constant_co2_leak_varies(max_point, min_point):
    assert max_point["Q_ox_s"] == pytest.approx(min_point["Q_ox_s"], rel=1e-12)
    assert max_point["Q_cd_s"] != pytest.approx(min_point["Q_cd_s"], rel=1e-3)


def test_R10_exhaust_and_separator_temperatures(max_point, min_point):
    assert max_point["T_ex"] - 273.15 == pytest.approx(450.0, abs=30.0)
    for r in (max_point, min_point):
        assert r["T_ws"] - 273.15 == pytest.approx(20.0, abs=1.0)


def test_R6_oxygen_rises_with_torque(model):
    n = 2400.0
    cmax = engine.C_max(model.p.engine_map, n)
    m_ox = [ct.solve_stationary(model, n, x * cmax)["m_ox"] for x in (0.3, 0.6, 0.95)]
    assert m_ox[0] < m_ox[1] < m_ox[2]


def test_p_sc_falls_when_f_rises(model, design):
    d = design["max_power"]
    p = [ct.solve_stationary(model, d["n"], d["C_r"], f)["p_sc"] for f in (1.1, 1.3)]
    assert p[1] < p[0]


def test_set_points_held(max_point, params):
    sp = params.setpoints
    assert max_point["g_sox"] == pytest.approx(sp.g_sox, rel=1e-12)
    assert max_point["p_so"] == pytest.approx(sp.p_so, rel=1e-12)
    assert max_point["n"] == pytest.approx(max_point["n_set"], rel=1e-12)
    # the P loop on p_c keeps an offset, small with the design gain
    assert max_point["p_c"] == pytest.approx(sp.p_c, abs=0.05e5)
