"""Speed locus: eigenvalues of a model over forward speed, tracked branch by branch.

``speed_locus(model, speeds)`` is the speed analogue of python-control's root locus: the
locus parameter is the forward speed instead of a loop gain. The result is a
:class:`SpeedLocus`, itself a :class:`control.PoleZeroData` with the speeds as the
``gains`` (so ``control.pole_zero_plot(sl)`` draws it); :meth:`SpeedLocus.plot`
(:func:`articss.plotting.speed_locus_plot`) draws with :func:`control.pole_zero_plot`,
forwards its keywords and returns its :class:`control.ControlPlot`.

Branches are followed from one speed to the next by an optimal assignment
(:func:`scipy.optimize.linear_sum_assignment`) on a cost that combines the distance to the
predicted eigenvalue and the eigenvector overlap. Sorting by frequency or damping is not
enough: hunting branches cross the suspension branches as speed rises, and a sorted list
would silently swap modes at every crossing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import control
import numpy as np
from scipy.optimize import linear_sum_assignment

from ..checks import KMH, warn_if_kmh
from ..models.speed_families import as_speed_model
from ..parallel import blas_limits
from ..plotting.stability import damping_plot, speed_locus_plot
from ..results import result_dict
from .scaling import warn_if_ill_conditioned

__all__ = ["Crossing", "LeastDamped", "SpeedLocus", "speed_locus", "track_branches"]


@dataclass(frozen=True)
class Crossing:
    """A branch crossing the imaginary axis between two speeds of the locus grid.

    Attributes
    ----------
    speed : float
        Crossing speed (m/s), linear interpolation of the real part between grid speeds.
    eigenvalue : complex
        Interpolated eigenvalue at the crossing (1/s).
    branch : int
        Branch index (column of :attr:`SpeedLocus.eigenvalues`).
    destabilising : bool
        True when the real part goes from negative to positive with increasing speed.
    """

    speed: float
    eigenvalue: complex
    branch: int
    destabilising: bool

    @property
    def speed_kmh(self) -> float:
        """Crossing speed (km/h)."""
        return self.speed / KMH

    @property
    def frequency_hz(self) -> float:
        """Frequency of the crossing branch, ``|Im(lambda)| / 2 pi`` (Hz)."""
        return abs(self.eigenvalue.imag) / (2 * np.pi)

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``speed_kmh``, ``frequency_hz``, ``branch``, ``destabilising``.
        """
        return result_dict(self, ("speed_kmh", "frequency_hz", "branch", "destabilising"))


@dataclass(frozen=True)
class LeastDamped:
    """Frequency and damping ratio of the least damped branches versus speed.

    Attributes
    ----------
    speeds : numpy.ndarray
        ``(n_speeds,)`` m/s.
    branches : tuple of int
        Branch indices, least damped (smallest minimum damping ratio over speed) first.
    frequency_hz : numpy.ndarray
        ``(n_speeds, k)`` damped natural frequency ``|Im(lambda)| / 2 pi`` (Hz).
    damping_ratio : numpy.ndarray
        ``(n_speeds, k)`` ``-Re(lambda)/|lambda|`` (-); negative where unstable.
    """

    speeds: np.ndarray
    branches: tuple[int, ...]
    frequency_hz: np.ndarray
    damping_ratio: np.ndarray

    @property
    def speeds_kmh(self) -> np.ndarray:
        """Speeds (km/h)."""
        return self.speeds / KMH


