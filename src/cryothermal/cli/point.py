"""``cryothermal point`` and ``cryothermal engine``: one stationary point, the engine's range."""

from __future__ import annotations

import json
import sys

from .._version import __version__
from ..text import tidy_numbers


def _params(path):
    from ..parameters import load_parameters
    return load_parameters(path)


def format_point(values: dict) -> str:
    """A readable table of a stationary point in engineering units, grouped by block."""
    from ..result_views import grouped
    groups = grouped(values)
    lines = []
    for g, syms in groups.items():
        lines.append(f"-- {g} " + "-" * max(0, 66 - len(g)))
        for s in syms:
            v = s.to_display(values[s.name])
            lines.append(f"  {s.name:<15} {v:>12.5g} {s.display:<6} {s.meaning}")
    return "\n".join(lines)


def _warn_below_mission(params, v: dict) -> None:
    """A warning line if the point is below the mission's minimum continuous useful power."""
    P_min = params.mission.P_useful_min
    if v.get("P_useful", P_min) < P_min * (1 - 1e-9):
        print(f"cryothermal: warning: P_useful = {v['P_useful'] / 1e3:.3g} kW is below the mission's "
              f"minimum continuous power, {P_min / 1e3:g} kW useful (paper Table 1); the point is "
              f"solved, but the plant is not meant to run there", file=sys.stderr)


def solve_point(args):
    """The model and stationary point of ``--speed``, ``--torque``, ``--f`` and ``--params``
    (speed and torque default to the maximum-power design point's)."""
    from .. import CryothermalModel, solve_stationary
    model = CryothermalModel(_params(args.params))
    n, C = args.speed, args.torque
    if n is None or C is None:
        from ..studies.design_points import operating_range
        d = operating_range(model.p)["max_power"]
        n = d["n"] if n is None else n
        C = d["C_r"] if C is None else C
    return model, solve_stationary(model, n, C, args.f)


def cmd_point(args) -> int:
    model, res = solve_point(args)
    _warn_below_mission(model.p, res.values)
    if args.json:
        out = {k: float(v) for k, v in res.values.items() if isinstance(v, (int, float))}
        print(json.dumps(tidy_numbers(out), indent=1, allow_nan=True))
    else:
        v = res.values
        print(f"cryothermal {__version__} - stationary point of '{model.p.case.name}': "
              f"n = {v['n']:g} rpm, C_r = {v['C_r']:.4g} N m, f = {v['f']:.4g}")
        print(format_point(v))
        if v.get("n_range", 0) > 0:
            print(f"warning: {v['n_range']:.0f} heat-transfer correlation value(s) used outside "
                  f"their range at this point (n_range; coil and OSH)")
        worst = max(abs(b) for b in res.balances.values())
        print(f"largest scaled balance residual of the 12-state model: {worst:.1e}")
    return 0


def cmd_engine(args) -> int:
    from ..studies.design_points import operating_range
    r = operating_range(_params(args.params))
    if args.json:
        print(json.dumps(tidy_numbers(r), indent=1))
        return 0
    print(f"engine map {r['map']}: V_d = {r['V_d'] * 1e3:.3f} L, closed-cycle derate {r['derate']:g}")
    print(f"  {'n [rpm]':>8} {'C_min [N m]':>12} {'C_max [N m]':>12} {'P_max [kW]':>11}")
    for n, cmin, cmax, pm in zip(r["n"], r["C_min"], r["C_max"], r["P_max"]):
        print(f"  {n:8.0f} {cmin:12.2f} {cmax:12.2f} {pm / 1e3:11.2f}")
    # "rated" (full load at the highest speed) is the max_power point: printed once
    for key in ("max_power", "min_power", "average_power"):
        d = r[key]
        print(f"  {key:<14} n = {d['n']:6.0f} rpm  C_r = {d['C_r']:6.2f} N m  "
              f"P_engine = {d['P_engine'] / 1e3:6.2f} kW")
    return 0


def add_parser(subparsers) -> None:
    """Add the ``point`` and ``engine`` subcommands."""
    p = subparsers.add_parser("point", help="stationary state at one operating point")
    # numbers are checked by the solver, so the CLI and the API give the same message
    p.add_argument("--speed", default=None,
                   help="engine speed [rpm] (default: the maximum-power design point's)")
    p.add_argument("--torque", default=None,
                   help="load torque [N m] (default: the maximum-power design point's)")
    p.add_argument("--f", default=None,
                   help="compressor mass flow coefficient (> 1; default: the parameter set's)")
    from .options import json_arg, params_arg
    params_arg(p)
    json_arg(p, "the point as one flat object of every symbol's value")
    p.set_defaults(func=cmd_point)
    e = subparsers.add_parser("engine", help="the engine's operating range and design points")
    params_arg(e)
    json_arg(e, "the speed range, torques and design points (rpm, N m, W)")
    e.set_defaults(func=cmd_engine)
