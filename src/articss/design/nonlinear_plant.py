"""Linear designs on the nonlinear plant (issue 24, item 6).

The passive consist, the passive optimum of the yaw damping
(:func:`~articss.design.optimal_yaw_damping`), the LQR (:func:`~articss.design.lqr_yaw_control`)
and the H2 (:func:`~articss.design.h2_yaw_control`) yaw controllers are designed on the linear
lateral model (the parameter set's constant conicity) as the design package does, then closed
around the **nonlinear** consist on a contact table (:func:`articss.nonlinear_model`) with the
actuator torque saturated at ``u_max``:

* the state feedback (LQR) through the fast path, ``simulate(actuators=...)``, the clipped law
  ``u = sat(-K x)``;
* the H2 controller, a dynamic output feedback with its own states, through
  ``control.interconnect`` (plant with its measurements as outputs, the controller, a
  saturation block) and ``control.input_output_response``.

For each design: the linear critical speed of the design's own closed-loop linear model, the
nonlinear critical speed by the ramp-down method (:func:`articss.nonlinear.ramp_down`, or its
run through python-control for H2), and the ride, the RMS of every car's floor lateral
acceleration (unweighted, m/s²) on one random-track realisation at a stated speed, linear
(the nonlinear plant's linearisation at the centred state closed with the same unsaturated
controller, ``control.forced_response`` on the same track inputs) against nonlinear.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import control
import numpy as np

from ..checks import KMH
from ..models.factory import ModelPoint
from ..nonlinear import nonlinear_model, ramp_down, random_track, simulate, speed_at
from ..nonlinear.bifurcation import RampDown, SpeedRamp, ramp_result
from ..nonlinear.wheelrail import ContactRangeError, WheelLiftError
from ..results import nonfinite_as_none, result_dict
from ..stability.search import critical_speed
from .lateral import lqr_yaw_control, optimal_yaw_damping
from .lateral_ride import RIDE_SPEED
from .yaw_control import h2_yaw_control

__all__ = ["NonlinearDesignRow", "NonlinearDesigns", "nonlinear_designs", "DESIGNS",
           "saturated_law", "h2_nonlinear_loop", "linear_loop"]

#: The designs compared, in order.
DESIGNS = ("passive", "passive optimum", "LQR", "H2")

#: Time at the start of a ride run left out of its RMS (s): the track's 20 m fade-in and the
#: initial transient.
RIDE_SKIP_S = 1.0


@dataclass(frozen=True)
class NonlinearDesignRow:
    """One design, linear prediction beside the nonlinear plant.

    Attributes
    ----------
    label : str
        One of :data:`DESIGNS`.
    linear_critical_kmh : float or None
        Critical speed of the design's closed-loop linear model (constant conicity), km/h;
        None when stable up to the search's ``vmax_kmh``.
    nonlinear_critical_kmh : float or None
        Ramp-down nonlinear critical speed on the nonlinear plant, km/h; None when not found
        (``ramp_message`` says why) or not computed.
    ramp_message : str
        The ramp-down's one line ("not computed" when ramps were not asked for).
    ride_linear_rms, ride_nonlinear_rms : float
        Worst-car RMS of the floor lateral acceleration (m/s²), linearised plant with the
        unsaturated controller, and nonlinear plant with saturation; NaN where the linearised
        loop is unstable at the ride speed or the nonlinear run stopped (``ride_status``).
    ride_status : str
        The nonlinear ride run's status (``"completed"`` or its event).
    peak_torque : float
        Largest actuator torque of the nonlinear ride run (N m); 0 passive; NaN when the H2
        run was stopped by an event (python-control's path keeps no partial output).
    saturated : bool
        The torque reached ``u_max`` in the nonlinear ride run.
    path : str
        How the loop was run on the nonlinear plant.
    """

    label: str
    linear_critical_kmh: float | None
    nonlinear_critical_kmh: float | None
    ramp_message: str
    ride_linear_rms: float
    ride_nonlinear_rms: float
    ride_status: str
    peak_torque: float
    saturated: bool
    path: str

    def to_dict(self) -> dict:
        """JSON-ready (NaN as None).

        Returns
        -------
        dict
        """
        return result_dict(self, [
            "label", "linear_critical_kmh", "nonlinear_critical_kmh", "ramp_message",
            ("ride_linear_rms_m_s2", nonfinite_as_none("ride_linear_rms")),
            ("ride_nonlinear_rms_m_s2", nonfinite_as_none("ride_nonlinear_rms")),
            "ride_status", ("peak_torque_nm", nonfinite_as_none("peak_torque")), "saturated",
            "path"])


@dataclass(frozen=True)
class NonlinearDesigns:
    """Linear designs closed around the nonlinear consist (:func:`nonlinear_designs`).

    Attributes
    ----------
    rows : tuple of NonlinearDesignRow
    consist : str
    contact : str
    creep_law : str
    u_max : float
        Actuator saturation (N m; inf: none).
    design_speed : float
        LQR and H2 design speed (m/s).
    ride_speed : float
        m/s.
    ride_duration : float
        s (the first :data:`RIDE_SKIP_S` left out of the RMS).
    track : str
        Alignment spectrum of the ride.
    seed : int
    ramp : SpeedRamp or None
        The ramp-down's speed profile (None: not computed).
    optimum_damping : float
        The passive optimum's yaw damping ``c_jtm = c_jtf = c_yaw_end`` (N m s/rad).
    notes : tuple of str
    """

    rows: tuple
    consist: str
    contact: str
    creep_law: str
    u_max: float
    design_speed: float
    ride_speed: float
    ride_duration: float
    track: str
    seed: int
    ramp: SpeedRamp | None
    optimum_damping: float
    notes: tuple = field(default=())

    def row(self, label: str) -> NonlinearDesignRow:
        """The row of a design (:data:`DESIGNS`).

        Parameters
        ----------
        label : str

        Returns
        -------
        NonlinearDesignRow
        """
        for r in self.rows:
            if r.label == label:
                return r
        raise KeyError(f"no design {label!r}; have {[r.label for r in self.rows]}")

    def to_dict(self) -> dict:
        """JSON-ready: the settings (speeds in km/h), ``rows``, ``notes``.

        Returns
        -------
        dict
        """
        return result_dict(self, [
            "consist", "contact", "creep_law",
            ("u_max_nm", nonfinite_as_none("u_max")),
            ("design_speed_kmh", lambda r: r.design_speed / KMH),
            ("ride_speed_kmh", lambda r: r.ride_speed / KMH), ("ride_duration_s", "ride_duration"),
            "track", "seed",
            ("ramp", lambda r: None if r.ramp is None else {
                "start_kmh": r.ramp.v_start / KMH, "end_kmh": r.ramp.v_end / KMH,
                "deceleration_m_s2": r.ramp.decel, "hold_s": r.ramp.hold_s}),
            ("optimum_damping_nm_s_rad", "optimum_damping"),
            ("rows", lambda r: [row.to_dict() for row in r.rows]), "notes"])

    def plot(self, title: str | None = None):
        """Critical speeds and ride, linear beside nonlinear
        (:func:`articss.plotting.nonlinear.plot_nonlinear_designs`).

        Parameters
        ----------
        title : str, optional

        Returns
        -------
        control.ControlPlot
        """
        from ..plotting.nonlinear import plot_nonlinear_designs

        return plot_nonlinear_designs(self, title=title)


def saturated_law(K, u_max: float):
    """The state feedback ``u = sat(-K x)`` as ``simulate``'s ``actuators(t, x)``.

    Parameters
    ----------
    K : array_like
        ``(n_act, n_states)`` gain (N m per state unit).
    u_max : float
        Torque limit (N m, > 0; inf: no saturation, the law is then ``-K x`` itself).

    Returns
    -------
    callable
    """
    K = np.asarray(K, float)
    u_max = _check_limit(u_max)
    if math.isinf(u_max):
        return lambda t, x: -K @ x
    return lambda t, x: np.clip(-K @ x, -u_max, u_max)


def _check_limit(u_max) -> float:
    u = float(u_max)
    if not u > 0:
        raise ValueError(f"u_max must be > 0 N m (inf: no saturation), got {u_max!r}")
    return u


def _measure_rows(nl, measurements):
    """The H2 design's measurements on the nonlinear plant: ``("x", i)`` a state (a truck's
    yaw rate ``truckK.yaw_vel`` is the state ``truckK_yaw_dot``), ``("qdd", row)`` an
    acceleration of the linear model's outputs (``carK.y_acc``: its position row over the
    coordinates times the plant's ``q''``, exact: the outputs are linear in the
    coordinates)."""
    states = list(nl.state_labels)
    lat = nl.lateral
    idx = []
    for name in measurements:
        flat = name.replace(".", "_")
        if flat.endswith("_yaw_vel") and flat[:-4] + "_dot" in states:
            idx.append(("x", states.index(flat[:-4] + "_dot")))
        elif name.endswith("_acc") and name[:-4] in lat.output_names:
            idx.append(("qdd", np.asarray(lat.outputs.row(name[:-4]), float)[:lat.n_dof]))
        else:
            raise ValueError(f"H2 measurement {name!r} has no signal on the nonlinear plant")
    return idx


def _qdd_rows(idx) -> np.ndarray:
    rows = [r for k, r in idx if k == "qdd"]
    return np.array(rows) if rows else np.zeros((0, 0))


def h2_nonlinear_loop(nl, controller, measurements, u_max: float = np.inf):
    """The H2 controller closed around the nonlinear consist with ``control.interconnect``.

    Parameters
    ----------
    nl : articss.nonlinear.NonlinearConsist
    controller : control.StateSpace
        Strictly proper, inputs the measurements, outputs ``truckK_yaw_actuator`` (N m),
        positive feedback ``u = K y`` (:attr:`articss.design.H2YawDesign.controller`).
    measurements : sequence of str
        The design's measured signals (``truck1.yaw_vel``, ``car1.y_acc``).
    u_max : float
        Torque limit (N m; inf: no saturation block).

    Returns
    -------
    control.InterconnectedSystem
        Inputs the plant's track inputs, outputs every floor acceleration, the wheelsets'
        ``y_rel`` and the actuator torques; states the plant's then the controller's.
    """
    u_max = _check_limit(u_max)
    acts = [f"{t.name}_yaw_actuator" for t in nl.lateral.consist.trucks]
    track = [s for s in nl.input_labels if s not in acts]
    meas = list(controller.input_labels)
    keep = [s for s in nl.output_labels if s.endswith("_floor_y_acc") or s.endswith("_y_rel")]
    pos = [list(nl.output_labels).index(s) for s in keep]
    idx = _measure_rows(nl, measurements)
    rows = _qdd_rows(idx)
    is_x = np.array([k == "x" for k, _ in idx])
    xi = np.array([i for k, i in idx if k == "x"], int)
    core, n_act = nl.core, nl.core.n_act
    # the design compensates the torques' direct term in its accelerations (D22;
    # OutputFeedbackLoop measures C x): the same here, so the loop has no algebraic path.
    # The torques enter q'' linearly (M^-1 B u): one evaluation per actuator gives it exactly.
    x0, u0 = nl.centred_state()[:, None], np.zeros((nl.ninputs, 1))
    base = core.evaluate(x0, u0, np.array([50.0]), 0.0, 0.0).qdd[:, 0]
    d22 = np.zeros((rows.shape[0], n_act))
    for k in range(n_act):
        u1 = u0.copy()
        u1[nl.ninputs - n_act + k] = 1.0
        d22[:, k] = rows @ (core.evaluate(x0, u1, np.array([50.0]), 0.0, 0.0).qdd[:, 0] - base)

    def out(t, x, u, params):
        xc, uc = np.asarray(x, float)[:, None], np.asarray(u, float)[:, None]
        V = np.atleast_1d(speed_at(params.get("V"), t))
        kappa, cant = float(params.get("curvature", 0.0)), float(params.get("cant", 0.0))
        ev = core.evaluate(xc, uc, V, kappa, cant, full=True)
        nl.check_contact(ev, t)
        m = np.empty(len(idx))
        m[is_x] = xc[xi, 0]
        if rows.size:
            m[~is_x] = rows @ ev.qdd[:, 0] - d22 @ uc[-n_act:, 0]
        return np.concatenate([m, core.outputs(xc, uc, V, kappa, cant, ev=ev)[pos, 0]])

    plant = control.nlsys(nl.updfcn, out, name="plant", states=list(nl.state_labels),
                          inputs=list(nl.input_labels), outputs=meas + keep,
                          params=dict(nl.params))
    ctrl = control.ss(controller.A, controller.B, controller.C, controller.D, inputs=meas,
                      outputs=[f"{a}_demand" for a in acts], name="h2")
    if math.isinf(u_max):
        sat = control.nlsys(None, lambda t, x, u, p: u, inputs=[f"{a}_demand" for a in acts],
                            outputs=acts, name="actuator")
    else:
        sat = control.nlsys(None, lambda t, x, u, p: np.clip(u, -u_max, u_max),
                            inputs=[f"{a}_demand" for a in acts], outputs=acts,
                            name="actuator")
    return control.interconnect([plant, ctrl, sat], inplist=track, outlist=keep + acts,
                                inputs=track, outputs=keep + acts, name="h2_nonlinear")


def _worst_rms(t, floor) -> float:
    """Worst-car RMS of the floor accelerations after :data:`RIDE_SKIP_S`."""
    late = t >= RIDE_SKIP_S
    if late.sum() < 2:
        return math.nan
    return float(np.max(np.sqrt(np.mean(np.asarray(floor)[:, late] ** 2, axis=1))))


def linear_loop(nl, V, K=None, h2=None):
    """The linearised plant at the centred state closed with the unsaturated controller.

    Parameters
    ----------
    nl : articss.nonlinear.NonlinearConsist
    V : float
        Speed (m/s).
    K : array_like, optional
        State-feedback gain, ``u = -K x``.
    h2 : (control.StateSpace, sequence of str), optional
        The H2 controller and its measurements, as :func:`h2_nonlinear_loop`.

    Returns
    -------
    control.StateSpace
        Inputs the track inputs, outputs every floor lateral acceleration (m/s²); states the
        plant's, then the controller's. No controller: the open loop.
    """
    lin = nl.linearize(nl.centred_state(), 0, params={"V": V})
    acts = [f"{tr.name}_yaw_actuator" for tr in nl.lateral.consist.trucks]
    ia = [list(lin.input_labels).index(a) for a in acts]
    it = [i for i in range(lin.ninputs) if i not in ia]
    fl = [i for i, s in enumerate(lin.output_labels) if s.endswith("_floor_y_acc")]
    A, B, C, D = (np.asarray(m, float) for m in (lin.A, lin.B, lin.C, lin.D))
    if h2 is not None:
        ctrl, meas = h2
        # the same measurements as the nonlinear loop, without the torques' direct term
        n = nl.core.n_dof
        rows = []
        for kind, i in _measure_rows(nl, meas):
            rows.append(np.eye(A.shape[0])[i] if kind == "x" else i @ A[n:2 * n])
        Cm = np.array(rows)
        Ak, Bk, Ck = (np.asarray(m, float) for m in (ctrl.A, ctrl.B, ctrl.C))
        Acl = np.block([[A, B[:, ia] @ Ck], [Bk @ Cm, Ak]])
        Bcl = np.vstack([B[:, it], np.zeros((Ak.shape[0], len(it)))])
        Ccl = np.hstack([C[fl], D[fl][:, ia] @ Ck])
    else:
        Acl = A if K is None else A - B[:, ia] @ K
        Bcl = B[:, it]
        Ccl = C[fl] if K is None else C[fl] - D[fl][:, ia] @ K
    return control.ss(Acl, Bcl, Ccl, D[fl][:, it])


def _linear_ride(nl, V, t, U, K=None, h2=None):
    """Worst-car floor RMS of :func:`linear_loop` on the track inputs; NaN where unstable."""
    sys = linear_loop(nl, V, K, h2)
    if np.linalg.eigvals(np.asarray(sys.A)).real.max() >= 0:
        return math.nan
    resp = control.forced_response(sys, t, U)
    return _worst_rms(np.asarray(resp.time), resp.outputs)


def _floor_rows(run) -> np.ndarray:
    names = [s for s in run.output_labels if s.endswith("_floor_y_acc")]
    return np.array([run.signal(s) for s in names])


def _h2_run(loop, nl, t, U, V, x0=None):
    """The loop's run, or the event that stopped it: ``(response or None, status, message)``.

    python-control's path cannot stop a run at an event as ``simulate`` does: the plant
    raises beyond the table or at wheel lift, and the run is then reported by that event."""
    x = np.zeros(loop.nstates)
    if x0 is not None:
        x[: nl.nstates] = x0
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            resp = control.input_output_response(
                loop, t, U, x, params={"V": V}, solve_ivp_kwargs={"rtol": 1e-4, "atol": 1e-8})
    except ContactRangeError as err:
        return None, "contact_range", str(err)
    except WheelLiftError as err:
        return None, "wheel_lift", str(err)
    if not getattr(resp, "success", True):
        return resp, "solver_failure", "python-control's solver failed"
    return resp, "completed", ""


def nonlinear_designs(n_cars: int = 1, contact="S1002/60E1/40", *, creep_law: str = "linear",
                      design_speed: float = RIDE_SPEED, u_max: float = 5e3,
                      ride_speed: float = 100.0 * KMH, ride_duration: float = 4.0,
                      track: str = "erri-low", seed: int = 1, ramps: bool = True,
                      v_start: float = 150.0 * KMH, v_end: float = 60.0 * KMH,
                      decel: float = 1.0, hold_s: float = 2.0, designs=DESIGNS,
                      vmax_kmh: float = 600.0) -> NonlinearDesigns:
    """Passive, passive optimum, LQR and H2 designs on the nonlinear consist.

    Parameters
    ----------
    n_cars : int
        Articulated cars (default 1: the H2 loop runs through python-control).
    contact : str or ContactSpec
        Contact table of the nonlinear plant (:func:`articss.nonlinear_model`).
    creep_law : str
        Creep-force law of the nonlinear plant.
    design_speed : float
        LQR and H2 design speed (m/s; default the design package's 300 km/h).
    u_max : float
        Actuator torque limit (N m; inf: none).
    ride_speed : float
        Speed of the ride runs (m/s).
    ride_duration : float
        s.
    track : str
        Alignment spectrum (:func:`articss.nonlinear.random_track`, alignment only, as the
        design's ride criterion).
    seed : int
        Random-track seed.
    ramps : bool
        Compute the nonlinear critical speeds (the costly part: one ramp per design).
    v_start, v_end, decel, hold_s : float
        The ramp (m/s, m/s², s), as :func:`articss.nonlinear.ramp_down`.
    designs : sequence of str
        Which of :data:`DESIGNS`.
    vmax_kmh : float
        Upper end of the linear critical-speed searches (km/h).

    Returns
    -------
    NonlinearDesigns

    Raises
    ------
    ValueError
        An unknown design, ``u_max <= 0``, a bad speed.

    See Also
    --------
    articss.design.compare_yaw_controllers : the same designs on the linear plant.
    articss.nonlinear.ramp_down : the nonlinear critical speed.
    """
    unknown = [d for d in designs if d not in DESIGNS]
    if unknown:
        raise ValueError(f"unknown design {unknown[0]!r}; choose from {DESIGNS}")
    u_max = _check_limit(u_max)
    if not (0 < ride_speed < 170 and ride_duration > RIDE_SKIP_S):
        raise ValueError(f"need 0 < ride_speed < 170 m/s and ride_duration > {RIDE_SKIP_S} s, "
                         f"got {ride_speed!r}, {ride_duration!r}")
    point = ModelPoint(n_cars=int(n_cars))
    lat = point.model()
    nl = nonlinear_model(lat, contact, creep_law=creep_law)
    ramp = SpeedRamp(float(v_start), float(v_end), float(decel), float(hold_s)) if ramps else None
    t = np.linspace(0.0, ride_duration, int(round(ride_duration / 0.005)) + 1)
    length = ride_speed * ride_duration + 50.0
    exc = random_track(nl, track, length, seed=seed, components=("alignment",))
    U = exc.inputs(t, ride_speed)
    notes = list(nl.notes)
    rows = []
    opt = optimal_yaw_damping(lat.consist, vmax_kmh=vmax_kmh)
    for label in designs:
        model, law, h2, K = nl, None, None, None
        if label == "passive":
            vc = critical_speed(lat, vmax_kmh=vmax_kmh).speed_kmh
        elif label == "passive optimum":
            c = opt.value
            model = nonlinear_model(point.replace({"c_jtm": c, "c_jtf": c, "c_yaw_end": c})
                                    .model(), contact, creep_law=creep_law)
            vc = None if opt.objective >= vmax_kmh else opt.objective
        elif label == "LQR":
            lqr = lqr_yaw_control(lat, design_speed, vmax_kmh=vmax_kmh)
            vc, K = lqr.active_critical_kmh, np.asarray(lqr.K)
            law = saturated_law(K, u_max)
        else:
            des = h2_yaw_control(lat, design_speed, vmax_kmh=vmax_kmh)
            vc = des.critical_kmh
            h2 = (des.controller, des.measurements)
        rows.append(_row(label, model, vc, law, h2, u_max, ramp, ride_speed, t, U, exc,
                         K))
    if opt.value >= 0.99 * opt.bounds[1]:
        notes.append(f"passive optimum: the yaw damping sits at its search bound "
                     f"({opt.bounds[1]:.3g} N m s/rad): the linear optimum is unbounded there")
    notes.append("linear critical speeds: the design's own closed-loop linear model (the "
                 "parameter set's constant conicity); nonlinear: the contact table's plant")
    notes.append(f"ride: worst-car RMS of the floor lateral acceleration, unweighted, "
                 f"{track} alignment seed {seed}, after the first {RIDE_SKIP_S:g} s; linear = "
                 "the table plant's linearisation at the centred state with the unsaturated "
                 "controller, same track inputs")
    name = "constant conicity" if contact is None else str(getattr(contact, "name", contact))
    return NonlinearDesigns(tuple(rows), lat.consist.describe(), name, creep_law,
                            u_max, float(design_speed), float(ride_speed),
                            float(ride_duration), track, int(seed), ramp, float(opt.value),
                            tuple(notes))


def _row(label, model, vc, law, h2, u_max, ramp, V, t, U, exc, K):
    acts = model.core.n_act
    if h2 is None:
        run = simulate(model, t, V=V, track=exc, actuators=law)
        status = run.status
        ride_nl = _worst_rms(np.asarray(run.time), _floor_rows(run)) if run.success else math.nan
        if law is not None:
            torque = np.array([law(0.0, x) for x in np.asarray(run.states).T])
            peak = float(np.abs(torque).max())
        else:
            peak = 0.0
        ride_lin = _linear_ride(model, V, t, U, K=K)
        path = "simulate" + (" (actuators = sat(-K x))" if law is not None else "")
    else:
        loop = h2_nonlinear_loop(model, *h2, u_max=u_max)
        resp, status, _ = _h2_run(loop, model, t, U, V)
        ride_nl, peak = math.nan, math.nan
        if resp is not None:
            out = np.asarray(resp.outputs)
            names = list(loop.output_labels)
            floor = out[[i for i, s in enumerate(names) if s.endswith("_floor_y_acc")]]
            if status == "completed":
                ride_nl = _worst_rms(np.asarray(resp.time), floor)
            peak = float(np.abs(out[-acts:]).max())
        ride_lin = _linear_ride(model, V, t, U, h2=h2)
        path = "control.interconnect + control.input_output_response"
    saturated = bool(math.isfinite(u_max) and math.isfinite(peak)
                     and peak >= u_max * (1 - 1e-9))
    vn, msg = None, "not computed"
    if ramp is not None:
        rd = (ramp_down(model, ramp.v_start, ramp.v_end, decel=ramp.decel, hold_s=ramp.hold_s,
                        actuators=law) if h2 is None else _h2_ramp(model, h2, u_max, ramp))
        vn, msg = (rd.speed / KMH if rd.found else None), rd.message
    return NonlinearDesignRow(label, vc, vn, msg, ride_lin, ride_nl, status, peak, saturated,
                              path)


def _h2_ramp(nl, h2, u_max, ramp: SpeedRamp) -> RampDown:
    """The ramp-down of the H2 loop through python-control, read as ramp_down reads its run."""
    loop = h2_nonlinear_loop(nl, *h2, u_max=u_max)
    x0 = nl.centred_state()
    x0[nl.state_position(_lead_state(nl))] = 0.005
    t = np.linspace(0.0, ramp.duration, int(round(ramp.duration / 0.005)) + 1)
    clock = time.perf_counter()
    resp, status, message = _h2_run(loop, nl, t, np.zeros((loop.ninputs, t.size)), ramp, x0)
    wall = time.perf_counter() - clock
    if resp is None:
        return RampDown(math.nan, False, ramp, status, f"the run ended with {status} "
                        f"({message})", np.zeros(0), np.zeros(0), np.zeros(0), wall)
    lead = list(loop.output_labels).index(f"{nl.lateral.consist.trucks[0].name}_ws1_y_rel")
    return ramp_result(np.asarray(resp.time), np.asarray(resp.outputs)[lead], ramp, status,
                       message, wall)


def _lead_state(nl) -> str:
    return f"{nl.lateral.consist.trucks[0].name}_ws1_y"
