"""Command-line interface of the stationary studies: ``sweep-f``, ``map``, ``report``.

Inputs are in the units of the parameter files (rpm, N m, Pa); the printed
tables are in engineering units (bar, degC, g/s, kW, %).  The options are
passed to the studies' API as typed, which checks them
(:mod:`cryothermal.studies.validate`); a bad one gives one line,
``cryothermal: error: --option: <the API's message>``, and exit status 2,
before any point is computed.

With ``--out DIR`` every finished point is kept at once in
``DIR/<table>.checkpoint.jsonl``; ``--resume`` reuses the points there that
were computed with the same parameters and computes only the rest
(``--retry-failed``: the failed ones too).  A run interrupted with Ctrl-C
still writes its table (and report) for the points computed, then exits with
status 130.
"""

from __future__ import annotations

import functools
import math
import re
import sys
import time
from pathlib import Path

from ..errors import InputError, as_number
from .options import check_format, format_arg, json_arg, params_arg, print_json, progress_args, table_json

EXIT_INTERRUPTED = 130
#: file suffix of a table by --format
_SUFFIX = {"csv": "csv", "parquet": "parquet", "netcdf": "nc"}


# ----------------------------------------------------------------------------- argument helpers
def _options(cmd):
    """Name the command-line option in the message of a bad study argument."""
    @functools.wraps(cmd)
    def run(args):
        from ..studies.validate import StudyInputError, option
        try:
            return cmd(args)
        except StudyInputError as exc:
            raise InputError(f"{option(exc.argument)}: {exc}") from None
        finally:
            lock = getattr(args, "folder_lock", None)
            if lock is not None:
                lock.release()
    return run


def _list(text: str | None) -> list[str] | None:
    """A list typed on the command line (comma-, semicolon- or space-separated); the API checks it."""
    if text is None:
        return None
    return [t for t in re.split(r"[,;\s]+", text) if t]


def _params(path):
    from .options import load_params
    return load_params(path)


def _executor(args):
    from ..studies.executor import MAX_WORKERS, WORKERS, make_executor
    from ..studies.validate import count
    workers = None if args.workers is None else count("workers", args.workers, WORKERS, 1, MAX_WORKERS)
    if args.executor == "dask" or args.scheduler is not None:
        if args.executor == "process":
            raise InputError("--scheduler: a Dask scheduler needs --executor dask (not process)")
        if args.scheduler is not None and workers is not None:
            raise InputError("--workers: with --scheduler the cluster's own workers compute the points; "
                             "start more with 'dask worker ADDRESS'")
        from ..studies.dask_executor import DaskExecutor
        return DaskExecutor(scheduler=args.scheduler, workers=workers)
    return make_executor(workers)


def _variant(args) -> dict | None:
    from ..studies.defaults import DEFAULT_VARIANT
    if args.no_variant:
        return None
    changes = {k: dict(v) for k, v in DEFAULT_VARIANT.items()}
    for item in args.variant or []:
        key, sep, val = item.partition("=")
        sec, dot, name = key.strip().partition(".")
        if not (sep and dot and sec and name):
            raise InputError(f"--variant '{item}' must read SECTION.KEY=VALUE, e.g. setpoints.p_so=2.5e5")
        changes.setdefault(sec, {})[name] = as_number(f"--variant {key.strip()}", val.strip())
    return changes


def _grid_sweep(args, f_count_default: int) -> dict:
    from ..studies.defaults import SWEEP_POINTS
    points = _list(args.points)
    return dict(f=_list(args.f), f_min=args.f_min, f_max=args.f_max,
                f_count=f_count_default if args.f_count is None else args.f_count,
                points=SWEEP_POINTS if points is None else points)


def _grid_map(args) -> dict:
    return dict(speeds=_list(args.speeds), speed_count=args.speed_count,
                torque_min_fraction=args.torque_min_fraction, torque_count=args.torque_count,
                torque_fractions=_list(args.torque_fractions), torques=_list(args.torques))


