"""The compiled CO2 vessel (plant/co2_vessel_kernel.py, properties/vle_kernel.py) against its Python.

Random states over the equilibrium table and beyond it (T_sc 205-275 K, p_sc from below
pure CO2's saturation pressure to above the table's p_max), both ``co2_vle`` modes: the
compiled look-up against SciPy's splines, and each vessel function on its compiled path
against its Python reference (``compiled=False``, or a vapour space without the kernel
array), within 1e-12 relative (the look-up agrees to the bit; the vessel's numbers within
2e-16, the last bit of ``x ** 2``); where the Python raises, the same error and message.
"""

import dataclasses
import math

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.errors import PropertyDomainError
from cryothermal.plant import co2_vessel, valves
from cryothermal.plant import co2_vessel_kernel as kernel
from cryothermal.properties import vle
from cryothermal.properties import vle_kernel as VK
from cryothermal.properties.tables import TableFluids
from cryothermal.states import index

REL = 1e-12
FL = TableFluids(strict=True)          # strict: a state outside the tables raises, it does not fall back
TABLE = vle.default_table()
MODES = ("real", "ideal")
PAR = ct.design_case().co2_vessel


def close(a, b, what=""):
    np.testing.assert_allclose(np.asarray(a, float), np.asarray(b, float), rtol=REL, atol=0.0,
                               err_msg=what)


def outcome(f, *args, **kw):
    """f(*args, **kw), or the exception it raised."""
    try:
        return f(*args, **kw)
    except (PropertyDomainError, ArithmeticError) as exc:
        return exc


def same_error(a, b):
    assert isinstance(a, Exception), (a, b)
    assert type(a) is type(b) and str(a) == str(b), (a, b)


