"""Table-driven bad inputs: each through the CLI (non-zero exit, one clear line on stderr,
no traceback) and through the API (a specific exception type with the same message)."""

import shutil
from pathlib import Path

import pytest

import cryothermal as ct
from cryothermal.parameters import DESIGN_CASE, HERE

MAP = (HERE / "engine_map.toml").read_text()
CASE = DESIGN_CASE.read_text()


def _case(tmp: Path, old: str = "", new: str = "", map_old: str = "", map_new: str = "") -> Path:
    (tmp / "engine_map.toml").write_text(MAP.replace(map_old, map_new, 1) if map_old else MAP)
    if old:
        assert old in CASE, old
    f = tmp / "case.toml"
    f.write_text(CASE.replace(old, new, 1) if old else CASE)
    return f


# (id, edit of the parameter file or None, CLI point arguments, exception type, message part)
FILE_CASES = [
    ("unknown key", ("V_b = 4.0e-3", "Vb = 4.0e-3"), ct.InputError, "unknown key 'Vb' in [omm] (did you mean 'V_b'?)"),
    ("unknown section", ("[omm]", "[omn]"), ct.InputError, "unknown section [omn] (did you mean [omm]?)"),
    ("missing key", ("V_b = 4.0e-3", ""), ct.InputError, "[omm] V_b is missing"),
    ("string value", ("J = 0.30", "J = \"heavy\""), ct.InputError, "[engine] J must be a number or '<number> <unit>'"),
    ("boolean value", ("J = 0.30", "J = true"), ct.InputError, "[engine] J must be a number, got True"),
    ("negative volume", ("V_b = 4.0e-3", "V_b = -4.0e-3"), ct.InputError, "V_b = -0.004 m3 is out of range; allowed (0, inf) m3"),
    ("zero valve area", ("A_VI = 1.0e-6", "A_VI = 0.0"), ct.InputError, "A_VI = 0 m2 is out of range"),
    ("negative inertia", ("J_c = 0.012", "J_c = -0.01"), ct.InputError, "J_c = -0.01 kg m2 is out of range"),
    ("efficiency above one", ("eta_is_scale = 1.0", "eta_is_scale = 1.15"), ct.InputError, "eta_is_scale = 1.15 is out of range; allowed (0, 1.1)"),
    ("zero efficiency", ("eta_mech = 0.95", "eta_mech = 0.0"), ct.InputError, "eta_mech = 0 is out of range; allowed (0, 1]"),
    ("f not above one", ("f = 1.3 ", "f = 1.0 "), ct.InputError, "[case] f = 1 is out of range; allowed (1, inf)"),
    ("g_sox set point 1", ("g_sox = 0.23", "g_sox = 1.0"), ct.InputError, "g_sox = 1 is out of range; allowed (0, 1)"),
    ("g_sox set point 0", ("g_sox = 0.23", "g_sox = 0.0"), ct.InputError, "g_sox = 0 is out of range; allowed (0, 1)"),
    ("LOX pressure above the O2 critical point", ("p_so = 1.5e5", "p_so = 60e5"), ct.InputError, "p_so = 6e+06 Pa is out of range"),
    ("sea water frozen", ("T_e = 288.15", "T_e = \"-5 degC\""), ct.InputError, "T_e = 268.15 K is out of range"),
    ("sea water too hot", ("T_e = 288.15", "T_e = 330.0"), ct.InputError, "T_e = 330 K is out of range"),
    ("unknown unit", ("p_c = 1.05e5", "p_c = \"15 psu\""), ct.InputError, "unit 'psu', which is not allowed here"),
    ("degC for a temperature difference", ("dT_pc = 5.0", "dT_pc = \"5 degC\""), ct.InputError, "allowed units: K"),
    ("invalid TOML", ("[omm]", "[omm"), ct.InputError, "is not valid TOML"),
    ("section not a table", ("[omm]\n", "omm = 3\n[omm_x]\n"), ct.InputError, "unknown section [omm_x]"),
    ("non-integer section count", ("n_sections = 24", "n_sections = 24.5"), ct.InputError, "n_sections must be an integer"),
    ("OSH diameters out of order", ("D_o = 4.0e-3", "D_o = 2.0e-3"), ct.InputError, "[osh] needs D_i < D_o < D_s"),
    ("engine map missing", ("map = \"engine_map.toml\"", "map = \"nomap.toml\""), ct.InputError, "nomap.toml' not found"),
]
MAP_CASES = [
    ("map speeds not increasing", ("n = [1500.0, 1800.0", "n = [1800.0, 1500.0"), "n must be at least 2 increasing speeds"),
    ("map bsfc row short", ("[520.0, 320.0, 258.0, 244.0, 246.0],", "[520.0, 320.0, 258.0, 244.0],"), "bsfc must be 6 rows of 5 values"),
    ("map derate above one", ("derate = 0.90", "derate = 1.4"), "derate = 1.4 is out of range"),
]
# (id, CLI point arguments, message part); the API gets the same numbers
POINT_CASES = [
    ("torque above maximum", ("3000", "60"), ct.OperatingPointError, "load torque C_r = 60 N m is outside the engine map at n = 3000 rpm; allowed [4.32, 43.2] N m"),
    ("torque below the map", ("3000", "1"), ct.OperatingPointError, "allowed [4.32, 43.2] N m"),
    ("negative torque", ("2000", "-5"), ct.OperatingPointError, "load torque C_r = -5 N m is outside"),
    ("speed below the map", ("900", "20"), ct.OperatingPointError, "engine speed n = 900 rpm is outside the engine map; allowed [1500, 3000] rpm"),
    ("speed above the map", ("4000", "20"), ct.OperatingPointError, "allowed [1500, 3000] rpm"),
    ("speed not a number", ("fast", "20"), ct.InputError, "engine speed n must be a number, got 'fast'"),
    ("torque not finite", ("2000", "inf"), ct.InputError, "load torque C_r must be finite"),
    ("f equal to one", ("2000", "20", "1"), ct.InputError, "compressor flow coefficient f = 1 is out of range; allowed (1, inf)"),
    ("f below one", ("2000", "20", "0.5"), ct.InputError, "f = 0.5 is out of range"),
    ("f too large for the separator", ("3000", "40", "40"), ct.OperatingPointError, "more than the"),
    ("CO2 would freeze", ("2200", "12", "1.06"), ct.OperatingPointError, "below the CO2 triple point"),
]