def _output(args, stem: str) -> tuple[Path | None, dict]:
    """The output folder (checked, created) and the checkpoint options of the study."""
    from ..io import FolderLock
    from ..studies.checkpoint import path_for
    from ..studies.validate import output_dir
    out = None if args.out is None else output_dir(args.out, "out")
    if out is not None:
        args.folder_lock = FolderLock(out)  # released when the command ends (see _options)
    resume = bool(args.resume or args.retry_failed)
    return out, dict(checkpoint=None if out is None else path_for(out, stem), resume=resume,
                     retry_failed=bool(args.retry_failed))


def _tell_checkpoint(df) -> None:
    from ..studies.sweeps import resume_stats
    st = resume_stats(df)
    if st is None:
        return
    if st.resume:
        print(f"cryothermal: {st.summary()}", file=sys.stderr)
    if st.write_error:
        print(f"cryothermal: warning: {st.write_error}; the points after it cannot be resumed",
              file=sys.stderr)


# ----------------------------------------------------------------------------- printing
def _cell(df_row, sym: str) -> str:
    from ..nomenclature import SYMBOLS
    v = df_row.get(sym)
    if v is None or not isinstance(v, (int, float)) or not math.isfinite(v):
        return "-"
    s = SYMBOLS.get(sym)
    return f"{s.to_display(v) if s else v:.4g}"


def print_table(df, cols: list[str], stream=None) -> None:
    """A compact table of a study in engineering units, failures listed below it."""
    from ..nomenclature import SYMBOLS
    stream = sys.stdout if stream is None else stream
    head = ["point", "status"] + cols
    units = ["", ""] + [SYMBOLS[c].display if c in SYMBOLS else "" for c in cols]
    rows = [[str(r["point"]), str(r["status"])] + [_cell(r, c) for c in cols] for _, r in df.iterrows()]
    w = [max(len(h), len(u), *(len(r[i]) for r in rows)) for i, (h, u) in enumerate(zip(head, units))]
    print("  ".join(h.rjust(x) for h, x in zip(head, w)), file=stream)
    print("  ".join(f"[{u}]".rjust(x) if u else "".rjust(x) for u, x in zip(units, w)), file=stream)
    for r in rows:
        print("  ".join(c.rjust(x) for c, x in zip(r, w)), file=stream)
    bad = df[df["status"] != "ok"]
    if len(bad):
        print(f"{len(bad)} of {len(df)} points did not solve:", file=stream)
        for _, r in bad.iterrows():
            print(f"  n = {r['n']:g} rpm, C_r = {r['C_r']:.4g} N m, f = {r['f_set']:.4g}: "
                  f"{r['status']}: {r['error']}", file=stream)


def _finish(df_or_dfs, out: Path | None, what: str) -> int:
    dfs = df_or_dfs if isinstance(df_or_dfs, list) else [df_or_dfs]
    if out is not None:
        print(f"wrote {what} to {out}", file=sys.stderr)
    if any(d.attrs.get("interrupted") for d in dfs):
        hint = "; run the same command with --resume to compute only the rest" if out is not None else ""
        print("cryothermal: interrupted; the tables hold the points computed so far "
              f"(the others have status 'interrupted'){hint}", file=sys.stderr)
        return EXIT_INTERRUPTED
    lost = sum(_lost_points(d) for d in dfs)
    if lost:
        print(f"cryothermal: error: {lost} points failed for a reason outside the model (lost by "
              f"the executor or an unexpected error; see the 'error' column); run the same command "
              f"with --resume to compute them again", file=sys.stderr)
        return 1
    return 0


def _lost_points(df) -> int:
    """Rows that failed for a reason that is not the model's (a worker lost, a bug)."""
    from ..errors import model_error_names
    if "error_type" not in df.columns:
        return 0
    failed = df[df["status"] == "failed"]
    return int((~failed["error_type"].isin(model_error_names())).sum())


