"""cryothermal design: the optimiser on a known optimum, resume, an infeasible request,
the constraints' signs and names, the parameter file written, bad input.

The problems are small (one leg, one or two free variables, serial) so that the file runs
in well under a minute with warm kernels.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cryothermal.cli import main
from cryothermal.design import CONSTRAINTS, InfeasibleDesign, Limits, design_space
from cryothermal.design.cache import vector_key
from cryothermal.design.constraints import T_TRIPLE_CO2, describe, margins
from cryothermal.design.evaluate import evaluate, params_for
from cryothermal.design.optimise import baseline_values, make_problem, solve
from cryothermal.design.verify import write_params
from cryothermal.errors import InputError
from cryothermal.missions import mission_from_dict
from cryothermal.parameters import load_parameters

#: one leg of 10 h at 7.5 kW (the design mission's average power) at 2000 m
ONE_LEG = {"mission": {"name": "one leg"},
           "legs": [{"name": "transit", "duration": 36000.0, "P_useful": 7500.0, "depth": 2000.0,
                     "T_e": 275.15}],
           "inventories": {"M_lox0": 90.0, "M_fuel0": 26.0, "M_co2_0": 5.0},
           "vessels": {"depth_rating": 2000.0, "material": "Ti-6Al-4V"}}


def _fixed_all_but(*free: str) -> dict:
    """Every variable at the design case's value (margins 6 %, a 25 bar CO2 vessel) except `free`."""
    from cryothermal.design.variables import by_name
    v = {k: x.default for k, x in by_name().items()}
    v.update({"margins.lox": 0.06, "margins.fuel": 0.06, "margins.co2_ullage": 0.02,
              "vessels.p_sc_rating": 25e5})
    return {k: x for k, x in v.items() if k not in free}


@pytest.fixture(scope="module")
def mission():
    return mission_from_dict(ONE_LEG, "one-leg")


def _problem(mission, *free, **kw):
    return make_problem(mission, 2000.0, fixed=_fixed_all_but(*free), loops=False, **kw)


def test_known_optimum_found(mission):
    """One free variable (f): DE finds the least mass a fine scan finds."""
    pb = _problem(mission, "case.f")
    scan = np.linspace(1.10, 1.60, 26)
    masses = []
    for f in scan:
        ev = evaluate(pb, pb.space.values([f]))
        masses.append(ev["M_system"] if ev["feasible"] else math.inf)
    k = int(np.argmin(masses))
    r = solve(pb, executor="serial", progress="never", maxiter=8)
    assert r["best"]["feasible"]
    assert r["best"]["M_system"] <= masses[k] * (1.0 + 1e-4)
    assert abs(r["x"][0] - scan[k]) <= 0.04  # the scan's step is 0.02


