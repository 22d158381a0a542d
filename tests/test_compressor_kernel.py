"""The compiled compressor step (plant/compressor_kernel.py) against its Python reference on the tables."""

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

import cryothermal as ct
from cryothermal.errors import InputError, PropertyDomainError
from cryothermal.plant import compressor, motor, osh
from cryothermal.plant import compressor_kernel as kernel
from cryothermal.properties.tables import TableFluids
from cryothermal.wiring import M_DE_MIN

#: largest relative difference allowed between the compiled and the Python numbers
RTOL = 1e-12


def _rel(a: float, b: float) -> float:
    """|a - b| / |b| (0 when both are equal, inf when only `b` is 0)."""
    if a == b:
        return 0.0
    return abs(a - b) / abs(b) if b != 0.0 else math.inf


def _flat(cp: dict) -> dict:
    """The step's numbers: its keys with the compressor's fields spread out."""
    out = {k: v for k, v in cp.items() if k != "comp"}
    out.update({f"comp.{f.name}": getattr(cp["comp"], f.name)
                for f in dataclasses.fields(cp["comp"])})
    return out


def _both(model, args: dict):
    """(compiled, reference) results of ``_compressor``, or the exception each raised."""
    out = []
    for compiled in (True, False):
        try:
            out.append(model._compressor(**args, compiled=compiled))
        except Exception as exc:  # noqa: BLE001 - whatever the reference raises, the same
            out.append(exc)
    return out


def _status(model, args: dict) -> int:
    """The kernel's status at the step's arguments (0: it computed them)."""
    par, mp = compressor.pack(model.p, M_DE_MIN)
    u, sep, act, warm = args["u"], args["sep"], args["act"], args["warm"]
    dp_w = warm.get("dp_osh_hot") if warm is not None else None
    return kernel.step(*model.fl.mixture_args, par, mp, args["n_c"], args["p_c"], args["p_sc"],
                       sep.g_deox, sep.T_ws, u.T_e, u.p_c_set, act.get("V_c", math.nan),
                       math.nan if dp_w is None else dp_w)[1]


def _random_states(point, rng, n: int) -> list[dict]:
    """Plant states around a stationary point: speeds across the map and beyond its ends
    (stopped, below 250 rpm, above 4000 rpm), suction and delivery pressures that put the
    ratio below 2 and above 40, compositions from pure CO2 to pure O2, warm starts, the motor
    voltage given."""
    v, u = point.values, point.inputs
    states = []
    for i in range(n):
        n_c = rng.choice([rng.uniform(-300.0, 0.0), rng.uniform(0.0, 250.0),
                          rng.uniform(250.0, 4000.0), rng.uniform(4000.0, 6000.0), 0.0])
        p_c = v["p_c"] * rng.uniform(0.3, 2.0)
        p_sc = rng.choice([v["p_sc"] * rng.uniform(0.8, 1.25), p_c * rng.uniform(1.05, 1.9),
                           p_c * rng.uniform(40.0, 80.0), v["p_sc"] * rng.uniform(0.3, 3.0)])
        g = rng.choice([v["g_deox"] * rng.uniform(0.5, 2.0), rng.uniform(0.0, 1.0), 0.0, 1.0])
        sep = SimpleNamespace(g_deox=float(g), T_ws=float(v["T_ws"] + rng.uniform(-15.0, 15.0)))
        ui = dataclasses.replace(u, T_e=float(u.T_e + rng.uniform(-10.0, 10.0)),
                                 p_c_set=float(u.p_c_set * rng.uniform(0.8, 1.2)))
        warm = [None, {}, {"dp_osh_hot": v["dp_osh_hot"] * rng.uniform(0.5, 2.0)},
                {"dp_osh_hot": math.nan}][i % 4]
        act = {"V_c": float(rng.uniform(0.0, 48.0))} if i % 5 == 0 else {}
        states.append(dict(n_c=float(n_c), p_c=float(p_c), p_sc=float(p_sc), sep=sep, u=ui,
                           act=act, warm=warm))
    return states


@pytest.fixture(scope="module")
def points(model, design, max_point, min_point):
    avg = design["average_power"]
    return [max_point, min_point, ct.solve_stationary(model, avg["n"], avg["C_r"])]


def _args(point) -> dict:
    v = point.values
    x = dict(zip(ct.STATES, point.x))
    return dict(n_c=x["n_c"], p_c=x["p_c"], p_sc=x["p_sc"],
                sep=SimpleNamespace(g_deox=v["g_deox"], T_ws=v["T_ws"]), u=point.inputs, act={},
                warm=None)


def test_efficiency_map_is_scipys_spline(params):
    """FITPACK's bispev in the kernel: SciPy's numbers, inside the grid, on its nodes and beyond."""
    cmap = params.compressor_map
    mp = kernel.pack_map(cmap, *compressor._splines(cmap))
    rng = np.random.default_rng(3)
    n = np.concatenate([rng.uniform(-500.0, 6000.0, 2000), np.repeat(cmap.n_c, len(cmap.r))])
    r = np.concatenate([rng.uniform(0.5, 60.0, 2000), np.tile(cmap.r, len(cmap.n_c))])
    worst = 0.0
    for a, b in zip(n, r):
        ref = compressor.efficiencies(cmap, a, b)
        got = kernel.efficiencies(mp, a, b, 1.0)
        assert got[2] == kernel.OK
        worst = max(worst, _rel(got[0], ref[0]), _rel(got[1], ref[1]))
    assert worst <= RTOL, worst


