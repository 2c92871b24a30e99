"""Eigen-solver engines of the critical-speed search (:func:`articss.stability.critical_speed`).

An engine is called with a speed (km/h) and the instability threshold and returns a
:class:`Sample`: the spectral abscissa, the "watched" eigenvalues near the threshold and their
exact speed derivatives. Two engines share one set of helpers (one inverse-iteration pair, one
two-sided Newton, one condition estimate):

* :class:`DenseSpectrum`: every eigenvalue by a dense ``eigvals`` per speed, derivatives from
  banded LUs of the ``n x n`` quadratic matrix;
* :class:`SparseSpectrum`: shift-invert Arnoldi on the sparse quadratic pencil in a frequency
  window, each shift in its own similarity scaling against the skin effect of long consists
  (:mod:`articss.stability.scaling`);
* :class:`FirstOrderSpectrum`: for a model known by its first-order form only (a
  :class:`articss.models.base.FirstOrderModel` that is not a
  :class:`~articss.models.base.SecondOrderModel`: an output-feedback loop with controller
  states, a speed family of :mod:`articss.models.speed_families`):
  eigenvalues and left/right eigenvectors of ``A(V)``, derivatives ``w^H A'(V) v / w^H v``
  with ``A'(V)`` from the form's ``dA`` (exact, or by central differences; the form says).

Engines see a model only through the protocol of :mod:`articss.models.base` (``first_order``,
``dof_positions``, ``consist``; the second-order ones also ``M, C0, C1, C2, K`` and
``sparse_matrices``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..checks import KMH
from ..models.kinematics import truck_kinematics
from .modal import Mode, mode_from_eigenpair
from .scaling import SKIN_LENGTH

__all__ = ["Sample", "DenseSpectrum", "SparseSpectrum", "FirstOrderSpectrum",
           "truck_kinematic_factor", "RE_TOL", "WATCH"]

#: An eigenvalue counts as unstable only above this real part (1/s): the spectrum of a
#: 200-state model carries rounding of order 1e-10 on eigenvalues that are exactly 0.
RE_TOL = 1e-7

# Eigenvalues within this distance (1/s) of the threshold are "watched": their exact speed
# derivatives steer the adaptive scan and the hidden-crossing guard. A mode further left is
# assumed not to reach the axis within one maximum step (it would need a slope above
# WATCH / step, 0.025 1/s per km/h at 60 km/h; baseline hunting modes rise at 0.005-0.011).
WATCH = 1.5
_MIN_WATCHED = 4
# Dense method: iterations of the one-branch Newton that places the first unstable sample
# just past a crossing (eigenvalue refinement per speed, and speeds); 2-4 of each suffice.
_TRACK_ITER = 8
# Sparse method, per shift: the similarity scaling is corrected until the rightmost
# eigenvalue's condition estimate is below _KAPPA_OK (rounding amplified at most 1e3 times),
# at most _SKIN_ITER solves per shift and speed.
_KAPPA_OK = 1e3
_SKIN_ITER = 4
_NCV = 60
_WATCH_PER_SHIFT = 2


@dataclass
class Sample:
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


def _watch_mask(re: np.ndarray, thr: float, watch: float = WATCH) -> np.ndarray:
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
    lateral models, 1e4-1e16 for skin modes in an unsuitable scaling
    (:mod:`articss.stability.scaling`)."""
    dq = 2 * lam * (M @ q) + C @ q
    return float(np.linalg.norm(dq) / max(abs(p.conj() @ dq), 1e-300))


class DenseSpectrum:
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
    watch = WATCH  # 1/s; critical_speed sets it from the step

    def __init__(self, model):
        import scipy.sparse as sp
        from scipy.linalg.lapack import get_lapack_funcs
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        self.fo = model.first_order()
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

    def __call__(self, vk: float, thr: float) -> Sample:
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
        return Sample(vk, alpha, watched, d, vec)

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

    def crossing(self, s: Sample, thr: float, v_hi: float, tol: float) -> float | None:
        """A speed just past the predicted threshold crossing of a watched eigenvalue.

        The branch whose tangent reaches the threshold first is followed alone by Newton in
        speed (banded LUs near the eigenvalue, no full solve), so that the next scan sample
        lands just past the crossing.

        Parameters
        ----------
        s : Sample
            The current scan sample; nothing is placed unless it is stable (spectral
            abscissa at most ``thr``) with a watched eigenvalue rising towards ``thr``.
        thr : float
            Instability threshold on the real part, 1/s.
        v_hi : float
            Speed (km/h) the scan would step to next; the placed speed lies in
            ``(s.v, v_hi]``.
        tol : float
            Speed tolerance of the search, km/h.

        Returns
        -------
        float or None
            Speed (km/h) just past the predicted crossing, or None when no crossing is
            predicted before ``v_hi`` (the scan then keeps its step).
        """
        return _place_crossing(s, thr, v_hi, tol, lambda mu, v, i: self._eigenvalue_near(mu, v))

    def final_mode(self, model, vk: float, sample: Sample) -> Mode:
        """The critical mode from the sample the search ended on.

        The sample lies at (within the search tolerance of) the critical speed: its
        rightmost watched eigenpair is the critical mode, no extra eigen-solve needed.

        Parameters
        ----------
        model : SecondOrderModel
            The searched model (unused: the engine holds its matrices and labels).
        vk : float
            Critical speed, km/h (unused: the eigenpair is that of ``sample``).
        sample : Sample
            The last Newton iterate of the crossing (the ``vmin_kmh`` sample when the model
            is already unstable there), with the eigenvector ``vec`` of its rightmost watched
            eigenvalue.

        Returns
        -------
        Mode
        """
        # The Newton iterate lies within tol/10 of the root: its rightmost eigenpair (from the
        # quadratic inverse iteration) is the critical mode, no extra full eigen-solve needed.
        return mode_from_eigenpair(complex(sample.lam[0]), sample.vec, self.fo.labels)


