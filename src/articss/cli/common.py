"""Helpers shared by the command modules of :mod:`articss.cli`.

The one-line error policy (:class:`UsageError`, :class:`Parser`), the progress printer
(re-exported from :mod:`articss.cli.progress`), the ``--set KEY=VALUE`` overrides, the
parameter set and consist named by the common options, the speed argument type and the
text-or-JSON output emitter.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from .progress import close_progress, progress_printer, working

__all__ = ["UsageError", "Parser", "HelpFormatter", "progress_printer", "working",
           "close_progress", "parse_sets",
           "check_scale", "params_from_args", "point_from_args", "consist_from_args",
           "mixed_blocks", "speed_arg", "int_arg", "float_arg", "jobs_arg", "add_speed_range",
           "check_speed_range", "AnalysisError", "Given", "given", "split_items", "path_arg",
           "check_out_file", "check_output_formats",
           "add_common_options", "add_gyroscopic_option", "lateral_options_from_args", "emit",
           "add_contact_options", "contact_from_args", "point_and_contact_from_args",
           "check_contact_sets",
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

#: Highest speed of any speed option, km/h (:data:`articss.checks.MAX_SPEED_KMH`, the
#: critical-speed search's own bound; kept here so that ``articss --help`` imports no numpy).
MAX_SPEED_KMH = 2000.0

#: The lateral model's gyroscopic forms, default first
#: (:data:`articss.models.lateral.GYROSCOPIC`; kept here so that ``articss --help`` imports no
#: model: a test holds the two equal).
GYROSCOPIC = ("complete", "report", "none")

#: The equivalent-conicity methods, default first (:data:`articss.contact.conicity.METHODS`;
#: kept here so that ``articss --help`` imports no contact module: a test holds the two equal).
CONICITY_METHODS = ("en15302", "harmonic", "regression")

#: The creep-force laws (:data:`articss.contact.creep.LAWS`; kept here for a light ``--help``:
#: a test holds the two equal).
CREEP_LAWS = ("linear", "she", "polach")

#: Highest ``--band`` upper limit, Hz: beyond it the rigid-body models and the track spectra
#: (wavelengths down to ~0.2 m at 300 km/h) say nothing meaningful.
BAND_MAX_HZ = 500.0


class UsageError(Exception):
    """Bad command-line input: reported on one line, exit status 2."""


class AnalysisError(Exception):
    """An analysis that ran and failed (e.g. a fit meeting no target): one line, exit 1."""


class Given(argparse.Action):
    """``store`` that also records the option as given on the command line (:func:`given`),
    so that an option another one overrides is refused instead of silently ignored."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        namespace.given_options = (frozenset(getattr(namespace, "given_options", ()))
                                   | {self.dest})


def given(args, dest: str) -> bool:
    """Whether an option stored with :class:`Given` was on the command line.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.
    dest : str
        The option's ``dest`` (``"cars"`` for ``--cars``).

    Returns
    -------
    bool
    """
    return dest in getattr(args, "given_options", ())


def split_items(text: str, option: str) -> list[str]:
    """The items of a comma-separated option, each stripped; an empty item is an error.

    Parameters
    ----------
    text : str
        Command-line text, e.g. ``"0.01,0.02"``.
    option : str
        The option, for the message (``"--values"``).

    Returns
    -------
    list of str

    Raises
    ------
    UsageError
        An empty text or an empty item (``"0.01,,0.02"``, a trailing comma): nothing is
        dropped silently.
    """
    items = [t.strip() for t in text.split(",")]
    empty = [i for i, t in enumerate(items, 1) if not t]
    if empty:
        where = "is empty" if len(items) == 1 else f"has an empty item (item {empty[0]} of " \
                                                    f"{len(items)})"
        raise UsageError(f"{option} {text!r} {where}; give a comma-separated list without "
                         "empty items")
    return items


def path_arg(value: str) -> str:
    """Argument type of a file or directory name: not empty (an empty ``--out`` would write
    into the current directory, an empty ``--params`` would read nothing).

    Parameters
    ----------
    value : str
        Command-line text.

    Returns
    -------
    str
    """
    if not value.strip():
        raise argparse.ArgumentTypeError("empty path: give a file or directory name")
    return value


