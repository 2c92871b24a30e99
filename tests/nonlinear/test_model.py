"""The nonlinear consist as a python-control system: its linearisation is the linear model.

``ct.linearize`` differentiates the right-hand side by forward differences (step 1e-6). With
the constant-conicity contact the right-hand side is linear in the states and inputs, so the
differences are exact up to round-off: the tolerance, 1e-12 of the largest entry, is four
orders above the 1e-16 measured and far below any modelling difference (a wrong sign of
the gyroscopic partner changes entries by 1e-3 of the largest).
"""

import warnings

import control as ct
import numpy as np
import pytest

import articss
from articss.nonlinear import ContactRangeError, nonlinear_model

RTOL = 1e-12


@pytest.mark.parametrize("n_cars", [1, 3, 10])
@pytest.mark.parametrize("gyroscopic", ["complete", "report", "none"])
def test_linearisation_is_the_linear_model(n_cars, gyroscopic):
    lat = articss.lateral_model(articss.articulated(n_cars), gyroscopic=gyroscopic)
    nl = nonlinear_model(lat)
    for kmh in (100.0, 250.0, 330.0):
        V = kmh / 3.6
        lin = ct.linearize(nl, nl.centred_state(), 0, params={"V": V})
        ss = lat.state_space(V)
        assert list(lin.state_labels) == list(ss.state_labels)
        scale = np.abs(ss.A).max()
        assert np.abs(lin.A - ss.A).max() <= RTOL * scale
        cols = [nl.input_labels.index(name) for name in ss.input_labels]
        assert np.abs(lin.B[:, cols] - ss.B).max() <= RTOL * np.abs(ss.B).max()


@pytest.mark.parametrize("gyroscopic", ["complete", "report", "none"])
def test_solver_path_equals_the_per_wheel_evaluation(gyroscopic):
    # the solvers' evaluation sums the two wheels by hand (constant conicity) and applies the
    # kinematic rows to [x; u] directly; the outputs' evaluation keeps every wheel: equal to
    # round-off at random states, track inputs and a curve, one column and several
    lat = articss.lateral_model(articss.articulated(3), gyroscopic=gyroscopic)
    core = nonlinear_model(lat).core
    rng = np.random.default_rng(3)
    x = rng.uniform(-2e-3, 2e-3, (core.n_states, 6))
    u = rng.uniform(-1e-3, 1e-3, (core.n_inputs, 6))
    V = np.linspace(30.0, 90.0, 6)
    for kappa, cant in ((0.0, 0.0), (1 / 1500, 0.12)):
        full = core.evaluate(x, u, V, kappa, cant, full=True).xdot
        fast = core.rhs(x, u, V, kappa, cant)
        one = np.concatenate([core.rhs(x[:, k:k + 1], u[:, k:k + 1], V[k:k + 1], kappa, cant)
                              for k in range(6)], axis=1)
        scale = np.abs(full).max(axis=1, keepdims=True)
        assert np.all(np.abs(fast - full) <= 1e-12 * scale)
        assert np.all(np.abs(one - full) <= 1e-12 * scale)


def test_track_columns_are_the_linear_track_inputs():
    lat = articss.lateral_model(articss.articulated(3))
    nl = nonlinear_model(lat)
    V = 280 / 3.6
    lin = ct.linearize(nl, nl.centred_state(), 0, params={"V": V})
    n, nws = lat.n_dof, len(lat.wheelset_positions)
    tr = lat.track_inputs()
    minv = np.linalg.inv(lat.M)
    accel = lin.B[n:2 * n]
    E, D = minv @ tr.E, minv @ tr.velocity_matrix(V)
    assert np.abs(accel[:, :2 * nws] - E).max() <= RTOL * np.abs(E).max()
    assert np.abs(accel[:, 3 * nws:5 * nws] - D).max() <= RTOL * np.abs(D).max()
    # the gauge does not enter the constant-conicity contact
    assert not np.any(lin.B[:, 2 * nws:3 * nws]) and not np.any(lin.B[:, 5 * nws:6 * nws])


def test_names_follow_the_naming_rule():
    nl = nonlinear_model(articss.articulated(2))
    assert nl.state_labels[0] == "truck1_ws1_y"
    assert "truck1_ws1_y_dot" in nl.state_labels
    assert nl.input_labels[:2] == ["ws1_y_track", "ws2_y_track"]
    assert "ws1_crosslevel_vel" in nl.input_labels and "ws8_gauge" not in nl.input_labels
    assert "truck1_yaw_actuator" in nl.input_labels
    for name in ("car1_floor_y_acc", "truck1_ws1_left_y_over_q", "truck1_ws1_sum_y_force",
                 "truck2_lateral_stroke", "truck2_yaw_front_damper", "truck1_ws2_y_rel"):
        assert name in nl.output_labels
    assert all(n.isidentifier() for n in nl.output_labels + nl.state_labels + nl.input_labels)
    units = dict(zip(nl.output_labels, nl.output_units, strict=True))
    assert units["car1_floor_y_acc"] == "m/s^2" and units["truck1_ws1_left_q_force"] == "N"


