"""Eigen-analysis and critical (hunting) speed of lateral models.

The analyses see only the canonical first-order form of a model,
``A(V) = A0 + A1/V + A2 V`` (see :meth:`first_order`), never how it was assembled.

Critical speed (report §2.3): the lowest speed at which an eigenvalue's real part becomes
positive. articss scans the spectral abscissa ``alpha(V) = max Re(lambda)`` with an adaptive
step steered by exact eigenvalue derivatives, guards against a crossing that rises above zero
and falls back between two samples, and refines each crossing by Newton's method
(``method="dense"`` or ``"sparse"``; ``"scan"`` keeps the original fixed grid and bisection).
See ``docs/performance.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq, minimize_scalar

from .checks import check_speed as _check_speed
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
    "METHODS",
    "AUTO_DENSE_MAX_STATES",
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
        Natural (undamped) frequency ``|lambda| / 2 pi`` (Hz), as the vertical model's modes;
        at a critical speed (zero damping) it equals the oscillation frequency.
    damped_frequency_hz : float
        Damped frequency ``|Im(lambda)| / 2 pi`` (Hz); 0 for a real eigenvalue.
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
    damped_frequency_hz: float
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
            "damped_frequency_hz": self.damped_frequency_hz,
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
    return Mode(complex(lam), mag / (2 * np.pi), abs(lam.imag) / (2 * np.pi), float(zeta), shape,
                labels[k], tuple(labels))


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


def _warn_skin(model, what: str) -> None:
    """Warn when a dense, unscaled eigen-solve cannot be trusted: the hunting eigenvalues'
    condition number grows ~exp(0.015 x length) (skin effect, :mod:`articss.skin`); past
    ``_SKIN_WARN_LENGTH`` (~1330 m, ~70 cars; ~1e9) rounding moves them by ~1e-6 1/s and
    more."""
    if getattr(model, "consist", None) is None:
        return
    from .skin import dof_positions

    length = float(np.ptp(dof_positions(model)))
    if length > _SKIN_WARN_LENGTH:
        import warnings

        warnings.warn(
            f"{what}: the hunting eigenvalues of a {length:.0f} m consist are too "
            "ill-conditioned for an unscaled dense eigen-solve (skin effect, see "
            "docs/performance.md); critical_speed(method='sparse') scales them",
            RuntimeWarning, stacklevel=3)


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
    _warn_skin(model, "modes")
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
    method : str
        Method actually used: ``"dense"``, ``"sparse"`` or ``"scan"`` (see
        :func:`critical_speed`).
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
    method: str = ""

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
            "method": self.method,
        }


#: Methods of :func:`critical_speed`; see ``docs/performance.md``.
METHODS = ("auto", "dense", "sparse", "scan")

#: ``method="auto"`` uses the dense solver up to this many states, the sparse one above
#: (dense eigen-solves cost ~n^3: 12 ms at 196 states, ~0.6 s at 900, ~50 s at 3600).
AUTO_DENSE_MAX_STATES = 1000

# Eigenvalues within this distance (1/s) of the threshold are "watched": their exact speed
# derivatives steer the adaptive scan and the hidden-crossing guard. A mode further left is
# assumed not to reach the axis within one maximum step (it would need a slope above
# _WATCH / step, 0.025 1/s per km/h at 60 km/h; baseline hunting modes rise at 0.005-0.011).
_WATCH = 1.5
#: Default largest adaptive step (km/h) of the dense and sparse methods.
_STEP_MAX = 60.0
_MIN_WATCHED = 4
# Dense method: iterations of the one-branch Newton that places the first unstable sample
# just past a crossing (eigenvalue refinement per speed, and speeds); 2-4 of each suffice.
_TRACK_ITER = 8
# Sparse method, per shift: the similarity scaling is corrected until the rightmost
# eigenvalue's condition estimate is below _KAPPA_OK (rounding amplified at most 1e3 times),
# at most _SKIN_ITER solves per shift and speed.
_KAPPA_OK = 1e3
_SKIN_ITER = 4
# Train lengths (m) from which the skin effect matters. At the baseline's skin rate
# (0.015-0.02 1/m) the hunting condition number grows ~exp(0.015 x length): below ~470 m
# (~25 cars, ~1e3) the sparse search never scales; beyond ~1330 m (~70 cars, ~1e9) an
# unscaled dense solve is reported as untrustworthy.
_SKIN_LENGTH = 7.0 / 0.015
_SKIN_WARN_LENGTH = 20.0 / 0.015
_NCV = 60
_WATCH_PER_SHIFT = 2


@dataclass
class _Sample:
    """Spectrum summary at one speed: the rightmost eigenvalue and the watched set."""

    v: float                 # km/h
    alpha: float             # max Re(lambda) (dense: global; sparse: within the window), 1/s
    lam: np.ndarray          # watched eigenvalues (Im >= 0), complex, 1/s
    d: np.ndarray            # d Re(lambda)/dV of the watched eigenvalues, 1/s per km/h
    vec: np.ndarray | None = None  # position part of the rightmost eigenvector

    @property
    def re(self) -> np.ndarray:
        return self.lam.real

    @property
    def d_alpha(self) -> float:
        return float(self.d[int(np.argmax(self.re))])


def _watch_mask(re: np.ndarray, thr: float, watch: float = _WATCH) -> np.ndarray:
    """Which eigenvalues (sorted by decreasing real part) need exact derivatives.

    While stable: all within ``watch`` (1/s) of the threshold (at least ``_MIN_WATCHED``).
    While unstable: only the unstable ones, since only they can end the instability.
    """
    if re[0] > thr:
        return re > thr
    return (re > thr - watch) | (np.arange(len(re)) < _MIN_WATCHED)


def _offset(lam: complex) -> complex:
    """Factorisation point next to an eigenvalue: ``Q(lam)`` itself may be exactly singular
    (a decoupled coordinate); an offset of 1e-9 relative still gives inverse iteration a
    contraction of ~1e-9 per step towards the eigenvector."""
    return lam + 1e-9 * (1 + abs(lam)) * (1 + 1j)


def _null_pair(solve, solve_h, b):
    """Right and left null vectors ``q``, ``p`` of a nearly singular ``Q`` (unit length):
    two steps of inverse iteration each from the fixed start vector ``b``, with
    ``solve``/``solve_h`` applying ``Q^-1`` and ``Q^-H`` from one factorisation."""
    q = solve(b)
    q = solve(q / np.linalg.norm(q))
    p = solve_h(b)
    p = solve_h(p / np.linalg.norm(p))
    return q / np.linalg.norm(q), p / np.linalg.norm(p)


def _nearest_eigenvalue(mu: complex, null_pair: Callable, M, C, K, dC):
    """The eigenvalue of ``Q(l) = l^2 M + l C + K`` nearest ``mu`` and its speed derivative
    (per m/s): two-sided Newton (Rayleigh functional), ``null_pair(l)`` giving the null
    vectors of ``Q`` at the offset point ``l`` (one LU per step). None if it fails."""
    for _ in range(_TRACK_ITER):
        ls = _offset(mu)
        q, p = null_pair(ls)
        pc, Mq, Cq = p.conj(), M @ q, C @ q
        new = ls - (pc @ (ls * ls * Mq + ls * Cq + K @ q)) / (pc @ (2 * ls * Mq + Cq))
        if not np.isfinite(new):
            return None
        if abs(new - mu) <= 1e-11 * (1 + abs(mu)):
            return complex(new), complex(-(pc @ (new * (dC @ q))) / (pc @ (2 * new * Mq + Cq)))
        mu = new
    return None


def _quadratic_derivative(lam, solve, solve_h, M, C, dC, b):
    """Speed derivative of an eigenvalue of ``(lam^2 M + lam C + K) q = 0``.

    ``solve``/``solve_h`` apply ``Q(lam)^-1`` and ``Q(lam)^-H`` from one factorisation; with
    ``lam`` accurate to rounding, one inverse-iteration step from a random vector yields the
    right and left null vectors ``q``, ``p`` (the cheap alternative to a full eigenvector solve).
    ``b`` is a fixed random start vector, so that a sample does not depend on the order in
    which speeds are evaluated. ``d lam/dV = -p^H (lam dC/dV) q / p^H (2 lam M + C) q``; also
    returns ``q`` and the condition estimate ``||Q'(lam) q|| / |p^H Q'(lam) q|`` (unit ``p``,
    ``q``).
    """
    q, p = _null_pair(solve, solve_h, b)
    den = p.conj() @ (2 * lam * (M @ q) + C @ q)
    return -(p.conj() @ (lam * (dC @ q))) / den, q, _kappa(lam, q, p, M, C)


def _kappa(lam, q, p, M, C) -> float:
    """Condition estimate ``||Q'(lam) q|| / |p^H Q'(lam) q|`` of an eigenvalue from its unit
    null vectors: 1 for a normal problem, 1-10 measured for well-conditioned modes of the
    lateral models, 1e4-1e16 for skin modes in an unsuitable scaling (:mod:`articss.skin`)."""
    dq = 2 * lam * (M @ q) + C @ q
    return float(np.linalg.norm(dq) / max(abs(p.conj() @ dq), 1e-300))


class _DenseSpectrum:
    """Dense back end: all eigenvalues by ``eigvals`` (no eigenvectors), derivatives of the
    watched ones from a complex LU of the ``n x n`` quadratic matrix (not a ``2n x 2n`` eig).

    A consist is a chain, so in a bandwidth-reducing (reverse Cuthill-McKee) order of the
    coordinates ``Q(lam) = lam^2 M + lam C + K`` is banded (10 cars: bandwidth 14 of 98); its
    LU is then banded (``zgbtrf``, a third of the dense ``zgetrf``), else dense. The order
    changes rounding only. All watched matrices ``Q(lam)`` of a speed are formed by one
    matrix product, and inverse iteration starts from one fixed random vector, so a sample
    is a pure function of its speed (not of the order in which speeds are evaluated).
    """

    name = "dense"
    watch = _WATCH  # 1/s; critical_speed sets it from the step

    def __init__(self, model):
        import scipy.sparse as sp
        from scipy.linalg.lapack import get_lapack_funcs
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        self.fo = _fo(model)
        mats = [np.asarray(getattr(model, a), dtype=float) for a in ("M", "C0", "C1", "C2", "K")]
        n = self.n = mats[0].shape[0]
        pattern = np.zeros((n, n), bool)
        for x in mats:
            pattern |= x != 0
        perm = reverse_cuthill_mckee(sp.csr_matrix(pattern | pattern.T), symmetric_mode=True)
        i, j = np.nonzero(pattern[np.ix_(perm, perm)])
        kl = int(max(0, (i - j).max(initial=0)))
        ku = int(max(0, (j - i).max(initial=0)))
        # Banded LU flops ~ n kl (kl + ku), dense ~ n^3 / 3 (f2py call overheads are alike).
        self.banded = 6 * kl * (kl + ku + 1) < n * n
        if not self.banded:
            perm, kl, ku = np.arange(n), n - 1, n - 1
        self.perm, self.kl, self.ku = perm, kl, ku
        mp = [x[np.ix_(perm, perm)] for x in mats]
        self.Mp, self.C0p, self.C1p, self.C2p, self.Kp = mp
        fo = self.fo
        dep = (fo.A1 != 0) | (fo.A2 != 0)
        self._ix = np.ix_(np.flatnonzero(dep.any(axis=1)), np.flatnonzero(dep.any(axis=0)))
        self._A0 = np.array(fo.A0, dtype=float)
        self._A0s, self._A1s, self._A2s = fo.A0[self._ix], fo.A1[self._ix], fo.A2[self._ix]
        # Storage of Q transposed, so that one row of the stacked product, reshaped, is the
        # Fortran-ordered LAPACK input without a copy: band storage ab[kl + ku + i - j, j] =
        # Q[i, j] for gbtrf (the first kl rows are its fill-in workspace), else Q itself.
        if self.banded:
            ld = 2 * kl + ku + 1
            off = np.subtract.outer(np.arange(n), np.arange(n))  # i - j
            ii, jj = np.nonzero((off <= kl) & (-off <= ku))

            def store(x):
                out = np.zeros((n, ld))
                out[jj, kl + ku + ii - jj] = x[ii, jj]
                return out.ravel()
        else:
            def store(x):
                return np.ascontiguousarray(x.T).ravel()
        self._M, self._C0, self._C1, self._C2, self._K = (store(x) for x in mp)
        self._stack = np.zeros((3, self._M.size), complex)  # rows: M, C(V), K
        self._stack[0], self._stack[2] = self._M, self._K
        rng = np.random.default_rng(0)  # fixed: results are reproducible
        self._b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        if self.banded:
            self._factor, self._solve = get_lapack_funcs(("gbtrf", "gbtrs"), dtype=complex)
        else:
            self._factor, self._solve = get_lapack_funcs(("getrf", "getrs"), dtype=complex)

    def _null_vectors(self, ab: np.ndarray, vk: float) -> tuple[np.ndarray, np.ndarray]:
        """Right and left null vectors of the (offset) ``Q`` in ``ab``, overwritten: two steps
        of inverse iteration each (see :func:`_quadratic_derivative`)."""
        kl, ku, b = self.kl, self.ku, self._b
        # LAPACK directly: the scipy wrappers' checks cost more than a 100 x 100 LU.
        if self.banded:
            lu, piv, info = self._factor(ab, kl, ku, overwrite_ab=True)

            def solve(x, trans):
                return self._solve(lu, kl, ku, x, piv, trans=trans)[0]
        else:
            lu, piv, info = self._factor(ab, overwrite_a=True)

            def solve(x, trans):
                return self._solve(lu, piv, x, trans=trans)[0]
        if info < 0:  # pragma: no cover
            raise RuntimeError(f"LU of the quadratic matrix failed (info={info}) at {vk:.3f} km/h")
        return _null_pair(lambda x: solve(x, 0), lambda x: solve(x, 2), b)

    def _state_matrix(self, V: float) -> np.ndarray:
        """``A(V)``, updating only the block that depends on speed (the wheelset velocity
        columns of the velocity rows), with the arithmetic of :meth:`FirstOrder.A`."""
        a = self._A0.copy()
        a[self._ix] = self._A0s + self._A1s / V + self._A2s * V
        return a

    def _q_stack(self, ls: np.ndarray, V: float) -> np.ndarray:
        """Stored ``Q(l) = l^2 M + l C(V) + K`` (band or dense, transposed) for each ``l``."""
        self._stack[1] = self._C0 + self._C1 / V + self._C2 * V
        return np.stack([ls * ls, ls, np.ones(len(ls))], axis=1) @ self._stack

    def _derivatives(self, lam: np.ndarray, qv: np.ndarray, pv: np.ndarray, V: float):
        """``d lam/dV = -p^H (lam dC/dV) q / p^H (2 lam M + C) q`` (per m/s), row-wise."""
        C = self.C0p + self.C1p / V + self.C2p * V
        dC = -self.C1p / V**2 + self.C2p
        pc = pv.conj()
        num = lam * np.einsum("ij,ij->i", pc @ dC, qv)
        den = 2 * lam * np.einsum("ij,ij->i", pc @ self.Mp, qv) + np.einsum(
            "ij,ij->i", pc @ C, qv)
        return -num / den

    def __call__(self, vk: float, thr: float) -> _Sample:
        V = vk * KMH
        lam = sla.eigvals(self._state_matrix(V), overwrite_a=True, check_finite=False)
        lam = lam[lam.imag >= -1e-9 * (1 + np.abs(lam))]  # one of each conjugate pair
        alpha = float(lam.real.max())
        watched = lam[np.argsort(-lam.real)]
        watched = watched[_watch_mask(watched.real, thr, self.watch)]
        k, n = len(watched), self.n
        qs = self._q_stack(_offset(watched), V)  # one product forms every Q
        qv, pv = np.empty((k, n), complex), np.empty((k, n), complex)
        for i in range(k):
            qv[i], pv[i] = self._null_vectors(qs[i].reshape(n, -1).T, vk)
        d = self._derivatives(watched, qv, pv, V).real * KMH if k else np.empty(0)
        vec = None
        if k:
            vec = np.empty(n, complex)
            vec[self.perm] = qv[0]
        return _Sample(vk, alpha, watched, d, vec)

    def _eigenvalue_near(self, mu: complex, vk: float) -> tuple[complex, complex] | None:
        """The eigenvalue nearest ``mu`` at ``vk`` km/h and its speed derivative (per km/h),
        by :func:`_nearest_eigenvalue` with banded LUs."""
        V, n = vk * KMH, self.n
        C = self.C0p + self.C1p / V + self.C2p * V
        found = _nearest_eigenvalue(
            mu, lambda ls: self._null_vectors(self._q_stack(np.array([ls]), V)[0]
                                              .reshape(n, -1).T, vk),
            self.Mp, C, self.Kp, -self.C1p / V**2 + self.C2p)
        return None if found is None else (found[0], found[1] * KMH)

    def crossing(self, s: _Sample, thr: float, v_hi: float, tol: float) -> float | None:
        """See :func:`_place_crossing`."""
        return _place_crossing(s, thr, v_hi, tol, lambda mu, v, i: self._eigenvalue_near(mu, v))

    def final_mode(self, model, vk: float, sample: _Sample) -> Mode:
        # The Newton iterate lies within tol/10 of the root: its rightmost eigenpair (from the
        # quadratic inverse iteration) is the critical mode, no extra full eigen-solve needed.
        return _make_mode(complex(sample.lam[0]), sample.vec, self.fo.labels)


class _SparseSpectrum:
    """Sparse back end: shift-invert Arnoldi on the quadratic pencil, never forming M^-1 K.

    The operator ``(F - sigma E)^-1 E`` of the first-order pencil ``E s - F``,
    ``E = [[I, 0], [0, M]]``, ``F = [[0, I], [-K, -C]]``, is applied through one sparse LU of
    the ``n x n`` block-tridiagonal matrix ``Q(sigma) = sigma^2 M + sigma C + K`` (cost ~n per
    solve). Shifts sit just right of the imaginary axis, spaced over the frequency window; the
    eigenvalues found there are the "watched" set.

    Each shift works in its own similarity scaling ``D^-1 Q D``, ``D = diag(exp(beta x))``
    (:mod:`articss.skin`): the scaling rate ``beta`` of a shift starts from its neighbour's;
    while the condition estimate of the rightmost eigenvalue found there exceeds
    ``_KAPPA_OK``, it is corrected by half the difference of the skin rates of that
    eigenvalue's right and left null vectors and the shift is solved again. Consists shorter
    than ~25 cars are never scaled; without the scaling the hunting eigenvalues of a 100-car
    consist are wrong by more than their distance to the axis.
    """

    name = "sparse"
    watch = _WATCH

    def __init__(self, model, window_hz=None, k: int = 12):
        from .skin import dof_positions

        self.mats = _sparse_matrices(model)
        # A model without a consist (a user's own matrices) has no positions: never scaled.
        self.x = (dof_positions(model) if getattr(model, "consist", None) is not None
                  else np.zeros(len(model.dof_labels)))
        self.length = float(np.ptp(self.x))
        self.n = self.mats["M"].shape[0]
        self.k = min(k, 2 * self.n - 2)
        self.window_hz = window_hz
        self.labels = tuple(model.dof_labels)
        self.truck_kin = None if window_hz is not None else _truck_kinematic_factor(model)
        self.beta: dict[float, float] = {}  # scaling rate (1/m) per shift frequency (rad/s)
        self._wbeta: dict[float, np.ndarray] = {}  # scaling of each watched eigenvalue, by speed
        # One fixed start vector for every inverse iteration: a sample is then a function of
        # its speed and of the scaling rates (which do depend on the speeds visited before).
        rng = np.random.default_rng(0)
        self._b = rng.standard_normal(self.n) + 1j * rng.standard_normal(self.n)
        self._scaled_cache: dict[float, tuple] = {}
        self._at_cache: dict[tuple, tuple] = {}

    def window(self, V: float) -> tuple[float, float]:
        """Frequency window (rad/s) searched at speed ``V`` (m/s)."""
        if self.window_hz is not None:
            lo, hi = self.window_hz
            return 2 * np.pi * lo, 2 * np.pi * hi
        # Hunting and the car-body modes it couples to lie below the rigid-truck kinematic
        # frequency (baseline: 9.8 rad/s at 320 km/h against 13.3); 1.25x leaves margin.
        return 0.0, 1.25 * self.truck_kin * V

    def _scaled(self, beta: float) -> tuple:
        """Complex CSC ``M, K, C0, C1, C2`` in the scaling ``beta`` (cached)."""
        if beta not in self._scaled_cache:
            import scipy.sparse as sp

            from .skin import scale_matrices

            m = scale_matrices(self.mats, self.x, beta)
            self._scaled_cache[beta] = tuple(sp.csc_matrix(m[t], dtype=complex)
                                             for t in ("M", "K0", "C0", "C1", "C2"))
        return self._scaled_cache[beta]

    def _shift_solve(self, sigma: complex, M, C, K):
        import scipy.sparse.linalg as spla

        lu = spla.splu((sigma * sigma * M + sigma * C + K).tocsc(), permc_spec="COLAMD")
        Cs = (C + sigma * M).tocsr()
        Mr = M.tocsr()
        n = self.n

        def mv(z):
            x, y = z[:n], z[n:]
            a = lu.solve(-(Mr @ y) - Cs @ x)
            return np.concatenate([a, x + sigma * a])

        return spla.LinearOperator((2 * n, 2 * n), matvec=mv, dtype=complex)

    def _initial_beta(self, w: float) -> float:
        if w in self.beta:
            return self.beta[w]
        if not self.beta:
            return 0.0
        return self.beta[min(self.beta, key=lambda u: abs(u - w))]

    def _skin_correction(self, lam: complex, M, C, K) -> tuple[float, float]:
        """Condition estimate of ``lam`` in the current scaling and the scaling-rate
        correction (1/m) that would balance it.

        From the unit right and left null vectors ``q``, ``p`` of ``Q(lam)`` (one sparse LU):
        the estimate is ``||Q'(lam) q|| / |p^H Q'(lam) q|`` (1 for a normal problem; 1-10
        measured for every well-conditioned mode, 1e4-1e16 for skin modes in a wrong
        scaling), the correction half the difference of the two vectors' skin rates (a skin
        mode has its right vector at one end, its left one at the other)."""
        from .skin import skin_rate

        q, p = _null_pair(*self._solvers(_offset(lam), M, C, K), self._b)
        return _kappa(lam, q, p, M, C), 0.5 * (skin_rate(q, self.x) - skin_rate(p, self.x))

    def _arnoldi(self, sigma: complex, M, C, K, vk: float) -> np.ndarray:
        """The ``k`` eigenvalues nearest ``sigma`` (shift-invert ARPACK)."""
        import scipy.sparse.linalg as spla

        op = self._shift_solve(sigma, M, C, K)
        # ncv 60 instead of ARPACK's 2k + 1: the n nearly equal truck modes of a long consist
        # at low speed otherwise take ~30x longer (200 cars: 35 s -> 1.3 s).
        ncv = min(max(_NCV, 2 * self.k + 1), 2 * self.n)
        try:
            nu = spla.eigs(op, k=self.k, ncv=ncv, which="LM", tol=1e-9,
                           v0=np.ones(2 * self.n, complex), return_eigenvectors=False)
        except spla.ArpackNoConvergence as exc:
            raise RuntimeError(
                f"sparse critical-speed search: ARPACK did not converge at {vk:.1f} km/h, "
                f"shift {sigma:.2f}; use method='dense'") from exc
        return sigma + 1.0 / nu

    def _eigs_at(self, w: float, V: float, vk: float) -> tuple[np.ndarray, float]:
        """Eigenvalues nearest the shift ``0.5 + i w`` and the scaling rate they were found in."""
        sigma = 0.5 + 1j * w
        beta = self._initial_beta(w)
        scaled = self.length > _SKIN_LENGTH  # else: too short to matter
        for _ in range(_SKIN_ITER):
            M, K, C, _ = self._at(beta, V)
            lam = self._arnoldi(sigma, M, C, K, vk)
            if not scaled:
                break
            kappa, step = self._skin_correction(complex(lam[np.argmax(lam.real)]), M, C, K)
            if kappa <= _KAPPA_OK or abs(step) * self.length <= 1.0:
                break
            beta = float(beta + step)
        self.beta[w] = beta
        return lam, beta

    def __call__(self, vk: float, thr: float) -> _Sample:

        V = vk * KMH
        lo, hi = self.window(V)
        # Shifts 0.5/s right of the axis, spaced so neighbouring search disks overlap.
        spacing = 1.5
        omegas = np.arange(lo + spacing / 2, hi + spacing / 2, spacing)
        lams, betas, shifts = [], [], []
        for j, w in enumerate(omegas):
            lam, beta = self._eigs_at(float(w), V, vk)
            lams.append(lam)
            betas.append(np.full(len(lam), beta))
            shifts.append(np.full(len(lam), j))
        lam, beta, shift = np.concatenate(lams), np.concatenate(betas), np.concatenate(shifts)
        keep = np.flatnonzero(lam.imag >= -1e-9 * (1 + np.abs(lam)))
        lam, idx = _dedupe(lam[keep], keep)  # neighbouring shifts find the same ones
        if len(lam) == 0:
            raise RuntimeError(f"sparse search found no eigenvalue at {vk:.1f} km/h")
        order = np.argsort(-lam.real)
        lam, beta, shift = lam[order], beta[idx[order]], shift[idx[order]]
        # Derivatives cost one sparse LU each: watch the few nearest the threshold overall and
        # the top _WATCH_PER_SHIFT of every shift, so that each band (car-body modes, the
        # hunting band, ...) is watched even when another band holds the rightmost dozen.
        mask = _watch_mask(lam.real, thr, self.watch)
        sel = mask & (np.cumsum(mask) <= 3 * _MIN_WATCHED)
        if lam[0].real <= thr:
            for j in np.unique(shift):
                sel[np.flatnonzero(mask & (shift == j))[:_WATCH_PER_SHIFT]] = True
        watched, wbeta = lam[sel], beta[sel]
        d = np.empty(len(watched))
        vec = None
        for i, (lm, b) in enumerate(zip(watched, wbeta, strict=True)):
            M, K, C, dC = self._at(float(b), V)
            dl, q, kappa = _quadratic_derivative(lm, *self._solvers(_offset(lm), M, C, K), M, C,
                                                 dC, self._b)
            d[i] = dl.real * KMH
            # Rounding moves an eigenvalue by about eps * condition * |lam|: say so when that
            # could put it on the other side of the axis (a mode of another skin rate than
            # its shift's rightmost one, e.g. a hunting mode found at a car-body shift).
            if lm.real + np.finfo(float).eps * kappa * abs(lm) > thr and lm.real <= thr:
                import warnings

                warnings.warn(
                    f"sparse search at {vk:.2f} km/h: eigenvalue {lm:.4g} is ill-conditioned in "
                    f"its shift's scaling (estimate {kappa:.1e}); whether it is stable is "
                    "uncertain", RuntimeWarning, stacklevel=2)
            if i == 0:
                from .skin import unscale_vector

                vec = unscale_vector(q, self.x, float(b))
        self._wbeta[vk] = wbeta
        return _Sample(vk, float(lam.real.max()), watched, d, vec)

    def _eigenvalue_near(self, mu: complex, vk: float, beta: float):
        """The eigenvalue nearest ``mu`` at ``vk`` km/h and its speed derivative (per km/h),
        in the scaling ``beta``, by :func:`_nearest_eigenvalue` with sparse LUs."""
        M, K, C, dC = self._at(beta, vk * KMH)
        found = _nearest_eigenvalue(mu, lambda ls: _null_pair(*self._solvers(ls, M, C, K),
                                                               self._b), M, C, K, dC)
        return None if found is None else (found[0], found[1] * KMH)

    def _at(self, beta: float, V: float) -> tuple:
        """``M, K, C(V), dC/dV`` in the scaling ``beta`` (cached: many shifts and watched
        eigenvalues of one speed share a scaling)."""
        key = (beta, V)
        if key not in self._at_cache:
            if len(self._at_cache) > 64:
                self._at_cache.clear()
            M, K, C0, C1, C2 = self._scaled(beta)
            self._at_cache[key] = (M, K, C0 + C1 / V + C2 * V, -C1 / V**2 + C2)
        return self._at_cache[key]

    def _solvers(self, ls: complex, M, C, K):
        """``Q(ls)^-1`` and ``Q(ls)^-H`` from one sparse LU."""
        import scipy.sparse.linalg as spla

        lu = spla.splu((ls * ls * M + ls * C + K).tocsc(), permc_spec="COLAMD")
        return lu.solve, lambda x: lu.solve(x, trans="H")

    def crossing(self, s: _Sample, thr: float, v_hi: float, tol: float) -> float | None:
        """See :func:`_place_crossing` (each eigenvalue followed in the scaling it was
        found in)."""
        wbeta = self._wbeta[s.v]
        return _place_crossing(s, thr, v_hi, tol,
                               lambda mu, v, i: self._eigenvalue_near(mu, v, float(wbeta[i])))

    def final_mode(self, model, vk: float, sample: _Sample) -> Mode:
        return _make_mode(complex(sample.lam[0]), sample.vec, self.labels)


def _place_crossing(s: _Sample, thr: float, v_hi: float, tol: float,
                    near: Callable) -> float | None:
    """A speed just past the threshold crossing of the watched eigenvalue of ``s`` whose
    tangent reaches the threshold first, if that lies in ``(s.v, v_hi]``, else None.

    Only a placement for the next scan sample (a full solve decides there): the branch
    is followed alone, by Newton in speed on its real part with eigenvalues from
    ``near(mu, v, i)`` (the eigenvalue nearest ``mu`` at ``v`` km/h and its derivative per
    km/h, or None, for watched eigenvalue ``i`` of ``s``: a few ``n x n`` LUs instead of the
    full solves of the refinement), so the sample lands within ``tol / 20`` past the crossing.
    """
    rising = s.d > 0
    if s.alpha > thr or not rising.any():
        return None
    t = np.where(rising, (thr - s.re) / np.where(rising, s.d, 1.0), np.inf)
    i = int(np.argmin(t))
    if t[i] > 2 * (v_hi - s.v):
        return None  # the tangent misses the step by far: no crossing expected in it
    v, mu = s.v, complex(s.lam[i])
    for _ in range(_TRACK_ITER):
        found = near(mu, v, i)
        if found is None or found[1].real <= 0:
            return None
        mu, dmu = found
        h = (thr - mu.real) / dmu.real
        if v + h <= s.v or v + h > 2 * v_hi - s.v:
            return None
        if abs(h) < tol / 100:
            x = v + h + tol / 20
            return x if s.v < x <= v_hi else None
        v, mu = v + h, mu + dmu * h  # tangent predictor for the next speed
    return None


def _dedupe(lam: np.ndarray, tag: np.ndarray, rtol: float = 1e-7):
    """Eigenvalues with near-duplicates (found from two shifts) removed, with their tags."""
    order = np.argsort(lam.imag)
    lam, tag = lam[order], tag[order]
    keep: list[int] = []
    for i, x in enumerate(lam):
        if not any(abs(x - lam[j]) <= rtol * (1 + abs(x)) for j in keep[-8:]):
            keep.append(i)
    return lam[keep], tag[keep]


def _sparse_matrices(model) -> dict:
    """CSR matrices ``M, K0, C0, C1, C2`` of a model, without densifying anything."""
    if hasattr(model, "sparse_matrices"):
        return model.sparse_matrices()
    import scipy.sparse as sp

    return {t: sp.csr_matrix(getattr(model, a)) for t, a in
            (("M", "M"), ("K0", "K"), ("C0", "C0"), ("C1", "C1"), ("C2", "C2"))}


def _truck_kinematic_factor(model) -> float:
    """Largest rigid-truck kinematic frequency per unit speed over the trucks (rad/m)."""
    best = 0.0
    for t in model.consist.trucks:
        v = t.values
        f = kinematic_frequency_truck(1.0, v["conicity"], v["a"], v["r0"], v["d_f"], v["d_r"],
                                      v["f11"], v["f33"])
        best = max(best, 2 * np.pi * float(f))
    return best


def _resolve_method(method: str, model) -> str:
    """The one place where ``method=`` is resolved (no silent fallbacks elsewhere)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if method != "auto":
        return method
    return "dense" if 2 * model.n_dof <= AUTO_DENSE_MAX_STATES else "sparse"


