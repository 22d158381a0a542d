"""``cryothermal fmu``: export the plant as an FMI 2.0 co-simulation FMU.

::

    cryothermal fmu --out DIR [--name NAME] [--params FILE] [--speed N --torque C] [--f F]
    cryothermal fmu --out plant.fmu ...          # a file name ending in .fmu is taken as it is

``--out`` is a folder, as for every other command: the FMU is ``DIR/cryothermal.fmu`` (with
``--params my_case.toml``: ``DIR/cryothermal-my_case.fmu``) or ``DIR/NAME.fmu``.

See :mod:`cryothermal.fmu` for what the FMU holds and what the machine that
runs it needs.
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError, as_number

#: the FMU's file name in --out without --name and --params
DEFAULT_NAME = "cryothermal.fmu"


def fmu_path(out: str, name: str | None, params: str | None) -> Path:
    """The FMU file of ``--out`` (a folder, or a file name ending in ``.fmu``) and ``--name``.

    Parameters
    ----------
    out : str
        ``--out``: the folder to write into (created), or the FMU file itself if it ends in ``.fmu``.
    name : str or None
        ``--name``: the file name in the folder (``.fmu`` added).
    params : str or None
        ``--params``: without `name`, the file is ``cryothermal-<its stem>.fmu``.

    Returns
    -------
    Path
        The FMU file to write (not checked yet: :func:`cryothermal.fmu.check_fmu_path`).
    """
    path = Path(out)
    if path.suffix == ".fmu":
        if name:
            raise InputError(f"--name '{name}': give either --out FILE.fmu or --out FOLDER --name NAME")
        return path
    if name:
        file = name if name.endswith(".fmu") else f"{name}.fmu"
    elif params:
        file = f"cryothermal-{Path(params).stem}.fmu"
    else:
        file = DEFAULT_NAME
    if Path(file).name != file or file in (".fmu", "..fmu"):
        raise InputError(f"--name '{name}' must be a file name, not a path (the folder is --out)")
    from ..studies.validate import StudyInputError, output_dir
    try:
        output_dir(path, "out", scan=False)
    except StudyInputError as exc:
        raise InputError(f"--out: {exc}") from None
    return path / file


def cmd_fmu(args) -> int:
    from ..fmu import build_fmu, check_fmu_path
    from .options import load_params
    out = fmu_path(args.out, args.name, args.params)
    check_fmu_path(out)  # before the parameters are read and the point computed
    params = load_params(args.params)
    opts = {k: v for k, v in dict(lox_valve=args.lox_valve, method=args.method).items() if v is not None}
    if args.f is not None:
        opts["f"] = as_number("--f", args.f)
    if args.rtol is not None:
        opts["rtol"] = as_number("--rtol", args.rtol)
    n = None if args.speed is None else as_number("--speed", args.speed)
    C = None if args.torque is None else as_number("--torque", args.torque)
    path = build_fmu(out, params, n, C, **opts)
    print(f"wrote {path}: FMI 2.0 co-simulation, model CryothermalPlant", file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    """Add the ``fmu`` subcommand."""
    p = subparsers.add_parser("fmu", help="export the plant as an FMI 2.0 co-simulation FMU",
                              description="Write the plant (12 states, five control loops) as an FMI 2.0 "
                                          "co-simulation FMU, initialised at the stationary point.")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="folder to write the FMU into (created); a name ending in .fmu is the FMU "
                        "file itself")
    p.add_argument("--name", default=None,
                   help="file name of the FMU in --out (.fmu added; default cryothermal.fmu, or "
                        "cryothermal-<parameter file>.fmu with --params)")
    from .options import params_arg
    params_arg(p)
    p.add_argument("--speed", default=None,
                   help="engine speed of the initial point [rpm] (default: the maximum-power point's)")
    p.add_argument("--torque", default=None,
                   help="load torque of the initial point [N m] (default: the maximum-power point's)")
    p.add_argument("--f", default=None,
                   help="compressor mass flow coefficient (default: the parameter set's)")
    p.add_argument("--lox-valve", choices=("average", "on_off"), default=None,
                   help="LOX valve in time: its average (default) or the discrete on/off valve")
    p.add_argument("--method", choices=("bdf", "lsoda", "radau"), default=None,
                   help="integrator of each communication step (default bdf)")
    p.add_argument("--rtol", default=None, help="its relative tolerance (default 1e-7; an FMU parameter)")
    p.set_defaults(func=cmd_fmu)


__all__ = ["add_parser", "cmd_fmu"]
