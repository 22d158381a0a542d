"""The notebook API: parameter sets saved and compared, reprs, units at the edges, plot helpers,
and ``cryothermal params``."""

from __future__ import annotations

import re
import shutil

import numpy as np
import pandas as pd
import pint
import pytest
from matplotlib.figure import Figure

import cryothermal as ct
from cryothermal.errors import InputError
from cryothermal.parameters import load_parameters, parameter_set, parameter_sets
from cryothermal.studies.defaults import DEFAULT_VARIANT

Q = pint.Quantity
UNIT_AT_END = re.compile(r"\[[^\]]+\]$")


# ------------------------------------------------------------------------------ parameters
@pytest.mark.parametrize("name", list(parameter_sets()["name"]))
def test_to_toml_round_trips_every_shipped_set(tmp_path, name):
    p = parameter_set(name)
    path = p.to_toml(tmp_path / f"{name}.toml")
    q = load_parameters(path)
    assert q == p and len(q.diff(p)) == 0
    # saved again from the saved file: the same text (nothing drifts from one save to the next)
    q.to_toml(tmp_path / "again.toml")
    def body(f):
        lines = f.read_text().splitlines()
        return lines[lines.index("[case]"):]

    assert body(path) == body(tmp_path / "again.toml")


def test_to_toml_round_trips_a_replaced_set_with_units_and_optional_keys(tmp_path, params):
    r = params.replace(setpoints={"p_c": "2 bar"}, osh={"L": 0.8, "n_tubes": 96},
                       environment={"T_amb": "20 degC"}, co2_vessel={"co2_vle": "ideal"})
    assert r != params
    path = r.to_toml(tmp_path / "mine.toml")
    q = load_parameters(path)
    assert q == r
    assert q.setpoints.p_c == 2e5 and q.environment.T_amb == pytest.approx(293.15, abs=1e-12)
    assert isinstance(q.osh.n_tubes, int) and q.co2_vessel.co2_vle == "ideal"
    text = path.read_text()
    # the change is marked, with the value it replaced; an unchanged value keeps its source
    assert re.search(r"^p_c = 2e5 .*CHANGED from 1\.05e5", text, re.M)
    assert re.search(r"^eta_gen = 0\.92 .*generator", text, re.M)
    assert "paper Table 1" in text
    # the maps are the package's own: named by file name, so the file loads from any folder
    other = tmp_path / "elsewhere"
    other.mkdir()
    shutil.copy(path, other / "mine.toml")
    assert load_parameters(other / "mine.toml") == r


def test_to_toml_copies_maps_and_refuses_a_wrong_name(tmp_path, params):
    path = params.to_toml(tmp_path / "a" / "set.toml", copy_maps=True)
    for name in ("engine_map.toml", "compressor_map.toml"):
        assert (tmp_path / "a" / name).is_file()
    moved = shutil.copytree(tmp_path / "a", tmp_path / "b")
    assert load_parameters(moved / "set.toml") == params
    with pytest.raises(InputError, match="must end in .toml"):
        params.to_toml(tmp_path / "set.txt")
    assert path.is_file()


def test_diff_lists_exactly_what_differs(params):
    v = parameter_set("paper_variant")
    d = params.diff(v)
    assert list(d.columns) == ["key", "block", "unit", "this", "other"]
    changed = {(r.block, r.key) for r in d.itertuples()}
    expected = {(b, k) for b, ch in DEFAULT_VARIANT.items() for k in ch} | {("case", "name")}
    assert changed == expected
    row = d[(d.block == "setpoints") & (d.key == "p_c")].iloc[0]
    assert row.unit == "Pa" and row.this == params.setpoints.p_c and row.other == 2e5
    assert len(params.diff(params)) == 0
    # a map that differs is one row
    cm = params.compressor_map
    other = params.__class__(**{**params.__dict__, "compressor_map": cm.__class__(
        cm.n_c, cm.r, cm.eta_is * 0.99, cm.eta_vol, cm.source)})
    assert list(params.diff(other)["block"]) == ["compressor_map"] and other != params


