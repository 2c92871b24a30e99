"""Goal 2: critical speed at scale (10 to 200 cars), sparse path against the dense answer.

For each consist size: assembly time, the sparse shift-invert search (``method="sparse"``) and,
up to 50 cars, the dense search (``method="dense"``) as the reference answer. The 200-car run
happens in a subprocess so that its peak resident memory (``ru_maxrss``) is its own.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time

from _common import machine, parser


def run_one(n: int, dense: bool) -> dict:
    """Times (s) and answers for an ``n``-car consist."""
    import articss

    t = time.perf_counter()
    model = articss.lateral_model(articss.articulated(n))
    t_build = time.perf_counter() - t
    t = time.perf_counter()
    rs = articss.critical_speed(model, method="sparse")
    t_sparse = time.perf_counter() - t
    out = {"n": n, "dof": model.n_dof, "build_s": t_build, "sparse_s": t_sparse,
           "sparse_kmh": rs.speed_kmh, "sparse_hz": rs.frequency_hz, "evals": rs.evaluations}
    if dense:
        t = time.perf_counter()
        rd = articss.critical_speed(model, method="dense")
        out.update(dense_s=time.perf_counter() - t, dense_kmh=rd.speed_kmh,
                   dense_hz=rd.frequency_hz)
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def main() -> int:
    p = parser(__doc__)
    p.add_argument("--child", type=int, help=argparse_suppress())
    p.add_argument("--dense", action="store_true", help=argparse_suppress())
    args = p.parse_args()
    if args.child:
        print(json.dumps(run_one(args.child, args.dense)))
        return 0
    print(machine())
    sizes = [(2, True), (5, True)] if args.quick else [(10, True), (20, True), (50, True),
                                                        (100, False), (200, False)]
    ok = True
    for n, dense in sizes:
        cmd = [sys.executable, __file__, "--child", str(n)] + (["--dense"] if dense else [])
        r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        line = (f"{n:4d} cars ({r['dof']} DOF): build {r['build_s']:.2f} s, sparse "
                f"{r['sparse_s']:.2f} s -> {r['sparse_kmh']:.2f} km/h {r['sparse_hz']:.3f} Hz "
                f"({r['evals']} speeds), peak RSS {r['peak_rss_mb']:.0f} MB")
        if dense:
            diff = abs(r["sparse_kmh"] - r["dense_kmh"])
            good = diff <= 0.1
            ok &= good
            line += (f"; dense {r['dense_s']:.2f} s -> {r['dense_kmh']:.2f} km/h, "
                     f"ratio {r['dense_s'] / r['sparse_s']:.1f}x, |diff| {diff:.3f} km/h "
                     f"{'OK' if good else 'FAIL'}")
        print(line, flush=True)
    return 0 if ok else 1


def argparse_suppress():
    import argparse

    return argparse.SUPPRESS


if __name__ == "__main__":
    sys.exit(main())