def _next_step(s: _Sample, thr: float, step_max: float, tol: float) -> float:
    """Adaptive scan step (km/h): the tangent of every watched eigenvalue stays on its side of
    the threshold over the step, so a crossing is bracketed rather than stepped over."""
    h = step_max
    if s.alpha > thr:
        # While unstable, only the unstable (watched) modes can end the instability, and the
        # dip guard covers them: modes joining from the left cannot, so step further.
        h = 4 * step_max
    if s.alpha <= thr:
        rising = s.d > 0
        if rising.any():
            h = min(h, float(np.min((thr - s.re[rising]) / s.d[rising])) + tol)
    else:
        unst = s.re > thr
        if np.all(s.d[unst] < 0):
            h = min(h, float(np.max((s.re[unst] - thr) / -s.d[unst])) + tol)
    return max(h, 2 * tol)


def _suspicious(a: _Sample, b: _Sample, thr: float, tol: float) -> bool:
    """True if a crossing pair may hide between samples of equal stability.

    Exact when each eigenvalue branch is concave (a hump) or convex (a dip) over the interval:
    a concave branch lies below its tangents, so one that rises above the threshold inside
    has its tangent at ``a`` rising above it *and* its tangent at ``b`` (followed backwards)
    above it too; both are necessary, so the interval is subdivided only when both ends show
    such a tangent (a convex branch cannot rise above it between two ends below it). Between
    two unstable ends, a convex dip of every unstable branch below the threshold shows in the
    tangents of all unstable branches at ``a`` or at ``b`` (either end suffices, as before).
    """
    h = b.v - a.v - tol
    if h <= tol:
        return False
    if a.alpha <= thr and b.alpha <= thr:
        up = (a.d > 0) & (a.re + a.d * h > thr)
        down = (b.d < 0) & (b.re - b.d * h > thr)
        return bool(up.any() and down.any())
    if a.alpha > thr and b.alpha > thr:
        ua, ub = a.re > thr, b.re > thr
        # Kept as "either end" (a dip can involve different branches at the two ends).
        return bool(np.all(a.re[ua] + a.d[ua] * h < thr) or np.all(b.re[ub] - b.d[ub] * h < thr))
    return False


