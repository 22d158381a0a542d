"""The compiled right-hand side (cryothermal.wiring_kernel) against the Python evaluate.

The block kernels repeat the Python's operations, and so does the glue between
them: on random plant states around the design points and on the states of a
short transient, the compiled derivatives, quadrature integrands and warm start
are the Python's bit for bit (measured: the largest relative difference is 0).
Where the kernel does not answer (the exact properties, a
state outside the tables or one the Python raises on) the integrators' right-hand
side runs the Python evaluate, which stays the reference.
"""

import dataclasses

import numpy as np
import pytest

import cryothermal as ct
from cryothermal import wiring_kernel as WK
from cryothermal.errors import CryothermalError, InputError
from cryothermal.events import QUADRATURES
from cryothermal.inputs import ACTUATORS
from cryothermal.model import WARM_KEYS
from cryothermal.solvers import dynamic as dy
from cryothermal.states import index
from cryothermal.wiring_layout import ACTUATOR_SLOTS

#: relative spread of the random states about a stationary point, per state
SPREAD = {"n": 0.02, "p_b": 0.01, "T_b": 0.01, "g_sox": 0.02, "p_c": 0.01, "n_c": 0.03,
          "T_sc": 0.002, "p_sc": 0.01, "p_so": 0.01, "z_ox": 0.05, "z_f": 0.02, "z_n": 0.05}
RTOL = 1e-12


def _python(model, x, u, warm):
    """The Python's right-hand side: derivatives and quadratures, and its warm start."""
    a = model.evaluate(x, u, warm=warm)
    return (np.concatenate([a["dxdt"], [a[q[1]] for q in QUADRATURES]]),
            np.array([a[k] for k in WARM_KEYS]))


def _rel(a, b):
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def _infeasible_override(model, x, u, warm) -> bool:
    """An actuator override far from the loop's own value can leave no feasible state: the
    kernel has a status (naming the block) and the Python raises.  True when so."""
    if u.actuators is None:
        return False
    with pytest.raises((CryothermalError, ArithmeticError)):
        model.evaluate(x, u, warm=warm)
    return True


def _compare(model, x, u, warm):
    """The largest relative difference of the compiled right-hand side from the Python's."""
    c = WK.CompiledRHS.for_model(model)
    r = c(x, u, warm)
    if r is None and _infeasible_override(model, x, u, warm):
        return 0.0
    assert r is not None, f"status {c.status}"
    ref, w_ref = _python(model, x, u, warm)
    np.testing.assert_array_equal(r[1], w_ref)  # the warm vectors equal
    return _rel(r[0], ref)


def _random_states(pt, rng, k):
    x0 = np.asarray(pt.x, float)
    for _ in range(k):
        y = x0.copy()
        for name, s in SPREAD.items():
            y[index(name)] *= 1.0 + s * rng.uniform(-1.0, 1.0)
        yield y


def _variants(u, rng):
    """The inputs of the random cases: both LOX valve modes, both vent laws, ramps, and an
    open-loop override of one actuator (a random one of the five, at a random value)."""
    yield u
    yield dataclasses.replace(u, lox_valve="average")
    yield dataclasses.replace(u, f_set=1.2, vlox=0.0)
    yield dataclasses.replace(u, dn_set_dt=rng.uniform(-50, 50), dT_e_dt=rng.uniform(-1e-3, 1e-3))
    name = ACTUATOR_SLOTS[rng.integers(len(ACTUATOR_SLOTS))]
    value = rng.uniform(0.2, 0.9) * (40.0 if name == "V_c" else 1.0)
    yield dataclasses.replace(u, lox_valve="average", actuators={name: value})


def test_random_states_around_the_design_points(model, sample_points):
    rng = np.random.default_rng(9)
    worst, n = 0.0, 0
    for pt in sample_points:
        warm0 = {k: v for k, v in zip(WARM_KEYS, _python(model, pt.x, pt.inputs, None)[1])}
        for y in _random_states(pt, rng, 6):
            for u in _variants(pt.inputs, rng):
                for warm in (None, warm0):
                    worst = max(worst, _compare(model, y, u, warm))
                    n += 1
    assert n >= 300
    assert worst <= RTOL, f"largest relative difference {worst:.3g}"


def test_states_of_a_transient(model, sample_points):
    """Every right-hand side evaluation of a torque step with the on/off valve: each state
    the integrator visited, with the warm start it had."""
    pt = sample_points[3]
    u = pt.inputs
    ode = dy.PlantODE(model, dy.Schedule(u, [(0.5, {"C_r": 0.7 * u.C_r})]), "on_off")
    seen = []
    real = ode.f

    def spy(t, y, valve, left=False):
        seen.append((t, np.array(y), valve, left, ode.warm))
        return real(t, y, valve, left)

    ode.f = spy
    tr = dy.integrate(ode, pt.x, 0.0, 3.0, method="bdf", rtol=1e-6)
    assert tr.status == "completed", tr.message
    assert len(seen) > 30
    worst = 0.0
    for t, y, valve, left, warm in seen[::3]:
        worst = max(worst, _compare(model, y[:12], ode.inputs(t, valve, left), warm))
    assert worst <= RTOL, f"largest relative difference {worst:.3g}"


