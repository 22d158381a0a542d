"""Command line: ``cryothermal <command>``, one module of this package per command group.

* :mod:`.point`: ``point``, ``engine``;
* :mod:`.studies`: ``sweep-f``, ``map``, ``report``;
* :mod:`.simulate`: ``simulate``;
* :mod:`.robustness`: ``robustness``;
* :mod:`.linear`: ``linearize``, ``linear-report``;
* :mod:`.fmu`: ``fmu`` (the plant as an FMI 2.0 co-simulation FMU);
* :mod:`.mission`: ``mission``;
* :mod:`.design`: ``design`` (the lightest plant for a mission);
* :mod:`.params`: ``params show|diff|export`` (parameter sets).

Each module has ``add_parser(subparsers)``; :data:`COMMANDS` lists them.
Imports of the model, CoolProp, numpy-heavy modules and matplotlib happen
inside the commands, so that ``cryothermal --help`` and ``--version`` start
at once.  Errors the user can cause (bad arguments, files, infeasible
points) print one line on stderr and exit with status 2; no traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

from .._version import __version__

EXIT_USER = 2
#: this package's modules that add subcommands (``add_parser(subparsers)``)
COMMANDS = (".point", ".studies", ".simulate", ".robustness", ".linear", ".fmu", ".mission",
            ".params", ".warmup", ".calibrate", ".design")
#: modules of the package root that add subcommands too (``"cli_name"``: ``cryothermal.cli_name``);
#: a missing one is skipped
EXTRA_COMMANDS: tuple[str, ...] = ()


class _Parser(argparse.ArgumentParser):
    """argparse whose errors name the (sub)command: its usage line, then one line
    ``cryothermal: error: ... (see 'cryothermal <command> --help')``, and exit status 2."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        self.exit(EXIT_USER, f"cryothermal: error: {message} (see '{self.prog} --help')\n")

    def parse_known_args(self, args=None, namespace=None):
        ns, extras = super().parse_known_args(args, namespace)
        # an unknown option is answered by the deepest subcommand that was chosen, not the root
        if extras and self.prog == ROOT and not getattr(self, "_allow_extras", False):
            own = getattr(ns, "_parser", None) or self
            own.error("unrecognized arguments: " + " ".join(extras))
        return ns, extras


ROOT = "cryothermal"


def _mark(sub: argparse._SubParsersAction) -> None:
    """Each subcommand (and its own subcommands) records itself in the namespace as ``_parser``."""
    for cmd in sub.choices.values():
        cmd.set_defaults(_parser=cmd)
        for action in cmd._actions:
            if isinstance(action, argparse._SubParsersAction):
                _mark(action)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    ap = _Parser(prog=ROOT, description=(
        "Simulation of the Cryo-thermal closed-cycle Diesel plant (Brighenti, Cantore, Osti)."))
    ap.add_argument("--version", action="version", version=f"cryothermal {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    for name in COMMANDS:
        importlib.import_module(name, __name__).add_parser(sub)
    root = __name__.rpartition(".")[0]
    for name in EXTRA_COMMANDS:
        try:
            mod = importlib.import_module(f"{root}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{root}.{name}":
                raise
            continue
        mod.add_parser(sub)
    # the property path, on every command (one place; main() applies it before the command runs)
    for cmd in sub.choices.values():
        for action in cmd._actions:   # every --out names a folder (the FMU's file is named inside it)
            if action.dest == "out" and action.metavar is None:
                action.metavar = "DIR"
        cmd.add_argument("--properties", choices=("tables", "exact"), default=None,
                         help="property path: tables (default; Hermite tables of CoolProp's HEOS) "
                              "or exact (HEOS at every call, about 3x slower)")
    _mark(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    from ..errors import CryothermalError
    from ..phases import mark
    mark("imports")
    args = build_parser().parse_args(argv)
    mark("parse")
    from ..provenance import set_command
    set_command(argv)
    if getattr(args, "properties", None):
        from ..properties.fluids import set_default_path
        set_default_path(args.properties)
    import warnings

    from ..io import one_line
    # the libraries' warnings (NumPy's overflow in a trial step, ...) are held back: an error is
    # then one line with nothing before it, and a run that ends well lists them after, one a line
    with warnings.catch_warnings(record=True) as caught:
        try:
            rc = args.func(args)
        except CryothermalError as exc:
            print(f"cryothermal: error: {one_line(exc)}", file=sys.stderr)
            return EXIT_USER
        except OSError as exc:
            # a full or read-only disk, a folder that vanished: one line, what was written is kept
            from ..io import os_error_message
            print(f"cryothermal: error: {one_line(os_error_message(exc))}", file=sys.stderr)
            return EXIT_USER
        except KeyboardInterrupt:
            print("cryothermal: interrupted", file=sys.stderr)
            return 130
    _tell_warnings(caught)
    mark("command")
    return rc


def run() -> None:
    """Entry point of the ``cryothermal`` script and of ``python -m cryothermal``: :func:`main`, then exit.

    Once the command has returned (every file written and closed, the workers
    told to stop, the folder's lock released) the process ends at once with its
    status (``os._exit`` after flushing stdout and stderr), without the
    interpreter's teardown: freeing the compiled kernels, the property tables
    and the libraries' modules one object at a time takes about a second,
    after everything the command does is done.  The workers of a pool exit by
    themselves when their parent is gone.  :func:`main` itself returns as
    before (for callers in Python).
    """
    import os
    try:
        rc = main()
    except SystemExit as exc:  # argparse (--help, --version, a bad option): its own status
        code = exc.code
        rc = code if isinstance(code, int) else (0 if code is None else 1)
        if code is not None and not isinstance(code, int):
            print(code, file=sys.stderr)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed pipe (``cryothermal ... | head``): nothing more to say
        rc = rc or 1
    os._exit(rc)


def _tell_warnings(caught: list) -> None:
    """The warnings of a finished command, each distinct one once, in one line."""
    seen = set()
    for w in caught:
        text = f"{w.category.__name__}: {' '.join(str(w.message).split())}"
        if text in seen:
            continue
        seen.add(text)
        where = Path(w.filename).name if w.filename else ""
        print(f"cryothermal: warning: {text}" + (f" ({where})" if where else ""), file=sys.stderr)


def format_point(values: dict) -> str:
    """A readable table of a stationary point (see :func:`.point.format_point`)."""
    from .point import format_point as _fp
    return _fp(values)


if __name__ == "__main__":
    sys.exit(main())
