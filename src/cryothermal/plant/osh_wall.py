"""The OSH's hot-side wall: condensation where the wall is below the local dew point.

Colburn-Hougen wet-wall method (A. P. Colburn and O. A. Hougen, "Design of
cooler condensers for mixtures of vapors with noncondensing gases",
Ind. Eng. Chem. 26 (1934) 1178-1182; in the form of the VDI Heat Atlas, 2nd
ed. 2010, chapter J2 "Condensation of vapour mixtures", with the Ackermann
(1937) / Colburn-Drew (1937) correction for the sensible heat carried by the
condensing vapour).  At each node, with bulk gas at ``T_h`` (CO2 partial
pressure ``p_b``) and O2 at ``T_c`` on the other side of the wall:

* gas to interface:  ``q = phi(a) h_g (T_h - T_i) + h_fg(T_i) m''``
* CO2 condensing:    ``m'' = M_CO2 g_m ln((p - p_sat(T_i)) / (p - p_b))`` (Stefan
  diffusion through the O2 film, ``g_m`` the molar mass-transfer conductance)
* Ackermann:         ``phi(a) = a / (1 - exp(-a))``, ``a = m'' cp_v / h_g``
* condensate film:   ``T_i - T_w = q_lat / h_film`` with ``q_lat = h_fg m''``
* wall and O2 side:  ``q = (T_w - T_c) / R_wc``

The wall is wet where the dry-wall solution (``q = (T_h - T_c)/(1/h_g + R_wc)``)
puts it below the local dew point, i.e. where ``p_sat(T_w) < p_b``; there the
interface temperature ``T_i`` is the root of the heat balance of the gas film
(one unknown, monotonic, bracketed by the dry wall and ``T_h``).

Continuity of the coefficient across the wet/dry switch (the outer root
search and the model's slopes need it): at the switch ``p_sat(T_i) = p_b`` the
condensation flux is zero, so the gas-side flux is the dry one; the condensate
film is charged with the latent flux only (``T_i - T_w = q_lat / h_film``, a
film that thickens from zero where condensation starts), so the wall
temperature is continuous too; and the Stefan driving force
``x = ln((p - p_i)/(p - p_b))`` enters through a C1 ramp of width
:data:`X_RAMP` (a cubic from 0 with slope 0 to ``X_RAMP`` with slope 1, exact
beyond).  Cost: the film resistance is
that of the latent share of the flux (the sensible share, a few per cent in the
condensing sections, crosses the film without its resistance: the wall there
is about ``0.05 q / h_film``, below 0.1 K, warmer than with the whole flux),
and the condensation is understated where the driving force is below 1e-2 (by at
most 0.0015 in the driving force), i.e. within about 0.03 K of interface
subcooling at the design point.

Mass transfer by the heat and mass transfer analogy, ``Sh = Nu(Re, Sc)`` with the
same correlation as the heat transfer (VDI Heat Atlas, chapter J2), and the
CO2-O2 diffusivity of Fuller, Schettler & Giddings (Ind. Eng. Chem. 58(5)
(1966) 18; Poling, Prausnitz & O'Connell, 5th ed., eq. 11-4.4 and the
diffusion volumes of table 11-1).  ``c D_AB`` does not depend on pressure for
an ideal gas (``c = p / (R T)``, ``D_AB ~ 1/p``); the ideal-gas ``c`` is used
(Z is 0.93-0.97 here, and in the laminar OSH ``Sh`` does not depend on Sc).
"""

from __future__ import annotations

import math

import numpy as np

from ..properties.kernels import njit

#: molar gas constant [J/(mol K)]
R_U = 8.314462618
#: Fuller's diffusion volumes of CO2 and O2 (Poling et al., table 11-1) [-]
V_CO2, V_O2 = 26.7, 16.3
#: width of the C1 ramp on the Stefan driving force ln((p - p_i)/(p - p_b)) [-]
X_RAMP = 1.0e-2


