"""Track irregularity spectra: vertical profile, lateral alignment and cross-level.

The public home of these names is :mod:`articss.ride.track`, which re-exports all of them and
holds the factory :func:`articss.ride.track.track_spectrum` (import from there); this module holds
the spectrum classes so that ``track.py`` keeps a readable size.  The conventions are those
of :mod:`articss.ride.track` and ``docs/track-and-ride.md``: ``Omega`` in rad/m, one-sided PSDs,
shaping filters driven by unit-intensity white noise, ``|G(j omega)|**2 = pi * S_t(omega)``.

Components (the ``component`` argument of :func:`articss.ride.track.track_spectrum` and the
``component`` property of every spectrum):

* ``"vertical"``: vertical profile z (m), shaping-filter output ``"z_track"``;
* ``"alignment"``: lateral alignment y (m), lateral displacement of the track centre line,
  positive to the left (+y of the lateral model: x forward, y left, z up); output
  ``"track_alignment"``, the lateral model's input of that name;
* ``"crosslevel"``: cross-level.  By default (``quantity="difference"``) the rail-height
  difference ``dz = z_left - z_right`` (m, positive with the left rail high), output
  ``"dz_track"``; with ``quantity="angle"`` the cross-level angle
  ``phi = dz / (2 b0)`` (rad, positive roll about +x), output ``"track_crosslevel"`` (the
  lateral model's input), where ``b0``
  (``half_spacing``, default 0.75 m) is half the lateral spacing of the wheel-rail contact
  points.  The PSD of the angle is that of the difference divided by ``(2 b0)**2``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import control
import numpy as np
from scipy import integrate

from ..checks import check_speed as _speed
from ..checks import positive_scalar as _positive_scalar

__all__ = [
    "TrackSpectrum",
    "ReportSpectrum",
    "FRASpectrum",
    "FRACrossLevelSpectrum",
    "ERRISpectrum",
    "ERRICrossLevelSpectrum",
    "ChineseSpectrum",
    "CONTACT_HALF_SPACING",
]

CONTACT_HALF_SPACING = 0.75
"""Default ``b0`` (m): half the lateral spacing of the wheel-rail contact points (ERRI's b)."""

_CROSSLEVEL_QUANTITIES = ("difference", "angle")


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


def scalar_out(arr):
    """0-d arrays come back as numpy scalars, like numpy ufuncs."""
    return arr[()] if arr.ndim == 0 else arr


def _signal_names(signal):
    """Outputs and states of a filter of ``signal``, by the one naming rule (``_vel``/``_acc``
    outputs, ``_dot`` states): ``"z_track"`` -> ``["z_track", "z_track_vel", "z_track_acc"]``,
    ``["z_track", "z_track_dot"]``."""
    return [signal, f"{signal}_vel", f"{signal}_acc"], [signal, f"{signal}_dot"]


def _phase_variable_filter(gain, den, zero_at_origin, derivatives, signal, name):
    """``G(s) = gain * s**m / (s**n + a_{n-1} s**(n-1) + ... + a_0)``, m = 0 or 1, n - m = 2.

    ``den = (a_0, ..., a_{n-1})``.  Phase-variable form scaled by ``gain`` so the states are
    physical: [time integral of the signal (m = 1 only)], the signal, its rate.  The second
    derivative is the last state equation, with a direct feedthrough ``gain`` from ``w``.
    """
    if derivatives not in (0, 1, 2):
        raise ValueError(f"derivatives must be 0, 1 or 2, got {derivatives!r}")
    n, m = len(den), int(bool(zero_at_origin))
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = [-a for a in den]
    B = np.zeros((n, 1))
    B[-1, 0] = gain
    rows = [*np.eye(n), A[-1]]  # signal = state m, rate = state m+1, acceleration = last row
    C = np.array(rows[m: m + derivatives + 1])
    D = np.array([[0.0], [0.0], [gain]])[: derivatives + 1]
    names, state_pair = _signal_names(signal)
    states = ([f"{signal}_integral"] if m else []) + state_pair
    return control.ss(A, B, C, D, inputs=["w"], outputs=names[: derivatives + 1],
                      states=states, name=name)


# ----------------------------------------------------------------------------------------------
# base class
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackSpectrum(ABC):
    """Base class of one-sided spatial track irregularity spectra.

    Subclasses implement :meth:`spatial` (m**2/(rad/m), ``Omega`` in rad/m; rad**2/(rad/m)
    for a cross-level angle, see :attr:`unit`) and may override :meth:`shaping_filter` when
    the spectrum is rational in ``Omega**2``.
    """

    @property
    @abstractmethod
    def name(self) -> str:
        """Short identifier, e.g. ``"fra4"`` or ``"erri-low"``."""

    @property
    def component(self) -> str:
        """Irregularity described: ``"vertical"``, ``"alignment"`` or ``"crosslevel"``."""
        return "vertical"

    @property
    def unit(self) -> str:
        """Unit of the irregularity: ``"m"`` (``"rad"`` for a cross-level angle).

        The PSDs are in unit**2 per rad/m (spatial), per rad/s or per Hz (temporal); RMS
        values, profiles and shaping-filter outputs are in this unit.
        """
        return "m"

    @property
    def signal(self) -> str:
        """python-control name of the irregularity output of :meth:`shaping_filter`.

        The lateral and vertical models' track inputs, so that a filter connects to a
        consist by name: ``"z_track"`` (vertical), ``"track_alignment"`` (alignment),
        ``"track_crosslevel"`` (cross-level angle); ``"dz_track"`` for a cross-level height
        difference (m: scale it by ``crosslevel_per_height`` before it drives
        ``track_crosslevel``, rad). The rate and acceleration outputs add ``_vel``/``_acc``
        (``"track_alignment_vel"``); before issue 25 ``"y_track"``, ``"phi_track"``,
        ``"zdot_track"``, ``"zddot_track"``.
        """
        return {"vertical": "z_track", "alignment": "track_alignment"}[self.component]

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

    def spatial_band(self, wavelength_min=None, wavelength_max=None):
        """A wavelength band as spatial circular frequencies, validated.

        Parameters
        ----------
        wavelength_min, wavelength_max : float, optional
            Band edges (m). Default: the source's validity band (:attr:`wavelength_range`);
            required when the source states none.

        Returns
        -------
        tuple of float
            ``(Omega_lo, Omega_hi)`` in rad/m (``2 pi / wavelength_max``,
            ``2 pi / wavelength_min``).
        """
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
        om_lo, om_hi = self.spatial_band(wavelength_min, wavelength_max)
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
        """Shaping filter from unit-intensity white noise to the irregularity.

        Parameters
        ----------
        speed : float
            Vehicle speed (m/s), > 0.
        derivatives : int
            0, 1 or 2: also output the rate and the acceleration of :attr:`signal`.

        Returns
        -------
        sys : control.StateSpace
            Input ``"w"``, output :attr:`signal` (e.g. ``"z_track"``, m) [, rate, acceleration].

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
        return scalar_out(np.asarray(out))

    def shaping_filter(self, speed, derivatives=0):
        """Shaping filter from unit-intensity white noise to the irregularity.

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
            0, 1 or 2: also output the rate (e.g. ``"z_track_vel"``, m/s) and the acceleration
            (``"z_track_acc"``, m/s**2).  The acceleration output has a direct feedthrough from
            ``w`` (D != 0), so its H2 norm is infinite unless it is filtered (e.g. by an ISO
            weighting).

        Returns
        -------
        sys : control.StateSpace
            Input ``"w"``; outputs :attr:`signal` (``"z_track"`` vertical,
            ``"track_alignment"`` alignment, ``"dz_track"``/``"track_crosslevel"`` cross-level)
            [, rate, acceleration]; states the signal and its rate (e.g. ``"z_track"``,
            ``"z_track_dot"``).
        """
        v = _speed(speed)
        a, oc, orr = self.coefficients
        wc, wr = oc * v, orr * v
        gain = math.sqrt(math.pi * a * v) * wc
        # Phase-variable form with physical states (elevation, rate): keeps the rate and
        # acceleration available as outputs without differentiation.
        return _phase_variable_filter(gain, (wr * wc, wr + wc), False, derivatives,
                                      self.signal, f"track_{self.name}")


# ----------------------------------------------------------------------------------------------
# report spectrum (vertical only)
# ----------------------------------------------------------------------------------------------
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


# ----------------------------------------------------------------------------------------------
# cross-level: difference (m) or angle (rad)
# ----------------------------------------------------------------------------------------------
class _CrossLevel:
    """Shared by the cross-level spectra (dataclasses with ``quantity`` and ``half_spacing``).

    Each defines the PSD of the rail-height difference (m); ``quantity="angle"`` scales it by
    ``1/(2 b0)**2`` to the PSD of the angle ``dz/(2 b0)`` (rad).
    """

    def _check_crosslevel(self):
        if self.quantity not in _CROSSLEVEL_QUANTITIES:
            raise ValueError(f"cross-level quantity must be one of {_CROSSLEVEL_QUANTITIES} "
                             f"('difference': rail heights, m; 'angle': rad), got "
                             f"{self.quantity!r}")
        _positive_scalar(self.half_spacing, "half_spacing b0 (m)")

    @property
    def component(self):
        return "crosslevel"

    @property
    def unit(self):
        return "m" if self.quantity == "difference" else "rad"

    @property
    def signal(self):
        return "dz_track" if self.quantity == "difference" else "track_crosslevel"

    @property
    def _scale(self):
        """Factor from the difference PSD (m**2) to the PSD of :attr:`quantity`."""
        return 1.0 if self.quantity == "difference" else 1.0 / (2.0 * self.half_spacing) ** 2

    def _suffix(self):
        return "-crosslevel" + ("" if self.quantity == "difference" else "-angle")


# ----------------------------------------------------------------------------------------------
# FRA (US classes 1-6)
# ----------------------------------------------------------------------------------------------
# FRA classes 1-6 (standards-notes): A in cm**2*rad/m, Omega_s in rad/m.
_FRA_A = {
    "profile": (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339),
    "alignment": (3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339),
}
_FRA_OMEGA_S = (0.6046, 0.9308, 0.8520, 1.1312, 0.8209, 0.4380)
_FRA_K = 0.25
_FRA_OMEGA_C = 0.8245
_FRA_RANGE = (1.524, 304.8)


def _check_fra_class(track_class):
    if track_class not in range(1, 7):
        raise ValueError(f"FRA class must be 1..6, got {track_class!r}")


@dataclass(frozen=True)
class FRASpectrum(_TwoPoleSpectrum):
    """US FRA track class spectra (classes 1-6), profile or alignment.

    ``S(Omega) = k A Omega_c**2 / (Omega**2 (Omega**2 + Omega_c**2))``, ``k = 0.25``,
    ``Omega_c = 0.8245`` rad/m, A tabulated in cm**2*rad/m and converted here to m**2*rad/m
    (x 1e-4), so S is in m**2/(rad/m); one-sided.  Defined for wavelengths 1.524-304.8 m
    (:attr:`wavelength_range`).  The ``1/Omega**2`` low-frequency asymptote makes the variance
    over all wavelengths infinite: the shaping filter has a pole at s = 0 and an infinite H2
    norm; only band-limited statistics are finite.  Alignment (``A_a``) is the lateral
    displacement of the track (m, +y left), shaping-filter output ``"track_alignment"``; the
    cross-level spectrum is :class:`FRACrossLevelSpectrum`.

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
            hint = (" (cross-level: FRACrossLevelSpectrum, or track_spectrum(name, "
                    "'crosslevel'))" if self.kind in ("crosslevel", "cross-level") else "")
            raise ValueError(f"FRA kind must be one of {sorted(_FRA_A)}, got {self.kind!r}"
                             + hint)
        _check_fra_class(self.track_class)

    @property
    def name(self):
        return f"fra{self.track_class}" + ("" if self.kind == "profile" else f"-{self.kind}")

    @property
    def component(self):
        return "vertical" if self.kind == "profile" else "alignment"

    @property
    def wavelength_range(self):
        return _FRA_RANGE

    @property
    def coefficients(self):
        a_cm2 = _FRA_A[self.kind][self.track_class - 1]
        return _FRA_K * a_cm2 * 1e-4, _FRA_OMEGA_C, 0.0


@dataclass(frozen=True)
class FRACrossLevelSpectrum(_CrossLevel, _TwoPoleSpectrum):
    """US FRA cross-level spectrum (classes 1-6), as cited in vehicle-dynamics texts.

    ``S_c(Omega) = 4 k A_v Omega_c**2 / ((Omega**2 + Omega_c**2)(Omega**2 + Omega_s**2))``,
    ``k = 0.25``, ``Omega_c = 0.8245`` rad/m, ``A_v`` the profile coefficient (cm**2*rad/m,
    x 1e-4 to m**2*rad/m) and ``Omega_s`` per class (0.6046, 0.9308, 0.8520, 1.1312, 0.8209,
    0.4380 rad/m for classes 1-6).  It is the PSD of the **rail-height difference**
    ``dz = z_left - z_right`` in m**2/(rad/m), one-sided; ``quantity="angle"`` gives the PSD
    of ``dz/(2 b0)`` in rad**2/(rad/m).  Defined for wavelengths 1.524-304.8 m.

    Unlike the FRA profile and alignment there is **no pole at Omega = 0**: the spectrum
    tends to the finite ``4 k A_v/Omega_s**2`` at long wavelengths and to 4x the profile
    spectrum, ``4 k A_v Omega_c**2/Omega**4``, at short ones.  Its total variance
    ``2 pi k A_v Omega_c / (Omega_s (Omega_s + Omega_c))`` is finite, the shaping filter
    ``sqrt(4 pi k A_v V) omega_c / ((s + omega_s)(s + omega_c))`` is stable and its H2 norm
    is the RMS.  :attr:`coefficients` is ``(4 k A_v [x scale], Omega_c, Omega_s)``.

    Source: standards-notes, which mark this form as "commonly cited" and to be confirmed in
    a second source (not done: treat as unverified).

    Parameters
    ----------
    track_class : int
        1 (worst) to 6 (best).
    quantity : {"difference", "angle"}
        Rail-height difference (m) or cross-level angle ``dz/(2 b0)`` (rad).
    half_spacing : float
        ``b0`` (m), half the lateral spacing of the rail contact points; used for the angle.
    """

    track_class: int = 6
    quantity: str = "difference"
    half_spacing: float = CONTACT_HALF_SPACING

    def __post_init__(self):
        _check_fra_class(self.track_class)
        self._check_crosslevel()

    @property
    def name(self):
        return f"fra{self.track_class}" + self._suffix()

    @property
    def wavelength_range(self):
        return _FRA_RANGE

    @property
    def coefficients(self):
        a_v = _FRA_A["profile"][self.track_class - 1] * 1e-4
        return (4.0 * _FRA_K * a_v * self._scale, _FRA_OMEGA_C,
                _FRA_OMEGA_S[self.track_class - 1])


# ----------------------------------------------------------------------------------------------
# ERRI B176 (German high-speed track)
# ----------------------------------------------------------------------------------------------
_ERRI_A = {
    ("low", "vertical"): 4.032e-7,
    ("low", "alignment"): 2.119e-7,
    ("high", "vertical"): 1.080e-6,
    ("high", "alignment"): 6.125e-7,
}
_ERRI_OMEGA_C = 0.8246
_ERRI_OMEGA_R = 0.0206
_ERRI_OMEGA_S = 0.4380
ERRI_LEVELS = ("low", "high")


@dataclass(frozen=True)
class ERRISpectrum(_TwoPoleSpectrum):
    """ERRI B176 spectra (German high-speed track), low or high disturbance.

    ``S(Omega) = A Omega_c**2 / ((Omega**2 + Omega_r**2)(Omega**2 + Omega_c**2))``,
    ``Omega_c = 0.8246``, ``Omega_r = 0.0206`` rad/m; A in m**2*rad/m: vertical 4.032e-7 (low)
    / 1.080e-6 (high), alignment 2.119e-7 / 6.125e-7.  One-sided: with this reading the RMS of
    the vertical profile over wavelengths 1-80 m is 2.074 mm (low) and 3.394 mm (high),
    matching the published check values 2.07 / 3.39 mm (two-sided would give 1.47 / 2.40 mm).
    Alignment is the lateral displacement of the track (m, +y left), shaping-filter output
    ``"track_alignment"``; its RMS over 1-80 m is 1.504 mm (low) and 2.556 mm (high).  No validity
    band is stated.  The cross-level spectrum is :class:`ERRICrossLevelSpectrum`.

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
            hint = (" (cross-level: ERRICrossLevelSpectrum, or track_spectrum(name, "
                    "'crosslevel'))" if self.kind in ("crosslevel", "cross-level") else "")
            raise ValueError("ERRI spectrum needs level in ('low', 'high') and kind in "
                             f"('vertical', 'alignment'), got {self.level!r}, {self.kind!r}"
                             + hint)

    @property
    def name(self):
        return f"erri-{self.level}" + ("" if self.kind == "vertical" else f"-{self.kind}")

    @property
    def component(self):
        return self.kind

    @property
    def coefficients(self):
        return _ERRI_A[(self.level, self.kind)], _ERRI_OMEGA_C, _ERRI_OMEGA_R


@dataclass(frozen=True)
class ERRICrossLevelSpectrum(_CrossLevel, TrackSpectrum):
    """ERRI B176 cross-level spectrum (German high-speed track), low or high disturbance.

    The source formula is that of the cross-level **angle** with ``b = 0.75`` m:
    ``S_phi(Omega) = (A_v/b**2) Omega_c**2 Omega**2 /
    ((Omega**2 + Omega_r**2)(Omega**2 + Omega_c**2)(Omega**2 + Omega_s**2))``,
    ``Omega_c = 0.8246``, ``Omega_r = 0.0206``, ``Omega_s = 0.4380`` rad/m, ``A_v`` the
    vertical coefficient (4.032e-7 low, 1.080e-6 high, m**2*rad/m).  ``A_v/b**2`` is in rad/m,
    so ``S_phi`` is in rad**2/(rad/m): an angle, not a height (a PSD of heights would need
    m**2).  We read it as ``phi = dz/(2 b)`` with ``b`` half the contact-point spacing, so the
    **rail-height difference** (the default ``quantity``) has the ``b``-free PSD
    ``S_dz = 4 b**2 S_phi = 4 A_v Omega_c**2 Omega**2 / (...)`` m**2/(rad/m), 4x the vertical
    spectrum at short wavelengths like the FRA form; ``quantity="angle"`` divides by
    ``(2 b0)**2`` again (``b0 = half_spacing``, so the default reproduces the source formula).

    One-sided; no validity band stated.  ``S -> 0`` as ``Omega**2`` at long wavelengths (no
    pole at 0).  The shaping filter is third order with a zero at s = 0,
    ``G(s) = sqrt(pi A V) omega_c s / ((s + omega_r)(s + omega_c)(s + omega_s))`` with
    ``A = 4 A_v [x 1/(2 b0)**2 for the angle]``, and its H2 norm is the total RMS.
    :attr:`coefficients` is ``(A, Omega_c, Omega_r, Omega_s)``.

    Parameters
    ----------
    level : {"low", "high"}
        Disturbance level.
    quantity : {"difference", "angle"}
        Rail-height difference (m) or cross-level angle ``dz/(2 b0)`` (rad).
    half_spacing : float
        ``b0`` (m), half the lateral spacing of the rail contact points; used for the angle.
    """

    level: str = "low"
    quantity: str = "difference"
    half_spacing: float = CONTACT_HALF_SPACING

    def __post_init__(self):
        if self.level not in ERRI_LEVELS:
            raise ValueError(f"ERRI level must be one of {ERRI_LEVELS}, got {self.level!r}")
        self._check_crosslevel()

    @property
    def name(self):
        return f"erri-{self.level}" + self._suffix()

    @property
    def coefficients(self) -> tuple[float, float, float, float]:
        """``(A, Omega_c, Omega_r, Omega_s)``: A in m**2*rad/m (rad**2*rad/m for the angle)."""
        a_v = _ERRI_A[(self.level, "vertical")]
        return 4.0 * a_v * self._scale, _ERRI_OMEGA_C, _ERRI_OMEGA_R, _ERRI_OMEGA_S

    def spatial(self, Omega):
        """One-sided spatial PSD.

        Parameters
        ----------
        Omega : array_like
            Spatial frequency (rad/m), >= 0.

        Returns
        -------
        S : ndarray or float
            PSD in m**2/(rad/m) (difference) or rad**2/(rad/m) (angle); 0 at Omega = 0.
        """
        a, oc, orr, oss = self.coefficients
        om2 = _nonneg_array(Omega, "Omega (rad/m)") ** 2
        out = a * oc**2 * om2 / ((om2 + orr**2) * (om2 + oc**2) * (om2 + oss**2))
        return scalar_out(np.asarray(out))

    def shaping_filter(self, speed, derivatives=0):
        """Shaping filter from unit-intensity white noise to the cross-level.

        ``G(s) = sqrt(pi A V) omega_c s / ((s + omega_r)(s + omega_c)(s + omega_s))``,
        ``omega_i = Omega_i V``: ``|G(j omega)|**2/pi = temporal(omega, V)`` and
        ``control.norm(G, 2)**2`` is the variance.

        Parameters
        ----------
        speed : float
            Vehicle speed (m/s), > 0.
        derivatives : int
            0, 1 or 2: also output the rate (``"dz_track_vel"`` m/s or
            ``"track_crosslevel_vel"`` rad/s) and the acceleration (``"dz_track_acc"``/
            ``"track_crosslevel_acc"``, with a direct
            feedthrough from ``w``).

        Returns
        -------
        sys : control.StateSpace
            Input ``"w"``; outputs :attr:`signal` (``"dz_track"`` m or ``"track_crosslevel"``
            rad)
            [, rate, acceleration]; states the time integral of the signal
            (``"dz_track_integral"``), the signal and its rate.
        """
        v = _speed(speed)
        a, oc, orr, oss = self.coefficients
        wc, wr, ws = oc * v, orr * v, oss * v
        gain = math.sqrt(math.pi * a * v) * wc
        den = (wr * wc * ws, wr * wc + wr * ws + wc * ws, wr + wc + ws)
        return _phase_variable_filter(gain, den, True, derivatives, self.signal,
                                      f"track_{self.name}")


# ----------------------------------------------------------------------------------------------
# Chinese TB/T 3352-2014 (vertical and alignment only)
# ----------------------------------------------------------------------------------------------
# TB/T 3352-2014: S(f) = A / f**n, f in cycles/m, S in mm**2/(cycle/m).
_CHINESE = {
    "vertical": ((0.0187, 0.0474, 0.1533),
                 (1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4),
                 (3.3891, 1.9271, 1.3643, 3.4516)),
    "alignment": ((0.045, 0.1234),
                  (3.9513e-3, 1.1047e-2, 7.5633e-4),
                  (1.867, 1.5354, 2.8171)),
}
CHINESE_NO_CROSSLEVEL = ("standards-notes, the reference used, gives no TB/T 3352 "
                          "cross-level coefficients, only vertical and alignment ones")


@dataclass(frozen=True)
class ChineseSpectrum(TrackSpectrum):
    """Chinese ballastless high-speed track spectrum, TB/T 3352-2014.

    Piecewise power law in spatial frequency ``n_s = Omega/(2 pi)`` (cycles/m):
    ``S(n_s) = A_i / n_s**n_i`` in mm**2/(cycle/m), converted here to m**2/(rad/m) by
    ``S(Omega) = 1e-6 * S(Omega/(2 pi)) / (2 pi)``.  One-sided: the RMS over 2-200 m is
    1.220 mm (vertical) and 0.668 mm (alignment), the published check values.  Defined for
    wavelengths 2-200 m; outside, the end power laws are extrapolated (``spatial`` does not
    raise, so frequency grids may extend past the band; beware of the result).  Not rational:
    :meth:`shaping_filter` raises NotImplementedError.  The standard also has cross-level and
    gauge spectra, but the reference gives no coefficients for them: ``kind="crosslevel"``
    raises ValueError.

    Parameters
    ----------
    kind : {"vertical", "alignment"}
        Vertical profile or lateral alignment (m, +y left).
    """

    kind: str = "vertical"

    def __post_init__(self):
        if self.kind not in _CHINESE:
            why = (f" ({CHINESE_NO_CROSSLEVEL})" if self.kind in ("crosslevel", "cross-level")
                   else "")
            raise ValueError(f"Chinese kind must be one of {sorted(_CHINESE)}, got "
                             f"{self.kind!r}{why}")

    @property
    def name(self):
        return "chinese" + ("" if self.kind == "vertical" else f"-{self.kind}")

    @property
    def component(self):
        return self.kind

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
        return scalar_out(np.asarray(1e-6 * s_mm / (2.0 * np.pi)))
