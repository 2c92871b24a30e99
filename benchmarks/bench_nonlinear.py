"""The nonlinear consist on random track: articss.nonlinear.simulate against python-control.

Baseline: ``control.input_output_response`` on the same :class:`NonlinearConsist` (its default
solver, RK45, at the same tolerances), with the per-wheelset track inputs of the same profile
sampled every millisecond (python-control interpolates them linearly). articss:
:func:`articss.nonlinear.simulate` (``method="auto"``), the track evaluated at the exact delay
of every wheelset. Printed per case: wall times and their ratio, the real-time factor, the
right-hand-side cost (one evaluation, CPU time) and the number of evaluations, and the
agreement of the two runs' outputs (largest difference over the largest value, per signal
kind). ``--quick`` checks the agreement only, on one car over 1 s, and exits 1 when it is
worse than 1e-3.

The ramp-down cases (``articss.nonlinear.ramp_down``: S1002/60E1/40, Kalker's linear law,
100 to 70 km/h at 0.5 m/s² after 2 s, 1 and 10 cars) print the CPU time, the nonlinear
critical speed found, and for one car the same ramp through ``ct.input_output_response``
(speed as a function of time, no track) as the baseline; ``--ramp-only`` runs only them.

With ``--previous COMMIT`` every random-track case also runs on the sources of that commit
(``git archive`` into a temporary directory, a subprocess of the same interpreter, one
process after the other): its CPU time, the ratio to the current code's, and the agreement of
the two runs' outputs (largest difference over the largest value of any output). The speed-up
of the right-hand side (docs/nonlinear.md, "Speed") was measured so against 66cf8f4, the
implementation before it.

    python benchmarks/bench_nonlinear.py [--quick] [--duration 10] [--skip-baseline]
                                         [--ramp-only] [--previous COMMIT] [--cases 1,2]
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import control as ct
import numpy as np

import articss
from articss.nonlinear import nonlinear_model, simulate, track_excitation
from articss.parallel import blas_limits
from articss.ride.track import random_profile, track_spectrum

try:
    from _common import machine, parser, report
except ImportError:  # pragma: no cover - run from elsewhere
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from _common import machine, parser, report

#: Agreement required by --quick (relative to the largest value of each signal).
TOLERANCE = 1e-3

SIGNALS = ("car1_floor_y_acc", "truck1_ws1_y_rel", "truck1_ws1_left_y_over_q",
           "truck1_ws1_sum_y_force")


def track(model, speed, duration, seed=1):
    """ERRI low-level alignment and cross-level, 3-70 m, one profile for the whole run."""
    length = speed * duration + 200.0
    x, y = random_profile(track_spectrum("erri-low", "alignment"), length, 0.25, seed=seed,
                          wavelength_min=3.0, wavelength_max=70.0)
    _, dz = random_profile(track_spectrum("erri-low", "crosslevel"), length, 0.25,
                           seed=seed + 1, wavelength_min=3.0, wavelength_max=70.0)
    c = model.lateral.crosslevel_per_height
    return track_excitation(model, alignment=(x, y), crosslevel=(x, c * dz), fade_in_m=20.0)


def rhs_cost(model, speed, reps=300):
    """CPU time (s) of one single-column evaluation at a perturbed state."""
    core = model.core
    x = np.random.default_rng(0).uniform(-1e-3, 1e-3, (core.n_states, 1))
    u = np.zeros((core.n_inputs, 1))
    v = np.array([speed])
    for _ in range(10):
        core.rhs(x, u, v)
    t = time.process_time()
    for _ in range(reps):
        core.rhs(x, u, v)
    return (time.process_time() - t) / reps


def baseline(model, ex, speed, duration, rtol, atol):
    """python-control's input_output_response of the same system (RK45, same tolerances)."""
    t = np.arange(0.0, duration + 5e-4, 1e-3)
    u = np.zeros((model.ninputs, t.size))
    u[:6 * model.core.n_ws] = ex.inputs(t, speed)
    n = model.core.n_dof
    atol_v = np.concatenate([np.full(n, atol), np.full(n, 10 * atol),
                             np.full(model.core.n_series, atol)])
    clock = time.perf_counter()
    resp = ct.input_output_response(model, t, u, 0.0, params={"V": speed},
                                    t_eval=np.arange(0.0, duration + 2.5e-3, 5e-3),
                                    solve_ivp_kwargs={"rtol": rtol, "atol": atol_v})
    return time.perf_counter() - clock, resp


