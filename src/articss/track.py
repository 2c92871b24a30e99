"""Track irregularity spectra, shaping filters and discrete irregularities.

Conventions used throughout this module (see also ``docs/track-and-ride.md``):

* Spatial frequency ``Omega`` is in rad/m (``Omega = 2*pi/wavelength``); temporal frequency
  ``omega`` in rad/s, ``f`` in Hz; speed ``V`` in m/s, ``omega = Omega*V``.
* Every PSD is **one-sided**: the mean square is the integral over positive frequencies only,
  ``sigma**2 = int_0^inf S(Omega) dOmega``.  Spatial PSDs are in m**2/(rad/m), temporal PSDs in
  m**2/(rad/s) (``temporal``) or m**2/Hz (``temporal_hz``).
* Temporal PSD at constant speed: ``S_t(omega) = S(omega/V)/V`` (same variance).
* Shaping filters are driven by **unit-intensity white noise** ``w``, i.e.
  ``E[w(t) w(t+tau)] = delta(tau)`` (two-sided PSD 1 per Hz, one-sided PSD ``1/pi`` per rad/s).
  Then the one-sided output PSD is ``|G(j omega)|**2 / pi`` per rad/s, so the filter is scaled
  to ``|G(j omega)|**2 = pi * S_t(omega)`` and ``control.norm(G, 2)**2`` is the variance of the
  track elevation.  In a fixed-step simulation with step ``dt`` use ``w_k ~ N(0, 1/dt)``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import control
import numpy as np
from scipy import integrate

from .checks import check_speed as _speed
from .checks import positive_scalar as _positive_scalar

__all__ = [
    "TrackSpectrum",
    "ReportSpectrum",
    "FRASpectrum",
    "ERRISpectrum",
    "ChineseSpectrum",
    "track_spectrum",
    "SPECTRUM_NAMES",
    "DiscreteIrregularity",
    "random_profile",
]


# ----------------------------------------------------------------------------------------------
# validation helpers
# ----------------------------------------------------------------------------------------------
def _nonneg_array(x, name):
    """Return ``x`` as a float array, rejecting NaN and negative values (one-sided spectra)."""
    arr = np.asarray(x, dtype=float)
    if np.any(np.isnan(arr)):
        raise ValueError(f"{name} contains NaN")
    if np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0 (one-sided spectra are defined for positive "
                         f"frequencies only); got min {arr.min()!r}")
    return arr


def _scalar_out(arr):
    """0-d arrays come back as numpy scalars, like numpy ufuncs."""
    return arr[()] if arr.ndim == 0 else arr


# ----------------------------------------------------------------------------------------------
# spectra
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackSpectrum(ABC):
    """Base class of one-sided spatial track irregularity spectra.

    Subclasses implement :meth:`spatial` (m**2/(rad/m), ``Omega`` in rad/m) and may override
    :meth:`shaping_filter` when the spectrum is rational in ``Omega**2``.
    """

    @property
    @abstractmethod
    def name(self) -> str:
        """Short identifier, e.g. ``"fra4"`` or ``"erri-low"``."""

    @property
    def wavelength_range(self) -> tuple[float, float] | None:
        """Wavelength band (m) in which the source defines the spectrum, or None if unstated."""
        return None

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Spatial frequencies (rad/m) where the spectrum is not smooth (for integration)."""
        return ()

    @abstractmethod
    def spatial(self, Omega):
        """One-sided spatial PSD.

        Parameters
        ----------
        Omega : array_like
            Spatial frequency (rad/m), >= 0.

        Returns
        -------
        S : ndarray or float
            PSD in m**2/(rad/m), same shape as ``Omega``.
        """

    def temporal(self, omega, speed):
        """One-sided temporal PSD seen at constant speed, ``S(omega/V)/V``.

        Parameters
        ----------
        omega : array_like
            Circular frequency (rad/s), >= 0.
        speed : float
            Vehicle speed V (m/s), > 0.

        Returns
        -------
        S_t : ndarray or float
            PSD in m**2/(rad/s).
        """
        v = _speed(speed)
        omega = _nonneg_array(omega, "omega (rad/s)")
        return self.spatial(omega / v) / v

    def temporal_hz(self, f, speed):
        """One-sided temporal PSD per Hz, ``2*pi*temporal(2*pi*f, speed)``.

        Parameters
        ----------
        f : array_like
            Frequency (Hz), >= 0.
        speed : float
            Vehicle speed V (m/s), > 0.

        Returns
        -------
        S_f : ndarray or float
            PSD in m**2/Hz.
        """
        f = _nonneg_array(f, "f (Hz)")
        return 2.0 * np.pi * self.temporal(2.0 * np.pi * f, speed)

    def _band(self, wavelength_min, wavelength_max):
        """Resolve a wavelength band (m) to spatial frequencies (rad/m), validating it."""
        if wavelength_min is None or wavelength_max is None:
            rng = self.wavelength_range
            if rng is None:
                raise ValueError(f"{self.name}: the source states no validity band; pass "
                                 "wavelength_min and wavelength_max explicitly")
            wavelength_min = rng[0] if wavelength_min is None else wavelength_min
            wavelength_max = rng[1] if wavelength_max is None else wavelength_max
        lo = _positive_scalar(wavelength_min, "wavelength_min (m)")
        hi = _positive_scalar(wavelength_max, "wavelength_max (m)")
        if lo >= hi:
            raise ValueError(f"wavelength_min ({lo}) must be < wavelength_max ({hi})")
        return 2.0 * np.pi / hi, 2.0 * np.pi / lo

    def variance(self, wavelength_min=None, wavelength_max=None):
        """Mean square of the irregularity over a wavelength band (numerical integration).

        Parameters
        ----------
        wavelength_min, wavelength_max : float, optional
            Band edges (m).  Default: the source's validity band (:attr:`wavelength_range`);
            required when the source states none.

        Returns
        -------
        var : float
            ``int S(Omega) dOmega`` over the band, m**2.
        """
        om_lo, om_hi = self._band(wavelength_min, wavelength_max)
        # Integrate in ln(Omega): power-law spectra become smooth exponentials there.
        edges = [om_lo, *[b for b in self.breakpoints if om_lo < b < om_hi], om_hi]
        total = 0.0
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            val, _ = integrate.quad(lambda u: float(self.spatial(np.exp(u))) * np.exp(u),
                                    np.log(a), np.log(b), epsabs=0.0, epsrel=1e-11, limit=200)
            total += val
        return total

    def rms(self, wavelength_min=None, wavelength_max=None):
        """RMS of the irregularity over a wavelength band.

        Parameters
        ----------
        wavelength_min, wavelength_max : float, optional
            Band edges (m).  Default: the source's validity band (:attr:`wavelength_range`);
            required when the source states none.

        Returns
        -------
        rms : float
            ``sqrt(int S(Omega) dOmega)`` over the band, m.
        """
        return math.sqrt(self.variance(wavelength_min, wavelength_max))

    def shaping_filter(self, speed, derivatives=0):
        """Shaping filter from unit-intensity white noise to track elevation.

        Parameters
        ----------
        speed : float
            Vehicle speed (m/s), > 0.
        derivatives : int
            0, 1 or 2: also output ``"zdot_track"`` (m/s) and ``"zddot_track"`` (m/s**2).

        Returns
        -------
        sys : control.StateSpace
            Input ``"w"``, outputs ``"z_track"`` (m) [, ``"zdot_track"``, ``"zddot_track"``].

        Raises
        ------
        NotImplementedError
            The spectrum is not rational, so no finite-order shaping filter exists.
        """
        raise NotImplementedError(
            f"{self.name}: spectrum is not rational in Omega**2, so it has no finite-order "
            "shaping filter; use temporal()/temporal_hz() with frequency-domain analysis or "
            "random_profile() for time histories")


