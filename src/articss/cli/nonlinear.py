"""Nonlinear time-domain commands of the CLI: ``articss simulate`` and ``articss bifurcation``
(:mod:`articss.nonlinear`).

``articss simulate --speed-kmh 300 --duration-s 10 --track erri-low --contact S1002/60E1/40
--json``: a run of the nonlinear consist on random track (or a discrete input, or perfect
track from a displaced leading wheelset), judged by :func:`articss.nonlinear.running_safety`.
JSON keys are a contract: ``max_y_mm``, ``y_over_q_max``, ``delta_q_over_q_max``,
``sigma_y_max_kn``, ``sigma_y_limit_kn``, ``sigma_y_rms_100m_max_kn``, ``stable``, ``events``;
the limits beside them, flags, per-axle detail, the run's statistics and notes are added.

``articss bifurcation --contact S1002/60E1/40 --json``: the linear critical speed of the
linearised consist, the ramp-down nonlinear critical speed, the stable limit-cycle branch
by long runs and both branches by shooting (``--shooting N``); keys
``linear_critical_speed_kmh``, ``nonlinear_critical_speed_kmh``, ``branch`` (``speed_kmh``,
``amplitude_mm``, ``frequency_hz``, ``stable``) are a contract, with
``quasi_linear_critical_speed_kmh`` (the lowest point of the quasi-linear hunting curve of the
same consist and table, :func:`articss.nonlinear.quasi_linear_estimate`). One car by default:
a 10-car ramp-down costs 1.2 times the one-car one (measured), but a shooting step integrates one
column per state (ten times as many) of a ten times larger system (``--cars``).
"""

from __future__ import annotations

from .comfort import LATERAL_TRACKS
from .common import (
    CREEP_LAWS,
    UsageError,
    add_common_options,
    emit,
    float_arg,
    int_arg,
    speed_arg,
)

__all__ = ["register", "cmd_simulate", "cmd_bifurcation", "SIMULATE_TRACKS"]

#: Track classes of ``simulate --track``: those with alignment and cross-level spectra
#: (:data:`articss.cli.comfort.LATERAL_TRACKS`) and ``chinese``, alignment only (a nonlinear
#: run takes the components a class gives; the linear ride needs both); ``none``: perfect track.
SIMULATE_TRACKS = ("none",) + LATERAL_TRACKS + ("chinese",)

_duration = float_arg(0.0, 600.0, lo_open=True, unit="s")
_mm = float_arg(-200.0, 200.0, unit="mm")
_length = float_arg(0.0, 1000.0, lo_open=True, unit="m")
_mu = float_arg(0.0, 1.0, lo_open=True)


def model_from_args(args):
    """The nonlinear consist named by the common options, ``--contact``, ``--creep-law``,
    ``--mu``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Returns
    -------
    articss.nonlinear.NonlinearConsist
    """
    from ..nonlinear import nonlinear_model
    from .common import point_and_contact_from_args

    law = args.creep_law or ("polach" if args.contact else "linear")
    if law != "linear" and not args.contact:
        raise UsageError(f"--creep-law {law} needs --contact (the saturation needs the "
                         "contact's normal load and ellipse)")
    # the point without the linearised contact: the nonlinear consist evaluates the table
    # itself (a linearisation would need the contact options these commands do not have)
    point = point_and_contact_from_args(args, contact=False)[0]
    return nonlinear_model(point.model(), args.contact, creep_law=law, mu=args.mu)


def _track(args, model, speed, duration):
    from ..nonlinear import discrete_track, random_track

    if args.track != "none" and args.discrete:
        raise UsageError("give either --track (random) or --discrete, not both")
    if args.discrete:
        if args.amplitude_mm is None:
            raise UsageError(f"--discrete {args.discrete} needs --amplitude-mm")
        return discrete_track(model, args.discrete, 1e-3 * args.amplitude_mm, args.length_m)
    if args.amplitude_mm is not None:
        raise UsageError("--amplitude-mm belongs to --discrete")
    if args.track == "none":
        return None
    comps = ("alignment",) if args.track == "chinese" else ("alignment", "crosslevel")
    length = speed * duration + float(model.lateral.wheelset_positions[-1]) + 50.0
    return random_track(model, args.track, length, seed=args.seed, components=comps)