def agreement(run, resp):
    out = []
    for name in SIGNALS:
        a = run.signal(name)
        b = np.asarray(resp.outputs)[list(resp.output_labels).index(name)]
        m = min(a.size, b.size)
        out.append(float(np.abs(a[:m] - b[:m]).max() / max(np.abs(b[:m]).max(), 1e-30)))
    return out


# one run of simulate on another tree's sources: CPU time and outputs to a .npz
_PREVIOUS_RUN = """
import sys, time, numpy as np
sys.path[:0] = [sys.argv[1], sys.argv[2]]
import articss
from articss.nonlinear import nonlinear_model, simulate
from articss.parallel import blas_limits
from bench_nonlinear import track
n_cars, contact, law = int(sys.argv[3]), sys.argv[4] or None, sys.argv[5]
kmh, duration, rtol = (float(a) for a in sys.argv[6:9])
model = nonlinear_model(articss.articulated(n_cars), contact, creep_law=law)
ex = track(model, kmh / 3.6, duration)
with blas_limits():
    cpu = time.process_time()
    run = simulate(model, duration, V=kmh / 3.6, track=ex, rtol=rtol)
    cpu = time.process_time() - cpu
np.savez(sys.argv[9], cpu=cpu, y=np.asarray(run.outputs), evaluations=run.stats.evaluations)
"""


def previous_tree(commit):
    """The sources of ``commit`` (git archive) in a temporary directory, or None."""
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    tmp = tempfile.mkdtemp(prefix="articss-previous-")
    try:
        tar = subprocess.run(["git", "-C", repo, "archive", commit, "src"], check=True,
                             capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=tar, check=True)
    except (subprocess.CalledProcessError, OSError) as exc:
        print(f"--previous {commit}: cannot read its sources ({exc}); skipped")
        return None
    return os.path.join(tmp, "src")


def previous_case(src, n_cars, contact, law, kmh, duration, rtol, run, cpu):
    """The same case on the previous sources: CPU ratio and the outputs' agreement."""
    out = os.path.join(os.path.dirname(src), f"run_{n_cars}_{kmh:g}.npz")
    here = os.path.dirname(os.path.abspath(__file__))
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", _PREVIOUS_RUN, src, here, str(n_cars),
                    contact or "", law, str(kmh), str(duration), str(rtol), out], check=True,
                   env=env)
    prev = np.load(out)
    a, b = np.asarray(run.outputs), prev["y"]
    m = min(a.shape[1], b.shape[1])
    scale = np.maximum(np.abs(b[:, :m]).max(axis=1), 1e-30)
    agree = float((np.abs(a[:, :m] - b[:, :m]).max(axis=1) / scale).max())
    print(f"    previous implementation: CPU {float(prev['cpu']):.2f} s "
          f"({int(prev['evaluations'])} evaluations), this one {cpu:.2f} s: ratio "
          f"{float(prev['cpu']) / cpu:.2f}x; outputs agree to {agree:.1e} of their largest "
          "value")


def case(label, n_cars, contact, law, kmh, duration, rtol, do_baseline=True, previous=None):
    model = nonlinear_model(articss.articulated(n_cars), contact, creep_law=law)
    speed = kmh / 3.6
    ex = track(model, speed, duration)
    with blas_limits():
        cost = rhs_cost(model, speed)
        clock, cpu = time.perf_counter(), time.process_time()
        run = simulate(model, duration, V=speed, track=ex, rtol=rtol)
        fast_t, cpu = time.perf_counter() - clock, time.process_time() - cpu
        base_t, resp = (baseline(model, ex, speed, duration, rtol, run.stats.atol)
                        if do_baseline else (None, None))
    agree = agreement(run, resp) if resp is not None else None
    shown = ("n/a" if agree is None else
             ", ".join(f"{s.split('_', 2)[-1]} {a:.1e}" for s, a in zip(SIGNALS, agree,
                                                                         strict=True)))
    report(f"{label} ({duration:g} s at {kmh:g} km/h)", base_t, fast_t, shown)
    st = run.stats
    print(f"    CPU time of the articss run {cpu:.2f} s (wall {fast_t:.2f} s: the rest is "
          "waiting for a core)")
    print(f"    {run.status}, {st.method} ({st.reason}); {st.evaluations} evaluations, "
          f"{st.steps} steps; one evaluation {1e6 * cost:.0f} us CPU ({1e6 * st.rhs_cost_s:.0f} "
          f"us wall at the end); integration {st.wall_time_s:.2f} s + outputs "
          f"{st.output_time_s:.2f} s; {duration / fast_t:.1f}x real time")
    if previous is not None:
        previous_case(previous, n_cars, contact, law, kmh, duration, rtol, run, cpu)
    return agree


