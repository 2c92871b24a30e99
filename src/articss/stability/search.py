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

import dataclasses
from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq, minimize_scalar

from ..checks import KMH, SpeedUnitWarning, check_speed
from ..models.base import SecondOrderModel
from ..models.lateral import LateralModel
from ..models.speed_families import as_speed_model
from ..parallel import blas_limits
from . import modal
from .engines import RE_TOL, WATCH, DenseSpectrum, FirstOrderSpectrum, Sample, SparseSpectrum
from .newton import track_critical_speed
from .results import CriticalSpeedResult, LongConsistResult
from .scaling import warn_if_ill_conditioned

__all__ = [
    "CriticalSpeedResult",
    "first_order",
    "critical_speed",
    "spectral_abscissa",
    "KMH",
    "METHODS",
    "AUTO_DENSE_MAX_STATES",
    "LongConsistResult",
    "track_long_consist",
    "verify_crossing",
]

#: Default largest adaptive step (km/h) of the dense and sparse methods.
STEP_MAX = 60.0


def first_order(model):
    """Canonical first-order form of a model: ``model.first_order()``.

    Parameters
    ----------
    model : FirstOrderModel or callable
        Any model of the protocol (:class:`articss.models.base.FirstOrderModel`: second-order
        models, loops, speed families) or a callable ``V (m/s) -> control.StateSpace``.

    Returns
    -------
    articss.models.base.FirstOrderForm
        With ``A(V)`` and ``dA(V)``: :class:`~articss.models.base.FirstOrder` (exact) or
        :class:`~articss.models.speed_families.SampledFirstOrder`.
    """
    return as_speed_model(model).first_order()


def spectral_abscissa(model, speed: float, derivative: bool = False):
    """Largest real part of the eigenvalues at ``speed`` (1/s), optionally with d/dV.

    Parameters
    ----------
    model : FirstOrderModel or callable
        As :func:`critical_speed`.
    speed : float
        m/s.
    derivative : bool
        Also return ``d alpha / dV`` (1/m) from the eigenvalue derivative
        ``w^H (dA/dV) v / (w^H v)`` of the rightmost eigenvalue (``dA/dV`` by central
        differences for a speed family).

    Returns
    -------
    float or (float, float)
    """
    fo = as_speed_model(model).first_order()
    v = check_speed(speed)
    with blas_limits():
        if not derivative:
            return float(np.linalg.eigvals(fo.A(v)).real.max())
        lam, wl, vr = sla.eig(fo.A(v), left=True, right=True)
    i = int(np.argmax(lam.real))
    w, x = wl[:, i], vr[:, i]
    dlam = (w.conj() @ fo.dA(v) @ x) / (w.conj() @ x)
    return float(lam[i].real), float(dlam.real)


#: Methods of :func:`critical_speed`; see ``docs/performance.md``.
METHODS = ("auto", "dense", "sparse", "scan", "track")

#: ``method="auto"`` uses the dense solver up to this many states; above, the tracker for a
#: lateral model of an articss consist and the sparse search for any other model
#: (dense eigen-solves cost ~n^3: 12 ms at 196 states, ~0.6 s at 900, ~50 s at 3600).
AUTO_DENSE_MAX_STATES = 1000

