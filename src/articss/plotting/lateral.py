"""Former home of the lateral figures; kept for one release.

The functions moved to :mod:`articss.plotting.stability` under python-control style names;
the old names resolve with a ``FutureWarning`` naming the new function.
"""

from ..compat import moved_names

__all__: list[str] = []

__getattr__ = moved_names(__name__, {
    "mode_shape": "articss.plotting.stability:mode_shape_plot",
    "kinematic_frequencies": "articss.models.kinematics:kinematic_frequencies_figure",
    "critical_speed_study": "articss.plotting.stability:critical_speed_study_plot",
})
