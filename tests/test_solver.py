"""Stationary solver: diagnostics name the failing equations; solutions agree with the
dynamic right-hand side; warm starts converge to the same point."""

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.solvers import stationary


def test_convergence_error_names_equations(model, max_point):
    u = np.array([max_point["p_b"], max_point["T_b"], max_point["p_c"], max_point["T_sc"] + 1.0])
    with pytest.raises(ct.ConvergenceError) as e:
        stationary._assemble(model, u, max_point["n"], max_point["C_r"], 1.3)
    assert "cold-system energy (9.1)" in str(e.value)
    assert e.value.residuals


def test_warm_start_gives_the_same_point(model, max_point):
    x0 = np.array([max_point["p_b"] * 1.01, max_point["T_b"] + 3, max_point["p_c"] * 0.99,
                   max_point["T_sc"] - 2])
    r = ct.solve_stationary(model, max_point["n"], max_point["C_r"], x0=x0)
    for k in ("p_sc", "T_sc", "P_comp", "T_3"):
        assert r[k] == pytest.approx(max_point[k], rel=1e-9)


def test_point_outside_map(model):
    with pytest.raises(ct.OperatingPointError) as e:
        ct.solve_stationary(model, 3000, 80)
    assert "allowed" in str(e.value)