def test_centred_running_is_an_equilibrium_with_static_loads():
    nl = nonlinear_model(articss.articulated(3), "S1002/60E1/40", creep_law="polach")
    x, u = nl.centred_state(), np.zeros(nl.ninputs)
    assert np.abs(nl.dynamics(0.0, x, u, params={"V": 80.0})).max() < 1e-12
    y = dict(zip(nl.output_labels, nl.output(0.0, x, u, params={"V": 80.0}), strict=True))
    loads = articss.contact.static_loads(nl.lateral.consist)
    q0 = loads.of("truck1")["axle_load_n"] / 2
    # centred: each wheel carries half the static axle load; the spin creepage of the
    # inclined contacts (opposite on the two wheels) leaves a creep force whose vertical part
    # the one-step normal-force balance takes with Kalker's linear law: 3e-6 of Q is left
    assert y["truck1_ws1_left_q_force"] == pytest.approx(q0, rel=1e-5)
    assert y["truck1_ws1_right_q_force"] == pytest.approx(q0, rel=1e-5)
    assert y["truck1_ws1_sum_y_force"] == pytest.approx(0.0, abs=1e-9)


def test_interconnect_with_a_linear_controller():
    """A yaw-rate feedback closed with ct.interconnect and run by input_output_response gives
    the run of simulate() with the same feedback law (two independent paths; both at
    rtol 1e-9, so 1e-6 of the largest value is far above their error)."""
    nl = nonlinear_model(articss.articulated(1))
    trucks = [t.name for t in nl.lateral.consist.trucks]
    gain = 1e5  # N m s/rad
    K = ct.ss([], [], [], -gain * np.eye(len(trucks)), name="K",
              inputs=[f"{t}_yaw_dot" for t in trucks],
              outputs=[f"{t}_yaw_actuator" for t in trucks])
    plant = ct.nlsys(nl.updfcn, lambda t, x, u, p: x, name="plant", states=nl.state_labels,
                     inputs=nl.input_labels, outputs=nl.state_labels, params={"V": 80.0})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the track inputs stay unconnected
        loop = ct.interconnect([plant, K], inplist=["ws1_y_track"], outlist=["truck1_ws1_y"])
    x0 = np.zeros(loop.nstates)
    x0[plant.find_state("truck1_ws1_y")] = 1e-3
    t = np.linspace(0, 1.0, 101)
    resp = ct.input_output_response(loop, t, 0, x0, params={"V": 80.0},
                                    solve_ivp_kwargs={"rtol": 1e-9, "atol": 1e-12})
    rates = [nl.state_position(f"{tr}_yaw_dot") for tr in trucks]
    run = articss.nonlinear.simulate(nl, t, V=80.0, x0=x0, rtol=1e-9, method="RK45",
                                     actuators=lambda tt, x: -gain * x[rates])
    ours = run.signal("truck1_ws1_y")
    assert resp.success and run.status == "completed"
    assert np.abs(resp.outputs - ours).max() <= 1e-6 * np.abs(ours).max()


@pytest.mark.parametrize("call, message", [
    (lambda: nonlinear_model(articss.articulated(1), creep_law="fastsim"), "creep_law must be"),
    (lambda: nonlinear_model(articss.articulated(1), creep_law="she"), "needs a contact"),
    (lambda: nonlinear_model(articss.articulated(1), contact=3.0), "contact must be"),
    (lambda: nonlinear_model(articss.articulated(1), "S1002/60E1"), "give three fields"),
    (lambda: nonlinear_model(articss.articulated(1), mu=0.0), "mu must be"),
    (lambda: nonlinear_model(articss.articulated(1), outputs=["floors"]),
     "unknown output group"),
    (lambda: nonlinear_model(articss.lateral_model(articss.articulated(1),
                                                   yaw_creep="printed")), "erratum"),
])
def test_bad_arguments_are_one_line_errors(call, message):
    with pytest.raises((ValueError, TypeError)) as info:
        call()
    assert message in str(info.value) and "\n" not in str(info.value)


def test_speed_in_kmh_and_missing_speed_are_refused():
    nl = nonlinear_model(articss.articulated(1))
    x, u = nl.centred_state(), np.zeros(nl.ninputs)
    with pytest.raises(ValueError, match="km/h given where m/s"):
        nl.dynamics(0.0, x, u, params={"V": 300.0})
    with pytest.raises(ValueError, match="needs its speed"):
        nl.dynamics(0.0, x, u)


def test_beyond_the_contact_table_is_refused_not_extrapolated():
    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40")
    lo, hi = nl.contact.y_range_m
    x = nl.centred_state()
    x[nl.state_position("truck1.ws1.y")] = hi + 1e-4
    with pytest.raises(ContactRangeError, match="beyond the contact table") as info:
        nl.dynamics(0.0, x, np.zeros(nl.ninputs), params={"V": 50.0})
    assert "truck1.ws1" in str(info.value) and "\n" not in str(info.value)


def test_table_radius_must_match_the_model():
    from articss.contact import contact_geometry, standard_profile

    table = contact_geometry(standard_profile("S1002"), standard_profile("60E1"),
                             wheel_radius_mm=460.0, y_max_mm=8.0, step_mm=0.05)
    with pytest.raises(ValueError, match="differs from the parameter set's r0"):
        nonlinear_model(articss.articulated(1), table)
