"""The options every command spells the same way: ``--params``, ``--progress``, ``--format``, ``--json``.

One definition each, so that the commands cannot drift apart (``tests/test_cli_grammar.py``
derives the grammar from the parser and checks it for every command).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # the command line starts without pandas and the parameters
    import pandas as pd

    from ..parameters import Parameters

#: the choices of ``--progress``
PROGRESS = ("auto", "always", "never")
#: what the option help of ``--params`` says
PARAMS_HELP = "parameter file (TOML; default: the design case)"


def params_arg(p: argparse.ArgumentParser, help: str = PARAMS_HELP) -> None:
    """``--params FILE`` of every command that runs the model."""
    p.add_argument("--params", default=None, metavar="FILE", help=help)


def load_params(path: str | None) -> Parameters:
    """The parameter set of ``--params`` (the design case without it), with the loader's messages."""
    from ..parameters import load_parameters
    return load_parameters(path)


def progress_args(p: argparse.ArgumentParser) -> None:
    """``--progress auto|always|never`` of every long command (a bare ``--progress`` is ``always``,
    ``--no-progress`` is ``never``)."""
    p.add_argument("--progress", nargs="?", const="always", default="auto", choices=PROGRESS,
                   help="draw a progress bar on stderr (default auto: only if stderr is a terminal "
                        "or in Jupyter)")
    p.add_argument("--no-progress", dest="progress", action="store_const", const="never",
                   help="never draw the progress bar (the same as --progress never)")


def format_arg(p: argparse.ArgumentParser, what: str = "the tables") -> None:
    """``--format csv|parquet|netcdf`` of every command that writes tables."""
    from ..table_formats import FORMATS
    p.add_argument("--format", choices=FORMATS, default="csv", type=str.lower,
                   help=f"file format of {what} in --out: csv (default; units in units.csv beside "
                        f"them), parquet (units in the schema metadata; needs pyarrow, "
                        f"pip install 'cryothermal[parquet]') or netcdf (NetCDF-4 with CF units "
                        f"attributes; pip install 'cryothermal[netcdf]')")


def json_arg(p: argparse.ArgumentParser, what: str = "the result") -> None:
    """``--json`` of every command that prints a result."""
    p.add_argument("--json", action="store_true",
                   help=f"print {what} as one JSON object on stdout instead of the text (SI units, "
                        f"speeds in rpm; nothing else on stdout)")


def check_format(args: argparse.Namespace) -> None:
    """A table format's libraries, checked before any point is computed (one line if missing)."""
    fmt = getattr(args, "format", "csv")
    if fmt != "csv":
        from ..table_formats import check_format as check
        check(fmt)


def _clean(v):
    """JSON-ready: NaN and infinities as null, numpy scalars as numbers, paths as text."""
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):   # numpy scalar
        try:
            v = v.item()
        except (TypeError, ValueError):
            return str(v)
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if v is None or isinstance(v, (bool, int, str)):
        return v
    return str(v)


def print_json(obj: object) -> None:
    """Print `obj` as indented JSON on stdout (NaN as null, numbers rounded to 12 digits)."""
    from ..text import tidy_numbers
    print(json.dumps(tidy_numbers(_clean(obj)), indent=1, allow_nan=False), file=sys.stdout)


def table_json(df: pd.DataFrame) -> dict:
    """A study table as JSON: the units of its columns and its rows (SI)."""
    units = dict(df.attrs.get("units", {}))
    if not units:
        from ..studies.tables import unit
        units = {c: unit(c) for c in df.columns}
    plain = df.astype(object).where(df.notna(), None)
    return {"units": units, "rows": plain.to_dict(orient="records")}


__all__ = ["PARAMS_HELP", "PROGRESS", "check_format", "format_arg", "json_arg", "load_params",
           "params_arg", "print_json", "progress_args", "table_json"]
