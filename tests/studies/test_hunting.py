"""Quasi-linear hunting (articss.studies.hunting): agreement with a plain loop, the reading of
the curve, flags, refusals and the figure."""

import math

import numpy as np
import pytest

import articss
from articss.contact import conical_wheel, contact_geometry, standard_profile
from articss.models.factory import ModelPoint
from articss.studies.hunting import default_amplitudes, quasi_linear_hunting

SPEC = "S1002/60E1/40"


@pytest.fixture(scope="module")
def point():
    return ModelPoint(n_cars=3)


@pytest.fixture(scope="module")
def curve(point):
    return quasi_linear_hunting(SPEC, point, [0.1, 0.44, 1.0, 3.0], n_jobs=1)


def test_each_point_is_the_critical_speed_of_the_linearised_consist(curve, point):
    """A straightforward loop: linearise at each amplitude, build, search the whole range."""
    for a, v, f in zip(curve.amplitude_mm, curve.critical_speed_kmh, curve.frequency_hz,
                       strict=True):
        res = articss.critical_speed(point.with_contact(SPEC, amplitude_mm=a).model())
        assert v == pytest.approx(res.speed_kmh, abs=0.02), a
        assert f == pytest.approx(res.frequency_hz, abs=1e-3), a
    lin3 = curve.linearisations[3]
    assert lin3.amplitude_mm == 3.0 and curve.tan_gamma_e[3] == lin3.conicity
    assert curve.gamma[3] == lin3.gamma[0] and curve.delta[3] == lin3.delta[0]


def test_the_reading_of_the_curve(curve, point):
    v = curve.critical_speed_kmh
    # S1002/60E1 1:40: the contact jumps at 0.235 mm; the conicity rises from 0.11 (0.1 mm)
    # to 0.62 (0.44 mm) and the critical speed falls: a subcritical start
    assert curve.tan_gamma_e[1] > 4 * curve.tan_gamma_e[0]
    assert v[1] < v[0] - 50
    assert curve.bifurcation == "subcritical" and curve.below_linear
    assert curve.linear_critical_speed_kmh == v[0]
    assert curve.lowest_critical_speed_kmh == pytest.approx(np.nanmin(v))
    assert curve.lowest_at_amplitude_mm == 0.44 and not curve.lowest_is_upper_bound
    assert "subcritical" in curve.reading() and "0.44 mm" in curve.reading()
    # from 1 mm the conicity falls with amplitude and the critical speed rises
    later = quasi_linear_hunting(SPEC, point, [1.0, 3.0], n_jobs=1)
    assert later.bifurcation == "supercritical" and not later.below_linear
    assert later.critical_speed_kmh == pytest.approx(v[2:], abs=1e-6)


def test_a_cone_gives_a_flat_curve(point):
    """The report's cone (on a 60E1 head, so that Hertz applies) has the same linear
    parameters at every amplitude: one critical speed, no readable slope."""
    t = contact_geometry(conical_wheel(0.03), standard_profile("60E1"), inclination=1 / 40)
    res = quasi_linear_hunting(t, point, [0.5, 2.0, 5.0], n_jobs=1)
    assert np.allclose(res.tan_gamma_e, 0.03, rtol=1e-9)
    assert np.ptp(res.critical_speed_kmh) < 0.02
    assert res.bifurcation == "undetermined" and not res.below_linear
    one = articss.critical_speed(point.with_contact(t).model())
    assert res.critical_speed_kmh[0] == pytest.approx(one.speed_kmh, abs=0.02)


def test_flags_of_the_speed_range(point):
    low = quasi_linear_hunting(SPEC, point, [1.0, 3.0], vmin_kmh=300.0, vmax_kmh=400.0,
                               n_jobs=1)
    assert low.unstable_at_vmin and low.lowest_is_upper_bound
    assert low.lowest_critical_speed_kmh == 300.0 and low.outcome == ("unstable_at_vmin",) * 2
    assert "below 300 km/h" in low.reading()
    high = quasi_linear_hunting(SPEC, point, [1.0, 3.0], vmin_kmh=20.0, vmax_kmh=60.0,
                                n_jobs=1)
    assert high.stable_throughout and high.lowest_critical_speed_kmh is None
    assert all(math.isnan(v) for v in high.critical_speed_kmh)
    d = high.to_dict()
    assert d["critical_speed_kmh"] == [None, None] and d["bifurcation"] == "undetermined"
    assert "stable at every amplitude" in d["reading"]


def test_json_keys_lead_with_the_contract(curve):
    d = curve.to_dict()
    assert list(d)[:4] == ["amplitude_mm", "tan_gamma_e", "critical_speed_kmh",
                           "lowest_critical_speed_kmh"]
    assert d["amplitude_mm"] == [0.1, 0.44, 1.0, 3.0] and len(d["keys"]) == 4
    assert d["contact"] == SPEC and d["flange_contact_mm"] == pytest.approx(6.611, abs=1e-3)


def test_amplitudes_beyond_flange_contact_are_refused(point):
    with pytest.raises(ValueError, match="largest amplitude on the tread is 6.61") as exc:
        quasi_linear_hunting(SPEC, point, [1.0, 7.0], n_jobs=1)
    assert "\n" not in str(exc.value)
    with pytest.raises(ValueError, match="vmin_kmh < vmax_kmh"):
        quasi_linear_hunting(SPEC, point, [1.0], vmin_kmh=300, vmax_kmh=200)
    with pytest.raises(ValueError, match="neither a standard profile"):
        quasi_linear_hunting("S1002/61E1/40", point, [1.0])


def test_default_amplitudes_reach_flange_contact():
    a = default_amplitudes(6.6108)
    assert a.size == 20 and a[0] == 0.1 and a[-1] == 6.61 and np.all(np.diff(a) > 0)


def test_parallel_runs_agree(point):
    serial = quasi_linear_hunting(SPEC, point, [0.5, 2.0, 4.0], n_jobs=1)
    threads = quasi_linear_hunting(SPEC, point, [0.5, 2.0, 4.0], n_jobs=2,
                                   backend="threading")
    assert np.array_equal(serial.critical_speed_kmh, threads.critical_speed_kmh)


def test_the_figure(curve):
    import matplotlib

    matplotlib.use("Agg")
    cp = curve.plot()
    assert cp.axes.shape == (2,) or cp.axes.size == 2
    labels = [t.get_text() for t in cp.axes.flat[0].get_legend().get_texts()]
    assert any(lbl.startswith("lowest") for lbl in labels)
    import matplotlib.pyplot as plt

    plt.close(cp.figure)
