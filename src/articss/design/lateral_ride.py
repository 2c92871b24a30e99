"""Design on the lateral plant: the yaw-damper trade-off and an H2 yaw controller (issue 10).

Two criteria, the same everywhere in this module:

* **stability**: the critical speed (km/h), :func:`articss.critical_speed`;
* **lateral ride**: the Wd-weighted (ISO 2631, horizontal) lateral floor acceleration RMS of
  the worst car (m/s²) at a stated speed on a stated track: by default ERRI low level,
  **alignment only** (``track_spectrum(track, component="alignment")`` through its rational
  shaping filter into the model's ``track_alignment`` input, per-gap Padé delays). The
  cross-level input ``track_crosslevel`` is left at rest: ERRI gives the cross-level
  spectrum (a rail-height difference, converted by ``LateralModel.crosslevel_per_height``)
  without its coherence with the alignment, so adding it, even as an independent input, is an
  assumption this measure does not make; the dampers sized here (yaw, secondary lateral) act
  on the alignment path first.

RMS values are H2 norms of (shaping filter) x (Padé consist) x (ISO weighting), one
controllability Gramian for every output (:func:`articss.ride.norms.output_variances`, the one H2
path); they equal :func:`articss.ride.response.h2_rms` (test).

:func:`lateral_ride_tradeoff`
    Critical speed and worst-car RMS over a grid of car-to-truck yaw damping
    (``c_jtm = c_jtf``, with ``c_yaw_end`` as :func:`~articss.design.yaw_damping_sweep`
    treats it) and secondary lateral damping (``c_sy``, the end trucks' ``c_sy_end`` in its
    base ratio, 1/2 in the baseline), in parallel
    (:func:`articss.parallel.run`); the non-dominated set (Pareto front).
:func:`~articss.design.yaw_control.h2_yaw_control` (module :mod:`~articss.design.yaw_control`)
    ``control.h2syn`` on the yaw actuators: track alignment (through its shaping filter) and
    sensor noise in, truck yaw rates and car-body lateral accelerations measured,
    Wd-weighted floor accelerations plus actuator effort minimised. The fixed controller is
    then evaluated over speed as an ``OutputFeedbackLoop`` (a first-order closed loop).
:func:`~articss.design.yaw_control.compare_yaw_controllers`
    Passive, LQR (:func:`~articss.design.lqr_yaw_control`) and H2 side by side on both
    criteria.

Units: SI inside (m/s, N m, N s/m, N m s/rad); ``_kmh`` names are km/h.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import control
import numpy as np

from ..checks import KMH
from ..compat import moved_names
from ..consist import Consist
from ..models.base import SecondOrderModel
from ..models.factory import ModelPoint
from ..parallel import blas_limits, run
from ..results import nonfinite_as_none, result_dict
from ..ride.plant import ride_plant
from ..stability.search import critical_speed
from ..studies.tradeoff import Tradeoff, pareto_front
from .base import output_variances, spectrum_of

__all__ = ["RIDE_SPEED", "RIDE_TRACK", "lateral_plant", "ride_outputs", "lateral_ride_plant",
           "lateral_ride_rms", "LateralTradeoff", "lateral_ride_tradeoff", "sy_end_ratio"]

__getattr__ = moved_names(__name__, {
    "pareto_mask": "articss.studies.tradeoff:pareto_mask",
    "grid_indices": "articss.studies.tradeoff:grid_indices",
})

#: Default ride speed of the lateral criteria (m/s): 300 km/h, below the baseline's
#: critical speed (320 km/h for 10 cars) so the passive consist has a finite RMS.
RIDE_SPEED = 300.0 * KMH

#: Default track: ERRI low level, alignment component.
RIDE_TRACK = "erri-low"


# ---------------------------------------------------------------------- plant and RMS
def lateral_plant(consist_or_model):
    """The lateral model of a consist, or the given model if it has track inputs.

    Parameters
    ----------
    consist_or_model : Consist or SecondOrderModel
        A consist (assembled with default options) or a model with track inputs.

    Returns
    -------
    SecondOrderModel
    """
    if isinstance(consist_or_model, Consist):
        return ModelPoint.of(consist_or_model).model()
    if isinstance(consist_or_model, SecondOrderModel) and \
            consist_or_model.track_inputs() is not None:
        return consist_or_model
    raise TypeError(f"expected a Consist or a lateral model with track inputs, got "
                    f"{type(consist_or_model).__name__}")


def ride_outputs(model, outputs=None) -> list[str]:
    """Performance output names: the given ones, or every car's ``carK.floor_y_acc``.

    Parameters
    ----------
    model : LateralModel
        The model (its consist names the cars).
    outputs : str or sequence of str, optional
        Output names.

    Returns
    -------
    list of str
    """
    if outputs is None:
        return [f"{c.name}.floor_y_acc" for c in model.consist.cars]
    return [outputs] if isinstance(outputs, str) else list(outputs)


def _alignment(track):
    from ..ride.track import track_spectrum

    if isinstance(track, str):
        return track_spectrum(track, component="alignment")
    return spectrum_of(track)


def lateral_ride_plant(model, speed: float, track=RIDE_TRACK, outputs=None,
                       weighting: str | None = "Wd", order: int = 6, measurements=(),
                       forces: bool = False) -> control.StateSpace:
    """Named plant: white noise ``w`` -> alignment filter -> Padé consist -> [ISO weighting].

    The one ride plant (:func:`articss.ride.plant.ride_plant`, names survive): the shaping
    filter drives the model's ``track_alignment`` input; the cross-level input stays at
    rest (module docstring). States no input reaches are dropped (exact).

    Parameters
    ----------
    model : LateralModel or Consist
        The lateral model (or a consist, assembled with default options).
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational alignment spectrum (default ERRI low, ``component="alignment"``).
    outputs : sequence of str, optional
        Performance outputs, weighted (default every car's ``carK.floor_y_acc``); named
        ``<signal>_w`` when weighted.
    weighting : str or None
        ISO weighting of the performance outputs (default ``"Wd"``, horizontal comfort).
    order : int
        Padé order per wheelset gap.
    measurements : sequence of str
        Extra, unweighted outputs (for feedback: ``truckK.yaw_vel``, ``carK.y_acc``...).
    forces : bool
        Also the yaw actuators ``truckK_yaw_actuator`` (N m) as inputs, after ``w``.

    Returns
    -------
    control.StateSpace
        Inputs ``["w", (actuators)]``; outputs the (weighted) performance signals, then the
        measurements.
    """
    m = lateral_plant(model)
    return ride_plant(m, speed, _alignment(track), ride_outputs(m, outputs),
                      signal="track_alignment", weighting=weighting, order=order,
                      measurements=measurements, forces=forces, name="lateral_ride")


def lateral_ride_rms(model, speed: float = RIDE_SPEED, track=RIDE_TRACK, outputs=None,
                     weighting: str | None = "Wd", order: int = 6) -> dict[str, float]:
    """Weighted lateral floor acceleration RMS per output (m/s²), as H2 norms.

    One Gramian for every output (:func:`articss.ride.norms.output_variances`); equal to
    :func:`articss.ride.response.h2_rms` with ``signal="track_alignment"`` (which solves one per
    weighted output).

    Parameters
    ----------
    model : LateralModel or Consist
        The model.
    speed : float
        m/s (default 300 km/h).
    track : str or TrackSpectrum
        Alignment spectrum (default ERRI low).
    outputs : sequence of str, optional
        Default every car's ``carK.floor_y_acc``.
    weighting : str or None
        Default ``"Wd"``.
    order : int
        Padé order per gap.

    Returns
    -------
    dict
        ``{output: rms}`` (m/s²).

    Raises
    ------
    DesignError
        Unstable at ``speed`` or an infinite norm.
    """
    m = lateral_plant(model)
    names = ride_outputs(m, outputs)
    sys = lateral_ride_plant(m, speed, track, names, weighting, order)
    with blas_limits():  # one-thread BLAS: ~10x faster for these sizes on 2 cores
        var = output_variances(sys, "lateral ride")
    return dict(zip(names, np.sqrt(var).tolist(), strict=True))


# ---------------------------------------------------------------------- Pareto trade-off
@dataclass(frozen=True)
class LateralTradeoff(Tradeoff):
    """Critical speed and lateral ride over a grid of yaw and secondary lateral damping.

    A :class:`~articss.studies.tradeoff.Tradeoff` (``parameters`` ``("c_yaw", "c_sy")``,
    ``criteria`` ``("critical_kmh", "rms")``, goals ``("stability", "ride")``) with the
    attributes of this study.

    Attributes
    ----------
    c_yaw : numpy.ndarray
        Car-to-truck yaw damping values ``c_jtm = c_jtf`` (N m s/rad), axis 0.
    c_sy : numpy.ndarray
        Secondary lateral damping values ``c_sy`` (N s/m), axis 1; the end trucks'
        ``c_sy_end`` is ``sy_end_ratio`` times it.
    sy_end_ratio : float
        ``c_sy_end / c_sy`` kept over the grid (the base consist's).
    critical_kmh : numpy.ndarray
        ``(len(c_yaw), len(c_sy))`` critical speeds (km/h); ``vmax_kmh`` where stable
        throughout.
    rms : numpy.ndarray
        Same shape: worst-car Wd lateral floor RMS (m/s²) at ``speed``; ``nan`` where the
        point is unstable at ``speed``.
    pareto : tuple of (int, int)
        Grid indices of the non-dominated points (max critical speed, min RMS), sorted by
        critical speed.
    speed : float
        Ride speed (m/s).
    track, weighting : str
        Spectrum name (alignment) and ISO weighting.
    include_end : bool
        ``c_yaw_end`` moved with ``c_jtm`` (else pinned).
    nominal : dict
        The consist's own point: ``c_yaw``, ``c_sy``, ``critical_kmh``, ``rms``.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range.
    n_cars : int
        Cars of the consist.
    """

    sy_end_ratio: float
    speed: float
    track: str
    weighting: str
    include_end: bool
    vmin_kmh: float
    vmax_kmh: float
    n_cars: int

    @property
    def c_yaw(self) -> np.ndarray:
        """Car-to-truck yaw damping values (N m s/rad), axis 0."""
        return self.values[0]

    @property
    def c_sy(self) -> np.ndarray:
        """Secondary lateral damping values (N s/m), axis 1."""
        return self.values[1]

    @property
    def critical_kmh(self) -> np.ndarray:
        """Critical speeds (km/h)."""
        return self.data["critical_kmh"]

    @property
    def rms(self) -> np.ndarray:
        """Worst-car weighted lateral floor RMS (m/s²); nan where unstable at the speed."""
        return self.data["rms"]

    @property
    def speed_kmh(self) -> float:
        """Ride speed (km/h)."""
        return self.speed / KMH

    def to_dict(self) -> dict:
        """JSON-ready summary (grid, criteria, front, nominal point).

        Returns
        -------
        dict
            ``c_yaw``, ``c_sy``, ``critical_kmh``, ``rms`` (None where unstable at the ride
            speed), ``pareto``, ``sy_end_ratio``, ``speed_kmh``, ``track``, ``weighting``,
            ``nominal`` and ``n_cars``.
        """
        return result_dict(self, ("c_yaw", "c_sy", "critical_kmh",
                                  ("rms", nonfinite_as_none("rms")), "pareto", "sy_end_ratio",
                                  "speed_kmh", "track", "weighting", "nominal", "n_cars"))


def _damper_overrides(consist, c_yaw, c_sy, include_end) -> dict:
    # As yaw_damping_sweep: c_jtm = c_jtf; c_yaw_end inherits from c_jtm only while it is not
    # set explicitly, so set it (include_end) or pin it at its current value.
    # c_sy_end keeps its ratio to c_sy (baseline 1/2: the end truck damps one car end, a
    # shared truck two); it too is set explicitly.
    end = float(c_yaw) if include_end else float(consist.params["c_yaw_end"])
    return {"c_jtm": float(c_yaw), "c_jtf": float(c_yaw), "c_yaw_end": end,
            "c_sy": float(c_sy), "c_sy_end": float(c_sy) * sy_end_ratio(consist)}


def sy_end_ratio(consist) -> float:
    """``c_sy_end / c_sy`` of a consist's parameters (1 when ``c_sy = 0``).

    Parameters
    ----------
    consist : Consist

    Returns
    -------
    float
    """
    c_sy = float(consist.params["c_sy"])
    return float(consist.params["c_sy_end"]) / c_sy if c_sy > 0 else 1.0


def _tradeoff_point(consist, include_end, speed, track, weighting, order, vmin_kmh, vmax_kmh,
                    point):
    c_yaw, c_sy = point
    over = _damper_overrides(consist, c_yaw, c_sy, include_end)
    m = ModelPoint.of(consist).replace(over).model()
    res = critical_speed(m, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    vc = vmax_kmh if res.speed_kmh is None else float(res.speed_kmh)
    if vc <= speed / KMH:
        return vc, float("nan")
    rms = lateral_ride_rms(m, speed, track, None, weighting, order)
    return vc, max(rms.values())


def lateral_ride_tradeoff(consist: Consist, c_yaw_values, c_sy_values, speed: float = RIDE_SPEED,
                          track=RIDE_TRACK, weighting: str = "Wd", order: int = 6,
                          include_end: bool = True, vmin_kmh: float = 100.0,
                          vmax_kmh: float = 600.0, n_jobs: int | None = None,
                          progress=None) -> LateralTradeoff:
    """The yaw-damper trade-off: critical speed against lateral ride, and its Pareto front.

    Every grid point rebuilds the consist (:class:`articss.models.factory.ModelPoint`) with
    ``c_jtm = c_jtf = c_yaw`` (``c_yaw_end`` too with ``include_end``, as
    :func:`~articss.design.yaw_damping_sweep`) and ``c_sy`` (``c_sy_end`` in its base ratio
    to ``c_sy``, :func:`sy_end_ratio`: 1/2 in the baseline), then finds its
    critical speed (:func:`articss.critical_speed`) and, when stable at ``speed``, the
    worst-car Wd-weighted lateral floor RMS (:func:`lateral_ride_rms`). Points run in
    parallel (:func:`articss.parallel.run`).

    Parameters
    ----------
    consist : Consist
        Articulated consist (its parameters are the base).
    c_yaw_values : array_like
        Yaw damping values (N m s/rad), > 0.
    c_sy_values : array_like
        Secondary lateral damping values per damper (N s/m), > 0.
    speed : float
        Ride speed (m/s), default 300 km/h.
    track : str or TrackSpectrum
        Alignment spectrum (default ERRI low).
    weighting : str
        ISO weighting (default ``"Wd"``).
    order : int
        Padé order per gap.
    include_end : bool
        Move ``c_yaw_end`` with ``c_jtm`` (default True).
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).
    n_jobs : int, optional
        Workers (default one per core).
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    LateralTradeoff
    """
    cy = np.asarray(c_yaw_values, dtype=float).ravel()
    cs = np.asarray(c_sy_values, dtype=float).ravel()
    if cy.size == 0 or cs.size == 0 or np.any(cy <= 0) or np.any(cs <= 0) or \
            not (np.all(np.isfinite(cy)) and np.all(np.isfinite(cs))):
        raise ValueError("c_yaw_values and c_sy_values must be non-empty, finite and > 0")
    spec = _alignment(track)
    fn = functools.partial(_tradeoff_point, consist, include_end, float(speed), spec,
                           weighting, order, vmin_kmh, vmax_kmh)
    grid = [(a, b) for a in cy for b in cs]
    nom_pt = (float(consist.params["c_jtm"]), float(consist.params["c_sy"]))
    out = run(fn, grid + [nom_pt], n_jobs=n_jobs, progress=progress)
    vc = np.array([o[0] for o in out[:-1]]).reshape(cy.size, cs.size)
    rms = np.array([o[1] for o in out[:-1]]).reshape(cy.size, cs.size)
    nominal = {"c_yaw": nom_pt[0], "c_sy": nom_pt[1], "critical_kmh": out[-1][0],
               "rms": out[-1][1]}
    v_kmh = float(speed) / KMH
    labels = {"critical_kmh": ("critical speed (km/h)", 1.0),
              "rms": (f"worst-car {weighting} lateral floor RMS at {v_kmh:.0f} km/h (m/s²)",
                      1.0)}
    ok = np.isfinite(rms)
    title = (f"{len(consist.cars)} cars, {spec.name}; c_yaw varies along each line; "
             f"{int(np.sum(~ok))}/{rms.size} points unstable at {v_kmh:.0f} km/h")
    return LateralTradeoff(("c_yaw", "c_sy"), ("N m s/rad", "N s/m"), (cy, cs),
                           ("critical_kmh", "rms"), ("stability", "ride"),
                           {"critical_kmh": vc, "rms": rms}, ok, pareto_front(vc, rms),
                           nominal, labels, title, sy_end_ratio(consist), float(speed),
                           spec.name, weighting, bool(include_end), float(vmin_kmh),
                           float(vmax_kmh), len(consist.cars))
