"""Provenance in every output: versions, parameter fingerprint, command line, time taken."""

from __future__ import annotations

import json

import CoolProp
import numpy
import scipy

from cryothermal import design_case
from cryothermal.studies.executor import params_key

FIELDS = {"cryothermal", "CoolProp", "numpy", "scipy"}


def _check(prov: dict, argv: list[str]) -> None:
    assert FIELDS <= set(prov["versions"])
    assert prov["versions"]["CoolProp"] == CoolProp.__version__
    assert prov["versions"]["numpy"] == numpy.__version__ and prov["versions"]["scipy"] == scipy.__version__
    assert prov["params_key"] == params_key(design_case())
    assert prov["command"] == "cryothermal " + " ".join(argv)
    assert prov["wall_time_s"] > 0.0


def test_study_tables_and_run_summary_carry_provenance(tmp_path, run):
    argv = ["map", "--speeds", "2400", "--torque-count", "2", "--workers", "1", "--out", str(tmp_path / "m")]
    p = run(*argv)
    assert p.returncode == 0, p.stderr
    prov = json.loads((tmp_path / "m" / "provenance.json").read_text())
    _check(prov, argv)
    assert prov["points_seconds"] > 0.0 and prov["points_reused"] == 0
    # resumed: every point reused, their computing time still counted
    p = run(*argv, "--resume")
    again = json.loads((tmp_path / "m" / "provenance.json").read_text())
    assert again["points_reused"] == 2 and again["points_seconds"] == prov["points_seconds"]

    sc = tmp_path / "s.toml"
    sc.write_text('[scenario]\nname = "s"\nduration = 1.0\n[inputs]\nn_set = 2400.0\nC_r = 30.0\n'
                  '[control]\nlox_valve = "average"\n[solver]\nmethod = "bdf"\nrtol = 1e-5\n'
                  'output_interval = 0.5\n[output]\nplots = false\n')
    argv = ["simulate", str(sc), "--out", str(tmp_path / "s")]
    p = run(*argv)
    assert p.returncode == 0, p.stderr
    _check(json.loads((tmp_path / "s" / "summary.json").read_text())["provenance"], argv)


def test_report_html_shows_provenance():
    from cryothermal.provenance import provenance
    from cryothermal.studies.report import _provenance_html
    prov = provenance(design_case(), 12.5, points_seconds=80.0, points_reused=3)
    html = _provenance_html(prov)
    assert "CoolProp " + CoolProp.__version__ in html and params_key(design_case()) in html
    assert "12.5 s of wall time" in html and "80.0 s of computing" in html and "3 reused" in html


def test_robustness_writes_its_figures_in_the_format_asked_and_its_provenance(tmp_path, run):
    argv = ["robustness", "--out", str(tmp_path / "r"), "--samples", "2", "--speeds", "3000",
            "--f", "1.2,1.4", "--torque-count", "3", "--workers", "1", "--figure-format", "svg"]
    p = run(*argv)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "r" / "figures" / "robustness_claims.svg").read_bytes().lstrip().startswith(b"<?xml")
    _check(json.loads((tmp_path / "r" / "provenance.json").read_text()), argv)
