"""Modes of a linear plant: eigenvalues, time constants, damping and participation factors.

The participation factor of state k in mode i is ``p_ki = |v_ki w_ik|``, with
``v_i`` the right and ``w_i`` the left eigenvector (``W = V^-1``), normalised so
that the factors of a mode add up to 1 (Perez-Arriaga, Verghese and Schweppe,
IEEE Trans. PAS-101, 1982): the share of state k in mode i.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np


@dataclass
class Mode:
    """One eigenvalue of A (a complex pair is listed once, with Im > 0).

    Attributes
    ----------
    eigenvalue : complex
        [1/s].
    time_constant : float
        ``-1 / Re`` [s] (inf for a marginal mode, negative for an unstable one).
    damping : float
        ``-Re / |lambda|`` [-] (1 for a real stable mode).
    frequency : float
        Damped natural frequency ``|Im| / (2 pi)`` [Hz].
    participation : dict[str, float]
        Share of each state in the mode [-], summing to 1, largest first.
    """

    eigenvalue: complex
    time_constant: float
    damping: float
    frequency: float
    participation: dict

    def dominant(self, k: int = 2) -> list[str]:
        """The `k` states that take the largest part in the mode."""
        return list(self.participation)[:k]


def modes(sys: control.StateSpace) -> list[Mode]:
    """The modes of `sys`, slowest first (see the module docstring)."""
    A = np.asarray(sys.A, float)
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V)
    names = list(sys.state_labels)
    out = []
    for i, l in enumerate(lam):
        if l.imag < 0.0:
            continue
        p = np.abs(V[:, i] * W[i, :])
        p = p / p.sum() if p.sum() > 0 else p
        order = np.argsort(-p)
        part = {names[k]: float(p[k]) for k in order}
        tau = -1.0 / l.real if l.real != 0.0 else np.inf
        z = float(-l.real / abs(l)) if abs(l) > 0 else 1.0
        out.append(Mode(complex(l), float(tau), z, abs(l.imag) / (2 * np.pi), part))
    return sorted(out, key=lambda m: m.eigenvalue.real, reverse=True)


def slowest(ms: list[Mode]) -> Mode:
    """The mode with the largest real part."""
    return max(ms, key=lambda m: m.eigenvalue.real)


def least_damped(ms: list[Mode]) -> Mode:
    """The mode with the smallest damping ratio."""
    return min(ms, key=lambda m: m.damping)


def format_modes(ms: list[Mode]) -> str:
    """A table of the modes: eigenvalue, time constant, damping, frequency, main states."""
    lines = [f"  {'eigenvalue [1/s]':>26} {'tau':>10} {'damping':>8} {'f [Hz]':>8}  main states"]
    for m in ms:
        l = m.eigenvalue
        ev = f"{l.real:.4g}" + (f" +/- {l.imag:.4g}j" if l.imag else "")
        main = ", ".join(f"{k} {v:.0%}" for k, v in list(m.participation.items())[:3] if v >= 0.05)
        lines.append(f"  {ev:>26} {_duration(m.time_constant):>10} {m.damping:8.3f} "
                     f"{m.frequency:8.3g}  {main}")
    return "\n".join(lines)


def _duration(t: float) -> str:
    if not np.isfinite(t):
        return "inf"
    a = abs(t)
    s = "-" if t < 0 else ""
    if a >= 3600:
        return f"{s}{a / 3600:.3g} h"
    if a >= 60:
        return f"{s}{a / 60:.3g} min"
    if a >= 1:
        return f"{s}{a:.3g} s"
    return f"{s}{a * 1e3:.3g} ms"


__all__ = ["Mode", "format_modes", "least_damped", "modes", "slowest"]