def cmd_simulate(args) -> None:
    """``articss simulate``: a nonlinear run and its running safety.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``simulate`` subcommand.
    """
    from ..checks import KMH
    from ..nonlinear import running_safety, simulate

    model = model_from_args(args)
    speed = args.speed_kmh * KMH
    track = _track(args, model, speed, args.duration_s)
    x0 = None
    if args.initial_y_mm:
        x0 = {model.core.state_labels[model.state_position(
            f"{model.core.wr.names[0]}.y")]: 1e-3 * args.initial_y_mm}
    run = simulate(model, args.duration_s, V=speed, track=track, x0=x0)
    safety = running_safety(run, model)
    obj = safety.to_dict()
    obj.update({"contact": args.contact, "creep_law": model.core.wr.law,
                "track": None if track is None or args.discrete else args.track,
                "seed": args.seed if args.track != "none" else None,
                "discrete": args.discrete, "stats": run.stats.to_dict(),
                "consist": model.lateral.consist.describe()})
    where = (f"{args.track} track (seed {args.seed})" if args.track != "none" else
             f"{args.discrete} {args.amplitude_mm:g} mm over {args.length_m:g} m"
             if args.discrete else "perfect track")
    lines = [f"nonlinear run, {model.lateral.consist.describe()}, {args.speed_kmh:g} km/h, "
             f"{where}, contact {args.contact or 'constant conicity'}, "
             f"{model.core.wr.law} creep: {run.status} after {safety.duration:.2f} s "
             f"({safety.distance:.0f} m)"]
    for e in run.events:
        lines.append(f"  event {e.name}{'' if e.terminal else ' (not terminal)'} at "
                     f"{e.time:.3f} s: {e.message}")
    lines.append(f"{'wheelset':>12} {'y mm':>6} {'Y/Q':>6} {'2 m':>6} {'Nadal':>6} "
                 f"{'dQ/Q0':>6} "
                 f"{'SY kN':>7} {'limit':>6} {'SYrms kN':>8} {'limit':>6}  verdict")
    for a in safety.axles:
        rms = "-" if a.rms_ok is None else f"{1e-3 * a.sigma_y_rms_max:.2f}"
        bad = [n for n, ok in (("Nadal", a.nadal_ok), ("dQ/Q0", a.delta_q_ok),
                               ("Prud'homme", a.prudhomme_ok), ("RMS", a.rms_ok))
               if ok is False]
        m2 = "-" if a.y_over_q_2m_max != a.y_over_q_2m_max else f"{a.y_over_q_2m_max:.3f}"
        lines.append(f"{a.wheelset:>12} {1e3 * a.max_y_rel:6.2f} {a.y_over_q_max:6.3f} "
                     f"{m2:>6} "
                     f"{a.nadal_limit:6.3f} {a.delta_q_over_q_max:6.3f} "
                     f"{1e-3 * a.sigma_y_max:7.2f} {1e-3 * a.sigma_y_limit:6.1f} "
                     f"{rms:>8} {1e-3 * a.sigma_y_rms_limit:6.1f}  "
                     f"{'EXCEEDS ' + ', '.join(bad) if bad else 'ok'}")
    verdict = {True: "met", False: "NOT met", None: "no verdict (run shorter than 100 m)"}
    lines.append(f"EN 14363 stability (100 m RMS of SY <= (10 + P/3)/2 kN, P the static axle "
                 f"load): {verdict[safety.criterion_met]}; stable: {safety.stable}")
    if not safety.model_valid:
        lines.append("MODEL NOT VALID: the constant-conicity contact went beyond its flange "
                     "clearance (give --contact)")
    lines.append("  Y/Q raw maximum and 2 m mean (Nadal judged on the 2 m mean); dQ/Q0 wheel "
                 "unloading against 0.6; SY track-shifting force against Prud'homme 10 + P/3 kN")
    lines += [f"note: {n}" for n in safety.notes]
    if args.plot:
        from ..plotting.nonlinear import plot_run_safety

        plot_run_safety(run, safety, path=args.plot)
        lines.append(f"figure written to {args.plot}")
        obj["figure"] = args.plot
    emit(args, obj, "\n".join(lines))