@dataclass(frozen=True)
class _TwoPoleSpectrum(TrackSpectrum):
    """Spectra of the form ``A*Oc**2 / ((Omega**2 + Or**2)(Omega**2 + Oc**2))``."""

    @property
    @abstractmethod
    def coefficients(self) -> tuple[float, float, float]:
        """``(A, Omega_c, Omega_r)``: A in m**2*rad/m, the corner frequencies in rad/m."""

    def spatial(self, Omega):
        a, oc, orr = self.coefficients
        om2 = _nonneg_array(Omega, "Omega (rad/m)") ** 2
        # Omega = 0 with Omega_r = 0 (FRA) is a genuine pole: return inf, not a warning.
        with np.errstate(divide="ignore"):
            out = a * oc**2 / ((om2 + orr**2) * (om2 + oc**2))
        return _scalar_out(np.asarray(out))

    def shaping_filter(self, speed, derivatives=0):
        """Shaping filter from unit-intensity white noise to track elevation.

        ``G(s) = sqrt(pi*A*V)*omega_c / ((s + omega_r)(s + omega_c))`` with
        ``omega_c = Omega_c*V``, ``omega_r = Omega_r*V``; for unit-intensity white noise
        (``E[w(t)w(t+tau)] = delta(tau)``) the output one-sided PSD is
        ``|G(j omega)|**2/pi = temporal(omega, V)`` and ``control.norm(G, 2)**2`` the variance.
        This is eq. 3-23 of the report times ``sqrt(pi)``.

        Parameters
        ----------
        speed : float
            Vehicle speed (m/s), > 0.
        derivatives : int
            0, 1 or 2: also output ``"zdot_track"`` (m/s) and ``"zddot_track"`` (m/s**2).
            The acceleration output has a direct feedthrough from ``w`` (D != 0), so its H2
            norm is infinite unless it is filtered (e.g. by an ISO weighting).

        Returns
        -------
        sys : control.StateSpace
            States ``"z_track"``, ``"zdot_track"``; input ``"w"``; outputs as above.
        """
        v = _speed(speed)
        if derivatives not in (0, 1, 2):
            raise ValueError(f"derivatives must be 0, 1 or 2, got {derivatives!r}")
        a, oc, orr = self.coefficients
        wc, wr = oc * v, orr * v
        gain = math.sqrt(math.pi * a * v) * wc
        # Phase-variable form with physical states (elevation, rate): keeps the rate and
        # acceleration available as outputs without differentiation.
        A = np.array([[0.0, 1.0], [-wr * wc, -(wr + wc)]])
        B = np.array([[0.0], [gain]])
        C = np.array([[1.0, 0.0], [0.0, 1.0], [-wr * wc, -(wr + wc)]])[: derivatives + 1]
        D = np.array([[0.0], [0.0], [gain]])[: derivatives + 1]
        outputs = ["z_track", "zdot_track", "zddot_track"][: derivatives + 1]
        return control.ss(A, B, C, D, inputs=["w"], outputs=outputs,
                          states=["z_track", "zdot_track"], name=f"track_{self.name}")


