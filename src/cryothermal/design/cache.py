"""The evaluations of a design run, keyed on the design vector, kept in a checkpoint file.

The file is JSON lines: a header naming the problem (a hash of the mission,
the parameter set, the rating, the space and the limits) and one line per
evaluation ``{"key": ..., "ev": ...}``, appended and flushed as each finishes,
so a kill loses at most the line being written.  With ``resume`` the lines of
the same problem are read back; the optimiser, started again with the same
seed, asks for the same vectors in the same order and finds them in the
cache: nothing finished is computed again.  A torn last line (a kill while
writing) is skipped; a file of another problem is refused.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np

from ..errors import InputError

#: significant digits of the design vector's key: DE's vectors are exact floats from a seeded
#: generator, so any fixed rounding makes equal vectors equal keys
DIGITS = 12


def vector_key(z) -> str:
    """The key of a design vector (its numbers to :data:`DIGITS` significant digits)."""
    return ",".join(f"{float(x):.{DIGITS}g}" for x in np.atleast_1d(z))


def _plain(v):
    """JSON data: infinities and NaN as strings (JSON has none)."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else repr(v)
    if isinstance(v, np.integer):
        return int(v)
    return v


def _unplain(v):
    if isinstance(v, dict):
        return {k: _unplain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_unplain(x) for x in v]
    if v in ("inf", "-inf", "nan"):
        return float(v)
    return v


def problem_key(problem) -> str:
    """A hash of everything an evaluation depends on."""
    from ..studies.executor import params_key
    m = problem.mission
    d = {"legs": [(leg.name, leg.duration, leg.P_useful, leg.T_e) for leg in m.legs],
         "inv": (m.M_lox0, m.M_fuel0, m.M_co2_0), "params": params_key(problem.params),
         "depth": problem.depth, "free": [(v.name, v.lo, v.hi) for v in problem.space.free],
         "fixed": sorted((k, str(v)) for k, v in problem.space.fixed.items()),
         "limits": repr(problem.limits), "loops": problem.loops, "areas": problem.areas,
         "objective": problem.objective}
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]


class EvaluationCache:
    """Evaluations by design vector, in memory and (optionally) in a checkpoint file.

    Parameters
    ----------
    path : str or Path or None
        The checkpoint file; None keeps the evaluations in memory only.
    problem_key : str
        The problem's hash (:func:`problem_key`).
    resume : bool
        Read the evaluations a run of the same problem left in `path`; else start afresh.

    Attributes
    ----------
    computed, reused : int
        Evaluations computed in this run, and found in the cache instead.
    """

    def __init__(self, path: str | Path | None, problem_key: str, resume: bool = False):
        self.path = None if path is None else Path(path)
        self.key = problem_key
        self.store: dict[str, dict] = {}
        self.computed = self.reused = 0
        self.loaded = 0
        if self.path is not None:
            if resume and self.path.is_file():
                self._read()
            else:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                with open(self.path, "w", encoding="utf-8") as fh:
                    fh.write(json.dumps({"problem": self.key}) + "\n")

    def _read(self) -> None:
        with open(self.path, encoding="utf-8") as fh:
            text = fh.read()
        lines = text.splitlines()
        if text and not text.endswith("\n"):
            # a line torn by a kill: end it, so the next line appended starts on its own
            with open(self.path, "a", encoding="utf-8") as fh:
                fh.write("\n")
        try:
            head = json.loads(lines[0]) if lines else {}
        except json.JSONDecodeError:
            head = {}
        if head.get("problem") != self.key:
            raise InputError(f"--resume: the checkpoint '{self.path}' belongs to another design problem "
                             f"(mission, parameters, depth, variables or limits differ); run without "
                             f"--resume or choose another --out")
        for line in lines[1:]:
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line torn by a kill
            self.store[rec["key"]] = _unplain(rec["ev"])
        self.loaded = len(self.store)

    def get(self, z) -> dict | None:
        """The evaluation of vector `z` if known (counted as reused)."""
        ev = self.store.get(vector_key(z))
        if ev is not None:
            self.reused += 1
        return ev

    def put(self, z, ev: dict) -> None:
        """Keep the evaluation of `z` and append it to the checkpoint file."""
        k = vector_key(z)
        self.store[k] = ev
        self.computed += 1
        if self.path is not None:
            with open(self.path, "a", encoding="utf-8") as fh:
                fh.write(json.dumps({"key": k, "ev": _plain(ev)}, allow_nan=False) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
