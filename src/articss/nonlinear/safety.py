"""Running safety and track loading of a nonlinear run (issue 24, item 5).

:func:`running_safety` reads a :class:`~articss.nonlinear.results.NonlinearResponse` and judges
every axle against the limits of the standards, each value with its limit beside it:

* **Y/Q** of each wheel against **Nadal's** limit of the contact's flange angle and ``mu``
  (the largest raw value, and the largest 2 m sliding mean: EN 14363 judges ``Y/Q`` over 2 m);
* **ΔQ/Q0**, the wheel unloading ``(Q0 - Q)/Q0`` against the static wheel load
  ``Q0 = P/2``, against EN 14363's 0.6 (the limit of its twist test, the one the standard
  gives for ``ΔQ/Q0``);
* **ΣY** of each axle (the track-shifting force, ``sum_y_force``) against **Prud'homme's**
  ``10 + P/3`` kN with ``P`` the **static axle load** counted from the masses
  (:func:`articss.contact.static_loads`, never the typed ``w_app``); raw and 2 m mean;
* the **EN 14363 stability criterion**: the sliding RMS of ΣY over 100 m of track
  (``window = 100 m / V`` in time) against half the Prud'homme limit.

Windows are over the distance run (the speed of the run, ramps included), from the
cumulative integrals of ``y ds`` and ``y² ds`` by the trapezoid rule on the output samples.
A run shorter than the 100 m window has no stability verdict (``stable`` is None, with a
note); a run ended by a terminal event (flange climb, wheel lift ...) is not stable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import KMH
from ..curving.steady import prudhomme_limit
from ..results import nonfinite_as_none, result_dict
from .results import NonlinearResponse

__all__ = ["AxleSafety", "SafetyResult", "running_safety", "sliding_mean", "sliding_rms",
           "STABILITY_WINDOW_M", "MEAN_WINDOW_M", "DELTA_Q_LIMIT"]

#: EN 14363's window of the sliding RMS of ΣY for the stability criterion (m).
STABILITY_WINDOW_M = 100.0

#: EN 14363's window of the sliding mean of Y/Q and ΣY (m).
MEAN_WINDOW_M = 2.0

#: EN 14363's limit of the wheel unloading ΔQ/Q0 (twist test).
DELTA_Q_LIMIT = 0.6


def _windowed(s, y, window: float, power: int):
    """Mean of ``y**power`` over the trailing ``window`` of distance ``s``; NaN until full."""
    s = np.asarray(s, float)
    y = np.asarray(y, float) ** power
    ds = np.diff(s)
    if np.any(ds < 0):
        raise ValueError("distance must not decrease")
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * ds)])
    start = s - window
    full = start >= s[0] - 1e-9 * max(1.0, window)
    back = np.interp(np.maximum(start, s[0]), s, cum)
    out = np.full(s.shape, np.nan)
    out[full] = (cum[full] - back[full]) / window
    return out


def sliding_mean(s, y, window: float = MEAN_WINDOW_M) -> np.ndarray:
    """Sliding mean of a signal over a trailing window of running distance.

    Parameters
    ----------
    s : array_like
        Distance run at each sample (m), not decreasing.
    y : array_like
        The signal at the samples.
    window : float
        Window length (m), > 0.

    Returns
    -------
    numpy.ndarray
        ``(1/w) ∫ y ds`` over ``[s - w, s]`` (trapezoid rule, linear between samples); NaN
        where the window reaches before the first sample.

    See Also
    --------
    sliding_rms
    """
    if not (math.isfinite(window) and window > 0):
        raise ValueError(f"window must be > 0 m, got {window!r}")
    return _windowed(s, y, float(window), 1)


def sliding_rms(s, y, window: float = STABILITY_WINDOW_M) -> np.ndarray:
    """Sliding RMS of a signal over a trailing window of running distance (EN 14363: 100 m).

    Parameters
    ----------
    s : array_like
        Distance run at each sample (m), not decreasing.
    y : array_like
        The signal.
    window : float
        Window length (m), > 0.

    Returns
    -------
    numpy.ndarray
        ``sqrt((1/w) ∫ y² ds)`` over ``[s - w, s]``; NaN until the window is full.

    See Also
    --------
    sliding_mean
    """
    if not (math.isfinite(window) and window > 0):
        raise ValueError(f"window must be > 0 m, got {window!r}")
    return np.sqrt(np.maximum(_windowed(s, y, float(window), 2), 0.0))


@dataclass(frozen=True)
class AxleSafety:
    """Running-safety quantities of one axle, each with its limit.

    Attributes
    ----------
    wheelset : str
        ``"truck1.ws1"``.
    axle_load : float
        Static axle load ``P`` (N), counted from the masses.
    max_y_rel : float
        Largest ``|y_rel|`` (m).
    y_over_q_max : float
        Largest ``Y/Q`` of its two wheels (raw samples).
    y_over_q_2m_max : float
        Largest 2 m sliding mean of ``Y/Q`` (NaN if the run is shorter than 2 m).
    y_over_q_wheel : str
        ``"left"`` or ``"right"``: the wheel of ``y_over_q_max``.
    nadal_limit : float
        Nadal's limit of that wheel.
    delta_q_over_q_max : float
        Largest wheel unloading ``(Q0 - Q)/Q0`` of the two wheels.
    delta_q_limit : float
        :data:`DELTA_Q_LIMIT`.
    sigma_y_max : float
        Largest ``|ΣY|`` (N).
    sigma_y_2m_max : float
        Largest ``|2 m sliding mean of ΣY|`` (N).
    sigma_y_limit : float
        Prud'homme's limit ``10 + P/3`` kN (N).
    sigma_y_rms_max : float
        Largest 100 m sliding RMS of ΣY (N), NaN if the run is shorter than the window.
    sigma_y_rms_limit : float
        Half the Prud'homme limit (N).
    """

    wheelset: str
    axle_load: float
    max_y_rel: float
    y_over_q_max: float
    y_over_q_2m_max: float
    y_over_q_wheel: str
    nadal_limit: float
    delta_q_over_q_max: float
    delta_q_limit: float
    sigma_y_max: float
    sigma_y_2m_max: float
    sigma_y_limit: float
    sigma_y_rms_max: float
    sigma_y_rms_limit: float

    @property
    def nadal_ok(self) -> bool:
        """``Y/Q`` (2 m mean; raw if no 2 m window) within Nadal's limit."""
        v = self.y_over_q_2m_max if math.isfinite(self.y_over_q_2m_max) else self.y_over_q_max
        return bool(v <= self.nadal_limit)

    @property
    def prudhomme_ok(self) -> bool:
        """``|ΣY|`` (2 m mean; raw if no 2 m window) within Prud'homme's limit."""
        v = self.sigma_y_2m_max if math.isfinite(self.sigma_y_2m_max) else self.sigma_y_max
        return bool(v <= self.sigma_y_limit)

    @property
    def delta_q_ok(self) -> bool:
        """Wheel unloading within :data:`DELTA_Q_LIMIT`."""
        return bool(self.delta_q_over_q_max <= self.delta_q_limit)

    @property
    def rms_ok(self) -> bool | None:
        """The stability criterion of this axle, None without a full 100 m window."""
        if not math.isfinite(self.sigma_y_rms_max):
            return None
        return bool(self.sigma_y_rms_max <= self.sigma_y_rms_limit)

    def to_dict(self) -> dict:
        """The axle in user units (mm, kN), limits beside the values, flags.

        Returns
        -------
        dict
        """
        kn = 1e-3
        return result_dict(self, [
            "wheelset", ("axle_load_kn", lambda a: kn * a.axle_load),
            ("max_y_mm", lambda a: 1e3 * a.max_y_rel), "y_over_q_max",
            ("y_over_q_2m_max", nonfinite_as_none("y_over_q_2m_max")), "y_over_q_wheel",
            "nadal_limit", "nadal_ok", "delta_q_over_q_max", "delta_q_limit", "delta_q_ok",
            ("sigma_y_max_kn", lambda a: kn * a.sigma_y_max),
            ("sigma_y_2m_max_kn", lambda a: None if not math.isfinite(a.sigma_y_2m_max)
             else kn * a.sigma_y_2m_max),
            ("sigma_y_limit_kn", lambda a: kn * a.sigma_y_limit), "prudhomme_ok",
            ("sigma_y_rms_100m_max_kn", lambda a: None if not math.isfinite(a.sigma_y_rms_max)
             else kn * a.sigma_y_rms_max),
            ("sigma_y_rms_limit_kn", lambda a: kn * a.sigma_y_rms_limit), "rms_ok"])