@njit(cache=True)
def c_diffusivity(T, M_CO2, M_O2):
    """Molar concentration times the CO2-O2 diffusivity, ``c D_AB`` [mol/(m s)], at `T` [K]
    (a number or an array).

    Fuller et al. (1966): ``D_AB = 1.43e-7 T^1.75 / (p_bar M_AB^0.5 (V_A^1/3 + V_B^1/3)^2)``
    [m2/s] with ``M_AB = 2 / (1/M_A + 1/M_B)`` [g/mol], times ``c = p / (R_u T)``;
    molar masses `M_CO2`, `M_O2` [kg/mol].  Fuller's scatter is about 5 %.
    """
    M_AB = 2.0e-3 / (1.0 / M_CO2 + 1.0 / M_O2) * 1.0e6
    sv = (V_CO2 ** (1 / 3) + V_O2 ** (1 / 3)) ** 2
    return 1.43e-7 * 1.0e5 * T**0.75 / (R_U * math.sqrt(M_AB) * sv)


@njit(cache=True)
def ln_psat(T, T_sat, ln_p):
    """ln of the CO2 saturation pressure at `T` [K] and its slope d/dT [1/K], linear in 1/T
    between the nodes `T_sat` (increasing) and, below the first node, extrapolated along its
    first cell (Clausius-Clapeyron); constant above the last node."""
    n = T_sat.shape[0]
    if T >= T_sat[n - 1]:
        return ln_p[n - 1], 0.0
    i = 0 if T <= T_sat[1] else np.searchsorted(T_sat, T) - 1
    xa, xb = -1.0 / T_sat[i], -1.0 / T_sat[i + 1]
    k = (ln_p[i + 1] - ln_p[i]) / (xb - xa)
    return ln_p[i] + k * (-1.0 / T - xa), k / (T * T)


@njit(cache=True)
def T_dew_of(ln_pb, T_sat, ln_p):
    """Temperature [K] where :func:`ln_psat` equals `ln_pb` (its inverse; the last node above)."""
    n = T_sat.shape[0]
    if ln_pb >= ln_p[n - 1]:
        return T_sat[n - 1]
    i = 0 if ln_pb <= ln_p[1] else np.searchsorted(ln_p, ln_pb) - 1
    xa, xb = -1.0 / T_sat[i], -1.0 / T_sat[i + 1]
    return -1.0 / (xa + (ln_pb - ln_p[i]) * (xb - xa) / (ln_p[i + 1] - ln_p[i]))


@njit(cache=True)
def _ramp(x):
    """C1 ramp and its slope: 0 below 0, ``x^2 (2 X - x) / X^2`` on [0, X] (X = X_RAMP), `x`
    beyond."""
    if x <= 0.0:
        return 0.0, 0.0
    if x < X_RAMP:
        X2 = X_RAMP * X_RAMP
        return x * x * (2.0 * X_RAMP - x) / X2, x * (4.0 * X_RAMP - 3.0 * x) / X2
    return x, 1.0


@njit(cache=True)
def _ackermann(a):
    """Ackermann factor ``a / (1 - exp(-a))`` and its slope d/da."""
    if a < 1e-4:
        return 1.0 + 0.5 * a + a * a / 12.0, 0.5 + a / 6.0
    e = math.exp(-a)
    d = 1.0 - e
    return a / d, (d - a * e) / (d * d)


@njit(cache=True)
def _psat_hfg(T, T_sat, ln_p, h_fg):
    """:func:`ln_psat` and its slope with h_fg [J/kg] (linear in T, constant beyond the nodes)
    and its slope at `T` [K], from one search of the nodes (the same cell for both)."""
    n = T_sat.shape[0]
    j = min(max(np.searchsorted(T_sat, T) - 1, 0), n - 2)
    dhfg = (h_fg[j + 1] - h_fg[j]) / (T_sat[j + 1] - T_sat[j])
    hfg = h_fg[j] + dhfg * (min(max(T, T_sat[0]), T_sat[n - 1]) - T_sat[j])
    if T < T_sat[0] or T > T_sat[n - 1]:
        dhfg = 0.0
    if T >= T_sat[n - 1]:
        return ln_p[n - 1], 0.0, hfg, dhfg
    # below T_sat[n - 1] the cell j is ln_psat's (0 up to T_sat[1], searchsorted - 1 above)
    xa, xb = -1.0 / T_sat[j], -1.0 / T_sat[j + 1]
    k = (ln_p[j + 1] - ln_p[j]) / (xb - xa)
    return ln_p[j] + k * (-1.0 / T - xa), k / (T * T), hfg, dhfg


