"""Parameter studies: tidy tables, identical results whatever the execution backend."""

import numpy as np
import pytest

from articss import studies
from articss.parameters import ParameterError

VALUES = [0.02, 0.03]


@pytest.fixture(scope="module")
def serial():
    return studies.sweep("conicity", VALUES, n_cars=2, n_jobs=1)


@pytest.mark.parametrize("backend, n_jobs", [("loky", 2), ("threading", 2), ("sequential", 2)])
def test_backends_give_identical_results(serial, backend, n_jobs):
    table = studies.sweep("conicity", VALUES, n_cars=2, n_jobs=n_jobs, backend=backend)
    for col in ("critical_speed_kmh", "frequency_hz", "damping_ratio"):
        assert np.array_equal(table[col], serial[col], equal_nan=True)
    assert list(table["largest_element"]) == list(serial["largest_element"])


def test_dask_backend_identical(serial):
    distributed = pytest.importorskip("dask.distributed")
    import joblib

    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2), \
            joblib.parallel_backend("dask"):
        table = studies.sweep("conicity", VALUES, n_cars=2, n_jobs=2, backend=None)
    assert np.array_equal(table["critical_speed_kmh"], serial["critical_speed_kmh"])


def test_sweep_table_and_progress(serial):
    seen = []
    table = studies.sweep("conicity", VALUES, n_cars=2, n_jobs=1, progress=seen.append)
    assert seen == [0.5, 1.0]
    rec = table.records()
    assert [r["value"] for r in rec] == VALUES and rec[0]["conicity"] == VALUES[0]
    csv = table.to_csv()
    assert csv.splitlines()[0].startswith("conicity,critical_speed_kmh")
    assert len(csv.splitlines()) == 3
    # a single point is a pure function of its inputs
    one = studies.critical_point({"conicity": VALUES[1]}, n_cars=2)
    assert one["critical_speed_kmh"] == pytest.approx(serial["critical_speed_kmh"][1], abs=1e-9)


def test_grid_shape_and_linked_keys():
    table = studies.grid({"conicity": [0.02, 0.04], "c_jtm": [1e5, 3e5]}, n_cars=2, n_jobs=1)
    assert len(table) == 4 and table.grid().shape == (2, 2)
    assert list(table["c_jtm"]) == [1e5, 3e5, 1e5, 3e5]  # last axis fastest
    linked = studies.sweep("c_jtm", [1e5], linked=("c_jtf",), n_cars=2, n_jobs=1)
    assert linked["c_jtf"][0] == 1e5


def test_stable_points_are_nan_and_none():
    table = studies.sweep("conicity", [0.025], n_cars=2, vmax_kmh=100, n_jobs=1)
    assert np.isnan(table["critical_speed_kmh"][0])
    assert table.records()[0]["critical_speed_kmh"] is None


@pytest.mark.parametrize("call", [
    lambda: studies.sweep("conicty", [0.1]),
    lambda: studies.sweep("m_c", [-1.0]),
    lambda: studies.grid({"k_py": [1e6], "bogus": [1.0]}),
], ids=["typo", "negative-mass", "grid-typo"])
def test_bad_keys_fail_before_any_work(call):
    with pytest.raises(ParameterError):
        call()


def test_empty_inputs():
    with pytest.raises(ValueError):
        studies.sweep("conicity", [])
    with pytest.raises(ValueError):
        studies.grid({})
