"""Second-law bounds at every computed point."""


def test_compressor_at_least_isothermal_work(sample_points):
    for r in sample_points:
        v = r.values
        assert v["P_iso"] > 0.0
        assert v["P_shaft_comp"] >= v["P_iso"]
        assert v["P_comp"] >= v["P_shaft_comp"]


def test_heat_flows_from_hot_to_cold_in_every_section(sample_points):
    for r in sample_points:
        v = r.values
        dT = r.profiles["T_hot"] - r.profiles["T_cold"]
        assert dT.min() > 0.0 and v["dT_min_osh"] > 0.0
        # spray cooler: exhaust > gas out > sea water
        assert v["T_ex"] > v["T_ws"] > v["T_e"]
        # intercooler and post-cooler: gas hotter than the water that cools it
        assert v["T_2"] > v["T_ic"] > v["T_e"]
        assert v["T_out_comp"] > v["T_1"] > v["T_e"]
        # evaporator: CO2 vessel above boiling O2; OSH streams ordered
        assert v["T_sc"] > v["T_so"]
        assert v["T_1"] > v["T_3"] and v["T_cs"] > v["T_so"]
        # heat leaks flow into the cold vessels
        assert v["Q_ox_s"] > 0.0 and v["Q_cd_s"] > 0.0


def test_co2_above_triple_point(sample_points, model):
    for r in sample_points:
        assert r["T_sc"] > model.T_triple_CO2
        assert r["T_cs"] > model.T_triple_CO2
