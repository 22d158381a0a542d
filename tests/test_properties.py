"""Property layer: references, mixing rule against a full mixture model, phase logic."""

import CoolProp.CoolProp as CP
import pytest

from cryothermal.properties import default_fluids
from cryothermal.properties import mixtures as mx


@pytest.fixture(scope="module")
def fl():
    return default_fluids()


def test_enthalpy_reference_is_ideal_gas_at_25C(fl):
    for sp in ("O2", "CO2", "H2O"):
        assert abs(fl.gas(sp, 298.15, 10.0).h) < 20.0  # J/kg, 10 Pa is nearly ideal


def test_lower_heating_value_of_dodecane(model):
    # HHV 47.46 MJ/kg less 1.375 kg water x 2.442 MJ/kg
    assert model.fuel.LHV == pytest.approx(44.10e6, rel=2e-3)
    assert model.fuel.Bf == pytest.approx(0.892, abs=5e-4)


def test_design_mixture_molar_mass_and_mole_fraction(fl):
    w = mx.dry(0.23)
    assert mx.molar_mass(fl, w) * 1e3 == pytest.approx(40.5, abs=0.1)
    assert mx.mole_fractions(fl, w)["O2"] == pytest.approx(0.291, abs=1e-3)


def test_dalton_against_gerg_mixture(fl):
    """Enthalpy change of the compressed gas cooled 20 -> -20 degC at 14 bar (no condensation
    at g_ox 0.35): Dalton with real components within 2 % of the GERG-2008 mixture model."""
    g = 0.35
    y = mx.mass_to_mole_ox(fl, g)
    st = CP.AbstractState("HEOS", "CO2&Oxygen")
    st.set_mole_fractions([1 - y, y])
    p = 14e5

    def h_gerg(T):
        st.update(CP.PT_INPUTS, p, T)
        return st.hmass()

    dh_gerg = h_gerg(293.15) - h_gerg(253.15)
    dh_dalton = mx.gas(fl, 293.15, p, mx.dry(g)).h - mx.gas(fl, 253.15, p, mx.dry(g)).h
    assert dh_dalton == pytest.approx(dh_gerg, rel=0.02)


def test_condensing_stream_is_continuous_at_the_dew_point(fl):
    p, g = 14e5, 0.107
    T_dew = mx.dew_point_CO2(fl, p, g)
    above = mx.condensing_stream(fl, T_dew + 1e-6, p, g, T_dew)
    below = mx.condensing_stream(fl, T_dew - 1e-6, p, g, T_dew)
    assert below.x_liq < 1e-6
    assert above.h == pytest.approx(below.h, abs=5.0)


def test_condensation_releases_heat_and_enriches_o2(fl):
    p, g = 14e5, 0.107
    T_dew = mx.dew_point_CO2(fl, p, g)
    a = mx.condensing_stream(fl, T_dew - 2.0, p, g, T_dew)
    b = mx.condensing_stream(fl, T_dew - 8.0, p, g, T_dew)
    assert 0 < a.x_liq < b.x_liq < 1 - g
    assert g < a.g_ox_gas < b.g_ox_gas
    assert b.h < a.h


def test_domain_error_names_fluid_and_block(fl):
    from cryothermal.errors import PropertyDomainError
    with pytest.raises(PropertyDomainError) as e:
        fl.saturation_T("CO2", 400.0, "liquid", "CO2 vessel")
    assert "CO2" in str(e.value) and "CO2 vessel" in str(e.value)
