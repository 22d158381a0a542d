"""Files and JSON of a linearisation: matrices, modes, loop margins, Bode figure.

Everything SI with time in seconds; CSV tables carry a row of units under the
header (:func:`cryothermal.io.write_table_csv`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..io import atomic_write_bytes, atomic_write_text, figure_png, write_table_with_units
from .linearize import Linearization, units
from .loops import LoopSet, frequency_response
from .modes import Mode


def _num(v: float):
    """A JSON-safe number (inf and nan as None)."""
    return float(v) if math.isfinite(v) else None


def as_json(lin: Linearization, ms: list[Mode], ls: LoopSet | None = None) -> dict:
    """The linear model as one JSON-ready dict (the layout of ``cryothermal linearize --json``)."""
    s = lin.sys
    lam = np.linalg.eigvals(np.asarray(s.A))
    out = {"states": lin.states, "inputs": lin.inputs, "outputs": lin.outputs,
           "state_units": units(lin.states), "input_units": units(lin.inputs),
           "output_units": units(lin.outputs),
           "A": np.asarray(s.A).tolist(), "B": np.asarray(s.B).tolist(),
           "C": np.asarray(s.C).tolist(), "D": np.asarray(s.D).tolist(),
           "eigenvalues": [{"re": float(v.real), "im": float(v.imag)} for v in lam],
           "modes": [{"re": m.eigenvalue.real, "im": m.eigenvalue.imag,
                      "time_constant": _num(m.time_constant), "damping": m.damping,
                      "frequency": m.frequency, "participation": m.participation} for m in ms],
           "open_loop": lin.open_loop, "lox_valve": "average",
           "step_halving_agreement": lin.agreement,
           "point": {k: float(lin.point.values[k]) for k in ("n", "C_r", "f")}}
    if ls is not None:
        out["loops"] = [loop_row(lp) for lp in ls.loops]
    return out


def loop_row(lp) -> dict:
    """One loop's margins as a flat dict (SI; gain margins as factors and in dB)."""
    return {"loop": lp.name, "actuator": lp.actuator, "measured": lp.measured,
            "gm": _num(lp.gm), "gm_db": _num(lp.gm_db), "gm_low": lp.gm_low,
            "gm_low_db": _num(lp.gm_low_db), "pm": _num(lp.pm), "w_gc": _num(lp.w_gc),
            "w_pc": _num(lp.w_pc), "unstable_poles": lp.unstable_poles, "flagged": lp.flagged}


def _matrix_csv(path: Path, M: np.ndarray, rows, cols, per_second: bool, fmt: str = "csv") -> Path:
    """A matrix as CSV: one row per row variable; its units file gives each entry's unit
    for a row variable of unit ``row_unit``: ``row_unit / (column unit)`` (per s for A, B)."""
    df = pd.DataFrame(np.asarray(M), columns=list(cols))
    df.insert(0, "row_unit", units(rows))
    df.insert(0, "row", list(rows))
    tail = "/s" if per_second else ""
    unit_row = ["-", "-"] + [f"row_unit/{u}{tail}" if u != "-" else f"row_unit{tail}"
                             for u in units(cols)]
    return write_table_with_units(path, df, unit_row, fmt)


def write_files(lin: Linearization, ms: list[Mode], ls: LoopSet | None, out: str | Path,
                fmt: str = "csv") -> list[Path]:
    """Write A.csv, B.csv, C.csv, D.csv, modes.csv, loops.csv, bode.png and linear.json to `out`.

    With `fmt` ``parquet`` or ``netcdf`` the tables are ``.parquet`` or ``.nc`` files instead, their
    units inside (:mod:`cryothermal.table_formats`).
    """
    import json
    out = Path(out)
    s = lin.sys
    files = []
    X, U, Y = lin.states, lin.inputs, lin.outputs
    names = {"A": (X, X), "B": (X, U), "C": (Y, X), "D": (Y, U)}
    for key, (rows, cols) in names.items():
        files.append(_matrix_csv(out / f"{key}.csv", getattr(s, key), rows, cols, key in "AB", fmt))
    mt = pd.DataFrame([{"re": m.eigenvalue.real, "im": m.eigenvalue.imag,
                        "time_constant": m.time_constant, "damping": m.damping,
                        "frequency": m.frequency,
                        "main_states": " ".join(f"{k}:{v:.3f}" for k, v in m.participation.items()
                                                if v >= 0.05)} for m in ms])
    files.append(write_table_with_units(out / "modes.csv", mt, ["1/s", "1/s", "s", "-", "Hz", "-"], fmt))
    if ls is not None:
        lt = pd.DataFrame([loop_row(lp) for lp in ls.loops])
        files.append(write_table_with_units(out / "loops.csv", lt, [
            "-", "-", "-", "-", "dB", "-", "dB", "deg", "rad/s", "rad/s", "-", "-"], fmt))
        files.append(atomic_write_bytes(out / "bode.png", figure_png(bode_figure(ls))))
    files.append(atomic_write_text(out / "linear.json", json.dumps(as_json(lin, ms, ls), indent=1)))
    return files


def bode_figure(ls: LoopSet, omega: np.ndarray | None = None) -> Figure:
    """Bode diagram of the five loop transfer functions (magnitude and phase)."""
    omega = np.logspace(-6, 3, 600) if omega is None else omega
    fig = Figure(figsize=(8.0, 6.5))
    ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    for lp in ls.loops:
        mag, ph = frequency_response(lp.L, omega)
        lab = f"{lp.name} ({lp.actuator}): PM {lp.pm:.0f} deg"
        ax_m.loglog(omega, mag, label=lab)
        ax_p.semilogx(omega, ph)
    ax_m.axhline(1.0, color="k", lw=0.6)
    ax_p.axhline(-180.0, color="k", lw=0.6)
    ax_m.set_ylabel("|L| [-]")
    ax_p.set_ylabel("phase of L [deg]")
    ax_p.set_xlabel("angular frequency [rad/s]")
    ax_m.legend(fontsize=7)
    v = ls.closed.point.values
    ax_m.set_title(f"loop transfer functions, each loop cut at its actuator: n = {v['n']:.0f} rpm, "
                   f"C_r = {v['C_r']:.1f} N m", fontsize=9)
    ax_m.grid(True, which="both", lw=0.3)
    ax_p.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    return fig


__all__ = ["as_json", "bode_figure", "loop_row", "write_files"]
