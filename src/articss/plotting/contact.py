"""Figures of the wheel–rail contact (:mod:`articss.contact`): contact points on the
profiles, the rolling-radius difference, the equivalent conicity.

Each function takes a result of :mod:`articss.contact` and returns a ``control.ControlPlot``
(:mod:`articss.plotting.figures`); axes carry labels with units.
"""

from __future__ import annotations

import math

from .figures import axes_grid, control_plot

__all__ = ["contact_table_plot", "conicity_plot"]


def _rotate(u, z, angle):
    c, s = math.cos(angle), math.sin(angle)
    return c * u - s * z, s * u + c * z


def contact_table_plot(table, y_show_mm=None, ax=None):
    """Left wheel on its rail at a few displacements, and delta_r against y.

    Parameters
    ----------
    table : ContactTable
        From :func:`articss.contact.contact_geometry`.
    y_show_mm : sequence of float, optional
        Displacements drawn (default: 0, half the flange play and the flange contact, or
        0, 3 and 6 mm when there is no flange contact in the table).
    ax : sequence of two matplotlib Axes, optional
        (profiles, delta_r) axes to draw into.

    Returns
    -------
    control.ControlPlot
        Left: the rail (track axes, mm from the track centre) and the wheel drawn at each
        displacement, contact points marked. Right: ``delta_r`` (mm) against ``y`` (mm),
        jumps and flange contact marked.
    """
    axes = axes_grid(ax, 1, 2, figsize=(11, 4.2))[0]
    a0, a1 = axes[0], axes[1]
    fc = table.flange_contact_l_mm
    if y_show_mm is None:
        y_show_mm = (0.0, 0.5 * fc, fc) if fc else (0.0, 3.0, 6.0)
    y_show_mm = [y for y in y_show_mm if table.y_mm[0] <= y <= table.y_mm[-1]]
    rail, wheel = table.profiles["rail_l"], table.profiles["wheel_l"]
    t = table.placement["rail_l"]
    U, Z = _rotate(rail.y_mm, rail.z_mm, t["angle_rad"])
    U, Z = U + t["dU_mm"], Z + t["dZ_mm"]
    keep = Z > Z.max() - 30
    a0.plot(U[keep], Z[keep], color="0.3", lw=1.5, label=f"rail {rail.name}")
    origin = table.placement["wheel_origin_mm"]
    colors = ["C0", "C1", "C3", "C2", "C4"]
    for y, col in zip(y_show_mm, colors[:len(y_show_mm)], strict=True):
        p = table.at(y)
        keep_w = wheel.z_mm > wheel.z_mm.min() - 1
        _, z_rail = _rotate(p["rail_y_l"], p["rail_z_l"], t["angle_rad"])
        lift = p["wheel_z_l"] - (z_rail + t["dZ_mm"])
        a0.plot(origin + y + wheel.y_mm[keep_w], wheel.z_mm[keep_w] - lift, color=col, lw=1,
                label=f"y = {y:.2f} mm")
        a0.plot(p["contact_y_track_l"], p["wheel_z_l"] - lift, "o", color=col, ms=5)
    a0.set_xlabel("lateral position from the track centre (mm)")
    a0.set_ylabel("height above the rail top (mm)")
    a0.set_title(f"left wheel {wheel.name} on {rail.name}")
    a0.set_ylim(-32, 8)
    a0.legend(fontsize=8, loc="lower left")
    a1.plot(table.y_mm, table.delta_r_mm, color="C0", lw=1.2, label="delta r")
    for yj in table.jumps_mm:
        a1.axvline(yj, color="0.6", lw=0.6, ls=":")
    for v, sgn in ((table.flange_contact_l_mm, 1), (table.flange_contact_r_mm, -1)):
        if v is not None:
            a1.axvline(sgn * v, color="C3", lw=0.8, ls="--")
    a1.axhline(0, color="0.8", lw=0.5)
    a1.set_xlabel("lateral displacement y (mm)")
    a1.set_ylabel("rolling-radius difference r_l - r_r (mm)")
    a1.set_title("delta r (dotted: jumps, dashed: flange contact)")
    a0.figure.tight_layout()
    return control_plot(list(axes))


def conicity_plot(result, ax=None, reference=None):
    """Equivalent conicity against amplitude, optionally with an EN 15302 reference case.

    Parameters
    ----------
    result : ConicityResult
        From :func:`articss.contact.equivalent_conicity`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    reference : EN15302Case, optional
        Reference conicity and tolerance band drawn behind the result.

    Returns
    -------
    control.ControlPlot
        ``tan(gamma_e)`` (-) against amplitude (mm).
    """
    a = axes_grid(None if ax is None else [ax], 1, 1, figsize=(6, 4))[0, 0]
    if reference is not None:
        a.fill_between(reference.amplitude_mm, reference.lower, reference.upper, color="0.85",
                       label=f"EN 15302 {reference.name} tolerance")
        a.plot(reference.amplitude_mm, reference.tan_gamma_e, color="0.4", lw=1,
               label=f"EN 15302 {reference.name} reference")
    a.plot(result.amplitude_mm, result.tan_gamma_e, "-", color="C0", lw=1.5,
           label=f"articss ({result.method})")
    a.set_xlabel("amplitude y (mm)")
    a.set_ylabel("equivalent conicity tan(gamma_e) (-)")
    a.set_ylim(bottom=0)
    a.legend(fontsize=8)
    a.figure.tight_layout()
    return control_plot(a)
