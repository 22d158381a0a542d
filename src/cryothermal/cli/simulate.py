"""``cryothermal simulate``: run a scenario in time and write its results.

::

    cryothermal simulate SCENARIO.toml --out DIR
    cryothermal simulate torque_step --out DIR          # a shipped example by name
    cryothermal simulate --list                         # the shipped examples

The results (:meth:`cryothermal.simulation.SimulationResult.write`):
``timeseries.csv`` (SI, one column per symbol), ``units.csv``,
``stationary.csv`` (stationary state before and after), ``events.csv``,
``summary.json`` and ``plots/*.png``; with ``--format parquet`` or ``netcdf`` the time series is
``timeseries.parquet`` or ``timeseries.nc`` instead, its units inside.  ``--params FILE`` runs
the scenario on that parameter set instead of the scenario's own; ``--json`` prints the run's
summary (``summary.json``) as the one output on stdout.  A run that stops early (the engine
stalls, the plant leaves the model's domain) writes its data up to that time
and ends with a one-line error and status 2.
"""

from __future__ import annotations

import argparse
import math
import sys


def _positive(name):
    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got '{text}'") from None
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"{name} must be positive and finite, got '{text}'")
        return v
    return conv


def add_parser(subparsers) -> None:
    """Add the ``simulate`` subcommand to the CLI's subparsers."""
    p = subparsers.add_parser("simulate", help="time-domain simulation of a scenario (TOML)",
                              description="Run a scenario in time from its stationary initial state "
                                          "and write the time series, plots and stationary states.")
    p.add_argument("scenario", nargs="?", help="scenario file (TOML) or the name of a shipped example")
    p.add_argument("--out", default=None, help="output directory (default: ./simulation-<name>)")
    from .options import format_arg, json_arg, params_arg
    params_arg(p, "parameter file (TOML) to run the scenario on, instead of the scenario's own "
                  "[scenario] parameters (its [overrides] still apply)")
    p.add_argument("--list", action="store_true", help="list the shipped example scenarios and exit")
    from ..solvers.integrators import METHODS
    p.add_argument("--method", choices=METHODS, default=None, type=str.lower,
                   help="integrator (default: the scenario's)")
    p.add_argument("--duration", type=_positive("--duration"), default=None,
                   help="simulated time [s] (default: the scenario's)")
    p.add_argument("--dt", type=_positive("--dt"), default=None,
                   help="time step of rk4/milne [s] (default: the scenario's)")
    p.add_argument("--rtol", type=_positive("--rtol"), default=None,
                   help="relative tolerance of the adaptive integrators")
    p.add_argument("--output-interval", type=_positive("--output-interval"), default=None,
                   help="time between rows of the time series [s]")
    p.add_argument("--lox-valve", choices=("on_off", "average"), default=None,
                   help="LOX valve: discrete on/off or its time average (default: the scenario's)")
    p.add_argument("--no-plots", action="store_true", help="do not write the plots")
    from .studies import figure_args
    figure_args(p)
    p.add_argument("--t-window", default=None, metavar="T0,T1",
                   help="time window of the plots [s], e.g. 5,20 (default: the whole run)")
    p.add_argument("--resume", action="store_true",
                   help="go on from where an interrupted or killed run of the same scenario into the "
                        "same --out folder stopped (its saved chunks and state)")
    format_arg(p, "the time series (timeseries.csv, .parquet or .nc)")
    json_arg(p, "the run's summary (as summary.json)")
    from .options import progress_args
    progress_args(p)
    p.set_defaults(func=cmd_simulate)


#: the option that sets each scenario entry (for messages)
OPTION_NAMES = {"method": "--method", "rtol": "--rtol", "time_steps": "--dt", "duration": "--duration",
                "output_interval": "--output-interval", "max_step": "max_step"}


def cmd_simulate(args) -> int:
    from ..errors import InputError
    from ..simulation import simulate
    from ..solvers.dynamic import SimulationStopped

    if args.list:
        return _list_examples()
    if not args.scenario:
        raise InputError("simulate needs a scenario file or example name (or --list)")
    sc = _scenario(args)
    out = f"simulation-{_slug(sc.name)}" if args.out is None else args.out
    plots = False if args.no_plots else _plot_options(args, sc.plots)
    from .options import check_format
    check_format(args)
    lock = take_folder(out)
    try:
        res = simulate(sc, progress=args.progress, out_dir=out, resume=args.resume,
                       plots=plots)
    except KeyboardInterrupt:
        print(f"cryothermal: interrupted; the time series up to the last saved chunk is in "
              f"{out}/timeseries.parts; run the same command with --resume to go on from there",
              file=sys.stderr)
        return 130
    finally:
        lock.release()
    files = _timeseries_format(res, out, args.format)
    last = res.data.index[-1]
    if args.json:
        from .options import print_json
        print_json({**res.summary(), "out": str(out), "files": [str(f) for f in files]})
        if res.status != "completed":
            raise SimulationStopped(f"{res.message}; the data up to t = {last:g} s are in {out}",
                                    float(last))
        return 0
    _print_summary(res, sc, out, files)
    if res.status != "completed":
        raise SimulationStopped(f"{res.message}; the data up to t = {last:g} s are in {out}", float(last))
    return 0


