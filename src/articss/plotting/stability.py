"""Figures of lateral stability: speed loci, damping over speed, mode shapes, sensitivities,
critical-speed studies and kinematic frequencies.

Every function takes a result (or plain arrays) and returns a :class:`control.ControlPlot`,
as python-control's ``bode_plot`` and ``root_locus_plot`` do; each result's ``.plot()``
calls the function of its type (:meth:`SpeedLocus.plot <articss.stability.locus.SpeedLocus.plot>`
is :func:`speed_locus_plot`). The results are read by their attributes only, so this module
imports nothing from the analyses above it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..checks import KMH
from .figures import axes_grid, control_plot, new_axes

__all__ = ["speed_locus_plot", "damping_plot", "mode_shape_plot", "vertical_mode_plot",
           "tornado_plot", "critical_speed_study_plot", "kinematic_frequency_plot"]

# Marks the branch lines of a speed locus on shared axes (colour of the next locus).
_BRANCH_GID = "articss-speed-locus-branch"

# Vertical marker lines (``marks=``): the first dotted grey, the others dashed black.
_MARK_STYLES = (dict(color="0.5", ls=":", lw=1), dict(color="k", ls="--", lw=0.8))


def speed_locus_plot(locus, k: int | None = 8, label_speeds_kmh=None, ax=None, title=None,
                     xlim=None, ylim=None, **kwargs):
    """Speed locus in the complex plane, drawn by :func:`control.pole_zero_plot`.

    Several loci drawn on one axes (``speed_locus_plot(sl1, ax=ax); speed_locus_plot(sl2,
    ax=ax)``) share it: each takes the next colour, the axis limits grow to hold both, and
    the legend lists the entries of every locus on the axes.

    Parameters
    ----------
    locus : SpeedLocus
        From :func:`articss.stability.locus.speed_locus`.
    k : int or None
        Draw the ``k`` least damped branches (default 8); ``None`` draws all of them.
    label_speeds_kmh : sequence of float, optional
        Speeds (km/h) at which to mark and label each drawn branch; default four speeds
        spread over the range.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    title : str, optional
        Axes title (default the name and speed range; on axes that already have a title,
        the name is appended to it).
    xlim, ylim : (float, float), optional
        Axis limits (1/s, rad/s); default fitted to the drawn branches.
    **kwargs
        python-control's :func:`control.pole_zero_plot` keywords: ``color``,
        ``marker_size``, ``marker_width``, ``rcParams``, ``scaling``, ``grid`` (without
        ``ax``: python-control makes its own axes, e.g. the s-plane grid); ``label``
        (legend entry of the branches, default ``"<name>: <k> branches"``),
        ``legend_loc`` (default ``"upper left"``; False: no legend) and ``show_legend``
        are applied by this function to the legend of all loci on the axes.

    Returns
    -------
    control.ControlPlot
        ``cplt.lines[0, 2]`` are the branch lines; the crossing marker and the speed
        labels are added to ``cplt.axes[0, 0]``; ``cplt.legend`` the axes legend.

    See Also
    --------
    control.pole_zero_plot, control.root_locus_plot
    """
    import control
    import matplotlib.pyplot as plt

    if k is None:
        cols = locus.upper_branches()
    else:
        cols = np.array(locus.least_damped(k).branches, dtype=int)
    loci = locus.eigenvalues[:, cols]
    speeds_kmh = locus.speeds / KMH
    data = control.PoleZeroData(loci[0], np.array([], dtype=complex), gains=locus.speeds,
                                loci=loci, sysname=locus.name, sort_loci=False)
    label = kwargs.pop("label", None)
    legend_loc = kwargs.pop("legend_loc", "upper left")
    show_legend = kwargs.pop("show_legend", None)
    kwargs.setdefault("scaling", "auto")
    shared = ax is not None and len(ax.get_lines()) > 0
    if xlim is None:
        re = loci.real
        span = max(re.max() - re.min(), 1e-3)
        xlim = (re.min() - 0.1 * span, max(re.max(), 0.0) + 0.1 * span)
        if shared:
            xlim = (min(xlim[0], ax.get_xlim()[0]), max(xlim[1], ax.get_xlim()[1]))
    if ylim is None:
        ylim = (0.0, 1.1 * max(loci.imag.max(), 1e-3))
        if shared:
            ylim = (min(ylim[0], ax.get_ylim()[0]), max(ylim[1], ax.get_ylim()[1]))
    old = ax.get_title() if shared else ""
    title = title or (f"{old}; {locus.name}" if old else
                      f"Speed locus, {locus.name}: {speeds_kmh[0]:.0f}-"
                      f"{speeds_kmh[-1]:.0f} km/h")
    if shared and "color" not in kwargs:
        # python-control continues its colour cycle from the axes' last line, which is
        # this function's axis line: continue it from the last locus's branches instead.
        cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        drawn = [ln.get_color() for ln in ax.get_lines() if ln.get_gid() == _BRANCH_GID]
        if drawn and drawn[-1] in cycle:
            kwargs["color"] = cycle[(cycle.index(drawn[-1]) + 1) % len(cycle)]
    own_axes = ax is None and "grid" in kwargs
    if own_axes:
        # python-control makes its axes (e.g. the s-plane grid) and the figure title
        plt.figure()
        kwargs["title"] = title
    elif ax is None:
        # pole_zero_plot would reuse the current figure's single axes: start a new one.
        _, ax = plt.subplots()
    cplt = control.pole_zero_plot(data, ax=ax, xlim=xlim, ylim=ylim, legend_loc=False,
                                  **kwargs)
    axis = cplt.axes[0, 0]
    if not own_axes:  # pole_zero_plot leaves the title to the caller when given axes
        axis.set_title(title, fontsize=10)
    if label_speeds_kmh is None:
        label_speeds_kmh = np.linspace(speeds_kmh[0], speeds_kmh[-1], 4)
    # Labels that would overlap one already placed (closer than ~14 points on the page)
    # are left out; the dot marking the speed is still drawn.
    placed: list = []
    to_pts = axis.transData.transform
    min_sep = 14.0 * axis.figure.dpi / 72.0
    for vk in label_speeds_kmh:
        i = int(np.argmin(np.abs(speeds_kmh - vk)))
        pts = loci[i]
        axis.plot(pts.real, pts.imag, ".", color="0.3", ms=4)
        for p in pts:
            if xlim[0] <= p.real <= xlim[1] and ylim[0] <= p.imag <= ylim[1]:
                xy = to_pts((p.real, p.imag))
                if any(np.hypot(*(xy - q)) < min_sep for q in placed):
                    continue
                placed.append(xy)
                axis.annotate(f"{speeds_kmh[i]:.0f}", (p.real, p.imag), fontsize=7,
                              xytext=(3, 3), textcoords="offset points", color="0.3")
    # One legend entry per locus for its branches (pole_zero_plot labels every line).
    branches = cplt.lines[0, 2]
    for i, line in enumerate(branches):
        line.set_gid(_BRANCH_GID)
        line.set_label((label or f"{locus.name}: {len(cols)} branches") if i == 0
                       else "_nolegend_")
    crit = locus.critical
    if crit is not None:
        # red, or the locus's own colour when it joins others on the axes
        mec = branches[0].get_color() if shared and branches else "red"
        axis.plot([crit.eigenvalue.real], [abs(crit.eigenvalue.imag)], "o", mfc="none",
                  mec=mec, color=mec, ms=10, mew=2,
                  label=f"{locus.name}: critical {crit.speed_kmh:.1f} km/h, "
                        f"{crit.frequency_hz:.3f} Hz")
    if show_legend is not False and legend_loc is not False:
        # Every labelled entry on the axes, so a second locus keeps the first's entries.
        handles, labels = axis.get_legend_handles_labels()
        if handles:
            cplt.legend = axis.legend(handles, labels, loc=legend_loc, fontsize=8)
    axis.axvline(0.0, color="k", lw=0.8)
    axis.set_xlabel("Re(λ) (1/s)")
    axis.set_ylabel("Im(λ) (rad/s)")
    return cplt


def damping_plot(locus, k: int = 4, min_frequency_hz: float = 0.1, axes=None,
                 title: str | None = None):
    """Report-style damping ratio and frequency of the least damped modes versus speed.

    Parameters
    ----------
    locus : SpeedLocus
        From :func:`articss.stability.locus.speed_locus`.
    k : int
        Number of branches.
    min_frequency_hz : float
        See :meth:`SpeedLocus.least_damped <articss.stability.locus.SpeedLocus.least_damped>`
        (Hz).
    axes : sequence of two matplotlib.axes.Axes, optional
        Axes for the damping ratio and the frequency.
    title : str, optional
        Title of the damping axes (default ``"Least damped modes, <name>"``).

    Returns
    -------
    control.ControlPlot
        Axes ``[[damping_ax], [frequency_ax]]``, speed in km/h on the x axes; loci drawn
        on the same axes keep every legend entry (labelled ``"<name>, branch <j>"``).

    See Also
    --------
    control.damp
    """
    ld = locus.least_damped(k, min_frequency_hz)
    axes = axes_grid(axes, 2, 1, figsize=(6.4, 6.0), sharex=True)[:, 0]
    v = ld.speeds_kmh
    for i, j in enumerate(ld.branches):
        axes[0].plot(v, 100 * ld.damping_ratio[:, i], label=f"{locus.name}, branch {j}")
        axes[1].plot(v, ld.frequency_hz[:, i])
    axes[0].axhline(0.0, color="k", lw=0.8)
    crit = locus.critical
    if crit is not None:
        for a in axes:
            a.axvline(crit.speed_kmh, color="red", ls="--", lw=1)
        axes[0].annotate(f"{crit.speed_kmh:.1f} km/h", (crit.speed_kmh, 0.0),
                         xytext=(4, 6), textcoords="offset points", color="red")
    axes[0].set_ylabel("damping ratio (%)")
    axes[1].set_ylabel("frequency (Hz)")
    axes[1].set_xlabel("speed (km/h)")
    axes[0].legend(fontsize=8)
    axes[0].set_title(title or f"Least damped modes, {locus.name}")
    for a in axes:
        a.grid(True, alpha=0.3)
    return control_plot(axes)


def mode_shape_plot(mode, ax=None, consist=None, title=None, *, model=None,
                    trucks: bool = True):
    """Report-style mode shape: Figure 2-12 (lateral) or Figures 3-3..3-5 (vertical).

    A lateral mode draws each lateral displacement (wheelsets, truck frames, joints) at its
    position along the train as ``|x| cos(arg x)`` of the mode normalised to its largest
    element; a vertical mode (``mode.kind == "vertical"``) is drawn by
    :func:`vertical_mode_plot`, which needs the model.

    Parameters
    ----------
    mode : Mode
        From :func:`articss.modes` or a critical-speed result's ``.mode``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    consist : Consist, optional
        Lateral modes: true longitudinal positions (default ``model.consist``); without
        either, elements are drawn by index.
    title : str, optional
        Axes title (default: frequency, damping ratio and largest element).
    model : SecondOrderModel, optional
        The model of the mode (needed for a vertical mode: body positions and rows).
    trucks : bool
        Vertical modes: also mark the truck bounce amplitudes.

    Returns
    -------
    control.ControlPlot
        ``cplt.figure``, ``cplt.axes[0, 0]``, ``cplt.lines``.
    """
    if getattr(mode, "kind", "lateral") == "vertical":
        if model is None:
            raise ValueError("a vertical mode shape needs the model (joint positions)")
        return vertical_mode_plot(model, mode, ax=ax, trucks=trucks, title=title)
    if consist is None and model is not None:
        consist = model.consist
    ax = new_axes(ax, constrained_layout=True)
    groups = {"wheelsets": [], "trucks": [], "joints": []}
    pos = {}
    if consist is not None:
        for t in consist.trucks:
            pos[f"{t.name}.y"] = t.x
            xf, xr = t.wheelset_x
            pos[f"{t.name}.ws1.y"], pos[f"{t.name}.ws2.y"] = xf, xr
        for j in consist.joints:
            pos[f"{j.name}.y"] = j.x
    for k, lab in enumerate(mode.labels):
        if not lab.endswith(".y") or lab.startswith("conv"):
            continue
        val = mode.shape[k]
        y = abs(val) * np.cos(np.angle(val))
        x = pos.get(lab, float(k))
        key = "wheelsets" if ".ws" in lab else ("joints" if lab.startswith("joint") else "trucks")
        groups[key].append((x, y))
    styles = {"wheelsets": dict(marker=".", ls="none", color="0.5"),
              "trucks": dict(marker="s", ls="-", color="C0"),
              "joints": dict(marker="o", ls="--", color="C3", mfc="none")}
    for key, pts in groups.items():
        if pts:
            pts.sort()
            xs, ys = zip(*pts, strict=True)
            ax.plot(xs, ys, label=key, **styles[key])
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("position along the consist, rearward from truck 1 (m)" if consist else
                  "coordinate index")
    ax.set_ylabel("|x| cos(phase) (normalised)")
    ax.set_title(title or f"{mode.frequency_hz:.3f} Hz, damping ratio {mode.damping_ratio:.4f}, "
                 f"largest: {mode.largest_element}")
    ax.legend()
    return control_plot(ax)


def vertical_mode_plot(model, mode, ax=None, *, trucks: bool = True, title=None):
    """Vertical mode shapes as in Figures 3-3..3-5 of the report, one axes per mode.

    Joints are drawn as circles at their positions along the train, car bodies as lines
    between their two joints (conventional bodies as lines between their truck centres);
    trucks, optionally, as squares. Each element is plotted as ``|a| cos(arg a)`` of its
    normalised complex amplitude (the report's convention, largest element at 1).

    Parameters
    ----------
    model : VerticalModel
        The model the modes belong to.
    mode : Mode or sequence of Mode
        From ``articss.modes(model)``; several modes are drawn one above the other.
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        Axes to draw on, one per mode; a new figure (8 x 3 inches per mode) if omitted.
    trucks : bool
        Also mark the truck bounce amplitudes.
    title : str or sequence of str, optional
        Axes title(s), one per mode (default: frequency, damping ratio, largest element).

    Returns
    -------
    control.ControlPlot
        ``cplt.axes[i, 0]`` the axes of mode ``i``.
    """
    single = not isinstance(mode, Sequence)
    shown = [mode] if single else list(mode)
    titles = [title] * len(shown) if title is None or isinstance(title, str) else list(title)
    if len(titles) != len(shown):
        raise ValueError(f"{len(shown)} modes but {len(titles)} titles")
    axes = axes_grid(None if ax is None else np.atleast_1d(ax), len(shown), 1,
                     figsize=(8, 3 * len(shown)), constrained_layout=True)[:, 0]
    c = model.consist
    idx = {lab: i for i, lab in enumerate(model.dof_labels)}
    for ax_i, m, ttl in zip(axes, shown, titles, strict=True):
        shape = np.asarray(m.shape)

        def val(row, shape=shape):
            return float(np.real(np.asarray(row) @ shape))

        for car in c.cars:
            if car.kind == "articulated":
                xs = [c.joint(car.front_joint).x, c.joint(car.rear_joint).x]
            else:
                xs = [car.x_cg - car.s_f, car.x_cg + car.s_r]
            z_cg, pitch = model.outputs.row(f"{car.name}.z"), model.outputs.row(f"{car.name}.pitch")
            ys = [val(z_cg) + dx * val(pitch) for dx in (car.s_f, -car.s_r)]
            ax_i.plot(xs, ys, "-", color="C0", lw=2,
                      label="car bodies" if car is c.cars[0] else "_nolegend_")
        xj = [j.x for j in c.joints]
        yj = [float(np.real(shape[idx[f"{j.name}.z"]])) for j in c.joints]
        ax_i.plot(xj, yj, "o", mfc="white", mec="C0", ms=7, label="joints")
        if trucks:
            xt = [t.x for t in c.trucks]
            yt = [float(np.real(shape[idx[f"{t.name}.z"]])) for t in c.trucks]
            ax_i.plot(xt, yt, "s", color="C1", ms=4, label="trucks")
        ax_i.axhline(0.0, color="0.7", lw=0.8)
        ax_i.set_xlabel("position behind truck 1 (m)")
        ax_i.set_ylabel("|a| cos(phase)")
        ax_i.set_title(ttl or f"{m.frequency_hz:.3f} Hz, zeta = {m.damping_ratio:.3f} "
                       f"(largest: {m.largest})", fontsize=9)
        ax_i.legend(loc="best", fontsize="small")
    return control_plot(axes)


def tornado_plot(result, top: int = 15, ax=None, title: str | None = None):
    """Tornado chart of the critical-speed elasticities, largest on top.

    Parameters
    ----------
    result : SensitivityResult
        From :func:`articss.stability.sensitivity.sensitivities`.
    top : int
        Number of parameters shown (default 15).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    title : str, optional
        Axes title.

    Returns
    -------
    control.ControlPlot
        Bars are in ``cplt.axes[0, 0].patches`` (no lines).
    """
    items = [s for s in result.items if s.elasticity != 0.0][:top]
    ax = new_axes(ax, figsize=(7, 0.35 * max(len(items), 4) + 1.2), constrained_layout=True)
    e = np.array([s.elasticity for s in items])[::-1]
    names = [s.key for s in items][::-1]
    ax.barh(np.arange(len(e)), e, color=np.where(e >= 0, "C2", "C3"))
    ax.set_yticks(np.arange(len(e)), names)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("elasticity (p / V_c) dV_c/dp (-)")
    ax.set_title(title or f"Critical-speed sensitivity at V_c = {result.critical_speed_kmh:.1f}"
                 " km/h")
    ax.grid(True, axis="x", alpha=0.3)
    return control_plot(ax)


def _reference(ax, reference, label):
    if reference is not None:
        rx, rv = reference
        ax.plot(rx, rv, "kx", ms=9, mew=2, label=label)


def _marks(ax, marks):
    for i, (label, x) in enumerate((marks or {}).items()):
        ax.axvline(x, label=label, **_MARK_STYLES[min(i, len(_MARK_STYLES) - 1)])


def critical_speed_study_plot(values, speeds_kmh, xlabel, ax=None, reference=None,
                              logx=False, title=None, *, label: str = "articss",
                              fmt: str = "o-", reference_label: str = "report",
                              marks: Mapping[str, float] | None = None,
                              unstable_at_vmin=None, stable_throughout=None,
                              search_range_kmh=None):
    """Critical speed vs a parameter (report Figures 2-13..2-19, 2-22..2-25).

    Call it again on the same axes (``ax=``) to add another consist's curve.

    Parameters
    ----------
    values : array_like
        Parameter values (x axis, in the unit given by ``xlabel``).
    speeds_kmh : array_like
        Critical speeds (km/h); NaN where stable throughout the searched range.
    xlabel : str
        Axis label with unit.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    reference : tuple of (x, v_kmh), optional
        Published value(s), drawn as crosses.
    logx : bool
        Logarithmic x axis; symmetric-log with a linear zone one decade below the smallest
        positive value if a value is <= 0 (the zero point stays visible).
    title : str, optional
        Axes title.
    label : str
        Legend entry of the curve (default ``"articss"``).
    fmt : str
        matplotlib format of the curve (default ``"o-"``).
    reference_label : str
        Legend entry of ``reference`` (default ``"report"``).
    marks : mapping of str to float, optional
        Labelled vertical lines at parameter values (``{"nominal": 3.92e4}``): the first
        dotted grey, the others dashed black.
    unstable_at_vmin, stable_throughout : array_like of bool, optional
        Points already unstable at the lowest searched speed, and points stable throughout
        (a :class:`~articss.studies.sweeps.StudyTable`'s columns): drawn as ``v`` at the
        lowest and ``^`` at the highest speed of ``search_range_kmh``, off the curve.
    search_range_kmh : (float, float), optional
        The search range (km/h); needed with ``unstable_at_vmin`` or ``stable_throughout``.

    Returns
    -------
    control.ControlPlot
    """
    ax = new_axes(ax, constrained_layout=True)
    x = np.asarray(values, dtype=float)
    v = np.asarray(speeds_kmh, dtype=float)
    flags = [None if f is None else np.asarray(f, dtype=bool)
             for f in (unstable_at_vmin, stable_throughout)]
    if any(f is not None for f in flags) and search_range_kmh is None:
        raise ValueError("unstable_at_vmin and stable_throughout need search_range_kmh")
    if flags[0] is not None:
        v = np.where(flags[0], np.nan, v)  # V_c below the range: a marker, not the curve
    ax.plot(x, v, fmt, label=label)
    _reference(ax, reference, reference_label)
    if logx:
        pos = x[x > 0]
        if np.any(x <= 0) and pos.size:
            ax.set_xscale("symlog", linthresh=float(pos.min()) / 10.0)
        else:
            ax.set_xscale("log")
    _marks(ax, marks)
    if flags[0] is not None and flags[0].any():
        vmin = search_range_kmh[0]
        ax.plot(x[flags[0]], np.full(flags[0].sum(), vmin), "v", color="C3", mfc="none",
                label=f"unstable at {vmin:g} km/h (V_c below)")
    if flags[1] is not None and flags[1].any():
        vmax = search_range_kmh[1]
        ax.plot(x[flags[1]], np.full(flags[1].sum(), vmax), "^", color="C2", mfc="none",
                label=f"stable up to {vmax:g} km/h")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("critical speed (km/h)")
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return control_plot(ax)


def kinematic_frequency_plot(curves, ax=None, *, reference=None,
                             reference_label: str = "report",
                             marks: Mapping[str, float] | None = None, title=None):
    """Kinematic frequency vs speed with conicity as parameter (report Figures 2-10, 2-11).

    Parameters
    ----------
    curves : articss.models.kinematics.KinematicCurves
        From :func:`articss.models.kinematics.kinematic_curves`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    reference : tuple of (v_kmh, f_hz), optional
        Published value(s), drawn as crosses.
    reference_label : str
        Legend entry of ``reference``.
    marks : mapping of str to float, optional
        Labelled vertical lines at speeds (km/h), e.g. ``{"articss V_c": 320.9}``: the first
        dotted grey, the others dashed black.
    title : str, optional
        Axes title (default ``"Kinematic frequency of a free <kind>"``).

    Returns
    -------
    control.ControlPlot
    """
    ax = new_axes(ax, constrained_layout=True)
    for lam, f in zip(curves.conicities, curves.frequencies_hz, strict=True):
        ax.plot(curves.speeds_kmh, f, label=f"conicity {lam:g}")
    _reference(ax, reference, reference_label)
    _marks(ax, marks)
    ax.set_xlabel("forward speed (km/h)")
    ax.set_ylabel("kinematic frequency (Hz)")
    ax.set_title(title or f"Kinematic frequency of a free {curves.kind}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return control_plot(ax)
