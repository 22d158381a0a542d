import pytest

import cryothermal as ct
from cryothermal.cli import main
from cryothermal.studies.design_points import operating_range


@pytest.fixture(scope="session")
def params():
    return ct.design_case()


@pytest.fixture(scope="session")
def model(params):
    return ct.CryothermalModel(params)


@pytest.fixture(scope="session")
def design(params):
    return operating_range(params)


@pytest.fixture(scope="session")
def max_point(model, design):
    d = design["max_power"]
    return ct.solve_stationary(model, d["n"], d["C_r"])


@pytest.fixture(scope="session")
def min_point(model, design):
    d = design["min_power"]
    return ct.solve_stationary(model, d["n"], d["C_r"])


@pytest.fixture(scope="session")
def sample_points(model, design, max_point, min_point):
    """The two design points and a spread of others over the map."""
    pts = [max_point, min_point]
    for n, frac in [(1800, 0.9), (2400, 0.5), (2700, 0.25), (3000, 0.7), (2100, 0.15)]:
        from cryothermal.plant import engine
        C = frac * engine.C_max(model.p.engine_map, n)
        pts.append(ct.solve_stationary(model, n, C))
    return pts


class CliResult:
    """Exit status and output of one in-process command."""

    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


@pytest.fixture
def run(capsys):
    """Run the command line in this process (the package is imported once)."""
    def go(*args):
        capsys.readouterr()
        try:
            rc = main(list(args))
        except SystemExit as exc:  # argparse errors
            rc = exc.code
        out, err = capsys.readouterr()
        return CliResult(rc, out, err)
    return go
