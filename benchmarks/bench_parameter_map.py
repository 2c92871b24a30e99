"""Goal 4: a parameter map of the 10-car critical speed, on all cores, and on dask.

Map: conicity x yaw damping ``c_jtm`` (``c_jtf`` linked to it). Three ways, in one run:

* the default call ``studies.grid(...)``: the dense default at every point (each point's own
  dense search, samples every 60 km/h from 20 km/h with the hidden-crossing guard), the
  baseline of the map's ratio; and, as the historical baseline, the original fixed-grid
  search (``method="scan"``) timed on a sample of points and scaled to the map size (running
  it in full would take ~10x longer), with the agreement of the sampled points (0.05 km/h
  against the scan, 0.01 km/h against the scan with its root refined to 1e-4 km/h);
* ``step_kmh=240`` at every point (explicit option: 4x the default largest scan step, watch
  window grown in proportion; the hidden-crossing guard then assumes concave or convex
  branches over up to 240 km/h instead of 60), compared with the dense default point by
  point (0.01 km/h, same stable points);
* ``continuation=True`` (opt-in: each point's crossing by Newton from its serpentine
  neighbour's ``(omega, V)`` and null vectors, window-verified by one full eigenvalue solve
  just below it, dense default on any doubt; ``articss.studies.continuation``; its verification
  cannot see an instability window born between neighbours, which this map does not have),
  compared with the dense default map point by point: max |diff| (0.01 km/h), outcome
  classes and the critical mode's largest element identical; its time against the dense
  default map and the ``step_kmh=240`` map of the same run; the count of continued /
  fallback / direct points. Target (issue 11): < 20 s for the 50 x 50 map.

Exit 1 when any agreement fails. The dask part runs the identical default call inside
``joblib.parallel_backend("dask")`` on a local ``distributed`` cluster (dask is in the test
extra): ``--quick`` checks a 3 x 3 map on 2 workers against the joblib map; the full mode
times a 20 x 20 map (``--dask-size``) on 1 and on 2 workers in the same run and reports the
speed-up (goal >= 1.6x), both maps checked against the joblib one. Without dask installed it
says so and is skipped.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from _common import machine, parser

from articss import studies
from articss.consist import articulated
from articss.models.lateral import lateral_model
from articss.parameters import load_parameters
from articss.stability import critical_speed

LONG_STEP = 240.0  # km/h


def axes(size: int) -> dict:
    """The map's axes: conicity (-) and c_jtm (N m s/rad) around the baseline."""
    c = load_parameters()["c_jtm"]
    return {"conicity": np.linspace(0.02, 0.06, size), "c_jtm": np.linspace(0.25, 2.0, size) * c}


def run(size: int, **kw):
    t = time.perf_counter()
    table = studies.grid(axes(size), linked={"c_jtf": "c_jtm"}, **kw)
    return time.perf_counter() - t, table


def compare_continued(table, cont, t_map, t_long, t_cont, n_pts, quick) -> bool:
    """Print and check the continued map against the default map of the same run."""
    v0, v1 = table["critical_speed_kmh"], cont["critical_speed_kmh"]
    same_nan = bool(np.array_equal(np.isnan(v0), np.isnan(v1)))
    both = ~np.isnan(v0) & ~np.isnan(v1)
    dmax = float(np.max(np.abs(v1[both] - v0[both]), initial=0.0))
    outcome = int(np.sum(table["outcome"] != cont["outcome"]))
    crit = table["outcome"] == "critical"
    where = int(np.sum(table["largest_element"][crit] != cont["largest_element"][crit]))
    obtained = {k: int(np.sum(cont["obtained"] == k)) for k in ("continued", "fallback",
                                                                 "direct")}
    good = same_nan and dmax <= 0.01 and outcome == 0 and where == 0
    print(f"map {int(round(n_pts ** 0.5))}x{int(round(n_pts ** 0.5))} with "
          f"continuation=True: {t_cont:.1f} s ({t_cont / n_pts * 1e3:.1f} ms per point); dense "
          f"default map of this run {t_map:.1f} s: ratio {t_map / t_cont:.2f}x; "
          f"step_kmh={LONG_STEP:.0f} map "
          f"{t_long:.1f} s: ratio {t_long / t_cont:.2f}x; points {obtained}; agreement with "
          f"the dense default map: max |dV| {dmax:.2e} km/h, outcome mismatches {outcome}, "
          f"critical-mode location mismatches {where}, same stable points {same_nan} "
          f"{'OK' if good else 'FAIL'}"
          + ("" if quick else f"; target < 20 s: {'met' if t_cont < 20 else 'not met'} with "
                              "continuation=True (opt-in; the default map is the dense search "
                              f"at every point, {t_map:.1f} s)"))
    return good


