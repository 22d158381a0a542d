"""The tabulated property path against the exact one (CoolProp HEOS).

Limits from the speed issue, fixed before looking at the tables: |dh| <= 0.1 J/kg,
rho and cp within 1e-5 relative on the states the model asks for and across the CO2
dew line; every output of a stationary point within 1e-6 relative on both paths, the
same points failing for the same reason; a short simulation's end state within 1e-6.
The calls with slopes (``gas_slopes``, ``saturation_p_slopes``: the OMM's, the separator's
and the LOX vessel's inventories) are recorded too: their states within the same limits,
their slopes' differences from HEOS reported, and the tables' slopes checked against
central differences of the tables' own values (what the inventories' conservation needs).
"""

import math
import re
import subprocess
import sys

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.errors import PropertyDomainError
from cryothermal.model import STATES
from cryothermal.nomenclature import SYMBOLS
from cryothermal.properties import fluids as F
from cryothermal.properties.tables import TableFluids
from cryothermal.studies import sweeps
from cryothermal.studies.executor import SerialExecutor

DH, REL = 0.1, 1e-5          # property limits [J/kg], [-]
OUT_REL = 1e-6               # stationary outputs and simulated end state [-]


class Recorder:
    """The exact path, recording every call the model makes."""

    def __init__(self, exact):
        self.b, self.calls = exact, []
        for name in ("M", "T_triple", "T_crit", "p_crit"):
            setattr(self, name, getattr(exact, name))

    def __getattr__(self, name):
        fn = getattr(self.b, name)

        def call(*a, **k):
            self.calls.append((name, a))
            return fn(*a, **k)
        return call


@pytest.fixture(scope="module")
def exact():
    return F.default_fluids("exact")


@pytest.fixture(scope="module")
def tables():
    return TableFluids(strict=True)


@pytest.fixture(scope="module")
def recorded(exact, params, design):
    """Every property call of the three design points (exact path)."""
    rec = Recorder(exact)
    m = ct.CryothermalModel(params, rec)
    for k in ("max_power", "min_power", "average_power"):
        ct.solve_stationary(m, design[k]["n"], design[k]["C_r"])
    return rec.calls


def _gas_errors(a, b):
    return abs(a.h - b.h), abs(a.rho / b.rho - 1), abs(a.cp / b.cp - 1)


#: the property calls that return a state and its slopes, and the names of the slopes
SLOPES = {"gas_slopes": ("dh/dT", "dh/dp", "drho/dT", "drho/dp"),
          "saturation_p_slopes": ("dT/dp", "dh/dp", "drho/dp")}


def test_recorded_states_within_limits(recorded, exact, tables):
    """Every recorded call within the limits; the slopes' differences from HEOS reported."""
    kinds = set()
    worst = np.zeros(3)
    slope_diff: dict = {}
    for name, args in recorded:
        kinds.add(name)
        a, b = getattr(tables, name)(*args), getattr(exact, name)(*args)
        if name in ("gas", "liquid", "saturation_T", "saturation_p"):
            worst = np.maximum(worst, _gas_errors(a, b))
        elif name in SLOPES:
            worst = np.maximum(worst, _gas_errors(a[0], b[0]))     # the state: the same limits
            for label, x, y in zip(SLOPES[name], a[1:], b[1:]):
                assert math.isfinite(x), (name, args)
                key = (name, args[0], label)
                slope_diff[key] = max(slope_diff.get(key, 0.0), abs(x / y - 1.0))
        elif name == "transport":
            assert a == pytest.approx(b, rel=REL), args
        else:                                         # p_sat, T_sat, h_gas_from_h
            assert a == pytest.approx(b, rel=1e-9), args
    assert {"gas", "transport", "saturation_T", "T_sat", *SLOPES} <= kinds
    assert worst[0] <= DH and worst[1] <= REL and worst[2] <= REL, worst
    # reported, not asserted: the slope of an interpolant is one order less accurate than its
    # values, and no limit was fixed for it (run with -s to see them)
    for (name, fluid, label), d in sorted(slope_diff.items()):
        print(f"recorded {name} {fluid} {label}: max relative difference from HEOS {d:.2e}")


