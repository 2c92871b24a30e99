"""Figures of the forced response and ride: Bode plots with the wheelbase dropouts, transfer
functions, track and response PSDs, RMS along the consist, one-third octaves against an ISO
boundary, and time histories (report Figures 3-6..3-25 and the discrete irregularities).

Every function takes results (or plain arrays) and returns a :class:`control.ControlPlot`;
the report (:mod:`articss.report.vertical`) draws its figures with them, so a script draws
exactly the report's figure from the same results. Units follow the output names
(``carK.z`` m, ``carK.pitch`` rad, ``..._acc`` per s²); ``g=`` shows linear accelerations in
g instead of m/s².
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..checks import KMH
from .figures import axes_grid, control_plot, new_axes

__all__ = ["dropout_bode_plot", "transfer_function_plot", "track_psd_plot",
           "response_psd_plot", "consist_rms_plot", "third_octave_plot",
           "discrete_response_plot"]

_ANGLES = ("pitch", "yaw", "roll")


def _unit(name: str, g: float | None = None) -> tuple[str, float]:
    """Unit of an output (from its name) and the SI value of that unit (the divisor).

    ``carK.z`` -> m, ``carK.pitch`` -> rad, ``..._vel`` per s, ``..._acc`` per s²; with
    ``g``, linear accelerations in g (divisor ``g``)."""
    base = "rad" if any(a in name for a in _ANGLES) else "m"
    if name.endswith("_acc"):
        if base == "m" and g is not None:
            return "g", g
        return f"{base}/s²", 1.0
    if name.endswith("_vel"):
        return f"{base}/s", 1.0
    return base, 1.0


def _squared(unit: str) -> str:
    return f"({unit})²" if "/" in unit else f"{unit}²"


def _as_list(obj) -> list:
    return list(obj) if isinstance(obj, (list, tuple)) else [obj]


def _finish(ax, xlabel: str, ylabel: str, title: str | None, which: str = "both"):
    """The report's frame of a ride figure: labels, title, grid and a small legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, which=which, alpha=0.3)
    ax.legend(fontsize="small")
    return control_plot(ax)


def dropout_bode_plot(result, title: str | None = None, **kwargs):
    """Bode plot of a :class:`~articss.ride.dropouts.DropoutResponse` with its dropouts.

    The exact-delay response and the Padé one are drawn by :func:`control.bode_plot`; the
    analytic dropout frequencies (eq. 3-28/3-29) are dotted red lines and the dropouts
    found in the exact response black triangles, on the magnitude axes of each output.

    Parameters
    ----------
    result : DropoutResponse
        From :func:`articss.ride.dropouts.dropout_response`.
    title : str, optional
        Figure title (default ``"Vertical response at <V> km/h"``).
    **kwargs
        Passed to :func:`control.bode_plot` (``dB`` and ``Hz`` default True).

    Returns
    -------
    control.ControlPlot
        ``cplt.axes[2 i, 0]`` the magnitude axes of output ``i``.
    """
    import control

    names = list(result.outputs)
    systems, labels = [result.exact], ["exact delays"]
    if result.pade is not None:
        systems.append(result.pade)
        labels.append(f"Padé {result.order} per gap")
    kwargs.setdefault("Hz", True)
    kwargs.setdefault("dB", True)
    # No label= here: control 0.10.2 mis-indexes per-system labels for one-input,
    # several-output systems (IndexError); the lines are labelled afterwards instead.
    cplt = control.bode_plot(systems, title=title or f"Vertical response at "
                                                     f"{result.speed / KMH:.0f} km/h", **kwargs)
    for lines in cplt.lines.flat:
        for line, lab in zip(lines, labels, strict=False):
            line.set_label(lab)
    mag_axes = cplt.axes[0::2, 0] if cplt.axes.shape[0] == 2 * len(names) else cplt.axes[:, 0]
    for i, name in enumerate(names):
        ax = mag_axes[min(i, len(mag_axes) - 1)]
        for k, x in enumerate(result.analytic_hz.get(name, ())):
            ax.axvline(x, color="red", ls=":", lw=1,
                       label="eq. 3-28/3-29" if k == 0 else None)
        for d in result.detected.get(name, ()):
            ax.plot([d.frequency_hz], [20 * np.log10(max(d.magnitude, 1e-300))], "v",
                    color="k", ms=5, label=None)
        ax.legend(fontsize=7, loc="lower left")
    return cplt


