"""Compiled look-up of the CO2-O2 equilibrium table (the fast path of :class:`.vle.VLETable`).

The table of :mod:`cryothermal.properties.vle` is interpolated by SciPy:
``ln p_sat(T)`` by a cubic spline (a ``PPoly``) and each quantity by a bicubic
interpolating spline on (T, s) (FITPACK's B-spline representation, evaluated by
``bispeu`` and its derivatives by ``pardeu``).  The functions here evaluate the
same piecewise polynomials with the same operations in the same order, as
``numba.njit(cache=True)`` functions of one flat ``float64`` buffer (:func:`pack`),
so that compiled plant code (:mod:`cryothermal.plant.co2_vessel_kernel`) can call
them; the results agree with SciPy's to the last bit or nearly (checked to 1e-12
relative by ``tests/test_co2_vessel_kernel.py``):

* the spline of ``ln p_sat`` and its derivative: SciPy's ``PPoly`` evaluation
  (interval ``x[i] <= T < x[i + 1]``, the last one closed; the powers of
  ``T - x[i]`` summed from the constant term up);
* the bicubic splines: FITPACK's ``fpbisp`` with the B-spline values of de Boor
  and Cox's recurrence (``fpbspl``); a derivative is the spline of one degree
  less whose coefficients :func:`pack` differences as ``pardeu`` does
  (``(c[i + 1] - c[i]) k / (t[i + k + 1] - t[i + 1])``), on the knots without
  their first and last.

Buffer layout: the ``H_*`` header slots below, then the arrays (all quantities
share the knots).  Status codes returned last: 0 inside the table, 1 T outside
its range, 2 p outside ``[p_sat,CO2(T), p_max]``; the caller then runs the
Python, which raises :class:`~cryothermal.errors.PropertyDomainError` with its
message.
"""

from __future__ import annotations

import math

import numpy as np

from . import bspline
from .kernels import njit

# header slots
H_TMIN, H_TMAX, H_PMAX, H_LMAX = 0, 1, 2, 3        # T range [K], p_max [Pa], ln p_max
H_NB, H_OB, H_OC, H_ODC = 4, 5, 6, 7               # ln p_sat spline: n breaks, offsets of breaks,
#                                                    coefficients (4, n - 1), derivative's (3, n - 1)
H_NTX, H_OTX, H_NTY, H_OTY = 8, 9, 10, 11          # knots in T and s
H_NQ, H_OV, H_OX, H_OY = 12, 13, 14, 15            # quantities; coefficient blocks of the values,
#                                                    d/dT and d/ds splines (one block per quantity)
HEADER = 16
#: values per quantity in :func:`state`'s output: value, d/dT [1/K], d/dp [1/Pa]
PER_Q = 3
OK, T_OUTSIDE, P_OUTSIDE = 0, 1, 2
DEGREE = 3


def _differenced(c: np.ndarray, t: np.ndarray, k: int) -> np.ndarray:
    """Coefficients along axis 0 of the derivative spline (FITPACK ``pardeu``, one order)."""
    fac = t[k + 1:k + c.shape[0]] - t[1:c.shape[0]]
    if not np.all(fac > 0.0):
        raise ValueError("equilibrium table: repeated interior knots")
    return (c[1:] - c[:-1]) * float(k) / fac.reshape((-1,) + (1,) * (c.ndim - 1))


