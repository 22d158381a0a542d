"""The study commands end to end: `cryothermal sweep-f`, `map`, `report`, errors and Ctrl-C."""

import os
import re
import selectors
import signal
import subprocess
import sys
import time
from html.parser import HTMLParser

import pytest

from cryothermal.studies.tables import read_table


class _Ids(HTMLParser):
    def __init__(self):
        super().__init__()
        self.figures, self.claims = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self.figures.append(a["id"])
        if tag == "tr" and a.get("id", "").startswith("claim-"):
            self.claims.append(a["id"][6:])


def test_report_command_writes_the_report_tables_and_figures(run, tmp_path):
    out = tmp_path / "rep"
    p = run("report", "--out", str(out), "--f", "1.2,1.3,1.5", "--speeds", "1500,3000",
            "--torque-count", "3", "--progress", "never")
    assert p.returncode == 0, p.stderr
    assert "claims hold" in p.stdout and "R11" in p.stdout
    for name in ("report.html", "sweep_f_design.csv", "map_design.csv", "sweep_f_variant.csv",
                 "map_variant.csv", "map_variant_ours.csv", "claims.csv", "calibration.csv", "units.csv",
                 "map_calibrated.csv", "claims_calibrated.csv"):
        assert (out / name).exists(), name
    html_text = (out / "report.html").read_text(encoding="utf-8")
    assert re.search(r"design case: \d+ of \d+ emergent claims hold; calibrated to the paper: \d+ of \d+",
                     html_text)
    assert 'id="claims-both"' in html_text and 'id="design-points-both"' in html_text
    assert (out / "design_points_both.csv").exists()
    doc = _Ids()
    doc.feed((out / "report.html").read_text(encoding="utf-8"))
    assert doc.claims == [f"R{i}" for i in range(1, 12)]
    assert "fig06_p_sc_vs_f_design" in doc.figures and "fig19_CLF_design" in doc.figures
    pngs = {f.stem for f in (out / "figures").glob("*.png")}
    assert pngs == set(doc.figures)
    m = read_table(out / "map_design.csv")
    assert len(m) == 6 and m.attrs["units"]["p_sc"] == "Pa"
    # every point was kept as it finished: the same report resumed computes nothing
    assert (out / "report.checkpoint.jsonl").exists()
    p = run("report", "--out", str(out), "--f", "1.2,1.3,1.5", "--speeds", "1500,3000",
            "--torque-count", "3", "--progress", "never", "--resume")
    assert p.returncode == 0, p.stderr
    # 30 points of the design case and its variants, 18 of the paper-calibrated set and its variant
    assert "48 of 48 points reused, 0 computed" in p.stderr
    back = read_table(out / "map_design.csv").drop(columns="seconds")
    assert back.equals(m.drop(columns="seconds"))


def test_sweep_and_map_commands(run, tmp_path):
    p = run("sweep-f", "--f", "1.2,1.4", "--points", "max_power", "--out", str(tmp_path / "s"),
            "--workers", "1")
    assert p.returncode == 0, p.stderr
    assert "T_dew" in p.stdout and "[bar]" in p.stdout
    assert len(read_table(tmp_path / "s" / "sweep_f.csv")) == 2
    assert (tmp_path / "s" / "figures" / "fig06_p_sc_vs_f.png").exists()
    # a torque above the map's maximum at 1500 rpm: recorded, the other point solves
    p = run("map", "--speeds", "1500", "--torques", "20,44", "--out", str(tmp_path / "m"))
    assert p.returncode == 0, p.stderr
    assert "1 of 2 points did not solve" in p.stdout and "outside the engine map" in p.stdout
    m = read_table(tmp_path / "m" / "map.csv")
    assert list(m["status"]) == ["ok", "failed"]


@pytest.mark.parametrize("args,needle", [
    (("sweep-f", "--f", "1.2,0.8"), "allowed (1, inf)"),
    (("sweep-f", "--f-count", "x"), "--f-count"),
    (("map", "--speeds", "900"), "rpm"),
    (("map", "--torque-min-fraction", "0.01"), "fraction"),
    (("report", "--out", "unused", "--variant", "nonsense"), "SECTION.KEY=VALUE"),
    (("sweep-f", "--params", "no-such.toml"), "not found"),
])
def test_bad_arguments_one_line(run, args, needle):
    p = run(*args)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and needle in p.stderr
    assert len([ln for ln in p.stderr.splitlines() if "error" in ln]) == 1


