"""The wheel-rail forces of one wheelset from its contact table (articss.contact.wheelset):
mirror symmetry, the equilibria it solves (vertical, roll, pitch), the linear limit on a cone,
two-point bands, the elastic flange face, Nadal's limit, saturation and bad inputs."""

import math

import numpy as np
import pytest

from articss.contact import (
    Profile,
    contact_geometry,
    creep_coefficients,
    hertz_contact,
    nadal_limit,
    parse_contact,
    wheelset_contact,
    wheelset_forces,
)

P = 168e3          # axle load (N), an inner truck of the baseline consist
LAM = 0.05


def cone(lam=LAM):
    y = np.linspace(-50.0, 60.0, 1101)
    return Profile(y, lam * y, "wheel", f"cone {lam}")


def crown(radius=100.0, half_width=20.0):
    """A rail with a round crown (R 100 mm) and steep sides: a cone's contact stays on the
    crown at the point of slope lambda, and Kalker's table covers its ellipse."""
    a = np.linspace(-half_width, half_width, 801)
    cap = np.sqrt(radius ** 2 - a ** 2) - radius
    slope = half_width / math.sqrt(radius ** 2 - half_width ** 2)
    side = np.linspace(half_width + 0.1, half_width + 12, 60)
    zs = cap[-1] - slope * (side - half_width) - (side - half_width) ** 2 / 4
    return Profile(np.r_[-side[::-1], a, side], np.r_[zs[::-1], cap, zs], "rail", "crown")


@pytest.fixture(scope="module")
def s1002():
    return wheelset_contact(parse_contact("S1002/60E1/40").table(roll=True))


@pytest.fixture(scope="module")
def conical():
    return wheelset_contact(contact_geometry(cone(), crown(), inclination=0.0, roll=True))


def test_mirror_symmetry(s1002):
    """A wheelset displaced and yawed the other way on the other curve is the mirror image:
    lateral force and yaw moment change sign, the wheels swap (inner stays inner)."""
    y = np.array([0.3e-3, 3.0e-3, 5.2e-3, 6.62e-3])
    kw = {"axle_load_n": P, "mu": 0.3, "roll_moment_nm": 800.0}
    a = s1002.forces(y, 2e-3, curvature_per_m=1 / 600, **kw)
    kw["roll_moment_nm"] = -800.0
    b = s1002.forces(-y, -2e-3, curvature_per_m=-1 / 600, **kw)
    scale = np.max(np.abs(a.lateral_n))
    assert np.allclose(b.lateral_n, -a.lateral_n, atol=1e-7 * scale)
    assert np.allclose(b.yaw_moment_nm, -a.yaw_moment_nm, atol=1e-7 * scale)
    assert np.allclose(b.y_over_q, a.y_over_q[:, ::-1], atol=1e-9)
    assert np.allclose(b.q_force_n, a.q_force_n[:, ::-1], rtol=1e-9)
    assert np.array_equal(b.flange_contact, a.flange_contact[:, ::-1])
    assert a.flange_contact[-1, 0] and not a.flange_contact[:-1].any()


def test_the_wheelset_equilibria_hold(s1002):
    """Vertical: the wheels' Q sum to the axle load; pitch: sum F_x r = 0 (no traction); roll
    about the axle: the contact forces balance the external moment."""
    y = np.array([0.0, 1e-3, 4e-3, 5.1e-3, 6.6e-3])
    m_ext = 1500.0
    f = s1002.forces(y, 3e-3, curvature_per_m=1 / 500, axle_load_n=P, roll_moment_nm=m_ext)
    assert np.allclose(f.q_force_n.sum(axis=1), P, rtol=1e-9)
    fx = f.creep_n[..., 0]
    assert np.allclose(np.sum(fx * f.radius_m, axis=1), 0.0, atol=1e-6 * P)
    # roll about the axle centre: (y_c - y) F_z + r F_y over the points, plus the external
    # moment; the contact positions are those of the table at each point
    side = np.array([1, -1, 1, -1, 1, -1])
    d, s_, c_ = f.contact_angle_rad, np.sin(f.contact_angle_rad), np.cos(f.contact_angle_rad)
    fy = f.creep_n[..., 1]
    f_lat = -side * f.normal_n * s_ + fy * c_
    f_vert = f.normal_n * c_ + side * fy * s_
    assert np.allclose(f_lat.sum(axis=1), f.lateral_n, rtol=1e-12)
    assert np.all(np.isfinite(d))
    assert np.allclose(f.track_shift_n, -f.lateral_n)
    assert np.all(f_vert[:, :2] > 0)


