"""Steady curving of a consist: equilibrium on a curve, flange limit, sweeps and trade-offs.

* :mod:`~articss.curving.steady`: :func:`curve` (``K q = f`` from the lateral model's own
  matrices), :func:`min_radius_no_flange`, Prud'homme's limit;
* :mod:`~articss.curving.results`: per wheelset, element and curve;
* :mod:`~articss.curving.contact`: :func:`curve_contact`, curving on real wheels and rails
  (the contact table, two-point flange contact, Y/Q against Nadal);
* :mod:`~articss.curving.studies`: sweeps over radius and cant deficiency, the equivalent
  conventional consist, the stability–curving trade-off.
"""

from .contact import (
    ContactSetup,
    contact_setup,
    curve_contact,
    min_radius_no_flange_contact,
)
from .results import (
    Y_OVER_Q_LIMIT,
    ContactCurvingResult,
    ContactWheelsetCurving,
    CurvingResult,
    ElementCurving,
    FlangeLimit,
    WheelCurving,
    WheelsetCurving,
)
from .steady import (
    CANT_DEFICIENCY_MAX_M,
    CANT_MAX_M,
    MIN_RADIUS_M,
    CurvingBasis,
    CurvingError,
    G,
    cant_deficiency,
    check_curve,
    curve,
    curving_basis,
    min_radius_no_flange,
    prudhomme_limit,
)
from .studies import (
    TRADEOFF_CURVE,
    ConsistComparison,
    CurvingSweep,
    CurvingTradeoff,
    compare_conventional,
    curving_sweep,
    curving_tradeoff,
    equivalent_conventional,
)

__all__ = [
    "WheelsetCurving",
    "ElementCurving",
    "CurvingResult",
    "FlangeLimit",
    "CurvingError",
    "G",
    "CANT_MAX_M",
    "CANT_DEFICIENCY_MAX_M",
    "MIN_RADIUS_M",
    "CurvingBasis",
    "curving_basis",
    "curve",
    "min_radius_no_flange",
    "cant_deficiency",
    "prudhomme_limit",
    "check_curve",
    "CurvingSweep",
    "curving_sweep",
    "equivalent_conventional",
    "ConsistComparison",
    "compare_conventional",
    "CurvingTradeoff",
    "curving_tradeoff",
    "TRADEOFF_CURVE",
    "ContactSetup",
    "contact_setup",
    "curve_contact",
    "min_radius_no_flange_contact",
    "ContactCurvingResult",
    "ContactWheelsetCurving",
    "WheelCurving",
    "Y_OVER_Q_LIMIT",
]
