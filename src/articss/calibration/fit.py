"""The fit: bounded least squares or minimax from several starts, and what the data determine.

Coordinates. Each free key is mapped to ``u`` in [0, 1] over its bounds, logarithmically when
its lower bound is positive (relative changes), so that every key's step and every column of
the Jacobian are on the same footing.

Residuals. ``r_i = weight_i (model_i - value_i) / tolerance_i``: a target is met when
``|model - value| <= tolerance``, whatever its weight.

Objectives. ``"lsq"``: ``min sum r_i^2`` by :func:`scipy.optimize.least_squares` (trust region
reflective, bounds handled exactly) with the analytic Jacobian of
:mod:`articss.calibration.evaluate`. ``"minimax"``: ``min max |r_i|``, the least-squares optimum
polished as ``min t`` subject to ``-t <= r_i <= t`` by SLSQP (the max is then a set of
constraints, not a kink).

Kinks. The critical speed is the lowest crossing over all modes, so it is continuous but only
piecewise smooth: where the critical mode switches (and where the largest element of the
critical mode switches) the Jacobian of the active mode is one-sided. The fit copes in three
ways: (1) every residual comes from a full critical-speed search (never from a linear
prediction), so a step across a kink is judged on the true objective and the trust region
rejects it and shrinks when the one-sided model was wrong; (2) the best point ever evaluated is
kept, whichever optimiser step produced it, so wandering near a kink cannot lose it; (3) starts
from a space-filling design (Latin hypercube) sample the different branches, so the optimum of
each branch is reached from some start. A result whose critical mode sits within a few km/h of
another mode's crossing says so in its residual table (``margin_kmh``).

Identifiability. The weighted Jacobian in ``u`` coordinates, ``J = U S V^T``: each singular
value ``s_i`` belongs to the parameter combination ``V[:, i]``. Moving a combination across
the whole of its range changes the residual norm by about ``s_i``, that is by ``s_i``
tolerances; a combination with ``s_i < threshold`` (default 1) cannot be determined by the data
within its range and is named as such.
"""

from __future__ import annotations

import datetime as _dt
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..parallel import run
from ..parameters import SECTION_SPEC, UNITS, Parameters
from ..results import result_dict
from .evaluate import Evaluation, evaluate
from .targets import FreeParameter, Target, base_parameters, parameter_value

__all__ = ["Identifiability", "CalibrationResult", "identifiability", "calibrate",
           "write_parameter_file"]


