"""Runs of the nonlinear consist: rates against eigenvalues, energy, symmetry, events."""

import numpy as np
import pytest

import articss
from articss.nonlinear import nonlinear_model, simulate, track_excitation
from articss.ride.track import DiscreteIrregularity


@pytest.fixture(scope="module")
def one_car():
    lat = articss.lateral_model(articss.articulated(1))
    return lat, nonlinear_model(lat)


@pytest.fixture(scope="module")
def table_car():
    return nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="she")


def _peak_rate(t, y):
    """Exponential rate of the envelope: a line through the log of the (parabola-refined)
    maxima of ``y``."""
    i = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1
    i = i[y[i] > 0]
    tp, yp = [], []
    for j in i:
        a, b, c = y[j - 1], y[j], y[j + 1]
        d = 0.5 * (a - c) / (a - 2 * b + c)
        tp.append(t[j] + d * (t[1] - t[0]))
        yp.append(b - 0.25 * (a - c) * d)
    return np.polyfit(tp, np.log(yp), 1)[0], len(tp)


@pytest.mark.parametrize("kmh", [250.0, 340.0])  # below and above 295.7 km/h (1 car)
def test_perturbation_decays_or_grows_at_the_least_damped_eigenvalue(one_car, kmh):
    """Started on the least-damped mode, the run's envelope follows its eigenvalue.

    The initial state is the real part of the mode's eigenvector (1 mm), so only that mode
    pair is excited. The rate is fitted through the maxima of the leading wheelset's lateral
    displacement (sampled at 1 ms, refined by a parabola); measured agreement 3.4e-8
    (250 km/h, -0.3647 1/s at 1.50 Hz) and 2.2e-8 (340 km/h, +0.4091 1/s at 1.82 Hz) of the
    rate with rtol 1e-9: the tolerance, 1e-3 of the rate, leaves
    room for the solver and peak sampling, and is far below the 0.4 1/s change of the rate
    between the two speeds (a model that differed would miss it by far more).
    """
    lat, nl = one_car
    V = kmh / 3.6
    least = articss.modes(lat, V).least_damped
    lam, vec = np.linalg.eig(lat.first_order().A(V))
    k = int(np.argmin(np.abs(lam - least.eigenvalue)))
    v = vec[:, k]
    x0 = 1e-3 * np.real(v / v[int(np.argmax(np.abs(v[:lat.n_dof])))])
    run = simulate(nl, 4.0, V=V, x0=x0, rtol=1e-9, output_step=0.001, method="RK45")
    assert run.status == "completed"
    rate, peaks = _peak_rate(run.time, run.signal("truck1_ws1_y"))
    assert peaks >= 4
    assert np.sign(rate) == np.sign(lam[k].real) == (1 if kmh > 295.7 else -1)
    assert rate == pytest.approx(lam[k].real, rel=1e-3)