def _write_study(df, out: Path, stem: str, figure_specs, case: str, fmt: str = "csv",
                 fig: dict | None = None, params=None, t0: float | None = None) -> None:
    from ..studies import figures as figs
    from ..studies.tables import counts, write_units
    from ..studies.validate import output_dir
    from ..table_formats import write_table
    output_dir(out / "figures", "out")
    write_table(df, out / f"{stem}.csv", fmt)
    write_units(list(df.columns), out / "units.csv")
    from ..provenance import study_times, write_provenance
    write_provenance(out, params, None if t0 is None else time.perf_counter() - t0, **study_times([df]))
    if counts(df)["ok"]:
        figs.write_figures([figs.draw(df, spec, "point", case, **(fig or {})) for spec in figure_specs],
                           out / "figures")


# ----------------------------------------------------------------------------- commands
@_options
def cmd_sweep_f(args) -> int:
    from ..studies import figures as figs
    from ..studies.defaults import F_COUNT
    from ..studies.sweeps import sweep_f
    _check_format(args)
    fig = figure_options(args)
    t0 = time.perf_counter()
    params = _params(args.params)
    g = _grid_sweep(args, F_COUNT)
    out, cp = _output(args, "sweep_f")
    with _executor(args) as ex:
        df = sweep_f(params, g["f"], f_min=g["f_min"], f_max=g["f_max"], f_count=g["f_count"],
                     points=g["points"], executor=ex, progress=args.progress, **cp)
    _tell_checkpoint(df)
    if args.json:
        print_json({"case": params.case.name, "study": "sweep_f", **table_json(df)})
    else:
        print(f"f sweep of '{params.case.name}'")
        print_table(df, ["n", "C_r", "f", "p_sc", "T_dew", "T_cs", "T_sc", "P_comp", "CLF"])
    if out is not None:
        _write_study(df, out, "sweep_f", figs.SWEEP_FIGURES, "", args.format, fig, params, t0)
    return _finish(df, out, f"sweep_f.{_SUFFIX[args.format]}, units.csv, provenance.json and figures/")


@_options
def cmd_map(args) -> int:
    from ..studies import figures as figs
    from ..studies.sweeps import operating_map
    _check_format(args)
    fig = figure_options(args)
    t0 = time.perf_counter()
    params = _params(args.params)
    grid = _grid_map(args)
    out, cp = _output(args, "map")
    with _executor(args) as ex:
        df = operating_map(params, **grid, f=args.f, executor=ex, progress=args.progress, **cp)
    _tell_checkpoint(df)
    if args.json:
        print_json({"case": params.case.name, "study": "map", **table_json(df)})
    else:
        print(f"operating map of '{params.case.name}'")
        print_table(df, ["C_r", "P_engine", "p_pcd", "T_sc", "m_ox", "T_3", "p_sc", "g_eox", "g_iox",
                         "m_de", "P_comp", "CLF"])
    if out is not None:
        _write_study(df, out, "map", figs.MAP_FIGURES, "", args.format, fig, params, t0)
    return _finish(df, out, f"map.{_SUFFIX[args.format]}, units.csv, provenance.json and figures/")


