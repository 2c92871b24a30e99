"""Eigen-analysis and critical (hunting) speed of lateral models.

The analyses see only the canonical first-order form of a model,
``A(V) = A0 + A1/V + A2 V`` (see :meth:`first_order`), never how it was assembled.

Critical speed (report §2.3): the lowest speed at which an eigenvalue's real part becomes
positive. articss scans the spectral abscissa ``alpha(V) = max Re(lambda)`` on a grid, uses the
exact eigenvalue derivative at each grid point to catch a crossing that rises above zero and
falls back between two grid points, and then bisects to the requested tolerance.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq, minimize_scalar

from .consist import Consist

__all__ = [
    "Mode",
    "ModalResult",
    "CriticalSpeedResult",
    "first_order",
    "modes",
    "critical_speed",
    "spectral_abscissa",
    "kinematic_frequency_wheelset",
    "kinematic_frequency_truck",
    "KMH",
]

#: m/s per km/h.
KMH = 1.0 / 3.6

# An eigenvalue counts as unstable only above this real part (1/s): the spectrum of a
# 200-state model carries rounding of order 1e-10 on eigenvalues that are exactly 0.
_RE_TOL = 1e-7


def _blas_limits():
    """Context limiting BLAS threads: small dense eigen-solves run faster single-threaded."""
    try:
        from threadpoolctl import threadpool_limits

        return threadpool_limits(1, user_api="blas")
    except ImportError:  # pragma: no cover
        import contextlib

        return contextlib.nullcontext()


@dataclass(frozen=True)
class FirstOrder:
    """``A(V) = A0 + A1/V + A2 V`` for states ``[q, q']`` (V in m/s)."""

    A0: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    labels: tuple[str, ...]

    def A(self, speed: float) -> np.ndarray:
        """State matrix at ``speed`` (m/s)."""
        return self.A0 + self.A1 / speed + self.A2 * speed

    def dA(self, speed: float) -> np.ndarray:
        """Derivative of the state matrix with respect to speed (per m/s)."""
        return -self.A1 / speed**2 + self.A2


def first_order(model) -> FirstOrder:
    """Canonical first-order form of a lateral model (cached on the model).

    Parameters
    ----------
    model : LateralModel

    Returns
    -------
    FirstOrder
        With ``A(V)`` and ``dA(V)``.
    """
    cached = getattr(model, "_first_order_cache", None)
    if cached is not None:
        return cached
    n = model.n_dof
    Minv = np.linalg.inv(model.M)
    A0 = np.zeros((2 * n, 2 * n))
    A0[:n, n:] = np.eye(n)
    A0[n:, :n] = -Minv @ model.K
    A0[n:, n:] = -Minv @ model.C0
    A1 = np.zeros_like(A0)
    A1[n:, n:] = -Minv @ model.C1
    A2 = np.zeros_like(A0)
    A2[n:, n:] = -Minv @ model.C2
    fo = FirstOrder(A0, A1, A2, tuple(model.dof_labels))
    try:
        model._first_order_cache = fo
    except AttributeError:  # pragma: no cover
        pass
    return fo


@dataclass(frozen=True)
class Mode:
    """One eigen-solution.

    Attributes
    ----------
    eigenvalue : complex
        1/s; the member with non-negative imaginary part of a conjugate pair.
    frequency_hz : float
        Damped natural frequency ``|Im(lambda)| / 2 pi`` (Hz); 0 for a real eigenvalue.
    natural_frequency_hz : float
        Undamped natural frequency ``|lambda| / 2 pi`` (Hz).
    damping_ratio : float
        ``-Re(lambda) / |lambda|``; negative for an unstable mode.
    shape : numpy.ndarray
        Complex coordinate vector (positions only), normalised so that its largest element is
        ``1∠0`` (report §2.5.1).
    largest_element : str
        Label of that element.
    labels : tuple of str
        Coordinate labels of ``shape``.
    """

    eigenvalue: complex
    frequency_hz: float
    natural_frequency_hz: float
    damping_ratio: float
    shape: np.ndarray = field(repr=False)
    largest_element: str
    labels: tuple[str, ...] = field(repr=False)

    def component(self, label: str) -> complex:
        """Element of the mode shape for coordinate ``label``."""
        return complex(self.shape[self.labels.index(label)])

    def to_dict(self) -> dict:
        """JSON-ready summary (no shape)."""
        return {
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "real": float(np.real(self.eigenvalue)),
            "imag": float(np.imag(self.eigenvalue)),
            "largest_element": self.largest_element,
        }

    def plot(self, ax=None, **kw):
        """Report-style mode-shape plot (Figure 2-12); see :func:`articss.plotting.mode_shape`."""
        from .plotting import mode_shape

        return mode_shape(self, ax=ax, **kw)


@dataclass(frozen=True)
class ModalResult:
    """All modes of a model at one speed, least damped first.

    Attributes
    ----------
    speed : float
        m/s.
    modes : tuple of Mode
    """

    speed: float
    modes: tuple[Mode, ...]

    @property
    def speed_kmh(self) -> float:
        """Speed in km/h."""
        return self.speed / KMH

    def __len__(self) -> int:
        return len(self.modes)

    def __getitem__(self, i) -> Mode:
        return self.modes[i]

    def __iter__(self):
        return iter(self.modes)

    @property
    def least_damped(self) -> Mode:
        """The mode with the smallest damping ratio."""
        return self.modes[0]

    def to_list(self) -> list[dict]:
        """JSON-ready list of mode summaries."""
        return [m.to_dict() for m in self.modes]


def _make_mode(lam: complex, vec: np.ndarray, labels) -> Mode:
    n = len(labels)
    x = vec[:n]
    k = int(np.argmax(np.abs(x)))
    shape = x / x[k] if abs(x[k]) > 0 else x
    mag = abs(lam)
    zeta = -lam.real / mag if mag > 0 else 1.0
    return Mode(complex(lam), abs(lam.imag) / (2 * np.pi), mag / (2 * np.pi), float(zeta), shape,
                labels[k], tuple(labels))


def _check_speed(speed) -> float:
    try:
        v = float(speed)
    except (TypeError, ValueError):
        raise ValueError(f"speed must be a number (m/s), got {speed!r}") from None
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"speed must be finite and > 0 m/s, got {speed!r}")
    return v


