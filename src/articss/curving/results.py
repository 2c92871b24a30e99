"""Result objects of steady curving (:mod:`articss.curving`): per wheelset, per element,
per curve, and the flange-contact radius; with ``to_dict`` and ``plot``.

Sign conventions as :mod:`articss.curving`: x forward, y left; ``y_outward`` and
``attack_angle`` are positive toward the outer rail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..plotting.curving import contact_curving_plot, curving_plot
from ..results import field_keys, nonfinite_as_none, result_dict

__all__ = ["WheelsetCurving", "ElementCurving", "CurvingResult", "FlangeLimit", "WheelCurving",
           "ContactWheelsetCurving", "ContactCurvingResult", "Y_OVER_Q_LIMIT"]

#: EN 14363 / UIC 518 limit of a wheel's ``Y/Q`` (sliding 2 m mean, R >= 250 m), printed
#: beside Nadal's limit of the profile; a steady curving value is compared with it as an
#: indicator.
Y_OVER_Q_LIMIT = 0.8


@dataclass(frozen=True)
class WheelsetCurving:
    """Steady curving state of one wheelset (SI; signs in the model frame unless stated).

    Attributes
    ----------
    name : str
        ``truckK.wsJ``.
    position_m : float
        Distance behind the leading wheelset (m).
    y_rel : float
        Lateral displacement relative to the track centreline (m, +y left).
    y_outward : float
        The same toward the outer rail (m); pure rolling is ``a r0 / (lambda R)``.
    yaw_rel : float
        Yaw relative to the track tangent (rad, model sign).
    attack_angle : float
        Angle of attack (rad), positive when the front points toward the outer rail.
    flange_contact : bool
        ``|y_rel| > flange_clearance``: the linear result is invalid.
    creepage_long : tuple of float
        Longitudinal creepages of the left and right wheel (-).
    creepage_lat, creepage_spin : float
        Lateral creepage (-) and spin creepage (1/m).
    force_long : tuple of float
        Longitudinal creep forces on the left and right wheel (N, +x forward).
    creep_lateral : float
        Lateral creep force on the wheelset, both wheels (N, +y).
    rail_lateral : float
        Total lateral wheel-rail force on the wheelset: creep plus the lateral resultant of
        the normal forces (N, +y).
    track_shift_force : float
        ΣY, the lateral force of the axle on the track (N, +y): ``-rail_lateral`` and, with
        ``wheelset_roll="consistent"``, the lateral reaction of the primary roll moment
        through the rail-imposed wheelset roll (``Gamma/a`` times it), so that the axles'
        ΣY balance the inertial loads exactly.
    wear_number : float
        ``T gamma``, summed over both wheels (N), longitudinal and lateral terms.
    axle_load : float
        Static axle load P of the wheelset's truck, counted from the consist's masses
        (:func:`articss.contact.static_loads`; not the typed ``w_app``) (N).
    prudhomme_limit : float
        ``10 + P/3`` kN (N), P the static axle load.
    creep_load_ratio : float
        Largest wheel creep-force resultant over the static wheel load ``P/2`` (-); linear creep
        overestimates the forces once it nears the friction coefficient (~0.3 dry).
    """

    name: str
    position_m: float
    y_rel: float
    y_outward: float
    yaw_rel: float
    attack_angle: float
    flange_contact: bool
    creepage_long: tuple
    creepage_lat: float
    creepage_spin: float
    force_long: tuple
    creep_lateral: float
    rail_lateral: float
    track_shift_force: float
    wear_number: float
    axle_load: float
    prudhomme_limit: float
    creep_load_ratio: float

    @property
    def prudhomme_ok(self) -> bool:
        """``|ΣY|`` within the Prud'homme limit."""
        return abs(self.track_shift_force) <= self.prudhomme_limit

    def to_dict(self) -> dict:
        """JSON-ready values (SI).

        Returns
        -------
        dict
            Every field, then ``prudhomme_ok``.
        """
        return result_dict(self, (*field_keys(self), "prudhomme_ok"))


