"""Steady-state curving (articss.curving.steady, articss.curving.studies; docs/curving.md).

Analytic checks: a free wheelset's creep balance (pure rolling with the gravitational and
wheelset-roll correction), the classical rigid-bogie result, linearity in 1/R and
superposition with the cant deficiency, mirror symmetry, force balance and element
equilibrium (the reported J q deflections reproduce the assembled K).
"""

import math
import time
import warnings

import numpy as np
import pytest

import articss
from articss.curving.steady import (
    CANT_DEFICIENCY_MAX_M,
    CurvingError,
    G,
    _rigid,
    cant_deficiency,
    curve,
    curving_basis,
    min_radius_no_flange,
    prudhomme_limit,
)
from articss.curving.studies import (
    compare_conventional,
    curving_sweep,
    curving_tradeoff,
    equivalent_conventional,
)


@pytest.fixture(scope="module")
def model5():
    return articss.lateral_model(articss.articulated(5))


@pytest.fixture(scope="module")
def basis5(model5):
    return curving_basis(model5)


def _free_wheelset_model(**over):
    # "No suspension": primary springs ~4e6 times softer than the baseline, so the bodies
    # above follow the wheelsets without loading them; zero cant deficiency leaves the bodies
    # unloaded otherwise. The residual error is proportional to the residual stiffness
    # (measured: 2e-4, 2e-5, 2e-6 relative at 100, 10, 1 N/m).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", articss.parameters.ParameterScaleWarning)
        p = articss.load_parameters(k_px=1.0, k_py=1.0, k_pz=0.1, **over)
        return articss.lateral_model(articss.articulated(1, params=p))


def test_free_wheelset_rolls_at_the_pure_rolling_offset():
    """With f12 = f22 = 0 and no contact-angle or roll terms (delta = gamma = 0) the yaw
    balance -2 a f33 (lambda y / r0 + a kappa) = 0 gives exactly y = -a r0 / (lambda R)
    (toward the outer rail), and the lateral balance 2 f11 psi = 0 a radial wheelset."""
    m = _free_wheelset_model(f12=0.0, f22=0.0, delta=0.0, gamma=0.0)
    v = m.consist.trucks[0].values
    R = 1500.0
    res = curve(m, R, cant_deficiency_m=0.0)
    y0 = v["a"] * v["r0"] / (v["conicity"] * R)
    for w in res.wheelsets:
        # 1e-5: five times the measured effect of the residual primary springs (1 N/m)
        assert w.y_outward == pytest.approx(y0, rel=1e-5)
        assert w.y_rel == pytest.approx(-y0, rel=1e-5)
        assert abs(w.attack_angle) < 1e-5 * y0 / v["d_f"]
        # pure rolling: the longitudinal creepage a/R of a cylindrical wheelset cancelled
        assert max(abs(x) for x in w.creepage_long) < 1e-5 * v["a"] / R
        assert w.wear_number < 1e-8 * v["f33"] * (v["a"] / R) ** 2


def test_free_wheelset_with_gravitational_and_roll_correction():
    """The baseline contact (f12, delta = gamma = 0.025): the normal forces' lateral
    resultant -W (delta/a + Gamma/a) y (contact angle plus the wheelset roll Gamma y / a)
    and the spin creep shift the balance. Closed form of the 2x2 wheelset equations
    (docs/curving.md, "Single wheelset"):

        lateral: (2 f12 delta/(a r0) - W (delta + Gamma)/a) y + 2 f11 psi = 2 f12 kappa
        yaw:     (-2 a f33 lambda / r0 + 2 f22 delta/(a r0)) y - 2 f12 psi
                 = (2 a^2 f33 + 2 f22) kappa
    """
    m = _free_wheelset_model()
    v = m.consist.trucks[0].values
    a, r0, lam, d, g, W = (v[k] for k in ("a", "r0", "conicity", "delta", "gamma", "w_app"))
    f11, f12, f22, f33 = (v[k] for k in ("f11", "f12", "f22", "f33"))
    R = 1000.0
    k = 1.0 / R
    A = np.array([[2 * f12 * d / (a * r0) - W * (d + g) / a, 2 * f11],
                  [-2 * a * f33 * lam / r0 + 2 * f22 * d / (a * r0), -2 * f12]])
    y, psi = np.linalg.solve(A, [2 * f12 * k, (2 * a * a * f33 + 2 * f22) * k])
    res = curve(m, R, cant_deficiency_m=0.0)
    for w in res.wheelsets:
        assert w.y_rel == pytest.approx(y, rel=1e-4)
        # psi is a small difference of spin and gravitational terms (1e-6 rad): compare on
        # the scale of attack angles, d/R, at the residual springs' 1e-5
        assert w.yaw_rel == pytest.approx(psi, abs=1e-5 * v["d_f"] / R)
    # the correction is small: the offset stays within 0.1 % of pure rolling
    assert abs(y) == pytest.approx(a * r0 / (lam * R), rel=1e-3)


