"""Parameter studies: tidy tables, identical results whatever the execution backend."""

import numpy as np
import pytest

from articss.parameters import ParameterError
from articss.studies import sweeps as studies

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


def test_parallel_chunks_match_serial():
    """Parallel tasks carry several points each (one BLAS limit per task): same table."""
    axes = {"conicity": [0.02, 0.03, 0.04, 0.05], "c_jtm": [1e5, 2e5, 3e5, 4e5]}
    seen = []
    par = studies.grid(axes, n_cars=2, n_jobs=2, progress=seen.append)
    ser = studies.grid(axes, n_cars=2, n_jobs=1)
    for col in ("critical_speed_kmh", "frequency_hz", "damping_ratio"):
        assert np.array_equal(par[col], ser[col], equal_nan=True)
    assert list(par["largest_element"]) == list(ser["largest_element"])
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) < 16  # per task


def _map_model(conicity, yaw):
    import articss

    p = articss.load_parameters()
    c = yaw * p["c_jtm"]
    return articss.lateral_model(articss.articulated(
        10, "II", p.replace(conicity=conicity, c_jtm=c, c_jtf=c)))


# Goal-4 map points: two corners (a flat mode at -0.094 1/s is the rightmost eigenvalue
# below the crossing at the first) and the inside.
MAP_POINTS = [(0.06, 0.25), (0.02, 2.0), (0.04, 1.0)]


@pytest.mark.parametrize("conicity, yaw", MAP_POINTS)
def test_map_point_placement_changes_cost_only(monkeypatch, conicity, yaw):
    """The first unstable sample is placed just past the predicted crossing: fewer solves,
    the same answer as the search without that placement (and as the reference scan)."""
    from articss.stability import engines
    from articss.stability import search as stability

    m = _map_model(conicity, yaw)
    fast = stability.critical_speed(m, first_crossing_only=True)
    monkeypatch.delattr(engines.DenseSpectrum, "crossing")
    plain = stability.critical_speed(m, first_crossing_only=True)
    assert fast.evaluations < plain.evaluations
    assert fast.speed_kmh == pytest.approx(plain.speed_kmh, abs=1e-6)
    assert fast.frequency_hz == pytest.approx(plain.frequency_hz, abs=1e-4)
    assert fast.largest_element == plain.largest_element
    assert abs(fast.damping_ratio) < 1e-5
    ref = stability.critical_speed(m, method="scan", tol_kmh=1e-4)
    assert fast.speed_kmh == pytest.approx(ref.speed_kmh, abs=0.01)


def test_newton_uses_the_unstable_end_when_the_stable_end_is_flat(monkeypatch):
    """Below the crossing at a map corner the rightmost eigenvalue is a flat mode: Newton
    from the unstable end's crossing eigenvalue replaces three bisections."""
    from articss.stability import engines
    from articss.stability import search as stability

    monkeypatch.delattr(engines.DenseSpectrum, "crossing")
    r = stability.critical_speed(_map_model(0.06, 0.25), first_crossing_only=True)
    assert r.evaluations <= 7  # was 9 with bisection
    assert r.speed_kmh == pytest.approx(244.3361, abs=1e-3)


def test_limit_blas_off_is_identical():
    import articss
    from articss.stability.search import critical_speed

    m = articss.lateral_model(articss.articulated(2))
    a, b = critical_speed(m), critical_speed(m, limit_blas=False)
    # Same search; multi-threaded BLAS may round differently (not bit-identical).
    assert a.evaluations == b.evaluations
    assert a.speed_kmh == pytest.approx(b.speed_kmh, abs=1e-6)
    assert a.frequency_hz == pytest.approx(b.frequency_hz, rel=1e-9)


def test_step_kmh_is_passed_through():
    """A map with the explicit longer step gives the default map (benchmarked at 50 x 50)."""
    axes = {"conicity": [0.02, 0.05], "c_jtm": [0.5 * 2.45e5, 1.5 * 2.45e5]}
    base = studies.grid(axes, linked={"c_jtf": "c_jtm"}, n_jobs=1)
    long = studies.grid(axes, linked={"c_jtf": "c_jtm"}, n_jobs=1, step_kmh=240.0)
    np.testing.assert_allclose(long.grid(), base.grid(), atol=0.01)
    one = studies.sweep("conicity", [0.03], step_kmh=240.0, n_jobs=1)
    assert one.records()[0]["critical_speed_kmh"] == pytest.approx(
        studies.critical_point({"conicity": 0.03})["critical_speed_kmh"], abs=0.01)
