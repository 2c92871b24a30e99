"""The design package's linear designs on the nonlinear plant, with actuator saturation.

The passive consist, the passive optimum of the yaw damping, the LQR and the H2 yaw
controllers, designed on the linear (constant-conicity) model at 300 km/h, are closed around
the nonlinear one-car consist on S1002/60E1/40 with the torque saturated at 5 kN m
(:func:`articss.design.nonlinear_designs`): the linear critical speed of each design's
closed-loop linear model against its nonlinear critical speed by ramp-down, and the ride
(worst-car floor lateral acceleration RMS on ERRI-low alignment at 100 km/h), linearised plant
against nonlinear plant.

    python examples/nonlinear_designs.py [--quick] [--out DIR]

``--quick``: passive and LQR, a 2 s ride, no ramp-downs (a few seconds). The full run takes
several minutes of CPU (the H2 loop runs through ``control.input_output_response``).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
from articss.design import nonlinear_designs  # noqa: E402


def fmt(v, spec):
    return "-" if v is None or v != v else format(v, spec)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="passive and LQR, no ramps (CI)")
    ap.add_argument("--out", default=None, help="folder for the figure (default: temp dir)")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss_nl_designs_"))
    out.mkdir(parents=True, exist_ok=True)
    if args.quick:
        res = nonlinear_designs(designs=("passive", "LQR"), ramps=False, ride_duration=2.0)
    else:
        res = nonlinear_designs()
    print(f"{res.consist}, {res.contact}, {res.creep_law} creep, |u| <= {res.u_max:g} N m; "
          f"ride at {3.6 * res.ride_speed:.0f} km/h")
    print(f"{'design':>16} {'linear km/h':>11} {'nonlinear km/h':>14} {'ride lin':>9} "
          f"{'ride nl':>9} {'peak N m':>9}  ramp-down")
    for r in res.rows:
        print(f"{r.label:>16} {fmt(r.linear_critical_kmh, '.1f'):>11} "
              f"{fmt(r.nonlinear_critical_kmh, '.1f'):>14} {fmt(r.ride_linear_rms, '.4f'):>9} "
              f"{fmt(r.ride_nonlinear_rms, '.4f'):>9} {r.peak_torque:9.0f}  {r.ramp_message}")
    for n in res.notes[-3:]:
        print(f"note: {n}")
    cp = res.plot()
    cp.figure.savefig(out / "nonlinear_designs.png")
    print(f"figure: {out / 'nonlinear_designs.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
