"""Parameter studies: critical speed over 1-D sweeps and n-D grids, in parallel.

Each point of a study is independent, so studies run through :mod:`joblib` (processes by
default). Any joblib backend works unchanged, including a dask.distributed cluster::

    from dask.distributed import Client
    import joblib
    client = Client(...)                      # an existing cluster
    with joblib.parallel_backend("dask"):
        table = articss.studies.grid({...})   # same call, same results

Results are :class:`StudyTable` objects (columns of numpy arrays, ``.records()``,
``.to_csv()``), identical whatever the backend: each point is a pure function of its inputs.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..models.factory import ModelPoint
from ..parallel import run
from ..parameters import Parameters
from ..results import csv_text, jsonable

__all__ = ["StudyTable", "sweep", "grid", "critical_point", "OUTCOMES", "outcome_of"]

#: Outcome of one critical-speed search, the ``outcome`` column of a :class:`StudyTable`:
#: ``"critical"`` (a crossing inside the range), ``"unstable_at_vmin"`` (already unstable at
#: the lowest searched speed: the critical speed is below it, ``critical_speed_kmh`` is only
#: an upper bound), ``"stable"`` (stable throughout the range: no crossing) and
#: ``"restabilises"`` (a crossing, and stable again below ``vmax_kmh``).
OUTCOMES = ("critical", "unstable_at_vmin", "stable", "restabilises")

_FLAGS = ("stable_throughout", "unstable_at_vmin", "restabilises")


def _ranges_text(ranges) -> str:
    return "; ".join(f"{lo:.1f}-" + ("" if hi is None else f"{hi:.1f}") for lo, hi in ranges)


def outcome_of(result) -> str:
    """The outcome word of a critical-speed result (one of :data:`OUTCOMES`).

    Parameters
    ----------
    result : articss.stability.CriticalSpeedResult or dict
        A result, or a row of :func:`critical_point`.

    Returns
    -------
    str
    """
    if isinstance(result, Mapping):
        stable = result["critical_speed_kmh"] is None
        at_vmin = bool(result.get("unstable_at_vmin"))
        ranges = result.get("unstable_ranges_kmh") or []
    else:
        return result.outcome  # the one rule: CriticalSpeedResult.outcome
    if stable:
        return "stable"
    if at_vmin:
        return "unstable_at_vmin"
    if any(hi is not None for _, hi in ranges):
        return "restabilises"
    return "critical"


@dataclass(frozen=True)
class StudyTable:
    """A tidy table of study results: one row per parameter point.

    Attributes
    ----------
    columns : dict of str -> numpy.ndarray
        Parameter columns first (named by key), then ``critical_speed_kmh`` (NaN when stable
        throughout; ``vmin_kmh``, an upper bound only, when unstable at ``vmin_kmh``),
        ``frequency_hz``, ``damping_ratio``, ``largest_element``, then the outcome flags of
        :class:`articss.stability.CriticalSpeedResult`: ``stable_throughout`` and
        ``unstable_at_vmin`` (bool), ``restabilises`` (bool: an unstable range ends below
        ``vmax_kmh``; only known with ``full_search=True``), ``outcome`` (one of
        :data:`OUTCOMES`), ``unstable_ranges_kmh`` (text, ``"320.4-410.2; 480.0-"``, an open
        upper end meaning unstable up to ``vmax_kmh`` or, without ``full_search``, not
        searched beyond the first crossing) and ``message`` (plain language).
    keys : tuple of str
        The varied parameter keys.
    """

    columns: Mapping[str, np.ndarray]
    keys: tuple[str, ...]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values())))

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def records(self) -> list[dict]:
        """Rows as JSON-ready dictionaries (:func:`articss.results.jsonable`); NaN (no value:
        a stable point's critical speed) becomes None. A 1-D sweep's key is also ``value``.

        Returns
        -------
        list of dict
            One per parameter point, keyed by column name (an empty text, e.g. a stable
            point's ``largest_element``, becomes None); with one varied key, also ``value``
            (that key's value).
        """
        out = []
        for cells in self._rows():
            row = {n: jsonable(v, nonfinite="none") for n, v in cells.items()}
            row = {n: None if v == "" else v for n, v in row.items()}
            if len(self.keys) == 1:
                row["value"] = row[self.keys[0]]
            out.append(row)
        return out

    def _rows(self):
        """The rows as ``{column: cell}`` (numpy cells as stored)."""
        names = list(self.columns)
        for i in range(len(self)):
            yield {n: self.columns[n][i] for n in names}

    def to_csv(self, path=None) -> str:
        """Write (and return) the table as CSV text.

        Parameters
        ----------
        path : str or pathlib.Path, optional
            File to write (UTF-8, overwritten); default: only return the text.

        Returns
        -------
        str
            A header row of the column names, then one row per point
            (:func:`articss.results.csv_text`: NaN as an empty cell, floats by ``repr``).
        """
        return csv_text(self._rows(), list(self.columns), path=path)

    def grid(self, column: str = "critical_speed_kmh") -> np.ndarray:
        """For an n-D grid study, ``column`` reshaped to the grid (axes in ``keys`` order).

        Parameters
        ----------
        column : str
            Column to reshape (default ``"critical_speed_kmh"``, km/h).

        Returns
        -------
        numpy.ndarray
            Shape ``(len(axis_1), len(axis_2), ...)``, one axis per key of :attr:`keys`, the
            last varying fastest (the order of :func:`grid`).
        """
        shape = [len(np.unique(self.columns[k])) for k in self.keys]
        return np.asarray(self.columns[column]).reshape(shape)


def critical_point(overrides: Mapping, n_cars: int = 10, model: str = "II",
                   params: Parameters | None = None, blocks=None, vmin_kmh: float = 20.0,
                   vmax_kmh: float = 600.0, options: Mapping | None = None,
                   method: str = "auto", step_kmh: float | None = None,
                   full_search: bool = False, plant: Callable | None = None) -> dict:
    """Critical speed for one parameter point (a pure function, safe to run anywhere).

    Parameters
    ----------
    overrides : Mapping
        Parameter changes of this point (keys as :meth:`Parameters.replace`).
    n_cars, model : int, str
        Articulated consist (ignored when ``blocks`` is given).
    params : Parameters, optional
        Base set (default baseline).
    blocks : sequence, optional
        Mixed consist blocks, as :func:`articss.mixed`.
    vmin_kmh, vmax_kmh : float
        Search range.
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.
    method : str
        Critical-speed method, as :func:`articss.critical_speed` (default ``"auto"``).
    step_kmh : float, optional
        Largest scan step, as :func:`articss.critical_speed` (default 60 km/h for the dense
        and sparse methods); longer steps are faster and rely longer on the guard's
        concave/convex-branch assumption (with 240 km/h it missed low-``c_sy`` car-body
        instability windows that the default finds, ``docs/performance.md``).
    full_search : bool
        Search the whole range (every unstable range, re-stabilisation included); default
        False: stop at the first crossing (the same critical speed, faster).
    plant : callable, optional
        ``plant(model) ->`` what is searched instead of the point's lateral model: anything
        :func:`articss.critical_speed` accepts, e.g. your loop around it, ``lambda m: (lambda
        V: control.feedback(m.state_space(V, outputs=y), K))`` (a speed family,
        :mod:`articss.models.speed_families`). Must be picklable for ``n_jobs > 1`` (a module-level
        function; lambdas work with joblib's default loky backend).

    Returns
    -------
    dict
        ``critical_speed_kmh`` (None when stable), ``frequency_hz``, ``damping_ratio``,
        ``largest_element``, ``stable_throughout``, ``unstable_at_vmin``, ``restabilises``,
        ``unstable_ranges_kmh`` (list of ``[low, high]``, ``high`` None when open),
        ``outcome`` (:data:`OUTCOMES`), ``message``, ``method``, ``notes`` and
        ``full_search``.
    """
    return _point(overrides, ModelPoint(params, n_cars, model, blocks, options),
                  vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh, method=method, step_kmh=step_kmh,
                  full_search=full_search, plant=plant)


def _point(overrides: Mapping, base: ModelPoint, vmin_kmh, vmax_kmh, method, step_kmh=None,
           limit_blas: bool = True, full_search: bool = False,
           plant: Callable | None = None) -> dict:
    """:func:`critical_point` at ``base`` with ``overrides``; ``limit_blas=False`` inside a
    BLAS limit held by the caller."""
    from ..stability.search import critical_speed

    # A study reports the first crossing only: stop the scan there (the critical speed,
    # frequency and mode are identical to the full search's; "scan" has no such option).
    first_only = method != "scan" and not full_search
    lat = _model_of(base, overrides)
    res = critical_speed(lat if plant is None else plant(lat), vmin_kmh=vmin_kmh,
                         vmax_kmh=vmax_kmh, method=method, step_kmh=step_kmh,
                         first_crossing_only=first_only, limit_blas=limit_blas)
    return {**res.row(), "full_search": not first_only}


def _model_of(base: ModelPoint, overrides: Mapping):
    """The lateral model of one point of a study (picklable with ``functools.partial``)."""
    return base.replace(overrides).model()


def _run(points: list[dict], n_jobs, progress, backend, continuation=False, shape=None,
         **kw) -> list[dict]:
    """Every point through the one runner (:func:`articss.parallel.run`), each worker under a
    one-thread BLAS limit held once per task (entering it costs ~1.3 ms, ~1.5% of a point).

    With continuation (:mod:`articss.studies.continuation`) a task is a strip of grid neighbours in
    serpentine order (``shape``: points per axis), run sequentially, each point seeded by the
    one before; rows then carry ``obtained``."""
    from . import continuation as cont

    point = functools.partial(_point, limit_blas=False, **kw)
    opts = cont.continuation_options(continuation, kw["method"], kw["full_search"],
                                     kw.get("plant"))
    if opts is None:
        return [{**r, "obtained": "direct"} for r in run(
            point, points, n_jobs=n_jobs, progress=progress, backend=backend)]
    pieces = cont.strips(cont.serpentine(shape or (len(points),)), opts.strip)
    build = functools.partial(_model_of, kw["base"])
    strip = functools.partial(cont.run_strip, point=point, build=build, opts=opts,
                              vmin_kmh=kw["vmin_kmh"], vmax_kmh=kw["vmax_kmh"],
                              method=kw["method"])
    done = run(strip, [[points[i] for i in s] for s in pieces], n_jobs=n_jobs,
               progress=progress, backend=backend, chunk=1)
    rows: list = [None] * len(points)
    for s, got in zip(pieces, done, strict=True):
        for i, r in zip(s, got, strict=True):
            rows[i] = r
    return rows



def _with_provenance(table: StudyTable, results: list[dict]) -> StudyTable:
    """``table`` with the ``obtained`` (:data:`articss.studies.continuation.OBTAINED`) and
    ``verified`` columns."""
    return StudyTable({**table.columns, "obtained": np.array(
        [r.get("obtained", "direct") for r in results]), "verified": np.array(
        [r.get("verified") or "" for r in results]), "notes": np.array(
        ["; ".join(r.get("notes") or ()) for r in results])}, table.keys)


def _table(keys: Sequence[str], points: list[dict], results: list[dict]) -> StudyTable:
    cols: dict[str, np.ndarray] = {}
    for k in keys:
        cols[k] = np.array([pt[k] for pt in points], dtype=float)
    for name in ("critical_speed_kmh", "frequency_hz", "damping_ratio"):
        cols[name] = np.array([np.nan if r[name] is None else r[name] for r in results], float)
    cols["largest_element"] = np.array([r["largest_element"] or "" for r in results])
    add_outcome_columns(cols, results)
    return StudyTable(cols, tuple(keys))


def add_outcome_columns(cols: dict, results: Sequence[Mapping]) -> None:
    """Add the outcome columns of :class:`StudyTable` to ``cols`` from rows of
    :func:`critical_point` (rows without the flags, e.g. from an old cache, are derived from
    ``critical_speed_kmh``).

    Parameters
    ----------
    cols : dict
        Columns being built (changed in place).
    results : sequence of Mapping
        One :func:`critical_point` row per point.
    """
    stable = [r["critical_speed_kmh"] is None for r in results]
    cols["stable_throughout"] = np.array(
        [bool(r.get("stable_throughout", s)) for r, s in zip(results, stable, strict=True)],
        dtype=bool)
    for flag in ("unstable_at_vmin", "restabilises"):
        cols[flag] = np.array([bool(r.get(flag, False)) for r in results], dtype=bool)
    cols["outcome"] = np.array([r.get("outcome") or outcome_of(r) for r in results])
    cols["unstable_ranges_kmh"] = np.array(
        [_ranges_text(r.get("unstable_ranges_kmh") or []) for r in results])
    cols["message"] = np.array([r.get("message") or "" for r in results])


def sweep(key: str, values: Sequence[float], n_cars: int = 10, model: str = "II",
          params: Parameters | None = None, blocks=None, vmin_kmh: float = 20.0,
          vmax_kmh: float = 600.0, n_jobs: int | None = None, backend: str | None = None,
          progress: Callable[[float], None] | None = None, options: Mapping | None = None,
          linked: Sequence[str] = (), method: str = "auto",
          step_kmh: float | None = None, full_search: bool = False,
          plant: Callable | None = None, continuation=False) -> StudyTable:
    """Critical speed as a function of one parameter.

    Parameters
    ----------
    key : str
        Parameter key (``"conicity"``, ``"c_jtm"``, ``"truck.last.w_app"`` ...).
    values : sequence of float
    n_cars, model, params, blocks : see :func:`critical_point`
    vmin_kmh, vmax_kmh : float
        Search range, km/h.
    n_jobs : int, optional
        Parallel workers; default one per core. 1 runs serially.
    backend : str, optional
        joblib backend (default joblib's; ``"dask"`` inside a dask client context).
    progress : callable, optional
        Called with the completed fraction.
    options : Mapping, optional
        Lateral model options.
    linked : sequence of str
        Further keys set to the same value at each point (e.g. ``("c_jtf",)`` with ``c_jtm``
        to vary both yaw dampers together).
    method : str
        Critical-speed method, as :func:`articss.critical_speed`.
    step_kmh : float, optional
        Largest scan step, see :func:`critical_point`.
    full_search : bool
        Search every point over the whole range (re-stabilisation found), see
        :func:`critical_point`.
    plant : callable, optional
        ``plant(model)``: what is searched at each point instead of its lateral model (e.g. a
        loop closed with python-control), see :func:`critical_point`.
    continuation : None, bool or Mapping
        Continue each point's crossing from its neighbour's and verify it, as :func:`grid`
        (default False: every point by its ordinary search; read :func:`grid` on what the
        window verification cannot see). The ``obtained`` and ``verified`` columns say how
        each point was obtained and verified.

    Returns
    -------
    StudyTable
    """
    values = [float(v) for v in values]
    if not values:
        raise ValueError("values is empty")
    base = ModelPoint(params, n_cars, model, blocks, options)
    points = [{key: v, **{k: v for k in linked}} for v in values]
    # Validate early, in this process: keys, values and the consist they address (cheap).
    base.replace(points[0]).consist()
    res = _run(points, n_jobs, progress, backend, base=base, vmin_kmh=vmin_kmh,
               vmax_kmh=vmax_kmh, method=method, step_kmh=step_kmh, full_search=full_search,
               plant=plant, continuation=continuation)
    return _with_provenance(_table([key, *linked], points, res), res)


def grid(axes: Mapping[str, Sequence[float]], n_cars: int = 10, model: str = "II",
         params: Parameters | None = None, blocks=None, vmin_kmh: float = 20.0,
         vmax_kmh: float = 600.0, n_jobs: int | None = None, backend: str | None = None,
         progress: Callable[[float], None] | None = None,
         options: Mapping | None = None, linked: Mapping[str, str] | None = None,
         method: str = "auto", step_kmh: float | None = None,
         full_search: bool = False, plant: Callable | None = None,
         continuation=False) -> StudyTable:
    """Critical speed over the Cartesian product of several parameter axes.

    Parameters
    ----------
    axes : Mapping of str -> sequence of float
        E.g. ``{"conicity": [...], "c_jtm": [...]}``; the last axis varies fastest.
    n_cars, model, params, blocks, vmin_kmh, vmax_kmh, n_jobs, backend, progress, options
        As :func:`sweep`.
    linked : Mapping of str -> str, optional
        Further keys set to the value of an axis at each point, ``{linked_key: axis_key}``
        (e.g. ``{"c_jtf": "c_jtm"}`` to vary both yaw dampers together).
    method : str
        Critical-speed method, as :func:`articss.critical_speed`.
    step_kmh : float, optional
        Largest scan step, see :func:`critical_point`.
    full_search : bool
        As :func:`sweep`.
    plant : callable, optional
        As :func:`sweep`.
    continuation : bool, None or Mapping
        ``False`` (default): every point by its ordinary search (the dense default's
        guarantee at every point). ``True``: the points are visited in serpentine order in
        strips (one strip per parallel task, its first point by the ordinary search); each
        further point's crossing is continued from its neighbour's ``(omega, V)`` and null
        vectors by Newton and *window-verified* (all eigenvalues stable 0.005 km/h below it,
        one full solve), falling back to the ordinary search on any doubt
        (:mod:`articss.studies.continuation`); an error where it cannot apply (method ``"auto"``
        resolving to the dense search, or ``"dense"``; ``full_search=False``; no ``plant``).
        ``None``: on where it applies. A mapping: on, with
        :class:`articss.studies.continuation.ContinuationOptions` fields (``{"verify": "scan"}``:
        the dense default's certificate below each continued crossing, at its cost).
        **The window verification cannot see an instability window wholly below the
        crossing that opens between two grid neighbours**: measured on a conicity x
        ``c_sy`` map (low secondary lateral damping, 5 cars), 7 of 100 points reported the
        hunting crossing ~330 km/h where the dense default finds a car-body instability
        from ~100 km/h. Use it where no such window can occur (``full_search=True`` on a
        few points shows them); the ``verified`` column of every continued point says so.
        On the goal-4 map (50 x 50, 10 cars, 2 cores, no windows) it took 17.8-21.0 s
        against 105.8-110.2 s (5.0-6.0x in the same run), every point equal
        (``docs/performance.md``).

    Returns
    -------
    StudyTable
        Use ``.grid()`` for the map as an array. The ``obtained`` column says how each point
        was obtained (:data:`articss.studies.continuation.OBTAINED`), ``verified`` what was verified
        for a continued point and why a ``"fallback"`` point was not continued (empty for a
        ``"direct"`` point: its own search), ``notes`` the search's notes joined by ``"; "``
        (e.g. what a ``step_kmh`` above 60 assumes).
    """
    keys = list(axes)
    if not keys:
        raise ValueError("axes is empty")
    base = ModelPoint(params, n_cars, model, blocks, options)
    for k in keys:
        vals = list(axes[k])
        if not vals:
            raise ValueError(f"axis {k!r} is empty")
        base.replace({k: vals[0]}).consist()
    linked = dict(linked or {})
    for lk, ak in linked.items():
        if ak not in keys:
            raise ValueError(f"linked key {lk!r} follows {ak!r}, which is not an axis")
    points = [dict(zip(keys, combo, strict=True))
              for combo in itertools.product(*[[float(v) for v in axes[k]] for k in keys])]
    calls = [{**pt, **{lk: pt[ak] for lk, ak in linked.items()}} for pt in points]
    res = _run(calls, n_jobs, progress, backend, base=base, vmin_kmh=vmin_kmh,
               vmax_kmh=vmax_kmh, method=method, step_kmh=step_kmh, full_search=full_search,
               plant=plant, continuation=continuation, shape=[len(axes[k]) for k in keys])
    return _with_provenance(_table(keys, points, res), res)
