"""Time series and study tables as xarray Datasets, through NetCDF and back with their units."""

import numpy as np
import pytest

pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

from cryothermal.nomenclature import SYMBOLS  # noqa: E402
from cryothermal.simulation import unit_of  # noqa: E402
from cryothermal.studies import sweeps  # noqa: E402
from cryothermal.xarray_io import read_netcdf, table_to_xarray, write_netcdf  # noqa: E402


def _same_attrs(a, b):
    for name in a.variables:
        assert dict(a[name].attrs) == dict(b[name].attrs), name


STEP = """
[scenario]
name = "short torque step"
duration = 2.0
[inputs]
n_set = 2400.0
C_r = { initial = 30.0, steps = [[1.0, 33.0]] }
[control]
lox_valve = "average"
[solver]
method = "bdf"
rtol = 1e-6
output_interval = 0.5
"""


def test_timeseries_round_trip(run, tmp_path):
    out = tmp_path / "ts"
    (tmp_path / "step.toml").write_text(STEP)
    r = run("simulate", str(tmp_path / "step.toml"), "--no-plots", "--format", "netcdf", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert (out / "timeseries.nc").is_file() and not (out / "timeseries.csv").exists()
    ds = read_netcdf(out / "timeseries.nc")
    assert ds["time"].attrs == {"units": "s", "long_name": "time since the start", "standard_name": "time"}
    assert ds["p_sc"].attrs["units"] == "Pa" and ds["p_sc"].attrs["long_name"] == SYMBOLS["p_sc"].meaning
    assert ds["n"].attrs["units"] == "rpm" and ds["g_sox"].attrs["units"] == "1"
    assert ds["T_e"].attrs["standard_name"] == "sea_water_temperature"
    assert all(ds[c].attrs["units"] == (unit_of(c) if unit_of(c) != "-" else "1")
               for c in ds.data_vars if unit_of(c))
    # the step at t = 1 s: one sample at that time, the one after it (the pair is in jumps.csv)
    t = ds["time"].to_numpy()
    assert np.count_nonzero(t == 1.0) == 1 and ds["C_r"].to_numpy()[t == 1.0].tolist() == [33.0]
    assert (np.diff(t) > 0).all()
    again = tmp_path / "again.nc"
    write_netcdf(ds, again)
    back = read_netcdf(again)
    assert back.identical(ds)


def test_map_and_sweep_on_their_grids_round_trip(params, tmp_path):
    mp = sweeps.operating_map(params, speeds=[1500, 3000], torque_count=2, executor="serial",
                              progress="never")
    ds = table_to_xarray(mp)
    assert dict(ds.sizes) == {"n": 2, "torque_level": 2}          # the map's torques differ per speed
    for _, row in mp.iterrows():                                # every point in its cell
        cell = ds.sel(n=row["n"]).where(ds.sel(n=row["n"])["C_r"] == row["C_r"], drop=True)
        assert cell["p_sc"].item() == row["p_sc"] and str(cell["status"].item()) == row["status"]
    write_netcdf(mp, tmp_path / "map.nc")
    back = read_netcdf(tmp_path / "map.nc")
    _same_attrs(ds, back)
    assert back["C_r"].attrs["units"] == "N m" and back["P_engine"].attrs["units"] == "W"
    assert back["CLF"].attrs == {"units": "1", "long_name": SYMBOLS["CLF"].meaning}
    np.testing.assert_array_equal(back["T_sc"].to_numpy(), ds["T_sc"].to_numpy())
    assert back.attrs["study"] == "map" and back.attrs["case"] == "design"

    fixed = table_to_xarray(sweeps.operating_map(params, speeds=[2000, 3000], torques=[20, 30],
                                                 executor="serial", progress="never"))
    assert dict(fixed.sizes) == {"n": 2, "C_r": 2}              # the same torques at every speed
    sw = table_to_xarray(sweeps.sweep_f(params, f=[1.1, 1.3], points=["max_power"], executor="serial",
                                        progress="never"))
    assert dict(sw.sizes) == {"point": 1, "f_set": 2}
    assert sw["f"].sel(point="max_power").to_numpy() == pytest.approx([1.1, 1.3])