@dataclass(frozen=True)
class ElementCurving:
    """Steady deflection and force of one element (or the pose of one body).

    Attributes
    ----------
    name : str
        e.g. ``truck3.primary_yaw_ws1``, ``truck3.lateral``, ``truck3.yaw_front``,
        ``coupler1.lateral``, ``car2.pose_y``.
    kind : str
        ``"primary"``, ``"secondary"``, ``"inter-car"``, ``"coupler"`` or ``"body"``.
    deflection : float
        m or rad (a body: its displacement or yaw relative to the track at its cg).
    unit : str
        Unit of ``deflection``.
    force : float
        Spring force (N) or moment (N m); 0 for a body. Dampers carry none in steady state.
    """

    name: str
    kind: str
    deflection: float
    unit: str
    force: float

    def to_dict(self) -> dict:
        """JSON-ready values (SI; the deflection in :attr:`unit`).

        Returns
        -------
        dict
            Every field.
        """
        return result_dict(self)


@dataclass(frozen=True)
class CurvingResult:
    """Steady curving state of a consist on one curve.

    Attributes
    ----------
    radius_m : float
        Curve radius (m).
    direction : str
        ``"left"`` or ``"right"``.
    speed : float or None
        m/s (None when only the cant deficiency was given).
    cant_m : float or None
        Cant (m), when given.
    cant_deficiency_m : float
        m (negative: cant excess).
    accel : float
        Unbalanced lateral acceleration in the track plane, toward the outside (m/s²).
    flange_clearance : float
        m.
    wheelsets : tuple of WheelsetCurving
    elements : tuple of ElementCurving
    q : numpy.ndarray
        Relative coordinates (m, rad), model order.
    labels : tuple of str
        Coordinate labels.
    notes : tuple of str
    """

    radius_m: float
    direction: str
    speed: float | None
    cant_m: float | None
    cant_deficiency_m: float
    accel: float
    flange_clearance: float
    wheelsets: tuple
    elements: tuple = field(repr=False)
    q: np.ndarray = field(repr=False)
    labels: tuple = field(repr=False)
    notes: tuple = ()

    @property
    def flange_contact(self) -> bool:
        """True if any wheelset exceeds the flange clearance."""
        return any(w.flange_contact for w in self.wheelsets)

    @property
    def linear_valid(self) -> bool:
        """False when a wheelset reaches the flange: the linear result does not hold."""
        return not self.flange_contact

    @property
    def max_attack(self) -> float:
        """Largest angle of attack magnitude (rad)."""
        return max(abs(w.attack_angle) for w in self.wheelsets)

    @property
    def max_wear(self) -> float:
        """Largest wear number (N)."""
        return max(w.wear_number for w in self.wheelsets)

    @property
    def max_y(self) -> float:
        """Largest ``|y_rel|`` (m)."""
        return max(abs(w.y_rel) for w in self.wheelsets)

    def wheelset(self, name: str) -> WheelsetCurving:
        """One wheelset by name.

        Parameters
        ----------
        name : str
            ``truckK.wsJ``.

        Returns
        -------
        WheelsetCurving
        """
        for w in self.wheelsets:
            if w.name == name:
                return w
        raise KeyError(f"no wheelset {name!r}")

    def element(self, name: str) -> ElementCurving:
        """One element by name.

        Parameters
        ----------
        name : str
            e.g. ``truck2.lateral``.

        Returns
        -------
        ElementCurving
        """
        for e in self.elements:
            if e.name == name:
                return e
        raise KeyError(f"no element {name!r}")

    def to_dict(self) -> dict:
        """JSON-ready summary (SI units).

        Returns
        -------
        dict
            The curve (``radius_m``, ``direction``, ``speed_m_s``, ``cant_m``,
            ``cant_deficiency_m``, ``unbalanced_acceleration_m_s2``, ``flange_clearance_m``),
            ``linear_valid``, ``flange_contact``, ``wheelsets`` and ``elements`` (their
            ``to_dict`` each) and ``notes``; not the state vector.
        """
        return result_dict(self, (
            "radius_m", "direction", ("speed_m_s", "speed"), "cant_m", "cant_deficiency_m",
            ("unbalanced_acceleration_m_s2", "accel"), ("flange_clearance_m", "flange_clearance"),
            "linear_valid", "flange_contact", "wheelsets", "elements", "notes"))

    def plot(self, axes=None, title: str | None = None):
        """Offset, attack angle and wear number along the train:
        :func:`articss.plotting.curving_plot`.

        Parameters
        ----------
        axes : sequence of 3 matplotlib.axes.Axes, optional
            Default a new figure.
        title : str, optional
            Figure title (default names the curve).

        Returns
        -------
        control.ControlPlot
        """
        return curving_plot(self, axes=axes, title=title)


