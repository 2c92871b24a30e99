"""Result objects of steady curving (:mod:`articss.curving`): per wheelset, per element,
per curve, and the flange-contact radius; with ``to_dict`` and ``plot``.

Sign conventions as :mod:`articss.curving`: x forward, y left; ``y_outward`` and
``attack_angle`` are positive toward the outer rail.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..plotting.curving import curving_plot
from ..results import field_keys, result_dict

__all__ = ["WheelsetCurving", "ElementCurving", "CurvingResult", "FlangeLimit"]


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
        Static axle load ``2 W_app`` (N).
    prudhomme_limit : float
        ``10 + P/3`` kN (N).
    creep_load_ratio : float
        Largest wheel creep-force resultant over the wheel load ``W_app`` (-); linear creep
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
