"""One track profile seen by every wheelset of the consist, each at its own exact delay.

:func:`track_excitation` takes the track's alignment (m), cross-level (rad) and gauge
widening (m) along the track (sampled arrays, e.g. from :func:`articss.ride.track.random_profile`,
a :class:`articss.ride.track.DiscreteIrregularity`, or any function of the position) and
returns a :class:`TrackExcitation`: wheelset ``k`` at distance ``x_k`` behind the leading one
sees ``z(s(t) - x_k)`` when the leading wheelset has run ``s(t)``, and the rate
``V(t) z'(s(t) - x_k)`` (the nonlinear consist's creepages and dampers need both). No Padé
approximation: the delays are exact at any speed, ramps included.

Between samples a profile is a not-a-knot cubic spline (value and slope continuous; the
explicit solvers see a smooth input); outside the given range the track is perfect (zero),
optionally after a raised-cosine fade-in at the start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..checks import positive_scalar
from ..ride.track import DiscreteIrregularity

__all__ = ["TrackExcitation", "track_excitation", "random_track", "discrete_track", "SIGNALS",
           "DISCRETE_INPUTS", "RANDOM_BAND_M"]

#: The track signals, in the order of the nonlinear consist's inputs: alignment (m, +y left),
#: cross-level (rad, left rail high: rail-height difference / 2a), gauge widening (m).
SIGNALS = ("y_track", "crosslevel", "gauge")

# sample step (m) for a DiscreteIrregularity or a function of the position
_SAMPLE_M = 0.01

#: Discrete track inputs of :func:`discrete_track`.
DISCRETE_INPUTS = ("kink", "cosine", "twist")

#: Wavelength band of :func:`random_track` (m): EN 14363's D1 band of the lateral track
#: quality (3-25 m) widened to 70 m (D2), where the random track's spectra are given.
RANDOM_BAND_M = (3.0, 70.0)

# random-track sample step (m): 12 samples per shortest wavelength of the band
_RANDOM_DX_M = 0.25


@dataclass(frozen=True, eq=False)
class TrackExcitation:
    """A track profile and the consist's wheelset positions on it.

    Attributes
    ----------
    positions : numpy.ndarray
        Distance of each wheelset behind the leading one (m).
    x0, dx : float
        First position (m) and step of the common sample grid.
    coef : numpy.ndarray
        ``(4, 3, n + 1)`` cubic coefficients of each signal on each interval, with one zero
        interval before and after the profile (zero for a signal not given).
    given : tuple of bool
        Which of :data:`SIGNALS` were given.
    start : float
        Position of the leading wheelset on the profile at ``t = 0`` (m).
    """

    positions: np.ndarray
    x0: float
    dx: float
    coef: np.ndarray
    given: tuple
    start: float = 0.0

    @property
    def end(self) -> float:
        """Last position of the profile (m)."""
        return self.x0 + self.dx * (self.coef.shape[2] - 2)

    def __post_init__(self):
        # the given signals only, as one gather table (n + 1, 4, n_given): one fancy index
        # per evaluation fetches every wheelset's cubic, and Horner becomes two batched
        # products with the powers of the offset (fewer numpy calls for the solvers' single
        # points, where the per-call overhead is the cost)
        rows = [i for i, g in enumerate(self.given) if g]
        table = np.ascontiguousarray(self.coef[:, rows, :].transpose(2, 0, 1))
        # the position on the grid (in intervals, from the first padding one) of each
        # wheelset when the leading one is at the start
        off = (self.start - self.x0 + self.dx) - np.asarray(self.positions, float)
        object.__setattr__(self, "_given", (rows, table.reshape(table.shape[0], -1),
                                            off / self.dx, float(table.shape[0] - 1)))

    def _local(self, s, V):
        """The given signals and their rates, ``(n_ws, m, n_given)`` each."""
        _, table, off_u, top = self._given
        s = np.asarray(s, float)
        # the interval of every wheelset, clamped to the padding (zero) intervals outside the
        # profile, in floating point (integer arithmetic costs casts per call)
        u = off_u[:, None] + s[None, :] * (1.0 / self.dx)
        j = np.floor(u)
        np.maximum(j, 0.0, out=j)
        np.minimum(j, top, out=j)
        h = (u - j) * self.dx                                # offset in the interval (m)
        c = table[j.astype(np.intp)].reshape(h.shape + (4, -1))   # (n_ws, m, 4, n_given)
        # value and slope together: [h^3, h^2, h, 1] and [3 h^2, 2 h, 1, 0] times the cubic
        both = np.matmul(h[..., None, None] ** _POWERS * _FACTORS, c)   # (n_ws, m, 2, n_g)
        w, wd = both[..., 0, :], both[..., 1, :]
        wd *= np.asarray(V, float).reshape(1, -1, 1)
        return w, wd

    def at_distance(self, s, V):
        """The track under every wheelset when the leading one has run ``s``.

        Parameters
        ----------
        s : numpy.ndarray
            Distance run by the leading wheelset since ``t = 0`` (m), ``(m,)``.
        V : numpy.ndarray
            Speed (m/s), ``(m,)``.

        Returns
        -------
        w, w_dot : numpy.ndarray
            ``(3, n_ws, m)``: the signals (m, rad, m) and their rates.
        """
        rows = self._given[0]
        lw, lwd = self._local(s, V)
        w = np.zeros((3,) + lw.shape[:2])
        wd = np.zeros((3,) + lw.shape[:2])
        w[rows] = lw.transpose(2, 0, 1)
        wd[rows] = lwd.transpose(2, 0, 1)
        return w, wd

    def input_rows(self, n_ws: int) -> np.ndarray:
        """Rows of the consist's inputs that :meth:`fill_inputs` writes, in its order.

        Parameters
        ----------
        n_ws : int
            Number of wheelsets.

        Returns
        -------
        numpy.ndarray of int
            Positions in the input vector (alignment, cross-level, gauge, then the rates,
            each over the wheelsets) of ``(value or rate, wheelset, given signal)``.
        """
        rows = np.asarray(self._given[0], dtype=np.intp)
        k = np.arange(n_ws)
        val = rows[None, :] * n_ws + k[:, None]                 # (n_ws, n_given)
        return np.concatenate([val.ravel(), (val + 3 * n_ws).ravel()])

    def fill_inputs(self, s: float, V, u, idx) -> None:
        """Write the track at one distance into an input vector (the solvers' single point).

        Parameters
        ----------
        s : float
            Distance run by the leading wheelset (m).
        V : numpy.ndarray
            Speed (m/s), ``(1,)``.
        u : numpy.ndarray
            Input vector ``(n_inputs,)`` (a view of the column buffer), written in place;
            the rows of the signals not given are left as they are (zero).
        idx : numpy.ndarray
            :meth:`input_rows`.
        """
        w, wd = self._local(np.array([s]), V)
        u[idx] = np.concatenate([w.ravel(), wd.ravel()])

    def inputs(self, t, V) -> np.ndarray:
        """Track inputs of the nonlinear consist over a time grid (no actuators).

        Parameters
        ----------
        t : array_like
            Times (s), increasing, starting at 0 for the distance.
        V : float or callable
            Speed (m/s) or a function of time; the distance is its integral from 0 (trapezoid
            on ``t`` for a function).

        Returns
        -------
        numpy.ndarray
            ``(6 n_ws, len(t))``: alignment, cross-level, gauge, then their rates, each over
            the wheelsets (the order of :attr:`articss.nonlinear.NonlinearConsist.input_labels`).
        """
        t = np.asarray(t, float)
        s, v = distance(V, t)
        w, wd = self.at_distance(s, v)
        return np.concatenate([w.reshape(-1, t.size), wd.reshape(-1, t.size)])


_POWERS = np.array([[3.0, 2.0, 1.0, 0.0], [2.0, 1.0, 0.0, 0.0]])
_FACTORS = np.array([[1.0, 1.0, 1.0, 1.0], [3.0, 2.0, 1.0, 0.0]])


def distance(V, t):
    """Distance run since ``t = 0`` and the speed, at times ``t``.

    Parameters
    ----------
    V : float or callable
        m/s, or a function of time.
    t : numpy.ndarray
        Times (s), increasing.

    Returns
    -------
    s, v : numpy.ndarray
        m and m/s at ``t`` (for a function: trapezoid from 0 on a grid of at most 1 ms).
    """
    t = np.atleast_1d(np.asarray(t, float))
    if not callable(V):
        v = float(V)
        return v * t, np.full(t.shape, v)
    grid = np.union1d(np.linspace(0.0, max(float(t.max()), 0.0),
                                  max(2, int(math.ceil(max(float(t.max()), 0.0) / 1e-3)) + 1)),
                      t[t >= 0])
    vg = np.asarray(V(grid), float) * np.ones_like(grid)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (vg[1:] + vg[:-1]) * np.diff(grid))])
    return np.interp(t, grid, s), np.asarray(V(t), float) * np.ones_like(t)


def _samples(spec, what: str):
    """(x, z) samples of one signal: arrays, a DiscreteIrregularity or a function of x."""
    if isinstance(spec, DiscreteIrregularity):
        x = np.arange(spec.start - 0.5, spec.start + spec.length + 0.5 + _SAMPLE_M, _SAMPLE_M)
        return x, np.asarray(spec.profile(x), float)
    if isinstance(spec, tuple) and len(spec) == 2:
        x, z = (np.asarray(a, float) for a in spec)
        if x.ndim != 1 or x.shape != z.shape or x.size < 4:
            raise ValueError(f"{what}: give (x, z) as two 1-D arrays of the same length (>= 4)")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise ValueError(f"{what}: the profile holds NaN or inf")
        step = np.diff(x)
        if np.any(step <= 0) or np.ptp(step) > 1e-6 * step.mean():
            raise ValueError(f"{what}: positions x must be uniformly spaced and increasing")
        return x, z
    if callable(spec):
        raise ValueError(f"{what}: a function of the position needs its range: give "
                         "(x, f(x)) sampled on a uniform grid")
    raise ValueError(f"{what}: expected (x, z) arrays or a DiscreteIrregularity, got "
                     f"{type(spec).__name__}")


def track_excitation(model, *, alignment=None, crosslevel=None, gauge=None,
                     start_m: float = 0.0, fade_in_m: float = 0.0) -> TrackExcitation:
    """The track under every wheelset of a consist, from one profile per signal.

    Parameters
    ----------
    model : NonlinearConsist or LateralModel
        Gives the wheelset positions.
    alignment, crosslevel, gauge : tuple of arrays or DiscreteIrregularity, optional
        ``(x, z)`` on a uniform grid (m; z in m, rad for the cross-level: a rail-height
        difference divided by ``2a``, :attr:`articss.models.lateral.LateralModel.
        crosslevel_per_height`), or a discrete irregularity. Absent: perfect.
    start_m : float
        Position on the profiles of the leading wheelset at ``t = 0`` (m).
    fade_in_m : float
        Length of a raised-cosine fade-in from the first profile position (m), so that a
        random profile that does not start at zero gives no initial kick (0: none).

    Returns
    -------
    TrackExcitation

    Raises
    ------
    ValueError
        Profiles on different grids, bad arrays, nothing given.

    See Also
    --------
    articss.ride.track.random_profile, articss.ride.track.DiscreteIrregularity
    """
    lat = getattr(model, "lateral", model)
    positions = np.asarray(lat.wheelset_positions, float)
    specs = dict(zip(SIGNALS, (alignment, crosslevel, gauge), strict=True))
    samples = {k: _samples(v, k) for k, v in specs.items() if v is not None}
    if not samples:
        raise ValueError("track_excitation: give at least one of alignment, crosslevel, gauge")
    grids = [x for x, _ in samples.values()]
    x = grids[0]
    for other in grids[1:]:
        if other.size != x.size or np.max(np.abs(other - x)) > 1e-9 * max(1.0, np.ptp(x)):
            raise ValueError("track_excitation: give every signal on the same x grid")
    fade = float(fade_in_m)
    if not (math.isfinite(fade) and fade >= 0):
        raise ValueError(f"fade_in_m must be >= 0, got {fade_in_m!r}")
    window = np.ones_like(x)
    if fade > 0:
        positive_scalar(fade, "fade_in_m (m)")
        r = np.clip((x - x[0]) / fade, 0.0, 1.0)
        window = 0.5 * (1.0 - np.cos(np.pi * r))
    coef = np.zeros((4, len(SIGNALS), x.size + 1))
    for i, name in enumerate(SIGNALS):
        if name in samples:
            coef[:, i, 1:-1] = CubicSpline(x, samples[name][1] * window).c
    dx = float(np.mean(np.diff(x)))
    return TrackExcitation(positions, float(x[0]), dx, coef,
                           tuple(k in samples for k in SIGNALS), float(start_m))


def random_track(model, spectrum: str, length_m: float, *, seed=None,
                 components=("alignment", "crosslevel"), band_m=RANDOM_BAND_M,
                 fade_in_m: float = 20.0) -> TrackExcitation:
    """A random track synthesised in space from a shipped spectrum, under every wheelset.

    Each component is :func:`articss.ride.track.random_profile` of
    :func:`articss.ride.track.track_spectrum` (random phases, the band's variance exactly),
    sampled every 0.25 m; the cross-level's rail-height difference is turned into the angle
    the consist takes (``crosslevel_per_height``). The components get independent streams of
    one seed (``numpy.random.SeedSequence(seed).spawn``): the same seed gives the same track.

    Parameters
    ----------
    model : NonlinearConsist or LateralModel
        The consist (wheelset positions, the cross-level's ``2a``).
    spectrum : str
        A spectrum name of :data:`articss.ride.track.SPECTRUM_NAMES` with lateral components
        (``"erri-low"``, ``"erri-high"``, ``"fra1"`` ... ``"fra6"``; ``"chinese"`` alignment
        only).
    length_m : float
        Profile length (m): the leading wheelset's run plus the consist's length.
    seed : int, optional
        Random seed.
    components : sequence of {"alignment", "crosslevel"}
        The irregularities to synthesise.
    band_m : (float, float)
        Wavelength band (m), default :data:`RANDOM_BAND_M`.
    fade_in_m : float
        Raised-cosine fade-in at the start (m).

    Returns
    -------
    TrackExcitation

    Raises
    ------
    ValueError
        Unknown spectrum or component, a component the spectrum does not give, a bad length or
        band.

    See Also
    --------
    discrete_track, track_excitation, articss.ride.track.random_profile
    """
    from ..ride.track import random_profile, track_spectrum

    comps = tuple(components)
    bad = [c for c in comps if c not in ("alignment", "crosslevel")]
    if bad or not comps:
        raise ValueError(f"components must be some of ('alignment', 'crosslevel'), got "
                         f"{components!r}")
    length = positive_scalar(length_m, "length_m (m)")
    lo, hi = (float(b) for b in band_m)
    if not (0 < lo < hi <= length):
        raise ValueError(f"band_m must be 0 < min < max <= length ({length:g} m), got "
                         f"{band_m!r}")
    lat = getattr(model, "lateral", model)
    streams = np.random.SeedSequence(seed).spawn(len(comps))
    kw = {}
    for comp, stream in zip(comps, streams, strict=True):
        x, z = random_profile(track_spectrum(spectrum, comp), length, _RANDOM_DX_M,
                              seed=np.random.default_rng(stream), wavelength_min=lo,
                              wavelength_max=hi)
        kw[comp] = (x, z * (lat.crosslevel_per_height if comp == "crosslevel" else 1.0))
    return track_excitation(model, fade_in_m=fade_in_m, **kw)


def discrete_track(model, kind: str, amplitude_m: float, length_m: float, *,
                   start_m: float = 20.0) -> TrackExcitation:
    """A discrete lateral track input under every wheelset.

    * ``"kink"``: a triangular alignment error, rising linearly to ``amplitude_m`` over half
      the length and back (three kinks of the rail, angles ``2h/L``, ``-4h/L``, ``2h/L``);
    * ``"cosine"``: an alignment cosine ``h (1 - cos(2 pi xi/L))/2``
      (:class:`articss.ride.track.DiscreteIrregularity` ``"cosine-bump"``);
    * ``"twist"``: a cross-level twist, the rail-height difference (left high) rising
      linearly to ``amplitude_m`` over half the length and back (twist ``2h/L``).

    Parameters
    ----------
    model : NonlinearConsist or LateralModel
        The consist.
    kind : {"kink", "cosine", "twist"}
        The input.
    amplitude_m : float
        Peak alignment (m, +y left) or rail-height difference (m).
    length_m : float
        Length of the input along the track (m), > 0.
    start_m : float
        Where it starts, from the leading wheelset's position at ``t = 0`` (m).

    Returns
    -------
    TrackExcitation

    Raises
    ------
    ValueError
        Unknown kind, a non-finite amplitude, a length <= 0.

    See Also
    --------
    random_track, track_excitation
    """
    if kind not in DISCRETE_INPUTS:
        raise ValueError(f"discrete input must be one of {DISCRETE_INPUTS}, got {kind!r}")
    h = float(amplitude_m)
    if not math.isfinite(h):
        raise ValueError(f"amplitude_m must be finite (m), got {amplitude_m!r}")
    length = positive_scalar(length_m, "length_m (m)")
    start = float(start_m)
    if kind == "cosine":
        return track_excitation(model, alignment=DiscreteIrregularity(
            "cosine-bump", -h, length, start))
    x = np.arange(start - 0.5, start + length + 0.5 + _SAMPLE_M, _SAMPLE_M)
    xi = (x - start) / length
    z = h * np.clip(1.0 - np.abs(2.0 * xi - 1.0), 0.0, None)
    if kind == "kink":
        return track_excitation(model, alignment=(x, z))
    lat = getattr(model, "lateral", model)
    return track_excitation(model, crosslevel=(x, lat.crosslevel_per_height * z))
