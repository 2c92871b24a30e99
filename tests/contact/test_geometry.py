"""Contact geometry: exact cases, symmetry, dissimilar wheels, the EN 15302 profiles, errors."""

import json
import math
import os

import numpy as np
import pytest

from articss.contact import (
    Profile,
    contact_geometry,
    en15302_case,
    equivalent_conicity,
    read_profile,
    standard_profile,
)

DATA = os.path.join(os.path.dirname(__file__), "data")
LAMBDA = 0.05


def cone(lam=LAMBDA):
    y = np.linspace(-50.0, 60.0, 1101)
    return Profile(y, lam * y, "wheel", f"cone {lam}")


@pytest.fixture(scope="module")
def s1002_60e1():
    return contact_geometry(standard_profile("S1002"), standard_profile("60E1"))


def test_cone_on_knife_edge_gives_exact_linear_delta_r(knife_rail):
    t = contact_geometry(cone(), knife_rail, inclination=0.0)
    assert t.y_mm[0] == -15 and t.y_mm[-1] == 15
    assert np.max(np.abs(t.delta_r_mm - 2 * LAMBDA * t.y_mm)) < 1e-7
    assert np.allclose(t.delta_l_rad, math.atan(LAMBDA), atol=1e-6)
    assert t.flange_contact_mm is None and not t.jumps_mm
    for method in ("en15302", "harmonic", "regression"):
        r = equivalent_conicity(t, [0.5, 2.0, 5.0, 12.0], method=method)
        assert np.allclose(r.tan_gamma_e, LAMBDA, rtol=1e-9, atol=0), method
    # a rolled rigid wheelset: 2 lambda y holds to first order in the roll angle only
    tr = contact_geometry(cone(), knife_rail, inclination=0.0, roll=True)
    assert np.all(np.abs(tr.delta_r_mm - 2 * LAMBDA * tr.y_mm) <= 1e-3 * np.abs(tr.delta_r_mm)
                  + 1e-12)
    assert np.all(np.sign(tr.roll_rad[tr.y_mm != 0]) == np.sign(tr.y_mm[tr.y_mm != 0]))


@pytest.mark.parametrize("roll", [False, True], ids=["no-roll", "roll"])
def test_mirror_symmetry(roll):
    t = contact_geometry(standard_profile("S1002"), standard_profile("60E1"), roll=roll,
                         y_max_mm=8.0)
    assert np.allclose(t.delta_r_mm, -t.delta_r_mm[::-1], atol=1e-9)
    assert np.allclose(t.delta_l_rad, t.delta_r_rad[::-1], atol=1e-9)
    assert np.allclose(t.wheel_y_l, t.wheel_y_r[::-1], atol=1e-9)
    assert np.allclose(t.roll_rad, -t.roll_rad[::-1], atol=1e-12)
    assert t.flange_contact_l_mm == pytest.approx(t.flange_contact_r_mm, abs=1e-9)
    assert np.allclose(t.jumps_mm, -np.array(t.jumps_mm[::-1]), atol=1e-9)


def test_left_right_exchange_mirrors_the_table():
    c = en15302_case("E9")                                    # wheels A and B
    kw = c.geometry_kwargs()
    t1 = contact_geometry(**kw, y_max_mm=6.0)
    kw["wheel"], kw["wheel_right"] = kw["wheel_right"], kw["wheel"]
    t2 = contact_geometry(**kw, y_max_mm=6.0)
    assert np.allclose(t2.delta_r_mm, -t1.delta_r_mm[::-1], atol=1e-9)
    assert np.allclose(t2.r_l_mm, t1.r_r_mm[::-1], atol=1e-9)


