"""Linear yaw-actuator designs on the nonlinear plant, with actuator saturation.

One car on the S1002/60E1/40 contact table (Kalker's linear law on the table's geometry),
whose centred state turns unstable at 116.4 km/h and which hunts in a limit cycle down to
88 km/h. At 150 km/h, from the leading wheelset displaced 5 mm, two LQR gains on the truck
yaw actuators (``truckK_yaw_actuator``, N m, in parallel with the yaw dampers) are closed
around the *nonlinear* consist, with the torque saturated at ``u_max``:

* ``design.lqr_yaw_control`` on the linear lateral model (the parameter set's constant
  conicity): the design package's gain;
* ``control.lqr`` on the linearisation of the nonlinear consist itself (the table's slopes at
  the centre), with the same weights.

The fast path (``simulate(actuators=...)``) runs every case; one case also runs through
``ct.interconnect`` (plant, gain, saturation block) and ``ct.input_output_response``, and the
two paths are compared.

    python examples/nonlinear_yaw_control.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import control as ct  # noqa: E402
import numpy as np  # noqa: E402

import articss  # noqa: E402
from articss import design  # noqa: E402
from articss.nonlinear import nonlinear_model, simulate  # noqa: E402
from articss.nonlinear.bifurcation import amplitude_frequency  # noqa: E402


def table_lqr(nl, lat, speed):
    """LQR on the nonlinear consist's own linearisation (actuator columns), design weights."""
    lin = nl.linearize(nl.centred_state(), 0, params={"V": speed})
    cols = [nl.input_labels.index(f"{t.name}_yaw_actuator") for t in lat.consist.trucks]
    Q, R = design.default_lqr_weights(lat)
    K, _, _ = ct.lqr(lin.A, lin.B[:, cols], Q, R)
    K = np.asarray(K)
    top = np.linalg.eigvals(lin.A - lin.B[:, cols] @ K).real.max()
    print(f"table LQR: largest real part of the closed-loop linearisation {top:.3f} 1/s "
          f"(open loop {np.linalg.eigvals(lin.A).real.max():.3f} 1/s)")
    return K


def run_case(nl, K, u_max, speed, duration, x0):
    def law(t, x):
        return np.clip(-K @ x, -u_max, u_max)

    run = simulate(nl, duration, V=speed, x0=x0, actuators=law)
    t = np.asarray(run.time)
    y = run.signal("truck1_ws1_y_rel")
    late = t >= t[-1] - 1.0
    before = (t >= t[-1] - 2.0) & ~late
    amp, freq = amplitude_frequency(t[late], y[late])
    ratio = amp / max(amplitude_frequency(t[before], y[before])[0], 1e-300)
    torque = np.abs(np.clip(-K @ np.asarray(run.states), -u_max, u_max)).max()
    return run, amp, freq, torque, ratio


def verdict(amp, ratio):
    """A settled cycle (last second within 5 % of the one before), decaying, or growing."""
    if amp < 1e-5 or ratio < 0.95:
        return f"decays (x{ratio:.2f} per s)"
    if ratio <= 1.05:
        return "hunting (settled cycle)"
    return f"growing (x{ratio:.2f} per s)"


