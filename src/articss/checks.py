"""Input checks shared by the models and analyses: one wording for one kind of bad input."""

from __future__ import annotations

import contextlib
import contextvars
import inspect
import math
import os

import numpy as np

__all__ = ["positive_scalar", "check_speed", "check_frequencies", "check_frequency_grid",
           "check_dense_fits", "KMH", "MAX_SPEED", "MAX_SPEED_KMH", "SpeedUnitWarning",
           "warn_if_kmh", "intended_speeds", "warn_if_ms_as_kmh", "user_stacklevel"]

#: m/s per km/h (speeds are m/s inside articss; km/h only at the user-facing edges).
KMH = 1.0 / 3.6

#: Fastest forward speed (m/s) taken without comment where m/s are expected: 612 km/h, above
#: the rail speed record (574.8 km/h, 159.7 m/s) and the top of articss's default critical-speed
#: search (600 km/h). A larger value is most likely km/h (300 km/h passed as 300 m/s).
MAX_SPEED = 170.0

#: Highest speed (km/h) a critical-speed search or the command line accepts: far above any
#: railway speed, and a bound on the search's cost (which grows with the range: a search to
#: 1e6 km/h ran 219 s).
MAX_SPEED_KMH = 2000.0


class SpeedUnitWarning(UserWarning):
    """A speed given in m/s is faster than any train (probably km/h), or one given in km/h
    looks like m/s."""


# True while articss evaluates models at speeds it chose (from km/h arguments such as
# critical_speed's vmin_kmh/vmax_kmh, or its own samples): beyond the record on purpose.
_FROM_KMH: contextvars.ContextVar[bool] = contextvars.ContextVar("articss_from_kmh",
                                                                 default=False)
# The user's call that was last warned about (code, frame, instruction): one warning per call,
# however many exports that call passes through.
_LAST_WARNED: list = [None]
_PACKAGE = os.path.dirname(os.path.abspath(__file__))
_SKIPPED: list = []  # articss's directory, and python-control's (its calls run articss hooks)


def _skipped() -> tuple:
    if not _SKIPPED:
        import importlib.util

        spec = importlib.util.find_spec("control")
        dirs = [_PACKAGE]
        if spec is not None and spec.origin:
            dirs.append(os.path.dirname(os.path.abspath(spec.origin)))
        _SKIPPED.extend(d + os.sep for d in dirs)
    return tuple(_SKIPPED)


@contextlib.contextmanager
def intended_speeds():
    """Context (and decorator) for speeds articss chose itself: from km/h arguments, or its
    own sample speeds.

    Inside it :func:`warn_if_kmh` is silent: a ``critical_speed(vmax_kmh=800)`` search of an
    actively damped train evaluates its model at 222 m/s on purpose, and a loop samples its
    measurement matrices at 200 m/s to find their speed dependence.

    Yields
    ------
    None
    """
    token = _FROM_KMH.set(True)
    try:
        yield
    finally:
        _FROM_KMH.reset(token)


def _user_frame(frame):
    """Stack level (from ``frame``) of the first frame outside articss and python-control,
    that frame, and the articss function the user called (the last one on the way out)."""
    level, entry = 1, None
    skipped = _skipped()
    while frame is not None and frame.f_code.co_filename.startswith(skipped):
        if frame.f_code.co_filename.startswith(skipped[0]):
            entry = frame.f_code.co_name
        frame, level = frame.f_back, level + 1
    return level, frame, entry


def user_stacklevel() -> int:
    """``stacklevel`` that points a warning of the calling function at the user's line.

    The first frame outside the articss and python-control packages (python-control calls
    articss's hooks, e.g. ``control.bode_plot`` of a Padé export), however deep inside articss
    the warning is raised (``warnings.warn(..., stacklevel=user_stacklevel())``).

    Returns
    -------
    int
    """
    return _user_frame(inspect.currentframe().f_back)[0]


def _warn_once(message: str, what: str) -> None:
    """Warn at the user's line, once per user call (the exports a call passes through all
    check the speed; the first check names it)."""
    import warnings

    level, frame, entry = _user_frame(inspect.currentframe())  # warn is called from here
    key = None if frame is None else (frame.f_code, id(frame), frame.f_lasti)
    if key is not None and key == _LAST_WARNED[0]:
        return
    _LAST_WARNED[0] = key
    where = what if entry is None or what.startswith(entry + "(") else f"{entry}() ({what})"
    warnings.warn(f"{where}: {message}", SpeedUnitWarning, stacklevel=level)


def warn_if_kmh(speed, what: str = "speed") -> None:
    """Warn (:class:`SpeedUnitWarning`) when an m/s speed exceeds :data:`MAX_SPEED`.

    The one km/h-slip check: :func:`check_speed`, which every export and analysis taking a
    speed in m/s passes (``state_space``, ``descriptor``, ``frequency_response``,
    ``matrices``, the vertical exports, the ride functions, ``modes``, ``speed_locus``),
    calls it. A warning, not an error: analyses beyond the record (``vmax_kmh=800`` searches
    of an actively damped train) are legitimate, and are quiet inside
    :func:`intended_speeds`; filter the category to silence it elsewhere. One warning per
    call of the user's (an export calling others warns once), at the user's line.

    Parameters
    ----------
    speed : float or array_like
        Speed(s), m/s.
    what : str
        The argument, named in the warning (e.g. ``"modes(speed)"``).
    """
    if _FROM_KMH.get():
        return
    arr = np.asarray(speed, dtype=float)
    if arr.size == 0:
        return
    top = float(np.nanmax(arr)) if np.any(np.isfinite(arr)) else float("nan")
    if top > MAX_SPEED:
        _warn_once(f"{top:.4g} m/s = {top / KMH:.0f} km/h is faster than any train (limit "
                   f"{MAX_SPEED:g} m/s): km/h given where m/s are expected? Divide by 3.6 "
                   "(articss.checks.KMH)", what)


