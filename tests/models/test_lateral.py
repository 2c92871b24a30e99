"""Lateral model: assembly checked against the report's explicit equations (§2.2)."""

import numpy as np
import pytest

import articss
from articss.models.lateral import LateralOptions


@pytest.mark.parametrize("n", [1, 2, 5, 10])
@pytest.mark.parametrize("model", ["II", "I"])
def test_dof_count_and_labels(n, model):
    m = articss.lateral_model(articss.articulated(n, model))
    assert m.n_dof == 9 * n + 8
    assert len(set(m.dof_labels)) == m.n_dof


def test_table_2_1_order(baseline_lateral):
    lab = baseline_lateral.dof_labels
    assert len(lab) == 98
    assert lab[:7] == ("truck1.ws1.y", "truck1.ws1.yaw", "truck1.ws2.y", "truck1.ws2.yaw",
                       "truck1.y", "truck1.yaw", "truck1.roll")
    assert lab[77] == "joint1.y" and lab[87] == "joint11.y"  # report Y78..Y88
    assert lab[88] == "car1.roll" and lab[97] == "car10.roll"  # report Y89..Y98


def test_mass_spd_and_structural_symmetry(baseline_lateral):
    m = baseline_lateral
    assert np.allclose(m.M, m.M.T)
    assert np.linalg.eigvalsh(m.M).min() > 0
    assert np.allclose(m.C0, m.C0.T)  # suspension dampers only


@pytest.fixture(scope="module")
def eq(baseline_lateral, baseline_params):
    """Helpers to read matrix entries by label."""
    m = baseline_lateral

    def entry(mat, row, col):
        return getattr(m, mat)[m.dof_index(row), m.dof_index(col)]

    return entry, baseline_params


def test_wheelset_equation_2_7(eq):
    """Wheelset rows of an inner truck vs eq. 2-7 (yaw creep with the factor a restored)."""
    e, p = eq
    w = "truck5.ws1"
    # the default (complete) gyroscopic form adds the roll inertia through phi = Gamma y / a
    # (gyroscopic="report", eq. 2-7 as printed, leaves m_w: test_report_gyroscopic_form...)
    assert e("M", f"{w}.y", f"{w}.y") == pytest.approx(p.m_w + p.i_wx * (p.gamma / p.a) ** 2)
    assert e("M", f"{w}.yaw", f"{w}.yaw") == pytest.approx(p.i_wz)
    # lateral: -2 f11/V (y' + r0 phi' - V psi), phi = Gamma y / a
    assert e("C1", f"{w}.y", f"{w}.y") == pytest.approx(2 * p.f11 * (1 + p.r0 * p.gamma / p.a))
    assert e("K", f"{w}.y", f"{w}.yaw") == pytest.approx(-2 * p.f11)
    assert e("C1", f"{w}.y", f"{w}.yaw") == pytest.approx(2 * p.f12)
    # yaw: -2 a^2 f33/V psi' - 2 a f33 lambda y / r0 - 2 kpx b^2 (psi - psi_t) ...
    assert e("C1", f"{w}.yaw", f"{w}.yaw") == pytest.approx(2 * p.a**2 * p.f33 + 2 * p.f22)
    assert e("K", f"{w}.yaw", f"{w}.y") == pytest.approx(2 * p.a * p.f33 * p.conicity / p.r0)
    assert e("C2", f"{w}.yaw", f"{w}.y") == pytest.approx(p.i_wy * p.gamma / (p.a * p.r0))
    assert e("C2", f"{w}.y", f"{w}.yaw") == pytest.approx(-p.i_wy * p.gamma / (p.a * p.r0))
    assert e("K", f"{w}.yaw", "truck5.yaw") == pytest.approx(-2 * p.k_px * p.b**2)
    assert e("C0", f"{w}.yaw", "truck5.yaw") == pytest.approx(-2 * p.c_px * p.b**2)
    # primary lateral, per axle box (two per wheelset), acting at h4 below the truck cg
    assert e("K", f"{w}.y", "truck5.y") == pytest.approx(-2 * p.k_py)
    assert e("K", f"{w}.y", "truck5.yaw") == pytest.approx(-2 * p.k_py * p.d_f)
    assert e("K", f"{w}.y", "truck5.roll") == pytest.approx(
        -2 * p.k_py * p.h4 - 2 * p.k_pz * p.b**2 * p.gamma / p.a
    )


