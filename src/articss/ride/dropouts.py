"""Dropouts of the vertical transfer functions: the wheelbase filter (report eq. 3-28/3-29),
located minima of computed responses, and both beside each other.

:func:`dropout_response` computes the exact-delay frequency response (a
:class:`control.FrequencyResponseData`) and that of the Padé state space, the analytic
dropout frequencies (:func:`dropout_frequencies`) and the dropouts found in the exact
response (:func:`find_dropouts`); it draws nothing. Its :meth:`DropoutResponse.plot`
draws them with :func:`articss.plotting.dropout_bode_plot` (``control.bode_plot``).
"""

from __future__ import annotations

import functools
import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..checks import KMH, check_frequency_grid, check_speed, positive_scalar
from ..compat import moved_names
from ..consist import Consist
from ..plotting.ride import dropout_bode_plot

__all__ = ["Dropout", "dropout_frequencies", "find_dropouts", "detected_dropouts",
           "DropoutResponse", "dropout_response"]

__getattr__ = moved_names(__name__, {
    "BodeDropouts": "articss.ride.dropouts:DropoutResponse",
    "bode_dropouts": "articss.ride.dropouts:dropout_response",
})


@dataclass(frozen=True)
class Dropout:
    """A located minimum of a transfer-function magnitude.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the minimum (Hz).
    depth_db : float
        Depth below the lower of the two neighbouring maxima (dB, > 0).
    magnitude : float
        ``|H|`` at the minimum.
    """

    frequency_hz: float
    depth_db: float
    magnitude: float


def dropout_frequencies(consist: Consist, speed: float, n_max: int = 6, f_max: float = 50.0,
                        decimals: int | None = None) -> dict[int, dict[str, list[float]]]:
    """Dropout frequencies of car bounce and pitch, eq. 3-28/3-29, for every car.

    Bounce: ``n V / (2 (d_f + d_r))`` and ``n V / (2 (s_f + s_r))`` for odd n; pitch: the
    wheelbase term for odd n and the support-spacing term for even n. ``s_f + s_r`` is the
    distance between the car's supports (joints, or the end-truck centre for Model II end cars,
    19.55 m; truck centres for conventional vehicles).

    Parameters
    ----------
    consist : Consist
        The consist.
    speed : float
        Forward speed (m/s), > 0.
    n_max : int
        Largest multiple n.
    f_max : float
        Frequencies above ``f_max`` (Hz) are left out (the report's 0-50 Hz band).
    decimals : int, optional
        Round each base frequency ``V/(2 L)`` to this many decimals before multiplying by n,
        as the report evidently did (Table 3-4 is reproduced exactly with ``speed=83.3``,
        ``decimals=2``).

    Returns
    -------
    dict
        ``{car_number: {"bounce_hz": [...], "pitch_hz": [...]}}`` ordered as Table 3-4: by n,
        the wheelbase term before the spacing term.
    """
    v = check_speed(speed)
    if isinstance(n_max, bool) or not isinstance(n_max, (int, np.integer)) or n_max < 1:
        raise ValueError(f"n_max must be an integer >= 1, got {n_max!r}")
    positive_scalar(f_max, "f_max (Hz)")
    out: dict[int, dict[str, list[float]]] = {}
    lim = f_max * (1 + 1e-9)
    for car in consist.cars:
        t = consist.truck(car.trucks[0])
        base_w = v / (2 * (t.values["d_f"] + t.values["d_r"]))
        base_s = v / (2 * car.length)
        if decimals is not None:
            base_w, base_s = round(base_w, decimals), round(base_s, decimals)
        bounce, pitch = [], []
        for n in range(1, n_max + 1):
            fw, fs = n * base_w, n * base_s
            if decimals is not None:
                fw, fs = round(fw, decimals), round(fs, decimals)
            if n % 2:
                bounce += [f for f in (fw, fs) if f <= lim]
                pitch += [fw] if fw <= lim else []
            else:
                pitch += [fs] if fs <= lim else []
        out[car.number] = {"bounce_hz": bounce, "pitch_hz": pitch}
    return out


