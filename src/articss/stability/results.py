"""Results of the critical-speed searches (:func:`articss.critical_speed`) and of the
long-consist tracker (:func:`articss.stability.track_long_consist`).

Frozen data objects only, apart from the searches so that analyses, studies and the CLI can
read them without the search machinery; :mod:`articss.stability` re-exports both.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..checks import KMH
from ..results import result_dict
from . import modal
from .newton import TrackingResult

__all__ = ["CriticalSpeedResult", "LongConsistResult", "ROW_KEYS"]


@dataclass(frozen=True)
class CriticalSpeedResult:
    """Outcome of a critical-speed search.

    Attributes
    ----------
    speed_kmh : float or None
        Lowest speed (km/h) at which the model becomes unstable within the searched range;
        ``None`` when it is stable throughout.
    frequency_hz, damping_ratio : float or None
        Of the critical mode at ``speed_kmh`` (damping ratio ~ 0 by construction).
    largest_element : str or None
        Label of the critical mode's largest element.
    mode : Mode or None
        The critical mode.
    vmin_kmh, vmax_kmh : float
        The searched range.
    unstable_ranges_kmh : tuple of (float, float or None)
        Every speed interval of instability found in the range; a second entry shows
        re-stabilisation above the critical speed; ``None`` as upper end means unstable up to
        ``vmax_kmh``.
    unstable_at_vmin : bool
        True if the model is already unstable at ``vmin_kmh`` (then ``speed_kmh`` is
        ``vmin_kmh`` and is only an upper bound).
    evaluations : int
        Number of eigen-solves used.
    method : str
        Method actually used: ``"dense"``, ``"sparse"``, ``"scan"`` or ``"track"`` (see
        :func:`articss.critical_speed`).
    verified : str or None
        ``"track"`` only: what was verified (``"not verified: ..."``, ``"confirmed: ..."``,
        ``"refuted: ..."``); None for the scanning methods, whose guarantee is their own.
    notes : tuple of str
        Anything the caller should know about how the answer was obtained, e.g. an explicit
        fallback from ``"track"`` to a scanning method and why.
    """

    speed_kmh: float | None
    frequency_hz: float | None
    damping_ratio: float | None
    largest_element: str | None
    mode: modal.Mode | None = field(repr=False)
    vmin_kmh: float = 0.0
    vmax_kmh: float = 0.0
    unstable_ranges_kmh: tuple = ()
    unstable_at_vmin: bool = False
    evaluations: int = 0
    method: str = ""
    verified: str | None = None
    notes: tuple = ()

    @property
    def stable(self) -> bool:
        """True when no instability was found in ``[vmin_kmh, vmax_kmh]``."""
        return self.speed_kmh is None

    @property
    def restabilises(self) -> bool:
        """True when an instability interval closes below ``vmax_kmh`` (stable again)."""
        return any(hi is not None for _, hi in self.unstable_ranges_kmh)

    @property
    def outcome(self) -> str:
        """``"stable"``, ``"unstable_at_vmin"``, ``"restabilises"`` or ``"critical"``."""
        if self.stable:
            return "stable"
        if self.unstable_at_vmin:
            return "unstable_at_vmin"
        return "restabilises" if self.restabilises else "critical"

    @property
    def speed(self) -> float | None:
        """Critical speed in m/s (None when stable throughout)."""
        return None if self.speed_kmh is None else self.speed_kmh * KMH

    @property
    def message(self) -> str:
        """Plain-language outcome."""
        if self.speed_kmh is None:
            return f"stable throughout {self.vmin_kmh:g}-{self.vmax_kmh:g} km/h"
        if self.unstable_at_vmin:
            return f"already unstable at the lowest searched speed {self.vmin_kmh:g} km/h"
        return (f"critical speed {self.speed_kmh:.1f} km/h, {self.frequency_hz:.3f} Hz, "
                f"largest element {self.largest_element}")

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``critical_speed_kmh``, ``frequency_hz``, ``damping_ratio``, ``largest_element``
            (None when stable throughout), ``unstable_ranges_kmh`` (list of ``[low, high]``,
            km/h; ``high`` None when unstable up to ``vmax_kmh``), ``unstable_at_vmin``,
            ``vmin_kmh``, ``vmax_kmh``, ``message`` and ``method``; the mode itself is left
            out.
        """
        return result_dict(self, _DICT_KEYS)

    def row(self) -> dict:
        """The keys of :meth:`to_dict` that one row of a study holds
        (:func:`articss.studies.critical_point`), in the row's order.

        Returns
        -------
        dict
            :data:`ROW_KEYS` of :meth:`to_dict` (no search range, no verification: a study
            records those per table).
        """
        return result_dict(self.to_dict(), ROW_KEYS)


#: Keys of :meth:`CriticalSpeedResult.to_dict`, in order, with their sources.
_DICT_KEYS = (("critical_speed_kmh", "speed_kmh"), "frequency_hz", "damping_ratio",
              "largest_element", "unstable_ranges_kmh", "unstable_at_vmin",
              ("stable_throughout", "stable"), "restabilises", "outcome",
              ("critical_speed_is_upper_bound", "unstable_at_vmin"), "vmin_kmh", "vmax_kmh",
              "message", "method", "verified", "notes")

#: The keys of :meth:`CriticalSpeedResult.row`, a study row (a subset of :meth:`to_dict`).
ROW_KEYS = ("critical_speed_kmh", "frequency_hz", "damping_ratio", "largest_element",
            "stable_throughout", "unstable_at_vmin", "restabilises", "unstable_ranges_kmh",
            "outcome", "message", "method", "notes")


@dataclass(frozen=True)
class LongConsistResult:
    """Outcome of :func:`articss.stability.track_long_consist`: the lowest of the tracked
    candidate crossings.

    Attributes
    ----------
    best : TrackingResult or None
        The converged, destabilising candidate with the lowest speed (verified if asked);
        ``None`` when no candidate converged to one.
    candidates : tuple of (str, TrackingResult)
        ``("bulk", ...)`` tracked from the long-train limit, ``("short", ...)`` from the
        critical point of the short consist (absent when that one is stable throughout).
    short_speed_kmh : float or None
        Critical speed (km/h) of the short consist (dense search).
    limit_speed_kmh : float
        The long-train limit (km/h).
    """

    best: TrackingResult | None
    candidates: tuple
    short_speed_kmh: float | None
    limit_speed_kmh: float

    @property
    def speed_kmh(self) -> float | None:
        """Speed (km/h) of :attr:`best`, None when there is none."""
        return None if self.best is None else self.best.speed_kmh
