"""Lateral commands of the CLI: ``articss stability``, ``articss modes`` and ``articss sweep``.

``articss modes --vertical`` lists the vertical modes with the same columns and JSON keys
(both models' modes are :class:`articss.stability.modal.Mode`). JSON keys are a contract.

Every outcome of a critical-speed search is named in every output: a crossing inside the
range, already unstable at ``--vmin`` (the reported speed is then only an upper bound), stable
throughout, and re-stabilisation (more than one unstable range, or one that ends below
``--vmax``).
"""

from __future__ import annotations

from .common import (
    DENSE_MAX_CARS,
    UsageError,
    add_common_options,
    add_gyroscopic_option,
    add_speed_range,
    check_speed_range,
    consist_from_args,
    emit,
    int_arg,
    jobs_arg,
    lateral_options_from_args,
    mixed_blocks,
    params_from_args,
    point_from_args,
    progress_printer,
    speed_arg,
)

__all__ = ["register", "cmd_stability", "cmd_modes", "cmd_sweep", "STABILITY_KEYS",
           "SWEEP_KEYS"]

#: Keys of ``articss stability --json``, in order: every key of
#: :meth:`articss.stability.CriticalSpeedResult.to_dict` and the command's own (``dof``, the
#: kinematic frequencies of the leading truck and of every truck, ``consist``, ``gyroscopic``).
STABILITY_KEYS = ("critical_speed_kmh", "frequency_hz", "damping_ratio", "largest_element", "dof",
                  "kinematic_frequency_wheelset_hz", "kinematic_frequency_truck_hz",
                  "kinematic_frequency_truck_creep_hz", "kinematic_frequencies_by_truck",
                  "unstable_ranges_kmh", "unstable_at_vmin", "stable_throughout", "restabilises",
                  "outcome", "critical_speed_is_upper_bound", "vmin_kmh", "vmax_kmh", "consist",
                  "message", "method", "verified", "notes", "gyroscopic")

#: Keys of each row of ``articss sweep --json``, in order, from the study table's
#: :meth:`~articss.studies.StudyTable.records` (``critical_speed_is_upper_bound`` is
#: ``unstable_at_vmin``; ``unstable_ranges_kmh`` is the table's text, ``"254.1-"``).
SWEEP_KEYS = ("value", "critical_speed_kmh", "frequency_hz", "largest_element", "damping_ratio",
              "outcome", "stable_throughout", "unstable_at_vmin", "restabilises",
              ("critical_speed_is_upper_bound", "unstable_at_vmin"), "unstable_ranges_kmh",
              "message", "obtained", "verified", "notes")


def _kinematic(consist, speed_kmh):
    """Per-truck kinematic frequencies at the critical speed (None without one), each from
    the truck's own values, and the text lines that state them."""
    from ..checks import KMH
    from ..models.kinematics import truck_kinematics

    if speed_kmh is None:
        return None, []
    kin = truck_kinematics(consist, speed_kmh * KMH)
    groups: dict = {}  # trucks of equal frequencies, in truck order
    for k in kin:
        groups.setdefault((k.conicity, k.wheelset_hz, k.truck_hz, k.truck_creep_hz),
                          []).append(k.truck)

    def freqs(lam, fw, ft, fc):
        if lam <= 0:
            return ("none (conicity 0: no kinematic oscillation; the instability is not "
                    "kinematic hunting)")
        return (f"wheelset {fw:.3f} Hz, truck {ft:.3f} Hz (eq. 2-29), {fc:.3f} Hz (creep "
                "ratio f11/f33)")

    if len(groups) == 1:
        key = next(iter(groups))
        if key[0] <= 0:
            return kin, [f"  kinematic frequency: {freqs(*key)}"]
        return kin, [f"  kinematic frequency at {speed_kmh:.1f} km/h: {freqs(*key)}"]
    # Each group is labelled by its conicity and by whichever other input of the
    # frequencies varies between trucks (a, r0, half wheelbase d, creep ratio).
    inputs = {t.number: {"a": t.values["a"], "r0": t.values["r0"],
                         "d": (t.values["d_f"] + t.values["d_r"]) / 2,
                         "f11/f33": t.values["f11"] / t.values["f33"]} for t in consist.trucks}
    varying = [n for n in ("a", "r0", "d", "f11/f33")
               if len({v[n] for v in inputs.values()}) > 1]
    lines = [f"  kinematic frequencies at {speed_kmh:.1f} km/h differ by truck (each truck's "
             "own values):"]
    for key, trucks in groups.items():
        label = ", ".join([f"conicity {key[0]:g}"] + [
            f"{n} {inputs[trucks[0]][n]:g}" + (" m" if n != "f11/f33" else "")
            for n in varying])
        lines.append(f"    {_trucks_text(trucks)} ({label}): {freqs(*key)}")
    return kin, lines


