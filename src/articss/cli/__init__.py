"""Command line: ``articss stability | modes | sweep | dropouts | ride | comfort | curve
| contact | hunting | simulate | bifurcation | calibrate | report``.

Machine-readable output (``--json``) is a contract: keys are kept across versions, new keys
may be added. Speeds on the command line are km/h. Bad input exits with status 2 and one line
on stderr naming the offending key or value; an analysis that fails exits with status 1 and
one line saying what failed; a traceback is never shown (``ARTICSS_DEBUG=1`` shows it).
Numerical warnings of NumPy/SciPy during a command are collected and explained on stderr
(one line each), never passed through raw.

The subcommands come from the command modules listed in :data:`COMMAND_MODULES`, in that
order; each exposes ``register(subparsers)``. Shared helpers are in
:mod:`articss.cli.common`.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from . import calibrate, comfort, contact, curve, lateral, nonlinear, report, vertical
from .common import AnalysisError, Parser, UsageError, check_output_formats, close_progress
from .lateral import cmd_modes, cmd_stability, cmd_sweep

__all__ = ["main", "build_parser", "UsageError", "AnalysisError", "COMMAND_MODULES",
           "cmd_stability", "cmd_modes", "cmd_sweep"]

#: The command modules, in the order of their subcommands in ``articss --help``.
COMMAND_MODULES = (lateral, vertical, comfort, curve, contact, nonlinear, calibrate, report)


def build_parser() -> argparse.ArgumentParser:
    """The ``articss`` argument parser.

    Returns
    -------
    argparse.ArgumentParser
        With one subcommand per command of :data:`COMMAND_MODULES`; errors raise
        :class:`UsageError`.
    """
    from .. import __version__

    parser = Parser(prog="articss", description="Dynamics of articulated trainsets (linear models; "
                    "nonlinear runs with simulate). "
                    "Speeds are km/h, parameters SI units. Exit status: 0 success, 1 an "
                    "analysis that failed (explained on stderr), 2 bad input.")
    parser.add_argument("--version", action="version", version=f"articss {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=Parser)
    for module in COMMAND_MODULES:
        module.register(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``articss`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 1 when an analysis failed (explained on one line), 2 on
        bad input (one line naming it).
    """
    parser = build_parser()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                args = parser.parse_args(argv)
                if not getattr(args, "command", None):
                    parser.print_help()
                    return 2
                check_output_formats(args)
                status = args.func(args)
            finally:
                close_progress()
                _explain_warnings(caught)
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0) if isinstance(exc.code, int) else 0
    except UsageError as exc:
        return _fail(2, f"error: {exc}")
    except AnalysisError as exc:
        return _fail(1, f"analysis failed: {exc}")
    except MemoryError:
        return _fail(2, "error: not enough memory for this analysis (the consist is too large "
                        "for a dense method on this machine); use fewer --cars")
    except BrokenPipeError:  # output piped into e.g. head: not an error of articss
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the final flush
        except OSError:  # pragma: no cover
            pass
        return 0
    except OSError as exc:
        where = f" {exc.filename}" if exc.filename else ""
        return _fail(2, f"error: cannot write or read{where}: {exc.strerror or exc}")
    except KeyboardInterrupt:  # pragma: no cover
        sys.stderr.write("articss: interrupted\n")
        return 130
    except ValueError as exc:
        if _refused(exc):  # an analysis that cannot be done (no steady state): exit 1
            return _fail(1, f"analysis refused: {exc}")
        # NumPy's LinAlgError is a ValueError: the matrices broke down, not the input. The
        # rest (ParameterError, ConsistError included) are the inputs' own checks (a key, a
        # speed or frequency out of range). Imported here: ``--help`` loads no NumPy.
        from numpy.linalg import LinAlgError

        if isinstance(exc, LinAlgError):
            return _fail(1, f"analysis failed: linear algebra broke down ({exc}); the "
                            "matrices are singular or ill-conditioned for these parameter "
                            "values")
        return _fail(2, f"error: {_rewrite_hint(str(exc))}")
    except Exception as exc:  # noqa: BLE001 - every failure is one explained line
        return _fail(1, f"analysis failed ({type(exc).__name__}): {_rewrite_hint(str(exc))}; "
                        "this is a defect or a numerical breakdown of the model for these "
                        "inputs (ARTICSS_DEBUG=1 shows the traceback)")
    # A command may return a non-zero status (e.g. a report with failed sections).
    return int(status or 0)


def _refused(exc: BaseException) -> bool:
    """A forced response refused above the critical speed
    (:class:`articss.stability.UnstablePlantError`; looked up only if its module was loaded,
    so that the CLI's start-up imports nothing more)."""
    mod = sys.modules.get("articss.stability.margin")
    return mod is not None and isinstance(exc, mod.UnstablePlantError)


def _fail(code: int, line: str) -> int:
    if os.environ.get("ARTICSS_DEBUG"):
        import traceback

        traceback.print_exc()
    sys.stderr.write(f"articss: {' '.join(line.split())}\n")
    return code


#: API hints in library messages, and what names the same thing on the command line.
_HINTS = (
    ("; use method='direct'", " (the modal frequency-response solver cannot represent these "
     "parameters; check the values given with --set)"),
    ("; critical_speed(method='sparse') scales them", "; `articss stability` computes the "
     "critical speed of such a consist reliably (it scales them)"),
)


def _rewrite_hint(message: str) -> str:
    """Messages of the library name API options; on the command line name what exists."""
    for old, new in _HINTS:
        message = message.replace(old, new)
    return message


def _numerical(w) -> bool:
    text = str(w.message)
    if w.category.__name__ in ("LinAlgWarning", "ComplexWarning", "IntegrationWarning"):
        return True
    return issubclass(w.category, RuntimeWarning) and (
        "encountered in" in text or "ill-conditioned" in text.lower()
        and "skin effect" not in text)


def _explain_warnings(caught) -> None:
    """One explained line per distinct warning: NumPy/SciPy numerical warnings say what they
    mean for the result; articss's own warnings are shown with command-line hints."""
    seen = set()
    for w in caught:
        if issubclass(w.category, (DeprecationWarning, PendingDeprecationWarning)):
            continue
        text = str(w.message).splitlines()[0] if str(w.message) else w.category.__name__
        key = (w.category, text)
        if key in seen:
            continue
        seen.add(key)
        if _numerical(w):
            sys.stderr.write(f"articss: warning: numerical trouble during the analysis "
                             f"(NumPy/SciPy: {text}); the results may be inaccurate: the "
                             "matrices are badly scaled or near-singular for these inputs\n")
        else:
            sys.stderr.write(f"articss: warning: {_rewrite_hint(text)}\n")