@_options
def cmd_report(args) -> int:
    from ..studies.defaults import REPORT_F_COUNT
    from ..studies.report import CHECKPOINT, figures_ahead, make_variant, run_studies, write_report
    _check_format(args)
    fig = figure_options(args)
    params = _params(args.params)
    variant = _variant(args)
    if variant is not None and args.variant:
        make_variant(params, variant)  # changes the user asked for must hold
    kw = dict(variant=variant, **_grid_sweep(args, REPORT_F_COUNT), **_grid_map(args))
    out, cp = _output(args, CHECKPOINT)
    from ..phases import mark
    mark("parameters")
    with _executor(args) as ex:
        # the figures of the tables already complete are drawn here while the workers compute the rest
        ahead = figures_ahead(ex, **fig)
        try:
            res = run_studies(params, executor=ex, progress=args.progress,
                              on_table=None if ahead is None else ahead.on_table, **kw, **cp)
            _tell_checkpoint(next(iter(res.tables.values())))
            path = write_report(out, res, executor=ex, ahead=ahead, table_format=args.format, **fig)
        finally:
            if ahead is not None:
                ahead.close()
    from ..studies.claims import headline, headline_both
    claims = res.claims()
    calibrated = res.claims_calibrated()
    if args.json:
        print_json({"case": params.case.name, "report": str(path), "seconds": res.seconds,
                    "headline": headline(claims), "claims": [_claim_json(c) for c in claims],
                    "claims_calibrated": [_claim_json(c) for c in calibrated],
                    "co2_vle": params.co2_vessel.co2_vle})
        return _finish(list(res.tables.values()), out, "report.html, the tables, claims.csv and figures/")
    print(f"report of '{params.case.name}': {path}  ({res.seconds:.1f} s of studies)")
    width = max(len(c.id) for c in claims)
    for c in claims:
        print(f"  {c.id:<{width}}  {c.verdict:<14}  {c.kind:<10}  {c.value}")
    print(headline(claims))
    if calibrated:
        print(headline_both(claims, calibrated))
    print(f"CO2-O2 equilibrium of the CO2 vessel: {params.co2_vessel.co2_vle} (both at the design "
          f"points in co2_vle.csv)")
    return _finish(list(res.tables.values()), out, "report.html, the tables, claims.csv and figures/")


def _claim_json(c) -> dict:
    """A claim as JSON: its id, verdict, kind, the paper's statement and the model's value."""
    return {"id": c.id, "verdict": c.verdict, "holds": c.verdict == "holds", "kind": c.kind,
            "statement": c.statement, "value": c.value, "note": c.note}


# ----------------------------------------------------------------------------- parsers
def _common(p, out_required: bool = False) -> None:
    params_arg(p)
    if out_required:
        p.add_argument("--out", required=True, help="output directory (created if needed)")
    else:
        p.add_argument("--out", default=None,
                       help="directory (created if needed) for the table (in --format; units in "
                            "units.csv beside it), provenance.json and the figures")
    p.add_argument("--workers", default=None,
                   help="number of processes computing points (default: one per core; 1 = serial)")
    p.add_argument("--executor", choices=("process", "dask"), default=None,
                   help="where points are computed: a local process pool (default) or a Dask cluster")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a Dask scheduler, e.g. tcp://10.0.0.5:8786 (implies --executor dask; "
                        "without it --executor dask starts a local cluster of --workers processes)")
    figure_args(p)
    progress_args(p)
    p.add_argument("--resume", action="store_true",
                   help="reuse the points of the checkpoint in --out computed with the same parameters "
                        "and compute only the rest (every run keeps its points there as they finish)")
    p.add_argument("--retry-failed", action="store_true",
                   help="with --resume (implied), also compute again the points that failed")


def figure_args(p) -> None:
    """``--figure-format`` and ``--dpi`` of the commands that draw figures."""
    from ..studies.defaults import FIGURE_DPI as DPI
    from ..studies.defaults import FIGURE_FORMATS as FORMATS
    p.add_argument("--figure-format", choices=FORMATS, default="png", type=str.lower,
                   help="file format of the figures (default png; svg and pdf are vector)")
    p.add_argument("--dpi", default=str(DPI), help=f"resolution of raster figures [dots per inch] "
                                                   f"(default {DPI}, 50 to 1200)")


def figure_options(args) -> dict:
    """``fmt`` and ``dpi`` of the figures, checked (one line on a bad ``--dpi``)."""
    dpi = as_number("--dpi", args.dpi)
    if not (dpi == int(dpi) and 50 <= dpi <= 1200):
        raise InputError(f"--dpi {args.dpi}: must be a whole number from 50 to 1200")
    return {"fmt": args.figure_format, "dpi": int(dpi)}


def _check_format(args) -> None:
    """A Parquet or NetCDF table needs its libraries: say so before any point is computed."""
    check_format(args)


def _format_arg(p) -> None:
    format_arg(p, "the table")


