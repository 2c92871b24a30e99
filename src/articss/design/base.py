"""Shared pieces of the design modules: the error type, the H2 norm with its checks, the
scalar-optimum result and the track-spectrum argument."""

from __future__ import annotations

from dataclasses import dataclass

from ..results import result_dict
from ..ride import norms

__all__ = ["DesignError", "DampingOptimum", "h2_norm", "spectrum_of"]


class DesignError(norms.NormError):
    """A design computation cannot give a meaningful number (infinite norm, unstable loop...)."""


def h2_norm(sys, what: str = "system") -> float:
    """H2 norm with the checks python-control leaves to a warning
    (:func:`articss.ride.norms.h2_norm`).

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    what : str
        Name used in error messages.

    Returns
    -------
    float
        The H2 norm (output units per unit-intensity white noise).

    Raises
    ------
    DesignError
        Direct feedthrough (infinite norm), an unstable or marginally stable system, or a
        non-finite result.

    See Also
    --------
    control.norm
    """
    return norms.h2_norm(sys, what, error=DesignError)


def output_variances(sys, what: str):
    """Output variances (:func:`articss.ride.norms.output_variances`), raising :class:`DesignError`.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    what : str
        Name used in error messages.

    Returns
    -------
    numpy.ndarray
    """
    return norms.output_variances(sys, what, error=DesignError)


def spectrum_of(track):
    """A track spectrum from its name or the spectrum itself.

    Parameters
    ----------
    track : str or TrackSpectrum
        Name (``"erri-low"``...) or spectrum.

    Returns
    -------
    TrackSpectrum
    """
    from ..ride.track import track_spectrum

    return track_spectrum(track) if isinstance(track, str) else track


@dataclass(frozen=True)
class DampingOptimum:
    """Outcome of a scalar damper optimisation.

    Attributes
    ----------
    parameter : str
        What was varied (e.g. ``"c_jtm=c_jtf=c_yaw_end"``).
    value : float
        Optimal damping (N m s/rad or N s/m).
    objective : float
        Objective at the optimum (critical speed km/h, or RMS m/s²).
    nominal_value, nominal_objective : float
        The consist's own value and its objective.
    bounds : (float, float)
        Search bounds.
    evaluations : int
        Objective evaluations used by the optimiser.
    maximise : bool
        True when the objective is maximised (critical speed).
    unit, objective_unit : str
        Units of ``value`` and ``objective``.
    """

    parameter: str
    value: float
    objective: float
    nominal_value: float
    nominal_objective: float
    bounds: tuple[float, float]
    evaluations: int
    maximise: bool
    unit: str = ""
    objective_unit: str = ""

    @property
    def improvement(self) -> float:
        """Gain over nominal in the objective's unit (positive = better)."""
        d = self.objective - self.nominal_objective
        return d if self.maximise else -d

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            Every field (``bounds`` a list).
        """
        return result_dict(self)