def ramp_case(n_cars, do_baseline):
    """Ramp-down from 100 to 70 km/h at 0.5 m/s² (S1002/60E1/40, linear law)."""
    from articss.nonlinear import ramp_down

    model = nonlinear_model(articss.articulated(n_cars), "S1002/60E1/40", creep_law="linear")
    with blas_limits():
        cpu = time.process_time()
        clock = time.perf_counter()
        r = ramp_down(model, 100 / 3.6, 70 / 3.6, decel=0.5, hold_s=2.0)
        wall, cpu = time.perf_counter() - clock, time.process_time() - cpu
        base = None
        if do_baseline:
            x0 = model.centred_state()
            x0[model.state_position(f"{model.core.wr.names[0]}.y")] = 0.005
            t = np.arange(0.0, r.ramp.duration + 2.5e-3, 5e-3)
            clock = time.perf_counter()
            ct.input_output_response(model, t, 0.0, x0, params={"V": r.ramp},
                                     solve_ivp_kwargs={"rtol": 1e-4, "atol": np.full(
                                         model.nstates, 1e-7)})
            base = time.perf_counter() - clock
    label = f"ramp-down, {n_cars} car(s), {r.ramp.duration:.1f} s simulated"
    speed = f"{r.speed * 3.6:.1f} km/h" if r.found else r.message
    report(label, base, wall, f"nonlinear critical speed {speed}")
    print(f"    CPU time {cpu:.2f} s (wall {wall:.2f} s)")


def main(argv=None) -> int:
    p = parser(__doc__)
    p.add_argument("--duration", type=float, default=10.0, help="run length (s)")
    p.add_argument("--skip-baseline", action="store_true", help="articss only")
    p.add_argument("--ramp-only", action="store_true", help="only the ramp-down cases")
    p.add_argument("--previous", metavar="COMMIT",
                   help="also run every random-track case on that commit's sources")
    p.add_argument("--cases", default="1,2,3,4,5,6,7",
                   help="cases to run: 1-5 the random-track ones, 6-7 the ramp-downs (1 and "
                        "10 cars), in the order printed")
    args = p.parse_args(argv)
    print(machine())
    rtol = 1e-4
    if args.quick:  # tight tolerances: the two runs must then agree to far below 1e-3
        agree = case("1 car, constant conicity", 1, None, "linear", 300.0, 1.0, 1e-7)
        agree += case("1 car, S1002/60E1/40, Polach", 1, "S1002/60E1/40", "polach", 160.0,
                      0.5, 1e-7)
        bad = [a for a in agree if not a <= TOLERANCE]
        print("agreement", "OK" if not bad else f"FAILED ({max(agree):.2e} > {TOLERANCE:g})")
        return 1 if bad else 0
    T, base = args.duration, not args.skip_baseline
    chosen = {int(c) for c in args.cases.split(",") if c.strip()}
    if args.ramp_only:
        chosen = {6, 7}
    prev = previous_tree(args.previous) if args.previous and chosen & {1, 2, 3, 4, 5} \
        else None
    cases = [("10 cars, constant conicity", 10, None, "linear", 300.0, base),
             ("1 car, constant conicity", 1, None, "linear", 300.0, base),
             ("10 cars, S1002/60E1/40, Polach", 10, "S1002/60E1/40", "polach", 160.0, base),
             ("1 car, S1002/60E1/40, Polach", 1, "S1002/60E1/40", "polach", 160.0, base),
             ("10 cars, S1002/60E1/40, Polach, hunting", 10, "S1002/60E1/40", "polach", 300.0,
              False)]
    for k, (label, n_cars, contact, law, kmh, with_base) in enumerate(cases, start=1):
        if k in chosen:
            case(label, n_cars, contact, law, kmh, T, rtol, with_base, prev)
    if 6 in chosen:
        ramp_case(1, base)
    if 7 in chosen:
        ramp_case(10, False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
