"""The compiled cold end (plant/evaporator_kernel.py) against its Python reference on the property tables."""

import math

import numpy as np
import pytest

from cryothermal import wiring
from cryothermal.errors import PropertyDomainError
from cryothermal.plant import evaporator, lox_vessel
from cryothermal.plant import evaporator_kernel as kernel
from cryothermal.properties.tables import TableFluids

#: largest relative difference allowed between the kernel and the reference (measured: 0, bit for bit)
RTOL = 1e-12


def _numbers(ce) -> list:
    """Every number of a ColdEnd record, the LOX state's and the coil's included."""
    so, c = ce.so, ce.coil
    return [so.T_so, so.h_v, so.h_l, so.h_fg, so.drho_v_dp, ce.Q_ox_s, ce.Q_cd_s, ce.Q_ev_open,
            c.Q, c.T_wo, c.T_wi, c.h_o, c.h_i]


def _rel(a: list, b: list) -> float:
    """Largest relative difference of two lists of numbers (NaN where both are NaN counts 0)."""
    worst = 0.0
    for x, y in zip(a, b):
        if math.isnan(x) and math.isnan(y):
            continue
        worst = max(worst, abs(x - y) / max(abs(y), 1e-300))
    return worst


def _both(f):
    """(compiled, reference) results of ``f(compiled)``, or the exception each raised."""
    out = []
    for compiled in (True, False):
        try:
            out.append(f(compiled))
        except Exception as exc:  # noqa: BLE001 - the same error from both is the point
            out.append(exc)
    return out


def _kernel_status(model, p_so, T_sc) -> int:
    P, b = model.p, model.fl.buffers
    return kernel.cold_end(b["O2"], b["CO2"], evaporator.coil_parameters(model.fl, P.evaporator),
                           p_so, T_sc, P.lox_vessel.UA_leak, P.co2_vessel.UA_leak,
                           P.environment.ambient())[-1]


def _random_states(n, seed=9):
    """LOX pressures and CO2 temperatures over the plant's range and beyond it, inside the tables
    (O2 saturation 242 Pa - 41.9 bar, CO2 180 - 298 K), some with T_sc at or below T_so."""
    rng = np.random.default_rng(seed)
    plant = zip(np.exp(rng.uniform(math.log(1.1e5), math.log(40e5), n)), rng.uniform(216.6, 250.0, n))
    wide = zip(np.exp(rng.uniform(math.log(300.0), math.log(4.1e6), n)), rng.uniform(181.0, 297.5, n))
    return [(float(p), float(T)) for p, T in (*plant, *wide)]


def test_compiled_cold_end_gives_the_reference_numbers(model):
    assert isinstance(model.fl, TableFluids)
    worst = 0.0
    states = _random_states(150)
    for p_so, T_sc in states:
        assert _kernel_status(model, p_so, T_sc) == kernel.OK, (p_so, T_sc)
        fast = wiring.cold_end(model, p_so, T_sc)
        ref = wiring.cold_end(model, p_so, T_sc, compiled=False)
        assert fast.coil.n_range == ref.coil.n_range, (p_so, T_sc)
        worst = max(worst, _rel(_numbers(fast), _numbers(ref)))
    assert worst <= RTOL
    # the coil and the LOX saturation called on their own (as events.coil_wall and the blocks do)
    fl, geo = model.fl, model.p.evaporator
    for p_so, T_sc in states[::5]:
        T_so = fl.T_sat("O2", p_so)
        fast, ref = (evaporator.coil(fl, geo, T_sc, p_so, T_so, compiled=c) for c in (True, False))
        assert fast.n_range == ref.n_range
        assert _rel([fast.Q, fast.T_wo, fast.T_wi, fast.h_o, fast.h_i],
                    [ref.Q, ref.T_wo, ref.T_wi, ref.h_o, ref.h_i]) <= RTOL
        a, b = (lox_vessel.saturation(fl, p_so, compiled=c) for c in (True, False))
        assert _rel([a.T_so, a.h_v, a.h_l, a.h_fg, a.drho_v_dp],
                    [b.T_so, b.h_v, b.h_l, b.h_fg, b.drho_v_dp]) <= RTOL


def test_compiled_cold_end_with_a_cold_vessel_and_a_warm_one(model):
    """T_sc at or below T_so: no duty; T_sc a hair above T_so (below the CO2 table, whose
    saturation then comes from the exact path): the bracket of the root shrinks to nothing."""
    p_so = 40e5
    T_so = model.fl.T_sat("O2", p_so)
    for T_sc in (T_so - 1.0, T_so, T_so * (1 + 1e-10), T_so * (1 + 1e-8), T_so + 1e-3, T_so + 0.5):
        fast, ref = _both(lambda c, T_sc=T_sc: wiring.cold_end(model, p_so, T_sc, compiled=c))
        if isinstance(ref, Exception):  # the bracket [T_so, T_sc (1 - 1e-9)] without a sign change
            assert _kernel_status(model, p_so, T_sc) != kernel.OK
            assert type(fast) is type(ref) and str(fast) == str(ref)
            continue
        assert _rel(_numbers(fast), _numbers(ref)) <= RTOL
        assert fast.coil.n_range == ref.coil.n_range
    assert wiring.cold_end(model, p_so, T_so - 1.0).Q_ev_open == 0.0


@pytest.mark.parametrize("p_so, T_sc", [
    (100.0, 225.0),       # LOX pressure below the O2 table (its exact saturation)
    (4.5e6, 225.0),       # above the O2 table, below O2's critical pressure
    (6.0e6, 225.0),       # above O2's critical pressure: no saturation
    (0.0, 225.0), (-1.0e5, 225.0),
    (1.5e5, 175.0),       # CO2 below its saturation table (metastable liquid)
    (1.5e5, 299.0),       # above the CO2 table, below its critical point
    (1.5e5, 310.0),       # above CO2's critical temperature
    (1.5e5, math.nan), (math.nan, 225.0),
])
def test_compiled_cold_end_outside_the_tables_answers_as_the_reference(model, p_so, T_sc):
    """The kernel reports the state; the step then runs the reference (exact path or its error)."""
    assert _kernel_status(model, p_so, T_sc) != kernel.OK
    fast, ref = _both(lambda c: wiring.cold_end(model, p_so, T_sc, compiled=c))
    if isinstance(ref, Exception):
        assert type(fast) is type(ref) and str(fast) == str(ref)
    else:
        assert _numbers(fast) == pytest.approx(_numbers(ref), rel=RTOL, nan_ok=True)
    strict = type(model)(model.p, TableFluids(strict=True))
    fast, ref = _both(lambda c: wiring.cold_end(strict, p_so, T_sc, compiled=c))
    assert isinstance(ref, (PropertyDomainError, ValueError)), ref
    assert type(fast) is type(ref) and str(fast) == str(ref)
