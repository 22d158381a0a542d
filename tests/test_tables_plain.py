"""Every table the package writes reads with a plain `pandas.read_csv` into numeric columns, and
its units are in `units.csv` beside it."""

import pandas as pd
import pytest

from cryothermal.nomenclature import SYMBOLS
from cryothermal.studies.tables import LABELS, read_table

TEXT = set(LABELS) | {"kind", "symbol", "unit", "display_unit", "meaning", "statement", "value",
                      "note", "id", "holds", "state", "quantity"}


def _numeric_columns_are_numbers(path):
    df = pd.read_csv(path)
    assert len(df) > 0, path
    for c in df.columns:
        if c in TEXT:
            continue
        assert pd.api.types.is_numeric_dtype(df[c]), f"{path.name}: column {c} is {df[c].dtype}"
    return df


def test_study_tables_read_plainly(run, tmp_path):
    out = tmp_path / "m"
    r = run("map", "--speeds", "2400,3000", "--torque-count", "3", "--out", str(out), "--progress", "never")
    assert r.returncode == 0, r.stderr
    df = _numeric_columns_are_numbers(out / "map.csv")
    assert df["p_sc"].mean() > 1e6                      # the issue's own example: a mean in Pa
    units = pd.read_csv(out / "units.csv")
    assert set(df.columns) <= set(units["symbol"])
    back = read_table(out / "map.csv")
    assert back.attrs["units"]["p_sc"] == "Pa" and back.attrs["units"]["n"] == "rpm"
    for c in ("p_sc", "T_sc", "CLF"):
        assert back[c].tolist() == pytest.approx(df[c].tolist(), rel=0, abs=0)


def test_timeseries_reads_plainly(run, tmp_path):
    out = tmp_path / "s"
    r = run("simulate", "torque_step", "--duration", "1", "--out", str(out), "--no-plots")
    assert r.returncode == 0, r.stderr
    ts = _numeric_columns_are_numbers(out / "timeseries.csv")
    assert ts["t"].iloc[0] == 0.0 and ts["n"].iloc[0] > 1000
    units = pd.read_csv(out / "units.csv")
    assert {"t", "n", "p_sc"} <= set(units["symbol"])
    assert SYMBOLS["p_sc"].unit == units.set_index("symbol").loc["p_sc", "unit"]


def test_study_frame_carries_units(params):
    from cryothermal.studies import sweeps
    df = sweeps.sweep_f(params, f=[1.3], points=["max_power"], executor="serial")
    assert df.attrs["units"]["p_sc"] == "Pa" and df.attrs["units"]["CLF"] == "-"