@dataclass(frozen=True)
class SpeedLocus(control.PoleZeroData):
    """Eigenvalues over speed, one column per continuously tracked branch.

    A :class:`control.PoleZeroData` (python-control's root-locus data object) with the
    speeds as its ``gains``: ``loci`` are :attr:`eigenvalues`, ``poles`` the eigenvalues at
    the lowest speed (where the locus starts, as a root locus starts at the open-loop poles),
    no ``zeros``, ``sysname`` the :attr:`name`. So ``control.pole_zero_plot(sl)``,
    ``control.pole_zero_plot([sl1, sl2])`` and ``control.root_locus_plot(sl)`` draw it, and
    :meth:`to_pole_zero_data` / :meth:`from_pole_zero_data` convert both ways without loss.

    Attributes
    ----------
    speeds : numpy.ndarray
        ``(n_speeds,)`` forward speeds (m/s), increasing.
    eigenvalues : numpy.ndarray
        ``(n_speeds, n_states)`` complex (1/s); column ``j`` is branch ``j`` followed
        continuously across speeds (both members of each conjugate pair are kept).
    crossings : tuple of Crossing
        Every imaginary-axis crossing on the grid, by increasing speed (upper-half-plane
        member of each conjugate pair only).
    name : str
        Name of the model (used in plot titles).
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray = field(repr=False)
    crossings: tuple[Crossing, ...]
    name: str = "model"

    #: Continuous time, and no system to recompute the locus from (python-control's
    #: interactive gain picking needs a transfer function of the gain).
    dt = None
    sys = None

    @property
    def gains(self) -> np.ndarray:
        """python-control's locus parameter: the speeds (m/s)."""
        return self.speeds

    @property
    def loci(self) -> np.ndarray:
        """python-control's ``(n_gains, n)`` loci: :attr:`eigenvalues` (1/s)."""
        return self.eigenvalues

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues at the lowest speed (1/s): where each branch starts."""
        return self.eigenvalues[0]

    @property
    def zeros(self) -> np.ndarray:
        """No zeros (an eigenvalue locus)."""
        return np.array([], dtype=complex)

    @property
    def sysname(self) -> str:
        """python-control's system name: :attr:`name`."""
        return self.name

    def to_pole_zero_data(self) -> control.PoleZeroData:
        """A plain :class:`control.PoleZeroData` copy (gains = speeds in m/s).

        Returns
        -------
        control.PoleZeroData
            ``loci`` the branch-ordered eigenvalues (not re-sorted), ``poles`` those at the
            lowest speed, ``sysname`` the name; :meth:`from_pole_zero_data` gives back this
            locus.

        See Also
        --------
        control.PoleZeroData, control.pole_zero_plot
        """
        return control.PoleZeroData(self.poles.copy(), self.zeros, gains=self.speeds.copy(),
                                    loci=self.eigenvalues.copy(), sysname=self.name,
                                    sort_loci=False)

    @classmethod
    def from_pole_zero_data(cls, data, tol: float = 1e-7) -> SpeedLocus:
        """A speed locus from a :class:`control.PoleZeroData` whose gains are speeds (m/s).

        Parameters
        ----------
        data : control.PoleZeroData
            With ``gains`` (increasing speeds, m/s, > 0) and ``loci`` ``(n_gains, n)``.
        tol : float
            As :func:`speed_locus` (1/s), for the crossings.

        Returns
        -------
        SpeedLocus
        """
        v = np.asarray(data.gains, dtype=float).ravel()
        lam = None if data.loci is None else np.asarray(data.loci, dtype=complex)
        if lam is None or lam.ndim != 2 or lam.shape[0] != v.size or v.size < 2 or \
                np.any(v <= 0) or np.any(np.diff(v) <= 0):
            raise ValueError("from_pole_zero_data: gains must be >= 2 increasing speeds (m/s) "
                             "and loci an (n_gains, n) array")
        return cls(v, lam, _crossings(v, lam, tol), str(data.sysname or "model"))

    @property
    def speeds_kmh(self) -> np.ndarray:
        """Speeds (km/h)."""
        return self.speeds / KMH

    @property
    def critical(self) -> Crossing | None:
        """The lowest-speed destabilising crossing (``None`` if stable over the grid)."""
        for c in self.crossings:
            if c.destabilising:
                return c
        return None

    def spectral_abscissa(self) -> np.ndarray:
        """Largest real part at each speed.

        Returns
        -------
        numpy.ndarray
            ``(n_speeds,)``, 1/s; positive where the model is unstable.
        """
        return self.eigenvalues.real.max(axis=1)

    def upper_branches(self) -> np.ndarray:
        """Branch indices lying (on average) in the upper half plane, plus real branches.

        Returns
        -------
        numpy.ndarray
            Column indices of :attr:`eigenvalues`: one member of each conjugate pair.
        """
        im = self.eigenvalues.imag.mean(axis=0)
        return np.flatnonzero(im >= 0)

    def least_damped(self, k: int = 4, min_frequency_hz: float = 0.0) -> LeastDamped:
        """The ``k`` least damped oscillatory branches.

        Parameters
        ----------
        k : int
            Number of branches, >= 1.
        min_frequency_hz : float
            Ignore branches whose frequency stays below this (Hz) at every speed (e.g. to
            leave out the zero-frequency rigid-body and creep modes).

        Returns
        -------
        LeastDamped
            Branches ranked by their smallest damping ratio over the speeds.
        """
        if int(k) < 1:
            raise ValueError(f"k must be >= 1, got {k!r}")
        lam = self.eigenvalues
        mag = np.abs(lam)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(mag > 0, -lam.real / mag, 1.0)
        freq = np.abs(lam.imag) / (2 * np.pi)
        cand = [j for j in self.upper_branches() if freq[:, j].max() > max(min_frequency_hz, 1e-9)]
        cand.sort(key=lambda j: zeta[:, j].min())
        sel = tuple(int(j) for j in cand[: int(k)])
        return LeastDamped(self.speeds, sel, freq[:, list(sel)], zeta[:, list(sel)])

    def plot(self, k: int | None = 8, label_speeds_kmh=None, ax=None, title=None,
             xlim=None, ylim=None, **kwargs):
        """Speed locus in the complex plane: :func:`articss.plotting.speed_locus_plot`.

        Parameters
        ----------
        k : int or None
            Draw the ``k`` least damped branches (default 8); ``None`` draws all of them.
        label_speeds_kmh : sequence of float, optional
            Speeds (km/h) at which to mark and label each drawn branch.
        ax : matplotlib.axes.Axes, optional
            Axes to draw on (several loci on one axes share it).
        title : str, optional
            Axes title.
        xlim, ylim : (float, float), optional
            Axis limits (1/s, rad/s).
        **kwargs
            :func:`control.pole_zero_plot` keywords and ``label``, ``legend_loc``,
            ``show_legend`` (see :func:`~articss.plotting.speed_locus_plot`).

        Returns
        -------
        control.ControlPlot
            ``cplt.lines[0, 2]`` are the branch lines.

        See Also
        --------
        articss.plotting.speed_locus_plot, control.pole_zero_plot
        """
        return speed_locus_plot(self, k, label_speeds_kmh, ax, title, xlim, ylim, **kwargs)

    def plot_damping(self, k: int = 4, min_frequency_hz: float = 0.1, axes=None):
        """Damping ratio and frequency over speed: :func:`articss.plotting.damping_plot`.

        Parameters
        ----------
        k : int
            Number of branches.
        min_frequency_hz : float
            See :meth:`least_damped` (Hz).
        axes : sequence of two matplotlib.axes.Axes, optional
            Axes for the damping ratio and the frequency.

        Returns
        -------
        control.ControlPlot
            Axes ``[[damping_ax], [frequency_ax]]``, speed in km/h on the x axes.

        See Also
        --------
        articss.plotting.damping_plot, control.damp
        """
        return damping_plot(self, k, min_frequency_hz, axes)

    def to_dict(self) -> dict:
        """JSON-ready summary: speeds (km/h), spectral abscissa, crossings.

        Returns
        -------
        dict
            ``speeds_kmh``, ``spectral_abscissa`` (1/s per speed) and ``crossings``
            (:meth:`Crossing.to_dict` each).
        """
        return result_dict(self, ("speeds_kmh", "spectral_abscissa", "crossings"))


