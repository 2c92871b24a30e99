"""Size the car-to-truck yaw dampers for the highest critical speed (report Figure 2-16).

Varies the joint-to-truck yaw damping c_jtm = c_jtf (and the end-truck c_yaw_end, which
inherits from c_jtm in the baseline), finds the optimum with a bounded scalar search and
checks it against a dense sweep. Then shows a trade-off the models can actually quantify:
the secondary vertical damping c_sz enters both the lateral model (car-body roll damping,
2 c_sz p^2) and the vertical ride; lateral ride itself is not modelled.

    python examples/yaw_damper_sizing.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import articss  # noqa: E402
from articss import design  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3-car consist, coarse sweeps (CI)")
    ap.add_argument("--out", default=None, help="folder for the figures (default: temp dir)")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss_yaw_"))
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    n_cars = 3 if args.quick else 10
    consist = articss.articulated(n_cars)
    bounds = (2e4, 2e6)
    opt = design.optimal_yaw_damping(consist, bounds=bounds)
    print(f"consist: {consist.describe()}")
    print(f"nominal c_jt = {opt.nominal_value:.3g} N m s/rad -> critical speed "
          f"{opt.nominal_objective:.1f} km/h")
    print(f"optimum c_jt = {opt.value:.3g} N m s/rad -> critical speed {opt.objective:.1f} km/h "
          f"(+{opt.improvement:.1f} km/h, {opt.evaluations} evaluations, bounded Brent on log c)")

    values = np.geomspace(*bounds, 9 if args.quick else 21)
    vcrit = design.yaw_damping_sweep(consist, values)
    k = int(np.argmax(vcrit))
    print(f"dense sweep ({values.size} points): best {vcrit[k]:.1f} km/h at "
          f"{values[k]:.3g} N m s/rad")
    print("  c_jt (N m s/rad)  V_crit (km/h)")
    for c, v in zip(values, vcrit, strict=True):
        print(f"  {c:14.3g}  {v:12.1f}")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.semilogx(values, vcrit, "o-", label="sweep")
    ax.plot([opt.value], [opt.objective], "r*", ms=14, label="optimum (bounded Brent)")
    ax.plot([opt.nominal_value], [opt.nominal_objective], "ks", label="nominal")
    ax.set_xlabel("car-to-truck yaw damping c_jtm = c_jtf = c_yaw_end (N m s/rad)")
    ax.set_ylabel("critical speed (km/h)")
    ax.set_title(f"Yaw damper sizing, {consist.describe()}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "yaw_damper_sizing.png", dpi=120)

    # Trade-off: secondary vertical damping c_sz -> lateral critical speed and vertical ride.
    speed = 300 / 3.6
    track = "erri-low"
    c_sz = np.geomspace(1e4, 1.6e5, 4 if args.quick else 7)
    vc, ride = [], []
    from articss.stability import critical_speed

    for c in c_sz:
        cc = articss.articulated(n_cars, params=consist.params.replace(c_sz=c, c_sz_end=c))
        r = critical_speed(articss.lateral_model(cc), vmin_kmh=100, vmax_kmh=600)
        vc.append(np.nan if r.speed_kmh is None else r.speed_kmh)
        ride.append(design.passive_suspension(cc, speed, track).mean_rms)
    print(f"trade-off at {speed * 3.6:.0f} km/h on {track}: c_sz (N s/m), V_crit (km/h), "
          "Wk car-body RMS (m/s^2)")
    for c, v, a in zip(c_sz, vc, ride, strict=True):
        print(f"  {c:10.3g}  {v:8.1f}  {a:.4f}")
    fig2, ax1 = plt.subplots(figsize=(6.4, 4.2))
    ax1.semilogx(c_sz, vc, "o-", color="C0")
    ax1.set_xlabel("secondary vertical damping c_sz per damper (N s/m)")
    ax1.set_ylabel("critical speed (km/h)", color="C0")
    ax2 = ax1.twinx()
    ax2.semilogx(c_sz, ride, "s--", color="C3")
    ax2.set_ylabel(f"Wk car-body RMS at {speed * 3.6:.0f} km/h (m/s²)", color="C3")
    ax1.set_title(f"c_sz trade-off, {track}")
    ax1.grid(True, which="both", alpha=0.3)
    fig2.tight_layout()
    fig2.savefig(out / "c_sz_tradeoff.png", dpi=120)
    print(f"figures in {out}  ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