def _sweep_args(p, f_count_default: int) -> None:
    g = p.add_argument_group("f grid")
    g.add_argument("--f-min", default="1.05", help="lowest f (default 1.05)")
    g.add_argument("--f-max", default="2.0", help="highest f (default 2.0)")
    g.add_argument("--f-count", default=None, help=f"number of f values (default {f_count_default})")
    g.add_argument("--f", dest="f", default=None,
                   help="explicit f values, comma-separated (overrides the range)")
    g.add_argument("--points", default=None,
                   help="design points of the sweep, comma-separated: min_power, max_power, "
                        "average_power, rated (default min_power,max_power)")


def _map_args(p) -> None:
    g = p.add_argument_group("map grid")
    g.add_argument("--speeds", default=None,
                   help="engine speeds [rpm], comma-separated (default: the engine map's tabulated speeds)")
    g.add_argument("--speed-count", default=None,
                   help="number of speeds evenly spaced over the engine's range")
    g.add_argument("--torque-min-fraction", default=None,
                   help="lowest torque as a fraction of C_max(n) (default: the engine map's lowest load, "
                        "0.1; points below the mission's 2.5 kW useful are computed and marked)")
    g.add_argument("--torque-count", default="8", help="number of torque levels per speed (default 8)")
    g.add_argument("--torque-fractions", default=None,
                   help="explicit torque fractions of C_max(n), comma-separated")
    g.add_argument("--torques", default=None,
                   help="explicit torques [N m], the same at every speed (points outside the map fail)")


def variant_help() -> str:
    """The variant's changes as the report's help lists them (from defaults.PAPER_VARIANT_CHANGES)."""
    from ..studies.defaults import PAPER_VARIANT_CHANGES, changes_text
    return changes_text(PAPER_VARIANT_CHANGES)


def add_parser(subparsers) -> None:
    """Add the ``sweep-f``, ``map`` and ``report`` subcommands."""
    from ..studies.defaults import F_COUNT, REPORT_F_COUNT
    s = subparsers.add_parser("sweep-f", help="f sweep at the minimum- and maximum-power points (Figs 6-8)",
                              description="Sweep the compressor mass flow coefficient f at the minimum- "
                                          "and maximum-power design points.")
    _common(s)
    _format_arg(s)
    json_arg(s, "the table (its units and rows)")
    _sweep_args(s, F_COUNT)
    s.set_defaults(func=cmd_sweep_f)
    m = subparsers.add_parser("map", help="operating map: curves of constant speed over torque (Figs 9-19)",
                              description="Curves of constant engine speed over torque.")
    _common(m)
    _format_arg(m)
    json_arg(m, "the table (its units and rows)")
    _map_args(m)
    m.add_argument("--f", dest="f", default=None,
                   help="compressor mass flow coefficient (default: the parameter set's)")
    m.set_defaults(func=cmd_map)
    r = subparsers.add_parser("report", help="both studies for the design case and the variant, claims, HTML",
                              description="Run the f sweep and the operating map for the parameter set "
                                          "and for the paper's variant, evaluate the claims R1-R11, write "
                                          "DIR/report.html, the tables and the figures. The variant's "
                                          "changes: " + variant_help() + ". The map of our second "
                                          "variant (also setpoints.g_sox=0.15, not the paper's) is "
                                          "computed too, to show what R9 would take.")
    _common(r, out_required=True)
    format_arg(r, "the study tables")
    json_arg(r, "the claims and their verdicts")
    _sweep_args(r, REPORT_F_COUNT)
    _map_args(r)
    r.add_argument("--variant", action="append", default=None, metavar="SECTION.KEY=VALUE",
                   help="change of the variant's parameters, added to the default changes "
                        "(repeatable), e.g. setpoints.p_so=2.5e5")
    r.add_argument("--no-variant", action="store_true", help="do not compute the variant")
    r.set_defaults(func=cmd_report)


__all__ = ["add_parser", "print_table", "progress_args"]
