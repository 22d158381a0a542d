"""The paper's claims R1-R11 (SPEC section 5) evaluated from computed study tables.

Nothing here is typed in: every model value is computed from the tables of
the f sweep and the operating map (:mod:`cryothermal.studies.sweeps`), only
the solved rows (``status == "ok"``) count, and a claim that the tables
cannot decide (no solved point, a grid without the points it needs) is
reported as not holding, with the reason in its note.

Interpretations and tolerances (each is repeated in the claim's note):

* R1: T_sc within -45 +- 5 degC and above the CO2 triple point at every map point.
* R2: p_sc within 13-32 bar +- 1 bar at every map point.
* R3: the "medium-to-high torque half" is C_r >= C_max(n)/2; "maximum torque"
  is C_r = C_max(n); "at most about 13 %" is read as <= 13.5 % at the points
  where P_comp < 0.4 kW; CLF falls strictly from each torque level to the next.
* R4: minima located on the f grid and refined by the parabola through the
  lowest point and its neighbours; the p_sc minimum must be interior.
* R5: the minimum over torque is interior (not at the lowest or highest torque
  of the grid), refined as in R4; "decreases as speed increases": from one speed
  to the next the torque of the minimum does not rise by more than a quarter of
  the torque step, and it is lower at the highest speed than at the lowest.
* R6: least-squares line m_ox(C_r) at each speed, R^2 >= 0.99.
* R7: at each speed T_3 at full load is below T_3 at the torque level before.
* R8: Q_ox_s / Q_cd_s within 3.2-3.7 at every point of the design map, Q_ox_s
  the same everywhere (relative spread < 1e-9).
* R9: at every map point solved in both cases, CLF(variant) <= 0.8 CLF(design).
* R10: exhaust T_ex at the map's maximum-power point within 450 +- 30 degC;
  T_ws within 20 +- 1 degC at every point.
* R11: relative residuals of eqs 1-3 and of the O2 and CO2 balances of the CO2
  vessel below 1e-6 at every solved point.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from ..properties import default_fluids
from .tables import counts, ok

T0 = 273.15
#: CO2 triple point temperature [K], from the property layer (Span-Wagner equation of state)
T_TRIPLE_CO2 = default_fluids().T_triple["CO2"]
R11_TOL = 1e-6


@dataclass
class Claim:
    """One claim of the paper and what the model gives."""

    id: str
    statement: str
    value: str
    holds: bool
    note: str = ""


STATEMENTS = {
    "R1": "Condensation ends (T_sc) at about -45 degC, and T_sc stays above the CO2 triple point "
          "(-56.6 degC) over the whole map.",
    "R2": "The CO2 vessel total pressure p_sc lies between 13 and 32 bar over the operating map.",
    "R3": "CLF = P_comp/P_engine falls as torque rises at each speed; it is below 10 % at medium to "
          "high torque, below 8 % at maximum torque, and at most about 13 % at the lowest loads, "
          "where P_comp < 0.4 kW.",
    "R4": "In the f sweeps at the minimum- and maximum-power points, p_sc is lowest near f = 1.3, the "
          "condensation start temperature near f = 1.5, and compressor power near f = 1.1-1.15.",
    "R5": "p_pcd and T_sc have a minimum over torque at each speed; the higher the speed, the lower "
          "the torque of the minimum.",
    "R6": "The oxygen flow m_ox is proportional to torque at a given speed.",
    "R7": "The superheated O2 temperature T_3 falls at high torque.",
    "R8": "The heat leak into the LOX vessel is 3.2-3.7 times that into the CO2 vessel; the LOX one "
          "is constant, the CO2 one varies with T_sc and load.",
    "R9": "With f about 1.1-1.15 and the closed loop at 2 bar, CLF is typically 30 % lower than in "
          "the design case.",
    "R10": "The exhaust is at about 450 degC before the cooler and the gas at about 20 degC after "
           "the separator.",
    "R11": "Eqs. 2 and 3 hold at every stationary point.",
}


# ----------------------------------------------------------------------------- helpers
def _fmt(v: float, nd: int = 3) -> str:
    return "nan" if v is None or not np.isfinite(v) else f"{v:.{nd}g}"


def _range(v: Iterable[float], nd: int = 3, scale: float = 1.0, offset: float = 0.0) -> str:
    a = np.asarray(list(v), float) * scale + offset
    a = a[np.isfinite(a)]
    if a.size == 0:
        return "nan"
    lo, hi = a.min(), a.max()
    return f"{lo:.{nd}g}" if np.isclose(lo, hi, rtol=1e-9, atol=0) else f"{lo:.{nd}g} to {hi:.{nd}g}"


def minimum(x, y) -> tuple[float, bool, float]:
    """Location of the minimum of y(x): (x_min, interior, y_min).

    The lowest sample, refined by the vertex of the parabola through it and
    its two neighbours when it is interior; at an end of the grid the end.
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    m = np.isfinite(x) & np.isfinite(y)
    x, y = x[m], y[m]
    if x.size == 0:
        return math.nan, False, math.nan
    o = np.argsort(x)
    x, y = x[o], y[o]
    k = int(np.argmin(y))
    if 0 < k < x.size - 1:
        a, b, c = np.polyfit(x[k - 1:k + 2], y[k - 1:k + 2], 2)
        if a > 0:
            xv = -b / (2 * a)
            if x[k - 1] <= xv <= x[k + 1]:
                return float(xv), True, float(c - b * b / (4 * a))
        return float(x[k]), True, float(y[k])
    return float(x[k]), False, float(y[k])


