"""Wheel–rail contact from real profiles: geometry, equivalent conicity, Hertz, Kalker, creep.

* :mod:`~articss.contact.profiles`: S1002, 60E1, profile files, mirroring, smoothing;
* :mod:`~articss.contact.geometry`: the rigid contact table of a wheelset on its rails;
* :mod:`~articss.contact.conicity`: EN 15302 equivalent conicity and its reference cases;
* :mod:`~articss.contact.hertz`: contact ellipses from the principal curvatures;
* :mod:`~articss.contact.kalker`: Kalker's linear creep coefficients and the report's f11..f33;
* :mod:`~articss.contact.creep`: creep-force laws for large creepage (linear, Shen–Hedrick–
  Elkins, Polach); :mod:`~articss.contact.fastsim`: Kalker's FASTSIM, their reference;
* :mod:`~articss.contact.spec`: a pair named in one string (``"S1002/60E1/40"``), as ``--contact``;
* :mod:`~articss.contact.loads`: static wheel and axle loads counted from the consist's masses.

Their figures are in :mod:`articss.plotting.contact` (``table.plot()``, ``result.plot()``).

Profiles are in mm (y towards the field side, z up), as are the contact-ellipse semi-axes
(``a_mm`` in the rolling direction, ``b_mm`` lateral); everything else is SI (N, m, Pa, rad).
Creep forces are those on the wheel, opposite to the creepage (the report's eq. 2-3 signs).
Decisions, sources and measured numbers: ``docs/contact.md``.
"""

from .conicity import (
    EN15302_CASES,
    ConicityResult,
    EN15302Case,
    en15302_case,
    equivalent_conicity,
)
from .creep import (
    LAWS,
    POLACH_DRY,
    POLACH_WET,
    CreepForces,
    PolachParameters,
    creep_forces,
    polach_friction,
)
from .fastsim import fastsim
from .geometry import ContactTable, contact_geometry
from .hertz import HertzResult, hertz_contact, hertz_ellipse
from .kalker import (
    CreepCoefficients,
    KalkerCoefficients,
    creep_coefficients,
    halfspace_coefficients,
    kalker_coefficients,
    kalker_table,
)
from .loads import STANDARD_GRAVITY, StaticLoads, static_loads
from .profiles import STANDARD_PROFILES, Profile, mirror, read_profile, smooth, standard_profile
from .spec import INCLINATIONS, ContactSpec, parse_contact

__all__ = ["Profile", "standard_profile", "read_profile", "mirror", "smooth",
           "STANDARD_PROFILES", "ContactTable", "contact_geometry", "ConicityResult",
           "equivalent_conicity", "EN15302Case", "en15302_case", "EN15302_CASES",
           "HertzResult", "hertz_ellipse", "hertz_contact",
           "KalkerCoefficients", "CreepCoefficients", "kalker_coefficients",
           "creep_coefficients", "halfspace_coefficients", "kalker_table",
           "CreepForces", "PolachParameters", "POLACH_DRY", "POLACH_WET", "LAWS",
           "creep_forces", "polach_friction", "fastsim", "StaticLoads", "static_loads",
           "STANDARD_GRAVITY", "ContactSpec", "parse_contact", "INCLINATIONS"]