def test_energy_is_conserved_without_creep_and_damping():
    """No creep, no damping: kinetic plus potential energy (linear springs, gravitational
    stiffness and a secondary lateral bump stop) stays constant. Measured drift 1.0e-7 of the
    energy with rtol 1e-9 over 1 s (6 % without the bump-stop potential); the tolerance 1e-6
    is the solver's: a damper or creep
    term left in would take 1e-3 or more."""
    zero = {k: 0.0 for k in ("f11", "f12", "f22", "f33", "c_px", "c_py", "c_pz", "c_sy",
                             "c_sy_end", "c_sz", "c_sz_end", "c_jtf", "c_jtm", "c_yaw_end")}
    params = articss.load_parameters(**zero)
    lat = articss.lateral_model(articss.articulated(1, params=params))
    bump = {"secondary_lateral": {"clearance": 0.002, "bump_stiffness": 5e6}}
    nl = nonlinear_model(lat, suspension=bump)
    x0 = {"truck1_y_dot": 0.1, "truck2_ws1_yaw_dot": 0.02, "car1_roll_dot": 0.01}
    run = simulate(nl, 1.0, V=70.0, x0=x0, rtol=1e-9, method="RK45")
    assert run.status == "completed"
    n = lat.n_dof
    q, qd = run.states[:n], run.states[n:2 * n]
    susp = nl.core.susp
    lat_idx = [i for i, k in enumerate(susp.kinds) if k == "secondary_lateral"]
    stroke = np.array([run.signal(f"{susp.names[i]}_lateral_stroke") for i in lat_idx])
    assert np.max(np.abs(stroke)) > 0.003  # the bump stops are hit
    bump_pe = 0.5 * 5e6 * (np.maximum(np.abs(stroke) - 0.002, 0.0) ** 2).sum(axis=0)
    K, M = np.asarray(lat.K), np.asarray(lat.M)
    assert np.allclose(K, K.T, rtol=0, atol=1e-9 * np.abs(K).max())
    energy = (0.5 * np.einsum("it,ij,jt->t", qd, M, qd) + 0.5 * np.einsum("it,ij,jt->t", q, K, q)
              + bump_pe)
    drift = np.abs(energy - energy[0]).max() / energy[0]
    assert drift <= 1e-6, drift


def test_mirror_symmetry_of_the_right_hand_side(table_car):
    """Mirroring the state and the track (every lateral coordinate, alignment and
    cross-level change sign, the gauge does not) mirrors the state derivative: to round-off
    (the contact table of S1002/60E1 is symmetric to 4e-16), at random states in flange
    contact as well."""
    nl = table_car
    core = nl.core
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-8e-3, 8e-3, core.n_dof), rng.uniform(-0.05, 0.05, core.n_dof)])
    u = np.zeros(core.n_inputs)
    nws = core.n_ws
    u[:6 * nws] = rng.uniform(-1e-3, 1e-3, 6 * nws)
    flip = np.ones(core.n_inputs)
    for sig in (0, 1, 3, 4):          # alignment, cross-level and their rates
        flip[sig * nws:(sig + 1) * nws] = -1.0
    V = np.array([60.0])
    a = core.rhs(x[:, None], u[:, None], V)
    b = core.rhs(-x[:, None], (flip * u)[:, None], V)
    assert np.abs(a + b).max() <= 1e-12 * np.abs(a).max()
    wa = core.evaluate(x[:, None], u[:, None], V, full=True).wheels
    wb = core.evaluate(-x[:, None], (flip * u)[:, None], V, full=True).wheels
    assert np.allclose(wa["yq_l"], wb["yq_r"], rtol=1e-12, atol=0)


def test_mirror_symmetry_of_a_run(table_car):
    """Mirrored initial state and lateral kink give the mirrored run, within the solver's
    error (the two runs take slightly different steps: measured 3.7e-5 of the largest state
    at rtol 1e-6; tolerance 2e-4)."""
    nl = table_car
    runs = []
    for sign in (1.0, -1.0):
        kink = DiscreteIrregularity("cosine-bump", sign * 0.004, 12.0, start=3.0)
        ex = track_excitation(nl, alignment=kink)
        runs.append(simulate(nl, 0.5, V=60.0, track=ex, rtol=1e-6, method="RK45",
                             x0={"truck1_ws1_y": sign * 1e-3, "truck2_yaw": sign * 2e-4}))
    a, b = runs
    assert a.status == b.status == "completed"
    assert np.abs(a.states + b.states).max() <= 2e-4 * np.abs(a.states).max()
    yq_l, yq_r = a.signal("truck1_ws1_left_y_over_q"), b.signal("truck1_ws1_right_y_over_q")
    assert np.abs(yq_l - yq_r).max() <= 2e-4 * np.abs(yq_l).max()


