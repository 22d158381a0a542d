"""What a notebook shows: result objects' representations, Series and Figures; figure labels."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from cryothermal.experiments import Scenario, SolverOptions
from cryothermal.experiments.signals import Signal
from cryothermal.simulation import simulate
from cryothermal.studies import figures as figs


def test_stationary_result_views(max_point):
    r = max_point
    text = repr(r)
    assert len(text) < 300 and "kW" in text and "bar" in text and "°C" in text
    html = r._repr_html_()
    assert html.startswith("<table") and "CO2 vessel" in html and "bar" in html
    assert html.count("<th") >= 5                       # one header row per plant block
    # the table shows p_sc in bar: 1e-5 of the SI value
    cell = re.search(r"<code>p_sc</code></td><td[^>]*>([^<]+)<", html).group(1)
    assert float(cell) == pytest.approx(r["p_sc"] * 1e-5, rel=1e-3)
    s = r.to_series()
    assert isinstance(s, pd.Series) and s["p_sc"] == r["p_sc"] and s.attrs["units"]["p_sc"] == "Pa"
    assert len(r.states) == 12
    assert np.array_equal(np.array(list(r.states.values())), r.x)
    assert r.states["p_sc"] == r.x[7]


def _table(max_point, min_point):
    rows = []
    for name, p in (("max_power", max_point), ("min_power", min_point)):
        rows.append({"point": name, "ok": True, "status": "ok", **{k: v for k, v in p.values.items()
                                                                  if isinstance(v, (int, float))}})
    return pd.DataFrame(rows)


def _check_labels(fig: Figure) -> None:
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        for lab in (ax.get_xlabel(), ax.get_ylabel()):
            if lab:
                assert re.search(r"\[[^\]]+\]$", lab), f"no unit in the label {lab!r}"
                assert "degC" not in lab and "[-]" not in lab


def test_study_figures_have_labels_with_units(max_point, min_point):
    df = _table(max_point, min_point)
    for spec in figs.SWEEP_FIGURES + figs.MAP_FIGURES:
        fig = figs.draw_figure(df, spec)
        _check_labels(fig)
    fig = figs.plot(df, "p_sc", x="C_r")
    assert isinstance(fig, Figure)
    assert fig.axes[0].get_ylabel() == "CO₂ vessel total pressure p_sc [bar]"
    assert fig.axes[0].get_title().startswith("Fig. 14")
    r = figs.draw(df, figs.MAP_FIGURES[0], fmt="svg", dpi=200)
    assert r.file_bytes().lstrip().startswith(b"<?xml") and r.png.startswith(b"\x89PNG")


@pytest.fixture(scope="module")
def step_run():
    sc = Scenario(name="step", duration=4.0, inputs={"n_set": Signal.constant(2400.0),
                                                     "C_r": Signal.from_changes(30.0, steps=[(1.0, 33.0)])},
                  lox_valve="average", solver=SolverOptions(method="bdf", rtol=1e-5, output_interval=0.5))
    return simulate(sc, progress=False)


def test_simulation_plot_marks_the_step_and_has_units(step_run):
    fig = step_run.plot("engine")
    assert isinstance(fig, Figure)
    _check_labels(fig)
    ax = fig.axes[0]
    vlines = [ln for ln in ax.get_lines() if np.ptp(ln.get_xdata()) == 0]
    assert any(float(ln.get_xdata()[0]) == 1.0 for ln in vlines)
    win = step_run.plot("engine", t_window=(0.5, 2.0))
    x = win.axes[0].get_lines()[0].get_xdata()
    assert x.min() >= 0.5 and x.max() <= 2.0
    for f in figs.run_figures(step_run).values():
        _check_labels(f)


def test_cli_figure_format_dpi_and_time_window(tmp_path, run):
    sc = tmp_path / "step.toml"
    sc.write_text('[scenario]\nname = "step"\nduration = 3.0\n[inputs]\nn_set = 2400.0\n'
                  'C_r = { initial = 30.0, steps = [[1.0, 32.0]] }\n[control]\nlox_valve = "average"\n'
                  '[solver]\nmethod = "bdf"\nrtol = 1e-5\noutput_interval = 0.5\n')
    out = tmp_path / "sim"
    p = run("simulate", str(sc), "--out", str(out), "--figure-format", "svg", "--t-window", "0.5,2")
    assert p.returncode == 0, p.stderr
    assert (out / "plots" / "engine.svg").read_bytes().lstrip().startswith(b"<?xml")
    assert not (out / "plots" / "engine.png").exists()
    p = run("simulate", str(sc), "--out", str(tmp_path / "s2"), "--dpi", "20")
    assert p.returncode == 2 and "--dpi 20" in p.stderr and "50 to 1200" in p.stderr
    p = run("map", "--speeds", "2400", "--torque-count", "2", "--workers", "1", "--out", str(tmp_path / "m"),
            "--figure-format", "pdf")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "m" / "figures" / "fig14_p_sc.pdf").read_bytes().startswith(b"%PDF")


def test_time_series_has_unique_increasing_times_and_the_jump_apart(step_run):
    df = step_run.data
    assert df.index.is_unique and df.index.is_monotonic_increasing
    assert df.loc[1.0, "C_r"] == pytest.approx(33.0)          # the row after the step
    j = step_run.jumps
    at = j[j.index == 1.0]
    assert list(at["side"]) == ["before", "after"]
    assert at["C_r"].tolist() == pytest.approx([30.0, 33.0])
    assert (at["n"].iloc[0] == at["n"].iloc[1])               # the state is continuous
