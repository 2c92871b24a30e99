"""The long-train limit of the critical speed, from one unit cell of the consist.

An all-articulated consist is a periodic chain: away from its ends, the 9 coordinates of one
*unit cell* (a shared truck's 7, its joint's lateral, the roll of the car behind it) repeat
with the car length ``L`` as period, and the assembly is local, so the cell couples to its two
neighbours only. With the coordinates of cell ``k`` written ``q_k = z^k phi`` the equations
of the inner cells reduce to the 9 x 9 problem

    Q(s, z) phi = (Q_-1(s) / z + Q_0(s) + Q_1(s) z) phi = 0,
    Q_k(s) = s^2 M_k + s (C0_k + C1_k / V + C2_k V) + K_k,

with ``z`` the amplitude multiplier from one cell to the next one *rearwards* (cells are
numbered from the front). The blocks are read off an assembled finite consist
(:func:`unit_cell`), and checked to repeat.

Two limits, two answers
-----------------------
*Bloch (ring) analysis*, ``|z| = 1``: the spectrum of an infinitely long train closed into a
ring. It becomes unstable at the onset of *convective* instability: a disturbance grows but is
carried along the train. For the baseline this is 292.4 km/h, well below the critical speed
of any finite train (320.90 km/h at 10 cars, 311.45 at 200).

*Open chain (a long finite train)*. The creep forces make the chain non-reciprocal
(``Q_0`` is not symmetric, ``Q_1 = Q_-1^T``), and the eigenvectors of a long open chain are
then not Bloch waves but grow exponentially along it: the non-Hermitian *skin effect*
(:mod:`articss.stability.scaling`). Their spectrum converges, as the number of cells grows, not to
the
Bloch spectrum but to the spectrum over the *generalised Brillouin zone* (GBZ): order the
``p + q`` non-zero finite roots ``z_1(s), ..., z_{p+q}(s)`` of ``det Q(s, z) = 0`` by
modulus (``p``, ``q`` the orders of the pole at 0 and of the growth at infinity of
``det Q(s, z)`` in ``z``; here ``p = q = 3``, the rank of the coupling blocks); the limit
spectrum is the set of ``s`` where ``|z_p(s)| = |z_{p+1}(s)|`` (Schmidt & Spitzer 1960 for
scalar banded Toeplitz matrices, Widom 1974 for block Toeplitz; in the language of
non-Hermitian band theory Yao & Wang 2018, Yokomizo & Murakami 2019). The rightmost points of
this spectrum are its end points, where the two middle roots coincide: the *pinch points*
``z_p(s) = z_{p+1}(s)`` of the Briggs-Bers criterion (Briggs 1964, Bers 1983; for finite
long domains Kulikovskii's criterion, see Huerre & Monkewitz 1990). A pinch point with
``Re s > 0`` means *absolute* instability: a disturbance grows in place. Its onset,
``Re s = 0``, is the critical speed of a long finite train: the finite-train critical speeds
approach it from above as ``~1/n^2`` (the eigenvalues of a chain of ``n`` cells sit
``~(pi/n)^2`` from the end of a spectral arc), and the modulus ``|z|`` at the pinch gives
the skin rate of the critical mode, ``ln|z| / L`` per metre.

The computation (:func:`long_train_limit`):

1. the Bloch onset: the largest real part of the 18 eigenvalues of ``Q(s, e^{i theta})`` over
   a grid of ``theta`` in ``[0, pi]`` (refined by a bounded scalar maximisation), a speed scan
   to the first positive value and Brent's method on it;
2. the pinch point: Newton's method on the two real unknowns ``(omega, V)`` for the complex
   equation ``F(i omega, V) = (z_p - z_{p+1})^2 / (z_p z_{p+1}) = 0`` (a symmetric function of
   the two middle roots, hence analytic near the double root although each root alone has a
   square-root branch there), started from the Bloch onset, whose unstable wave the pinch
   point continues (for scalar chains the limit spectrum lies inside the loops of the Bloch
   spectrum, Okuma et al. 2020, so no pinch point reaches the axis before the Bloch spectrum
   does; for this block chain that is assumed, and holds for every parameter set tried);
3. a check that nothing reached the axis first: the gap ``ln|z_{p+1}(i omega)| -
   ln|z_p(i omega)|`` on the imaginary axis, which vanishes exactly where the limit spectrum
   crosses it, is positive on a grid of frequencies at speeds between the Bloch onset and the
   answer (``gbz_gap_min`` of the result, ``gbz_checked``).

What it does not see: modes localised at the ends of a train (the end trucks and cars differ
from the inner cells), and anything between the grid points of step 3.

References
----------
* R. J. Briggs, *Electron-Stream Interaction with Plasmas*, MIT Press, 1964 (ch. 2).
* A. Bers, "Space-time evolution of plasma instabilities - absolute and convective", in
  *Handbook of Plasma Physics*, vol. 1, M. N. Rosenbluth and R. Z. Sagdeev (eds.),
  North-Holland, 1983, pp. 451-517.
* P. Huerre and P. A. Monkewitz, "Local and global instabilities in spatially developing
  flows", *Annu. Rev. Fluid Mech.* 22 (1990) 473-537.
* P. Schmidt and F. Spitzer, "The Toeplitz matrices of an arbitrary Laurent polynomial",
  *Math. Scand.* 8 (1960) 15-38.
* H. Widom, "Asymptotic behavior of block Toeplitz matrices and determinants", *Adv. Math.*
  13 (1974) 284-322.
* N. Okuma, K. Kawabata, K. Shiozaki and M. Sato, "Topological origin of non-Hermitian skin
  effects", *Phys. Rev. Lett.* 124 (2020) 086801.
* S. Yao and Z. Wang, "Edge states and topological invariants of non-Hermitian systems",
  *Phys. Rev. Lett.* 121 (2018) 086803.
* K. Yokomizo and S. Murakami, "Non-Bloch band theory of non-Hermitian systems", *Phys. Rev.
  Lett.* 123 (2019) 066404.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from ..results import field_keys, result_dict

__all__ = ["UnitCell", "LongTrainLimit", "cell_indices", "unit_cell", "long_train_limit"]

KMH = 1.0 / 3.6
_KEYS = ("M", "K0", "C0", "C1", "C2")
_TRUCK_COORDS = ("ws1.y", "ws1.yaw", "ws2.y", "ws2.yaw", "y", "yaw", "roll")
# Bloch scan: theta grid on [0, pi] (the spectrum at -theta is the conjugate one).
_N_THETA = 61
_N_THETA_ROUGH = 21
# Speed step (km/h) of the scan for the ring's onset.
_BLOCH_STEP = 40.0
# Newton on the pinch point.
_PINCH_ITER = 30
# Frequencies (relative to the pinch frequency) and speeds of the "nothing crossed first"
# check of step 3.
_CHECK_FREQS = 160
_CHECK_SPEEDS = 6


def cell_indices(model, k: int) -> list[int]:
    """Matrix indices of unit cell ``k`` of an articulated model.

    Cell ``k`` holds truck ``k``'s 7 coordinates, joint ``k``'s lateral displacement and the
    roll of car ``k`` (the car behind the truck), in that order.

    Parameters
    ----------
    model : LateralModel
        Of an all-articulated consist.
    k : int
        1-based cell (truck) number, ``1 <= k <= n_cars``.

    Returns
    -------
    list of int
        9 indices into ``model.dof_labels``.
    """
    labels = [f"truck{k}.{c}" for c in _TRUCK_COORDS] + [f"joint{k}.y", f"car{k}.roll"]
    return [model.dof_index(label) for label in labels]


@dataclass(frozen=True)
class UnitCell:
    """The repeating 9-coordinate cell of an articulated consist and its coupling blocks.

    Attributes
    ----------
    labels : tuple of str
        Labels of the template cell's coordinates in the consist it was read from.
    length_m : float
        Period (m): the distance between consecutive trucks.
    blocks : Mapping of str -> (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        For each of ``"M", "K0", "C0", "C1", "C2"`` the 9 x 9 blocks ``(A_-1, A_0, A_1)``
        coupling a cell to the one ahead, to itself and to the one behind (units as
        :class:`articss.LateralModel`'s matrices).
    model : str
        ``"II"`` or ``"I"``, the consist type the cell was read from.
    """

    labels: tuple[str, ...]
    length_m: float
    blocks: Mapping = field(repr=False, compare=False)
    model: str = "II"

    def q_blocks(self, s: complex, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Q_-1, Q_0, Q_1)`` at the complex frequency ``s`` (1/s) and ``speed`` (m/s).

        Parameters
        ----------
        s : complex
            Laplace variable, 1/s.
        speed : float
            Forward speed, m/s.

        Returns
        -------
        tuple of numpy.ndarray
            ``Q_k = s^2 M_k + s (C0_k + C1_k / V + C2_k V) + K0_k``, complex 9 x 9.
        """
        b = self.blocks
        return tuple(s * s * b["M"][i] + s * (b["C0"][i] + b["C1"][i] / speed
                                             + b["C2"][i] * speed) + b["K0"][i]
                     for i in range(3))

    def tridiagonal(self, n_cells: int) -> dict:
        """Block-tridiagonal matrices of ``n_cells`` copies of the cell (no ends).

        Parameters
        ----------
        n_cells : int
            Number of cells, >= 1.

        Returns
        -------
        dict of str -> scipy.sparse.csr_matrix
            ``9 n_cells`` square, cell ``k`` in rows ``9k .. 9k + 8``.
        """
        import scipy.sparse as sp

        eye = [sp.eye(n_cells, k=d, format="csr") for d in (-1, 0, 1)]
        return {key: sp.csr_matrix(sum(sp.kron(eye[i], self.blocks[key][i]) for i in range(3)))
                for key in _KEYS}


def unit_cell(params=None, model: str = "II", n_cars: int = 7, options=None) -> UnitCell:
    """Read the unit cell's blocks off an assembled ``n_cars``-car consist.

    The blocks come from the middle cell; the two cells either side of it must carry the same
    blocks (rtol 1e-12), else the consist is not periodic there (per-element overrides) and a
    ``ValueError`` is raised.

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (default: the baseline).
    model : {"II", "I"}
        Consist type; the inner cells of both are the same, only the ends differ.
    n_cars : int
        Length of the consist the blocks are read from (>= 7, so that the middle cell and its
        neighbours see inner cars only).
    options : LateralOptions or Mapping, optional
        Lateral model options (:class:`articss.LateralOptions` or its fields; default: the
        library defaults, e.g. ``gyroscopic="complete"``).

    Returns
    -------
    UnitCell
    """
    from ..models.factory import ModelPoint

    if n_cars < 7:
        raise ValueError(f"n_cars must be >= 7 to have three inner cells, got {n_cars}")
    lat = ModelPoint(params, n_cars, model, options=options).model()
    mats = {k: v.toarray() for k, v in lat.sparse_matrices().items()}
    mid = (n_cars + 1) // 2

    def blocks_of(k):
        rows = cell_indices(lat, k)
        out = {}
        for key, a in mats.items():
            out[key] = tuple(a[np.ix_(rows, cell_indices(lat, k + d))] for d in (-1, 0, 1))
            rest = np.delete(a[rows], cell_indices(lat, k - 1) + rows + cell_indices(lat, k + 1),
                             axis=1)
            if np.any(rest != 0):
                raise ValueError(f"cell {k} couples beyond its neighbours in {key}")
        return out

    ref = blocks_of(mid)
    for k in (mid - 1, mid + 1):
        other = blocks_of(k)
        for key in _KEYS:
            for a, b in zip(ref[key], other[key], strict=True):
                if not np.allclose(a, b, rtol=1e-12, atol=1e-12 * (np.abs(b).max() + 1e-300)):
                    raise ValueError(f"cells {mid} and {k} differ in {key}: the consist is not "
                                     "periodic (per-element overrides?)")
    trucks = lat.consist.trucks
    length = trucks[mid].x - trucks[mid - 1].x
    labels = tuple(lat.dof_labels[i] for i in cell_indices(lat, mid))
    frozen = MappingProxyType({k: tuple(np.array(b) for b in v) for k, v in ref.items()})
    return UnitCell(labels, float(length), frozen, str(model).upper())


@dataclass(frozen=True)
class LongTrainLimit:
    """Critical speed of an arbitrarily long articulated train, from its unit cell.

    Attributes
    ----------
    speed_kmh : float or None
        Onset of absolute instability (the pinch point reaching the imaginary axis), km/h: the
        limit of the finite-train critical speed as the number of cars grows. ``None`` when the
        ring is stable up to the searched maximum (then so is every long train).
    frequency_hz : float or None
        Frequency of the pinch point, Hz.
    spatial_rate_per_m : float or None
        ``|ln|z|| / L`` at the pinch point, 1/m: the exponential growth rate of the critical
        mode's amplitude along the train (the skin rate, :mod:`articss.stability.scaling`).
    grows_towards : str or None
        ``"rear"`` when the amplitude grows rearwards (``|z| > 1``), ``"front"`` otherwise.
    phase_per_cell_rad : float or None
        ``arg z`` at the pinch point (rad per cell).
    pinch_z : complex or None
        The double root ``z`` (multiplier from a cell to the next one rearwards).
    bloch_speed_kmh, bloch_frequency_hz : float or None
        Onset of instability of the ring (``|z| = 1``), km/h and Hz: convective instability.
    bloch_phase_rad : float or None
        Bloch phase ``theta`` (``z = e^{i theta}``) of the first unstable wave, rad.
    cell_length_m : float
        Period of the chain (m).
    iterations : int
        Newton iterations of the pinch point.
    gbz_gap_min : float or None
        Smallest ``ln|z_{p+1}| - ln|z_p|`` on the imaginary axis over the check grid (speeds
        between the Bloch onset and ``speed_kmh``); positive: the limit spectrum crossed the
        axis nowhere on the grid before the pinch point did.
    gbz_checked : bool
        True when that check passed.
    cell : UnitCell
        The blocks used.
    """

    speed_kmh: float | None
    frequency_hz: float | None
    spatial_rate_per_m: float | None
    grows_towards: str | None
    phase_per_cell_rad: float | None
    pinch_z: complex | None
    bloch_speed_kmh: float | None
    bloch_frequency_hz: float | None
    bloch_phase_rad: float | None
    cell_length_m: float
    iterations: int
    gbz_gap_min: float | None
    gbz_checked: bool
    cell: UnitCell = field(repr=False, compare=False)

    @property
    def message(self) -> str:
        """Plain-language outcome."""
        if self.speed_kmh is None:
            return "ring stable throughout the searched range: every long train is stable"
        return (f"long-train limit {self.speed_kmh:.3f} km/h at {self.frequency_hz:.3f} Hz, "
                f"mode growing towards the {self.grows_towards} at "
                f"{self.spatial_rate_per_m:.4f} 1/m; ring (Bloch) onset "
                f"{self.bloch_speed_kmh:.2f} km/h")

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            Every field but ``pinch_z``, ``bloch_phase_rad`` and the cell, then ``message``.
        """
        return result_dict(self, (*field_keys(self, omit=("pinch_z", "bloch_phase_rad", "cell")),
                                  "message"))


# ---------------------------------------------------------------------------- Bloch
def _bloch_eigenvalues(cell: UnitCell, speed: float, theta: np.ndarray) -> np.ndarray:
    """Eigenvalues (1/s), shape ``(len(theta), 18)``, of the Bloch problem at ``speed`` m/s."""
    b = cell.blocks
    z = np.exp(1j * np.asarray(theta, dtype=float))[:, None, None]

    def sym(key):
        return b[key][0][None] / z + b[key][1][None] + b[key][2][None] * z

    n = b["M"][1].shape[0]
    mi = np.linalg.inv(sym("M"))
    damp = sym("C0") + sym("C1") / speed + sym("C2") * speed
    a = np.zeros((len(z), 2 * n, 2 * n), complex)
    a[:, :n, n:] = np.eye(n)
    a[:, n:, :n] = -mi @ sym("K0")
    a[:, n:, n:] = -mi @ damp
    return np.linalg.eigvals(a)


def _bloch_abscissa(cell: UnitCell, speed: float, theta_tol: float = 1e-7,
                    n_theta: int = 0) -> tuple[float, float, float]:
    """``max over theta`` of the largest real part (1/s) at ``speed`` (m/s), its frequency
    (rad/s, >= 0) and theta (rad): grid maximum refined by a bounded scalar maximisation to
    ``theta_tol`` (rad) from a grid of ``n_theta`` points (default ``_N_THETA``)."""
    from scipy.optimize import minimize_scalar

    grid = np.linspace(0.0, np.pi, n_theta or _N_THETA)
    lam = _bloch_eigenvalues(cell, speed, grid)
    i = int(np.argmax(lam.real.max(axis=1)))
    h = grid[1] - grid[0]

    def neg(th):
        return -float(_bloch_eigenvalues(cell, speed, [th]).real.max())

    opt = minimize_scalar(neg, bounds=(max(0.0, grid[i] - h), min(np.pi, grid[i] + h)),
                          method="bounded", options={"xatol": theta_tol})
    th = float(opt.x) if -opt.fun >= lam.real.max() else float(grid[i])
    top = _bloch_eigenvalues(cell, speed, [th])[0]
    k = int(np.argmax(top.real))
    return float(top[k].real), abs(float(top[k].imag)), th


def _bloch_onset(cell: UnitCell, vmin_kmh: float, vmax_kmh: float, step_kmh: float,
                 tol_kmh: float = 1e-5):
    """First speed (km/h) at which the ring becomes unstable, its frequency (rad/s) and theta;
    None when it is stable throughout. The scan uses the grid maximum over theta (a lower
    bound of the true one), Brent's method the refined one; an instability window narrower
    than the scan step is not seen. ``tol_kmh``: tolerance of the onset speed (the theta
    refinement is scaled with it)."""
    from scipy.optimize import brentq

    # a rough onset (the tracker's start) does not need the fine theta grid either: the
    # refined maximum (Brent's function) is exact whatever the grid, the grid only places it
    grid = np.linspace(0.0, np.pi, _N_THETA if tol_kmh <= 0.01 else _N_THETA_ROUGH)

    def coarse(vk):
        return float(_bloch_eigenvalues(cell, vk * KMH, grid).real.max())

    theta_tol = min(1e-7 * tol_kmh / 1e-5, 1e-3)

    def fine(vk):
        return _bloch_abscissa(cell, vk * KMH, theta_tol, grid.size)[0]

    speeds = np.append(np.arange(vmin_kmh, vmax_kmh, step_kmh), vmax_kmh)
    if fine(speeds[0]) > 0:
        raise ValueError(f"the ring is already unstable at {vmin_kmh:g} km/h; lower vmin_kmh")
    for i in range(1, len(speeds)):
        if coarse(speeds[i]) > 0:
            lo = speeds[i - 1]
            # The grid may have missed the top at lo: step back until the refined value is
            # negative there too.
            j = i - 1
            while fine(lo) > 0:
                j -= 1
                lo = speeds[j]
            v = brentq(fine, lo, speeds[i], xtol=tol_kmh)
            _, w, th = _bloch_abscissa(cell, v * KMH, theta_tol, grid.size)
            return float(v), w, th
    return None


# ---------------------------------------------------------------------------- pinch point
def _z_roots(cell: UnitCell, s: complex, speed: float) -> tuple[np.ndarray, int]:
    """Non-zero finite roots of ``det Q(s, z) = 0`` sorted by modulus, and ``p``, the number of
    them inside the middle (``p = n - number of zero roots``)."""
    import scipy.linalg as sla

    qm, q0, qp = cell.q_blocks(s, speed)
    n = q0.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-qm, -q0]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), qp]])
    alpha, beta = sla.eig(a, b, right=False, homogeneous_eigvals=True, check_finite=False)
    scale_a, scale_b = np.abs(alpha).max(), np.abs(beta).max()
    zero = np.abs(alpha) <= 1e-12 * scale_a
    inf = np.abs(beta) <= 1e-12 * scale_b
    keep = ~zero & ~inf
    z = alpha[keep] / beta[keep]
    z = z[np.argsort(np.abs(z))]
    return z, n - int(zero.sum())


def _middle_pair(cell: UnitCell, s: complex, speed: float) -> tuple[complex, complex]:
    z, p = _z_roots(cell, s, speed)
    if p < 1 or p >= len(z):
        raise ValueError(f"no middle pair of roots (p = {p} of {len(z)})")
    return complex(z[p - 1]), complex(z[p])


def _pinch_residual(cell: UnitCell, w: float, speed: float) -> complex:
    a, b = _middle_pair(cell, 1j * w, speed)
    return (a - b) ** 2 / (a * b)


def _gap(cell: UnitCell, w: float, speed: float) -> float:
    a, b = _middle_pair(cell, 1j * w, speed)
    return float(np.log(abs(b)) - np.log(abs(a)))


def _pinch_newton(cell: UnitCell, w: float, v: float):
    """Newton on ``(omega, V)`` (rad/s, m/s) for ``F(i omega, V) = 0``; finite-difference
    Jacobian (central, relative step 1e-6). Returns ``(w, v, iterations)`` or raises."""
    for it in range(1, _PINCH_ITER + 1):
        f = _pinch_residual(cell, w, v)
        hw, hv = 1e-6 * w, 1e-6 * v
        fw = (_pinch_residual(cell, w + hw, v) - _pinch_residual(cell, w - hw, v)) / (2 * hw)
        fv = (_pinch_residual(cell, w, v + hv) - _pinch_residual(cell, w, v - hv)) / (2 * hv)
        jac = np.array([[fw.real, fv.real], [fw.imag, fv.imag]])
        dw, dv = np.linalg.solve(jac, [-f.real, -f.imag])
        # Keep the iterate physical: at most 30 % change per step.
        lim = max(abs(dw) / (0.3 * w), abs(dv) / (0.3 * v), 1.0)
        w, v = w + dw / lim, v + dv / lim
        if not (np.isfinite(w) and np.isfinite(v)) or w <= 0 or v <= 0:
            break
        if abs(dv) < 1e-9 * v and abs(dw) < 1e-9 * w:
            return w, v, it
    raise RuntimeError("the pinch-point Newton iteration did not converge from the Bloch onset")


def long_train_limit(params=None, model: str = "II", *, vmin_kmh: float = 20.0,
                     vmax_kmh: float = 600.0, check: bool = True,
                     options=None, bloch_tol_kmh: float = 1e-5) -> LongTrainLimit:
    """Critical speed of an arbitrarily long articulated train (absolute-instability onset).

    Parameters
    ----------
    params : Parameters, optional
        Parameter set (default: the baseline). Per-element overrides that break the
        periodicity of the inner cells raise ``ValueError``.
    model : {"II", "I"}
        Consist type the cell is read from (the inner cells of both are the same).
    vmin_kmh, vmax_kmh : float
        Speed range (km/h) scanned for the ring's instability onset.
    check : bool
        Run step 3 of the module description (the gap of the two middle roots on the
        imaginary axis at speeds between the Bloch onset and the answer; ~60 ms).
    options : LateralOptions or Mapping, optional
        Lateral model options of the cell (:func:`unit_cell`), e.g.
        ``{"gyroscopic": "report"}``.
    bloch_tol_kmh : float
        Tolerance (km/h) of the Bloch (ring) onset, which is reported beside the answer and
        starts the pinch-point iteration; the answer itself is converged to the pinch point
        whatever this is (the long-consist tracker passes 0.5 km/h, which saves ~60 % of
        the limit's time: only the start matters there).

    Returns
    -------
    LongTrainLimit
        Speeds in km/h, frequencies in Hz, the spatial rate in 1/m.

    Raises
    ------
    ValueError
        For a non-periodic consist, or a ring already unstable at ``vmin_kmh``.
    RuntimeError
        When the pinch-point Newton iteration does not converge.
    """
    if not (np.isfinite(vmin_kmh) and np.isfinite(vmax_kmh) and 0 < vmin_kmh < vmax_kmh):
        raise ValueError(f"need 0 < vmin_kmh < vmax_kmh, got {vmin_kmh!r}, {vmax_kmh!r}")
    if not (np.isfinite(bloch_tol_kmh) and 0 < bloch_tol_kmh <= 5.0):
        raise ValueError(f"need 0 < bloch_tol_kmh <= 5, got {bloch_tol_kmh!r}")
    cell = unit_cell(params, model, options=options)
    onset = _bloch_onset(cell, vmin_kmh, vmax_kmh, _BLOCH_STEP, bloch_tol_kmh)
    if onset is None:
        return LongTrainLimit(None, None, None, None, None, None, None, None, None,
                              cell.length_m, 0, None, True, cell)
    vb, wb, thb = onset
    w, v, iters = _pinch_newton(cell, wb, vb * KMH)
    za, zb = _middle_pair(cell, 1j * w, v)
    z = 0.5 * (za + zb)
    rate = float(np.log(abs(z)) / cell.length_m)
    gap_min, ok = None, True
    if check:
        speeds = np.linspace(vb, v / KMH, _CHECK_SPEEDS + 1)[:-1]
        speeds = np.append(speeds, v / KMH - 0.05)  # just below the answer too
        freqs = np.linspace(0.02, 2.5, _CHECK_FREQS) * w
        gap_min = min(_gap(cell, f, vk * KMH) for vk in speeds for f in freqs)
        ok = gap_min > 0
    return LongTrainLimit(
        speed_kmh=float(v / KMH), frequency_hz=float(w / (2 * np.pi)),
        spatial_rate_per_m=abs(rate),
        grows_towards="rear" if rate > 0 else "front", phase_per_cell_rad=float(np.angle(z)),
        pinch_z=complex(z), bloch_speed_kmh=float(vb), bloch_frequency_hz=float(wb / (2 * np.pi)),
        bloch_phase_rad=thb, cell_length_m=cell.length_m, iterations=iters,
        gbz_gap_min=None if gap_min is None else float(gap_min), gbz_checked=bool(ok), cell=cell)