def transfer_function_plot(frd, ax=None, *, db: bool = False, labels=None,
                           ylabel: str | None = None, title: str | None = None):
    """Magnitudes of ``FrequencyResponseData`` over frequency (Figures 3-6..3-13 style).

    Parameters
    ----------
    frd : control.FrequencyResponseData or sequence of them
        From ``VerticalModel.frequency_response`` (one input); several (e.g. one per
        speed) are drawn on the same axes, one line per output each.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    db : bool
        Magnitude in dB instead of a logarithmic axis.
    labels : sequence of str, optional
        Legend entries, one per line in drawing order (default the output signal names).
    ylabel : str, optional
        y-axis label (default ``"|H|"`` or ``"|H| (dB)"``).
    title : str, optional
        Axes title.

    Returns
    -------
    control.ControlPlot
    """
    ax = new_axes(ax, figsize=(7.5, 4.2), constrained_layout=True)
    drawn = []
    for data in _as_list(frd):
        f = np.asarray(data.omega) / (2 * np.pi)
        for i, name in enumerate(data.output_labels):
            mag = np.abs(data.frdata[i, 0])
            if db:
                drawn += ax.plot(f, 20 * np.log10(np.maximum(mag, 1e-300)), label=name)
            else:
                drawn += ax.semilogy(f, mag, label=name)
    if labels is not None:
        if len(labels) != len(drawn):
            raise ValueError(f"{len(drawn)} lines but {len(labels)} labels")
        for line, lab in zip(drawn, labels, strict=True):
            line.set_label(lab)
    return _finish(ax, "frequency (Hz)", ylabel or ("|H| (dB)" if db else "|H|"), title)


def track_psd_plot(spectrum, speed: float, frequencies_hz, ax=None, title: str | None = None):
    """Temporal PSD of a track spectrum at a speed (report Figure 3-14).

    Parameters
    ----------
    spectrum : TrackSpectrum
        From :func:`articss.ride.track.track_spectrum`.
    speed : float
        Forward speed (m/s).
    frequencies_hz : array_like
        Frequencies (Hz), > 0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    title : str, optional
        Axes title (default the spectrum's name and the speed).

    Returns
    -------
    control.ControlPlot
    """
    f = np.asarray(frequencies_hz, dtype=float)
    ax = new_axes(ax, figsize=(7, 4), constrained_layout=True)
    ax.loglog(f, spectrum.temporal_hz(f, speed))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"PSD ({_squared(spectrum.unit)}/Hz)")
    ax.set_title(title or f"{spectrum.name} PSD at {speed / KMH:.0f} km/h")
    ax.grid(True, which="both", alpha=0.3)
    return control_plot(ax)


def response_psd_plot(psd, ax=None, *, labels=None, g: float | None = None,
                      title: str | None = None):
    """Output PSDs of one or several :class:`~articss.ride.response.ResponsePSD` (Figures
    3-15..3-18).

    Parameters
    ----------
    psd : ResponsePSD or sequence of ResponsePSD
        From :func:`articss.ride.response.response_psd` (several, e.g. one per speed, on
        the same axes).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    labels : sequence of str, optional
        Legend entries, one per line in drawing order (default the output names).
    g : float, optional
        Show linear accelerations in g of this value (m/s²), PSDs in g²/Hz.
    title : str, optional
        Axes title.

    Returns
    -------
    control.ControlPlot
    """
    results = _as_list(psd)
    ax = new_axes(ax, figsize=(7.5, 4.2), constrained_layout=True)
    names = [name for res in results for name in res.outputs]
    labels = names if labels is None else list(labels)
    if len(labels) != len(names):
        raise ValueError(f"{len(names)} lines but {len(labels)} labels")
    units = []
    k = 0
    for res in results:
        for i, name in enumerate(res.outputs):
            unit, div = _unit(name, g)
            units.append(_squared(unit))
            ax.semilogy(res.frequencies_hz, res.psd[i] / div ** 2, label=labels[k])
            k += 1
    return _finish(ax, "frequency (Hz)", f"PSD ({', '.join(dict.fromkeys(units))}/Hz)", title)


#: What :func:`consist_rms_plot` draws for each kind of :func:`~articss.ride.consist_rms`.
_RMS_KINDS = {"bounce": ("RMS bounce acceleration", "carK.z_acc", "car"),
              "pitch": ("RMS pitch acceleration", "carK.pitch_acc", "car"),
              "joint": ("RMS joint acceleration", "jointK.z_acc", "joint")}