@njit(cache=True)
def _gas_film(T_i, T_h, T_c, h_g, g_m, p, ln_dp_b, cp_v, R_wc, h_film, M_v, T_sat, ln_p, h_fg):
    """Residual of the heat balance at interface `T_i` [W/m2], its slope d/dT_i, the
    latent flux q_lat [W/m2] and its slope [W/(m2 K)] (module docstring); `ln_dp_b` is
    ``ln(p - p_b)``."""
    lp, dlp, hfg, dhfg = _psat_hfg(T_i, T_sat, ln_p, h_fg)
    p_i = math.exp(lp)
    if p_i >= p:
        x, dx = -1.0, 0.0
    else:
        x = math.log(p - p_i) - ln_dp_b
        dx = -p_i * dlp / (p - p_i)
    r, dr = _ramp(x)
    m, dm = M_v * g_m * r, M_v * g_m * dr * dx
    q_lat, dq_lat = hfg * m, hfg * dm + dhfg * m
    phi, dphi = _ackermann(m * cp_v / h_g)
    f = phi * h_g * (T_h - T_i) + q_lat - (T_i - q_lat / h_film - T_c) / R_wc
    df = (dphi * dm * cp_v * (T_h - T_i) - phi * h_g + dq_lat * (1.0 + 1.0 / (h_film * R_wc))
          - 1.0 / R_wc)
    return f, df, q_lat, dq_lat


@njit(cache=True)
def wall_node(T_h, T_c, h_g, g_m, p, p_b, cp_v, R_wc, h_film, M_v, T_sat, ln_p, h_fg):
    """Heat flux [W/m2], wall temperature [K] and latent flux [W/m2] at one node.

    `T_h`, `T_c` bulk temperatures of the hot gas and the O2 [K]; `h_g` the dry
    gas coefficient [W/(m2 K)]; `g_m` molar mass-transfer conductance
    [mol/(m2 s)]; `p` hot-side pressure and `p_b` bulk CO2 partial pressure
    [Pa]; `cp_v` cp of the gas [J/(kg K)]; `R_wc` wall plus O2-side resistance
    referred to the inner area [m2 K/W]; `h_film` condensate film coefficient;
    `M_v` CO2 molar mass [kg/mol]; saturation nodes `T_sat` [K], ``ln p_sat`` and
    h_fg [J/kg].  The interface temperature by Newton's method kept inside the
    bracket [dry wall, T_h] (bisection when a step leaves it), to 1e-10 K.
    """
    q, T_w, q_lat, _, _ = wall_node_from(T_h, T_c, h_g, g_m, p, p_b, cp_v, R_wc, h_film, M_v,
                                         T_sat, ln_p, h_fg, math.nan)
    return q, T_w, q_lat