def test_wheelset_yaw_creep_printed_option(baseline_consist, baseline_params):
    p = baseline_params
    m = articss.lateral_model(baseline_consist, yaw_creep="printed")
    i, j = m.dof_index("truck5.ws1.yaw"), m.dof_index("truck5.ws1.y")
    assert m.K[i, j] == pytest.approx(2 * p.f33 * p.conicity / p.r0)


def test_truck_equations_2_12(eq):
    """Truck lateral, yaw and roll rows vs eq. 2-12 (signs and factors as decided)."""
    e, p = eq
    t = "truck5"
    L = p.s_f + p.s_r
    # lateral
    assert e("K", f"{t}.y", f"{t}.y") == pytest.approx(p.k_sy + 4 * p.k_py)
    assert e("K", f"{t}.y", "joint5.y") == pytest.approx(-p.k_sy)
    assert e("K", f"{t}.y", f"{t}.roll") == pytest.approx(-p.k_sy * p.h3 + 4 * p.k_py * p.h4)
    assert e("K", f"{t}.y", f"{t}.ws1.y") == pytest.approx(-2 * p.k_py)
    assert e("C0", f"{t}.y", f"{t}.y") == pytest.approx(p.c_sy + 4 * p.c_py)
    # yaw
    assert e("M", f"{t}.yaw", f"{t}.yaw") == pytest.approx(p.i_tz)
    assert e("K", f"{t}.yaw", f"{t}.yaw") == pytest.approx(
        4 * p.k_px * p.b**2 + 2 * p.k_py * (p.d_f**2 + p.d_r**2) + p.k_jtf + p.k_jtm
    )
    assert e("K", f"{t}.yaw", f"{t}.ws1.y") == pytest.approx(-2 * p.k_py * p.d_f)
    assert e("K", f"{t}.yaw", f"{t}.ws2.y") == pytest.approx(2 * p.k_py * p.d_r)
    # car yaw psi_c = (Y_i - Y_i+1)/L enters through k_jtf (car 4, rear) and k_jtm (car 5)
    assert e("K", f"{t}.yaw", "joint4.y") == pytest.approx(-p.k_jtf / L)
    assert e("K", f"{t}.yaw", "joint5.y") == pytest.approx(p.k_jtf / L - p.k_jtm / L)
    assert e("K", f"{t}.yaw", "joint6.y") == pytest.approx(p.k_jtm / L)
    assert e("C0", f"{t}.yaw", "joint6.y") == pytest.approx(p.c_jtm / L)
    # roll (the report's sign of the secondary roll term is corrected: it restores)
    assert e("M", f"{t}.roll", f"{t}.roll") == pytest.approx(p.i_tx)
    k_roll = 4 * p.k_py * p.h4**2 + 4 * p.k_pz * p.b**2 + 4 * p.k_sz * p.p**2
    k_roll += p.k_sy * p.h3**2  # joint lateral force at h3: omitted in eq. 2-12, kept here
    assert e("K", f"{t}.roll", f"{t}.roll") == pytest.approx(k_roll)
    assert e("K", f"{t}.roll", "car5.roll") == pytest.approx(-2 * p.k_sz * p.p**2)
    assert e("K", f"{t}.roll", f"{t}.ws1.y") == pytest.approx(
        -2 * p.k_py * p.h4 - 2 * p.k_pz * p.b**2 * p.gamma / p.a
    )


