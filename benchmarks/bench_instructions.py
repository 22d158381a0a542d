"""Instruction counts of one compiled right-hand side and of one stationary point (callgrind).

Run: ``python benchmarks/bench_instructions.py [--calls N] [--points K] [--only rhs|point]``.

Wall-clock times on a shared machine move with its load; the count of instructions a
piece of work executes does not.  Each case runs a small script under
``valgrind --tool=callgrind`` twice, doing the set-up and then N calls, and then the set-up and
2N calls, and divides the difference of the two totals by N: the set-up (imports, the model,
the kernels loaded from their cache) cancels, and so does whatever happens once in the first
calls (a kernel or a module first needed there), which a difference against the set-up alone
would count as part of the calls.

* ``rhs``: the integrators' compiled right-hand side (:class:`cryothermal.wiring_kernel.CompiledRHS`)
  at the design case's maximum-power point, one state step away, warm-started (the
  integrators' call).
* ``point``: :func:`cryothermal.solve_stationary` at maximum power, the torque moved by
  0.1 % per call (each a new point, no memo shared between them).

numba compiles for the host CPU by default, and a CPU seen through valgrind differs from the
host, so the kernels would compile again under valgrind (an hour).  The script therefore
compiles them for numba's ``generic`` CPU into a cache folder of its own (natively, once: about
90 s), and valgrind loads that: counts are for that code, a few per cent above the host's
build; compare counts of one build with each other (before/after a change, both generic).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

RHS = """
import sys
import cryothermal as ct
from cryothermal.model import WARM_KEYS
from cryothermal.studies.design_points import operating_range
from cryothermal.wiring_kernel import CompiledRHS
N = int(sys.argv[1])
p = ct.design_case()
m = ct.CryothermalModel(p)
d = operating_range(p)["max_power"]
r = ct.solve_stationary(m, d["n"], d["C_r"])
c = CompiledRHS.for_model(m)
a = m.evaluate(r.x, r.inputs)
warm = {k: a[k] for k in WARM_KEYS}
x = r.x.copy()
x[5] *= 1.001
c(x, r.inputs, warm)
for _ in range(N):
    c(x, r.inputs, warm)
"""

POINT = """
import sys
import cryothermal as ct
from cryothermal.studies.design_points import operating_range
N = int(sys.argv[1])
p = ct.design_case()
m = ct.CryothermalModel(p)
d = operating_range(p)["max_power"]
ct.solve_stationary(m, d["n"], d["C_r"])
for k in range(N):
    ct.solve_stationary(m, d["n"], d["C_r"] * (1.0 - 1e-3 * (k + 1)))
"""

CASES = {"rhs": (RHS, "calls"), "point": (POINT, "points")}


def _count(script: Path, n: int, env: dict) -> int:
    """Total instructions (callgrind's "I refs") of `script` run with argument `n`."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/cg.out",
                              sys.executable, str(script), str(n)],
                             capture_output=True, text=True, env=env, check=True)
    m = re.search(r"I\s+refs:\s+([\d,]+)", out.stderr)
    if m is None:
        raise RuntimeError(f"no instruction count in valgrind's output:\n{out.stderr[-2000:]}")
    return int(m.group(1).replace(",", ""))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=1000, help="right-hand sides counted (1000)")
    ap.add_argument("--points", type=int, default=20, help="stationary points counted (20)")
    ap.add_argument("--only", choices=sorted(CASES), action="append")
    ap.add_argument("--cache", default=None,
                    help="kernel cache folder of the generic build (default: a folder under the "
                         "user's cache, kept between runs)")
    a = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("valgrind is not installed (Debian: apt-get install valgrind)", file=sys.stderr)
        return 2
    cache = Path(a.cache or Path.home() / ".cache" / "cryothermal" / "kernels-generic")
    env = dict(os.environ, NUMBA_CPU_NAME="generic", CRYOTHERMAL_KERNEL_CACHE=str(cache))
    counts = {"rhs": a.calls, "point": a.points}
    print(f"{'case':<8}{'per call [instructions]':>26}{'calls':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.only or sorted(CASES):
            src, _ = CASES[name]
            script = Path(tmp) / f"{name}.py"
            script.write_text(src)
            # compile the generic build natively first (a no-op when it is cached)
            subprocess.run([sys.executable, str(script), "0"], env=env, check=True,
                           capture_output=True)
            n = counts[name]
            per = (_count(script, 2 * n, env) - _count(script, n, env)) / n
            print(f"{name:<8}{per:>26,.0f}{n:>8}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