def _resolve_method(method: str, model) -> str:
    """The one place where ``method=`` is resolved (no silent fallbacks elsewhere)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if not isinstance(model, SecondOrderModel):
        # Known by its first-order form only: dense eigen-solves of A(V) (FirstOrderSpectrum).
        if method in ("sparse", "track"):
            raise ValueError(f"method={method!r} needs the second-order matrices M, C(V), K; a "
                             f"{model.kind!r} model has only its first-order form A(V): use "
                             "method='dense' or 'scan'")
        return "scan" if method == "scan" else "dense"
    if method == "track" and not _trackable(model):
        raise ValueError("method='track' needs a lateral model of an articss consist (its seeds "
                         "are the long-train limit and a short consist of the same layout); "
                         f"got a {model.kind!r} model")
    if method != "auto":
        return method
    if 2 * model.n_dof <= AUTO_DENSE_MAX_STATES:
        return "dense"
    return "track" if _trackable(model) else "sparse"


def _trackable(model) -> bool:
    # The tracker's seeds rebuild the consist with the model's options: a lateral model of
    # an articss consist (not a closed loop, whose seeds would lack the feedback).
    return isinstance(model, LateralModel) and model.consist is not None


def _critical_speed_track(model, vmin_kmh, vmax_kmh, tol_kmh, verify, fallback, progress):
    """``method="track"``: Newton on (omega, V) from two seeds (:mod:`articss.stability.newton`)."""
    res = track_long_consist(model, tol_kmh=tol_kmh, verify=verify, progress=progress)
    best = res.best
    iterations = sum(r.iterations for _, r in res.candidates)
    why = None
    if best is None:
        why = "no seed converged to a destabilising crossing: " + "; ".join(
            f"{name}: {r.message}" for name, r in res.candidates)
    elif not vmin_kmh <= best.speed_kmh <= vmax_kmh:
        why = (f"the tracked crossing {best.speed_kmh:.2f} km/h lies outside the searched "
               f"range {vmin_kmh:g}-{vmax_kmh:g} km/h")
    elif best.confirmed is False:
        why = f"the verification refuted the tracked crossing ({best.verified})"
    if why is not None:
        r = fallback()
        note = f"track: {why}; fell back to method={r.method!r}"
        return dataclasses.replace(r, notes=r.notes + (note,))
    lam = 2j * np.pi * best.frequency_hz
    mode = modal.mode_from_eigenpair(lam, best.mode_shape, best.labels)
    seeds = ", ".join(f"{name} seed {r.history[0][0]:.2f} km/h"
                      for name, r in res.candidates if r.history)
    verified = best.verified or ("not verified: the first crossing is assumed from the seeds "
                                 f"({seeds}); verify='window' or 'full' checks it")
    return CriticalSpeedResult(float(best.speed_kmh), mode.frequency_hz, mode.damping_ratio,
                               best.largest_element, mode, vmin_kmh, vmax_kmh,
                               ((float(best.speed_kmh), None),), False, iterations, "track",
                               verified, (f"track: {best.message}",))


def _next_step(s: Sample, thr: float, step_max: float, tol: float) -> float:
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


def _suspicious(a: Sample, b: Sample, thr: float, tol: float) -> bool:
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


def _newton_root(lo: Sample, hi: Sample, f: Callable[[float], Sample], thr: float,
                 tol: float) -> tuple[float, Sample]:
    """Root of ``alpha(V) = thr`` in a bracket: Newton on the rightmost eigenvalue with its
    exact derivative, from the other end of the bracket when a step from the latest iterate
    leaves it, and bisection when both do."""

    def newton(s: Sample) -> float:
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
    verify: bool | str = False,
) -> CriticalSpeedResult:
    """Lowest speed at which the lateral model becomes unstable (hunting).

    Parameters
    ----------
    model_or_consist : FirstOrderModel, Consist or callable
        Any model of the protocol (:class:`articss.models.base.FirstOrderModel`; a consist is
        assembled as a lateral model), a speed family (:func:`articss.speed_family`) or a
        callable ``V (m/s) ->
        control.StateSpace`` such as ``lambda V: control.feedback(lat.state_space(V), K)``
        (wrapped as a speed family; ``dA/dV`` by central differences, said in ``notes``).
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
        Measured: with 240 km/h the search misses the car-body instability windows
        (~80-150 km/h, below the hunting crossing) of low secondary lateral damping at 12
        of 100 points of a conicity x ``c_sy`` map that the default finds.
    progress : callable, optional
        Called with the fraction of the range scanned (0..1).
    method : {"auto", "dense", "sparse", "scan", "track"}
        ``"dense"``: adaptive scan with a dense eigenvalue solve (eigenvalues only) per speed,
        exact eigenvalue derivatives from an ``n x n`` LU of the quadratic matrix, a
        tangent guard for hidden crossings and Newton refinement; the spectral abscissa is
        global. ``"sparse"``: the same scan, with shift-invert Arnoldi on the sparse quadratic
        pencil in the frequency window ``window_hz`` (cost ~linear in the number of cars;
        modes outside the window are not seen). ``"scan"``: the original fixed-grid scan with
        full left/right eigenvector solves and bisection (reference). ``"track"``: Newton on
        ``(omega, V)`` for ``det Q(i omega, V) = 0`` with banded LUs (cost ~linear in the
        number of cars, milliseconds at 200 cars), from two seeds, the long-train limit
        (:func:`articss.stability.long_train.long_train_limit`) and the critical point of the same
        layout shortened to 10 cars per articulated block; it returns the first crossing only
        if the seeds lead to it (``docs/long-trains.md``), which ``verify`` checks. When no
        seed converges, the crossing lies outside ``[vmin_kmh, vmax_kmh]`` or a verification
        refutes it, it falls back to ``"sparse"`` (or ``"dense"``) and says so in
        ``notes``. ``"auto"`` (default): ``"dense"`` up to :data:`AUTO_DENSE_MAX_STATES`
        states; above, ``"track"`` for a lateral model of an articss consist and
        ``"sparse"`` otherwise; the method used is recorded in the result. A model known by
        its first-order form only (a speed family, an output-feedback loop with controller
        states) has ``"dense"`` (eigenvalues and left/right eigenvectors of ``A(V)``,
        :class:`articss.stability.engines.FirstOrderSpectrum`) and ``"scan"``; ``"sparse"`` and
        ``"track"`` raise for it.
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
    verify : bool or {"window", "full"}
        ``"track"`` only. ``False`` (default): no verification (``verified`` says so).
        ``True``/``"window"``: a scanning search on ``[v - 2, v + 2]`` km/h confirms that the
        model is stable just below the answer and crosses there. ``"full"``: a scanning
        search from ``vmin_kmh`` (the scanning methods' own guarantee, at their cost).

    Returns
    -------
    CriticalSpeedResult
        ``speed_kmh is None`` when the model is stable throughout the range.

    Raises
    ------
    ValueError
        For a non-positive, non-finite or empty speed range or tolerance, an unknown method,
        ``window_hz`` with a method other than ``"sparse"``, a second-order method for a
        first-order-only model, or a speed family whose callable fails
        (:class:`articss.models.speed_families.FamilyError`).
    TypeError
        For something that is neither a model, a consist nor a callable.
    RuntimeError
        If the sparse eigen-solver does not converge (use ``method="dense"``).
    """
    model = as_speed_model(model_or_consist)
    for name, val in (("vmin_kmh", vmin_kmh), ("vmax_kmh", vmax_kmh), ("tol_kmh", tol_kmh),
                      ("step_kmh", 1.0 if step_kmh is None else step_kmh)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if vmax_kmh <= vmin_kmh:
        raise ValueError(f"vmax_kmh ({vmax_kmh}) must exceed vmin_kmh ({vmin_kmh})")
    resolved = _resolve_method(method, model)
    if resolved not in ("sparse", "track"):  # LU-based tracking is not hurt by the skin
        warn_if_ill_conditioned(model, f"method={resolved!r}")
    if window_hz is not None and resolved != "sparse":
        raise ValueError(f"window_hz applies to method='sparse' only (resolved {resolved!r})")
    if first_crossing_only and resolved == "scan":
        raise ValueError("first_crossing_only applies to method='dense' or 'sparse' only")
    if verify not in (False, True, "window", "full"):
        raise ValueError(f"verify must be False, True, 'window' or 'full', got {verify!r}")
    if verify and resolved != "track":
        raise ValueError(f"verify applies to method='track' only (resolved {resolved!r})")
    if resolved == "track":
        scanning = "dense" if 2 * model.n_dof <= AUTO_DENSE_MAX_STATES else "sparse"

        def fallback():
            return critical_speed(model, vmin_kmh, vmax_kmh, tol_kmh, step_kmh, progress,
                                  scanning, None, first_crossing_only, limit_blas)

        res = _critical_speed_track(model, vmin_kmh, vmax_kmh, tol_kmh, verify, fallback,
                                    progress)
        if progress is not None:
            progress(1.0)
        return res
    if resolved == "scan":
        return _critical_speed_scan(model, vmin_kmh, vmax_kmh, tol_kmh,
                                    10.0 if step_kmh is None else step_kmh, progress)
    step_max = STEP_MAX if step_kmh is None else float(step_kmh)
    if not isinstance(model, SecondOrderModel):
        engine = FirstOrderSpectrum(model)
    elif resolved == "dense":
        engine = DenseSpectrum(model)
    else:
        engine = SparseSpectrum(model, window_hz)
    # A longer step keeps the watch assumption's slope bound (WATCH per STEP_MAX): the
    # watch window grows with it; a shorter one keeps the window (a stricter bound).
    engine.watch = WATCH * max(1.0, step_max / STEP_MAX)
    # One BLAS-limit context per search (entering it costs ~1.3 ms, a seventh of a solve).
    import contextlib

    with blas_limits() if limit_blas else contextlib.nullcontext():
        res = _adaptive_search(model, engine, vmin_kmh, vmax_kmh, tol_kmh, step_max, progress,
                               first_crossing_only)
    if isinstance(engine, FirstOrderSpectrum):
        res = dataclasses.replace(res, notes=res.notes + (_first_order_note(model),))
    if step_max > STEP_MAX:
        res = dataclasses.replace(res, notes=res.notes + (_long_step_note(step_max),))
    return res


def _long_step_note(step_max: float) -> str:
    """What a scan step longer than the default assumes (it travels with the result)."""
    return (f"largest scan step {step_max:g} km/h (default {STEP_MAX:g}): the hidden-crossing "
            f"guard assumes every eigenvalue branch concave or convex over up to "
            f"{step_max:g} km/h, so an instability window below the reported crossing can be "
            "missed (measured: car-body windows of low secondary lateral damping at 240 km/h, "
            "docs/performance.md)")


def _first_order_note(model) -> str:
    """What a first-order-only search used for its eigenvalue derivatives."""
    return (f"{model.kind} model without second-order matrices: eigenvalues of A(V) by dense "
            f"eig; dA/dV {model.first_order().derivative}")


def _adaptive_search(model, engine, vmin_kmh, vmax_kmh, tol_kmh, step_max, progress,
                     first_only) -> CriticalSpeedResult:
    """Steps 1-3 of the dense/sparse search (see ``docs/performance.md``)."""
    thr = RE_TOL
    count = [0]
    cache: dict[float, Sample] = {}

    def f(vk: float) -> Sample:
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

    notes = () if isinstance(model, SecondOrderModel) else (_first_order_note(model),)
    grid = np.unique(np.append(np.arange(vmin_kmh, vmax_kmh, step_kmh), vmax_kmh))
    vals = []
    for k, vk in enumerate(grid):
        a, da = alpha(vk, True)
        vals.append((a, da * KMH))  # derivative per km/h
        if progress is not None:
            progress((k + 1) / len(grid))

    def unstable(a):
        return a > RE_TOL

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
        return brentq(lambda v: alpha(v) - RE_TOL, lo, hi, xtol=tol_kmh)

    crossings = [(root(lo, hi), rising) for lo, hi, rising in events]
    ranges = _unstable_ranges(crossings, vmin_kmh, unstable(vals[0][0]))
    if not ranges:
        return CriticalSpeedResult(None, None, None, None, None, vmin_kmh, vmax_kmh, (), False,
                                   count[0], "scan", notes=notes)
    v_crit = ranges[0][0]
    at_vmin = unstable(vals[0][0])
    import warnings

    with warnings.catch_warnings():  # a crossing inside the caller's km/h range is no unit slip
        warnings.simplefilter("ignore", SpeedUnitWarning)
        result = modal.modes(model, v_crit * KMH)
    crit = max(result.modes, key=lambda m: m.eigenvalue.real)
    return CriticalSpeedResult(float(v_crit), crit.frequency_hz, crit.damping_ratio,
                               crit.largest_element, crit, vmin_kmh, vmax_kmh, tuple(ranges),
                               at_vmin, count[0] + 1, "scan", notes=notes)


# ------------------------------------------------------------------ method="track"
#: Half-width (km/h) of the window searched by ``verify="window"``.
VERIFY_DELTA_KMH = 2.0


def verify_crossing(model, speed: float, verify="window", vmin_kmh: float = 20.0,
                    tol_kmh: float = 0.01) -> str:
    """Check a tracked crossing with a scanning search around or below it.

    Parameters
    ----------
    model : SecondOrderModel
        The model.
    speed : float
        The tracked crossing, km/h.
    verify : {True, "window", "full"}
        ``"window"`` (or True): a scanning search (dense or sparse by size,
        ``first_crossing_only``) on ``[speed - 2, speed + 2]`` km/h: stable at the lower end,
        first crossing at ``speed``. It cannot exclude a crossing below ``speed - 2``
        followed by re-stabilisation. ``"full"``: from ``vmin_kmh`` (the scanning search's
        own guarantee).
    vmin_kmh : float
        Lower end of ``"full"``, km/h.
    tol_kmh : float
        Agreement accepted, km/h.

    Returns
    -------
    str
        Starts with ``"confirmed"``, ``"refuted"`` or ``"not run"``, then what was run.
    """
    if verify not in (True, "window", "full"):
        raise ValueError(f"verify must be True, 'window' or 'full', got {verify!r}")
    lo = speed - VERIFY_DELTA_KMH if verify in (True, "window") else vmin_kmh
    hi = speed + VERIFY_DELTA_KMH
    if lo <= 0:
        return f"not run: the verification range would start at {lo:.3g} km/h"
    # a scanning method explicitly: "auto" would choose this tracker for a long consist
    scanning = "dense" if 2 * model.n_dof <= AUTO_DENSE_MAX_STATES else "sparse"
    r = critical_speed(model, vmin_kmh=lo, vmax_kmh=hi, tol_kmh=tol_kmh, method=scanning,
                       first_crossing_only=True)
    where = f"critical_speed({r.method}) on {lo:.2f}-{hi:.2f} km/h"
    if r.speed_kmh is None:
        return f"refuted: {where} finds no crossing"
    if r.unstable_at_vmin:
        return f"refuted: {where} is already unstable at {lo:.2f} km/h"
    diff = abs(r.speed_kmh - speed)
    verdict = "confirmed" if diff <= max(tol_kmh, 1e-6) else "refuted"
    return f"{verdict}: {where} finds the first crossing at {r.speed_kmh:.4f} km/h " \
           f"(|diff| {diff:.2g} km/h)"


def track_long_consist(model, *, short_cars: int = 10, tol_kmh: float = 0.01,
                       verify=False, progress: Callable[[float], None] | None = None
                       ) -> LongConsistResult:
    """Critical speed of a long consist from two tracked seeds: the bulk and the ends.

    The recipe of ``docs/long-trains.md``. The long-train limit is a bulk quantity; modes at
    the ends of a train (end trucks and cars, Model I end joints, conventional vehicles) can
    become unstable first, and being localised their crossing hardly depends on the length.
    So two seeds are tracked on ``model``: the long-train limit of its parameters (bulk) and
    the critical point of the same consist with every articulated block shortened to
    ``short_cars`` cars (its first crossing is an end mode whenever an end mode is below its
    bulk crossing, and the bulk crossing only falls with length). The lowest converged
    destabilising crossing is returned.

    Assumptions (not checked unless ``verify``): the end modes have converged at
    ``short_cars``; each seed's Newton iteration lands on the first crossing of its kind; no
    other bulk branch than the one continuing the ring's first instability goes unstable
    first.

    Parameters
    ----------
    model : LateralModel
        Of an all-articulated (Model I or II) or mixed consist without per-element overrides
        breaking the periodicity of the inner cells.
    short_cars : int
        Cars per articulated block of the short consist (>= 2).
    tol_kmh : float
        As :func:`track_critical_speed`, km/h.
    verify : bool or {"window", "full"}
        Verification of the chosen crossing, as :func:`track_critical_speed`.
    progress : callable, optional
        Called with the fraction done (0..1) after each stage (the short consist, the
        limit, each tracked seed).

    Returns
    -------
    LongConsistResult
    """
    from ..models.factory import ModelPoint
    from .long_train import long_train_limit

    if short_cars < 2:
        raise ValueError(f"short_cars must be >= 2, got {short_cars}")
    point = ModelPoint.of(model)
    params = point.params
    if point.blocks is None:
        short = dataclasses.replace(point, n_cars=min(point.n_cars, short_cars))
        cell_model = point.consist_model
    else:
        short = dataclasses.replace(point, blocks=[
            b if b == "conventional" else min(b, short_cars) for b in point.blocks])
        cell_model = "II"

    def report(fraction):
        if progress is not None:
            progress(fraction)

    ref = critical_speed(short.model(), method="dense", first_crossing_only=True)
    report(0.3)
    # only the pinch point is used: a rough ring onset to start its iteration is enough
    lim = long_train_limit(params, cell_model, check=False, options=model.options,
                           bloch_tol_kmh=0.5)
    report(0.5)
    seeds = [("bulk", lim.speed_kmh, lim.frequency_hz, lim.spatial_rate_per_m)]
    if ref.speed_kmh is not None and not ref.unstable_at_vmin:
        seeds.append(("short", ref.speed_kmh, ref.frequency_hz, None))
    cands = []
    for name, sv, sf, beta in seeds:
        if sv is None:
            continue
        cands.append((name, track_critical_speed(model, sv, sf, tol_kmh=tol_kmh,
                                                 beta_per_m=beta)))
        report(0.5 + 0.4 * len(cands) / len(seeds))
    good = [r for _, r in cands if r.converged and r.crossing_slope > 0]
    best = min(good, key=lambda r: r.speed_kmh) if good else None
    if best is not None and verify:
        best = dataclasses.replace(best, verified=verify_crossing(model, best.speed_kmh, verify,
                                                                  20.0, tol_kmh))
    return LongConsistResult(best, tuple(cands), ref.speed_kmh, lim.speed_kmh)

