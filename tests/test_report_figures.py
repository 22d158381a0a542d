"""The report's figures drawn in parallel: the same files as drawn serially, and a figure that
fails is named while nothing computed before it is lost."""

from __future__ import annotations

import pytest

from cryothermal.studies import figures as figs
from cryothermal.studies import report as rp
from cryothermal.studies.executor import ProcessExecutor

#: a small grid: 2 sweep points and 2 map points per case; the design case and the variant
GRID = dict(f=[1.2, 1.4], points=["max_power"], speeds=[3000.0], torque_count=2, progress="never",
            calibrated=False)
#: the figure that the tests below make fail
BROKEN = "fig12_m_ox_design"


@pytest.fixture(scope="module")
def results(params):
    return rp.run_studies(params, executor="serial", **GRID)


def _files(folder) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in (folder / "figures").iterdir()}


def test_figures_drawn_in_parallel_are_the_files_drawn_serially(results, tmp_path):
    with ProcessExecutor(2) as ex:
        parallel, interrupted = rp.render_figures(results, executor=ex)
    serial, _ = rp.render_figures(results, executor="serial")
    assert not interrupted
    # report order and names (file stems) the same, and the same bytes
    assert [f.key for f in parallel] == [f.key for f in serial]
    assert [f.png for f in parallel] == [f.png for f in serial]
    # 4 sweep and 11 map figures per case, and the two R9 comparisons
    assert len(serial) == 2 * 15 + 2
    assert [figs.item_key(it) for it in rp.figure_items(results)] == [f.key for f in serial]
    with ProcessExecutor(2) as ex:
        rp.write_report(tmp_path / "parallel", results, executor=ex)
    rp.write_report(tmp_path / "serial", results, executor="serial")
    a, b = _files(tmp_path / "parallel"), _files(tmp_path / "serial")
    assert sorted(a) == sorted(b) and a == b
    assert sorted(a) == sorted([f"{f.key}.png" for f in serial] + ["plant_diagram.svg"])


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_a_failing_figure_is_named_and_what_was_computed_is_kept(results, tmp_path, monkeypatch, executor):
    good = tmp_path / "good"
    rp.write_report(good, results, executor="serial")
    real = figs.render_item

    def render(item, *a, **k):
        if figs.item_key(item) == BROKEN:
            raise ValueError("cannot draw this one")
        return real(item, *a, **k)

    monkeypatch.setattr(figs, "render_item", render)   # the forked workers inherit it
    out = tmp_path / executor
    ex = ProcessExecutor(2) if executor == "process" else "serial"
    try:
        with pytest.raises(ValueError, match="cannot draw this one") as err:
            rp.write_report(out, results, executor=ex)
    finally:
        if executor == "process":
            ex.close()
    notes = "\n".join(getattr(err.value, "__notes__", []))
    assert f"figure '{BROKEN}' could not be drawn" in notes
    # the tables, the units and the claims are written, and every other figure
    # (bit for bit those of a run in which every figure is drawn)
    for name in [f"{k}.csv" for k in results.tables] + ["units.csv", "claims.csv", "calibration.csv",
                                                         "co2_vle.csv"]:
        assert (out / name).read_bytes() == (good / name).read_bytes(), name
    drawn = set(_files(out))
    expected = {f"{figs.item_key(it)}.png" for it in rp.figure_items(results)} - {f"{BROKEN}.png"}
    assert drawn == expected
    # no report.html that would show a figure missing without saying why
    assert not (out / "report.html").exists()


def test_the_figure_names_of_the_items_are_those_of_the_files(results):
    items = rp.figure_items(results)
    for it in items[:2] + items[-2:]:
        assert figs.render_item(it).key == figs.item_key(it)
