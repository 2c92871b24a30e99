"""Control design on the exported consists: damper optimisation, active yaw LQR, H2 ride.

Everything here reuses python-control where it has the function (``lqr``, ``h2syn``,
``interconnect``, ``norm``) and scipy for the scalar optimisations; articss only supplies the
plants, the speed dependence and the checks python-control leaves out.

Lateral
    :func:`optimal_yaw_damping` (passive car-to-truck yaw damping that maximises the critical
    speed), :func:`lqr_yaw_control` (state feedback through the ``truckK.yaw_actuator``
    torques, designed at one speed, evaluated at every speed through :func:`closed_loop`).
Lateral ride (:mod:`~articss.design.lateral_ride`, :mod:`~articss.design.yaw_control`)
    :func:`lateral_ride_rms` (Wd lateral floor RMS on the alignment track),
    :func:`lateral_ride_tradeoff` (critical speed against ride over yaw and secondary
    lateral damping, Pareto front), :func:`h2_yaw_control` (``control.h2syn`` on the yaw
    actuators, evaluated over speed as an :class:`OutputFeedbackLoop`) and
    :func:`compare_yaw_controllers` (passive, LQR, H2 on both criteria).
Nonlinear plant (:mod:`~articss.design.nonlinear_plant`)
    :func:`nonlinear_designs`: the passive consist, the passive optimum, the LQR and the H2
    controllers closed around the nonlinear consist (``articss.nonlinear``) with actuator
    saturation: linear against nonlinear critical speeds and ride.
Vertical
    :func:`ride_h2` (RMS as an H2 norm of track filter x Padé consist x ISO weighting, built
    with ``control.interconnect`` so signal names survive), :func:`optimal_secondary_damping`,
    :func:`skyhook_suspension` and :func:`h2_suspension` (force actuators between each joint
    and the truck under it).

Units: SI inside (m/s, N, N m, N s/m); ``_kmh`` arguments and attributes are km/h.
"""

from __future__ import annotations

from ..compat import moved_names
from ..models.feedback import ClosedLoopLateral, OutputFeedbackLoop, closed_loop
from .base import DampingOptimum, DesignError, h2_norm
from .lateral import (
    LQRDesign,
    default_lqr_weights,
    lqr_yaw_control,
    optimal_yaw_damping,
    yaw_damping_sweep,
)
from .lateral_ride import (
    LateralTradeoff,
    lateral_ride_plant,
    lateral_ride_rms,
    lateral_ride_tradeoff,
    sy_end_ratio,
)
from .nonlinear_plant import NonlinearDesignRow, NonlinearDesigns, nonlinear_designs
from .vertical import (
    RideH2,
    SuspensionResult,
    actuated_plant,
    h2_suspension,
    optimal_secondary_damping,
    passive_suspension,
    ride_h2,
    ride_system,
    skyhook_suspension,
)
from .yaw_control import (
    ControllerRow,
    H2YawDesign,
    YawControlComparison,
    compare_yaw_controllers,
    h2_yaw_control,
)

__all__ = [
    "DesignError",
    "DampingOptimum",
    "optimal_yaw_damping",
    "yaw_damping_sweep",
    "ClosedLoopLateral",
    "closed_loop",
    "LQRDesign",
    "lqr_yaw_control",
    "default_lqr_weights",
    "RideH2",
    "ride_system",
    "ride_h2",
    "h2_norm",
    "optimal_secondary_damping",
    "actuated_plant",
    "SuspensionResult",
    "passive_suspension",
    "skyhook_suspension",
    "h2_suspension",
    "lateral_ride_plant",
    "lateral_ride_rms",
    "LateralTradeoff",
    "lateral_ride_tradeoff",
    "sy_end_ratio",
    "OutputFeedbackLoop",
    "H2YawDesign",
    "h2_yaw_control",
    "ControllerRow",
    "YawControlComparison",
    "compare_yaw_controllers",
    "NonlinearDesigns",
    "NonlinearDesignRow",
    "nonlinear_designs",
]

__getattr__ = moved_names(__name__, {"pareto_mask": "articss.studies.tradeoff:pareto_mask"})
