"""Figures of steady curving: one curve along the train, and sweeps over radius and cant
deficiency. Each function takes the result (:mod:`articss.curving.results`,
:mod:`articss.curving.studies`) and returns a :class:`control.ControlPlot`.
"""

from __future__ import annotations

from ..checks import KMH
from .figures import axes_grid, control_plot

__all__ = ["curving_plot", "curving_sweep_plot", "contact_curving_plot"]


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
        Largest offset, angle of attack, wear number (a contact sweep: the largest wheel
        ``Y/Q`` with Nadal's and EN 14363's limits) and ΣY over its Prud'homme limit.
    """
    import matplotlib.pyplot as plt

    axes = axes_grid(axes, 2, 2, figsize=(9, 6.5), sharex=True, constrained_layout=True)
    contact = getattr(sweep, "model", "linear") == "contact"
    third = ((sweep.max_y_over_q, "largest wheel Y/Q (-)") if contact else
             (sweep.max_wear, "largest wear number T·γ (N)"))
    panels = ((sweep.max_y * 1e3, "largest |y_rel| (mm)"),
              (sweep.max_attack * 1e3, "largest angle of attack (mrad)"), third,
              (sweep.max_shift_ratio, "largest ΣY / Prud'homme limit (-)"))
    cmap = plt.get_cmap("viridis")
    nc = sweep.cant_deficiencies_m.size
    for ax, (vals, label) in zip(axes.flat, panels, strict=True):
        for i, hd in enumerate(sweep.cant_deficiencies_m):
            col = cmap(i / max(nc - 1, 1))
            ax.plot(sweep.radii_m, vals[i], "-", color=col, lw=1.2,
                    label=f"h_d = {1e3 * hd:.0f} mm")
            bad = (sweep.flange_contact[i] & sweep.valid[i]) if contact else ~sweep.valid[i]
            if bad.any():
                ax.plot(sweep.radii_m[bad], vals[i][bad], "s" if contact else "x",
                        color=col, ms=4, mfc="none")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].axhline(1e3 * sweep.flange_clearance, color="r", ls="--", lw=1,
                       label="flange contact" if contact else "flange clearance")
    axes[1, 1].axhline(1.0, color="r", ls="--", lw=1, label="Prud'homme limit")
    if contact:
        axes[1, 0].axhline(sweep.nadal_limit, color="r", ls="--", lw=1,
                           label=f"Nadal {sweep.nadal_limit:.2f}")
        lim = sweep.y_over_q_limit
        axes[1, 0].axhline(lim, color="m", ls=":", lw=1, label=f"EN 14363 {lim:g}")
        axes[1, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("curve radius (m)")
        if contact:
            ax.set_xscale("log")
    axes[0, 0].legend(fontsize=7)
    default = (f"steady curving on {sweep.contact}, worst wheelset (squares: two-point "
               "flange contact)" if contact else
               "steady curving, worst wheelset (x: flange contact, linear result invalid)")
    axes[0, 0].figure.suptitle(title or default, fontsize=9)
    return control_plot(axes)


def contact_curving_plot(result, axes=None, title: str | None = None):
    """Curving on the contact table along the train: offset (with the flange onset), angle of
    attack, every wheel's ``Y/Q`` against Nadal's and EN 14363's limits, ΣY over its
    Prud'homme limit.

    Parameters
    ----------
    result : ContactCurvingResult
        From :func:`articss.curving.curve_contact`.
    axes : 2x2 array of matplotlib.axes.Axes, optional
        Default a new figure.
    title : str, optional
        Figure title (default names the curve and the contact).

    Returns
    -------
    control.ControlPlot
        Axes ``[[offset, attack], [Y/Q, ΣY ratio]]``, wheelset position (m) along x; for a
        result without equilibrium the reason is written in the first axes.
    """
    axes = axes_grid(axes, 2, 2, figsize=(9, 6.5), sharex=True, constrained_layout=True)
    limit = result.y_over_q_limit
    ws = result.wheelsets
    x = [w.position_m for w in ws]
    (ax0, ax1), (ax2, ax3) = axes
    if title is None:
        v = "" if result.speed is None else f", {result.speed / KMH:.0f} km/h"
        title = (f"{result.contact or 'contact table'}: R = {result.radius_m:g} m "
                 f"({result.direction}), cant deficiency "
                 f"{1e3 * result.cant_deficiency_m:.0f} mm{v}, {result.law}, "
                 f"mu = {result.mu:g}")
    ax0.figure.suptitle(title, fontsize=9)
    if not result.equilibrium:
        ax0.text(0.02, 0.5, result.reason or "no equilibrium", transform=ax0.transAxes,
                 fontsize=8, color="r", wrap=True)
        return control_plot(axes)
    ax0.plot(x, [1e3 * w.y_outward for w in ws], "o-", ms=3, label="y outward")
    onset = result.flange_clearance
    if onset is not None:
        ax0.axhline(1e3 * onset, color="r", ls="--", lw=1, label="flange contact")
    flanged = [w for w in ws if w.flange_contact]
    if flanged:
        ax0.plot([w.position_m for w in flanged], [1e3 * w.y_outward for w in flanged], "rs",
                 ms=6, mfc="none", label="two-point (flange) contact")
    ax0.set_ylabel("lateral toward\nouter rail (mm)")
    ax0.legend(fontsize=7)
    ax1.plot(x, [1e3 * w.attack_angle for w in ws], "o-", ms=3)
    ax1.set_ylabel("angle of attack (mrad)")
    for outer, style, lab in ((True, "o-", "outer wheel"), (False, "s--", "inner wheel")):
        ax2.plot(x, [next(wh.y_over_q for wh in w.wheels if wh.outer == outer) for w in ws],
                 style, ms=3, label=lab)
    nadal = min(wh.nadal_limit for w in ws for wh in w.wheels)
    ax2.axhline(nadal, color="r", ls="--", lw=1, label=f"Nadal {nadal:.2f}")
    ax2.axhline(limit, color="m", ls=":", lw=1, label=f"EN 14363 {limit:g}")
    ax2.set_ylabel("Y/Q (-)")
    ax2.legend(fontsize=7)
    ax3.plot(x, [abs(w.track_shift_force) / w.prudhomme_limit for w in ws], "o-", ms=3)
    ax3.axhline(1.0, color="r", ls="--", lw=1, label="Prud'homme 10 + P/3 kN")
    ax3.set_ylabel("|ΣY| / Prud'homme limit (-)")
    ax3.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("wheelset position behind the leading wheelset (m)")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    return control_plot(axes)
