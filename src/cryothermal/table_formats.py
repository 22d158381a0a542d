"""Tables on disk in one of three formats, chosen by ``--format`` on every command that writes them.

* ``csv``: one header row of symbols, numbers below (a plain ``pandas.read_csv`` reads it); the
  units are in ``units.csv`` beside it (:func:`cryothermal.studies.tables.write_units`).
* ``parquet``: Apache Parquet through pandas and pyarrow (``pip install 'cryothermal[parquet]'``);
  each column's SI unit and meaning are in the field's metadata (``unit``, ``meaning``) and all
  the units as one JSON object in the schema's metadata (``cryothermal.units``);
  :func:`read_parquet` puts them back into ``df.attrs["units"]``.
* ``netcdf``: NetCDF-4 through xarray (``pip install 'cryothermal[netcdf]'``), CF attributes
  ``units`` and ``long_name`` on every variable (:mod:`cryothermal.xarray_io`); a study table on
  its grid, any other table along its first column or its rows.

pyarrow and xarray are imported only when a table is written in their format, so that the
command line starts at once.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:   # pandas is imported by the writers only: the command line starts without it
    import pandas as pd

#: the table formats of ``--format``, the default first
FORMATS = ("csv", "parquet", "netcdf")
#: file suffix of each format
SUFFIXES = {"csv": ".csv", "parquet": ".parquet", "netcdf": ".nc"}
#: key of the schema metadata holding every column's unit (a JSON object)
UNITS_KEY = b"cryothermal.units"


def _pyarrow():
    try:
        import pyarrow
        import pyarrow.parquet  # noqa: F401  (the writer is a submodule)
    except ImportError:
        raise InputError("--format parquet needs pyarrow: pip install 'cryothermal[parquet]'") from None
    return pyarrow


def check_format(fmt: str, option: str = "--format") -> str:
    """Check a table format and that its libraries are installed, before anything is computed.

    Parameters
    ----------
    fmt : str
        ``csv``, ``parquet`` or ``netcdf``.
    option : str
        The option named in the message.

    Returns
    -------
    str
        `fmt`, lower case.
    """
    f = str(fmt).lower()
    if f not in FORMATS:
        raise InputError(f"{option} '{fmt}': must be one of {', '.join(FORMATS)}")
    if f == "parquet":
        _pyarrow()
    elif f == "netcdf":
        from .xarray_io import _xr, netcdf_engine
        _xr()
        netcdf_engine()
    return f


def _is_text(col: pd.Series) -> bool:
    import pandas as pd
    return pd.api.types.is_object_dtype(col) or pd.api.types.is_string_dtype(col)


def _units_of(columns, units: Mapping[str, str] | None,
              extra: Mapping[str, tuple[str, str]] | None) -> tuple[dict, dict]:
    from .units import meaning_of, unit_of
    units = dict(units or {})
    u = {c: units.get(c, unit_of(c, dict(extra or {}))) for c in columns}
    m = {c: meaning_of(c, dict(extra or {})) for c in columns}
    return u, m


def write_parquet(df: pd.DataFrame, path: str | Path, units: Mapping[str, str] | None = None,
                  extra: Mapping[str, tuple[str, str]] | None = None) -> Path:
    """Write `df` as a Parquet file (atomically), its units in the schema's metadata.

    Parameters
    ----------
    df : pandas.DataFrame
        The table; its index is not written (reset it first to keep it).
    path : str or Path
        The file to write.
    units : mapping, optional
        ``{column: SI unit}``; default ``df.attrs["units"]``, then the nomenclature.
    extra : mapping, optional
        ``{column: (unit, meaning)}`` of columns that are not model symbols.

    Returns
    -------
    Path
        The file written.
    """
    pa = _pyarrow()
    import pyarrow.parquet as pq

    from .io import atomic_write_bytes
    u, m = _units_of(df.columns, {**df.attrs.get("units", {}), **dict(units or {})}, extra)
    plain = df.copy()
    plain.attrs = {}
    for c in plain.columns:   # labels with missing values (an error column) as text, not mixed
        if _is_text(plain[c]):
            plain[c] = plain[c].astype(object).where(plain[c].notna(), "").astype(str)
    table = pa.Table.from_pandas(plain, preserve_index=False)
    fields = [f.with_metadata({b"unit": u.get(f.name, ""), b"meaning": m.get(f.name, "")})
              for f in table.schema]
    meta = dict(table.schema.metadata or {})
    meta[UNITS_KEY] = json.dumps(u).encode()
    table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields, metadata=meta))
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return atomic_write_bytes(path, sink.getvalue().to_pybytes())


def read_parquet(path: str | Path) -> pd.DataFrame:
    """A Parquet table written by :func:`write_parquet`, its units in ``df.attrs["units"]``."""
    _pyarrow()
    import pyarrow.parquet as pq
    table = pq.read_table(path)
    df = table.to_pandas()
    raw = (table.schema.metadata or {}).get(UNITS_KEY)
    df.attrs["units"] = json.loads(raw) if raw else {
        f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in table.schema}
    return df


def _frame_to_xarray(df: pd.DataFrame, extra: Mapping[str, tuple[str, str]] | None):
    """Any table as a Dataset: along its first column if that is time (``t``), else its rows."""
    from .xarray_io import _attrs, _global, _xr
    xr = _xr()
    u, m = _units_of(df.columns, df.attrs.get("units"), extra)
    if len(df.columns) and df.columns[0] == "t":
        dim = "time"
    else:
        dim = "entry" if "row" in df.columns else "row"
    coord = df[df.columns[0]].to_numpy(float) if dim == "time" else range(len(df))
    data = {}
    for c in df.columns[1:] if dim == "time" else df.columns:
        col = df[c]
        values = col.astype(object).fillna("").astype(str).to_numpy() if _is_text(col) else col.to_numpy()
        data[c] = (dim, values, _attrs(u[c], m[c], c))
    coord_attrs = _attrs("s", "time since the start", "time") if dim == "time" else {}
    return xr.Dataset(data, coords={dim: (dim, list(coord), coord_attrs)}, attrs=_global("cryothermal table"))


def write_table(df: pd.DataFrame, path: str | Path, fmt: str = "csv", *,
                units: Mapping[str, str] | None = None,
                extra: Mapping[str, tuple[str, str]] | None = None) -> Path:
    """Write a table in `fmt`; `path`'s suffix is replaced by the format's.

    Parameters
    ----------
    df : pandas.DataFrame
        The table (its index is not written; reset it first to keep it).
    path : str or Path
        The file; its suffix becomes ``.csv``, ``.parquet`` or ``.nc``.
    fmt : str
        One of :data:`FORMATS`.
    units, extra
        As in :func:`write_parquet` (the CSV's units are in ``units.csv``, written by the caller).

    Returns
    -------
    Path
        The file written.
    """
    fmt = check_format(fmt)
    path = Path(path).with_suffix(SUFFIXES[fmt])
    if fmt == "csv":
        from .io import write_table_csv
        return write_table_csv(path, df)
    if fmt == "parquet":
        return write_parquet(df, path, units, extra)
    from .xarray_io import table_to_xarray, write_netcdf
    study = {"case", "study", "n", "C_r", "f_set", "status"} <= set(df.columns)
    return write_netcdf(table_to_xarray(df) if study else _frame_to_xarray(df, extra), path)


__all__ = ["FORMATS", "SUFFIXES", "UNITS_KEY", "check_format", "read_parquet", "write_parquet",
           "write_table"]
