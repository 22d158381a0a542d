"""Compiled B-spline basis: FITPACK's ``fpbspl`` (de Boor's recurrence), shared by the kernels
that evaluate SciPy splines (the compressor's efficiency map, the CO2-O2 equilibrium table).

The operations are FITPACK's in its order, so a spline evaluated on these basis values gives
SciPy's numbers to the last bit (checked by the kernels' tests against SciPy).
"""

from __future__ import annotations

from .kernels import njit


@njit(cache=True)
def basis(t, o, k, x, l, h, hh):
    """The k + 1 non-zero B-splines of degree `k` at `x` in knot interval `l` (0-based: the
    knots ``t[o + l] <= x < t[o + l + 1]``) into `h`, with the knots at offset `o` of `t`;
    `hh` scratch of at least `k` values."""
    h[0] = 1.0
    for j in range(1, k + 1):
        for i in range(j):
            hh[i] = h[i]
        h[0] = 0.0
        for i in range(1, j + 1):
            li = l + i
            lj = li - j
            if t[o + li] == t[o + lj]:
                h[i] = 0.0
                continue
            f = hh[i - 1] / (t[o + li] - t[o + lj])
            h[i - 1] = h[i - 1] + f * (t[o + li] - x)
            h[i] = f * (x - t[o + lj])
