"""``cryothermal linearize``: the linear plant, its modes and loop margins at one point.

::

    cryothermal linearize --speed 3000 --torque 43.2 [--f 1.3] [--open-loop] [--out DIR] [--json]
    cryothermal linear-report --out DIR [--speeds 1500,3000] [--torque-count 4] [--resume]

Prints the modes (eigenvalues, time constants, damping, main states) and the
margins of the five loops (each cut at its actuator, the others closed); with
``--json`` one JSON object instead (SI, time in seconds); with ``--out DIR``
the matrices, modes and margins as CSV with units, a Bode figure and the JSON.
"""

from __future__ import annotations


def add_parser(subparsers) -> None:
    """Add the ``linearize`` subcommand."""
    p = subparsers.add_parser("linearize", help="linear plant, modes and loop margins at one point",
                              description="Linearise the 12-state model at a stationary point "
                                          "(LOX valve by its averaged model).")
    p.add_argument("--speed", default=None, help="engine speed [rpm] (default: maximum-power point)")
    p.add_argument("--torque", default=None, help="load torque [N m] (default: maximum-power point)")
    p.add_argument("--f", default=None, help="compressor mass flow coefficient (> 1)")
    p.add_argument("--open-loop", action="store_true",
                   help="inputs are the five actuators and the disturbances (controllers cut)")
    from .options import format_arg, json_arg, params_arg
    params_arg(p)
    p.add_argument("--out", default=None, help="folder (created if needed) for the matrices, modes and "
                                               "margins tables, the Bode figure and linear.json")
    format_arg(p, "the matrices, modes and margins")
    json_arg(p, "the modes and margins (SI, time in s)")
    p.set_defaults(func=cmd_linearize)
    add_report_parser(subparsers)


def cmd_linearize(args) -> int:
    from ..analysis.loops import format_loops, loops
    from ..analysis.modes import format_modes, modes
    from ..analysis.outputs import as_json, write_files
    from .options import check_format
    from .point import solve_point
    check_format(args)
    lock = None
    if args.out:
        from .simulate import take_folder
        lock = take_folder(args.out)  # the folder checked and locked before any computing
    try:
        model, point = solve_point(args)
        ls = loops(model, point)
        lin = ls.open if args.open_loop else ls.closed
        ms = modes(lin.sys)
        files = write_files(lin, ms, ls, args.out, args.format) if args.out else []
    finally:
        if lock is not None:
            lock.release()
    if args.json:
        from .options import print_json
        print_json(as_json(lin, ms, ls))
        return 0
    v = point.values
    kind = "open loop (actuators as inputs)" if args.open_loop else "closed loop"
    print(f"cryothermal linearize: {kind} at n = {v['n']:g} rpm, C_r = {v['C_r']:.4g} N m, "
          f"f = {v['f']:.4g}; LOX valve by its averaged model")
    print(f"  {len(lin.states)} states, {len(lin.inputs)} inputs, {len(lin.outputs)} outputs; "
          f"Jacobian columns change by at most {lin.agreement:.1e} (relative) when the steps are halved")
    print("modes (slowest first):")
    print(format_modes(ms))
    print("loops, each cut at its actuator with the others closed:")
    print(format_loops(ls))
    print(f"  check: the open-loop plant closed by the five commands against the closed-loop A: "
          f"largest scaled difference {ls.consistency:.1e} (at {ls.consistency_at}; the open-loop "
          f"plant does not see the actuators' rates)")
    if files:
        print(f"  wrote {len(files)} files to {args.out}")
    return 0


def add_report_parser(subparsers) -> None:
    """Add the ``linear-report`` subcommand."""
    p = subparsers.add_parser("linear-report", help="linear analysis over the map, gain schedule, "
                                                    "sensitivities: HTML report")
    p.add_argument("--out", default="linear", help="output folder (default: ./linear)")
    from .options import format_arg, params_arg
    params_arg(p)
    format_arg(p)
    p.add_argument("--speeds", default=None, help="engine speeds of the map [rpm], comma-separated")
    p.add_argument("--torque-count", type=int, default=4, help="torques per speed (default 4)")
    p.add_argument("--workers", default=None, help="worker processes (default: one per core)")
    p.add_argument("--resume", action="store_true", help="reuse the map points of the checkpoint in --out")
    p.add_argument("--retry-failed", action="store_true", help="with --resume, recompute failed points")
    from .options import progress_args
    progress_args(p)
    # the local process pool only (the executor helper of the studies reads these two)
    p.set_defaults(func=cmd_linear_report, executor=None, scheduler=None)


def cmd_linear_report(args) -> int:
    from .studies import _options
    return _options(_linear_report)(args)


def _linear_report(args) -> int:
    import time

    from ..parameters import load_parameters
    from ..provenance import write_provenance
    from ..studies.linear_report import linear_report
    from .options import check_format
    from .studies import _executor, _list
    check_format(args)
    t0 = time.perf_counter()
    # the folder checked and locked before any computing, as for the other studies
    from ..io import FolderLock
    from ..studies.validate import output_dir
    args.folder_lock = FolderLock(output_dir(args.out, "out"))  # released by _options
    params = load_parameters(args.params)
    path = linear_report(args.out, params, speeds=_list(args.speeds),
                         torque_count=args.torque_count, executor=_executor(args), resume=args.resume,
                         retry_failed=args.retry_failed, progress=args.progress, table_format=args.format)
    write_provenance(path.parent, params, time.perf_counter() - t0)
    print(f"cryothermal linear-report: wrote {path} (and provenance.json)")
    return 0