def states(seed: int, n: int):
    """(T_sc [K], p_sc [Pa]) over the table and beyond it, a few on its nodes and edges."""
    rng = np.random.default_rng(seed)
    for i in range(n):
        T = rng.uniform(205.0, 275.0) if i % 9 else rng.choice(TABLE.T_nodes)
        T_in = min(max(T, TABLE.T_min), TABLE.T_max)
        L, Lm = math.log(TABLE.p_sat(T_in)), math.log(TABLE.p_max)
        u = rng.uniform(-0.1, 1.05) if i % 7 else rng.choice(TABLE.s_nodes)
        p = math.exp(L + u * (Lm - L))
        if i % 50 == 0:
            p = (0.0, -1.0e5, TABLE.p_max, TABLE.p_sat(T_in))[(i // 50) % 4]
        yield float(T), float(p)


# -- the equilibrium table --------------------------------------------------------------------
def test_compiled_table_gives_scipy_s_numbers():
    out = np.empty(VK.PER_Q * len(vle.QUANTITIES))
    n_in = n_out = 0
    for T, p in states(1, 3000):
        ref = outcome(TABLE.state, T, p)
        ps, status = VK.state(TABLE.buffer, T, p, len(vle.QUANTITIES), out)
        y, st_y = VK.y(TABLE.buffer, T, p)
        if isinstance(ref, Exception):
            assert isinstance(ref, PropertyDomainError) and status != VK.OK and st_y != VK.OK, (T, p)
            n_out += 1
            continue
        assert status == VK.OK and st_y == VK.OK, (T, p)
        n_in += 1
        assert ps == ref.p_sat
        for k, q in enumerate(vle.QUANTITIES):
            close(out[3 * k:3 * k + 3], [ref.v[q], ref.dT[q], ref.dp[q]], q)
        close(y, TABLE.y(T, p))
    assert n_in > 2000 and n_out > 200


def test_compiled_table_is_scipy_s_to_the_bit():
    """Values and slopes of every quantity, at random states inside the table."""
    out = np.empty(VK.PER_Q * len(vle.QUANTITIES))
    for T, p in states(2, 400):
        ref = outcome(TABLE.state, T, p)
        if isinstance(ref, Exception):
            continue
        VK.state(TABLE.buffer, T, p, len(vle.QUANTITIES), out)
        got = out.reshape(-1, 3)
        want = np.array([[ref.v[q], ref.dT[q], ref.dp[q]] for q in vle.QUANTITIES])
        assert np.array_equal(got, want)


def test_table_methods_compiled_give_the_same_numbers():
    """VLETable.state, .y, .p_sat and .pressure with ``compiled=True``: SciPy's numbers, its errors."""
    rng = np.random.default_rng(8)
    for T, p in states(9, 600):
        qs = tuple(rng.choice(vle.QUANTITIES, size=rng.integers(1, 4), replace=False))
        ref, fast = outcome(TABLE.state, T, p, "t", qs), outcome(TABLE.state, T, p, "t", qs, True)
        if isinstance(ref, Exception):
            same_error(fast, ref)
            same_error(outcome(TABLE.y, T, p, "t", True), ref)
            continue
        assert (fast.T, fast.p, fast.p_sat) == (ref.T, ref.p, ref.p_sat)
        for d in ("v", "dT", "dp"):
            assert list(getattr(fast, d)) == list(qs)
            close(list(getattr(fast, d).values()), list(getattr(ref, d).values()), d)
        close(TABLE.y(T, p, "t", True), TABLE.y(T, p, "t"))
        close(TABLE.p_sat(T, True), TABLE.p_sat(T))
    for T in rng.uniform(TABLE.T_min - 2.0, TABLE.T_max + 2.0, 40):
        for y_set in (0.05, 0.3, 0.6, 0.99):
            def residual(st, y_set=y_set):
                return st.v["y"] - y_set
            ref = outcome(TABLE.pressure, T, residual, "t")
            fast = outcome(TABLE.pressure, T, residual, "t", True)
            if isinstance(ref, Exception):
                same_error(fast, ref)
            else:
                close(fast, ref)


# -- the vapour space, the balances, the set point ------------------------------------------------
def _fields(a, b):
    for f in dataclasses.fields(b):
        if f.name in ("eq", "k"):
            continue
        close(getattr(a, f.name), getattr(b, f.name), f.name)
    assert (a.eq is None) == (b.eq is None)
    if b.eq is not None:
        assert (a.eq.T, a.eq.p, a.eq.p_sat) == (b.eq.T, b.eq.p, b.eq.p_sat)
        for d in ("v", "dT", "dp"):
            assert list(getattr(a.eq, d)) == list(getattr(b.eq, d))
            close(list(getattr(a.eq, d).values()), list(getattr(b.eq, d).values()), d)


@pytest.mark.parametrize("mode", MODES)
def test_compiled_vessel_gives_the_reference_numbers(mode):
    par = ct.design_case().co2_vessel
    rng = np.random.default_rng(11)
    counts = {"ok": 0, "raised": 0}
    for T, p in states(3 if mode == "real" else 4, 1500):
        fast = outcome(co2_vessel.vapour_space, FL, T, p, mode)
        ref = outcome(co2_vessel.vapour_space, FL, T, p, mode, compiled=False)
        if isinstance(ref, Exception):
            same_error(fast, ref)
            counts["raised"] += 1
            continue
        assert fast.k is not None and ref.k is None
        _fields(fast, ref)
        counts["ok"] += 1
        close(co2_vessel.inventory(FL, par, T, p, mode), co2_vessel.inventory(FL, par, T, p, mode,
                                                                             compiled=False))
        # the balances with random net inflows
        E, A_CO2, A_O2 = rng.normal() * 1e4, rng.normal() * 0.05, rng.normal() * 0.01
        d_fast = outcome(co2_vessel.derivatives, FL, par, T, p, fast, E, A_CO2, A_O2)
        d_ref = outcome(co2_vessel.derivatives, FL, par, T, p, ref, E, A_CO2, A_O2)
        if isinstance(d_ref, Exception):
            same_error(d_fast, d_ref)
        else:
            close(d_fast, d_ref, "derivatives")
            close(co2_vessel.dissolved_O2(fast, d_fast[2]), co2_vessel.dissolved_O2(ref, d_ref[2]))
            assert kernel.dissolved_O2(fast.w_l, d_fast[2]) == co2_vessel.dissolved_O2(fast, d_fast[2])
        # the set point: near the present composition (Newton) and anywhere (the Python brackets)
        y_set = ref.y_iox * rng.uniform(0.8, 1.2) if rng.uniform() < 0.8 else rng.uniform(-0.2, 1.2)
        s_fast = outcome(co2_vessel.set_pressure, fast, T, y_set)
        s_ref = outcome(co2_vessel.set_pressure, ref, T, y_set)
        if isinstance(s_ref, Exception):
            same_error(s_fast, s_ref)
        else:
            close(s_fast, s_ref, "set_pressure")
    assert counts["ok"] > 800 and counts["raised"] > 100, counts


@pytest.mark.parametrize("mode", MODES)
def test_compiled_vapour_space_fails_where_the_python_does(mode):
    """The kernel's status is not 0 exactly where the Python raises (strict tables)."""
    b, a = FL.buffers, FL.mixture_args
    for T, p in states(5, 800):
        ref = outcome(co2_vessel.vapour_space, FL, T, p, mode, compiled=False)
        _, status = kernel.vapour_space(b["O2"], b["CO2"], a[3], a[4], a[5], TABLE.buffer, T, p,
                                        mode == "real")
        assert (status != kernel.OK) == isinstance(ref, Exception), (T, p, ref)
        inv = outcome(co2_vessel.inventory, FL, PAR, T, p, mode, compiled=False)
        *_, status = kernel.inventory(b["O2"], b["CO2"], TABLE.buffer, PAR.V_g, T, p, mode == "real")
        assert (status != kernel.OK) == isinstance(inv, Exception), (T, p, inv)
        if isinstance(inv, Exception):
            same_error(outcome(co2_vessel.inventory, FL, PAR, T, p, mode), inv)


def test_compiled_vessel_matrix_is_the_reference_s():
    par = ct.design_case().co2_vessel
    for T, p in states(6, 300):
        ref = outcome(co2_vessel.vapour_space, FL, T, p, "real", compiled=False)
        if isinstance(ref, Exception):
            continue
        fast = co2_vessel.vapour_space(FL, T, p, "real")
        want = outcome(co2_vessel.vessel_matrix, FL, par, T, ref)
        A, status = kernel.vessel_matrix(FL.buffers["CO2"], par.V_g, par.M_l, par.C_wall, T, fast.k)
        if isinstance(want, Exception):
            assert status != kernel.OK
        else:
            close(A, want)


# -- the vent -------------------------------------------------------------------------------
def test_compiled_vent_formulas_are_the_python_s():
    rng = np.random.default_rng(12)
    for _ in range(2000):
        f, m_de, g = rng.uniform(1.05, 8.0), rng.uniform(1e-3, 0.2), rng.uniform(0.01, 0.5)
        w = 0.0 if rng.uniform() < 0.3 else rng.uniform(0.0, 0.05)
        g_iox, m_i, status = kernel.stationary_vent(f, m_de, g, w)
        assert status == kernel.OK
        close((g_iox, m_i), co2_vessel.stationary_vent(f, m_de, g, w))
        p_u, T_u = rng.uniform(5e5, 6e6), rng.uniform(210.0, 270.0)
        p_d = p_u * rng.uniform(0.2, 1.1)
        R, gam = rng.uniform(180.0, 260.0), rng.uniform(1.2, 1.45)
        x = rng.uniform(-0.2, 1.2)
        close(kernel.mass_flux(p_u, p_d, T_u, R, gam), valves.mass_flux(p_u, p_d, T_u, R, gam))
        close(kernel.flow(x, 1e-5, p_u, p_d, T_u, R, gam), valves.flow(x, 1e-5, p_u, p_d, T_u, R, gam))
    # where the Python divides by zero the kernel leaves it to the Python
    for args in ((1.0, 0.1, 0.0, 0.0), (1.0, 0.1, 0.2, 0.01), (3.0, 0.1, 1.0, 0.01)):
        assert kernel.stationary_vent(*args)[2] != kernel.OK
        with pytest.raises(ZeroDivisionError):
            co2_vessel.stationary_vent(*args)


@pytest.fixture(scope="module", params=MODES)
def plant(request):
    p = ct.design_case().replace(co2_vessel={"co2_vle": request.param})
    model = ct.CryothermalModel(p, TableFluids())
    from cryothermal.studies.design_points import operating_range
    d = operating_range(p)["max_power"]
    return model, ct.solve_stationary(model, d["n"], d["C_r"])


def _python_path(monkeypatch):
    """Vapour spaces without the kernel array: every vessel function runs its Python."""
    monkeypatch.setattr(co2_vessel, "_vapour_space_compiled", lambda *args: None)


def test_compiled_vent_loop_is_the_reference_s(plant, monkeypatch):
    model, r = plant
    x = r.x
    T_sc, p_sc = x[index("T_sc")], x[index("p_sc")]
    a = model.evaluate(x, r.inputs)
    fast = co2_vessel.vapour_space(model.fl, T_sc, p_sc, model.p.co2_vessel.co2_vle)
    ref = co2_vessel.vapour_space(model.fl, T_sc, p_sc, model.p.co2_vessel.co2_vle, compiled=False)
    rng = np.random.default_rng(13)
    for _ in range(40):
        u = dataclasses.replace(r.inputs, f_set=rng.choice([None, rng.uniform(1.5, 6.0)]),
                                y_iox_set=r.inputs.y_iox_set * rng.uniform(0.9, 1.1))
        act = {"x_VI": rng.uniform(-0.1, 1.1)} if rng.uniform() < 0.3 else {}
        p_b = a["p_b"] * rng.uniform(0.5, 1.2)
        m_de = a["m_de"] * rng.uniform(0.5, 1.5)
        v_fast = model._vent(p_sc, p_b, T_sc, fast, m_de, a["g_deox"], u, act)
        v_ref = model._vent(p_sc, p_b, T_sc, ref, m_de, a["g_deox"], u, act)
        assert list(v_fast) == list(v_ref)
        close(list(v_fast.values()), list(v_ref.values()), str(u.f_set))


@pytest.mark.parametrize("f_set", [None, 3.0])
def test_compiled_evaluation_is_the_reference_s(plant, monkeypatch, f_set):
    """A whole evaluation off the stationary point, compiled vessel or Python vessel."""
    model, r = plant
    x = r.x.copy()
    for k in ("p_c", "p_sc", "T_sc"):
        x[index(k)] *= 1 + 1e-3
    u = dataclasses.replace(r.inputs, f_set=f_set)
    fast = model.evaluate(x, u)
    _python_path(monkeypatch)
    ref = model.evaluate(x, u)
    close(fast["dxdt"], ref["dxdt"], "dxdt")
    for k, v in ref.items():
        if isinstance(v, float) and math.isfinite(v):
            close(fast[k], v, k)
