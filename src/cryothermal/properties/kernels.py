"""Compiled evaluation of the property tables (cubic Hermite, see :mod:`cryothermal.properties.tables`).

Every table of one species lives in one flat ``float64`` buffer (layout: the
``H_*`` header slots below, then the arrays), so a call passes one array and
two numbers: numba's call overhead stays below a microsecond, and compiled
plant code can call these kernels directly with the buffer as an argument.
Compiled with ``numba.njit(cache=True)`` (the machine code is cached next to
this file after the first use); without numba the same functions run as plain
Python, slower but identical.

Cubic Hermite cell of width ``w`` at local coordinate ``t``: value weights
``[H00, w H10, H01, w H11]`` on [left value, left slope, right value, right
slope]; cells of a 2-D table hold the 16 node numbers (4 corners x value,
d/du, d/dy, d2/dudy) of each quantity, ordered ``(a, ku, b, ky)``.
Status codes returned last: 0 inside the table, 1 outside (or a node HEOS
could not compute).
"""

from __future__ import annotations

import math

import numpy as np

try:
    from numba import njit
except ImportError:  # pragma: no cover - numba is a dependency; this keeps the code usable
    def njit(*args, **kwargs):
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

# header slots of a species buffer
H_SATP, H_SATT, H_IDEAL = 0, 4, 8      # each: n, x0, dx, offset of the cells (n - 1, 4, q)
H_JOIN, H_R = 12, 13                   # ln p of the base line's upper join; gas constant [J/(kg K)]
H_GAS, H_LIQ = 16, 22                  # each: nu, ny, offset u nodes, offset y nodes, offset cells, q
HEADER = 32
#: ln of the pressure of the ideal-gas entropy table (1 Pa, fluids.P_IDEAL)
U_IDEAL = 0.0
Q_SAT, Q_IDEAL = 7, 3                  # quantities of the saturation and ideal-gas tables


@njit(cache=True)
def _weights(t, w):
    t2 = t * t
    t3 = t2 * t
    return (2 * t3 - 3 * t2 + 1.0, w * (t3 - 2 * t2 + t), 3 * t2 - 2 * t3, w * (t3 - t2),
            (6 * t2 - 6 * t) / w, 3 * t2 - 4 * t + 1.0, (6 * t - 6 * t2) / w, 3 * t2 - 2 * t)


@njit(cache=True)
def _cell1(buf, h, x):
    """Cell index and local coordinate of `x` in the uniform 1-D table at header `h` (-1: outside)."""
    n, x0, dx = int(buf[h]), buf[h + 1], buf[h + 2]
    r = (x - x0) / dx
    if not (0.0 <= r <= n - 1):
        return -1, 0.0
    i = min(int(r), n - 2)
    return i, r - i


@njit(cache=True)
def eval1(buf, h, q, x, col, slope):
    """Quantity `col` of the 1-D table at header `h` (with `q` quantities) at `x`, or its slope."""
    i, t = _cell1(buf, h, x)
    if i < 0:
        return math.nan
    v0, v1, v2, v3, d0, d1, d2, d3 = _weights(t, buf[h + 2])
    o = int(buf[h + 3]) + i * 4 * q + col
    if slope:
        return d0 * buf[o] + d1 * buf[o + q] + d2 * buf[o + 2 * q] + d3 * buf[o + 3 * q]
    return v0 * buf[o] + v1 * buf[o + q] + v2 * buf[o + 2 * q] + v3 * buf[o + 3 * q]