def _trucks_text(numbers) -> str:
    """``"trucks 1, 4-6"``: truck numbers as runs."""
    runs, start = [], None
    for i, n in enumerate(numbers):
        if start is None:
            start = n
        if i + 1 == len(numbers) or numbers[i + 1] != n + 1:
            runs.append(f"{start}" if start == n else f"{start}-{n}")
            start = None
    word = "truck" if len(numbers) == 1 else "trucks"
    return f"{word} {', '.join(runs)}"


def _ranges_text(ranges, vmax) -> str:
    parts = []
    for lo, hi in ranges:
        parts.append(f"{lo:.1f}-{hi:.1f}" if hi is not None else f"{lo:.1f}-{vmax:g} (vmax)")
    return ", ".join(parts)


def cmd_stability(args) -> None:
    """``articss stability``: critical (hunting) speed of a consist.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``stability`` subcommand.
    """
    from ..models.lateral import dof_labels
    from ..results import result_dict
    from ..stability.search import critical_speed

    check_speed_range(args)
    model = point_from_args(args).model(progress=progress_printer("building model"))
    consist = model.consist
    res = critical_speed(model, vmin_kmh=args.vmin, vmax_kmh=args.vmax,
                         progress=progress_printer("critical speed"))
    # Every derived quantity from the trucks' own values, as the model reads them; the
    # scalar keys are the leading truck's (equal to every truck's without per-truck values).
    kin, kin_lines = _kinematic(consist, res.speed_kmh)
    lead = kin[0] if kin else None
    obj = result_dict({
        **res.to_dict(), "dof": len(dof_labels(consist)),
        "kinematic_frequency_wheelset_hz": None if lead is None else lead.wheelset_hz,
        "kinematic_frequency_truck_hz": None if lead is None else lead.truck_hz,
        "kinematic_frequency_truck_creep_hz": None if lead is None else lead.truck_creep_hz,
        "kinematic_frequencies_by_truck": None if kin is None else [
            {"truck": k.name, "conicity": k.conicity, "wheelset_hz": k.wheelset_hz,
             "truck_hz": k.truck_hz, "truck_creep_hz": k.truck_creep_hz} for k in kin],
        "consist": consist.describe(), "gyroscopic": model.options.gyroscopic},
        STABILITY_KEYS)
    ranges, outcome = obj["unstable_ranges_kmh"], obj["outcome"]
    lines = [f"{consist.describe()} ({obj['dof']} DOF), searched {args.vmin:g}-{args.vmax:g} "
             "km/h", res.message]
    if outcome == "unstable_at_vmin":
        lines.append(f"  the critical speed lies below {args.vmin:g} km/h (lower --vmin to "
                     "locate it); least stable mode at "
                     f"{args.vmin:g} km/h: {res.frequency_hz:.3f} Hz, damping ratio "
                     f"{res.damping_ratio:.3g}, largest element {res.largest_element}")
    elif res.speed_kmh is not None:
        lines.append(f"  damping ratio at critical speed: {res.damping_ratio:.2e}")
        lines += kin_lines
    if ranges:
        lines.append(f"  unstable ranges (km/h): {_ranges_text(ranges, args.vmax)}")
    if obj["restabilises"]:
        lines.append("  re-stabilises: stable again above an unstable range")
    for note in res.notes:
        lines.append(f"  note: {note}")
    if res.verified:
        lines.append(f"  verification: {res.verified}")
    emit(args, obj, "\n".join(lines))


def cmd_modes(args) -> None:
    """``articss modes``: modes at a speed, least damped first (``--vertical``: vertical model).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``modes`` subcommand.
    """
    from ..checks import KMH
    from ..stability.modal import modes

    point = point_from_args(args)
    consist = point.consist()
    if args.vertical:
        items = modes(point.model("vertical")).to_list()
        what = "vertical modes (speed-independent)"
    else:
        items = modes(point.model(), args.speed_kmh * KMH).to_list()
        what = f"lateral modes at {args.speed_kmh:g} km/h"
    total = len(items)
    if args.max:
        items = items[: args.max]
    shown = f"{len(items)} of {total}" if len(items) < total else f"all {total}"
    lines = [f"{what}, {consist.describe()}: {shown}, least damped first",
             f"{'freq (Hz)':>10} {'damping (-)':>11} {'real (1/s)':>11} {'imag (rad/s)':>12}"
             "  largest element"]
    for m in items:
        lines.append(f"{m['frequency_hz']:10.4f} {m['damping_ratio']:11.4f} {m['real']:11.4f} "
                     f"{m['imag']:12.4f}  {m['largest_element']}")
    emit(args, items, "\n".join(lines))


def _parse_values(text: str) -> list[float]:
    import math

    values = []
    for tok in text.split(","):
        tok = tok.strip()
        if not tok:
            continue
        try:
            v = float(tok)
        except ValueError:
            raise UsageError(
                f"--values: {tok!r} in {text!r} is not a number (give a comma-separated list "
                "of numbers, e.g. 0.02,0.03,0.04)") from None
        if not math.isfinite(v):
            raise UsageError(f"--values: {tok!r} is not finite")
        values.append(v)
    if not values:
        raise UsageError("--values: give at least one value")
    if len(values) > 1000:
        raise UsageError(f"--values: at most 1000 values, got {len(values)}")
    return values