def cmd_bifurcation(args) -> None:
    """``articss bifurcation``: linear and nonlinear critical speeds, the stable branch.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``bifurcation`` subcommand.
    """
    import numpy as np

    from ..checks import KMH
    from ..nonlinear import bifurcation

    if args.vmin >= args.vmax:
        raise UsageError(f"--vmin ({args.vmin:g} km/h) must be below --vmax ({args.vmax:g} "
                         "km/h)")
    n = int(round((args.vmax - args.vmin) / args.step_kmh))
    if n < 1 or n > 200:
        raise UsageError(f"--step-kmh {args.step_kmh:g} gives {n + 1} speeds between --vmin "
                         "and --vmax: need 2..201")
    speeds = np.linspace(args.vmin, args.vmax, n + 1) * KMH
    model = model_from_args(args)
    res = bifurcation(model, speeds, decel=args.decel, hold_s=args.hold_s,
                      threshold_m=1e-3 * args.threshold_mm, shooting_points=args.shooting)
    obj = res.to_dict()
    obj.update({"contact": args.contact, "creep_law": model.core.wr.law,
                "consist": model.lateral.consist.describe()})
    lin = res.linear
    lines = [f"bifurcation, {model.lateral.consist.describe()}, contact "
             f"{args.contact or 'constant conicity'}, {model.core.wr.law} creep",
             "linear critical speed (linearisation at the centred state): " +
             (f"{lin.speed / KMH:.1f} km/h, {lin.frequency:.2f} Hz" if lin.found else
              "none in the searched range"),
             "nonlinear critical speed (ramp-down, "
             f"{args.decel:g} m/s^2 from {args.vmax:g} km/h): " +
             (f"{res.ramp.speed / KMH:.1f} km/h" if res.ramp.found else
              f"NOT FOUND ({res.ramp.message})"),
             f"{'speed km/h':>10} {'amplitude mm':>12} {'freq Hz':>8}  cycle"]
    vq = res.quasi_linear_critical_speed
    if res.quasi_linear is not None:
        q = res.quasi_linear
        lines.insert(-1, "quasi-linear estimate (lowest point of the hunting curve): " +
                     (f"{vq / KMH:.1f} km/h at {q.lowest_at_amplitude_mm:.3f} mm" if vq == vq
                      else "none (" + ("stable throughout" if q.stable_throughout else
                                       "only an upper bound") + ")"))
    for p in res.branch:
        amp = "-" if p.amplitude != p.amplitude else f"{1e3 * p.amplitude:.3f}"
        fr = "-" if p.frequency != p.frequency else f"{p.frequency:.2f}"
        lines.append(f"{p.speed / KMH:10.1f} {amp:>12} {fr:>8}  "
                     f"{'stable' if p.alive else 'decays (' + p.status + ')'}")
    low = res.lowest_branch_speed
    sub = {True: "subcritical (cycles below the linear critical speed)",
           False: "no cycle below the linear critical speed", None: "no verdict"}
    lines.append(f"lowest branch speed: {low / KMH:.1f} km/h; " if low == low else
                 "no limit cycle on the grid; ")
    lines[-1] += sub[res.subcritical]
    if res.orbits:
        lines.append(f"shooting (Newton on the period map, Floquet multipliers): fold at "
                     f"{res.fold_speed / KMH:.1f} km/h" if res.fold_speed == res.fold_speed
                     else "shooting: no converged orbit")
        lines.append(f"{'speed km/h':>10} {'amplitude mm':>12} {'freq Hz':>8} {'|mu|max':>8} "
                     f"{'accuracy':>8}  cycle")
        for o in res.orbits:
            verdict = {True: "stable", False: "UNSTABLE", None: "undecided"}[o.stable]
            lines.append(f"{o.speed / KMH:10.1f} {1e3 * o.amplitude:12.3f} {o.frequency:8.2f} "
                         f"{np.max(np.abs(o.multipliers)):8.3f} {o.accuracy:8.1e}  "
                         f"{verdict if o.converged else 'not converged'}")
    lines.append("  amplitude: largest |y_rel| of the leading wheelset; long runs find the "
                 "stable branch, shooting both (accuracy: |trivial multiplier - 1|)")
    lines += [f"note: {n}" for n in res.notes]
    if args.plot:
        from ..plotting.nonlinear import save_bifurcation

        save_bifurcation(res, args.plot)
        lines.append(f"figure written to {args.plot}")
        obj["figure"] = args.plot
    emit(args, obj, "\n".join(lines))