def _as_model(model_or_consist):
    from .lateral import LateralModel, lateral_model

    if isinstance(model_or_consist, Consist):
        return lateral_model(model_or_consist)
    if isinstance(model_or_consist, LateralModel) or hasattr(model_or_consist, "first_order"):
        return model_or_consist
    raise TypeError(
        f"expected a Consist or a LateralModel, got {type(model_or_consist).__name__}"
    )


def _fo(model) -> FirstOrder:
    return model.first_order() if hasattr(model, "first_order") else first_order(model)


def modes(model, speed: float) -> ModalResult:
    """Eigenvalues, frequencies, damping ratios and mode shapes at a forward speed.

    Parameters
    ----------
    model : LateralModel or Consist
        A consist is assembled with default options.
    speed : float
        Forward speed, m/s (> 0).

    Returns
    -------
    ModalResult
        One entry per conjugate pair (and per real eigenvalue), least damped first.
    """
    model = _as_model(model)
    v = _check_speed(speed)
    fo = _fo(model)
    with _blas_limits():
        lam, vec = np.linalg.eig(fo.A(v))
    keep = lam.imag >= 0
    out = [_make_mode(lam[i], vec[:, i], fo.labels) for i in np.flatnonzero(keep)]
    out.sort(key=lambda m: (m.damping_ratio, -m.frequency_hz))
    return ModalResult(v, tuple(out))


