"""The evaporator coil's two films and wall, the correlations' ranges and the plant's first law."""

import dataclasses
import math

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.plant import evaporator, osh


def _coil(model, geo, T_sc, p_so):
    return evaporator.coil(model.fl, geo, T_sc, p_so, model.fl.T_sat("O2", p_so))


def test_coil_wall_lies_between_the_two_fluids_at_every_sample_point(sample_points):
    for pt in sample_points:
        v = pt.values
        assert v["T_so"] < v["T_wall_coil_in"] < v["T_wall_coil"] < v["T_sc"]
        # the design coil does not frost at these points and its correlations are in range
        assert v["T_wall_coil"] > 216.58  # CO2 triple point 216.59 K
        assert v["n_range"] == 0


def test_coil_films_and_wall_carry_the_same_heat(model, max_point):
    v, geo = max_point.values, model.p.evaporator
    r = _coil(model, geo, v["T_sc"], v["p_so"])
    A_o, A_i = math.pi * geo.D_o * geo.L, math.pi * geo.D_i * geo.L
    R_w = math.log(geo.D_o / geo.D_i) / (2.0 * math.pi * geo.k_wall * geo.L)
    assert r.h_o * A_o * (v["T_sc"] - r.T_wo) == pytest.approx(r.Q, rel=1e-9)
    assert (r.T_wo - r.T_wi) / R_w == pytest.approx(r.Q, rel=1e-9)
    assert r.h_i * A_i * (r.T_wi - v["T_so"]) == pytest.approx(r.Q, rel=1e-9)
    # the boiling coefficient is Cooper's at the heat flux found
    p_r = v["p_so"] / model.fl.p_crit["O2"]
    assert r.h_i == pytest.approx(evaporator.boiling_h(r.Q / A_i, p_r, model.fl.M["O2"] * 1e3), rel=1e-6)


def test_a_thin_metal_coil_frosts_and_boils_beyond_its_critical_flux(model, max_point):
    """A 8/10 mm stainless coil: the boiling O2 holds its wall far below the CO2 triple point."""
    v = max_point.values
    steel = dataclasses.replace(model.p.evaporator, D_i=8e-3, D_o=10e-3, L=0.2, k_wall=13.0)
    r = _coil(model, steel, v["T_sc"], v["p_so"])
    assert r.T_wo < model.T_triple_CO2 - 50.0
    assert r.n_range >= 1  # the heat flux is above O2's critical heat flux: Cooper out of range
    # the design's thick PTFE wall keeps it above the triple point at the same T_sc
    assert _coil(model, model.p.evaporator, v["T_sc"], v["p_so"]).T_wo > model.T_triple_CO2


def test_coil_boiling_range_check_fires_below_its_reduced_pressure(model):
    geo = model.p.evaporator
    assert _coil(model, geo, 228.0, 1.5e5).n_range == 0
    assert _coil(model, geo, 228.0, 4.0e3).n_range == 1  # p_r < 0.001


def test_gnielinski_2013_blend_is_laminar_below_2300_and_continuous():
    Pr = np.full(5, 0.75)
    Re = np.array([500.0, 2299.0, 2300.0, 9999.999, 1.0e4])
    Nu = osh._nu(Re, Pr)
    assert Nu[0] == Nu[1] == Nu[2] == pytest.approx(3.66)
    assert Nu[3] == pytest.approx(Nu[4], rel=1e-6)
    assert osh._nu(np.array([1.0e4]), np.array([0.75]))[0] == pytest.approx(
        osh._nu_turb(np.array([1.0e4]), np.array([0.75]))[0])
    # the interpolation is linear in Re between the two ends
    mid = osh._nu(np.array([6150.0]), np.array([0.75]))[0]
    assert mid == pytest.approx(0.5 * (3.66 + Nu[4]), rel=1e-12)
    # an annulus's laminar value feeds the blend's laminar end
    assert osh._nu(np.array([1000.0]), np.array([0.75]), 5.3)[0] == 5.3


def test_annulus_nusselt_number_tends_to_the_parallel_plate_value():
    # Shah & London: parallel plates, one wall isothermal and the other insulated, Nu = 4.86
    assert osh.nu_annulus(1.0) == pytest.approx(4.86, rel=0.01)
    assert osh.nu_annulus(4.0 / 6.0) == pytest.approx(5.32, abs=0.01)
    assert osh.nu_annulus(0.1) > osh.nu_annulus(0.5) > osh.nu_annulus(0.9)
    with pytest.raises(ValueError):
        osh.nu_annulus(1.5)


def test_osh_range_check_fires_outside_the_correlation():
    assert osh.out_of_range(np.array([1500.0, 2e4]), np.array([0.8, 2.0])) == 0
    assert osh.out_of_range(np.array([1500.0, 2e6, 3e3]), np.array([0.05, 0.8, 2e3])) == 3


@pytest.mark.parametrize("point", ["max_power", "min_power", "average_power"])
def test_whole_plant_first_law_closes(model, design, point):
    """Fuel LHV + LOX in + heat leaks + compressor power = shaft + heats to sea water + stored."""
    d = design[point]
    v = ct.solve_stationary(model, d["n"], d["C_r"]).values
    eta_mech = model.p.compressor.eta_mech
    E_in = (v["m_fuel"] * model.fuel.LHV + v["m_ox"] * v["h_l_so"] + v["Q_ox_s"] + v["Q_cd_s"]
            + v["P_comp"])
    # the compressor's motor and mechanical losses leave as heat
    Q_comp_loss = v["P_comp"] - eta_mech * v["P_shaft_comp"]
    E_out = (v["P_engine"] + v["Q_cool"] + v["Q_wc"] + v["Q_dh"] + v["Q_ic"] + v["Q_pc"] + Q_comp_loss
             + (v["m_lcd"] + v["m_O2l"]) * v["h_lcd"] + v["m_H2O"] * v["h_H2O"])
    assert abs(E_in - E_out) / (v["m_fuel"] * model.fuel.LHV) < 1e-6


def test_shipped_coil_tables_are_coolprop_heos():
    """The coil's stored liquid-CO2 transport and O2 surface tension are CoolProp's HEOS values
    at their nodes (scripts/build_evaporator_transport.py), to the last digits."""
    import importlib.util
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "scripts" / "build_evaporator_transport.py"
    spec = importlib.util.spec_from_file_location("build_evaporator_transport", script)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    fresh = mod.compute()
    T_l, mu_l, k_l = evaporator._co2_liquid_table()
    T_s, sigma = evaporator._o2_sigma_table()
    for stored, key in ((T_l, "T_l"), (mu_l, "mu_l"), (k_l, "k_l"), (T_s, "T_sigma"), (sigma, "sigma_O2")):
        np.testing.assert_allclose(stored, fresh[key], rtol=1e-12, atol=0.0, err_msg=key)
