"""The compiled engine, separator, pipe and OMM blocks against their Python references.

Each block's public function runs its compiled twin on the tables
(``plant/engine_kernel.py``, ``plant/separator_kernel.py``, ``plant/omm_kernel.py``)
and its Python reference with ``compiled=False``; both must give the same
numbers (the same operations in the same order: within 1e-12 relative) on random
plant states across the engine map and beyond its ends, and the same errors
where the Python raises.  (The analytic inventory slopes of the OMM and of the
separator against central differences: ``tests/test_slopes.py``.)
"""

import math

import numpy as np
import pytest

import cryothermal as ct
from cryothermal import wiring
from cryothermal.errors import OperatingPointError
from cryothermal.plant import bypass, engine, omm, omm_kernel, separator, separator_kernel

RTOL = 1e-12
N_STATES = 300


@pytest.fixture(scope="module")
def model():
    return ct.CryothermalModel(ct.design_case(), "tables")


def _rel(a, b):
    a, b = float(a), float(b)
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


def _fields(r, names):
    return [getattr(r, k) for k in names]


def _states(model, rng, n):
    """Random plant states: speed across the map and beyond its ends, rack beyond [0, 1]."""
    lo, hi = engine.speed_range(model.p.engine_map)
    for _ in range(n):
        yield dict(
            n=float(rng.choice([rng.uniform(0.5 * lo, 1.3 * hi), lo, hi, rng.uniform(lo, hi),
                                rng.uniform(lo, hi), rng.uniform(lo, hi), 0.0, -0.1 * lo])),
            g_r=float(rng.choice([rng.uniform(-0.1, 1.2), rng.uniform(0.0, 1.0), 0.0, 1.0])),
            p_b=float(rng.uniform(0.9e5, 1.3e5)), T_b=float(rng.uniform(285.0, 330.0)),
            g_sox=float(rng.uniform(0.15, 0.4)), p_c=float(rng.uniform(1.0e5, 1.3e5)),
            T_e=float(rng.uniform(278.0, 305.0)))


def _both(fn, *args, **kw):
    """fn compiled and reference: (result, None) each, or (None, the error)."""
    out = []
    for compiled in (True, False):
        try:
            out.append((fn(*args, compiled=compiled, **kw), None))
        except (OperatingPointError, ArithmeticError, ValueError) as exc:
            out.append((None, exc))
    return out


EX = ("m_e", "g_eox", "T_ex", "h_ex", "Q_cool", "lambda_ox")
WS = ("T_ws", "g_deox", "m_e1", "m_H2O", "m_H2O_dh", "h_e1", "Q_wc", "p_w")


def test_engine_and_separator_steps_match_reference(model):
    rng = np.random.default_rng(9)
    worst, raised = 0.0, 0
    for s in _states(model, rng, N_STATES):
        (a, ea), (b, eb) = _both(wiring.engine_step, model, s["n"], s["g_r"], s["p_b"], s["T_b"],
                                 s["g_sox"], s["p_c"])
        if ea is not None or eb is not None:
            assert type(ea) is type(eb) and str(ea) == str(eb)
            raised += 1
            continue
        va = [a.n_map, a.C_m, a.P_engine, a.m_fuel, a.m_s, a.st_b.h, a.st_b.s, a.st_b.rho,
              a.st_b.cp, *_fields(a.ex, EX), *a.ex.w.values()]
        vb = [b.n_map, b.C_m, b.P_engine, b.m_fuel, b.m_s, b.st_b.h, b.st_b.s, b.st_b.rho,
              b.st_b.cp, *_fields(b.ex, EX), *b.ex.w.values()]
        assert list(a.ex.w) == list(b.ex.w) == ["O2", "CO2", "H2O"]
        assert a.ex == b.ex or max(map(_rel, va, vb)) <= RTOL
        worst = max(worst, *map(_rel, va, vb))
        (c, ec), (d, ed) = _both(wiring.separator_step, model, b.ex, s["p_c"], s["T_e"])
        assert type(ec) is type(ed)
        if ec is None:
            vc = [c.T_ws, c.g_deox, c.rho_r, *_fields(c.ws, WS)]
            vd = [d.T_ws, d.g_deox, d.rho_r, *_fields(d.ws, WS)]
            worst = max(worst, *map(_rel, vc, vd))
            assert type(c.ws) is type(d.ws) and type(c) is type(d)
    assert worst <= RTOL, worst
    assert raised < N_STATES // 2


