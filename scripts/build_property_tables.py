"""Build the property tables of ``cryothermal.properties.tables`` from CoolProp's HEOS.

Run: ``python scripts/build_property_tables.py [--out FILE]`` (default: the package's
``src/cryothermal/properties/data/fluid_tables.npz``; about a minute).

What is tabulated (ranges chosen from a record of every property call of the design
points, an operating map, an f sweep and a simulated torque step, with margins; the
low-pressure ends from the report's variant sweep, whose ``min_power`` point at f = 1.05
meets O2 gas at 2.3 kPa, CO2 gas at 11 kPa and liquid water at 19 kPa in the water
separator, the recirculation and the OMM):

* gas (Helmholtz EOS, gas phase imposed as in the exact path) of CO2, O2 and H2O:
  ``h, s, ln rho, cp, mu, k`` on (u = ln p, y = T - T_b(u)), where ``T_b`` is the
  saturation temperature (the table's own, extended linearly in ln p past its ends),
  so the grid lines follow the dew line and the grid is finest next to it;
* saturated liquid and vapour against T and against ln p: ``ln p`` (or ``T``),
  ``h_l, h_v, ln rho_l, ln rho_v, cp_l, cp_v``; CO2's curve is HEOS's, continued
  below the triple point (metastable liquid) as the exact path does;
* liquid water (the separator drain) on (ln p, T).

Node derivatives are central differences of HEOS with steps of 1e-3 K and 1e-5 in ln p
(their truncation error is ~1e-9 relative, far below the interpolation error).
Enthalpies are referred to the ideal gas at 298.15 K (see ``fluids.py``).
"""

from __future__ import annotations

import argparse
import math
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import CoolProp.CoolProp as CP  # noqa: E402

from cryothermal.properties.fluids import P_IDEAL, R_UNIVERSAL, SPECIES, T_REF  # noqa: E402

DT, DU = 1e-3, 1e-5           # finite-difference steps [K], [-]


def _nodes(*segments):
    """Graded nodes from (start, step) segments and the last node."""
    out = [np.arange(a, b, d) for (a, d), (b, _) in zip(segments[:-1], segments[1:])]
    return np.concatenate(out + [[segments[-1][0]]])


#: dew-relative temperature nodes y = T - T_b [K]: finest next to the dew line, where
#: CO2's cp changes fastest (the worst errors of the accuracy test are there)
Y_FINE = _nodes((-3.0, 0.25), (10.0, 1.0), (40.0, 2.5), (100.0, 5.0), (300.0, 20.0), (900.0, 0))
#: water vapour is only met far from its dew line (engine exhaust, < 12 kPa)
Y_H2O = _nodes((-3.0, 1.0), (40.0, 5.0), (100.0, 20.0), (660.0, 0))
#: per fluid: saturation range [K] (T_lo, T_hi), T_b join temperature [K], gas p range [Pa],
#: y nodes, ln p step of the gas table; ranges from the record of the model's calls.  The
#: lowest segments (CO2 from 1.6 kPa, O2 from 0.9 kPa; liquid water from 4.5 kPa below) were
#: prepended later for the report's variant sweep (see the module docstring): whole steps
#: before the former first node, so every former node, and every value between them, is
#: unchanged.  Below the saturation table (CO2 under 180 K) T_b is the straight line in ln p:
#: at 2 kPa it is 93 K, some 60 K under CO2's frost point there (about 155 K), so the grid
#: starts colder than any CO2 gas the plant can have at such pressures.
SPEC = {
    # ln p step 0.025 above 5 bar, where CO2 meets its dew line at up to 47 bar
    "CO2": dict(sat=(180.0, 298.0), join=295.0, y=Y_FINE[Y_FINE <= 720.0],
                u=_nodes((math.log(2.0e4) - 2.5, 0.1), (math.log(2.0e4), 0.1), (math.log(5.0e5), 0.025),
                         (math.log(6.5e6), 0))),
    "O2": dict(sat=(56.0, 150.0), join=125.0, y=Y_FINE,
               u=_nodes((math.log(5.0e3) - 1.7, 0.1), (math.log(5.0e3), 0.1), (math.log(8.0e6), 0))),
    "H2O": dict(sat=(273.16, 420.0), join=400.0, y=Y_H2O,
                u=_nodes((math.log(1.0e3), 0.25), (math.log(5.0e4), 0))),
}
SAT_DT, SAT_DU = 0.2, 0.01  # saturation grid steps [K], [-]
#: ideal-gas tables: T range and step [K]
IDEAL_T = {"CO2": (120.0, 1100.0, 0.5), "O2": (50.0, 1100.0, 0.5), "H2O": (250.0, 1100.0, 0.5)}


