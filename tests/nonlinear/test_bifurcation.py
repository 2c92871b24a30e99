"""Nonlinear critical speed: the linearisation's critical speed, ramp-down against the stable
limit-cycle branch, amplitude and frequency measurement, one-line errors."""

import math

import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.nonlinear import (
    SpeedRamp,
    bifurcation,
    linear_critical_speed,
    nonlinear_model,
    ramp_down,
)
from articss.nonlinear.bifurcation import amplitude_frequency


def test_linear_critical_speed_without_table_is_the_linear_models():
    """The constant-conicity consist's linearisation is the linear model: the scan and
    bisection on its eigenvalues find articss.critical_speed's speed (an independent search
    on the assembled matrices) to the bisection's 1e-3 m/s."""
    lat = articss.lateral_model(articss.articulated(1))
    ref = articss.critical_speed(lat)
    res = linear_critical_speed(nonlinear_model(lat), vmin=40.0, vmax=120.0, n=9)
    assert res.found
    assert res.speed == pytest.approx(ref.speed_kmh * KMH, abs=2e-3)
    assert res.frequency == pytest.approx(ref.frequency_hz, rel=1e-3)
    none = linear_critical_speed(nonlinear_model(lat), vmin=10.0, vmax=60.0, n=5)
    assert not none.found and math.isnan(none.speed) and none.to_dict()["speed_kmh"] is None


def test_amplitude_and_frequency_of_a_sinusoid():
    t = np.linspace(0.0, 3.0, 3001)
    amp, f = amplitude_frequency(t, 2e-3 * np.sin(2 * np.pi * 4.3 * t + 0.2))
    assert amp == pytest.approx(2e-3, rel=1e-4) and f == pytest.approx(4.3, rel=1e-4)
    assert math.isnan(amplitude_frequency(t, t)[1])


def test_speed_ramp():
    r = SpeedRamp(40.0, 20.0, 0.5, 2.0)
    assert r.duration == pytest.approx(42.0)
    assert r(np.array([0.0, 2.0, 12.0, 100.0])) == pytest.approx([40.0, 40.0, 35.0, 20.0])


@pytest.mark.slow
def test_ramp_down_speed_is_the_lowest_branch_speed():
    """One car on S1002/60E1/40 (Kalker's linear law on the table): the linearisation turns
    unstable at 116.4 km/h, yet limit cycles live down to 90 km/h (0.39 mm, 4.5 Hz) and decay
    at 80 km/h: subcritical. The ramp-down from 100 km/h at 0.5 m/s² loses its cycle between
    the two grid speeds, so within one grid step of the lowest branch speed, and below the
    linear critical speed."""
    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="linear")
    res = bifurcation(nl, np.array([80.0, 90.0, 100.0]) * KMH, v_end=70 * KMH, decel=0.5,
                      hold_s=2.0, settle_s=2.0, measure_s=1.5)
    assert res.linear.found and res.ramp.found
    assert [p.alive for p in res.branch] == [True, True, False]
    step = 10 * KMH
    low = res.lowest_branch_speed
    assert low == pytest.approx(90 * KMH)
    assert low - step <= res.ramp.speed <= low + 1e-9
    assert res.subcritical is True and res.ramp.speed <= res.linear.speed
    # the cycle's amplitude falls with speed along the branch, the frequency near 4.5 Hz
    a = [p.amplitude for p in res.branch[:2]]
    assert a[0] > a[1] > 1e-4
    assert all(4.0 < p.frequency < 5.0 for p in res.branch[:2])
    d = res.to_dict()
    assert {"linear_critical_speed_kmh", "nonlinear_critical_speed_kmh", "branch"} <= set(d)
    assert {"speed_kmh", "amplitude_mm", "frequency_hz", "stable"} <= set(d["branch"][0])
    assert d["unstable_branch"].startswith("not computed")
    # the quasi-linear estimate of the same pair beside them: its lowest point (92.2 km/h
    # measured) lies between the ramp-down and the linearisation's critical speed
    from articss.nonlinear import quasi_linear_estimate

    q = quasi_linear_estimate(nl).lowest_critical_speed_kmh
    assert d["quasi_linear_critical_speed_kmh"] == pytest.approx(q, rel=1e-12)
    assert res.ramp.speed < q * KMH < res.linear.speed
    cp = res.plot()
    assert any("quasi-linear" in t.get_text() for t in cp.axes[0, 0].get_legend().get_texts())
    assert cp.axes[0, 0].get_xlabel() == "speed [km/h]"


def test_ramp_down_without_hunting_says_so():
    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="linear")
    r = ramp_down(nl, 60 * KMH, 58 * KMH, decel=1.0, hold_s=1.0, perturb_m=2e-5)
    assert not r.found and math.isnan(r.speed) and "no hunting at the start" in r.message
    assert r.to_dict()["speed_kmh"] is None
    # a closed loop: zero torques give the same run (the actuator path of simulate)
    z = ramp_down(nl, 60 * KMH, 58 * KMH, decel=1.0, hold_s=1.0, perturb_m=2e-5,
                  actuators=lambda t, x: np.zeros(2))
    assert np.allclose(z.envelope, r.envelope, rtol=1e-9, atol=1e-15)


def test_bad_inputs():
    nl = nonlinear_model(articss.articulated(1))
    with pytest.raises(ValueError, match="need 0 < v_end < v_start"):
        ramp_down(nl, 20.0, 30.0)
    with pytest.raises(ValueError, match="needs a NonlinearConsist"):
        ramp_down(nl.lateral, 30.0, 20.0)
    with pytest.raises(ValueError, match="at least two speeds"):
        bifurcation(nl, [30.0])


def test_quasi_linear_estimate_is_the_hunting_study_of_the_same_pair():
    """The estimate is the contact issue's quasi_linear_hunting of the same consist and
    pair: named as the command line names it, with the model's r0 as the wheel radius, a
    table built independently by parse_contact gives the same curve. Measured (1 car,
    S1002/60E1/40): the lowest point 92.2 km/h at 0.44 mm, below the centre's 116.4 km/h
    and subcritical (the curve falls from its smallest amplitude)."""
    from articss.contact import parse_contact
    from articss.models import ModelPoint
    from articss.nonlinear import quasi_linear_estimate
    from articss.studies import quasi_linear_hunting

    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="linear")
    q = quasi_linear_estimate(nl)
    r0 = float(nl.lateral.consist.trucks[0].values["r0"])
    pair = parse_contact("S1002/60E1/40", wheel_radius_mm=1e3 * r0)
    ref = quasi_linear_hunting(pair.table(roll=True), ModelPoint(n_cars=1), n_jobs=1)
    assert q.lowest_critical_speed_kmh == pytest.approx(ref.lowest_critical_speed_kmh,
                                                        rel=1e-9)
    assert np.allclose(q.critical_speed_kmh, ref.critical_speed_kmh, rtol=1e-9,
                       equal_nan=True)
    lin = linear_critical_speed(nl, vmin=80 * KMH, vmax=140 * KMH, n=7)
    assert q.lowest_critical_speed_kmh * KMH < lin.speed
    assert q.bifurcation == "subcritical" and not q.lowest_is_upper_bound
    with pytest.raises(ValueError, match="no contact table"):
        quasi_linear_estimate(nonlinear_model(articss.articulated(1)))
