"""Missions: loader, inventories against the flows, energy delivered, LOX exhausted, vessel walls,
specific energy by hand."""

import math

import pytest

from cryothermal.errors import InputError
from cryothermal.missions import load_mission, mission_from_dict
from cryothermal.missions import sizing as sz
from cryothermal.missions.sizing import FITTINGS
from cryothermal.missions.system import Needs, size_system


def _mission(M_lox0=50.0, legs=None, **extra):
    d = {"mission": {"name": "test", "ramp": 30.0},
         "legs": legs or [{"duration": 1200.0, "P_useful": 5000.0, "depth": 100.0, "T_e": 288.15}],
         "operating_line": {"rule": "table", "speeds": [[1000.0, 1800.0], [12000.0, 1800.0]]},
         "inventories": {"M_lox0": M_lox0, "M_fuel0": 20.0, "M_co2_0": 5.0},
         "solver": {"max_step": 600.0, "output_interval": 60.0}}
    d.update(extra)
    return mission_from_dict(d, "test.toml")


@pytest.fixture(scope="module")
def one_leg():
    from cryothermal.missions.run import run_mission
    return run_mission(_mission())


def test_shipped_missions_load():
    for name in ("design", "short"):
        m = load_mission(name)
        assert m.duration > 0 and m.E_useful > 0
    d = load_mission("design")
    # the design mission's reconciliation: 600 kWh in 80 h, a 7.5 kW average
    assert d.E_useful == pytest.approx(2.16e9, rel=2e-3)
    assert d.E_useful / d.duration == pytest.approx(7500.0, rel=2e-3)


@pytest.mark.parametrize("change, words", [
    ({"inventories": {"M_lox0": -1.0, "M_fuel0": 1.0, "M_co2_0": 0.0}}, "M_lox0 = -1 kg is out of range"),
    ({"vessels": {"material": "wood"}}, "material = 'wood' is not allowed"),
    ({"vessels": {"depth_rating": 50.0}}, "depth_rating = 50 m is less than the deepest leg"),
    ({"mision": {}}, "unknown section [mision] (did you mean 'mission'?)"),
])
def test_bad_mission_entries(change, words):
    with pytest.raises(InputError) as exc:
        _mission(**change)
    assert words in str(exc.value) and "test.toml" in str(exc.value)


def test_leg_needs_power_or_speed():
    with pytest.raises(InputError, match="give either P_useful"):
        _mission(legs=[{"duration": 10.0, "depth": 0.0, "T_e": 288.15}])
    m = _mission(legs=[{"duration": 10.0, "speed": 2.0, "depth": 0.0, "T_e": 288.15}],
                 propulsion={"P_hotel": 400.0, "k": 300.0})
    assert m.legs[0].P_useful == pytest.approx(400.0 + 300.0 * 8.0)


def test_inventories_balance_the_flows(one_leg):
    bal = one_leg.sims[0].balances
    worst = max(abs(v["relative"]) for k, v in bal.items() if "defect" not in k)
    assert worst < 1e-6
    f = one_leg.final
    assert f["M_lox_left"] + f["M_ox_evap"] == pytest.approx(50.0, rel=1e-12)
    # the stored CO2 is the heel plus what the fuel formed less what the gas volumes took up
    assert f["M_co2_stored"] - 5.0 == pytest.approx(one_leg.data["M_lcd"].iloc[-1], rel=1e-12)
    # the heat leak's share of the LOX evaporated: Q_ox_s / h_fg over the run
    st = one_leg.points[0]["stationary"]
    assert f["M_lox_leak"] == pytest.approx(st["Q_ox_s"] / st["h_fg_so"] * 1200.0, rel=1e-3)
    assert 0.0 < f["M_lox_leak"] < f["M_ox_evap"]


def test_useful_energy_equals_the_profile(one_leg):
    f = one_leg.final
    assert one_leg.status == "completed"
    # a single leg starts in its stationary state: only the integrator's error is left
    assert abs(f["E_useful"] - one_leg.mission.E_useful) / one_leg.mission.E_useful < 1e-5


def test_lox_exhausted_when_the_inventory_predicts(one_leg):
    from cryothermal.missions.run import run_mission
    rate = one_leg.points[0]["stationary"]["m_ox_evap"]
    M = 0.5 * rate * 1200.0
    res = run_mission(_mission(M_lox0=M))
    assert res.status == "ended early" and "LOX is exhausted" in res.reason
    assert res.t_end == pytest.approx(M / rate, rel=1e-6)


# ---- vessel walls: the cited formulas worked by hand ----------------------------------------
def test_ug27_worked_examples():
    # UG-27(c)(1): P = 1 MPa, R = 0.5 m, S = 138 MPa, E = 0.85:
    # t = 1e6 * 0.5 / (138e6 * 0.85 - 0.6e6) = 0.5e6 / 116.7e6 = 4.2845 mm
    assert sz.t_cylinder_internal(1e6, 0.5, 138e6, 0.85) == pytest.approx(4.2845e-3, rel=1e-2)
    # UG-27(d): t = 0.5e6 / (2 * 117.3e6 - 0.2e6) = 0.5e6 / 234.4e6 = 2.1331 mm
    assert sz.t_sphere_internal(1e6, 0.5, 138e6, 0.85) == pytest.approx(2.1331e-3, rel=1e-2)


