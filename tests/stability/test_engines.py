"""Fast critical-speed paths (dense adaptive, sparse shift-invert) against the reference scan.

No timing assertions: the benchmarks in ``benchmarks/`` measure speed; these tests hold the
answers of every fast path to the reference ``method="scan"`` on small consists.
"""

import numpy as np
import pytest

import articss
from articss.stability.search import AUTO_DENSE_MAX_STATES, METHODS, critical_speed

TOL = 0.05  # km/h: both methods refine to 0.01 km/h


def _model(n, model="II", **over):
    params = articss.load_parameters(**over) if over else None
    return articss.lateral_model(articss.articulated(n, model, params))


def _same(fast, ref):
    assert fast.stable == ref.stable
    assert fast.unstable_at_vmin == ref.unstable_at_vmin
    assert len(fast.unstable_ranges_kmh) == len(ref.unstable_ranges_kmh)
    for (a0, a1), (b0, b1) in zip(fast.unstable_ranges_kmh, ref.unstable_ranges_kmh, strict=True):
        assert a0 == pytest.approx(b0, abs=TOL)
        assert (a1 is None) == (b1 is None)
        if a1 is not None:
            assert a1 == pytest.approx(b1, abs=TOL)
    if not ref.stable:
        assert fast.frequency_hz == pytest.approx(ref.frequency_hz, rel=1e-3)
        assert fast.largest_element == ref.largest_element
        assert abs(fast.damping_ratio) < 1e-4


@pytest.mark.parametrize("n", [1, 2, 5, 10, 20], ids=lambda n: f"{n}cars")
def test_dense_matches_scan(n):
    m = _model(n)
    _same(critical_speed(m, method="dense"), critical_speed(m, method="scan"))


@pytest.mark.parametrize("n", [1, 2, 5], ids=lambda n: f"{n}cars")
def test_sparse_matches_dense(n):
    m = _model(n)
    _same(critical_speed(m, method="sparse"), critical_speed(m, method="dense"))


def test_sparse_matches_dense_with_scaling():
    """30 cars: long enough for the sparse search to scale the hunting band (skin effect,
    ``articss.stability.scaling``), short enough for the dense answer to be exact (condition
    ~1e4)."""
    m = _model(30)
    sparse = critical_speed(m, method="sparse", first_crossing_only=True)
    _same(sparse, critical_speed(m, method="dense", first_crossing_only=True))
    assert sparse.largest_element == "truck30.y"


def test_baseline_answer_kept():
    r = critical_speed(_model(10))
    assert r.method == "dense"
    assert r.speed_kmh == pytest.approx(320.895, abs=0.01)
    assert r.frequency_hz == pytest.approx(1.5575, abs=5e-4)
    assert r.to_dict()["method"] == "dense"


def test_stable_throughout():
    m = _model(3)
    for meth in ("dense", "sparse", "scan"):
        r = critical_speed(m, vmin_kmh=20, vmax_kmh=150, method=meth)
        assert r.stable and r.unstable_ranges_kmh == () and "stable throughout" in r.message


def test_unstable_at_vmin():
    m = _model(3)
    r = critical_speed(m, vmin_kmh=400, vmax_kmh=500, method="dense")
    assert r.unstable_at_vmin and r.speed_kmh == 400


@pytest.mark.parametrize("over", [{"conicity": 0.015}, {"conicity": 0.055},
                                  {"c_jtf": 0.0, "c_jtm": 0.0}],
                         ids=["low-conicity", "high-conicity", "no-yaw-dampers"])
def test_parameter_variants(over):
    m = _model(5, **over)
    _same(critical_speed(m, method="dense"), critical_speed(m, method="scan"))


def test_model_I():
    m = _model(4, "I")
    _same(critical_speed(m, method="dense"), critical_speed(m, method="scan"))


def test_mixed_consist():
    m = articss.lateral_model(articss.mixed(["conventional", 3, "conventional"]))
    _same(critical_speed(m, method="dense"), critical_speed(m, method="scan"))