def pack(table) -> np.ndarray:
    """The flat buffer of a :class:`~cryothermal.properties.vle.VLETable` (see the module docstring)."""
    from .vle import QUANTITIES
    spl = [table._spl[q] for q in QUANTITIES]
    tx, ty = (np.asarray(a, float) for a in spl[0].tck[:2])
    for s in spl:
        if s.degrees != (DEGREE, DEGREE) or not (np.array_equal(s.tck[0], tx)
                                                 and np.array_equal(s.tck[1], ty)):
            raise ValueError("equilibrium table: the quantities' splines do not share their knots")
    nx1, ny1 = len(tx) - DEGREE - 1, len(ty) - DEGREE - 1
    cv = [np.asarray(s.tck[2], float).reshape(nx1, ny1) for s in spl]
    cx = [_differenced(c, tx, DEGREE) for c in cv]
    cy = [_differenced(c.T, ty, DEGREE).T for c in cv]
    brk = np.asarray(table._lnps.x, float)
    c3, c2 = np.asarray(table._lnps.c, float), np.asarray(table._dlnps.c, float)
    if c3.shape != (4, len(brk) - 1) or c2.shape != (3, len(brk) - 1) \
            or not np.array_equal(table._dlnps.x, brk):
        raise ValueError("equilibrium table: unexpected saturation spline")
    parts = [brk, c3.ravel(), c2.ravel(), tx, ty, np.concatenate([c.ravel() for c in cv]),
             np.concatenate([c.ravel() for c in cx]), np.concatenate([c.ravel() for c in cy])]
    offs = np.cumsum([HEADER] + [len(a) for a in parts])
    head = np.zeros(HEADER)
    head[H_TMIN], head[H_TMAX] = table.T_min, table.T_max
    head[H_PMAX], head[H_LMAX] = table.p_max, math.log(table.p_max)
    head[H_NB], head[H_OB], head[H_OC], head[H_ODC] = len(brk), offs[0], offs[1], offs[2]
    head[H_NTX], head[H_OTX], head[H_NTY], head[H_OTY] = len(tx), offs[3], len(ty), offs[4]
    head[H_NQ], head[H_OV], head[H_OX], head[H_OY] = len(spl), offs[5], offs[6], offs[7]
    return np.concatenate([head] + parts)


# -- SciPy's PPoly (the spline of ln p_sat) ----------------------------------------------------
@njit(cache=True)
def _interval(buf, o, n, x):
    """``find_interval_ascending`` of SciPy's PPoly on the `n` breaks at `o` (x inside them)."""
    if x == buf[o + n - 1]:
        return n - 2
    lo, hi = 0, n - 2
    if x < buf[o + lo + 1]:
        hi = lo
    while lo < hi:
        mid = (hi + lo) // 2
        if x < buf[o + mid]:
            hi = mid
        elif x >= buf[o + mid + 1]:
            lo = mid + 1
        else:
            lo = mid
            break
    return lo


@njit(cache=True)
def _ppoly(buf, oc, k1, n, i, s):
    """Polynomial `i` of a PPoly with `k1` coefficients per piece at `oc` at ``s = x - x[i]``."""
    res = 0.0
    z = 1.0
    for kp in range(k1):
        res = res + buf[oc + (k1 - kp - 1) * (n - 1) + i] * z
        if kp < k1 - 1:
            z *= s
    return res


@njit(cache=True)
def ln_p_sat(buf, T):
    """ln of pure CO2's saturation pressure [ln Pa] at `T` [K] and its T-derivative [1/K].

    `T` inside the table (:func:`coordinate` checks it).
    """
    n, ob = int(buf[H_NB]), int(buf[H_OB])
    i = _interval(buf, ob, n, T)
    s = T - buf[ob + i]
    return _ppoly(buf, int(buf[H_OC]), 4, n, i, s), _ppoly(buf, int(buf[H_ODC]), 3, n, i, s)


# -- FITPACK's fpbspl and fpbisp ---------------------------------------------------------------
@njit(cache=True)
def _bspl(buf, ot, n, k, x, h):
    """The k + 1 B-splines of degree `k` nonzero at `x` on the `n` knots at `ot` into `h`;
    returns the index of the first one (FITPACK ``fpbisp``'s interval search and ``fpbspl``)."""
    k1 = k + 1
    nk1 = n - k1
    tb, te = buf[ot + k1 - 1], buf[ot + nk1]
    arg = x
    if arg < tb:
        arg = tb
    if arg > te:
        arg = te
    lo, hi = k1, nk1                 # 1-based: the largest l <= nk1 with t(l) <= arg
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if buf[ot + mid - 1] <= arg:
            lo = mid
        else:
            hi = mid - 1
    l = lo
    bspline.basis(buf, ot, k, arg, l - 1, h, np.empty(k))   # fpbspl (l 1-based here)
    return l - k1