def main() -> int:
    p = parser(__doc__)
    p.add_argument("--size", type=int, default=50, help="points per axis (default 50)")
    p.add_argument("--dask-size", type=int, default=20,
                   help="points per axis of the map timed on 1 and 2 dask workers (default 20)")
    args = p.parse_args()
    size = 3 if args.quick else args.size
    print(machine())
    t_map, table = run(size)
    # Baseline on a sample of the map (a diagonal), serial, original search.
    sample = 3 if args.quick else 6
    idx = np.linspace(0, size - 1, sample).round().astype(int)
    ax = axes(size)
    t = time.perf_counter()
    ref = [studies.critical_point({"conicity": ax["conicity"][i], "c_jtm": ax["c_jtm"][j],
                                   "c_jtf": ax["c_jtm"][j]}, method="scan")
           for i, j in zip(idx, idx[::-1], strict=True)]
    t_pt = (time.perf_counter() - t) / sample
    # Agreement: the same points by the reference scan with its Brent root refined to 1e-4
    # km/h (at its default 0.01 km/h the scan itself is only that accurate), held to 0.01.
    tight = [critical_speed(lateral_model(articulated(10, "II", load_parameters().replace(
        conicity=ax["conicity"][i], c_jtm=ax["c_jtm"][j], c_jtf=ax["c_jtm"][j]))),
        method="scan", tol_kmh=1e-4).speed_kmh for i, j in zip(idx, idx[::-1], strict=True)]
    grid = table.grid()

    def diff(a, b):
        return abs((a if a is not None and np.isfinite(a) else -1) - (-1 if b is None else b))

    pairs = list(zip(idx, idx[::-1], strict=True))
    diffs = [diff(grid[i, j], r["critical_speed_kmh"]) for (i, j), r in zip(pairs, ref,
                                                                             strict=True)]
    tdiffs = [diff(grid[i, j], r) for (i, j), r in zip(pairs, tight, strict=True)]
    ok = max(diffs) <= 0.05 and max(tdiffs) <= 0.01
    agree = (f"max |diff| {max(diffs):.4f} km/h vs method='scan', {max(tdiffs):.5f} km/h vs "
             f"'scan' refined to 1e-4 km/h ({sample} points) {'OK' if ok else 'FAIL'}")
    n_pts = size * size
    if args.quick:
        print(f"map {size}x{size}: agreement: {agree}")
    else:
        t_base = t_pt * n_pts
        print(f"map {size}x{size} ({n_pts} points): baseline (scan, serial, extrapolated from "
              f"{sample} points) {t_base:.0f} s, default (dense search at every point) "
              f"{t_map:.1f} s ({t_map / n_pts * 1e3:.1f} ms per point), "
              f"ratio {t_base / t_map:.1f}x; {agree}")
    t_long, long_table = run(size, step_kmh=LONG_STEP)
    g0, g1 = table.grid(), long_table.grid()
    same_nan = bool(np.array_equal(np.isnan(g0), np.isnan(g1)))
    dmax = float(np.nanmax(np.abs(g1 - g0))) if np.isfinite(g0).any() else 0.0
    good = same_nan and dmax <= 0.01
    ok &= good
    print(f"map {size}x{size} with step_kmh={LONG_STEP:.0f}: {t_long:.1f} s "
          f"({t_long / n_pts * 1e3:.1f} ms per point), max |diff| to the dense default map "
          f"{dmax:.2e} km/h, same stable points: {same_nan} {'OK' if good else 'FAIL'}")
    t_cont, cont = run(size, continuation=True)
    ok &= compare_continued(table, cont, t_map, t_long, t_cont, n_pts, args.quick)
    try:
        import joblib  # noqa: F401 - the bridge to dask
        from dask.distributed import Client, LocalCluster  # noqa: F401
    except ImportError:
        print("dask.distributed not installed (pip install 'articss[distributed]'): dask part "
              "skipped")
        return 0 if ok else 1
    ok &= dask_part(args, size, table)
    return 0 if ok else 1


def _warm() -> None:
    """Import the study code on a worker (so that a timed map does not count it)."""
    import articss.studies.sweeps  # noqa: F401


def on_cluster(workers: int, size: int):
    """The default map call inside ``joblib.parallel_backend("dask")`` on a local cluster
    of ``workers`` processes (one thread each), warmed up; its wall time excludes the
    cluster's start."""
    import joblib
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.run(_warm)
        with joblib.parallel_backend("dask"):
            return run(size)


def dask_part(args, size: int, table) -> bool:
    """The map on a dask.distributed LocalCluster: agreement with the joblib map always;
    in the full mode the speed-up of a ``--dask-size`` map from 1 to 2 workers (goal 1.6x:
    each point's cost is bounded by its certificate, so the map scales with workers)."""
    dsize = 3 if args.quick else args.dask_size
    _, ref = (None, table) if dsize == size else run(dsize)

    def same(t) -> bool:
        return (np.allclose(t.grid(), ref.grid(), equal_nan=True, rtol=0, atol=1e-9)
                and list(t["outcome"]) == list(ref["outcome"])
                and list(t["largest_element"]) == list(ref["largest_element"]))

    t2, two = on_cluster(2, dsize)
    good = same(two)
    if args.quick:
        print(f"dask.distributed LocalCluster(2 workers): {dsize}x{dsize} map identical to "
              f"the joblib map: {good} {'OK' if good else 'FAIL'}")
        return good
    t1, one = on_cluster(1, dsize)
    good &= same(one)
    ratio = t1 / t2
    print(f"dask.distributed LocalCluster, {dsize}x{dsize} map ({dsize * dsize} points, 10 "
          f"cars): 1 worker {t1:.1f} s, 2 workers {t2:.1f} s, speed-up {ratio:.2f}x (goal "
          f">= 1.6x: {'met' if ratio >= 1.6 else 'not met'}); both identical to the joblib "
          f"map: {good} {'OK' if good else 'FAIL'}")
    return good


if __name__ == "__main__":
    sys.exit(main())
