"""Figures of nonlinear runs (:class:`articss.nonlinear.results.NonlinearResponse`).

The function reads the response's attributes only (``time``, ``signal()``, ``units``,
``limits``, ``events``, ``status``), so it needs no analysis module; it returns a
``control.ControlPlot`` (:mod:`articss.plotting.figures`).
"""

from __future__ import annotations

import numpy as np

from .figures import control_plot

__all__ = ["plot_response", "default_signals", "plot_safety", "plot_run_safety",
           "plot_bifurcation", "save_bifurcation"]

# axis labels of the units the nonlinear outputs carry
_SCALE = {"m": (1e3, "mm"), "N": (1e-3, "kN"), "N m": (1e-3, "kN m"), "rad": (1e3, "mrad"),
          "m/s^2": (1.0, "m/s²"), "-": (1.0, "-")}


def default_signals(response) -> list[str]:
    """The signals a run is usually looked at by: a floor acceleration, the leading
    wheelset's displacement, its wheels' Y/Q and its sum Y (those the run has).

    Parameters
    ----------
    response : NonlinearResponse
        The run.

    Returns
    -------
    list of str
    """
    labels = list(response.output_labels)
    want = ["car1_floor_y_acc", "truck1_ws1_y_rel", "truck1_ws1_left_y_over_q",
            "truck1_ws1_sum_y_force"]
    out = [s for s in want if s in labels]
    return out or list(response.state_labels[:1])


def plot_response(response, signals=None, ax=None, **kwargs):
    """Signals of a nonlinear run against time, with units, limits and events.

    Each signal gets its own axes (shared time axis), scaled to readable units (mm, kN,
    mrad). A ``Y/Q`` signal is drawn with its right-wheel partner and Nadal's limit; the run's
    events are marked by vertical lines (dashed for a non-terminal one) and named in the
    title.

    Parameters
    ----------
    response : NonlinearResponse
        From :func:`articss.nonlinear.simulate`.
    signals : sequence of str, optional
        Output or state names (default :func:`default_signals`).
    ax : sequence of matplotlib Axes, optional
        One axes per signal.
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    control.ControlPlot
        One axes per signal, a column.
    """
    import matplotlib.pyplot as plt

    names = list(signals) if signals is not None else default_signals(response)
    if not names:
        raise ValueError("plot_response: no signal to plot")
    if ax is None:
        _, axes = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                               figsize=(7, 1.9 * len(names) + 0.6), constrained_layout=True)
        axes = axes[:, 0]
    else:
        axes = np.atleast_1d(np.asarray(ax, dtype=object))
        if axes.size != len(names):
            raise ValueError(f"plot_response: {len(names)} signals need {len(names)} axes, "
                             f"got {axes.size}")
    t = np.asarray(response.time)
    for a, name in zip(axes, names, strict=True):
        key = name.replace(".", "_")
        unit = response.units.get(key, "m" if not key.endswith("_dot") else "m/s")
        scale, shown = _SCALE.get(unit, (1.0, unit))
        a.plot(t, scale * response.signal(key), label=key, **kwargs)
        if key.endswith("left_y_over_q"):
            partner = key.replace("left_y_over_q", "right_y_over_q")
            if partner in response.output_labels:
                a.plot(t, response.signal(partner), label=partner, **kwargs)
            limit = response.limits.get(key)
            if limit is not None:
                a.axhline(limit, color="k", ls=":", lw=1, label=f"Nadal {limit:.2f}")
            a.legend(loc="best", fontsize="small")
        a.set_ylabel(f"{key.rsplit('_', 1)[0] if len(key) > 24 else key}\n[{shown}]",
                     fontsize="small")
        for e in response.events:
            a.axvline(e.time, color="r" if e.terminal else "0.5", ls="-" if e.terminal
                      else "--", lw=0.8)
        a.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    ends = [e for e in response.events if e.terminal]
    title = f"{response.sysname}: {response.status}"
    if ends:
        title += f" at {ends[-1].time:.3f} s ({ends[-1].where})" if ends[-1].where else \
            f" at {ends[-1].time:.3f} s"
    axes[0].set_title(title, fontsize="medium")
    return control_plot(axes)