def test_buckling_worked_examples():
    # Timoshenko and Gere: for nu = 0.3 the classical sphere pressure is 1.21 E (t/R)^2
    E, t, R = 200e9, 0.01, 1.0
    assert sz.p_sphere_buckling(E, 0.3, t, R, kd=1.0) == pytest.approx(1.21 * E * (t / R) ** 2, rel=1e-2)
    # Windenburg-Trilling, t/D = 0.01, L/D = 2, steel: 2.42 * 200e9 * 1e-5 / (0.91^0.75 (2 - 0.045))
    # = 4.84e6 / (0.93171 * 1.955) = 2.6572 MPa (above Bresse's long-tube 0.4396 MPa)
    assert sz.p_cylinder_buckling(E, 0.3, 0.01, 1.0, 2.0, kd=1.0) == pytest.approx(2.6572e6, rel=1e-2)


def test_external_wall_meets_the_collapse_margin():
    mat = sz.MATERIALS["Ti-6Al-4V"]
    p = sz.pressure_at(6000.0)
    t = sz.t_sphere_external(p, 0.5, mat)
    collapse = min(sz.p_sphere_buckling(mat.E, mat.nu, t, 0.5), 2 * mat.sigma_y * t / 0.5)
    assert collapse == pytest.approx(sz.SF_COLLAPSE * p, rel=1e-3)


def test_specific_energy_by_hand():
    """Atmosphere rating, vessels at the least wall: masses and specific energy by hand."""
    needs = Needs(E_useful=3.6e9, M_fuel0=100.0, M_lox0=300.0, M_co2=200.0, M_H2O=100.0,
                  rho_fuel=750.0, rho_lox=1140.0, rho_co2=1150.0, p_so_max=1.2e5, p_sc_max=12e5,
                  V_g=0.05, P_rated=10e3, P_comp_max=1e3)
    s = size_system(needs, "Ti-6Al-4V", None)
    eq = 5.0 * 10 + 1.5 * 10 + 20.0 * 1 + 40.0 + 1.0 * 10       # EQUIPMENT by hand: 135 kg
    shells = 0.0
    for v in s["vessels"]:
        if v.governs == "minimum":
            # thin wall: area of a cylinder L = 2R between two hemispheres is 8 pi R^2
            hand = 8 * math.pi * v.R ** 2 * sz.T_MIN * 4430.0 * (1 + FITTINGS)
            assert v.mass == pytest.approx(hand, rel=1e-2)
        shells += v.mass
    M = 100.0 + 300.0 + eq + shells
    assert s["M_system"] == pytest.approx(M, rel=1e-9)
    assert s["e_system"] == pytest.approx(1000e3 / M, rel=1e-9)
    assert s["e_reactants"] == pytest.approx(1000e3 / 400.0, rel=1e-12)


def test_cli_lists_and_refuses(run, tmp_path):
    r = run("mission", "--list")
    assert r.returncode == 0 and "design" in r.stdout and "short" in r.stdout
    bad = tmp_path / "bad.toml"
    bad.write_text("[mission]\nname = 'x'\n[[legs]]\nduration = 10.0\nP_useful = 1e3\ndepth = -5.0\n"
                   "T_e = 288.15\n[inventories]\nM_lox0 = 1.0\nM_fuel0 = 1.0\nM_co2_0 = 0.0\n")
    r = run("mission", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "depth = -5 m is out of range" in r.stderr
    assert not (tmp_path / "o").exists()


def test_ug27_refuses_thick_shells():
    with pytest.raises(InputError, match="beyond UG-27"):
        sz.t_cylinder_internal(0.4 * 138e6, 0.5, 138e6)


def test_stopped_plant_boils_off_its_lox(one_leg):
    """A leg of zero power: the plant stops, the LOX boils off at the heat leak's rate and is vented;
    the run after it starts again with the LOX left."""
    from cryothermal.missions.run import boil_off_rate, run_mission
    run_leg = {"duration": 600.0, "P_useful": 5000.0, "depth": 100.0, "T_e": 288.15}
    stop = {"duration": 86400.0, "P_useful": 0.0, "depth": 100.0, "T_e": 288.15}
    res = run_mission(_mission(legs=[run_leg, stop, run_leg]))
    assert res.status == "completed" and len(res.sims) == 2
    f = res.final
    rate = boil_off_rate(res.params, 288.15)
    assert f["M_lox_vented"] == pytest.approx(rate * 86400.0, rel=1e-12)
    assert f["M_lox_left"] == pytest.approx(50.0 - f["M_ox_evap"] - f["M_lox_vented"], rel=1e-12)
    # the heat leak with the plant stopped is the one it has running (the same insulation, T_so)
    st = one_leg.points[0]["stationary"]
    assert rate == pytest.approx(st["Q_ox_s"] / st["h_fg_so"], rel=1e-3)
    assert res.t_end == pytest.approx(600.0 + 86400.0 + 600.0)
    # both runs' useful energy, none while stopped
    assert f["E_useful"] == pytest.approx(res.mission.E_useful, rel=1e-5)


def test_mission_command_writes_its_report(run, tmp_path):
    """The shipped short mission through the command line: its report with every figure embedded."""
    out = tmp_path / "m"
    r = run("mission", "short", "--out", str(out))
    assert r.returncode == 0, r.stderr
    page = (out / "report.html").read_text()
    assert page.count("data:image/png;base64,") >= 4
    assert "R12" in page