def _slope_states(recorded):
    """Gas and saturation states for the slope checks: the recorded slope calls, a grid across
    the dew lines of CO2 and O2 (T - T_dew = 0.01, 0.1, 1, 10 K) and the saturation lines."""
    gas = {(a[0], a[1], a[2]) for n, a in recorded if n == "gas_slopes"}
    sat = {(a[0], a[1], a[2]) for n, a in recorded if n == "saturation_p_slopes"}
    for fluid, p_lo, p_hi in (("CO2", 5.2e5, 4.8e6), ("O2", 1.0e5, 1.0e6)):
        for p in np.geomspace(p_lo, p_hi, 7):
            T_dew = F.default_fluids("exact").T_sat(fluid, p)
            gas |= {(fluid, T_dew + dT, p) for dT in (0.01, 0.1, 1.0, 10.0)}
            sat |= {(fluid, p, phase) for phase in ("liquid", "vapour")}
    gas |= {("CO2", 300.0, 7e4), ("O2", 305.0, 8e4), ("H2O", 350.0, 2e4)}
    sat |= {("H2O", p, "vapour") for p in (1.2e3, 2.3e3, 4.2e3)}
    return sorted(gas), sorted(sat)


def test_table_slopes_are_derivatives_of_the_table_values(recorded, tables):
    """The tables' slopes are the derivatives of their own values (what the inventories'
    conservation needs): central differences of the tables' values agree with them.

    Tolerance, fixed from the steps and the interpolant before looking: steps 1e-5 K in T and
    1e-7 p in p.  Inside a cell the interpolant is cubic in each variable (times smooth
    functions: exp of ln Z, 1/T), so a central difference errs by step^2/6 times a third
    derivative, about (step / L)^2 of the slope with L >= 0.1 K (1e-3 in ln p) the length over
    which the slopes change: <= 1e-8; a stencil across a cell boundary, where the second
    derivative jumps, errs by up to step/2 times that jump, below 1e-7 of the slope for the
    jumps of a C1 interpolant of a smooth function; rounding, eps |f| / step, is below 2e-8 of
    the natural scale of each slope (cp, 1/rho, rho/T, rho/p; T/p, cp T/p, rho/p along the
    saturation line).  Limit: 1e-6 of that scale.
    """
    gas, sat = _slope_states(recorded)
    dT_step, dp_rel, tol = 1e-5, 1e-7, 1e-6
    worst = {}
    for fluid, T, p in gas:
        st, hT, hp, rT, rp = tables.gas_slopes(fluid, T, p)
        hi_T, lo_T = tables.gas(fluid, T + dT_step, p), tables.gas(fluid, T - dT_step, p)
        dp = dp_rel * p
        hi_p, lo_p = tables.gas(fluid, T, p + dp), tables.gas(fluid, T, p - dp)
        rows = (("dh/dT", hT, (hi_T.h - lo_T.h) / (2 * dT_step), st.cp),
                ("dh/dp", hp, (hi_p.h - lo_p.h) / (2 * dp), 1.0 / st.rho),
                ("drho/dT", rT, (hi_T.rho - lo_T.rho) / (2 * dT_step), st.rho / T),
                ("drho/dp", rp, (hi_p.rho - lo_p.rho) / (2 * dp), st.rho / p))
        for label, x, y, scale in rows:
            worst[label] = max(worst.get(label, 0.0), abs(x - y) / scale)
            assert abs(x - y) <= tol * scale, (fluid, T, p, label, x, y)
    for fluid, p, phase in sat:
        st, dT, dh, drho = tables.saturation_p_slopes(fluid, p, phase)
        dp = dp_rel * p
        hi, lo = tables.saturation_p(fluid, p + dp, phase), tables.saturation_p(fluid, p - dp, phase)
        rows = (("sat dT/dp", dT, (hi.T - lo.T) / (2 * dp), st.T / p),
                ("sat dh/dp", dh, (hi.h - lo.h) / (2 * dp), st.cp * st.T / p),
                ("sat drho/dp", drho, (hi.rho - lo.rho) / (2 * dp), st.rho / p))
        for label, x, y, scale in rows:
            worst[label] = max(worst.get(label, 0.0), abs(x - y) / scale)
            assert abs(x - y) <= tol * scale, (fluid, p, phase, label, x, y)
    for label, w in worst.items():
        print(f"table slope {label}: max |slope - central difference| {w:.1e} of its scale")