def test_block_kernels_give_the_python_numbers(model, points):
    """delivered_flow, compress (also through its dispatch on the tables), hot_side_dp and the
    motor torque, one by one."""
    P, fl = model.p, model.fl
    a = fl.mixture_args
    par, mp = compressor.pack(P, M_DE_MIN)
    c, geo, mo = P.compressor, P.osh, P.motor
    for pt in points:
        v = pt.values
        p_out = v["p_1"] + P.post_cooler.dp
        for n_c in (0.0, 100.0, v["n_c"], 5000.0):
            ref = compressor.delivered_flow(fl, c, n_c, v["p_c"], v["T_ws"], p_out, v["g_deox"],
                                            cmap=P.compressor_map)
            got, st = kernel.delivered_flow(*a, mp, c.V_sw, n_c, v["p_c"], v["T_ws"], p_out,
                                            v["g_deox"])
            assert st == 0 and _rel(got, ref) <= RTOL
        for m in (M_DE_MIN, v["m_de"], 3.0 * v["m_de"]):
            kw = dict(cmap=P.compressor_map)
            ref = compressor.compress(fl, c, m, v["p_c"], v["T_ws"], p_out, v["g_deox"],
                                      pt.inputs.T_e, **kw, compiled=False)
            *got, st = kernel.compress(*a, mp, c.V_sw, c.eta_is_scale, c.dT_ic, c.eta_mech, m,
                                       v["p_c"], v["T_ws"], p_out, v["g_deox"], pt.inputs.T_e)
            assert st == 0
            fast = compressor.compress(fl, c, m, v["p_c"], v["T_ws"], p_out, v["g_deox"],
                                       pt.inputs.T_e, **kw)
            for f, x in zip(dataclasses.fields(ref), got):
                assert _rel(x, getattr(ref, f.name)) <= RTOL, f.name
                assert getattr(fast, f.name) == x, f.name
            ref = osh.hot_side_dp(fl, geo, m, v["p_sc"], v["T_1"], v["g_deox"])
            got, st = kernel.hot_side_dp(*a, geo.D_i, par[kernel.P_A_I], float(geo.n_tubes), geo.L,
                                         m, v["p_sc"], v["T_1"], v["g_deox"])
            assert st == 0 and _rel(got, ref) <= RTOL
        for V in (0.0, 24.0, 48.0):
            ref = motor.torque(mo.k_t, mo.R_a, mo.I_0, V, v["n_c"] * ct.units.RPM)
            *got, st = kernel.motor_torque(mo.k_t, mo.R_a, mo.I_0, V, v["n_c"] * ct.units.RPM)
            assert st == 0 and got == list(ref)


def test_compiled_step_gives_the_reference_numbers(model, points):
    """Random plant states: the same numbers to 1e-12 (measured: equal to the last bit) or the
    same error; most of them computed by the kernel (not handed to the reference)."""
    assert isinstance(model.fl, TableFluids)
    rng = np.random.default_rng(9)
    states = [_args(pt) for pt in points]
    for pt in points:
        states += _random_states(pt, rng, 150)
    worst, computed, failed = 0.0, 0, 0
    for args in states:
        fast, ref = _both(model, args)
        if isinstance(ref, Exception):
            failed += 1
            assert type(fast) is type(ref) and str(fast) == str(ref), args
            assert _status(model, args) != kernel.OK
            continue
        assert not isinstance(fast, Exception), (args, fast)
        assert fast.keys() == ref.keys()
        assert type(fast["comp"]) is compressor.CompressorResult
        a, b = _flat(fast), _flat(ref)
        assert a.keys() == b.keys()
        for k in b:
            d = _rel(a[k], b[k])
            assert d <= RTOL, (k, a[k], b[k], args)
            worst = max(worst, d)
        computed += _status(model, args) == kernel.OK
    assert computed >= 0.8 * (len(states) - failed), (computed, failed, len(states))
    assert worst <= RTOL


def test_compiled_step_fails_as_the_reference_does(model, points):
    """An isentropic efficiency scaled to 1 or above (InputError) and states beyond the
    tables on strict tables (PropertyDomainError): the reference's errors, from the reference."""
    P = model.p
    scaled = ct.CryothermalModel(dataclasses.replace(
        P, compressor=dataclasses.replace(P.compressor, eta_is_scale=1.2)), model.fl)
    strict = ct.CryothermalModel(P, TableFluids(strict=True))
    args = _args(points[0])
    hot = dict(args, sep=SimpleNamespace(g_deox=args["sep"].g_deox, T_ws=2000.0))
    for m, bad, err in [(scaled, args, InputError), (strict, hot, PropertyDomainError)]:
        fast, ref = _both(m, bad)
        assert isinstance(ref, err), ref
        assert type(fast) is type(ref) and str(fast) == str(ref)
        assert _status(m, bad) != kernel.OK


def test_packed_once_per_parameter_set(model, points):
    """The model packs its parameters once and again only for another parameter set."""
    args = _args(points[0])
    model._compressor(**args)
    pk = model._compressor_pack
    model._compressor(**args)
    assert model._compressor_pack is pk and pk[0] is model.p


def test_exact_path_runs_the_python(params, points):
    """On the exact properties the step is the Python (nothing packed, the same result)."""
    exact = ct.CryothermalModel(params, "exact")
    args = _args(points[0])
    a, b = exact._compressor(**args), exact._compressor(**args, compiled=False)
    assert "_compressor_pack" not in exact.__dict__
    assert _flat(a) == _flat(b)
