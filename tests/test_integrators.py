"""Every registered integrator, through the one interface and event loop."""

import dataclasses

import numpy as np
import pytest

from cryothermal.cli import build_parser
from cryothermal.errors import InputError
from cryothermal.experiments import load_scenario
from cryothermal.experiments.scenario import scenario_from_dict
from cryothermal.solvers import dynamic as dy
from cryothermal.solvers.integrators import FIXED_STEP, METHODS, REGISTRY


@pytest.mark.parametrize("method", METHODS)
def test_each_integrator_keeps_a_stationary_start_and_stops_at_an_event(model, min_point, method):
    u = dataclasses.replace(min_point.inputs, f_set=1.3)
    ode = dy.PlantODE(model, dy.Schedule(u), "average")
    kw = {"time_steps": 0.01} if method in FIXED_STEP else {"rtol": 1e-6}
    tr = dy.integrate(ode, min_point.x, 0.0, 0.02, method=method, **kw)
    assert tr.status == "completed", tr.message
    assert tr.t[-1] == pytest.approx(0.02)
    drift = np.max(np.abs(tr.y[-1, :12] - min_point.x) / np.abs(min_point.x))
    assert drift < 1e-6
    # a limit reached after 5 ms (the LOX the vessel holds boils off) is located and ends the run
    M_lox0 = 0.005 * min_point["m_ox_evap"]
    model2 = type(model)(model.p.replace(lox_vessel={"M_lox0": M_lox0}), model.fl)
    tr2 = dy.integrate(dy.PlantODE(model2, dy.Schedule(u), "average"), min_point.x, 0.0, 0.02,
                       method=method, **kw)
    assert tr2.status == "stopped"
    assert [e.kind for e in tr2.events] == ["lox_exhausted"]
    assert tr2.events[0].t == pytest.approx(0.005, rel=1e-6)
    assert "LOX is exhausted" in tr2.message


def test_names_come_from_the_registry():
    assert METHODS == tuple(REGISTRY)
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    method = next(a for a in sub.choices["simulate"]._actions if a.dest == "method")
    assert tuple(method.choices) == METHODS
    d = {"scenario": {"name": "x", "duration": 1.0}, "inputs": {"n_set": 2400.0, "C_r": 30.0},
         "solver": {"method": "rk5"}}
    with pytest.raises(InputError, match="rk5") as exc:
        scenario_from_dict(d, "x.toml")
    for name in METHODS:
        assert name in str(exc.value)
    assert load_scenario("torque_step").solver.method in METHODS
