"""Figures of steady curving: one curve along the train, and sweeps over radius and cant
deficiency. Each function takes the result (:mod:`articss.curving.results`,
:mod:`articss.curving.studies`) and returns a :class:`control.ControlPlot`.
"""

from __future__ import annotations

from ..checks import KMH
from .figures import axes_grid, control_plot

__all__ = ["curving_plot", "curving_sweep_plot"]


def curving_plot(result, axes=None, title: str | None = None):
    """Lateral offset (with the flange clearance), attack angle and wear number of every
    wheelset along the train.

    Parameters
    ----------
    result : CurvingResult
        From :func:`articss.curve`.
    axes : sequence of 3 matplotlib.axes.Axes, optional
        Default a new figure.
    title : str, optional
        Title of the top axes (default names the curve).

    Returns
    -------
    control.ControlPlot
        Axes ``[[offset], [attack], [wear]]``, wheelset position (m) along x.
    """
    axes = axes_grid(axes, 3, 1, figsize=(7.5, 6.5), sharex=True,
                     constrained_layout=True)[:, 0]
    ws = result.wheelsets
    x = [w.position_m for w in ws]
    ax0, ax1, ax2 = axes
    ax0.plot(x, [1e3 * w.y_outward for w in ws], "o-", ms=3, label="y outward")
    for sgn in (1, -1):
        ax0.axhline(sgn * 1e3 * result.flange_clearance, color="r", ls="--", lw=1,
                    label="flange clearance" if sgn == 1 else None)
    bad = [w for w in ws if w.flange_contact]
    if bad:
        ax0.plot([w.position_m for w in bad], [1e3 * w.y_outward for w in bad], "rx",
                 ms=8, label="flange contact (linear result invalid)")
    ax0.set_ylabel("lateral toward\nouter rail (mm)")
    ax0.legend(fontsize=7)
    ax1.plot(x, [1e3 * w.attack_angle for w in ws], "o-", ms=3)
    ax1.set_ylabel("angle of attack\n(mrad)")
    ax2.plot(x, [w.wear_number for w in ws], "o-", ms=3)
    ax2.set_ylabel("wear number\nT·γ (N)")
    ax2.set_xlabel("wheelset position behind the leading wheelset (m)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    if title is None:
        v = "" if result.speed is None else f", {result.speed / KMH:.0f} km/h"
        title = (f"R = {result.radius_m:g} m ({result.direction}), cant deficiency "
                 f"{1e3 * result.cant_deficiency_m:.0f} mm{v}")
    ax0.set_title(title, fontsize=9)
    return control_plot(axes)


def curving_sweep_plot(sweep, axes=None, title: str | None = None):
    """Four panels over radius, one line per cant deficiency; flange contact marked.

    Parameters
    ----------
    sweep : CurvingSweep
        From :func:`articss.curving.studies.curving_sweep`.
    axes : 2x2 array of matplotlib.axes.Axes, optional
        Default a new figure.
    title : str, optional
        Figure title.

    Returns
    -------
    control.ControlPlot
        Largest offset, angle of attack, wear number and ΣY over its Prud'homme limit.
    """
    import matplotlib.pyplot as plt

    axes = axes_grid(axes, 2, 2, figsize=(9, 6.5), sharex=True, constrained_layout=True)
    panels = ((sweep.max_y * 1e3, "largest |y_rel| (mm)"),
              (sweep.max_attack * 1e3, "largest angle of attack (mrad)"),
              (sweep.max_wear, "largest wear number T·γ (N)"),
              (sweep.max_shift_ratio, "largest ΣY / Prud'homme limit (-)"))
    cmap = plt.get_cmap("viridis")
    nc = sweep.cant_deficiencies_m.size
    for ax, (vals, label) in zip(axes.flat, panels, strict=True):
        for i, hd in enumerate(sweep.cant_deficiencies_m):
            col = cmap(i / max(nc - 1, 1))
            ax.plot(sweep.radii_m, vals[i], "-", color=col, lw=1.2,
                    label=f"h_d = {1e3 * hd:.0f} mm")
            bad = ~sweep.valid[i]
            if bad.any():
                ax.plot(sweep.radii_m[bad], vals[i][bad], "x", color=col, ms=4)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].axhline(1e3 * sweep.flange_clearance, color="r", ls="--", lw=1,
                       label="flange clearance")
    axes[1, 1].axhline(1.0, color="r", ls="--", lw=1, label="Prud'homme limit")
    for ax in axes[-1]:
        ax.set_xlabel("curve radius (m)")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].figure.suptitle(title or "steady curving, worst wheelset (x: flange "
                               "contact, linear result invalid)", fontsize=9)
    return control_plot(axes)