def find_dropouts(f, H, min_depth_db: float = 3.0) -> tuple[Dropout, ...]:
    """Local minima of ``|H|`` with their depth.

    Parameters
    ----------
    f : array_like
        Frequencies (Hz), increasing.
    H : array_like
        Complex (or magnitude) response at ``f``.
    min_depth_db : float
        Minimum depth (dB) below the lower neighbouring maximum (the peak prominence of
        ``-20 log10 |H|``).

    Returns
    -------
    tuple of Dropout
        In increasing frequency; the frequency is refined by a parabola through the three
        grid points in dB.
    """
    from scipy.signal import find_peaks

    f = np.asarray(f, dtype=float)
    mag = np.abs(np.asarray(H))
    if f.shape != mag.shape or f.ndim != 1:
        raise ValueError("f and H must be 1-D arrays of the same length")
    db = 20 * np.log10(np.maximum(mag, 1e-300))
    idx, props = find_peaks(-db, prominence=min_depth_db)
    out = []
    for i, prom in zip(idx, props["prominences"], strict=True):
        fi = f[i]
        if 0 < i < f.size - 1:
            y0, y1, y2 = db[i - 1], db[i], db[i + 1]
            den = y0 - 2 * y1 + y2
            if den > 0:
                dx = 0.5 * (y0 - y2) / den
                fi = f[i] + dx * 0.5 * (f[i + 1] - f[i - 1])
        out.append(Dropout(float(fi), float(prom), float(mag[i])))
    return tuple(out)


def detected_dropouts(model, speed: float, output: str, fmin: float = 0.5,
                      fmax: float = 50.0, n_points: int = 4000, min_depth_db: float = 3.0,
                      refine: bool = True) -> tuple[Dropout, ...]:
    """Locate the dropouts of a computed transfer function (exact delays).

    Parameters
    ----------
    model : VerticalModel
        The model.
    speed : float
        Forward speed (m/s).
    output : str
        Output name, e.g. ``"car6.z"``.
    fmin, fmax : float
        Band (Hz).
    n_points : int
        Grid points (linear spacing).
    min_depth_db : float
        Minimum depth (dB).
    refine : bool
        Refine each minimum with a bounded scalar minimisation of the exact ``|H|``.

    Returns
    -------
    tuple of Dropout
    """
    from scipy.optimize import minimize_scalar

    if not (0 <= fmin < fmax) or not np.isfinite(fmax):
        raise ValueError("need 0 <= fmin < fmax < inf")
    f = np.linspace(fmin, fmax, int(n_points))
    H = model.frequency_response(speed, frequencies_hz=f, outputs=[output]).frdata[0, 0]
    found = find_dropouts(f, H, min_depth_db)
    if not refine:
        return found
    df = f[1] - f[0]
    out = []
    for d in found:

        def mag(x):
            return float(np.abs(model.frequency_response(speed, frequencies_hz=[x],
                                                         outputs=[output]).frdata[0, 0, 0]))

        res = minimize_scalar(mag, bounds=(d.frequency_hz - 1.5 * df, d.frequency_hz + 1.5 * df),
                              method="bounded", options={"xatol": 1e-6})
        out.append(Dropout(float(res.x), d.depth_db, float(res.fun)))
    return tuple(out)


