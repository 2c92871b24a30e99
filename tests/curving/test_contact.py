"""Curving on real wheels and rails (articss.curving.contact): mirror symmetry, the constant-
conicity limit (the linear curving of issue 15), the large-radius limit (the linear curving
of the contact's own tangent), pure rolling of a free wheelset read from the table, force
balance, two-point flange contact as a result, and curves without equilibrium."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import articss
from articss.contact import contact_geometry, creep_coefficients, hertz_contact, static_loads
from articss.curving import (
    Y_OVER_Q_LIMIT,
    CurvingError,
    contact_setup,
    curve,
    curve_contact,
    min_radius_no_flange_contact,
)
from articss.curving.steady import G
from articss.models.factory import ModelPoint

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "contact"))
from test_wheelset import cone, crown  # noqa: E402

PAIR = "S1002/60E1/40"


@pytest.fixture(scope="module")
def setup3():
    return contact_setup(articss.articulated(3), PAIR)


def _linear_twin(table, lam_scale=1.0):
    """A 3-car lateral model whose wheel-rail values are the cone table's: conicity and roll
    coefficient from the table, Delta = 0 (a cone's angle to its axle is constant), the
    contact points' half distance and rolling radius, Kalker's coefficients and the load of
    each truck's static wheel load; delta0 = 0 (the contact model has no yaw stiffness from
    the normals turning with the wheelset: the normal is the rail's)."""
    c3 = articss.articulated(3)
    loads = static_loads(c3)
    k0 = int(np.argmin(np.abs(table.y_mm)))
    e, r0 = 1e-3 * table.e_mm, 1e-3 * table.r_l_mm[k0]
    lam = table.delta_r(1.0) / 2.0
    gamma = e * table.roll_rad[np.argmin(np.abs(table.y_mm - 1.0))] / 1e-3
    over = {"conicity": lam, "gamma": gamma, "delta": 0.0, "delta0": 0.0, "a": e, "r0": r0}
    for i, t in enumerate(c3.trucks):
        axle = float(loads.axle_load_n[i])
        h = hertz_contact(table, axle / 2)
        cc = creep_coefficients(h.a_mm[k0], h.b_mm[k0])
        for key, val in (("w_app", axle), ("f11", cc.f11_n), ("f12", cc.f12_nm),
                         ("f22", cc.f22_nm2), ("f33", cc.f33_n)):
            over[f"truck.{t.number}.{key}"] = float(val)
    return ModelPoint(n_cars=3).replace(**over).model()


def _offsets(res):
    return np.array([w.y_rel for w in res.wheelsets]), \
        np.array([w.attack_angle for w in res.wheelsets])


def test_left_and_right_curves_are_mirror_images(setup3):
    left = curve_contact(None, 600, setup=setup3, cant_deficiency_m=0.1)
    right = curve_contact(None, 600, setup=setup3, cant_deficiency_m=0.1, direction="right")
    assert left.equilibrium and right.equilibrium
    for a, b in zip(left.wheelsets, right.wheelsets, strict=True):
        assert b.y_rel == pytest.approx(-a.y_rel, rel=1e-7, abs=1e-12)
        assert b.y_outward == pytest.approx(a.y_outward, rel=1e-7, abs=1e-12)
        assert b.attack_angle == pytest.approx(a.attack_angle, rel=1e-6, abs=1e-12)
        assert b.track_shift_force == pytest.approx(-a.track_shift_force, rel=1e-6, abs=1e-6)
        assert b.y_over_q == pytest.approx(a.y_over_q[::-1], rel=1e-6, abs=1e-9)
        assert b.wear_number == pytest.approx(a.wear_number, rel=1e-6)
        assert [w.outer for w in b.wheels] == [w.outer for w in a.wheels][::-1]


@pytest.mark.parametrize("lam", [0.05, 0.025])
def test_constant_conicity_equals_the_linear_curving(lam):
    """A cone on a round-crowned rail (constant conicity and contact angle), linear creep:
    the contact curving is the linear curving of issue 15 with the same values. What the
    linear model lacks is first order in the contact angle: the lever-rule load transfer of a
    displaced wheelset (2 y / e) acting through the contact angles and the wheels' spin creep
    forces; at zero cant deficiency 0.38 % of the largest offset at lambda = 0.05 and 0.2 % at
    0.025 (it halves with lambda). With cant deficiency the lateral forces transfer load too
    (r0 F_y / 2e, 6 % of the wheel load at 100 mm), a further 1.2 % at lambda = 0.05."""
    table = contact_geometry(cone(lam), crown(), inclination=0.0, roll=True)
    lin = _linear_twin(table)
    st = contact_setup(lin, table, law="linear")
    errs = {}
    for radius, hd in ((4000.0, 0.0), (8000.0, 0.0), (8000.0, 0.1)):
        ref = curve(lin, radius, cant_deficiency_m=hd)
        got = curve_contact(None, radius, setup=st, cant_deficiency_m=hd)
        assert got.equilibrium and not got.flange_contact
        (yl, al), (yn, an) = _offsets(ref), _offsets(got)
        errs[radius, hd] = np.max(np.abs(yn - yl)) / np.max(np.abs(yl))
        assert np.max(np.abs(an - al)) <= 0.03 * np.max(np.abs(al))
        sl = np.array([w.track_shift_force for w in ref.wheelsets])
        sn = np.array([w.track_shift_force for w in got.wheelsets])
        assert np.max(np.abs(sn - sl)) <= 5e-3 * np.max(np.abs(sl))
    assert errs[4000.0, 0.0] < 0.1 * lam and errs[8000.0, 0.0] < 0.1 * lam
    assert errs[4000.0, 0.0] == pytest.approx(errs[8000.0, 0.0], rel=0.1)    # linear regime
    assert errs[8000.0, 0.1] < 0.4 * lam


def test_large_radius_is_the_linear_curving_of_the_contacts_tangent(setup3):
    """S1002/60E1 on gentle curves: the Newton solution tends to the linear curving with the
    contact linearised at the centred wheelset (Newton's first step from the straight track,
    the model with its tangent wheel-rail stiffness). The contact forces are odd in the
    offset (a symmetric pair), so the difference is cubic: its relative size falls as 1/R^2.
    (contact.linearise, which gives the lateral model's parameters from the table, was not on
    main when this was written; the tangent is the contact's own.)"""
    diffs = []
    for radius in (50e3, 100e3):
        kappa = 1.0 / radius
        q_lin = -np.linalg.solve(setup3.jacobian(np.zeros(setup3.stiffness.shape[0]), kappa)
                                 .toarray(), setup3.residual(np.zeros(setup3.stiffness.shape[0]),
                                                             kappa, 0.0)[0])
        res = curve_contact(None, radius, setup=setup3, cant_deficiency_m=0.0)
        y = res.q[setup3.iy]
        diffs.append(np.max(np.abs(y - q_lin[setup3.iy])) / np.max(np.abs(q_lin[setup3.iy])))
        assert np.max(np.abs(y)) < 0.05e-3                      # small offsets
    assert diffs[0] < 0.01
    assert diffs[0] / diffs[1] == pytest.approx(4.0, rel=0.1)


def test_free_wheelset_rolls_at_the_pure_rolling_offset():
    """No suspension (primary springs 10 N/m): every wheelset sits where the table's
    rolling-radius difference is 2 a r0 / R, a and r0 the table's contact half distance and
    mean rolling radius at that offset (the residual spin and gravitational creep forces
    shift it by 1e-4 of delta_r)."""
    model = ModelPoint(n_cars=1).replace(k_px=10.0, k_py=10.0).model()
    st = contact_setup(model, PAIR, law="linear")
    table = st.contact.table
    radius = 700.0
    res = curve_contact(None, radius, setup=st, cant_deficiency_m=0.0, direction="right")
    assert res.equilibrium
    for w in res.wheelsets:
        g = table.at(1e3 * w.y_rel)
        a = 0.5e-3 * (g["contact_y_track_l"] + g["contact_y_track_r"])
        r0 = 0.5e-3 * (g["r_l_mm"] + g["r_r_mm"])
        assert 1e-3 * g["delta_r_mm"] == pytest.approx(2 * a * r0 / radius, rel=5e-4)
        assert 3.0 < 1e3 * w.y_rel < 3.5                           # outward: the left rail


def test_the_axles_carry_the_inertial_load(setup3):
    """Sum of the axles' track-shifting forces = the consist's mass times the unbalanced
    acceleration (the suspension's forces are internal)."""
    hd = 0.12
    res = curve_contact(None, 2000, setup=setup3, cant_deficiency_m=hd)
    mass = np.sum(setup3.suspension.model.M @ (setup3.suspension.kinds == 0))
    total = sum(w.track_shift_force for w in res.wheelsets)
    assert total == pytest.approx(-mass * G * hd / 1.5, rel=1e-6)


def test_loads_are_the_static_loads_and_prudhomme_uses_them(setup3):
    res = curve_contact(None, 4000, setup=setup3, cant_deficiency_m=0.0)
    loads = static_loads(setup3.model.consist)
    for w in res.wheelsets:
        axle = loads.of(w.name.split(".")[0])["axle_load_n"]
        assert w.axle_load == pytest.approx(axle, rel=1e-12)
        assert w.prudhomme_limit == pytest.approx(1e3 * (10 + axle / 3e3), rel=1e-12)
        assert sum(x.q_force for x in w.wheels) == pytest.approx(axle, rel=1e-9)


def test_flange_contact_is_a_two_point_result():
    """On a 150 m curve the leading outer wheel touches its flange: two-point contact with a
    loaded tread, Y/Q with Nadal's and EN 14363's limits beside it."""
    st = contact_setup(articss.articulated(2), PAIR)
    res = curve_contact(None, 150, setup=st, cant_deficiency_m=0.1)
    assert res.equilibrium and res.flange_contact
    lead = res.wheelsets[0]
    outer = next(w for w in lead.wheels if w.outer)
    assert lead.flange_contact and outer.flange_contact and outer.two_point
    assert outer.flange_normal > 0 and outer.tread_normal > 0
    assert outer.flange_creep_force is not None
    assert 0 < outer.y_over_q < outer.nadal_limit
    assert outer.nadal_limit == pytest.approx(
        (math.tan(st.contact.flange_angle_rad[1]) - 0.3)
        / (1 + 0.3 * math.tan(st.contact.flange_angle_rad[1])))
    d = lead.to_dict()
    assert d["wheels"][1]["y_over_q_limit"] == Y_OVER_Q_LIMIT and "nadal_ok" in d["wheels"][1]
    assert res.to_dict()["model"] == "contact"


def test_curves_without_equilibrium_say_why():
    """A cone has no flange: on a tight curve its wheelsets leave the contact table, which is
    an explicit 'no equilibrium' result with its reason and no numbers."""
    table = contact_geometry(cone(0.05), crown(), inclination=0.0, roll=True)
    res = curve_contact(_linear_twin(table), 300, table, cant_deficiency_m=0.0)
    assert not res.equilibrium and res.wheelsets == () and res.q is None
    assert "no equilibrium" in res.reason and "contact table" in res.reason
    assert "\n" not in res.reason
    d = res.to_dict()
    assert d["equilibrium"] is False and d["wheelsets"] == [] and d["max_y_over_q"] is None


@pytest.mark.parametrize("kw, err, msg", [
    ({"radius_m": 20.0, "cant_deficiency_m": 0.0}, CurvingError, "below 50 m"),
    ({"radius_m": 600.0}, CurvingError, "give cant_deficiency_m"),
    ({"radius_m": 600.0, "cant_deficiency_m": 0.5}, CurvingError, "beyond"),
    ({"radius_m": 600.0, "cant_deficiency_m": 0.0, "direction": "up"}, CurvingError,
     "direction"),
])
def test_bad_curves_are_one_line_errors(setup3, kw, err, msg):
    with pytest.raises(err, match=msg) as e:
        curve_contact(None, setup=setup3, **kw)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("kw, msg", [
    ({"contact": "S1002/60E2/40"}, "60E2"),
    ({"contact": "S1002/60E1/7"}, "inclination"),
    ({"contact": PAIR, "law": "coulomb"}, "law must be one of"),
    ({"contact": PAIR, "mu": 1.5}, "mu must be"),
])
def test_bad_contacts_are_one_line_errors(kw, msg):
    with pytest.raises(ValueError, match=msg) as e:
        contact_setup(articss.articulated(1), **kw)
    assert "\n" not in str(e.value)
    with pytest.raises(TypeError, match="lateral model"):
        contact_setup(articss.vertical_model(articss.articulated(1)), PAIR)


def test_flange_limit_on_the_contact(setup3):
    """The smallest radius without flange contact: just above it no wheel touches its
    flange, just below one does."""
    lim = min_radius_no_flange_contact(setup3, cant_deficiency_m=0.1, tol=1e-3)
    assert lim.radius_m is not None and 100 < lim.radius_m < 1000
    above = curve_contact(None, lim.radius_m * 1.01, setup=setup3, cant_deficiency_m=0.1)
    below = curve_contact(None, lim.radius_m * 0.99, setup=setup3, cant_deficiency_m=0.1)
    assert not above.flange_contact
    assert below.flange_contact or not below.equilibrium
