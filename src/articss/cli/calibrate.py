"""The ``articss calibrate`` command: fit free parameters to targets, write a parameter file.

``articss calibrate TARGETS.toml --free KEY[,KEY...] [--bounds KEY=LO:HI[,...]] --out FILE``
reads the targets (``docs/calibration.md``), fits the free keys and writes a parameter file
that holds only what differs from its base, each fitted key with a provenance comment. Bounds
come from ``--bounds``, else from the targets file's ``[free.KEY]`` tables, else from
:data:`articss.calibration.PLAUSIBLE_RANGES`, else half to twice the base value.
"""

from __future__ import annotations

import math
from pathlib import Path

from .common import (
    AnalysisError,
    UsageError,
    add_gyroscopic_option,
    check_out_file,
    emit,
    int_arg,
    lateral_options_from_args,
    params_from_args,
    path_arg,
    progress_printer,
    split_items,
)

__all__ = ["register", "cmd_calibrate", "parse_bounds"]


def parse_bounds(items) -> dict:
    """The ``--bounds KEY=LO:HI[,KEY=LO:HI...]`` arguments as ``{key: (lo, hi)}``.

    Parameters
    ----------
    items : sequence of str or None
        The ``--bounds`` arguments (each may hold several comma-separated bounds).

    Returns
    -------
    dict

    Raises
    ------
    UsageError
        Malformed or empty item, or a bound that is not a finite number.
    """
    out = {}
    for item in items or []:
        for part in split_items(item, "--bounds"):
            key, sep, rng = part.partition("=")
            lo, sep2, hi = rng.partition(":")
            if not sep or not sep2 or not key.strip():
                raise UsageError(f"--bounds expects KEY=LO:HI, got {part!r}")
            try:
                bound = (float(lo), float(hi))
            except ValueError:
                raise UsageError(f"--bounds {key.strip()}: {rng!r} is not LO:HI") from None
            if not all(math.isfinite(b) for b in bound):
                raise UsageError(f"--bounds {key.strip()}: {rng!r}: the bounds must be finite")
            out[key.strip()] = bound
    return out


def _free(keys, bounds, file_free, base):
    from ..calibration import PLAUSIBLE_RANGES, FreeParameter
    from ..calibration.targets import parameter_value

    from_file = {fp.key: fp for fp in file_free}
    if not keys:
        keys = list(from_file)
    if not keys:
        raise UsageError("no free parameters: give --free KEY[,KEY...] or [free.KEY] tables")
    unknown = sorted(set(bounds) - set(keys))
    if unknown:
        raise UsageError(f"--bounds for a key that is not free: {', '.join(unknown)}")
    out = []
    for k in keys:
        base.replace(**{k: parameter_value(base, k)})  # an unknown key: ParameterError
        if k in bounds:
            lo, hi = bounds[k]
            out.append(FreeParameter(k, lo, hi, "--bounds on the command line"))
        elif k in from_file:
            out.append(from_file[k])
        elif k in PLAUSIBLE_RANGES:
            lo, hi, src = PLAUSIBLE_RANGES[k]
            out.append(FreeParameter(k, lo, hi, src))
        else:
            v = parameter_value(base, k)
            if v <= 0:
                raise UsageError(f"--free {k}: base value {v:g} has no default range; give "
                                 f"--bounds {k}=LO:HI")
            out.append(FreeParameter(k, 0.5 * v, 2.0 * v, "default: half to twice the base"))
    return out