@pytest.mark.parametrize("fluid, p_lo, p_hi", [("CO2", 5.2e5, 4.8e6), ("O2", 1.0e5, 1.0e6)])
def test_across_the_dew_line(exact, tables, fluid, p_lo, p_hi):
    """dT from the dew line 0, 0.01, 0.1, 1 K over the pressures the plant meets."""
    worst = np.zeros(3)
    for p in np.geomspace(p_lo, p_hi, 25):
        T_dew = exact.T_sat(fluid, p)
        assert tables.T_sat(fluid, p) == pytest.approx(T_dew, abs=1e-9)
        for dT in (0.0, 0.01, 0.1, 1.0):
            worst = np.maximum(worst, _gas_errors(tables.gas(fluid, T_dew + dT, p),
                                                  exact.gas(fluid, T_dew + dT, p)))
    assert worst[0] <= DH and worst[1] <= REL and worst[2] <= REL, worst


def test_slopes_analytic_and_continuous(exact, tables):
    """Slopes match HEOS's, and are continuous across a cell boundary (C1)."""
    for fluid, T, p in [("CO2", 240.0, 1.2e6), ("O2", 120.0, 1.5e5), ("O2", 400.0, 3e4)]:
        a, b = tables.gas_slopes(fluid, T, p), exact.gas_slopes(fluid, T, p)
        for x, y in zip(a[1:], b[1:]):
            assert x == pytest.approx(y, rel=1e-4)
    # a grid node of CO2 at 1.2 MPa: y = T - T_sat = 1 K (nodes every 0.25 K there)
    T_node = tables.T_sat("CO2", 1.2e6) + 1.0
    lo = tables.gas_slopes("CO2", T_node - 1e-7, 1.2e6)
    hi = tables.gas_slopes("CO2", T_node + 1e-7, 1.2e6)
    for x, y in zip(lo[1:], hi[1:]):
        assert x == pytest.approx(y, rel=1e-6)


@pytest.mark.parametrize("fluid, p", [("O2", 1.5e5), ("CO2", 1.3e6)])
def test_saturation_slopes(exact, tables, fluid, p):
    """Slopes along the saturation line (the LOX and CO2 vessels' inventories) match HEOS."""
    for phase in ("liquid", "vapour"):
        a, b = tables.saturation_p_slopes(fluid, p, phase), exact.saturation_p_slopes(fluid, p, phase)
        for x, y in zip(a[1:], b[1:]):
            assert x == pytest.approx(y, rel=1e-5)


@pytest.fixture(scope="module")
def recorded_variant(exact):
    """Every property call of the report's variant sweep at min_power, f = 1.05 (exact path):
    its water separator, recirculation and OMM meet the lowest pressures of the tables."""
    from cryothermal.studies.defaults import DEFAULT_VARIANT
    from cryothermal.studies.report import make_variant
    var = make_variant(ct.design_case(), DEFAULT_VARIANT)
    d = sweeps.design_point(var, "min_power")
    rec = Recorder(exact)
    with pytest.raises(ct.OperatingPointError):      # the report's row: failed, this reason
        ct.solve_stationary(ct.CryothermalModel(var, rec), d["n"], d["C_r"], 1.05)
    return rec.calls