@dataclass(frozen=True)
class SafetyResult:
    """Running safety of one run (:func:`running_safety`).

    Attributes
    ----------
    axles : tuple of AxleSafety
        Every axle, front first.
    speed : float
        Mean speed of the run (m/s).
    duration : float
        Time covered (s).
    distance : float
        Distance run (m).
    window_m : float
        Window of the sliding RMS (m).
    status : str
        The run's status (``"completed"`` or the event that ended it).
    events : tuple of RunEvent
        The run's events.
    notes : tuple of str
        The run's notes and what the criteria could not judge.
    time : numpy.ndarray
        Output times (s).
    sigma_y_rms : numpy.ndarray
        ``(n_axles, n_t)`` sliding RMS of ΣY (N), NaN until the window is full.
    model_valid : bool
        False when a constant-conicity run went beyond its flange clearance (that contact
        has no flange: the numbers beyond are not a vehicle's).
    """

    axles: tuple
    speed: float
    duration: float
    distance: float
    window_m: float
    status: str
    events: tuple
    notes: tuple
    time: np.ndarray
    sigma_y_rms: np.ndarray
    model_valid: bool = True

    def _worst(self, attr: str, finite: bool = False):
        vals = [getattr(a, attr) for a in self.axles]
        if finite:
            vals = [v for v in vals if math.isfinite(v)]
            if not vals:
                return math.nan, None
        i = int(np.argmax(vals))
        return float(vals[i]), self.axles[[getattr(a, attr) for a in self.axles].index(
            vals[i])]

    @property
    def window_full(self) -> bool:
        """The run covered the stability window."""
        return self.distance >= self.window_m * (1 - 1e-9)

    @property
    def criterion_met(self) -> bool | None:
        """Every axle's 100 m RMS of ΣY within half Prud'homme; None without a full window."""
        if not self.window_full:
            return None
        return all(a.rms_ok for a in self.axles)

    @property
    def stable(self) -> bool | None:
        """EN 14363's stability criterion met and the run not ended by an event.

        None when the run is shorter than the window and ended by no event (no verdict)."""
        if self.status != "completed":
            return False
        return self.criterion_met

    @property
    def safe(self) -> bool:
        """No terminal event and every axle within Nadal, ΔQ/Q0 and Prud'homme."""
        return self.status == "completed" and all(
            a.nadal_ok and a.prudhomme_ok and a.delta_q_ok for a in self.axles)

    def to_dict(self) -> dict:
        """The contract keys of ``articss simulate --json`` and the per-axle detail.

        Returns
        -------
        dict
            ``max_y_mm``, ``y_over_q_max``, ``delta_q_over_q_max``, ``sigma_y_max_kn``,
            ``sigma_y_limit_kn`` (of the axle of ``sigma_y_max_kn``),
            ``sigma_y_rms_100m_max_kn``, ``stable``, ``events``; then the limits beside the
            values, the axle each worst value is at, flags, ``axles`` and ``notes``.
        """
        ymax, ay = self._worst("max_y_rel")
        yq, aq = self._worst("y_over_q_max")
        dq, ad = self._worst("delta_q_over_q_max")
        sy, asy = self._worst("sigma_y_max")
        rms, arms = self._worst("sigma_y_rms_max", finite=True)
        margin_rms = [a.sigma_y_rms_max / a.sigma_y_rms_limit for a in self.axles
                      if math.isfinite(a.sigma_y_rms_max)]
        kn = 1e-3
        out = {
            "max_y_mm": 1e3 * ymax, "y_over_q_max": yq, "delta_q_over_q_max": dq,
            "sigma_y_max_kn": kn * sy, "sigma_y_limit_kn": kn * asy.sigma_y_limit,
            "sigma_y_rms_100m_max_kn": None if arms is None else kn * rms,
            "stable": self.stable,
            "events": [e.to_dict() for e in self.events],
            "max_y_wheelset": ay.wheelset,
            "y_over_q_wheelset": aq.wheelset, "nadal_limit": aq.nadal_limit,
            "delta_q_wheelset": ad.wheelset, "delta_q_limit": DELTA_Q_LIMIT,
            "sigma_y_wheelset": asy.wheelset,
            "sigma_y_rms_limit_kn": (kn * arms.sigma_y_rms_limit if arms is not None
                                     else kn * min(a.sigma_y_rms_limit for a in self.axles)),
            "sigma_y_rms_wheelset": None if arms is None else arms.wheelset,
            "sigma_y_rms_ratio_max": max(margin_rms) if margin_rms else None,
            "criterion_met": self.criterion_met, "window_full": self.window_full,
            "window_m": self.window_m, "safe": self.safe,
            "model_valid": self.model_valid, "status": self.status,
            "speed_kmh": self.speed / KMH, "duration_s": self.duration,
            "distance_m": self.distance,
            "axles": [a.to_dict() for a in self.axles], "notes": list(self.notes),
        }
        return result_dict(out, list(out))


