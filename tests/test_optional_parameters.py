"""The fast path and the reference path agree with every optional parameter away from its default.

The optional keys of a parameter set (``Parameters`` fields with a default: the ambient
temperature ``T_amb`` or its offset ``dT_amb``, the compressor map's ``eta_is_scale``, the
OSH's ``htc_mult``, the vessel's ``co2_vle``) sit at values in the design case that make
them vanish from the equations (0, 1, None).  A path that ignored one would pass every
equality test run on the design case; here each is moved, and

* the compiled right-hand side equals the Python ``evaluate`` (1e-12 relative) on random
  states around the variant's own stationary points and on the same state's warm start,
* the blocks that read the parameter give the same numbers compiled and in Python,
* the variant's stationary point is stationary for the compiled right-hand side,
* and the parameter moves the results (so the comparison is not of two paths that both
  ignore it).
"""

import dataclasses

import numpy as np
import pytest
from test_wiring_kernel import RTOL, _compare, _python, _random_states, _variants

import cryothermal as ct
from cryothermal import wiring
from cryothermal import wiring_kernel as WK
from cryothermal.model import WARM_KEYS
from cryothermal.states import SCALE_FLOORS

#: each optional key moved from the value that makes it vanish (design case: 0, 1, None)
VARIANTS = {
    "dT_amb": {"environment": {"dT_amb": 6.0}},
    "T_amb": {"environment": {"T_amb": 301.0}},
    "eta_is_scale": {"compressor": {"eta_is_scale": 0.93}},
    "htc_mult": {"osh": {"htc_mult": 1.2}},
    "all_ideal": {"environment": {"dT_amb": 6.0}, "compressor": {"eta_is_scale": 0.93},
                  "osh": {"htc_mult": 1.2}, "co2_vessel": {"co2_vle": "ideal"}},
}


@pytest.fixture(scope="module", params=list(VARIANTS))
def variant(request, params, design):
    p = params.replace(**VARIANTS[request.param])
    m = ct.CryothermalModel(p)
    pts = [ct.solve_stationary(m, d["n"], d["C_r"]) for d in (design["max_power"],
                                                               design["min_power"])]
    return request.param, m, pts


def test_compiled_right_hand_side_is_the_python(variant):
    _, model, pts = variant
    rng = np.random.default_rng(27)
    worst, n = 0.0, 0
    for pt in pts:
        warm0 = dict(zip(WARM_KEYS, _python(model, pt.x, pt.inputs, None)[1]))
        for y in _random_states(pt, rng, 3):
            for u in _variants(pt.inputs, rng):
                for warm in (None, warm0):
                    worst = max(worst, _compare(model, y, u, warm))
                    n += 1
    assert n == 60
    assert worst <= RTOL, f"largest relative difference {worst:.3g}"


def test_blocks_that_read_the_parameter(variant):
    """The cold end (ambient), the compressor step (efficiency scale) and the OSH (film
    coefficients), compiled and in Python, at the variant's maximum-power point."""
    _, model, pts = variant
    pt = pts[0]
    a = pt.values
    ce, ce_py = (wiring.cold_end(model, a["p_so"], a["T_sc"], compiled=c) for c in (True, False))
    for k in ("Q_ox_s", "Q_cd_s", "Q_ev_open"):
        assert getattr(ce, k) == pytest.approx(getattr(ce_py, k), rel=RTOL, abs=1e-12)
    sep = wiring.separator_step(model, wiring.engine_step(
        model, a["n"], a["g_r"], a["p_b"], a["T_b"], a["g_sox"], a["p_c"]).ex, a["p_c"], a["T_e"])
    args = dict(n_c=a["n_c"], p_c=a["p_c"], p_sc=a["p_sc"], sep=sep, u=pt.inputs, act={})
    cp, cp_py = model._compressor(**args), model._compressor(**args, compiled=False)
    for k in ("m_de", "dp_hot", "C_rc", "P_comp", "h_1", "Q_pc"):
        assert cp[k] == pytest.approx(cp_py[k], rel=RTOL, abs=1e-12), k


def test_the_point_is_stationary_and_the_parameter_counts(variant, max_point):
    name, model, pts = variant
    pt = pts[0]
    c = WK.CompiledRHS.for_model(model)
    r = c(pt.x, pt.inputs, None)
    assert r is not None, f"status {c.status}"
    scale = SCALE_FLOORS
    assert np.max(np.abs(r[0][:12]) / scale) < 1e-6
    # the design case's state under the variant's equations is not stationary: the key counts
    r0 = c(max_point.x, max_point.inputs, None)
    assert r0 is not None
    moved = np.max(np.abs(r0[0][:12]) / scale)
    assert moved > 1e-6, f"{name} changed nothing the right-hand side sees ({moved:.2g})"


def test_variants_are_what_they_say(params):
    """Each variant key is an optional field of the parameter set (a new optional key must
    be added to VARIANTS)."""
    optional = set()
    for f in dataclasses.fields(params):
        sec = getattr(params, f.name)
        if dataclasses.is_dataclass(sec) and f.name not in ("engine_map", "compressor_map"):
            optional |= {g.name for g in dataclasses.fields(sec)
                         if g.default is not dataclasses.MISSING}
    covered = {k for v in VARIANTS.values() for sec in v.values() for k in sec}
    assert optional <= covered, f"optional keys not varied: {sorted(optional - covered)}"