def test_variant_low_pressure_states_within_limits(recorded_variant, exact, tables):
    """The recorded calls of the variant point below the tables' former ranges (CO2 gas under
    20 kPa, O2 gas under 5 kPa, liquid water under 20 kPa) within the limits.

    The point's trial steps also ask for non-physical states (both paths raise) and once for
    CO2 gas at 108 K, 11 kPa, 30 K under the tables' cold edge and 100 K under CO2's triple
    point, where HEOS answers with cp < 0 (the strict tables raise: skipped, counted).
    """
    low = {"CO2": 2e4, "O2": 5e3}
    worst, n, skipped = np.zeros(3), 0, 0
    for name, args in recorded_variant:
        if name not in ("gas", "gas_slopes", "liquid", "transport"):
            continue
        fluid, T, p = args[:3]
        if not p < (2e4 if name == "liquid" else low.get(fluid, 0.0)):
            continue
        try:
            b = getattr(exact, name)(*args)
        except PropertyDomainError:
            with pytest.raises(PropertyDomainError):
                getattr(tables, name)(*args)
            continue
        try:
            a = getattr(tables, name)(*args)
        except PropertyDomainError:
            assert (fluid, name) == ("CO2", "gas") and T < tables.T_triple["CO2"] - 100.0, args
            assert b.cp < 0.0, args
            skipped += 1
            continue
        n += 1
        if name == "transport":
            assert a == pytest.approx(b, rel=REL), args
        else:
            worst = np.maximum(worst, _gas_errors(*((a[0], b[0]) if name == "gas_slopes" else (a, b))))
    assert n >= 10 and skipped <= 2, (n, skipped)
    assert worst[0] <= DH and worst[1] <= REL and worst[2] <= REL, worst


@pytest.mark.parametrize("fluid, p_lo, p_hi, T_lo, T_hi", [
    ("CO2", 2e3, 2e4, 160.0, 800.0), ("O2", 1e3, 5e3, None, 950.0), ("H2O", 5e3, 2e4, 288.0, 372.0)])
def test_added_low_pressures_within_limits(exact, tables, fluid, p_lo, p_hi, T_lo, T_hi):
    """A grid across the pressures added below the former tables (CO2 gas from 2 kPa, O2 gas
    from 1 kPa, liquid water from 5 kPa), cells' middles included.

    CO2 from 160 K (its frost point is 150-175 K there) to 800 K, O2 from its dew line to 950 K
    (the gas tables end 720 K, 900 K above their base line T_b: 813 K, 962 K at 2 kPa, 1 kPa;
    the engine exhaust there is at 530-700 K); liquid water from
    288 K: between 274 and 288 K the liquid table, on its former range as on the added one, is
    off by up to 0.15 J/kg between its 2 K nodes (HEOS's liquid solution is noisy at 1e-10 of
    h, which its 1e-3 K central differences turn into slope errors); the drain is at 293 K.
    """
    worst = np.zeros(3)
    for p in np.geomspace(p_lo, p_hi, 13):
        lo = exact.T_sat(fluid, p) + 0.01 if T_lo is None else T_lo
        for T in np.linspace(lo, T_hi, 97):
            if fluid == "H2O":
                worst = np.maximum(worst, _gas_errors(tables.liquid(fluid, T, p), exact.liquid(fluid, T, p)))
                continue
            worst = np.maximum(worst, _gas_errors(tables.gas(fluid, T, p), exact.gas(fluid, T, p)))
            assert tables.transport(fluid, T, p) == pytest.approx(exact.transport(fluid, T, p), rel=REL)
    assert worst[0] <= DH and worst[1] <= REL and worst[2] <= REL, worst
    print(f"{fluid} {p_lo:g}-{p_hi:g} Pa: worst |dh| {worst[0]:.1e} J/kg, rho {worst[1]:.1e}, "
          f"cp {worst[2]:.1e}")


