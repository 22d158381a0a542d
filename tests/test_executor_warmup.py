"""The process pool's start: the parent builds the models and solves one point before forking."""

import multiprocessing as mp

import pytest

from cryothermal.solvers import stationary
from cryothermal.studies import executor as ex


@pytest.mark.skipif("fork" not in mp.get_all_start_methods(), reason="needs the fork start method")
def test_prepare_warms_the_parent_once(params, monkeypatch):
    other = params.replace(setpoints={"p_c": params.setpoints.p_c * 1.01})
    tasks = [ex.PointTask(i, p, ex.params_key(p), 2000.0, 25.0, params.case.f)
             for i, p in enumerate([params, other, params])]
    solved = []
    orig = ex.solve_task

    def counted(task):
        solved.append(task.index)
        return orig(task)

    monkeypatch.setattr(ex, "solve_task", counted)
    pool = ex.ProcessExecutor(2, "fork")
    try:
        pool.prepare(tasks)
        assert pool._pool is None  # nothing forked yet
    finally:
        pool.close()
    assert solved == [0]  # one point, whatever the number of parameter sets
    built = {key for key, _path in ex._MODELS}  # every model built, in the parent
    assert {t.params_key for t in tasks} <= built
    assert ex.model_for(params, tasks[0].params_key) in stationary._JACOBIANS


def test_serial_executor_needs_no_warm_up(params, monkeypatch):
    called = []
    monkeypatch.setattr(ex, "warm_up", lambda tasks: called.append(tasks))
    ex.SerialExecutor().prepare([ex.PointTask(0, params, ex.params_key(params), 2000.0, 25.0, 1.3)])
    assert called == []