@njit(cache=True)
def _find(buf, o, n, x):
    """Cell of `x` among the `n` increasing nodes at `o` (-1 outside)."""
    if not (buf[o] <= x <= buf[o + n - 1]):
        return -1
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if buf[o + mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def eval2(buf, h, u, y, col, out):
    """Quantities ``col .. col + len(out) // 3 - 1`` of the 2-D table at header `h` at (u, y).

    ``out`` receives value, d/du, d/dy of each (in that order, per quantity);
    returns 0, or 1 when (u, y) is outside or a node is missing (NaN).
    """
    nu, ny, ou, oy, oc, q = (int(buf[h]), int(buf[h + 1]), int(buf[h + 2]), int(buf[h + 3]),
                             int(buf[h + 4]), int(buf[h + 5]))
    i = _find(buf, ou, nu, u)
    j = _find(buf, oy, ny, y)
    if i < 0 or j < 0:
        return 1
    wu = buf[ou + i + 1] - buf[ou + i]
    wy = buf[oy + j + 1] - buf[oy + j]
    vu = _weights((u - buf[ou + i]) / wu, wu)
    vy = _weights((y - buf[oy + j]) / wy, wy)
    base = oc + (i * (ny - 1) + j) * 16 * q
    nq = len(out) // 3
    for c in range(nq):
        f = fu = fy = 0.0
        for m1 in range(4):
            for m2 in range(4):
                d = buf[base + (m1 * 4 + m2) * q + col + c]
                f += vu[m1] * vy[m2] * d
                fu += vu[m1 + 4] * vy[m2] * d
                fy += vu[m1] * vy[m2 + 4] * d
        if f != f:
            return 1
        out[3 * c] = f
        out[3 * c + 1] = fu
        out[3 * c + 2] = fy
    return 0


@njit(cache=True)
def base_T(buf, u):
    """Base temperature T_b(u) [K] of the gas grid and dT_b/du [K] (see tables.py)."""
    h = H_SATP
    n, x0, dx = int(buf[h]), buf[h + 1], buf[h + 2]
    x = min(u, buf[H_JOIN])
    x = max(x, x0)
    x = min(x, x0 + (n - 1) * dx)
    T = eval1(buf, h, Q_SAT, x, 0, False)
    s = eval1(buf, h, Q_SAT, x, 0, True)
    return T + s * (u - x), s


@njit(cache=True)
def thermo(buf, h, T, p, y, sb, out):
    """h, s, rho, cp and dh/dT, dh/dp, drho/dT, drho/dp from the departure table at `h`.

    The table holds departures from the ideal gas (h, s + R ln p, ln Z, cp) on
    (ln p, y); ``sb`` is dT_b/du of its base line.  ``out`` (length 8) receives
    the results; returns the status.
    """
    u = math.log(p)
    dep = np.empty(12)
    if eval2(buf, h, u, y, 0, dep) != 0:
        return 1
    if _cell1(buf, H_IDEAL, T)[0] < 0:
        return 1
    R = buf[H_R]
    h0 = eval1(buf, H_IDEAL, Q_IDEAL, T, 0, False)
    s0 = eval1(buf, H_IDEAL, Q_IDEAL, T, 1, False)
    cp0 = eval1(buf, H_IDEAL, Q_IDEAL, T, 2, False)
    h0T = eval1(buf, H_IDEAL, Q_IDEAL, T, 0, True)
    dh, hu, hy = dep[0], dep[1], dep[2]
    lz, lzu, lzy = dep[6], dep[7], dep[8]
    rho = p * math.exp(lz) / (R * T)
    out[0] = h0 + dh
    out[1] = s0 + dep[3] - R * (u - U_IDEAL)
    out[2] = rho
    out[3] = cp0 + dep[9]
    # d/dT at fixed p is d/dy; d/dp at fixed T is (d/du - T_b' d/dy) / p
    out[4] = h0T + hy
    out[5] = (hu - sb * hy) / p
    out[6] = rho * (lzy - 1.0 / T)
    out[7] = rho * (1.0 + lzu - sb * lzy) / p
    return 0


@njit(cache=True)
def gas_state(buf, T, p, out):
    """Gas at (T [K], p [Pa]) into `out` (length 8, see :func:`thermo`); returns the status."""
    if not p > 0.0:
        return 1
    Tb, sb = base_T(buf, math.log(p))
    return thermo(buf, H_GAS, T, p, T - Tb, sb, out)


@njit(cache=True)
def gas(buf, T, p):
    """h [J/kg], s [J/(kg K)], rho [kg/m3], cp [J/(kg K)] of the gas, and the status."""
    out = np.empty(8)
    st = gas_state(buf, T, p, out)
    return out[0], out[1], out[2], out[3], st


@njit(cache=True)
def gas_slopes(buf, T, p):
    """As :func:`gas`, then dh/dT, dh/dp, drho/dT, drho/dp, and the status."""
    out = np.empty(8)
    st = gas_state(buf, T, p, out)
    return out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], st


