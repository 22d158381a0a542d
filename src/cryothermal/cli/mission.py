"""``cryothermal mission``: a whole AUV mission in time, its vessels, masses and specific energy.

::

    cryothermal mission MISSION.toml --out DIR
    cryothermal mission MISSION.toml --out DIR --resume   # after an interruption or a kill
    cryothermal mission design --out DIR        # a shipped mission by name
    cryothermal mission --list                  # the shipped missions

Writes the report, tables and figures of :func:`cryothermal.missions.report.write_mission`.
A mission that ends early (LOX or fuel exhausted, a limit of the plant) still
writes everything up to that time and says why.  While it runs, the rows of its runs are kept
in ``DIR/mission.parts`` in chunks with their restart states; ``--resume`` goes on from them.
``--params FILE`` runs the mission on that parameter set instead of its own ``[mission]
parameters``; ``--format`` writes the tables as CSV, Parquet or NetCDF; ``--json`` prints the
mission's summary (``summary.json``) as the one output on stdout.
"""

from __future__ import annotations


def add_parser(subparsers) -> None:
    """Add the ``mission`` subcommand to the CLI's subparsers."""
    p = subparsers.add_parser("mission", help="a whole AUV mission: inventories, vessels, specific energy",
                              description="Run a mission (TOML legs of useful power, depth, sea water) in "
                                          "time, size its vessels and machinery, and judge the paper's R12.")
    p.add_argument("mission", nargs="?", help="mission file (TOML) or the name of a shipped mission")
    p.add_argument("--out", default=None, help="output directory (default: ./mission-<name>)")
    p.add_argument("--list", action="store_true", help="list the shipped missions and exit")
    from .options import format_arg, json_arg, params_arg, progress_args
    params_arg(p, "parameter file (TOML) to run the mission on, instead of the mission's own "
                  "[mission] parameters")
    progress_args(p)
    format_arg(p)
    json_arg(p, "the mission's summary (as summary.json: SI, energies in J)")
    p.add_argument("--resume", action="store_true",
                   help="go on from where an interrupted or killed run of the same mission into --out "
                        "stopped (its runs' rows are kept in DIR/mission.parts as they are computed)")
    p.set_defaults(func=cmd_mission)


def cmd_mission(args) -> int:
    from ..errors import InputError
    from ..missions import example_names, load_mission
    from .simulate import _slug, take_folder

    if args.list:
        for name in example_names():
            m = load_mission(name)
            print(f"{name:<8} {m.duration / 3600:>7.3g} h {m.E_useful / 3.6e6:>7.4g} kWh  "
                  f"{m.description or m.name}")
        return 0
    if not args.mission:
        raise InputError("mission needs a mission file or the name of a shipped mission (or --list)")
    m = load_mission(args.mission)
    if args.params is not None:
        import dataclasses
        from pathlib import Path

        from .options import load_params
        load_params(args.params)  # a bad file is refused now, with the loader's message
        m = dataclasses.replace(m, parameters=Path(args.params))
    from .options import check_format
    check_format(args)
    out = f"mission-{_slug(m.name)}" if args.out is None else args.out
    lock = take_folder(out)
    from ..missions.report import evaluate, summary, write_mission
    from ..missions.run import finish_parts, run_mission
    progress = {"auto": None, "always": True, "never": False}[args.progress]
    try:
        res = run_mission(m, progress=progress, out_dir=out, resume=args.resume)
        ev = evaluate(res)
        files = write_mission(res, out, ev, table_format=args.format)
        finish_parts(out)  # the mission's files are written: its runs' chunks are no longer needed
    finally:
        lock.release()
    if args.resume:
        import sys

        from ..missions.run import PARTS
        said = [f"run {k} at t = {sim.trajectory.stats['resumed_at']:g} s"
                for k, sim in enumerate(res.sims, 1) if "resumed_at" in sim.trajectory.stats]
        print(f"cryothermal: resumed from {out}/{PARTS}: " + ("; ".join(said) if said else
              "nothing to resume, every run computed"), file=sys.stderr)
    if args.json:
        from .options import print_json
        print_json({**summary(res, ev), "out": str(out), "files": [str(f) for f in files]})
        return 0
    _print(res, ev)
    print(f"  wrote {len(files)} files to {out}")
    return 0


def _print(res, ev) -> None:
    f, m = res.final, res.mission
    print(f"cryothermal mission: '{m.name}' - {res.status} at t = {res.t_end / 3600:.4g} h of "
          f"{m.duration / 3600:.4g} h (run {res.wall_time:.1f} s)")
    if res.reason:
        print(f"  ended early: {res.reason}")
    print(f"  useful energy {f['E_useful'] / 3.6e6:.1f} kWh of {m.E_useful / 3.6e6:.1f} kWh asked; engine "
          f"{f['E_engine'] / 3.6e6:.1f} kWh, compressor {f['E_comp'] / 3.6e6:.1f} kWh")
    print(f"  fuel burnt {f['M_fuel_burnt']:.1f} of {m.M_fuel0:g} kg, LOX evaporated {f['M_ox_evap']:.1f} of "
          f"{m.M_lox0:g} kg, CO2 stored {f['M_co2_stored']:.1f} kg, water {f['M_H2O']:.1f} kg, "
          f"p_sc max {res.data['p_sc'].max() / 1e5:.2f} bar")
    print(f"  LOX evaporated by the heat leak {f['M_lox_leak']:.1f} kg (drawn by the engine), boiled off "
          f"while stopped {f['M_lox_vented']:.1f} kg; boil-off of a stopped plant "
          f"{res.summary()['m_boiloff_idle'] * 86400:.1f} kg/day")
    for mat, by in ev["systems"].items():
        a, b = by["atmosphere"], by["depth"]
        print(f"  {mat:<10} atmosphere {a['M_system']:7.0f} kg {a['e_system']:6.0f} Wh/kg | {b['rating']:>7} "
              f"{b['M_system']:7.0f} kg {b['e_system']:6.0f} Wh/kg  (reactants {a['e_reactants']:.0f} Wh/kg)")
    c = ev["claim"]
    print(f"  R12: {c.verdict} - {c.value}")
