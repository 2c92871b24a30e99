"""Running safety: sliding windows, steady curving, limits from the static loads, verdicts."""

import math

import numpy as np
import pytest

import articss
from articss.contact.loads import STANDARD_GRAVITY as G
from articss.nonlinear import (
    discrete_track,
    equilibrium,
    nonlinear_model,
    random_track,
    running_safety,
    simulate,
    sliding_mean,
    sliding_rms,
)
from articss.ride.track import track_spectrum


@pytest.fixture(scope="module")
def one_car():
    lat = articss.lateral_model(articss.articulated(1))
    return lat, nonlinear_model(lat)


def test_sliding_rms_of_a_sinusoid_is_amplitude_over_root_two():
    # 100 m holds 5 periods of 20 m: the window's mean square is A^2/2 exactly; the trapezoid
    # rule on 0.05 m samples (400 per period) is exact for a whole number of periods too
    s = np.arange(0.0, 300.0 + 1e-9, 0.05)
    y = 3.0 * np.sin(2 * np.pi * s / 20.0 + 0.3)
    rms = sliding_rms(s, y, 100.0)
    full = s >= 100.0
    assert np.all(np.isnan(rms[~full]))
    assert np.abs(rms[full] - 3.0 / math.sqrt(2)).max() < 1e-9
    # a window of 1.25 periods (2.5 of y^2) is not A/sqrt2 everywhere: the check could fail
    assert np.ptp(sliding_rms(s, y, 25.0)[s >= 25]) > 0.1
    # the sliding mean of the sinusoid over whole periods is zero, of a constant the constant
    assert np.abs(sliding_mean(s, y, 20.0)[s >= 20]).max() < 1e-9
    assert np.allclose(sliding_mean(s, np.full(s.size, 2.5), 2.0)[s >= 2], 2.5, rtol=1e-12)


def test_sliding_windows_follow_distance_not_samples():
    # uneven sampling (a ramp): the window is 100 m of distance whatever the samples
    s = np.concatenate([np.linspace(0, 150, 301), np.linspace(150.5, 300, 900)])
    y = np.sin(2 * np.pi * s / 10.0)
    rms = sliding_rms(s, y, 100.0)
    assert np.abs(rms[s >= 100] - 1 / math.sqrt(2)).max() < 2e-3


def test_steady_curving_sum_y_is_the_track_shifting_force(one_car):
    """Started on the nonlinear equilibrium of a curve (constant conicity), the run stays on
    it: ΣY of every axle is articss.curve's track-shifting force, its 100 m RMS is |ΣY|, and
    the limits are Prud'homme's of the hand-counted static load."""
    lat, nl = one_car
    V, R, cant = 60.0, 10000.0, 0.0      # y_rel 4.3-4.6 mm: inside the 6 mm clearance
    eq = equilibrium(nl, V=V, curvature=1 / R, cant=cant)
    run = simulate(nl, 2.0, V=V, x0=eq.state, curvature=1 / R, cant=cant, rtol=1e-9)
    res = running_safety(run, nl)
    lin = articss.curve(lat, R, speed=V, cant_m=cant)
    # one car: two end trucks, each carrying its frame (5000 kg) and half the body (12500 kg);
    # axle load = g (17500/2 + 2000 kg)
    p = G * (17500 / 2 + 2000)
    for a, w in zip(res.axles, lin.wheelsets, strict=True):
        assert a.sigma_y_max == pytest.approx(abs(w.track_shift_force), rel=1e-6)
        assert a.sigma_y_rms_max == pytest.approx(abs(w.track_shift_force), rel=1e-6)
        assert a.axle_load == pytest.approx(p, rel=1e-12)
        assert a.sigma_y_limit == pytest.approx(1e3 * (10 + p / 3e3), rel=1e-12)
        assert a.sigma_y_rms_limit == pytest.approx(0.5 * a.sigma_y_limit, rel=1e-15)
        assert a.max_y_rel == pytest.approx(abs(w.y_rel), rel=1e-6)
        # Nadal of the constant-conicity contact's 70 deg flange at mu = 0.3
        t = math.tan(math.radians(70))
        assert a.nadal_limit == pytest.approx((t - 0.3) / (1 + 0.3 * t), rel=1e-12)
    assert res.window_full and res.stable is True and res.safe and res.model_valid
    d = res.to_dict()
    assert {"max_y_mm", "y_over_q_max", "delta_q_over_q_max", "sigma_y_max_kn",
            "sigma_y_limit_kn", "sigma_y_rms_100m_max_kn", "stable", "events"} <= set(d)
    worst = max(abs(w.track_shift_force) for w in lin.wheelsets)
    assert d["sigma_y_max_kn"] == pytest.approx(1e-3 * worst, rel=1e-6)
    assert d["sigma_y_limit_kn"] == pytest.approx(10 + p / 3e3, rel=1e-12)


