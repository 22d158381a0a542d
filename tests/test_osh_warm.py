"""Warm-started OSH root searches: the result is the same function of the inputs from any start.

The OSH's fine grid starts 0.5 K below the first (coarse) pass's root, so the model's
outputs depend on that root: both root searches converge to rounding (brentq polished,
or the secant steps of ``near_root`` from a nearby solution's roots), so that a warm
start (the previous evaluation's roots, or the previous solution's within one O2-line
fixed point) saves residuals without moving the result.  Measured on the cases below:
T_cs and the coarse root within 3e-14 K of the cold start's, every output within 1e-13
relative; the tolerances asserted are 1e-11 K and 1e-12 relative.
"""

import dataclasses
import math

import numpy as np
import pytest

from cryothermal import o2_line
from cryothermal import wiring_kernel as WK
from cryothermal.model import WARM_KEYS
from cryothermal.plant import lox_vessel, osh
from cryothermal.plant import osh_kernel as OKk
from cryothermal.properties import mixture_kernels as MK
from cryothermal.states import index

#: the roots agree to this [K], every output to this relative
TOL_T, TOL_REL = 1e-11, 1e-12
#: relative moves of the inputs between the solution that gives the warm start and the one solved
MOVES = (1e-8, 1e-5, 1e-3, 1e-2)


def _inputs(model, point):
    v = point.values
    return dict(m_h=v["m_de"], g_ox=v["g_deox"], T_1=v["T_1"], p_1=v["p_1"], m_c=v["m_ox"],
                p_so=v["p_so"], T_so=v["T_so"], h_c_in=v["h_v_so"], T_floor=model.T_triple_CO2)


@pytest.fixture(scope="module")
def cases(model, max_point, min_point):
    kw = _inputs(model, max_point)
    so = lox_vessel.saturation(model.fl, 2.5e5)
    return [kw, _inputs(model, min_point), dict(kw, m_c=0.6 * kw["m_c"]),
            dict(kw, m_h=1.5 * kw["m_h"]), dict(kw, p_so=2.5e5, T_so=so.T_so, h_c_in=so.h_v)]


def _assert_same(got, ref):
    assert got.T_cs == pytest.approx(ref.T_cs, rel=0.0, abs=TOL_T)
    assert got.T_coarse == pytest.approx(ref.T_coarse, rel=0.0, abs=TOL_T)
    for f in dataclasses.fields(ref):
        np.testing.assert_allclose(getattr(got, f.name), getattr(ref, f.name), rtol=TOL_REL,
                                   atol=0.0, err_msg=f.name)


def test_osh_from_warm_starts_at_several_distances(model, cases):
    """solve_osh_near with the roots of a solution at inputs moved by 1e-8 to 1e-2 (each of
    the O2 flow, the gas flow, its inlet temperature and pressure), one root alone, roots
    3 K off, and none: the cold start's result."""
    fl, geo = model.fl, model.p.osh
    for kw in cases:
        ref = osh.solve_osh(fl, geo, **kw)
        assert math.isfinite(ref.T_coarse) and ref.T_coarse > kw["T_floor"]
        for d in MOVES:
            for name in ("m_c", "m_h", "T_1", "p_1"):
                near = osh.solve_osh(fl, geo, **dict(kw, **{name: kw[name] * (1.0 + d)}))
                for T_near, T_co in ((near.T_cs, near.T_coarse), (near.T_cs, math.nan),
                                     (math.nan, near.T_coarse), (near.T_cs + 3.0, near.T_coarse - 3.0)):
                    _assert_same(osh.solve_osh_near(fl, geo, **kw, T_near=T_near, T_near_coarse=T_co),
                                 ref)