def test_dissimilar_radii_offset_and_the_standards_asymmetric_case():
    c = en15302_case("E5")                                    # A/A, 920/918 mm
    t = contact_geometry(**c.geometry_kwargs(), y_max_mm=6.8)
    kw = c.geometry_kwargs() | {"wheel_radius_right_mm": 460.0}
    t_sym = contact_geometry(**kw, y_max_mm=6.8)
    assert np.allclose(t.delta_r_mm - t_sym.delta_r_mm, 1.0, atol=1e-9)
    # the standard's own delta_r of this case, from the same profiles, without roll
    near = np.abs(c.y_mm) <= 5.5
    assert np.max(np.abs(t.delta_r(c.y_mm[near]) - c.delta_r_mm[near])) < 0.015
    # and the free wheelset oscillates about the same offset as the standard's table gives
    a = [2.0, 3.0, 4.0]
    from_table = equivalent_conicity((c.y_mm, c.delta_r_mm), a)
    from_profiles = equivalent_conicity(t, a)
    assert from_profiles.equilibrium_mm == pytest.approx(from_table.equilibrium_mm, abs=0.05)
    assert from_profiles.equilibrium_mm < -2.0
    assert np.allclose(from_profiles.centre_mm, from_table.centre_mm, atol=0.1)


def _steep(c, k, band):
    """The reference moves by more than its band within +-0.1 mm of amplitude."""
    lo, hi = max(k - 1, 0), min(k + 1, c.amplitude_mm.size - 1)
    return abs(c.tan_gamma_e[hi] - c.tan_gamma_e[lo]) > band


@pytest.mark.parametrize("name", [f"E{k}" for k in range(1, 10)])
def test_en15302_cases_from_the_reference_profiles(name):
    """Profiles -> contact table -> conicity, against the standard's reference results.

    Within the tolerance band, except where the reference curve is steeper than its own
    band over +-0.1 mm (a contact jump: there a sub-grid shift of the jump moves tan_gamma_e
    by more than the band); there within the data's wider limits.
    """
    c = en15302_case(name)
    t = contact_geometry(**c.geometry_kwargs(), y_max_mm=8.0)
    tested = 0
    for k, a in enumerate(c.amplitude_mm):
        try:
            got = equivalent_conicity(t, a).tan_gamma_e[0]
        except ValueError as err:
            assert "flange contact" in str(err) or "leaves" in str(err)
            break
        band = c.upper[k] - c.tan_gamma_e[k]
        if _steep(c, k, band):
            assert c.lower_wide[k] - 5e-4 <= got <= c.upper_wide[k] + 5e-4, a
        else:
            assert c.lower[k] - 5e-4 <= got <= c.upper[k] + 5e-4, (a, got, c.tan_gamma_e[k])
        tested += 1
    assert tested >= 40


def test_flange_contact_jumps_and_two_point(s1002_60e1):
    t = s1002_60e1
    fc = t.flange_contact_l_mm
    assert 5.0 < fc < 8.0
    k = int(np.searchsorted(t.y_mm, fc))
    thr = math.radians(45.0)
    assert t.delta_l_rad[k - 1] < thr <= t.delta_l_rad[k]
    assert np.all(t.delta_l_rad[(t.y_mm >= 0) & (t.y_mm < fc - 0.011)] < thr)
    assert t.jumps_mm and set(t.jump_sides) <= {"left", "right"}
    for yj, side in zip(t.jumps_mm, t.jump_sides, strict=True):
        w = t.wheel_y_l if side == "left" else t.wheel_y_r
        k = int(np.searchsorted(t.y_mm, yj))
        assert abs(w[k] - w[k - 1]) > 1.0
    two = t.two_point_l
    assert np.all(np.abs(t.second_wheel_y_l[two] - t.wheel_y_l[two]) > 1.0)
    assert np.all(np.isnan(t.second_wheel_y_l[~two]))


def _brute_force(wheel, rail, y, incl=1 / 40, gauge=1435.0, fb=1360.0, r0=460.0):
    """Per-y contact on a 0.5 um grid of cubic interpolants of the raw points (no coarse
    search, no Newton, no resampling: an independent implementation)."""
    from scipy.interpolate import CubicSpline

    a = math.atan(incl)
    U = math.cos(a) * rail.y_mm - math.sin(a) * rail.z_mm
    Z = math.sin(a) * rail.y_mm + math.cos(a) * rail.z_mm
    top = int(np.argmax(Z))
    g = np.interp(Z[top] - 14.0, Z[:top + 1], U[:top + 1])
    U = U + gauge / 2 - g
    head = Z > Z[top] - 10
    uu = np.arange(U[top] - 40, U[top] + 30, 0.0005)
    zr = CubicSpline(U[head], Z[head])(uu)
    tread = wheel.y_mm > -55
    zw_of = CubicSpline(wheel.y_mm[tread], wheel.z_mm[tread])
    out = []
    for s in (y, -y):
        zw = zw_of(uu - (fb / 2 + 70 + s))
        k = int(np.argmin(zw - zr))
        out.append(r0 - zw[k])
    return out[0], out[1]


