"""Studies built on the solvers: design points, sweeps, operating maps, reports."""
