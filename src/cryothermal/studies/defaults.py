"""Default grids of the stationary studies (kept apart so the command line loads them cheaply)."""

#: f sweep: `F_COUNT` values of f from `F_MIN` to `F_MAX` (step 0.05)
F_MIN, F_MAX, F_COUNT = 1.05, 2.0, 20
#: f values of the report's sweeps: fewer, to keep the report quick
REPORT_F_COUNT = 16
#: the design points of the f sweep
SWEEP_POINTS = ("min_power", "max_power")
#: operating map: `TORQUE_COUNT` torques from `TORQUE_MIN_FRACTION` C_max(n) to C_max(n)
TORQUE_MIN_FRACTION, TORQUE_COUNT = 0.25, 8
#: the paper's suggested variant (claim R9) as changes to the parameter set: f 1.12 and
#: the closed loop at 2 bar, with the LOX pressure and O2 fraction that this needs (see
#: cryothermal.studies.design_points.PAPER_VARIANT for the reasoning)
DEFAULT_VARIANT = {"case": {"f": 1.12}, "setpoints": {"p_c": 2.0e5, "p_so": 2.6e5, "g_sox": 0.15}}
