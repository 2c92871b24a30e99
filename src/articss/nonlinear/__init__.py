"""The nonlinear time-domain consist and its analyses (issue 24): ``docs/nonlinear.md``.

* :func:`nonlinear_model` (:mod:`~articss.nonlinear.model`): the consist as a
  ``control.NonlinearIOSystem`` built from the lateral model's own elements, with the contact
  of a table (or the constant conicity), a creep-force law and nonlinear suspension
  characteristics (:mod:`~articss.nonlinear.elements`, :mod:`~articss.nonlinear.wheelrail`);
* :func:`simulate` (:mod:`~articss.nonlinear.simulate`): the fast integrator path with events
  (flange climb, wheel lift, contact range, solver failure), returning a
  :class:`NonlinearResponse` (:mod:`~articss.nonlinear.results`);
* :func:`track_excitation` (:mod:`~articss.nonlinear.track`): one track profile under every
  wheelset at its exact delay;
* :func:`equilibrium` (:mod:`~articss.nonlinear.steady`): the steady state on tangent track or a
  constant curve;
* :func:`running_safety` (:mod:`~articss.nonlinear.safety`): Y/Q against Nadal, ΔQ/Q0, ΣY
  against Prud'homme and EN 14363's stability criterion of a run, on the discrete and random
  tracks of :func:`discrete_track` and :func:`random_track`;
* :func:`bifurcation` (:mod:`~articss.nonlinear.bifurcation`): the linear critical speed of the
  linearisation, the ramp-down nonlinear critical speed and the stable limit-cycle branch;
* :func:`run_batch` (:mod:`~articss.nonlinear.batch`): many runs (parameter sets, seeds,
  speeds) through :func:`articss.parallel.run`.

The numerical core is :class:`~articss.nonlinear.dynamics.ConsistDynamics`.
"""

from .batch import BatchRow, RunSpec, batch_grid, run_batch, run_one
from .bifurcation import (
    BifurcationResult,
    BranchPoint,
    LinearCritical,
    RampDown,
    SpeedRamp,
    bifurcation,
    limit_cycle_branch,
    linear_critical_speed,
    quasi_linear_estimate,
    ramp_down,
)
from .dynamics import OUTPUT_GROUPS, ConsistDynamics
from .elements import KINDS, Characteristic, characteristics
from .model import NonlinearConsist, nonlinear_model, speed_at
from .results import EVENTS, NonlinearResponse, RunEvent, SolverStats
from .safety import AxleSafety, SafetyResult, running_safety, sliding_mean, sliding_rms
from .shooting import PeriodicOrbit, periodic_orbit, shooting_branch
from .simulate import METHODS, simulate
from .steady import Equilibrium, equilibrium
from .track import TrackExcitation, discrete_track, random_track, track_excitation
from .wheelrail import ContactRangeError, WheelLiftError, contact_table, nadal_limit

__all__ = ["nonlinear_model", "NonlinearConsist", "simulate", "NonlinearResponse", "RunEvent",
           "SolverStats", "track_excitation", "TrackExcitation", "ConsistDynamics",
           "OUTPUT_GROUPS", "KINDS", "Characteristic", "characteristics", "METHODS", "EVENTS",
           "ContactRangeError", "WheelLiftError", "contact_table", "nadal_limit", "speed_at",
           "equilibrium", "Equilibrium", "running_safety", "SafetyResult", "AxleSafety",
           "sliding_mean", "sliding_rms", "random_track", "discrete_track", "bifurcation",
           "BifurcationResult", "BranchPoint", "LinearCritical", "RampDown", "SpeedRamp",
           "limit_cycle_branch", "linear_critical_speed", "ramp_down", "RunSpec", "BatchRow",
           "run_batch", "run_one", "batch_grid", "PeriodicOrbit", "periodic_orbit",
           "shooting_branch", "quasi_linear_estimate"]