def test_rigid_bogie_classical_result():
    """A conventional two-axle truck with stiff primary yaw on a curve at balanced cant.

    Closed form (Wickens, "Fundamentals of Rail Vehicle Dynamics: Guidance and Stability",
    2003, steady curving of a rigid bogie; the same result as Boocock, "Steady-state motion
    of railway vehicles on curved track", J. Mech. Eng. Sci. 11 (1969)): with Kalker's f11,
    f33, no spin
    or gravitational stiffness, semi-wheelbase b, both wheelsets yaw with the frame, so the
    angle of attack is +b/R on the leading and -b/R on the trailing wheelset, and the frame
    sits outward by

        y = (r0 / (lambda R)) (a + f11 b^2 / (a f33)).

    The body has no yaw stiffness to the truck (k_yaw = 0) and the cant deficiency is 0, so
    the secondary carries no force and each truck is an isolated bogie."""
    over = {"k_px": 6.8e10, "k_py": 3.92e10, "delta": 0.0, "gamma": 0.0, "f12": 0.0,
            "conventional.k_yaw": 0.0}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", articss.parameters.ParameterScaleWarning)
        p = articss.load_parameters(overrides=over)
    m = articss.lateral_model(articss.mixed(["conventional"], params=p))
    R = 1200.0
    res = curve(m, R, cant_deficiency_m=0.0)
    v = m.consist.trucks[0].values
    b = v["d_f"]
    y = v["r0"] / (v["conicity"] * R) * (v["a"] + v["f11"] * b * b / (v["a"] * v["f33"]))
    # primary stiffness 1e4 times the baseline: the frame's yaw compliance against the creep
    # moments (~1e7 N m/rad vs 1.2e14) leaves ~1e-5 relative
    for w in res.wheelsets:
        assert w.y_outward == pytest.approx(y, rel=1e-4)
        lead = w.name.endswith("ws1")
        assert w.attack_angle == pytest.approx(b / R if lead else -b / R, rel=1e-4)
    # the rigid bogie needs a much larger offset than pure rolling (f11 b^2 / (a f33) > a)
    assert y > 2 * v["a"] * v["r0"] / (v["conicity"] * R)


@pytest.mark.parametrize("R", [800.0, 3000.0])
def test_every_output_scales_with_curvature(model5, basis5, R):
    """Zero cant deficiency: the forcing is kappa F_kappa, so every linear output doubles
    when the radius halves; the wear number (creepage x force) grows 4 times."""
    r1 = curve(model5, R, cant_deficiency_m=0.0, basis=basis5)
    r2 = curve(model5, R / 2, cant_deficiency_m=0.0, basis=basis5)
    np.testing.assert_allclose(r2.q, 2 * r1.q, rtol=1e-10, atol=1e-15)
    for w1, w2 in zip(r1.wheelsets, r2.wheelsets, strict=True):
        for key in ("y_rel", "attack_angle", "creep_lateral", "rail_lateral",
                    "track_shift_force", "creepage_spin"):
            assert getattr(w2, key) == pytest.approx(2 * getattr(w1, key), rel=1e-9,
                                                     abs=1e-12)
        assert w2.force_long == pytest.approx([2 * f for f in w1.force_long], rel=1e-9)
        assert w2.wear_number == pytest.approx(4 * w1.wear_number, rel=1e-9)
    for e1, e2 in zip(r1.elements, r2.elements, strict=True):
        assert e2.deflection == pytest.approx(2 * e1.deflection, rel=1e-9, abs=1e-15)