def warn_if_ms_as_kmh(speeds_kmh, what: str) -> None:
    """Warn (:class:`SpeedUnitWarning`) when a km/h argument looks like an m/s value.

    The rule: a value that is not a whole number of km/h but is a whole number of km/h
    divided by 3.6 (``100 / 3.6 = 27.78``, ``600 / 3.6 = 166.67``, to 1e-9) was converted to
    m/s before being passed where km/h are expected. Typed values (``27.8``, ``160``) never
    warn.

    Parameters
    ----------
    speeds_kmh : float or sequence of float
        The km/h arguments (e.g. ``(vmin_kmh, vmax_kmh)``).
    what : str
        The arguments, named in the warning (e.g. ``"critical_speed(vmin_kmh, vmax_kmh)"``).
    """
    vals = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    slipped = []
    for x in vals:
        if not np.isfinite(x) or x <= 0:
            continue
        whole = round(x * 3.6)
        if abs(x - round(x)) > 1e-6 and whole > 0 and abs(x * 3.6 - whole) <= 1e-9 * whole:
            slipped.append((x, whole))
    if slipped:
        txt = ", ".join(f"{x:.6g} km/h (= {w} / 3.6)" for x, w in slipped)
        _warn_once(f"{txt} looks like a speed converted to m/s; these arguments take km/h "
                   f"(pass {', '.join(str(w) for _, w in slipped)})", what)


def positive_scalar(x, name: str) -> float:
    """``x`` as a finite float > 0, or a ValueError naming ``name``.

    Parameters
    ----------
    x : object
        The value to check.
    name : str
        How the message names it (with its unit), e.g. ``"speed (m/s)"``.

    Returns
    -------
    float
    """
    if isinstance(x, bool):
        raise ValueError(f"{name} must be a real scalar, got {x!r}")
    try:
        val = float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real scalar, got {x!r}") from None
    if not math.isfinite(val) or val <= 0:
        raise ValueError(f"{name} must be finite and > 0, got {x!r}")
    return val


def check_speed(speed, what: str = "speed") -> float:
    """Forward speed as a finite float > 0 (m/s), or a ValueError that says so.

    The one entry every export and analysis taking a speed in m/s passes: above
    :data:`MAX_SPEED` it warns (:func:`warn_if_kmh`) that km/h were probably given.

    Parameters
    ----------
    speed : object
    what : str
        The argument, named in the km/h warning (e.g. ``"state_space(speed)"``).

    Returns
    -------
    float
        m/s.
    """
    v = positive_scalar(speed, "speed (m/s)")
    warn_if_kmh(v, what)
    return v


def check_frequencies(frequencies, name: str = "frequencies_hz") -> np.ndarray:
    """Frequencies as a non-empty, finite 1-D float array >= 0, or a ValueError naming them.

    Parameters
    ----------
    frequencies : array_like
        Frequencies (Hz, or rad/s: the check is the same).
    name : str
        How the message names the argument.

    Returns
    -------
    numpy.ndarray
    """
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError(f"{name} must be finite and >= 0")
    return f


def check_frequency_grid(frequencies, name: str = "frequencies_hz", min_size: int = 2
                         ) -> np.ndarray:
    """A frequency grid for integration: finite, >= 0, strictly increasing, ``min_size`` long.

    Parameters
    ----------
    frequencies : array_like
        Frequencies (Hz).
    name : str
        How the message names the argument.
    min_size : int
        Fewest points accepted.

    Returns
    -------
    numpy.ndarray
    """
    f = np.asarray(frequencies, dtype=float)
    if f.ndim == 0:
        f = f.reshape(1)
    if f.ndim != 1 or f.size < min_size:
        raise ValueError(f"{name} must be a 1-D array of at least {min_size} frequencies (Hz)")
    if not np.all(np.isfinite(f)):
        raise ValueError(f"{name} contains NaN or inf")
    if f[0] < 0:
        raise ValueError(f"{name} must be >= 0 (one-sided PSD), got {f[0]}")
    if np.any(np.diff(f) <= 0):
        raise ValueError(f"{name} must be strictly increasing")
    return f


def check_dense_fits(n_rows: int, n_cols: int, what: str, count: int = 1,
                     dtype_bytes: int = 8) -> None:
    """Refuse, with a one-line message naming the size, a dense array that cannot fit in memory.

    Parameters
    ----------
    n_rows, n_cols : int
        Shape of one array.
    what : str
        What the array is, for the message (e.g. ``"first-order state matrices"``).
    count : int
        How many such arrays the operation holds at once.
    dtype_bytes : int
        Bytes per entry (8 for float, 16 for complex).

    Raises
    ------
    MemoryError
        If ``count * n_rows * n_cols * dtype_bytes`` exceeds half of the machine's physical
        memory.
    """
    import os

    need = float(count) * n_rows * n_cols * dtype_bytes
    try:
        total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return
    if need > 0.5 * total:
        raise MemoryError(
            f"{what}: {count} dense {n_rows} x {n_cols} array(s) need {need / 2**30:.1f} GiB, "
            f"more than half of this machine's {total / 2**30:.0f} GiB; use the sparse paths "
            "(critical_speed method='track' or 'sparse', frequency_response method='sparse')")