# Report Table 3-1 (White et al. [11]); class 6 printed value is 10x too large, see docstring.
_REPORT_AY = {4: 2.39e-5, 5: 9.35e-6, 6: 1.50e-6}
_REPORT_AY_PRINTED = {4: 2.39e-5, 5: 9.35e-6, 6: 1.50e-5}
_REPORT_OMEGA_C = 0.825
_REPORT_OMEGA_R = 2.06e-2


@dataclass(frozen=True)
class ReportSpectrum(_TwoPoleSpectrum):
    """Vertical profile spectrum of the report, eq. 3-22, with Table 3-1 (track classes 4-6).

    ``S(Omega) = A_y Omega_c**2 / ((Omega**2 + Omega_r**2)(Omega**2 + Omega_c**2))``,
    ``Omega_c = 0.825``, ``Omega_r = 0.0206`` rad/m, ``A_y`` in m**2*rad/m (printed "(m)" in
    the table: rad treated as dimensionless).  Class 4: 2.39e-5, class 5: 9.35e-6.

    **Class 6 correction.** Table 3-1 prints ``A_y = 1.50e-5`` for class 6, larger than class 5
    although better track classes have smaller roughness.  The class 4 and 5 values are both
    0.445 x the FRA ``A_v`` (converted to m**2); the same ratio on the FRA class 6 value
    (0.0339 cm**2*rad/m) gives 1.51e-6, so the print is taken as an exponent typo and
    the default is 1.50e-6.  ``printed=True`` gives the printed 1.50e-5.

    **One-sided.** The report does not say; it is taken as one-sided (variance = integral over
    Omega > 0), as in White et al. / Garg & Dukkipati, who fit it to the FRA spectra, which are
    one-sided, and as the report uses it (``|H|**2 * PSD`` integrated over 0-50 Hz).

    Parameters
    ----------
    track_class : int
        4, 5 or 6.
    printed : bool
        Use the value printed in Table 3-1 (matters for class 6 only).
    """

    track_class: int = 6
    printed: bool = False

    def __post_init__(self):
        if self.track_class not in _REPORT_AY:
            raise ValueError(f"report spectrum class must be 4, 5 or 6, got {self.track_class!r}")

    @property
    def name(self):
        return f"seed{self.track_class}" + ("-printed" if self.printed else "")

    @property
    def coefficients(self):
        table = _REPORT_AY_PRINTED if self.printed else _REPORT_AY
        return table[self.track_class], _REPORT_OMEGA_C, _REPORT_OMEGA_R


