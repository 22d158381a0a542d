"""The stationary solver stays on the property tables: no CoolProp for a solver's trial step.

A trial step of the root finders can ask for a state no solution has (the OMM gas at
108 K, a partial pressure of 11 kPa, in the report's f sweep); answered by HEOS it loads
CoolProp, 2.7 s of CPU in a fresh worker.  Trial steps outside the tables are refused as
failed steps instead, and a point is solved again with the fall-back only if it is not
found so: the numbers are the same (the report's tables were compared bit for bit), and a
point the plant's limits rule out is not solved twice.
"""

import subprocess
import sys

import pytest

import cryothermal as ct
from cryothermal.errors import ConvergenceError, OperatingPointError
from cryothermal.solvers import stationary as st

#: points of the report's f sweeps of the paper's variant, solved in a fresh process; at
#: minimum power and f = 1.05 (ruled out: the vessel would settle below the triple point)
#: trial steps left the tables and loaded CoolProp
SCRIPT = """
import sys
import cryothermal as ct
from cryothermal.studies.design_points import operating_range
from cryothermal.parameters import resolve
p = resolve("paper_variant")
m = ct.CryothermalModel(p)
d = operating_range(p)
for key in ("max_power", "min_power"):
    for f in (1.05, 1.1, 1.3, 1.5):
        try:
            ct.solve_stationary(m, d[key]["n"], d[key]["C_r"], f)
        except ct.errors.OperatingPointError:
            pass
print(sum(m.fl.fallbacks.values()), "CoolProp" in sys.modules)
"""


def test_a_sweep_never_loads_coolprop():
    out = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["0", "False"]


def test_retry_with_the_fall_back(model, design, monkeypatch):
    """A point not found on the strict tables is solved again with the fall-back (and the
    tables are left as they were); a point ruled out by the plant is not."""
    d = design["max_power"]
    real, calls = st._solve, []

    def flaky(m, *a):
        calls.append(m.fl.strict)
        if m.fl.strict:
            raise ConvergenceError("refused on the strict tables", {})
        return real(m, *a)

    monkeypatch.setattr(st, "_solve", flaky)
    r = ct.solve_stationary(model, d["n"], d["C_r"])
    assert calls == [True, False] and model.fl.strict is False
    assert r["T_sc"] > 0

    def ruled_out(m, *a):
        calls.append(m.fl.strict)
        raise OperatingPointError("the motor would need more than V_max")

    calls.clear()
    monkeypatch.setattr(st, "_solve", ruled_out)
    with pytest.raises(OperatingPointError):
        ct.solve_stationary(model, d["n"], d["C_r"])
    assert calls == [True] and model.fl.strict is False