def test_engine_errors_match_reference(model):
    """Below the smallest O2 excess ratio, a speed that is not finite: the Python's errors."""
    lo, hi = engine.speed_range(model.p.engine_map)
    n = 0.5 * (lo + hi)
    cases = [(n, 1.0, 1.0e5, 300.0, 0.02, 1.05e5),     # too little O2
             (math.nan, 0.5, 1.0e5, 300.0, 0.3, 1.05e5), (n, math.nan, 1.0e5, 300.0, 0.3, 1.05e5)]
    for args in cases:
        (a, ea), (b, eb) = _both(wiring.engine_step, model, *args)
        assert ea is not None and type(ea) is type(eb) and str(ea) == str(eb)


def test_engine_fuel_and_g_deox_rate_match_reference(model):
    rng = np.random.default_rng(10)
    worst = 0.0
    for s in _states(model, rng, N_STATES):
        a = wiring.engine_fuel(model, s["n"], s["g_r"])
        b = wiring.engine_fuel(model, s["n"], s["g_r"], compiled=False)
        worst = max(worst, _rel(a, b))
        if s["n"] <= 0.0:
            continue
        dg_r = float(rng.choice([0.0, rng.normal(0.0, 0.05)]))
        dn = float(rng.choice([0.0, rng.normal(0.0, 30.0)]))
        args = (s["n"], s["g_r"], dg_r, float(rng.uniform(0.02, 0.06)), s["g_sox"], b, dn,
                float(rng.normal(0.0, 0.1)), float(rng.normal(0.0, 1e-3)))
        worst = max(worst, _rel(model._g_deox_rate(*args), model._g_deox_rate(*args, compiled=False)))
    assert worst <= RTOL, worst


def test_separator_pressure_rate_and_omm_match_reference(model):
    rng = np.random.default_rng(11)
    fl, P = model.fl, model.p
    worst = 0.0
    for _ in range(N_STATES):
        p_c, T_ws, g = rng.uniform(1.0e5, 1.3e5), rng.uniform(283.0, 310.0), rng.uniform(0.05, 0.5)
        p_w = fl.p_sat("H2O", T_ws)
        rates = (rng.normal(0.0, 1e-3), float(rng.choice([0.0, rng.normal(0.0, 1e-3)])),
                 float(rng.choice([0.0, rng.normal(0.0, 0.01)])))
        a = separator.pressure_rate(fl, p_c, T_ws, g, p_w, P.separator.V_ws, *rates)
        b = separator.pressure_rate(fl, p_c, T_ws, g, p_w, P.separator.V_ws, *rates,
                                    compiled=False)
        worst = max(worst, *map(_rel, a, b))
        st = (rng.uniform(0.9e5, 1.3e5), rng.uniform(285.0, 330.0), rng.uniform(0.05, 0.6))
        bal = (rng.normal(0.0, 1e-3), rng.normal(0.0, 300.0), rng.normal(0.0, 3e-4))
        a = omm.state_derivatives(fl, *st, P.omm.V_b, *bal)
        b = omm.state_derivatives(fl, *st, P.omm.V_b, *bal, compiled=False)
        worst = max(worst, *map(_rel, a, b))
        flows = rng.uniform(0.0, 0.05, 11)
        worst = max(worst, *map(_rel, omm.balances(*flows), omm_kernel.balances(*flows)))
        dp, rho = rng.normal(0.0, 3e3), rng.uniform(0.5, 3.0)
        m, status = separator_kernel.pipe_flow(dp, rho, P.recirculation.D, P.recirculation.K)
        assert status == 0
        worst = max(worst, _rel(m, bypass.pipe_flow(dp, rho, P.recirculation.D, P.recirculation.K)))
    assert worst <= RTOL, worst


def test_pipe_flow_kernel_leaves_bad_inputs_to_python():
    assert separator_kernel.pipe_flow(1.0, -1.0, 0.05, 2.0)[-1] != 0
    assert separator_kernel.pipe_flow(1.0, 1.0, 0.05, 0.0)[-1] != 0
    with pytest.raises(ValueError):
        bypass.pipe_flow(1.0, -1.0, 0.05, 2.0)
