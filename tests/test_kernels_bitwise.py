"""The compiled table and mixture kernels return the numbers they returned before issue 9's
rewrite (tuples instead of small arrays, fewer cell searches), to the last bit.

``data/kernel_outputs.npz`` holds plant states (O2 at 0.5-60 bar and 90-400 K, CO2 gas at
0.5-60 bar and 200-1000 K near and far from its dew line, H2O vapour, dry and wet O2/CO2
gases, the condensing stream, and states outside the tables) and what the kernels of the
code before the rewrite returned there, computed by :func:`outputs`.  Rows whose status is
not 0 compare by status only (their numbers were never defined).
"""

import math
from pathlib import Path

import numpy as np
import pytest

from cryothermal.properties import kernels as K
from cryothermal.properties import mixture_kernels as MK
from cryothermal.properties.tables import TableFluids

DATA = Path(__file__).parent / "data" / "kernel_outputs.npz"
FL = TableFluids(strict=True)
SPECIES = ("O2", "CO2", "H2O")


def states(seed: int = 7, n: int = 300) -> dict:
    """Random plant states: per species (T, p), and mixtures (T, p, g_ox, x_H2O)."""
    rng = np.random.default_rng(seed)
    bC = FL.buffers["CO2"]
    out = {}
    out["O2"] = rng.uniform(90.0, 400.0, n), rng.uniform(0.5e5, 60e5, n)
    p = np.exp(rng.uniform(math.log(0.5e5), math.log(60e5), n))
    T_dew = np.array([K.sat_first(bC, K.H_SATP, math.log(x)) for x in p])
    T = np.where(np.arange(n) % 2 == 0, T_dew + rng.uniform(-1.0, 12.0, n), rng.uniform(200.0, 1000.0, n))
    out["CO2"] = T, p
    out["H2O"] = rng.uniform(300.0, 900.0, n), np.exp(rng.uniform(math.log(0.02e5), math.log(1.5e5), n))
    for sp in SPECIES:         # a few outside the tables
        T, p = out[sp]
        T[:4], p[4:6] = (20.0, 3000.0, math.nan, 400.0), (1e9, -1.0)
    out["mix"] = (rng.uniform(250.0, 800.0, n), rng.uniform(1e5, 30e5, n), rng.uniform(0.05, 0.6, n),
                  np.where(np.arange(n) % 3 == 0, rng.uniform(0.0, 0.04, n), 0.0))
    return out


def _rows(rows):
    """Rows of floats, status last; the numbers of a row whose status is not 0 set to NaN."""
    a = np.array(rows, float)
    a[a[:, -1] != 0, :-1] = math.nan
    return a