def _state_matrix_fn(model):
    """``A(V)`` and the title of any model of the protocol (:mod:`articss.models.base`) or
    family."""
    model = as_speed_model(model)
    warn_if_ill_conditioned(model, "speed_locus")
    consist = model.consist
    name = model.name or (consist.describe() if consist is not None else type(model).__name__)
    return model.first_order().A, name


def track_branches(eigenvalues, eigenvectors=None, weight: float = 1.0) -> np.ndarray:
    """Reorder eigenvalues (and vectors) into continuous branches over a parameter grid.

    At each step the eigenvalues of the previous step are extrapolated linearly (from the
    two previous steps) and matched to the new ones by a minimum-cost assignment with cost
    ``|lambda_pred - lambda_new| / (1 + |lambda_pred|) + weight * (1 - |v_prev^H v_new|)``
    (unit-norm eigenvectors).

    Parameters
    ----------
    eigenvalues : array_like
        ``(n_steps, n)`` complex, each row in any order.
    eigenvectors : array_like, optional
        ``(n_steps, m, n)`` matching right eigenvectors (columns). Without them only the
        eigenvalue distance is used.
    weight : float
        Weight of the eigenvector term (-).

    Returns
    -------
    numpy.ndarray
        ``(n_steps, n)`` integer permutation: ``eigenvalues[i, perm[i]]`` is branch-ordered.
    """
    lam = np.asarray(eigenvalues)
    ns, n = lam.shape
    perm = np.empty((ns, n), dtype=int)
    perm[0] = np.arange(n)
    vecs = None
    if eigenvectors is not None:
        vecs = np.asarray(eigenvectors)
        vecs = vecs / np.linalg.norm(vecs, axis=1, keepdims=True)
    for i in range(1, ns):
        prev = lam[i - 1, perm[i - 1]]
        pred = prev if i < 2 else 2 * prev - lam[i - 2, perm[i - 2]]
        new = lam[i]
        cost = np.abs(pred[:, None] - new[None, :]) / (1.0 + np.abs(pred)[:, None])
        if vecs is not None:
            overlap = np.abs(vecs[i - 1][:, perm[i - 1]].conj().T @ vecs[i])
            cost = cost + weight * (1.0 - overlap)
        _, cols = linear_sum_assignment(cost)
        perm[i] = cols
    return perm