def spectral_abscissa(model, speed: float, derivative: bool = False):
    """Largest real part of the eigenvalues at ``speed`` (1/s), optionally with d/dV.

    Parameters
    ----------
    model : LateralModel
    speed : float
        m/s.
    derivative : bool
        Also return ``d alpha / dV`` (1/m) from the eigenvalue derivative
        ``w^H (dA/dV) v / (w^H v)`` of the rightmost eigenvalue.

    Returns
    -------
    float or (float, float)
    """
    fo = _fo(model)
    v = _check_speed(speed)
    with _blas_limits():
        if not derivative:
            return float(np.linalg.eigvals(fo.A(v)).real.max())
        lam, wl, vr = sla.eig(fo.A(v), left=True, right=True)
    i = int(np.argmax(lam.real))
    w, x = wl[:, i], vr[:, i]
    dlam = (w.conj() @ fo.dA(v) @ x) / (w.conj() @ x)
    return float(lam[i].real), float(dlam.real)


@dataclass(frozen=True)
class CriticalSpeedResult:
    """Outcome of a critical-speed search.

    Attributes
    ----------
    speed_kmh : float or None
        Lowest speed (km/h) at which the model becomes unstable within the searched range;
        ``None`` when it is stable throughout.
    frequency_hz, damping_ratio : float or None
        Of the critical mode at ``speed_kmh`` (damping ratio ~ 0 by construction).
    largest_element : str or None
        Label of the critical mode's largest element.
    mode : Mode or None
        The critical mode.
    vmin_kmh, vmax_kmh : float
        The searched range.
    unstable_ranges_kmh : tuple of (float, float or None)
        Every speed interval of instability found in the range; a second entry shows
        re-stabilisation above the critical speed; ``None`` as upper end means unstable up to
        ``vmax_kmh``.
    unstable_at_vmin : bool
        True if the model is already unstable at ``vmin_kmh`` (then ``speed_kmh`` is
        ``vmin_kmh`` and is only an upper bound).
    evaluations : int
        Number of eigen-solves used.
    """

    speed_kmh: float | None
    frequency_hz: float | None
    damping_ratio: float | None
    largest_element: str | None
    mode: Mode | None = field(repr=False)
    vmin_kmh: float = 0.0
    vmax_kmh: float = 0.0
    unstable_ranges_kmh: tuple = ()
    unstable_at_vmin: bool = False
    evaluations: int = 0

    @property
    def stable(self) -> bool:
        """True when no instability was found in ``[vmin_kmh, vmax_kmh]``."""
        return self.speed_kmh is None

    @property
    def speed(self) -> float | None:
        """Critical speed in m/s (None when stable throughout)."""
        return None if self.speed_kmh is None else self.speed_kmh * KMH

    @property
    def message(self) -> str:
        """Plain-language outcome."""
        if self.speed_kmh is None:
            return f"stable throughout {self.vmin_kmh:g}-{self.vmax_kmh:g} km/h"
        if self.unstable_at_vmin:
            return f"already unstable at the lowest searched speed {self.vmin_kmh:g} km/h"
        return (f"critical speed {self.speed_kmh:.1f} km/h, {self.frequency_hz:.3f} Hz, "
                f"largest element {self.largest_element}")

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "critical_speed_kmh": self.speed_kmh,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "largest_element": self.largest_element,
            "unstable_ranges_kmh": [list(r) for r in self.unstable_ranges_kmh],
            "unstable_at_vmin": self.unstable_at_vmin,
            "vmin_kmh": self.vmin_kmh,
            "vmax_kmh": self.vmax_kmh,
            "message": self.message,
        }