def test_cant_deficiency_and_curvature_superpose(model5, basis5):
    hd = 0.08
    a = curve(model5, 2500, cant_deficiency_m=hd, basis=basis5)
    b = curve(model5, 2500, cant_deficiency_m=0.0, basis=basis5)
    c = curve(model5, 6000, cant_deficiency_m=hd, basis=basis5)
    d = curve(model5, 6000, cant_deficiency_m=0.0, basis=basis5)
    np.testing.assert_allclose(a.q - b.q, c.q - d.q, rtol=1e-9, atol=1e-14)
    # and the cant-deficiency part is the inertial load alone: linear in h_d
    e = curve(model5, 6000, cant_deficiency_m=2 * hd, basis=basis5)
    np.testing.assert_allclose(e.q - d.q, 2 * (c.q - d.q), rtol=1e-9, atol=1e-14)


def test_speed_enters_only_through_the_cant_deficiency(model5, basis5):
    """Creep forces follow creepages; the damper terms of the forcing vanish (yaw dampers do
    nothing in steady state)."""
    scale = np.abs(basis5.forcing["kappa"]).max()
    assert np.abs(basis5.forcing["damp"]).max() < 1e-12 * scale
    # eq. 2-7's one-sided gyroscopic term acts on y' only, which is zero in steady curving
    report = articss.lateral_model(articss.articulated(5), gyroscopic="report")
    br = curving_basis(report)
    a = curve(report, 3000, cant_deficiency_m=0.05, speed=40.0, basis=br)
    b = curve(report, 3000, cant_deficiency_m=0.05, speed=90.0, basis=br)
    c = curve(report, 3000, cant_deficiency_m=0.05, basis=br)
    np.testing.assert_allclose(a.q, b.q, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(a.q, c.q, rtol=1e-9, atol=1e-15)


def test_complete_gyroscopic_roll_moment_adds_kappa_v_squared(model5, basis5):
    """The default complete form's partner term: the spinning wheelset yawing at V/R feels
    the roll moment I_wy (V/r0)(V/R), mapped to y_w by Gamma/a: a forcing in kappa V^2."""
    R, hd = 3000.0, 0.05
    c = curve(model5, R, cant_deficiency_m=hd, basis=basis5)
    assert any("speed not given" in n for n in c.notes)
    d = {V: curve(model5, R, cant_deficiency_m=hd, speed=V, basis=basis5).q - c.q
         for V in (40.0, 80.0)}
    np.testing.assert_allclose(d[80.0], 4.0 * d[40.0], rtol=1e-9, atol=1e-16)
    p = model5.consist.params
    g = p["i_wy"] * p["gamma"] / (p["a"] * p["r0"])  # N s/m per (m/s): C2[y, psi] / V
    f = basis5.forcing["gyro"]
    ys = [model5.dof_index(w + ".y") for w in ("truck1.ws1", "truck3.ws2")]
    np.testing.assert_allclose(np.abs(f[ys]), g, rtol=1e-9)
    # and it is small: at 80 m/s on 3 km under 1 % of the largest coordinate
    assert np.abs(d[80.0]).max() < 0.01 * np.abs(c.q).max()


def test_speed_and_cant_give_the_cant_deficiency(model5, basis5):
    V, h, R = 250 / 3.6, 0.12, 4000.0
    hd = cant_deficiency(R, V, h, 1.5)
    assert hd == pytest.approx(1.5 * V * V / (G * R) - h)
    a = curve(model5, R, speed=V, cant_m=h, basis=basis5)
    b = curve(model5, R, cant_deficiency_m=hd, speed=V, basis=basis5)
    assert a.cant_deficiency_m == pytest.approx(hd)
    assert a.accel == pytest.approx(V * V / R - G * h / 1.5)
    np.testing.assert_allclose(a.q, b.q, rtol=1e-9, atol=1e-15)


def test_left_hand_curve_mirrors_right_hand():
    m = articss.lateral_model(articss.mixed(["conventional", 3, "conventional"]))
    bs = curving_basis(m)
    left = curve(m, 3000, cant_deficiency_m=0.07, direction="left", basis=bs)
    right = curve(m, 3000, cant_deficiency_m=0.07, direction="right", basis=bs)
    np.testing.assert_allclose(left.q, -right.q, rtol=1e-12, atol=1e-16)
    for wl, wr in zip(left.wheelsets, right.wheelsets, strict=True):
        assert wl.y_outward == pytest.approx(wr.y_outward, rel=1e-12)
        assert wl.attack_angle == pytest.approx(wr.attack_angle, rel=1e-12)
        assert wl.wear_number == pytest.approx(wr.wear_number, rel=1e-12)
        assert wl.rail_lateral == pytest.approx(-wr.rail_lateral, rel=1e-12)
        # the mirror swaps the wheels (inner stays inner); x is not mirrored
        assert wl.force_long == pytest.approx(wr.force_long[::-1], rel=1e-12)
    lim_l = min_radius_no_flange(m, cant_deficiency_m=0.07, basis=bs)
    lim_r = min_radius_no_flange(m, cant_deficiency_m=0.07, direction="right", basis=bs)
    assert lim_l.radius_m == pytest.approx(lim_r.radius_m, rel=1e-12)


def test_track_shifting_forces_balance_the_inertial_loads(model5, basis5):
    """Sum of the axles' forces on the track = total mass x unbalanced acceleration, outward
    (and zero at balanced cant): the whole consist's lateral equilibrium."""
    res = curve(model5, 2000, cant_deficiency_m=0.1, basis=basis5)
    lat = np.array([1.0 if lab.endswith(".y") else 0.0 for lab in model5.dof_labels])
    # the physical masses: the complete gyroscopic form's M also holds the wheelset roll
    # inertia I_wx (Gamma/a)^2 on y_w, which carries no load in steady curving; eq. 2-7's
    # form has the masses alone
    plain = articss.lateral_model(model5.consist, gyroscopic="report")
    mass = lat @ plain.M @ lat
    total = sum(w.track_shift_force for w in res.wheelsets)
    assert total == pytest.approx(-mass * res.accel, rel=1e-9)  # left curve: outward is -y
    zero = curve(model5, 2000, cant_deficiency_m=0.0, basis=basis5)
    assert abs(sum(w.track_shift_force for w in zero.wheelsets)) < 1e-9 * mass * G


def test_element_forces_reproduce_the_assembled_equilibrium(model5, basis5):
    """J^T k J: the element deflections evaluated in their own tangent frames, times their
    stiffnesses, balance each truck frame laterally against its inertial load."""
    res = curve(model5, 2000, cant_deficiency_m=0.1, basis=basis5)
    for t in model5.consist.trucks:
        forces = [res.element(f"{t.name}.primary_lateral_ws{k}").force for k in (1, 2)]
        forces.append(res.element(f"{t.name}.lateral").force)
        # each deflection row has +1 on the truck point: the force on the truck is -k d
        assert sum(forces) == pytest.approx(-t.values["m_t"] * res.accel, rel=1e-6)


def test_primary_yaw_geometry_of_a_stiff_truck():
    """A stiff primary keeps wheelsets parallel to the frame: the primary yaw deflection is
    the curve's heading difference kappa d between wheelset and truck centre, opposite at
    the two wheelsets (the offset the curve imposes on the element)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", articss.parameters.ParameterScaleWarning)
        p = articss.load_parameters(k_px=6.8e10)
    m = articss.lateral_model(articss.articulated(2, params=p))
    R = 2000.0
    res = curve(m, R, cant_deficiency_m=0.0)
    d = m.consist.trucks[1].values["d_f"]
    psi_t = res.q[m.dof_index("truck2.yaw")]
    for k, sgn in ((1, -1.0), (2, 1.0)):
        # the element deflection is the relative yaws plus the curve's heading difference
        # between the wheelset and the truck centre (the offset the curve imposes) ...
        rel = res.wheelset(f"truck2.ws{k}").yaw_rel - psi_t
        defl = res.element(f"truck2.primary_yaw_ws{k}").deflection
        assert defl == pytest.approx(rel - sgn * d / R, rel=1e-9, abs=1e-15)
        # ... and a stiff primary (1e4 x baseline) leaves almost none of it
        assert abs(defl) < 1e-3 * d / R


def test_creep_forces_equal_the_models_outputs(model5, basis5):
    """The per-wheelset creep and rail forces equal the model's own outputs
    ``truckK.wsJ.creep_y`` / ``rail_y`` evaluated on the curve (local tangent frame)."""
    res = curve(model5, 2500, cant_deficiency_m=0.05, basis=basis5)
    kappa = 1 / 2500.0
    n = model5.n_dof
    for w in res.wheelsets[:4]:
        origin = basis5.s[model5.dof_index(f"{w.name}.y")]
        terms = model5.outputs.terms([f"{w.name}.creep_y", f"{w.name}.rail_y"], speed=1.0)
        g0 = kappa * _rigid(basis5.kinds, basis5.s - origin, 0)
        g1 = kappa * _rigid(basis5.kinds, basis5.s - origin, 1)
        t0 = kappa * _rigid(basis5.kinds_track, basis5.s_track - origin, 0)
        t1 = kappa * _rigid(basis5.kinds_track, basis5.s_track - origin, 1)
        vals = (terms.Q[0] @ (res.q + g0) + terms.Q[1] @ g1 + terms.W[0] @ t0
                + terms.W[1] @ t1)
        assert vals[0] == pytest.approx(w.creep_lateral, rel=1e-9, abs=1e-6)
        assert vals[1] == pytest.approx(w.rail_lateral, rel=1e-9, abs=1e-6)
        assert n == len(res.q)


def test_flange_contact_is_flagged_never_silently_valid(model5, basis5):
    res = curve(model5, 1000, cant_deficiency_m=0.1, basis=basis5)
    assert res.flange_contact and not res.linear_valid
    assert any("flange contact" in n for n in res.notes)
    assert all(w.flange_contact == (abs(w.y_rel) > res.flange_clearance)
               for w in res.wheelsets)
    d = res.to_dict()
    assert d["linear_valid"] is False and d["flange_contact"] is True
    ok = curve(model5, 20000, cant_deficiency_m=0.0, basis=basis5)
    assert ok.linear_valid


@pytest.mark.parametrize("kw", [{"cant_deficiency_m": 0.06},
                                {"speed": 250 / 3.6, "cant_m": 0.1}],
                         ids=["fixed-deficiency", "speed-and-cant"])
def test_min_radius_is_where_the_first_wheelset_reaches_the_flange(model5, basis5, kw):
    lim = min_radius_no_flange(model5, basis=basis5, **kw)
    assert lim.radius_m is not None
    at = curve(model5, lim.radius_m, basis=basis5, **kw)
    assert at.max_y == pytest.approx(at.flange_clearance, rel=1e-9)
    assert max(at.wheelsets, key=lambda w: abs(w.y_rel)).name == lim.wheelset
    assert curve(model5, lim.radius_m * 1.001, basis=basis5, **kw).linear_valid
    assert not curve(model5, lim.radius_m * 0.999, basis=basis5, **kw).linear_valid
    if "speed" in kw:
        assert lim.cant_deficiency_m == pytest.approx(at.cant_deficiency_m)


def test_min_radius_scales_with_clearance_at_balanced_cant():
    """At zero cant deficiency y is proportional to 1/R: doubling the clearance halves the
    smallest radius."""
    c1 = articss.lateral_model(articss.articulated(3))
    p = articss.load_parameters(flange_clearance=2 * c1.consist.params["flange_clearance"])
    c2 = articss.lateral_model(articss.articulated(3, params=p))
    r1 = min_radius_no_flange(c1, cant_deficiency_m=0.0).radius_m
    r2 = min_radius_no_flange(c2, cant_deficiency_m=0.0).radius_m
    assert r2 == pytest.approx(r1 / 2, rel=1e-12)


def test_min_radius_none_when_the_deficiency_alone_reaches_the_flange():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", articss.parameters.ParameterScaleWarning)
        p = articss.load_parameters(flange_clearance=1e-4)
    m = articss.lateral_model(articss.articulated(2, params=p))
    lim = min_radius_no_flange(m, cant_deficiency_m=CANT_DEFICIENCY_MAX_M)
    assert lim.radius_m is None


@pytest.mark.parametrize("kw, msg", [
    ({"radius_m": 0.0, "cant_deficiency_m": 0.0}, "radius"),
    ({"radius_m": -100.0, "cant_deficiency_m": 0.0}, "radius"),
    ({"radius_m": float("nan"), "cant_deficiency_m": 0.0}, "radius"),
    ({"radius_m": "abc", "cant_deficiency_m": 0.0}, "radius"),
    ({"radius_m": True, "cant_deficiency_m": 0.0}, "radius"),
    ({"radius_m": 20.0, "cant_deficiency_m": 0.0}, "below"),
    ({"radius_m": 2000.0}, "give cant_deficiency_m"),
    ({"radius_m": 2000.0, "speed": 50.0}, "give cant_deficiency_m"),
    ({"radius_m": 2000.0, "cant_m": 0.1}, "give cant_deficiency_m"),
    ({"radius_m": 2000.0, "cant_m": 0.1, "speed": 50.0, "cant_deficiency_m": 0.0}, "not both"),
    ({"radius_m": 2000.0, "cant_deficiency_m": 0.5}, "beyond"),
    ({"radius_m": 2000.0, "speed": 300 / 3.6, "cant_m": 0.0}, "beyond"),
    ({"radius_m": 2000.0, "speed": 50.0, "cant_m": 0.25}, "cant must be"),
    ({"radius_m": 2000.0, "speed": -5.0, "cant_m": 0.1}, "speed"),
    ({"radius_m": 2000.0, "cant_deficiency_m": float("inf")}, "finite"),
    ({"radius_m": 2000.0, "cant_deficiency_m": 0.0, "direction": "up"}, "direction"),
], ids=lambda x: str(x) if isinstance(x, str) else None)
def test_bad_inputs_are_one_line_errors(model5, basis5, kw, msg):
    kw = dict(kw)
    r = kw.pop("radius_m")
    with pytest.raises(CurvingError, match=msg) as err:
        curve(model5, r, basis=basis5, **kw)
    assert "\n" not in str(err.value)


def test_curving_needs_a_lateral_model():
    with pytest.raises(TypeError, match="lateral model"):
        curve(articss.vertical_model(articss.articulated(2)), 2000, cant_deficiency_m=0.0)


def test_prudhomme_limit():
    assert prudhomme_limit(170e3) == pytest.approx(1e3 * (10 + 170 / 3))


def test_two_hundred_cars_sparse_solve():
    """The solve is sparse and every row is taken in its own tangent frame: in a 200-car
    train (4.3 km of curve) inner trucks 2 km apart have the same state to round-off, and
    that of the middle of a 21-car set (end effects decay over a few cars)."""
    t0 = time.perf_counter()
    long = curve(articss.articulated(200), 5000, cant_deficiency_m=0.03)
    elapsed = time.perf_counter() - t0
    a, b = long.wheelset("truck50.ws1"), long.wheelset("truck150.ws1")
    assert a.y_rel == pytest.approx(b.y_rel, rel=1e-12)
    assert a.attack_angle == pytest.approx(b.attack_angle, rel=1e-10)
    short = curve(articss.articulated(21), 5000, cant_deficiency_m=0.03)
    w = short.wheelset("truck11.ws1")
    # measured: 3e-8 and 2e-5 relative (the 21-car set's middle still feels its ends)
    assert a.y_rel == pytest.approx(w.y_rel, rel=1e-6)
    assert a.attack_angle == pytest.approx(w.attack_angle, rel=1e-4)
    assert elapsed < 60.0  # measured 0.5 s


def test_result_plot_and_dict(model5, basis5):
    import control

    res = curve(model5, 5000, cant_deficiency_m=0.05, speed=70.0, basis=basis5)
    cp = res.plot()
    assert isinstance(cp, control.ControlPlot)
    assert "mm" in cp.axes[0, 0].get_ylabel() and "(m)" in cp.axes[2, 0].get_xlabel()
    d = res.to_dict()
    assert len(d["wheelsets"]) == 12 and d["speed_m_s"] == 70.0
    assert {e["kind"] for e in d["elements"]} >= {"primary", "secondary", "body"}
    import json

    json.dumps(d)


def test_sweep_matches_single_curves(model5):
    sw = curving_sweep(model5, [3000.0, 6000.0, 12000.0], [0.0, 0.1])
    one = curve(model5, 6000.0, cant_deficiency_m=0.1)
    assert sw.max_y[1, 1] == pytest.approx(one.max_y, rel=1e-12)
    assert sw.max_attack[1, 1] == pytest.approx(one.max_attack, rel=1e-12)
    assert sw.valid[1, 1] == one.linear_valid
    lim = min_radius_no_flange(model5, cant_deficiency_m=0.1)
    assert sw.min_radius_m[1] == pytest.approx(lim.radius_m)
    import control

    cp = sw.plot()
    assert isinstance(cp, control.ControlPlot)
    assert cp.axes.shape == (2, 2) and "radius (m)" in cp.axes[1, 0].get_xlabel()


def test_equivalent_conventional_consist():
    c = articss.articulated(5)
    conv = equivalent_conventional(c)
    assert conv.n_cars == c.n_cars and all(x.kind == "conventional" for x in conv.cars)
    cmp = compare_conventional(c, radius_m=9000.0, cant_deficiency_m=0.0, vmax_kmh=500.0)
    eq = cmp.equivalence
    assert eq["conventional"]["length_m"] == pytest.approx(eq["articulated"]["length_m"])
    assert eq["conventional"]["mass_per_axle_kg"] == pytest.approx(
        eq["articulated"]["mass_per_axle_kg"])
    assert eq["conventional"]["w_app_n"] == eq["articulated"]["w_app_n"]
    assert eq["conventional"]["axles"] == 4 * c.n_cars
    s = cmp.summary()
    assert set(s) == {"articulated", "conventional"}
    assert all(math.isfinite(v["critical_kmh"]) for v in s.values())


def test_tradeoff_grid_and_pareto_front():
    c = articss.articulated(3)
    p = c.params
    tr = curving_tradeoff(c, [0.3 * p["k_px"], p["k_px"]], [0.0, 4 * p["k_jtm"]],
                          radius_m=12000.0, cant_deficiency_m=0.0, n_jobs=1, vmax_kmh=500.0)
    assert tr.critical_kmh.shape == (2, 2)
    pts = tr.points("all")
    front = tr.points()
    assert front
    for f in front:  # nobody beats a front point in both criteria
        assert not any(q["critical_kmh"] >= f["critical_kmh"] and q["max_attack"] <
                       f["max_attack"] and q["valid"] for q in pts)
    # softer primary yaw: lower attack angle (more radial wheelsets)
    assert tr.max_attack[0].max() < tr.max_attack[1].min()
    import control

    from articss.studies.tradeoff import Tradeoff, pareto_front

    cp = tr.plot()
    assert isinstance(cp, control.ControlPlot)
    assert "critical speed (km/h)" == cp.axes[0, 0].get_ylabel()
    assert cp.axes[0, 0].get_xlabel() == ("largest angle of attack (mrad) at R = 12000 m, "
                                          "h_d = 0 mm")
    assert tr.to_dict()["criterion"] == "attack"
    # the one trade-off type: the study's names are views of its grid and data
    assert isinstance(tr, Tradeoff) and tr.criteria == ("critical_kmh", "max_attack")
    assert tr.k_px is tr.values[0] and tr.k_yaw is tr.values[1]
    assert tr.max_wear is tr.data["max_wear"] and tr.critical_kmh is tr.data["critical_kmh"]
    assert tr.pareto == pareto_front(tr.critical_kmh, tr.max_attack, tr.valid)
    assert set(pts[0]) == {"k_px", "k_yaw", "critical_kmh", "max_attack", "max_wear", "valid"}
    assert isinstance(pts[0]["valid"], bool)
    assert tr.extremes()["curving"]["max_attack"] == min(p["max_attack"] for p in front)
    with pytest.raises(ValueError, match="criterion"):
        curving_tradeoff(c, criterion="noise")


def test_check_curve_validates_without_assembling():
    from articss.curving.steady import check_curve

    assert check_curve(2000, cant_deficiency_m=0.05) == (2000.0, None, None, 0.05)
    r, v, h, hd = check_curve(4000, speed=250 / 3.6, cant_m=0.12)
    assert hd == pytest.approx(cant_deficiency(4000, 250 / 3.6, 0.12, 1.5))
    for bad in ({"cant_deficiency_m": 0.5}, {}, {"speed": 50.0}):
        with pytest.raises(CurvingError):
            check_curve(2000, **bad)
    with pytest.raises(CurvingError, match="radius"):
        curving_tradeoff(articss.articulated(3), radius_m=-1.0)