def _h0(fluid):
    st = CP.AbstractState("HEOS", fluid)
    st.update(CP.PT_INPUTS, P_IDEAL, T_REF)
    return st.hmass()


def _ideal(st, T, h0):
    """Ideal-gas h, s (at P_IDEAL) and cp at `T`."""
    st.specify_phase(CP.iphase_gas)
    st.update(CP.PT_INPUTS, P_IDEAL, T)
    return [st.hmass() - h0, st.smass(), st.cp0mass()]


def _single(st, T, p, phase, h0, transport=True):
    """Departures from the ideal gas (h, s, ln Z, cp) and, for a gas, mu and k."""
    try:
        ig = _ideal(st, T, h0)
        st.specify_phase(phase)
        st.update(CP.PT_INPUTS, p, T)
        R = R_UNIVERSAL / 1000.0 / st.molar_mass()
        out = [st.hmass() - h0 - ig[0], st.smass() - ig[1] + R * math.log(p / P_IDEAL),
               math.log(st.rhomass() * R * T / p), st.cpmass() - ig[2]]
    except ValueError:
        return [math.nan] * (6 if transport else 4)
    if transport:
        try:
            out += [st.viscosity(), st.conductivity()]
        except ValueError:
            out += [math.nan, math.nan]
    return out


def _sat(st, x, h0, by_T):
    try:
        st.unspecify_phase()
        v = []
        for q in (0.0, 1.0):
            if by_T:
                st.update(CP.QT_INPUTS, q, x)
            else:
                st.update(CP.PQ_INPUTS, math.exp(x), q)
            v.append((st.hmass() - h0, math.log(st.rhomass()), st.cpmass()))
        first = math.log(st.p()) if by_T else st.T()
    except ValueError:
        return [math.nan] * 7
    (hl, rl, cl), (hv, rv, cv) = v
    return [first, hl, hv, rl, rv, cl, cv]


def sat_table(fluid, by_T):
    """1-D saturation table against T (``by_T``) or ln p."""
    st = CP.AbstractState("HEOS", fluid)
    h0 = _h0(fluid)
    T_lo, T_hi = SPEC[fluid]["sat"]
    if by_T:
        x0, dx = T_lo, SAT_DT
        n = int(round((T_hi - T_lo) / dx)) + 1
        d = DT
    else:
        st.update(CP.QT_INPUTS, 1.0, T_lo)
        u_lo = math.log(st.p())
        st.update(CP.QT_INPUTS, 1.0, T_hi)
        u_hi = math.log(st.p())
        x0, dx = u_lo, SAT_DU
        n = int((u_hi - u_lo) / dx) + 1
        d = DU
    D = np.empty((n, 2, 7))
    for i in range(n):
        x = x0 + i * dx
        D[i, 0] = _sat(st, x, h0, by_T)
        D[i, 1] = (np.array(_sat(st, x + d, h0, by_T)) - _sat(st, x - d, h0, by_T)) / (2 * d)
    return x0, dx, D


def ideal_table(fluid):
    """1-D ideal-gas table against T: h, s at P_IDEAL, cp (slopes by central differences)."""
    st = CP.AbstractState("HEOS", fluid)
    h0 = _h0(fluid)
    T0, T1, dT = IDEAL_T[fluid]
    n = int(round((T1 - T0) / dT)) + 1
    D = np.empty((n, 2, 3))
    for i in range(n):
        T = T0 + i * dT
        D[i, 0] = _ideal(st, T, h0)
        D[i, 1] = (np.array(_ideal(st, T + DT, h0)) - _ideal(st, T - DT, h0)) / (2 * DT)
    return T0, dT, D