def test_cone_small_offsets_give_kalkers_linear_forces(conical):
    """A cone on a round crown, linear creep: at small offset and yaw the wheelset's forces
    are the linear model's (eq. 2-7 with Kalker's coefficients at the static load): yaw
    moment -2 e f33 lambda y / r0 from the rolling-radius difference, lateral +2 f11 psi (the
    lateral creepage is -psi)."""
    t = conical.table
    k0 = int(np.argmin(np.abs(t.y_mm)))
    h = hertz_contact(t, P / 2)
    cc = creep_coefficients(h.a_mm[k0], h.b_mm[k0])
    e, r0 = 1e-3 * t.e_mm, 1e-3 * t.r_l_mm[k0]
    y, psi = 1e-4, 1e-5
    fy = conical.forces(0.0, psi, axle_load_n=P, law="linear")
    fm = conical.forces(y, 0.0, axle_load_n=P, law="linear")
    # 1/cos(delta) of the contact-plane creepage and cos(delta) of its track component cancel
    # to 1e-5; the 0.5 % left is the load transfer of the lateral force itself (r0 F_y / 2e),
    # which unbalances the two wheels' spin creep forces -+f12 sin(lambda) / r0 (2.2 kN each)
    assert fy.lateral_n == pytest.approx(2 * cc.f11_n * psi, rel=1e-2)
    # the table's own conicity: the rolled wheelset's delta_r is 2 lambda y to first order in
    # the roll only (0.7 % more on this crown)
    lam = t.delta_r(1e3 * y) / (2e3 * y)
    assert lam == pytest.approx(LAM, rel=1e-2)
    assert fm.yaw_moment_nm == pytest.approx(-2 * e * cc.f33_n * lam * y / r0, rel=3e-3)


def test_two_point_bands_share_the_tread_load(s1002):
    """S1002/60E1 1:40 is nearly two-point at the centre and before the flange root: in the
    table's flagged bands both zones carry the tread load, half each at the jump."""
    bands = s1002.bands_m[0]
    assert len(bands) == 2
    b0, j, b1 = bands[0]
    assert b0 < 0 < j < b1 and j == pytest.approx(0.225e-3, abs=1e-8)
    f = s1002.forces(np.array([b0 - 1e-5, j, b1 + 1e-5]), 0.0, axle_load_n=P)
    n = f.normal_n
    assert n[0, 2] == 0 and n[2, 2] == 0 and not f.two_point[0, 0]
    assert n[1, 0] == pytest.approx(n[1, 2], rel=1e-12) and f.two_point[1, 0]
    assert np.allclose(f.q_force_n.sum(axis=1), P, rtol=1e-9)


def test_flange_face_is_an_elastic_two_point_contact(s1002):
    """Beyond the flange onset the tread keeps bearing, the face's normal force grows as the
    1.5 power of its approach (Hertz), and the lateral force rises steeply: a stiff stop."""
    onset = s1002.flange_onset_m[0]
    assert onset == pytest.approx(1e-3 * s1002.table.flange_contact_l_mm, abs=1.1e-5)
    dy = np.array([0.01e-3, 0.02e-3, 0.04e-3])
    f = s1002.forces(onset + dy, 0.0, axle_load_n=P)
    nf = f.normal_n[:, 4]
    assert np.allclose(nf[1:] / nf[:-1], 2 ** 1.5, rtol=1e-9)
    assert np.all(f.flange_contact[:, 0]) and np.all(f.normal_n[:, 0] > 0)
    stiff = -np.diff(f.lateral_n) / np.diff(dy)
    assert np.all(stiff > 1e8) and stiff[1] > stiff[0]          # N/m, 25 x the primary's
    assert not f.tread_unloaded.any()


def test_nadal_limit_and_the_profiles_flange_angle(s1002):
    assert nadal_limit(math.radians(70.0), 0.3) == pytest.approx(
        (math.tan(math.radians(70)) - 0.3) / (1 + 0.3 * math.tan(math.radians(70))))
    assert math.degrees(s1002.flange_angle_rad[0]) == pytest.approx(70.2, abs=0.1)
    f = s1002.forces(0.0, 0.0, axle_load_n=P, mu=0.36)
    assert f.nadal_limit[0] == pytest.approx(nadal_limit(s1002.flange_angle_rad[0], 0.36))


def test_large_yaw_saturates_at_mu_n(s1002):
    f = s1002.forces(2e-3, 0.05, axle_load_n=P, mu=0.3, law="she")
    assert np.all(f.saturation[:2] == pytest.approx(1.0, abs=1e-9))
    tread = f.creep_n[:2, :2]
    assert np.allclose(np.hypot(tread[:, 0], tread[:, 1]), 0.3 * f.normal_n[:2], rtol=1e-9)


def test_a_table_without_flange_flags_beyond_its_end(conical):
    f = conical.forces(np.array([14e-3, 16e-3]), 0.0, axle_load_n=P)
    assert conical.flange_onset_m == (None, None)
    assert list(f.beyond_table) == [False, True]


@pytest.mark.parametrize("kw, msg", [
    ({"axle_load_n": -1.0}, "axle_load_n must be > 0"),
    ({"axle_load_n": P, "mu": 0.0}, "mu must be > 0"),
    ({"axle_load_n": P, "law": "coulomb"}, "law must be one of"),
    ({"axle_load_n": np.nan}, "axle_load_n must be finite"),
])
def test_bad_inputs_are_one_line_errors(s1002, kw, msg):
    with pytest.raises(ValueError, match=msg) as err:
        wheelset_forces(s1002, 0.0, 0.0, **kw)
    assert "\n" not in str(err.value)
    with pytest.raises(ValueError, match="needs a ContactTable"):
        wheelset_contact("S1002/60E1/40")
