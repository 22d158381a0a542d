"""Stationary solver: no residual is computed twice at one point, what it reuses is exact, and the
Broyden path from the model's reference Jacobian finds the hybrid method's points."""

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.solvers import stationary


def _counting(monkeypatch):
    seen = []
    orig = stationary._residuals

    def counted(model, u, *a, **k):
        seen.append(tuple(float(v) for v in u))
        return orig(model, u, *a, **k)

    monkeypatch.setattr(stationary, "_residuals", counted)
    return seen


def test_each_residual_once(model, design, max_point, monkeypatch):
    d = design["max_power"]
    stationary._reference_jacobian(model, np.array([1e5, 100.0, 1e5, 100.0]))  # once per model
    seen = _counting(monkeypatch)
    r = ct.solve_stationary(model, d["n"], d["C_r"])
    assert len(seen) == len(set(seen))
    assert len(seen) <= 9
    # the same point as without the reuse (the session's fixture is computed the same way)
    assert np.array_equal(r.x, max_point.x)


def test_memo_gives_the_same_residuals(model, max_point):
    n, C_r, f = max_point["n"], max_point["C_r"], max_point["f_set"]
    u = np.array([max_point["p_b"], max_point["T_b"], max_point["p_c"], max_point["T_sc"]])
    memo: dict = {}
    stationary._residuals(model, u, n, C_r, f, None, memo)
    for k in range(3):  # the columns that keep T_sc reuse the cold end
        v = u.copy()
        v[k] *= 1.0 + 1e-6
        a, b = {}, {}
        ra = stationary._residuals(model, v, n, C_r, f, a, memo)
        rb = stationary._residuals(model, v, n, C_r, f, b)
        assert np.array_equal(ra, rb)
        assert a["Q_ev_open"] == b["Q_ev_open"]
    v = u.copy()
    v[3] += 0.01
    assert np.array_equal(stationary._residuals(model, v, n, C_r, f, None, memo),
                          stationary._residuals(model, v, n, C_r, f))


def test_broyden_path_finds_the_hybrid_methods_point(model, design, monkeypatch):
    pts = [(design["min_power"]["n"], design["min_power"]["C_r"], None), (2000.0, 25.0, 1.3),
           (2800.0, 12.0, 1.2)]
    fast = [ct.solve_stationary(model, *p) for p in pts]
    monkeypatch.setattr(stationary, "_broyden", lambda F, z, J: None)  # MINPACK's hybrid method only
    for p, a in zip(pts, fast):
        b = ct.solve_stationary(model, *p)
        assert np.allclose(a.x, b.x, rtol=1e-12, atol=0.0)
        for k in ("p_sc", "T_sc", "T_3", "m_ox", "m_de", "P_comp", "CLF"):
            assert a[k] == pytest.approx(b[k], rel=1e-9)


def test_reference_jacobian_is_fixed_by_the_model(params):
    scale = np.array([1e5, 100.0, 1e5, 100.0])
    a, b = ct.CryothermalModel(params), ct.CryothermalModel(params)
    ct.solve_stationary(a, 2000.0, 25.0)  # solving first does not change it
    assert np.array_equal(stationary._reference_jacobian(a, scale), stationary._reference_jacobian(b, scale))
