"""Quasi-linear hunting: 20 amplitudes on the 10-car consist (target < 5 s).

Baseline: a straightforward serial loop, per amplitude ``contact.linearise`` (the conicity,
Hertz and Kalker computed afresh), ``ModelPoint.with_contact(...).model()`` and the default
``critical_speed`` (the whole speed range). articss: ``studies.quasi_linear_hunting`` (one
vectorised linearisation of all amplitudes, the Hertz ellipses once per load, every search
stopping at its first crossing, through ``parallel.run``) serially, with the default workers
(one per core, joblib's loky processes: the first call starts them), and with threads.
Agreement: the critical speeds within 0.02 km/h, the same outcome and critical-mode location
at every amplitude.

    python benchmarks/bench_hunting.py [--quick]
"""

from __future__ import annotations

import sys
import time

import numpy as np

import articss
from articss.contact import linearise, max_amplitude_mm, parse_contact
from articss.models.factory import ModelPoint
from articss.studies.hunting import default_amplitudes, quasi_linear_hunting

try:
    from _common import machine, parser, report, timed
except ImportError:  # pragma: no cover - run from elsewhere
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import machine, parser, report, timed

SPEC = "S1002/60E1/40"


def baseline(point, amplitudes):
    """Per amplitude: linearise, build, search the whole range."""
    out = []
    for a in amplitudes:
        lin = linearise(SPEC, point, amplitude_mm=a)
        res = articss.critical_speed(point.with_contact(lin).model())
        out.append((res.speed_kmh, res.outcome, res.largest_element))
    return out


def main() -> int:
    args = parser(__doc__).parse_args()
    print(machine())
    n_cars, n_amp = (3, 4) if args.quick else (10, 20)
    point = ModelPoint(n_cars=n_cars)
    amps = default_amplitudes(max_amplitude_mm(parse_contact(SPEC).table()), n_amp)
    t_base, ref = timed(baseline, point, amps)
    runs = [("serial (n_jobs=1)", {"n_jobs": 1})]
    if not args.quick:
        runs += [("threads (n_jobs=2, threading)", {"n_jobs": 2, "backend": "threading"}),
                 ("default workers, first call (starts the processes)", {}),
                 ("default workers, warm", {})]
    ok = True
    best = None
    for label, kw in runs:
        t0 = time.perf_counter()
        res = quasi_linear_hunting(SPEC, point, amps, **kw)
        t = time.perf_counter() - t0
        dv = max(abs((v if np.isfinite(v) else 0.0) - (r[0] or 0.0))
                 for v, r in zip(res.critical_speed_kmh, ref, strict=True))
        same = all(o == r[1] and e == r[2] for o, e, r in
                   zip(res.outcome, res.largest_element, ref, strict=True))
        agree = dv <= 0.02 and same
        ok &= agree
        if "first call" not in label:
            best = t if best is None else min(best, t)
        report(f"{n_amp} amplitudes, {n_cars} cars, {label}", None if args.quick else t_base,
               None if args.quick else t,
               f"max |dV| {dv:.4f} km/h, outcomes and locations {'equal' if same else 'DIFFER'}"
               f" ({'yes' if agree else 'NO'}); lowest {res.lowest_critical_speed_kmh:.2f} "
               f"km/h at {res.lowest_at_amplitude_mm:g} mm, {res.bifurcation}")
    if not args.quick:
        print(f"target: < 5 s: {'met' if best < 5.0 else 'NOT met'} (best {best:.2f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