# ---------------------------------------------------------------------------- identifiability
@dataclass(frozen=True)
class Identifiability:
    """Singular values of the weighted Jacobian and the parameter combinations they belong to.

    Attributes
    ----------
    keys : tuple of str
        Free keys, the order of the rows of :attr:`directions`.
    singular_values : numpy.ndarray
        Largest first; residual-norm change (in tolerances) per unit move of the combination
        in range-normalised coordinates (a move across the whole range).
    directions : numpy.ndarray
        Columns: the combinations (unit vectors in range-normalised coordinates).
    threshold : float
        Singular values below it are "not determined by the data".
    irrelevant : tuple of str
        Keys that enter no target at all (zero Jacobian column).
    """

    keys: tuple[str, ...]
    singular_values: np.ndarray
    directions: np.ndarray
    threshold: float = 1.0
    irrelevant: tuple[str, ...] = ()

    def combinations(self, cutoff: float = 0.3) -> list[dict]:
        """One entry per singular value.

        Parameters
        ----------
        cutoff : float
            Coefficients smaller than this (in absolute value) are left out of the text.

        Returns
        -------
        list of dict
            ``singular_value``, ``determined`` (bool), ``coefficients`` ({key: coefficient}),
            ``text`` (e.g. ``"+0.71 c_sy_end -0.70 k_yaw_end"``).
        """
        out = []
        for i, s in enumerate(self.singular_values):
            v = self.directions[:, i]
            k = int(np.argmax(np.abs(v)))
            v = v * np.sign(v[k])
            order = np.argsort(-np.abs(v))
            text = " ".join(f"{v[j]:+.2f} {self.keys[j]}" for j in order
                            if abs(v[j]) >= cutoff)
            out.append({"singular_value": float(s), "determined": bool(s >= self.threshold),
                        "coefficients": {self.keys[j]: float(v[j]) for j in range(len(v))},
                        "text": text})
        return out

    @property
    def undetermined(self) -> list[str]:
        """Texts of the combinations the data cannot determine (smallest singular values)."""
        return [c["text"] for c in self.combinations() if not c["determined"]]

    @property
    def condition(self) -> float:
        """Ratio of the largest to the smallest singular value (inf if one is 0)."""
        s = self.singular_values
        return float(s[0] / s[-1]) if s.size and s[-1] > 0 else float("inf")

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``keys``, ``singular_values``, ``threshold``, ``combinations``, ``undetermined``,
            ``irrelevant``, ``condition``.
        """
        return result_dict(self, ("keys", "singular_values", "threshold", "combinations",
                                  "undetermined", "irrelevant", "condition"))

    def text(self) -> str:
        """Plain-text report.

        Returns
        -------
        str
        """
        lines = ["identifiability (weighted Jacobian, range-normalised coordinates):"]
        for c in self.combinations():
            tag = "determined" if c["determined"] else "NOT determined by the data"
            lines.append(f"  s = {c['singular_value']:10.4g}  {tag:27s} {c['text']}")
        if self.irrelevant:
            lines.append(f"  enter no target: {', '.join(self.irrelevant)}")
        return "\n".join(lines)


def identifiability(jacobian: np.ndarray, keys: Sequence[str],
                    threshold: float = 1.0) -> Identifiability:
    """Identifiability of the free keys from a weighted Jacobian.

    Parameters
    ----------
    jacobian : numpy.ndarray
        ``d r / d u``: residuals (rows, in tolerances) by free keys in range-normalised
        coordinates (columns).
    keys : sequence of str
        Free keys.
    threshold : float
        Singular values below it are reported as not determined (default 1: moving the
        combination across its whole range changes the residuals by less than one tolerance).

    Returns
    -------
    Identifiability
    """
    J = np.asarray(jacobian, float)
    irrelevant = tuple(k for k, col in zip(keys, J.T, strict=True) if not np.any(col))
    _, s, vt = np.linalg.svd(J, full_matrices=False) if J.size else (None, np.zeros(0),
                                                                     np.zeros((0, 0)))
    if s.size < len(keys):  # fewer targets than keys: the rest of the space is null
        null = np.linalg.svd(J)[2][s.size:] if J.size else np.eye(len(keys))
        vt = np.vstack([vt, null])
        s = np.concatenate([s, np.zeros(len(keys) - s.size)])
    return Identifiability(tuple(keys), s, vt.T, threshold, irrelevant)


# ---------------------------------------------------------------------------- the problem
@dataclass(frozen=True)
class _Problem:
    targets: tuple
    free: tuple
    base: Parameters
    options: dict | None = None
    prior: float = 0.0

    def u_base(self) -> np.ndarray:
        return np.array([fp.to_unit(parameter_value(self.base, fp.key)) for fp in self.free])

    def params(self, u: np.ndarray) -> Parameters:
        return self.base.replace(**{fp.key: fp.from_unit(float(x))
                                    for fp, x in zip(self.free, u, strict=True)})

    def scale(self) -> tuple[np.ndarray, np.ndarray]:
        tol = np.array([t.tolerance for t in self.targets])
        w = np.array([t.weight for t in self.targets])
        val = np.array([t.value for t in self.targets])
        return w / tol, val

    def residuals(self, ev: Evaluation) -> np.ndarray:
        s, val = self.scale()
        return s * (ev.values - val)

    def jac_u(self, ev: Evaluation, u: np.ndarray) -> np.ndarray:
        s, _ = self.scale()
        d = np.array([fp.dvalue_du(float(x)) for fp, x in zip(self.free, u, strict=True)])
        return s[:, None] * ev.jacobian * d[None, :]


class _Cached:
    """Evaluations of one run, cached by point; keeps the best point ever evaluated."""

    def __init__(self, problem: _Problem, minimax: bool):
        self.problem, self.minimax = problem, minimax
        self.cache: dict[bytes, tuple] = {}
        self.best = (np.inf, None)
        self.nfev = 0

    def __call__(self, u, jac=False):
        u = np.clip(np.asarray(u, float), 0.0, 1.0)
        key = u.tobytes()
        hit = self.cache.get(key)
        if hit is None or (jac and hit[1] is None):
            self.nfev += 1
            ev = evaluate(self.problem.targets, self.problem.params(u), self.problem.free,
                          jacobian=jac, options=self.problem.options)
            r = self.problem.residuals(ev)
            J = self.problem.jac_u(ev, u) if jac else None
            if self.problem.prior > 0 and not self.minimax:
                # weak pull towards the base: flat directions stay at the documented values
                r = np.concatenate([r, self.problem.prior * (u - self.problem.u_base())])
                if J is not None:
                    J = np.vstack([J, self.problem.prior * np.eye(len(u))])
            hit = (r, J)
            self.cache[key] = hit
            score = float(np.max(np.abs(r))) if self.minimax else float(r @ r)
            if score < self.best[0]:
                self.best = (score, u.copy())
        return hit


def fit_one(problem: _Problem, u0, method: str = "lsq", max_nfev: int = 40) -> dict:
    """One local fit from ``u0`` (a pure function, run in parallel by :func:`calibrate`).

    Parameters
    ----------
    problem : _Problem
        Targets, free keys, base set.
    u0 : sequence of float
        Start in range-normalised coordinates.
    method : {"lsq", "minimax"}
        Objective.
    max_nfev : int
        Evaluation budget of the least-squares stage.

    Returns
    -------
    dict
        ``u`` (best point), ``cost`` (sum of squared residuals), ``max_abs`` (largest
        ``|r|``), ``nfev``, ``message``, ``start``.
    """
    from scipy.optimize import least_squares, minimize

    f = _Cached(problem, method == "minimax")
    u0 = np.clip(np.asarray(u0, float), 0.0, 1.0)
    msg = ""
    try:
        res = least_squares(lambda u: f(u)[0], u0, jac=lambda u: f(u, True)[1],
                            bounds=(0.0, 1.0), method="trf", x_scale=1.0, max_nfev=max_nfev,
                            xtol=1e-6, ftol=1e-8, gtol=1e-8)
        msg = res.message
        if method == "minimax":
            ub = f.best[1] if f.best[1] is not None else res.x
            t0 = float(np.max(np.abs(f(ub)[0])))
            n = len(ub)

            def cons(z):
                r = f(z[:n], True)[0]
                return np.concatenate([z[n] - r, z[n] + r])

            def cons_jac(z):
                J = f(z[:n], True)[1]
                one = np.ones((J.shape[0], 1))
                return np.vstack([np.hstack([-J, one]), np.hstack([J, one])])

            sol = minimize(lambda z: z[n], np.append(ub, t0), jac=lambda z: np.eye(n + 1)[n],
                           method="SLSQP", bounds=[(0, 1)] * n + [(0, None)],
                           constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac}],
                           options={"maxiter": 30, "ftol": 1e-6})
            f(sol.x[:n])
            msg = f"{msg}; minimax: {sol.message}"
    except (ValueError, np.linalg.LinAlgError) as exc:  # a point the model rejects
        msg = f"stopped: {exc}"
    u = f.best[1] if f.best[1] is not None else u0
    r = f(u)[0][:len(problem.targets)]
    return {"u": [float(x) for x in u], "cost": float(r @ r), "max_abs": float(np.max(np.abs(r))),
            "nfev": f.nfev, "message": str(msg), "start": [float(x) for x in u0]}


def _fit_task(item):
    problem, u0, method, max_nfev = item
    return fit_one(problem, u0, method, max_nfev)


def _settle(problem: _Problem, u, ev, threshold, method):
    """Undetermined single keys back to their base values, if that costs nothing."""
    ident = identifiability(problem.jac_u(ev, u), [fp.key for fp in problem.free], threshold)
    ub = problem.u_base()
    r0 = problem.residuals(ev)
    for c in ident.combinations():
        if c["determined"]:
            continue
        key, coef = max(c["coefficients"].items(), key=lambda kv: abs(kv[1]))
        j = [fp.key for fp in problem.free].index(key)
        if abs(coef) < 0.95 or u[j] == ub[j]:
            continue
        trial = u.copy()
        trial[j] = ub[j]
        ev_t = evaluate(problem.targets, problem.params(trial), problem.free, jacobian=True,
                        options=problem.options)
        r = problem.residuals(ev_t)
        w = np.array([t.weight for t in problem.targets])
        if np.all(np.abs(r - r0) <= 0.01 * np.maximum(w, 1e-12)):
            u, ev, r0 = trial, ev_t, r
    return u, ev


# ---------------------------------------------------------------------------- result
@dataclass(frozen=True)
class CalibrationResult:
    """Outcome of :func:`calibrate`.

    Attributes
    ----------
    params : Parameters
        The calibrated set (base with the fitted values).
    base : Parameters
        The base set.
    free : tuple of FreeParameter
    values : dict
        Fitted value per free key (SI).
    targets : tuple of Target
    base_values, fitted_values : numpy.ndarray
        Model value per target with the base and the calibrated set.
    residuals : numpy.ndarray
        Weighted, tolerance-normalised residuals at the optimum.
    details : tuple of dict
        Per target at the optimum (largest element, margin ...); ``base_details`` likewise.
    base_details : tuple of dict
    identifiability : Identifiability
    method : str
        ``"lsq"`` or ``"minimax"``.
    starts : tuple of dict
        Every start's outcome (:func:`fit_one`), best first.
    elapsed_s : float
        Wall time of the fit.
    date : str
        UTC date and time of the fit (ISO 8601).
    """

    params: Parameters
    base: Parameters
    free: tuple
    values: dict
    targets: tuple
    base_values: np.ndarray
    fitted_values: np.ndarray
    residuals: np.ndarray
    details: tuple
    base_details: tuple
    identifiability: Identifiability
    method: str
    starts: tuple = field(default=(), repr=False)
    elapsed_s: float = 0.0
    date: str = ""

    @property
    def met(self) -> np.ndarray:
        """Per target: within its tolerance with the calibrated set."""
        val = np.array([t.value for t in self.targets])
        tol = np.array([t.tolerance for t in self.targets])
        return np.abs(self.fitted_values - val) <= tol * (1 + 1e-9)

    @property
    def at_bounds(self) -> dict:
        """Free keys that ended on a bound, ``{key: "lower" | "upper"}``: the fit would have
        moved them further, so the bound (its source) limits the fit there."""
        out = {}
        for fp in self.free:
            u = fp.to_unit(self.values[fp.key])
            if u <= 1e-3 or u >= 1 - 1e-3:
                out[fp.key] = "lower" if u <= 1e-3 else "upper"
        return out

    @property
    def max_abs_residual(self) -> float:
        """Largest ``|r_i|`` of the fitted targets (weight > 0)."""
        return float(np.max(np.abs(self.residuals)))

    def table(self) -> list[dict]:
        """The residual table: one row per target.

        Returns
        -------
        list of dict
            ``name``, ``kind``, ``unit``, ``target``, ``tolerance``, ``weight``, ``base``,
            ``fitted``, ``base_rel`` / ``fitted_rel`` (relative differences; for
            ``critical_location`` the shortfall itself), ``residual``, ``met``,
            ``base_largest`` / ``fitted_largest`` (largest element of the mode where it
            applies), ``source``.
        """
        rows = []
        for i, t in enumerate(self.targets):
            def rel(x, t=t):
                return float(x) if t.value == 0 else float((x - t.value) / abs(t.value))
            rows.append({"name": t.name, "kind": t.kind, "unit": t.unit, "target": t.value,
                         "tolerance": t.tolerance, "weight": t.weight,
                         "base": float(self.base_values[i]),
                         "fitted": float(self.fitted_values[i]),
                         "base_rel": rel(self.base_values[i]),
                         "fitted_rel": rel(self.fitted_values[i]),
                         "residual": float(self.residuals[i]), "met": bool(self.met[i]),
                         "base_largest": (self.base_details[i] or {}).get("largest_element"),
                         "fitted_largest": (self.details[i] or {}).get("largest_element"),
                         "source": t.source})
        return rows

    def text(self) -> str:
        """Plain-text report: fitted values, residual table, identifiability.

        Returns
        -------
        str
        """
        lines = [f"calibration ({self.method}, {len(self.starts)} start(s), "
                 f"{self.elapsed_s:.1f} s): {int(self.met.sum())}/{len(self.targets)} targets "
                 f"within tolerance, max |residual| {self.max_abs_residual:.3g}"]
        bounds = self.at_bounds
        for fp in self.free:
            tag = f", at the {bounds[fp.key]} bound" if fp.key in bounds else ""
            lines.append(f"  {fp.key:14s} = {self.values[fp.key]:.5g} {_unit(fp.key)} "
                         f"(base {parameter_value(self.base, fp.key):.5g}; range "
                         f"{fp.lower:.4g}..{fp.upper:.4g}{tag})")
        lines.append(f"  {'target':40s} {'value':>9s} {'base':>9s} {'fitted':>9s} "
                     f"{'base %':>7s} {'fit %':>7s}  largest (fitted)")
        for r in self.table():
            pct = "" if r["kind"] == "critical_location" else "%"
            scale = 1 if r["kind"] == "critical_location" else 100
            lines.append(f"  {r['name'][:40]:40s} {r['target']:9.4g} {r['base']:9.4g} "
                         f"{r['fitted']:9.4g} {scale * r['base_rel']:+6.1f}{pct:1s} "
                         f"{scale * r['fitted_rel']:+6.1f}{pct:1s} "
                         f"{'ok ' if r['met'] else '-- '}{r['fitted_largest'] or ''}")
        lines.append(self.identifiability.text())
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``method``, ``date``, ``elapsed_s``, ``values``, ``free``, ``table``,
            ``identifiability``, ``starts``, ``met``, ``targets``, ``max_abs_residual``,
            ``at_bounds``.
        """
        return result_dict(self, ("method", "date", "elapsed_s", "values", "free", "table",
                                  "identifiability", "starts",
                                  ("met", lambda r: int(r.met.sum())),
                                  ("targets", lambda r: len(r.targets)), "max_abs_residual",
                                  "at_bounds"))

    def write(self, path, targets_label: str = "") -> str:
        """Write the calibrated parameter file; see :func:`write_parameter_file`.

        Parameters
        ----------
        path : str or pathlib.Path
            Output TOML file.
        targets_label : str
            How the targets are named in the provenance comments (e.g. the targets file).

        Returns
        -------
        str
            The file's text.
        """
        return write_parameter_file(self, path, targets_label)