def test_flange_climb_ends_the_run(table_car):
    """A yaw torque of 350 kN m on the leading truck at 30 m/s drives its leading wheelset up
    the left flange: the run stops with the event, before the table's edge (at 300 kN m by
    Y/Q above Nadal's 1.35 over 2 m, at 350 kN m by the contact passing the flange's
    steepest point first)."""
    nl = table_car
    run = simulate(nl, 1.5, V=30.0, rtol=1e-4,
                   actuators=lambda t, x: np.array([3.5e5 * min(t / 0.2, 1.0), 0.0]))
    assert run.status == "flange_climb"
    event = run.events[-1]
    assert event.name == "flange_climb" and event.where == "truck1.ws1.left"
    assert run.time[-1] == pytest.approx(event.time)
    assert any(e.name == "flange_contact" and not e.terminal for e in run.events)
    assert np.all(np.isfinite(run.states)) and np.all(np.isfinite(run.outputs))


def test_wheel_lift_ends_the_run():
    """A stiff primary suspension (k_pz x 10) over a 0.02 rad cross-level twist: the wheel
    on the low side of the twisted truck loses its load."""
    params = articss.load_parameters(k_pz=5.756e6)
    nl = nonlinear_model(articss.articulated(1, params=params), "S1002/60E1/40",
                         creep_law="she")
    twist = DiscreteIrregularity("cosine-bump", -0.02, 10.0, start=2.0)
    run = simulate(nl, 1.0, V=20.0, track=track_excitation(nl, crosslevel=twist), rtol=1e-4)
    assert run.status == "wheel_lift"
    event = run.events[-1]
    assert event.name == "wheel_lift" and event.where.startswith("truck1.ws1")
    assert event.value <= 0.0 and run.time[-1] == pytest.approx(event.time)


def test_solver_failures_are_reported_with_time_and_norm(one_car):
    _, nl = one_car
    run = simulate(nl, 2.0, V=60.0, x0={"truck1_ws1_y": 1e-3}, max_evaluations=300)
    assert run.status == "solver_failure" and not run.success
    event = run.events[-1]
    assert "budget" in event.message and event.time > 0 and event.value > 0
    assert f"t = {event.time:.4g} s" in event.message
    assert np.all(np.isfinite(run.states))

    def broken(t, x):
        return np.full(2, np.nan if t > 0.1 else 0.0)  # a controller that fails

    run = simulate(nl, 1.0, V=60.0, x0={"truck1_ws1_y": 1e-3}, actuators=broken,
                   method="RK45")
    assert run.status == "solver_failure"
    event = run.events[-1]
    assert 0.05 < event.time <= 0.1 + 1e-9 and np.isfinite(event.value)
    assert np.all(np.isfinite(run.states)) and np.all(np.isfinite(run.outputs))


def test_events_of_a_batch_of_steps_are_those_of_every_step(table_car, one_car, monkeypatch):
    """The wheels of EVENT_BATCH steps are evaluated together and checked in order: the run
    ends where a check after every step (a batch of one) ends it, with the same events,
    samples and states (flange climb, the evaluation budget)."""
    import importlib

    sim = importlib.import_module("articss.nonlinear.simulate")   # the module, not the function

    def runs():
        climb = simulate(table_car, 1.5, V=30.0, rtol=1e-4,
                         actuators=lambda t, x: np.array([3.5e5 * min(t / 0.2, 1.0), 0.0]))
        budget = simulate(one_car[1], 2.0, V=60.0, x0={"truck1_ws1_y": 1e-3},
                          max_evaluations=300)
        return climb, budget

    batched = runs()
    monkeypatch.setattr(sim, "EVENT_BATCH", 1)
    single = runs()
    assert batched[0].status == "flange_climb" and batched[1].status == "solver_failure"
    for a, b in zip(batched, single, strict=True):
        assert a.status == b.status
        assert [(e.name, e.time, e.where, e.terminal) for e in a.events] == \
            [(e.name, e.time, e.where, e.terminal) for e in b.events]
        assert np.array_equal(a.time, b.time) and np.array_equal(a.states, b.states)


