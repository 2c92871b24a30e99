"""Generic linear assembly of second-order models from elements.

Every model of articss is assembled the same way: generalised coordinates with labels, bodies
whose motions are *rows* (sparse linear combinations of coordinates), and elements that add
``k * J_f^T J`` to a stiffness-like matrix and ``c * J_f^T J`` to a damping-like matrix, where
``J`` is the element's deflection row and ``J_f`` the row on which its force does work
(``J_f = J`` for every ordinary spring or damper, which keeps the matrices symmetric).

Speed enters in canonical form so that sweeps over speed never re-assemble::

    M q'' + (C0 + C1/V + C2 V) q' + (K0 + K1 V) q = 0

(creep damping is ``C1/V``; the gyroscopic term ``C2 V``). The lateral and vertical models
use :class:`Assembler`; analyses only see the resulting matrices.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

__all__ = ["Row", "row", "combine", "Assembler", "TERMS", "CanonicalMatrices", "Element"]

#: A sparse linear combination of coordinates: ``{dof index: coefficient}``.
Row = dict

#: Matrix names an element may contribute to.
TERMS = ("M", "C0", "C1", "C2", "K0", "K1")


def row(*pairs) -> Row:
    """Build a row from ``(index, coefficient)`` pairs (repeated indices add).

    Parameters
    ----------
    *pairs : tuple of (int, float)

    Returns
    -------
    dict
    """
    out: Row = {}
    for idx, coef in pairs:
        if coef != 0.0:
            out[idx] = out.get(idx, 0.0) + coef
    return out


def combine(*terms) -> Row:
    """Linear combination ``sum(c_i * row_i)`` of rows, given as ``(c_i, row_i)`` pairs.

    Parameters
    ----------
    *terms : tuple of (float, dict)

    Returns
    -------
    dict
    """
    out: Row = {}
    for coef, r in terms:
        if coef == 0.0:
            continue
        for idx, val in r.items():
            out[idx] = out.get(idx, 0.0) + coef * val
    return {k: v for k, v in out.items() if v != 0.0}


@dataclass(frozen=True)
class Element:
    """One element of an assembly, as recorded for models built from the same elements.

    The linear matrices hold the element as ``k J_f^T J`` and ``c J_f^T J``; the record keeps
    what a nonlinear evaluation of the same element needs (:mod:`articss.nonlinear`): its
    rows, coefficients and the parameter keys they came from.

    Attributes
    ----------
    kind : str
        Element kind (``"primary_lateral"``, ``"secondary_yaw"``, ``"wheel_rail"`` ...).
    name : str
        Element name, unique within its kind (``"truck3.ws1"``, ``"truck3.yaw_front"``).
    rows : Mapping[str, dict]
        Named rows over the coordinates and base coordinates (indices at or above ``n`` are
        base columns): ``"deflection"`` and ``"force"`` for a spring-damper; the wheelset's
        ``"y"``, ``"yaw"``, ``"roll"``, ``"rel"`` for a wheel-rail element.
    values : Mapping[str, float]
        Coefficients as assembled: ``"k"``, ``"c"`` of a spring-damper (SI of its row); the
        parameter values of a wheel-rail element.
    keys : Mapping[str, str]
        Parameter key each coefficient came from (``{"k": "k_py", "c": "c_py"}``).
    scale : float
        ``k`` and ``c`` are ``scale`` times the parameter values (two axle boxes: 2;
        a pair of vertical springs at ``+-b`` acting on a roll: ``2 b^2``).
    wheelset : int or None
        Index (0-based, consist order) of the wheelset whose kinematic roll the deflection
        row contains with coefficient ``roll_coef``, for models whose roll is not linear.
    roll_coef : float
        That coefficient (0 when there is none).
    """

    kind: str
    name: str
    rows: Mapping[str, dict]
    values: Mapping[str, float]
    keys: Mapping[str, str] = field(default_factory=dict)
    scale: float = 1.0
    wheelset: int | None = None
    roll_coef: float = 0.0


class Assembler:
    """Accumulates element contributions into sparse matrices.

    Parameters
    ----------
    labels : sequence of str
        Coordinate labels, in matrix order; each must be unique.
    base_labels : sequence of str, optional
        Prescribed motions (a moving base, e.g. the track under each wheelset). Rows may
        contain them like coordinates; their columns form the input matrices
        (:meth:`base_matrix`), and the forces elements exert on them (the reactions on the
        base) are dropped.
    """

    def __init__(self, labels: Sequence[str], base_labels: Sequence[str] = ()):
        self.labels = tuple(labels)
        self.base_labels = tuple(base_labels)
        every = self.labels + self.base_labels
        if len(set(every)) != len(every):
            raise ValueError("coordinate labels must be unique")
        self.index = {name: i for i, name in enumerate(every)}
        self.n = len(self.labels)
        self.n_base = len(self.base_labels)
        self._coo: dict[str, tuple[list, list, list]] = {t: ([], [], []) for t in TERMS}
        self._inputs: dict[str, Row] = {}
        #: Recorded elements (:class:`Element`), in assembly order.
        self.elements: list[Element] = []

    def dof(self, label: str) -> Row:
        """Unit row of the coordinate ``label``.

        Parameters
        ----------
        label : str
            Coordinate label, one of :attr:`labels`.

        Returns
        -------
        dict
            ``{index of label: 1.0}``.
        """
        return {self.index[label]: 1.0}

    def add(self, term: str, value: float, j: Row, j_force: Row | None = None) -> None:
        """Add ``value * j_force^T j`` to matrix ``term``.

        Parameters
        ----------
        term : str
            One of ``TERMS``.
        value : float
            Stiffness, damping or inertia of the element.
        j : dict
            Deflection (or velocity, or acceleration) row.
        j_force : dict, optional
            Row on which the element's force does virtual work; default ``j``.
        """
        if value == 0.0:
            return
        jf = j if j_force is None else j_force
        rows, cols, vals = self._coo[term]
        for a, ca in jf.items():
            for b, cb in j.items():
                rows.append(a)
                cols.append(b)
                vals.append(value * ca * cb)

    def add_entry(self, term: str, i: int, j: int, value: float) -> None:
        """Add a single entry (for non-symmetric terms such as creep coupling).

        Parameters
        ----------
        term : str
            One of ``TERMS``.
        i, j : int
            Row and column (coordinate indices).
        value : float
            Entry added to ``term[i, j]`` (unit of that matrix; nothing is added for 0).
        """
        if value != 0.0:
            rows, cols, vals = self._coo[term]
            rows.append(i)
            cols.append(j)
            vals.append(value)

    def mass(self, value: float, j: Row) -> None:
        """Add a body's inertia ``value`` moving with row ``j`` (kinetic energy ½ m (j q')²).

        Parameters
        ----------
        value : float
            Mass (kg) or moment of inertia (kg m²) of the body in the motion ``j``.
        j : dict
            Row of the body's motion (displacement or rotation in terms of the coordinates).
        """
        self.add("M", value, j)

    def spring(self, k: float, c: float, j: Row, j_force: Row | None = None, *,
               record: Mapping | None = None) -> None:
        """Add a parallel spring ``k`` and damper ``c`` acting on deflection row ``j``.

        Parameters
        ----------
        k : float
            Stiffness, N/m (N m/rad for a rotational element), added to ``K0``.
        c : float
            Damping, N s/m (N m s/rad for a rotational element), added to ``C0``.
        j : dict
            Deflection row of the element.
        j_force : dict, optional
            Row on which the element's force does virtual work; default ``j``.
        record : mapping, optional
            Record the element (:meth:`record`): ``kind``, ``name`` and optionally ``keys``,
            ``scale``, ``wheelset``, ``roll_coef`` (the matrices do not depend on it).
        """
        self.add("K0", k, j, j_force)
        self.add("C0", c, j, j_force)
        if record is not None:
            rec = dict(record)
            self.record(Element(rows={"deflection": dict(j),
                                      "force": dict(j if j_force is None else j_force)},
                                values={"k": float(k), "c": float(c)}, **rec))

    def record(self, element: Element) -> None:
        """Keep an element's description for models built from the same elements.

        Parameters
        ----------
        element : Element
            The record; its contribution to the matrices is added separately.
        """
        self.elements.append(element)

    def force_input(self, name: str, j_force: Row) -> None:
        """Declare an input (a force pair) doing work on row ``j_force``.

        Parameters
        ----------
        name : str
            Input name, unique (a column of :meth:`input_matrix`).
        j_force : dict
            Row on which a unit input (1 N, or 1 N m for a moment) does virtual work.
        """
        if name in self._inputs:
            raise ValueError(f"input {name!r} declared twice")
        self._inputs[name] = dict(j_force)

    def sparse(self, term: str) -> sp.csr_matrix:
        """Assembled matrix ``term`` as a CSR sparse matrix (duplicates summed).

        Parameters
        ----------
        term : str
            One of ``TERMS``.

        Returns
        -------
        scipy.sparse.csr_matrix
            ``n x n``.
        """
        if self.n_base:
            return self._full(term)[:self.n, :self.n].tocsr()
        rows, cols, vals = self._coo[term]
        return sp.csr_matrix((vals, (rows, cols)), shape=(self.n, self.n))

    def _full(self, term: str) -> sp.csr_matrix:
        """Matrix ``term`` over the coordinates and the base coordinates (duplicates summed)."""
        rows, cols, vals = self._coo[term]
        return sp.csr_matrix((vals, (rows, cols)), shape=(self.n + self.n_base,) * 2)

    def base_matrix(self, term: str) -> np.ndarray:
        """Coupling ``n x n_base`` of the coordinates' equations to the prescribed motions.

        Parameters
        ----------
        term : str
            One of ``TERMS``.

        Returns
        -------
        numpy.ndarray
            The columns of matrix ``term`` that belong to the base coordinates: with
            ``q_b`` the prescribed motions, the equations hold ``... + X_qb q_b`` on the left,
            so the input matrices are ``-X_qb`` (e.g. ``E = -base_matrix("K0")``).
        """
        return self._full(term)[:self.n, self.n:].toarray()

    def dense(self, term: str) -> np.ndarray:
        """Assembled matrix ``term`` as a dense array.

        Parameters
        ----------
        term : str
            One of ``TERMS``.

        Returns
        -------
        numpy.ndarray
            ``n x n``.
        """
        return self.sparse(term).toarray()

    def input_matrix(self) -> tuple[tuple[str, ...], np.ndarray]:
        """Names and ``n x m`` generalised-force matrix of the declared inputs.

        Returns
        -------
        names : tuple of str
            The ``m`` inputs, in declaration order.
        B : scipy.sparse.csr_matrix
            ``n x m``; column ``k`` holds the generalised forces of a unit input ``k``.
        """
        names = tuple(self._inputs)
        rows, cols, vals = [], [], []
        for k, name in enumerate(names):
            for i, c in self._inputs[name].items():
                if i < self.n:
                    rows.append(i)
                    cols.append(k)
                    vals.append(c)
        # sparse (one input per truck: dense would grow as n^2), duplicates summed
        B = sp.csr_matrix((vals, (rows, cols)), shape=(self.n, len(names)))
        return names, B


def check_finite(matrices: Mapping[str, np.ndarray] | Iterable[np.ndarray]) -> None:
    """Raise ValueError if any assembled matrix holds NaN or inf (a bad parameter slipped in)."""
    items = matrices.items() if isinstance(matrices, Mapping) else enumerate(matrices)
    for name, m in items:
        data = m.data if sp.issparse(m) else np.asarray(m)
        if not np.all(np.isfinite(data)):
            raise ValueError(f"assembled matrix {name} is not finite")


class CanonicalMatrices:
    """The canonical matrices ``M, K0, C0, C1, C2`` of one model, dense or sparse as given.

    Sparse matrices stay sparse (a 1000-car model is 9000 x 9000: a dense form is made only
    when asked for, after :func:`articss.checks.check_dense_fits`); dense ones are checked as
    they come. :class:`articss.models.base.SecondOrderModel` holds one.

    Parameters
    ----------
    n : int
        Number of coordinates.
    given : mapping
        ``{"M", "K0", "C0", "C1", "C2"}`` -> array_like, sparse matrix or None (zero).
    sparse : mapping, optional
        Sparse forms of the same matrices if the caller has them.

    Attributes
    ----------
    speed_dependent : bool
        True if ``C1`` or ``C2`` is non-zero.
    """

    def __init__(self, n: int, given: Mapping, sparse: Mapping | None = None):
        mats = {t: self._checked(n, given.get(t), t) for t in ("M", "K0", "C0", "C1", "C2")}
        self.n = n
        self._dense = {t: a for t, a in mats.items() if not sp.issparse(a)}
        if sparse is not None:
            self._sparse = {t: sp.csr_matrix(sparse[t]) for t in mats}
        elif len(self._dense) < len(mats):
            self._sparse = {t: (a if sp.issparse(a) else sp.csr_matrix(a))
                            for t, a in mats.items()}
        else:
            self._sparse = None
        self.speed_dependent = bool(
            any((a.nnz if sp.issparse(a) else np.count_nonzero(a)) for a in
                (mats["C1"], mats["C2"])))

    @staticmethod
    def _checked(n: int, x, what: str):
        if x is None:
            return sp.csr_matrix((n, n))
        if sp.issparse(x):
            a = sp.csr_matrix(x, dtype=float)
            finite = np.all(np.isfinite(a.data))
        else:
            a = np.asarray(x, dtype=float)
            finite = np.all(np.isfinite(a))
        if a.shape != (n, n):
            raise ValueError(f"{what} must be {n} x {n}, got {a.shape}")
        if not finite:
            raise ValueError(f"{what} has non-finite entries")
        return a

    def dense(self, term: str) -> np.ndarray:
        """One matrix, dense (made from the sparse form on first use).

        Parameters
        ----------
        term : {"M", "K0", "C0", "C1", "C2"}
            The matrix.

        Returns
        -------
        numpy.ndarray
        """
        from ..checks import check_dense_fits

        if term not in self._dense:
            check_dense_fits(self.n, self.n, f"dense matrix {term} of a {self.n}-coordinate "
                             "model")
            self._dense[term] = self._sparse[term].toarray()
        return self._dense[term]

    def sparse(self) -> dict:
        """Every matrix as a scipy CSR matrix (made from the dense forms on first use).

        Returns
        -------
        dict of str -> scipy.sparse.csr_matrix
            Keys ``"M", "K0", "C0", "C1", "C2"``.
        """
        if self._sparse is None:
            self._sparse = {t: sp.csr_matrix(self._dense[t]) for t in self._dense}
        return dict(self._sparse)