@dataclass(frozen=True)
class FlangeLimit:
    """The smallest radius at which no wheelset reaches the flange.

    Attributes
    ----------
    radius_m : float or None
        m; None when every radius has flange contact (the cant deficiency alone exceeds the
        clearance).
    wheelset : str or None
        The first wheelset to reach the flange there.
    cant_deficiency_m : float or None
        Cant deficiency at that radius (m).
    speed : float or None
        m/s, when given.
    cant_m : float or None
        m, when given.
    upper_radius_m : float or None
        When large radii have flange contact too (the cant excess or deficiency pushes a
        wheelset to the flange on gentle curves), the largest radius without contact (m).
    """

    radius_m: float | None
    wheelset: str | None
    cant_deficiency_m: float | None
    speed: float | None
    cant_m: float | None
    upper_radius_m: float | None = None


# --------------------------------------------------------------------------- with a contact
@dataclass(frozen=True)
class WheelCurving:
    """One wheel of a wheelset curving on the contact table (SI).

    Attributes
    ----------
    side : str
        ``"left"`` or ``"right"``.
    outer : bool
        The wheel runs on the outer rail of the curve.
    y_force : float
        Lateral force of the wheel on its rail, positive toward the rail's field side (N):
        the ``Y`` of ``Y/Q``.
    q_force : float
        Vertical force of the wheel on its rail (N): ``Q``.
    y_over_q : float
        ``Y/Q`` (-).
    nadal_limit : float
        Nadal's limit ``(tan g - mu)/(1 + mu tan g)`` for the wheel's largest flange angle
        ``g`` and the friction coefficient (-).
    flange_contact : bool
        The flange face touches the rail: two-point contact, the flange point carrying its
        own normal and creep forces.
    two_point : bool
        Two contact points: the flange, or a second zone the table flags at the tread.
    tread_normal, flange_normal : float
        Normal forces of the tread and flange points (N; 0 for a flange out of contact).
    contact_angle_deg : float
        Contact angle of the tread point (deg, toward the flange, track frame).
    rolling_radius : float
        Rolling radius of the tread point (m).
    creepage : tuple of float
        Longitudinal, lateral (-) and spin (1/m) creepage of the tread point.
    creep_force : tuple of float
        Longitudinal and lateral (contact plane) creep force on the wheel at the tread (N).
    flange_creep_force : tuple of float or None
        The same at the flange point (N), None out of flange contact.
    saturation : float
        Largest ``|F_creep| / (mu N)`` of the wheel's points (-).
    """

    side: str
    outer: bool
    y_force: float
    q_force: float
    y_over_q: float
    nadal_limit: float
    flange_contact: bool
    two_point: bool
    tread_normal: float
    flange_normal: float
    contact_angle_deg: float
    rolling_radius: float
    creepage: tuple
    creep_force: tuple
    flange_creep_force: tuple | None
    saturation: float

    @property
    def nadal_ok(self) -> bool:
        """``Y/Q`` within Nadal's limit."""
        return self.y_over_q <= self.nadal_limit

    @property
    def y_over_q_ok(self) -> bool:
        """``Y/Q`` within EN 14363's 0.8 (:data:`Y_OVER_Q_LIMIT`)."""
        return self.y_over_q <= Y_OVER_Q_LIMIT

    @property
    def saturated(self) -> bool:
        """A point's creep force reaches 95 % of ``mu N``."""
        from ..contact.wheelset import SATURATION_RATIO

        return self.saturation >= SATURATION_RATIO

    def to_dict(self) -> dict:
        """JSON-ready values (SI), then ``nadal_ok``, ``y_over_q_limit``, ``y_over_q_ok`` and
        ``saturated``.

        Returns
        -------
        dict
        """
        return result_dict(self, (*field_keys(self), "nadal_ok",
                                  ("y_over_q_limit", lambda w: Y_OVER_Q_LIMIT), "y_over_q_ok",
                                  "saturated"))


