"""Newton tracking of a critical speed (articss.stability.newton) against today's searches."""

import numpy as np
import pytest

import articss
from articss.stability.long_train import long_train_limit
from articss.stability.newton import track_critical_speed
from articss.stability.search import track_long_consist, verify_crossing


def _random_params(seed):
    rng = np.random.default_rng(seed)
    return articss.load_parameters(
        conicity=float(rng.uniform(0.02, 0.05)), c_jtm=float(2.4e5 * rng.uniform(0.5, 2)),
        c_jtf=float(2.4e5 * rng.uniform(0.5, 2)), k_py=float(3.92e6 * rng.uniform(0.6, 1.5)))


def _consist(kind, n, params):
    if kind == "mixed":
        return articss.mixed(["conventional", n, "conventional"], params=params)
    return articss.articulated(n, model=kind, params=params)


@pytest.fixture(scope="module")
def limit():
    return long_train_limit(check=False)


CASES = [(seed, kind, n) for seed, ns in ((11, (5, 12, 20)), (12, (20, 5, 12)),
                                          (13, (12, 20, 5)))
         for kind, n in zip(("II", "I", "mixed"), ns, strict=True)]


@pytest.mark.parametrize("seed, kind, n", CASES)
def test_newton_agrees_with_the_dense_search(seed, kind, n):
    params = _random_params(seed)
    model = articss.lateral_model(_consist(kind, n, params))
    ref = articss.critical_speed(model, method="dense")
    assert ref.speed_kmh is not None and not ref.unstable_at_vmin
    # Seeds: the critical point of the consist one car shorter (continuation in length), and
    # one 2 km/h below the crossing at its frequency. (Seeds above it, or 1 % off in
    # frequency, can converge to another member of the hunting band at 20 cars: measured
    # 3 of 45 such cases; the tracker promises a crossing near the seed, not the first.)
    shorter = articss.critical_speed(articss.lateral_model(_consist(kind, n - 1, params)),
                                     method="dense")
    for sv, sf in ((shorter.speed_kmh, shorter.frequency_hz),
                   (ref.speed_kmh - 2.0, ref.frequency_hz)):
        r = track_critical_speed(model, sv, sf)
        assert r.converged, r.message
        assert abs(r.speed_kmh - ref.speed_kmh) < 0.01
        assert abs(r.frequency_hz - ref.frequency_hz) < 1e-4
        assert r.largest_element == ref.largest_element
        assert r.crossing_slope > 0  # a mode becoming unstable
        assert r.iterations <= 6
        assert r.residual < 1e-8


@pytest.mark.parametrize("n", [10, 20])
def test_from_the_long_train_limit_baseline(limit, n):
    model = articss.lateral_model(articss.articulated(n))
    ref = articss.critical_speed(model, method="dense")
    r = track_critical_speed(model, limit.speed_kmh, limit.frequency_hz)
    assert r.converged and abs(r.speed_kmh - ref.speed_kmh) < 0.01
    assert r.largest_element == ref.largest_element == f"truck{n}.y"


def test_a_crossing_is_not_the_first_one_and_verification_says_so(limit):
    # 5 cars: a front-end mode (joint1.y, 324.2 km/h) is first; the limit leads to the bulk
    # crossing above it.
    model = articss.lateral_model(articss.articulated(5))
    r = track_critical_speed(model, limit.speed_kmh, limit.frequency_hz)
    assert r.converged and r.speed_kmh > 360 and r.verified is None and r.confirmed is None
    assert verify_crossing(model, r.speed_kmh, "window").startswith("refuted")
    full = verify_crossing(model, r.speed_kmh, "full")
    assert full.startswith("refuted") and "324.21" in full
    # From the 10-car critical point a 20-car train converges to a later crossing.
    r10 = articss.critical_speed(articss.lateral_model(articss.articulated(10)))
    m20 = articss.lateral_model(articss.articulated(20))
    later = track_critical_speed(m20, r10.speed_kmh, r10.frequency_hz)
    assert later.converged and later.speed_kmh == pytest.approx(318.56, abs=0.01)
    assert verify_crossing(m20, later.speed_kmh, True).startswith("refuted")


def test_verification_confirms_a_first_crossing(limit):
    model = articss.lateral_model(articss.articulated(10))
    r = track_critical_speed(model, limit.speed_kmh, limit.frequency_hz)
    assert verify_crossing(model, r.speed_kmh, "window").startswith("confirmed")


@pytest.mark.parametrize("seed", [(5.0, 50.0), (1000.0, 0.01), (20.0, 0.1), (311.0, 40.0)])
def test_nonsense_seed_is_reported_not_converged(seed):
    model = articss.lateral_model(articss.articulated(10))
    r = track_critical_speed(model, *seed, max_iter=10)
    assert not r.converged
    assert r.speed_kmh is None and r.frequency_hz is None and r.mode_shape is None
    assert r.message and len(r.history) >= 2
    assert r.confirmed is None


