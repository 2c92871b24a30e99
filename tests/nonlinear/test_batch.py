"""Many runs through parallel.run: the batch equals the serial runs, whatever the backend."""

import pickle

import joblib
import pytest

from articss.checks import KMH
from articss.nonlinear import RunSpec, batch_grid, run_batch, run_one


@pytest.fixture(scope="module")
def specs():
    # 2 parameter sets x 2 seeds x 2 speeds, one car, constant conicity, 0.4 s each
    return batch_grid([200 * KMH, 250 * KMH], seeds=[1, 2],
                      parameter_sets=[{}, {"k_sy": 3.0e5}], duration=0.4, track="erri-low")


def test_grid_order_and_specs(specs):
    assert len(specs) == 8
    assert [s.speed for s in specs[:2]] == [200 * KMH, 250 * KMH]
    assert [s.seed for s in specs[:4]] == [1, 1, 2, 2]
    assert specs[0].overrides == () and specs[4].overrides == (("k_sy", 3.0e5),)
    # picklable for process backends (loky, dask): a spec is numbers and strings
    assert pickle.loads(pickle.dumps(specs)) == specs
    with pytest.raises(ValueError, match="must be > 0"):
        RunSpec(speed=-1.0, duration=1.0)
    with pytest.raises(ValueError, match="takes RunSpec items"):
        run_batch([1.0])


def test_batch_equals_serial_on_threads_and_in_a_joblib_context(specs):
    serial = [run_one(s).to_dict() for s in specs]
    threaded = [r.to_dict() for r in run_batch(specs, n_jobs=2, backend="threading")]
    assert threaded == serial
    with joblib.parallel_config(backend="threading"):
        ctx = [r.to_dict() for r in run_batch(specs, n_jobs=2)]
    assert ctx == serial
    # the items differ where they should: the seed changes the track, the override the run
    assert serial[0]["sigma_y_max_kn"] != serial[2]["sigma_y_max_kn"]
    assert serial[0]["sigma_y_max_kn"] != serial[4]["sigma_y_max_kn"]
    assert serial[4]["set_k_sy"] == 3.0e5 and serial[0]["speed_kmh"] == pytest.approx(200.0)
    assert {"max_y_mm", "y_over_q_max", "stable", "events", "evaluations"} <= set(serial[0])


@pytest.mark.slow
def test_batch_on_processes_and_on_dask_equals_serial(specs):
    """The same call on two loky processes and on a (local, in-process) dask cluster."""
    few = specs[:2]
    serial = [run_one(s).to_dict() for s in few]
    assert [r.to_dict() for r in run_batch(few, n_jobs=2, backend="loky")] == serial
    distributed = pytest.importorskip("dask.distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2), \
            joblib.parallel_config(backend="dask"):
        assert [r.to_dict() for r in run_batch(few, n_jobs=2)] == serial
