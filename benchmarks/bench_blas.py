"""BLAS threads: python-control's own heavy calls with the default threads and limited.

On the 2-core machine multi-threaded OpenBLAS makes mid-size dense solves (200-700 states)
many times slower than one thread. articss limits every heavy call of its own
(:func:`articss.parallel.limited_blas`); for python-control's calls on articss's exports the
user enters :func:`articss.parallel.blas_limits`. Measured both ways in the same run:

* ``control.lqr`` of the 10-car lateral stability plant (196 states, 22 yaw actuators);
* ``control.frequency_response`` of the 10-car Padé export, alignment to one floor
  acceleration (a SISO system of about 700 states), 200 frequencies;
* ``control.interconnect`` of that Padé export with a yaw-rate gain;
* ``articss.design.lqr_yaw_control`` (limited inside) against the same ``control.lqr`` with
  default threads.

The results must agree to round-off (``--quick``: the small 3-car case, agreement only).

    python benchmarks/bench_blas.py [--quick]
"""

from __future__ import annotations

import sys

import control
import numpy as np
from threadpoolctl import threadpool_info

import articss
from articss.design import default_lqr_weights, lqr_yaw_control
from articss.parallel import blas_limits

try:
    from _common import machine, parser, report, timed
except ImportError:  # pragma: no cover - run from elsewhere
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import machine, parser, report, timed


def limited(fn, *args, **kw):
    with blas_limits():
        return fn(*args, **kw)


def main() -> int:
    a = parser(__doc__).parse_args()
    cars = 3 if a.quick else 10
    print(machine())
    threads = {i["internal_api"]: i["num_threads"] for i in threadpool_info()
               if i.get("user_api") == "blas"}
    print(f"default BLAS threads: {threads}")
    lat = articss.lateral_model(articss.articulated(cars))
    V = 250 / 3.6
    ok = True

    P = lat.state_space(V)
    Q, R = default_lqr_weights(lat)
    t_lqr, (K_def, _, _) = timed(control.lqr, P, Q, R)
    t_lim, (K_lim, _, _) = timed(limited, control.lqr, P, Q, R)
    err = float(np.max(np.abs(K_def - K_lim)) / np.max(np.abs(K_def)))
    ok &= err < 1e-6
    report(f"control.lqr, {P.nstates} states", None if a.quick else t_lqr,
           None if a.quick else t_lim, f"max |dK|/|K| {err:.1e}")

    G = lat.state_space(V, delay="pade", outputs=["car2_floor_y_acc"])
    siso = G["car2_floor_y_acc", "track_alignment"]
    w = np.logspace(-1, np.log10(2 * np.pi * 10.0), 50 if a.quick else 200)
    t_def, H_def = timed(control.frequency_response, siso, w)
    t_lim, H_lim = timed(limited, control.frequency_response, siso, w)
    err = float(np.max(np.abs(H_def.complex - H_lim.complex)) / np.max(np.abs(H_def.complex)))
    ok &= err < 1e-8
    report(f"control.frequency_response, SISO of {siso.nstates} states, {w.size} frequencies",
           None if a.quick else t_def, None if a.quick else t_lim, f"max rel. diff {err:.1e}")

    K = control.tf([-4e4], [1], inputs="truck2_yaw_vel", outputs="truck2_yaw_actuator")
    G2 = lat.state_space(V, delay="pade", outputs=["car2_floor_y_acc", "truck2_yaw_vel"])
    kw = dict(inputs=["track_alignment"], outputs=["car2_floor_y_acc"], check_unused=False)
    t_def, L_def = timed(control.interconnect, [G2, K], **kw)
    t_lim, L_lim = timed(limited, control.interconnect, [G2, K], **kw)
    err = float(np.max(np.abs(L_def.A - L_lim.A)))
    ok &= err == 0.0
    report(f"control.interconnect, Padé export of {G2.nstates} states and a yaw-rate gain",
           None if a.quick else t_def, None if a.quick else t_lim, f"max |dA| {err:.1e}")

    t_art, design = timed(lqr_yaw_control, lat, V, vmin_kmh=200.0, vmax_kmh=500.0)
    err = float(np.max(np.abs(design.K - K_def)) / np.max(np.abs(K_def)))
    ok &= err < 1e-6
    report("articss lqr_yaw_control (limited inside) vs control.lqr with default threads "
           "(the gain only)", None if a.quick else t_lqr, None if a.quick else t_art,
           f"max |dK|/|K| {err:.1e}")
    print("agreement:", "yes" if ok else "NO")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