def test_scaling_does_not_change_the_answer(limit):
    model = articss.lateral_model(articss.articulated(100))
    runs = [track_critical_speed(model, limit.speed_kmh, limit.frequency_hz, beta_per_m=b)
            for b in (None, 0.0, limit.spatial_rate_per_m, 0.03)]
    speeds = [r.speed_kmh for r in runs]
    assert all(r.converged for r in runs)
    assert max(speeds) - min(speeds) < 1e-5
    assert runs[0].beta_per_m > 0.01  # the automatic scaling found the skin rate
    shape = runs[0].mode_shape
    assert abs(shape).max() == pytest.approx(1.0) and shape[model.dof_index("truck100.y")] == 1


def test_bad_arguments():
    model = articss.lateral_model(articss.articulated(5))
    with pytest.raises(ValueError):
        track_critical_speed(model, -1.0, 1.5)
    with pytest.raises(ValueError):
        verify_crossing(model, 300.0, "maybe")
    with pytest.raises(ValueError, match="verify must be"):
        articss.critical_speed(model, method="track", verify="maybe")


@pytest.mark.parametrize("kind, first", [("I", "short"), ("mixed", "short"), ("II", "bulk")])
def test_end_mode_and_bulk_seeds_give_the_critical_speed(kind, first):
    # The limit is a bulk quantity; Model I and mixed consists go unstable first at an end.
    # Recipe of docs/long-trains.md: the smaller of the crossings tracked from the limit and
    # from a short consist's critical point (end modes converge exponentially with length).
    model = articss.lateral_model(_consist(kind, 20, None))
    out = track_long_consist(model, short_cars=10)
    got = dict(out.candidates)
    assert set(got) == {"bulk", "short"} and all(r.converged for r in got.values())
    assert out.best is got[first]
    if first == "short":  # an end mode, far below the bulk and independent of length
        assert got["short"].speed_kmh < got["bulk"].speed_kmh - 30
        assert abs(got["short"].speed_kmh - out.short_speed_kmh) < 1e-3
    ref = articss.critical_speed(model, method="dense", first_crossing_only=True)
    assert abs(out.speed_kmh - ref.speed_kmh) < 0.01
    assert out.best.largest_element == ref.largest_element


def test_blocks_of_a_mixed_consist():
    from articss.consist import blocks_of

    for blocks in (["conventional", 8, "conventional", 5], [4, 4], [3]):
        assert blocks_of(articss.mixed(blocks)) == blocks


# ---------------------------------------------------------------- critical_speed(method="track")
def test_critical_speed_track_matches_dense_and_says_what_it_verified():
    m = articss.lateral_model(articss.articulated(12))
    dense = articss.critical_speed(m, method="dense")
    tr = articss.critical_speed(m, method="track")
    assert tr.method == "track" and tr.speed_kmh == pytest.approx(dense.speed_kmh, abs=0.01)
    assert tr.frequency_hz == pytest.approx(dense.frequency_hz, rel=1e-4)
    assert tr.largest_element == dense.largest_element
    assert tr.verified.startswith("not verified") and tr.to_dict()["verified"] == tr.verified
    assert tr.unstable_ranges_kmh == ((tr.speed_kmh, None),)
    checked = articss.critical_speed(m, method="track", verify="window")
    assert checked.verified.startswith("confirmed")


def test_auto_chooses_track_for_long_lateral_models_only(monkeypatch):
    from articss.models import feedback as closedloop
    from articss.stability import search as stability

    monkeypatch.setattr(stability, "AUTO_DENSE_MAX_STATES", 100)  # 10 cars stand in
    m = articss.lateral_model(articss.articulated(10))
    assert articss.critical_speed(m).method == "track"
    cl = closedloop.closed_loop(m, np.zeros((len(m.input_names), 2 * m.n_dof)))
    assert articss.critical_speed(cl, vmin_kmh=250, vmax_kmh=400).method == "sparse"
    with pytest.raises(ValueError, match="method='track' needs a lateral model"):
        articss.critical_speed(cl, method="track")
    with pytest.raises(ValueError, match="verify applies to method='track'"):
        articss.critical_speed(m, method="dense", verify=True)


def test_track_falls_back_explicitly(monkeypatch):
    from articss.stability import newton as tracking
    from articss.stability import search as stability

    def fail(model, v, f, **kw):
        return tracking.TrackingResult(None, None, 0, False, "forced failure")

    m = articss.lateral_model(articss.articulated(5))
    # a crossing outside the searched range is not returned as if it were inside
    r2 = articss.critical_speed(m, method="track", vmin_kmh=20, vmax_kmh=200)
    assert r2.stable and r2.method == "dense"
    assert any("outside the searched range" in n for n in r2.notes)
    monkeypatch.setattr(stability, "track_critical_speed", fail)
    r = articss.critical_speed(m, method="track")
    assert r.method == "dense" and r.speed_kmh is not None
    assert any("fell back to method='dense'" in n and "forced failure" in n for n in r.notes)