def _newton_root(lo: _Sample, hi: _Sample, f: Callable[[float], _Sample], thr: float,
                 tol: float) -> tuple[float, _Sample]:
    """Root of ``alpha(V) = thr`` in a bracket: Newton on the rightmost eigenvalue with its
    exact derivative, from the other end of the bracket when a step from the latest iterate
    leaves it, and bisection when both do."""

    def newton(s: _Sample) -> float:
        d = s.d_alpha
        return s.v - (s.alpha - thr) / d if d != 0 else np.nan

    best = lo if abs(lo.alpha - thr) < abs(hi.alpha - thr) else hi
    for _ in range(60):
        x = newton(best)
        if np.isfinite(x) and abs(x - best.v) < tol / 10 and lo.v <= x <= hi.v:
            return float(x), best
        if hi.v - lo.v <= tol:
            break
        if np.isfinite(x) and lo.v <= x <= hi.v:
            # A Newton point next to an end of the bracket moves just inside it (bisecting
            # instead would halve the distance to that end over and over).
            x = min(max(x, lo.v + tol / 4), hi.v - tol / 4)
        else:
            # The rightmost eigenvalue at a stable end is often not the crossing one (a flat
            # mode at ~-0.09 1/s on most of the goal-4 map): the tangent of the crossing one
            # at the unstable end is a far better guess than the midpoint (up to 3 solves
            # fewer). Strictly inside only, so that a repeated guess falls back to bisection.
            other = hi if best is lo else lo
            x = newton(other)
            if not (np.isfinite(x) and lo.v + tol / 4 < x < hi.v - tol / 4):
                x = 0.5 * (lo.v + hi.v)
        s = f(x)
        if (s.alpha > thr) == (hi.alpha > thr):
            hi = s
        else:
            lo = s
        best = s
    # The bracket is narrower than tol: interpolate linearly inside it.
    fa, fb = lo.alpha - thr, hi.alpha - thr
    x = lo.v - fa * (hi.v - lo.v) / (fb - fa) if fb != fa else 0.5 * (lo.v + hi.v)
    return float(x), (lo if abs(fa) < abs(fb) else hi)