def _speed_curves(df: pd.DataFrame) -> list[tuple[float, pd.DataFrame]]:
    good = ok(df)
    return [(float(n), g.sort_values("C_r")) for n, g in good.groupby("n", sort=True)]


def _not_evaluable(cid: str, why: str) -> Claim:
    return Claim(cid, STATEMENTS[cid], "not evaluable", False, f"not evaluable: {why}")


def _has(df: pd.DataFrame | None, *cols: str) -> bool:
    return df is not None and len(ok(df)) > 0 and all(c in df.columns for c in cols)


def shorten(text: str, limit: int = 160) -> str:
    """`text` cut at a word boundary to at most `limit` characters."""
    text = " ".join(str(text).split())
    if len(text) <= limit:
        return text
    cut = text[:limit - 3].rsplit(" ", 1)[0].rstrip(",;:( ")
    return cut + "..."


def _failures(df: pd.DataFrame | None) -> str:
    """A short account of the failed points of a table."""
    if df is None or len(df) == 0:
        return ""
    c = counts(df)
    if c["failed"] + c["interrupted"] == 0:
        return ""
    bad = df[df["status"] != "ok"]
    reasons = bad["error"].value_counts()
    top = shorten(reasons.index[0]) if len(reasons) else ""
    txt = f"{c['failed']} failed and {c['interrupted']} not computed of {len(df)} points"
    return txt + (f" (most frequent reason: {top})" if top else "")


# ----------------------------------------------------------------------------- claims
def claim_R1(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "T_sc"):
        return _not_evaluable("R1", "no solved map point")
    g = ok(map_df)
    T = g["T_sc"].to_numpy(float)
    within = np.abs(T - T0 + 45.0) <= 5.0
    above = T > T_TRIPLE_CO2
    holds = bool(within.all() and above.all())
    value = f"T_sc from {_range(T, 3, 1, -T0)} degC over {len(g)} map points"
    note = (f"tolerance -45 +- 5 degC; {int((~within).sum())} points outside it; lowest T_sc "
            f"{T.min() - T0:.1f} degC against the triple point {T_TRIPLE_CO2 - T0:.1f} degC")
    if "T_wall_min_osh" in g.columns:
        w = g["T_wall_min_osh"].to_numpy(float)
        below = int((w < T_TRIPLE_CO2).sum())
        note += (f". Beyond the claim: the lowest OSH hot-side wall temperature is {w.min() - T0:.1f} degC;"
                 f" it is below the CO2 triple point (frost risk) at {below} of {len(g)} points")
    return Claim("R1", STATEMENTS["R1"], value, holds, note + "." + _sep(_failures(map_df)))


def _sep(text: str) -> str:
    return f" {text}." if text else ""


def claim_R2(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "p_sc"):
        return _not_evaluable("R2", "no solved map point")
    g = ok(map_df)
    p = g["p_sc"].to_numpy(float) / 1e5
    inside = (p >= 12.0) & (p <= 33.0)
    value = f"p_sc from {_range(p, 3)} bar over {len(g)} map points"
    note = (f"the paper's 13-32 bar with a tolerance of 1 bar; {int((~inside).sum())} points outside "
            f"12-33 bar")
    return Claim("R2", STATEMENTS["R2"], value, bool(inside.all()), note + "." + _sep(_failures(map_df)))


