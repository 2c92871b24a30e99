"""A wheel–rail pair named in one string, as the command line takes it (``--contact``).

``"S1002/60E1/40"`` is the S1002 wheel on 60E1 rails inclined at 1:40; profile files may stand
for either name (``"worn.whl,60E1,40"``: with a file path, separate the three fields by commas,
since a path holds slashes). :func:`parse_contact` checks the string and gives a frozen
:class:`ContactSpec`; :meth:`ContactSpec.table` builds (and caches) its contact table with
:func:`articss.contact.contact_geometry`. Every command and function that takes a contact
(stability, curving, hunting, the nonlinear consist) reads it through here, so a pair is
spelt one way.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass

from ..results import result_dict
from .geometry import ContactTable, contact_geometry
from .profiles import STANDARD_PROFILES, Profile, read_profile, standard_profile

__all__ = ["ContactSpec", "parse_contact", "INCLINATIONS"]

#: Rail inclinations in use (1:N): EN 13230 / the networks' practice.
INCLINATIONS = (20, 30, 40)


@dataclass(frozen=True)
class ContactSpec:
    """A wheel–rail pair and the track it runs on.

    Attributes
    ----------
    wheel, rail : str
        A standard profile name (``"S1002"``, ``"60E1"``) or a profile file path.
    inclination : int
        Rail inclination 1:N (N = 20, 30, 40, or any N in 10..100), or 0 for vertical rails.
    gauge_mm : float
        Track gauge, mm (measured 14 mm below the running surface).
    wheel_radius_mm : float
        Nominal rolling radius, mm.
    flange_back_mm : float
        Flange-back spacing of the wheelset, mm.
    """

    wheel: str
    rail: str
    inclination: int = 40
    gauge_mm: float = 1435.0
    wheel_radius_mm: float = 460.0
    flange_back_mm: float = 1360.0

    @property
    def name(self) -> str:
        """The spec as written back: ``"S1002/60E1/40"`` (commas when a field is a path)."""
        sep = "," if any(os.sep in f or "." in f for f in (self.wheel, self.rail)) else "/"
        return sep.join((self.wheel, self.rail, str(self.inclination)))

    def profiles(self) -> tuple[Profile, Profile]:
        """The wheel and rail profiles (standard ones from their definitions, files read).

        Returns
        -------
        tuple of Profile
            ``(wheel, rail)``.

        Raises
        ------
        ValueError
            An unknown name or an unusable file (one line naming it).
        """
        return _profile(self.wheel, "wheel"), _profile(self.rail, "rail")

    def table(self, **options) -> ContactTable:
        """The contact table of this pair (cached per spec and options).

        Parameters
        ----------
        **options
            Further keywords of :func:`articss.contact.contact_geometry` (``y_max_mm``,
            ``step_mm``, ``roll`` ...).

        Returns
        -------
        ContactTable
        """
        return _table(self, tuple(sorted(options.items())))

    def to_dict(self) -> dict:
        """The spec's fields, JSON-ready.

        Returns
        -------
        dict
        """
        return result_dict(self)


def _profile(name: str, kind: str) -> Profile:
    if os.path.exists(name):
        return read_profile(name, kind)
    return standard_profile(name)


@functools.lru_cache(maxsize=32)
def _table(spec: ContactSpec, options: tuple) -> ContactTable:
    wheel, rail = spec.profiles()
    incl = 0.0 if spec.inclination == 0 else 1.0 / spec.inclination
    return contact_geometry(wheel, rail, gauge_mm=spec.gauge_mm, inclination=incl,
                            flange_back_mm=spec.flange_back_mm,
                            wheel_radius_mm=spec.wheel_radius_mm, **dict(options))


def parse_contact(spec, *, gauge_mm: float = 1435.0, wheel_radius_mm: float = 460.0,
                  flange_back_mm: float = 1360.0) -> ContactSpec:
    """Read ``"wheel/rail/inclination"`` (or ``"wheel,rail,inclination"``) as a pair.

    Parameters
    ----------
    spec : str or ContactSpec
        ``"S1002/60E1/40"``; a field may be a profile file (then separate by commas). A
        ``ContactSpec`` is returned as it is.
    gauge_mm : float
        Track gauge, mm, 1400..1470.
    wheel_radius_mm : float
        Nominal rolling radius, mm, 300..600.
    flange_back_mm : float
        Flange-back spacing, mm, 1340..1380.

    Returns
    -------
    ContactSpec

    Raises
    ------
    ValueError
        One line naming what is wrong: the number of fields, an inclination that is not an
        integer 1:N, a profile name that is neither a standard profile nor an existing file,
        a gauge, radius or flange-back spacing outside its range.

    Examples
    --------
    >>> parse_contact("S1002/60E1/40").name
    'S1002/60E1/40'
    """
    if isinstance(spec, ContactSpec):
        return spec
    if not isinstance(spec, str) or not spec.strip():
        raise ValueError(f"contact must be 'wheel/rail/inclination' such as 'S1002/60E1/40', "
                         f"got {spec!r}")
    parts = [p.strip() for p in (spec.split(",") if "," in spec else spec.split("/"))]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f"contact {spec!r}: give three fields wheel/rail/inclination, such as "
                         "'S1002/60E1/40' (with file paths: 'my.whl,my.ban,40')")
    wheel, rail, incl = parts
    try:
        n = int(incl)
    except ValueError:
        raise ValueError(f"contact {spec!r}: the inclination is 1:N with N an integer "
                         f"(20, 30, 40), got {incl!r}") from None
    if n != 0 and not 10 <= n <= 100:
        raise ValueError(f"contact {spec!r}: inclination 1:{n} is outside 1:10 .. 1:100 "
                         f"(in use: {', '.join(f'1:{k}' for k in INCLINATIONS)}; 0 for "
                         "vertical rails)")
    for field, kind in ((wheel, "wheel"), (rail, "rail")):
        if os.path.exists(field):
            continue
        if field.upper() not in {s.upper() for s in STANDARD_PROFILES}:
            if field.upper() == "60E2":
                standard_profile(field)  # its own one-line reason
            raise ValueError(f"contact {spec!r}: {kind} {field!r} is neither a standard profile "
                             f"({', '.join(STANDARD_PROFILES)}) nor an existing file")
        if standard_profile(field).kind != kind:
            raise ValueError(f"contact {spec!r}: {field!r} is a {standard_profile(field).kind} "
                             f"profile, given as the {kind}")
    for value, name, lo, hi in ((gauge_mm, "gauge_mm", 1400.0, 1470.0),
                                (wheel_radius_mm, "wheel_radius_mm", 300.0, 600.0),
                                (flange_back_mm, "flange_back_mm", 1340.0, 1380.0)):
        v = float(value)
        if not math.isfinite(v) or not lo <= v <= hi:
            raise ValueError(f"{name} must be within {lo:g}..{hi:g} mm, got {value!r}")
    return ContactSpec(wheel, rail, n, float(gauge_mm), float(wheel_radius_mm),
                       float(flange_back_mm))