def test_short_run_has_no_verdict_and_an_event_ends_stability(one_car):
    _, nl = one_car
    run = simulate(nl, 0.5, V=60.0)                         # 30 m < 100 m
    res = running_safety(run, nl)
    assert res.stable is None and res.criterion_met is None and not res.window_full
    assert any("no stability verdict" in n for n in res.notes)
    assert res.to_dict()["sigma_y_rms_100m_max_kn"] is None
    # a run ended by an event is not stable, and the event is in the JSON
    big = simulate(nl, 2.0, V=60.0, track=discrete_track(nl, "kink", 0.002, 5.0),
                   max_evaluations=200)
    res2 = running_safety(big, nl)
    assert big.status == "solver_failure" and res2.stable is False
    assert res2.to_dict()["events"][-1]["name"] == "solver_failure"


def test_discrete_inputs_have_their_shapes(one_car):
    _, nl = one_car
    lat = nl.lateral
    s = np.array([20.0, 22.5, 25.0, 27.5, 30.0])
    v = np.full(s.size, 50.0)
    kink = discrete_track(nl, "kink", 0.01, 10.0, start_m=20.0)
    w, _ = kink.at_distance(s, v)
    assert w[0, 0] == pytest.approx([0, 0.005, 0.01, 0.005, 0], abs=1e-6)
    cos = discrete_track(nl, "cosine", 0.01, 10.0, start_m=20.0)
    w, _ = cos.at_distance(s, v)
    assert w[0, 0] == pytest.approx([0, 0.005, 0.01, 0.005, 0], abs=1e-6)
    twist = discrete_track(nl, "twist", 0.02, 10.0, start_m=20.0)
    w, _ = twist.at_distance(s, v)
    assert w[1, 0] == pytest.approx(lat.crosslevel_per_height * np.array(
        [0, 0.01, 0.02, 0.01, 0]), abs=1e-8)
    assert np.all(w[0] == 0)
    with pytest.raises(ValueError, match="discrete input must be one of"):
        discrete_track(nl, "bump", 0.01, 10.0)


def test_twist_unloading_is_linear_in_the_twist_for_the_linear_contact(one_car):
    """Constant conicity and linear creep: the wheel unloading ΔQ/Q0 scales with the twist
    (an error in the load transfer's linear part, or a threshold, would break it)."""
    _, nl = one_car
    out = []
    for h in (0.002, 0.004):
        run = simulate(nl, 1.5, V=30.0, track=discrete_track(nl, "twist", h, 10.0), rtol=1e-8)
        out.append(running_safety(run, nl).axles[0].delta_q_over_q_max)
    assert out[0] > 1e-3
    assert out[1] == pytest.approx(2 * out[0], rel=1e-3)


def test_random_track_is_reproducible_and_has_the_band_variance(one_car):
    _, nl = one_car
    a = random_track(nl, "erri-low", 2000.0, seed=3)
    b = random_track(nl, "erri-low", 2000.0, seed=3)
    c = random_track(nl, "erri-low", 2000.0, seed=4)
    assert np.array_equal(a.coef, b.coef) and not np.array_equal(a.coef, c.coef)
    # the sample values (the cubic's constant terms) after the 20 m fade-in: the mean square of
    # a deterministic-amplitude profile is the band variance over the whole period; the
    # 20 m fade-in out of 2000 m takes about 1 % of it
    x = a.x0 + a.dx * np.arange(a.coef.shape[2] - 2)
    vals = a.coef[3, 0, 1:-1]
    var = track_spectrum("erri-low", "alignment").variance(3.0, 70.0)
    assert np.mean(vals[x > 20] ** 2) == pytest.approx(var, rel=0.03)
    assert a.given == (True, True, False)
    with pytest.raises(ValueError, match="seed6: no alignment"):
        random_track(nl, "seed6", 500.0)


def test_bad_inputs_are_one_line(one_car):
    _, nl = one_car
    with pytest.raises(ValueError, match="needs a NonlinearResponse"):
        running_safety(None, nl)
    run = simulate(nl, 0.1, V=60.0)
    with pytest.raises(ValueError, match="window_m must be > 0"):
        running_safety(run, nl, window_m=0.0)
    with pytest.raises(ValueError, match="window must be > 0"):
        sliding_rms([0, 1], [0, 1], -1.0)
