"""Nonlinear characteristics of the suspension elements, and their vectorised evaluation.

The linear lateral model records every spring-damper it assembles
(:meth:`articss.models.lateral.LateralModel.elements`: kind, name, deflection and force rows,
``k``, ``c``). The nonlinear consist evaluates the *same* elements; by default each one is the
linear element (force ``k d + c d'``), and a ``[nonlinear.<kind>]`` section of the parameter
file (or ``suspension=`` of :func:`articss.nonlinear_model`) replaces that by a characteristic
for every element of the kind, in the element's own units (m and N for lateral elements, rad
and N m for yaw and roll elements; the units of its ``k`` and ``c``):

======================  =================================================================
key                     meaning
======================  =================================================================
``clearance``           free play (m or rad) before a bump stop engages, per side
``bump_stiffness``      stiffness of the bump stop beyond the clearance, added to ``k``
``stiffness_curve``     ``[[d, F], ...]``: the spring force against deflection, replacing
                        ``k d``; piecewise linear through ``(0, 0)``, force not decreasing;
                        given for ``d >= 0`` only it is mirrored (odd); beyond the last point
                        the last slope continues
``damper_curve``        ``[[v, F], ...]``: the damper force against stroke rate, replacing
                        ``c v``; the same rules, force strictly increasing
``blow_off_velocity``   stroke rate beyond which the damper blows off (slope ``c`` below it)
``blow_off_damping``    damping beyond the blow-off velocity
``series_stiffness``    stiffness in series with the damper (a Maxwell element: one extra
                        state per element, the damper's own stroke)
``friction_force``      dry friction in parallel, ``F0 tanh(d'/v_e)`` (regularised)
``friction_velocity``   the regularisation ``v_e`` (default 0.01 m/s or rad/s)
======================  =================================================================

Kinds: :data:`KINDS`. Decisions and alternatives: ``docs/nonlinear.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..parameters import ParameterError, unknown_parameter

__all__ = ["KINDS", "KEYS", "DEFAULT_FRICTION_VELOCITY", "Characteristic", "characteristics",
           "Suspension", "RowOperator", "rows_matrix"]

#: Element kinds of the lateral model that take a characteristic.
KINDS = ("primary_lateral", "primary_yaw", "primary_roll", "secondary_lateral",
         "secondary_yaw", "secondary_roll", "intercar_yaw", "intercar_roll", "coupler_lateral",
         "coupler_yaw")

#: Keys of a ``[nonlinear.<kind>]`` section: (unit, meaning).
KEYS = {
    "clearance": ("m or rad", "free play before the bump stop, per side"),
    "bump_stiffness": ("N/m or N m/rad", "bump-stop stiffness beyond the clearance"),
    "stiffness_curve": ("[d, F] pairs", "spring force against deflection"),
    "damper_curve": ("[v, F] pairs", "damper force against stroke rate"),
    "blow_off_velocity": ("m/s or rad/s", "stroke rate at which the damper blows off"),
    "blow_off_damping": ("N s/m or N m s/rad", "damping beyond the blow-off velocity"),
    "series_stiffness": ("N/m or N m/rad", "stiffness in series with the damper"),
    "friction_force": ("N or N m", "dry friction force in parallel"),
    "friction_velocity": ("m/s or rad/s", "regularisation velocity of the dry friction"),
}

#: Regularisation velocity of dry friction (m/s or rad/s): ``F0 tanh(v / v_e)``. 0.01 m/s is a
#: hundredth of a typical yaw-damper stroke rate in hunting (0.05-0.1 m/s); the equivalent
#: viscous damping at rest is ``F0 / v_e``.
DEFAULT_FRICTION_VELOCITY = 0.01

# The curves are extended this far (in units of their own range) beyond their last point, at
# the last slope, so that np.interp never clamps.
_FAR = 1e3


@dataclass(frozen=True)
class Characteristic:
    """The nonlinear characteristic of one element kind (validated).

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    clearance, bump_stiffness : float
        Bump stop (0 stiffness: none).
    stiffness_curve, damper_curve : numpy.ndarray or None
        ``(m, 2)`` odd-extended curves through the origin (``[x, F]``), or None.
    blow_off_velocity, blow_off_damping : float or None
        Blow-off of the linear damper.
    series_stiffness : float or None
        Series stiffness of the damper (None: rigid).
    friction_force, friction_velocity : float
        Dry friction (0: none) and its regularisation.
    """

    kind: str
    clearance: float = 0.0
    bump_stiffness: float = 0.0
    stiffness_curve: np.ndarray | None = None
    damper_curve: np.ndarray | None = None
    blow_off_velocity: float | None = None
    blow_off_damping: float | None = None
    series_stiffness: float | None = None
    friction_force: float = 0.0
    friction_velocity: float = DEFAULT_FRICTION_VELOCITY

    @property
    def linear(self) -> bool:
        """True when the characteristic is the element's linear ``k d + c d'``."""
        return (self.bump_stiffness == 0.0 and self.stiffness_curve is None
                and self.damper_curve is None and self.blow_off_velocity is None
                and self.series_stiffness is None and self.friction_force == 0.0)


def _curve(kind: str, key: str, pts, strict: bool) -> np.ndarray:
    """An odd, piecewise-linear curve through the origin, extended at its end slopes."""
    where = f"[nonlinear.{kind}] {key}"
    if not isinstance(pts, (list, tuple)) or len(pts) < 2:
        raise ParameterError(f"{where}: a curve needs at least two [x, F] points")
    arr = np.asarray(pts, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or not np.all(np.isfinite(arr)):
        raise ParameterError(f"{where}: points must be finite [x, F] pairs")
    x, f = arr[:, 0], arr[:, 1]
    if np.any(np.diff(x) <= 0):
        i = int(np.argmax(np.diff(x) <= 0)) + 2
        raise ParameterError(f"{where}: x must increase strictly (point {i})")
    if x[0] >= 0:
        if x[0] != 0 or f[0] != 0:
            raise ParameterError(f"{where}: a curve given for x >= 0 must start at [0, 0] "
                                 "(it is mirrored; no preload)")
        x, f = np.concatenate([-x[:0:-1], x]), np.concatenate([-f[:0:-1], f])
    elif not (x[0] < 0 < x[-1]) or abs(np.interp(0.0, x, f)) > 1e-9 * np.max(np.abs(f)):
        raise ParameterError(f"{where}: the curve must pass through [0, 0] (no preload)")
    step = np.diff(f)
    if np.any(step < 0) or (strict and np.any(step <= 0)):
        what = "increase strictly" if strict else "not decrease"
        raise ParameterError(f"{where}: the force must {what} with x (a falling branch has "
                             "no unique state)")
    span = _FAR * (x[-1] - x[0])
    s_lo, s_hi = step[0] / (x[1] - x[0]), step[-1] / (x[-1] - x[-2])
    x = np.concatenate([[x[0] - span], x, [x[-1] + span]])
    f = np.concatenate([[f[0] - s_lo * span], f, [f[-1] + s_hi * span]])
    return np.column_stack([x, f])


def _number(kind: str, key: str, value, positive: bool = False) -> float:
    if isinstance(value, (list, tuple)):
        raise ParameterError(f"[nonlinear.{kind}] {key}: expected a number, got a curve")
    v = float(value)
    if not math.isfinite(v) or v < 0 or (positive and v == 0):
        rule = "> 0" if positive else ">= 0"
        raise ParameterError(f"[nonlinear.{kind}] {key}: must be finite and {rule}, got {v:g}")
    return v


def characteristics(params, suspension: Mapping | None = None) -> dict[str, Characteristic]:
    """The validated characteristics of a parameter set, by element kind.

    Parameters
    ----------
    params : articss.Parameters
        Its ``[nonlinear.<kind>]`` sections (:attr:`articss.Parameters.nonlinear`).
    suspension : mapping, optional
        ``{kind: {key: value}}`` added to (and replacing keys of) the parameter file's
        sections.

    Returns
    -------
    dict of str -> Characteristic
        Only the kinds that have a section; every other kind is linear.

    Raises
    ------
    ParameterError
        One line naming the section and key: unknown kind or key (with the closest valid
        ones), conflicting keys, a bad curve.
    """
    merged: dict[str, dict] = {k: dict(v) for k, v in params.nonlinear.items()}
    for kind, table in (suspension or {}).items():
        if not isinstance(table, Mapping):
            raise ParameterError(f"suspension[{kind!r}] must be a mapping of keys to values")
        merged.setdefault(kind, {}).update(table)
    out = {}
    for kind, table in merged.items():
        if kind not in KINDS:
            raise unknown_parameter(kind, KINDS, "the [nonlinear] element kinds")
        for key in table:
            if key not in KEYS:
                raise unknown_parameter(key, KEYS, f"section [nonlinear.{kind}]")
        if "stiffness_curve" in table and ("clearance" in table or "bump_stiffness" in table):
            raise ParameterError(f"[nonlinear.{kind}]: give stiffness_curve or clearance/"
                                 "bump_stiffness, not both")
        if "damper_curve" in table and ("blow_off_velocity" in table
                                        or "blow_off_damping" in table):
            raise ParameterError(f"[nonlinear.{kind}]: give damper_curve or blow_off_velocity/"
                                 "blow_off_damping, not both")
        if ("blow_off_velocity" in table) != ("blow_off_damping" in table):
            raise ParameterError(f"[nonlinear.{kind}]: blow_off_velocity and blow_off_damping "
                                 "go together")
        series = table.get("series_stiffness")
        kw = {
            "clearance": _number(kind, "clearance", table.get("clearance", 0.0)),
            "bump_stiffness": _number(kind, "bump_stiffness", table.get("bump_stiffness", 0.0)),
            "friction_force": _number(kind, "friction_force", table.get("friction_force", 0.0)),
            "friction_velocity": _number(kind, "friction_velocity", table.get(
                "friction_velocity", DEFAULT_FRICTION_VELOCITY), positive=True),
            "series_stiffness": (None if series is None
                                 else _number(kind, "series_stiffness", series, positive=True)),
        }
        if "stiffness_curve" in table:
            kw["stiffness_curve"] = _curve(kind, "stiffness_curve", table["stiffness_curve"],
                                           strict=False)
        if "damper_curve" in table:
            kw["damper_curve"] = _curve(kind, "damper_curve", table["damper_curve"],
                                        strict=series is not None)
        if "blow_off_velocity" in table:
            kw["blow_off_velocity"] = _number(kind, "blow_off_velocity",
                                              table["blow_off_velocity"], positive=True)
            kw["blow_off_damping"] = _number(kind, "blow_off_damping", table["blow_off_damping"],
                                             positive=series is not None)
        out[kind] = Characteristic(kind, **kw)
    return out


def _interp_slope(x, curve: np.ndarray):
    """Value and slope of a piecewise-linear curve (extended, so no clamping)."""
    cx, cf = curve[:, 0], curve[:, 1]
    j = np.clip(np.searchsorted(cx, x) - 1, 0, cx.size - 2)
    slope = (cf[j + 1] - cf[j]) / (cx[j + 1] - cx[j])
    return cf[j] + slope * (x - cx[j]), slope


class Suspension:
    """Every spring-damper element of a consist, evaluated together (vectorised).

    Deflections are ``d = D X`` over the extended coordinates ``X = [q, track]`` (the
    elements' recorded rows, :attr:`D`), forces by characteristic (:meth:`forces`),
    generalised forces ``-J_f^T f`` (rows :attr:`F`; the consist applies both, stacked with
    the wheel-rail rows). Elements whose deflection row holds a wheelset's kinematic roll are
    corrected when the roll is not linear (a contact table, :meth:`correct_roll`):
    ``d += roll_coef (phi - (Gamma/a) rel)``.

    Parameters
    ----------
    elements : sequence of articss.models.assembly.Element
        The spring-damper records (:meth:`articss.models.lateral.LateralModel.elements`).
    n_dof : int
        Number of coordinates.
    n_ext : int
        Size of the extended coordinates (coordinates and track columns).
    chars : dict of str -> Characteristic
        Characteristics by kind (:func:`characteristics`).

    Attributes
    ----------
    names, kinds : tuple of str
        Element names and kinds, evaluation order.
    series_names : tuple of str
        Elements with a series-stiffness damper, in the order of their extra states.
    """

    def __init__(self, elements, n_dof: int, n_ext: int, chars: Mapping[str, Characteristic]):
        self.n_dof, self.n_ext = n_dof, n_ext
        els = [e for e in elements if e.kind in KINDS]
        self.names = tuple(e.name for e in els)
        self.kinds = tuple(e.kind for e in els)
        #: deflection rows (``{index: coefficient}``), for the curve's offsets
        self.rows = tuple(e.rows["deflection"] for e in els)
        self.k = np.array([e.values["k"] for e in els])
        self.c = np.array([e.values["c"] for e in els])
        self.D = rows_matrix([e.rows["deflection"] for e in els], n_ext)
        self.F = rows_matrix([e.rows["force"] for e in els], n_ext)
        # kinematic wheelset roll inside a row: element index, wheelset, coefficient, and
        # whether the force row holds it too (the energy-consistent primary roll)
        roll = [(i, e.wheelset, e.roll_coef, e.rows["force"] == e.rows["deflection"])
                for i, e in enumerate(els) if e.wheelset is not None and e.roll_coef]
        self.roll_el = np.array([r[0] for r in roll], dtype=int)
        self.roll_ws = np.array([r[1] for r in roll], dtype=int)
        self.roll_coef = np.array([r[2] for r in roll], dtype=float)
        self.roll_force = np.array([r[3] for r in roll], dtype=bool)
        # the correction as one operator from the wheelsets to the elements
        n_ws = 1 + max([e.wheelset for e in elements if e.wheelset is not None], default=-1)
        self._roll_op = RowOperator(sp.csr_matrix(
            (self.roll_coef, (self.roll_el, self.roll_ws)), shape=(len(els), max(n_ws, 1))))
        # roll_terms: -c of each such element with a force row, summed per wheelset
        sel = np.flatnonzero(self.roll_force)
        self._roll_force_op = None if sel.size == 0 else (
            self.roll_ws[sel], self.roll_el[sel], RowOperator(sp.csr_matrix(
                (-self.roll_coef[sel], (self.roll_ws[sel], np.arange(sel.size))),
                shape=(max(n_ws, 1), sel.size))))
        # one group per kind with a characteristic: (characteristic, its elements, the plain
        # dampers among them (local positions), the series dampers (local, state positions))
        self.groups = []
        series, series_k = [], []
        for kind, ch in chars.items():
            idx = np.array([i for i, k in enumerate(self.kinds) if k == kind], dtype=int)
            if idx.size == 0 or ch.linear:
                continue
            # a damper of zero rate has no series branch: it stays a plain (zero) damper
            has = (self.c[idx] > 0) if ch.series_stiffness is not None else np.zeros(
                idx.size, dtype=bool)
            states = np.arange(len(series), len(series) + int(has.sum()))
            series += list(idx[has])
            series_k += [ch.series_stiffness] * int(has.sum())
            self.groups.append((ch, idx, np.flatnonzero(~has), np.flatnonzero(has), states))
        self.series = np.array(series, dtype=int)
        self.series_names = tuple(self.names[i] for i in self.series)
        self.series_k = np.array(series_k, dtype=float)

    @property
    def n_series(self) -> int:
        """Number of extra states (series-stiffness dampers)."""
        return int(self.series.size)

    def index(self, name: str) -> int:
        """Position of an element by name.

        Parameters
        ----------
        name : str
            Element name (``"truck3"`` for a secondary lateral element, ``"truck3.yaw_front"``).

        Returns
        -------
        int
        """
        return self.names.index(name)

    def correct_roll(self, d, v, roll_corr, roll_rate) -> None:
        """Replace the linear kinematic roll inside the deflections (in place).

        Parameters
        ----------
        d, v : numpy.ndarray
            Deflections and rates ``(n_el, m)``.
        roll_corr, roll_rate : numpy.ndarray
            Per wheelset ``phi - (Gamma/a) rel`` and its rate ``(n_ws, m)``.
        """
        if self.roll_el.size:
            m = d.shape[1]
            both = self._roll_op @ np.concatenate([roll_corr, roll_rate], axis=1)
            d += both[:, :m]
            v += both[:, m:]

    def forces(self, d, v, z):
        """Forces of every element and the rates of the damper strokes.

        Parameters
        ----------
        d, v : numpy.ndarray
            Deflections and their rates ``(n_el, m)`` (m evaluation points).
        z : numpy.ndarray
            Damper strokes of the series-stiffness elements ``(n_series, m)``.

        Returns
        -------
        f, fd : numpy.ndarray
            Total force and damper-branch force per element ``(n_el, m)``.
        zdot : numpy.ndarray
            Rates of the damper strokes ``(n_series, m)``.
        """
        fs = self.k[:, None] * d
        fd = self.c[:, None] * v
        zdot = np.zeros((self.n_series, d.shape[1]))
        fric = None
        for ch, idx, plain, ser, states in self.groups:
            di, vi = d[idx], v[idx]
            if ch.stiffness_curve is not None:
                fs[idx] = _interp_slope(di, ch.stiffness_curve)[0]
            elif ch.bump_stiffness:
                fs[idx] += ch.bump_stiffness * np.sign(di) * np.maximum(np.abs(di)
                                                                         - ch.clearance, 0.0)
            if plain.size:
                fd[idx[plain]] = _damper(ch, self.c[idx[plain], None], vi[plain])
            if ser.size:
                force = self.series_k[states, None] * (di[ser] - z[states])
                fd[idx[ser]] = force
                zdot[states] = _damper_rate(ch, self.c[idx[ser], None], force)
            if ch.friction_force:
                fric = np.zeros_like(d) if fric is None else fric
                fric[idx] = ch.friction_force * np.tanh(vi / ch.friction_velocity)
        f = fs + fd if fric is None else fs + fd + fric
        return f, fd, zdot

    def roll_terms(self, f, roll_slope, n_ws: int):
        """Forces on the wheelsets' relative-displacement rows from the force rows that hold
        a kinematic roll which is not linear (a contact table): ``-c (dphi/drel - Gamma/a) f``.

        Parameters
        ----------
        f : numpy.ndarray
            Element forces ``(n_el, m)``.
        roll_slope : numpy.ndarray
            Per wheelset ``dphi/drel - Gamma/a`` ``(n_ws, m)``.
        n_ws : int
            Number of wheelsets.

        Returns
        -------
        numpy.ndarray
            ``(n_ws, m)``, to be applied through the ``rel`` rows.
        """
        if self._roll_force_op is None:
            return np.zeros((n_ws, f.shape[1]))
        ws, el, op = self._roll_force_op
        return op @ (roll_slope[ws] * f[el])


# largest operator (rows times columns) applied dense to one column: below it one
# matrix-vector product is cheaper than the three calls of the sparse gather-and-bincount
_DENSE_SIZE = 12_000


class RowOperator:
    """A sparse matrix applied to column arrays, without scipy's per-call overhead for a few
    columns (the solvers' case: ``bincount`` over the stored entries, ~4 us instead of ~12).

    Parameters
    ----------
    matrix : scipy.sparse matrix
        The operator.

    Attributes
    ----------
    shape : tuple of int
    """

    def __init__(self, matrix):
        coo = sp.coo_matrix(matrix)
        self.csr = sp.csr_matrix(matrix)
        self.shape = coo.shape
        self.row, self.col, self.data = coo.row, coo.col, coo.data
        self._idx: dict[int, np.ndarray] = {}  # bincount bins for k columns
        # a small operator is faster dense for one column (one BLAS call)
        self.dense = (self.csr.toarray() if coo.shape[0] * coo.shape[1] <= _DENSE_SIZE
                      else None)

    def __matmul__(self, x):
        k = x.shape[1]
        if k > 4:
            return self.csr @ x
        nr = self.shape[0]
        if k == 1:
            if self.dense is not None:
                return self.dense @ x
            return np.bincount(self.row, self.data * x[self.col, 0], minlength=nr)[:, None]
        idx = self._idx.get(k)
        if idx is None:
            idx = self._idx[k] = (self.row[:, None] + nr * np.arange(k)).ravel()
        vals = (self.data[:, None] * x[self.col]).ravel()
        return np.bincount(idx, vals, minlength=nr * k).reshape(k, nr).T


def _damper(ch: Characteristic, c, v):
    """Damper force of a plain (no series stiffness) damper of rate ``c``."""
    if ch.damper_curve is not None:
        return _interp_slope(v, ch.damper_curve)[0]
    if ch.blow_off_velocity is not None:
        vb = ch.blow_off_velocity
        av = np.abs(v)
        return np.sign(v) * (c * np.minimum(av, vb) + ch.blow_off_damping
                             * np.maximum(av - vb, 0.0))
    return c * v


def _damper_rate(ch: Characteristic, c, force):
    """Stroke rate of a damper carrying ``force`` (the inverse of its characteristic)."""
    if ch.damper_curve is not None:
        curve = ch.damper_curve
        return np.interp(force, curve[:, 1], curve[:, 0])
    if ch.blow_off_velocity is not None:
        fb = c * ch.blow_off_velocity
        af = np.abs(force)
        return np.sign(force) * np.where(af <= fb, af / c, ch.blow_off_velocity
                                         + (af - fb) / ch.blow_off_damping)
    return force / c


def rows_matrix(rows, n_cols: int) -> sp.csr_matrix:
    """Rows ``{index: coefficient}`` (:mod:`articss.models.assembly`) as one CSR matrix.

    Parameters
    ----------
    rows : sequence of dict
        One row per matrix row.
    n_cols : int
        Number of columns.

    Returns
    -------
    scipy.sparse.csr_matrix
        ``(len(rows), n_cols)``, duplicates summed.
    """
    r, cidx, vals = [], [], []
    for i, row in enumerate(rows):
        for j, v in row.items():
            r.append(i)
            cidx.append(j)
            vals.append(v)
    return sp.csr_matrix((vals, (r, cidx)), shape=(len(rows), n_cols))