def test_resume_recomputes_nothing_finished(mission, tmp_path):
    pb = _problem(mission, "case.f", "margins.lox")
    first = solve(pb, out_dir=tmp_path, executor="serial", progress="never", maxiter=3)
    n = first["computed"]
    assert n > 10
    path = tmp_path / "checkpoint.jsonl"
    lines = path.read_text().splitlines()
    kept = len(lines[1:n // 2 + 1])
    # a run killed half-way, the last line torn while it was written
    path.write_text("\n".join(lines[:n // 2 + 1]) + "\n" + lines[n // 2 + 1][:25])
    again = solve(pb, out_dir=tmp_path, resume=True, executor="serial", progress="never", maxiter=3)
    assert again["loaded"] == kept
    assert again["computed"] == n - kept
    assert again["best"]["M_system"] == first["best"]["M_system"]
    done = solve(pb, out_dir=tmp_path, resume=True, executor="serial", progress="never", maxiter=3)
    assert done["computed"] == 0 and done["loaded"] == n


def test_resume_refuses_another_problem(mission, tmp_path):
    solve(_problem(mission, "case.f"), out_dir=tmp_path, executor="serial", progress="never", maxiter=1)
    with pytest.raises(InputError, match="another design problem"):
        solve(_problem(mission, "osh.L"), out_dir=tmp_path, resume=True, executor="serial", progress="never",
              maxiter=1)


def test_infeasible_names_the_binding_constraint(mission):
    """Too little LOX: margins held at 0 against the 5 % reserve."""
    from cryothermal.design import optimise
    fixed = _fixed_all_but("case.f")
    fixed["margins.lox"] = 0.0
    binding = r"no design flies .* lox_reserve violated by [0-9.]+ kg"
    with pytest.raises(InfeasibleDesign, match=binding) as exc:
        optimise(mission, 2000.0, fixed=fixed, executor="serial", progress="never", verify_design=False,
                 with_sensitivity=False, loops=False, maxiter=2)
    assert "fuel_reserve" not in str(exc.value)


def test_constraint_signs_and_names():
    legs = [{"T_sc": T_TRIPLE_CO2 + 1.0, "T_wall_min_osh": 230.0, "T_wall_coil": 225.0, "p_sc": 20e5,
             "n_c": 2000.0, "V_c": 30.0, "I_c": 60.0, "m_H2O_liquid": -2e-5}]
    ev = {"legs": legs, "p_sc_design": 21e5, "M_lox0": 100.0, "M_lox_used": 90.0, "M_fuel0": 30.0,
          "M_fuel_used": 25.0, "V_co2": 0.5, "V_co2_needed": 0.45, "n_c_max": 4000.0, "V_max": 48.0,
          "loops": {"gm_db": 10.0, "pm_deg": 20.0}}
    m = margins(ev, Limits())
    assert [c.name for c in CONSTRAINTS] == list(m)
    assert m["T_sc_frost"] == pytest.approx(-1.0)           # 1 K above the triple point, 2 K asked
    assert m["p_sc_rating"] == pytest.approx(21e5 - 22e5)   # 1.1 x 20 bar = 22 bar > 21 bar
    assert m["lox_reserve"] == pytest.approx(100.0 - 94.5)
    assert m["I_c_max"] == pytest.approx(-10.0)
    assert m["phase_margin"] == pytest.approx(-10.0)
    assert m["gain_margin"] == pytest.approx(4.0)
    assert m["separator_drains"] == pytest.approx(-2e-5)  # the saturated gas would carry it all
    text = describe(m)
    assert "T_sc_frost violated by 1 K" in text and "p_sc_rating violated by 1 bar" in text
    assert "I_c_max violated by 10 A" in text and "lox_reserve" not in text


def test_design_case_margins_and_params_file(mission, tmp_path):
    pb = make_problem(mission, 2000.0, loops=False)
    ev = evaluate(pb, baseline_values(pb))
    assert set(ev["margins"]) <= {c.name for c in CONSTRAINTS}
    assert ev["margins"]["T_sc_frost"] > 0.0 and ev["margins"]["n_c_max"] > 0.0
    # the design case drains liquid water at each leg (at 20 degC and about 1 bar)
    assert ev["margins"]["separator_drains"] > 0.0
    # the design case is the parameter set: its parameter file is the design case's values
    path = write_params(pb, ev, tmp_path / "design.toml")
    back = load_parameters(path)
    assert back == params_for(pb, ev["values"])
    assert len(back.diff(load_parameters(None))) <= 2  # the two UA_leak from the insulation model


def test_design_space_inputs():
    with pytest.raises(InputError, match=r"unknown design variable 'osh.Length'.*did you mean 'osh.L'"):
        design_space({"osh.Length": 0.7})
    with pytest.raises(InputError, match=r"osh.L = 3 m is out of range; allowed \[0.4, 1.5\] m"):
        design_space({"osh.L": 3.0})
    with pytest.raises(InputError, match="is not allowed; allowed: Ti-6Al-4V"):
        design_space({"vessels.material": "wood"})
    sp = design_space({"osh.n_tubes": 80}, {"osh.L": [0.5, 0.9]})
    assert "osh.n_tubes" not in sp.names and sp.bounds()[sp.names.index("osh.L")] == (0.5, 0.9)
    assert vector_key([1.0, 2.5]) == vector_key(np.array([1.0, 2.5]))


def test_design_file(tmp_path):
    from cryothermal.design import load_design
    p = tmp_path / "d.toml"
    p.write_text('[design]\nobjective = "mass"\n[design.fixed]\n"osh.n_tubes" = 80\n'
                 '[design.bounds]\n"case.f" = [1.2, 1.4]\n')
    d = load_design(p)
    assert d["fixed"] == {"osh.n_tubes": 80} and d["bounds"] == {"case.f": [1.2, 1.4]}
    p.write_text('[design]\n[design.fixed]\n"case.f" = 0.5\n')
    with pytest.raises(InputError, match=r"d.toml: \[design\]: case.f = 0.5 - is out of range"):
        load_design(p)


@pytest.mark.parametrize("argv, words", [
    (["--depth", "-5"], ["--depth = -5 m", "allowed 0"]),
    (["--depth", "3000"], ["--depth = 3000 m", "[6000, 11000] m"]),
    (["--depth", "deep"], ["--depth = 'deep' is not a number"]),
    (["--depth", "0", "--objective", "cost"], ["--objective = 'cost'", "allowed: mass, volume"]),
    (["--depth", "0", "--pareto", "speed"], ["--pareto = 'speed'", "allowed: depth, energy"]),
])
def test_cli_bad_input(argv, words, capsys, tmp_path):
    rc = main(["design", "design", "--out", str(tmp_path / "o"), *argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err


def test_cli_options_follow_the_conventions():
    from cryothermal.cli import build_parser
    ap = build_parser()
    assert ap.parse_args(["design", "design", "--depth", "0", "--no-progress"]).progress == "never"
    assert ap.parse_args(["design", "design", "--depth", "0"]).progress == "auto"
    args = ap.parse_args(["design", "design", "--depth", "0", "--pareto", "depth", "--resume"])
    assert args.pareto == "depth" and args.resume and args.objective == "mass" and not args.json
    out = next(a for a in ap._subparsers._group_actions[0].choices["design"]._actions if a.dest == "out")
    assert out.metavar == "DIR"


def test_summary_json_is_plain(mission, tmp_path):
    from cryothermal.design import optimise
    from cryothermal.design.report import write_design
    res = optimise(mission, 2000.0, fixed=_fixed_all_but("case.f"), executor="serial", progress="never",
                   verify_design=False, with_sensitivity=True, loops=False, maxiter=2, out_dir=tmp_path)
    files = write_design(res, tmp_path)
    assert (tmp_path / "report.html").is_file() and (tmp_path / "design_params.toml").is_file()
    data = json.loads((tmp_path / "summary.json").read_text())
    assert data["best"]["M_system"] == pytest.approx(res.best["M_system"])
    assert res.best["M_system"] <= res.baseline["M_system"] * 1.2
    assert len(res.sensitivity) == 2 and len(files) > 8
    assert "lighter by" in res.summary() or "HEAVIER by" in res.summary()


@pytest.mark.parametrize("kind, levels", [("energy", (0.5, 1.0)), ("depth", (0.0, 2000.0))])
def test_pareto_sweep_is_monotone(mission, kind, levels):
    from cryothermal.design.optimise import pareto
    pb = _problem(mission, "case.f")
    rows = pareto(pb, kind, executor="serial", progress="never", levels=levels, maxiter=1)
    assert [r["feasible"] for r in rows] == [True, True]
    assert rows[0]["M_system"] < rows[1]["M_system"]
    if kind == "energy":
        assert rows[1]["E_useful"] == pytest.approx(2.0 * rows[0]["E_useful"])
    with pytest.raises(InputError, match="--pareto = 'cost' is not allowed"):
        pareto(pb, "cost")
