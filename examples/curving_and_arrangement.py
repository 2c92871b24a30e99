"""The report's future work: steady curving of an articulated consist, and the arrangement of
conventional and articulated vehicles.

1. Steady curving (articss.curve): the 10-car consist on a stated curve, per wheelset offset,
   angle of attack, wear number and the track-shifting force against Prud'homme; the smallest
   radius without flange contact; the same over radius and cant deficiency.
2. Articulated against an equivalent conventional consist (same bodies, length, axle load).
3. The stability-curving trade-off over the primary yaw (k_px) and the car-to-truck yaw
   stiffness, with its Pareto front.
4. Arrangements of power cars and articulated sets with two coupler models.

    python examples/curving_and_arrangement.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import articss  # noqa: E402
from articss.curving import studies as curving_studies  # noqa: E402
from articss.plotting import arrangement_plot  # noqa: E402
from articss.studies import arrangement  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3-car consists, coarse grids (CI)")
    ap.add_argument("--out", default=None, help="folder for the figures (default: temp dir)")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss_curving_"))
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    n = 3 if args.quick else 10
    consist = articss.articulated(n)
    lat = articss.lateral_model(consist)
    R, hd = 8000.0, 0.05  # m; the baseline conicity keeps the flange off only on gentle curves
    basis = articss.curving.curving_basis(lat)  # one factorisation serves every curve below
    res = articss.curve(lat, R, cant_deficiency_m=hd, basis=basis)
    print(f"consist: {consist.describe()}")
    valid = "linear result valid" if res.linear_valid else "FLANGE CONTACT: linear result invalid"
    print(f"curve R = {R:.0f} m, cant deficiency {1e3 * hd:.0f} mm: {valid}")
    print("  wheelset      y_rel (mm)  attack (mrad)  wear (N)  SigmaY/limit")
    for w in res.wheelsets:
        print(f"  {w.name:12s} {1e3 * w.y_rel:10.2f} {1e3 * w.attack_angle:13.3f} "
              f"{w.wear_number:9.2f} {abs(w.track_shift_force) / w.prudhomme_limit:12.3f}")
    lim = articss.min_radius_no_flange(lat, cant_deficiency_m=hd, basis=basis)
    print(f"smallest radius without flange contact: {lim.radius_m:.0f} m (first {lim.wheelset})")
    res.plot().figure.savefig(out / "curving.png", dpi=110)

    radii = np.geomspace(2000.0, 20000.0, 7 if args.quick else 19)
    sw = curving_studies.curving_sweep(lat, radii, [0.0, 0.05, 0.1, 0.15])
    print("smallest radius without flange contact per cant deficiency: "
          + ", ".join(f"{1e3 * c:.0f} mm -> {m:.0f} m"
                      for c, m in zip(sw.cant_deficiencies_m, sw.min_radius_m, strict=True)))
    sw.plot().figure.savefig(out / "curving_sweep.png", dpi=110)

    cmp = curving_studies.compare_conventional(consist, R, hd)
    print("articulated against equivalent conventional (largest attack mrad, wear N, V_crit km/h):")
    for name, row in cmp.summary().items():
        print(f"  {name:12s} {row['max_attack_mrad']:.3f}  {row['max_wear_n']:.2f}  "
              f"{row['critical_kmh']:.1f}")

    p = consist.params
    kp = np.array([0.1, 1.0] if args.quick else [0.1, 0.3, 1.0]) * p["k_px"]
    ky = np.array([0.0, 2.0] if args.quick else [0.0, 1.0, 4.0]) * p["k_jtm"]
    tr = curving_studies.curving_tradeoff(consist, kp, ky, radius_m=R, cant_deficiency_m=hd)
    print(f"trade-off: Pareto front ({len(tr.pareto)} of {kp.size * ky.size} points):")
    for pt in tr.points():
        print(f"  k_px {pt['k_px']:.3g} N/m, k_yaw {pt['k_yaw']:.3g} N m/rad -> "
              f"{pt['critical_kmh']:.1f} km/h, attack {1e3 * pt['max_attack']:.3f} mrad")
    tr.plot().figure.savefig(out / "curving_tradeoff.png", dpi=110)

    m = 2 if args.quick else 8
    arrangements = [str(m + 2), f"C+{m}+C", f"C+{m}", f"{m}+C"]
    tab = arrangement.arrangement_study(arrangements, ["baseline", "pinned"])
    print("arrangements (critical speed km/h, frequency Hz, location):")
    for rec in tab.records():
        print(f"  {rec['arrangement']:8s} {rec['coupler']:9s} {rec['critical_speed_kmh']:7.1f} "
              f"{rec['frequency_hz']:6.3f}  {rec['critical_location']}")
    arrangement_plot(tab).figure.savefig(out / "arrangements.png", dpi=110)
    print(f"figures in {out} ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