def _Window(v1_kmh, v2_kmh):
    """Two-DOF model whose first DOF has damping ``c(V) = (V - V1)(V - V2)/V`` (N s/m, V in
    m/s): unstable only between V1 and V2, a narrow window with re-stabilisation. A user's
    own matrices, through the model protocol (:class:`articss.SecondOrderModel`)."""
    from articss.checks import KMH

    v1, v2 = v1_kmh * KMH, v2_kmh * KMH
    return articss.SecondOrderModel(("a.y", "b.y"), np.eye(2), np.diag([1.0, 4.0]),
                                    np.diag([-(v1 + v2), 0.3]), np.diag([v1 * v2, 0.0]),
                                    np.diag([1.0, 0.0]))


@pytest.mark.parametrize("method", ["dense", "sparse", "scan"])
def test_narrow_window_with_restabilisation(method):
    kw = {"window_hz": (0.0, 1.0)} if method == "sparse" else {}
    # 4 km/h wide, narrower than the scan step: found by the guard, then both ends refined.
    r = critical_speed(_Window(101.0, 105.0), method=method, **kw)
    assert r.speed_kmh == pytest.approx(101.0, abs=0.02)
    ((lo, hi),) = r.unstable_ranges_kmh
    assert hi == pytest.approx(105.0, abs=0.02)
    assert r.frequency_hz == pytest.approx(1 / (2 * np.pi), rel=1e-3)


def test_hidden_hump_is_caught():
    """A stable-stable interval hiding a short instability is subdivided, not skipped."""
    from articss.stability.engines import Sample as _Sample
    from articss.stability.search import _suspicious

    a = _Sample(100.0, -0.01, np.array([-0.01 + 1j]), np.array([0.002]))
    b = _Sample(160.0, -0.01, np.array([-0.01 + 1j]), np.array([-0.002]))
    assert _suspicious(a, b, 1e-7, 0.01)
    flat = _Sample(160.0, -0.5, np.array([-0.5 + 1j]), np.array([0.0]))
    assert not _suspicious(flat, _Sample(220.0, -0.5, flat.lam, flat.d), 1e-7, 0.01)


def test_methods_resolve_in_one_place():
    m = _model(1)
    assert critical_speed(m, vmin_kmh=200, vmax_kmh=400).method == (
        "dense" if 2 * m.n_dof <= AUTO_DENSE_MAX_STATES else "sparse")
    with pytest.raises(ValueError, match="method"):
        critical_speed(m, method="fast")
    with pytest.raises(ValueError, match="window_hz"):
        critical_speed(m, method="dense", window_hz=(0.1, 3.0))
    assert set(METHODS) == {"auto", "dense", "sparse", "scan", "track"}


def test_sparse_accessor_matches_dense():
    m = _model(2)
    sp = m.sparse_matrices()
    for key, dense in (("M", m.M), ("K0", m.K), ("C0", m.C0), ("C1", m.C1), ("C2", m.C2)):
        np.testing.assert_array_equal(sp[key].toarray(), dense)


@pytest.mark.parametrize("case", ["10cars", "low-conicity", "window"])
def test_first_crossing_only_matches_full_search(case):
    """Studies stop at the first crossing: the critical speed and mode are the full search's."""
    if case == "window":
        m, kw = _Window(101.0, 105.0), {}
    else:
        m, kw = _model(10 if case == "10cars" else 5,
                       **({"conicity": 0.015} if case == "low-conicity" else {})), {}
    full = critical_speed(m, method="dense", **kw)
    first = critical_speed(m, method="dense", first_crossing_only=True, **kw)
    assert first.evaluations <= full.evaluations
    assert first.speed_kmh == full.speed_kmh
    assert first.frequency_hz == full.frequency_hz
    assert first.largest_element == full.largest_element
    if not full.stable:
        assert first.unstable_ranges_kmh[0][0] == full.unstable_ranges_kmh[0][0]
    with pytest.raises(ValueError, match="first_crossing_only"):
        critical_speed(m, method="scan", first_crossing_only=True)


def test_study_point_matches_full_search():
    from articss.studies.sweeps import critical_point

    over = {"conicity": 0.04, "c_jtm": 1.5 * articss.load_parameters()["c_jtm"]}
    r = critical_speed(_model(10, **over), method="dense")
    pt = critical_point(over, method="dense")
    assert pt["critical_speed_kmh"] == r.speed_kmh
    assert pt["frequency_hz"] == r.frequency_hz
    ref = critical_point(over, method="scan")
    assert pt["critical_speed_kmh"] == pytest.approx(ref["critical_speed_kmh"], abs=TOL)