def cmd_calibrate(args) -> int:
    """``articss calibrate``: fit, print the residual table, write the parameter file.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``calibrate`` subcommand.

    Returns
    -------
    int
        0 (a fit that meets no target raises :class:`~articss.cli.common.AnalysisError`:
        exit 1, no file written).
    """
    # The command line first, then the output, then the files: nothing is read or fitted
    # before what can be refused at once is (a minute of fitting must not end unwritable).
    bounds = parse_bounds(args.bounds)
    keys = [k for item in args.free or [] for k in split_items(item, "--free")]
    check_out_file(args.out)
    from ..calibration import calibrate, load_targets
    from ..calibration.targets import check_targets

    targets, file_free = load_targets(args.targets)
    base = params_from_args(args)
    check_targets(targets, base)
    free = _free(keys, bounds, file_free, base)
    res = calibrate(targets, free, params=base, method="minimax" if args.minimax else "lsq",
                    starts=args.starts, seed=args.seed, n_jobs=args.jobs,
                    max_nfev=args.max_nfev, progress=progress_printer("articss calibrate"),
                    options=lateral_options_from_args(args) or None)
    met = int(res.met.sum())
    obj = res.to_dict()
    obj["out"] = str(args.out) if met else None
    obj["written"] = bool(met)
    if not met:
        emit(args, obj, res.text() + "\nno file written")
        raise AnalysisError(f"the fit meets none of the {len(targets)} targets within its "
                            f"tolerance, so no parameter file was written{_unit_hint(res)}; "
                            "the table on stdout has every residual")
    label = f"{Path(args.targets).name} ({len(targets)} targets; gyroscopic={args.gyroscopic})"
    res.write(args.out, label)
    emit(args, obj, res.text() + f"\nwrote {args.out}")
    return 0


def _unit_hint(res) -> str:
    """A speed target that reads like m/s (3.6 times it lies nearer the fitted value)."""
    from ..calibration.targets import KINDS

    for t, fitted in zip(res.targets, res.fitted_values, strict=True):
        if KINDS[t.kind][1] != "km/h" or fitted is None or not math.isfinite(fitted):
            continue
        if abs(3.6 * t.value - fitted) < abs(t.value - fitted):
            return (f" (target {t.name!r} is {t.value:g} km/h against {fitted:.1f} km/h "
                    f"fitted: targets files give speeds in km/h, and {t.value:g} m/s would be "
                    f"{3.6 * t.value:.1f} km/h)")
    return ""


def register(subparsers) -> None:
    """Add the ``calibrate`` subcommand.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("calibrate", help="fit free parameters to measured or reported "
                                                "targets and write a parameter file")
    p.add_argument("targets", metavar="TARGETS.toml", type=path_arg,
                   help="targets file (docs/calibration.md)")
    p.add_argument("--free", action="append", metavar="KEY[,KEY...]",
                   help="parameters to fit (default: the targets file's [free] tables)")
    p.add_argument("--bounds", action="append", metavar="KEY=LO:HI[,...]",
                   help="bounds of free keys (default: the targets file, the plausible "
                        "ranges of articss.calibration, else half to twice the base value)")
    p.add_argument("--out", required=True, metavar="FILE.toml", type=path_arg,
                   help="calibrated parameter file (only what differs from the base)")
    p.add_argument("--params", metavar="FILE", type=path_arg,
                   help="base parameter file or shipped set (default: baseline)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a base parameter")
    p.add_argument("--minimax", action="store_true",
                   help="minimise the largest residual instead of the sum of squares")
    p.add_argument("--starts", type=int_arg(0, 1000), default=4, metavar="N",
                   help="Latin-hypercube starts besides the base point (default 4), 0..1000")
    p.add_argument("--seed", type=int_arg(0, 2**31 - 1), default=0, metavar="N",
                   help="seed of the start design, 0..2^31-1")
    p.add_argument("--max-nfev", type=int_arg(1, 10000), default=40, dest="max_nfev",
                   metavar="N", help="evaluations per start (default 40), 1..10000")
    p.add_argument("--jobs", type=int_arg(1, 256), default=None, metavar="N",
                   help="parallel workers (default: cores), 1..256")
    add_gyroscopic_option(p)
    p.add_argument("--json", action="store_true", help="machine-readable JSON on stdout")
    p.set_defaults(func=cmd_calibrate)