def claim_R3(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "CLF", "P_comp", "C_max"):
        return _not_evaluable("R3", "no solved map point")
    curves = _speed_curves(map_df)
    mono = []
    half, full, low = [], [], []
    for _n, g in curves:
        clf = g["CLF"].to_numpy(float)
        mono.append(bool(len(clf) >= 2 and np.all(np.diff(clf) < 0)))
        half += list(clf[g["C_r"].to_numpy() >= 0.5 * g["C_max"].to_numpy() * (1 - 1e-9)])
        full += list(clf[g["C_r"].to_numpy() >= g["C_max"].to_numpy() * (1 - 1e-6)])
        low += list(clf[g["P_comp"].to_numpy() < 400.0])
    half, full, low = (np.asarray(a) for a in (half, full, low))
    ok_mono = all(mono)
    ok_half = half.size > 0 and bool((half < 0.10).all())
    ok_full = full.size > 0 and bool((full < 0.08).all())
    ok_low = low.size == 0 or bool((low <= 0.135).all())
    falling = [f"{n:g}" for (n, _), m in zip(curves, mono) if not m]
    value = (f"CLF falls with torque at {sum(mono)}/{len(mono)} speeds; "
             f"upper half: max {_fmt(half.max() * 100 if half.size else math.nan)} %; "
             f"full load: {_range(full * 100)} %; "
             f"where P_comp < 0.4 kW: {_range(low * 100) if low.size else 'no such point'} %")
    parts = ["upper half is C_r >= C_max(n)/2; 'about 13 %' read as <= 13.5 %"]
    if falling:
        parts.append(f"CLF does not fall everywhere at {', '.join(falling)} rpm")
    if not ok_half:
        parts.append("above 10 % in the upper half" if half.size else "no point in the upper half")
    if not ok_full:
        parts.append("not below 8 % at full load" if full.size else "the grid has no full-load point")
    if not ok_low:
        parts.append(f"{int((low > 0.135).sum())} of {low.size} points with P_comp < 0.4 kW above 13.5 %")
    if low.size == 0:
        parts.append("no point with P_comp < 0.4 kW on this grid, that part is not tested")
    holds = ok_mono and ok_half and ok_full and ok_low
    return Claim("R3", STATEMENTS["R3"], value, bool(holds), "; ".join(parts) + "." + _sep(_failures(map_df)))


def claim_R4(sweep: pd.DataFrame) -> Claim:
    if not _has(sweep, "p_sc", "P_comp", "f"):
        return _not_evaluable("R4", "no solved f-sweep point")
    good = ok(sweep)
    vals, notes, holds = [], [], True
    labels = list(dict.fromkeys(sweep["point"]))
    for lab in labels:
        g = good[good["point"] == lab].sort_values("f")
        if len(g) < 3:
            holds = False
            vals.append(f"{lab}: fewer than 3 solved points")
            continue
        f = g["f"].to_numpy(float)
        fp, ip, _ = minimum(f, g["p_sc"])
        fP, _, _ = minimum(f, g["P_comp"])
        fd, idew, _ = minimum(f, g["T_dew"]) if "T_dew" in g else (math.nan, False, math.nan)
        fc, ics, _ = minimum(f, g["T_cs"]) if "T_cs" in g else (math.nan, False, math.nan)
        ok_p = ip and abs(fp - 1.3) <= 0.1 + 1e-9
        ok_P = 1.05 - 1e-9 <= fP <= 1.2 + 1e-9
        holds = holds and ok_p and ok_P

        def where(x, interior, f=f):
            if interior:
                return f"{x:.3g}"
            return f"{x:.3g} (end of the solved grid {f.min():.3g}-{f.max():.3g})"
        vals.append(f"{lab}: p_sc min at f = {where(fp, ip)}, P_comp min at f = {fP:.3g}, "
                    f"T_dew min at f = {where(fd, idew)}, T_cs min at f = {where(fc, ics)}")
        bits = []
        if not ok_p:
            bits.append("p_sc minimum not within 1.3 +- 0.1")
        if not ok_P:
            bits.append("P_comp minimum not within 1.05-1.2")
        if "g_deox" in g and "dp_osh_hot" in g:
            gd = g["g_deox"].to_numpy(float)
            dp = g["dp_osh_hot"].to_numpy(float)
            bits.append(f"over f, g_deox spans {_range(gd * 100, 4)} % and the OSH hot-side pressure "
                        f"drop {_range(dp / 1e5, 3)} bar, so the T_dew minimum lies "
                        f"{abs(fd - fp):.2g} from the p_sc minimum")
        if bits:
            notes.append(f"{lab}: " + "; ".join(bits))
        bad = sweep[(sweep["point"] == lab) & (sweep["status"] != "ok")]
        if len(bad):
            at = ", ".join(f"{v:.3g}" for v in bad["f_set"])
            notes.append(f"{lab}: {len(bad)} points not solved at f = {at} "
                         f"({shorten(bad['error'].iloc[0], 140)})")
    definition = ("Definitions: the condensation start temperature is T_dew, the CO2 dew point of the "
                  "compressed gas at the OSH inlet (pressure p_1, composition g_deox); it depends only "
                  "on the CO2 partial pressure there, so its minimum follows that of p_1 = p_sc + OSH "
                  "and post-cooler pressure drops, shifted only by those drops and by any change of "
                  "g_deox with f. T_cs is the compressed stream's temperature at the OSH hot outlet "
                  "(1st stage), T_sc the vessel's (2nd stage). The paper puts the condensation-start "
                  "minimum at f = 1.5; it is reported here, not tested. Minima refined by a parabola "
                  "through the lowest grid point and its neighbours")
    notes.append(definition)
    return Claim("R4", STATEMENTS["R4"], "; ".join(vals), bool(holds), ". ".join(notes) + ".")


