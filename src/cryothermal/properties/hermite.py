"""Cubic Hermite interpolation on 1-D and 2-D grids (values and first derivatives at the nodes).

A cubic Hermite interpolant takes the value *and* the first derivative(s) at
each node, so neighbouring cells share them: the interpolant and its first
derivatives are continuous everywhere (C1), which keeps the Newton solvers
and the integrators' Jacobians smooth.  Its error is O(h^4) in the value and
O(h^3) in the slope (h the cell width), so a grid fine enough for the value
is fine for the slope too.

Layouts (all ``float64``)
-------------------------
1-D: ``D[i, k, q]`` at nodes ``x[i]``: ``k = 0`` value, ``k = 1`` d/dx, for
``q`` quantities at once.
2-D: ``D[i, j, ku, ky, q]`` at nodes ``(u[i], y[j])``: ``(ku, ky) = (0, 0)``
value, ``(1, 0)`` d/du, ``(0, 1)`` d/dy, ``(1, 1)`` d2/(du dy).
Both axes may be graded (cells found by bisection).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np


def basis(t: float, w: float) -> tuple[list[float], list[float]]:
    """Hermite weights of a cell of width `w` at local coordinate `t` in [0, 1].

    Returns
    -------
    (value weights, slope weights)
        Each ``[[H00, w H10], [H01, w H11]]`` flattened as ``[left value,
        left slope, right value, right slope]``; slope weights are d/dx of them.
    """
    t2 = t * t
    t3 = t2 * t
    val = [2 * t3 - 3 * t2 + 1.0, w * (t3 - 2 * t2 + t), 3 * t2 - 2 * t3, w * (t3 - t2)]
    der = [(6 * t2 - 6 * t) / w, 3 * t2 - 4 * t + 1.0, (6 * t - 6 * t2) / w, 3 * t2 - 2 * t]
    return val, der


class Grid1D:
    """A uniform 1-D Hermite table: nodes ``x0 + i dx``, data ``D[i, k, q]``."""

    def __init__(self, x0: float, dx: float, D: np.ndarray):
        D = np.asarray(D, dtype=float)
        self.x0, self.dx, self.D = float(x0), float(dx), D
        self.n = D.shape[0]
        self.x_max = self.x0 + (self.n - 1) * self.dx
        # per cell: the 4 node numbers of each quantity, (n - 1, 4, q)
        self._cells = np.concatenate([D[:-1], D[1:]], axis=1)

    def contains(self, x: float) -> bool:
        return self.x0 <= x <= self.x_max

    def cell(self, x: float) -> tuple[int, float]:
        """Index of the cell holding `x` and the local coordinate in it."""
        r = (x - self.x0) / self.dx
        i = min(int(r), self.n - 2)
        return i, r - i

    def eval(self, x: float, slope: bool = False) -> np.ndarray:
        """Interpolated quantities at `x` (array ``(q,)``), or ``(2, q)`` with the slopes."""
        i, t = self.cell(x)
        val, der = basis(t, self.dx)
        c = self._cells[i]
        if slope:
            return np.array([val, der]) @ c
        return np.dot(val, c)


class Grid2D:
    """A 2-D Hermite table on graded axes `u` and `y`, data ``D[i, j, ku, ky, q]``."""

    def __init__(self, u: np.ndarray, y: np.ndarray, D: np.ndarray):
        D = np.asarray(D, dtype=float)
        self.D = D
        self.u = [float(v) for v in u]
        self.nu = len(self.u)
        self.u0, self.u_max = self.u[0], self.u[-1]
        self.y = [float(v) for v in y]
        self.y_min, self.y_max = self.y[0], self.y[-1]
        q = D.shape[-1]
        # per cell (i, j): the 16 node numbers of each quantity in the order of weights()
        cells = np.stack([D[:-1, :-1], D[:-1, 1:], D[1:, :-1], D[1:, 1:]], axis=2)
        # (i, j, corner=(a, b), ku, ky, q) -> (i, j, a, ku, b, ky, q)
        cells = cells.reshape(self.nu - 1, len(self.y) - 1, 2, 2, 2, 2, q)
        self._cells = np.ascontiguousarray(cells.transpose(0, 1, 2, 4, 3, 5, 6)).reshape(
            self.nu - 1, len(self.y) - 1, 16, q)

    def contains(self, u: float, y: float) -> bool:
        return self.u0 <= u <= self.u_max and self.y_min <= y <= self.y_max

    def eval(self, u: float, y: float, slope: bool = False) -> np.ndarray:
        """Quantities at (`u`, `y`): ``(q,)``, or ``(3, q)`` with d/du and d/dy."""
        i = min(bisect_right(self.u, u) - 1, self.nu - 2)
        j = min(bisect_right(self.y, y) - 1, len(self.y) - 2)
        wu = self.u[i + 1] - self.u[i]
        wy = self.y[j + 1] - self.y[j]
        vu, du_ = basis((u - self.u[i]) / wu, wu)
        vy, dy_ = basis((y - self.y[j]) / wy, wy)
        c = self._cells[i, j]
        w0 = np.multiply.outer(vu, vy).ravel()
        if not slope:
            return w0 @ c
        w = np.stack([w0, np.multiply.outer(du_, vy).ravel(), np.multiply.outer(vu, dy_).ravel()])
        return w @ c