def _register_bifurcation(subparsers) -> None:
    p = subparsers.add_parser("bifurcation", help="nonlinear critical speed by ramp-down and "
                              "the stable limit-cycle branch against speed")
    add_common_options(p)
    p.set_defaults(cars=1)
    p.add_argument("--contact", default="S1002/60E1/40", metavar="PAIR",
                   help="contact table (a wheel/rail/inclination pair): the constant-conicity "
                   "consist has no limit cycle")
    p.add_argument("--law", "--creep-law", dest="creep_law", choices=CREEP_LAWS, default="linear",
                   help="creep-force law (Kalker's linear law on the table by default: the "
                   "cheapest; the table's geometry makes the cycles)")
    p.add_argument("--mu", type=_mu, default=0.3, help="friction coefficient, in (0, 1]")
    p.add_argument("--vmin", type=speed_arg, default=70.0, metavar="KMH",
                   help="lowest speed of the branch and end of the ramp, km/h")
    p.add_argument("--vmax", type=speed_arg, default=130.0, metavar="KMH",
                   help="highest speed of the branch and start of the ramp, km/h (above the "
                   "linear critical speed)")
    p.add_argument("--step-kmh", type=float_arg(0.0, 500.0, lo_open=True, unit="km/h"),
                   default=10.0, metavar="KMH", help="speed step of the branch, km/h")
    p.add_argument("--decel", type=float_arg(0.0, 10.0, lo_open=True, unit="m/s^2"),
                   default=0.5, help="ramp-down deceleration, m/s^2")
    p.add_argument("--hold-s", type=float_arg(0.0, 60.0, unit="s"), default=3.0,
                   help="time at --vmax before the ramp, s")
    p.add_argument("--threshold-mm", type=float_arg(0.0, 10.0, lo_open=True, unit="mm"),
                   default=0.1, help="amplitude below which there is no limit cycle, mm")
    p.add_argument("--shooting", type=int_arg(0, 100), default=8, metavar="N",
                   help="orbits by shooting through the fold onto the unstable branch (about "
                   "7 s of CPU each for one car; 0: none)")
    p.add_argument("--plot", metavar="FILE", help="write the bifurcation figure")
    p.set_defaults(func=cmd_bifurcation)


def register(subparsers) -> None:
    """Add the ``simulate`` and ``bifurcation`` subcommands.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("simulate", help="nonlinear time-domain run on random or "
                              "discrete track: Y/Q vs Nadal, dQ/Q, SY vs Prud'homme, EN 14363 "
                              "stability")
    add_common_options(p)
    p.add_argument("--speed-kmh", type=speed_arg, required=True, metavar="KMH",
                   help="speed, km/h (<= 612: the model refuses above 170 m/s)")
    p.add_argument("--duration-s", type=_duration, default=10.0, metavar="S",
                   help="simulated time, s, in (0, 600]")
    p.add_argument("--track", default="none", choices=SIMULATE_TRACKS,
                   metavar="CLASS", help="random track: alignment and cross-level of the "
                   "class's spectra, 3-70 m (chinese: alignment only), or none")
    p.add_argument("--seed", type=int_arg(0, 2**32 - 1), default=1, metavar="N",
                   help="random-track seed")
    p.add_argument("--discrete", choices=("kink", "cosine", "twist"),
                   help="discrete input instead of random track: triangular alignment kink, "
                   "alignment cosine, or cross-level twist (triangular rail-height difference)")
    p.add_argument("--amplitude-mm", type=_mm, metavar="MM",
                   help="peak of the discrete input, mm (alignment or rail-height difference)")
    p.add_argument("--length-m", type=_length, default=10.0, metavar="M",
                   help="length of the discrete input, m")
    p.add_argument("--initial-y-mm", type=_mm, default=0.0, metavar="MM",
                   help="initial lateral displacement of the leading wheelset, mm")
    p.add_argument("--contact", metavar="PAIR", help="contact table of a wheel/rail/"
                   "inclination pair, e.g. S1002/60E1/40 (default: the parameter set's "
                   "constant conicity, linear creep)")
    p.add_argument("--law", "--creep-law", dest="creep_law", choices=CREEP_LAWS,
                   help="creep-force law (default polach with --contact, linear without)")
    p.add_argument("--mu", type=_mu, default=0.3, help="friction coefficient, in (0, 1]")
    p.add_argument("--plot", metavar="FILE", help="write the run's figure (png, pdf, svg)")
    p.set_defaults(func=cmd_simulate)
    _register_bifurcation(subparsers)
