"""The one runner (articss.parallel): the default number of workers follows the size of the
work, joblib contexts are kept, and an n_jobs that means nothing is refused."""

import os
import time

import joblib
import pytest

from articss import parallel


def _pid(x):
    return x, os.getpid()


def _slow_pid(x):
    time.sleep(0.05)
    return x, os.getpid()


def test_small_work_runs_in_this_process():
    """Work far below PARALLEL_MIN_S: no pool is started (it would cost seconds)."""
    seen = []
    out = parallel.run(_pid, range(6), progress=seen.append)
    assert [x for x, _ in out] == list(range(6))
    assert {p for _, p in out} == {os.getpid()}
    assert seen[0] == pytest.approx(1 / 6) and seen[-1] == 1.0 and seen == sorted(seen)
    assert len(seen) == 6


def test_large_work_goes_to_the_workers(monkeypatch):
    """Above the threshold the rest of the items run on one worker per core (the first two,
    the second timed, ran here)."""
    monkeypatch.setattr(parallel, "PARALLEL_MIN_S", 0.0)
    monkeypatch.setattr(parallel, "default_jobs", lambda n: 2)
    out = parallel.run(_slow_pid, range(8))
    assert [x for x, _ in out] == list(range(8))
    assert {p for _, p in out[:2]} == {os.getpid()}
    assert os.getpid() not in {p for _, p in out[2:]}


def test_explicit_jobs_backend_and_contexts_are_kept(monkeypatch):
    monkeypatch.setattr(parallel, "PARALLEL_MIN_S", 1e9)  # the default would stay here
    out = parallel.run(_pid, range(4), n_jobs=2)
    assert {p for _, p in out} - {os.getpid()}
    with joblib.parallel_config(n_jobs=2):  # a user's context: one worker per core
        out = parallel.run(_pid, range(4))
    assert {p for _, p in out} - {os.getpid()}
    out = parallel.run(_pid, range(4), backend="threading")
    assert [x for x, _ in out] == list(range(4))


@pytest.mark.parametrize("bad", [0, True, 1.5, "2"])
def test_meaningless_jobs_refused(bad):
    with pytest.raises(ValueError, match="n_jobs"):
        parallel.run(abs, [1, 2], n_jobs=bad)
    with pytest.raises(ValueError, match="n_jobs"):
        parallel.check_jobs(bad)
    parallel.check_jobs(-1)  # joblib's count: every core
