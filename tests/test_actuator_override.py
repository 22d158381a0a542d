"""The actuator override (open loops): None changes nothing; a key opens that loop."""

from dataclasses import replace

import numpy as np
import pytest

from cryothermal.errors import InputError
from cryothermal.model import STATES


def _perturbed(point):
    """A state away from the stationary point, so that every controller is working."""
    x = np.array(point.x, float)
    x[STATES.index("n")] += 30.0  # above the set point: the full rack comes off its limit
    x[STATES.index("g_sox")] -= 0.005
    x[STATES.index("p_c")] += 2000.0
    x[STATES.index("p_sc")] += 2.0e4
    x[STATES.index("p_so")] -= 3000.0
    return x


def test_none_changes_nothing(model, max_point):
    x = _perturbed(max_point)
    u = replace(max_point.inputs, lox_valve="average")
    a = model.evaluate(x, u)
    b = model.evaluate(x, replace(u, actuators=None))
    c = model.evaluate(x, replace(u, actuators={}))
    assert np.array_equal(a["dxdt"], b["dxdt"]) and np.array_equal(a["dxdt"], c["dxdt"])


@pytest.mark.parametrize("name, frozen", [("g_r", ("z_n",)), ("x_OCV", ("z_ox", "z_f")),
                                          ("V_c", ()), ("x_VI", ()), ("vlox", ())])
def test_override_opens_the_loop(model, max_point, name, frozen):
    x = _perturbed(max_point)
    u = replace(max_point.inputs, lox_valve="average")
    closed = model.evaluate(x, u)
    value = 0.9 * closed[name]  # another value than the controller's
    opened = model.evaluate(x, replace(u, actuators={name: value}))
    assert opened[name] == value
    for s in frozen:
        k = STATES.index(s)
        assert closed["dxdt"][k] != 0.0 and opened["dxdt"][k] == 0.0
    # the other loops' controller states move as before
    for s in ("z_n", "z_ox", "z_f"):
        if s not in frozen:
            k = STATES.index(s)
            assert opened["dxdt"][k] == closed["dxdt"][k]
    # the plant sees the new actuator: some physical derivative changes
    assert not np.allclose(opened["dxdt"][:9], closed["dxdt"][:9], rtol=1e-9, atol=0.0)


@pytest.mark.parametrize("act, word", [({"rack": 0.5}, "not known"), ({"x_VI": 1.5}, "out of range"),
                                       ({"V_c": -1.0}, "out of range")])
def test_bad_override_is_one_line(model, max_point, act, word):
    with pytest.raises(InputError, match=word):
        model.evaluate(max_point.x, replace(max_point.inputs, actuators=act))