class FirstOrderSpectrum:
    """First-order back end (``method="dense"`` for a model without a second-order form).

    Every eigenvalue and its left and right eigenvectors by one dense ``eig`` of ``A(V)`` per
    speed; the watched eigenvalues' speed derivatives are ``w^H A'(V) v / w^H v`` with
    ``A'(V) = first_order().dA(V)``: exact for a canonical form ``A0 + A1/V + A2 V``, by central
    differences for a speed family built from a callable (:mod:`articss.models.speed_families`; its
    ``derivative`` attribute says which, and the search result's ``notes`` repeat it). Costs
    about three times a :class:`DenseSpectrum` sample of the same size (eigenvectors too).
    """

    name = "dense"
    watch = WATCH  # 1/s; critical_speed sets it from the step

    def __init__(self, model):
        self.fo = model.first_order()

    def __call__(self, vk: float, thr: float) -> Sample:
        V = vk * KMH
        lam, wl, vr = sla.eig(self.fo.A(V), left=True, right=True, check_finite=False)
        keep = np.flatnonzero(lam.imag >= -1e-9 * (1 + np.abs(lam)))  # one of each pair
        order = keep[np.argsort(-lam[keep].real)]
        alpha = float(lam[order[0]].real)
        sel = order[_watch_mask(lam[order].real, thr, self.watch)]
        d = np.empty(0)
        if len(sel):
            dA = self.fo.dA(V)
            w, x = wl[:, sel], vr[:, sel]
            num = np.einsum("ij,ij->j", w.conj(), dA @ x)
            d = (num / np.einsum("ij,ij->j", w.conj(), x)).real * KMH
        return Sample(vk, alpha, lam[sel], d, vr[:, order[0]].copy())

    def final_mode(self, model, vk: float, sample: Sample) -> Mode:
        """The critical mode from the sample the search ended on.

        Parameters
        ----------
        model : FirstOrderModel
            The searched model (unused: the engine holds its first-order form).
        vk : float
            Critical speed, km/h (unused: the eigenpair is that of ``sample``).
        sample : Sample
            The last Newton iterate of the crossing, with the right eigenvector of its
            rightmost eigenvalue.

        Returns
        -------
        Mode
        """
        return mode_from_eigenpair(complex(sample.lam[0]), sample.vec, self.fo.labels)