def test_joint_equations_2_16_to_2_24(eq):
    """Joint rows: generalised inertia (eq. 2-16..2-19) and forces (eq. 2-20..2-23)."""
    e, p = eq
    L = p.s_f + p.s_r
    mc, icz = p.m_c, p.i_cz
    # Inertia: consistent virtual work gives +I_cz/L^2 from both cars (eq. 2-16 prints -).
    assert e("M", "joint5.y", "joint5.y") == pytest.approx(
        p.m_j + mc * (p.s_r**2 + p.s_f**2) / L**2 + 2 * icz / L**2
    )
    assert e("M", "joint5.y", "joint6.y") == pytest.approx(mc * p.s_r * p.s_f / L**2 - icz / L**2)
    assert e("M", "joint5.y", "joint7.y") == 0.0
    # Forces: joint-truck lateral (eq. 2-22) and the car yaw springs to trucks 4..6
    k_jt = p.k_jtm + p.k_jtf
    assert e("K", "joint5.y", "joint5.y") == pytest.approx(p.k_sy + 2 * k_jt / L**2)
    assert e("K", "joint5.y", "joint6.y") == pytest.approx(-k_jt / L**2)
    assert e("K", "joint5.y", "truck5.y") == pytest.approx(-p.k_sy)
    assert e("K", "joint5.y", "truck5.roll") == pytest.approx(p.k_sy * p.h3)
    # eq. 2-20: -k_jtm/L (psi_c5 - psi_t5) - k_jtf/L (psi_c5 - psi_t6), psi_c5 = (Y5 - Y6)/L
    assert e("K", "joint5.y", "truck6.yaw") == pytest.approx(-p.k_jtf / L)
    assert e("K", "joint5.y", "truck5.yaw") == pytest.approx(-p.k_jtm / L + p.k_jtf / L)
    assert e("K", "joint5.y", "truck4.yaw") == pytest.approx(p.k_jtm / L)


def test_inter_car_yaw_stiffness_eq_2_20(baseline_consist):
    k = 1.0e6
    m = articss.lateral_model(articss.articulated(10, params=articss.load_parameters(k_cz=k)))
    m0 = articss.lateral_model(baseline_consist)
    L = 21.6
    d = m.K - m0.K
    i = m.dof_index
    # psi_4 - psi_5 = (Y4 - 2 Y5 + Y6)/L: coefficient on joint 5 of the joint-5 row is 4k/L^2
    assert d[i("joint5.y"), i("joint5.y")] == pytest.approx(4 * k / L**2 + 1 * k / L**2 * 2)
    assert d[i("joint5.y"), i("joint7.y")] == pytest.approx(k / L**2)


def test_car_roll_equation_2_25(eq):
    e, p = eq
    assert e("M", "car5.roll", "car5.roll") == pytest.approx(p.i_cx)
    assert e("K", "car5.roll", "car5.roll") == pytest.approx(4 * p.k_sz * p.p**2 + 4 * p.k_cx)
    assert e("K", "car5.roll", "truck5.roll") == pytest.approx(-2 * p.k_sz * p.p**2)
    assert e("C0", "car5.roll", "truck6.roll") == pytest.approx(-2 * p.c_sz * p.p**2)


def test_options_change_only_their_terms(baseline_consist):
    m0 = articss.lateral_model(baseline_consist)
    m2 = articss.lateral_model(baseline_consist, c_sy_factor=2.0)
    i = m0.dof_index("truck5.y")
    assert m2.C0[i, i] - m0.C0[i, i] == pytest.approx(baseline_consist.truck(5).values["c_sy"])
    mr = articss.lateral_model(baseline_consist, wheelset_roll="report")
    assert not np.allclose(mr.K, mr.K.T) and np.allclose(mr.M, m0.M)
    with pytest.raises(ValueError):
        LateralOptions(yaw_creep="typo")
    with pytest.raises(TypeError):
        articss.lateral_model(baseline_consist, LateralOptions(), gyroscopic=False)


