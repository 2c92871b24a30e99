"""Input checks shared by the models and analyses: one wording for one kind of bad input."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["positive_scalar", "check_speed", "check_frequencies", "check_frequency_grid",
           "check_dense_fits", "KMH", "MAX_SPEED", "MAX_SPEED_KMH", "SpeedUnitWarning",
           "warn_if_kmh"]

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
    """A speed given in m/s is faster than any train: probably km/h."""


def warn_if_kmh(speed, what: str) -> None:
    """Warn (:class:`SpeedUnitWarning`) when an m/s speed exceeds :data:`MAX_SPEED`.

    A warning, not an error: analyses beyond the record (``vmax_kmh=800`` searches of an
    actively damped train) are legitimate; filter the category to silence it.

    Parameters
    ----------
    speed : float or array_like
        Speed(s), m/s.
    what : str
        The argument, named in the warning (e.g. ``"modes(speed)"``).
    """
    top = float(np.max(np.asarray(speed, dtype=float)))
    if top > MAX_SPEED:
        import warnings

        warnings.warn(
            f"{what}: {top:.4g} m/s = {top / KMH:.0f} km/h is faster than any train (limit "
            f"{MAX_SPEED:g} m/s): km/h given where m/s are expected? Divide by 3.6 "
            "(articss.checks.KMH)", SpeedUnitWarning, stacklevel=3)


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


def check_speed(speed) -> float:
    """Forward speed as a finite float > 0 (m/s), or a ValueError that says so.

    Parameters
    ----------
    speed : object

    Returns
    -------
    float
        m/s.
    """
    return positive_scalar(speed, "speed (m/s)")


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