@dataclass(frozen=True)
class ContactWheelsetCurving:
    """Steady curving state of one wheelset on the contact table (SI; model-frame signs).

    Attributes
    ----------
    name : str
        ``truckK.wsJ``.
    position_m : float
        Distance behind the leading wheelset (m).
    y_rel, y_outward : float
        Lateral displacement relative to the track centreline (m, +y left), and toward the
        outer rail.
    yaw_rel, attack_angle : float
        Yaw relative to the tangent (rad, model sign) and angle of attack (positive with the
        front toward the outer rail).
    flange_contact : bool
        A wheel's flange touches its rail (two-point contact): a result, not an invalidity.
    two_point : bool
        A wheel has two contact points.
    wheels : tuple of WheelCurving
        Left and right wheel.
    force_long : tuple of float
        Longitudinal creep force on the left and right wheel (N, both points).
    creep_lateral : float
        Lateral creep force on the wheelset, track frame (N, +y).
    rail_lateral : float
        Total lateral force of the rails on the wheelset (N, +y): creep and normal forces.
    track_shift_force : float
        ΣY, the axle's lateral force on the track (N, +y): ``-rail_lateral``.
    wear_number : float
        ``T gamma`` over every contact point (N): longitudinal and lateral terms.
    axle_load : float
        Static axle load P (N, :func:`articss.contact.static_loads`).
    prudhomme_limit : float
        ``10 + P/3`` kN (N).
    creep_load_ratio : float
        Largest ``|F_creep| / N`` of the wheelset's points (-), against ``mu``.
    creep_saturated : bool
        A point's creep force reaches 95 % of ``mu N``.
    roll : float
        Wheelset roll from the table (rad).
    spin_ratio : float
        ``Omega r0 / V`` from the wheelset's pitch equilibrium (-).
    """

    name: str
    position_m: float
    y_rel: float
    y_outward: float
    yaw_rel: float
    attack_angle: float
    flange_contact: bool
    two_point: bool
    wheels: tuple
    force_long: tuple
    creep_lateral: float
    rail_lateral: float
    track_shift_force: float
    wear_number: float
    axle_load: float
    prudhomme_limit: float
    creep_load_ratio: float
    creep_saturated: bool
    roll: float
    spin_ratio: float

    @property
    def prudhomme_ok(self) -> bool:
        """``|ΣY|`` within the Prud'homme limit."""
        return abs(self.track_shift_force) <= self.prudhomme_limit

    @property
    def y_over_q(self) -> tuple:
        """``Y/Q`` of the left and right wheel."""
        return tuple(w.y_over_q for w in self.wheels)

    @property
    def max_y_over_q(self) -> float:
        """The larger wheel ``Y/Q``."""
        return max(self.y_over_q)

    @property
    def nadal_ok(self) -> bool:
        """Both wheels within Nadal's limit."""
        return all(w.nadal_ok for w in self.wheels)

    def to_dict(self) -> dict:
        """JSON-ready values (SI): every field (``wheels`` as their ``to_dict``), then
        ``y_over_q``, ``prudhomme_ok`` and ``nadal_ok``.

        Returns
        -------
        dict
        """
        return result_dict(self, (*field_keys(self), "y_over_q", "prudhomme_ok", "nadal_ok"))