def cmd_sweep(args) -> None:
    """``articss sweep``: critical speed versus one parameter.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``sweep`` subcommand.
    """
    from ..results import result_dict
    from ..studies.sweeps import sweep
    from .common import check_scale

    check_speed_range(args)
    values = _parse_values(args.values)
    base = params_from_args(args)
    for v in values:  # every value: its own key, value and scale check, in this process
        check_scale(base.replace(**{args.key: v}))
    blocks = mixed_blocks(args)
    table = sweep(args.key, values, n_cars=args.cars, model=args.model, params=base,
                  blocks=blocks, vmin_kmh=args.vmin, vmax_kmh=args.vmax, n_jobs=args.jobs,
                  progress=progress_printer(f"sweep {args.key}"),
                  full_search=args.full_search, options=lateral_options_from_args(args))
    rows = [result_dict(r, SWEEP_KEYS) for r in table.records()]
    if args.csv:
        import sys

        sys.stdout.write(table.to_csv())
        return
    from ..parameters import UNITS

    unit = UNITS.get(args.key.split(".")[-1], "")
    consist_text = (consist_from_args(args, base.replace(**{args.key: values[0]})).describe())
    head = f"{args.key} ({unit})" if unit else args.key
    lines = [f"critical speed vs {args.key}, {consist_text}, searched {args.vmin:g}-"
             f"{args.vmax:g} km/h",
             f"{head:>16} {'v_crit (km/h)':>16} {'freq (Hz)':>10}  largest element  outcome"]
    for r in rows:
        if r["outcome"] == "stable":
            vc = "stable"
        elif r["outcome"] == "unstable_at_vmin":
            vc = f"< {args.vmin:g}"
        else:
            vc = f"{r['critical_speed_kmh']:.1f}"
        crossing = r["outcome"] in ("critical", "restabilises")
        fq = f"{r['frequency_hz']:.3f}" if crossing and r["frequency_hz"] is not None else "-"
        word = {"critical": "critical speed in range",
                "unstable_at_vmin": "already unstable at --vmin",
                "stable": "stable throughout",
                "restabilises": f"re-stabilises ({r['unstable_ranges_kmh']} km/h)"}[r["outcome"]]
        el = r["largest_element"] if fq != "-" else "-"
        lines.append(f"{r['value']:16.6g} {vc:>16} {fq:>10}  {el or '-':<15}  {word}")
    if not args.full_search:
        lines.append("(first crossing only; --full-search also finds re-stabilisation)")
    emit(args, rows, "\n".join(lines))


def register(subparsers) -> None:
    """Add the ``stability``, ``modes`` and ``sweep`` subcommands.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("stability", help="critical (hunting) speed of a consist",
                              description="Critical (hunting) speed: the lowest speed in "
                              "[--vmin, --vmax] at which a lateral mode becomes unstable.")
    add_common_options(p)
    add_speed_range(p)
    add_gyroscopic_option(p)
    p.set_defaults(func=cmd_stability)

    p = subparsers.add_parser("modes", help="modes at a speed, least damped first",
                              description="Modes of the lateral (or vertical) model, least "
                              "damped first.")
    add_common_options(p, max_cars=DENSE_MAX_CARS)
    p.add_argument("--speed-kmh", type=speed_arg, default=300.0, metavar="KMH",
                   help="speed, km/h, in (0, 2000] (lateral modes only)")
    p.add_argument("--vertical", action="store_true", help="vertical (bounce/pitch) model")
    add_gyroscopic_option(p)
    p.add_argument("--max", type=int_arg(0), default=0, metavar="N",
                   help="list at most N modes, N >= 0; 0 lists all (default: 0)")
    p.set_defaults(func=cmd_modes)

    p = subparsers.add_parser("sweep", help="critical speed vs one parameter",
                              description="Critical speed at each value of one parameter.")
    p.add_argument("key", help="parameter key, e.g. conicity or truck.last.w_app")
    p.add_argument("--values", required=True, metavar="V1,V2,...",
                   help="comma-separated values of KEY in its SI unit (1 to 1000 values)")
    add_common_options(p)
    add_speed_range(p)
    add_gyroscopic_option(p)
    p.add_argument("--jobs", type=jobs_arg, default=None, metavar="N",
                   help="parallel workers, 1..256 (default: one per core)")
    p.add_argument("--full-search", action="store_true",
                   help="search the whole speed range at every value (finds re-stabilisation;"
                        " slower)")
    p.add_argument("--csv", action="store_true",
                   help="the study table as CSV on stdout (every column)")
    p.set_defaults(func=cmd_sweep)
