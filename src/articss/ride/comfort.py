"""Ride comfort of a trainset from its lateral and vertical models (EN 12299, Sperling).

:func:`mean_comfort` gives the EN 12299 mean comfort index N_MV (standard method) per car
from the lateral and vertical models together, by two routes side by side: simulated random
track time histories (:func:`articss.ride.response.random_response`, 5-s RMS values, their 95th
percentile) and the spectral estimate of the same percentile for a stationary Gaussian
process (:func:`articss.ride.gaussian_window_rms`). :func:`lateral_spectra` names the
lateral track spectra (alignment and cross-level, used together and taken as uncorrelated)
of a track. Everything goes through the one response layer (:mod:`articss.ride.response`) and the
weightings of :mod:`articss.ride`; nothing here is specific to one model kind beyond the
output names ``carK.floor_y_acc`` (lateral) and ``carK.z_acc`` (vertical).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import KMH, check_speed
from ..results import jsonable
from .response import random_response, response_psd

__all__ = ["lateral_spectra", "ComfortResult", "mean_comfort"]


#: Track signals of the lateral model and the spectrum component that drives each.
LATERAL_SIGNALS = {"track_alignment": "alignment", "track_crosslevel": "crosslevel"}


def lateral_spectra(name: str) -> dict:
    """The lateral track spectra of a track name: ``{signal: spectrum}`` for the lateral model.

    Parameters
    ----------
    name : str
        Track name of :func:`articss.ride.track.track_spectrum` with alignment and cross-level
        spectra (``fra1`` .. ``fra6``, ``erri-low``, ``erri-high``).

    Returns
    -------
    dict
        ``{"track_alignment": alignment spectrum (m), "track_crosslevel": cross-level
        rail-height difference (m; converted to the model's angle by the response
        functions)}``, to be used together (taken as uncorrelated).

    Raises
    ------
    ValueError
        Unknown name (as :func:`articss.ride.track.track_spectrum`), or a track without both
        lateral spectra (the message names the tracks that have them).
    """
    from .track import SPECTRUM_COMPONENTS, track_spectrum

    track_spectrum(name)  # unknown names: the same error as the vertical side
    have = [n for n, comps in SPECTRUM_COMPONENTS.items()
            if all(c in comps for c in LATERAL_SIGNALS.values())]
    missing = [c for c in LATERAL_SIGNALS.values() if c not in SPECTRUM_COMPONENTS[name]]
    if missing:
        raise ValueError(f"track {name!r} has no {' or '.join(missing)} spectrum (offered: "
                         f"{', '.join(SPECTRUM_COMPONENTS[name])}); tracks with alignment and "
                         f"cross-level spectra: {', '.join(have)}")
    return {sig: track_spectrum(name, comp) for sig, comp in LATERAL_SIGNALS.items()}


#: What the missing longitudinal axis of N_MV is taken as.
LONGITUDINAL_ASSUMPTION = ("a_XP95 = 0 (no longitudinal model): N_MV is a lower bound, from "
                           "the lateral (Wd) and vertical (Wb) axes only")


@dataclass(frozen=True)
class ComfortResult:
    """EN 12299 mean comfort (standard method) per car from the lateral and vertical models.

    Attributes
    ----------
    speed : float
        m/s.
    track : str
        Track name (or ``"custom"``).
    cars : tuple of str
        Car names.
    values : dict
        ``{quantity: {car: value}}``; quantities: ``nmv`` (from simulated time histories),
        ``nmv_spectral_p95`` and ``nmv_spectral_rms`` (spectral estimates),
        ``a_yp95_m_s2``/``a_zp95_m_s2`` (time histories, Wd/Wb), their spectral estimates
        ``a_yp95_spectral_m_s2``/``a_zp95_spectral_m_s2``, the spread of the 5-s RMS
        ``y_5s_rms_relative_sd``/``z_5s_rms_relative_sd``, the long-run weighted RMS
        ``y_wd_rms_m_s2``/``z_wb_rms_m_s2`` (spectral) and ``y_wd_rms_time_m_s2``/
        ``z_wb_rms_time_m_s2`` (time histories), ``sperling_lateral``,
        ``sperling_vertical``.
    ratings : dict
        ``{"nmv": {car: words}, "sperling_lateral": {car: words}, ...}``.
    settings : dict
        Duration, window, percentile, seed, time step, positions, outputs, weightings.
    notes : tuple of str
        Assumptions (the longitudinal axis, uncorrelated signals, unverified formulas).
    """

    speed: float
    track: str
    cars: tuple[str, ...]
    values: dict
    ratings: dict
    settings: dict
    notes: tuple[str, ...]

    @property
    def nmv(self) -> dict[str, float]:
        """``{car: N_MV}`` from the simulated time histories (a lower bound, no x axis)."""
        return self.values["nmv"]

    def to_dict(self) -> dict:
        """JSON-ready dictionary (``articss comfort --json``).

        Returns
        -------
        dict
            ``speed_kmh``, ``track``, every quantity of :attr:`values` as ``{car: value}``,
            ``ratings``, ``longitudinal``, ``settings`` and ``notes``.
        """
        # the quantities at the top level, beside the settings (a key set of its own)
        return jsonable({"speed_kmh": self.speed / KMH, "track": self.track, **self.values,
                         "ratings": self.ratings, "longitudinal": LONGITUDINAL_ASSUMPTION,
                         "settings": self.settings, "notes": self.notes})


def mean_comfort(lateral, vertical, speed: float, track="erri-low", *, duration: float = 300.0,
                 window: float = 5.0, q: float = 95.0, seed=1, dt: float = 0.005,
                 warmup: float = 10.0, f_max: float = 100.0,
                 n_points: int = 20001) -> ComfortResult:
    """EN 12299 mean comfort index N_MV (standard method) per car, lateral and vertical.

    The floor accelerations at the car centres, lateral ``carK.floor_y_acc`` of the lateral
    model (alignment and cross-level together, uncorrelated) and vertical ``carK.z_acc`` of the
    vertical model, are Wd- and Wb-weighted; the index is
    ``N_MV = 6 sqrt(a_XP95² + a_YP95² + a_ZP95²)`` with ``a_XP95 = 0`` (no longitudinal
    model: a lower bound). ``a_P95`` is the 95th percentile of the 5-s RMS values:

    * **time histories** (the result's ``nmv``): :func:`random_response` on random track
      profiles (Rayleigh amplitudes, independent profiles for the three signals from one
      generator seeded with ``seed``) over ``duration`` (5 min: 60 windows), weighted
      exactly in the frequency domain (:func:`articss.ride.weighted_time_history`; the
      window is one period of the periodic profile);
    * **spectral estimate** (stationary Gaussian): the 5-s RMS scatters about the long-run
      RMS sigma; :func:`articss.ride.gaussian_window_rms` gives its spread from the
      autocorrelation and the 95th percentile from a moment-matched chi-square
      (``nmv_spectral_p95``); ``nmv_spectral_rms`` takes every 5-s RMS as sigma.

    Parameters
    ----------
    lateral : LateralModel
        Lateral model (track signals ``track_alignment``, ``track_crosslevel``).
    vertical : VerticalModel
        Vertical model of the same consist (same car names).
    speed : float
        m/s.
    track : str or dict
        Track name with vertical, alignment and cross-level spectra (``erri-low``, …), or
        ``{"vertical": spectrum, "lateral": {signal: spectrum}}``.
    duration : float
        Simulated record (s), >= ``window`` (EN 12299: 5 min).
    window : float
        RMS window (s) (EN 12299: 5 s).
    q : float
        Percentile (%).
    seed : int or numpy.random.Generator
        Random source of the track profiles.
    dt : float
        Time step (s); the profiles reach ``1/(2 dt)`` Hz.
    warmup : float
        Settling time before the record (s).
    f_max : float
        Top of the frequency grid of the spectral values (Hz); both weightings include their
        band limits (0.4 Hz high-pass, 100 Hz low-pass), integrated over ``[0, f_max]``.
    n_points : int
        Points of the spectral grid.

    Returns
    -------
    ComfortResult
    """
    from .track import track_spectrum
    from .weighting import (
        comfort_rating,
        gaussian_window_rms,
        mean_comfort_index,
        sperling_rating,
        weighted_time_history,
        weighting_magnitude,
        window_rms_percentile,
    )

    v = check_speed(speed)
    if isinstance(track, str):
        name, vert_spec, lat_spec = track, track_spectrum(track), lateral_spectra(track)
    else:
        name, vert_spec, lat_spec = "custom", track["vertical"], dict(track["lateral"])
    for label, val in (("duration", duration), ("window", window), ("dt", dt)):
        if not np.isfinite(val) or val <= 0:
            raise ValueError(f"{label} must be finite and > 0, got {val!r}")
    if duration < window * (1 - 1e-9):
        raise ValueError(f"duration ({duration:g} s) must cover at least one window "
                         f"({window:g} s)")
    cars = tuple(c.name for c in lateral.consist.cars)
    vcars = tuple(c.name for c in vertical.consist.cars)
    if cars != vcars:
        raise ValueError(f"the lateral and vertical models have different cars: {cars} / {vcars}")
    y_out = [f"{c}.floor_y_acc" for c in cars]
    z_out = [f"{c}.z_acc" for c in cars]
    axes = {"y": (lateral, lat_spec, y_out, "Wd", "lateral"),
            "z": (vertical, vert_spec, z_out, "Wb", "vertical")}

    f = np.linspace(0.0, float(f_max), int(n_points))
    rng = np.random.default_rng(seed)
    vals: dict[str, dict[str, float]] = {}
    p95 = {}
    for ax, (model, spec, outs, wname, sp_axis) in axes.items():
        r = response_psd(model, v, spec, f, outs)
        wpsd = r.psd * weighting_magnitude(wname, f) ** 2
        est = gaussian_window_rms(f, wpsd, window, q)
        sp = r.sperling(sp_axis)
        sim = random_response(model, v, spec, duration, rng, dt=dt, warmup=warmup,
                              outputs=outs, amplitudes="rayleigh")
        aw = weighted_time_history(sim.t, sim.y, wname)
        tp = np.atleast_1d(window_rms_percentile(sim.t, aw, window, q))
        trms = np.sqrt(np.mean(aw**2, axis=-1))
        w = wname.lower()
        vals[f"a_{ax}p95_m_s2"] = dict(zip(cars, tp.tolist(), strict=True))
        vals[f"a_{ax}p95_spectral_m_s2"] = dict(zip(cars, np.atleast_1d(est.percentile)
                                                    .tolist(), strict=True))
        vals[f"{ax}_{w}_rms_m_s2"] = dict(zip(cars, np.atleast_1d(est.rms).tolist(),
                                              strict=True))
        vals[f"{ax}_{w}_rms_time_m_s2"] = dict(zip(cars, trms.tolist(), strict=True))
        vals[f"{ax}_5s_rms_relative_sd"] = dict(zip(cars, np.atleast_1d(est.relative_sd)
                                                    .tolist(), strict=True))
        vals[f"sperling_{sp_axis}"] = {c: sp[o] for c, o in zip(cars, outs, strict=True)}
        p95[ax] = (tp, np.atleast_1d(est.percentile), np.atleast_1d(est.rms))
    nmv = np.atleast_1d(mean_comfort_index(0.0, p95["y"][0], p95["z"][0]))
    nmv_sp = np.atleast_1d(mean_comfort_index(0.0, p95["y"][1], p95["z"][1]))
    nmv_rms = np.atleast_1d(mean_comfort_index(0.0, p95["y"][2], p95["z"][2]))
    values = {"nmv": dict(zip(cars, nmv.tolist(), strict=True)),
              "nmv_spectral_p95": dict(zip(cars, nmv_sp.tolist(), strict=True)),
              "nmv_spectral_rms": dict(zip(cars, nmv_rms.tolist(), strict=True))}
    values.update(vals)
    ratings = {"nmv": {c: comfort_rating(x) for c, x in values["nmv"].items()},
               "sperling_lateral": {c: sperling_rating(x)
                                    for c, x in values["sperling_lateral"].items()},
               "sperling_vertical": {c: sperling_rating(x)
                                     for c, x in values["sperling_vertical"].items()}}
    n_windows = int(round(duration / dt)) // int(round(window / dt))
    settings = {"duration_s": float(duration), "window_s": float(window), "percentile": float(q),
                "n_windows": n_windows, "seed": seed if isinstance(seed, int) else None,
                "dt_s": float(dt), "position": "car centre, floor",
                "lateral_output": "carK.floor_y_acc", "vertical_output": "carK.z_acc",
                "weightings": {"x": "Wd (not modelled, 0)", "y": "Wd (ISO 2631-1)",
                               "z": "Wb (ISO 2631-4)"},
                "spectral_band_hz": [0.0, float(f_max)]}
    notes = (LONGITUDINAL_ASSUMPTION,
             "alignment and cross-level are taken as uncorrelated: their PSDs add",
             "spectral a_P95: stationary Gaussian, 5-s mean square as a moment-matched "
             "chi-square (articss.ride.gaussian_window_rms)",
             "EN 12299 N_MV formula and scale, Sperling formula and scale: unverified "
             "(standards notes); Wb is the ISO 2631-4 form, not the EN 12299 variant")
    return ComfortResult(v, name, cars, values, ratings, settings, notes)