def _crossings(speeds: np.ndarray, lam: np.ndarray, tol: float) -> tuple[Crossing, ...]:
    out = []
    re = lam.real
    for j in range(lam.shape[1]):
        if lam[:, j].imag.mean() < 0:
            continue  # report each conjugate pair once
        for i in range(len(speeds) - 1):
            a, b = re[i, j] - tol, re[i + 1, j] - tol
            if (a <= 0) != (b <= 0):
                t = a / (a - b)
                v = speeds[i] + t * (speeds[i + 1] - speeds[i])
                ev = lam[i, j] + t * (lam[i + 1, j] - lam[i, j])
                out.append(Crossing(float(v), complex(ev), j, bool(b > 0)))
    out.sort(key=lambda c: c.speed)
    return tuple(out)


def speed_locus(model, speeds, name: str | None = None, tol: float = 1e-7) -> SpeedLocus:
    """Eigenvalues of ``model`` over forward speed, tracked into continuous branches.

    For the lateral model (and closed-loop models from :func:`articss.design.closed_loop`)
    the state matrix is ``A(V) = A0 + A1/V + A2 V``. For a
    :class:`articss.models.vertical.VerticalModel`
    speed moves only the inputs (the wheelset delays), not the state matrix: its locus is a set
    of fixed points (useful only as a check, or to overlay on a lateral locus).

    Parameters
    ----------
    model : FirstOrderModel, Consist or callable
        Any model of the protocol, a speed family (:func:`articss.speed_family`) or a
        callable ``V (m/s) -> control.StateSpace`` (e.g. a loop closed with
        ``control.feedback``).
    speeds : array_like
        Forward speeds (m/s), > 0, increasing (a :class:`~articss.checks.SpeedUnitWarning`
        above 170 m/s: km/h?). Branch tracking needs steps small enough that
        eigenvalues move less than their spacing (50-100 points over 50-500 km/h suffice for
        the baseline lateral model).
    name : str, optional
        Name used in plot titles (default from the model).
    tol : float
        Real part (1/s) above which an eigenvalue counts as unstable (filters the rounding
        on exactly-zero eigenvalues).

    Returns
    -------
    SpeedLocus
    """
    v = np.asarray(speeds, dtype=float).ravel()
    if v.size < 2 or not np.all(np.isfinite(v)) or np.any(v <= 0) or np.any(np.diff(v) <= 0):
        raise ValueError("speeds must be at least two finite, increasing values > 0 (m/s)")
    warn_if_kmh(v, "speed_locus(speeds)")
    A_of, default_name = _state_matrix_fn(model)
    lams, vecs = [], []
    with blas_limits():
        for vi in v:
            lam, vec = np.linalg.eig(A_of(vi))
            lams.append(lam)
            vecs.append(vec)
    lams = np.array(lams)
    perm = track_branches(lams, np.array(vecs))
    tracked = np.take_along_axis(lams, perm, axis=1)
    if name is None:
        name = default_name
    return SpeedLocus(v, tracked, _crossings(v, tracked, tol), str(name))