def _unit(key: str) -> str:
    parts = key.split(".")
    if len(parts) == 2:
        return SECTION_SPEC[parts[0]][parts[1]][0]
    return UNITS[parts[-1]]


def calibrate(targets: Sequence[Target], free: Sequence[FreeParameter], params=None,
              method: str = "lsq", starts: int = 4, seed: int = 0, include_base: bool = True,
              max_nfev: int = 40, n_jobs: int | None = None, options=None,
              threshold: float = 1.0, start=None, prior: float = 0.05, settle: bool = True,
              progress: Callable[[float], None] | None = None) -> CalibrationResult:
    """Fit the free parameters to the targets.

    Parameters
    ----------
    targets : sequence of Target
    free : sequence of FreeParameter
        Keys and bounds (base value outside the bounds: the start is clipped to them).
    params : Parameters, str or None
        Base set (default the baseline; a file or set name such as ``"report-calibrated"``).
    method : {"lsq", "minimax"}
        Least squares (default) or the smallest largest residual.
    starts : int
        Starts from a Latin-hypercube design over the bounds (default 4), run in parallel.
    seed : int
        Seed of the design.
    include_base : bool
        Also start from the base values (default True).
    max_nfev : int
        Evaluations per start of the least-squares stage.
    n_jobs : int, optional
        Parallel workers (default one per core; 1 runs serially).
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.
    threshold : float
        Identifiability threshold, see :func:`identifiability`.
    prior : float
        Weight of a weak pull of each free key towards its base value, per unit of its range
        (residual ``prior * (u - u_base)``, least squares only; default 0.05, i.e. moving a key
        across its whole range costs a twentieth of a tolerance). It keeps the directions
        the data cannot determine at the documented base values instead of wherever a start
        left them; 0 switches it off.
    settle : bool
        After the fit, put each key that the data cannot determine (an undetermined
        combination made of that key alone, coefficient > 0.95) back to its base value, when
        that costs no target more than 1 % of its tolerance (default True): the file then
        does not carry values the data did not choose.
    start : Mapping or sequence of Mapping, optional
        Further starts, ``{key: value}`` each (e.g. previous fits' :attr:`~CalibrationResult.
        values`, for warm starts); keys left out start from the base value.
    progress : callable, optional
        Called with the fraction of starts done.

    Returns
    -------
    CalibrationResult

    Raises
    ------
    ValueError
        No targets, no free keys, duplicate free keys or an unknown method.
    """
    from scipy.stats import qmc

    targets, free = tuple(targets), tuple(free)
    if not targets or not free:
        raise ValueError("calibrate needs at least one target and one free parameter")
    if len({fp.key for fp in free}) != len(free):
        raise ValueError("a free parameter is given twice")
    if method not in ("lsq", "minimax"):
        raise ValueError(f"method must be 'lsq' or 'minimax', got {method!r}")
    base = base_parameters(params)
    for fp in free:
        base.replace(**{fp.key: fp.lower})  # unknown keys and bad bounds fail early
    t0 = time.time()
    problem = _Problem(targets, free, base, dict(options) if options else None, float(prior))
    design = []
    if include_base:
        design.append([fp.to_unit(parameter_value(base, fp.key)) for fp in free])
    for st in ([start] if isinstance(start, Mapping) else list(start or [])):
        design.append([fp.to_unit(float(st.get(fp.key, parameter_value(base, fp.key))))
                       for fp in free])
    if starts > 0:
        design += qmc.LatinHypercube(d=len(free), seed=seed).random(starts).tolist()
    outs = run(_fit_task, [(problem, u0, method, max_nfev) for u0 in design], n_jobs=n_jobs,
               progress=progress, chunk=1)
    key = "max_abs" if method == "minimax" else "cost"
    outs.sort(key=lambda o: o[key])
    u = np.array(outs[0]["u"])
    ev = evaluate(targets, problem.params(u), free, jacobian=True, options=options)
    if settle:
        u, ev = _settle(problem, u, ev, threshold, method)
    p_fit = problem.params(u)
    ev0 = evaluate(targets, base, options=options)
    ident = identifiability(problem.jac_u(ev, u), [fp.key for fp in free], threshold)
    values = {fp.key: fp.from_unit(float(x)) for fp, x in zip(free, u, strict=True)}
    date = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return CalibrationResult(p_fit, base, free, values, targets, ev0.values, ev.values,
                             problem.residuals(ev), ev.details, ev0.details, ident, method,
                             tuple(outs), time.time() - t0, date)


