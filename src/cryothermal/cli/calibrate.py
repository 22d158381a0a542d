"""Command line of the joint calibration: ``cryothermal calibrate --out DIR``."""

from __future__ import annotations

import sys
import time

from .studies import _options


@_options
def cmd_calibrate(args) -> int:
    from ..errors import InputError
    from ..studies import joint_calibration as jc
    from ..studies.validate import count, output_dir
    from .studies import _params
    params = _params(args.params)
    out = output_dir(args.out, "out")
    nfev = count("max_nfev", args.max_nfev, "cap on the fit's residual evaluations", 2, 200) \
        if args.max_nfev is not None else jc.MAX_NFEV
    ship = None
    if args.ship:
        from ..parameters import DESIGN_CASE
        ship = DESIGN_CASE.parent
    from ..table_formats import SUFFIXES
    from .options import check_format
    check_format(args)
    t0 = time.perf_counter()
    from ..progress import ProgressBar
    # about: each residual evaluation is one map, each Jacobian one map per parameter more, and
    # the identifiability's Jacobian at the end (the fit may stop before its cap)
    most = (nfev + 1) * (1 + len(jc.FIT_PARAMETERS))
    bar = ProgressBar(most, "calibrate: model evaluations", args.progress)
    count = [0]

    def log(s):
        count[0] += 1
        bar.set(min(count[0], most), f"{count[0]} model evaluations")
        if args.verbose:
            print("  " + s, file=sys.stderr if args.json else sys.stdout, flush=True)
    try:
        f, ident = jc.calibrate(params, max_nfev=nfev, log=log)
        bar.set(most, f"{count[0]} model evaluations")   # done: the bar full, the count true
    except ValueError as exc:  # scipy refuses a degenerate problem: say so in one line
        raise InputError(f"calibration failed: {exc}") from None
    finally:
        bar.close()
    files = jc.write_calibration(out, f, ident, ship=ship, table_format=args.format)
    att = None
    if args.attribution:
        from ..parameters import load_parameters
        from ..studies.attribution import attribute
        from ..table_formats import write_table
        att = attribute(load_parameters(files["paper_calibrated.toml"]))
        write_table(att, out / "attribution.csv", args.format)
    if args.json:
        from .options import print_json
        tbl = jc.fit_tables(f, ident)
        print_json({"case": params.case.name, "cost": f.cost, "nfev": f.nfev, "status": f.status,
                    "fitted": tbl["fitted"].to_dict(orient="records"),
                    "residuals": tbl["residuals"].to_dict(orient="records"),
                    "attribution": None if att is None else att.to_dict(orient="records"),
                    "out": str(out), "seconds": time.perf_counter() - t0})
        return 0
    print(jc.summary(f, ident), end="")
    if att is not None:
        print("\nattribution (paper-calibrated set; one assumption at a time to an end of its range):")
        for r in att.itertuples(index=False):
            what = ("as calibrated" if r.parameter == "(as calibrated)"
                    else f"{r.parameter} -> {r.changed_to:g} {r.unit}".rstrip())
            small = r.smallest_change
            extra = "" if small != small else f" (holds from {small:.4g})"  # nan: no end makes it hold
            var = f" [{r.variant}]" if isinstance(r.variant, str) and r.variant else ""
            print(f"  {r.claim:<4}{var} {what}: {r.verdict} ({r.parts}){extra}")
    x = SUFFIXES[args.format]
    tables = ["fitted", "residuals", "identifiability", "singular_values", "correlations", "sensitivity",
              "design_points"] + (["attribution"] if args.attribution else [])
    print(f"calibration of '{params.case.name}' in {time.perf_counter() - t0:.0f} s: "
          f"{files['calibration.txt'].parent} ({', '.join(t + x for t in tables)}, paper_calibrated.toml)"
          + (f"; shipped to {ship}" if ship else ""))
    return 0


def add_parser(subparsers) -> None:
    """Add the ``calibrate`` subcommand."""
    c = subparsers.add_parser(
        "calibrate", help="fit the unknown parameters jointly to the paper's numbers",
        description="Fit the parameters the paper does not give (heat-leak conductances, OSH length "
                    "and heat-transfer multiplier, engine x_cool and derate, compressor loss scale) "
                    "within their plausible ranges, by bounded least squares, to the paper's "
                    "quantitative statements (R1 -45 degC, R2 13-32 bar, R8 3.2-3.7, R10 450 degC, "
                    "Table 1 12 kW) over a fixed map grid; write the fitted values against their "
                    "ranges, the residual of each statement, the identifiability of each parameter "
                    "(Jacobian singular values, correlations) and the paper-calibrated parameter file "
                    "(DIR/paper_calibrated.toml, usable with --params).")
    from .options import format_arg, json_arg, params_arg, progress_args
    params_arg(c, "parameter file to start from (TOML; default: the design case)")
    c.add_argument("--out", required=True, help="output directory (created if needed)")
    format_arg(c)
    progress_args(c)
    json_arg(c, "the fitted values and the residuals")
    c.add_argument("--max-nfev", default=None,
                   help="cap on the fit's residual evaluations, one map each (default 12; each Jacobian "
                        "costs one map per parameter more)")
    c.add_argument("--ship", action="store_true",
                   help="also write paper_calibrated.toml and its engine map into the package's "
                        "parameter folder")
    c.add_argument("--attribution", action="store_true",
                   help="also move each uncertain assumption to either end of its range, one at a time, "
                        "on the paper-calibrated set, and write which ones move each claim that does not "
                        "hold, and the smallest change that makes it hold (DIR/attribution.csv; a few "
                        "minutes)")
    c.add_argument("--verbose", action="store_true",
                   help="print each model evaluation (on stderr with --json)")
    c.set_defaults(func=cmd_calibrate)


__all__ = ["add_parser"]