def base_line(fluid, join_u):
    """T_b(u) of the gas grid: HEOS's saturation temperature between the ends of the
    saturation table (its first node and ``join_u``), straight in ln p beyond.

    The package computes T_b from its saturation table, which agrees with HEOS to
    1e-11 K; that difference moves the interpolated values by < 1e-7 J/kg.
    """
    st = CP.AbstractState("HEOS", fluid)
    st.update(CP.QT_INPUTS, 1.0, SPEC[fluid]["sat"][0])
    u_lo = math.log(st.p())

    def T_sat(u):
        st.update(CP.PQ_INPUTS, math.exp(u), 1.0)
        return st.T()

    def Tb(u):
        x = min(max(u, u_lo), join_u)
        slope = (T_sat(x + DU) - T_sat(x - DU)) / (2 * DU)
        return T_sat(x) + slope * (u - x)
    return Tb


def gas_table(fluid, liquid=False):
    """2-D gas (or liquid) table on (ln p, T - T_b)."""
    sp = SPEC[fluid]
    st = CP.AbstractState("HEOS", fluid)
    h0 = _h0(fluid)
    if liquid:
        # from 4.5 kPa: the separator's drain of the report's variant sweep is at 19 kPa
        unodes = _nodes((math.log(2.0e4) - 1.5, 0.25), (math.log(2.0e4), 0.25),
                        (math.log(1.0e6), 0))
        y = np.arange(274.0, 372.01, 2.0)
        Tb = lambda u: 0.0  # noqa: E731  plain temperature axis
        phase, q, tr = CP.iphase_liquid, 4, False
    else:
        unodes, y = sp["u"], sp["y"]
        Tb = base_line(fluid, sp["join_u"])
        phase, q, tr = CP.iphase_gas, 6, True
    D = np.empty((len(unodes), len(y), 2, 2, q))
    for i, u in enumerate(unodes):
        for j, yj in enumerate(y):
            f = {}
            for a in (-1, 0, 1):
                ua = u + a * DU
                Ta = Tb(ua) + yj
                for b in (-1, 0, 1):
                    f[a, b] = np.array(_single(st, Ta + b * DT, math.exp(ua), phase, h0, tr))
            D[i, j, 0, 0] = f[0, 0]
            D[i, j, 1, 0] = (f[1, 0] - f[-1, 0]) / (2 * DU)
            D[i, j, 0, 1] = (f[0, 1] - f[0, -1]) / (2 * DT)
            D[i, j, 1, 1] = (f[1, 1] - f[1, -1] - f[-1, 1] + f[-1, -1]) / (4 * DU * DT)
    return unodes, y, D


def _put2(out, key, unodes, y, D):
    out[f"{key}/u"] = unodes
    out[f"{key}/y"] = y
    out[f"{key}/D_values"] = D[:, :, 0, 0]
    out[f"{key}/D_slopes"] = D.astype(np.float32)


def build() -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for fluid in SPECIES:
        t0 = time.time()
        ref = CP.AbstractState("HEOS", fluid)
        out[f"{fluid}/const"] = np.array([ref.molar_mass(), ref.Ttriple(), ref.T_critical(),
                                          ref.p_critical()])
        for name, by_T in (("satT", True), ("satp", False)):
            x0, dx, D = sat_table(fluid, by_T)
            out[f"{fluid}/{name}/x"] = np.array([x0, dx])
            out[f"{fluid}/{name}/D"] = D
        ref.update(CP.QT_INPUTS, 1.0, SPEC[fluid]["join"])
        SPEC[fluid]["join_u"] = math.log(ref.p())
        out[f"{fluid}/gas/join_u"] = np.array([SPEC[fluid]["join_u"]])
        x0, dx, D = ideal_table(fluid)
        out[f"{fluid}/ideal/x"] = np.array([x0, dx])
        out[f"{fluid}/ideal/D"] = D
        _put2(out, f"{fluid}/gas", *gas_table(fluid))
        if fluid == "H2O":
            _put2(out, f"{fluid}/liquid", *gas_table(fluid, liquid=True))
        print(f"{fluid}: {time.time() - t0:.1f} s", file=sys.stderr)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "src/cryothermal/properties/data/fluid_tables.npz"))
    a = ap.parse_args()
    out = build()
    path = pathlib.Path(a.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **out)
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
