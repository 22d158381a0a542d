"""Open loop: Inputs.actuators replaces a loop's controller output and freezes its states."""

import dataclasses

import numpy as np
import pytest

from cryothermal.errors import InputError
from cryothermal.states import index


def _eval(model, point, **actuators):
    u = dataclasses.replace(point.inputs, actuators=actuators or None)
    return model.evaluate(point.x, u, m_ox_guess=point["m_ox"])


def test_none_changes_nothing(model, max_point):
    a0 = model.evaluate(max_point.x, max_point.inputs, m_ox_guess=max_point["m_ox"])
    a1 = _eval(model, max_point)
    assert np.array_equal(a0["dxdt"], a1["dxdt"])
    assert {k: v for k, v in a0.items() if k != "dxdt" and k != "balances"} == \
        {k: v for k, v in a1.items() if k != "dxdt" and k != "balances"}


@pytest.mark.parametrize("name, frozen", [("g_r", ("z_n",)), ("x_OCV", ("z_ox", "z_f"))])
def test_open_loop_freezes_the_controller_and_uses_the_value(model, min_point, name, frozen):
    # part load (the rack is not at its limit), a state away from the set point, so that
    # the closed loop moves its states
    x = np.array(min_point.x, float)
    x[index("n")] -= 50.0
    x[index("g_sox")] -= 0.01
    closed = model.evaluate(x, min_point.inputs, m_ox_guess=min_point["m_ox"])
    value = 0.5 * closed[name]
    u = dataclasses.replace(min_point.inputs, actuators={name: value})
    opened = model.evaluate(x, u, m_ox_guess=min_point["m_ox"])
    assert opened[name] == value
    for s in frozen:
        assert closed["dxdt"][index(s)] != 0.0
        assert opened["dxdt"][index(s)] == 0.0


@pytest.mark.parametrize("name, value, field", [("V_c", 20.0, "V_c"), ("x_VI", 0.3, "x_VI"),
                                                ("vlox", 0.0, "vlox")])
def test_other_actuators_take_the_given_value(model, max_point, name, value, field):
    a = _eval(model, max_point, **{name: value})
    assert a[field] == value
    # the loop acts on the plant: the derivative of its state moves away from zero
    state = {"V_c": "n_c", "x_VI": "p_sc", "vlox": "p_so"}[name]
    assert abs(a["dxdt"][index(state)]) > 1e-9 * max(abs(max_point.x[index(state)]), 1.0)


@pytest.mark.parametrize("acts, text", [({"x_OCW": 0.5}, "did you mean 'x_OCV'"),
                                        ({"g_r": 1.5}, "allowed [0, 1]"),
                                        ({"V_c": 1e3}, "out of range"),
                                        ({"vlox": "open"}, "actuator vlox")])
def test_bad_actuators_are_input_errors(model, max_point, acts, text):
    with pytest.raises(InputError, match=text.replace("[", r"\[").replace("]", r"\]")):
        _eval(model, max_point, **acts)
