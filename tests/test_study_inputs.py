"""Table-driven bad arguments of the studies: each through the CLI (exit 2, one line on stderr naming
the option, the value and the allowed range, no traceback) and through the API (an InputError with
the same message).  Every case fails before any point is computed."""

import pytest

import cryothermal as ct
from cryothermal import progress
from cryothermal.studies import checkpoint as ckp
from cryothermal.studies import report, sweeps, validate
from cryothermal.studies.executor import ProcessExecutor, make_executor

SW = ["sweep-f", "--points", "max_power", "--progress", "never"]
MP = ["map", "--speeds", "3000", "--torque-count", "2", "--progress", "never"]
F = "compressor flow coefficient f"


def _file(tmp):
    f = tmp / "table.csv"
    f.write_text("not a folder\n")
    return f


def _sweep(**kw):
    return lambda p, tmp: sweeps.plan_sweep_f(p, **kw)


def _map(**kw):
    return lambda p, tmp: sweeps.plan_map(p, **kw)


def _report(**kw):
    return lambda p, tmp: report.run_studies(p, variant=None, **kw)


def _unwritable(monkeypatch):
    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied")
    monkeypatch.setattr(validate.tempfile, "mkstemp", refuse)


# (id, CLI arguments (or a function of the tmp folder), option named, API call (params, tmp) or None,
#  message part (or a function of the tmp folder), set-up (monkeypatch) or None)
CASES = [
    ("f equal to one", SW + ["--f", "1.2,1"], "--f", _sweep(f=["1.2", "1"]),
     f"{F} = 1 is out of range; allowed (1, inf)", None),
    ("f below one", SW + ["--f", "0.8"], "--f", _sweep(f=["0.8"]), f"{F} = 0.8 is out of range", None),
    ("f not a number", SW + ["--f", "1.2,abc"], "--f", _sweep(f=["1.2", "abc"]),
     f"{F} must be a number, got 'abc'", None),
    ("f NaN", SW + ["--f", "nan"], "--f", _sweep(f=["nan"]), f"{F} must be finite, got 'nan'", None),
    ("f list empty", SW + ["--f", ","], "--f", _sweep(f=[]), "the list of f values is empty", None),
    ("f_min not above one", SW + ["--f-min", "0.9"], "--f-min", _sweep(f_min="0.9"),
     "lowest f of the sweep f_min = 0.9 is out of range; allowed (1, inf)", None),
    ("f_max infinite", SW + ["--f-max", "inf"], "--f-max", _sweep(f_max="inf"),
     "highest f of the sweep f_max must be finite", None),
    ("f range reversed", SW + ["--f-min", "1.8", "--f-max", "1.2"], "--f-min and --f-max",
     _sweep(f_min="1.8", f_max="1.2"), "f range [1.8, 1.2] is empty; f_min must be below f_max", None),
    ("one f value", SW + ["--f-count", "1"], "--f-count", _sweep(f_count="1"),
     "number of f values 1 is out of range; allowed [2, 1000]", None),
    ("negative f count", SW + ["--f-count", "-3"], "--f-count", _sweep(f_count=-3),
     "number of f values -3 is out of range; allowed [2, 1000]", None),
    ("f count not whole", SW + ["--f-count", "2.5"], "--f-count", _sweep(f_count="2.5"),
     "number of f values must be a whole number, got '2.5'", None),
    ("unknown design point", ["sweep-f", "--points", "nowhere"], "--points",
     _sweep(f=[1.2], points=["nowhere"]),
     "unknown design point 'nowhere'; allowed: min_power, max_power, average_power, rated", None),
    ("no design point", ["sweep-f", "--points", ","], "--points", _sweep(f=[1.2], points=[]),
     "the list of design points is empty", None),
    ("zero workers", SW + ["--f", "1.2", "--workers", "0"], "--workers", lambda p, tmp: make_executor("0"),
     "number of worker processes 0 is out of range; allowed [1, ", None),
    ("negative workers", SW + ["--f", "1.2", "--workers", "-2"], "--workers",
     lambda p, tmp: make_executor(-2), "number of worker processes -2 is out of range", None),
    ("workers not a number", SW + ["--f", "1.2", "--workers", "many"], "--workers",
     lambda p, tmp: ProcessExecutor("many"),
     "number of worker processes must be a whole number, got 'many'", None),
    ("--out is a file", lambda tmp: SW + ["--f", "1.2", "--out", str(_file(tmp))], "--out",
     lambda p, tmp: report.report(_file(tmp), p, variant=None),
     lambda tmp: f"the output folder '{tmp / 'table.csv'}' is a file; give a folder", None),
    ("--out inside a file", lambda tmp: SW + ["--f", "1.2", "--out", str(_file(tmp) / "sub")], "--out",
     lambda p, tmp: report.report(_file(tmp) / "sub", p, variant=None),
     lambda tmp: f"cannot create the output folder '{tmp / 'table.csv' / 'sub'}'", None),
    ("--out not writable", lambda tmp: MP + ["--out", str(tmp / "ro")], "--out",
     lambda p, tmp: report.report(tmp / "ro", p, variant=None),
     lambda tmp: f"the output folder '{tmp / 'ro'}' is not writable: Permission denied", _unwritable),
    ("resume without --out", SW + ["--f", "1.2", "--resume"], "--resume",
     lambda p, tmp: sweeps.sweep_f(p, [1.2], points=["max_power"], resume=True),
     "resuming needs the checkpoint of the earlier run", None),
    ("retry without --out", MP + ["--retry-failed"], "--resume",
     lambda p, tmp: sweeps.operating_map(p, [3000], torque_count=2, resume=True, retry_failed=True),
     "resuming needs the checkpoint of the earlier run", None),
    ("speed below the map", ["map", "--speeds", "900"], "--speeds", _map(speeds=["900"]),
     "engine speed n = 900 rpm is outside the engine map; allowed [1500, 3000] rpm", None),
    ("speed above the map", ["map", "--speeds", "2000,4000"], "--speeds", _map(speeds=["2000", "4000"]),
     "engine speed n = 4000 rpm is outside the engine map", None),
    ("speed NaN", ["map", "--speeds", "nan"], "--speeds", _map(speeds=["nan"]),
     "engine speed n must be finite, got 'nan'", None),
    ("no speeds", ["map", "--speeds", ";"], "--speeds", _map(speeds=[]), "the list of speeds is empty", None),
    ("zero speeds", ["map", "--speed-count", "0"], "--speed-count", _map(speed_count="0"),
     "number of speeds 0 is out of range; allowed [1, ", None),
    ("negative speed count", ["map", "--speed-count", "-4"], "--speed-count", _map(speed_count=-4),
     "number of speeds -4 is out of range", None),
    ("torque fraction zero", ["map", "--torque-min-fraction", "0"], "--torque-min-fraction",
     _map(torque_min_fraction="0"),
     "lowest torque as a fraction of C_max(n) = 0 is out of range; allowed [0.1, 1]", None),
    ("torque fraction above one", ["map", "--torque-min-fraction", "1.5"], "--torque-min-fraction",
     _map(torque_min_fraction=1.5), "= 1.5 is out of range; allowed [0.1, 1]", None),
    ("torque fractions negative", ["map", "--torque-fractions", "0.5,-0.2"], "--torque-fractions",
     _map(torque_fractions=["0.5", "-0.2"]), "torque fraction of C_max(n) = -0.2 is out of range", None),
    ("torque fraction NaN", ["map", "--torque-fractions", "nan"], "--torque-fractions",
     _map(torque_fractions=["nan"]), "torque fraction of C_max(n) must be finite", None),
    ("one torque level", ["map", "--torque-count", "1"], "--torque-count", _map(torque_count="1"),
     "number of torque levels 1 is out of range; allowed [2, 1000]", None),
    ("negative torque count", ["map", "--torque-count", "-8"], "--torque-count", _map(torque_count=-8),
     "number of torque levels -8 is out of range", None),
    ("torque infinite", ["map", "--torques", "20,inf"], "--torques", _map(torques=["20", "inf"]),
     "load torque C_r must be finite, got 'inf' N m", None),
    ("torque not a number", ["map", "--torques", "20,heavy"], "--torques", _map(torques=["20", "heavy"]),
     "load torque C_r must be a number, got 'heavy'", None),
    ("map f equal to one", ["map", "--f", "1"], "--f", _map(f="1"), f"{F} = 1 is out of range", None),
    ("report f count zero", ["report", "--out", "unused", "--f-count", "0"], "--f-count", _report(f_count=0),
     "number of f values 0 is out of range; allowed [2, 1000]", None),
    ("report speed outside the map", ["report", "--out", "unused", "--speeds", "5000"], "--speeds",
     _report(speeds=[5000]), "engine speed n = 5000 rpm is outside the engine map", None),
    ("variant with an unknown key", ["report", "--out", "unused", "--variant", "case.ff=1.2"], "--variant",
     lambda p, tmp: report.make_variant(p, {"case": {"ff": 1.2}}),
     "unknown key 'ff' in [case] (did you mean 'f'?)", None),
    ("variant f not above one", ["report", "--out", "unused", "--variant", "case.f=0.9"], "--variant",
     lambda p, tmp: report.make_variant(p, {"case": {"f": 0.9}}),
     "the variant's parameters are invalid: (replace): [case] f = 0.9 is out of range; allowed (1, inf)",
     None),
    ("variant value not a number", ["report", "--out", "unused", "--variant", "case.f=abc"],
     "--variant case.f", None, "--variant case.f must be a number, got 'abc'", None),
]


