"""Stability at one speed, as every forced response needs it: :func:`require_stable`.

A forced response (a PSD, an RMS value, an H2 norm, a comfort index, a time history on a
random or discrete track) is the steady state of a stable system. At a speed above the
critical speed the free response grows without bound, the steady state does not exist, and
the numbers a solver still returns (an H2 norm from a Lyapunov solve of the wrong sign, a
PSD ``|H(jw)|^2 S(w)`` of a transfer function that exists, a simulated history growing as
``exp(alpha t)``) mean nothing. Every forced-response path of articss calls
:func:`require_stable` first: the one check, here in the stability package, which refuses
with an :class:`UnstablePlantError` naming the speed, the critical speed and the unstable
mode.

Near the critical speed the forced response exists but belongs to a lightly damped mode:
the result of :func:`require_stable`, a :class:`StabilityMargin`, carries the least-damped
mode's damping ratio and frequency, and a note when the damping ratio is below
:data:`LOW_DAMPING` (0.05; a :class:`LowDampingWarning` says the same to a caller whose
result is a plain dictionary). The forced-response results carry the margin (``.stability``)
into their text, JSON and the report. The note names the mode; it does not claim that the
mode dominates a given output (the baseline's car-body roll modes, 0.68 Hz, zeta = 0.03 at
every speed, barely reach the floor; the hunting mode at 300 km/h, zeta = 0.012, does).

Why 0.05: a mode this lightly damped amplifies a harmonic input at its resonance more than
ten times (``Q = 1/(2 zeta)``), and its share of a broadband response variance grows as
``1/zeta``; near a critical speed ``zeta`` falls about linearly with the speed, so the RMS
there grows as ``(V_c - V)^(-1/2)``: the ride figures are those of a consist near hunting,
and they depend on a damping ratio the linear model predicts with little margin (issue 25:
at 300 km/h the 10-car baseline's least-damped mode has ``zeta = 0.012`` and the lateral
floor RMS rises fourfold along the train). The threshold is articss's, not a limit of a
standard.
"""

from __future__ import annotations

import warnings
import weakref
from dataclasses import dataclass

import numpy as np

from ..checks import KMH, check_speed
from ..results import result_dict

__all__ = ["LOW_DAMPING", "UnstablePlantError", "LowDampingWarning", "StabilityMargin",
           "stability_margin", "require_stable"]

#: Damping ratio of the least-damped mode below which a forced response carries a note
#: (module docstring: why 0.05).
LOW_DAMPING = 0.05


class UnstablePlantError(ValueError):
    """A forced response was asked of a plant that is unstable at the requested speed.

    Parameters
    ----------
    message : str
        One line: what was asked, the speed, the critical speed and the unstable mode.
    margin : StabilityMargin
        The stability at the requested speed (its least-damped mode is the unstable one).
    critical_kmh : float or None
        Critical speed (km/h), None when unknown (speed-independent model, failed search).

    Attributes
    ----------
    margin : StabilityMargin
    critical_kmh : float or None
    speed_kmh : float or None
        The requested speed (km/h).
    """

    def __init__(self, message: str, margin: StabilityMargin, critical_kmh: float | None):
        super().__init__(message)
        self.margin = margin
        self.critical_kmh = critical_kmh
        self.speed_kmh = margin.speed_kmh


class LowDampingWarning(UserWarning):
    """A forced response of a plant whose least-damped mode has ``zeta < LOW_DAMPING``."""


