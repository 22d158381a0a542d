"""The evaluation of each claim R1-R11 from the study tables (see :mod:`cryothermal.studies.claims`).

Every number used here is a limit of :data:`cryothermal.studies.claims.LIMITS`, taken by
:func:`~cryothermal.studies.claims.limit`; nothing is typed in.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import pandas as pd

from .claim_r12 import R12_BOOKED as R12_BOOKED  # R12, the system's mass (was defined here)
from .claim_r12 import claim_R12 as claim_R12
from .claim_tools import fmt, has, minimum, range_part, span, speed_curves
from .claims import R11_TOL, T0, T_TRIPLE_CO2, Claim, _claim, _not_evaluable, limit
from .tables import ok


def _upper(g: pd.DataFrame, frac: float) -> np.ndarray:
    return g["C_r"].to_numpy(float) >= frac * g["C_max"].to_numpy(float) * (1 - 1e-9)


def _full(g: pd.DataFrame) -> np.ndarray:
    return g["C_r"].to_numpy(float) >= g["C_max"].to_numpy(float) * (1 - 1e-6)


# ----------------------------------------------------------------------------- claims
def claim_R1(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "T_sc"):
        return _not_evaluable("R1", "no solved map point")
    g = ok(map_df)
    T = g["T_sc"].to_numpy(float)
    T_c, tol = limit("R1", "T_sc"), limit("R1", "T_sc_tol")
    within = np.abs(T - T0 - T_c) <= tol
    above = T > T_TRIPLE_CO2
    value = f"T_sc from {span(T, 3, 1, -T0)} degC over {len(g)} map points"
    parts = [(f"T_sc {T_c:g} +- {tol:g} degC at every point ({int((~within).sum())} of {len(g)} "
              f"outside)", bool(within.all())),
             (f"above the CO2 triple point {T_TRIPLE_CO2 - T0:.1f} degC (lowest {T.min() - T0:.1f})",
              bool(above.all()))]
    notes = []
    if not within.all():
        bad = g[~within]
        notes.append("outside at " + ", ".join(f"{r.n:g} rpm/{r.C_r:.3g} N m ({r.T_sc - T0:.1f} degC)"
                                              for r in bad.head(6).itertuples())
                     + (" ..." if len(bad) > 6 else "") + "; at low torque the heat leaks take a larger "
                     "share of the O2's cold (the paper's first factor)")
    if "T_wall_min_osh" in g.columns:
        w = g["T_wall_min_osh"].to_numpy(float)
        notes.append(f"beyond the claim: the lowest OSH hot-side wall temperature is {w.min() - T0:.1f} "
                     f"degC, below the triple point (frost risk) at {int((w < T_TRIPLE_CO2).sum())} of "
                     f"{len(g)} points")
    if "T_wall_coil" in g.columns:
        w = g["T_wall_coil"].to_numpy(float)
        notes.append(f"beyond the claim: the LOX evaporator coil's outer wall is at {span(w, 3, 1, -T0)} "
                     f"degC, below the triple point (frost) at {int((w < T_TRIPLE_CO2).sum())} of "
                     f"{len(g)} points")
    return _claim("R1", value, parts, notes, map_df)


def claim_R2(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "p_sc"):
        return _not_evaluable("R2", "no solved map point")
    g = ok(map_df)
    p = g["p_sc"].to_numpy(float) / 1e5
    lo, hi = limit("R2", "p_sc")
    parts = [range_part(p, lo, hi, "p_sc over the map", "bar")]
    value = f"p_sc from {span(p, 3)} bar over {len(g)} map points"
    notes = []
    below, above = int((p < lo).sum()), int((p > hi).sum())
    if below or above:
        notes.append(f"as written (no rounding) {below} points lie below {lo:g} bar and {above} above "
                     f"{hi:g} bar")
    return _claim("R2", value, parts, notes, map_df)


def claim_R3(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "CLF", "P_comp", "C_max"):
        return _not_evaluable("R3", "no solved map point")
    curves = speed_curves(map_df)
    up_f = limit("R3", "upper_fraction")
    c_up, c_full, c_max = limit("R3", "CLF_upper"), limit("R3", "CLF_full"), limit("R3", "CLF_max")
    P_hi = limit("R3", "P_comp_high")
    mono = [bool(np.all(np.diff(g["CLF"].to_numpy(float)) < 0)) for _, g in curves if len(g) >= 2]
    g = ok(map_df)
    clf, P = g["CLF"].to_numpy(float), g["P_comp"].to_numpy(float)
    half, full = clf[_upper(g, up_f)], clf[_full(g)]
    high = clf >= c_up
    worst = g.iloc[int(np.argmax(clf))]
    parts = [(f"CLF falls with torque at {sum(mono)} of {len(mono)} speeds",
              bool(all(mono)) if mono else None),
             (f"below {c_up:.0%} in the upper half (max {fmt(half.max() * 100 if half.size else math.nan)} "
              f"%)", bool((half < c_up).all()) if half.size else None),
             (f"below {c_full:.0%} at full load ({span(full * 100)} %)",
              bool((full < c_full).all()) if full.size else None),
             (f"at most {c_max:.0%} over the whole map (max {clf.max() * 100:.3g} % at {worst['n']:g} rpm, "
              f"{worst['C_r']:.3g} N m)", bool((clf <= c_max).all())),
             (f"P_comp < {P_hi / 1e3:g} kW where CLF >= {c_up:.0%} ({int(high.sum())} points, P_comp "
              f"{span(P[high] / 1e3) if high.any() else '-'} kW)", bool((P[high] < P_hi).all()))]
    value = (f"CLF {span(clf * 100)} % over the map; upper half max "
             f"{fmt(half.max() * 100 if half.size else math.nan)} %; full load {span(full * 100)} %")
    notes = []
    if "below_min_power" in g.columns:
        below = g["below_min_power"].to_numpy(float) > 0
        if below.any():
            notes.append(f"above the mission's minimum power (2.5 kW useful) CLF is at most "
                         f"{fmt(clf[~below].max() * 100 if (~below).any() else math.nan)} %")
    return _claim("R3", value, parts, notes, map_df)


def _sweep_minima(g: pd.DataFrame) -> dict:
    f = g["f"].to_numpy(float)
    out = {}
    for sym in ("p_sc", "P_comp", "T_dew", "T_cs"):
        out[sym] = minimum(f, g[sym]) if sym in g else (math.nan, False, math.nan)
    return out


#: the readings of R4's "condensation start temperature" (the paper does not define it):
#: (label, column or None, what the reading is and why it is judged or not)
R4_READINGS = (
    ("(a) dew point", "T_dew",
     "the CO2 dew point of the compressed gas at the OSH inlet, where condensation starts; it "
     "depends only on the CO2 partial pressure there, so its minimum follows that of p_sc, shifted by "
     "the pressure drops and by the change of g_deox with f"),
    ("(b) 1st-stage temperature", "T_cs",
     "the CO2 condensation temperature of the 1st cooling stage that Fig. 7 plots beside T_sc, read "
     "as the OSH's hot outlet (T_cs); the end of the 1st stage's condensation, not its start"),
    ("(c) the paper's own quantity", None,
     "not evaluable (definition): the paper puts this minimum at f = 1.5, 0.2 from the pressure "
     "minimum, which no dew point can do unless the pressure drops or the delivered composition "
     "change strongly with f; it does not say what temperature it computed (start, mean or end of "
     "condensation, at which pressure), and Fig. 7's curves did not survive, so that quantity "
     "cannot be recomputed"),
)


def claim_R4(sweep: pd.DataFrame) -> Claim:
    if not has(sweep, "p_sc", "P_comp", "f"):
        return _not_evaluable("R4", "no solved f-sweep point")
    good = ok(sweep)
    f_p, f_T, tol = limit("R4", "f_p_sc"), limit("R4", "f_T_start"), limit("R4", "f_tol")
    lo, hi = limit("R4", "f_P_comp")
    parts, vals, notes = [], [], []
    for lab in dict.fromkeys(sweep["point"]):
        g = good[good["point"] == lab].sort_values("f")
        if len(g) < 3:
            parts.append((f"{lab}: fewer than 3 solved points", None))
            continue
        m = _sweep_minima(g)
        (xp, ip, _), (xP, iP, _) = m["p_sc"], m["P_comp"]
        end = f" (end of the solved grid {g['f'].min():.3g}-{g['f'].max():.3g})"
        edge = " at the end of the solved grid, so no minimum"
        parts.append((f"{lab}: p_sc minimum at f = {xp:.3g}{'' if ip else edge} (paper: {f_p:g} +- {tol:g})",
                      bool(ip and abs(xp - f_p) <= tol + 1e-9)))
        for name, col, _why in R4_READINGS:
            if col is None:
                parts.append((f"{lab}: condensation start temperature, reading {name}: not evaluable "
                              f"(definition)", None))
                continue
            xd, idw, _ = m[col]
            parts.append((f"{lab}: condensation start temperature, reading {name} ({col}): minimum at "
                          f"f = {xd:.3g}{'' if idw else edge} (paper: {f_T:g} +- {tol:g})",
                          bool(idw and abs(xd - f_T) <= tol + 1e-9) if col in g else None))
        parts.append((f"{lab}: P_comp minimum at f = {xP:.3g}{'' if iP else edge} (paper: {lo:g}-{hi:g})",
                      bool(iP and lo - 1e-9 <= xP <= hi + 1e-9)))
        (xd, idw, _), (xc, ic, _) = m["T_dew"], m["T_cs"]
        vals.append(f"{lab}: minima at f = {xp:.3g}{'' if ip else end} (p_sc), {xd:.3g}"
                    f"{'' if idw else end} (T_dew), {xP:.3g}{'' if iP else end} (P_comp), {xc:.3g}"
                    f"{'' if ic else end} (T_cs)")
        if "g_deox" in g and "dp_osh_hot" in g:
            notes.append(f"{lab}: over f, g_deox spans {span(g['g_deox'] * 100, 4)} % and the OSH hot-side "
                         f"pressure drop {span(g['dp_osh_hot'] / 1e5, 3)} bar, so the T_dew minimum lies "
                         f"{abs(xd - xp):.2g} from the p_sc minimum")
    notes.append("the paper's 'condensation start temperature' is not defined; its readings: "
                 + "; ".join(f"{name}: {why}" for name, _c, why in R4_READINGS)
                 + ". T_sc is the vessel (2nd stage)")
    return _claim("R4", "; ".join(vals), parts, notes, sweep)


def claim_R5(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "p_pcd", "T_sc"):
        return _not_evaluable("R5", "no solved map point")
    curves = [(n, g) for n, g in speed_curves(map_df) if len(g) >= 3]
    if len(curves) < 2:
        return _not_evaluable("R5", "fewer than two speeds with three solved torques")
    parts, vals = [], []
    ns = [n for n, _ in curves]
    for sym in ("p_pcd", "T_sc"):
        mins = [minimum(g["C_r"], g[sym]) for _, g in curves]
        locs = [x for x, _, _ in mins]
        no_min = [f"{n:g}" for n, (_, i, _) in zip(ns, mins) if not i]
        rises = [f"{a:g}-{b:g}" for a, b, xa, xb in zip(ns, ns[1:], locs, locs[1:]) if not xb < xa]
        parts.append((f"{sym}: interior minimum at every speed"
                      + (f" (none at {', '.join(no_min)} rpm)" if no_min else ""), not no_min))
        parts.append((f"{sym}: the torque of the minimum falls with speed"
                      + (f" (not between {', '.join(rises)} rpm)" if rises else ""), not rises))
        vals.append(f"{sym} minimum at C_r [N m] = " + ", ".join(
            f"{n:g} rpm: {x:.3g}{'' if i else ' (end)'}" for n, (x, i, _) in zip(ns, mins)))
    note = ("interior means not at the lowest or highest torque of the grid; minima refined by a "
            "parabola through the lowest point and its neighbours")
    return _claim("R5", "; ".join(vals), parts, [note], map_df)


def claim_R6(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "m_ox"):
        return _not_evaluable("R6", "no solved map point")
    r2s, icpt = [], []
    for _n, g in speed_curves(map_df):
        if len(g) < 3:
            continue
        c, m = g["C_r"].to_numpy(float), g["m_ox"].to_numpy(float)
        a, b = np.polyfit(c, m, 1)
        sst = float(((m - m.mean()) ** 2).sum())
        r2s.append(1.0 - float(((m - a * c - b) ** 2).sum()) / sst if sst > 0 else math.nan)
        icpt.append(b / (a * c.max() + b) if a * c.max() + b != 0 else math.nan)
    if not r2s:
        return _not_evaluable("R6", "no speed with three solved torques")
    r2, ic = np.asarray(r2s), np.asarray(icpt)
    i_lim, r_lim = limit("R6", "intercept"), limit("R6", "R2")
    parts = [(f"a straight line at every speed (R^2 {span(r2, 5)} >= {r_lim:g})", bool(np.all(r2 >= r_lim))),
             (f"through the origin: intercept {span(ic * 100, 2)} % of the full-load flow (allowed "
              f"+-{i_lim:.0%})", bool(np.all(np.abs(ic) <= i_lim)))]
    value = f"R^2 {span(r2, 5)}; intercept {span(ic * 100, 2)} % of full-load m_ox over {len(r2)} speeds"
    notes = ["the intercept is the engine's friction: its fuel flow is a Willans line (fuel rate linear "
             "in torque with an intercept at zero torque), and m_ox follows the fuel by stoichiometry"]
    return _claim("R6", value, parts, notes, map_df)


def claim_R7(map_df: pd.DataFrame) -> Claim:
    if not has(map_df, "T_3", "C_max"):
        return _not_evaluable("R7", "no solved map point")
    frac = limit("R7", "upper_fraction")
    bad, drops, ncurves = [], [], 0
    for n, g in speed_curves(map_df):
        up = g[_upper(g, frac)]
        if len(up) < 2 or not _full(up).any():
            continue
        ncurves += 1
        d = np.diff(up["T_3"].to_numpy(float))
        drops.append(float(d[-1]))
        if not np.all(d < 0):
            bad.append(f"{n:g}")
    if not ncurves:
        return _not_evaluable("R7", "no speed with two solved torques in the upper half, full load included")
    parts = [(f"T_3 falls over the upper half of the torque range at {ncurves - len(bad)} of {ncurves} "
              "speeds" + (f" (not at {', '.join(bad)} rpm)" if bad else ""), not bad)]
    value = f"change of T_3 over the last torque step: {span(drops, 3)} K"
    return _claim("R7", value, parts, (), map_df)


def claim_R8(frames: Iterable[pd.DataFrame | None]) -> Claim:
    rows = [ok(d) for d in frames if has(d, "Q_ox_s", "Q_cd_s")]
    if not rows:
        return _not_evaluable("R8", "no solved point")
    g = pd.concat(rows)
    q_ox, q_cd = g["Q_ox_s"].to_numpy(float), g["Q_cd_s"].to_numpy(float)
    ratio = q_ox / q_cd
    lo, hi = limit("R8", "ratio")
    s_ox = (q_ox.max() - q_ox.min()) / abs(q_ox.mean())
    s_cd = (q_cd.max() - q_cd.min()) / abs(q_cd.mean())
    parts = [range_part(ratio, lo, hi, "Q_ox_s/Q_cd_s over the points", "", nd=3),
             (f"Q_ox_s constant (relative spread {s_ox:.1e})", bool(s_ox < 1e-9)),
             (f"Q_cd_s varies ({s_cd * 100:.2g} %)", bool(s_cd > 1e-4))]
    value = (f"Q_ox_s/Q_cd_s from {span(ratio, 3)}; Q_ox_s = {span(q_ox, 4)} W, Q_cd_s = {span(q_cd, 4)} W "
             f"over {len(g)} points")
    notes = []
    if "T_sc" in g:
        notes.append(f"the ratio follows (T_amb - T_so)/(T_amb - T_sc): T_sc spans "
                     f"{span(g['T_sc'], 3, 1, -T0)} degC ({np.ptp(g['T_sc'].to_numpy(float)):.2g} K) over "
                     f"these points")
    return _claim("R8", value, parts, notes)


def _reduction(map_df, variant_map) -> np.ndarray | None:
    key = ["n", "C_r"]
    a = ok(map_df)[key + ["CLF"]].round({"n": 6, "C_r": 6})
    b = ok(variant_map)[key + ["CLF"]].round({"n": 6, "C_r": 6})
    m = a.merge(b, on=key, suffixes=("_design", "_variant"))
    return None if len(m) == 0 else 1.0 - m["CLF_variant"].to_numpy(float) / m["CLF_design"].to_numpy(float)


def claim_R9(map_df: pd.DataFrame | None, variant_map: pd.DataFrame | None,
             ours_map: pd.DataFrame | None = None) -> Claim:
    if variant_map is None or len(variant_map) == 0:
        return _not_evaluable("R9", "the variant was not computed")
    if not has(map_df, "CLF"):
        return _not_evaluable("R9", "no solved design map point")
    if len(ok(variant_map)) == 0:
        return _claim("R9", "variant infeasible: no solved point",
                      [("the variant runs at some map point", False)], (), variant_map)
    red = _reduction(map_df, variant_map)
    if red is None:
        return _not_evaluable("R9", "no map point solved in both cases")
    target, tol = limit("R9", "reduction"), limit("R9", "reduction_tol")
    med = float(np.median(red))
    parts = [(f"CLF lower at every point (lower at {int((red > 0).sum())} of {red.size})",
              bool((red > 0).all())),
             (f"median reduction {med * 100:.3g} % (paper: {target:.0%} +- {tol:.0%})",
              bool(abs(med - target) <= tol + 1e-12))]
    value = f"CLF lower by {med * 100:.3g} % (median; range {span(red * 100, 3)} %) over {red.size} points"
    sp = ok(variant_map)
    notes = []
    if {"f_set", "p_c", "p_so", "g_sox"} <= set(sp.columns):
        notes.append(f"the paper's variant: f = {fmt(sp['f_set'].iloc[0])}, p_c = "
                     f"{fmt(sp['p_c'].median() / 1e5)} bar (median; its P loop holds the set point with an "
                     f"offset), p_so = {fmt(sp['p_so'].median() / 1e5)} bar, g_sox = "
                     f"{fmt(sp['g_sox'].median())} as in the design case")
    if ours_map is not None and has(ours_map, "CLF"):
        r2 = _reduction(map_df, ours_map)
        if r2 is not None:
            g2 = fmt(ok(ours_map)["g_sox"].median())
            notes.append(f"our second variant (not the paper's: also g_sox = {g2}, the same O2 excess in "
                         f"the denser charge) lowers CLF by {np.median(r2) * 100:.3g} % (median; range "
                         f"{span(r2 * 100, 3)} %)")
    return _claim("R9", value, parts, notes, variant_map)


def _x_cool_note(g: pd.DataFrame, top: pd.Series, engine_map) -> str:
    """The flag of R10's coolant fraction when it sits in the top of its plausible range ('' if not)."""
    from ..plant import engine
    from .calibration import PARAMETERS
    u = next(u for u in PARAMETERS if u.path == "engine_map.x_cool")
    x = float(engine_map.x_cool)
    pos = (x - u.lo) / (u.hi - u.lo)
    if pos < limit("R10", "x_cool_top") - 1e-9:
        return ""
    if "g_r" in g:
        xs = np.array([engine.x_cool(engine_map, float(r)) for r in g["g_r"].to_numpy(float)])
        x_top = engine.x_cool(engine_map, float(top["g_r"]))
        over = (f"{x_top:.0%} of the fuel's LHV into the coolant at the maximum-power point, where T_ex "
                f"is judged ({span(xs * 100, 2)} % over the map, the part-load ratios raising it at low "
                f"load)")
    else:
        over = f"{x:.0%} of the fuel's LHV into the coolant at full load"
    return (f"caution: T_ex rests on engine_map.x_cool = {x:.3g}, at {pos:.0%} of its plausible range "
            f"{u.lo:g}-{u.hi:g} ({u.source.split(' (')[0]}): it puts {over}, at the top of what is "
            f"plausible; a lower, likelier x_cool gives a hotter exhaust")