# FRA classes 1-6 (standards-notes): A in cm**2*rad/m.
_FRA_A = {
    "profile": (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339),
    "alignment": (3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339),
}
_FRA_K = 0.25
_FRA_OMEGA_C = 0.8245


@dataclass(frozen=True)
class FRASpectrum(_TwoPoleSpectrum):
    """US FRA track class spectra (classes 1-6), profile or alignment.

    ``S(Omega) = k A Omega_c**2 / (Omega**2 (Omega**2 + Omega_c**2))``, ``k = 0.25``,
    ``Omega_c = 0.8245`` rad/m, A tabulated in cm**2*rad/m and converted here to m**2*rad/m
    (x 1e-4), so S is in m**2/(rad/m); one-sided.  Defined for wavelengths 1.524-304.8 m
    (:attr:`wavelength_range`).  The ``1/Omega**2`` low-frequency asymptote makes the variance
    over all wavelengths infinite: the shaping filter has a pole at s = 0 and an infinite H2
    norm; only band-limited statistics are finite.

    Parameters
    ----------
    track_class : int
        1 (worst) to 6 (best).
    kind : {"profile", "alignment"}
        Vertical profile (``A_v``) or lateral alignment (``A_a``).
    """

    track_class: int = 6
    kind: str = "profile"

    def __post_init__(self):
        if self.kind not in _FRA_A:
            raise ValueError(f"FRA kind must be one of {sorted(_FRA_A)}, got {self.kind!r}")
        if self.track_class not in range(1, 7):
            raise ValueError(f"FRA class must be 1..6, got {self.track_class!r}")

    @property
    def name(self):
        return f"fra{self.track_class}" + ("" if self.kind == "profile" else f"-{self.kind}")

    @property
    def wavelength_range(self):
        return (1.524, 304.8)

    @property
    def coefficients(self):
        a_cm2 = _FRA_A[self.kind][self.track_class - 1]
        return _FRA_K * a_cm2 * 1e-4, _FRA_OMEGA_C, 0.0


_ERRI_A = {
    ("low", "vertical"): 4.032e-7,
    ("low", "alignment"): 2.119e-7,
    ("high", "vertical"): 1.080e-6,
    ("high", "alignment"): 6.125e-7,
}
_ERRI_OMEGA_C = 0.8246
_ERRI_OMEGA_R = 0.0206


@dataclass(frozen=True)
class ERRISpectrum(_TwoPoleSpectrum):
    """ERRI B176 spectra (German high-speed track), low or high disturbance.

    ``S(Omega) = A Omega_c**2 / ((Omega**2 + Omega_r**2)(Omega**2 + Omega_c**2))``,
    ``Omega_c = 0.8246``, ``Omega_r = 0.0206`` rad/m; A in m**2*rad/m: vertical 4.032e-7 (low)
    / 1.080e-6 (high), alignment 2.119e-7 / 6.125e-7.  One-sided: with this reading the RMS of
    the vertical profile over wavelengths 1-80 m is 2.074 mm (low) and 3.394 mm (high),
    matching the published check values 2.07 / 3.39 mm (two-sided would give 1.47 / 2.40 mm).

    Parameters
    ----------
    level : {"low", "high"}
        Disturbance level.
    kind : {"vertical", "alignment"}
        Vertical profile or lateral alignment.
    """

    level: str = "low"
    kind: str = "vertical"

    def __post_init__(self):
        if (self.level, self.kind) not in _ERRI_A:
            raise ValueError("ERRI spectrum needs level in ('low', 'high') and kind in "
                             f"('vertical', 'alignment'), got {self.level!r}, {self.kind!r}")

    @property
    def name(self):
        return f"erri-{self.level}" + ("" if self.kind == "vertical" else f"-{self.kind}")

    @property
    def coefficients(self):
        return _ERRI_A[(self.level, self.kind)], _ERRI_OMEGA_C, _ERRI_OMEGA_R


# TB/T 3352-2014: S(f) = A / f**n, f in cycles/m, S in mm**2/(cycle/m).
_CHINESE = {
    "vertical": ((0.0187, 0.0474, 0.1533),
                 (1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4),
                 (3.3891, 1.9271, 1.3643, 3.4516)),
    "alignment": ((0.045, 0.1234),
                  (3.9513e-3, 1.1047e-2, 7.5633e-4),
                  (1.867, 1.5354, 2.8171)),
}


