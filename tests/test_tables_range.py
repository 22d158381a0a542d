"""The edges of the property tables: non-physical inputs and the report's low pressures.

* A non-physical input (T <= 0 K, p <= 0 Pa, NaN), such as a stationary solver's trial step
  asks for, raises :class:`PropertyDomainError` naming fluid, state and block on both paths
  alike, and on the tables without loading the exact path (CoolProp).
* The report's studies stay inside the tables: its variant sweep meets O2 gas at 2.3 kPa,
  CO2 gas at 11-17 kPa and liquid water at 19 kPa (water separator, recirculation, engine
  exhaust, OMM) at its ``min_power`` point with f = 1.05, below the tables' former ranges.
"""

import math
import subprocess
import sys

import pytest

import cryothermal as ct
from cryothermal.errors import PropertyDomainError
from cryothermal.properties import fluids as F
from cryothermal.properties.tables import TableFluids
from cryothermal.studies.defaults import DEFAULT_VARIANT
from cryothermal.studies.report import make_variant
from cryothermal.studies.sweeps import design_point

NAN = math.nan
#: (T [K], p [Pa]) that no equation of state has; the first two are the trial steps of the
#: design sweep's min_power point at f = 1.05 in the OMM
BAD_TP = [(-19546.8, -5.74598e6), (134.181, -15002.4), (0.0, 1e5), (300.0, 0.0),
          (-10.0, 1e5), (300.0, -1.0), (NAN, 1e5), (300.0, NAN), (math.inf, 1e5)]


def _calls(T, p):
    """(method, args, the state the error names) of every call kind on (T, p)."""
    return [("gas", ("O2", T, p, "OMM"), "T="),
            ("gas_slopes", ("O2", T, p, "OMM"), "T="),
            ("liquid", ("H2O", T, p, "water separator"), "T="),
            ("transport", ("CO2", T, p, "cooler"), "T="),
            ("saturation_T", ("CO2", T, "liquid", "CO2 vessel"), "T="),
            ("saturation_p", ("CO2", p, "vapour", "CO2 vessel"), "p="),
            ("saturation_p_slopes", ("O2", p, "liquid", "LOX vessel"), "p="),
            ("p_sat", ("O2", T, "LOX vessel"), "T="),
            ("T_sat", ("CO2", p, "CO2 vessel"), "p="),
            ("h_gas_from_h", ("O2", T if math.isnan(T) else 1e4, p, "OMM"), "p=")]


def _nonphysical(name, args):
    """Whether the call's own inputs are non-physical (some kinds take T or p only)."""
    vals = [a for a in args[1:] if isinstance(a, float)]
    if name in ("saturation_T", "p_sat"):
        vals = [args[1]]
    elif name in ("saturation_p", "saturation_p_slopes", "T_sat"):
        vals = [args[1]]
    elif name == "h_gas_from_h":
        return not (math.isfinite(args[1]) and 0.0 < args[2] < math.inf)
    return not all(0.0 < v < math.inf for v in vals)


def _cases():
    seen, out = set(), []
    for T, p in BAD_TP:
        for name, args, key in _calls(T, p):
            if _nonphysical(name, args) and (name, repr(args)) not in seen:
                seen.add((name, repr(args)))
                out.append((name, args, key))
    return out


CASES = _cases()


@pytest.mark.parametrize("strict", [False, True])
def test_nonphysical_inputs_raise_on_the_tables(strict):
    """Every call kind: PropertyDomainError naming fluid, state and block; no fall-back."""
    fl = TableFluids(strict=strict)
    for name, args, key in CASES:
        with pytest.raises(PropertyDomainError) as info:
            getattr(fl, name)(*args)
        e = info.value
        assert (e.fluid, e.block) == (args[0], args[-1]), (name, args)
        assert key in e.state and "non-physical" in e.reason, (name, args, str(e))
    assert not fl.fallbacks and fl._exact is None


def test_nonphysical_inputs_raise_on_the_exact_path():
    """The exact path fails the same way for the same inputs (CoolProp's own error)."""
    ex = F.default_fluids("exact")
    for name, args, _ in CASES:
        with pytest.raises(PropertyDomainError) as info:
            getattr(ex, name)(*args)
        assert (info.value.fluid, info.value.block) == (args[0], args[-1]), (name, args)


def test_nonphysical_arrays_raise():
    fl = TableFluids()
    with pytest.raises(PropertyDomainError, match="O2.*T=-5 K.*OMM"):
        fl.gas_array("O2", [300.0, -5.0], [1e5, 1e5], "OMM")
    with pytest.raises(PropertyDomainError, match="CO2.*p=-1 Pa"):
        fl.transport_array("CO2", [300.0, 300.0], [1e5, -1.0])
    with pytest.raises(PropertyDomainError, match="O2.*T=nan"):
        fl.saturation_T_array("O2", [90.0, NAN], "liquid")
    assert not fl.fallbacks


def _point(case):
    params = ct.design_case()
    if case == "variant":
        params = make_variant(params, DEFAULT_VARIANT)
    return params, design_point(params, "min_power")


def _solve(fl, case):
    params, d = _point(case)
    m = ct.CryothermalModel(params, fl)
    try:
        r = ct.solve_stationary(m, d["n"], d["C_r"], 1.05)
    except ct.CryothermalError as exc:
        return type(exc).__name__ + ": " + str(exc)
    return {k: v for k, v in r.values.items() if isinstance(v, float)}


@pytest.mark.parametrize("case", ["design", "variant"])
def test_report_points_inside_the_tables(case):
    """The report's min_power points at f = 1.05 on fresh tables: no state of the plant falls
    back to the exact path.

    The variant's trial steps still ask once for CO2 gas at 108 K and 11 kPa in the OMM (at the
    end of a halved step), 100 K below CO2's triple point and 30 K below the tables' cold edge
    there, where HEOS answers with cp < 0: the one fall-back left, allowed here by name.
    """
    fl = TableFluids()
    asked = []
    outside = fl._outside

    def spy(kind, fluid, state, where, *a):
        r = outside(kind, fluid, state, where, *a)
        asked.append((kind, fluid, state, where))
        return r
    fl._outside = spy
    res = _solve(fl, case)
    for kind, fluid, state, where in asked:
        T = float(state.split("T=")[1].split(" K")[0])
        assert (kind, fluid, where) == ("gas", "CO2", "OMM") and T < fl.T_triple["CO2"] - 100.0, (
            kind, fluid, state, where)
    assert sum(fl.fallbacks.values()) == len(asked) <= (2 if case == "variant" else 0)
    # the point ends the same way when that state is rejected instead (strict tables)
    assert _solve(TableFluids(strict=True), case) == res


def test_report_points_without_coolprop():
    """The design point in a fresh process on the tables, the variant on strict tables: CoolProp
    is never imported."""
    code = ("import sys, math; sys.path.insert(0, 'tests'); import test_tables_range as t; "
            "from cryothermal.properties.tables import TableFluids; "
            "a = t._solve(TableFluids(), 'design'); b = t._solve(TableFluids(strict=True), 'variant'); "
            "print('CoolProp' in sys.modules, isinstance(a, str), isinstance(b, str))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split()[0] == "False", out.stdout + out.stderr
