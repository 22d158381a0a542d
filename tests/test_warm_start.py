"""Warm starts of the inner fixed points (O2 line, compressor delivery) and their tolerance.

A warm start may only save work: the right-hand side must be the same
function of the state with and without it, to the inner tolerance, so that
the integrators see a deterministic function (and their Jacobians stay valid).
"""

import numpy as np
import pytest

from cryothermal import o2_line
from cryothermal.model import WARM_KEYS
from cryothermal.states import index

#: states moved away from the stationary point, by this fraction of their value: a transient
MOVES = {"p_c": 2e-3, "p_sc": 1e-3, "n_c": 5e-3, "z_ox": 1e-2, "p_so": 1e-3, "n": 2e-3}


def _moved(x, frac=1.0):
    y = np.array(x, float)
    for k, d in MOVES.items():
        y[index(k)] *= 1.0 + frac * d
    return y


def _warm(aux):
    return {k: aux[k] for k in WARM_KEYS}


@pytest.mark.parametrize("frac", [1e-4, 0.1, 1.0])
def test_rhs_with_and_without_warm_start_agree(model, max_point, frac):
    u = max_point.inputs
    y = _moved(max_point.x)
    cold = model.evaluate(y, u)
    # warm from the stationary point, a distance `frac` of the move away
    warm = model.evaluate(_moved(max_point.x, 1.0 - frac), u)
    hot = model.evaluate(y, u, warm=_warm(warm))
    tol = 3.0 * o2_line.TOL_M_OX
    assert hot["m_ox"] == pytest.approx(cold["m_ox"], rel=tol, abs=0.0)
    assert hot["T_3"] == pytest.approx(cold["T_3"], rel=tol, abs=0.0)
    assert hot["m_de"] == pytest.approx(cold["m_de"], rel=1e-11, abs=0.0)
    # the derivatives move by what the flows move: 1e-11 of the gross flows, relative to each
    # derivative's own size or to the change the move made in it
    ref = np.maximum(np.abs(cold["dxdt"]), np.abs(cold["dxdt"] - model.evaluate(max_point.x, u)["dxdt"]))
    np.testing.assert_allclose(hot["dxdt"], cold["dxdt"], rtol=0.0, atol=1e-8 * ref.max())
    assert np.all(np.abs(hot["dxdt"] - cold["dxdt"]) <= 1e-8 * ref + 1e-300)


def test_warm_start_at_the_same_state_needs_one_osh_solution(model, max_point, monkeypatch):
    u = max_point.inputs
    y = _moved(max_point.x)
    first = model.evaluate(y, u)
    calls = []
    real = o2_line._osh   # every OSH solution of the O2 line (from scratch or warm-started)
    monkeypatch.setattr(o2_line, "_osh", lambda *a: calls.append(1) or real(*a))
    again = model.evaluate(y, u, warm=_warm(first))
    assert len(calls) == 1
    assert again["m_ox"] == pytest.approx(first["m_ox"], rel=3.0 * o2_line.TOL_M_OX, abs=0.0)


def test_one_time_is_one_function_of_the_state():
    """The integrators' right-hand side at one time: every call from the warm start that time
    began with, so that an answer at a state does not depend on the calls made before it at
    that time (a Newton iteration's), bit for bit; and scipy BDF leaves an exactly stationary
    state without stalling (before: the first correction at the inner tolerances' noise, read as
    a convergence rate of 1, cost 1000 Jacobians in the run's first second: the limit, 3
    Jacobians, from the one Jacobian of a whole simulated hour)."""
    import cryothermal as ct
    from cryothermal.experiments import Scenario, Signal
    from cryothermal.solvers import dynamic

    odes = []
    real_init = dynamic.PlantODE.__init__

    def keep(self, *a, **k):
        real_init(self, *a, **k)
        odes.append(self)

    sc = Scenario(name="step", duration=60.0,
                  inputs={"n_set": Signal.constant(2400.0),
                          "C_r": Signal.from_changes(30.0, steps=[(10.0, 33.0)])},
                  lox_valve="average")
    mp = pytest.MonkeyPatch()
    mp.setattr(dynamic.PlantODE, "__init__", keep)
    try:
        res = ct.simulate(sc, progress=False)
    finally:
        mp.undo()
    assert res.status == "completed"
    stats = res.trajectory.stats
    assert stats["method"] == "bdf" and stats["n_jac"] <= 3, stats
    ode = odes[-1]
    y0 = np.array(res.trajectory.y[-1], float)
    t = float(res.trajectory.t[-1]) + 1.0
    first = ode.f(t, y0, True).copy()
    y1 = y0.copy()
    y1[index("p_c")] *= 1.0 + 1e-6
    ode.f(t, y1, True)
    ode.f(t, y1 * (1.0 + 1e-9), True)
    np.testing.assert_array_equal(ode.f(t, y0, True), first)