def claim_R5(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "p_pcd", "T_sc"):
        return _not_evaluable("R5", "no solved map point")
    curves = [(n, g) for n, g in _speed_curves(map_df) if len(g) >= 3]
    if len(curves) < 2:
        return _not_evaluable("R5", "fewer than two speeds with three solved torques")
    vals, notes, holds = [], [], True
    for sym in ("p_pcd", "T_sc"):
        locs, interior, steps = [], [], []
        for _n, g in curves:
            c = g["C_r"].to_numpy(float)
            x, inn, _ = minimum(c, g[sym])
            locs.append(x)
            interior.append(inn)
            steps.append(np.median(np.diff(c)))
        tol = 0.25 * float(np.median(steps))
        ns = [n for n, _ in curves]
        no_min = [f"{n:g}" for n, i in zip(ns, interior) if not i]
        dec = all(b - a <= tol for a, b in zip(locs, locs[1:])) and locs[-1] < locs[0]
        h = not no_min and dec
        holds = holds and h
        where = ", ".join(f"{n:g} rpm: {x:.3g}{'' if i else ' (end)'}" for n, x, i in zip(ns, locs, interior))
        vals.append(f"{sym} minimum at C_r [N m] = {where}")
        if no_min:
            notes.append(f"{sym}: no interior minimum at {', '.join(no_min)} rpm (the lowest value is at "
                         f"an end of the torque range)")
        if not dec:
            notes.append(f"{sym}: the torque of the minimum does not decrease with speed")
    notes.append("interior means not at the lowest or highest torque of the grid; minima refined by a "
                 "parabola; decreasing allows a rise of a quarter torque step between neighbouring speeds")
    return Claim("R5", STATEMENTS["R5"], "; ".join(vals), bool(holds),
                 "; ".join(notes) + "." + _sep(_failures(map_df)))


def claim_R6(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "m_ox"):
        return _not_evaluable("R6", "no solved map point")
    r2s, icpt = [], []
    for _n, g in _speed_curves(map_df):
        if len(g) < 3:
            continue
        c = g["C_r"].to_numpy(float)
        m = g["m_ox"].to_numpy(float)
        a, b = np.polyfit(c, m, 1)
        res = m - (a * c + b)
        sst = float(((m - m.mean()) ** 2).sum())
        r2s.append(1.0 - float((res ** 2).sum()) / sst if sst > 0 else math.nan)
        icpt.append(b / (a * c.max()) if a != 0 else math.nan)
    if not r2s:
        return _not_evaluable("R6", "no speed with three solved torques")
    r2 = np.asarray(r2s)
    value = f"R^2 of m_ox against C_r from {_range(r2, 5)} over {len(r2)} speeds"
    icpt_txt = _range(np.asarray(icpt) * 100, 2)
    note = (f"criterion R^2 >= 0.99 at every speed; the line's intercept is {icpt_txt} % of the "
            f"full-load flow (0 would be strict proportionality)")
    holds = bool(np.all(r2 >= 0.99))
    return Claim("R6", STATEMENTS["R6"], value, holds, note + "." + _sep(_failures(map_df)))