# ---------------------------------------------------------------------------- the file
def _toml_float(x: float) -> str:
    text = repr(float(x))
    return text if any(c in text for c in ".einf") else text + ".0"


def write_parameter_file(result: CalibrationResult, path=None, targets_label: str = "") -> str:
    """The calibrated set as a parameter file holding only what differs from its base.

    Every fitted key carries a provenance comment: unit, the fit's date, the bounds and their
    source, the targets, the residual, and the base value it replaces. The file loads with
    :func:`articss.load_parameters` on top of the baseline (so its base should be the
    baseline, or the file should be loaded with the same base keys set).

    Parameters
    ----------
    result : CalibrationResult
    path : str or pathlib.Path, optional
        Where to write (UTF-8); default only return the text.
    targets_label : str
        Name of the targets in the comments (e.g. ``"targets.toml (14 targets)"``).

    Returns
    -------
    str
        The TOML text.
    """
    day = result.date[:10]
    label = targets_label or f"{len(result.targets)} targets"
    rows = result.table()
    worst = max(rows, key=lambda r: abs(r["residual"]))
    lines = [
        f"# articss parameter set fitted by articss.calibration on {result.date}",
        f"# base: {result.base.source}",
        f"# targets: {label}; objective: {result.method}; "
        f"{int(result.met.sum())}/{len(rows)} targets within tolerance; "
        f"max |residual| {result.max_abs_residual:.3g} tolerances ({worst['name']})",
        "# Only the fitted keys that differ from the base are listed; load with",
        "# articss.load_parameters(PATH) (keys left out keep their baseline value).",
        "# Undetermined parameter combinations (identifiability, s < "
        f"{result.identifiability.threshold:g}): "
        + ("; ".join(result.identifiability.undetermined) or "none"),
        "",
    ]
    top, sections = [], {}
    for fp in result.free:
        v = result.values[fp.key]
        v0 = parameter_value(result.base, fp.key)
        if abs(v - v0) <= 1e-12 * max(abs(v0), 1e-300):
            continue
        parts = fp.key.split(".")
        name = parts[-1]
        at = result.at_bounds.get(fp.key)
        comment = [f"# {_unit(fp.key)} [fitted {day}] base {v0:.6g}; range "
                   f"{fp.lower:.6g}..{fp.upper:.6g}" + (f" ({fp.source})" if fp.source else "")
                   + (f"; AT THE {at.upper()} BOUND" if at else ""),
                   f"#   fitted to {label}: {int(result.met.sum())}/{len(rows)} within "
                   f"tolerance, max |residual| {result.max_abs_residual:.3g} "
                   f"({worst['name']}: {worst['fitted']:.4g} vs {worst['target']:.4g})"]
        # 5 significant digits: the fit does not determine more (write the raw value and
        # the file claims a precision the data cannot give)
        entry = [f"{name} = {_toml_float(float(f'{v:.5g}'))}  {comment[0]}"] + comment[1:]
        if len(parts) == 1:
            top += entry
        else:
            sections.setdefault(".".join(parts[:-1]), []).extend(entry)
    lines += top
    for sec, entry in sections.items():
        lines += ["", f"[{sec}]"] + entry
    text = "\n".join(lines) + "\n"
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text