@dataclass(frozen=True)
class ContactCurvingResult:
    """Steady curving of a consist on real wheels and rails (:func:`articss.curving.curve_contact`).

    Attributes
    ----------
    radius_m : float
    direction : str
    speed : float or None
        m/s.
    cant_m : float or None
        m.
    cant_deficiency_m : float
        m.
    accel : float
        Unbalanced lateral acceleration toward the outside (m/s²).
    kappa : float
        Signed curvature (1/m).
    contact : str or None
        The wheel-rail pair (``"S1002/60E1/40"``), None for a table given directly.
    law : str
        Creep-force law.
    mu : float
        Friction coefficient.
    flange_onset_m : tuple
        Lateral play to two-point flange contact, left and right (m; None without flange).
    iterations : int
        Newton iterations in all.
    continuation_steps : int
        Steps of the continuation (0: Newton from the linear curving converged).
    equilibrium : bool
        A steady state exists and was found; False with ``reason`` and no wheelsets
        otherwise.
    reason : str or None
        Why there is no equilibrium.
    wheelsets : tuple of ContactWheelsetCurving
    elements : tuple of ElementCurving
    q : numpy.ndarray or None
        Coordinates relative to the curve (m, rad).
    labels : tuple of str
    notes : tuple of str
    """

    radius_m: float
    direction: str
    speed: float | None
    cant_m: float | None
    cant_deficiency_m: float
    accel: float
    kappa: float
    contact: str | None
    law: str
    mu: float
    flange_onset_m: tuple
    iterations: int
    continuation_steps: int
    equilibrium: bool
    reason: str | None
    wheelsets: tuple
    elements: tuple = field(repr=False)
    q: np.ndarray | None = field(repr=False)
    labels: tuple = field(repr=False)
    notes: tuple = ()

    #: Which model answered (the CLI's ``model`` key).
    model = "contact"
    #: EN 14363's limit of a wheel's ``Y/Q`` (:data:`Y_OVER_Q_LIMIT`).
    y_over_q_limit = Y_OVER_Q_LIMIT

    @property
    def flange_contact(self) -> bool:
        """A wheel touches its flange (two-point contact)."""
        return any(w.flange_contact for w in self.wheelsets)

    @property
    def flange_clearance(self) -> float | None:
        """The smaller flange onset (m), the contact's play to flange contact."""
        vals = [v for v in self.flange_onset_m if v is not None]
        return min(vals) if vals else None

    def _max(self, fn) -> float:
        return max((fn(w) for w in self.wheelsets), default=math.nan)

    @property
    def max_attack(self) -> float:
        """Largest angle of attack magnitude (rad)."""
        return self._max(lambda w: abs(w.attack_angle))

    @property
    def max_wear(self) -> float:
        """Largest wear number (N)."""
        return self._max(lambda w: w.wear_number)

    @property
    def max_y(self) -> float:
        """Largest ``|y_rel|`` (m)."""
        return self._max(lambda w: abs(w.y_rel))

    @property
    def max_y_over_q(self) -> float:
        """Largest wheel ``Y/Q`` (-)."""
        return self._max(lambda w: w.max_y_over_q)

    @property
    def max_shift_ratio(self) -> float:
        """Largest ``|ΣY|`` over its Prud'homme limit (-)."""
        return self._max(lambda w: abs(w.track_shift_force) / w.prudhomme_limit)

    @property
    def creep_saturated(self) -> bool:
        """A contact point's creep force reaches 95 % of ``mu N``."""
        return any(w.creep_saturated for w in self.wheelsets)

    def wheelset(self, name: str) -> ContactWheelsetCurving:
        """One wheelset by name.

        Parameters
        ----------
        name : str
            ``truckK.wsJ``.

        Returns
        -------
        ContactWheelsetCurving
        """
        for w in self.wheelsets:
            if w.name == name:
                return w
        raise KeyError(f"no wheelset {name!r}")

    def to_dict(self) -> dict:
        """JSON-ready summary (SI).

        Returns
        -------
        dict
            ``model``, the curve, the contact and its law, ``equilibrium``, ``reason``,
            ``flange_contact``, the largest ``Y/Q`` and ΣY ratio, ``wheelsets``,
            ``elements``, ``iterations``, ``continuation_steps`` and ``notes``.
        """
        return result_dict(self, (
            "model", "radius_m", "direction", ("speed_m_s", "speed"), "cant_m",
            "cant_deficiency_m", ("unbalanced_acceleration_m_s2", "accel"), "contact", "law",
            "mu", "flange_onset_m", "equilibrium", "reason", "flange_contact",
            ("max_y_over_q", nonfinite_as_none("max_y_over_q")),
            ("max_shift_ratio", nonfinite_as_none("max_shift_ratio")), "creep_saturated",
            "wheelsets", "elements", "iterations", "continuation_steps", "notes"))

    def plot(self, axes=None, title: str | None = None):
        """Offset, attack angle, ``Y/Q`` and ΣY along the train:
        :func:`articss.plotting.curving.contact_curving_plot`.

        Parameters
        ----------
        axes : 2x2 array of matplotlib.axes.Axes, optional
            Default a new figure.
        title : str, optional
            Figure title.

        Returns
        -------
        control.ControlPlot
        """
        return contact_curving_plot(self, axes=axes, title=title)
