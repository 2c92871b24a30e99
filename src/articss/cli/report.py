"""The ``articss report`` command: writes the HTML validation report of :mod:`articss.report`.

Exit status (see :mod:`articss.report`): 0 when every lateral item succeeded, 1 when any
lateral item failed, and with ``--strict`` 1 when any item at all failed.
"""

from __future__ import annotations

import sys

from .common import int_arg, jobs_arg, path_arg

__all__ = ["register", "cmd_report"]


def _stderr_progress(message: str, fraction: float) -> None:
    sys.stderr.write(f"articss report {fraction * 100:5.1f}% {message}\n")
    sys.stderr.flush()


def cmd_report(args) -> int:
    """``articss report``: write the HTML report (exit 1 on lateral failures).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``report`` subcommand.

    Returns
    -------
    int
        Exit status, :meth:`articss.report.ReportResult.exit_code`.
    """
    import matplotlib

    from ..parameters import load_parameters
    from ..report import write_report
    from .common import check_scale

    matplotlib.use("Agg")  # files only: never open windows from the command line
    params = load_parameters(args.params)
    check_scale(params)
    res = write_report(args.out, params=params, n_cars=args.cars, quick=args.quick,
                       n_jobs=args.jobs, progress=_stderr_progress)
    for e in res.errors:
        sys.stderr.write(f"articss report: {e.section} item {e.item} failed: {e.message}\n")
    h = res.headline
    vc = h.get("critical_speed_kmh")
    sys.stdout.write(f"wrote {res.index} ({len(res.figures)} figures, {len(res.tables)} tables,"
                     f" {len(res.errors)} failed items) in {res.elapsed_s:.0f} s\n")
    if vc is not None:
        sys.stdout.write(f"critical speed {vc:.1f} km/h, {h['critical_frequency_hz']:.3f} Hz, "
                         f"largest element {h['critical_largest_element']}\n")
    return res.exit_code(strict=args.strict)


def register(subparsers) -> None:
    """Add the ``report`` subcommand.

    Parameters
    ----------
    subparsers : object
        What ``argparse.ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser("report", help="write the HTML validation report (all figures "
                                             "and tables of the report)")
    p.add_argument("--out", default="articss-report", metavar="DIR", type=path_arg,
                   help="output directory, created if missing; files of the same names in it "
                        "are overwritten (default: articss-report)")
    p.add_argument("--params", metavar="FILE", type=path_arg,
                   help="TOML parameter file holding what differs from the baseline, or a "
                        "shipped set: baseline (default, report Table 2-2), report-calibrated")
    p.add_argument("--cars", type=int_arg(1, 200), default=10, metavar="N",
                   help="number of articulated cars, 1..200")
    p.add_argument("--quick", action="store_true", help="coarse grids (well under a minute)")
    p.add_argument("--jobs", type=jobs_arg, default=None, metavar="N",
                   help="parallel workers for the studies, 1..256 (default: one per core)")
    p.add_argument("--strict", action="store_true",
                   help="exit 1 if any item fails (default: only lateral failures)")
    p.set_defaults(func=cmd_report)
