"""Where a warm ``cryothermal report`` spends its time, phase by phase.

Runs ``cryothermal report --out TMP --progress never`` as a fresh process with
``CRYOTHERMAL_PHASES`` set (:mod:`cryothermal.phases`: every process appends a
mark as a phase ends) and prints, per phase of the main process, its wall
seconds and its CPU seconds, then what the pool's workers did (their CPU on
points and on figures), and the command's total wall and CPU (every process)::

    python benchmarks/bench_report.py                  # one run of this tree
    python benchmarks/bench_report.py --workers 1      # serial: every phase in one process
    python benchmarks/bench_report.py --repeat 3 --src OTHER/src --keep DIR
        # interleaved runs of this tree and of another checkout's ``src`` (totals, ratios;
        # the last report of each in DIR/this and DIR/other)

The kernel cache must be warm (run the command once first).  Trees without the
marks (older code) give only the totals.  The latest figures are in
``benchmarks/README.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1] / "src"
#: the main process's phases, in order; each ends at its mark (see the marks in the package)
PHASES = (
    ("imports", "interpreter start-up and the command line's imports"),
    ("parse", "the parser of every command, the arguments parsed"),
    ("parameters", "the command's imports, the parameter sets, the output folder"),
    ("plans", "the grids of the studies planned"),
    ("warm-up", "the models built and one point solved before the workers fork"),
    ("pool", "the pool of workers started"),
    ("points", "the points (in the workers), the figures drawn ahead meanwhile"),
    ("tables", "the study tables and units.csv written"),
    ("figures", "the figures drawn (in the workers; the claims in a thread meanwhile)"),
    ("claims", "the claims and the small tables, what is left of them"),
    ("html", "the figure files, provenance.json and report.html written"),
    ("command", "the claims printed, the workers stopped"),
    ("exit", "the interpreter shut down"),
)


def run(src: Path, workers: int | None, marks: bool, keep: Path | None = None) -> dict:
    """One ``cryothermal report`` of the tree `src`: its totals and (with `marks`) its marks.

    With `keep` the report is written there (replacing what is there) instead of a
    temporary folder, to compare the outputs of two trees.
    """
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "phases.jsonl")
        out = os.path.join(tmp, "out") if keep is None else str(keep)
        if keep is not None:
            shutil.rmtree(keep, ignore_errors=True)
        env = dict(os.environ, PYTHONPATH=str(src))
        if marks:
            env["CRYOTHERMAL_PHASES"] = log
        cmd = [sys.executable, "-m", "cryothermal", "report", "--out", out, "--progress", "never"]
        if workers is not None:
            cmd += ["--workers", str(workers)]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.time()
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t1 = time.time()
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        recs = []
        if marks and os.path.exists(log):
            with open(log, encoding="utf-8") as fh:
                recs = [json.loads(line) for line in fh if line.strip()]
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"start": t0, "end": t1, "wall": t1 - t0, "cpu": cpu, "marks": recs}


def phases(r: dict) -> list[tuple[str, str, float, float]]:
    """(phase, meaning, wall s, main CPU s) of the main process's marks of run `r`."""
    main = [m for m in r["marks"] if m["role"] == "main"]
    last: dict = {}
    for m in main:
        last[m["phase"]] = m  # a phase marked twice (a pool started again) ends at its last mark
    out, t, c = [], r["start"], 0.0
    for name, meaning in PHASES:
        m = last.get(name)
        if name == "exit":
            out.append((name, meaning, r["end"] - t, float("nan")))
        elif m is not None and m["t"] >= t:
            out.append((name, meaning, m["t"] - t, m["cpu"] - c))
            t, c = m["t"], m["cpu"]
    return out


def workers(r: dict) -> dict[int, dict]:
    """Per worker pid: points and figures computed and the CPU seconds to the last of each."""
    out: dict[int, dict] = {}
    for m in r["marks"]:
        if m["role"] != "worker":
            continue
        w = out.setdefault(m["pid"], {"point": 0, "figure": 0, "cpu_point": 0.0, "cpu_figure": 0.0,
                                      "first": m["t"]})
        kind = m["phase"]
        if kind in ("point", "figure"):
            w[kind] += 1
            w[f"cpu_{kind}"] = max(w[f"cpu_{kind}"], m["cpu"])
    return out


def show(r: dict, label: str) -> None:
    """Print the phases and the workers of run `r`."""
    print(f"{label}: {r['wall']:.2f} s wall, {r['cpu']:.2f} s CPU (every process)")
    if not r["marks"]:
        print("  (no marks: a tree without cryothermal.phases)")
        return
    print(f"  {'phase':<11} {'wall s':>7} {'main CPU s':>10}  what")
    for name, meaning, wall, cpu in phases(r):
        cpu_s = "" if cpu != cpu else f"{cpu:10.2f}"
        print(f"  {name:<11} {wall:7.2f} {cpu_s:>10}  {meaning}")
    for pid, w in sorted(workers(r).items(), key=lambda kv: kv[1]["first"]):
        figs = max(0.0, w["cpu_figure"] - w["cpu_point"]) if w["figure"] and w["point"] else w["cpu_figure"]
        print(f"  worker {pid}: started {w['first'] - r['start']:.2f} s, {w['point']} points "
              f"({w['cpu_point']:.2f} s CPU to the last), {w['figure']} figures ({figs:.2f} s CPU after "
              f"the last point)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--workers", type=int, default=None, help="--workers of the report (default: its own)")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each tree, interleaved")
    ap.add_argument("--src", type=Path, default=None,
                    help="the src folder of another checkout to time against this tree, in the same run")
    ap.add_argument("--keep", type=Path, default=None,
                    help="keep the last report of each tree in KEEP/this and KEEP/other")
    a = ap.parse_args()
    trees = [("this tree", HERE)] + ([("other tree", a.src.resolve())] if a.src else [])
    got: dict[str, list[dict]] = {k: [] for k, _ in trees}
    for i in range(a.repeat):
        order = trees if i % 2 == 0 else trees[::-1]  # alternate which goes first
        for label, src in order:
            keep = None if a.keep is None else a.keep / label.split()[0]
            r = run(src, a.workers, marks=True, keep=keep)
            got[label].append(r)
            show(r, f"{label}, run {i + 1}")
    if a.src:
        def med(v):
            return sorted(v)[len(v) // 2]
        w0, w1 = (med([r["wall"] for r in got[k]]) for k, _ in trees)
        c0, c1 = (med([r["cpu"] for r in got[k]]) for k, _ in trees)
        print(f"median of {a.repeat}: this tree {w0:.2f} s wall / {c0:.2f} s CPU, other tree "
              f"{w1:.2f} s / {c1:.2f} s; ratio other/this {w1 / w0:.2f} (wall), {c1 / c0:.2f} (CPU)")


if __name__ == "__main__":
    main()
