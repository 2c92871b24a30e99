"""Curving on the model protocol: which kinds of model ``articss.curving`` takes, and why it
refuses the others (issue 21)."""

import control
import numpy as np
import pytest

import articss
from articss.curving.steady import CurvingError, curve, curving_basis
from articss.design import closed_loop

CURVE = {"radius_m": 3000.0, "cant_deficiency_m": 0.05}
KAPPA, ACCEL = 1 / 3000.0, 9.81 * 0.05 / 1.5  # left curve: curvature, in-plane acceleration


@pytest.fixture(scope="module")
def lat3():
    return articss.lateral_model(articss.articulated(3))


def _relative_gain(model, k_yaw, c_yaw):
    """Yaw-actuator feedback of each truck's own car-to-truck yaw deflections and their rates
    (``u = k (psi_car - psi_truck) + c (...)'``): relative motion only."""
    n = model.n_dof
    names, _ = model.force_inputs()
    K = np.zeros((len(names), 2 * n))
    rows = model.suspension_rows()
    for i, name in enumerate(names):
        for _side, row, _k, _c in rows[int(name.split(".")[0][5:])]["yaw"]:
            for j, coef in row.items():
                K[i, j] -= k_yaw * coef
                K[i, n + j] -= c_yaw * coef
    return K


def _rigid_curve_motion(basis):
    """The curve's rigid motion of every coordinate (origin at truck 1): kappa s^2/2 laterally,
    kappa s in yaw."""
    return KAPPA * np.where(basis.kinds == 0, 0.5 * basis.s ** 2,
                            np.where(basis.kinds == 1, basis.s, 0.0))


def test_zero_gain_loop_curves_as_its_open_loop(lat3):
    loop = closed_loop(lat3, np.zeros((len(lat3.force_inputs()[0]), 2 * lat3.n_dof)))
    a, b = curve(lat3, **CURVE), curve(loop, **CURVE)
    assert np.array_equal(a.q, b.q)
    assert a.max_attack == b.max_attack and a.max_wear == b.max_wear


def test_relative_rate_feedback_carries_no_steady_load(lat3):
    """Like a yaw damper: zero relative rates in a steady curve, so the open loop's state."""
    loop = closed_loop(lat3, _relative_gain(lat3, 0.0, 5e4))
    a = curve(lat3, speed=60.0, cant_m=0.1, radius_m=3000.0)
    b = curve(loop, speed=60.0, cant_m=0.1, radius_m=3000.0)
    assert np.allclose(b.q, a.q, rtol=1e-9, atol=1e-15)


def test_relative_position_feedback_is_in_the_equilibrium(lat3):
    """The loop's state satisfies the open loop's equilibrium with the feedback torques
    ``-Kp (q + rigid curve motion)`` added as external forces (checked without the basis of
    the loop)."""
    K = _relative_gain(lat3, 1e6, 5e4)
    loop = closed_loop(lat3, K)
    res = curve(loop, **CURVE)
    open_basis = curving_basis(lat3)
    force = KAPPA * open_basis.forcing["kappa"] + ACCEL * open_basis.forcing["acc"]
    n = lat3.n_dof
    _, B = lat3.force_inputs()
    u = -K[:, :n] @ (res.q + _rigid_curve_motion(open_basis))
    lhs = lat3.sparse_matrices()["K0"] @ res.q
    assert np.linalg.norm(lhs - (force + B @ u)) <= 1e-10 * np.linalg.norm(force)
    assert not np.allclose(res.q, curve(lat3, **CURVE).q, rtol=1e-3)  # the feedback acts
    k = int(np.argmax(np.abs(u)))
    note = next(x for x in res.notes if x.startswith("closed loop"))
    assert f"largest |u| {abs(u[k]):.4g} N m, {lat3.force_inputs()[0][k]}" in note


@pytest.mark.parametrize("absolute", ["truck_yaw", "truck_yaw_rate", "lqr"])
def test_loop_on_absolute_motion_is_refused(lat3, absolute):
    names, _ = lat3.force_inputs()
    n = lat3.n_dof
    if absolute == "lqr":
        from articss.design import lqr_yaw_control

        loop = lqr_yaw_control(lat3, 80.0).closed_loop
    else:
        K = np.zeros((len(names), 2 * n))
        K[0, lat3.dof_index("truck1.yaw") + (n if absolute == "truck_yaw_rate" else 0)] = 1e5
        loop = closed_loop(lat3, K)
    with pytest.raises(CurvingError, match="does not vanish on a rigid translation or "
                                           r"rotation .* curve its open-loop model") as err:
        curving_basis(loop)
    assert "\n" not in str(err.value)


def _output_feedback(lat3):
    from articss.models.feedback import OutputFeedbackLoop

    meas = ["truck1.yaw_vel"]
    nu = len(lat3.force_inputs()[0])
    ctrl = control.ss([[-1.0]], [[1.0]], np.zeros((nu, 1)), np.zeros((nu, 1)))
    return OutputFeedbackLoop(lat3, ctrl, meas)


@pytest.mark.parametrize("make, text", [
    (lambda m: articss.vertical_model(m.consist),
     r"a vertical model \(VerticalModel\) has none: curve the consist's lateral model"),
    (_output_feedback,
     r"OutputFeedbackLoop \(kind 'output_feedback'\) is known by its first-order form "
     r"A\(V\) only \(no stiffness K\): curve its open-loop lateral model \(its .model\)"),
    (lambda m: articss.speed_family(lambda V: m.state_space(V)),
     r"SpeedFamily \(kind 'family'\) is known by its first-order form A\(V\) only"),
    (lambda m: 3, "curving needs a Consist, a lateral model .* got int"),
], ids=["vertical", "output-feedback", "speed-family", "other"])
def test_other_kinds_are_refused_with_one_line(lat3, make, text):
    with pytest.raises(TypeError, match=text) as err:
        curve(make(lat3), **CURVE)
    assert "\n" not in str(err.value)


def test_a_consist_is_curved_through_the_factory(lat3):
    res = curve(lat3.consist, **CURVE)
    assert np.array_equal(res.q, curve(lat3, **CURVE).q)
