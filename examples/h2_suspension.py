"""Vertical ride: passive c_sz optimum, skyhook and H2 control on the same Wk-weighted RMS.

Measure: root-mean-square over the car bodies of the ISO 2631 Wk-weighted vertical cg
acceleration RMS, at 300 km/h on the ERRI low-level spectrum (rational, finite variance; the
FRA spectra have a pole at s = 0 and an infinite H2 norm). Everything is an H2 norm of
(track shaping filter) x (Padé-delay consist) x (Wk) built with control.interconnect.

Actuators: one vertical force per truck between the joint (car-body ends) above it and the
truck centre, in parallel with the secondary suspension (added by articss.design from the
model's mass matrix; the vertical model has no force inputs of its own).

    python examples/h2_suspension.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import articss  # noqa: E402
from articss import design  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3-car consist, fewer designs (CI)")
    ap.add_argument("--out", default=None, help="folder for the figures (default: temp dir)")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss_h2_"))
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    n_cars = 3 if args.quick else 10
    consist = articss.articulated(n_cars)
    speed, track = 300 / 3.6, "erri-low"
    print(f"consist: {consist.describe()}; {speed * 3.6:.0f} km/h on {track}; Wk-weighted "
          "car-body cg acceleration, RMS over the cars (m/s^2)")
    nominal = design.passive_suspension(consist, speed, track)
    print(f"passive nominal  c_sz = {nominal.parameter:.3g} N s/m: {nominal.mean_rms:.4f}")
    opt = design.optimal_secondary_damping(consist, speed, track, bounds=(5e3, 4e5))
    print(f"passive optimum  c_sz = {opt.value:.3g} N s/m: {opt.objective:.4f} "
          f"({opt.evaluations} evaluations; -{100 * opt.improvement / nominal.mean_rms:.1f} %)")

    sky_gains = [1e5] if args.quick else [3e4, 1e5, 3e5]
    rhos = [1e-5] if args.quick else [1e-4, 3e-5, 1e-5]
    sky = [design.skyhook_suspension(consist, speed, track, c_sky=c) for c in sky_gains]
    h2 = [design.h2_suspension(consist, speed, track, rho=r) for r in rhos]
    print("  design              parameter     RMS (m/s^2)  force RMS per actuator (N)")
    for s in sky:
        print(f"  skyhook  c_sky = {s.parameter:9.3g} N s/m  {s.mean_rms:.4f}  {s.force_rms:9.0f}")
    for h in h2:
        print(f"  H2       rho   = {h.parameter:9.3g} (m/s^2)/N  {h.mean_rms:.4f}  "
              f"{h.force_rms:9.0f}  ({h.controller.nstates}-state controller)")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.axhline(nominal.mean_rms, color="k", ls="--", label="passive nominal")
    ax.axhline(opt.objective, color="0.5", ls=":", label=f"passive optimum c_sz={opt.value:.3g}")
    ax.plot([s.force_rms for s in sky], [s.mean_rms for s in sky], "o-", label="skyhook")
    ax.plot([h.force_rms for h in h2], [h.mean_rms for h in h2], "s-", label="H2 (h2syn)")
    ax.set_xlabel("actuator force RMS (N)")
    ax.set_ylabel("Wk car-body acceleration RMS (m/s²)")
    ax.set_title(f"{consist.describe()}, {speed * 3.6:.0f} km/h, {track}", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "h2_suspension.png", dpi=120)
    print(f"figures in {out}  ({time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
