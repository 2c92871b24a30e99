"""Kinematic (Klingel) frequencies of a free wheelset and of a free rigid truck (report §2.5),
and of every truck of a consist from its own values (:func:`truck_kinematics`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["kinematic_frequency_wheelset", "kinematic_frequency_truck", "TruckKinematics",
           "truck_kinematics", "KinematicCurves", "kinematic_curves",
           "kinematic_frequencies_figure"]


def kinematic_frequency_wheelset(speed, conicity: float, a: float, r0: float):
    """Kinematic (Klingel) frequency of a free wheelset, eq. 2-28.

    Parameters
    ----------
    speed : float or array_like
        m/s.
    conicity : float
        Effective conicity (-).
    a : float
        Semi-gauge, m.
    r0 : float
        Rolling radius, m.

    Returns
    -------
    float or numpy.ndarray
        Hz.
    """
    speed = np.asarray(speed, dtype=float)
    return speed / (2 * np.pi) * np.sqrt(conicity / (a * r0))


def kinematic_frequency_truck(speed, conicity: float, a: float, r0: float, d_f: float,
                              d_r: float, f11: float | None = None, f33: float | None = None):
    """Kinematic frequency of a free rigid truck.

    Parameters
    ----------
    speed : float or array_like
        m/s.
    conicity, a, r0 : float
        As :func:`kinematic_frequency_wheelset`.
    d_f, d_r : float
        Truck cg to front and rear wheelset, m.
    f11, f33 : float, optional
        Creep coefficients (N). Omitted: eq. 2-29 as printed, which assumes ``f11 = f33``.
        Given: the rigid-truck kinematic frequency with the creep ratio,
        ``f_w / sqrt(1 + (f11/f33) (d/a)^2)`` with ``d = (d_f + d_r)/2``.

    Returns
    -------
    float or numpy.ndarray
        Hz.
    """
    ratio = 1.0 if f11 is None or f33 is None else f11 / f33
    d = (d_f + d_r) / 2
    return kinematic_frequency_wheelset(speed, conicity, a, r0) / np.sqrt(1 + ratio * (d / a) ** 2)


@dataclass(frozen=True)
class TruckKinematics:
    """Kinematic frequencies of one truck of a consist, from that truck's own values.

    Attributes
    ----------
    truck : int
        Truck number (1 = front).
    name : str
        ``"truck3"``.
    conicity : float
        The truck's effective conicity (-).
    speed : float
        m/s.
    wheelset_hz : float
        Free-wheelset kinematic frequency of its wheelsets, eq. 2-28 (Hz).
    truck_hz : float
        Free rigid-truck kinematic frequency, eq. 2-29 as printed (``f11 = f33``), Hz.
    truck_creep_hz : float
        The same with the truck's creep ratio ``f11/f33`` (Hz); the one the critical-speed
        engines bound their frequency window with
        (:func:`articss.stability.engines.truck_kinematic_factor`).
    """

    truck: int
    name: str
    conicity: float
    speed: float
    wheelset_hz: float
    truck_hz: float
    truck_creep_hz: float


def truck_kinematics(consist, speed: float) -> tuple[TruckKinematics, ...]:
    """Kinematic frequencies of every truck of a consist at one speed.

    Each truck's frequencies use its own resolved values (``conicity``, ``a``, ``r0``,
    ``d_f``, ``d_r``, ``f11``, ``f33`` of :attr:`articss.consist.Truck.values`), so that
    per-element overrides (``truck.first.conicity``) and the conventional trucks of a mixed
    consist are read as the lateral model reads them.

    Parameters
    ----------
    consist : Consist
        From :func:`articss.articulated`, :func:`articss.mixed` or
        :meth:`articss.models.factory.ModelPoint.consist`.
    speed : float
        m/s.

    Returns
    -------
    tuple of TruckKinematics
        One per truck, front first.
    """
    v = float(speed)
    out = []
    for t in consist.trucks:
        p = t.values
        lam, a, r0 = p["conicity"], p["a"], p["r0"]
        out.append(TruckKinematics(
            t.number, t.name, float(lam), v,
            float(kinematic_frequency_wheelset(v, lam, a, r0)),
            float(kinematic_frequency_truck(v, lam, a, r0, p["d_f"], p["d_r"])),
            float(kinematic_frequency_truck(v, lam, a, r0, p["d_f"], p["d_r"], p["f11"],
                                            p["f33"]))))
    return tuple(out)


@dataclass(frozen=True)
class KinematicCurves:
    """Kinematic frequency against speed, one curve per conicity (report Figures 2-10, 2-11).

    Attributes
    ----------
    kind : {"wheelset", "truck"}
        Free wheelset (eq. 2-28) or free rigid truck (eq. 2-29).
    speeds_kmh : numpy.ndarray
        km/h.
    conicities : tuple of float
        Effective conicities (-), one curve each.
    frequencies_hz : numpy.ndarray
        ``(len(conicities), len(speeds_kmh))`` (Hz).
    creep_ratio : bool
        Truck curves with the creep ratio ``f11/f33`` instead of eq. 2-29's ``f11 = f33``.
    """

    kind: str
    speeds_kmh: np.ndarray
    conicities: tuple[float, ...]
    frequencies_hz: np.ndarray
    creep_ratio: bool = False

    def plot(self, ax=None, *, reference=None, reference_label: str = "report", marks=None,
             title=None):
        """Draw the curves (:func:`articss.plotting.kinematic_frequency_plot`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.
        reference : tuple of (v_kmh, f_hz), optional
            Published value(s), drawn as crosses.
        reference_label : str
            Legend entry of ``reference``.
        marks : mapping of str to float, optional
            Labelled vertical lines at speeds (km/h).
        title : str, optional
            Axes title.

        Returns
        -------
        control.ControlPlot
        """
        from ..plotting.stability import kinematic_frequency_plot

        return kinematic_frequency_plot(self, ax=ax, reference=reference,
                                        reference_label=reference_label, marks=marks,
                                        title=title)


def kinematic_curves(params, speeds_kmh=None, conicities=(0.015, 0.025, 0.035, 0.045, 0.055),
                     kind: str = "wheelset", creep_ratio: bool = False) -> KinematicCurves:
    """Kinematic frequency against speed for several conicities (report Figures 2-10, 2-11).

    Parameters
    ----------
    params : Parameters
        Parameter set (``a``, ``r0``, ``d_f``, ``d_r``, ``f11``, ``f33``).
    speeds_kmh : array_like, optional
        Speeds (km/h); default 0-400 km/h in 5 km/h steps.
    conicities : sequence of float
        Effective conicities (-), one curve each.
    kind : {"wheelset", "truck"}
        Free wheelset (eq. 2-28) or free rigid truck (eq. 2-29).
    creep_ratio : bool
        For ``kind="truck"``: the creep-ratio form instead of eq. 2-29's ``f11 = f33``.

    Returns
    -------
    KinematicCurves

    Raises
    ------
    ValueError
        An unknown ``kind``.
    """
    v = np.linspace(0, 400, 81) if speeds_kmh is None else np.asarray(speeds_kmh, float)
    if kind not in ("wheelset", "truck"):
        raise ValueError(f"kind must be 'wheelset' or 'truck', got {kind!r}")
    rows = []
    for lam in conicities:
        if kind == "wheelset":
            rows.append(kinematic_frequency_wheelset(v / 3.6, lam, params.a, params.r0))
        else:
            rows.append(kinematic_frequency_truck(
                v / 3.6, lam, params.a, params.r0, params.d_f, params.d_r,
                *((params.f11, params.f33) if creep_ratio else (None, None))))
    return KinematicCurves(kind, v, tuple(float(c) for c in conicities), np.array(rows),
                           bool(creep_ratio))


def kinematic_frequencies_figure(params, speeds_kmh=None,
                                 conicities=(0.015, 0.025, 0.035, 0.045, 0.055),
                                 kind: str = "wheelset", ax=None, creep_ratio: bool = False):
    """The figure of :func:`kinematic_curves` in one call (the former
    ``articss.plotting.kinematic_frequencies``; kept for one release through its move).

    Parameters
    ----------
    params : Parameters
        Parameter set.
    speeds_kmh : array_like, optional
        km/h.
    conicities : sequence of float
        One curve each.
    kind : {"wheelset", "truck"}
        Free wheelset or free rigid truck.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    creep_ratio : bool
        Truck curves with the creep ratio.

    Returns
    -------
    control.ControlPlot
        ``kinematic_curves(...).plot(ax=ax)``.
    """
    return kinematic_curves(params, speeds_kmh, conicities, kind, creep_ratio).plot(ax=ax)