def claim_R10(map_df: pd.DataFrame | None, frames: Iterable[pd.DataFrame | None],
              engine_map=None) -> Claim:
    """R10; with `engine_map` (the parameter set's) the note flags an x_cool at the top of its range."""
    if not has(map_df, "T_ex", "P_engine", "T_ws"):
        return _not_evaluable("R10", "no solved map point")
    g = ok(map_df)
    top = g.loc[g["P_engine"].idxmax()]
    T_ex = float(top["T_ex"]) - T0
    T_ws = pd.concat([ok(d) for d in frames if has(d, "T_ws")])["T_ws"].to_numpy(float) - T0
    ex, ex_t, ws, ws_t = (limit("R10", k) for k in ("T_ex", "T_ex_tol", "T_ws", "T_ws_tol"))
    parts = [(f"T_ex at maximum power {T_ex:.0f} degC (paper: {ex:g} +- {ex_t:g})",
              bool(abs(T_ex - ex) <= ex_t)),
             (f"T_ws {span(T_ws, 3)} degC (paper: {ws:g} +- {ws_t:g} everywhere)",
              bool((np.abs(T_ws - ws) <= ws_t).all()))]
    value = (f"T_ex = {T_ex:.0f} degC at the map's maximum power ({top['P_engine'] / 1e3:.3g} kW, "
             f"{top['n']:g} rpm), {span(g['T_ex'], 3, 1, -T0)} degC over the map; "
             f"T_ws = {span(T_ws, 3)} degC")
    notes = [_x_cool_note(g, top, engine_map)] if engine_map is not None else []
    return _claim("R10", value, parts, notes)


