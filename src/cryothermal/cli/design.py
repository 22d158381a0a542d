"""``cryothermal design``: from a mission to the lightest (or smallest) plant at its depth.

::

    cryothermal design design --depth 6000 --out design-6000
    cryothermal design design --depth 0 --pareto depth --out design-front
    cryothermal design MISSION.toml --depth 6000 --objective volume --design my_design.toml
    cryothermal design design --depth 6000 --out design-6000 --resume   # after an interruption

Writes the report, tables, figures and the best design's parameter file
(:func:`cryothermal.design.report.write_design`); the evaluations are kept in
``DIR/checkpoint.jsonl`` as they finish, and ``--resume`` computes none of them again.
"""

from __future__ import annotations


def add_parser(subparsers) -> None:
    """Add the ``design`` subcommand to the CLI's subparsers."""
    p = subparsers.add_parser("design", help="the lightest plant that flies a mission at its depth",
                              description="Optimise the plant's set points, exchangers, compressor, "
                                          "insulation, vessel material and reactant margins for a mission "
                                          "(differential evolution on the quasi-static mission), re-fly the "
                                          "best in time and write the report.")
    p.add_argument("mission", help="mission file (TOML) or the name of a shipped mission")
    p.add_argument("--depth", required=True,
                   help="rating depth of the vessels [m]; 0: inside a pressure hull")
    p.add_argument("--objective", default="mass", help="mass (default) or volume")
    p.add_argument("--pareto", default=None, help="also a Pareto front of mass against 'depth' or 'energy'")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output directory (default: ./design-<mission>-<depth>)")
    p.add_argument("--resume", action="store_true",
                   help="reuse the evaluations an interrupted run of the same problem left in --out")
    p.add_argument("--design", default=None,
                   help="TOML file with a [design] section (fixed variables, bounds)")
    p.add_argument("--workers", default=None,
                   help="number of processes evaluating designs (default: one per core; 1 = serial)")
    p.add_argument("--executor", choices=("process", "dask"), default=None,
                   help="where designs are evaluated: a local process pool (default) or a Dask cluster")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a Dask scheduler (implies --executor dask)")
    p.add_argument("--maxiter", default=None, help="generations of differential evolution (default 10)")
    p.add_argument("--no-verify", dest="verify", action="store_false",
                   help="skip re-flying the best design in time")
    from .options import format_arg, json_arg, params_arg, progress_args
    params_arg(p, "parameter file (TOML; default: the mission's, the design case)")
    json_arg(p, "the headline figures")
    format_arg(p)
    progress_args(p)
    p.set_defaults(func=cmd_design)


def _int(value, option: str, lo: int, hi: int) -> int:
    from ..errors import InputError
    try:
        v = int(str(value))
    except ValueError:
        v = None
    if v is None or not lo <= v <= hi:
        raise InputError(f"{option} = {value!r} is not allowed; allowed an integer in [{lo}, {hi}]")
    return v


def cmd_design(args) -> int:
    from ..errors import InputError
    from ..progress import ProgressBar
    if args.progress not in ("auto", "always", "never"):
        raise InputError(f"--progress = {args.progress!r} is not allowed; allowed: auto, always, never")
    ProgressBar.check(args.progress)
    if args.objective not in ("mass", "volume"):
        raise InputError(f"--objective = {args.objective!r} is not allowed; allowed: mass, volume")
    if args.pareto not in (None, "depth", "energy"):
        raise InputError(f"--pareto = {args.pareto!r} is not allowed; allowed: depth, energy")
    try:
        depth = float(args.depth)
    except ValueError:
        raise InputError(f"--depth = {args.depth!r} is not a number; allowed 0 or a depth in metres") \
            from None
    from ..design import load_design, optimise
    from ..design.report import write_design
    from ..missions import load_mission
    from .simulate import _slug, take_folder
    m = load_mission(args.mission)
    spec = load_design(args.design) if args.design else {"fixed": {}, "bounds": {}}
    out = f"design-{_slug(m.name)}-{depth:g}m" if args.out is None else args.out
    kw = {}
    if args.maxiter is not None:
        kw["maxiter"] = _int(args.maxiter, "--maxiter", 1, 1000)
    from .studies import _executor
    executor = _executor(args)
    lock = take_folder(out)
    try:
        res = optimise(m, depth, objective=args.objective, pareto_kind=args.pareto, params=args.params,
                       fixed=spec["fixed"], bounds=spec["bounds"], out_dir=out, resume=args.resume,
                       executor=executor, progress=args.progress, verify_design=args.verify, **kw)
        files = write_design(res, out, args.format)
    finally:
        executor.close()
        lock.release()
    if args.json:
        import json

        from ..design.report import summary_data
        print(json.dumps(summary_data(res), indent=2))
        return 0
    print(res.summary())
    print(f"  wrote {len(files)} files to {out}; the best design's parameters: {out}/design_params.toml "
          f"(load it with --params)")
    return 0