@njit(cache=True)
def _bisp(buf, oc, ny1, lx, ly, hx, hy):
    """``fpbisp``'s sum of the coefficients (row stride `ny1`) at `oc` with the B-splines."""
    sp = 0.0
    l1 = lx * ny1 + ly
    for i1 in range(len(hx)):
        for j1 in range(len(hy)):
            sp = sp + buf[oc + l1 + j1] * hx[i1] * hy[j1]
        l1 = l1 + ny1
    return sp


@njit(cache=True)
def coordinate(buf, T, p):
    """s [-], ds/dT [1/K], ds/dp [1/Pa], p_sat [Pa] at (`T` [K], `p` [Pa]) and the status
    (:meth:`.vle.VLETable._coordinate`)."""
    if not (buf[H_TMIN] <= T <= buf[H_TMAX]):
        return 0.0, 0.0, 0.0, 0.0, T_OUTSIDE
    L, dL = ln_p_sat(buf, T)
    Lm = buf[H_LMAX]
    if not (p > 0.0 and math.log(p) >= L - 1e-12 and p <= buf[H_PMAX]):
        return 0.0, 0.0, 0.0, math.exp(L), P_OUTSIDE
    s = max((math.log(p) - L) / (Lm - L), 0.0)
    return s, -dL * (1.0 - s) / (Lm - L), 1.0 / (p * (Lm - L)), math.exp(L), OK


@njit(cache=True)
def state(buf, T, p, nq, out):
    """Equilibrium at `T` [K], `p` [Pa]: the first `nq` quantities of :data:`.vle.QUANTITIES`.

    ``out`` (length ``3 nq`` at least) receives, per quantity, its value, d/dT at
    constant p [1/K] and d/dp at constant T [1/Pa] (:meth:`.vle.VLETable.state`).
    Returns p_sat [Pa] and the status.
    """
    s, s_T, s_p, ps, st = coordinate(buf, T, p)
    if st != OK:
        return ps, st
    k = DEGREE
    ntx, otx, nty, oty = int(buf[H_NTX]), int(buf[H_OTX]), int(buf[H_NTY]), int(buf[H_OTY])
    hx3, hy3, hx2, hy2 = np.empty(k + 1), np.empty(k + 1), np.empty(k), np.empty(k)
    lx3 = _bspl(buf, otx, ntx, k, T, hx3)
    ly3 = _bspl(buf, oty, nty, k, s, hy3)
    lx2 = _bspl(buf, otx + 1, ntx - 2, k - 1, T, hx2)    # derivative splines: knots 2 .. n - 1
    ly2 = _bspl(buf, oty + 1, nty - 2, k - 1, s, hy2)
    nx1, ny1 = ntx - k - 1, nty - k - 1
    nv, ndx, ndy = nx1 * ny1, (nx1 - 1) * ny1, nx1 * (ny1 - 1)
    ov, ox, oy = int(buf[H_OV]), int(buf[H_OX]), int(buf[H_OY])
    for q in range(nq):
        f_s = _bisp(buf, oy + q * ndy, ny1 - 1, lx3, ly2, hx3, hy2)
        v = _bisp(buf, ov + q * nv, ny1, lx3, ly3, hx3, hy3)
        f_T = _bisp(buf, ox + q * ndx, ny1, lx2, ly3, hx2, hy3)
        out[PER_Q * q] = v
        out[PER_Q * q + 1] = f_T + f_s * s_T
        out[PER_Q * q + 2] = f_s * s_p
    return ps, OK


@njit(cache=True)
def y(buf, T, p):
    """Vapour O2 mole fraction [-] at `T` [K], `p` [Pa] and the status (:meth:`.vle.VLETable.y`)."""
    s, _, _, _, st = coordinate(buf, T, p)
    if st != OK:
        return 0.0, st
    k = DEGREE
    ntx, otx, nty, oty = int(buf[H_NTX]), int(buf[H_OTX]), int(buf[H_NTY]), int(buf[H_OTY])
    hx, hy = np.empty(k + 1), np.empty(k + 1)
    lx = _bspl(buf, otx, ntx, k, T, hx)
    ly = _bspl(buf, oty, nty, k, s, hy)
    return _bisp(buf, int(buf[H_OV]), nty - k - 1, lx, ly, hx, hy), OK