def _coarse(model, kw):
    """The kernel's coarse grid and exchanger arrays as osh_kernel.solve builds them."""
    fl, geo = model.fl, model.p.osh
    bO, bC, MO, MC = fl.buffers["O2"], fl.buffers["CO2"], fl.M["O2"], fl.M["CO2"]
    N = geo.n_sections
    T_dew = MK.dew_point(bC, MO, MC, kw["p_1"], kw["g_ox"])
    T_lo = max(kw["T_floor"], kw["T_so"] + 0.5)
    Tc, hc, cp_c, h_cold, _, _ = OKk.cold_side(bO, N, kw["T_so"], kw["T_1"], kw["p_so"], kw["h_c_in"],
                                               kw["m_c"], float(geo.n_tubes), geo.D_o, geo.D_s,
                                               geo.htc_mult, osh.nu_annulus(geo.D_o / geo.D_s))
    T_sat, ln_p, h_fg, _ = OKk.saturation_grid(bC, kw["T_floor"], T_dew)
    ex = (hc, Tc, cp_c, h_cold, T_sat, ln_p, h_fg)
    num = (T_dew, kw["m_h"], kw["m_c"], kw["h_c_in"],
           geo.D_i * math.log(geo.D_o / geo.D_i) / (2.0 * geo.k_wall), geo.D_i / geo.D_o, kw["p_1"],
           (1.0 - MK.mole_ox(kw["g_ox"], MO, MC)) * kw["p_1"], geo.htc_mult * geo.h_film, MC,
           geo.n_tubes * math.pi * geo.D_i * geo.L)
    Th, H, hg, gm, cpg, _, _ = OKk.hot_grid(bO, bC, T_lo, max(4, N // 2), kw["T_1"], T_dew, kw["p_1"],
                                            kw["g_ox"], kw["m_h"], float(geo.n_tubes), geo.D_i,
                                            geo.htc_mult, MO, MC)
    return (Th, H, hg, gm, cpg), ex, num, T_lo, kw["T_1"] - 1e-6 * kw["T_1"]


def test_coarse_root_does_not_depend_on_the_bracket(model, cases):
    """The kernel's first-pass root (polished brentq) from the solve's bracket, from narrow
    and shifted brackets, and by near_root from starts 1e-6 to 1e-2 K away (the secant steps
    converge from within 0.1-0.3 K, depending on the case; from further the solve runs brentq): one
    number."""
    for kw in cases:
        T_co = osh.solve_osh(model.fl, model.p.osh, **kw).T_coarse
        grid, ex, num, T_lo, T_hi = _coarse(model, kw)
        roots = []
        for a, b in ((T_lo, T_hi), (T_co - 1.0, T_co + 0.3), (T_co - 1e-3, T_co + 5.0),
                     (T_co - 20.0, T_co + 1e-4)):
            work = (*grid, OKk.wall.work_array(grid[0].shape[0]))
            x, st = OKk.brentq(max(a, T_lo), min(b, T_hi), 1e-10, 1e-12, work, ex, num,
                               math.nan, math.nan, True)
            assert st == 0
            roots.append(x)
        for dx in (1e-6, -1e-3, 1e-2, -1e-2):
            work = (*grid, OKk.wall.work_array(grid[0].shape[0]))
            x, st = OKk.near_root(T_co + dx, T_lo, T_hi, work, ex, num)
            assert st == 0
            roots.append(x)
        assert max(roots) - min(roots) <= TOL_T, roots
        assert abs(roots[0] - T_co) <= TOL_T


def _moved(x, frac):
    y = np.array(x, float)
    for k, d in {"p_c": 2e-3, "p_sc": 1e-3, "n_c": 5e-3, "z_ox": 1e-2, "p_so": 1e-3}.items():
        y[index(k)] *= 1.0 + frac * d
    return y


@pytest.mark.parametrize("frac", [0.0, 1e-4, 1e-2, 0.3, 1.0])
def test_evaluations_from_warm_starts_at_several_distances(model, max_point, frac):
    """A whole evaluation warm-started from one a distance `frac` of a transient's move away,
    against the cold one: the O2 line's fixed point to its tolerance (m_ox, T_3), the OSH
    solved at the flow it ends with the same as from a cold start (to rounding), and the
    compiled right-hand side the Python's (the warm vectors equal)."""
    u = max_point.inputs
    y = _moved(max_point.x, 1.0)
    cold = model.evaluate(y, u)
    w = model.evaluate(_moved(max_point.x, 1.0 - frac), u)
    warm = {k: w[k] for k in WARM_KEYS}
    assert math.isfinite(warm["T_cs_coarse"])
    hot = model.evaluate(y, u, warm=warm)
    tol = 3.0 * o2_line.TOL_M_OX
    for k in ("m_ox", "T_3"):
        assert hot[k] == pytest.approx(cold[k], rel=tol, abs=0.0), k
    # the O2 line's OSH at its final flow: warm-started roots give the cold start's solution
    fl, geo = model.fl, model.p.osh
    kw = dict(m_h=hot["m_de"], g_ox=hot["g_deox"], T_1=hot["T_1"], p_1=hot["p_1"],
              m_c=hot["m_ox"], p_so=hot["p_so"], T_so=hot["T_so"], h_c_in=hot["h_v_so"],
              T_floor=model.T_triple_CO2)
    _assert_same(osh.solve_osh_near(fl, geo, **kw, T_near=warm["T_cs"],
                                    T_near_coarse=warm["T_cs_coarse"]),
                 osh.solve_osh(fl, geo, **kw))
    c = WK.CompiledRHS.for_model(model)
    r = c(y, u, warm)
    assert r is not None, c.status
    np.testing.assert_array_equal(r[1], [hot[k] for k in WARM_KEYS])