@njit(cache=True)
def wall_node_from(T_h, T_c, h_g, g_m, p, p_b, cp_v, R_wc, h_film, M_v, T_sat, ln_p, h_fg, T_guess,
                   ln_pb=math.nan, ln_dp_b=math.nan):
    """:func:`wall_node` with Newton's method started from `T_guess` [K] where that lies
    inside the bracket (NaN: the first guess of the linearised latent flux); returns also the
    interface temperature [K] and the heat balance's slope there [W/(m2 K2)] (NaN where the
    wall is dry).  The root is the same to the
    iteration's tolerance (1e-10 K) from any start: the residual is monotonic in ``T_i``."""
    q = (T_h - T_c) / (1.0 / h_g + R_wc)
    T_w = T_h - q / h_g
    if ln_pb != ln_pb:
        ln_pb = math.log(p_b)
    if ln_psat(T_w, T_sat, ln_p)[0] >= ln_pb:
        return q, T_w, 0.0, math.nan, math.nan
    a, b = T_w, T_h          # residual > 0 at the dry wall, < 0 at the bulk temperature
    if ln_dp_b != ln_dp_b:
        ln_dp_b = math.log(p - math.exp(ln_pb))
    if a < T_guess < b:
        T_i = T_guess
    else:
        # first guess: the latent flux linearised about the local dew point T_dp
        T_dp = T_dew_of(ln_pb, T_sat, ln_p)
        K = 0.0
        if math.exp(ln_pb) < p:
            lp, dlp = ln_psat(T_dp, T_sat, ln_p)
            K = (interp1(T_dp, T_sat, h_fg) * M_v * g_m * math.exp(lp) * dlp / (p - math.exp(lp))
                 * (1.0 + 1.0 / (h_film * R_wc)))
        T_i = (h_g * T_h + K * min(T_dp, T_h) + T_c / R_wc) / (h_g + K + 1.0 / R_wc)
        T_i = min(max(T_i, a), b)
    q_lat = df = math.nan
    for _ in range(100):
        f, df, q_i, dq_i = _gas_film(T_i, T_h, T_c, h_g, g_m, p, ln_dp_b, cp_v, R_wc, h_film, M_v,
                                     T_sat, ln_p, h_fg)
        if f > 0.0:
            a = T_i
        else:
            b = T_i
        step = -f / df if df < 0.0 else math.inf
        T_new = T_i + step
        if abs(step) < 1e-10:
            # converged: at the root the step may round onto T_i, the end of the bracket that
            # f's sign has just moved there, which is no reason to bisect away from it; the
            # latent flux at T_new to rounding from its slope (the step's square is below 1e-20)
            T_i = T_new
            q_lat = q_i + dq_i * step
            break
        if not (a < T_new < b):
            T_new = 0.5 * (a + b)
        if abs(T_new - T_i) < 1e-10 or b - a < 1e-10:
            T_i = T_new
            break
        T_i = T_new
    if q_lat != q_lat:
        q_lat = _gas_film(T_i, T_h, T_c, h_g, g_m, p, ln_dp_b, cp_v, R_wc, h_film, M_v, T_sat,
                          ln_p, h_fg)[2]
    T_w = T_i - q_lat / h_film
    return (T_w - T_c) / R_wc, T_w, q_lat, T_i, df


@njit(cache=True)
def h_at(T, Th, H, T_dew):
    """Stream enthalpy at `T` [K] from the grid (`Th`, `H`): cubic through the four nearest
    nodes on the same side of the dew point `T_dew` (where H has a kink), linear when fewer."""
    n = Th.shape[0]
    i = min(max(np.searchsorted(Th, T) - 1, 0), n - 2)
    lo, hi = 0, n - 1
    for j in range(n):
        if Th[j] == T_dew:
            if T < T_dew:
                hi = j
            else:
                lo = j
    if hi - lo < 3:
        return H[i] + (H[i + 1] - H[i]) * (T - Th[i]) / (Th[i + 1] - Th[i])
    i0 = min(max(i - 1, lo), hi - 3)
    v = 0.0
    for k in range(i0, i0 + 4):
        w = H[k]
        for m in range(i0, i0 + 4):
            if m != k:
                w *= (T - Th[m]) / (Th[k] - Th[m])
        v += w
    return v


@njit(cache=True)
def profile(T_out, H_out, Th, H, T_dew, h_g, g_m, cp_v, hc, Tc_grid, cp_c, h_cold, m_h, m_c,
            h_c_in, R_wall, Di_Do, p, p_dry, h_film, M_v, T_sat, ln_p, h_fg):
    """Temperature profiles, wall and area required for a hot outlet `T_out` (compiled).

    The hot nodes `Th` above `T_out` with `T_out` itself, where the stream's
    enthalpy is `H_out` (NaN: from the grid by :func:`h_at`); the cold temperatures
    from the energy balance of each section (enthalpies `hc` and slopes `cp_c` on
    `Tc_grid`, cubic Hermite: :func:`hermite_T`); at
    each node the flux and the wall of :func:`wall_node` (bulk CO2 partial
    pressure ``min(p_dry, p_sat(T_h))``: the dry gas above its dew point, the
    saturated gas below); the area ``integral dQ / q`` by the trapezoidal rule
    [m2].  Returns (T_hot, T_cold, T_wall, flux [W/m2], A_req, Q_node); ``A_req`` is inf and
    ``T_cold`` empty when the O2 would have to leave above the hot inlet, inf when
    the streams would cross.
    """
    return profile_from(T_out, H_out, Th, H, T_dew, h_g, g_m, cp_v, hc, Tc_grid, cp_c, h_cold, m_h,
                        m_c, h_c_in, R_wall, Di_Do, p, p_dry, h_film, M_v, T_sat, ln_p, h_fg,
                        work_array(Th.shape[0]))