def outputs(K, MK, S) -> dict:
    """Every kernel's results at the states `S` (of :func:`states`) with the modules `K`, `MK`."""
    res = {}
    out = np.empty(8)
    for sp in SPECIES:
        buf = FL.buffers[sp]
        T, p = S[sp]
        rows = {k: [] for k in ("gas", "gas_slopes", "gas_state", "transport", "liquid", "satT_l",
                                "satT_v", "satp_l", "satp_v", "sat_slopes", "base_T", "T_from_h",
                                "sat_first")}
        for a, b in zip(T, p):
            u = math.log(b) if b > 0 else math.nan
            rows["gas"].append(K.gas(buf, a, b))
            rows["gas_slopes"].append(K.gas_slopes(buf, a, b))
            st = K.gas_state(buf, a, b, out)
            rows["gas_state"].append((*out, st))
            rows["transport"].append(K.transport(buf, a, b))
            rows["liquid"].append(K.liquid(buf, 274.0 + a % 98.0, 20.0 * b))    # water's drain
            T_sat = K.sat_first(buf, K.H_SATP, u) - 0.3
            rows["satT_l"].append(K.saturation(buf, K.H_SATT, T_sat, True))
            rows["satT_v"].append(K.saturation(buf, K.H_SATT, T_sat, False))
            rows["satp_l"].append(K.saturation(buf, K.H_SATP, u, True))
            rows["satp_v"].append(K.saturation(buf, K.H_SATP, u, False))
            rows["sat_slopes"].append(K.saturation_slopes(buf, u, False))
            rows["base_T"].append((*K.base_T(buf, u), 0))
            h = K.gas(buf, a, b)[0]
            rows["T_from_h"].append(K.T_from_h(buf, h + 3e3, b, a) if h == h else (0.0, 1))
            rows["sat_first"].append((K.sat_first(buf, K.H_SATT, a), K.sat_first(buf, K.H_SATP, u), 0))
        for k, v in rows.items():
            res[f"{sp}/{k}"] = _rows(v)
    A = FL.mixture_args
    bO, bC, MO, MC = A[0], A[1], A[3], A[4]
    rows = {k: [] for k in ("gas", "T_from_h", "T_isentropic", "transport", "dew", "stream", "streams")}
    for T, p, g, x in zip(*S["mix"]):
        w = (g * (1 - x), (1 - g) * (1 - x), x)
        r = MK.gas(*A, *w, T, p)
        rows["gas"].append(r)
        rows["T_from_h"].append(MK.T_from_h(*A, *w, r[0] + 5e3, p, T + 20.0, 1e-9))
        rows["T_isentropic"].append(MK.T_isentropic(*A, *w, r[1], 1.5 * p, 1.1 * T, 1e-9))
        rows["transport"].append(MK.transport(*A, *w, T, p))
        T_dew = MK.dew_point(bC, MO, MC, p, g)
        rows["dew"].append((T_dew, 0))
        rows["stream"].append(MK.condensing_stream(bO, bC, MO, MC, T_dew + (T - 500.0) / 10.0, p, g, T_dew))
        Ts = np.linspace(T_dew - 25.0, T_dew + 60.0, 9)
        *cols, st = MK.condensing_streams(bO, bC, MO, MC, Ts, p, g, T_dew)
        rows["streams"].append((*np.concatenate(cols), st))
    for k, v in rows.items():
        res[f"mix/{k}"] = _rows(v)
    return res


@pytest.fixture(scope="module")
def stored():
    with np.load(DATA) as z:
        return dict(z)


def test_same_bits_as_before(stored):
    S = {k: tuple(stored[f"states/{k}/{i}"] for i in range(4 if k == "mix" else 2))
         for k in (*SPECIES, "mix")}
    got = outputs(K, MK, S)
    assert set(got) == {k for k in stored if not k.startswith("states/")}
    for k, a in got.items():
        b = stored[k]
        assert a.shape == b.shape, k
        ok = b[:, -1] == 0
        assert (a[:, -1] == b[:, -1]).all(), f"{k}: status"
        if k not in ("O2/liquid", "CO2/liquid"):      # no liquid tables
            assert ok.mean() > 0.3, k
        # bit for bit, the sign of a zero included
        assert (a[ok].view(np.int64) == b[ok].view(np.int64)).all(), k


def test_cell_search_is_the_bisection():
    """_find gives the bisection's cell at every node, between nodes and just outside."""
    for sp in SPECIES:
        buf = FL.buffers[sp]
        for h in (K.H_GAS, K.H_LIQ):
            if buf[h] == 0:
                continue
            for o, n in ((int(buf[h + 2]), int(buf[h])), (int(buf[h + 3]), int(buf[h + 1]))):
                x = buf[o:o + n]
                q = np.concatenate([x, 0.5 * (x[1:] + x[:-1]), np.nextafter(x, -np.inf),
                                    np.nextafter(x, np.inf)])
                want = np.clip(np.searchsorted(x, q, side="right") - 1, 0, n - 2)
                want[(q < x[0]) | (q > x[-1])] = -1
                assert [K._find(buf, o, n, v) for v in q] == want.tolist()