def r11_residuals(df: pd.DataFrame) -> pd.DataFrame:
    """Relative residuals of eqs 1-3 and of the CO2-vessel species balances at each solved row.

    With the real CO2-O2 equilibrium (columns ``m_O2l``, ``w_O2l``: O2 stored dissolved in the
    liquid) eq. 2 is on the O2 burnt and eq. 3 is its generalised form (plant.co2_vessel);
    without those columns, or with them zero, the paper's.
    """
    g = ok(df)
    f_set, f = g["f_set"], g["m_de"] / g["m_de_min"]
    gd, gi = g["g_deox"], g["g_iox"]
    m_O2l = g["m_O2l"] if "m_O2l" in g else 0.0 * gd
    w = g["w_O2l"] if "w_O2l" in g else 0.0 * gd
    out = pd.DataFrame(index=g.index)
    out["eq1"] = (f - f_set).abs() / f_set
    m_burnt = g["m_ox"] - m_O2l
    out["eq2"] = (g["m_de_min"] * (1 - gd) - g["Bf"] * m_burnt).abs() / (g["Bf"] * m_burnt)
    G = (f * gd / (1 - gd) - w / (1 - w)) / (f - 1)
    out["eq3"] = (gi - (f * gd / (f - 1 + gd)).where(w == 0, G / (1 + G))).abs() / gi
    out["O2"] = (g["m_de"] * gd - g["m_i"] * gi - m_O2l).abs() / (g["m_de"] * gd)
    out["CO2"] = (g["m_de"] * (1 - gd) - g["m_i"] * (1 - gi) - g["m_lcd"]).abs() / g["m_lcd"]
    return out