def running_safety(response: NonlinearResponse, model, *,
                   window_m: float = STABILITY_WINDOW_M) -> SafetyResult:
    """Judge a nonlinear run by Nadal, ΔQ/Q0, Prud'homme and EN 14363's stability criterion.

    Parameters
    ----------
    response : NonlinearResponse
        From :func:`articss.nonlinear.simulate` (outputs ``wheels`` group needed: ``y_rel``,
        ``left_/right_y_over_q``, ``left_/right_q_force``, ``sum_y_force``).
    model : NonlinearConsist
        The model of the run (static axle loads, Nadal's limits).
    window_m : float
        Window of the sliding RMS of ΣY (m); EN 14363: 100 m.

    Returns
    -------
    SafetyResult

    Raises
    ------
    ValueError
        Not a response, a run without the wheel outputs, a bad window.

    See Also
    --------
    sliding_rms, articss.curving.prudhomme_limit, articss.nonlinear.nadal_limit
    """
    if not isinstance(response, NonlinearResponse):
        raise ValueError("running_safety needs a NonlinearResponse (articss.nonlinear."
                         f"simulate), got {type(response).__name__}")
    if not (isinstance(window_m, (int, float)) and math.isfinite(window_m) and window_m > 0):
        raise ValueError(f"window_m must be > 0 m, got {window_m!r}")
    wr = model.core.wr
    t = np.asarray(response.time, float)
    if t.size < 2:
        raise ValueError("running_safety: the run has fewer than two output samples")
    v = np.asarray(response.speed, float)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    labels = set(response.output_labels)
    axles, rms_all = [], []
    notes = list(response.notes)
    for k, name in enumerate(wr.names):
        key = name.replace(".", "_")
        need = [f"{key}_{q}" for q in ("y_rel", "left_y_over_q", "right_y_over_q",
                                        "left_q_force", "right_q_force", "sum_y_force")]
        missing = [n for n in need if n not in labels]
        if missing:
            raise ValueError(f"running_safety: the run has no output {missing[0]} (build the "
                             "model with the 'wheels' output group)")
        y_rel, yq_l, yq_r, q_l, q_r, sy = (response.signal(n) for n in need)
        axle = float(wr.axle[k, 0])
        q0 = 0.5 * axle
        yq_raw = (float(np.max(yq_l)), float(np.max(yq_r)))
        side = int(np.argmax(yq_raw))
        yq_sig = (yq_l, yq_r)[side]
        mean_yq = sliding_mean(s, yq_sig, MEAN_WINDOW_M) if s[-1] > 0 else np.full(t.size,
                                                                                  np.nan)
        mean_sy = sliding_mean(s, sy, MEAN_WINDOW_M) if s[-1] > 0 else np.full(t.size, np.nan)
        rms = sliding_rms(s, sy, window_m) if s[-1] > 0 else np.full(t.size, np.nan)
        lim = prudhomme_limit(axle)
        axles.append(AxleSafety(
            wheelset=name, axle_load=axle, max_y_rel=float(np.max(np.abs(y_rel))),
            y_over_q_max=yq_raw[side], y_over_q_2m_max=_nanmax(mean_yq),
            y_over_q_wheel=("left", "right")[side],
            nadal_limit=float(wr.nadal[side, k, 0]),
            delta_q_over_q_max=float(np.max((q0 - np.minimum(q_l, q_r)) / q0)),
            delta_q_limit=DELTA_Q_LIMIT, sigma_y_max=float(np.max(np.abs(sy))),
            sigma_y_2m_max=_nanmax(np.abs(mean_sy)), sigma_y_limit=lim,
            sigma_y_rms_max=_nanmax(rms), sigma_y_rms_limit=0.5 * lim))
        rms_all.append(rms)
    valid = not (model.contact is None and any(e.name == "flange_contact"
                                               for e in response.events))
    if not valid:
        notes.append("the constant-conicity contact went beyond its flange clearance: it has "
                     "no flange, the results beyond are not valid (give a contact table)")
    if s[-1] < window_m * (1 - 1e-9):
        notes.append(f"the run covers {s[-1]:.1f} m, less than the {window_m:g} m window of "
                     "the stability criterion: no stability verdict")
    return SafetyResult(axles=tuple(axles), speed=float(s[-1] / (t[-1] - t[0])),
                        duration=float(t[-1] - t[0]), distance=float(s[-1]),
                        window_m=float(window_m), status=response.status,
                        events=tuple(response.events), notes=tuple(notes), time=t,
                        sigma_y_rms=np.array(rms_all), model_valid=valid)


def _nanmax(a) -> float:
    a = np.asarray(a, float)
    return float(np.nanmax(a)) if np.any(np.isfinite(a)) else math.nan