def check_out_file(path, option: str = "--out") -> None:
    """Refuse an output file that cannot be written, before any work.

    Parameters
    ----------
    path : str or pathlib.Path
        The output file.
    option : str
        The option, for the message.

    Raises
    ------
    UsageError
        An empty path, an existing directory, a parent directory that does not exist or is
        a file, or a file that cannot be opened for writing (it is opened, and removed again
        when it did not exist).
    """
    import contextlib
    import os
    from pathlib import Path

    if not str(path).strip():
        raise UsageError(f"{option}: empty path: give a file name")
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise UsageError(f"{option} {path} is a directory: give a file name")
    if not parent.exists():
        raise UsageError(f"{option} {path}: directory {parent} does not exist")
    if not parent.is_dir():
        raise UsageError(f"{option} {path}: {parent} is not a directory")
    existed = p.exists()
    try:  # the one honest test (permissions, read-only file systems, /proc): open it
        with open(p, "a", encoding="utf-8"):
            pass
    except OSError as exc:
        raise UsageError(f"{option} {path}: cannot write it: {exc.strerror or exc}") from None
    finally:
        if not existed:
            with contextlib.suppress(OSError):
                os.unlink(p)


#: Output-format options of the commands: at most one per command line.
OUTPUT_FORMATS = ("json", "csv")


def check_output_formats(args) -> None:
    """Refuse two output formats at once (``--json --csv``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Raises
    ------
    UsageError
        Naming the options given together.
    """
    chosen = [f"--{f}" for f in OUTPUT_FORMATS if getattr(args, f, False)]
    if len(chosen) > 1:
        raise UsageError(f"{' and '.join(chosen)} are exclusive: give one output format")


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
    ``--mixed``, ``--gyroscopic`` and ``--contact`` where the command has them.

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
    return point_and_contact_from_args(args, params)[0]


