"""Stationary solver: no residual is computed twice at one point, and what it reuses is exact."""

import numpy as np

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
    seen = _counting(monkeypatch)
    r = ct.solve_stationary(model, d["n"], d["C_r"])
    assert len(seen) == len(set(seen))
    assert len(seen) <= 11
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