@pytest.mark.parametrize("y", [1.0, 2.0, 3.0, 4.0])
def test_agrees_with_a_brute_force_search(s1002_60e1, y):
    w, r = standard_profile("S1002"), standard_profile("60E1")
    rl, rr = _brute_force(w, r, y)
    p = s1002_60e1.at(y)
    assert p["r_l_mm"] == pytest.approx(rl, abs=1e-4)
    assert p["r_r_mm"] == pytest.approx(rr, abs=1e-4)


def test_roll_option(s1002_60e1):
    w, r = standard_profile("S1002"), standard_profile("60E1")
    tr = contact_geometry(w, r, roll=True, y_max_mm=6.0)
    small = (np.abs(tr.y_mm) > 1) & (np.abs(tr.y_mm) < 4)
    est = s1002_60e1.roll_rad[np.isin(np.round(s1002_60e1.y_mm, 6), np.round(tr.y_mm[small], 6))]
    assert np.allclose(est, tr.roll_rad[small], rtol=0.05)
    assert tr.at(0.0)["roll_rad"] == 0.0
    assert tr.settings["roll"] and not s1002_60e1.settings["roll"]


def test_table_methods(s1002_60e1):
    t = s1002_60e1
    p = t.at(2.345)
    assert p["delta_r_mm"] == pytest.approx(t.delta_r(2.345))
    assert set(t.to_dict()) >= {"y_mm", "delta_r_mm", "jumps_mm", "flange_contact_mm"}
    json.dumps(t.to_dict())
    with pytest.raises(ValueError, match=r"y = 16.0 mm is outside the contact table"):
        t.delta_r(16.0)
    assert t.e_mm == pytest.approx(0.5 * (t.at(0)["contact_y_track_l"]
                                          + t.at(0)["contact_y_track_r"]))


def test_profiles_that_never_touch_and_impossible_gauges():
    w, r = standard_profile("S1002"), standard_profile("60E1")
    with pytest.raises(ValueError, match=r"never touch: the wheel .* misses the rail"):
        contact_geometry(w, r, rail_origin_to_gauge_mm=400.0)
    with pytest.raises(ValueError, match=r"the centred wheel 'S1002' rides on its flange .* "
                                         r"the gauge makes this wheel-rail pair impossible"):
        contact_geometry(w, r, gauge_mm=1385.0)
    with pytest.raises(ValueError, match="makes this wheel-rail pair impossible"):
        contact_geometry(w, r, gauge_mm=1600.0)
    with pytest.raises(ValueError, match=r"flange back 1440 mm is not less than the gauge"):
        contact_geometry(w, r, flange_back_mm=1440.0)
    with pytest.raises(ValueError, match="inclination must be a small slope"):
        contact_geometry(w, r, inclination=0.5)
    with pytest.raises(ValueError, match="rail must be a rail Profile, got 'wheel'"):
        contact_geometry(w, w)


def test_measured_miniprof_rail_agrees_with_60e1():
    """The Manchester-benchmark UIC60 (canted 1:40 in its file) against articss's 60E1."""
    w = standard_profile("S1002")
    mb = read_profile(os.path.join(DATA, "MBench_UIC60_v3.ban"), "rail")
    t_mb = contact_geometry(w, mb, inclination=0.0)
    t = contact_geometry(w, standard_profile("60E1"))
    assert t_mb.flange_contact_mm == pytest.approx(t.flange_contact_mm, abs=0.05)
    assert np.allclose(t_mb.delta_r([1.0, 2.0, 3.0]), t.delta_r([1.0, 2.0, 3.0]), atol=0.05)