def _assert_one_clear_line(code, err, needle):
    assert code != 0
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert needle in lines[0]


@pytest.mark.parametrize("name,edit,exc,needle", FILE_CASES, ids=[c[0] for c in FILE_CASES])
def test_bad_parameter_file(tmp_path, run, name, edit, exc, needle):
    f = _case(tmp_path, *edit)
    r = run("point", "--speed", "2000", "--torque", "20", "--params", str(f))
    code, err = r.returncode, r.stderr
    _assert_one_clear_line(code, err, needle)
    with pytest.raises(exc) as e:
        ct.load_parameters(f)
    assert str(e.value) in err


@pytest.mark.parametrize("name,edit,needle", MAP_CASES, ids=[c[0] for c in MAP_CASES])
def test_bad_engine_map(tmp_path, run, name, edit, needle):
    f = _case(tmp_path, map_old=edit[0], map_new=edit[1])
    r = run("engine", "--params", str(f))
    code, err = r.returncode, r.stderr
    _assert_one_clear_line(code, err, needle)
    with pytest.raises(ct.InputError) as e:
        ct.load_parameters(f)
    assert str(e.value) in err


def test_parameter_file_is_a_directory(tmp_path, run):
    r = run("point", "--params", str(tmp_path))
    code, err = r.returncode, r.stderr
    _assert_one_clear_line(code, err, "is a directory")


@pytest.mark.parametrize("name,args,exc,needle", POINT_CASES, ids=[c[0] for c in POINT_CASES])
def test_bad_operating_point(run, model, name, args, exc, needle):
    argv = ["point", "--speed", args[0], "--torque", args[1]] + (["--f", args[2]] if len(args) > 2 else [])
    r = run(*argv)
    code, err = r.returncode, r.stderr
    _assert_one_clear_line(code, err, needle)
    f = args[2] if len(args) > 2 else None
    with pytest.raises(exc) as e:
        ct.solve_stationary(model, args[0], args[1], f)
    assert str(e.value) in err


def test_table_has_at_least_30_cases():
    assert len(FILE_CASES) + len(MAP_CASES) + len(POINT_CASES) + 1 >= 30


def test_copy_of_design_case_loads(tmp_path):
    shutil.copy(HERE / "engine_map.toml", tmp_path / "engine_map.toml")
    ct.load_parameters(_case(tmp_path))


@pytest.mark.parametrize("argv,needle", [
    (["point", "--bogus"], "unrecognized arguments: --bogus"),
    (["map", "--progress", "maybe"], "invalid choice: 'maybe'"),
    ([], "the following arguments are required: command"),
])
def test_argument_errors_are_one_line(run, argv, needle):
    """A bad argument: the command's usage (argparse's, wrapped), then one line with the error."""
    r = run(*argv)
    code, err = r.returncode, r.stderr
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines[0].startswith("usage: cryothermal" + (f" {argv[0]} " if argv else " "))
    usage = next(k for k, ln in enumerate(lines) if not (k == 0 or ln.startswith(" ")))
    _assert_one_clear_line(code, "\n".join(lines[usage:]), needle)
    assert f"(see 'cryothermal{' ' + argv[0] if argv else ''} --help')" in lines[-1]
