"""The time series' rows from the compiled right-hand side (wiring_kernel.aux_dict).

On the tables a row's auxiliaries come from the same kernel as the integrators'
derivatives (``CompiledRHS.auxiliaries``), the blocks' numbers handed to the same
``auxiliaries.record`` as ``evaluate``'s: the same keys in the same order and the
same numbers, on the random states of ``test_wiring_kernel`` and over a whole
simulation with the compiled rows on and off.  Where the kernel has not every
auxiliary (an actuator override, the exact properties, a non-zero status) the row
is ``evaluate``'s, whole.
"""

import dataclasses

import numpy as np
import pytest
from test_wiring_kernel import _infeasible_override, _python, _random_states, _variants

from cryothermal import wiring_kernel as WK
from cryothermal.experiments import Scenario, Signal
from cryothermal.model import WARM_KEYS
from cryothermal.simulation import simulate
from cryothermal.solvers import dynamic as dy
from cryothermal.states import index


def _scalars(a: dict) -> dict:
    return {k: v for k, v in a.items() if isinstance(v, (int, float, np.floating))}


def _same(kernel: dict, ref: dict) -> None:
    """The same scalar keys in the same order, every value equal (NaN where NaN), the same
    derivatives."""
    a, b = _scalars(kernel), _scalars(ref)
    assert list(a) == list(b)
    for k, v in b.items():
        assert a[k] == v or (v != v and a[k] != a[k]), (k, a[k], v)
    np.testing.assert_array_equal(kernel["dxdt"], ref["dxdt"])
    np.testing.assert_array_equal(kernel["dydt"][:12], ref["dxdt"])


def test_aux_of_random_states(model, sample_points):
    """The kernel's auxiliaries are evaluate's on the random states (and inputs, warm starts)
    of ``test_wiring_kernel``; the warm vector handed on is evaluate's."""
    rng = np.random.default_rng(9)
    c = WK.CompiledRHS.for_model(model)
    n = 0
    for pt in sample_points:
        warm0 = dict(zip(WARM_KEYS, _python(model, pt.x, pt.inputs, None)[1]))
        for y in _random_states(pt, rng, 6):
            for u in _variants(pt.inputs, rng):
                for warm in (None, warm0):
                    r = c.auxiliaries(model, y, u, warm)
                    if r is None and _infeasible_override(model, y, u, warm):
                        continue
                    assert r is not None, (c.status, c.aux_status)
                    ref = model.evaluate(y, u, warm=warm)
                    np.testing.assert_array_equal(r[1], [ref[k] for k in WARM_KEYS])
                    _same(r[0], ref)
                    n += 1
    assert n >= 300


def _short_run() -> Scenario:
    return Scenario(name="rows", duration=40.0,
                    inputs={"n_set": Signal.constant(2400.0),
                            "C_r": Signal.from_changes(30.0, steps=[(5.0, 33.0)])},
                    lox_valve="on_off")


def test_time_series_with_compiled_rows_on_and_off(model, monkeypatch):
    """Every column of every row the same with the rows from the kernel and from evaluate;
    the integration itself (states, counts) untouched."""
    calls = []
    real = WK.aux_dict
    monkeypatch.setattr(WK, "aux_dict", lambda *a: calls.append(1) or real(*a))
    on = simulate(_short_run(), model=model, progress=False)
    n_on = len(calls)
    monkeypatch.setattr(WK, "ROWS", False)
    off = simulate(_short_run(), model=model, progress=False)
    assert on.status == off.status == "completed"
    assert len(calls) == n_on and n_on >= len(on.data) - 2   # the rows of `on` came from the kernel
    _same_frames(on.data, off.data)
    _same_frames(on.jumps, off.jumps)


def _same_frames(a, b):
    assert list(a.columns) == list(b.columns)
    np.testing.assert_array_equal(a.index, b.index)
    for col in a.columns:
        if col == "side":
            assert list(a[col]) == list(b[col]), col
        else:
            np.testing.assert_array_equal(a[col].to_numpy(float), b[col].to_numpy(float), err_msg=col)


def test_row_keeps_the_integrators_warm_start(model, max_point):
    """A row through PlantODE.auxiliaries hands on the warm start as evaluate does."""
    u = max_point.inputs
    a = dy.PlantODE(model, dy.Schedule(u), "average")
    b = dy.PlantODE(model, dy.Schedule(u), "average")
    y = np.concatenate([max_point.x, np.zeros(len(dy.QUADRATURES))])
    for _ in range(3):
        y[index("p_c")] *= 1.002
        ra, rb = a.auxiliaries(0.0, y, True), b.evaluate(0.0, y, True)
        assert a.warm == b.warm and a.n_eval == b.n_eval
        np.testing.assert_array_equal(ra["dydt"], rb["dydt"])


def test_rows_fall_back_to_evaluate(model, max_point, monkeypatch):
    """A kernel's status, the flag off: evaluate's whole row; an actuator override and a
    stopped compressor (the OSH without duty): the kernel's row, evaluate's numbers."""
    calls = []
    real = dy.PlantODE.evaluate
    monkeypatch.setattr(dy.PlantODE, "evaluate", lambda *a, **k: calls.append(1) or real(*a, **k))
    y = np.concatenate([max_point.x, np.zeros(len(dy.QUADRATURES))])
    # an actuator override: from the kernel, evaluate's numbers
    ua = dataclasses.replace(max_point.inputs, actuators={"x_OCV": 0.5})
    ode = dy.PlantODE(model, dy.Schedule(ua), "average")
    a = ode.auxiliaries(0.0, y, True)
    assert calls == [] and a["x_OCV"] == 0.5
    _same(a, real(dy.PlantODE(model, dy.Schedule(ua), "average"), 0.0, y, True))
    calls.clear()
    # no compressed gas: the OSH without duty, from the kernel
    c = WK.CompiledRHS.for_model(model)
    y0 = y.copy()
    y0[index("n_c")] = 0.0
    u = max_point.inputs
    r = c.auxiliaries(model, y0, u)
    assert r is not None and r[0]["m_de"] == 0.0 and r[0]["UA_osh"] == 0.0
    _same(r[0], model.evaluate(y0[:12], u))
    # a kernel's status (a state outside the tables): the Python's own error
    y1 = y.copy()
    y1[index("T_sc")] = 150.0
    with pytest.raises(Exception) as ref:
        model.evaluate(y1[:12], u)
    with pytest.raises(type(ref.value)):
        dy.PlantODE(model, dy.Schedule(u), "average").auxiliaries(0.0, y1, True)
    # the flag off: evaluate
    monkeypatch.setattr(WK, "ROWS", False)
    n = len(calls)
    dy.PlantODE(model, dy.Schedule(u), "average").auxiliaries(0.0, y, True)
    assert len(calls) == n + 1
