"""Command line: ``articss stability | modes | sweep | ...``.

Machine-readable output (``--json``) is a contract: keys are kept across versions, new keys
may be added. Speeds on the command line are km/h. Bad input exits with status 2 and one line
on stderr naming the offending key or value.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

__all__ = ["main"]


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one clear line, no usage dump
        raise UsageError(message)


def _progress(label: str):
    """Progress printer on stderr when it is a terminal; silent otherwise."""
    if not sys.stderr.isatty():
        return None

    def show(frac: float) -> None:
        n = int(frac * 30)
        sys.stderr.write(f"\r{label} [{'#' * n}{'.' * (30 - n)}] {frac * 100:5.1f}%")
        if frac >= 1:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def _parse_sets(items) -> dict:
    out = {}
    for item in items or []:
        key, sep, val = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"--set expects KEY=VALUE, got {item!r}")
        try:
            out[key.strip()] = float(val)
        except ValueError:
            raise UsageError(f"--set {key.strip()}: {val!r} is not a number") from None
    return out


def _params(args):
    from .parameters import load_parameters

    return load_parameters(args.params, overrides=_parse_sets(args.set))


def _consist(args, params=None):
    from .consist import articulated, mixed

    params = params if params is not None else _params(args)
    if getattr(args, "mixed", None):
        blocks = []
        for tok in args.mixed.split(","):
            tok = tok.strip()
            blocks.append(int(tok) if tok.isdigit() else tok)
        return mixed(blocks, params)
    return articulated(args.cars, args.model, params)


def _speed_arg(value: str) -> float:
    try:
        v = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not a number") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"speed must be > 0 km/h, got {value}")
    return v


def _common(p, cars=True):
    p.add_argument("--params", metavar="FILE", help="TOML parameter file (default: baseline)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a parameter, e.g. conicity=0.035 or truck.last.w_app=9e4")
    if cars:
        p.add_argument("--cars", type=int, default=10, help="articulated cars (default 10)")
        p.add_argument("--model", default="II", choices=["II", "I"], help="consist model")
        p.add_argument("--mixed", metavar="BLOCKS",
                       help="mixed consist, e.g. conventional,8,conventional (overrides --cars)")
    p.add_argument("--json", action="store_true", help="machine-readable JSON on stdout")


def _emit(args, obj, text: str) -> None:
    if args.json:
        json.dump(obj, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(text.rstrip() + "\n")


def _kinematic(params, speed_kmh):
    from .stability import KMH, kinematic_frequency_truck, kinematic_frequency_wheelset

    if speed_kmh is None:
        return None, None
    v = speed_kmh * KMH
    fw = float(kinematic_frequency_wheelset(v, params.conicity, params.a, params.r0))
    ft = float(kinematic_frequency_truck(v, params.conicity, params.a, params.r0, params.d_f,
                                         params.d_r))
    return fw, ft


def cmd_stability(args) -> None:
    from .lateral import dof_labels, lateral_model
    from .stability import KMH, critical_speed, kinematic_frequency_truck

    params = _params(args)
    consist = _consist(args, params)
    res = critical_speed(lateral_model(consist), vmin_kmh=args.vmin, vmax_kmh=args.vmax,
                         progress=_progress("critical speed"))
    fw, ft = _kinematic(params, res.speed_kmh)
    ft_creep = None
    if res.speed_kmh is not None:
        ft_creep = float(kinematic_frequency_truck(res.speed_kmh * KMH, params.conicity,
                                                   params.a, params.r0, params.d_f, params.d_r,
                                                   params.f11, params.f33))
    obj = {
        "critical_speed_kmh": res.speed_kmh,
        "frequency_hz": res.frequency_hz,
        "damping_ratio": res.damping_ratio,
        "largest_element": res.largest_element,
        "dof": len(dof_labels(consist)),
        "kinematic_frequency_wheelset_hz": fw,
        "kinematic_frequency_truck_hz": ft,
        "kinematic_frequency_truck_creep_hz": ft_creep,
        "unstable_ranges_kmh": [list(r) for r in res.unstable_ranges_kmh],
        "unstable_at_vmin": res.unstable_at_vmin,
        "vmin_kmh": args.vmin,
        "vmax_kmh": args.vmax,
        "consist": consist.describe(),
        "message": res.message,
    }
    lines = [f"{consist.describe()} ({obj['dof']} DOF)", res.message]
    if res.speed_kmh is not None:
        lines.append(f"  damping ratio at critical speed: {res.damping_ratio:.2e}")
        lines.append(f"  kinematic frequency at {res.speed_kmh:.1f} km/h: wheelset {fw:.3f} Hz, "
                     f"truck {ft:.3f} Hz (eq. 2-29), {ft_creep:.3f} Hz (creep ratio f11/f33)")
        if len(res.unstable_ranges_kmh) > 1 or res.unstable_ranges_kmh[0][1] is not None:
            lines.append(f"  unstable ranges (km/h): {res.unstable_ranges_kmh}")
    _emit(args, obj, "\n".join(lines))


def cmd_modes(args) -> None:
    from .lateral import lateral_model
    from .stability import KMH, modes

    consist = _consist(args)
    if args.vertical:
        from .cli_vertical import vertical_mode_rows
        from .vertical import vertical_model

        items = vertical_mode_rows(vertical_model(consist).modes())
    else:
        result = modes(lateral_model(consist), args.speed_kmh * KMH)
        items = result.to_list()
    if args.max:
        items = items[: args.max]
    lines = [f"{'freq (Hz)':>10} {'damping':>9} {'real':>10} {'imag':>10}  largest element"]
    for m in items:
        lines.append(f"{m['frequency_hz']:10.4f} {m['damping_ratio']:9.4f} {m['real']:10.4f} "
                     f"{m['imag']:10.4f}  {m['largest_element']}")
    _emit(args, items, "\n".join(lines))


def cmd_sweep(args) -> None:
    from .parameters import load_parameters
    from .studies import sweep

    try:
        values = [float(v) for v in args.values.split(",") if v.strip()]
    except ValueError:
        raise UsageError(
            f"--values: {args.values!r} is not a comma-separated list of numbers"
        ) from None
    if not values:
        raise UsageError("--values: give at least one value")
    base = load_parameters(args.params, overrides=_parse_sets(args.set))
    base.replace(**{args.key: values[0]})  # fail fast on an unknown key
    table = sweep(args.key, values, n_cars=args.cars, model=args.model, params=base,
                  vmin_kmh=args.vmin, vmax_kmh=args.vmax, n_jobs=args.jobs,
                  progress=_progress(f"sweep {args.key}"))
    rows = [
        {"value": r["value"], "critical_speed_kmh": r["critical_speed_kmh"],
         "frequency_hz": r["frequency_hz"], "largest_element": r["largest_element"]}
        for r in table.records()
    ]
    lines = [f"{args.key:>14} {'v_crit (km/h)':>14} {'freq (Hz)':>10}  largest element"]
    for r in rows:
        vc = "stable" if r["critical_speed_kmh"] is None else f"{r['critical_speed_kmh']:.1f}"
        fq = "-" if r["frequency_hz"] is None else f"{r['frequency_hz']:.3f}"
        lines.append(f"{r['value']:14.6g} {vc:>14} {fq:>10}  {r['largest_element'] or '-'}")
    _emit(args, rows, "\n".join(lines))


def build_parser() -> argparse.ArgumentParser:
    """The ``articss`` argument parser."""
    parser = _Parser(prog="articss", description="Linear dynamics of articulated trainsets.")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)

    p = sub.add_parser("stability", help="critical (hunting) speed of a consist")
    _common(p)
    p.add_argument("--vmin", type=_speed_arg, default=20.0, help="lowest speed, km/h")
    p.add_argument("--vmax", type=_speed_arg, default=600.0, help="highest speed, km/h")
    p.set_defaults(func=cmd_stability)

    p = sub.add_parser("modes", help="modes at a speed, least damped first")
    _common(p)
    p.add_argument("--speed-kmh", type=_speed_arg, default=300.0, help="speed, km/h")
    p.add_argument("--vertical", action="store_true", help="vertical (bounce/pitch) model")
    p.add_argument("--max", type=int, default=0, help="list at most this many modes")
    p.set_defaults(func=cmd_modes)

    p = sub.add_parser("sweep", help="critical speed vs one parameter")
    p.add_argument("key", help="parameter key, e.g. conicity or truck.last.w_app")
    p.add_argument("--values", required=True, help="comma-separated values")
    _common(p)
    p.add_argument("--vmin", type=_speed_arg, default=20.0, help="lowest speed, km/h")
    p.add_argument("--vmax", type=_speed_arg, default=600.0, help="highest speed, km/h")
    p.add_argument("--jobs", type=int, default=None, help="parallel workers (default: cores)")
    p.set_defaults(func=cmd_sweep)

    for extra in _EXTRA_COMMANDS:
        extra(sub)
    return parser


#: Hooks adding further subcommands (vertical, report, ...), each ``f(subparsers)``.
_EXTRA_COMMANDS: list = []


def main(argv=None) -> int:
    """Entry point of the ``articss`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 2 on bad input.
    """
    from .consist import ConsistError
    from .parameters import ParameterError

    _load_extras()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "command", None):
            parser.print_help()
            return 2
        if hasattr(args, "cars") and (args.cars is None or args.cars < 1):
            raise UsageError(f"--cars must be an integer >= 1, got {args.cars}")
        status = args.func(args)
    except (UsageError, ParameterError, ConsistError, ValueError) as exc:
        sys.stderr.write(f"articss: error: {exc}\n")
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        sys.stderr.write("articss: interrupted\n")
        return 130
    # A command may return a non-zero status (e.g. a report with failed sections).
    return int(status or 0)


def _load_extras() -> None:
    """Import optional command modules that register themselves in ``_EXTRA_COMMANDS``."""
    import importlib

    for name in ("articss.cli_vertical", "articss.report"):
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