def claim_R7(map_df: pd.DataFrame) -> Claim:
    if not _has(map_df, "T_3", "C_max"):
        return _not_evaluable("R7", "no solved map point")
    drops, bad, peaks = [], [], []
    for n, g in _speed_curves(map_df):
        if len(g) < 2:
            continue
        full = g["C_r"].to_numpy()[-1] >= g["C_max"].to_numpy()[-1] * (1 - 1e-6)
        T = g["T_3"].to_numpy(float)
        d = T[-1] - T[-2]
        drops.append(d)
        peaks.append(float(g["C_r"].to_numpy()[int(np.argmax(T))]))
        if not (d < 0 and full):
            bad.append(f"{n:g}")
    if not drops:
        return _not_evaluable("R7", "no speed with two solved torques")
    value = (f"change of T_3 over the last torque step: {_range(drops, 3)} K; T_3 highest at "
             f"C_r = {_range(peaks, 3)} N m")
    note = "T_3 at full load compared with the torque level before it, at each speed"
    if bad:
        note += f"; it does not fall (or full load is not solved) at {', '.join(bad)} rpm"
    return Claim("R7", STATEMENTS["R7"], value, not bad, note + "." + _sep(_failures(map_df)))


def claim_R8(frames: Iterable[pd.DataFrame | None]) -> Claim:
    rows = [ok(d) for d in frames if _has(d, "Q_ox_s", "Q_cd_s")]
    if not rows:
        return _not_evaluable("R8", "no solved point")
    g = pd.concat(rows)
    q_ox = g["Q_ox_s"].to_numpy(float)
    q_cd = g["Q_cd_s"].to_numpy(float)
    ratio = q_ox / q_cd
    spread_ox = (q_ox.max() - q_ox.min()) / abs(q_ox.mean())
    spread_cd = (q_cd.max() - q_cd.min()) / abs(q_cd.mean())
    in_range = bool(((ratio >= 3.2) & (ratio <= 3.7)).all())
    const = bool(spread_ox < 1e-9)
    value = (f"Q_ox_s/Q_cd_s from {_range(ratio, 3)}; Q_ox_s = {_range(q_ox, 4)} W, "
             f"Q_cd_s = {_range(q_cd, 4)} W over {len(g)} points")
    note = (f"criteria: ratio within 3.2-3.7 at every point of the design case's map, Q_ox_s constant "
            f"(relative spread {spread_ox:.1e}); Q_cd_s varies by {spread_cd * 100:.2g} % with T_sc")
    return Claim("R8", STATEMENTS["R8"], value, in_range and const, note + ".")


def claim_R9(map_df: pd.DataFrame | None, variant_map: pd.DataFrame | None) -> Claim:
    if variant_map is None or len(variant_map) == 0:
        return _not_evaluable("R9", "the variant was not computed")
    if not _has(map_df, "CLF"):
        return _not_evaluable("R9", "no solved design map point")
    if len(ok(variant_map)) == 0:
        return Claim("R9", STATEMENTS["R9"], "variant infeasible: no solved point", False,
                     "the variant does not solve at any map point. " + _failures(variant_map) + ".")
    key = ["n", "C_r"]
    a = ok(map_df)[key + ["CLF"]].round({"n": 6, "C_r": 6})
    b = ok(variant_map)[key + ["CLF"]].round({"n": 6, "C_r": 6})
    m = a.merge(b, on=key, suffixes=("_design", "_variant"))
    if len(m) == 0:
        return _not_evaluable("R9", "no map point solved in both cases")
    red = 1.0 - m["CLF_variant"].to_numpy(float) / m["CLF_design"].to_numpy(float)
    holds = bool((red >= 0.20).all())
    value = (f"CLF lower by {np.median(red) * 100:.3g} % (median; range {_range(red * 100, 3)} %) over "
             f"{len(m)} matching points")
    note = "criterion: at least 20 % lower at every map point solved in both cases"
    f_var = ok(variant_map)["f_set"].iloc[0] if "f_set" in variant_map else math.nan
    p_var = ok(variant_map)["p_c"].median() if "p_c" in variant_map else math.nan
    note += f"; variant f = {_fmt(f_var)}, p_c = {_fmt(p_var / 1e5)} bar"
    return Claim("R9", STATEMENTS["R9"], value, holds, note + "." + _sep(_failures(variant_map)))