def claim_R11(frames: Iterable[pd.DataFrame | None]) -> Claim:
    need = ("m_de", "m_de_min", "g_deox", "g_iox", "Bf", "m_ox", "m_i", "m_lcd", "f_set")
    good = [ok(d) for d in frames if has(d, *need)]
    if not good:
        return _not_evaluable("R11", "no solved point")
    r = pd.concat([r11_residuals(d) for d in good])
    g = pd.concat(good)
    f = g["m_de"] / g["m_de_min"]
    gd, gi = g["g_deox"], g["g_iox"]
    written = ((gi - f * gd / (f - 1 + gd)).abs() / gi).to_numpy(float)
    w = g["w_O2l"].to_numpy(float) if "w_O2l" in g else np.zeros(len(g))
    dissolves = bool(np.any(w > 0))
    k = int(np.argmax(written))
    g_eq3 = float(f.iloc[k] * gd.iloc[k] / (f.iloc[k] - 1 + gd.iloc[k]))
    worst = r.max()
    parts = [(f"eqs 1, 2, the generalised eq. 3 and the species balances: every relative residual below "
              f"{R11_TOL:g}", bool((r.to_numpy() < R11_TOL).all())),
             (f"eq. 3 as the paper writes it: largest relative residual {written.max():.2g}",
              bool((written < R11_TOL).all()))]
    value = (f"largest relative residual over {len(r)} points: "
             + ", ".join(f"{k_} {v:.1e}" for k_, v in worst.items())
             + f"; eq. 3 as written {written.max():.1e}")
    notes = ["eq1: f = m_de/m_de_min; eq2: m_de_min (1 - g_deox) = Bf m_ox (m_ox the O2 burnt); eq3 "
             "generalised: g_iox/(1 - g_iox) = (f g_deox/(1 - g_deox) - w_l/(1 - w_l))/(f - 1), w_l the "
             "liquid's O2 mass fraction (w_l = 0 gives the paper's g_iox = f g_deox/(f - 1 + g_deox)); "
             "O2 and CO2: the CO2 vessel's species balances, with the O2 stored dissolved in the liquid"]
    if dissolves:
        row = g.iloc[k]
        notes.append(f"eq. 3 as written assumes no O2 dissolves in the liquid CO2; with the real CO2-O2 "
                     f"equilibrium (w_l up to {w.max() * 100:.2g} %) it is off by up to "
                     f"{written.max() * 100:.2g} % (at {row['n']:g} rpm, {row['C_r']:.3g} N m: g_iox "
                     f"{row['g_iox']:.4f} against {g_eq3:.4f} "
                     f"from eq. 3), a consequence of the physics, not of the solver; the generalised form "
                     f"holds to the solver's tolerance")
    return _claim("R11", value, parts, notes)