class SparseSpectrum:
    """Sparse back end: shift-invert Arnoldi on the quadratic pencil, never forming M^-1 K.

    The operator ``(F - sigma E)^-1 E`` of the first-order pencil ``E s - F``,
    ``E = [[I, 0], [0, M]]``, ``F = [[0, I], [-K, -C]]``, is applied through one sparse LU of
    the ``n x n`` block-tridiagonal matrix ``Q(sigma) = sigma^2 M + sigma C + K`` (cost ~n per
    solve). Shifts sit just right of the imaginary axis, spaced over the frequency window; the
    eigenvalues found there are the "watched" set.

    Each shift works in its own similarity scaling ``D^-1 Q D``, ``D = diag(exp(beta x))``
    (:mod:`articss.stability.scaling`): the scaling rate ``beta`` of a shift starts from its
    neighbour's;
    while the condition estimate of the rightmost eigenvalue found there exceeds
    ``_KAPPA_OK``, it is corrected by half the difference of the skin rates of that
    eigenvalue's right and left null vectors and the shift is solved again. Consists shorter
    than ~25 cars are never scaled; without the scaling the hunting eigenvalues of a 100-car
    consist are wrong by more than their distance to the axis.
    """

    name = "sparse"
    watch = WATCH

    def __init__(self, model, window_hz=None, k: int = 12):
        self.mats = model.sparse_matrices()
        # A model without a consist (a user's own matrices) has no positions: never scaled.
        x = model.dof_positions()
        self.x = x if x is not None else np.zeros(len(model.dof_labels))
        self.length = float(np.ptp(self.x))
        self.n = self.mats["M"].shape[0]
        self.k = min(k, 2 * self.n - 2)
        self.window_hz = window_hz
        self.labels = tuple(model.dof_labels)
        self.truck_kin = None if window_hz is not None else truck_kinematic_factor(model)
        self.beta: dict[float, float] = {}  # scaling rate (1/m) per shift frequency (rad/s)
        self._wbeta: dict[float, np.ndarray] = {}  # scaling of each watched eigenvalue, by speed
        # One fixed start vector for every inverse iteration: a sample is then a function of
        # its speed and of the scaling rates (which do depend on the speeds visited before).
        rng = np.random.default_rng(0)
        self._b = rng.standard_normal(self.n) + 1j * rng.standard_normal(self.n)
        self._scaled_cache: dict[float, tuple] = {}
        self._at_cache: dict[tuple, tuple] = {}

    def window(self, V: float) -> tuple[float, float]:
        """Frequency window (rad/s) searched at speed ``V`` (m/s).

        Parameters
        ----------
        V : float
            Speed, m/s.

        Returns
        -------
        lo, hi : float
            Window bounds, rad/s: ``window_hz`` converted when given, else from 0 to 1.25
            times the truck kinematic frequency at ``V``.
        """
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

            from .scaling import scale_matrices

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
        from .scaling import skin_rate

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
        scaled = self.length > SKIN_LENGTH  # else: too short to matter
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

    def __call__(self, vk: float, thr: float) -> Sample:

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
                from .scaling import unscale_vector

                vec = unscale_vector(q, self.x, float(b))
        self._wbeta[vk] = wbeta
        return Sample(vk, float(lam.real.max()), watched, d, vec)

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

    def crossing(self, s: Sample, thr: float, v_hi: float, tol: float) -> float | None:
        """A speed just past the predicted threshold crossing of a watched eigenvalue.

        As :meth:`DenseSpectrum.crossing`, with sparse LUs, each eigenvalue followed in the
        similarity scaling it was found in.

        Parameters
        ----------
        s : Sample
            The current scan sample; nothing is placed unless it is stable (spectral
            abscissa at most ``thr``) with a watched eigenvalue rising towards ``thr``.
        thr : float
            Instability threshold on the real part, 1/s.
        v_hi : float
            Speed (km/h) the scan would step to next; the placed speed lies in
            ``(s.v, v_hi]``.
        tol : float
            Speed tolerance of the search, km/h.

        Returns
        -------
        float or None
            Speed (km/h) just past the predicted crossing, or None when no crossing is
            predicted before ``v_hi`` (the scan then keeps its step).
        """
        wbeta = self._wbeta[s.v]
        return _place_crossing(s, thr, v_hi, tol,
                               lambda mu, v, i: self._eigenvalue_near(mu, v, float(wbeta[i])))

    def final_mode(self, model, vk: float, sample: Sample) -> Mode:
        """The critical mode from the sample the search ended on.

        The sample lies at (within the search tolerance of) the critical speed: its
        rightmost watched eigenpair (the eigenvector already unscaled) is the critical mode,
        no extra eigen-solve needed.

        Parameters
        ----------
        model : SecondOrderModel
            The searched model (unused: the engine holds its matrices and labels).
        vk : float
            Critical speed, km/h (unused: the eigenpair is that of ``sample``).
        sample : Sample
            The last Newton iterate of the crossing (the ``vmin_kmh`` sample when the model
            is already unstable there), with the eigenvector ``vec`` of its rightmost watched
            eigenvalue.

        Returns
        -------
        Mode
        """
        return mode_from_eigenpair(complex(sample.lam[0]), sample.vec, self.labels)


def _place_crossing(s: Sample, thr: float, v_hi: float, tol: float,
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


def truck_kinematic_factor(model) -> float:
    """Largest rigid-truck kinematic frequency per unit speed over the trucks.

    Each truck's own values (:func:`articss.models.kinematics.truck_kinematics`, with the
    creep ratio ``f11/f33``).

    Parameters
    ----------
    model : SecondOrderModel
        A model with a consist.

    Returns
    -------
    float
        rad/m (multiply by the speed in m/s for rad/s).
    """
    if model.consist is None:
        raise ValueError("a model without a consist has no kinematic frequency: give window_hz")
    return max(2 * np.pi * k.truck_creep_hz for k in truck_kinematics(model.consist, 1.0))
