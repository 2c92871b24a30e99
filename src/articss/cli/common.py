"""Helpers shared by the command modules of :mod:`articss.cli`.

The one-line error policy (:class:`UsageError`, :class:`Parser`), the progress printer, the
``--set KEY=VALUE`` overrides, the parameter set and consist named by the common options,
the speed argument type and the text-or-JSON output emitter.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

__all__ = ["UsageError", "Parser", "HelpFormatter", "progress_printer", "parse_sets",
           "check_scale", "params_from_args", "point_from_args", "consist_from_args",
           "mixed_blocks", "speed_arg", "int_arg", "float_arg", "jobs_arg", "add_speed_range",
           "check_speed_range",
           "add_common_options", "add_gyroscopic_option", "lateral_options_from_args", "emit",
           "MAX_CARS", "DENSE_MAX_CARS"]

#: Largest ``--cars`` accepted by ``stability``, ``sweep`` and ``dropouts`` (the tracker
#: handles 1000 cars in ~5 s; at 2000 its dense steps take a minute, ~10 GB, and overflow).
MAX_CARS = 1000

#: Largest ``--cars`` of the commands that solve dense eigen- or frequency-response problems
#: of the whole consist (``modes``, ``ride``): ~6 s at 100 cars, growing as the cube.
DENSE_MAX_CARS = 200

#: Track classes of ``articss ride --track`` and ``articss comfort --track``.
TRACKS = ("seed4", "seed5", "seed6", "fra1", "fra2", "fra3", "fra4", "fra5", "fra6",
          "erri-low", "erri-high", "chinese")

#: Highest ``--band`` upper limit, Hz: beyond it the rigid-body models and the track spectra
#: (wavelengths down to ~0.2 m at 300 km/h) say nothing meaningful.
BAND_MAX_HZ = 500.0


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class HelpFormatter(argparse.HelpFormatter):
    """Help text with every option's default appended (unless the help already states it)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if ("%(default)" not in text and "default" not in text
                and action.default not in (None, False, argparse.SUPPRESS)
                and action.option_strings):
            text += " (default: %(default)s)"
        return text


class Parser(argparse.ArgumentParser):
    """Argument parser whose errors raise :class:`UsageError` (one clear line, no usage dump).

    Values that start with a minus sign and look numeric (``-5,10``, ``-1e3``) are read as
    values, not options, so that a range check can name what is wrong with them.
    """

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)
        import re

        self._negative_number_matcher = re.compile(r"^-(\d|\.\d)[\d.,eE+-]*$|^-inf$|^-nan$")

    def error(self, message):
        """Raise :class:`UsageError` instead of printing the usage and exiting.

        Parameters
        ----------
        message : str
            argparse's description of the bad input (e.g. ``"unrecognized arguments: -x"``).

        Raises
        ------
        UsageError
            Always, with ``message``.
        """
        raise UsageError(message)


def progress_printer(label: str):
    """Progress printer on stderr when it is a terminal; silent otherwise.

    Parameters
    ----------
    label : str
        Text shown before the bar.

    Returns
    -------
    callable or None
        ``show(fraction)``, or None when stderr is not a terminal.
    """
    if not sys.stderr.isatty():
        return None

    def show(frac: float) -> None:
        n = int(frac * 30)
        sys.stderr.write(f"\r{label} [{'#' * n}{'.' * (30 - n)}] {frac * 100:5.1f}%")
        if frac >= 1:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def parse_sets(items) -> dict:
    """The ``--set KEY=VALUE`` overrides as a dictionary.

    Parameters
    ----------
    items : sequence of str or None
        The ``--set`` arguments.

    Returns
    -------
    dict
        ``{key: float(value)}``.

    Raises
    ------
    UsageError
        An item without ``=`` or a key, or a value that is not a number.
    """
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


def check_scale(params) -> None:
    """Refuse a parameter set with a value far outside the baseline's physical scale.

    The rule is :func:`articss.parameters.scale_problems` (stiffness, damping, creep
    coefficients, masses and inertias within a factor 1e6 of the baseline).

    Parameters
    ----------
    params : articss.Parameters

    Raises
    ------
    UsageError
        Naming the first out-of-scale parameter (and how many more there are).
    """
    from ..parameters import scale_problems

    problems = scale_problems(params)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise UsageError(problems[0] + more)


def params_from_args(args):
    """The parameter set named by ``--params`` and ``--set``, checked for scale.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``params`` and ``set``.

    Returns
    -------
    articss.Parameters

    Raises
    ------
    UsageError
        A value outside the physical scale of the baseline (:func:`check_scale`).
    """
    from ..parameters import load_parameters

    params = load_parameters(args.params, overrides=parse_sets(args.set))
    check_scale(params)
    return params