def test_parameter_sets_table_and_names(params):
    sets = parameter_sets()
    assert list(sets.columns) == ["name", "file", "description"]
    assert {"design_case", "paper_variant", "our_variant"} <= set(sets["name"])
    assert parameter_set("design_case") == params
    with pytest.raises(InputError, match="unknown parameter set 'paper_varaint'.*did you mean"):
        parameter_set("paper_varaint")


def test_parameters_repr_is_short_and_html_is_grouped_with_units(params):
    text = repr(params)
    assert len(text) <= 240 and "1.05 bar" in text and "design_case.toml" in text
    html = params._repr_html_()
    assert html.startswith("<table")
    for block in ("case", "setpoints", "osh", "co2_vessel", "controllers"):
        assert f"[{block}]" in html
    assert "W/(m2 K)" in html and "paper Table 2" in html
    df = params.to_frame()
    assert set(df["block"]) == set(params.__dataclass_fields__) - {"engine_map", "compressor_map", "source",
                                                                     "notes"}


def test_a_changed_value_carries_its_own_reason_not_the_file_note(tmp_path):
    v = parameter_set("paper_variant")
    note = v.to_frame().set_index(["block", "key"]).loc[("setpoints", "p_c"), "note"]
    assert note.startswith("CHANGED from 1.05e5: the paper: the closed loop 'at 2 bar'")
    text = v.to_toml(tmp_path / "v.toml").read_text()
    assert "the closed loop 'at 2 bar'" in text
    # changed once more, the value loses the reason it no longer has
    w = v.replace(setpoints={"p_c": 1.9e5})
    note = w.to_frame().set_index(["block", "key"]).loc[("setpoints", "p_c"), "note"]
    assert "2 bar'" not in note and note.startswith("CHANGED from 1.05e5")


# -------------------------------------------------------------------------------- the CLI
def test_params_show_diff_export(run, tmp_path):
    p = run("params", "show", "--block", "setpoints")
    assert p.returncode == 0, p.stderr
    assert re.search(r"p_c\s+105000 Pa", p.stdout) and "paper Table 2" in p.stdout
    p = run("params", "show", "--sets")
    assert p.returncode == 0 and "paper_variant" in p.stdout
    p = run("params", "diff", "design_case", "paper_variant")
    assert p.returncode == 0 and re.search(r"setpoints\s+p_c\s+Pa\s+105000\s+200000", p.stdout)
    p = run("params", "export", "paper_variant", "--set", "osh.L=0.8", "--set", "setpoints.g_sox=20 percent",
            "--out", str(tmp_path / "sets"), "--name", "long_osh")
    assert p.returncode == 0, p.stderr
    saved = load_parameters(tmp_path / "sets" / "long_osh.toml")
    assert saved == parameter_set("paper_variant").replace(osh={"L": 0.8}, setpoints={"g_sox": 0.2})
    # every command loads it: the engine's range with this set
    p = run("engine", "--params", str(tmp_path / "sets" / "long_osh.toml"))
    assert p.returncode == 0, p.stderr
    p = run("params", "diff", str(tmp_path / "sets" / "long_osh.toml"), "paper_variant", "--json")
    assert p.returncode == 0 and '"L"' in p.stdout and '"g_sox"' in p.stdout


@pytest.mark.parametrize("args, words", [
    (("params", "show", "nosuchset"), "neither a shipped parameter set"),
    (("params", "show", "missing.toml"), "not found"),
    (("params", "show", "--block", "osx"), "did you mean 'osh'"),
    (("params", "diff", "design_case"), "required: other"),
    (("params", "export", "--out", "OUT", "--set", "oshL=1"), "SECTION.KEY=VALUE"),
    (("params", "export", "--out", "OUT", "--set", "osh.L=-1"), "out of range"),
    (("params", "export", "--out", "OUT", "--set", "osh.Lx=1"), "unknown key 'Lx'"),
    (("params", "export", "--out", "OUT", "--set", "setpoints.p_c=2 kelvin"), "not allowed here"),
    (("params", "export", "--out", "OUT.toml"), "looks like a file name"),
    (("params", "export", "--out", "OUT", "--name", "a/b"), "file name, not a path"),
    (("params",), "required"),
])
def test_params_bad_input_is_one_line_and_exit_2(run, tmp_path, args, words):
    args = tuple(a.replace("OUT", str(tmp_path / "o")) for a in args)
    p = run(*args)
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    if lines[0].startswith("usage: cryothermal params"):   # a bad argument: the command's usage first
        lines = [ln for ln in lines[1:] if not ln.startswith(" ")]
    assert len(lines) == 1 and words in lines[0], p.stderr
    assert "Traceback" not in p.stderr


