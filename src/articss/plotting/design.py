"""Figures of control design: yaw-control designs side by side on both criteria.

Each function takes the result (:mod:`articss.design`) and returns a
:class:`control.ControlPlot`.
"""

from __future__ import annotations

import numpy as np

from ..checks import KMH
from .figures import axes_grid, control_plot

__all__ = ["yaw_control_plot"]


def yaw_control_plot(comparison, title: str | None = None, axes=None):
    """Critical speed and worst-car RMS of each design (two bar panels).

    Parameters
    ----------
    comparison : YawControlComparison
        From :func:`articss.design.yaw_control.compare_yaw_controllers`.
    title : str, optional
        Figure title (default names the designs).
    axes : sequence of two matplotlib.axes.Axes, optional
        Axes for the critical speed and the RMS (default a new figure).

    Returns
    -------
    control.ControlPlot
        Axes ``[[critical speed], [RMS]]``; bars in ``axes.patches``, each bar's top also a
        point of ``cplt.lines``.
    """
    axes = axes_grid(axes, 1, 2, figsize=(8.4, 3.6), constrained_layout=True)[0]
    rows = comparison.rows
    labels = [r.label for r in rows]
    vmax = comparison.vmax_kmh
    vc = [vmax if r.critical_kmh is None else r.critical_kmh for r in rows]
    x = np.arange(len(labels))
    colors = ["0.5", "tab:blue", "tab:orange"][:len(labels)]
    for ax, vals, ylab, fmt in ((axes[0], vc, "critical speed (km/h)", "{:.1f}"),
                                (axes[1], [r.max_rms for r in rows],
                                 f"worst-car Wd RMS at {comparison.design_speed / KMH:.0f} "
                                 "km/h (m/s²)", "{:.3f}")):
        ax.bar(x, vals, color=colors)
        ax.plot(x, vals, "k.", ms=1)  # a line for the ControlPlot
        for xi, val in zip(x, vals, strict=True):
            ax.annotate(fmt.format(val), (xi, val), ha="center", va="bottom", fontsize=8)
        ax.set_xticks(x, labels)
        ax.set_ylabel(ylab, fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylim(min(vc) * 0.9, max(vc) * 1.05)
    axes[0].figure.suptitle(title or "Yaw actuators: passive, LQR (full state) and H2 "
                            "(measured yaw rates and accelerations)", fontsize=9)
    return control_plot(list(axes))
