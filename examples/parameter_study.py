"""Parameter studies: a 1-D sweep and a 2-D stability map (conicity x yaw damping).

Both run in parallel through ``articss.studies`` (joblib; one worker per core by default).
Run::

    python examples/parameter_study.py --out results/ [--quick] [--jobs 2]
"""

import argparse
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from articss.plotting import critical_speed_study_plot  # noqa: E402
from articss.studies import grid, sweep  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="output directory (default: a temp dir)")
    ap.add_argument("--quick", action="store_true", help="coarse grids")
    ap.add_argument("--jobs", type=int, default=None, help="parallel workers")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss-study-"))
    out.mkdir(parents=True, exist_ok=True)
    # A narrower search range is cheaper; points stable throughout it come back as NaN.
    rng = dict(vmin_kmh=100.0, vmax_kmh=500.0, n_jobs=args.jobs)

    # 1-D: male and female yaw dampers varied together (linked keys).
    c_vals = [0.0, 1e5, 2.4e5, 6e5] if args.quick else [0.0, 5e4, 1e5, 2.4e5, 4e5, 6e5, 1e6]
    tab = sweep("c_jtm", c_vals, linked=("c_jtf",), **rng)
    print("c_jtm = c_jtf (N m s/rad)   V_c (km/h)   f (Hz)   largest element")
    for r in tab.records():
        vc = "stable" if r["critical_speed_kmh"] is None else f"{r['critical_speed_kmh']:.1f}"
        fq = "-" if r["frequency_hz"] is None else f"{r['frequency_hz']:.3f}"
        print(f"{r['c_jtm']:26.4g} {vc:>12} {fq:>8}   {r['largest_element']}")
    tab.to_csv(out / "sweep_c_jtm.csv")
    cplt = critical_speed_study_plot(tab["c_jtm"], tab["critical_speed_kmh"],
                                     "c_jtm = c_jtf (N m s/rad)")
    cplt.figure.savefig(out / "sweep_c_jtm.png", dpi=100)
    plt.close(cplt.figure)

    # 2-D: conicity x c_jtm (only the male damper here); the last axis varies fastest.
    lams = [0.015, 0.035] if args.quick else [0.015, 0.02, 0.025, 0.035, 0.045, 0.055]
    cs = [1e5, 4e5] if args.quick else [0.0, 1e5, 2.4e5, 4e5, 8e5]
    m = grid({"conicity": lams, "c_jtm": cs}, **rng)
    m.to_csv(out / "map_conicity_c_jtm.csv")
    vmap = m.grid()  # shape (len(lams), len(cs))
    print("\ncritical speed (km/h), rows conicity, columns c_jtm")
    print("          " + "".join(f"{c:>10.3g}" for c in cs))
    for lam, row in zip(lams, vmap, strict=True):
        print(f"{lam:10.3f}" + "".join(f"{v:10.1f}" for v in row))
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    pc = ax.pcolormesh(np.arange(len(cs)), lams, vmap, shading="nearest")
    ax.set_xticks(np.arange(len(cs)), [f"{c:.2g}" for c in cs])
    ax.set_xlabel("c_jtm (N m s/rad)")
    ax.set_ylabel("conicity (-)")
    fig.colorbar(pc, label="critical speed (km/h)")
    fig.savefig(out / "map_conicity_c_jtm.png", dpi=100)
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