def consist_rms_plot(rms: Mapping[float, Mapping], kind: str = "bounce", ax=None, *,
                     g: float | None = None, title: str | None = None):
    """RMS accelerations along the consist, one line per speed (Figures 3-19..3-21).

    Parameters
    ----------
    rms : mapping of float to dict
        ``{speed (km/h): consist_rms(...)}`` (:func:`articss.ride.response.consist_rms`).
    kind : {"bounce", "pitch", "joint"}
        Which RMS: car-body bounce, car-body pitch or joint bounce acceleration.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    g : float, optional
        Show linear accelerations in g of this value (m/s²).
    title : str, optional
        Axes title (default what is drawn).

    Returns
    -------
    control.ControlPlot
        Cars (``C1``...) or joints (``J1``...) along x.
    """
    if kind not in _RMS_KINDS:
        raise ValueError(f"kind must be one of {sorted(_RMS_KINDS)}, got {kind!r}")
    what, output, element = _RMS_KINDS[kind]
    unit, div = _unit(output, g)
    ylabel = f"{what} ({unit})"
    ax = new_axes(ax, figsize=(7, 4), constrained_layout=True)
    names: list = []
    for speed_kmh, res in rms.items():
        d = res[kind]
        names = list(d)
        ax.plot(range(1, len(d) + 1), np.array(list(d.values())) / div, "o-",
                label=f"{speed_kmh:.0f} km/h")
    ax.set_xticks(range(1, len(names) + 1), [lab.replace("joint", "J").replace("car", "C")
                                            for lab in names])
    return _finish(ax, element, ylabel, title or f"{what} along the consist", which="major")


def third_octave_plot(result, labels: Sequence[str] | None = None, ax=None, *,
                      boundary=None, boundary_label: str = "boundary",
                      g: float | None = None, title: str | None = None):
    """One-third-octave band RMS accelerations against a comfort boundary (Figures
    3-22..3-25).

    Parameters
    ----------
    result : ThirdOctaveRMS
        From :func:`articss.ride.response.third_octave_response` (``rms[i, band]``, m/s²).
    labels : sequence of str, optional
        Legend entry of each row of ``result.rms`` (default ``"output i"``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    boundary : array_like, optional
        RMS limit per band (m/s²), e.g.
        :func:`articss.ride.weighting.iso2631_reduced_comfort`, drawn dashed.
    boundary_label : str
        Legend entry of ``boundary``.
    g : float, optional
        Show the accelerations in g of this value (m/s²).
    title : str, optional
        Axes title.

    Returns
    -------
    control.ControlPlot
    """
    fc = result.bands.nominal
    rms = np.atleast_2d(result.rms)
    labels = [f"output {i}" for i in range(len(rms))] if labels is None else list(labels)
    div, unit = (1.0, "m/s²") if g is None else (g, "g")
    ax = new_axes(ax, figsize=(7.5, 4.2), constrained_layout=True)
    for row, lab in zip(rms, labels, strict=True):
        ax.loglog(fc, row / div, "o-", ms=3, label=lab)
    if boundary is not None:
        ax.loglog(fc, np.asarray(boundary) / div, "k--", lw=2, label=boundary_label)
    return _finish(ax, "one-third octave centre frequency (Hz)", f"RMS acceleration ({unit})",
                   title)


def discrete_response_plot(responses, titles: Sequence[str] | None = None, axes=None):
    """Time histories, one axes per response, sharing the time axis (the discrete
    irregularities of §3.2.4).

    Parameters
    ----------
    responses : TimeResponse or sequence of TimeResponse
        From :func:`articss.ride.response.discrete_response` (or ``random_response``).
    titles : sequence of str, optional
        One axes title per response.
    axes : sequence of matplotlib.axes.Axes, optional
        One axes per response (default a new figure, 8 inches wide, 8/3 per response).

    Returns
    -------
    control.ControlPlot
        ``cplt.axes[i, 0]`` the axes of response ``i``; displacements in mm, rotations in
        mrad.
    """
    results = _as_list(responses)
    titles = [None] * len(results) if titles is None else list(titles)
    if len(titles) != len(results):
        raise ValueError(f"{len(results)} responses but {len(titles)} titles")
    axes = axes_grid(axes, len(results), 1, figsize=(8, 8 * len(results) / 3),
                     constrained_layout=True, sharex=True)[:, 0]
    for ax, tr, ttl in zip(axes, results, titles, strict=True):
        names = list(tr.output_names)
        units = {_unit(n)[0] for n in names}
        scale, ylabel = ((1e3, "displacement (mm)") if units == {"m"} else
                         (1e3, "rotation (mrad)") if units == {"rad"} else
                         (1.0, f"output ({', '.join(sorted(units))})"))
        for i, name in enumerate(names):
            ax.plot(tr.t, tr.y[i] * scale, label=name)
        ax.set_ylabel(ylabel)
        if ttl:
            ax.set_title(ttl, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small", ncol=len(results[0].output_names))
    axes[-1].set_xlabel("time (s)")
    return control_plot(axes)