# ----------------------------------------------------------------------------- Quantities
def test_solve_stationary_takes_quantities(model):
    a = ct.solve_stationary(model, n=Q(3000, "rpm"), C_r=Q(30, "N*m"))
    b = ct.solve_stationary(model, 3000.0, 30.0)
    assert a["p_sc"] == b["p_sc"] and a["n"] == 3000.0
    c = ct.solve_stationary(model, n=Q(80.0 * np.pi, "rad/s"), C_r=Q(30e-3, "kN*m"))
    assert c["n"] == pytest.approx(2400.0, rel=1e-12) and c["C_r"] == pytest.approx(30.0, rel=1e-12)
    ureg = ct.units.registry()        # the package's own registry too
    d = ct.solve_point(None, n=ureg.Quantity(3000, "rpm"), C_r=ureg.Quantity(30, "N m"), model=model)
    assert d["p_sc"] == b["p_sc"]
    with pytest.raises(InputError, match=r"engine speed n = 3000 m .*rpm"):
        ct.solve_stationary(model, n=Q(3000, "m"), C_r=30.0)


def test_studies_take_quantities(params):
    from cryothermal.studies.sweeps import operating_map
    df = operating_map(params, speeds=Q([2400.0], "rpm"), torques=[Q(0.02, "kN*m")], executor=1,
                       progress=False)
    assert df["n"].tolist() == [2400.0] and df["C_r"].tolist() == pytest.approx([20.0])
    with pytest.raises(InputError, match="cannot be converted"):
        operating_map(params, speeds=[Q(2400.0, "m")], executor=1, progress=False)


def test_replace_takes_quantities_and_keeps_differences_apart(params):
    r = params.replace(setpoints={"p_c": Q(2, "bar")}, separator={"dT_ws": Q(4, "delta_degC")},
                       environment={"T_e": Q(10, "degC")})
    assert r.setpoints.p_c == pytest.approx(2e5) and r.separator.dT_ws == pytest.approx(4.0)
    assert r.environment.T_e == pytest.approx(283.15)
    with pytest.raises(InputError, match="temperature difference"):
        params.replace(separator={"dT_ws": Q(4, "degC")})
    with pytest.raises(InputError, match=r"\[setpoints\] p_c = 2 m cannot be converted"):
        params.replace(setpoints={"p_c": Q(2, "m")})


def test_as_si_converts_at_the_edge_and_leaves_numbers():
    assert ct.units.as_si(Q(2, "h"), "s", "duration") == 7200.0
    assert ct.units.as_si(Q(15, "degC"), "K") == pytest.approx(288.15)
    assert ct.units.as_si(Q(23, "percent"), "-") == pytest.approx(0.23)
    assert ct.units.as_si(5.0, "s") == 5.0
    with pytest.raises(InputError, match="duration = 2 kg cannot be converted"):
        ct.units.as_si(Q(2, "kg"), "s", "duration")


def test_simulate_takes_a_duration_quantity():
    r = ct.simulate("torque_step", duration=Q(0.05, "min"), progress="never", output_interval=Q(500, "ms"))
    assert r.data.index[-1] == pytest.approx(3.0)
    assert r.scenario.duration == 3.0 and r.scenario.solver.output_interval == 0.5
    with pytest.raises(InputError, match="duration = 3 kg cannot be converted"):
        ct.simulate("torque_step", duration=Q(3, "kg"), progress="never")


# ---------------------------------------------------------------------------- result views
@pytest.fixture(scope="module")
def short_run():
    return ct.simulate("torque_step", duration=20.0, progress="never")


