"""Results as :class:`xarray.Dataset` and NetCDF files: time series and study tables.

* :func:`timeseries_to_xarray` (``SimulationResult.to_xarray()``): dimension
  ``time`` [s], one variable per column of the time series, strictly
  increasing: at an input step or a valve switch the sample after it, as in
  ``timeseries.csv`` (both are in ``SimulationResult.jumps``).
* :func:`table_to_xarray`: a study table on its grid.  The f sweep has the
  dimensions ``(point, f_set)`` (design point, requested flow coefficient; the
  column ``f`` is the value the solver reached); the operating map
  ``(n, C_r)`` when every speed has the same torques (``--torques``) and
  ``(n, torque_level)`` otherwise, with ``C_r(n, torque_level)`` a
  two-dimensional coordinate (the map's torques are fractions of each speed's
  C_max).  Several parameter cases (a report's design and variant) add a
  leading dimension ``case``.
* :func:`write_netcdf`, :func:`read_netcdf`: NetCDF-4 files (h5netcdf, or the
  netCDF4 library if h5netcdf is missing), written atomically.

Every variable carries CF-style attributes: ``units`` (the package's SI unit;
``1`` for a fraction, speeds in ``rpm``), ``long_name`` (its meaning in the
nomenclature) and, where the CF standard-name table has the quantity,
``standard_name`` (only :data:`STANDARD_NAMES`: the table is about the earth
system, and has no names for an engine's or a vessel's states).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from . import __version__
from .errors import InputError

if TYPE_CHECKING:
    import xarray

#: CF standard names of the quantities that have one (CF standard name table)
STANDARD_NAMES = {
    "time": "time",
    "T_e": "sea_water_temperature",  # the cooling water is sea water (the vehicle's environment)
}
#: the package's unit spellings that CF (UDUNITS) writes otherwise
_CF_UNITS = {"-": "1"}
CONVENTIONS = "CF-1.10"


def _xr():
    try:
        import xarray
    except ImportError as exc:
        raise InputError(f"xarray output needs xarray: pip install 'cryothermal[netcdf]' ({exc})") from None
    return xarray


def _attrs(unit: str, meaning: str, name: str) -> dict:
    a = {}
    if unit:
        a["units"] = _CF_UNITS.get(unit, unit)
    if meaning:
        a["long_name"] = meaning
    if name in STANDARD_NAMES:
        a["standard_name"] = STANDARD_NAMES[name]
    return a


def _global(title: str, **extra) -> dict:
    g = {"Conventions": CONVENTIONS, "title": title, "source": f"cryothermal {__version__}"}
    g.update({k: (int(v) if isinstance(v, bool) else v) for k, v in extra.items()
              if isinstance(v, (str, int, float, bool))})
    return g


def timeseries_to_xarray(res) -> xarray.Dataset:
    """A simulation's time series as a Dataset with dimension ``time``.

    Parameters
    ----------
    res : SimulationResult
        A finished (or stopped) run.
    """
    from .simulation import meaning_of, unit_of
    xr = _xr()
    data = res.data
    t = data.index.to_numpy(float)
    ds = xr.Dataset({c: ("time", data[c].to_numpy(float), _attrs(unit_of(c), meaning_of(c), c))
                     for c in data.columns},
                    coords={"time": ("time", t, _attrs("s", "time since the start", "time"))})
    st = res.trajectory.stats if res.trajectory is not None else {}
    ds.attrs = _global(f"cryothermal simulation '{res.scenario.name}'", scenario=res.scenario.name,
                       status=res.status, message=res.message, method=str(st.get("method", "")),
                       lox_valve=res.scenario.lox_valve)
    return ds


def _grid(df: pd.DataFrame) -> tuple[pd.DataFrame, list[str]]:
    """The dimensions of a study table, and the table with the columns that index them."""
    dims = ["case"] if df["case"].nunique() > 1 else []
    study = set(df["study"])
    if study == {"sweep_f"}:
        return df, dims + ["point", "f_set"]
    if study == {"map"}:
        torques = df.groupby(dims + ["n"])["C_r"].apply(lambda c: tuple(np.round(sorted(c), 9)))
        if torques.nunique() == 1:
            return df, dims + ["n", "C_r"]
        df = df.sort_values(dims + ["n", "C_r"]).copy()
        df = df.assign(torque_level=df.groupby(dims + ["n"]).cumcount())
        return df, dims + ["n", "torque_level"]
    return df.assign(row=np.arange(len(df))), ["row"]


def table_to_xarray(df: pd.DataFrame) -> xarray.Dataset:
    """A study table (``sweep_f``, ``operating_map``, a report's tables) on its grid.

    Parameters
    ----------
    df : pandas.DataFrame
        A table of :mod:`cryothermal.studies` (or one read by ``read_table``).
    """
    from .studies.tables import meaning, unit
    _xr()
    if not {"case", "study", "n", "C_r", "f_set", "status"} <= set(df.columns):
        raise InputError("not a study table: it needs the columns case, study, n, C_r, f_set, status")
    df, dims = _grid(df)
    labels = [c for c in df.columns if df[c].dtype == object]
    flat = df.copy()
    flat[labels] = flat[labels].fillna("").astype(str)
    ds = flat.set_index(dims).to_xarray()
    for c in labels:
        if c in ds.data_vars:   # grid cells without a point (an irregular grid) are empty labels
            ds[c] = ds[c].fillna("").astype(str)
    if "torque_level" in dims:
        ds = ds.set_coords("C_r")
        ds["torque_level"].attrs = {"long_name": "index of the torque level at each speed (low to high)"}
    for name in list(ds.variables):
        if name not in ("torque_level", "row"):
            ds[name].attrs = _attrs(unit(name), meaning(name), name)
    single = {c: str(df[c].iloc[0]) for c in ("case", "study") if c not in dims and c in ds}
    ds = ds.drop_vars([c for c in single if c in ds.data_vars])
    ds.attrs = _global(f"cryothermal {single.get('study', 'study')} table", **single,
                       interrupted=bool(df.attrs.get("interrupted", False)))
    return ds


def to_xarray(obj) -> xarray.Dataset:
    """A :class:`~cryothermal.simulation.SimulationResult` or a study table as a Dataset."""
    if isinstance(obj, pd.DataFrame):
        return table_to_xarray(obj)
    if hasattr(obj, "trajectory") and hasattr(obj, "data"):
        return timeseries_to_xarray(obj)
    raise InputError(f"cannot convert a {type(obj).__name__} to xarray: give a SimulationResult "
                     f"or a study table")


def netcdf_engine() -> str:
    """The NetCDF backend to use: h5netcdf, else netCDF4 (InputError if neither is installed)."""
    for engine, module in (("h5netcdf", "h5netcdf"), ("netcdf4", "netCDF4")):
        try:
            __import__(module)
            if module == "h5netcdf":
                __import__("h5py")
            return engine
        except ImportError:
            continue
    raise InputError("NetCDF output needs h5netcdf (pip install 'cryothermal[netcdf]') or netCDF4")


def write_netcdf(obj, path: str | Path) -> Path:
    """Write a Dataset, a SimulationResult or a study table as a NetCDF-4 file (atomically).

    Returns
    -------
    Path
        The file written.
    """
    from .io import atomic_write_bytes
    xr = _xr()
    ds = obj if isinstance(obj, xr.Dataset) else to_xarray(obj)
    engine = netcdf_engine()
    if engine == "h5netcdf":
        return atomic_write_bytes(path, bytes(ds.to_netcdf(engine=engine)))
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    ds.to_netcdf(tmp, engine=engine)
    return Path(tmp.replace(path))


def read_netcdf(path: str | Path) -> xarray.Dataset:
    """A NetCDF file written by :func:`write_netcdf`, loaded into memory (the file is closed)."""
    xr = _xr()
    with xr.open_dataset(path, engine=netcdf_engine()) as ds:
        return ds.load()


__all__ = ["CONVENTIONS", "STANDARD_NAMES", "netcdf_engine", "read_netcdf", "table_to_xarray",
           "timeseries_to_xarray", "to_xarray", "write_netcdf"]