def test_ctrl_c_still_writes_the_table(tmp_path):
    out = tmp_path / "m"
    # enough points (each a few ms on the tabulated path) that the run is still going when it is hit
    # 1600 points: a few seconds on the compiled tables path, so the interrupt lands mid-run
    proc = subprocess.Popen([sys.executable, "-m", "cryothermal", "map", "--speed-count", "20",
                             "--torque-count", "80", "--out", str(out), "--progress", "always",
                             "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            # a suite started in the background inherits SIGINT ignored, and the
                            # command would then never see the interrupt: give it the default
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    sel = selectors.DefaultSelector()
    sel.register(proc.stderr, selectors.EVENT_READ)
    seen, t_end = b"", time.monotonic() + 900  # generous: left at the event

    def done() -> int:  # points done, from the progress bar's last count (it may skip numbers)
        counts = re.findall(rb"(\d+)/1600", seen)
        return int(counts[-1]) if counts else 0

    # wait until a few points are done (the progress bar shows them), then interrupt
    while done() < 3 and time.monotonic() < t_end:
        if sel.select(timeout=1.0):
            chunk = os.read(proc.stderr.fileno(), 4096)
            if not chunk:
                break
            seen += chunk
    assert proc.poll() is None, "the map finished before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=900)
    assert proc.returncode == 130, (seen + err).decode(errors="replace")
    m = read_table(out / "map.csv")
    assert len(m) == 1600
    st = set(m["status"])
    assert "ok" in st and "interrupted" in st
    assert (out / "figures" / "fig19_CLF.png").exists()


def _html_without_times(path):
    text = path.read_text(encoding="utf-8")
    text = re.sub(r"computed \d{4}-\d\d-\d\d \d\d:\d\d UTC", "computed", text)
    return re.sub(r"this run took [\d.]+ s of wall time, its points [\d.]+ s", "", text)


def test_figures_drawn_ahead_are_those_drawn_after_the_run(params, tmp_path):
    from cryothermal.studies import report as rp
    from cryothermal.studies.executor import ProcessExecutor
    grid = dict(f=[1.2, 1.4], points=["max_power"], speeds=[1500.0, 3000.0], torque_count=2,
                progress="never")
    with ProcessExecutor(2) as ex:
        ahead = rp.figures_ahead(ex)
        assert isinstance(ahead, rp.FiguresAhead)
        res = rp.run_studies(params, executor=ex, on_table=ahead.on_table, **grid)
        # every table was handed over as it was complete, with the rows of the final table
        assert set(ahead._tables) == set(res.tables)
        for k, df in res.tables.items():
            assert ahead._tables[k].drop(columns="seconds").equals(rp._plain(df).drop(columns="seconds"))
        a = rp.write_report(tmp_path / "a", res, executor=ex, ahead=ahead)
        b = rp.write_report(tmp_path / "b", res, executor="serial")
    figs_a = {p.name: p.read_bytes() for p in (tmp_path / "a" / "figures").iterdir()}
    figs_b = {p.name: p.read_bytes() for p in (tmp_path / "b" / "figures").iterdir()}
    # the 32 figures of the studies and the plant diagram
    assert len(figs_a) == 33 and "plant_diagram.svg" in figs_a and figs_a == figs_b
    assert _html_without_times(a) == _html_without_times(b)
    for name in ("claims.csv", "calibration.csv", "co2_vle.csv", "map_design.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name


def test_a_figure_that_fails_ahead_is_drawn_again_and_its_error_raised(params, tmp_path, monkeypatch):
    from cryothermal.studies import figures as figs
    from cryothermal.studies import report as rp
    res = rp.run_studies(params, variant=None, f=[1.2, 1.4], points=["max_power"], speeds=[3000.0],
                         torque_count=2, executor="serial", progress="never")
    ahead = rp.FiguresAhead()
    broken = type("F", (), {"cancelled": lambda self: False, "cancel": lambda self: False,
                            "result": lambda self: (_ for _ in ()).throw(RuntimeError("lost"))})()
    for it in rp.figure_items(res):
        ahead._futures[rp._item_id(it)] = broken
    path = rp.write_report(tmp_path, res, ahead=ahead)  # every figure drawn again here
    drawn = {p.name for p in (tmp_path / "figures").iterdir()}
    assert len(drawn) == 16 and "plant_diagram.svg" in drawn   # 15 figures and the plant diagram
    assert path.exists()

    def fail(*a, **k):
        raise ValueError("cannot draw")
    monkeypatch.setattr(figs, "render_item", fail)
    ahead = rp.FiguresAhead()
    for it in rp.figure_items(res):
        ahead._futures[rp._item_id(it)] = broken
    with pytest.raises(ValueError, match="cannot draw"):
        rp.write_report(tmp_path / "again", res, ahead=ahead)
