"""Response analyses of models with track inputs: PSD, RMS, H2 norms, time histories.

Every function takes any model of the protocol with track inputs (:mod:`articss.models.base`:
``frequency_response``, ``state_space(delay="pade")``, ``track_inputs``, ``resolve_outputs``).
Frequency-domain results use the exact delays of ``model.frequency_response``;
:func:`h2_rms` uses the per-gap Padé state space (a finite-dimensional check of the spectral
integral, and the form a controller design needs). Time histories simulate the delay-free
multi-input state space, each wheelset driven by the track profile shifted by its own
position, so the delays are exact there too.

Units: PSDs one-sided per Hz (see :mod:`articss.ride`), speeds m/s, RMS in output units
(m/s² for ``_acc`` outputs). A model with several track signals (the lateral model's
``track_alignment`` and ``track_crosslevel``) takes ``signal=`` to say which one a spectrum
or an irregularity describes (the others are zero), or, in place of one spectrum, a
mapping ``{signal: spectrum}`` that drives several signals at once. The signals of a mapping
are taken as **mutually uncorrelated** (independent random processes): their output PSDs
add, ``S_y = sum_j |H_j|² S_j``, and their variances add (no cross-spectral term). A
cross-level spectrum of the rail-height difference (``component == "crosslevel"``,
``unit == "m"``) driving ``track_crosslevel`` (rad) is converted with the model's
``crosslevel_per_height`` (``1/(2a)``): PSD times its square; a cross-level angle spectrum
(``unit == "rad"``) is used as given.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import control
import numpy as np

from ..checks import check_frequency_grid, check_speed
from ..signals import signal_name
from .norms import output_variances
from .plant import model_track, ride_plant, track_drives, track_signal
from .weighting import rms_from_psd, third_octave_rms

__all__ = [
    "track_drives",
    "ResponsePSD",
    "response_psd",
    "rms",
    "consist_rms",
    "third_octave_response",
    "h2_rms",
    "TimeResponse",
    "discrete_response",
    "random_response",
]


@dataclass(frozen=True)
class ResponsePSD:
    """Output PSDs of a model on one or several (uncorrelated) track spectra.

    Attributes
    ----------
    frequencies_hz : numpy.ndarray
        Frequency grid (Hz).
    outputs : tuple of str
        Output names.
    psd : numpy.ndarray
        ``(n_outputs, n_f)`` one-sided PSDs per Hz (output units²/Hz): the sum of the
        contributions of the driven signals.
    speed : float
        m/s.
    signals : tuple of str
        The driven track signals (empty for results built by hand).
    contributions : numpy.ndarray or None
        ``(n_signals, n_outputs, n_f)`` PSD of each signal's contribution (``psd`` is their
        sum); None for results built by hand.
    """

    frequencies_hz: np.ndarray
    outputs: tuple[str, ...]
    psd: np.ndarray
    speed: float
    signals: tuple[str, ...] = ()
    contributions: np.ndarray | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        """PSD of one output (``name`` as listed or by its signal name).

        Parameters
        ----------
        name : str
            Output name.

        Returns
        -------
        numpy.ndarray
            ``(n_f,)`` one-sided PSD per Hz.
        """
        alias = {signal_name(n): i for i, n in enumerate(self.outputs)}
        alias.update({n: i for i, n in enumerate(self.outputs)})
        if name not in alias:
            raise KeyError(f"no output {name!r}; outputs: {self.outputs}")
        return self.psd[alias[name]]

    def weighted_rms(self, weighting: str | None, band=(0.5, 80.0)) -> dict[str, float]:
        """ISO 2631 frequency-weighted RMS of each output (:func:`articss.ride.weighted_rms`).

        Parameters
        ----------
        weighting : {"Wk", "Wd", "Wb", "Wc"} or None
            ISO weighting (``"Wd"`` lateral, ``"Wk"``/``"Wb"`` vertical); None unweighted.
        band : (float, float)
            Hz; the ISO 2631-1 comfort range 0.5-80 Hz by default. The grid must cover it.

        Returns
        -------
        dict
            ``{output: weighted rms}`` (m/s² for acceleration outputs).
        """
        from .weighting import weighted_rms

        vals = weighted_rms(self.frequencies_hz, self.psd, weighting, band)
        return dict(zip(self.outputs, np.atleast_1d(vals).tolist(), strict=True))

    def sperling(self, axis: str, band=(0.5, 30.0)) -> dict[str, float]:
        """Sperling ride index of each (acceleration) output (:func:`articss.ride.sperling`).

        Parameters
        ----------
        axis : {"vertical", "lateral"}
            Selects the weighting B_z or B_y = 1.25 B_z.
        band : (float, float)
            Hz.

        Returns
        -------
        dict
            ``{output: W_z}``.
        """
        from .weighting import sperling

        vals = sperling(self.frequencies_hz, self.psd, axis, band)
        return dict(zip(self.outputs, np.atleast_1d(vals).tolist(), strict=True))

    def rms(self, band=(0.0, 50.0)) -> dict[str, float]:
        """RMS of each output over a band.

        Parameters
        ----------
        band : (float, float)
            Hz; default 0-50 Hz as the report.

        Returns
        -------
        dict
            ``{output: rms}`` in output units.
        """
        vals = rms_from_psd(self.frequencies_hz, self.psd, band)
        return dict(zip(self.outputs, np.atleast_1d(vals).tolist(), strict=True))

    def third_octave(self, fmin: float = 0.5, fmax: float = 50.0):
        """One-third octave RMS of each output.

        Parameters
        ----------
        fmin, fmax : float
            Range of band centres (Hz).

        Returns
        -------
        articss.ride.ThirdOctaveRMS
            ``rms[i, band]`` for output ``i``.
        """
        return third_octave_rms(self.frequencies_hz, self.psd, fmin, fmax, outside="zero")


def _lowest_orders(model, outputs, speed) -> tuple[list[str], np.ndarray]:
    """Names and the lowest time-derivative order each output contains."""
    terms = model.outputs.terms(outputs, speed)
    present = np.any(terms.Q != 0, axis=2) | np.any(terms.W != 0, axis=2)  # (3, n_out)
    orders = np.where(present.any(axis=0), np.argmax(present, axis=0), 0)
    return terms.names, orders


def response_psd(model, speed: float, spectrum, frequencies_hz,
                 outputs=None, signal: str | None = None) -> ResponsePSD:
    """Output PSDs ``|H(f)|² S_track(f)`` with exact delays.

    Parameters
    ----------
    model : SecondOrderModel
        A model with track inputs (vertical, or lateral).
    speed : float
        Forward speed (m/s), > 0.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        Track spectrum (``temporal_hz``, m²/Hz), or a mapping ``{signal: spectrum}`` of
        uncorrelated spectra driving several track signals at once, e.g.
        ``{"track_alignment": align, "track_crosslevel": cross}``; their PSDs add.
    frequencies_hz : array_like
        Increasing grid (Hz), >= 0.
    outputs : str or sequence of str, optional
        Output names (default all displacement outputs).
    signal : str, optional
        Track signal a single spectrum describes (default the model's first: ``z_track``,
        ``track_alignment``); e.g. ``"track_crosslevel"`` with a cross-level spectrum (a
        rail-height difference in m is converted with the model's
        ``crosslevel_per_height``, an angle in rad is used as given; see
        :func:`track_drives`).

    Returns
    -------
    ResponsePSD
    """
    v = check_speed(speed)
    f = check_frequency_grid(frequencies_hz, "frequencies_hz")
    drives = track_drives(model, spectrum, signal)
    sigs = [d[0] for d in drives]  # distinct: the keys of a mapping
    frd = model.frequency_response(v, frequencies_hz=f, outputs=outputs, inputs=sigs)
    names, orders = _lowest_orders(model, outputs, v)
    parts = []
    for j, (_, spec, scale) in enumerate(drives):
        H = frd.frdata[:, j, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.asarray(spec.temporal_hz(f, v), dtype=float)
            if scale != 1.0:
                s = s * scale**2
            psd = np.abs(H) ** 2 * s[None, :]
        bad = ~np.isfinite(psd)
        if np.any(bad):
            # A spectrum with a pole at f = 0 (FRA) times a derivative output (|H| ~ f^order):
            # the product vanishes at f = 0 for order >= 1; displacement PSDs are genuinely
            # infinite.
            fix = bad & (f[None, :] == 0) & (orders[:, None] >= 1)
            if np.any(bad & ~fix):
                raise ValueError("output PSD is infinite (spectrum pole at f = 0 for a "
                                 "displacement output); start the grid above 0 Hz")
            psd = np.where(fix, 0.0, psd)
        parts.append(psd)
    total = parts[0] if len(parts) == 1 else np.sum(parts, axis=0)
    return ResponsePSD(f, tuple(names), total, v, tuple(sigs), np.stack(parts))


def rms(model, speed: float, spectrum, outputs=None, band=(0.0, 50.0),
        n_points: int = 5001, signal: str | None = None) -> dict[str, float]:
    """RMS of outputs on a random track over a frequency band (exact delays).

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        Track spectrum, or ``{signal: spectrum}`` (see :func:`response_psd`).
    outputs : str or sequence of str, optional
        Output names.
    band : (float, float)
        Hz; default 0-50 Hz (the report's Figures 3-19..3-21).
    n_points : int
        Points of the linear integration grid over the band (default 0.01 Hz spacing on
        0-50 Hz: the body resonances are ~0.6 Hz wide).
    signal : str, optional
        Track signal of the spectrum (see :func:`response_psd`).

    Returns
    -------
    dict
        ``{output: rms}``.
    """
    lo, hi = float(band[0]), float(band[1])
    if not (0 <= lo < hi) or not np.isfinite(hi):
        raise ValueError("band must satisfy 0 <= fmin < fmax < inf")
    f = np.linspace(lo, hi, int(n_points))
    return response_psd(model, speed, spectrum, f, outputs, signal).rms((lo, hi))


def consist_rms(model, speed: float, spectrum, band=(0.0, 50.0),
                n_points: int = 5001) -> dict[str, dict[str, float]]:
    """Per-car and per-joint RMS accelerations (report Figures 3-19..3-21).

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum
        Track spectrum.
    band : (float, float)
        Hz.
    n_points : int
        Integration grid points.

    Returns
    -------
    dict
        ``{"bounce": {car: m/s²}, "pitch": {car: rad/s²}, "joint": {joint: m/s²}}``.
    """
    cars = [c.name for c in model.consist.cars]
    joints = [j.name for j in model.consist.joints]
    outs = ([f"{c}.z_acc" for c in cars] + [f"{c}.pitch_acc" for c in cars]
            + [f"{j}.z_acc" for j in joints])
    r = rms(model, speed, spectrum, outs, band, n_points)
    return {"bounce": {c: r[f"{c}.z_acc"] for c in cars},
            "pitch": {c: r[f"{c}.pitch_acc"] for c in cars},
            "joint": {j: r[f"{j}.z_acc"] for j in joints}}


def third_octave_response(model, speed: float, spectrum, outputs,
                          fmin: float = 0.5, fmax: float = 50.0, n_points: int = 10001,
                          signal: str | None = None):
    """One-third octave RMS of outputs (report Figures 3-22..3-25).

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum
        Track spectrum.
    outputs : str or sequence of str
        Output names (accelerations for comparison with ISO 2631 boundaries).
    fmin, fmax : float
        Band centre range (Hz).
    n_points : int
        Linear grid points from 0 to 1.2 fmax.
    signal : str, optional
        Track signal of a single spectrum (see :func:`response_psd`); ``spectrum`` may
        also be a ``{signal: spectrum}`` mapping.

    Returns
    -------
    articss.ride.ThirdOctaveRMS
        ``rms[i, band]`` for output ``i``.
    """
    f = np.linspace(0.0, 1.2 * fmax, int(n_points))
    return response_psd(model, speed, spectrum, f, outputs, signal).third_octave(fmin, fmax)


def h2_rms(model, speed: float, spectrum, outputs, order: int = 6,
           weighting: str | None = None, method: str = "gramian",
           signal: str | None = None) -> dict[str, float]:
    """RMS as an H2 norm: (shaping filter) x (per-gap Padé consist) [x ISO weighting].

    The track shaping filter is driven by unit-intensity white noise, so the H2 norm of each
    output is its RMS over all frequencies (not band-limited). The system is the one ride
    plant (:func:`articss.ride.plant.ride_plant`).

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        Track spectrum with a rational ``shaping_filter(speed)``, or ``{signal: spectrum}``
        of uncorrelated spectra: each filter is driven by its own unit-intensity white noise
        (inputs ``w_<signal>``), so the output variances are the sums over the signals.
    outputs : str or sequence of str
        Output names.
    order : int
        Padé order per gap, >= 1.
    weighting : {None, "Wk", "Wb", ...}
        ISO weighting (:func:`articss.ride.iso_weighting`) applied to every output.
    method : {"gramian", "control"}
        ``"gramian"`` (default): one controllability-Gramian Lyapunov solve shared by all
        outputs, ``rms_i = sqrt(C_i P C_i^T)``. ``"control"``: ``control.norm(sys_i, 2)`` per
        output (same numbers, one Lyapunov solve per output: slower). Both are checked for
        finiteness, since ``control.norm`` returns ``inf`` with only a warning when the system
        has a direct feedthrough or a pole on the imaginary axis.
    signal : str, optional
        Track signal a single spectrum's shaping filter drives (default the model's first);
        a rail-height-difference cross-level is scaled to the angle as in
        :func:`response_psd`.

    Returns
    -------
    dict
        ``{output: rms}``.

    Raises
    ------
    ValueError
        The norm is infinite: a direct feedthrough, a pole on or right of the imaginary axis
        (e.g. an FRA spectrum, whose filter has a pole at s = 0), or a bad argument.
    """
    import warnings

    if method not in ("gramian", "control"):
        raise ValueError(f"method must be 'gramian' or 'control', got {method!r}")
    v = check_speed(speed)
    names = model.outputs.terms(outputs, v).names
    sys = ride_plant(model, v, spectrum, names, signal=signal, weighting=weighting,
                     order=order, name="h2_rms")
    A, B, C, D = (np.asarray(x) for x in (sys.A, sys.B, sys.C, sys.D))
    for i, name in enumerate(names):
        if np.any(D[i] != 0):
            raise ValueError(f"{name}: direct feedthrough, the H2 norm is infinite")
    if method == "control":
        out = {}
        for i, name in enumerate(names):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out[name] = float(control.norm(control.ss(A, B, C[i:i + 1], D[i:i + 1]), 2))
    else:  # one controllability Gramian for every output
        var = output_variances(sys, "h2_rms")
        out = {name: float(np.sqrt(var[i])) for i, name in enumerate(names)}
    for name, val in out.items():
        if not np.isfinite(val):
            raise ValueError(f"{name}: H2 norm is not finite (pole on the imaginary axis?)")
    return out


# ---------------------------------------------------------------------- time domain
class TimeResponse(control.TimeResponseData):
    """Time history of named outputs: a :class:`control.TimeResponseData`.

    ``control.time_response_plot(resp)`` (or ``resp.plot()``) draws it, ``resp.to_pandas()``
    tabulates it, and python-control's attributes hold it: ``t``/``time``, ``y`` and
    ``outputs`` (``(n_outputs, n_t)``, indexable by signal name:
    ``resp.outputs['car6_z_acc']``), ``u``/``inputs`` (the per-wheelset track inputs),
    ``output_labels``/``input_labels`` (python-control signal names, :mod:`articss.signals`),
    ``title`` and ``sysname``. The inputs are not plotted by default (a 10-car train has 44
    wheelset inputs; ``plot_inputs=True`` draws them).

    articss's own access is kept: ``resp["car6.z_acc"]`` (dotted or signal name) is one
    output, :meth:`rms` the RMS of each. The output names as articss spells them are
    :attr:`output_names` (the former ``outputs`` tuple of names: ``outputs`` is now
    python-control's array of outputs).

    Parameters
    ----------
    t : numpy.ndarray
        Time (s).
    outputs : sequence of str
        Output names (articss spelling, e.g. ``"car6.z_acc"``).
    y : numpy.ndarray
        ``(n_outputs, n_t)`` in output units.
    inputs : numpy.ndarray
        ``(n_inputs, n_t)`` per-wheelset track inputs (m; rad for cross-level), signal by
        signal.
    input_names : sequence of str, optional
        Names of the inputs (default ``u[i]``).
    title : str, optional
        Plot title.
    sysname : str, optional
        Name of the simulated system.

    Attributes
    ----------
    output_names : tuple of str
        Output names, articss spelling.

    See Also
    --------
    control.TimeResponseData, control.time_response_plot, control.forced_response
    """

    def __init__(self, t, outputs, y, inputs, input_names=None, title=None, sysname=None):
        self.output_names = tuple(outputs)
        u = np.asarray(inputs, dtype=float)
        super().__init__(np.asarray(t, dtype=float), np.asarray(y, dtype=float), inputs=u,
                         output_labels=[signal_name(n) for n in self.output_names],
                         input_labels=(None if input_names is None else
                                       [signal_name(n) for n in input_names]),
                         title=title, sysname=sysname, issiso=False, plot_inputs=False)

    def __getitem__(self, name):
        if not isinstance(name, str):  # python-control's legacy t, y[, x] indexing
            return super().__getitem__(name)
        alias = {signal_name(n): i for i, n in enumerate(self.output_names)}
        alias.update({n: i for i, n in enumerate(self.output_names)})
        if name not in alias:
            raise KeyError(f"no output {name!r}; outputs: {self.output_names}")
        return self.y[alias[name]]

    def rms(self, t_start: float = 0.0) -> dict[str, float]:
        """RMS of each output from ``t_start`` on (s).

        Parameters
        ----------
        t_start : float
            Start of the averaging window (s).

        Returns
        -------
        dict
            ``{output name (articss spelling): RMS}`` in output units.
        """
        sel = self.t >= t_start
        return dict(zip(self.output_names,
                        np.sqrt(np.mean(self.y[:, sel] ** 2, axis=1)).tolist(), strict=True))

    def window(self, start: int, stop: int, t0: float = 0.0) -> TimeResponse:
        """The samples ``start:stop``, time shifted by ``-t0`` (s).

        Parameters
        ----------
        start, stop : int
            Sample indices.
        t0 : float
            Time subtracted (s).

        Returns
        -------
        TimeResponse
        """
        sel = slice(start, stop)
        return TimeResponse(self.t[sel] - t0, self.output_names, self.y[:, sel], self.u[:, sel],
                            self.input_labels, self.title, self.sysname)


def _simulate(model, t: np.ndarray, u: np.ndarray, outputs, speed=None,
              title: str | None = None) -> TimeResponse:
    """Simulate the delay-free multi-input form with per-wheelset inputs ``u`` (m, n_t)."""
    from ..models.track_input import track_state_space

    v = speed if model.speed_dependent else None
    terms = model.outputs.terms(outputs, v)
    track = model_track(model)
    n = model.n_dof
    lab = list(model.dof_labels)
    sys = track_state_space(model, v, "none", outputs=lab)  # states [q, q' - M^-1 D u]
    res = control.forced_response(sys, t, u, return_states=True)
    x = np.asarray(res.states)
    Mi = model.mass_inverse()
    M, C, K = model.matrices(v)
    Dv = track.velocity_matrix(v)
    q = x[:n]
    qd = x[n:] + Mi @ Dv @ u
    # q'' from the equations of motion; u' by finite differences of the sampled input (the
    # truck accelerations see the wheelset velocity through the primary dampers).
    ud = np.gradient(u, t, axis=1)
    qdd = Mi @ (track.E @ u + Dv @ ud - C @ qd - K @ q)
    y = np.empty((len(terms.names), t.size))
    udd = None
    for i in range(len(terms.names)):
        if terms.pure[i]:
            y[i] = terms.rows[i] @ (q, qd, qdd)[terms.orders[i]]
            continue
        if udd is None:
            udd = np.gradient(ud, t, axis=1)
        y[i] = (terms.Q[0, i] @ q + terms.Q[1, i] @ qd + terms.Q[2, i] @ qdd
                + terms.W[0, i] @ u + terms.W[1, i] @ ud + terms.W[2, i] @ udd)
    sysname = model.system_name(speed)
    return TimeResponse(t, tuple(terms.names), y, u, track.names,
                        f"{title}, {sysname}" if title else sysname, sysname)


def _wheelset_inputs(model, signal, per_wheelset: np.ndarray) -> np.ndarray:
    """Per-wheelset input array with one signal's columns set (the others zero)."""
    track = model_track(model)
    sig = track_signal(model, signal)
    if len(track.signals) == 1:
        return per_wheelset
    u = np.zeros((len(track.names), per_wheelset.shape[1]))
    u[track.columns(sig)] = per_wheelset
    return u


def _time_grid(t) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise ValueError("t must be a finite 1-D time grid (s)")
    dt = np.diff(t)
    if np.any(dt <= 0) or not np.allclose(dt, dt[0], rtol=1e-6, atol=0):
        raise ValueError("t must be increasing and equally spaced")
    return t


def discrete_response(model, speed: float, irregularity, t,
                      outputs=None, signal: str | None = None) -> TimeResponse:
    """Response to a discrete irregularity (eq. 3-25..3-27) with exact delays.

    Wheelset ``k`` sees ``irregularity.profile(V t - x_k)``: the same profile, later by its
    distance ``x_k`` behind the leading wheelset.

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    irregularity : articss.ride.track.DiscreteIrregularity
        Anything with ``profile(x)`` (m).
    t : array_like
        Equally spaced time grid (s); the leading wheelset is at ``x = V t``.
    outputs : str or sequence of str, optional
        Output names.
    signal : str, optional
        Track signal the irregularity is (default the model's first: ``z_track``,
        ``track_alignment``).

    Returns
    -------
    TimeResponse
        A :class:`control.TimeResponseData` (``control.time_response_plot`` draws it) with
        named outputs; ``inputs`` holds every per-wheelset input (signal by signal).

    See Also
    --------
    control.forced_response, control.time_response_plot
    """
    v = check_speed(speed)
    t = _time_grid(t)
    x = v * t[None, :] - model_track(model).positions[:, None]
    u = np.asarray(irregularity.profile(x), dtype=float).reshape(x.shape)
    kind = getattr(irregularity, "kind", type(irregularity).__name__)
    return _simulate(model, t, _wheelset_inputs(model, signal, u), outputs, v, str(kind))


def random_response(model, speed: float, spectrum, duration: float,
                    seed=None, *, dt: float = 0.005, warmup: float = 10.0, outputs=None,
                    amplitudes: str = "rayleigh", wavelength_min: float | None = None,
                    wavelength_max: float | None = None,
                    signal: str | None = None) -> TimeResponse:
    """Response to a synthesised random track profile (exact delays).

    The profile (:func:`articss.ride.track.random_profile`) is periodic with period
    ``V * duration``; the wheelset inputs are its exact (trigonometric) shifts by the wheelset
    positions. The simulation runs ``warmup + duration`` seconds so that the window after the
    warm-up covers exactly one period in steady state.

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        m/s.
    spectrum : articss.ride.track.TrackSpectrum or mapping
        Track spectrum, or ``{signal: spectrum}``: one independent random profile per
        signal (uncorrelated), drawn in the mapping's order from one generator made from
        ``seed``.
    duration : float
        Length of the analysed window (s), > 0.
    seed : int or numpy.random.Generator, optional
        Random source.
    dt : float
        Time step (s); the profile spacing is ``V dt`` (so its shortest wavelength is
        ``2 V dt``).
    warmup : float
        Settling time before the window (s), >= 0.
    outputs : str or sequence of str, optional
        Output names.
    amplitudes : {"rayleigh", "deterministic"}
        See :func:`articss.ride.track.random_profile`.
    wavelength_min, wavelength_max : float, optional
        Band of the profile (m).
    signal : str, optional
        Track signal a single spectrum describes (default the model's first); a
        rail-height-difference cross-level is scaled to the angle as in
        :func:`response_psd`.

    Returns
    -------
    TimeResponse
        A :class:`control.TimeResponseData` with named outputs, covering the window only
        (``t`` from 0 to ``duration``).

    See Also
    --------
    control.forced_response, control.time_response_plot
    """
    from .track import random_profile

    v = check_speed(speed)
    for name, val, lo in (("duration", duration, 0.0), ("dt", dt, 0.0)):
        if not np.isfinite(val) or val <= lo:
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if not np.isfinite(warmup) or warmup < 0:
        raise ValueError("warmup must be finite and >= 0")
    n = int(round(duration / dt))
    dx = v * dt
    n_warm = int(round(warmup / dt))
    total = n_warm + n
    track = model_track(model)
    positions = track.positions
    idx = np.arange(total) % n
    omega = 2 * np.pi * np.fft.rfftfreq(n, dx)

    def shifted(z):
        # Periodic, band-limited profile: shifting by x_k is exact in the Fourier domain.
        Z = np.fft.rfft(z)
        u = np.empty((len(positions), total))
        for k, xk in enumerate(positions):
            u[k] = np.fft.irfft(Z * np.exp(-1j * omega * xk), n=n)[idx]
        return u

    kw = dict(amplitudes=amplitudes, wavelength_min=wavelength_min,
              wavelength_max=wavelength_max)
    if isinstance(spectrum, Mapping):
        drives = track_drives(model, spectrum)
        rng = np.random.default_rng(seed)
        u = np.zeros((len(track.names), total))
        for sig, spec, scale in drives:
            _, z = random_profile(spec, n * dx, dx, rng, **kw)
            u[track.columns(sig)] = scale * shifted(z)
    else:
        _, _, scale = track_drives(model, spectrum, signal)[0]
        _, z = random_profile(spectrum, n * dx, dx, seed, **kw)
        u = shifted(z if scale == 1.0 else scale * z)
        u = _wheelset_inputs(model, signal, u)
    t = np.arange(total) * dt
    res = _simulate(model, t, u, outputs, v, "random track")
    return res.window(n_warm, total, t[n_warm])