def plot_safety(safety, ax=None):
    """The 100 m sliding RMS of ΣY of every axle against half the Prud'homme limit.

    Parameters
    ----------
    safety : articss.nonlinear.safety.SafetyResult
        From :func:`articss.nonlinear.running_safety`.
    ax : matplotlib Axes, optional
        Axes to draw into.

    Returns
    -------
    control.ControlPlot
    """
    from .figures import new_axes

    a = new_axes(ax)
    t = np.asarray(safety.time)
    for axle, rms in zip(safety.axles, safety.sigma_y_rms, strict=True):
        a.plot(t, 1e-3 * rms, lw=0.8, label=axle.wheelset)
    lim = min(x.sigma_y_rms_limit for x in safety.axles)
    a.axhline(1e-3 * lim, color="k", ls=":", lw=1,
              label=f"(10 + P/3)/2 = {1e-3 * lim:.1f} kN")
    a.set_xlabel("time [s]")
    a.set_ylabel(f"ΣY RMS over {safety.window_m:g} m [kN]", fontsize="small")
    verdict = {True: "stable", False: "NOT stable", None: "no verdict (window not full)"}
    a.set_title(f"EN 14363 stability criterion: {verdict[safety.stable]}", fontsize="medium")
    if len(safety.axles) <= 8:
        a.legend(loc="best", fontsize="x-small")
    a.grid(True, alpha=0.3)
    return control_plot([a])


def plot_run_safety(response, safety, signals=None, path=None):
    """A run's signals (:func:`plot_response`) above its stability criterion
    (:func:`plot_safety`), on one figure.

    Parameters
    ----------
    response : NonlinearResponse
        The run.
    safety : articss.nonlinear.safety.SafetyResult
        Its running safety.
    signals : sequence of str, optional
        As :func:`plot_response`.
    path : str or path-like, optional
        Write the figure there and close it (the command line's ``--plot``).

    Returns
    -------
    control.ControlPlot
        All axes, a column.
    """
    import matplotlib.pyplot as plt

    names = list(signals) if signals is not None else default_signals(response)
    _, axes = plt.subplots(len(names) + 1, 1, squeeze=False,
                             figsize=(7, 1.9 * (len(names) + 1) + 0.6),
                             constrained_layout=True)
    axes = axes[:, 0]
    for a in axes[1:]:
        a.sharex(axes[0])
    plot_response(response, signals=names, ax=axes[:-1])
    plot_safety(safety, ax=axes[-1])
    cp = control_plot(list(axes))
    if path is not None:
        cp.figure.savefig(path)
        plt.close(cp.figure)
    return cp


