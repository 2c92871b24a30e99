"""Figures: one ``x_plot`` function per result type, each returning a ``control.ControlPlot``.

As python-control's ``bode_plot`` and ``root_locus_plot``: data in, a
:class:`control.ControlPlot` out (``ax=``/``title=`` and keyword forwarding where the figure
has them). Every result's ``.plot()`` calls its function, and the report
(:mod:`articss.report`) draws with the same functions, so a script draws exactly the report's
figure. This layer reads results by their attributes and imports nothing from the analyses
above it.

* :mod:`~articss.plotting.figures`: the one plotting rule (:func:`control_plot`,
  :func:`new_axes`, :func:`axes_grid`);
* :mod:`~articss.plotting.stability`: speed loci, damping over speed, mode shapes (lateral
  and vertical), sensitivity tornado, critical-speed studies, kinematic frequencies;
* :mod:`~articss.plotting.ride`: Bode plots with the dropouts, transfer functions, track and
  response PSDs, RMS along the consist, one-third octaves against an ISO boundary, time
  histories;
* :mod:`~articss.plotting.curving`: steady curving along the train, curving sweeps;
* :mod:`~articss.plotting.studies`: arrangements, coupler sweeps, trade-offs (Pareto fronts);
* :mod:`~articss.plotting.design`: yaw-control designs side by side;
* :mod:`~articss.plotting.contact`: contact points on the profiles, Δr(y), equivalent conicity.
"""

from ..compat import moved_names
from .contact import conicity_plot, contact_table_plot
from .curving import (
    curving_plot,
    curving_sweep_plot,
)
from .design import (
    yaw_control_plot,
)
from .figures import (
    axes_grid,
    control_plot,
    new_axes,
)
from .ride import (
    consist_rms_plot,
    discrete_response_plot,
    dropout_bode_plot,
    response_psd_plot,
    third_octave_plot,
    track_psd_plot,
    transfer_function_plot,
)
from .stability import (
    critical_speed_study_plot,
    damping_plot,
    kinematic_frequency_plot,
    mode_shape_plot,
    speed_locus_plot,
    tornado_plot,
    vertical_mode_plot,
)
from .studies import (
    arrangement_plot,
    coupler_sweep_plot,
    tradeoff_plot,
)

__all__ = [
    "contact_table_plot",
    "conicity_plot",
    "new_axes",
    "axes_grid",
    "control_plot",
    "speed_locus_plot",
    "damping_plot",
    "mode_shape_plot",
    "vertical_mode_plot",
    "tornado_plot",
    "critical_speed_study_plot",
    "kinematic_frequency_plot",
    "dropout_bode_plot",
    "transfer_function_plot",
    "track_psd_plot",
    "response_psd_plot",
    "consist_rms_plot",
    "third_octave_plot",
    "discrete_response_plot",
    "curving_plot",
    "curving_sweep_plot",
    "arrangement_plot",
    "coupler_sweep_plot",
    "tradeoff_plot",
    "yaw_control_plot",
]

# The names of the flat ``articss.plotting`` module of articss 0.1.
__getattr__ = moved_names(__name__, {
    "mode_shape": "articss.plotting.stability:mode_shape_plot",
    "kinematic_frequencies": "articss.models.kinematics:kinematic_frequencies_figure",
    "critical_speed_study": "articss.plotting.stability:critical_speed_study_plot",
    "plot_vertical_mode": "articss.plotting.stability:vertical_mode_plot",
    "plot_transfer_functions": "articss.plotting.ride:transfer_function_plot",
})