def point_and_contact_from_args(args, params=None, contact: bool = True):
    """:func:`point_from_args` and the linearisation of ``--contact`` (None without it).

    Parameters
    ----------
    args, params
        As :func:`point_from_args`.
    contact : bool
        Apply ``--contact`` (default); False gives the point without it (a command that
        linearises the contact itself, e.g. at several amplitudes).

    Returns
    -------
    (ModelPoint, LinearisedContact or None)
    """
    from ..models.factory import ModelPoint

    params = params if params is not None else params_from_args(args)
    point = ModelPoint(params, n_cars=args.cars, consist_model=args.model,
                       blocks=mixed_blocks(args), options=lateral_options_from_args(args))
    if not contact:
        check_contact_sets(args)
        return point, None
    return contact_from_args(args, point)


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
        An empty list or item, a token that is neither ``conventional``/``C`` nor a number of
        cars in ``1..MAX_CARS``, or ``--cars``/``--model`` given with it (they would be
        ignored).
    """
    text = getattr(args, "mixed", None)
    if text is None:
        return None
    ignored = [f"--{d}" for d in ("cars", "model") if given(args, d)]
    if ignored:
        raise UsageError(f"--mixed gives the whole consist: {' and '.join(ignored)} would be "
                         "ignored (give the articulated cars inside --mixed, e.g. "
                         "conventional,8,conventional)")
    limit = getattr(args, "max_cars", MAX_CARS)
    blocks: list = []
    for tok in split_items(text, "--mixed"):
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
    if not math.isfinite(v) or not 0 < v <= MAX_SPEED_KMH:
        raise argparse.ArgumentTypeError(f"speed must be a finite number in (0, "
                                         f"{MAX_SPEED_KMH:g}] km/h, got {value}")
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
    if args.vmax > MAX_SPEED_KMH:
        raise UsageError(f"--vmax must be <= {MAX_SPEED_KMH:g} km/h, got {args.vmax:g}")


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
    p.add_argument("--params", metavar="FILE", type=path_arg,
                   help="TOML parameter file holding what differs from the baseline, or a "
                        "shipped set: baseline (default, report Table 2-2), report-calibrated")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a parameter in SI units, e.g. conicity=0.035 or "
                        "truck.last.w_app=9e4 (N); repeatable; stiffness, damping, creep, "
                        "mass and inertia values must lie within 1e6 times their baseline")
    if cars:
        p.add_argument("--cars", type=int_arg(1, max_cars), default=10, metavar="N", action=Given,
                       help=f"number of articulated cars, 1..{max_cars}")
        p.set_defaults(max_cars=max_cars)
        p.add_argument("--model", default="II", choices=["II", "I"], action=Given,
                       help="consist model: II (conventional end trucks) or I")
        p.add_argument("--mixed", metavar="BLOCKS",
                       help="mixed consist, e.g. conventional,8,conventional (instead of "
                            "--cars and --model)")
    p.add_argument("--json", action="store_true", help="machine-readable JSON on stdout")


def add_contact_options(p, amplitude: bool = True, required: bool = False) -> None:
    """Add ``--contact`` (a real wheel-rail pair) and its ``--amplitude-mm``, ``--gauge-mm``,
    ``--wheel-radius-mm`` and ``--linearisation`` to a subcommand.

    Parameters
    ----------
    p : argparse.ArgumentParser
        Subcommand parser.
    amplitude : bool
        Also add ``--amplitude-mm`` (a command over amplitudes has its own option).
    required : bool
        ``--contact`` is required (a command that means nothing without a wheel-rail pair).
    """
    p.add_argument("--contact", metavar="WHEEL/RAIL/N", required=required,
                   help="a real wheel-rail pair, e.g. S1002/60E1/40 (wheel, rail, inclination "
                        "1:N; profile files separated by commas: my.whl,60E1,40): conicity, "
                        "gamma, delta, delta0, r0, the creep coefficients (Hertz and Kalker at "
                        "each truck's static wheel load) and w_app (static axle loads) from "
                        "the contact, docs/contact.md")
    if amplitude:
        p.add_argument("--amplitude-mm", type=float_arg(0.0, 30.0, lo_open=True, unit="mm"),
                       default=None, metavar="MM",
                       help="amplitude of the lateral motion at which --contact is "
                            "linearised, mm, below flange contact (default: 3)")
    p.add_argument("--gauge-mm", type=float_arg(1400.0, 1470.0, unit="mm"), default=None,
                   metavar="MM", help="track gauge of --contact, mm (default: 1435)")
    p.add_argument("--wheel-radius-mm", type=float_arg(300.0, 600.0, unit="mm"), default=None,
                   metavar="MM", help="nominal wheel radius of --contact, mm (default: 460)")
    p.add_argument("--linearisation", choices=CONICITY_METHODS, default=None,
                   help="how --contact is linearised: en15302 (the standard's equivalent "
                        "conicity; default), harmonic (describing function) or regression")


def contact_from_args(args, point):
    """The point with ``--contact`` applied, and the linearisation (None without it).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (the contact options may be absent).
    point : articss.models.factory.ModelPoint
        The point of the common options.

    Returns
    -------
    (ModelPoint, LinearisedContact or None)

    Raises
    ------
    UsageError
        A contact option without ``--contact``, or ``--set`` of a key ``--contact`` sets.
    """
    if not hasattr(args, "linearisation"):
        # a command whose --contact is its own (curve, simulate, bifurcation) evaluates the
        # contact table itself instead of a linearisation at one amplitude
        return point, None
    spec = getattr(args, "contact", None)
    extra = [f"--{n.replace('_', '-')}" for n in ("amplitude_mm", "gauge_mm",
                                                   "wheel_radius_mm", "linearisation")
             if hasattr(args, "contact") and getattr(args, n, None) is not None]
    if spec is None:
        if extra:
            raise UsageError(f"{extra[0]} applies to --contact, which is not given")
        return point, None
    from ..contact.linearise import linearise

    check_contact_sets(args)
    lin = linearise(spec, point, amplitude_mm=getattr(args, "amplitude_mm", None) or 3.0,
                    method=getattr(args, "linearisation", None) or "en15302",
                    gauge_mm=args.gauge_mm, wheel_radius_mm=args.wheel_radius_mm)
    point = point.with_contact(lin)
    check_scale(point.params)
    return point, lin


def check_contact_sets(args) -> None:
    """Refuse ``--set`` of a key that ``--contact`` sets (when ``--contact`` is given).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Raises
    ------
    UsageError
        Naming the key.
    """
    if getattr(args, "contact", None) is None:
        return
    from ..contact.linearise import CONTACT_KEYS

    owned = set(CONTACT_KEYS) | {"w_app_end"}
    clash = [k for k in parse_sets(getattr(args, "set", None)) if k.split(".")[-1] in owned]
    if clash:
        raise UsageError(f"--set {clash[0]} conflicts with --contact, which sets "
                         f"{clash[0].split('.')[-1]} from the profiles and the masses (give "
                         "one of them)")


def add_gyroscopic_option(p) -> None:
    """Add ``--gyroscopic {complete,report,none}`` (the lateral model's wheelset spin terms).

    Parameters
    ----------
    p : argparse.ArgumentParser
        Subcommand parser of a command that builds a lateral model.
    """
    p.add_argument("--gyroscopic", choices=GYROSCOPIC, default=GYROSCOPIC[0], action=Given,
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
