"""``cryothermal warm-up``: compile the plant's kernels ahead of their first use."""

from __future__ import annotations

import sys


def cmd_warm_up(args) -> int:
    from ..kernel_cache import base_dir, cached, warm_up
    was = cached()
    n = warm_up(progress=args.progress, force=True)
    if was and n == 0:
        print(f"cryothermal: the kernels are compiled already (cache: {base_dir()})", file=sys.stderr)
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser(
        "warm-up", help="compile the plant's numba kernels now (else the first model does it)",
        description="Compile every kernel of a stationary point and of the integrators' "
                    "right-hand side into the kernel cache, so that later commands, notebooks "
                    "and FMUs start at once. A warm cache is only loaded.")
    from .options import progress_args
    progress_args(p)  # the bar counts the functions compiled
    p.set_defaults(func=cmd_warm_up)