def test_plant_ode_f_is_the_python_right_hand_side(model, max_point):
    """PlantODE.f (compiled) and PlantODE.evaluate (Python): the same dydt and warm start
    (at three times: the calls of one time all start from that time's first warm start)."""
    u = max_point.inputs
    a = dy.PlantODE(model, dy.Schedule(u), "average")
    b = dy.PlantODE(model, dy.Schedule(u), "average")
    y = np.concatenate([max_point.x, np.zeros(len(QUADRATURES))])
    y[index("p_c")] *= 1.002
    for k in range(3):
        fa = a.f(float(k), y, True)
        fb = b.evaluate(float(k), y, True)["dydt"]
        np.testing.assert_array_equal(fa, fb)
        assert a.warm == b.warm
        y[index("n_c")] *= 1.001
    assert a.n_eval == b.n_eval == 3
    np.testing.assert_array_equal(model.rhs(0.0, max_point.x, u),
                                  model.evaluate(max_point.x, u)["dxdt"])


def test_fall_backs(model, max_point, monkeypatch):
    u = max_point.inputs
    c = WK.CompiledRHS.for_model(model)
    # an actuator override: compiled too, every actuator at once, checked as evaluate checks it
    assert ACTUATOR_SLOTS == tuple(ACTUATORS)
    ua = dataclasses.replace(u, actuators={"g_r": 0.6, "x_OCV": 0.5, "V_c": 20.0, "x_VI": 0.9,
                                           "vlox": 1.0})
    np.testing.assert_array_equal(c(max_point.x, ua)[0][:12], model.evaluate(max_point.x, ua)["dxdt"])
    for bad in ({"x_OCV": 1.5}, {"V_c": 1e3}, {"rack": 0.5}):
        with pytest.raises(InputError):
            c(max_point.x, dataclasses.replace(u, actuators=bad))
    # the exact properties: no compiled right-hand side
    assert WK.CompiledRHS.for_model(ct.CryothermalModel(model.p, "exact")) is None
    # an O2 excess ratio below its minimum: the kernel's status, the Python's error
    y = np.array(max_point.x, float)
    y[index("g_sox")] = 0.08
    assert c(y, u) is None and c.status == WK.ST_ENGINE + 5
    with pytest.raises(CryothermalError):
        model.evaluate(y, u)
    ode = dy.PlantODE(model, dy.Schedule(u), "average")
    with pytest.raises(CryothermalError):
        ode.f(0.0, np.concatenate([y, np.zeros(len(QUADRATURES))]), True)
    # a status from a block: PlantODE.f answers with the Python evaluate
    calls = []
    real = dy.PlantODE.evaluate
    monkeypatch.setattr(dy.PlantODE, "evaluate", lambda *a, **k: calls.append(1) or real(*a, **k))
    monkeypatch.setattr(WK.CompiledRHS, "__call__", lambda self, *a: None)
    ode = dy.PlantODE(model, dy.Schedule(u), "average")
    yy = np.concatenate([max_point.x, np.zeros(len(QUADRATURES))])
    ode.f(0.0, yy, True)
    assert calls == [1] and ode.warm is not None


def test_parameters_packed_once_per_set(model, params):
    c = WK.CompiledRHS.for_model(model)
    assert WK.CompiledRHS.for_model(model) is c
    other = ct.CryothermalModel(dataclasses.replace(params))
    assert WK.CompiledRHS.for_model(other) is not c


@pytest.mark.parametrize("name, value, status", [
    ("g_sox", 0.02, WK.ST_ENGINE),       # the OMM gas outside its table (and lambda too low)
    ("T_sc", 150.0, WK.ST_COLD),         # the CO2 vessel far below the tables
    ("p_so", 5e6, WK.ST_COLD),           # the LOX vessel above its table (the OSH would freeze)
    ("n", 0.0, WK.ST_ENGINE),            # a stopped engine: the Python divides by zero
])
def test_states_the_kernel_leaves_to_the_python(model, max_point, name, value, status):
    """A block's status: the kernel answers None and the integrators' right-hand side raises
    the Python's own error."""
    u = max_point.inputs
    y = np.array(max_point.x, float)
    y[index(name)] = value
    c = WK.CompiledRHS.for_model(model)
    assert c(y, u) is None and status < c.status < status + 100
    with pytest.raises((CryothermalError, ArithmeticError)) as ref:
        model.evaluate(y, u)
    ode = dy.PlantODE(model, dy.Schedule(u), "average")
    with pytest.raises(type(ref.value)):
        ode.f(0.0, np.concatenate([y, np.zeros(len(QUADRATURES))]), True)