def test_simulation_result_repr_html_and_summary_table(short_run):
    r = short_run
    assert len(repr(r)) <= 300 and "bar" in repr(r) and "completed" in repr(r)
    html = r._repr_html_()
    assert html.startswith("<table") and "°C" in html and len(html) < 20000
    t = r.summary_table()
    assert list(t.columns) == ["quantity", "value", "unit", "meaning"]
    row = t.set_index("quantity").loc["p_sc"]
    assert row.unit == "bar" and row.value == pytest.approx(r.final["p_sc"] * 1e-5)
    assert t.set_index("quantity").loc["T_sc"].value == pytest.approx(r.final["T_sc"] - 273.15)
    e = r.end_table().set_index("symbol")
    assert e.loc["p_sc", "start"] == pytest.approx(r.start["p_sc"] * 1e-5)
    assert e.loc["C_r", "end_stationary"] == pytest.approx(r.end["C_r"]) and e.loc["C_r", "unit"] == "N m"
    assert "end_stationary" in html


def test_linearization_repr_and_html(model, max_point):
    from cryothermal.analysis.linearize import linearize
    lin = linearize(model, max_point)
    text = repr(lin)
    assert len(text) <= 300 and "12 states" in text and "closed loop" in text
    html = lin._repr_html_()
    assert "<table" in html and "time constant [s]" in html and "p_sc [Pa]" in html
    poles = lin.poles_table()
    assert np.allclose(np.sort_complex(poles["real"] + 1j * poles["imag"]),
                       np.sort_complex(np.linalg.eigvals(lin.sys.A)))


@pytest.fixture(scope="module")
def mission_run():
    from cryothermal.missions import run_mission
    return run_mission("short", progress=False)


def test_mission_repr_html_summary_in_display_units(mission_run):
    r = mission_run
    assert len(repr(r)) <= 300 and "kWh" in repr(r)
    assert len(repr(r.mission)) <= 300
    t = r.summary_table().set_index("quantity")
    assert t.loc["E_useful"].unit == "kWh"
    assert t.loc["E_useful"].value == pytest.approx(r.summary()["E_useful"] / 3.6e6)
    assert t.loc["t_end"].unit == "h" and t.loc["p_sc_max"].unit == "bar"
    assert "<table" in r._repr_html_()


def test_package_dir_lists_the_lazy_names():
    names = dir(ct)
    for n in ("CryothermalModel", "solve_stationary", "plot_map", "parameter_sets", "units", "to_display"):
        assert n in names
    assert set(ct.__all__) <= set(names)
    for n in ct.__all__:
        assert getattr(ct, n) is not None


def test_progress_auto_draws_in_a_notebook(monkeypatch):
    import io

    import cryothermal.progress as pg
    assert not pg.in_notebook()
    assert not pg.ProgressBar(10, "x", "auto", stream=io.StringIO()).enabled
    monkeypatch.setattr(pg, "in_notebook", lambda: True)
    monkeypatch.setattr(pg, "_widgets", lambda: False)   # the text bar, in the cell's output
    buf = io.StringIO()
    monkeypatch.setattr(pg.sys, "stderr", buf)
    bar = pg.ProgressBar(10, "points", "auto")
    assert bar.enabled
    bar.update()
    bar.close()
    assert "1/10" in buf.getvalue()
    assert not pg.ProgressBar(10, "x", "never").enabled


# ------------------------------------------------------------------------------- plots
def _labels_end_in_units(fig: Figure) -> int:
    n = 0
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for lab in (ax.get_xlabel(), ax.get_ylabel()):
            if lab:
                n += 1
                assert UNIT_AT_END.search(lab), f"no unit at the end of the label {lab!r}"
                assert "degC" not in lab and "[-]" not in lab
    return n


@pytest.fixture(scope="module")
def small_map(params):
    from cryothermal.studies.sweeps import operating_map
    return operating_map(params, speeds=(1500.0, 3000.0), torque_count=3, executor=1, progress=False)


@pytest.fixture(scope="module")
def small_sweep(params):
    from cryothermal.studies.sweeps import sweep_f
    return sweep_f(params, f=(1.2, 1.3, 1.5), executor=1, progress=False)


