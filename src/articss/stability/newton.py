"""Critical speed of long consists by Newton's method on the dynamic stiffness, at O(n) cost.

A critical speed is a pair ``(omega, V)`` at which ``i omega`` is an eigenvalue of the
quadratic pencil, i.e. at which the dynamic stiffness

    Q(i omega, V) = -omega^2 M + i omega (C0 + C1/V + C2 V) + K0

is singular. For a consist (a chain) ``Q`` is banded in a reverse Cuthill-McKee order of
the coordinates (half-bandwidth 26 for Model II at any length), so one LU costs O(n).
:func:`track_critical_speed` drives the eigenvalue ``mu`` of ``Q`` nearest zero to zero by
Newton's method in the two real unknowns ``(omega, V)``: at the current point, one banded
LU gives by inverse iteration the right and left null vectors ``q``, ``p`` (unit length) and

    mu = p^H Q q / p^H q,     d mu = p^H (dQ) q / p^H q   (first-order perturbation),

with ``dQ/d omega = i (2 i omega M + C)`` and ``dQ/dV = i omega (-C1 / V^2 + C2)``. The
complex equation ``mu(omega, V) = 0`` is two real equations in the two real unknowns; the
2 x 2 real Newton system gives the step. ``mu`` is invariant under similarity, so the
iteration can run in the similarity scaling ``D^-1 Q D``, ``D = diag(exp(beta x))``, of
:mod:`articss.stability.scaling`, which makes ``p^H q`` of order one for a mode whose amplitude
grows
along the train at the rate ``beta``. Without it ``p^H q`` is of the order of
``exp(-beta length)``, 1e-128 at 1000 cars; measured, the banded solves resolve even that
(same answer and mode shape unscaled), so the scaling is insurance. ``beta`` is given, or
estimated from the null vectors at the seed (half the difference of their skin rates,
corrected until the condition estimate ``||Q' q|| / |p^H Q' q||`` is below 1e3, as in the
sparse critical-speed search).

Guarantee
---------
On convergence (``converged=True``) the result is *a* crossing within ``radius_kmh`` of the
seed speed: ``i omega`` is an eigenvalue of the model at ``V`` (the Newton step in speed fell
below ``tol_kmh / 10``, after at least two steps; the relative residual ``|mu| / ||Q||`` is
reported), and ``crossing_slope`` gives the sign of ``d Re(lambda) / dV`` there (positive: a
mode becoming unstable). *Which* crossing depends on the seed alone: Newton converges to a
crossing near the seed, not necessarily to the first one. That it is the first crossing, the
critical speed, is ensured

* by nothing intrinsic. Measured: from the 10-car critical point a 20-car consist converges to
  318.56 km/h, a later crossing (its critical speed is 313.19). From the long-train limit
  (:func:`articss.stability.long_train.long_train_limit`, a *bulk* quantity) the baseline Model II
  gives
  the first crossing for 6 and for 9 to 200 cars, but for 5, 7 and 8 cars a mode at the front
  end (``joint1.y``, 324.2 km/h) comes first and the tracker returns the bulk crossing above
  it; for Model I (``truck1.y``, 259.22 km/h) and a mixed consist with conventional power cars
  (``truck3.ws1.y``, 276.04 km/h) an *end* mode is first at every length, tens of km/h below
  the bulk crossing the limit leads to. End modes are localised, so their speed converges
  exponentially with length (identical to 1e-5 km/h from 10 cars on): a short consist's
  critical point is the seed for them;
* by a verification (:func:`articss.stability.verify_crossing`, the ``verify`` option of
  ``critical_speed(method="track")``): ``"window"`` (or ``True``) runs a scanning search on
  ``[v - 2, v + 2]`` km/h (``first_crossing_only``; dense or sparse as ``"auto"`` picks): it
  confirms that the model is stable at ``v - 2`` and that the first crossing above it is
  ``v`` to ``tol_kmh``, but cannot exclude a crossing below ``v - 2`` followed by
  re-stabilisation; it catches all the cases above. ``"full"`` runs it from ``vmin_kmh`` to
  ``v + 2`` with that search's own guarantee (``docs/performance.md``), at its cost.

Nothing falls back silently: when Newton fails (no convergence in ``max_iter`` steps, a
non-finite or non-physical iterate, an iterate outside the trust radius), the result says so
(``converged=False``, ``speed_kmh=None``, the reason in ``message``), and a verification that
disagrees is reported in ``verified`` (``"refuted: ..."``, ``confirmed`` False).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..results import field_keys, result_dict

__all__ = ["TrackingResult", "track_critical_speed"]

KMH = 1.0 / 3.6
_KEYS = ("M", "K0", "C0", "C1", "C2")
# Condition estimate below which the scaling is left alone (as the sparse search's _KAPPA_OK).
_KAPPA_OK = 1e3
_SCALE_ITER = 4
# Half-width (km/h) of the verification window.


@dataclass(frozen=True)
class TrackingResult:
    """Outcome of :func:`track_critical_speed`.

    Attributes
    ----------
    speed_kmh : float or None
        Speed (km/h) at which ``i omega`` is an eigenvalue; ``None`` when not converged.
    frequency_hz : float or None
        ``omega / 2 pi`` (Hz); ``None`` when not converged.
    iterations : int
        Newton steps taken (one banded LU each).
    converged : bool
        True when the Newton step in speed fell below ``tol_kmh / 10``.
    message : str
        Plain-language outcome, naming the reason for a failure.
    verified : str or None
        Outcome of the optional verification (``None`` when not asked); starts with
        ``"confirmed"``, ``"refuted"`` or ``"not run"``.
    largest_element : str or None
        Label of the largest entry of the mode shape.
    mode_shape : numpy.ndarray or None
        Right null vector of ``Q`` in the model's coordinates, largest entry ``1∠0``.
    labels : tuple of str
        Coordinate labels of ``mode_shape``.
    crossing_slope : float or None
        ``d Re(lambda) / dV`` of the crossing eigenvalue (1/s per km/h): positive when the mode
        becomes unstable with increasing speed.
    residual : float or None
        ``|mu| / ||Q||_max`` at the last iterate.
    beta_per_m : float
        Similarity scaling rate used at the end (1/m; 0 = unscaled).
    history : tuple of (float, float)
        ``(speed_kmh, frequency_hz)`` of the seed and every iterate.
    null_vectors : tuple of numpy.ndarray or None
        Right and left null vectors of ``Q`` at the crossing, in the tracker's own banded
        order and scaling, and that banded layout: the ``start=`` of a continuation (the
        next point of a parameter map, :mod:`articss.studies.continuation`), not a mode shape (that
        is ``mode_shape``).
    """

    speed_kmh: float | None
    frequency_hz: float | None
    iterations: int
    converged: bool
    message: str
    verified: str | None = None
    largest_element: str | None = None
    mode_shape: np.ndarray | None = field(default=None, repr=False, compare=False)
    labels: tuple = field(default=(), repr=False)
    crossing_slope: float | None = None
    residual: float | None = None
    beta_per_m: float = 0.0
    history: tuple = field(default=(), repr=False)
    null_vectors: tuple | None = field(default=None, repr=False, compare=False)

    @property
    def confirmed(self) -> bool | None:
        """True/False when a verification ran and agreed/disagreed; None otherwise."""
        if self.verified is None or self.verified.startswith("not run"):
            return None
        return self.verified.startswith("confirmed")

    def to_dict(self) -> dict:
        """JSON-ready summary (no mode shape).

        Returns
        -------
        dict
            Every field but the mode shape, its labels, the history and the null vectors.
        """
        return result_dict(self, field_keys(self, omit=("mode_shape", "labels", "history",
                                                        "null_vectors")))


class _BandedStiffness:
    """``Q(i omega, V)`` of a sparse model in banded storage, scaled and RCM-ordered.

    ``like``: the banded stiffness of a neighbouring model (the previous point of a map);
    when every matrix has its sparsity pattern, its ordering and layout are reused (only the
    values are read), which saves the union pattern and the reverse Cuthill-McKee order.
    """

    def __init__(self, mats: dict, x: np.ndarray, like: _BandedStiffness | None = None):
        import scipy.sparse as sp
        from scipy.linalg.lapack import get_lapack_funcs

        csr = {k: sp.csr_matrix(mats[k]) for k in _KEYS}
        pattern = {k: (a.indptr, a.indices) for k, a in csr.items()}
        if like is not None and like.same_pattern(pattern):
            for name in ("n", "perm", "rows", "cols", "indptr", "kl", "ku", "_pos",
                         "_pattern", "_gbtrf", "_gbtrs"):
                setattr(self, name, getattr(like, name))
        else:
            self._layout(csr)
            self._pattern = pattern
            self._gbtrf, self._gbtrs = get_lapack_funcs(("gbtrf", "gbtrs"), dtype=complex)
        self.x = np.asarray(x, float)
        self.xp = self.x[self.perm]
        self.raw = {}
        for k, a in csr.items():
            d = np.zeros(len(self.rows))
            np.add.at(d, self._pos[k], a.data)
            self.raw[k] = d
        self.set_beta(0.0)

    def same_pattern(self, pattern: dict) -> bool:
        """Whether every matrix of ``pattern`` (CSR ``indptr``, ``indices``) is laid out so."""
        return all(np.array_equal(pattern[k][0], self._pattern[k][0])
                   and np.array_equal(pattern[k][1], self._pattern[k][1]) for k in _KEYS)

    def _layout(self, csr: dict) -> None:
        import scipy.sparse as sp
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        n = self.n = csr["M"].shape[0]
        union = sp.csr_matrix((n, n))
        for a in csr.values():
            union = union + abs(a)
        union = sp.csr_matrix(union)
        perm = reverse_cuthill_mckee(union + union.T, symmetric_mode=True)
        inv = np.empty(n, int)
        inv[perm] = np.arange(n)
        self.perm = perm
        u = union.tocoo()
        # Union pattern in permuted, row-major order: then it is directly a CSR data layout.
        r, c = inv[u.row], inv[u.col]
        order = np.lexsort((c, r))
        r, c = r[order], c[order]
        keys = r * n + c
        self.rows, self.cols = r, c
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(r, minlength=n))])
        self._pos = {}
        for k, a in csr.items():
            rows = np.repeat(np.arange(n), np.diff(a.indptr))
            self._pos[k] = np.searchsorted(keys, inv[rows] * n + inv[a.indices])
        self.kl = int(max(0, (r - c).max(initial=0)))
        self.ku = int(max(0, (c - r).max(initial=0)))

    def set_beta(self, beta: float) -> None:
        """Scale every entry by ``exp(beta (x_col - x_row))`` (``D^-1 A D``)."""
        self.beta = float(beta)
        f = np.exp(self.beta * (self.xp[self.cols] - self.xp[self.rows]))
        self.data = {k: d * f for k, d in self.raw.items()}

    def matvec(self, data, q):
        """``A q`` for ``A`` with ``data`` on the union pattern (no sparse-matrix object:
        building one costs more than the product at map-point sizes)."""
        prod = data * q[self.cols]
        return (np.bincount(self.rows, prod.real, self.n)
                + 1j * np.bincount(self.rows, prod.imag, self.n))

    def form(self, p, data, q):
        """``p^H A q`` for ``A`` with ``data`` on the union pattern."""
        return np.sum(np.conj(p[self.rows]) * data * q[self.cols])

    def parts(self, w: float, v: float):
        """Data of ``Q``, ``dQ/d omega``, ``dQ/dV`` at ``(omega, V)`` on the union pattern."""
        d = self.data
        s = 1j * w
        damp = d["C0"] + d["C1"] / v + d["C2"] * v
        q = s * s * d["M"] + s * damp + d["K0"]
        qw = 1j * (2 * s * d["M"] + damp)
        qv = s * (-d["C1"] / v**2 + d["C2"])
        return q, qw, qv

    def factor(self, qdata):
        """Banded LU of ``Q``; returns ``solve(b, trans)`` or None when exactly singular."""
        kl, ku, n = self.kl, self.ku, self.n
        ab = np.zeros((2 * kl + ku + 1, n), complex, order="F")
        ab[kl + ku + self.rows - self.cols, self.cols] = qdata
        lu, piv, info = self._gbtrf(ab, kl, ku, overwrite_ab=True)
        if info != 0:
            return None

        def solve(b, trans=0):
            return self._gbtrs(lu, kl, ku, b, piv, trans=trans)[0]
        return solve


def _null_pair(solve, q0, p0, steps: int = 2):
    """Right and left null vectors by inverse iteration; None if they leave the floating-point
    range (a mode whose amplitude spans more than ~1e300 along a very long train)."""
    q, p = q0, p0
    with np.errstate(all="ignore"):  # checked below, never passed on as a NumPy warning
        for _ in range(steps):
            q = solve(q / np.linalg.norm(q), 0)
            p = solve(p / np.linalg.norm(p), 2)
        q, p = q / np.linalg.norm(q), p / np.linalg.norm(p)
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(p))):
        return None
    return q, p


def _failed(msg, it, hist, beta) -> TrackingResult:
    return TrackingResult(None, None, it, False, msg, beta_per_m=beta, history=tuple(hist))


def track_critical_speed(model, seed_speed_kmh: float, seed_frequency_hz: float, *,
                         tol_kmh: float = 0.01, max_iter: int = 20,
                         beta_per_m: float | None = None, radius_kmh: float = 100.0,
                         vmin_kmh: float = 20.0,
                         start: TrackingResult | None = None) -> TrackingResult:
    """Newton's method on ``(omega, V)`` for ``det Q(i omega, V) = 0`` from a seed.

    Parameters
    ----------
    model : LateralModel
        Any lateral model (articulated, Model I, mixed); only its sparse matrices and, for
        the scaling, its coordinate positions are used.
    seed_speed_kmh : float
        Starting speed, km/h (e.g. :attr:`LongTrainLimit.speed_kmh`).
    seed_frequency_hz : float
        Starting frequency, Hz.
    tol_kmh : float
        Converged when the Newton step in speed is below ``tol_kmh / 10`` (km/h); Newton
        converges quadratically, so the answer is then far more accurate than ``tol_kmh``.
    max_iter : int
        Largest number of Newton steps (each one banded LU).
    beta_per_m : float, optional
        Similarity scaling rate (1/m), e.g. the long-train limit's ``spatial_rate_per_m``.
        ``None`` (default): estimated from the null vectors at the seed.
    radius_kmh : float
        Trust radius (km/h): an iterate further than this from the seed speed ends the
        iteration unconverged, so that "near the seed" has a stated meaning.
    vmin_kmh : float
        Lower end (km/h) of the ``"full"`` verification.
    start : TrackingResult, optional
        A converged result of a *neighbouring* model with the same coordinates (the previous
        point of a parameter map): its null vectors start the inverse iteration and its
        scaling rate is used (unless ``beta_per_m`` is given). Inverse iteration from a
        random vector goes to the eigenvalue of ``Q`` nearest zero, which inside a hunting
        band of nearly equal frequencies may belong to another member than the neighbour's;
        from the neighbour's own vectors the first Newton step is first-order perturbation
        of the neighbour's eigenvalue, i.e. it follows that branch.

    Returns
    -------
    TrackingResult
        ``converged=False`` (with ``speed_kmh=None`` and the reason in ``message``) when
        Newton fails; never another method's answer in its place.
    """
    from .scaling import dof_positions, skin_rate, unscale_vector

    for name, val in (("seed_speed_kmh", seed_speed_kmh), ("seed_frequency_hz",
                      seed_frequency_hz), ("tol_kmh", tol_kmh), ("radius_kmh", radius_kmh)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if start is not None and not isinstance(start, TrackingResult):
        raise TypeError("start must be a TrackingResult of a neighbouring model (or None), "
                        f"got {type(start).__name__}")
    mats = model.sparse_matrices()
    x = (dof_positions(model) if getattr(model, "consist", None) is not None
         else np.zeros(mats["M"].shape[0]))
    like = start.null_vectors[2] if start is not None and start.null_vectors else None
    bq = _BandedStiffness(mats, x, like)
    n = bq.n
    warm = (start is not None and start.null_vectors is not None
            and start.null_vectors[0].shape == (n,))
    if warm:
        q, p = (np.array(a, complex) for a in start.null_vectors[:2])
        if beta_per_m is None:
            beta_per_m = start.beta_per_m
    else:
        rng = np.random.default_rng(0)
        q = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        p = q.copy()
    w, v = 2 * np.pi * float(seed_frequency_hz), float(seed_speed_kmh) * KMH
    hist = [(float(v / KMH), float(w / (2 * np.pi)))]
    beta = 0.0 if beta_per_m is None else float(beta_per_m)
    bq.set_beta(beta)

    def at(w, v, q, p, steps=2):
        qd, qw, qv = bq.parts(w, v)
        if steps == 0:  # the start vectors as they are (no LU)
            return qd, qw, qv, q / np.linalg.norm(q), p / np.linalg.norm(p)
        solve = bq.factor(qd)
        if solve is None:  # exactly singular: a hair off the point
            qd, qw, qv = bq.parts(w * (1 + 1e-13), v)
            solve = bq.factor(qd)
            if solve is None:
                return None
        pair = _null_pair(solve, q, p, steps)
        if pair is None:
            return None
        q, p = pair
        return qd, qw, qv, q, p

    # Scaling from the null vectors at the seed (one LU each), unless given.
    if beta_per_m is None:
        for _ in range(_SCALE_ITER):
            got = at(w, v, q, p)
            if got is None:
                return _failed("LU or inverse iteration failed at the seed (singular, or the "
                               "null vectors left the floating-point range)", 0, hist, beta)
            qd, qw, _, q, p = got
            dq = bq.matvec(qw, q)
            kappa = np.linalg.norm(dq) / max(abs(np.vdot(p, dq)), 1e-300)
            if kappa <= _KAPPA_OK:
                break
            beta += 0.5 * (skin_rate(q, bq.xp) - skin_rate(p, bq.xp))
            bq.set_beta(beta)  # q, p stay as start vectors of the next inverse iteration
    converged, it, step_v = False, 0, np.inf
    for it in range(1, max_iter + 1):
        # From a neighbour's vectors the first step is first-order perturbation of its
        # eigenvalue (inverse iteration first could pull towards another band member).
        got = at(w, v, q, p, 0 if (warm and it == 1) else 2)
        if got is None:
            return _failed(f"LU or inverse iteration failed at iterate {it} (singular, or the "
                           "null vectors left the floating-point range)", it, hist, beta)
        qd, qw, qv, q, p = got
        pq = np.vdot(p, q)
        mu = bq.form(p, qd, q) / pq
        mw = bq.form(p, qw, q) / pq
        mv = bq.form(p, qv, q) / pq
        jac = np.array([[mw.real, mv.real], [mw.imag, mv.imag]])
        try:
            dw, dv = np.linalg.solve(jac, [-mu.real, -mu.imag])
        except np.linalg.LinAlgError:
            return _failed(f"singular Newton system at iterate {it}", it, hist, beta)
        if not (np.isfinite(dw) and np.isfinite(dv)):
            return _failed(f"non-finite Newton step at iterate {it}", it, hist, beta)
        w, v = w + dw, v + dv
        hist.append((float(v / KMH), float(w / (2 * np.pi))))
        if abs(v / KMH - seed_speed_kmh) > radius_kmh:
            return _failed(f"iterate {it} left the trust radius: {v / KMH:.4g} km/h is more "
                           f"than {radius_kmh:g} km/h from the seed", it, hist, beta)
        if w <= 0 or v <= 0:
            return _failed(f"iterate {it} left the physical range ({v / KMH:.4g} km/h, "
                           f"{w / (2 * np.pi):.4g} Hz)", it, hist, beta)
        step_v = abs(dv) / KMH
        # At least two steps: the first one's null vectors come from the start vectors.
        if step_v < tol_kmh / 10 and it >= 2:
            converged = True
            break
    if not converged:
        return _failed(f"no convergence in {max_iter} Newton steps (last speed step "
                       f"{step_v:.3g} km/h)", it, hist, beta)
    # Final quantities at the converged point (one more LU: the vectors belong to it).
    got = at(w, v, q, p)
    if got is None:
        return _failed("LU failed at the converged point", it, hist, beta)
    qd, qw, qv, q, p = got
    pq = np.vdot(p, q)
    mu = bq.form(p, qd, q) / pq
    residual = float(abs(mu) / max(np.abs(qd).max(), 1e-300))
    # d lambda/dV = -p^H Q_V q / p^H Q_s q, with Q_s = dQ/ds = -i dQ/d omega.
    dlam = -bq.form(p, qv, q) / bq.form(p, -1j * qw, q)
    vec = np.empty(n, complex)
    vec[bq.perm] = q
    vec = unscale_vector(vec, x, beta)
    k = int(np.argmax(np.abs(vec)))
    shape = vec / vec[k]
    labels = tuple(model.dof_labels)
    speed, freq = float(v / KMH), float(w / (2 * np.pi))
    msg = (f"crossing at {speed:.3f} km/h, {freq:.3f} Hz after {it} Newton steps "
           f"(largest element {labels[k]}; {'destabilising' if dlam.real > 0 else 'STABILISING'}"
           f" crossing)")
    return TrackingResult(speed, freq, it, True, msg, None, labels[k], shape, labels,
                          float(dlam.real) * KMH, residual, beta, tuple(hist), (q, p, bq))