def through_python_control(nl, K, u_max, speed, duration, x0):
    """The same loop with ct.interconnect: plant (states as outputs), gain, saturation."""
    acts = [f"{t.name}_yaw_actuator" for t in nl.lateral.consist.trucks]
    plant = ct.nlsys(nl.updfcn, lambda t, x, u, p: x, name="plant", states=nl.state_labels,
                     inputs=nl.input_labels, outputs=nl.state_labels, params={"V": speed})
    gain = ct.ss([], [], [], -K, name="K", inputs=nl.state_labels,
                 outputs=[f"{a}_demand" for a in acts])
    sat = ct.nlsys(None, lambda t, x, u, p: np.clip(u, -u_max, u_max), name="saturation",
                   inputs=[f"{a}_demand" for a in acts], outputs=acts)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the track inputs stay unconnected
        loop = ct.interconnect([plant, gain, sat], inplist=["ws1_y_track"],
                               outlist=["truck1_ws1_y"])
    t = np.linspace(0.0, duration, int(round(duration / 0.005)) + 1)
    x = np.zeros(loop.nstates)
    x[: x0.size] = x0
    clock = time.perf_counter()
    resp = ct.input_output_response(loop, t, 0.0, x, params={"V": speed},
                                    solve_ivp_kwargs={"rtol": 1e-6, "atol": 1e-9})
    return resp, time.perf_counter() - clock


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer cases, shorter runs (CI)")
    ap.add_argument("--out", default=None, help="folder for the figure (default: temp dir)")
    args = ap.parse_args(argv)
    out = Path(args.out or tempfile.mkdtemp(prefix="articss_nl_yaw_"))
    out.mkdir(parents=True, exist_ok=True)

    lat = articss.lateral_model(articss.articulated(1))
    nl = nonlinear_model(lat, "S1002/60E1/40", creep_law="linear")
    speed = 150 / 3.6
    duration = 3.0 if args.quick else 4.0
    x0 = nl.centred_state()
    x0[nl.state_position("truck1.ws1.y")] = 0.005
    gains = {"table LQR (ct.lqr on the linearisation)": table_lqr(nl, lat, speed)}
    if not args.quick:
        gains["design.lqr_yaw_control (constant conicity)"] = design.lqr_yaw_control(
            lat, speed).K
    limits = [np.inf, 2e3] if args.quick else [np.inf, 1e4, 2e3, 5e2]
    print(f"{lat.consist.describe()}, S1002/60E1/40, {speed * 3.6:.0f} km/h, 5 mm start, "
          f"{duration:g} s")
    _, amp0, f0, _, r0 = run_case(nl, np.zeros((2, nl.nstates)), 1.0, speed, duration, x0)
    print(f"passive: amplitude over the last 1 s {1e3 * amp0:.3f} mm at {f0:.2f} Hz: "
          f"{verdict(amp0, r0)}")
    print(f"{'gain':>44} {'u_max N m':>9} {'amp mm':>7} {'peak N m':>9}  verdict")
    runs = {}
    for name, K in gains.items():
        for u_max in limits:
            run, amp, _, peak, ratio = run_case(nl, K, u_max, speed, duration, x0)
            runs[(name, u_max)] = run
            what = verdict(amp, ratio) + ("" if run.status == "completed" else
                                           f" ({run.status})")
            print(f"{name:>44} {u_max:9.0f} {1e3 * amp:7.3f} {peak:9.0f}  {what}")
    name = next(iter(gains))
    small = nl.centred_state()
    small[nl.state_position("truck1.ws1.y")] = 5e-5
    _, amp_s, _, _, r_s = run_case(nl, gains[name], np.inf, speed, duration, small)
    print(f"{name}, unlimited, from 0.05 mm instead: {1e3 * amp_s:.4f} mm, "
          f"{verdict(amp_s, r_s)}: the centred state is stable, the cycle coexists with it")
    u_max = limits[-1]
    resp, wall = through_python_control(nl, gains[name], u_max, speed, duration, x0)
    ours = runs[(name, u_max)].signal("truck1_ws1_y")
    diff = np.abs(np.asarray(resp.outputs)[: ours.size] - ours).max() / np.abs(ours).max()
    print(f"ct.interconnect + input_output_response ({name}, u_max {u_max:.0f} N m): "
          f"{wall:.1f} s wall; largest difference to simulate() {diff:.1e} of the largest "
          "value")
    cp = runs[(name, u_max)].plot(["truck1_ws1_y_rel", "truck1_ws1_left_y_over_q"])
    cp.figure.savefig(out / "nonlinear_yaw_control.png")
    print(f"figure: {out / 'nonlinear_yaw_control.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
