"""The compiled OSH (plant/osh_kernel.py) against its Python reference on the property tables."""

import dataclasses
import math

import numpy as np
import pytest

from cryothermal.errors import OperatingPointError, PropertyDomainError
from cryothermal.plant import lox_vessel, osh
from cryothermal.properties.tables import TableFluids


def _inputs(model, point):
    v = point.values
    return dict(m_h=v["m_de"], g_ox=v["g_deox"], T_1=v["T_1"], p_1=v["p_1"], m_c=v["m_ox"],
                p_so=v["p_so"], T_so=v["T_so"], h_c_in=v["h_v_so"], T_floor=model.T_triple_CO2)


def _both(fl, geo, kw):
    """(compiled, reference) results, or the exception each raised."""
    out = []
    for compiled in (True, False):
        try:
            out.append(osh.solve_osh(fl, geo, **kw, compiled=compiled))
        except (OperatingPointError, PropertyDomainError) as exc:
            out.append(exc)
    return out


def _off_design(model, kw):
    """A handful of OSH inputs around a design point: flows, composition, inlet, LOX pressure."""
    cases = [dict(kw, m_h=0.5 * kw["m_h"]), dict(kw, m_h=1.5 * kw["m_h"]),
             dict(kw, m_c=0.6 * kw["m_c"]), dict(kw, m_c=1.6 * kw["m_c"]),
             dict(kw, g_ox=1.3 * kw["g_ox"]), dict(kw, T_1=kw["T_1"] - 10.0),
             dict(kw, p_1=0.8 * kw["p_1"])]
    so = lox_vessel.saturation(model.fl, 2.5e5)
    cases.append(dict(kw, p_so=2.5e5, T_so=so.T_so, h_c_in=so.h_v))
    return cases


@pytest.fixture(scope="module")
def cases(model, design, max_point, min_point):
    import cryothermal as ct
    avg = design["average_power"]
    points = [max_point, min_point, ct.solve_stationary(model, avg["n"], avg["C_r"])]
    kws = [_inputs(model, p) for p in points]
    return kws + _off_design(model, kws[0])


def test_compiled_osh_gives_the_reference_numbers(model, cases):
    assert isinstance(model.fl, TableFluids)
    for kw in cases:
        fast, ref = _both(model.fl, model.p.osh, kw)
        assert not isinstance(ref, Exception), (kw, ref)
        for f in dataclasses.fields(ref):
            a, b = getattr(fast, f.name), getattr(ref, f.name)
            np.testing.assert_allclose(a, b, rtol=1e-9, atol=0.0, err_msg=f.name)


def test_compiled_osh_fails_as_the_reference_does(model, cases):
    kw = cases[0]
    T_dew = osh.mx.dew_point_CO2(model.fl, kw["p_1"], kw["g_ox"])
    failing = [dict(kw, T_1=T_dew - 0.5),                     # enters saturated
               dict(kw, m_c=30.0 * kw["m_c"], m_h=0.2 * kw["m_h"])]   # CO2 would freeze
    strict = TableFluids(strict=True)
    for fl, bad in [(model.fl, failing[0]), (model.fl, failing[1]),
                    (strict, dict(kw, T_1=1000.0))]:       # O2 and CO2 beyond the tables
        fast, ref = _both(fl, model.p.osh, bad)
        assert isinstance(ref, Exception), bad
        assert type(fast) is type(ref) and str(fast) == str(ref)


def test_root_search_from_a_nearby_solution_gives_the_same_osh(model, cases):
    """solve_osh_near (the O2 line's second and later solutions) against solve_osh: the same
    result from a solution at a flow 1e-6-1e-3 away, from a far start and from none."""
    for kw in cases:
        ref = osh.solve_osh(model.fl, model.p.osh, **kw)
        for dm in (1e-6, 1e-4, 1e-3):
            near = osh.solve_osh(model.fl, model.p.osh, **dict(kw, m_c=kw["m_c"] * (1.0 + dm)))
            for T_near in (near.T_cs, near.T_cs + 3.0, math.nan):
                got = osh.solve_osh_near(model.fl, model.p.osh, **kw, T_near=T_near)
                assert got.T_cs == pytest.approx(ref.T_cs, rel=0.0, abs=1e-10)
                for f in dataclasses.fields(ref):
                    np.testing.assert_allclose(getattr(got, f.name), getattr(ref, f.name),
                                               rtol=1e-9, atol=0.0, err_msg=f.name)
