"""Former home of the vertical figures; kept for one release.

Vertical mode shapes moved to :mod:`articss.plotting.stability`, transfer functions to
:mod:`articss.plotting.ride`, under python-control style names; the old names resolve with a
``FutureWarning`` naming the new function.
"""

from ..compat import moved_names

__all__: list[str] = []

__getattr__ = moved_names(__name__, {
    "plot_vertical_mode": "articss.plotting.stability:vertical_mode_plot",
    "plot_transfer_functions": "articss.plotting.ride:transfer_function_plot",
})