def test_plot_map_and_sweep_return_figures_with_units(small_map, small_sweep):
    one = ct.plot_map(small_map, "CLF")
    assert isinstance(one, Figure) and one.axes[0].get_title().startswith("Fig. 19")
    # one curve per speed, against torque, in the display unit (%)
    lines = [ln for ln in one.axes[0].get_lines() if ln.get_label().endswith("rpm")]
    assert len(lines) == 2
    ok = small_map[small_map.status == "ok"]
    y = np.sort(np.concatenate([ln.get_ydata() for ln in lines]))
    assert np.allclose(y, np.sort(ok["CLF"].to_numpy() * 100.0))
    assert _labels_end_in_units(one) == 2
    many = ct.plot_map(small_map, ["T_sc", "p_sc", "m_ox"])
    assert sum(ax.get_visible() for ax in many.axes) == 3 and _labels_end_in_units(many) >= 4
    assert _labels_end_in_units(ct.plot_map(small_map)) >= 6
    sw = ct.plot_sweep(small_sweep, "p_sc")
    assert sw.axes[0].get_title().startswith("Fig. 6") and _labels_end_in_units(sw) == 2
    assert _labels_end_in_units(ct.plot_sweep(small_sweep)) >= 6
    with pytest.raises(InputError, match="'T_sx' is not a column of the table .did you mean"):
        ct.plot_map(small_map, "T_sx")
    with pytest.raises(InputError, match="needs a study table"):
        ct.plot_map([1, 2])


def test_plot_point_osh_profile_closes_the_duty(max_point):
    from cryothermal.plots import osh_duty
    q = osh_duty(max_point)
    # the O2's enthalpy rise over the profile is the OSH duty the solver reports
    assert q[0] == 0.0 and np.all(np.diff(q) > 0)
    assert q[-1] == pytest.approx(max_point["Q_osh"], rel=1e-6)
    fig = ct.plot_point(max_point)
    assert isinstance(fig, Figure) and _labels_end_in_units(fig) == 2
    hot = fig.axes[0].get_lines()[0].get_ydata()
    assert hot[-1] == pytest.approx(max_point["T_1"] - 273.15)      # the hot inlet, in degC
    same = max_point.plot()                                         # the method draws the same
    assert np.array_equal(same.axes[0].get_lines()[0].get_ydata(), hot)


def test_plot_mission_returns_a_figure_with_units(mission_run):
    fig = ct.plot_mission(mission_run)
    assert isinstance(fig, Figure) and _labels_end_in_units(fig) >= 5
    with pytest.raises(InputError, match="needs a mission result"):
        ct.plot_mission(object())


def test_display_converts_tables_and_results(small_map, max_point, short_run):
    d = ct.to_display(small_map)
    assert d.attrs["units"]["p_sc"] == "bar" and d.attrs["si_units"]["p_sc"] == "Pa"
    assert np.allclose(d["p_sc"], small_map["p_sc"] * 1e-5, equal_nan=True)
    assert np.allclose(d["T_sc"], small_map["T_sc"] - 273.15, equal_nan=True)
    assert np.allclose(d["m_ox"], small_map["m_ox"] * 1e3, equal_nan=True)
    assert np.allclose(d["P_engine"], small_map["P_engine"] * 1e-3, equal_nan=True)
    assert list(d["point"]) == list(small_map["point"])               # labels kept
    assert small_map["p_sc"].max() > 1e5                                 # the original untouched
    assert ct.units.display(small_map).equals(d)
    s = ct.to_display(max_point)
    assert s["T_sc"] == pytest.approx(max_point["T_sc"] - 273.15) and s.attrs["units"]["T_sc"] == "degC"
    run = ct.to_display(short_run)
    assert run["p_c"].iloc[0] == pytest.approx(short_run.data["p_c"].iloc[0] * 1e-5)
    plain = pd.DataFrame({"p_sc": [1.5e6], "x": ["a"]})
    assert ct.units.display(plain)["p_sc"].iloc[0] == pytest.approx(15.0)