@dataclass(frozen=True)
class ChineseSpectrum(TrackSpectrum):
    """Chinese ballastless high-speed track spectrum, TB/T 3352-2014.

    Piecewise power law in spatial frequency ``n_s = Omega/(2 pi)`` (cycles/m):
    ``S(n_s) = A_i / n_s**n_i`` in mm**2/(cycle/m), converted here to m**2/(rad/m) by
    ``S(Omega) = 1e-6 * S(Omega/(2 pi)) / (2 pi)``.  One-sided: the RMS over 2-200 m is
    1.220 mm (vertical) and 0.668 mm (alignment), the published check values.  Defined for
    wavelengths 2-200 m; outside, the end power laws are extrapolated (``spatial`` does not
    raise, so frequency grids may extend past the band; beware of the result).  Not rational:
    :meth:`shaping_filter` raises NotImplementedError.

    Parameters
    ----------
    kind : {"vertical", "alignment"}
        Vertical profile or lateral alignment.
    """

    kind: str = "vertical"

    def __post_init__(self):
        if self.kind not in _CHINESE:
            raise ValueError(f"Chinese kind must be one of {sorted(_CHINESE)}, got {self.kind!r}")

    @property
    def name(self):
        return "chinese" + ("" if self.kind == "vertical" else f"-{self.kind}")

    @property
    def wavelength_range(self):
        return (2.0, 200.0)

    @property
    def breakpoints(self):
        return tuple(2.0 * np.pi * b for b in _CHINESE[self.kind][0])

    def spatial(self, Omega):
        """One-sided spatial PSD.

        Parameters
        ----------
        Omega : array_like
            Spatial frequency (rad/m), >= 0.

        Returns
        -------
        S : ndarray or float
            PSD in m**2/(rad/m) (inf at Omega = 0).
        """
        om = _nonneg_array(Omega, "Omega (rad/m)")
        breaks, amp, expo = (np.asarray(v) for v in _CHINESE[self.kind])
        ns = om / (2.0 * np.pi)
        i = np.searchsorted(breaks, ns)
        with np.errstate(divide="ignore"):
            s_mm = amp[i] / ns ** expo[i]
        return _scalar_out(np.asarray(1e-6 * s_mm / (2.0 * np.pi)))


_FACTORY = {
    **{f"seed{c}": (lambda c=c, d="vertical": ReportSpectrum(c)) for c in (4, 5, 6)},
    **{f"fra{c}": (lambda c=c, d="vertical":
                   FRASpectrum(c, "profile" if d == "vertical" else "alignment"))
       for c in range(1, 7)},
    "erri-low": lambda d="vertical": ERRISpectrum("low", d),
    "erri-high": lambda d="vertical": ERRISpectrum("high", d),
    "chinese": lambda d="vertical": ChineseSpectrum(d),
}
SPECTRUM_NAMES = tuple(_FACTORY)
"""Names accepted by :func:`track_spectrum` (the CLI names)."""


def track_spectrum(name, direction="vertical"):
    """Build a track spectrum from its CLI name.

    Parameters
    ----------
    name : str
        ``seed4``, ``seed5``, ``seed6`` (report Table 3-1 classes 4-6, class 6 corrected),
        ``fra1`` .. ``fra6``, ``erri-low``, ``erri-high`` or ``chinese``.
    direction : {"vertical", "lateral"}
        Vertical profile or lateral alignment (the report set has no lateral spectrum).

    Returns
    -------
    spectrum : TrackSpectrum
        The spectrum object.

    Raises
    ------
    ValueError
        Unknown name or direction; the message lists the valid names.
    """
    if name not in _FACTORY:
        raise ValueError(f"unknown track spectrum {name!r}; valid names: "
                         + ", ".join(SPECTRUM_NAMES))
    if direction not in ("vertical", "lateral"):
        raise ValueError(f"direction must be 'vertical' or 'lateral', got {direction!r}")
    if direction == "lateral" and name.startswith("seed"):
        raise ValueError(f"{name}: the report's Table 3-1 gives a vertical profile spectrum only")
    kind = "vertical" if direction == "vertical" else "alignment"
    return _FACTORY[name](d=kind)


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
        return _scalar_out(np.where(inside, z, 0.0))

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
    om_lo, om_hi = spectrum._band(lam_min, lam_max)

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
