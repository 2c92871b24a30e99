"""Stability: eigen-analysis, critical speed and the report's chapter-2 numbers.

Tolerances (docs/validation.md): the issue's contract holds the baseline within 10 % of
311 km/h and 15 % of 1.567 Hz; the studies are held to the report's published values within
the stated relative tolerance, which covers the spread of the inferred/assumed parameters.
"""

import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.models.kinematics import kinematic_frequency_truck, kinematic_frequency_wheelset


def test_baseline_against_report(baseline_critical):
    r = baseline_critical
    assert r.speed_kmh == pytest.approx(311, rel=0.10)
    assert r.frequency_hz == pytest.approx(1.567, rel=0.15)
    # tighter: what the documented choices achieve (docs/modelling.md), 3 % and 1 %
    assert r.speed_kmh == pytest.approx(311, rel=0.035)
    assert r.frequency_hz == pytest.approx(1.567, rel=0.01)
    assert r.largest_element == "truck10.y"  # report: lateral of the 10th truck frame
    assert abs(r.damping_ratio) < 1e-4
    assert not r.unstable_at_vmin and r.unstable_ranges_kmh[0][0] == r.speed_kmh


def test_critical_mode_is_normalised(baseline_critical):
    mode = baseline_critical.mode
    k = mode.labels.index(mode.largest_element)
    assert mode.shape[k] == pytest.approx(1.0 + 0j)
    assert np.abs(mode.shape).max() == pytest.approx(1.0)


def test_just_below_and_above(baseline_lateral, baseline_critical):
    v = baseline_critical.speed_kmh
    below = articss.modes(baseline_lateral, (v - 0.1) * KMH)
    above = articss.modes(baseline_lateral, (v + 0.1) * KMH)
    assert max(m.eigenvalue.real for m in below) < 0 < max(m.eigenvalue.real for m in above)


@pytest.mark.parametrize("step", [2.5, 7.0, 20.0, 40.0])
def test_insensitive_to_grid(baseline_lateral, baseline_critical, step):
    r = articss.critical_speed(baseline_lateral, step_kmh=step)
    assert r.speed_kmh == pytest.approx(baseline_critical.speed_kmh, abs=0.05)


# Table 2-3 (conicity) and the §2.5.2-2.5.3 studies: (overrides, report km/h, report Hz, rel. tol)
STUDIES = [
    ({"conicity": 0.015}, 240, 1.02, 0.10),
    ({"conicity": 0.035}, 330, 1.92, 0.10),
    ({"conicity": 0.045}, 321, 2.46, 0.10),
    ({"conicity": 0.055}, 306, 2.67, 0.10),
    ({"m_w": 1000.0}, 378, None, 0.03),
    ({"k_jtf": 0.0, "k_jtm": 0.0}, 291, None, 0.05),
    ({"c_jtf": 0.0, "c_jtm": 0.0}, 256, None, 0.05),
    ({"k_jtf": 0.0, "k_jtm": 0.0, "c_jtf": 0.0, "c_jtm": 0.0}, 241, None, 0.05),
]


@pytest.mark.parametrize("over, v_rep, f_rep, tol", STUDIES,
                         ids=["lambda0.015", "lambda0.035", "lambda0.045", "lambda0.055",
                              "mw1000", "kjt0", "cjt0", "kjt0-cjt0"])
def test_report_studies(over, v_rep, f_rep, tol):
    c = articss.articulated(10, params=articss.load_parameters(**over))
    r = articss.critical_speed(c)
    assert r.speed_kmh == pytest.approx(v_rep, rel=tol)
    if f_rep is not None:
        assert r.frequency_hz == pytest.approx(f_rep, rel=0.15)


def test_high_conicity_mode_is_front_wheelset_of_truck_11():
    r = articss.critical_speed(articss.articulated(10, params=articss.load_parameters(
        conicity=0.055)))
    assert r.largest_element == "truck11.ws1.y"  # Table 2-3: front wheelset lateral of truck 11


def test_conicity_has_an_optimum():
    """Report §2.5.4: critical speed rises with conicity to an optimum, then falls."""
    v = [articss.critical_speed(articss.articulated(
        10, params=articss.load_parameters(conicity=lam))).speed_kmh
        for lam in (0.015, 0.025, 0.055)]
    assert v[0] < v[1] > v[2]


def test_five_cars_almost_the_same(baseline_critical):
    r5 = articss.critical_speed(articss.articulated(5))
    assert r5.speed_kmh == pytest.approx(baseline_critical.speed_kmh, rel=0.02)


def test_lighter_truck_frame_raises_critical_speed(baseline_critical):
    r = articss.critical_speed(articss.articulated(10, params=articss.load_parameters(m_t=3500)))
    assert r.speed_kmh > baseline_critical.speed_kmh


def test_stable_throughout_is_a_result():
    r = articss.critical_speed(articss.articulated(3), vmin_kmh=20, vmax_kmh=150)
    assert r.speed_kmh is None and r.stable and r.mode is None
    assert "stable throughout 20-150 km/h" in r.message
    assert r.to_dict()["critical_speed_kmh"] is None