@dataclass(frozen=True)
class DropoutResponse:
    """Result of :func:`dropout_response`: frequency responses and their dropouts.

    Attributes
    ----------
    speed : float
        m/s.
    outputs : tuple of str
        Output names.
    analytic_hz : dict
        ``{output: [Hz, ...]}`` eq. 3-28 (bounce) or 3-29 (pitch) for the car of the output;
        empty for outputs that are not car-body bounce/pitch.
    detected : dict
        ``{output: tuple of Dropout}`` minima of the exact response (Hz, depth in dB below
        the lower neighbouring maximum).
    frequencies_hz : numpy.ndarray
        The frequency grid (Hz).
    exact : control.FrequencyResponseData
        Exact-delay response of the outputs to the track elevation.
    pade : control.FrequencyResponseData or None
        Response of the Padé state space on the same grid (None with ``pade=False``).
    order : int
        Padé order per wheelset gap of :attr:`pade`.
    """

    speed: float
    outputs: tuple[str, ...]
    analytic_hz: dict
    detected: dict
    frequencies_hz: np.ndarray = field(repr=False)
    exact: object = field(repr=False)
    pade: object = field(repr=False)
    order: int = 6

    @property
    def speed_kmh(self) -> float:
        """Speed (km/h)."""
        return self.speed / KMH

    def plot(self, **kwargs):
        """Bode plot with the dropouts marked: :func:`articss.plotting.dropout_bode_plot`.

        Parameters
        ----------
        **kwargs
            Passed to :func:`~articss.plotting.dropout_bode_plot` (``title`` and
            :func:`control.bode_plot` keywords).

        Returns
        -------
        control.ControlPlot
            ``control.bode_plot``'s figure, with eq. 3-28/3-29 as dotted lines and the
            detected minima as triangles.
        """
        return dropout_bode_plot(self, **kwargs)

    @functools.cached_property
    def control_plot(self):
        """The Bode plot, drawn on first access (deprecated: call :meth:`plot`)."""
        warnings.warn("DropoutResponse.control_plot (BodeDropouts.control_plot) is "
                      "deprecated: the result no longer draws when it is built; call "
                      ".plot() (articss.plotting.dropout_bode_plot)", FutureWarning,
                      stacklevel=2)
        return self.plot()

    @property
    def figure(self):
        """The figure of :attr:`control_plot` (deprecated: ``.plot().figure``)."""
        warnings.warn("DropoutResponse.figure (BodeDropouts.figure) is deprecated: call "
                      ".plot().figure (articss.plotting.dropout_bode_plot)", FutureWarning,
                      stacklevel=2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            return self.control_plot.figure

    def matches(self, tol_hz: float = 0.1) -> dict:
        """Pair each analytic dropout with the nearest detected one.

        Parameters
        ----------
        tol_hz : float
            Largest accepted distance (Hz).

        Returns
        -------
        dict
            ``{output: [(analytic_hz, detected_hz or None, depth_db or None), ...]}``.
        """
        out = {}
        for name, freqs in self.analytic_hz.items():
            found = self.detected.get(name, ())
            rows = []
            for fa in freqs:
                best = min(found, key=lambda d, fa=fa: abs(d.frequency_hz - fa), default=None)
                if best is not None and abs(best.frequency_hz - fa) <= tol_hz:
                    rows.append((fa, best.frequency_hz, best.depth_db))
                else:
                    rows.append((fa, None, None))
            out[name] = rows
        return out


def _car_number(output: str) -> int | None:
    m = re.match(r"car(\d+)[._]", output)
    return int(m.group(1)) if m else None


def dropout_response(vmodel, speed: float, outputs, f_hz, order: int = 6,
                     min_depth_db: float = 3.0, pade: bool = True) -> DropoutResponse:
    """Frequency responses (exact delays and Padé) with analytic and detected dropouts.

    Computes only; ``.plot()`` draws the Bode plot (:func:`articss.plotting.dropout_bode_plot`).

    Parameters
    ----------
    vmodel : VerticalModel
        The vertical model.
    speed : float
        Forward speed (m/s), > 0.
    outputs : str or sequence of str
        Output names (``"car6.z"``, ``"car6.pitch"``, ``"car6.z_acc"`` ...). Analytic
        dropouts are given for car-body bounce (eq. 3-28) and pitch (eq. 3-29) outputs.
    f_hz : array_like
        Frequency grid (Hz), > 0, increasing; fine enough to resolve the dropouts (they are
        sharp: a few thousand points over 0.5-20 Hz).
    order : int
        Padé order per wheelset gap for the state-space response.
    min_depth_db : float
        Minimum depth of a detected dropout (dB).
    pade : bool
        Also compute the Padé state space's response (default True).

    Returns
    -------
    DropoutResponse
    """
    import control

    f = check_frequency_grid(np.asarray(f_hz, dtype=float).ravel(), "f_hz", min_size=3)
    if f[0] <= 0:
        raise ValueError("f_hz must be > 0 (Hz): the Bode plot has a logarithmic axis")
    names = [outputs] if isinstance(outputs, str) else list(outputs)
    v = float(speed)
    exact = vmodel.frequency_response(v, frequencies_hz=f, outputs=names)
    approx = None
    if pade:
        ss = vmodel.state_space(v, delay="pade", order=order, outputs=names)
        approx = control.frequency_response(ss, 2 * np.pi * f)
    # Enough multiples n to reach the top of the grid for the longest support spacing.
    longest = max(c.length for c in vmodel.consist.cars)
    n_max = int(np.ceil(f[-1] * 2 * longest / v)) + 1
    analytic = dropout_frequencies(vmodel.consist, v, n_max=n_max, f_max=float(f[-1]))
    ana_out, det_out = {}, {}
    H = exact.frdata  # (n_out, 1, nf)
    for i, name in enumerate(names):
        det_out[name] = find_dropouts(f, H[i, 0], min_depth_db)
        car = _car_number(name)
        base = name.split("_")[0] if "_" in name.replace(".", "_", 1) else name
        kind = "pitch_hz" if "pitch" in base else "bounce_hz"
        ana_out[name] = [] if car is None or car not in analytic else [
            x for x in analytic[car][kind] if f[0] <= x <= f[-1]]
    return DropoutResponse(v, tuple(names), ana_out, det_out, f, exact, approx, int(order))