@njit(cache=True)
def liquid(buf, T, p):
    """h, s, rho, cp of the compressed liquid (tables on (ln p, T)), and the status."""
    out = np.empty(8)
    if buf[H_LIQ] == 0 or not p > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 1
    st = thermo(buf, H_LIQ, T, p, T, 0.0, out)
    return out[0], out[1], out[2], out[3], st


@njit(cache=True)
def transport(buf, T, p):
    """Viscosity [Pa s], conductivity [W/(m K)] of the gas, and the status."""
    if not p > 0.0:
        return 0.0, 0.0, 1
    u = math.log(p)
    Tb, _ = base_T(buf, u)
    out = np.empty(6)
    st = eval2(buf, H_GAS, u, T - Tb, 4, out)
    return out[0], out[3], st


@njit(cache=True)
def saturation(buf, h, x, liquid):
    """Saturated liquid (``liquid``) or vapour from the table at header `h` at `x`.

    Returns (first column: ln p for the T table, T for the ln p table), h, rho, cp, status.
    """
    if _cell1(buf, h, x)[0] < 0:
        return 0.0, 0.0, 0.0, 0.0, 1
    k = 0 if liquid else 1
    return (eval1(buf, h, Q_SAT, x, 0, False), eval1(buf, h, Q_SAT, x, 1 + k, False),
            math.exp(eval1(buf, h, Q_SAT, x, 3 + k, False)), eval1(buf, h, Q_SAT, x, 5 + k, False), 0)


@njit(cache=True)
def sat_first(buf, h, x):
    """ln p_sat at T (T table) or T_sat at ln p (ln p table); NaN outside."""
    return eval1(buf, h, Q_SAT, x, 0, False)


@njit(cache=True)
def T_from_h(buf, hm, p, T):
    """Temperature [K] of the gas of enthalpy `hm` at `p` (Newton on cp from `T`), status."""
    out = np.empty(8)
    for _ in range(50):
        if gas_state(buf, T, p, out) != 0:
            return T, 1
        dT = (hm - out[0]) / out[3]
        T += dT
        if abs(dT) < 1e-12 * T:
            return T, 0
    return T, 2


# -- many states at once (the OSH's grids): one call, a loop in machine code ----------
@njit(cache=True)
def gas_many(buf, T, p):
    """:func:`gas` at each (T[i], p[i]): rows (h, s, rho, cp) and a status per row."""
    n = len(T)
    res = np.empty((n, 4))
    st = np.zeros(n, np.int64)
    out = np.empty(8)
    for i in range(n):
        st[i] = gas_state(buf, T[i], p[i], out)
        res[i, :] = out[:4]
    return res, st


@njit(cache=True)
def transport_many(buf, T, p):
    """:func:`transport` at each (T[i], p[i]): rows (mu, k) and a status per row."""
    n = len(T)
    res = np.empty((n, 2))
    st = np.zeros(n, np.int64)
    for i in range(n):
        res[i, 0], res[i, 1], st[i] = transport(buf, T[i], p[i])
    return res, st


@njit(cache=True)
def saturation_many(buf, T, liquid):
    """Saturated liquid or vapour at each T[i] (T table): rows (p, h, rho, cp), status."""
    n = len(T)
    res = np.empty((n, 4))
    st = np.zeros(n, np.int64)
    for i in range(n):
        lp, res[i, 1], res[i, 2], res[i, 3], st[i] = saturation(buf, H_SATT, T[i], liquid)
        res[i, 0] = math.exp(lp)
    return res, st


@njit(cache=True)
def saturation_slopes(buf, u, liquid):
    """d/dp [per Pa] of T, h, rho of the saturated liquid or vapour at ``u = ln p``, status."""
    h = H_SATP
    if _cell1(buf, h, u)[0] < 0:
        return 0.0, 0.0, 0.0, 1
    k = 0 if liquid else 1
    p = math.exp(u)
    rho = math.exp(eval1(buf, h, Q_SAT, u, 3 + k, False))
    return (eval1(buf, h, Q_SAT, u, 0, True) / p, eval1(buf, h, Q_SAT, u, 1 + k, True) / p,
            rho * eval1(buf, h, Q_SAT, u, 3 + k, True) / p, 0)
