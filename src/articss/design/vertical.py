"""Vertical design: H2 ride and active suspensions.

:func:`ride_h2` (RMS as an H2 norm of track filter x Padé consist x ISO weighting, built with
``control.interconnect`` so signal names survive), :func:`optimal_secondary_damping`,
:func:`skyhook_suspension` and :func:`h2_suspension` (force actuators between each joint and
the truck under it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import control
import numpy as np
from scipy.optimize import minimize_scalar

from ..consist import Consist
from ..models.base import SecondOrderModel
from ..models.factory import ModelPoint
from ..ride.plant import ride_plant, weighting_blocks
from .base import DampingOptimum, DesignError, output_variances, spectrum_of

__all__ = ["RideH2", "ride_system", "ride_h2", "optimal_secondary_damping", "actuated_plant",
           "SuspensionResult", "passive_suspension", "skyhook_suspension", "h2_suspension",
           "vertical_plant"]


def vertical_plant(consist_or_model, options=None):
    """A model with track inputs: the given one, or the consist's vertical model.

    Parameters
    ----------
    consist_or_model : Consist or SecondOrderModel
        A consist (a vertical model is assembled) or a model with track inputs.
    options : mapping, optional
        :class:`articss.models.vertical.VerticalOptions` fields when a consist is given.

    Returns
    -------
    SecondOrderModel
    """
    if isinstance(consist_or_model, Consist):
        return ModelPoint.of(consist_or_model, vertical_options=options).model("vertical")
    if isinstance(consist_or_model, SecondOrderModel) and \
            consist_or_model.track_inputs() is not None:
        return consist_or_model
    raise TypeError(f"expected a Consist or a model with track inputs, got "
                    f"{type(consist_or_model).__name__}")


def _outputs(vmodel, outputs) -> list[str]:
    if outputs is None:
        return [f"{c.name}.z_acc" for c in vmodel.consist.cars]
    return [outputs] if isinstance(outputs, str) else list(outputs)


def ride_system(vmodel, speed: float, track, outputs=None, weighting: str | None = None,
                order: int = 6) -> control.StateSpace:
    """Named system: white noise ``w`` -> track filter -> Padé consist -> [ISO weighting].

    The one ride plant (:func:`articss.ride.plant.ride_plant`, named blocks joined by
    ``control.interconnect``), so the output names survive (``car6_z_acc`` or, weighted,
    ``car6_z_acc_w``).

    Parameters
    ----------
    vmodel : VerticalModel
        The model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Track spectrum with a rational shaping filter (``"seed6"``, ``"erri-low"``...).
    outputs : str or sequence of str, optional
        Output names (default every car body's cg acceleration ``carK.z_acc``).
    weighting : {None, "Wk", "Wb", "Wd", "Wc"}
        ISO weighting applied to every output.
    order : int
        Padé order per wheelset gap.

    Returns
    -------
    control.StateSpace
        Input ``"w"`` (unit-intensity white noise), named outputs.
    """
    spec = spectrum_of(track)
    sysname = f"ride_{spec.name}".replace("-", "_").replace(".", "_")
    return ride_plant(vmodel, speed, spec, _outputs(vmodel, outputs), weighting=weighting,
                      order=order, name=sysname)


@dataclass(frozen=True)
class RideH2:
    """RMS responses on a random track from H2 norms.

    Attributes
    ----------
    rms : dict
        ``{output: rms}`` (output units, m/s² for accelerations), over all frequencies.
    speed : float
        m/s.
    track : str
        Spectrum name.
    weighting : str or None
        ISO weighting.
    order : int
        Padé order per gap.
    """

    rms: dict
    speed: float
    track: str
    weighting: str | None
    order: int

    @property
    def mean_rms(self) -> float:
        """Root-mean-square over the outputs, ``sqrt(mean(rms^2))`` (output units)."""
        return float(np.sqrt(np.mean(np.square(list(self.rms.values())))))

    @property
    def max_rms(self) -> float:
        """Largest output RMS (output units)."""
        return float(max(self.rms.values()))


def ride_h2(consist, speed: float, track, outputs=None, weighting: str | None = None,
            order: int = 6, options=None) -> RideH2:
    """RMS accelerations as H2 norms of (track filter) x (Padé consist) x (ISO weighting).

    Uses :func:`ride_system` (``control.interconnect``, named) and one controllability
    Gramian for every output (:func:`articss.ride.norms.output_variances`, equal to
    ``control.norm(..., 2)`` per output), which raises instead of returning ``inf``. It agrees with
    :func:`articss.ride.response.h2_rms` (same blocks, unnamed) and, within the Padé accuracy,
    with the exact-delay PSD integral of :func:`articss.ride.response.rms`.

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist (a vertical model is assembled) or an assembled vertical model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational spectrum (not ``fra*``: its filter has a pole at s = 0, infinite variance).
    outputs : str or sequence of str, optional
        Default every car body's cg acceleration.
    weighting : {None, "Wk", ...}
        ISO weighting of every output. Unweighted accelerations of bodies behind a spring
        have a finite norm; truck accelerations need the filter's states (handled by the
        model) and a weighting.
    order : int
        Padé order per gap.
    options : mapping, optional
        :class:`articss.models.vertical.VerticalOptions` fields when a consist is given.

    Returns
    -------
    RideH2

    Raises
    ------
    DesignError
        Infinite or non-finite norm.
    """
    vm = vertical_plant(consist, options)
    spec = spectrum_of(track)
    sys = ride_system(vm, speed, spec, outputs, weighting, order)
    names = _outputs(vm, outputs)
    var = output_variances(sys, "ride")
    rms = dict(zip(names, np.sqrt(var).tolist(), strict=True))
    return RideH2(rms, float(speed), spec.name, weighting, int(order))


def _mean_h2(sys, what: str) -> float:
    # ||G||_2^2 is the sum of the output variances. In optimisation loops one scipy
    # Bartels-Stewart solve (output_variances) is used: control.norm(sys, 2) on the ~270-state
    # 10-car system took ~8 s here against ~0.8 s (the values agree to 1e-9, see the tests).
    return float(np.sqrt(np.mean(output_variances(sys, what))))


def optimal_secondary_damping(consist: Consist, speed: float, track, bounds=(5e3, 2e5),
                              outputs=None, weighting: str = "Wk", order: int = 6,
                              xatol: float = 200.0) -> DampingOptimum:
    """Secondary vertical damping ``c_sz`` (per damper) minimising the weighted body RMS.

    ``c_sz`` and the end-truck ``c_sz_end`` move together. Objective: the root-mean-square
    over ``outputs`` of the weighted RMS accelerations (one H2 norm of the multi-output
    :func:`ride_system`). :func:`scipy.optimize.minimize_scalar` (bounded).

    Parameters
    ----------
    consist : Consist
        Articulated consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    bounds : (float, float)
        Search interval (N s/m).
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting (default ``"Wk"``, vertical comfort).
    order : int
        Padé order per gap.
    xatol : float
        Tolerance on ``c_sz`` (N s/m).

    Returns
    -------
    DampingOptimum
        ``value`` in N s/m, ``objective`` the mean weighted RMS in m/s².
    """
    lo, hi = (float(b) for b in bounds)
    if not (0 < lo < hi) or not np.isfinite(hi):
        raise ValueError(f"bounds must satisfy 0 < lo < hi < inf (N s/m), got {bounds!r}")
    spec = spectrum_of(track)
    count = [0]

    def objective(c):
        count[0] += 1
        vm = ModelPoint.of(consist).replace(c_sz=float(c), c_sz_end=float(c)).model("vertical")
        return _mean_h2(ride_system(vm, speed, spec, outputs, weighting, order), "ride")

    res = minimize_scalar(objective, bounds=(lo, hi), method="bounded",
                          options={"xatol": xatol})
    c_nom = float(consist.params["c_sz"])
    nominal = _mean_h2(ride_system(vertical_plant(consist), speed, spec, outputs, weighting, order),
                       "ride")
    return DampingOptimum("c_sz=c_sz_end", float(res.x), float(res.fun), c_nom, nominal,
                          (lo, hi), count[0], False, "N s/m", "m/s^2")


# ---------------------------------------------------------------------- active suspension
def actuated_plant(vmodel, speed: float, track, outputs=None, order: int = 6):
    """Padé consist driven by the track filter and by vertical force actuators.

    One actuator per truck, ``truckK_z_force`` (N): a force between joint K (the car-body
    ends resting on truck K) and the centre of truck K, pushing the joint up and the truck
    down, i.e. in parallel with the secondary suspension
    (:meth:`articss.models.vertical.VerticalModel.force_inputs`).

    Parameters
    ----------
    vmodel : VerticalModel
        The model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    outputs : sequence of str, optional
        Performance outputs (default every car body's cg acceleration). The measurements
        ``jointK_z_vel`` (absolute joint velocities, m/s) are appended.
    order : int
        Padé order per gap.

    Returns
    -------
    control.StateSpace
        Inputs ``["w", "truck1_z_force", ...]``; outputs the performance signals then
        ``jointK_z_vel``.
    """
    spec = spectrum_of(track)
    perf = _outputs(vmodel, outputs)
    trucks = [t for t in vmodel.consist.trucks if t.joint is not None]
    if not trucks:
        raise ValueError("no truck carries a joint: the actuator layout needs articulated trucks")
    meas = [f"joint{t.joint}.z_vel" for t in trucks]
    return ride_plant(vmodel, speed, spec, perf, order=order, measurements=meas, forces=True,
                      name="actuated_consist")


@dataclass(frozen=True)
class SuspensionResult:
    """Ride of one suspension design on one track (all from H2 norms, same measure).

    Attributes
    ----------
    label : str
        ``"passive"``, ``"skyhook"``, ``"h2"``...
    mean_rms : float
        Root-mean-square over the cars of the weighted cg accelerations (m/s²).
    rms : dict
        ``{output: weighted RMS}`` (m/s²).
    force_rms : float
        Root-mean-square over the actuators of the RMS force (N); 0 for passive.
    parameter : float or None
        ``c_sz`` (N s/m) for passive, ``c_sky`` (N s/m) for skyhook, ``rho`` for H2.
    controller : control.StateSpace or None
        H2 controller (inputs joint velocities, outputs forces).
    """

    label: str
    mean_rms: float
    rms: dict
    force_rms: float
    parameter: float | None = None
    controller: object = field(default=None, repr=False)


def _ride_measures(sys, names: Sequence[str], n_perf: int, label, parameter=None,
                   controller=None) -> SuspensionResult:
    rms = np.sqrt(output_variances(sys, label))
    perf, frc = rms[:n_perf], rms[n_perf:]
    mean = float(np.sqrt(np.mean(perf**2)))
    force = float(np.sqrt(np.mean(frc**2))) if frc.size else 0.0
    return SuspensionResult(label, mean, dict(zip(names[:n_perf], perf.tolist(), strict=True)),
                            force, parameter, controller)


def passive_suspension(consist, speed: float, track, outputs=None, weighting: str = "Wk",
                       order: int = 6) -> SuspensionResult:
    """Weighted ride of the passive consist (the reference for the active designs).

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
    """
    vm = vertical_plant(consist)
    names = _outputs(vm, outputs)
    sys = ride_system(vm, speed, track, names, weighting, order)
    return _ride_measures(sys, names, len(names), "passive",
                          float(vm.consist.params["c_sz"]))


def _closed_ride(plant, names, weighting, controller, label, parameter):
    """Close ``plant`` (inputs w, forces; outputs perf, joint velocities) with ``controller``."""
    n_perf = len(names)
    perf_sig = list(plant.output_labels)[:n_perf]
    force = list(plant.input_labels)[1:]
    blocks, outs = weighting_blocks(perf_sig, weighting)
    sysname = "closed_" + label
    cl = control.interconnect([plant, controller, *blocks], inplist=["w"],
                              outlist=outs + force, inputs=["w"], outputs=outs + force,
                              name=sysname)
    poles = np.linalg.eigvals(np.asarray(cl.A))
    if poles.real.max() >= 0:
        raise DesignError(f"{label}: closed loop unstable (max Re = {poles.real.max():.3g} 1/s)")
    return _ride_measures(cl, list(names) + force, n_perf, label, parameter, controller)


def skyhook_suspension(consist, speed: float, track, c_sky: float = 1e5, outputs=None,
                       weighting: str = "Wk", order: int = 6) -> SuspensionResult:
    """Skyhook damping ``u_K = -c_sky * (absolute velocity of joint K)`` on every truck.

    The actuators of :func:`actuated_plant` act between the joints and the trucks, in
    parallel with the passive secondary dampers, which stay. Without an effort penalty the
    ride keeps improving with ``c_sky`` (the force grows with it), so there is no optimum to
    search: compare designs at equal force RMS (``SuspensionResult.force_rms``).

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    c_sky : float
        Skyhook damping per truck (N s/m), >= 0; default 1e5 (of the order of the passive
        secondary damping per truck, 4 c_sz = 1.6e5).
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
        ``parameter`` is ``c_sky`` (N s/m).
    """
    c_sky = float(c_sky)
    if not np.isfinite(c_sky) or c_sky < 0:
        raise ValueError(f"c_sky must be finite and >= 0 (N s/m), got {c_sky!r}")
    vm = vertical_plant(consist)
    names = _outputs(vm, outputs)
    plant = actuated_plant(vm, speed, track, names, order)
    meas = list(plant.output_labels)[len(names):]
    force = list(plant.input_labels)[1:]
    gain = control.ss(np.zeros((0, 0)), np.zeros((0, len(meas))), np.zeros((len(force), 0)),
                      -c_sky * np.eye(len(force)), inputs=meas, outputs=force, name="skyhook")
    return _closed_ride(plant, names, weighting, gain, "skyhook", c_sky)


def h2_suspension(consist, speed: float, track, rho: float = 1e-4, noise: float = 1e-3,
                  outputs=None, weighting: str = "Wk", order: int = 6) -> SuspensionResult:
    """H2-optimal output feedback of the joint velocities to the joint-truck forces.

    Generalised plant (``control.interconnect``, named signals): exogenous inputs ``w``
    (track filter white noise) and ``n_K`` (sensor noise), control ``truckK_z_force``;
    performance ``z = [Wk-weighted car accelerations; rho * u]``; measurements
    ``y_K = jointK_z_vel + noise * n_K``. ``control.h2syn`` (slycot ``sb10hd``) gives the
    controller; it is evaluated, like the passive and skyhook designs, on the weighted car
    accelerations driven by ``w`` alone.

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    rho : float
        Control weight (m/s² per N): larger = gentler controller.
    noise : float
        Sensor noise intensity (m/s per unit white noise); makes ``D21`` full row rank.
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
        ``parameter`` is ``rho``; ``controller`` the H2 controller.
    """
    vm = vertical_plant(consist)
    names = _outputs(vm, outputs)
    plant = actuated_plant(vm, speed, track, names, order)
    n_perf = len(names)
    perf_sig = list(plant.output_labels)[:n_perf]
    meas = list(plant.output_labels)[n_perf:]
    force = list(plant.input_labels)[1:]
    blocks, zw = weighting_blocks(perf_sig, weighting)
    nu, ny = len(force), len(meas)
    noise_sig = [f"n{k}" for k in range(ny)]
    ymeas = [f"y{k}" for k in range(ny)]
    rho_blk = control.ss(np.zeros((0, 0)), np.zeros((0, nu)), np.zeros((nu, 0)),
                         rho * np.eye(nu), inputs=force, outputs=[f + "_w" for f in force],
                         name="rho")
    sensor = control.ss(np.zeros((0, 0)), np.zeros((0, 2 * ny)), np.zeros((ny, 0)),
                        np.hstack([np.eye(ny), noise * np.eye(ny)]), inputs=meas + noise_sig,
                        outputs=ymeas, name="sensor")
    ins = ["w", *noise_sig, *force]
    outs = zw + [f + "_w" for f in force] + ymeas
    P = control.interconnect([plant, rho_blk, sensor, *blocks], inplist=ins, outlist=outs,
                             inputs=ins, outputs=outs, name="generalised")
    K = control.h2syn(P, ny, nu)
    ctrl = control.ss(K.A, K.B, K.C, K.D, inputs=meas, outputs=force, name="h2_controller")
    return _closed_ride(plant, names, weighting, ctrl, "h2", float(rho))