def test_no_creep_means_no_instability():
    p = articss.load_parameters(f11=0.0, f12=0.0, f22=0.0, f33=0.0)
    m = articss.lateral_model(articss.articulated(5, params=p))
    for v in (10.0, 100.0):
        ev = np.linalg.eigvals(m.state_matrix(v))
        assert ev.real.max() < 1e-6 * np.abs(ev).max()


def _mirror(consist, model):
    """Permutation/sign matrix taking each coordinate to its front/back mirror image."""
    n = model.n_dof
    P = np.zeros((n, n))
    nt, nj = len(consist.trucks), len(consist.joints)
    for lab in model.dof_labels:
        parts = lab.split(".")
        name, rest = parts[0], parts[1:]
        if name.startswith("truck"):
            k = int(name[5:])
            new = f"truck{nt + 1 - k}"
            if rest[0] in ("ws1", "ws2"):
                rest = ["ws2" if rest[0] == "ws1" else "ws1", rest[1]]
        elif name.startswith("joint"):
            new = f"joint{nj + 1 - int(name[5:])}"
        else:
            new = f"car{consist.n_cars + 1 - int(name[3:])}"
        sign = -1.0 if rest[-1] == "yaw" else 1.0
        P[model.dof_index(".".join([new, *rest])), model.dof_index(lab)] = sign
    return P


@pytest.mark.parametrize("model", ["I", "II"])
def test_symmetric_consist_has_mirror_symmetric_structure(model):
    """Front/back-symmetric consist: suspension and inertia are invariant under the mirror map,
    so without creep the spectrum is mirror symmetric and every mode is even or odd."""
    c = articss.articulated(4, model)
    m = articss.lateral_model(c)
    P = _mirror(c, m)
    for mat in (m.M, m.C0):
        assert np.allclose(P.T @ mat @ P, mat)
    # suspension stiffness (creep removed) is mirror invariant too
    p0 = articss.load_parameters(f11=0.0, f12=0.0, f22=0.0, f33=0.0, w_app=0.0, w_app_end=0.0)
    m0 = articss.lateral_model(articss.articulated(4, model, p0))
    assert np.allclose(P.T @ m0.K @ P, m0.K)
    ev, vec = np.linalg.eig(np.linalg.solve(m0.M, m0.K))
    for k in range(len(ev)):
        v = vec[:, k]
        assert np.allclose(P @ v, v, atol=1e-6) or np.allclose(P @ v, -v, atol=1e-6) or \
            np.sum(np.isclose(ev, ev[k], rtol=1e-8)) > 1  # degenerate pairs may mix


def test_state_space_names(baseline_lateral):
    sys = baseline_lateral.state_space(300 / 3.6)
    assert sys.nstates == 196
    assert sys.state_labels[0] == "truck1_ws1_y" and sys.state_labels[98] == "truck1_ws1_y_dot"
    assert sys.output_labels[0] == "truck1_ws1_y"
    assert "truck3_yaw_actuator" in sys.input_labels and sys.ninputs == 11
    A = baseline_lateral.state_matrix(300 / 3.6)
    assert np.allclose(sys.A, A)


def test_yaw_actuator_acts_between_truck_and_cars(baseline_lateral):
    m = baseline_lateral
    k = m.input_names.index("truck5.yaw_actuator")
    col = m.B[:, k]
    # right-handed: a positive torque turns the truck to positive yaw (issue 13)
    assert col[m.dof_index("truck5.yaw")] == pytest.approx(1.0)
    # reaction shared by the two car bodies: zero net force on the joints' lateral sum
    joints = [m.dof_index(f"joint{j}.y") for j in range(1, 12)]
    assert abs(col[joints].sum()) < 1e-12


@pytest.mark.parametrize("speed", [0.0, -1.0, float("nan"), "fast"])
def test_bad_speed(baseline_lateral, speed):
    with pytest.raises(ValueError, match="speed"):
        baseline_lateral.matrices(speed)


