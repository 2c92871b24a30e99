"""The ride plant: white noise -> track shaping filter -> Padé consist -> [ISO weighting].

:func:`ride_plant` is the one builder of the systems whose H2 norms are ride RMS values and
whose generalised plants ride controllers are designed on: :func:`articss.ride.response.h2_rms`,
:func:`articss.design.vertical.ride_system` and ``actuated_plant``, and
:func:`articss.design.lateral_ride.lateral_ride_plant` all call it. Its H2 norms are taken by
:mod:`articss.ride.norms` (the one H2 path).

The track enters as a strictly proper shaping filter driven by unit-intensity white noise
(:func:`shaping_prefilter`): one spectrum drives one track signal of the model (the first by
default: ``z_track``, ``track_alignment``), a mapping ``{signal: spectrum}`` drives several,
each from its own white noise ``w_<signal>`` (uncorrelated). The filter is absorbed into the
model's per-gap Padé export (``state_space(delay="pade", prefilter=...)``), so that outputs
which see the track velocity (truck accelerations) stay proper. The ISO weighting blocks are
joined by ``control.interconnect`` (signal names survive). States no input reaches (the Padé
cascade of a track signal left at rest) are dropped, which is exact.

:func:`track_drives` says how a spectrum argument drives a model's track signals (with the
scale of a rail-height-difference cross-level spectrum driving an angle input); the PSD,
RMS and time-history functions of :mod:`articss.ride.response` use it too.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence

import control
import numpy as np
import scipy.linalg as sla

from ..checks import check_speed

__all__ = ["model_track", "track_signal", "track_drives", "shaping_prefilter",
           "weighting_blocks", "ride_plant"]


def model_track(model):
    """A model's track inputs, or a ValueError that names the model.

    Parameters
    ----------
    model : SecondOrderModel
        Any model of the protocol.

    Returns
    -------
    articss.models.base.TrackInputs

    Raises
    ------
    ValueError
        The model has no track inputs.
    """
    track = model.track_inputs()
    if track is None:
        raise ValueError(f"{type(model).__name__} has no track inputs")
    return track


def track_signal(model, signal: str | None = None) -> str:
    """The track signal a spectrum drives (default: the model's first one).

    Parameters
    ----------
    model : SecondOrderModel
        A model with track inputs.
    signal : str, optional
        ``"z_track"``, ``"track_alignment"``, ``"track_crosslevel"``...

    Returns
    -------
    str

    Raises
    ------
    ValueError
        A signal the model does not have.
    """
    track = model_track(model)
    if signal is None:
        return track.signal
    if signal not in track.signals:
        raise ValueError(f"unknown track signal {signal!r}; the model has {track.signals}")
    return signal


def _crosslevel_per_height(model) -> float:
    """The model's cross-level angle per rail-height difference (rad/m)."""
    for m in (model, getattr(model, "model", None)):  # a closed loop wraps its open loop
        val = getattr(m, "crosslevel_per_height", None)
        if val is not None:
            return float(val)
    raise ValueError(f"{type(model).__name__} has no crosslevel_per_height to convert a "
                     "rail-height-difference cross-level spectrum (m) to its angle input "
                     "(rad); pass the spectrum with quantity='angle'")


def _input_scale(model, signal: str, spectrum) -> float:
    """Amplitude factor from the spectrum's quantity to the model's track signal (1 or 1/(2a))."""
    if (signal == "track_crosslevel" and getattr(spectrum, "component", None) == "crosslevel"
            and getattr(spectrum, "unit", None) == "m"):
        return _crosslevel_per_height(model)
    return 1.0


def track_drives(model, spectrum, signal: str | None = None) -> list[tuple[str, object, float]]:
    """The track signals a spectrum argument drives, with their spectra and input scales.

    Parameters
    ----------
    model : SecondOrderModel
        A model with track inputs.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        One spectrum (driving ``signal``, default the model's first track signal), or a
        mapping ``{signal: spectrum}`` of uncorrelated spectra (then ``signal`` must be None).
    signal : str, optional
        Track signal of a single spectrum.

    Returns
    -------
    list of (str, spectrum, float)
        ``(signal, spectrum, scale)``: the input is ``scale`` times the spectrum's quantity
        (``crosslevel_per_height`` for a rail-height-difference spectrum driving
        ``track_crosslevel``, else 1), so its PSD is ``scale**2`` times the spectrum's.

    Raises
    ------
    ValueError
        An unknown signal, an empty mapping, or both a mapping and ``signal``.
    """
    if isinstance(spectrum, Mapping):
        if signal is not None:
            raise ValueError("give either signal= or a {signal: spectrum} mapping, not both")
        if not spectrum:
            raise ValueError("the {signal: spectrum} mapping is empty")
        pairs = [(track_signal(model, s), sp) for s, sp in spectrum.items()]
    else:
        pairs = [(track_signal(model, signal), spectrum)]
    return [(s, sp, _input_scale(model, s, sp)) for s, sp in pairs]


def shaping_prefilter(model, speed: float, spectrum, signal: str | None = None
                      ) -> control.StateSpace:
    """The track shaping filter(s) driving a model's track signals, from white noise.

    Parameters
    ----------
    model : SecondOrderModel
        A model with track inputs.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        A spectrum with a rational ``shaping_filter(speed)``, or ``{signal: spectrum}``.
    signal : str, optional
        Track signal of a single spectrum (default the model's first).

    Returns
    -------
    control.StateSpace
        Strictly proper; input ``w`` (one spectrum) or ``w_<signal>`` (a mapping), outputs
        named after the driven track signals (a single-signal model's filter as the spectrum
        gives it), scaled by :func:`track_drives`.
    """
    v = float(speed)
    drives = track_drives(model, spectrum, signal)
    if not isinstance(spectrum, Mapping):
        sig, spec, scale = drives[0]
        filt = spec.shaping_filter(v)
        if len(model_track(model).signals) == 1:
            return filt
        # name the filter's output after the driven signal (the others stay at rest)
        return control.ss(filt.A, filt.B, scale * np.asarray(filt.C[:1]), filt.D[:1],
                          inputs=filt.input_labels, outputs=[sig], states=filt.state_labels)
    parts, states = [], []
    for sig, spec, scale in drives:
        g = spec.shaping_filter(v)
        parts.append((np.asarray(g.A), np.asarray(g.B), scale * np.asarray(g.C)[:1],
                      np.asarray(g.D)[:1]))
        states += [f"{sig}.{x}" for x in g.state_labels]
    A, B, C, D = (sla.block_diag(*[p[k] for p in parts]) for k in range(4))
    sigs = [d[0] for d in drives]
    return control.ss(A, B, C, D, inputs=[f"w_{s}" for s in sigs], outputs=sigs, states=states)


def weighting_blocks(signals: Sequence[str], weighting: str | None):
    """ISO weighting blocks, one per signal, named ``<signal>_w``.

    Parameters
    ----------
    signals : sequence of str
        Signal names (``car6_z_acc``).
    weighting : str or None
        ISO weighting (:func:`articss.ride.weighting.iso_weighting`: ``"Wk"``, ``"Wd"``...),
        or None for no blocks.

    Returns
    -------
    (list of control.StateSpace, list of str)
        The blocks and the weighted signal names (``signals`` unchanged without a
        weighting).
    """
    from .weighting import iso_weighting

    if weighting is None:
        return [], list(signals)
    blocks = [iso_weighting(weighting, inputs=s, outputs=s + "_w", sysname=f"{weighting}_{s}")
              for s in signals]
    return blocks, [s + "_w" for s in signals]


def _reachable(sys: control.StateSpace, inputs: Sequence[str]) -> control.StateSpace:
    """Drop the states no input of ``inputs`` reaches (structurally): exact, not a reduction.

    The Padé cascade of a track signal left at rest (the lateral cross-level under an
    alignment spectrum) is such a block: its states stay zero, and removing them cuts the
    Lyapunov solves by ~40 % (10 cars).
    """
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    cols = [list(sys.input_labels).index(u) for u in inputs]
    seen = np.any(B[:, cols] != 0, axis=1)
    adj = A != 0
    while True:
        new = seen | np.any(adj[:, seen], axis=1)
        if np.array_equal(new, seen):
            break
        seen = new
    keep = np.flatnonzero(seen)
    return control.ss(A[np.ix_(keep, keep)], B[keep], np.asarray(sys.C)[:, keep],
                      np.asarray(sys.D), inputs=list(sys.input_labels),
                      outputs=list(sys.output_labels),
                      states=[sys.state_labels[k] for k in keep], name=sys.name)


def ride_plant(model, speed: float, spectrum, outputs, *, signal: str | None = None,
               weighting: str | None = None, order: int = 6, measurements=(),
               forces: bool = False, name: str = "ride") -> control.StateSpace:
    """Named ride plant: white noise -> shaping filter -> Padé consist -> [ISO weighting].

    Parameters
    ----------
    model : SecondOrderModel
        A model with track inputs and a per-gap Padé export (``state_space(speed,
        delay="pade", prefilter=..., forces=...)``: the lateral and vertical models).
    speed : float
        m/s, > 0.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        Track spectrum with a rational shaping filter, or ``{signal: spectrum}`` of
        uncorrelated spectra (:func:`shaping_prefilter`).
    outputs : str or sequence of str
        Performance outputs (model output names), weighted when ``weighting`` is given.
    signal : str, optional
        Track signal a single spectrum drives (default the model's first).
    weighting : str, optional
        ISO weighting of every performance output (:func:`weighting_blocks`).
    order : int
        Padé order per wheelset gap, >= 1.
    measurements : sequence of str
        Further outputs, unweighted (for feedback: ``truckK.yaw_vel``, ``jointK.z_vel``...).
    forces : bool
        Also the model's force actuators (``truckK_yaw_actuator``, ``truckK_z_force``) as
        inputs, after the white noise.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``w`` (or ``w_<signal>`` per spectrum of a mapping), then the actuators with
        ``forces``; outputs the performance signals (``<signal>_w`` when weighted), then the
        measurements; the states no input reaches are dropped (exact).

    Raises
    ------
    ValueError
        Bad speed, order, signal or output name (from the model's export).

    See Also
    --------
    articss.ride.norms.output_variances : its H2 norms (RMS values).
    """
    v = check_speed(speed)
    filt = shaping_prefilter(model, v, spectrum, signal)
    perf = [outputs] if isinstance(outputs, str) else list(outputs)
    meas = list(measurements)
    cons = model.state_space(v, delay="pade", order=order, outputs=perf + meas, prefilter=filt,
                             forces=True)
    sig = list(cons.output_labels)
    psig, msig = sig[:len(perf)], sig[len(perf):]
    noise = list(filt.input_labels)
    acts = [u for u in cons.input_labels if u not in noise]
    blocks, pout = weighting_blocks(psig, weighting)
    ins = noise + (acts if forces else [])
    with warnings.catch_warnings():  # unused actuator inputs when forces=False
        warnings.filterwarnings("ignore", message="Unused input")
        sys = control.interconnect([cons, *blocks], inplist=ins, outlist=pout + msig,
                                   inputs=ins, outputs=pout + msig, name=name)
    return _reachable(sys, ins)
