"""Command line of the robustness study: ``cryothermal robustness --out DIR``."""

from __future__ import annotations

import sys
import time

from .studies import _common, _executor, _finish, _list, _options, _output, _params, _tell_checkpoint

#: stem of the study's checkpoint in its output folder
CHECKPOINT = "robustness"


@_options
def cmd_robustness(args) -> int:
    from ..studies.robustness import GRID, run_robustness
    from ..studies.robustness_report import write_robustness
    from ..studies.validate import count
    from .options import check_format
    from .studies import figure_options
    check_format(args)
    fig = figure_options(args)
    t0 = time.perf_counter()
    params = _params(args.params)
    grid = dict(GRID)
    if args.f is not None:
        grid["f"] = tuple(_list(args.f))
    if args.speeds is not None:
        grid["speeds"] = tuple(_list(args.speeds))
    if args.torque_count is not None:
        grid["torque_count"] = count("torque_count", args.torque_count, "number of torque levels", 3)
    out, cp = _output(args, CHECKPOINT)
    with _executor(args) as ex:
        res = run_robustness(params, args.samples, args.seed, grid=grid, executor=ex, progress=args.progress,
                             **cp)
    _tell_checkpoint(res.points)
    path = write_robustness(out, res, **fig, table_format=args.format)
    from ..provenance import study_times, write_provenance
    write_provenance(out, params, time.perf_counter() - t0, **study_times([res.points]))
    if args.json:
        from .options import print_json
        print_json({"case": params.case.name, "report": str(path), "samples": len(res.samples),
                    "seed": res.seed, "seconds": res.seconds, "interrupted": bool(res.interrupted),
                    "claims": res.claims.to_dict(orient="records")})
        if res.interrupted:
            print("cryothermal: interrupted", file=sys.stderr)
        return _finish(res.points, out, "robustness.html, the tables, provenance.json and figures/")
    print(f"robustness of '{params.case.name}': {path}  ({len(res.samples)} samples, seed {res.seed}, "
          f"{res.seconds:.0f} s)")
    for r in res.claims.itertuples(index=False):
        print(f"  {r.claim:<4} holds in {r.holds:4.0%} of the samples (partly {r.partly:.0%}, not reproduced "
              f"{r.not_reproduced:.0%}, not evaluable {r.not_evaluable:.0%})")
    if res.interrupted:
        print("cryothermal: interrupted", file=sys.stderr)
    return _finish(res.points, out, "robustness.html, the tables, provenance.json and figures/")


def add_parser(subparsers) -> None:
    """Add the ``robustness`` subcommand."""
    from ..studies.defaults import ROBUSTNESS_GRID as GRID
    from ..studies.defaults import ROBUSTNESS_SAMPLES as SAMPLES
    from ..studies.defaults import ROBUSTNESS_SEED as SEED
    r = subparsers.add_parser(
        "robustness", help="how robust each claim is to the uncertain parameters (Latin hypercube)",
        description="Draw the uncertain parameters (compressor efficiency-map scale, engine x_cool and "
                    "derate, OSH length and heat-transfer multiplier, heat-leak UAs, separator dT_ws, "
                    "sea water T_e) over their plausible ranges by a Latin hypercube, run every sample "
                    "through the whole claims evaluation on a coarse grid, and write per claim the "
                    "fraction of samples in which it holds, the spread of the key outputs and the "
                    "parameters driving it "
                    "(DIR/robustness.html, CSV tables, figures).")
    _common(r, out_required=True)
    from .options import format_arg, json_arg
    format_arg(r)
    json_arg(r, "the fraction of samples per verdict of each claim")
    r.add_argument("--samples", default=str(SAMPLES), help=f"number of samples (default {SAMPLES})")
    r.add_argument("--seed", default=str(SEED), help=f"seed of the Latin hypercube (default {SEED})")
    r.add_argument("--f", default=None, help="f values of each sample's sweep, comma-separated (default "
                                             + ",".join(f"{v:g}" for v in GRID["f"]) + ")")
    r.add_argument("--speeds", default=None, help="map speeds [rpm], comma-separated (default "
                                                  + ",".join(f"{v:g}" for v in GRID["speeds"]) + ")")
    r.add_argument("--torque-count", default=None,
                   help=f"torque levels per speed (default {GRID['torque_count']})")
    r.set_defaults(func=cmd_robustness)


__all__ = ["add_parser"]