@pytest.mark.parametrize("name,argv,opt,api,needle,setup", CASES, ids=[c[0] for c in CASES])
def test_bad_study_argument(tmp_path, run, monkeypatch, params, name, argv, opt, api, needle, setup):
    monkeypatch.chdir(tmp_path)
    if setup is not None:
        setup(monkeypatch)
    argv = argv(tmp_path) if callable(argv) else argv
    needle = needle(tmp_path) if callable(needle) else needle
    r = run(*argv)
    code, err = r.returncode, r.stderr
    assert code == 2, err
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith(f"cryothermal: error: {opt}"), line
    assert needle in line
    assert not list(tmp_path.rglob("*.csv.*.tmp"))
    if api is not None:
        with pytest.raises(ct.InputError) as e:
            api(params, tmp_path)
        assert str(e.value) in line
        assert needle in str(e.value)


# API arguments the command line cannot pass
API_CASES = [
    ("unknown executor", lambda p, tmp: make_executor("cluster"), "executor 'cluster' is not known"),
    ("progress mode", lambda p, tmp: progress.ProgressBar(3, "x", "sometimes"),
     "progress must be 'auto', 'always' or 'never'"),
    ("progress mode of a sweep",
     lambda p, tmp: sweeps.sweep_f(p, [1.2], points=["max_power"], progress="loud"), "got 'loud'"),
    ("f as text", lambda p, tmp: sweeps.f_grid(values="fast"), f"{F} must be a number, got 'fast'"),
    ("point without a torque", lambda p, tmp: sweeps.plan_sweep_f(p, [1.2], points=[{"n": 2000}]),
     "an operating point needs 'n' and 'C_r'; missing 'C_r'"),
    ("point with a bad speed", lambda p, tmp: sweeps.plan_sweep_f(p, [1.2], points=[{"n": "x", "C_r": 20}]),
     "engine speed n of the point must be a number"),
    ("checkpoint is a folder", lambda p, tmp: sweeps.sweep_f(p, [1.2], points=["max_power"], checkpoint=tmp),
     "is a folder; give a file"),
    ("retry without resume", lambda p, tmp: ckp.Checkpoint(tmp / "c.jsonl", retry_failed=True),
     "retry_failed=True recomputes the failed points of a checkpoint and needs resume=True"),
    ("resume not a flag", lambda p, tmp: ckp.Checkpoint(tmp / "c.jsonl", resume="yes"),
     "resume must be True or False, got 'yes'"),
    ("variant not a mapping", lambda p, tmp: report.run_studies(p, variant={"case": 1.12}),
     "the variant's changes must read {section: {key: value}}"),
]


@pytest.mark.parametrize("name,api,needle", API_CASES, ids=[c[0] for c in API_CASES])
def test_bad_api_argument(tmp_path, params, name, api, needle):
    with pytest.raises(ct.InputError) as e:
        api(params, tmp_path)
    assert needle in str(e.value)
    assert isinstance(e.value, validate.StudyInputError) and e.value.argument


def test_table_has_at_least_30_cases():
    assert len(CASES) >= 30
    assert len({c[0] for c in CASES + API_CASES}) == len(CASES) + len(API_CASES)