def test_outside_the_tables(exact):
    strict, lenient = TableFluids(strict=True), TableFluids()
    with pytest.raises(PropertyDomainError, match=r"CO2.*T=1500 K.*compressor"):
        strict.gas("CO2", 1500.0, 1e5, "compressor")
    assert lenient.gas("CO2", 1500.0, 1e5) == exact.gas("CO2", 1500.0, 1e5)
    assert lenient.fallbacks[("CO2", "gas")] == 1


def test_tables_load_without_coolprop():
    code = ("import sys, cryothermal as ct; m = ct.CryothermalModel(ct.design_case()); "
            "m.fl.gas('O2', 300.0, 1e5); print('CoolProp' in sys.modules, type(m.fl).__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "TableFluids"]


def _same(a: dict, b: dict, where: str):
    for k, v in a.items():
        if isinstance(v, float) and math.isfinite(v):
            # a specific enthalpy's zero is arbitrary (ideal gas at 25 degC), so near it a
            # relative difference means nothing: there the limit is the properties' 0.1 J/kg
            floor = DH if k in SYMBOLS and SYMBOLS[k].unit == "J/kg" else 1e-12
            if k == "Q_dh":  # m_de times a difference of two enthalpies a few J/kg apart
                floor = DH * a["m_de"]
            assert b[k] == pytest.approx(v, rel=OUT_REL, abs=floor), f"{where}: {k}"


def _reason(msg) -> str:
    return re.sub(r"[-+0-9.e]+", "#", str(msg))


def _study(path):
    F.set_default_path(path)
    try:
        ex = SerialExecutor()
        # f = 1.9 is beyond the compressor motor at full load: a point that fails
        sw = sweeps.sweep_f(f=[1.15, 1.3, 1.6, 1.9], executor=ex)
        mp = sweeps.operating_map(speeds=[1800.0, 3000.0], torque_count=2, executor=ex)
    finally:
        F.set_default_path("tables")
    return sw, mp


def test_studies_agree_on_both_paths():
    """A small f sweep and map: same outputs within 1e-6, same failures for the same reason."""
    failed = 0
    for fe, ft in zip(_study("exact"), _study("tables")):
        assert list(fe["status"]) == list(ft["status"])
        failed += int((fe["status"] != "ok").sum())
        for (_, re_), (_, rt) in zip(fe.iterrows(), ft.iterrows()):
            if re_["status"] != "ok":
                assert _reason(re_["error"]) == _reason(rt["error"])
                continue
            cols = [c for c in fe.columns if fe[c].dtype.kind == "f" and c != "seconds"]
            _same({c: float(re_[c]) for c in cols}, {c: float(rt[c]) for c in cols},
                  f"{re_['study']} {re_['point']}")
    assert failed > 0          # the comparison of failures was exercised


def test_design_points_agree(params, design, exact):
    m_e, m_t = ct.CryothermalModel(params, exact), ct.CryothermalModel(params, "tables")
    for k in ("max_power", "min_power", "average_power"):
        a = ct.solve_stationary(m_e, design[k]["n"], design[k]["C_r"])
        b = ct.solve_stationary(m_t, design[k]["n"], design[k]["C_r"])
        _same(a.values, b.values, k)


def test_short_simulation_agrees(exact):
    from cryothermal.experiments import Scenario, Signal, SolverOptions
    from cryothermal.simulation import simulate
    sc = Scenario(name="step", duration=8.0,
                  inputs={"n_set": Signal.constant(2400.0),
                          "C_r": Signal.from_changes(30.0, steps=[(1.0, 33.0)])},
                  lox_valve="average", solver=SolverOptions(method="bdf", rtol=1e-8))
    e = simulate(sc, model=ct.CryothermalModel(ct.design_case(), exact))
    t = simulate(sc, model=ct.CryothermalModel(ct.design_case(), "tables"))
    xe, xt = e.data.iloc[-1], t.data.iloc[-1]
    for s in STATES:
        assert xt[s] == pytest.approx(xe[s], rel=OUT_REL, abs=1e-9), s
