"""Input checks shared by the models and analyses: one wording for one kind of bad input."""

from __future__ import annotations

import math

__all__ = ["positive_scalar", "check_speed"]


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