def point_from_args(args, params=None):
    """The parameter point named by the common options (the one factory's input).

    ``--params`` and ``--set`` (per-element keys included), ``--cars``, ``--model`` and
    ``--mixed``, and ``--gyroscopic`` where the command has it.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_common_options` (with ``cars=True``).
    params : articss.Parameters, optional
        Parameter set (default :func:`params_from_args`).

    Returns
    -------
    articss.models.factory.ModelPoint
        ``.model()`` the lateral model, ``.model("vertical")`` the vertical one,
        ``.consist()`` the consist.
    """
    from ..models.factory import ModelPoint

    params = params if params is not None else params_from_args(args)
    return ModelPoint(params, n_cars=args.cars, consist_model=args.model,
                      blocks=mixed_blocks(args), options=lateral_options_from_args(args))


def consist_from_args(args, params=None):
    """The consist named by ``--cars``, ``--model`` and ``--mixed``.

    Parameters
    ----------
    args, params
        As :func:`point_from_args`.

    Returns
    -------
    articss.Consist
        :meth:`ModelPoint.consist <articss.models.factory.ModelPoint.consist>` of
        :func:`point_from_args`.
    """
    return point_from_args(args, params).consist()


def mixed_blocks(args):
    """The blocks of ``--mixed``, as :func:`articss.mixed` takes them, or None.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``mixed`` may be absent).

    Returns
    -------
    list or None

    Raises
    ------
    UsageError
        An empty list, a token that is neither ``conventional``/``C`` nor a number of cars
        in ``1..MAX_CARS``.
    """
    text = getattr(args, "mixed", None)
    if text is None:
        return None
    limit = getattr(args, "max_cars", MAX_CARS)
    blocks: list = []
    for tok in text.split(","):
        tok = tok.strip()
        if tok.isdigit():
            n = int(tok)
            if not 1 <= n <= limit:
                raise UsageError(f"--mixed: an articulated block has 1..{limit} cars, "
                                 f"got {tok}")
            blocks.append(n)
        elif tok.lower() in ("conventional", "c"):
            blocks.append("conventional")
        else:
            raise UsageError(
                f"--mixed: {tok!r} is not a block; give a comma-separated list of "
                "'conventional' (or 'C') and numbers of articulated cars, e.g. "
                f"conventional,8,conventional (got {text!r})")
    if sum(b for b in blocks if isinstance(b, int)) > limit:
        raise UsageError(f"--mixed: at most {limit} articulated cars in all")
    return blocks


def speed_arg(value: str) -> float:
    """Argument type of a speed in km/h: a finite number in (0, 2000].

    Parameters
    ----------
    value : str
        Command-line text.

    Returns
    -------
    float
        Speed, km/h.

    Raises
    ------
    argparse.ArgumentTypeError
        Not a number, not finite, not positive or above 2000 km/h.
    """
    try:
        v = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{value!r} is not a number") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"speed must be > 0 km/h, got {value}")
    if v > 2000:
        raise argparse.ArgumentTypeError(f"speed must be <= 2000 km/h, got {value}")
    return v


def _number(value: str, integer: bool):
    try:
        v = int(value) if integer else float(value)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise argparse.ArgumentTypeError(f"{value!r} is not {kind}") from None
    if not integer and not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{value!r} is not finite")
    return v


def _domain(lo, hi, lo_open, unit):
    u = f" {unit}" if unit else ""
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}]{u}"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {lo:g}{u}"
    if hi is not None:
        return f"<= {hi:g}{u}"
    return "finite"


def int_arg(lo: int | None = None, hi: int | None = None, unit: str = ""):
    """Argument type of an integer in ``[lo, hi]`` (either bound optional).

    Parameters
    ----------
    lo, hi : int, optional
        Bounds (inclusive).
    unit : str
        Unit named in the message.

    Returns
    -------
    callable
        ``type=`` of ``add_argument``; raises ``argparse.ArgumentTypeError`` naming the
        domain.
    """
    def parse(value: str) -> int:
        v = _number(value, True)
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(
                f"must be an integer {_domain(lo, hi, False, unit)}, got {value}")
        return v

    parse.__name__ = "integer"
    return parse


def float_arg(lo: float | None = None, hi: float | None = None, lo_open: bool = False,
              unit: str = ""):
    """Argument type of a finite number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``).

    Parameters
    ----------
    lo, hi : float, optional
        Bounds.
    lo_open : bool
        Exclude ``lo`` itself.
    unit : str
        Unit named in the message.

    Returns
    -------
    callable
        ``type=`` of ``add_argument``.
    """
    def parse(value: str) -> float:
        v = _number(value, False)
        if ((lo is not None and (v < lo or (lo_open and v == lo)))
                or (hi is not None and v > hi)):
            raise argparse.ArgumentTypeError(
                f"must be {_domain(lo, hi, lo_open, unit)}, got {value}")
        return v

    parse.__name__ = "number"
    return parse


_jobs = int_arg(1, 256)


def jobs_arg(value: str) -> int:
    """Argument type of ``--jobs``: parallel workers, an integer in ``1..256``.

    joblib's ``-1`` ("all cores") is not offered: the default (one per core) is that.

    Parameters
    ----------
    value : str
        Command-line text.

    Returns
    -------
    int
    """
    return _jobs(value)


