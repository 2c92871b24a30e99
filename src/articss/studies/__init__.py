"""Parameter studies: sweeps and maps of the critical speed, continuation, arrangements.

* :mod:`~articss.studies.sweeps`: :func:`sweep`, :func:`grid`, :class:`StudyTable`;
* :mod:`~articss.studies.continuation`: maps continued from neighbouring points (opt-in);
* :mod:`~articss.studies.arrangement`: the order of conventional and articulated vehicles and
  their coupler models;
* :mod:`~articss.studies.tradeoff`: two criteria over a grid of two design parameters
  (:class:`Tradeoff`) and the Pareto front.
"""

from ..compat import moved_names
from .arrangement import (
    LOCATION_COLUMNS,
    Arrangement,
    ArrangementError,
    CouplerModel,
    arrangement_study,
    block_map,
    coupler_models,
    parse_arrangement,
    standard_arrangements,
)
from .continuation import (
    OBTAINED,
    ContinuationOptions,
    applies,
    continuation_options,
    point_model,
    run_strip,
    serpentine,
    strips,
)
from .sweeps import (
    OUTCOMES,
    StudyTable,
    critical_point,
    grid,
    outcome_of,
    sweep,
)
from .tradeoff import (
    Tradeoff,
    grid_indices,
    pareto_front,
    pareto_mask,
)

__all__ = [
    "StudyTable",
    "sweep",
    "grid",
    "critical_point",
    "OUTCOMES",
    "outcome_of",
    "OBTAINED",
    "ContinuationOptions",
    "continuation_options",
    "serpentine",
    "strips",
    "run_strip",
    "applies",
    "point_model",
    "ArrangementError",
    "CouplerModel",
    "Arrangement",
    "coupler_models",
    "parse_arrangement",
    "standard_arrangements",
    "block_map",
    "arrangement_study",
    "LOCATION_COLUMNS",
    "Tradeoff",
    "pareto_mask",
    "pareto_front",
    "grid_indices",
]

__getattr__ = moved_names(__name__, {
    "plot_arrangements": "articss.plotting.studies:arrangement_plot",
    "plot_coupler_sweep": "articss.plotting.studies:coupler_sweep_plot",
})
