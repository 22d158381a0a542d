"""The command line: readable output, JSON, and clear one-line errors."""

import json
import subprocess
import sys

import pytest


def run(*args):
    return subprocess.run([sys.executable, "-m", "cryothermal", *args], capture_output=True, text=True)


def test_point_json_has_every_spec_symbol():
    p = run("point", "--speed", "2400", "--torque", "30", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    spec = ["n", "n_c", "C_r", "C_m", "g_r", "P_engine", "P_comp", "CLF", "p_b", "T_b", "g_sox",
            "p_c", "p_sc", "T_sc", "p_pcd", "p_so", "T_so", "T_3", "T_1", "T_ex", "T_ws", "T_e",
            "T_cs", "g_eox", "g_deox", "g_iox", "m_ox", "m_fuel", "m_s", "m_e", "m_e1", "m_r",
            "m_de", "m_i", "m_lcd", "m_H2O", "m_ox_evap", "Q_ox_s", "Q_cd_s", "f"]
    missing = [s for s in spec if s not in d]
    assert not missing
    assert 1e5 < d["p_sc"] < 1e7 and 200 < d["T_sc"] < 260  # SI: Pa and K


def test_point_table():
    p = run("point", "--speed", "3000", "--torque", "20")
    assert p.returncode == 0, p.stderr
    assert "degC" in p.stdout and "bar" in p.stdout and "T_sc" in p.stdout


def test_engine_json():
    p = run("engine", "--json")
    d = json.loads(p.stdout)
    assert len(d["n"]) == len(d["C_max"])
    for k in ("rated", "min_power", "max_power"):
        assert k in d
    assert d["max_power"]["P_engine"] > d["min_power"]["P_engine"]


@pytest.mark.parametrize("args,needle", [
    (("point", "--speed", "3000", "--torque", "60"), "allowed"),
    (("point", "--speed", "3000", "--torque", "30", "--f", "1.0"), "f = 1"),
    (("point", "--speed", "3000", "--torque", "30", "--f", "0.7"), "allowed (1, inf)"),
    (("point", "--speed", "3000", "--torque", "30", "--params", "no-such.toml"), "not found"),
    (("point", "--speed", "9000", "--torque", "30"), "rpm"),
    (("point", "--speed", "abc", "--torque", "30"), "engine speed n must be a number, got 'abc'"),
])
def test_bad_arguments_one_line_no_traceback(args, needle):
    p = run(*args)
    assert p.returncode != 0
    assert "Traceback" not in p.stderr
    lines = [ln for ln in p.stderr.strip().splitlines() if ln.strip()]
    assert needle in p.stderr
    assert len([ln for ln in lines if "error" in ln]) == 1