@dataclass(frozen=True)
class StabilityMargin:
    """The stability of a model at one speed, as a forced response sees it.

    Attributes
    ----------
    speed : float or None
        m/s; None for a speed-independent model.
    spectral_abscissa : float
        Largest real part of the eigenvalues (1/s); the model is stable when it is negative.
    damping_ratio : float
        Of the least-damped mode (negative: unstable).
    frequency_hz : float
        Natural frequency of the least-damped mode (Hz).
    largest_element : str
        Coordinate with the largest motion in that mode.
    threshold : float
        Damping ratio below which :attr:`low_damping` is set (:data:`LOW_DAMPING`).
    stable : bool
        Every eigenvalue strictly in the left half-plane (relative margin 1e-9, as
        :func:`articss.ride.norms.output_variances`).
    """

    speed: float | None
    spectral_abscissa: float
    damping_ratio: float
    frequency_hz: float
    largest_element: str
    threshold: float
    stable: bool

    @property
    def speed_kmh(self) -> float | None:
        """The speed in km/h (None for a speed-independent model)."""
        return None if self.speed is None else self.speed / KMH

    @property
    def low_damping(self) -> bool:
        """Stable, but the least-damped mode's damping ratio is below :attr:`threshold`."""
        return self.stable and self.damping_ratio < self.threshold

    @property
    def note(self) -> str:
        """One sentence when :attr:`low_damping` (or unstable), else ``""``.

        Returns
        -------
        str
        """
        at = "" if self.speed is None else f" at {self.speed_kmh:.4g} km/h"
        mode = (f"{self.frequency_hz:.3g} Hz, zeta = {self.damping_ratio:.3g}, largest at "
                f"{self.largest_element}")
        if not self.stable:
            return f"unstable{at} ({mode}): no steady-state forced response exists"
        if not self.low_damping:
            return ""
        return (f"least-damped mode{at}: {mode}, below {self.threshold:g}: where it is "
                "excited the forced response is resonant (x"
                f"{1 / (2 * max(self.damping_ratio, 1e-12)):.0f}) and sensitive to the "
                "damping the model predicts (near a critical speed it grows without bound)")

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``speed_kmh``, ``spectral_abscissa``, ``damping_ratio``, ``frequency_hz``,
            ``largest_element``, ``threshold``, ``stable``, ``low_damping``, ``note``.
        """
        return result_dict(self, ("speed_kmh", "spectral_abscissa", "damping_ratio",
                                  "frequency_hz", "largest_element", "threshold", "stable",
                                  "low_damping", "note"))


# model -> {(speed key, threshold): margin}; weak, so a cached model can still be collected
_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_CACHE_PER_MODEL = 16


def _cached(model, key):
    try:
        return _CACHE.get(model, {}).get(key)
    except TypeError:  # unhashable or not weak-referenceable: no cache
        return None


def _store(model, key, margin) -> None:
    try:
        entry = _CACHE.setdefault(model, {})
    except TypeError:
        return
    if len(entry) >= _CACHE_PER_MODEL:
        entry.clear()
    entry[key] = margin


def stability_margin(model, speed: float | None = None, *,
                     threshold: float = LOW_DAMPING) -> StabilityMargin:
    """The stability of a model at one speed: spectral abscissa and least-damped mode.

    One modal table (:func:`articss.stability.modal.modes`), cached per model and speed (a
    loop over outputs or signals at one speed solves once).

    Parameters
    ----------
    model : FirstOrderModel or callable
        Any model of the protocol (as :func:`articss.stability.modal.modes`).
    speed : float, optional
        m/s; optional for a speed-independent model.
    threshold : float
        Damping ratio below which the margin is "low" (default :data:`LOW_DAMPING`).

    Returns
    -------
    StabilityMargin
    """
    from ..models.speed_families import as_speed_model
    from .modal import modes

    model = as_speed_model(model)
    v = None if speed is None else check_speed(speed)
    if not model.speed_dependent:
        v = None
    key = (v, float(threshold))
    hit = _cached(model, key)
    if hit is not None:
        return hit
    with warnings.catch_warnings():  # the km/h hint of modes() is the caller's to give
        warnings.simplefilter("ignore")
        table = modes(model, v, include_overdamped=True)
    lam = np.array([m.eigenvalue for m in table.modes]) if len(table) else np.zeros(1)
    alpha = float(lam.real.max())
    scale = max(1.0, float(np.abs(lam).max()))
    ld = table.least_damped if len(table) else None
    margin = StabilityMargin(
        v, alpha, float(ld.damping_ratio) if ld else 1.0,
        float(ld.frequency_hz) if ld else 0.0, ld.largest_element if ld else "",
        float(threshold), bool(alpha < -1e-9 * scale))
    _store(model, key, margin)
    return margin


def _critical_kmh(model, speed_kmh: float) -> tuple[float | None, str]:
    """Critical speed below ``speed_kmh`` for the message (never raises)."""
    from .search import critical_speed

    vmin = min(20.0, 0.5 * speed_kmh)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = critical_speed(model, vmin_kmh=vmin, vmax_kmh=speed_kmh * (1 + 1e-6))
    except Exception:  # noqa: BLE001 - the refusal stands without the critical speed
        return None, "critical speed not found"
    if res.speed_kmh is None:
        return None, f"no crossing found in {vmin:g}-{speed_kmh:.4g} km/h"
    if res.unstable_at_vmin:
        return float(res.speed_kmh), f"already unstable at {vmin:g} km/h"
    return float(res.speed_kmh), f"critical speed {res.speed_kmh:.1f} km/h"


def require_stable(model, speed: float | None = None, what: str = "forced response", *,
                   threshold: float = LOW_DAMPING, warn: bool = True) -> StabilityMargin:
    """Refuse a forced response of a model that is unstable at ``speed``; else its margin.

    The one stability check of every forced-response path (:mod:`articss.ride`,
    :mod:`articss.design`, the report, the CLI). A stable model with a lightly damped mode
    passes, with a :class:`LowDampingWarning` (``warn=True``) and the note in the returned
    margin.

    Parameters
    ----------
    model : FirstOrderModel or callable
        Any model of the protocol.
    speed : float, optional
        m/s; optional for a speed-independent model.
    what : str
        What was asked (named in the message, e.g. ``"response_psd"``).
    threshold : float
        Low-damping threshold (default :data:`LOW_DAMPING`).
    warn : bool
        Issue a :class:`LowDampingWarning` when the margin is low.

    Returns
    -------
    StabilityMargin
        The stability at ``speed`` (least-damped mode, spectral abscissa).

    Raises
    ------
    UnstablePlantError
        The model is unstable (or marginally stable) at ``speed``; the message names the
        speed, the critical speed below it and the unstable mode's frequency.
    """
    margin = stability_margin(model, speed, threshold=threshold)
    if not margin.stable:
        mode = (f"unstable mode {margin.frequency_hz:.3g} Hz, zeta = "
                f"{margin.damping_ratio:.3g}, largest at {margin.largest_element}")
        if margin.speed is None:
            crit, where = None, "unstable at every speed (speed-independent model)"
            at = ""
        else:
            crit, where = _critical_kmh(model, margin.speed_kmh)
            at = f" at {margin.speed_kmh:.4g} km/h"
        raise UnstablePlantError(
            f"{what}: the model is unstable{at} ({where}; {mode}): a forced response "
            "(steady state) does not exist above the critical speed", margin, crit)
    if warn and margin.low_damping:
        warnings.warn(f"{what}: {margin.note}", LowDampingWarning, stacklevel=3)
    return margin
