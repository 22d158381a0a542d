"""Output files: atomic writes and tables with their units.

Every file is written to a temporary file in the same folder and renamed
into place (``os.replace`` is atomic on POSIX and Windows), so an
interruption never leaves a half-written file: the old file or the new one.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .nomenclature import unit_of


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write `data` to `path` atomically; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write `text` (UTF-8) to `path` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def units_row(columns, extra: dict[str, str] | None = None) -> list[str]:
    """SI unit of each column (from the nomenclature, then `extra`; '-' if dimensionless)."""
    extra = extra or {}
    return [extra.get(c) or unit_of(c) or "-" for c in columns]


def write_table_csv(path: str | Path, df, extra_units: dict[str, str] | None = None) -> Path:
    """Write a DataFrame as CSV: a header of symbols, then a row of SI units, then the data."""
    import io as _io

    buf = _io.StringIO()
    cols = list(df.columns)
    buf.write(",".join(cols) + "\n")
    buf.write(",".join(units_row(cols, extra_units)) + "\n")
    df.to_csv(buf, header=False, index=False)
    return atomic_write_text(path, buf.getvalue())
