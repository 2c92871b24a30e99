"""Parameter maps by continuation: each point's crossing from its neighbour's.

A map point costs the dense search 5-7 full eigenvalue solves (``docs/performance.md``);
neighbouring points of a map have nearly the same critical point. Here the points of a map
are visited in *serpentine* order (every consecutive pair are grid neighbours: one axis, one
step, also at the end of a row), cut into contiguous *strips*, one strip per parallel task;
a strip's first point runs the ordinary search (the dense default), and every further point
is continued from its predecessor:

1. **Newton from the neighbour.** :func:`articss.stability.newton.track_critical_speed` from the
   neighbour's critical point ``(omega, V)``, started from the neighbour's own right and left
   null vectors of ``Q(i omega, V)`` (banded LUs, 3 steps, ~0.7 ms at 10 cars), within a
   trust radius (:attr:`ContinuationOptions.radius_kmh`). From the neighbour's vectors the
   first step is first-order perturbation of the neighbour's eigenvalue, so Newton follows
   *that* branch; from a random vector it went to whichever member of the hunting band
   (~10 eigenvalues within 0.1 Hz at 10 cars) is nearest, 6 of 49 points of one map row.
   The result is *a* crossing ``V_c`` of the neighbour's critical branch: ``i omega`` an
   eigenvalue at ``V_c``, destabilising (``d Re(lambda) / dV > 0``).
2. **Window verification** (:attr:`ContinuationOptions.verify` ``"window"``, default): all
   eigenvalues at ``V_c - tol/2`` (one full ``eigvals``, 196 for 10 cars) have real parts
   at most the dense search's threshold (:data:`articss.stability.engines.RE_TOL`). An eigenvalue
   unstable there is an *earlier* crossing that is still open at ``V_c`` -- a switch of the
   critical mode between the neighbours, or another member of the hunting band overtaking
   the followed one -- and it is continued in its place (Newton from its frequency, up to
   :attr:`ContinuationOptions.retries` times, each verified again).
   ``"scan"``: the dense search (``method="dense"``, ``first_crossing_only``) on
   ``[vmin, V_c - tol/2]`` with largest step :attr:`ContinuationOptions.span_kmh` must find
   the model *stable throughout* (the first version's certificate; with the default 60 km/h
   it is the dense default's own standard and costs as many solves).

Any doubt -- Newton not converged or outside its radius, a stabilising crossing, a crossing
outside ``(vmin, vmax]``, a verification that still fails -- falls back to the point's
ordinary search (the dense default), and the row says so (``obtained="fallback"``, the
reason in its ``verified`` and the last of its ``notes``). A point whose neighbour has no
crossing to continue (stable throughout, unstable at ``vmin``) and a strip's first point run
the ordinary search (``obtained="direct"``). A continued row's ``verified`` says what was
run.

Guarantee
---------
A window-verified point: (a) an eigenvalue is on the imaginary axis at ``V_c`` and becoming
unstable (Newton's residual, the crossing slope); (b) every eigenvalue is stable at
``V_c - tol/2``. So no mode that went unstable below ``V_c`` is still unstable there (no
mode switch, no earlier band member is missed), and ``V_c`` is the first crossing *above
the stable speed* ``V_c - tol/2``, to the search tolerance. What (b) cannot see is an
instability *window* wholly below ``V_c - tol/2`` (a mode unstable over some range that
re-stabilises before the crossing) which the neighbour did not have: it would have to open
between two grid neighbours, because every strip starts from the dense default's answer
(samples every 60 km/h from ``vmin`` with the hidden-crossing guard) and every fallback is
one. The dense default itself misses windows narrower than its guard resolves; the window
verification adds the assumption that no window is born between neighbours. ``{"verify":
"scan"}`` removes that assumption (the dense default's standard at every point, at its
cost); ``continuation=False`` gives the dense default's own search at every point.

Measured, the blind spot is real: on a conicity x ``c_sy`` map (conicity 0.015-0.04, secondary
lateral damping 0-0.15 of the baseline, 5 cars, 10 x 10) low damping gives a car-body
instability window from ~100 km/h below the hunting crossing; where the window opens between
neighbours, 7 of 100 continued points reported the hunting crossing (up to 233 km/h too
high) where the dense default finds the window (``tests/studies/test_continuation.py``). That is why
studies leave continuation off by default (``continuation=False``) and why every continued
row's ``verified`` names what was not excluded; ``{"verify": "scan"}`` gets those points
right, at the dense search's cost.

Measured on the goal-4 map (``docs/performance.md``, ``benchmarks/bench_parameter_map.py``):
2490 of 2500 points continued, 10 strip starts, no fallback; every point equal to the dense
default map (max |dV| 3.6e-5 km/h, identical outcomes and critical-mode locations); 17.8-21.0
s against 105.8-114.9 s for the dense default at every point on 2 cores (5.0-6.0x in the
same run). A continued point costs ~15 ms of one core: one ``eigvals``
(8-9.5 ms, the floor), the model build (2.2 ms) and Newton (0.7 ms).

Why strips of rows rather than anything else: the points of one strip depend on each other,
so a strip is one parallel task; contiguous pieces of the serpentine order keep every step a
grid neighbour (the seed is good) while giving the workers enough independent tasks
(:func:`strips`: :data:`STRIPS` strips of :data:`MIN_STRIP` to :data:`MAX_STRIP` points,
the same whatever the workers or backend, so that the same call gives the same map; each
strip starts with one ordinary search, 0.4 % of a 50 x 50 map).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["OBTAINED", "ContinuationOptions", "continuation_options", "serpentine", "strips",
           "run_strip", "applies", "point_model"]

#: How a point of a map was obtained (the ``obtained`` column of a study table):
#: ``"direct"`` (the point's ordinary search: continuation off or not applicable, the first
#: point of a strip, or a neighbour without a crossing to continue), ``"continued"``
#: (Newton from the neighbour, then verified: the row's ``verified`` says how),
#: ``"fallback"`` (continuation tried and rejected; the ordinary search gave the answer).
OBTAINED = ("direct", "continued", "fallback")

#: Verifications of a continued point (:attr:`ContinuationOptions.verify`).
VERIFY = ("window", "scan")
#: Default largest step (km/h) of the ``verify="scan"`` certificate: the dense default's.
SPAN_KMH = 60.0
#: Default number of times an eigenvalue found unstable by the window verification is
#: continued in place of the refused crossing.
RETRIES = 2
#: Default trust radius (km/h) of the Newton continuation around the neighbour's speed.
RADIUS_KMH = 30.0
#: Default distance (km/h) below the neighbour's critical speed at which Newton starts
#: when it has no null vectors of the neighbour (``warm=False``).
SEED_BELOW_KMH = 3.0
#: Default number of strips of a map (enough parallel tasks for a few workers: 10 strips
#: of 250 points keep 2 workers ~95 % busy on the goal-4 map).
STRIPS = 10
#: Fewest points per strip by default (a strip starts with one ordinary search).
MIN_STRIP = 10
#: Most points per strip by default.
MAX_STRIP = 250
# The dense search's default tolerance (studies use it): the answer is certified to it.
_TOL_KMH = 0.01


@dataclass(frozen=True)
class ContinuationOptions:
    """Options of the continuation of a parameter map (``continuation=`` of the studies).

    Attributes
    ----------
    verify : {"window", "scan"}
        How a continued crossing is verified (module docstring): ``"window"`` (default) one
        full eigenvalue solve just below it; ``"scan"`` the dense search from ``vmin`` up to
        just below it with largest step ``span_kmh``.
    span_kmh : float
        Largest step (km/h) of the ``"scan"`` certificate (default :data:`SPAN_KMH`, 60: the
        dense default's own standard; 240 is the ``step_kmh=240`` option's).
    radius_kmh : float
        Trust radius (km/h) of Newton around its seed (default :data:`RADIUS_KMH`).
    seed_below_kmh : float
        Without the neighbour's null vectors (``warm=False``, or a neighbour whose own
        Newton did not reproduce its crossing), Newton starts this far (km/h) below the
        neighbour's critical speed, at its frequency (default :data:`SEED_BELOW_KMH`); with
        them it starts at the neighbour's point. From a random vector at that point it
        went to a later member of the hunting band where the critical speed falls along
        the strip (10 of 100 points of two rows of the goal-4 map refused by the
        certificate, 2 of 100 from 3 km/h below; ``docs/long-trains.md`` measured the same
        for consist lengths).
    strip : int or None
        Points per strip (one parallel task); default :func:`strips`' (independent of the
        workers, so that the map is too).
    retries : int
        ``"window"``: how many times an eigenvalue found unstable just below a refused
        crossing is continued in its place before the point falls back (default
        :data:`RETRIES`).
    warm : bool
        Start Newton from the neighbour's null vectors (default True); False: from a fixed
        random vector, ``seed_below_kmh`` below the neighbour (the first version; measured in
        ``docs/performance.md``).
    """

    verify: str = "window"
    span_kmh: float = SPAN_KMH
    radius_kmh: float = RADIUS_KMH
    seed_below_kmh: float = SEED_BELOW_KMH
    strip: int | None = None
    retries: int = RETRIES
    warm: bool = True


def continuation_options(continuation, method: str, full_search: bool, plant=None):
    """Resolve the ``continuation=`` argument of :func:`articss.studies.grid`/``sweep``.

    Parameters
    ----------
    continuation : None, bool or Mapping
        ``None``: on where it applies (``method`` ``"auto"`` or ``"dense"``,
        ``full_search=False``), off otherwise. ``True``: on, and an error where it cannot
        apply. ``False`` (the studies' default): off (every point by its ordinary search).
        A Mapping: on, with :class:`ContinuationOptions` fields.
    method : str
        The study's critical-speed method.
    full_search : bool
        The study's ``full_search``.
    plant : callable, optional
        The study's ``plant``: a user's plant has no banded dynamic stiffness for the Newton
        step, so continuation does not apply to it.

    Returns
    -------
    ContinuationOptions or None
        None when continuation is off.

    Raises
    ------
    ValueError
        An unknown option or value, or continuation asked for where it cannot apply.
    """
    if continuation is False:
        return None
    fits = method in ("auto", "dense") and not full_search and plant is None
    if continuation is None:
        return ContinuationOptions() if fits else None
    if continuation is True:
        opts = ContinuationOptions()
    elif isinstance(continuation, Mapping):
        names = {f.name for f in dataclasses.fields(ContinuationOptions)}
        bad = sorted(set(continuation) - names)
        if bad:
            raise ValueError(f"unknown continuation option(s) {bad}; known: {sorted(names)}")
        opts = ContinuationOptions(**continuation)
    else:
        raise ValueError("continuation must be None, True, False or a mapping of options "
                         f"{[f.name for f in dataclasses.fields(ContinuationOptions)]}, "
                         f"got {continuation!r}")
    for name in ("span_kmh", "radius_kmh", "seed_below_kmh"):
        val = getattr(opts, name)
        number = not isinstance(val, bool) and isinstance(val, (int, float))
        if not (number and np.isfinite(val)
                and (val >= 0 if name == "seed_below_kmh" else val > 0)):
            bound = ">= 0" if name == "seed_below_kmh" else "> 0"
            raise ValueError(f"continuation {name} must be a finite number {bound}, "
                             f"got {val!r}")
    if opts.strip is not None and (isinstance(opts.strip, bool) or not isinstance(
            opts.strip, (int, np.integer)) or opts.strip < 1):
        raise ValueError(f"continuation strip must be an integer >= 1, got {opts.strip!r}")
    if not isinstance(opts.verify, str) or opts.verify not in VERIFY:
        raise ValueError(f"continuation verify must be one of {VERIFY}, got {opts.verify!r}")
    if isinstance(opts.retries, bool) or not isinstance(opts.retries, (int, np.integer)) \
            or opts.retries < 0:
        raise ValueError(f"continuation retries must be an integer >= 0, got "
                         f"{opts.retries!r}")
    if not isinstance(opts.warm, (bool, np.bool_)):
        raise ValueError(f"continuation warm must be True or False, got {opts.warm!r}")
    if not fits:
        raise ValueError("continuation applies to the dense first-crossing search of the "
                         "articss model (method 'auto' or 'dense', full_search=False, no "
                         f"plant=); got method={method!r}, full_search={full_search}"
                         + (", a plant" if plant is not None else ""))
    return opts


def serpentine(shape: Sequence[int]) -> list[int]:
    """Flat indices (last axis fastest) of a grid in serpentine (boustrophedon) order.

    Parameters
    ----------
    shape : sequence of int
        Points per axis.

    Returns
    -------
    list of int
        Every flat index once; consecutive ones are grid neighbours (one axis, one step).
    """
    idx = np.arange(int(np.prod(shape))).reshape(tuple(shape))

    def walk(a):
        if a.ndim == 1:
            return [int(i) for i in a]
        out: list[int] = []
        for k, sub in enumerate(a):
            part = walk(sub)
            out.extend(part if k % 2 == 0 else part[::-1])
        return out
    return walk(idx)


def strips(order: Sequence[int], strip: int | None = None) -> list[list[int]]:
    """Contiguous pieces of a visiting order, one parallel task each.

    The pieces depend on the order alone, never on the number of workers or the backend:
    which points start a strip (by the ordinary search) and which are continued is part of
    the result, so the same call gives the same map serially, on joblib processes or on dask.

    Parameters
    ----------
    order : sequence of int
        Point indices in visiting order (:func:`serpentine`).
    strip : int, optional
        Points per strip; default :data:`STRIPS` strips, each of at least :data:`MIN_STRIP`
        and at most :data:`MAX_STRIP` points.

    Returns
    -------
    list of list of int
    """
    order = list(order)
    if strip is None:
        strip = max(MIN_STRIP, min(MAX_STRIP, math.ceil(len(order) / STRIPS)))
    return [order[i:i + strip] for i in range(0, len(order), strip)]


def applies(model, method: str) -> bool:
    """Whether a point's search is the dense one, which continuation replaces.

    Parameters
    ----------
    model : LateralModel
        The point's model.
    method : str
        The study's method (``"auto"`` or ``"dense"``).

    Returns
    -------
    bool
    """
    from ..stability.search import AUTO_DENSE_MAX_STATES

    return method == "dense" or 2 * model.n_dof <= AUTO_DENSE_MAX_STATES


def point_model(overrides: Mapping, n_cars: int = 10, model: str = "II", params=None,
                blocks=None, options: Mapping | None = None):
    """The lateral model of one map point, as :func:`articss.studies.critical_point` builds it
    (through :class:`articss.models.factory.ModelPoint`).

    Parameters
    ----------
    overrides : Mapping
        Parameter changes of the point.
    n_cars, model : int, str
        Articulated consist (ignored when ``blocks`` is given).
    params : Parameters, optional
        Base set (default baseline).
    blocks : sequence, optional
        Mixed consist blocks, as :func:`articss.mixed`.
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.

    Returns
    -------
    LateralModel
    """
    from ..models.factory import ModelPoint

    return ModelPoint(params, n_cars, model, blocks, options).replace(overrides).model()


def _row(res, obtained: str) -> dict:
    """A :func:`articss.studies.critical_point` row of a result (first crossing only)."""
    return {**res.row(), "full_search": False, "obtained": obtained, "verified": res.verified}


def _window(model, v_kmh: float) -> np.ndarray:
    """All eigenvalues at ``v_kmh - tol/2`` (one full solve): the window verification."""
    return np.linalg.eigvals(model.state_matrix((v_kmh - _TOL_KMH / 2) / 3.6))


def _newton(model, seed_kmh, f_hz, start, opts, vmin_kmh, vmax_kmh):
    """Newton from a seed; a converged, destabilising, in-range TrackingResult or a reason."""
    from ..stability.newton import track_critical_speed

    tr = track_critical_speed(model, seed_kmh, f_hz, tol_kmh=_TOL_KMH,
                              radius_kmh=opts.radius_kmh, start=start)
    where = f"Newton from {seed_kmh:.2f} km/h, {f_hz:.3f} Hz"
    if not tr.converged:
        return f"{where}: {tr.message}"
    if tr.crossing_slope <= 0:
        return f"{where} found a stabilising crossing at {tr.speed_kmh:.2f} km/h"
    if not (vmin_kmh < tr.speed_kmh - _TOL_KMH / 2 and tr.speed_kmh <= vmax_kmh):
        return (f"{where}: the crossing {tr.speed_kmh:.2f} km/h lies outside "
                f"({vmin_kmh:g}, {vmax_kmh:g}]")
    return tr


def _continue(model, prev: Mapping, start, vmin_kmh: float, vmax_kmh: float,
              opts: ContinuationOptions):
    """Steps 1-2 of the module docstring: ``(result, tracking)``, or the reason for falling
    back."""
    from ..stability.engines import RE_TOL
    from ..stability.modal import mode_from_eigenpair
    from ..stability.results import CriticalSpeedResult
    from ..stability.search import critical_speed

    v0, f0 = prev["critical_speed_kmh"], prev["frequency_hz"]
    # From the neighbour's own vectors at its point; from 3 km/h below it without them.
    seed = v0 if start is not None else max(v0 - opts.seed_below_kmh, vmin_kmh)
    tr = _newton(model, seed, f0, start, opts, vmin_kmh, vmax_kmh)
    if isinstance(tr, str):
        return tr
    how = (f"Newton from the neighbour's {v0:.3f} km/h, {f0:.4f} Hz"
           + (" and null vectors" if start is not None else f", seeded at {seed:.2f} km/h")
           + f" ({tr.iterations} steps)")
    if opts.verify == "scan":
        top = tr.speed_kmh - _TOL_KMH / 2
        cert = critical_speed(model, vmin_kmh=vmin_kmh, vmax_kmh=top, method="dense",
                              step_kmh=opts.span_kmh, first_crossing_only=True,
                              limit_blas=False)
        if not cert.stable:
            return (f"certificate refused the continued crossing {tr.speed_kmh:.3f} km/h: the "
                    f"dense search (step {opts.span_kmh:g} km/h) on {vmin_kmh:g}-{top:.3f} km/h"
                    f" finds {cert.message}")
        verified = (f"continued: {how}; certified stable on {vmin_kmh:g}-{top:.3f} km/h by "
                    f"the dense search with step {opts.span_kmh:g} km/h "
                    f"({cert.evaluations} solves)")
        solves = cert.evaluations
    else:
        lam = _window(model, tr.speed_kmh)
        tries = []
        # An eigenvalue already unstable just below the crossing is an earlier crossing (a
        # mode switch, or another member of the hunting band): continue that one instead.
        while lam.real.max() > RE_TOL and len(tries) < opts.retries:
            top = lam[np.argmax(lam.real)]
            tries.append(f"{tr.speed_kmh:.3f} km/h refused (eigenvalue {top.real:+.3g}"
                         f"{abs(top.imag):+.4g}j unstable just below it)")
            got = _newton(model, tr.speed_kmh, abs(top.imag) / (2 * np.pi), None, opts,
                          vmin_kmh, vmax_kmh)
            if isinstance(got, str) or got.speed_kmh >= tr.speed_kmh:
                break
            tr = got
            lam = _window(model, tr.speed_kmh)
        if lam.real.max() > RE_TOL:
            return (f"window verification refused the continued crossing "
                    f"{tr.speed_kmh:.3f} km/h: {lam.real.max():.3g} 1/s unstable "
                    f"{_TOL_KMH / 2:g} km/h below it" + (f" ({'; '.join(tries)})" if tries
                                                          else ""))
        solves = 1 + len(tries)
        verified = (f"continued: {how}; window-verified: all {lam.size} eigenvalues stable "
                    f"{_TOL_KMH / 2:g} km/h below the crossing ({solves} full solve"
                    + ("s" if solves > 1 else "")
                    + (f"; {'; '.join(tries)}, then the unstable one continued" if tries
                       else "") + f"); not excluded: an instability window wholly below "
                    f"{tr.speed_kmh - _TOL_KMH / 2:.3f} km/h opened since the neighbour")
    mode = mode_from_eigenpair(2j * np.pi * tr.frequency_hz, tr.mode_shape, tr.labels)
    v = float(tr.speed_kmh)
    res = CriticalSpeedResult(v, mode.frequency_hz, mode.damping_ratio, tr.largest_element,
                              mode, vmin_kmh, vmax_kmh, ((v, None),), False, solves, "track",
                              verified, (verified,))
    return res, tr


def run_strip(calls: Sequence[Mapping], point: Callable[[Mapping], dict],
              build: Callable[[Mapping], object], *, vmin_kmh: float, vmax_kmh: float,
              method: str, opts: ContinuationOptions) -> list[dict]:
    """The points of one strip, in order, each continued from its predecessor.

    Parameters
    ----------
    calls : sequence of Mapping
        Parameter overrides of each point, consecutive ones grid neighbours.
    point : callable
        The ordinary search of one point (:func:`articss.studies.critical_point` with the
        study's settings), used for ``"direct"`` and ``"fallback"`` rows.
    build : callable
        The lateral model of one point's overrides.
    vmin_kmh, vmax_kmh : float
        The study's search range, km/h.
    method : str
        The study's method (``"auto"`` or ``"dense"``).
    opts : ContinuationOptions
        The continuation options.

    Returns
    -------
    list of dict
        One :func:`articss.studies.critical_point` row per point with an ``obtained`` entry
        (:data:`OBTAINED`); a continued or fallback row also has ``verified`` (what was
        verified, or why the point was not continued; also the last of its ``notes``).
    """
    from ..stability.newton import track_critical_speed

    rows: list[dict] = []
    prev, start = None, None
    for call in calls:
        got, model = None, None
        if prev is not None and prev["outcome"] == "critical":
            model = build(call)
            if applies(model, method):
                got = _continue(model, prev, start, vmin_kmh, vmax_kmh, opts)
        start = None
        if got is None or isinstance(got, str):
            row = point(call)
            if got is None:
                row = {**row, "obtained": "direct"}
            else:
                why = f"continuation: {got}; the ordinary search gave this point"
                row = {**row, "obtained": "fallback", "notes": [*row["notes"], why],
                       "verified": f"not continued ({why})"}
            if row["outcome"] == "critical" and opts.warm:
                # The null vectors of this point's crossing, for the next point: Newton from
                # the crossing itself (2 steps); kept only if it is that crossing.
                model = model if model is not None else build(call)
                if applies(model, method):
                    tr = track_critical_speed(model, row["critical_speed_kmh"],
                                              row["frequency_hz"], tol_kmh=_TOL_KMH,
                                              radius_kmh=opts.radius_kmh)
                    if tr.converged and abs(tr.speed_kmh - row["critical_speed_kmh"]) \
                            <= _TOL_KMH:
                        start = tr
        else:
            res, tr = got
            row = _row(res, "continued")
            start = tr if opts.warm else None
        rows.append(row)
        prev = row
    return rows
