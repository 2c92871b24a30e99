"""Stability of a consist over speed: modes, the critical (hunting) speed, loci, sensitivities.

* :mod:`~articss.stability.search`: :func:`critical_speed` (the one search, method choice,
  verification), :func:`spectral_abscissa`, :func:`track_long_consist`;
* :mod:`~articss.stability.engines`: the eigen-solver engines behind it (dense, sparse,
  first-order spectra); :mod:`~articss.stability.results`: its result objects;
* :mod:`~articss.stability.newton`: Newton's method on frequency and speed for long consists
  (``method="track"``); :mod:`~articss.stability.long_train`: the infinite-train limit from
  one unit cell; :mod:`~articss.stability.scaling`: the similarity scaling that removes the
  skin effect of long consists;
* :mod:`~articss.stability.modal`: :func:`modes` of any model (:class:`Mode`,
  :class:`ModalResult`);
* :mod:`~articss.stability.locus`: eigenvalues over speed, branch by branch;
* :mod:`~articss.stability.sensitivity`: derivatives of the critical speed.
"""

from ..compat import moved_names
from .engines import (
    RE_TOL,
    WATCH,
    DenseSpectrum,
    FirstOrderSpectrum,
    Sample,
    SparseSpectrum,
    truck_kinematic_factor,
)
from .locus import (
    Crossing,
    LeastDamped,
    SpeedLocus,
    speed_locus,
    track_branches,
)
from .long_train import (
    LongTrainLimit,
    UnitCell,
    cell_indices,
    long_train_limit,
    unit_cell,
)
from .modal import (
    ModalResult,
    Mode,
    modal_result,
    mode_from_eigenpair,
    modes,
)
from .newton import (
    TrackingResult,
    track_critical_speed,
)
from .results import (
    CriticalSpeedResult,
    LongConsistResult,
)
from .scaling import (
    SKIN_LENGTH,
    SKIN_WARN_LENGTH,
    dof_positions,
    scale_matrices,
    skin_rate,
    unscale_vector,
    warn_if_ill_conditioned,
)
from .search import (
    AUTO_DENSE_MAX_STATES,
    KMH,
    METHODS,
    critical_speed,
    first_order,
    spectral_abscissa,
    track_long_consist,
    verify_crossing,
)
from .sensitivity import (
    Sensitivity,
    SensitivityResult,
    critical_speed_derivative,
    sensitivities,
)

__all__ = [
    "CriticalSpeedResult",
    "LongConsistResult",
    "first_order",
    "critical_speed",
    "spectral_abscissa",
    "KMH",
    "METHODS",
    "AUTO_DENSE_MAX_STATES",
    "track_long_consist",
    "verify_crossing",
    "Sample",
    "DenseSpectrum",
    "SparseSpectrum",
    "FirstOrderSpectrum",
    "truck_kinematic_factor",
    "RE_TOL",
    "WATCH",
    "TrackingResult",
    "track_critical_speed",
    "UnitCell",
    "LongTrainLimit",
    "cell_indices",
    "unit_cell",
    "long_train_limit",
    "dof_positions",
    "scale_matrices",
    "skin_rate",
    "unscale_vector",
    "warn_if_ill_conditioned",
    "SKIN_LENGTH",
    "SKIN_WARN_LENGTH",
    "Mode",
    "ModalResult",
    "mode_from_eigenpair",
    "modal_result",
    "modes",
    "Crossing",
    "LeastDamped",
    "SpeedLocus",
    "speed_locus",
    "track_branches",
    "Sensitivity",
    "SensitivityResult",
    "sensitivities",
    "critical_speed_derivative",
]

# Names that lived in the flat ``articss.stability`` module before it became this package and
# had already moved elsewhere.
__getattr__ = moved_names(__name__, {
    "kinematic_frequency_wheelset": "articss.models.kinematics:kinematic_frequency_wheelset",
    "kinematic_frequency_truck": "articss.models.kinematics:kinematic_frequency_truck",
    "FirstOrder": "articss.models.base:FirstOrder",
    "plot_tornado": "articss.plotting.stability:tornado_plot",
})
