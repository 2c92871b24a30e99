"""Model quantities of the calibration targets and their exact parameter derivatives.

One critical-speed search per case (consist and overrides), then one LU of ``A - lambda I`` at
the critical point: inverse iteration gives the right and left eigenvectors of the critical
eigenvalue, the first-order perturbation ``dlambda/dp = w^H (dA/dp) v / w^H v`` the eigenvalue
derivative (``dA/dp`` a central difference of the assembled matrices, as in
:mod:`articss.stability.sensitivity`, which is exact for the stiffness, damping and creep keys that
enter
linearly), the implicit-function theorem along ``Re lambda = 0`` the critical-speed derivative

    dV_c/dp = -Re(dlambda/dp) / Re(dlambda/dV),

and a bordered solve ``[[A - lambda I, v], [v^H, 0]]`` the eigenvector derivative, hence the
derivative of the critical mode's frequency and of its element amplitudes (the
``critical_location`` targets). Modal targets at a fixed speed, and the vertical car-body modes,
use the same perturbation at fixed speed. So every target has an analytic Jacobian, at the cost
of two matrix assemblies per free key and case.

The derivatives are those of the *current* critical mode and of the current largest element: at
a kink (two modes crossing at the same speed, two elements of equal amplitude) they are one-sided
(an element of the generalised gradient); see :mod:`articss.calibration.fit` for how the fit
copes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from ..checks import KMH
from ..models.factory import ModelPoint
from ..parallel import blas_limits
from ..parameters import Parameters
from ..stability.modal import modes
from ..stability.search import critical_speed
from .targets import FreeParameter, Target, parameter_value

__all__ = ["Evaluation", "evaluate"]

#: Relative step of the matrix difference; absolute steps for keys at 0, by magnitude of the
#: bounds (see :func:`_step`).
REL_STEP = 1e-4


@dataclass(frozen=True)
class Evaluation:
    """The targets' model values at one parameter point.

    Attributes
    ----------
    values : numpy.ndarray
        Model value per target (unit of the target).
    jacobian : numpy.ndarray or None
        ``d value / d p`` per target (rows) and free key (columns, SI units of the key).
    details : tuple of dict
        Per target: ``largest_element``, ``critical_speed_kmh``, ``frequency_hz``,
        ``margin_kmh`` (distance to the next mode's crossing, estimated linearly) where
        they apply.
    """

    values: np.ndarray
    jacobian: np.ndarray | None
    details: tuple


def case_params(params: Parameters, target: Target) -> Parameters:
    """The parameter set of a target's case (free values already in ``params``)."""
    return params.replace(**dict(target.overrides)) if target.overrides else params


def _step(free: FreeParameter, p: float) -> float:
    if p != 0.0:
        return REL_STEP * abs(p)
    return REL_STEP * max(abs(free.upper), abs(free.lower), 1e-12)


def _dA_list(build, params: Parameters, free: Sequence[FreeParameter], fixed: set,
             matrix) -> list:
    """Central differences of the state matrix for each free key (None for a key that the
    case fixes); one-sided where the lower point leaves the parameter's valid range."""
    out = []
    for fp in free:
        if fp.key in fixed:
            out.append(None)
            continue
        p = parameter_value(params, fp.key)
        h = _step(fp, p)
        try:
            a_hi = matrix(build(params.replace(**{fp.key: p + h})))
            a_lo = matrix(build(params.replace(**{fp.key: p - h})))
            out.append((a_hi - a_lo) / (2 * h))
        except ValueError:
            a_hi = matrix(build(params.replace(**{fp.key: p + h})))
            out.append((a_hi - matrix(build(params))) / h)
    return out


class _Eig:
    """Right/left eigenvectors of one simple eigenvalue by inverse iteration (one LU)."""

    def __init__(self, A: np.ndarray, lam: complex):
        n = A.shape[0]
        shift = lam + 1e-9 * max(abs(lam), 1.0) * (1 + 1j)
        lu = sla.lu_factor(A - shift * np.eye(n))
        rng = np.random.default_rng(0)
        x = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        w = x.copy()
        for _ in range(3):
            x = sla.lu_solve(lu, x)
            x /= np.linalg.norm(x)
            w = sla.lu_solve(lu, w, trans=2)
            w /= np.linalg.norm(w)
        self.A, self.x, self.w = A, x, w
        self.wx = complex(w.conj() @ x)
        self.lam = complex(w.conj() @ A @ x) / self.wx
        self.dA_V = None
        self._border = None

    def dlam(self, dA: np.ndarray) -> complex:
        return complex(self.w.conj() @ dA @ self.x) / self.wx

    def dx(self, dA: np.ndarray, dlam: complex) -> np.ndarray:
        """Eigenvector derivative with the normalisation ``x^H dx = 0``."""
        n = self.A.shape[0]
        if self._border is None:
            B = np.zeros((n + 1, n + 1), complex)
            B[:n, :n] = self.A - self.lam * np.eye(n)
            B[:n, n] = self.x
            B[n, :n] = self.x.conj()
            self._border = sla.lu_factor(B)
        rhs = np.zeros(n + 1, complex)
        rhs[:n] = -(dA @ self.x - dlam * self.x)
        return sla.lu_solve(self._border, rhs)[:n]


def _location(x: np.ndarray, labels, elements) -> tuple[float, str]:
    amp = np.abs(x[:len(labels)])
    idx = [labels.index(e) for e in elements if e in labels]
    if not idx:
        raise ValueError(f"critical_location: none of {elements} is a coordinate of the model")
    k = int(np.argmax(amp))
    e = max(idx, key=lambda i: amp[i])
    return float(1.0 - amp[e] / amp[k]), labels[k], k, e


def _location_derivative(x, dx, k, e) -> float:
    ak, ae = abs(x[k]), abs(x[e])
    dak = float(np.real(np.conj(x[k]) * dx[k])) / ak
    dae = float(np.real(np.conj(x[e]) * dx[e])) / ae
    return -(dae * ak - ae * dak) / ak ** 2


def _modal(lam: complex) -> tuple[float, float]:
    mag = abs(lam)
    return mag / (2 * np.pi), -lam.real / mag


def _modal_derivative(lam: complex, dlam: complex) -> tuple[float, float]:
    mag = abs(lam)
    dmag = float(np.real(np.conj(lam) * dlam)) / mag
    dzeta = -(dlam.real * mag - lam.real * dmag) / mag ** 2
    return dmag / (2 * np.pi), dzeta


def _lateral_case(targets, params, free, jac, options):
    t0 = targets[0]
    p_case = case_params(params, t0)
    fixed = set(t0.overrides)

    point = ModelPoint(p_case, t0.n_cars, t0.model, options=options)

    def build(p):
        return replace(point, params=p).model()

    model = build(p_case)
    fo = model.first_order()
    labels = list(fo.labels)
    crit_needed = any(t.kind.startswith("critical_") for t in targets)
    values, rows, details = [], [], []
    crit = None
    if crit_needed:
        crit = critical_speed(model, t0.vmin_kmh, t0.vmax_kmh, first_crossing_only=True,
                              limit_blas=False)
    # critical-point quantities
    cp = dA = None
    if crit is not None and crit.speed_kmh is not None and not crit.unstable_at_vmin:
        v = crit.speed_kmh * KMH
        eig = _Eig(fo.A(v), crit.mode.eigenvalue)
        eig.dA_V = fo.dA(v)
        dlv = eig.dlam(eig.dA_V)
        cp = (v, eig, dlv)
        if jac:
            dA = _dA_list(build, p_case, free, fixed, lambda m: m.first_order().A(v))
    for t in targets:
        d = {}
        grad = np.zeros(len(free))
        if t.kind.startswith("critical_"):
            if cp is None:
                # Stable throughout (or unstable at vmin): the value is the searched bound,
                # the derivative 0; the fit sees a flat, penalised region.
                bound = t.vmax_kmh if crit is None or crit.speed_kmh is None else t.vmin_kmh
                val = {"critical_speed": bound, "critical_frequency": 0.0,
                       "critical_location": 1.0}[t.kind]
                d = {"critical_speed_kmh": None if crit.speed_kmh is None else crit.speed_kmh,
                     "note": "stable throughout" if crit.speed_kmh is None
                     else "unstable at vmin"}
                values.append(val)
                rows.append(grad)
                details.append(d)
                continue
            v, eig, dlv = cp
            lam = eig.lam
            d = {"critical_speed_kmh": crit.speed_kmh, "frequency_hz": crit.frequency_hz,
                 "largest_element": crit.largest_element}
            if t.kind == "critical_speed":
                val = crit.speed_kmh
            elif t.kind == "critical_frequency":
                val = abs(lam) / (2 * np.pi)
            else:
                val, largest, k, e = _location(eig.x, labels, t.element)
                d["largest_element"] = largest
            if jac:
                _speed_jacobian(t, grad, eig, dlv, dA, labels)
        else:  # lateral modal test at a speed
            v = t.speed_kmh * KMH
            A = fo.A(v)
            lam_all = np.linalg.eigvals(A)
            cand = lam_all[lam_all.imag > 1e-9 * np.abs(lam_all)]
            zeta = -cand.real / np.abs(cand)
            lam0 = cand[int(np.argmin(zeta))]
            eig = _Eig(A, lam0)
            f, z = _modal(eig.lam)
            val = f if t.kind == "lateral_frequency" else z
            k = int(np.argmax(np.abs(eig.x[:len(labels)])))
            d = {"largest_element": labels[k], "frequency_hz": f, "damping_ratio": z}
            if jac:
                dA_v = _dA_list(build, p_case, free, fixed, lambda m, v=v: m.first_order().A(v))
                for j, da in enumerate(dA_v):
                    if da is not None:
                        df, dz = _modal_derivative(eig.lam, eig.dlam(da))
                        grad[j] = df if t.kind == "lateral_frequency" else dz
        values.append(float(val))
        rows.append(grad)
        details.append(d)
    return values, rows, details


def _speed_jacobian(t, grad, eig, dlv, dA, labels):
    """Fill ``grad`` for a critical_* target from the matrix derivatives at the critical speed."""
    for j, da in enumerate(dA):
        if da is None:
            continue
        dlp = eig.dlam(da)
        dv = -dlp.real / dlv.real  # m/s per unit
        if t.kind == "critical_speed":
            grad[j] = dv / KMH
        elif t.kind == "critical_frequency":
            grad[j] = _modal_derivative(eig.lam, dlp + dlv * dv)[0]
        else:
            _, _, k, e = _location(eig.x, labels, t.element)
            dx = eig.dx(da, dlp) + dv * eig.dx(eig.dA_V, dlv)
            grad[j] = _location_derivative(eig.x, dx, k, e)


def _vertical_case(targets, params, free, jac):
    t0 = targets[0]
    p_case = case_params(params, t0)
    fixed = set(t0.overrides)

    point = ModelPoint(p_case, t0.n_cars, t0.model)

    def build(p):
        return replace(point, params=p).model("vertical")

    vm = build(p_case)
    A = vm.state_matrix()
    mt = modes(vm)
    body = sorted(mt.body_modes(), key=lambda m: m.frequency_hz)
    dA = _dA_list(build, p_case, free, fixed, lambda m: m.state_matrix()) if jac else None
    values, rows, details = [], [], []
    for t in targets:
        grad = np.zeros(len(free))
        if not body:
            values.append(0.0)
            rows.append(grad)
            details.append({"note": "no car-body mode"})
            continue
        if t.select.startswith("rank:"):
            mode = body[min(int(t.select[5:]), len(body)) - 1]
        else:
            qty = (lambda m: m.frequency_hz) if t.kind == "vertical_frequency" else \
                (lambda m: m.damping_ratio)
            mode = (min if t.select == "min" else max)(body, key=qty)
        eig = _Eig(A, mode.eigenvalue)
        f, z = _modal(eig.lam)
        values.append(float(f if t.kind == "vertical_frequency" else z))
        if jac:
            for j, da in enumerate(dA):
                if da is not None:
                    df, dz = _modal_derivative(eig.lam, eig.dlam(da))
                    grad[j] = df if t.kind == "vertical_frequency" else dz
        rows.append(grad)
        details.append({"largest_element": mode.largest_element, "frequency_hz": f,
                        "damping_ratio": z, "body_modes": len(body)})
    return values, rows, details


def evaluate(targets: Sequence[Target], params: Parameters,
             free: Sequence[FreeParameter] = (), jacobian: bool = False,
             options=None) -> Evaluation:
    """Model values of the targets (and their derivatives with respect to the free keys).

    Parameters
    ----------
    targets : sequence of Target
    params : Parameters
        The parameter point (free keys already set).
    free : sequence of FreeParameter
        Free keys (columns of the Jacobian).
    jacobian : bool
        Also compute the analytic Jacobian.
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.

    Returns
    -------
    Evaluation
    """
    groups: dict[tuple, list[int]] = {}
    for i, t in enumerate(targets):
        groups.setdefault(t.case, []).append(i)
    values = np.zeros(len(targets))
    jac = np.zeros((len(targets), len(free))) if jacobian else None
    details: list = [None] * len(targets)
    with blas_limits():
        for case, idx in groups.items():
            ts = [targets[i] for i in idx]
            if case[0] == "lateral":
                vals, rows, dets = _lateral_case(ts, params, free, jacobian, options)
            else:
                vals, rows, dets = _vertical_case(ts, params, free, jacobian)
            for i, v, r, d in zip(idx, vals, rows, dets, strict=True):
                values[i] = v
                if jac is not None:
                    jac[i] = r
                details[i] = d
    return Evaluation(values, jac, tuple(details))