def test_mixed_model_builds():
    c = articss.mixed(["conventional", 3, "conventional"])
    m = articss.lateral_model(c)
    assert m.n_dof == 7 * len(c.trucks) + len(c.joints) + 3 + 2 * 3
    assert "conv1.yaw" in m.dof_labels and "conv2.roll" in m.dof_labels
    assert np.linalg.eigvalsh(m.M).min() > 0


def _wheelsets(model):
    return [(model.dof_index(f"{t.name}.ws{k}.y"), model.dof_index(f"{t.name}.ws{k}.yaw"))
            for t in model.consist.trucks for k in (1, 2)]


@pytest.fixture(scope="module")
def gyro_forms():
    """The three gyroscopic forms of a 3-car Model II consist (inner and end trucks)."""
    c = articss.articulated(3)
    return c.params, {g: articss.lateral_model(c, gyroscopic=g)
                      for g in ("complete", "report", "none")}


def test_default_gyroscopic_form_is_the_complete_one(gyro_forms):
    _, m = gyro_forms
    assert LateralOptions().gyroscopic == "complete"
    default = articss.lateral_model(m["complete"].consist)
    for key in ("M", "C2"):
        np.testing.assert_array_equal(getattr(default, key), getattr(m["complete"], key))


def test_complete_gyroscopic_pair_is_skew_symmetric(gyro_forms):
    """The spinning wheelset with kinematic roll (issue 12): C2[psi, y] = +I_wy Gamma/(a r0),
    C2[y, psi] = -I_wy Gamma/(a r0) on every wheelset; C2 holds nothing else."""
    p, m = gyro_forms
    c2 = m["complete"].C2
    g = p.i_wy * p.gamma / (p.a * p.r0)
    pairs = _wheelsets(m["complete"])
    assert len(pairs) == 2 * 4
    assert g == pytest.approx(140.0 * 0.025 / (0.7175 * 0.45))  # 10.84 N s (Table 2-2)
    for y, psi in pairs:
        assert c2[psi, y] == pytest.approx(g) and c2[y, psi] == pytest.approx(-g)
        assert c2[psi, y] + c2[y, psi] == 0.0
    np.testing.assert_array_equal(c2 + c2.T, 0.0)
    mask = np.zeros_like(c2, dtype=bool)
    for y, psi in pairs:
        mask[psi, y] = mask[y, psi] = True
    assert np.all(c2[~mask] == 0.0)


def test_complete_gyroscopic_roll_inertia(gyro_forms):
    """I_wx (Gamma/a)^2 on each wheelset lateral coordinate: the kinetic energy of the
    kinematic roll phi = Gamma y / a; nothing else of M changes."""
    p, m = gyro_forms
    dm = m["complete"].M - m["report"].M
    expected = np.zeros_like(dm)
    for y, _ in _wheelsets(m["complete"]):
        expected[y, y] = p.i_wx * (p.gamma / p.a) ** 2
    np.testing.assert_allclose(dm, expected, rtol=1e-12, atol=1e-9)
    # Table 2-2: I_wx = 1500 kg m^2, Gamma = 0.025, a = 0.7175 m: 1.82 kg (0.09 % of m_w)
    assert dm.max() == pytest.approx(1500.0 * (0.025 / 0.7175) ** 2, rel=1e-12)


def test_complete_gyroscopic_forces_do_no_work(gyro_forms):
    """q'^T C2 q' = 0 for every velocity (power of the gyroscopic forces, times 1/V); the
    report's one-sided form does work, of either sign."""
    p, m = gyro_forms
    rng = np.random.default_rng(1)
    qd = rng.standard_normal((20, m["complete"].n_dof))
    scale = np.abs(m["complete"].C2).max() * np.sum(qd**2, axis=1)
    power = np.einsum("ki,ij,kj->k", qd, m["complete"].C2, qd)
    assert np.all(np.abs(power) < 1e-13 * scale)
    power_report = np.einsum("ki,ij,kj->k", qd, m["report"].C2, qd)
    assert power_report.min() < 0 < power_report.max()
    assert np.abs(power_report).max() > 1e-3 * scale.max()