def critical_speed(
    model_or_consist,
    vmin_kmh: float = 20.0,
    vmax_kmh: float = 600.0,
    tol_kmh: float = 0.01,
    step_kmh: float = 10.0,
    progress: Callable[[float], None] | None = None,
) -> CriticalSpeedResult:
    """Lowest speed at which the lateral model becomes unstable (hunting).

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
    vmin_kmh, vmax_kmh : float
        Search range, km/h (0 < vmin < vmax).
    tol_kmh : float
        Bracket width at which bisection stops, km/h (default 0.01).
    step_kmh : float
        Scan grid step, km/h. A rise above zero that falls back between two grid points is
        still caught: where the exact derivative of the spectral abscissa changes sign from
        + to - across an interval, its maximum inside is located before moving on.
    progress : callable, optional
        Called with the fraction of the range scanned (0..1).

    Returns
    -------
    CriticalSpeedResult
        ``speed_kmh is None`` when the model is stable throughout the range.

    Raises
    ------
    ValueError
        For a non-positive, non-finite or empty speed range or tolerance.
    """
    model = _as_model(model_or_consist)
    for name, val in (("vmin_kmh", vmin_kmh), ("vmax_kmh", vmax_kmh), ("tol_kmh", tol_kmh),
                      ("step_kmh", step_kmh)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if vmax_kmh <= vmin_kmh:
        raise ValueError(f"vmax_kmh ({vmax_kmh}) must exceed vmin_kmh ({vmin_kmh})")
    count = [0]

    def alpha(vk, deriv=False):
        count[0] += 1
        return spectral_abscissa(model, vk * KMH, derivative=deriv)

    grid = np.unique(np.append(np.arange(vmin_kmh, vmax_kmh, step_kmh), vmax_kmh))
    vals = []
    for k, vk in enumerate(grid):
        a, da = alpha(vk, True)
        vals.append((a, da * KMH))  # derivative per km/h
        if progress is not None:
            progress((k + 1) / len(grid))

    def unstable(a):
        return a > _RE_TOL

    # Find every sign change of alpha - tol, including hidden ones between grid points.
    events: list[tuple[float, float, bool]] = []  # (lo, hi, rising)
    for k in range(len(grid) - 1):
        (a0, d0), (a1, d1) = vals[k], vals[k + 1]
        lo, hi = grid[k], grid[k + 1]
        u0, u1 = unstable(a0), unstable(a1)
        if u0 != u1:
            events.append((lo, hi, u1))
        elif not u0 and d0 > 0 and d1 < 0:
            res = minimize_scalar(lambda v: -alpha(v), bounds=(lo, hi), method="bounded",
                                  options={"xatol": tol_kmh})
            if unstable(-res.fun):
                events.append((lo, res.x, True))
                events.append((res.x, hi, False))
        elif u0 and d0 < 0 and d1 > 0:
            res = minimize_scalar(lambda v: alpha(v), bounds=(lo, hi), method="bounded",
                                  options={"xatol": tol_kmh})
            if not unstable(res.fun):
                events.append((lo, res.x, False))
                events.append((res.x, hi, True))

    def root(lo, hi):
        return brentq(lambda v: alpha(v) - _RE_TOL, lo, hi, xtol=tol_kmh)

    crossings = [(root(lo, hi), rising) for lo, hi, rising in events]
    ranges = []
    start = vmin_kmh if unstable(vals[0][0]) else None
    for v, rising in crossings:
        if rising:
            start = v
        elif start is not None:
            ranges.append((float(start), float(v)))
            start = None
    if start is not None:
        ranges.append((float(start), None))

    if not ranges:
        return CriticalSpeedResult(None, None, None, None, None, vmin_kmh, vmax_kmh, (), False,
                                   count[0])
    v_crit = ranges[0][0]
    at_vmin = unstable(vals[0][0])
    result = modes(model, v_crit * KMH)
    crit = max(result.modes, key=lambda m: m.eigenvalue.real)
    return CriticalSpeedResult(float(v_crit), crit.frequency_hz, crit.damping_ratio,
                               crit.largest_element, crit, vmin_kmh, vmax_kmh, tuple(ranges),
                               at_vmin, count[0] + 1)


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


def sweep_critical_speed(models: Sequence, **kw) -> list[CriticalSpeedResult]:
    """Critical speed of each model in turn (serial; see :mod:`articss.studies` for parallel)."""
    return [critical_speed(m, **kw) for m in models]