def test_unstable_at_vmin_is_flagged():
    r = articss.critical_speed(articss.articulated(3), vmin_kmh=400, vmax_kmh=500)
    assert r.unstable_at_vmin and r.speed_kmh == 400
    assert "already unstable" in r.message


@pytest.mark.parametrize("kw", [dict(vmin_kmh=0), dict(vmin_kmh=-5), dict(vmax_kmh=10),
                                dict(vmax_kmh=float("nan")), dict(tol_kmh=0)],
                         ids=["vmin0", "vmin-neg", "empty", "nan", "tol0"])
def test_bad_search_range(baseline_lateral, kw):
    with pytest.raises(ValueError):
        articss.critical_speed(baseline_lateral, **kw)


def test_modes_sorted_and_conjugate_free(baseline_lateral):
    res = articss.modes(baseline_lateral, 300 * KMH)
    z = [m.damping_ratio for m in res]
    assert z == sorted(z)
    assert all(m.eigenvalue.imag >= 0 for m in res)
    assert len(res) <= 2 * baseline_lateral.n_dof


def test_kinematic_frequencies_report_values(baseline_params):
    p = baseline_params
    v = 311 * KMH
    assert kinematic_frequency_wheelset(v, p.conicity, p.a, p.r0) == pytest.approx(3.83, abs=0.01)
    ft = kinematic_frequency_truck(v, p.conicity, p.a, p.r0, p.d_f, p.d_r)
    assert ft == pytest.approx(1.9, abs=0.01)
    ft_creep = kinematic_frequency_truck(v, p.conicity, p.a, p.r0, p.d_f, p.d_r, p.f11, p.f33)
    assert ft_creep > ft  # f11 < f33 makes the rigid truck kinematic frequency higher


def _kinematic_model(truck: bool):
    """A consist whose wheelsets (or rigid trucks) are free and nearly massless, so that the
    assembled model's oscillatory eigenvalue is the kinematic (Klingel) motion."""
    tiny = 1e-3
    over = dict(m_w=tiny, i_wz=tiny, gamma=0.0, delta=0.0, f12=0.0, f22=0.0, w_app=0.0,
                w_app_end=0.0, k_sy=0.0, c_sy=0.0, k_sy_end=0.0, c_sy_end=0.0, k_jtf=0.0,
                k_jtm=0.0, c_jtf=0.0, c_jtm=0.0, k_yaw_end=0.0, c_yaw_end=0.0, c_px=0.0,
                c_py=0.0, c_pz=0.0)
    if truck:
        over.update(k_px=1e12, k_py=1e12, m_t=tiny, i_tz=tiny)
    else:
        over.update(k_px=0.0, k_py=0.0)
    # A deliberate limit case far outside the physical scale (the scale warning says so).
    with pytest.warns(articss.parameters.ParameterScaleWarning, match="m_"):
        consist = articss.articulated(1, params=articss.load_parameters(**over))
    return articss.lateral_model(consist, gyroscopic=False)


@pytest.mark.parametrize("truck", [False, True], ids=["wheelset", "rigid-truck"])
def test_kinematic_frequency_from_the_assembled_model(truck, baseline_params):
    p = baseline_params
    v = 200 * KMH
    m = _kinematic_model(truck)
    ev = np.linalg.eigvals(m.state_matrix(v))
    if truck:
        expected = kinematic_frequency_truck(v, p.conicity, p.a, p.r0, p.d_f, p.d_r, p.f11, p.f33)
    else:
        expected = kinematic_frequency_wheelset(v, p.conicity, p.a, p.r0)
    # the model's eigenvalue nearest the analytic one is that frequency and undamped
    lam = ev[np.argmin(np.abs(ev - 2j * np.pi * expected))]
    assert abs(lam.imag) / (2 * np.pi) == pytest.approx(expected, rel=1e-3)
    assert abs(lam.real) < 1e-3 * abs(lam)
    # and eq. 2-29 (f11 = f33) is a different number: the check can tell them apart
    if truck:
        assert abs(kinematic_frequency_truck(v, p.conicity, p.a, p.r0, p.d_f, p.d_r)
                   - expected) > 10e-3 * expected


def test_mixed_consist_differs():
    """Report ch. 4: power cars at the ends change the stability of the set."""
    r = articss.critical_speed(articss.mixed(["conventional", 8, "conventional"]))
    r8 = articss.critical_speed(articss.articulated(8))
    assert r.speed_kmh is not None and abs(r.speed_kmh - r8.speed_kmh) > 5


def test_every_outcome_is_in_the_result_dictionary():
    """Issue 14: the flags of a search reach the API dictionary, not only the CLI."""
    m = articss.lateral_model(articss.articulated(3))
    cases = {"stable": dict(vmin_kmh=20, vmax_kmh=200),
             "unstable_at_vmin": dict(vmin_kmh=400, vmax_kmh=500),
             "critical": dict(vmin_kmh=20, vmax_kmh=600)}
    for outcome, kw in cases.items():
        d = articss.critical_speed(m, **kw).to_dict()
        assert d["outcome"] == outcome
        assert d["stable_throughout"] == (outcome == "stable")
        assert d["critical_speed_is_upper_bound"] == (outcome == "unstable_at_vmin")
        assert d["restabilises"] is False
