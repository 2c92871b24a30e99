"""Active yaw control on the lateral plant: H2 output feedback and the passive/LQR/H2
comparison on both criteria (issue 10).

The criteria are those of :mod:`articss.design.lateral_ride` (critical speed; worst-car
Wd-weighted lateral floor RMS on ERRI low alignment, cross-level at rest).

:class:`~articss.models.feedback.OutputFeedbackLoop` (re-exported here)
    A lateral model under a fixed dynamic controller, as a first-order model over speed
    (:func:`articss.critical_speed` with ``method="scan"``).
:func:`h2_yaw_control`
    ``control.h2syn`` on the ``truckK.yaw_actuator`` torques: alignment (shaping filter) and
    sensor noise in, truck yaw rates and car-body lateral accelerations measured.
:func:`compare_yaw_controllers`
    Passive, LQR (:func:`~articss.design.lqr_yaw_control`) and H2 side by side.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np

from ..checks import KMH
from ..models.feedback import OutputFeedbackLoop
from ..parallel import blas_limits
from ..plotting.design import yaw_control_plot
from ..stability.search import critical_speed
from .base import DesignError, output_variances
from .lateral_ride import (
    RIDE_SPEED,
    RIDE_TRACK,
    lateral_plant,
    lateral_ride_plant,
    lateral_ride_rms,
    ride_outputs,
)

# OutputFeedbackLoop, the H2 design's loop, lives beside the state-feedback loop in
# articss.models.feedback and is re-exported here and by articss.design.
__all__ = ["OutputFeedbackLoop", "H2YawDesign", "h2_yaw_control", "ControllerRow",
           "YawControlComparison", "compare_yaw_controllers"]


def _measurement_names(model) -> list[str]:
    c = model.consist
    return ([f"{t.name}.yaw_vel" for t in c.trucks] + [f"{k.name}.y_acc" for k in c.cars])


@dataclass(frozen=True)
class H2YawDesign:
    """An H2 design of the yaw actuators and its evaluation.

    Attributes
    ----------
    controller : control.StateSpace
        Inputs the measurement signals, outputs ``truckK_yaw_actuator`` (N m); positive
        feedback ``u = K y``.
    loop : OutputFeedbackLoop
        The closed loop over speed.
    design_speed : float
        m/s.
    rho : float
        Control weight (m/s² per N m).
    noise : (float, float)
        Sensor noise intensities: yaw rate (rad/s per unit white noise) and acceleration
        (m/s² per unit white noise).
    measurements : tuple of str
        Measured model outputs.
    rms : dict
        ``{output: Wd RMS}`` (m/s²) of the closed loop at the design speed, track only.
    passive_rms : dict
        The same outputs without control.
    torque_rms : float
        Root-mean-square over the actuators of the RMS torque (N m), track only.
    poles : numpy.ndarray
        Closed-loop eigenvalues at the design speed.
    critical : CriticalSpeedResult or None
        Fixed-controller critical speed (``method="scan"``); None if not evaluated.
    ride_speed : float or None
        Speed of ``rms`` and ``passive_rms`` (m/s); the design speed when None.
    """

    controller: control.StateSpace = field(repr=False)
    loop: OutputFeedbackLoop = field(repr=False)
    design_speed: float
    rho: float
    noise: tuple
    measurements: tuple = field(repr=False)
    rms: dict = field(repr=False)
    passive_rms: dict = field(repr=False)
    torque_rms: float
    poles: np.ndarray = field(repr=False)
    critical: object = field(default=None, repr=False)
    ride_speed: float | None = None

    @property
    def max_rms(self) -> float:
        """Worst-car closed-loop RMS (m/s²)."""
        return float(max(self.rms.values()))

    @property
    def passive_max_rms(self) -> float:
        """Worst-car passive RMS (m/s²)."""
        return float(max(self.passive_rms.values()))

    @property
    def critical_kmh(self) -> float | None:
        """Closed-loop critical speed (km/h); None if stable throughout or not evaluated."""
        return None if self.critical is None else self.critical.speed_kmh


def _close(plant, ctrl, n_perf: int, label: str):
    """Close ``plant`` (inputs w, actuators; outputs perf, measurements) with ``ctrl``."""
    perf = list(plant.output_labels)[:n_perf]
    acts = list(plant.input_labels)[1:]
    cl = control.interconnect([plant, ctrl], inplist=["w"], outlist=perf + acts,
                              inputs=["w"], outputs=perf + acts, name=f"closed_{label}")
    poles = np.linalg.eigvals(np.asarray(cl.A))
    if poles.real.max() >= 0:
        raise DesignError(f"{label}: closed loop unstable at the design speed "
                          f"(max Re = {poles.real.max():.3g} 1/s)")
    rms = np.sqrt(output_variances(cl, label))
    return rms[:n_perf], rms[n_perf:], poles


def h2_yaw_control(model, design_speed: float = RIDE_SPEED, rho: float = 1e-4,
                   noise=(1e-3, 1e-2), track=RIDE_TRACK, weighting: str = "Wd",
                   order: int = 6, measurements=None, evaluate_speed: bool = True,
                   vmin_kmh: float = 100.0, vmax_kmh: float = 600.0,
                   step_kmh: float = 10.0, ride_speed: float | None = None) -> H2YawDesign:
    """H2-optimal output feedback of yaw rates and body accelerations to the yaw actuators.

    Generalised plant (``control.interconnect``, named signals; :func:`lateral_ride_plant`):
    exogenous inputs ``w`` (alignment shaping-filter white noise) and ``n_k`` (sensor noise),
    control ``truckK_yaw_actuator`` (N m, in parallel with the yaw dampers); performance
    ``z = [Wd-weighted floor accelerations of every car; rho u]`` (the H2 cost is the sum of
    the car variances plus ``rho^2`` times the torque variances); measurements
    ``y = [truckK.yaw_vel; carK.y_acc] + noise n``. ``control.h2syn`` (slycot ``sb10hd``)
    gives a full-order controller. The direct torque-to-acceleration term of the plant
    (``D22``, ~1e-6 m/s² per N m) is removed for the synthesis and compensated in the loop
    (the controller subtracts ``D22 u`` from its input; :class:`OutputFeedbackLoop`).

    The design is evaluated like the passive consist: weighted RMS at ``design_speed`` driven
    by the track alone (no sensor noise), and the fixed controller's critical speed over
    speed (:func:`articss.critical_speed` of the :class:`OutputFeedbackLoop`,
    ``method="scan"``).

    Parameters
    ----------
    model : LateralModel or Consist
        Open-loop model.
    design_speed : float
        m/s (default 300 km/h).
    rho : float
        Control weight (m/s² per N m): larger = gentler controller.
    noise : (float, float)
        Yaw-rate (rad/s) and acceleration (m/s²) sensor noise per unit-intensity white noise;
        makes ``D21`` full row rank.
    track : str or TrackSpectrum
        Alignment spectrum (default ERRI low).
    weighting : str
        ISO weighting of the performance outputs (default ``"Wd"``).
    order : int
        Padé order per gap.
    measurements : sequence of str, optional
        Measured outputs (default every truck's ``yaw_vel`` and every car's ``y_acc``).
    evaluate_speed : bool
        Also search the fixed-controller critical speed (default True).
    vmin_kmh, vmax_kmh, step_kmh : float
        Its range and grid step (km/h).
    ride_speed : float, optional
        Speed (m/s) of the ride evaluation, default ``design_speed`` (a controller designed
        above the ride speed can be evaluated at it).

    Returns
    -------
    H2YawDesign

    Raises
    ------
    DesignError
        The closed loop is unstable at the design speed, or the passive consist is (no
        finite passive reference).
    """
    with blas_limits():  # sb10hd, Lyapunov and eigen-solves: ~10x faster single-threaded
        return _h2_yaw_control(model, design_speed, rho, noise, track, weighting, order,
                               measurements, evaluate_speed, vmin_kmh, vmax_kmh, step_kmh,
                               ride_speed)


def _h2_yaw_control(model, design_speed, rho, noise, track, weighting, order, measurements,
                    evaluate_speed, vmin_kmh, vmax_kmh, step_kmh, ride_speed):
    m = lateral_plant(model)
    v = float(design_speed)
    perf = ride_outputs(m, None)
    meas = list(measurements) if measurements is not None else _measurement_names(m)
    plant = lateral_ride_plant(m, v, track, perf, weighting, order, meas, forces=True)
    n_perf, ny = len(perf), len(meas)
    msig = list(plant.output_labels)[n_perf:]
    acts = list(plant.input_labels)[1:]
    nu = len(acts)
    A, B, C, D = (np.asarray(x, dtype=float) for x in (plant.A, plant.B, plant.C, plant.D))
    if np.any(D[:, :1] != 0):
        raise DesignError("the track-to-output path has a feedthrough: infinite H2 norm")
    # Generalised plant: inputs [w, n (ny), u (nu)], outputs [z (n_perf), rho u (nu), y (ny)].
    n_rate = sum(1 for s in meas if s.endswith("yaw_vel"))
    scale = np.array([noise[0] if k < n_rate else noise[1] for k in range(ny)])
    Bg = np.hstack([B[:, :1], np.zeros((A.shape[0], ny)), B[:, 1:]])
    Cg = np.vstack([C[:n_perf], np.zeros((nu, A.shape[0])), C[n_perf:]])
    Dg = np.zeros((n_perf + nu + ny, 1 + ny + nu))
    Dg[:n_perf, 1 + ny:] = D[:n_perf, 1:]
    Dg[n_perf:n_perf + nu, 1 + ny:] = rho * np.eye(nu)
    Dg[n_perf + nu:, 1:1 + ny] = np.diag(scale)
    if np.any(Dg[:n_perf, 1 + ny:] != 0):
        raise DesignError("weighted performance outputs see the torques directly (D12)")
    P = control.ss(A, Bg, Cg, Dg)
    K = control.h2syn(P, ny, nu)
    ctrl = control.ss(K.A, K.B, K.C, K.D, inputs=msig, outputs=acts, name="h2_yaw")
    # The loop with the true plant (D22 included): the controller subtracts D22 u.
    D22 = D[n_perf:, 1:]
    Ak = np.asarray(K.A) - np.asarray(K.B) @ D22 @ np.asarray(K.C)
    ctrl_true = control.ss(Ak, K.B, K.C, K.D, inputs=msig, outputs=acts, name="h2_yaw")
    vr = v if ride_speed is None else float(ride_speed)
    ride = plant if vr == v else lateral_ride_plant(m, vr, track, perf, weighting, order, meas,
                                                    forces=True)
    z, u, poles = _close(ride, ctrl_true, n_perf, "h2")
    passive = lateral_ride_rms(m, vr, track, perf, weighting, order)
    loop = OutputFeedbackLoop(m, ctrl, meas, name=f"H2 at {v / KMH:.0f} km/h")
    crit = (critical_speed(loop, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh, step_kmh=step_kmh,
                           method="scan") if evaluate_speed else None)
    return H2YawDesign(ctrl, loop, v, float(rho), (float(noise[0]), float(noise[1])),
                       tuple(meas), dict(zip(perf, z.tolist(), strict=True)), passive,
                       float(np.sqrt(np.mean(u**2))), poles, crit, vr)


# ---------------------------------------------------------------------- comparison
@dataclass(frozen=True)
class ControllerRow:
    """One design on both criteria.

    Attributes
    ----------
    label : str
        ``"passive"``, ``"LQR"``, ``"H2"``.
    critical_kmh : float or None
        Critical speed (km/h) with the fixed controller; None if stable to ``vmax_kmh``.
    max_rms, mean_rms : float
        Worst-car and root-mean-square-over-cars Wd RMS at the design speed (m/s²).
    torque_rms : float
        Root-mean-square over the actuators of the RMS torque (N m), track only; 0 passive.
    rms : dict
        ``{output: RMS}`` (m/s²).
    """

    label: str
    critical_kmh: float | None
    max_rms: float
    mean_rms: float
    torque_rms: float
    rms: dict = field(repr=False)


@dataclass(frozen=True)
class YawControlComparison:
    """Passive, LQR and H2 yaw control on both criteria at one design speed.

    Attributes
    ----------
    rows : tuple of ControllerRow
    design_speed : float
        m/s.
    vmax_kmh : float
        Upper end of the critical-speed searches.
    lqr, h2 : object
        The :class:`~articss.design.LQRDesign` and :class:`H2YawDesign`.
    """

    rows: tuple
    design_speed: float
    vmax_kmh: float
    lqr: object = field(repr=False)
    h2: object = field(repr=False)

    def row(self, label: str) -> ControllerRow:
        """The row of a design (``"passive"``, ``"LQR"``, ``"H2"``).

        Parameters
        ----------
        label : str

        Returns
        -------
        ControllerRow
        """
        for r in self.rows:
            if r.label == label:
                return r
        raise KeyError(label)

    def plot(self, title: str | None = None):
        """Critical speed and worst-car RMS of each design (two bar panels):
        :func:`articss.plotting.yaw_control_plot`.

        Parameters
        ----------
        title : str, optional
            Figure title.

        Returns
        -------
        control.ControlPlot
        """
        return yaw_control_plot(self, title=title)


def _lqr_row(model, lqr, v, track, weighting, order):
    perf = ride_outputs(model, None)
    states = list(model.dof_labels) + [f"{s}_vel" for s in model.dof_labels]
    plant = lateral_ride_plant(model, v, track, perf, weighting, order, states, forces=True)
    meas = list(plant.output_labels)[len(perf):]
    acts = list(plant.input_labels)[1:]
    gain = control.ss(np.zeros((0, 0)), np.zeros((0, len(meas))), np.zeros((len(acts), 0)),
                      -np.asarray(lqr.K), inputs=meas, outputs=acts, name="lqr")
    z, u, _ = _close(plant, gain, len(perf), "lqr")
    return ControllerRow("LQR", lqr.active_critical_kmh, float(z.max()),
                         float(np.sqrt(np.mean(z**2))), float(np.sqrt(np.mean(u**2))),
                         dict(zip(perf, z.tolist(), strict=True)))


def compare_yaw_controllers(model, design_speed: float = RIDE_SPEED, rho: float = 1e-4,
                            noise=(1e-3, 1e-2), lqr_speed: float | None = None, Q=None, R=None,
                            track=RIDE_TRACK, weighting: str = "Wd", order: int = 6,
                            vmin_kmh: float = 100.0, vmax_kmh: float = 600.0,
                            step_kmh: float = 10.0,
                            h2_speed: float | None = None) -> YawControlComparison:
    """Passive, LQR and H2 yaw actuators on both criteria.

    Critical speed: the passive model and the LQR closed loop
    (:func:`~articss.design.lqr_yaw_control`, ``ClosedLoopLateral``) by
    :func:`articss.critical_speed`; the H2 loop by the same function with ``method="scan"``
    (:class:`OutputFeedbackLoop`). Ride: worst-car Wd lateral floor RMS at ``design_speed``
    on the alignment track, each closed loop built by ``control.interconnect`` from the same
    plant (:func:`lateral_ride_plant`), one Gramian per design.

    Parameters
    ----------
    model : LateralModel or Consist
        Open-loop model.
    design_speed : float
        m/s: the ride speed and the H2 design speed (default 300 km/h).
    rho : float
        H2 control weight (:func:`h2_yaw_control`).
    noise : (float, float)
        H2 sensor noise (:func:`h2_yaw_control`).
    lqr_speed : float, optional
        LQR design speed (m/s); default ``design_speed``.
    Q, R : array_like, optional
        LQR weights (default :func:`~articss.design.default_lqr_weights`).
    track : str or TrackSpectrum
        Alignment spectrum (default ERRI low).
    weighting : str
        ISO weighting (default ``"Wd"``).
    order : int
        Padé order per gap.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).
    step_kmh : float
        Grid step of the H2 loop's scan (km/h).
    h2_speed : float, optional
        H2 design speed (m/s); default ``design_speed``. The ride is always evaluated at
        ``design_speed``.

    Returns
    -------
    YawControlComparison
    """
    with blas_limits():
        return _compare(model, design_speed, rho, noise, lqr_speed, Q, R, track, weighting,
                        order, vmin_kmh, vmax_kmh, step_kmh, h2_speed)


def _compare(model, design_speed, rho, noise, lqr_speed, Q, R, track, weighting, order,
             vmin_kmh, vmax_kmh, step_kmh, h2_speed):
    from .lateral import lqr_yaw_control

    m = lateral_plant(model)
    v = float(design_speed)
    perf = ride_outputs(m, None)
    passive_rms = lateral_ride_rms(m, v, track, perf, weighting, order)
    pas = critical_speed(m, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    z = np.array(list(passive_rms.values()))
    rows = [ControllerRow("passive", pas.speed_kmh, float(z.max()),
                          float(np.sqrt(np.mean(z**2))), 0.0, passive_rms)]
    lqr = lqr_yaw_control(m, v if lqr_speed is None else float(lqr_speed), Q, R,
                          vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    rows.append(_lqr_row(m, lqr, v, track, weighting, order))
    h2 = h2_yaw_control(m, v if h2_speed is None else float(h2_speed), rho, noise, track,
                        weighting, order, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh,
                        step_kmh=step_kmh, ride_speed=v)
    zh = np.array(list(h2.rms.values()))
    rows.append(ControllerRow("H2", h2.critical_kmh, float(zh.max()),
                              float(np.sqrt(np.mean(zh**2))), h2.torque_rms, h2.rms))
    return YawControlComparison(tuple(rows), v, float(vmax_kmh), lqr, h2)
