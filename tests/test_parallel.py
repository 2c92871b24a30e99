"""The one runner (articss.parallel): the default number of workers follows the size of the
work, joblib contexts are kept, and an n_jobs that means nothing is refused; BLAS thread limits
(issue 25, item 3): one re-entrant mechanism around every heavy call."""

from __future__ import annotations

import os
import time

import control
import joblib
import numpy as np
import pytest
from threadpoolctl import threadpool_info

import articss
from articss import parallel
from articss.models import frequency
from articss.ride import norms
from articss.ride.response import h2_rms
from articss.ride.track import track_spectrum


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


def _blas_threads() -> int:
    return max(i["num_threads"] for i in threadpool_info() if i.get("user_api") == "blas")


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(2))


def test_limit_is_reentrant_and_restores():
    before = _blas_threads()
    with parallel.blas_limits():
        assert _blas_threads() == 1
        with parallel.blas_limits():
            assert _blas_threads() == 1
        assert _blas_threads() == 1  # the inner exit does not lift the outer limit
    assert _blas_threads() == before

    @parallel.limited_blas
    def f(x):
        """Doc."""
        return _blas_threads(), x

    assert f(3) == (1, 3) and f.__doc__ == "Doc."
    assert _blas_threads() == before


def _recording(monkeypatch, module, name):
    seen = []
    real = getattr(module, name)

    def spy(*a, **k):
        seen.append(_blas_threads())
        return real(*a, **k)

    monkeypatch.setattr(module, name, spy)
    return seen


def test_lqr_design_runs_single_threaded(lat, monkeypatch):
    seen = _recording(monkeypatch, control, "lqr")
    articss.design.lqr_yaw_control(lat, 250 / 3.6, vmin_kmh=200.0, vmax_kmh=400.0)
    assert seen == [1]


def test_h2_and_frequency_responses_run_single_threaded(monkeypatch):
    vert = articss.vertical_model(articss.articulated(2))
    seen = _recording(monkeypatch, norms.sla, "solve_continuous_lyapunov")
    h2_rms(vert, 200 / 3.6, track_spectrum("erri-low", "vertical"), ["car1.z_acc"])
    assert seen == [1]
    seen = _recording(monkeypatch, frequency, "batched_solve")
    vert.frequency_response(60.0, frequencies_hz=[1.0, 2.0], method="direct")
    assert seen == [1]
    seen = _recording(monkeypatch, np.linalg, "solve")
    vert.descriptor(60.0).to_statespace()  # cheap: no solve
    articss.models.frequency.state_space_response(np.eye(2) * -1, np.ones((2, 1)),
                                                  np.ones((1, 2)), np.zeros((1, 1)), [1.0])
    assert seen and set(seen) == {1}