def _list_examples() -> int:
    """``simulate --list``: every example scenario, its duration and what it shows."""
    from ..experiments import example_names, example_path, load_scenario
    for name in example_names():
        sc = load_scenario(example_path(name))
        print(f"{name:<14} {sc.duration:>8g} s  {sc.description or sc.name}")
    return 0


def _scenario(args):
    """The scenario of `args`, with the changes of the command line's options (late ones warned of)."""
    from ..experiments import load_scenario
    sc = load_scenario(args.scenario)
    changes = {}
    if args.params is not None:
        from pathlib import Path

        from .options import load_params
        load_params(args.params)  # a bad file is refused now, with the loader's message
        changes["parameters"] = Path(args.params)
    if args.duration is not None:
        changes["duration"] = args.duration
    if args.lox_valve is not None:
        changes["lox_valve"] = args.lox_valve
    solver = {}
    if args.method is not None:
        solver["method"] = args.method
    if args.dt is not None:
        solver["time_steps"] = args.dt
    if args.rtol is not None:
        solver["rtol"] = args.rtol
    if args.output_interval is not None:
        solver["output_interval"] = args.output_interval
    if solver:
        changes["solver"] = solver
    if changes:
        sc = sc.replace(labels=OPTION_NAMES, **changes)
    for w in sc.late_changes():
        print(f"cryothermal: warning: {w}", file=sys.stderr)
    return sc


def _print_summary(res, sc, out, files: list) -> None:
    """The summary of a run the command prints (without ``--json``)."""
    last = res.data.index[-1]
    st = res.trajectory.stats
    print(f"cryothermal simulate: '{sc.name}' - {res.status} at t = {last:g} s "
          f"({st.get('method')}, {st.get('n_steps')} steps, {st.get('n_eval')} model evaluations, "
          f"{res.wall_time:.1f} s)")
    for w in st.get("warnings", []):
        print(f"  warning: {w}")
    n_sw = sum(1 for e in res.trajectory.events if e.kind.startswith("vlox"))
    if n_sw:
        print(f"  LOX valve switched {n_sw} times")
    if res.end is not None:
        err = res.settling_error()
        worst = max(err, key=lambda k: abs(err[k]))
        print(f"  end state vs the stationary solution for the final inputs: largest relative "
              f"difference {abs(err[worst]):.2e} ({worst}); {settling_verdict(abs(err[worst]))}")
    else:
        print(f"  {res.end_note}")
    if st.get("method") == "milne" and st.get("milne_error_max", 0.0) > 1e-4:
        print(f"  warning: Milne's error estimate reached {st['milne_error_max']:.1e} (relative): the "
              f"method is weakly unstable on the plant's damped modes; use rk4 or bdf for this run")
    print(f"  wrote {len(files)} files to {out}")


def _timeseries_format(res, out: str, fmt: str) -> list:
    """The run's files, its time series rewritten in `fmt` (parquet, netcdf) in place of the CSV."""
    from pathlib import Path
    files = list(res.files)
    csv = Path(out) / "timeseries.csv"
    if fmt == "csv" or not csv.exists():
        return files
    if fmt == "netcdf":
        from ..xarray_io import write_netcdf
        new = write_netcdf(res, Path(out) / "timeseries.nc")
    else:
        from ..table_formats import write_parquet
        df = res.data.rename_axis("t").reset_index()
        new = write_parquet(df, Path(out) / "timeseries.parquet", {"t": "s", **res.units})
    csv.unlink()
    return [new] + [f for f in files if Path(f) != csv]


def take_folder(out: str):
    """Check and lock the output folder `out` before a run (not after it); returns the lock."""
    from ..errors import InputError
    from ..io import FolderLock
    from ..studies.validate import output_dir
    try:
        output_dir(out, "out")
        return FolderLock(out)
    except InputError as exc:
        raise InputError(f"--out: {exc}") from None


#: relative difference of the end state from the stationary solution below which a run has settled
SETTLED = 1e-3


def settling_verdict(worst: float) -> str:
    """Whether the end state's difference from the final stationary state matters, in words."""
    if worst <= SETTLED:
        return f"settled (below {SETTLED:g})"
    return (f"not settled yet (above {SETTLED:g}): expected for a short run, since the CO2 vessel's "
            f"temperature is the plant's slowest mode, with a time constant of hours (about 30 h with "
            f"the design vessel); simulate longer to reach the new stationary state")


def _plot_options(args, scenario_plots: bool):
    """The plots' options (format, dpi, time window), or False if the scenario writes none."""
    from ..errors import InputError, as_number
    from .studies import figure_options
    opts = figure_options(args)
    if args.t_window is not None:
        parts = [t for t in args.t_window.replace(";", ",").split(",") if t.strip()]
        if len(parts) != 2:
            raise InputError(f"--t-window {args.t_window}: give two times T0,T1 [s]")
        t0, t1 = (as_number("--t-window", t.strip()) for t in parts)
        if not t1 > t0:
            raise InputError(f"--t-window {args.t_window}: the end must be after the start")
        opts["t_window"] = (t0, t1)
    return opts if scenario_plots else False


def _slug(name: str) -> str:
    keep = "".join(c if c.isalnum() else "-" for c in name.lower())
    while "--" in keep:
        keep = keep.replace("--", "-")
    return keep.strip("-")[:40] or "run"
