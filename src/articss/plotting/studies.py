"""Figures of design studies: arrangements of vehicles and couplers, coupler sweeps, and
two-criterion trade-offs with their Pareto front.

Each function takes the result (a :class:`~articss.studies.sweeps.StudyTable` or a
:class:`~articss.studies.tradeoff.Tradeoff`) and returns a :class:`control.ControlPlot`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..parameters import SECTION_SPEC, SPEC
from .figures import control_plot, new_axes

__all__ = ["arrangement_plot", "coupler_sweep_plot", "tradeoff_plot"]

#: Marker of each coupler model in :func:`arrangement_plot` (others cycle through the rest).
_MARKERS = {"none": "*", "baseline": "o", "free": "s", "pinned": "D", "buffered": "^"}


def arrangement_plot(table, ax=None, reference: float | None = None,
                     title: str = "Critical speed per arrangement"):
    """Critical speed per arrangement, marker per coupler model, colour per mode location.

    Parameters
    ----------
    table : StudyTable
        From :func:`articss.studies.arrangement.arrangement_study`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default a new figure).
    reference : float, optional
        A speed (km/h) drawn as a dashed vertical line, e.g. the pure articulated set's
        critical speed; default none.
    title : str
        Axes title.

    Returns
    -------
    control.ControlPlot
        One axes: arrangements down the side (front of the train on the left of each name),
        critical speed (km/h) along; a point stable throughout is drawn at ``vmax_kmh`` as
        ``>``, one already unstable at ``vmin_kmh`` at ``vmin_kmh`` as ``<``.
    """
    import matplotlib
    from matplotlib.lines import Line2D

    n_rows = len(table)
    names = list(dict.fromkeys(str(a) for a in table["arrangement"]))
    couplers = list(dict.fromkeys(str(c) for c in table["coupler"]))
    real = [c for c in couplers if c != "none"]
    ax = new_axes(ax, figsize=(8, 1.2 + 0.45 * len(names)))
    parts = [p for p in dict.fromkeys(str(p) for p in table["critical_part"]) if p]
    cmap = matplotlib.colormaps["tab10"]
    colour = {p: cmap(i % 10) for i, p in enumerate(sorted(parts))}
    spare = iter("vpXhP<>")
    markers = {c: _MARKERS.get(c) or next(spare, "o") for c in couplers}
    # Couplers side by side within an arrangement's row.
    width = 0.6
    offs = {c: (i - (len(real) - 1) / 2) * width / max(len(real), 1) for i, c in
            enumerate(real)}
    offs["none"] = 0.0
    for i in range(n_rows):
        y = names.index(str(table["arrangement"][i])) + offs[str(table["coupler"][i])]
        outcome = str(table["outcome"][i])
        v = table["critical_speed_kmh"][i]
        mk = markers[str(table["coupler"][i])]
        if outcome == "stable":
            v, mk = table["vmax_kmh"][i], ">"
        elif outcome == "unstable_at_vmin":
            v, mk = table["vmin_kmh"][i], "<"
        c = colour.get(str(table["critical_part"][i]), "0.5")
        ax.plot([v], [y], marker=mk, linestyle="none", color=c, markersize=8,
                markeredgecolor="k", markeredgewidth=0.5)
    if reference is not None:
        ax.axvline(reference, color="0.4", linestyle="--", linewidth=1)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names)
    ax.set_ylim(len(names) - 0.5, -0.5)  # first arrangement on top
    ax.set_xlabel("critical speed (km/h)")
    ax.set_ylabel("arrangement (front + ... + rear; C = conventional)")
    ax.grid(True, axis="x", alpha=0.3)
    handles = [Line2D([], [], marker=markers[c], linestyle="none", color="w",
                      markeredgecolor="k", label=f"coupler: {c}") for c in couplers]
    first = ax.legend(handles=handles, fontsize="small", loc="upper left",
                      bbox_to_anchor=(1.01, 1.0), title="marker", title_fontsize="small")
    ax.add_artist(first)
    patches = [Line2D([], [], marker="o", linestyle="none", color=colour[p], label=p)
               for p in sorted(parts)]
    ax.legend(handles=patches, fontsize="small", loc="lower left", bbox_to_anchor=(1.01, 0.0),
              title="critical mode (largest element)", title_fontsize="small")
    ax.set_title(title, fontsize=10)
    return control_plot(ax)


def coupler_sweep_plot(table, marks: Mapping[str, float] | None = None, ax=None,
                       title: str | None = None):
    """Critical speed against one coupler parameter (a :func:`articss.studies.sweep` table).

    Parameters
    ----------
    table : StudyTable
        A one-key sweep, e.g. ``studies.sweep("coupler.k_y", values, blocks=[...])``.
    marks : Mapping of str -> float, optional
        Named values drawn as labelled vertical lines (e.g. ``{"baseline": 5e5,
        "pinned": 5e7}``), in the unit of the key; default none.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default a new figure).
    title : str, optional
        Axes title.

    Returns
    -------
    control.ControlPlot
        One axes: the key on a logarithmic axis (its SI unit), critical speed (km/h); the
        value at zero (no element), which a logarithmic axis cannot show, as a dotted
        horizontal line; points stable throughout are left out.

    Raises
    ------
    ValueError
        ``table`` sweeps more than one key.
    """
    if len(table.keys) != 1:
        raise ValueError(f"coupler_sweep_plot needs a one-key sweep, got keys {table.keys}")
    key = table.keys[0]
    section, _, name = key.rpartition(".")
    unit = (SECTION_SPEC.get(section, {}).get(name) or SPEC.get(name) or ("",))[0]
    x = np.asarray(table[key], float)
    v = np.asarray(table["critical_speed_kmh"], float)
    ax = new_axes(ax)
    pos = x > 0
    ax.semilogx(x[pos], v[pos], "o-", color="C0", label="critical speed")
    if np.any(~pos) and np.isfinite(v[~pos][0]):
        ax.axhline(v[~pos][0], color="C0", linestyle=":", label=f"{name} = 0")
    for label, value in (marks or {}).items():
        if value > 0:
            ax.axvline(value, color="0.5", linestyle="--", linewidth=1)
            ax.annotate(label, (value, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -12), textcoords="offset points", fontsize="small",
                        color="0.3")
    ax.set_xlabel(f"{key} ({unit})" if unit else key)
    ax.set_ylabel("critical speed (km/h)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    if title:
        ax.set_title(title, fontsize=10)
    return control_plot(ax)


def tradeoff_plot(tradeoff, ax=None, title: str | None = None):
    """Both criteria of every grid point, the Pareto front and the nominal point.

    One line per value of the second parameter (the first varies along each line), the
    minimised criterion along x and the maximised one along y; invalid points (e.g. flange
    contact) crossed; the front as red stars, the nominal design as a black square.

    Parameters
    ----------
    tradeoff : Tradeoff
        From :func:`articss.curving.studies.curving_tradeoff`,
        :func:`articss.design.lateral_ride.lateral_ride_tradeoff` or built directly
        (:class:`articss.studies.tradeoff.Tradeoff`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default a new figure).
    title : str, optional
        Axes title (default the trade-off's ``title``).

    Returns
    -------
    control.ControlPlot
    """
    import matplotlib.pyplot as plt

    ax = new_axes(ax, figsize=(7.0, 4.6), constrained_layout=True)
    hi, lo = tradeoff.criteria
    (ylabel, yscale), (xlabel, xscale) = (tradeoff.labels.get(c, (c, 1.0)) for c in (hi, lo))
    x = np.asarray(tradeoff.data[lo]) * xscale
    y = np.asarray(tradeoff.data[hi]) * yscale
    valid = np.asarray(tradeoff.valid, dtype=bool)
    name, unit = tradeoff.parameters[1], tradeoff.units[1]
    values = tradeoff.values[1]
    # the darker end of viridis only: its yellow end is invisible on white
    cmap = plt.get_cmap("viridis")
    n = len(values)
    for j in range(n):
        ax.plot(x[:, j], y[:, j], "o-", color=cmap(0.8 * j / max(n - 1, 1)), ms=5, lw=1.6,
                zorder=3, label=f"{name} = {values[j]:.3g} {unit}")
        bad = ~valid[:, j] & np.isfinite(x[:, j])
        if bad.any():
            ax.plot(x[bad, j], y[bad, j], "kx", ms=7)
    front = tradeoff.pareto
    # on top, dashed: the front often runs along a line of the grid, which shows through
    ax.plot([x[ij] for ij in front], [y[ij] for ij in front], "r*--", ms=11, lw=1.2,
            alpha=0.8, zorder=4, label=f"Pareto front ({len(front)} of {x.size})")
    nom = tradeoff.nominal
    ax.plot([nom[lo] * xscale], [nom[hi] * yscale], "ks", ms=8, mfc="none", mew=2,
            label="nominal")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title or tradeoff.title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    return control_plot(ax)