def plot_bifurcation(result, ax=None):
    """Limit-cycle amplitude against speed: the stable branch, the ramp-down's envelope, the
    linear, quasi-linear and nonlinear critical speeds.

    Parameters
    ----------
    result : articss.nonlinear.bifurcation.BifurcationResult
        From :func:`articss.nonlinear.bifurcation`.
    ax : matplotlib Axes, optional
        Axes to draw into.

    Returns
    -------
    control.ControlPlot
    """
    from .figures import new_axes

    a = new_axes(ax)
    kmh = 3.6
    ramp = result.ramp
    if ramp.envelope.size:
        a.plot(kmh * ramp.speed_profile, 1e3 * ramp.envelope, color="0.6", lw=0.8,
               label=f"ramp-down envelope ({ramp.ramp.decel:g} m/s²)")
    alive = [p for p in result.branch if p.alive]
    if alive:
        a.plot([kmh * p.speed for p in alive], [1e3 * p.amplitude for p in alive], "o-",
               color="C0", label="stable limit cycle (long runs)")
    dead = [p for p in result.branch if not p.alive and np.isfinite(p.amplitude)]
    if dead:
        a.plot([kmh * p.speed for p in dead], [1e3 * p.amplitude for p in dead], "x",
               color="C3", label="cycle decays")
    orbits = [o for o in result.orbits if o.converged]
    if orbits:
        a.plot([kmh * o.speed for o in orbits], [1e3 * o.amplitude for o in orbits], "-",
               color="C2", lw=0.8)
        for flag, style, name in ((True, "s", "stable"), (False, "D", "unstable"),
                                  (None, "^", "undecided")):
            pts = [o for o in orbits if o.stable is flag]
            if pts:
                a.plot([kmh * o.speed for o in pts], [1e3 * o.amplitude for o in pts], style,
                       color="C2", mfc="C2" if flag else "none",
                       label=f"shooting, {name} (Floquet)")
    if result.linear.found:
        a.axvline(kmh * result.linear.speed, color="k", ls="--", lw=1,
                  label=f"linear critical {kmh * result.linear.speed:.1f} km/h")
    vq = getattr(result, "quasi_linear_critical_speed", float("nan"))
    if np.isfinite(vq):
        a.axvline(kmh * vq, color="C4", ls="-.", lw=1,
                  label=f"quasi-linear estimate {kmh * vq:.1f} km/h")
    if ramp.found:
        a.axvline(kmh * ramp.speed, color="C1", ls=":", lw=1.2,
                  label=f"nonlinear critical (ramp) {kmh * ramp.speed:.1f} km/h")
    a.set_xlabel("speed [km/h]")
    a.set_ylabel("leading wheelset amplitude [mm]")
    a.set_title("Limit cycles" + ("" if orbits else " (unstable branch not computed)"),
                fontsize="medium")
    a.legend(loc="best", fontsize="small")
    a.grid(True, alpha=0.3)
    return control_plot([a])


def save_bifurcation(result, path) -> None:
    """Draw :func:`plot_bifurcation` on a new figure, write it to ``path`` and close it.

    Parameters
    ----------
    result : articss.nonlinear.bifurcation.BifurcationResult
    path : str or path-like
        File (png, pdf, svg).
    """
    import matplotlib.pyplot as plt

    cp = plot_bifurcation(result)
    cp.figure.savefig(path)
    plt.close(cp.figure)


def plot_nonlinear_designs(result, title=None):
    """Linear designs on the nonlinear plant: critical speeds and ride, linear beside
    nonlinear (two bar panels).

    Parameters
    ----------
    result : articss.design.nonlinear_plant.NonlinearDesigns
        From :func:`articss.design.nonlinear_designs`.
    title : str, optional
        Figure title.

    Returns
    -------
    control.ControlPlot
        Missing values (not found, not computed, unstable) are drawn as no bar and named in
        the bar's label.
    """
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    labels = [r.label for r in result.rows]
    x = np.arange(len(labels))

    def bars(ax, values, dx, name, color):
        vals = [np.nan if v is None else float(v) for v in values]
        ax.bar(x + dx, np.nan_to_num(vals, nan=0.0), 0.38, label=name, color=color)
        for k, v in enumerate(vals):
            if not np.isfinite(v):
                ax.text(x[k] + dx, 0.0, "n/a", ha="center", va="bottom", fontsize="small")

    bars(a1, [r.linear_critical_kmh for r in result.rows], -0.2,
         "linear (design model, constant conicity)", "C0")
    bars(a1, [r.nonlinear_critical_kmh for r in result.rows], 0.2,
         "nonlinear (ramp-down, table)", "C1")
    a1.set_ylabel("critical speed [km/h]")
    bars(a2, [r.ride_linear_rms for r in result.rows], -0.2, "linearised plant", "C0")
    bars(a2, [r.ride_nonlinear_rms for r in result.rows], 0.2,
         f"nonlinear, |u| <= {result.u_max:g} N m", "C1")
    a2.set_ylabel(f"worst-car floor lat. acc. RMS [m/s²], {result.ride_speed * 3.6:.0f} km/h")
    for a in (a1, a2):
        a.set_xticks(x, labels)
        a.set_xlabel("design")
        # headroom above the tallest bar, so that the legend hides none
        a.set_ylim(0.0, 1.3 * max(a.get_ylim()[1], 1e-12))
        a.legend(fontsize="small", loc="upper center", ncols=1)
        a.grid(True, axis="y", alpha=0.3)
    if title:
        fig.suptitle(title)
    return control_plot([a1, a2])
