"""Linear designs on the nonlinear plant: saturation that never acts changes nothing, a small
perturbation of the nonlinear closed loop decays at the design's closed-loop eigenvalue, the
result serialises and its linear critical speeds are the design package's."""

import json
import math

import numpy as np
import pytest

import articss
from articss import design
from articss.checks import KMH
from articss.design.nonlinear_plant import (
    h2_nonlinear_loop,
    linear_loop,
    nonlinear_designs,
    saturated_law,
)
from articss.nonlinear import nonlinear_model, simulate


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(1))


@pytest.fixture(scope="module")
def lqr(lat):
    return design.lqr_yaw_control(lat, 300 * KMH)


def _peak_rate(t, y):
    """Exponential rate through the parabola-refined maxima of ``y`` (as test_simulate)."""
    i = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
    i = i[y[i] > 0]
    tp, yp = [], []
    for j in i:
        a, b, c = y[j - 1], y[j], y[j + 1]
        d = 0.5 * (a - c) / (a - 2 * b + c)
        tp.append(t[j] + d * (t[1] - t[0]))
        yp.append(b - 0.25 * (a - c) * d)
    return np.polyfit(tp, np.log(yp), 1)[0], len(tp)


def test_small_perturbation_decays_at_the_closed_loops_least_damped_eigenvalue(lat, lqr):
    """The design's LQR (300 km/h, constant conicity) closed around the nonlinear consist of
    the same constant-conicity contact, with the torque saturated at 5 kN m: started on the
    least-damped oscillation above 1 Hz of the design's closed-loop linear model
    (``lqr.closed_loop``) at 250 km/h — the hunting mode, which the controller moves from
    -0.365 to -1.285 1/s (the least-damped mode overall, 0.36 Hz body sway at -0.139 1/s, it
    leaves as it is, and at 3 s would show one peak) — small enough that the torque stays
    below the limit, the envelope decays at that eigenvalue's real part. Tolerance 1e-3 of
    the rate as the open-loop test of test_simulate (solver at rtol 1e-9, peak sampling); a
    wrong gain sign or a saturation acting on the loop would miss by far more."""
    nl = nonlinear_model(lat)
    V = 250 * KMH
    A = lqr.closed_loop.first_order().A(V)
    lam, vec = np.linalg.eig(A)
    hunting = np.abs(lam.imag) > 2 * np.pi
    k = int(np.argmax(np.where(hunting, lam.real, -np.inf)))
    v = vec[:, k]
    x0 = 1e-4 * np.real(v / v[int(np.argmax(np.abs(v[:lat.n_dof])))])
    law = saturated_law(lqr.K, 5e3)
    run = simulate(nl, 3.0, V=V, x0=x0, rtol=1e-9, output_step=0.001, method="RK45",
                   actuators=law)
    assert run.status == "completed"
    peak = max(np.abs(law(0.0, x)).max() for x in np.asarray(run.states).T)
    assert peak < 5e3
    rate, peaks = _peak_rate(np.asarray(run.time), run.signal("truck1_ws1_y"))
    assert peaks >= 3 and lam[k].real < 0
    assert rate == pytest.approx(lam[k].real, rel=1e-3)
    # the open loop's hunting rate at the same speed differs: the test sees the controller
    open_lam = np.linalg.eigvals(lat.first_order().A(V))
    open_top = open_lam[np.abs(open_lam.imag) > 2 * np.pi].real.max()
    assert abs(open_top - lam[k].real) > 0.5


def test_a_saturation_that_never_acts_changes_nothing(lat, lqr):
    """LQR on the fast path and H2 through control.interconnect, on the table's plant from a
    5 mm start: a limit far above the peak torque gives the run without a saturation block
    (to the solvers' round-off), and a limit below the peak clips the torque at it and
    changes the run."""
    nl = nonlinear_model(lat, "S1002/60E1/40", creep_law="linear")
    x0 = nl.centred_state()
    x0[nl.state_position("truck1.ws1.y")] = 0.005
    V = 150 * KMH
    runs = {u: simulate(nl, 1.0, V=V, x0=x0, actuators=saturated_law(lqr.K, u))
            for u in (np.inf, 1e9, 300.0)}
    free, far, tight = (runs[u].signal("truck1_ws1_y_rel") for u in (np.inf, 1e9, 300.0))
    assert np.array_equal(free, far)
    peak = max(np.abs(lqr.K @ x).max() for x in np.asarray(runs[np.inf].states).T)
    assert peak > 300.0
    assert np.abs(tight - free).max() > 1e-3 * np.abs(free).max()
    h2 = design.h2_yaw_control(lat, 300 * KMH, evaluate_speed=False)
    import control as ct

    t = np.linspace(0.0, 0.5, 101)
    out = {}
    for u in (np.inf, 1e9):
        loop = h2_nonlinear_loop(nl, h2.controller, h2.measurements, u_max=u)
        x = np.zeros(loop.nstates)
        x[:nl.nstates] = x0
        r = ct.input_output_response(loop, t, np.zeros((loop.ninputs, t.size)), x,
                                     params={"V": V}, solve_ivp_kwargs={"rtol": 1e-6})
        out[u] = np.asarray(r.outputs)
    assert np.allclose(out[1e9], out[np.inf], rtol=0, atol=1e-12 * np.abs(out[np.inf]).max())
    with pytest.raises(ValueError, match="u_max must be > 0"):
        saturated_law(lqr.K, 0.0)