def _unstable_ranges(crossings, vmin_kmh: float, unstable_at_vmin: bool) -> list[tuple]:
    """Unstable speed intervals from sorted ``(speed_kmh, rising)`` crossings.

    An interval still open at the end has ``None`` as its upper bound (unstable up to vmax).
    """
    ranges = []
    start = vmin_kmh if unstable_at_vmin else None
    for v, rising in crossings:
        if rising:
            start = v
        elif start is not None:
            ranges.append((float(start), float(v)))
            start = None
    if start is not None:
        ranges.append((float(start), None))
    return ranges


def critical_speed(
    model_or_consist,
    vmin_kmh: float = 20.0,
    vmax_kmh: float = 600.0,
    tol_kmh: float = 0.01,
    step_kmh: float | None = None,
    progress: Callable[[float], None] | None = None,
    method: str = "auto",
    window_hz: tuple[float, float] | None = None,
    first_crossing_only: bool = False,
    limit_blas: bool = True,
) -> CriticalSpeedResult:
    """Lowest speed at which the lateral model becomes unstable (hunting).

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
    vmin_kmh, vmax_kmh : float
        Search range, km/h (0 < vmin < vmax).
    tol_kmh : float
        Accuracy of every reported crossing speed, km/h (default 0.01).
    step_kmh : float, optional
        ``"scan"``: the fixed grid step (default 10 km/h). ``"dense"``/``"sparse"``: the largest
        step of the adaptive scan (default 60 km/h); steps shrink so that no watched
        eigenvalue's tangent crosses the axis within a step. Above 60 km/h the watch window
        (1.5 1/s) grows in proportion, so the slope bound of the watch assumption stays
        0.025 1/s per km/h; what longer steps weaken is the hidden-crossing guard, which
        assumes each branch concave or convex over a step (``docs/performance.md``).
    progress : callable, optional
        Called with the fraction of the range scanned (0..1).
    method : {"auto", "dense", "sparse", "scan"}
        ``"dense"``: adaptive scan with a dense eigenvalue solve (eigenvalues only) per speed,
        exact eigenvalue derivatives from an ``n x n`` LU of the quadratic matrix, a
        tangent guard for hidden crossings and Newton refinement; the spectral abscissa is
        global. ``"sparse"``: the same scan, with shift-invert Arnoldi on the sparse quadratic
        pencil in the frequency window ``window_hz`` (cost ~linear in the number of cars;
        modes outside the window are not seen). ``"scan"``: the original fixed-grid scan with
        full left/right eigenvector solves and bisection (reference). ``"auto"`` (default):
        ``"dense"`` up to :data:`AUTO_DENSE_MAX_STATES` states, else ``"sparse"``; the method
        used is recorded in the result.
    window_hz : (float, float), optional
        ``"sparse"`` only: frequency window (Hz) searched. Default: 0 to 1.25 times the largest
        rigid-truck kinematic frequency at each speed.
    first_crossing_only : bool
        ``"dense"``/``"sparse"`` only: stop the scan at the first unstable sample. The critical
        speed, frequency and mode are identical to a full search (the same samples up to the
        first crossing, the same refinement); ``unstable_ranges_kmh`` then holds the first
        interval only, with upper end ``None`` (not searched). Used by parameter maps.
    limit_blas : bool
        ``"dense"``/``"sparse"``: limit BLAS to one thread during the search (default; on the
        2-core benchmark machine ~200-state solves run faster single-threaded). False leaves
        the caller's setting, for callers that limit it once around many searches (entering
        the limit costs ~1.3 ms, as much as a dozen derivative LUs; :mod:`articss.studies`).

    Returns
    -------
    CriticalSpeedResult
        ``speed_kmh is None`` when the model is stable throughout the range.

    Raises
    ------
    ValueError
        For a non-positive, non-finite or empty speed range or tolerance, an unknown method,
        or ``window_hz`` with a method other than ``"sparse"``.
    RuntimeError
        If the sparse eigen-solver does not converge (use ``method="dense"``).
    """
    model = _as_model(model_or_consist)
    for name, val in (("vmin_kmh", vmin_kmh), ("vmax_kmh", vmax_kmh), ("tol_kmh", tol_kmh),
                      ("step_kmh", 1.0 if step_kmh is None else step_kmh)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if vmax_kmh <= vmin_kmh:
        raise ValueError(f"vmax_kmh ({vmax_kmh}) must exceed vmin_kmh ({vmin_kmh})")
    resolved = _resolve_method(method, model)
    if resolved != "sparse":
        _warn_skin(model, f"method={resolved!r}")
    if window_hz is not None and resolved != "sparse":
        raise ValueError(f"window_hz applies to method='sparse' only (resolved {resolved!r})")
    if first_crossing_only and resolved == "scan":
        raise ValueError("first_crossing_only applies to method='dense' or 'sparse' only")
    if resolved == "scan":
        return _critical_speed_scan(model, vmin_kmh, vmax_kmh, tol_kmh,
                                    10.0 if step_kmh is None else step_kmh, progress)
    step_max = _STEP_MAX if step_kmh is None else float(step_kmh)
    engine = _DenseSpectrum(model) if resolved == "dense" else _SparseSpectrum(model, window_hz)
    # A longer step keeps the watch assumption's slope bound (_WATCH per _STEP_MAX): the
    # watch window grows with it; a shorter one keeps the window (a stricter bound).
    engine.watch = _WATCH * max(1.0, step_max / _STEP_MAX)
    # One BLAS-limit context per search (entering it costs ~1.3 ms, a seventh of a solve).
    import contextlib

    with _blas_limits() if limit_blas else contextlib.nullcontext():
        return _adaptive_search(model, engine, vmin_kmh, vmax_kmh, tol_kmh, step_max, progress,
                                first_crossing_only)


def _adaptive_search(model, engine, vmin_kmh, vmax_kmh, tol_kmh, step_max, progress,
                     first_only) -> CriticalSpeedResult:
    """Steps 1-3 of the dense/sparse search (see ``docs/performance.md``)."""
    thr = _RE_TOL
    count = [0]
    cache: dict[float, _Sample] = {}

    def f(vk: float) -> _Sample:
        vk = float(vk)
        if vk not in cache:
            count[0] += 1
            cache[vk] = engine(vk, thr)
        return cache[vk]

    # 1. adaptive scan
    samples = [f(vmin_kmh)]
    while samples[-1].v < vmax_kmh:
        s = samples[-1]
        if first_only and s.alpha > thr:
            break
        vn = min(vmax_kmh, s.v + _next_step(s, thr, step_max, tol_kmh))
        if s.alpha <= thr and hasattr(engine, "crossing"):
            # A step shortened to land just past the predicted crossing: shorter than the
            # rule's step, so no weaker a guard, and the full solve there decides; Newton
            # then stops at once instead of taking 1-3 full solves.
            vn = engine.crossing(s, thr, vn, tol_kmh) or vn
        if vmax_kmh - vn < tol_kmh:
            vn = vmax_kmh
        samples.append(f(vn))
        if progress is not None:
            progress((vn - vmin_kmh) / (vmax_kmh - vmin_kmh))
    if first_only and progress is not None and samples[-1].v < vmax_kmh:
        progress(1.0)
    # 2. guard: subdivide intervals that may hide a crossing pair
    out = [samples[0]]
    stack = list(reversed(list(zip(samples[:-1], samples[1:], strict=True))))
    while stack:
        a, b = stack.pop()
        if _suspicious(a, b, thr, tol_kmh):
            m = f(0.5 * (a.v + b.v))
            stack.append((m, b))
            stack.append((a, m))
        else:
            out.append(b)
    # 3. every sign change, refined by Newton
    crossings = []
    for a, b in zip(out[:-1], out[1:], strict=True):
        if (a.alpha > thr) != (b.alpha > thr):
            v, s = _newton_root(a, b, f, thr, tol_kmh)
            crossings.append((v, b.alpha > thr, s))
    at_vmin = out[0].alpha > thr
    ranges = _unstable_ranges([(v, r) for v, r, _ in crossings], vmin_kmh, at_vmin)
    if not ranges:
        return CriticalSpeedResult(None, None, None, None, None, vmin_kmh, vmax_kmh, (), False,
                                   count[0], engine.name)
    v_crit = ranges[0][0]
    sample = out[0] if at_vmin else next(s for v, r, s in crossings if r and v == v_crit)
    crit = engine.final_mode(model, v_crit, sample)
    return CriticalSpeedResult(float(v_crit), crit.frequency_hz, crit.damping_ratio,
                               crit.largest_element, crit, vmin_kmh, vmax_kmh, tuple(ranges),
                               at_vmin, count[0], engine.name)


def _critical_speed_scan(model, vmin_kmh, vmax_kmh, tol_kmh, step_kmh, progress):
    """The original fixed-grid scan (``method="scan"``), kept as the reference."""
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
    ranges = _unstable_ranges(crossings, vmin_kmh, unstable(vals[0][0]))
    if not ranges:
        return CriticalSpeedResult(None, None, None, None, None, vmin_kmh, vmax_kmh, (), False,
                                   count[0], "scan")
    v_crit = ranges[0][0]
    at_vmin = unstable(vals[0][0])
    result = modes(model, v_crit * KMH)
    crit = max(result.modes, key=lambda m: m.eigenvalue.real)
    return CriticalSpeedResult(float(v_crit), crit.frequency_hz, crit.damping_ratio,
                               crit.largest_element, crit, vmin_kmh, vmax_kmh, tuple(ranges),
                               at_vmin, count[0] + 1, "scan")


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