def test_report_gyroscopic_form_is_one_sided_and_true_is_its_old_spelling(gyro_forms):
    p, m = gyro_forms
    c = m["report"].consist
    old = articss.lateral_model(c, gyroscopic=True)
    assert old.options.gyroscopic == "report" == LateralOptions(gyroscopic=True).gyroscopic
    assert LateralOptions(gyroscopic=True) == LateralOptions(gyroscopic="report")
    g = p.i_wy * p.gamma / (p.a * p.r0)
    for key in ("M", "C2"):
        np.testing.assert_array_equal(getattr(old, key), getattr(m["report"], key))
    for y, psi in _wheelsets(old):
        assert old.C2[psi, y] == pytest.approx(g) and old.C2[y, psi] == 0.0
        assert old.M[y, y] == pytest.approx(p.m_w)
    # the other matrices do not depend on the form
    for key in ("C0", "C1", "K"):
        np.testing.assert_array_equal(getattr(m["complete"], key), getattr(old, key))


def test_no_gyroscopic_term(gyro_forms):
    p, m = gyro_forms
    off = articss.lateral_model(m["none"].consist, gyroscopic=False)
    assert off.options.gyroscopic == "none"
    assert not np.any(off.C2) and not np.any(m["none"].C2)
    np.testing.assert_array_equal(off.M, m["report"].M)


@pytest.mark.parametrize("bad", ["yes", "Complete", 1.5, None])
def test_bad_gyroscopic_option(bad):
    with pytest.raises(ValueError, match="gyroscopic must be 'complete', 'report'"):
        articss.lateral_model(articss.articulated(1), gyroscopic=bad)


def test_gyroscopic_effect_on_the_critical_speed():
    """The complete form hunts later than eq. 2-7's (the partner term removes the net work
    of the one-sided term: +0.39 km/h at 1 car, measured); no term at all much earlier."""
    c = articss.articulated(1)
    v = {g: articss.critical_speed(articss.lateral_model(c, gyroscopic=g)).speed_kmh
         for g in ("complete", "report", "none")}
    assert v["none"] < v["report"] < v["complete"] < v["report"] + 1.0


def test_end_truck_k_s_keys_inherit_and_override():
    p = articss.load_parameters(k_s=1e5, c_s=2e3)
    assert p.k_s_end == 1e5 and p.c_s_end == 2e3
    c = articss.articulated(3, params=p.replace(k_s_end=0.0, c_s_end=0.0))
    ends = [t for t in c.trucks if t.kind == "end"]
    assert ends and all(t.values["k_s"] == 0.0 and t.values["c_s"] == 0.0 for t in ends)
    inner = [t for t in c.trucks if t.kind != "end"]
    assert all(t.values["k_s"] == 1e5 for t in inner)


def test_negative_yaw_rate_feedback_adds_damping():
    """u_K = -g * truckK yaw rate on every truck damps the trucks' yaw: with the right-handed
    actuator sign the critical speed rises (as a stiffer yaw damper does)."""
    from articss.models import feedback as closedloop

    m = articss.lateral_model(articss.articulated(3))
    K = np.zeros((len(m.input_names), 2 * m.n_dof))
    for i, name in enumerate(m.input_names):
        K[i, m.n_dof + m.dof_index(name.replace("yaw_actuator", "yaw"))] = 1e5
    base = articss.critical_speed(m, vmin_kmh=100, vmax_kmh=800).speed_kmh
    damped = articss.critical_speed(closedloop.closed_loop(m, K), vmin_kmh=100,
                                    vmax_kmh=800).speed_kmh
    assert damped is None or damped > base + 5.0
