"""The models of a consist: one protocol, its kinds, and what they are assembled from.

Every analysis of articss takes a model of the protocol in :mod:`~articss.models.base`
(:class:`FirstOrderModel`, known by its first-order form :class:`FirstOrderForm`; its
extension :class:`SecondOrderModel` adds ``M, C(V), K``):

* :mod:`~articss.models.lateral` (report chapter 2, Model I/II and mixed consists) with its
  named outputs :mod:`~articss.models.lateral_outputs`;
* :mod:`~articss.models.vertical` (report chapter 3, bounce and pitch, wheelset delays);
* :mod:`~articss.models.feedback` (closed loops: state feedback, a second-order model;
  dynamic output feedback, a first-order one);
* :mod:`~articss.models.speed_families` (any plant over speed: a callable ``V -> StateSpace``,
  a first-order model).

What they are built from: :mod:`~articss.models.assembly` (rows and ``JᵀkJ`` elements),
:mod:`~articss.models.channels` (named outputs and track inputs),
:mod:`~articss.models.delays` (Padé blocks, exact delays), :mod:`~articss.models.track_input`
(the track-input state space of every model, Padé order and band),
:mod:`~articss.models.frequency` (frequency-response solvers),
:mod:`~articss.models.descriptor` (the descriptor export) and
:mod:`~articss.models.kinematics` (kinematic frequencies of a free wheelset and truck, and of
every truck of a consist from its own values).

:mod:`~articss.models.factory` is the one path from a parameter point (parameters with
scalar or per-element overrides, the consist description, the model options) to a model:
:class:`ModelPoint`.
"""

from .assembly import (
    TERMS,
    Assembler,
    CanonicalMatrices,
    Row,
    combine,
    row,
)
from .base import (
    DELAYS,
    FirstOrder,
    FirstOrderForm,
    FirstOrderModel,
    OutputSet,
    OutputTerms,
    SecondOrderModel,
    TrackInputs,
    speed_tag,
    state_matrix_of,
)
from .delays import (
    delay_cascade,
    delay_frequency_response,
    pade_frequency_response,
    pade_phase_limit,
    pade_poles,
    pade_ss,
    series_matrices,
)
from .descriptor import (
    Descriptor,
)
from .factory import (
    MODEL_KINDS,
    ModelPoint,
)
from .feedback import (
    ClosedLoopLateral,
    OutputFeedbackLoop,
    actuator_input_matrix,
    closed_loop,
)
from .frequency import (
    banded_response,
    batched_solve,
    direct_response,
    first_order_response,
    modal_decomposition,
    modal_inputs,
    modal_response,
    second_order_response,
    sparse_response,
    state_space_response,
    track_phases,
)
from .kinematics import (
    TruckKinematics,
    kinematic_frequency_truck,
    kinematic_frequency_wheelset,
    truck_kinematics,
)
from .lateral import (
    GYROSCOPIC,
    TRACK_SIGNALS,
    LateralModel,
    LateralOptions,
    as_model,
    dof_labels,
    lateral_model,
)
from .lateral_outputs import (
    make_outputs,
)
from .speed_families import (
    CENTRAL_STEP,
    FamilyError,
    SampledFirstOrder,
    SpeedFamily,
    as_speed_model,
    speed_family,
)
from .track_input import (
    DEFAULT_PADE_ORDER,
    DEFAULT_PHASE_TOL,
    TRACK_DELAYS,
    PadeBand,
    PadeBandWarning,
    check_pade_band,
    pade_band,
    pade_band_hz,
    pade_order,
    prefilter_matrices,
    track_source,
    track_state_space,
    vehicle_parts,
)
from .vertical import (
    VerticalModel,
    VerticalOptions,
    vertical_dof_labels,
    vertical_model,
)

__all__ = [
    "FirstOrderForm",
    "FirstOrder",
    "FirstOrderModel",
    "OutputSet",
    "OutputTerms",
    "TrackInputs",
    "SecondOrderModel",
    "DELAYS",
    "speed_tag",
    "state_matrix_of",
    "Row",
    "row",
    "combine",
    "Assembler",
    "CanonicalMatrices",
    "TERMS",
    "track_source",
    "vehicle_parts",
    "prefilter_matrices",
    "track_state_space",
    "TRACK_DELAYS",
    "DEFAULT_PADE_ORDER",
    "DEFAULT_PHASE_TOL",
    "PadeBand",
    "PadeBandWarning",
    "pade_order",
    "pade_band_hz",
    "pade_band",
    "check_pade_band",
    "pade_poles",
    "pade_ss",
    "delay_cascade",
    "delay_frequency_response",
    "pade_frequency_response",
    "pade_phase_limit",
    "series_matrices",
    "track_phases",
    "batched_solve",
    "direct_response",
    "sparse_response",
    "modal_decomposition",
    "modal_inputs",
    "modal_response",
    "banded_response",
    "second_order_response",
    "state_space_response",
    "first_order_response",
    "Descriptor",
    "LateralOptions",
    "LateralModel",
    "lateral_model",
    "dof_labels",
    "as_model",
    "TRACK_SIGNALS",
    "GYROSCOPIC",
    "make_outputs",
    "VerticalOptions",
    "VerticalModel",
    "vertical_model",
    "vertical_dof_labels",
    "ClosedLoopLateral",
    "OutputFeedbackLoop",
    "closed_loop",
    "actuator_input_matrix",
    "FamilyError",
    "SampledFirstOrder",
    "SpeedFamily",
    "speed_family",
    "as_speed_model",
    "CENTRAL_STEP",
    "kinematic_frequency_wheelset",
    "kinematic_frequency_truck",
    "TruckKinematics",
    "truck_kinematics",
    "ModelPoint",
    "MODEL_KINDS",
]