def claim_R10(map_df: pd.DataFrame | None, frames: Iterable[pd.DataFrame | None]) -> Claim:
    if not _has(map_df, "T_ex", "P_engine", "T_ws"):
        return _not_evaluable("R10", "no solved map point")
    g = ok(map_df)
    top = g.loc[g["P_engine"].idxmax()]
    T_ex = float(top["T_ex"]) - T0
    rows = [ok(d) for d in frames if _has(d, "T_ws")]
    T_ws = pd.concat(rows)["T_ws"].to_numpy(float) - T0
    ok_ex = abs(T_ex - 450.0) <= 30.0
    ok_ws = bool((np.abs(T_ws - 20.0) <= 1.0).all())
    value = (f"T_ex = {T_ex:.0f} degC at the map's maximum power ({top['P_engine'] / 1e3:.3g} kW, "
             f"{top['n']:g} rpm), {_range(g['T_ex'], 3, 1, -T0)} degC over the map; T_ws = "
             f"{_range(T_ws, 3)} degC")
    note = "criteria: T_ex within 450 +- 30 degC at maximum power, T_ws within 20 +- 1 degC everywhere"
    return Claim("R10", STATEMENTS["R10"], value, bool(ok_ex and ok_ws), note + ".")


def r11_residuals(df: pd.DataFrame) -> pd.DataFrame:
    """Relative residuals of eqs 1-3 and of the CO2-vessel species balances at each solved row."""
    g = ok(df)
    f_set, f = g["f_set"], g["m_de"] / g["m_de_min"]
    gd, gi = g["g_deox"], g["g_iox"]
    out = pd.DataFrame(index=g.index)
    out["eq1"] = (f - f_set).abs() / f_set
    out["eq2"] = (g["m_de_min"] * (1 - gd) - g["Bf"] * g["m_ox"]).abs() / (g["Bf"] * g["m_ox"])
    out["eq3"] = (gi - f * gd / (f - 1 + gd)).abs() / gi
    out["O2"] = (g["m_de"] * gd - g["m_i"] * gi).abs() / (g["m_de"] * gd)
    out["CO2"] = (g["m_de"] * (1 - gd) - g["m_i"] * (1 - gi) - g["m_lcd"]).abs() / g["m_lcd"]
    return out


def claim_R11(frames: Iterable[pd.DataFrame | None]) -> Claim:
    need = ("m_de", "m_de_min", "g_deox", "g_iox", "Bf", "m_ox", "m_i", "m_lcd", "f_set")
    res = [r11_residuals(d) for d in frames if _has(d, *need)]
    if not res:
        return _not_evaluable("R11", "no solved point")
    r = pd.concat(res)
    worst = r.max()
    holds = bool((r.to_numpy() < R11_TOL).all())
    value = ("largest relative residual over " + f"{len(r)} points: " +
             ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    note = ("eq1: f = m_de/m_de_min; eq2: m_de_min (1 - g_deox) = Bf m_ox; eq3: g_iox = f g_deox/(f - 1 + "
            "g_deox); O2 and CO2: the CO2 vessel's species balances with O2 not dissolving. The stationary "
            "solver sets the flows from eq. 2 and the species balances, so these check that the reported "
            f"state is consistent with them; criterion < {R11_TOL:g}")
    return Claim("R11", STATEMENTS["R11"], value, holds, note + ".")


def evaluate_claims(sweep: pd.DataFrame | None = None, map: pd.DataFrame | None = None,  # noqa: A002
                    variant_map: pd.DataFrame | None = None,
                    variant_sweep: pd.DataFrame | None = None) -> list[Claim]:
    """Claims R1-R11 from the study tables of the design case and of the variant."""
    design = [sweep, map]
    return [
        claim_R1(map), claim_R2(map), claim_R3(map), claim_R4(sweep), claim_R5(map),
        claim_R6(map), claim_R7(map), claim_R8([map]), claim_R9(map, variant_map),
        claim_R10(map, design), claim_R11([sweep, map, variant_sweep, variant_map]),
    ]


def claims_frame(claims: Iterable[Claim]) -> pd.DataFrame:
    """The claims as a table: id, statement, value, holds, note."""
    return pd.DataFrame([asdict(c) for c in claims], columns=["id", "statement", "value", "holds", "note"])


__all__ = ["Claim", "STATEMENTS", "T_TRIPLE_CO2", "claims_frame", "evaluate_claims", "minimum",
           "r11_residuals"]