def test_first_crossing_only_sparse():
    m = _model(2)
    full = critical_speed(m, method="sparse")
    first = critical_speed(m, method="sparse", first_crossing_only=True)
    assert first.method == "sparse"
    assert (first.speed_kmh, first.frequency_hz) == (full.speed_kmh, full.frequency_hz)


@pytest.mark.parametrize("over", [{}, {"conicity": 0.015}, {"conicity": 0.055},
                                  {"c_jtf": 0.0, "c_jtm": 0.0}],
                         ids=["baseline", "low-conicity", "high-conicity", "no-yaw-dampers"])
def test_long_step_gives_the_same_answer(over):
    m = _model(5, **over)
    long = critical_speed(m, method="dense", step_kmh=240)
    _same(long, critical_speed(m, method="dense"))
    assert long.evaluations < critical_speed(m, method="dense").evaluations


def test_long_step_grows_the_watch_window(monkeypatch):
    """The watch assumption's slope bound (1.5 1/s per 60 km/h) is kept for longer steps."""
    from articss.stability import engines

    seen = []
    orig = engines.DenseSpectrum.__call__

    def spy(self, vk, thr):
        seen.append(self.watch)
        return orig(self, vk, thr)

    monkeypatch.setattr(engines.DenseSpectrum, "__call__", spy)
    m = _model(2)
    critical_speed(m, method="dense", step_kmh=240, first_crossing_only=True)
    n_long = len(seen)
    critical_speed(m, method="dense", step_kmh=30, first_crossing_only=True)
    assert set(seen[:n_long]) == {6.0} and set(seen[n_long:]) == {1.5}


def test_long_step_still_finds_the_narrow_window():
    r = critical_speed(_Window(101.0, 105.0), method="dense", step_kmh=240)
    ((lo, hi),) = r.unstable_ranges_kmh
    assert lo == pytest.approx(101.0, abs=0.02) and hi == pytest.approx(105.0, abs=0.02)


def test_long_step_misses_a_car_body_window_that_the_default_finds():
    # The limit of the long step's guard (it assumes each branch concave or convex over
    # 240 km/h): low secondary lateral damping (5 cars, conicity 0.0233, c_sy 0.05 of the
    # baseline) has a car-body instability from 114.74 km/h that re-stabilises below the
    # hunting crossing (339.86). The default (60 km/h) finds it, as do 10 km/h steps and the
    # original fixed-grid scan; 240 km/h steps do not (12 of 100 points of that map,
    # docs/performance.md). Pinned so that the documented limit stays true.
    from articss.parameters import load_parameters

    m = _model(5, conicity=0.015 + 3 * 0.025 / 9, c_sy=0.05 * load_parameters()["c_sy"])
    default = critical_speed(m, method="dense", first_crossing_only=True)
    fine = critical_speed(m, method="dense", step_kmh=10, first_crossing_only=True)
    long = critical_speed(m, method="dense", step_kmh=240, first_crossing_only=True)
    assert default.speed_kmh == pytest.approx(114.74, abs=0.01)
    assert fine.speed_kmh == pytest.approx(default.speed_kmh, abs=0.01)
    assert long.speed_kmh > 330.0
    # what the long step assumes travels with its result, and into a study's table
    assert any(n.startswith("largest scan step 240 km/h") for n in long.notes)
    assert not any("largest scan step" in n for n in default.notes)
    from articss.studies import sweeps as studies

    table = studies.grid({"conicity": [0.02]}, n_cars=2, n_jobs=1, step_kmh=240)
    assert "largest scan step 240 km/h" in table["notes"][0]
    assert "largest scan step" not in studies.grid({"conicity": [0.02]}, n_cars=2,
                                                   n_jobs=1)["notes"][0]


@pytest.mark.parametrize("consist", [lambda: articss.articulated(30, "I"),
                                     lambda: articss.mixed(["conventional", 30, "conventional"])],
                         ids=["model-I-30", "mixed-30"])
def test_sparse_matches_dense_long_variants(consist):
    """The scaled sparse path on consists whose critical mode is not the rear hunting mode."""
    m = articss.lateral_model(consist())
    _same(critical_speed(m, method="sparse", first_crossing_only=True),
          critical_speed(m, method="dense", first_crossing_only=True))