@njit(cache=True)
def work_array(n):
    """A fresh work array of :func:`profile_from` for a hot grid of `n` nodes (all NaN)."""
    return np.full((9, n + 1), math.nan)


@njit(cache=True)
def interp1(x, xp, fp):
    """``numpy.interp(x, xp, fp)`` at one point `x` (the same arithmetic as NumPy's and numba's,
    without the array the latter allocates for a scalar); `xp` increasing, at least 2 long."""
    n = xp.shape[0]
    if x != x:
        return x
    j = np.searchsorted(xp, x, side="right") - 1     # xp[j] <= x < xp[j + 1]
    if j < 0:
        return fp[0]
    if j >= n - 1:
        return fp[n - 1]
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (x - xp[j]) + fp[j]
    if r != r:      # NaN from one side: try the other (as NumPy)
        r = slope * (x - xp[j + 1]) + fp[j + 1]
        if r != r and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


@njit(cache=True)
def profile_from(T_out, H_out, Th, H, T_dew, h_g, g_m, cp_v, hc, Tc_grid, cp_c, h_cold, m_h, m_c,
                 h_c_in, R_wall, Di_Do, p, p_dry, h_film, M_v, T_sat, ln_p, h_fg, work):
    """:func:`profile` for the root search's sequence of trial outlets on one hot grid.

    `work` (9, len(Th) + 1), from :func:`work_array` for each grid, carries from one call
    to the next, at each node (column ``len(Th)`` the outlet's): the interface temperature
    of a wet node with the O2 temperature, ``R_wc`` and the slopes of the interface with
    those two at that solution (Newton's start in :func:`wall_node_from`: the previous
    interface moved to first order; the nodes move little between trial outlets), the bulk
    CO2 partial pressure with ``ln p_b`` and ``ln(p - p_b)``, and the O2 temperature (the
    start of :func:`hermite_T_from`).  The same
    numbers as :func:`profile` to the iterations' tolerances (1e-10 K at the interface).
    """
    n_g = Th.shape[0]
    k0 = n_g              # the nodes above T_out: k0, ..., n_g - 1 (Th increasing)
    while k0 > 0 and Th[k0 - 1] > T_out:
        k0 -= 1
    n = n_g - k0 + 1
    Th_s = np.empty(n)
    H_s = np.empty(n)
    Th_s[0] = T_out
    H_s[0] = h_at(T_out, Th, H, T_dew) if math.isnan(H_out) else H_out
    for j in range(1, n):
        Th_s[j] = Th[k0 + j - 1]
        H_s[j] = H[k0 + j - 1]
    q = np.empty(n)
    for j in range(n):
        q[j] = m_h * (H_s[j] - H_s[0])  # heat released between outlet and each node [W]
    T_w = np.empty(n)
    if h_c_in + q[n - 1] / m_c > hc[-1]:
        return Th_s, np.empty(0), T_w, T_w, math.inf, q
    Tc_s = np.empty(n)
    crossed = False
    for j in range(n):
        k = n_g if j == 0 else k0 + j - 1
        Tc_s[j] = hermite_T_from(h_c_in + q[j] / m_c, hc, Tc_grid, cp_c, work[2, k])
        work[2, k] = Tc_s[j]
        crossed = crossed or Th_s[j] - Tc_s[j] <= 0.0
    if crossed:
        return Th_s, Tc_s, T_w, T_w, math.inf, q
    flux = np.empty(n)
    A_req = 0.0
    for j in range(n):
        if j == 0:
            k = n_g
            hg_j, gm_j = interp1(T_out, Th, h_g), interp1(T_out, Th, g_m)
            cp_j = interp1(T_out, Th, cp_v)
            p_b = min(p_dry, math.exp(ln_psat(T_out, T_sat, ln_p)[0]))
            ln_pb = ln_dp_b = math.nan
        else:
            k = k0 + j - 1  # np.interp at a node is the node's value
            hg_j, gm_j, cp_j = h_g[k], g_m[k], cp_v[k]
            p_b = work[1, k]
            if p_b != p_b:
                p_b = min(p_dry, math.exp(ln_psat(Th_s[j], T_sat, ln_p)[0]))
                work[1, k] = p_b
                work[7, k] = math.log(p_b)      # as wall_node_from would take them
                work[8, k] = math.log(p - math.exp(work[7, k]))
            ln_pb, ln_dp_b = work[7, k], work[8, k]
        R_wc = R_wall + Di_Do / interp1(Tc_s[j], Tc_grid, h_cold)
        # Newton's start: the previous interface moved with the O2 side's T_c and R_wc to first
        # order (implicit function of the gas-film balance; NaN at the first call or if dry)
        T_g = work[0, k] - work[5, k] * (Tc_s[j] - work[3, k]) - work[6, k] * (R_wc - work[4, k])
        flux[j], T_w[j], _, T_i, df = wall_node_from(Th_s[j], Tc_s[j], hg_j, gm_j, p, p_b, cp_j,
                                                     R_wc, h_film, M_v, T_sat, ln_p, h_fg, T_g,
                                                     ln_pb, ln_dp_b)
        work[0, k], work[3, k], work[4, k] = T_i, Tc_s[j], R_wc
        work[5, k] = 1.0 / (R_wc * df)
        work[6, k] = (T_w[j] - Tc_s[j]) / (R_wc * R_wc * df)
        if j > 0:        # trapezoidal rule, summed in order as numpy.sum
            A_req += 0.5 * (1.0 / flux[j] + 1.0 / flux[j - 1]) * (q[j] - q[j - 1])
    return Th_s, Tc_s, T_w, flux, A_req, q


