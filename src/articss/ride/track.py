"""Track irregularity spectra, shaping filters and discrete irregularities.

Public API for track inputs.  The spectrum classes and :func:`track_spectrum` are defined in
:mod:`articss.ride.track_spectra` and re-exported here (import them from ``articss.ride.track``);
discrete irregularities and random profiles are defined here.

Conventions used throughout (see also ``docs/track-and-ride.md``):

* Spatial frequency ``Omega`` is in rad/m (``Omega = 2*pi/wavelength``); temporal frequency
  ``omega`` in rad/s, ``f`` in Hz; speed ``V`` in m/s, ``omega = Omega*V``.
* Every PSD is **one-sided**: the mean square is the integral over positive frequencies only,
  ``sigma**2 = int_0^inf S(Omega) dOmega``.  Spatial PSDs are in m**2/(rad/m), temporal PSDs in
  m**2/(rad/s) (``temporal``) or m**2/Hz (``temporal_hz``); rad**2 instead of m**2 for a
  cross-level angle (``spectrum.unit == "rad"``).
* Components (``track_spectrum(name, component)``): ``"vertical"`` profile z (m, the
  default), ``"alignment"`` y (m, +y left), ``"crosslevel"`` rail-height difference
  ``z_left - z_right`` (m), or with ``quantity="angle"`` the angle ``dz/(2 b0)`` (rad).
* Temporal PSD at constant speed: ``S_t(omega) = S(omega/V)/V`` (same variance).
* Shaping filters are driven by **unit-intensity white noise** ``w``, i.e.
  ``E[w(t) w(t+tau)] = delta(tau)`` (two-sided PSD 1 per Hz, one-sided PSD ``1/pi`` per rad/s).
  Then the one-sided output PSD is ``|G(j omega)|**2 / pi`` per rad/s, so the filter is scaled
  to ``|G(j omega)|**2 = pi * S_t(omega)`` and ``control.norm(G, 2)**2`` is the variance of the
  track irregularity.  In a fixed-step simulation with step ``dt`` use ``w_k ~ N(0, 1/dt)``.
  The output is named by ``spectrum.signal``, the model's track input it drives
  (``"z_track"``, ``"track_alignment"``, ``"track_crosslevel"``; ``"dz_track"`` for a
  rail-height difference).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from types import MappingProxyType

import numpy as np

from ..checks import check_speed as _speed
from ..checks import positive_scalar as _positive_scalar
from .track_spectra import (
    CHINESE_NO_CROSSLEVEL,
    CONTACT_HALF_SPACING,
    ERRI_LEVELS,
    ChineseSpectrum,
    ERRICrossLevelSpectrum,
    ERRISpectrum,
    FRACrossLevelSpectrum,
    FRASpectrum,
    ReportSpectrum,
    TrackSpectrum,
    scalar_out,
)

__all__ = [
    "TrackSpectrum",
    "ReportSpectrum",
    "FRASpectrum",
    "FRACrossLevelSpectrum",
    "ERRISpectrum",
    "ERRICrossLevelSpectrum",
    "ChineseSpectrum",
    "track_spectrum",
    "SPECTRUM_NAMES",
    "COMPONENTS",
    "SPECTRUM_COMPONENTS",
    "CONTACT_HALF_SPACING",
    "DiscreteIrregularity",
    "random_profile",
]


# ----------------------------------------------------------------------------------------------
# factory: name and component -> spectrum
# ----------------------------------------------------------------------------------------------
COMPONENTS = ("vertical", "alignment", "crosslevel")
"""Values of the ``component`` argument of :func:`track_spectrum` (vertical is the default)."""

_FACTORY = {
    **{f"seed{c}": {"vertical": partial(ReportSpectrum, c)} for c in (4, 5, 6)},
    **{f"fra{c}": {"vertical": partial(FRASpectrum, c, "profile"),
                   "alignment": partial(FRASpectrum, c, "alignment"),
                   "crosslevel": partial(FRACrossLevelSpectrum, c)} for c in range(1, 7)},
    **{f"erri-{lv}": {"vertical": partial(ERRISpectrum, lv, "vertical"),
                      "alignment": partial(ERRISpectrum, lv, "alignment"),
                      "crosslevel": partial(ERRICrossLevelSpectrum, lv)} for lv in ERRI_LEVELS},
    "chinese": {"vertical": partial(ChineseSpectrum, "vertical"),
                "alignment": partial(ChineseSpectrum, "alignment")},
}
_WHY_MISSING = {
    "seed": "the report's Table 3-1 gives a vertical profile spectrum only",
    "chinese": CHINESE_NO_CROSSLEVEL,
}

SPECTRUM_NAMES = tuple(_FACTORY)
"""Names accepted by :func:`track_spectrum` (the CLI names)."""

SPECTRUM_COMPONENTS = MappingProxyType({n: tuple(m) for n, m in _FACTORY.items()})
"""Read-only mapping: spectrum name -> the components :func:`track_spectrum` offers for it."""


def track_spectrum(name, component="vertical"):
    """Build a track spectrum from its CLI name and the irregularity component.

    Parameters
    ----------
    name : str
        ``seed4``, ``seed5``, ``seed6`` (report Table 3-1 classes 4-6, class 6 corrected),
        ``fra1`` .. ``fra6``, ``erri-low``, ``erri-high`` or ``chinese``.
    component : {"vertical", "alignment", "crosslevel"}
        ``"vertical"`` (default): vertical profile, m.  ``"alignment"``: lateral alignment,
        m (+y left).  ``"crosslevel"``: rail-height difference ``z_left - z_right``, m (for
        the angle in rad use ``dataclasses.replace(spec, quantity="angle")`` or the class
        with ``quantity="angle"``).  Offered: ``seed*`` vertical only; ``fra*`` and
        ``erri-*`` all three; ``chinese`` vertical and alignment (see
        :data:`SPECTRUM_COMPONENTS`).

    Returns
    -------
    spectrum : TrackSpectrum
        The spectrum object: :class:`ReportSpectrum`, :class:`FRASpectrum`,
        :class:`FRACrossLevelSpectrum`, :class:`ERRISpectrum`,
        :class:`ERRICrossLevelSpectrum` or :class:`ChineseSpectrum`; its ``component``
        equals the argument.

    Raises
    ------
    ValueError
        Unknown name (the message lists the valid names), unknown component (lists
        :data:`COMPONENTS`), or a component the source does not give (lists the components
        offered for that name).
    """
    if name not in _FACTORY:
        raise ValueError(f"unknown track spectrum {name!r}; valid names: "
                         + ", ".join(SPECTRUM_NAMES))
    if component not in COMPONENTS:
        hint = (" ('lateral' was split into 'alignment' and 'crosslevel')"
                if component == "lateral" else "")
        raise ValueError(f"unknown track irregularity component {component!r}{hint}; valid "
                         "components: " + ", ".join(COMPONENTS))
    makers = _FACTORY[name]
    if component not in makers:
        why = _WHY_MISSING["seed" if name.startswith("seed") else name]
        raise ValueError(f"{name}: no {component} spectrum ({why}); valid components for "
                         f"{name}: " + ", ".join(makers))
    return makers[component]()


# ----------------------------------------------------------------------------------------------
# discrete irregularities (report eq. 3-25 .. 3-27)
# ----------------------------------------------------------------------------------------------
_DISCRETE_KINDS = ("rectified-sine", "cosine-bump", "sine-section")


@dataclass(frozen=True)
class DiscreteIrregularity:
    """Isolated track irregularity of the report, eq. 3-25 .. 3-27, parametrised by length.

    With ``xi = x - start`` and ``L = length`` (the report's pulse width is ``t_p = L/V``):

    * ``"rectified-sine"`` (3-25, rail joint): ``h (|cos(pi xi/L)| - 1)``, a dip of depth h
      at ``xi = L/2`` with slope discontinuities at the ends;
    * ``"cosine-bump"`` (3-26, weak subgrade): ``0.5 h (cos(2 pi xi/L) - 1)``, a smooth dip of
      depth h at ``xi = L/2``;
    * ``"sine-section"`` (3-27, grade crossing, crossover): ``h sin(pi xi/(2 L))``, rising to h
      at ``xi = L``; as in the report it is zero for ``xi > L``, i.e. it drops back by h at
      the end (a step).

    All are zero for ``xi <= 0`` and ``xi > L``.

    Parameters
    ----------
    kind : {"rectified-sine", "cosine-bump", "sine-section"}
        Shape.
    amplitude : float
        h_r, h_c or h_s (m); negative values flip the shape.
    length : float
        Spatial extent L (m), > 0.
    start : float
        Position of the start along the track (m).
    """

    kind: str
    amplitude: float
    length: float
    start: float = 0.0

    def __post_init__(self):
        if self.kind not in _DISCRETE_KINDS:
            raise ValueError(f"kind must be one of {_DISCRETE_KINDS}, got {self.kind!r}")
        if not math.isfinite(float(self.amplitude)) or not math.isfinite(float(self.start)):
            raise ValueError("amplitude and start must be finite")
        _positive_scalar(self.length, "length (m)")

    def pulse_width(self, speed):
        """Duration of the irregularity at a speed, the report's ``t_p``.

        Parameters
        ----------
        speed : float
            Vehicle speed (m/s), > 0.

        Returns
        -------
        t_p : float
            ``length / speed`` (s).
        """
        return self.length / _speed(speed)

    def profile(self, x):
        """Elevation as a function of position.

        Parameters
        ----------
        x : array_like
            Position along the track (m).

        Returns
        -------
        z : ndarray or float
            Irregularity (m), zero outside ``(start, start + length]``.
        """
        x = np.asarray(x, dtype=float)
        if np.any(np.isnan(x)):
            raise ValueError("x contains NaN")
        xi = (x - self.start) / self.length
        h = float(self.amplitude)
        if self.kind == "rectified-sine":
            z = h * (np.abs(np.cos(np.pi * xi)) - 1.0)
        elif self.kind == "cosine-bump":
            z = 0.5 * h * (np.cos(2.0 * np.pi * xi) - 1.0)
        else:
            z = h * np.sin(0.5 * np.pi * xi)
        inside = (xi > 0.0) & (xi <= 1.0)
        return scalar_out(np.where(inside, z, 0.0))

    def at_time(self, t, speed):
        """Elevation seen by a wheel passing at constant speed, ``profile(speed*t)``.

        Parameters
        ----------
        t : array_like
            Time (s); the wheel is at ``x = speed*t``.
        speed : float
            Vehicle speed (m/s), > 0.

        Returns
        -------
        z : ndarray or float
            Irregularity (m), zero outside ``(start/V, start/V + t_p]``.
        """
        return self.profile(_speed(speed) * np.asarray(t, dtype=float))


# ----------------------------------------------------------------------------------------------
# random profiles
# ----------------------------------------------------------------------------------------------
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)


def random_profile(spectrum, length, dx, seed=None, *, wavelength_min=None,
                   wavelength_max=None, amplitudes="deterministic"):
    """Synthesise a stationary random track profile from a spectrum.

    Sum of cosines at the Fourier frequencies ``Omega_k = 2 pi k / L`` of the profile length
    (evaluated with an inverse FFT, so the profile is periodic with period L), with uniform
    random phases.  Each component carries the spectrum's power in its frequency bin
    ``[Omega_k -+ dOmega/2]`` clipped to the band, so the component variances add up to
    ``spectrum.variance(wavelength_min, wavelength_max)``.

    Parameters
    ----------
    spectrum : TrackSpectrum
        One-sided spatial spectrum.
    length : float
        Profile length (m); rounded to a whole number of samples ``N = round(length/dx)``.
    dx : float
        Sample spacing (m).
    seed : int, numpy.random.Generator or None
        Random source.
    wavelength_min, wavelength_max : float, optional
        Represented band (m).  Defaults: ``max(2*dx, source minimum)`` and
        ``min(N*dx, source maximum)``; must satisfy ``2*dx <= wavelength_min`` (Nyquist) and
        ``wavelength_max <= N*dx``.
    amplitudes : {"deterministic", "rayleigh"}
        ``"deterministic"``: amplitudes ``sqrt(2 * bin power)``, random phases only; the
        mean square over the profile then equals the band variance exactly (orthogonality of
        the Fourier components over one period), though the profile is not exactly Gaussian.
        ``"rayleigh"``: complex Gaussian coefficients (Rayleigh amplitudes), a Gaussian
        process whose mean square matches the band variance only in expectation.

    Returns
    -------
    x : ndarray
        Positions (m), ``N`` samples from 0.
    z : ndarray
        Profile elevation (m).
    """
    if not isinstance(spectrum, TrackSpectrum):
        raise TypeError(f"spectrum must be a TrackSpectrum, got {type(spectrum).__name__}")
    dx = _positive_scalar(dx, "dx (m)")
    length = _positive_scalar(length, "length (m)")
    if amplitudes not in ("deterministic", "rayleigh"):
        raise ValueError(f"amplitudes must be 'deterministic' or 'rayleigh', got {amplitudes!r}")
    n = int(round(length / dx))
    if n < 8:
        raise ValueError(f"length/dx = {length / dx:g} gives fewer than 8 samples")
    total = n * dx
    src = spectrum.wavelength_range or (0.0, np.inf)
    lam_min = max(2.0 * dx, src[0]) if wavelength_min is None else float(wavelength_min)
    lam_max = min(total, src[1]) if wavelength_max is None else float(wavelength_max)
    if lam_min < 2.0 * dx * (1 - 1e-12):
        raise ValueError(f"wavelength_min {lam_min} m is below the Nyquist limit 2*dx = {2 * dx}")
    if lam_max > total * (1 + 1e-12):
        raise ValueError(f"wavelength_max {lam_max} m exceeds the profile length {total} m")
    om_lo, om_hi = spectrum.spatial_band(lam_min, lam_max)

    d_om = 2.0 * np.pi / total
    k = np.arange(1, (n - 1) // 2 + 1)  # skip DC and (even n) the Nyquist bin
    om_k = k * d_om
    lo = np.clip(om_k - 0.5 * d_om, om_lo, om_hi)
    hi = np.clip(om_k + 0.5 * d_om, om_lo, om_hi)
    keep = hi > lo
    k, lo, hi = k[keep], lo[keep], hi[keep]
    if k.size == 0:
        raise ValueError("no Fourier component of the profile lies in the wavelength band")
    # Bin power by 8-point Gauss-Legendre: bins are narrow, the spectra smooth within them.
    mid, half = 0.5 * (hi + lo), 0.5 * (hi - lo)
    nodes = mid[:, None] + half[:, None] * _GL_NODES[None, :]
    power = half * (spectrum.spatial(nodes) @ _GL_WEIGHTS)

    rng = np.random.default_rng(seed)
    if amplitudes == "deterministic":
        coef = np.sqrt(2.0 * power) * np.exp(2j * np.pi * rng.random(k.size))
    else:
        coef = np.sqrt(power) * (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size))
    spec = np.zeros(n // 2 + 1, dtype=complex)
    spec[k] = 0.5 * n * coef  # irfft: z_j = sum_k |coef_k| cos(Omega_k x_j + arg coef_k)
    z = np.fft.irfft(spec, n=n)
    return np.arange(n) * dx, z