def add_speed_range(p) -> None:
    """Add ``--vmin`` and ``--vmax`` (km/h) to a subcommand.

    Parameters
    ----------
    p : argparse.ArgumentParser
        Subcommand parser.
    """
    p.add_argument("--vmin", type=speed_arg, default=20.0, metavar="KMH",
                   help="lowest searched speed, km/h, > 0 and < --vmax")
    p.add_argument("--vmax", type=speed_arg, default=600.0, metavar="KMH",
                   help="highest searched speed, km/h, > --vmin and <= 2000")


def check_speed_range(args) -> None:
    """``--vmin`` < ``--vmax`` <= 2000 km/h, or a :class:`UsageError`.

    Parameters
    ----------
    args : argparse.Namespace
        With ``vmin`` and ``vmax`` (km/h).
    """
    if args.vmin >= args.vmax:
        raise UsageError(f"--vmin ({args.vmin:g} km/h) must be below --vmax "
                         f"({args.vmax:g} km/h)")
    if args.vmax > 2000:
        raise UsageError(f"--vmax must be <= 2000 km/h, got {args.vmax:g}")


def add_common_options(p, cars=True, max_cars: int = MAX_CARS) -> None:
    """Add ``--params``, ``--set``, the consist options and ``--json`` to a subcommand.

    Parameters
    ----------
    p : argparse.ArgumentParser
        Subcommand parser.
    cars : bool
        Also add ``--cars``, ``--model`` and ``--mixed``.
    max_cars : int
        Largest ``--cars`` (and articulated cars of ``--mixed``) of the command.
    """
    p.add_argument("--params", metavar="FILE",
                   help="TOML parameter file holding what differs from the baseline, or a "
                        "shipped set: baseline (default, report Table 2-2), report-calibrated")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a parameter in SI units, e.g. conicity=0.035 or "
                        "truck.last.w_app=9e4 (N); repeatable; stiffness, damping, creep, "
                        "mass and inertia values must lie within 1e6 times their baseline")
    if cars:
        p.add_argument("--cars", type=int_arg(1, max_cars), default=10, metavar="N",
                       help=f"number of articulated cars, 1..{max_cars}")
        p.set_defaults(max_cars=max_cars)
        p.add_argument("--model", default="II", choices=["II", "I"],
                       help="consist model: II (conventional end trucks) or I")
        p.add_argument("--mixed", metavar="BLOCKS",
                       help="mixed consist, e.g. conventional,8,conventional (overrides "
                            "--cars and --model)")
    p.add_argument("--json", action="store_true", help="machine-readable JSON on stdout")


def add_gyroscopic_option(p) -> None:
    """Add ``--gyroscopic {complete,report,none}`` (the lateral model's wheelset spin terms).

    Parameters
    ----------
    p : argparse.ArgumentParser
        Subcommand parser of a command that builds a lateral model.
    """
    from ..models.lateral import GYROSCOPIC

    p.add_argument("--gyroscopic", choices=GYROSCOPIC, default=GYROSCOPIC[0],
                   help="wheelset gyroscopic terms of the lateral model: complete "
                        "(skew-symmetric pair and roll inertia, energy-consistent), report "
                        "(eq. 2-7's yaw-row term only) or none (docs/modelling.md)")


def lateral_options_from_args(args) -> dict:
    """The :class:`articss.LateralOptions` fields named on the command line.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``gyroscopic`` may be absent: the library default then holds).

    Returns
    -------
    dict
        Keyword arguments of :func:`articss.lateral_model`.
    """
    g = getattr(args, "gyroscopic", None)
    return {} if g is None else {"gyroscopic": g}


def emit(args, obj, text: str) -> None:
    """Write a result on stdout: ``obj`` as JSON with ``--json``, else ``text``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``json``.
    obj : object
        JSON-ready result (:func:`articss.results.strict_json` writes non-finite numbers as
        null, with a warning naming them).
    text : str
        Human-readable result.
    """
    if args.json:
        from ..results import strict_json

        clean, bad = strict_json(obj)
        if bad:
            sys.stderr.write("articss: warning: non-finite results written as null in the JSON"
                             f" ({', '.join(bad[:5])}); the analysis broke down numerically\n")
        json.dump(clean, sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(text.rstrip() + "\n")


def band_arg(text: str) -> tuple[float, float]:
    """The ``--band FMIN,FMAX`` argument of ``ride`` and ``comfort`` (one set of checks).

    Parameters
    ----------
    text : str
        Command-line text, e.g. ``"0,50"``.

    Returns
    -------
    (float, float)
        Hz.

    Raises
    ------
    UsageError
        Not two numbers, or not ``0 <= FMIN < FMAX <= BAND_MAX_HZ``.
    """
    import math

    try:
        lo, hi = (float(x) for x in text.split(","))
    except ValueError:
        raise UsageError(f"--band expects FMIN,FMAX in Hz (two numbers), got {text!r}") \
            from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0 or hi <= lo or \
            hi > BAND_MAX_HZ:
        raise UsageError(f"--band: need 0 <= FMIN < FMAX <= {BAND_MAX_HZ:g} Hz, got {text!r}")
    return lo, hi