def test_beyond_the_table_ends_the_run_with_its_event():
    # a lateral kick that throws the wheelset beyond a table narrowed to +-4 mm
    from articss.contact import contact_geometry, standard_profile

    narrow = contact_geometry(standard_profile("S1002"), standard_profile("60E1"),
                              wheel_radius_mm=450.0, roll=True, y_max_mm=4.0)
    nl = nonlinear_model(articss.articulated(1), narrow, creep_law="she")
    run = simulate(nl, 1.0, V=40.0, x0={"truck1_ws1_y": 3.5e-3, "truck1_ws1_y_dot": 0.3},
                   rtol=1e-4)
    assert run.status == "contact_range"
    event = run.events[-1]
    assert event.where == "truck1.ws1" and "not extrapolated" in event.message
    assert np.abs(run.signal("truck1_ws1_y_rel")).max() <= 0.004


def test_response_is_a_time_response_with_named_signals(one_car):
    import control as ct

    _, nl = one_car
    run = simulate(nl, 0.5, V=60.0, x0={"truck1_ws1_y": 1e-3})
    assert isinstance(run, ct.TimeResponseData)
    assert run.outputs.shape == (nl.noutputs, run.time.size)
    assert run.states.shape == (nl.nstates, run.time.size)
    assert run.units["truck1_ws1_sum_y_force"] == "N"
    assert run.stats.evaluations > 0 and run.stats.steps > 0 and run.stats.rhs_cost_s > 0
    assert run.stats.method == "RK45" and "not stiff" in run.stats.reason
    assert any("w_app" in n for n in run.notes)
    summary = run.to_dict()
    assert summary["status"] == "completed" and summary["stats"]["evaluations"] > 0
    cplt = run.plot()
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape[0] == 4
    assert "[m/s²]" in cplt.axes[0, 0].get_ylabel() and cplt.axes[-1, 0].get_xlabel()
    with pytest.raises(KeyError, match="did you mean"):
        run.signal("car1_floor_y_ac")


@pytest.mark.parametrize("kwargs, message", [
    ({"V": 300.0}, "km/h given where m/s"),
    ({"V": -1.0}, "must be finite and > 0"),
    ({"V": 50.0, "method": "euler"}, "method must be one of"),
    ({"V": 50.0, "x0": np.zeros(3)}, "x0 must have"),
    ({"V": 50.0, "track": "erri-low"}, "track must be a TrackExcitation"),
])
def test_bad_run_arguments_are_one_line_errors(one_car, kwargs, message):
    _, nl = one_car
    with pytest.raises(ValueError) as info:
        simulate(nl, 0.2, **kwargs)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_stiff_friction_is_run_by_bdf_with_the_jacobian_sparsity():
    """Dry friction regularised over 1e-4 rad/s in the yaw dampers acts as 1e8 N m s/rad
    near rest: the start's largest eigenvalue modulus exceeds STIFF_RATE and ``auto`` takes
    BDF; its run agrees with RK45's (which needs many more, tiny, steps) to 1e-3."""
    from articss.nonlinear.simulate import STIFF_RATE

    nl = nonlinear_model(articss.articulated(1), suspension={
        "secondary_yaw": {"friction_force": 1e4, "friction_velocity": 1e-4}})
    x0 = {"truck1_ws1_y": 2e-3}
    stiff = simulate(nl, 0.3, V=60.0, x0=x0)
    assert stiff.stats.method == "BDF" and stiff.stats.stiffness > STIFF_RATE
    assert stiff.stats.jacobians >= 1 and stiff.status == "completed"
    ref = simulate(nl, 0.3, V=60.0, x0=x0, method="RK45", rtol=1e-6)
    a, b = stiff.signal("truck1_ws1_y"), ref.signal("truck1_ws1_y")
    assert np.abs(a - b).max() <= 1e-3 * np.abs(b).max() + 1e-7
    assert ref.stats.evaluations > stiff.stats.evaluations