@njit(cache=True)
def hermite_T_from(h, hc, Tc, cp, T_guess):
    """:func:`hermite_T` with Newton's method started from `T_guess` [K] where that lies in
    the cell of `h` (NaN: from the chord); the same root to rounding (quadratic convergence
    to steps below 1e-12 of the cell)."""
    n = hc.shape[0]
    if h <= hc[0]:
        return Tc[0]
    if h >= hc[n - 1]:
        return Tc[n - 1]
    i = np.searchsorted(hc, h) - 1
    w = Tc[i + 1] - Tc[i]
    d0, d1 = cp[i] * w, cp[i + 1] * w
    dh = hc[i + 1] - hc[i]
    if Tc[i] <= T_guess <= Tc[i + 1]:
        t = (T_guess - Tc[i]) / w
    else:
        t = (h - hc[i]) / dh
    for _ in range(30):
        t2 = t * t
        t3 = t2 * t
        f = ((2 * t3 - 3 * t2 + 1) * hc[i] + (t3 - 2 * t2 + t) * d0 + (3 * t2 - 2 * t3) * hc[i + 1]
             + (t3 - t2) * d1 - h)
        df = (6 * t2 - 6 * t) * hc[i] + (3 * t2 - 4 * t + 1) * d0 + (6 * t - 6 * t2) * hc[i + 1] \
            + (3 * t2 - 2 * t) * d1
        step = f / df
        t = min(max(t - step, 0.0), 1.0)
        if abs(step) < 1e-12:      # quadratic convergence: t is then exact to rounding
            break
    return Tc[i] + t * w


@njit(cache=True)
def hermite_T(h, hc, Tc, cp):
    """Temperature [K] of enthalpy `h` on the cubic Hermite curve through the nodes
    (`Tc`, `hc`) with slopes `cp` (increasing `hc`); Newton in the cell, clamped to the ends."""
    n = hc.shape[0]
    if h <= hc[0]:
        return Tc[0]
    if h >= hc[n - 1]:
        return Tc[n - 1]
    i = np.searchsorted(hc, h) - 1
    w = Tc[i + 1] - Tc[i]
    d0, d1 = cp[i] * w, cp[i + 1] * w
    dh = hc[i + 1] - hc[i]
    t = (h - hc[i]) / dh
    for _ in range(30):
        t2 = t * t
        t3 = t2 * t
        f = ((2 * t3 - 3 * t2 + 1) * hc[i] + (t3 - 2 * t2 + t) * d0 + (3 * t2 - 2 * t3) * hc[i + 1]
             + (t3 - t2) * d1 - h)
        df = (6 * t2 - 6 * t) * hc[i] + (3 * t2 - 4 * t + 1) * d0 + (6 * t - 6 * t2) * hc[i + 1] \
            + (3 * t2 - 2 * t) * d1
        step = f / df
        t = min(max(t - step, 0.0), 1.0)
        if abs(step) < 1e-12:      # quadratic convergence: t is then exact to rounding
            break
    return Tc[i] + t * w