def test_result_serialises_with_the_design_packages_linear_speeds(lat, lqr):
    """Passive and LQR on a 1.5 s ride (no ramps): the linear critical speeds are the design
    package's own (articss.critical_speed, lqr_yaw_control), the ride values finite, the
    ramps flagged as not computed, and the JSON round-trips; the figure has units."""
    res = nonlinear_designs(designs=("passive", "LQR"), ramps=False, ride_duration=1.5)
    assert res.row("passive").linear_critical_kmh == pytest.approx(
        articss.critical_speed(lat).speed_kmh, rel=1e-9)
    assert res.row("LQR").linear_critical_kmh == pytest.approx(lqr.active_critical_kmh,
                                                               rel=1e-9)
    for r in res.rows:
        assert r.nonlinear_critical_kmh is None and r.ramp_message == "not computed"
        assert math.isfinite(r.ride_linear_rms) and math.isfinite(r.ride_nonlinear_rms)
        assert r.ride_status == "completed"
    assert res.row("passive").peak_torque == 0.0 and res.row("LQR").peak_torque > 0.0
    d = json.loads(json.dumps(res.to_dict()))
    assert d["ride_speed_kmh"] == pytest.approx(100.0) and d["ramp"] is None
    assert [r["label"] for r in d["rows"]] == ["passive", "LQR"]
    cp = res.plot()
    a1, a2 = cp.axes.flat
    assert "km/h" in a1.get_ylabel() and "m/s²" in a2.get_ylabel()
    with pytest.raises(ValueError, match="unknown design"):
        nonlinear_designs(designs=("PID",))


def test_on_the_constant_conicity_plant_linear_and_nonlinear_ride_agree():
    """The constant-conicity nonlinear consist is the linear model (its linearisation equals
    state_space to round-off), so its ride on random track must equal the linearised loop's
    for every design: an independent check of the linear ride's loops (the LQR's A - B K,
    the H2 controller's measurement rows and its D22 compensation) against the nonlinear
    runs (simulate; control.interconnect). Measured: 1.3e-4 passive, 1.4e-4 LQR (simulate at
    rtol 1e-4), 3.6e-6 H2; tolerance 1e-3, the solvers' error on an RMS. On the table the two
    differ by 6-15 %."""
    res = nonlinear_designs(contact=None, designs=("passive", "LQR", "H2"), ramps=False,
                            ride_duration=2.0)
    assert res.contact == "constant conicity"
    for r in res.rows:
        assert r.ride_status == "completed"
        assert r.ride_nonlinear_rms == pytest.approx(r.ride_linear_rms, rel=1e-3)
    assert res.row("H2").peak_torque > 0.0


def test_a_ride_above_the_linearised_critical_speed_is_flagged():
    """At 130 km/h the table plant's linearisation is unstable (critical 116.4 km/h): its
    ride is no number (NaN, None in JSON), while the nonlinear run still gives one (its
    limit cycle is bounded)."""
    res = nonlinear_designs(designs=("passive",), ramps=False, ride_speed=130 * KMH,
                            ride_duration=1.5)
    r = res.row("passive")
    assert math.isnan(r.ride_linear_rms) and r.to_dict()["ride_linear_rms_m_s2"] is None
    assert r.ride_status != "completed" or math.isfinite(r.ride_nonlinear_rms)


def test_the_h2_loop_beyond_the_table_ends_with_its_event(lat):
    """python-control's path raises beyond the contact table: the H2 run (ride and ramp) is
    reported as the event, not a traceback and not a number."""
    from articss.contact import contact_geometry, standard_profile
    from articss.design.nonlinear_plant import _h2_ramp, _h2_run
    from articss.nonlinear import SpeedRamp

    narrow = contact_geometry(standard_profile("S1002"), standard_profile("60E1"),
                              wheel_radius_mm=450.0, roll=True, y_max_mm=4.0)
    nl = nonlinear_model(lat, narrow, creep_law="linear")
    h2 = design.h2_yaw_control(lat, 300 * KMH, evaluate_speed=False)
    loop = h2_nonlinear_loop(nl, h2.controller, h2.measurements)
    x0 = nl.centred_state()
    x0[nl.state_position("truck1.ws1.y")] = 3.5e-3
    x0[nl.state_position("truck1.ws1.y_dot")] = 0.3
    t = np.linspace(0.0, 0.5, 101)
    resp, status, message = _h2_run(loop, nl, t, np.zeros((loop.ninputs, t.size)), 40.0, x0)
    assert resp is None and status == "contact_range"
    assert "beyond the contact table" in message
    # the ramp starts the leading wheelset 5 mm off centre: beyond this table at once
    ramp = _h2_ramp(nl, (h2.controller, h2.measurements), np.inf,
                    SpeedRamp(60.0, 50.0, 10.0, 0.0))
    assert ramp.status == "contact_range" and not ramp.found
    assert ramp.to_dict()["speed_kmh"] is None and "contact_range" in ramp.message


def test_the_linear_h2_loop_is_the_designs_output_feedback_loop(lat):
    """On the constant-conicity plant the linearised H2 loop (the measurements the nonlinear
    loop uses: truck yaw rates, the car body's lateral acceleration from q'' without the
    torques' direct term) has the eigenvalues of the design's own closed loop
    (``H2YawDesign.loop``, an OutputFeedbackLoop), at 250 and 300 km/h: the same loop."""
    h2 = design.h2_yaw_control(lat, 300 * KMH, evaluate_speed=False)
    nl = nonlinear_model(lat)
    for kmh in (250.0, 300.0):
        V = kmh * KMH
        ours = np.sort_complex(np.linalg.eigvals(np.asarray(
            linear_loop(nl, V, h2=(h2.controller, h2.measurements)).A)))
        ref = np.sort_complex(np.linalg.eigvals(h2.loop.first_order().A(V)))
        assert ours.size == ref.size
        assert np.abs(ours - ref).max() <= 1e-7 * np.abs(ref).max()
