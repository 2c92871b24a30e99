"""Equivalent conicity (EN 15302) from a contact table or a rolling-radius difference.

Methods (``method=``):

* ``"en15302"`` (default): the standard's principle. A free wheelset rolling without slip
  obeys ``y'' = -delta_r(y) / (2 e r0)`` along the track; its energy integral gives
  ``psi**2 = (C - S(y)) / (e r0)`` with ``S(y) = int delta_r dy`` measured from the
  equilibrium ``y0`` (the zero of ``delta_r`` the centred wheelset settles into). For an
  amplitude ``A`` the turning points ``y1 < y0 < y2`` satisfy ``S(y1) = S(y2) = C`` and
  ``y2 - y1 = 2 A`` (asymmetric pairs oscillate about ``(y1 + y2)/2``, not about 0); the
  wavelength is ``L = 2 sqrt(e r0) int dy / sqrt(C - S)`` and Klingel's formula
  ``L = 2 pi sqrt(e r0 / tan_gamma_e)`` gives ``tan_gamma_e = pi**2 / (int dy/sqrt(C-S))**2``
  (``e`` and ``r0`` cancel; they only scale the wavelength reported).
* ``"harmonic"``: describing-function (harmonic) linearisation: ``y = c + A sin(theta)``,
  the bias ``c`` makes the mean of ``delta_r`` vanish and ``tan_gamma_e`` is the first
  Fourier coefficient of ``delta_r`` divided by ``2 A``.
* ``"regression"``: half the slope of the least-squares line through ``delta_r`` over
  ``c - A <= y <= c + A``, ``c`` the centre of the EN 15302 oscillation (0 for a symmetric
  pair). EN 15302 Annex C describes a regression over ``+-A``; its treatment of asymmetric
  pairs was not available (see docs).

Reference cases of the standard: :func:`en15302_case`. Decisions and results:
``docs/contact.md``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..results import nonfinite_as_none, result_dict
from .geometry import ContactTable
from .profiles import Profile

__all__ = ["ConicityResult", "equivalent_conicity", "EN15302Case", "en15302_case",
           "EN15302_CASES", "METHODS"]

METHODS = ("en15302", "harmonic", "regression")
_ALIASES = {"en15302": "en15302", "integration": "en15302", "klingel": "en15302",
            "harmonic": "harmonic", "describing-function": "harmonic",
            "regression": "regression", "linear-regression": "regression"}
#: Half distance between the contact points and wheel radius used for the wavelength when
#: the source is a bare delta_r function (mm): 2e = 1500 (tape circles of a 1360 mm
#: flange-back wheelset), r0 = 460.
DEFAULT_E_MM = 750.0
DEFAULT_R0_MM = 460.0


@dataclass(frozen=True, eq=False)
class ConicityResult:
    """Equivalent conicity against amplitude.

    Attributes
    ----------
    amplitude_mm : numpy.ndarray
        Amplitudes, mm (half the peak-to-peak lateral motion).
    tan_gamma_e : numpy.ndarray
        Equivalent conicity.
    centre_mm : numpy.ndarray
        Centre of each oscillation, mm (the bias of an asymmetric pair; 0 for regression).
    wavelength_m : numpy.ndarray
        Kinematic wavelength, m (``inf`` where ``tan_gamma_e = 0``).
    method : str
        ``"en15302"``, ``"harmonic"`` or ``"regression"``.
    equilibrium_mm : float
        Rest position of the free wheelset, mm (zero of delta_r reached from y = 0).
    e_mm, r0_mm : float
        Half contact distance and wheel radius used for the wavelength, mm.
    source : str
        What the delta_r function came from.
    max_amplitude_mm : float
        Largest amplitude whose EN 15302 oscillation stays inside the delta_r table, mm.
    notes : tuple of str
        Flat zones, clipping, assumptions.
    """

    amplitude_mm: np.ndarray
    tan_gamma_e: np.ndarray
    centre_mm: np.ndarray
    wavelength_m: np.ndarray
    method: str
    equilibrium_mm: float
    e_mm: float
    r0_mm: float
    source: str
    max_amplitude_mm: float = float("nan")
    notes: tuple = ()

    def at(self, amplitude_mm: float) -> float:
        """Equivalent conicity at one amplitude (linear interpolation between results).

        Parameters
        ----------
        amplitude_mm : float
            Amplitude, mm, within the computed ones.

        Returns
        -------
        float
            ``tan_gamma_e``.

        Raises
        ------
        ValueError
            Amplitude outside the computed range.
        """
        a = float(amplitude_mm)
        lo, hi = float(self.amplitude_mm.min()), float(self.amplitude_mm.max())
        if not lo - 1e-12 <= a <= hi + 1e-12:
            raise ValueError(f"amplitude {a:g} mm is outside the computed {lo:g}..{hi:g} mm")
        o = np.argsort(self.amplitude_mm)
        return float(np.interp(a, self.amplitude_mm[o], self.tan_gamma_e[o]))

    def to_dict(self) -> dict:
        """The result as plain lists and numbers (JSON-friendly).

        Returns
        -------
        dict
            Arrays as lists plus method, equilibrium, e, r0, source and notes.
        """
        # an infinite wavelength (tan_gamma_e = 0) has no number: None
        return result_dict(self, ("amplitude_mm", "tan_gamma_e", "centre_mm",
                                  ("wavelength_m", nonfinite_as_none("wavelength_m")), "method",
                                  "equilibrium_mm", "e_mm", "r0_mm", "source",
                                  "max_amplitude_mm", "notes"))

    def plot(self, ax=None, reference=None):
        """Equivalent conicity against amplitude.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw into (new figure by default).
        reference : EN15302Case, optional
            Draw this reference case and its tolerance band too.

        Returns
        -------
        control.ControlPlot
            See :func:`articss.plotting.conicity_plot`.
        """
        from ..plotting.contact import conicity_plot

        return conicity_plot(self, ax=ax, reference=reference)


# --------------------------------------------------------------------------------------------
# delta_r function and its potential
# --------------------------------------------------------------------------------------------
class _DeltaR:
    """delta_r linear between nodes; S = int delta_r dy (piecewise quadratic, exact)."""

    def __init__(self, y, d, what):
        self.what = what
        if not y[0] < 0.0 < y[-1]:
            raise ValueError(f"{what}: the delta_r table (y {y[0]:g}..{y[-1]:g} mm) must contain "
                             "the centred position y = 0")
        self.y0 = self._equilibrium(y, d)
        k = int(np.searchsorted(y, self.y0))
        if not (k < y.size and abs(y[k] - self.y0) < 1e-12):
            d = np.insert(d, k, np.interp(self.y0, y, d))
            y = np.insert(y, k, self.y0)
        self.y, self.d = y, d
        self.k0 = int(np.argmin(np.abs(y - self.y0)))
        h = np.diff(y)
        self.q = np.diff(d) / h
        S = np.concatenate([[0.0], np.cumsum(0.5 * (d[:-1] + d[1:]) * h)])
        self.S = S - S[self.k0]
        self.right = np.maximum.accumulate(self.S[self.k0:])
        self.left = np.maximum.accumulate(self.S[:self.k0 + 1][::-1])
        self.c_max = float(min(self.right[-1], self.left[-1]))

    @staticmethod
    def _equilibrium(y, d):
        d0 = float(np.interp(0.0, y, d))
        if d0 == 0.0:
            return 0.0
        k = int(np.searchsorted(y, 0.0))
        idx = np.arange(k - 1, -1, -1) if d0 > 0 else np.arange(k, y.size)
        hit = (d[idx] <= 0) if d0 > 0 else (d[idx] >= 0)
        if not hit.any():
            side = "left" if d0 > 0 else "right"
            raise ValueError(f"delta_r keeps the sign of delta_r(0) = {d0:g} mm everywhere "
                             f"{side} of the centre: the free wheelset has no equilibrium in "
                             "the table")
        j = idx[int(np.argmax(hit))]
        i = j + 1 if d0 > 0 else j - 1
        a, b = (j, i) if y[j] < y[i] else (i, j)
        if d[b] == d[a]:
            return float(y[j])
        return float(y[a] - d[a] * (y[b] - y[a]) / (d[b] - d[a]))

    def S_at(self, yq):
        j = np.clip(np.searchsorted(self.y, yq, side="right") - 1, 0, self.y.size - 2)
        t = yq - self.y[j]
        return self.S[j] + self.d[j] * t + 0.5 * self.q[j] * t * t

    def d_at(self, yq):
        return np.interp(yq, self.y, self.d)

    def turning(self, C):
        """Turning points y1(C) < y0 < y2(C): first crossings of S = C from y0 outwards."""
        k0 = self.k0
        p = np.searchsorted(self.right, C, side="left")        # first node with S >= C
        j = k0 + np.clip(p, 1, self.right.size - 1) - 1          # segment [j, j+1]
        y2 = self._cross(j, C, first=True)
        p = np.searchsorted(self.left, C, side="left")
        j = k0 - np.clip(p, 1, self.left.size - 1)               # segment [j, j+1]
        y1 = self._cross(j, C, first=False)
        return y1, y2

    def _cross(self, j, C, first):
        h = self.y[j + 1] - self.y[j]
        a, b, c = 0.5 * self.q[j], self.d[j], self.S[j] - C
        disc = np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            sq = -0.5 * (b + np.where(b >= 0, disc, -disc))
            r1 = np.where(np.abs(a) > 1e-300, sq / a, np.inf)
            r2 = np.where(sq != 0, c / sq, np.where(np.abs(b) > 0, -c / b, 0.0))
        tol = 1e-9 * h
        ok1 = (r1 >= -tol) & (r1 <= h + tol)
        ok2 = (r2 >= -tol) & (r2 <= h + tol)
        pick = np.minimum if first else np.maximum
        t = np.where(ok1 & ok2, pick(r1, r2), np.where(ok1, r1, r2))
        # no root inside (rounding at a node): the chord of S over the segment
        dS = self.S[j + 1] - self.S[j]
        chord = h * np.clip((C - self.S[j]) / np.where(dS != 0, dS, 1.0), 0.0, 1.0)
        t = np.where(ok1 | ok2, t, chord)
        return self.y[j] + np.clip(t, 0.0, h)

    def amplitude(self, C):
        y1, y2 = self.turning(C)
        return 0.5 * (y2 - y1), y1, y2


def _as_delta_r(source, what):
    if isinstance(source, ContactTable):
        return (np.asarray(source.y_mm, float), np.asarray(source.delta_r_mm, float),
                f"contact table {source.settings['wheel']}/{source.settings['rail']}")
    try:
        y, d = source
        y = np.asarray(y, dtype=float)
        d = np.asarray(d, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: source must be a ContactTable or (y_mm, delta_r_mm) arrays, "
                         f"got {type(source).__name__}") from None
    if y.ndim != 1 or d.shape != y.shape or y.size < 3:
        raise ValueError(f"{what}: y_mm and delta_r_mm must be 1-D arrays of one length >= 3, "
                         f"got shapes {y.shape} and {d.shape}")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(d))):
        raise ValueError(f"{what}: y_mm or delta_r_mm contains NaN or inf")
    if np.any(np.diff(y) <= 0):
        raise ValueError(f"{what}: y_mm must be strictly increasing")
    return y, d, "delta_r table"


def _limits(source, allow_flange):
    if not isinstance(source, ContactTable) or allow_flange:
        return None, None
    hi = source.flange_contact_l_mm
    lo = None if source.flange_contact_r_mm is None else -source.flange_contact_r_mm
    return lo, hi


def _check_excursion(y1, y2, A, lo, hi, what):
    if hi is not None and np.any(y2 > hi + 1e-9):
        k = int(np.argmax(y2 > hi + 1e-9))
        raise ValueError(f"{what}: amplitude {A[k]:g} mm reaches y = {y2[k]:.2f} mm, beyond "
                         f"flange contact at {hi:.2f} mm (left); equivalent conicity is taken "
                         "up to flange contact (allow_flange=True to go on)")
    if lo is not None and np.any(y1 < lo - 1e-9):
        k = int(np.argmax(y1 < lo - 1e-9))
        raise ValueError(f"{what}: amplitude {A[k]:g} mm reaches y = {y1[k]:.2f} mm, beyond "
                         f"flange contact at {-lo:.2f} mm (right); equivalent conicity is taken "
                         "up to flange contact (allow_flange=True to go on)")


def equivalent_conicity(source, amplitude_mm, method: str = "en15302", *,
                        e_mm: float | None = None, r0_mm: float | None = None,
                        allow_flange: bool = False, nodes: int = 256) -> ConicityResult:
    """Equivalent conicity ``tan(gamma_e)`` against amplitude (EN 15302).

    Parameters
    ----------
    source : ContactTable or tuple of array_like
        A contact table, or ``(y_mm, delta_r_mm)``: lateral displacements (mm, strictly
        increasing, containing 0) and ``r_left - r_right`` there (mm), linear in between.
    amplitude_mm : float or array_like
        Amplitudes ``A`` (mm, > 0): half the peak-to-peak lateral motion.
    method : {"en15302", "harmonic", "regression"}
        See the module docstring. Aliases: ``"integration"``, ``"describing-function"``,
        ``"linear-regression"``.
    e_mm, r0_mm : float, optional
        Half distance between the contact points and rolling radius for the wavelength
        (mm); never change ``tan_gamma_e``. Default: from the table, else 750 and 460.
    allow_flange : bool
        A contact-table source refuses amplitudes whose motion reaches flange contact
        (``ContactTable.flange_contact_*``); True computes them anyway.
    nodes : int
        Gauss-Legendre nodes of the wavelength integral (``"en15302"``) and samples per
        period (``"harmonic"``, twice this).

    Returns
    -------
    ConicityResult
        ``tan_gamma_e`` per amplitude, with centres and wavelengths.

    Raises
    ------
    ValueError
        One line: unknown method, bad amplitudes or arrays, an amplitude whose motion leaves
        the table or (contact table) reaches flange contact, no equilibrium.

    See Also
    --------
    contact_geometry : the contact table.
    en15302_case : the standard's reference cases.
    """
    what = "equivalent_conicity"
    key = _ALIASES.get(str(method).lower())
    if key is None:
        raise ValueError(f"{what}: unknown method {method!r}; known: {', '.join(METHODS)}")
    A = np.atleast_1d(np.asarray(amplitude_mm, dtype=float))
    if A.ndim != 1 or A.size == 0 or not np.all(np.isfinite(A)) or np.any(A <= 0):
        raise ValueError(f"{what}: amplitude_mm must be finite and > 0, got {amplitude_mm!r}")
    y, d, src = _as_delta_r(source, what)
    if isinstance(source, ContactTable):
        e = source.e_mm if e_mm is None else float(e_mm)
        s = source.settings
        r0 = 0.5 * (s["wheel_radius_mm"] + s["wheel_radius_right_mm"]) if r0_mm is None \
            else float(r0_mm)
    else:
        e = DEFAULT_E_MM if e_mm is None else float(e_mm)
        r0 = DEFAULT_R0_MM if r0_mm is None else float(r0_mm)
    lo, hi = _limits(source, allow_flange)
    fn = _METHODS[key]
    tan, centre, eq, notes = fn(y, d, A, lo, hi, int(nodes), what)
    with np.errstate(divide="ignore"):
        wl = np.where(tan > 0, 2 * np.pi * np.sqrt(e * r0 / np.where(tan > 0, tan, 1.0)),
                      np.inf) / 1000.0
    return ConicityResult(A, tan, centre, wl, key, eq, e, r0, src, _max_amplitude(y, d, what),
                          tuple(notes))


def _max_amplitude(y, d, what):
    f = _DeltaR(y, d, what)
    return float(f.amplitude(np.array([f.c_max]))[0][0]) if f.c_max > 0 else 0.0


@lru_cache(maxsize=8)
def _gauss(n):
    """Gauss-Legendre nodes and weights on (-pi/2, pi/2) (cached)."""
    from scipy.special import roots_legendre

    x, w = roots_legendre(n)
    return 0.5 * np.pi * x, 0.5 * np.pi * w


def _klingel(y, d, A, lo, hi, nodes, what):
    f = _DeltaR(y, d, what)
    notes = []
    if f.c_max <= 0:
        raise ValueError(f"{what}: delta_r gives no restoring motion about y0 = {f.y0:g} mm")
    a_max, y1m, y2m = f.amplitude(np.array([f.c_max]))
    if np.any(A > a_max[0] + 1e-9):
        raise ValueError(f"{what}: amplitude {A.max():g} mm leaves the delta_r table "
                         f"(y {y[0]:g}..{y[-1]:g} mm): the largest oscillation about "
                         f"y0 = {f.y0:.3f} mm that stays inside has amplitude {a_max[0]:.3f} mm")
    eps = 1e-14 * f.c_max
    a_min = float(f.amplitude(np.array([eps]))[0][0])
    # bisection in sqrt(C): the amplitude grows like sqrt(C) from a coned centre
    lo_s = np.full(A.size, np.sqrt(eps))
    hi_s = np.full(A.size, np.sqrt(f.c_max))
    for _ in range(64):
        mid = 0.5 * (lo_s + hi_s)
        am = f.amplitude(mid * mid)[0]
        below = am < A
        lo_s = np.where(below, mid, lo_s)
        hi_s = np.where(below, hi_s, mid)
    C = hi_s * hi_s
    _, y1, y2 = f.amplitude(C)
    flat = A < a_min - 1e-12
    gap_amp = ~flat & (0.5 * (y2 - y1) > A + 1e-6)
    if gap_amp.any():
        notes.append("no oscillation of exactly amplitude " + ", ".join(
            f"{a:g}" for a in A[gap_amp]) + " mm (a local maximum of S): the next larger one is "
            "used, amplitude " + ", ".join(f"{0.5 * (b - a):.3f}" for a, b in
                                           zip(y1[gap_amp], y2[gap_amp], strict=True)) + " mm")
    _check_excursion(np.where(flat, f.y0, y1), np.where(flat, f.y0, y2), A, lo, hi, what)
    th, wt = _gauss(max(int(nodes), 8))
    c = 0.5 * (y1 + y2)
    half = 0.5 * (y2 - y1)
    yy = c[:, None] + half[:, None] * np.sin(th)[None, :]
    gap = C[:, None] - f.S_at(yy)
    floor = 1e-15 * np.maximum(C, 1e-300)[:, None]
    integral = np.sum(wt * half[:, None] * np.cos(th) / np.sqrt(np.maximum(gap, floor)), axis=1)
    tan = np.pi ** 2 / integral ** 2
    if flat.any():
        tan = np.where(flat, 0.0, tan)
        c = np.where(flat, f.y0, c)
        notes.append(f"delta_r = 0 over {2 * a_min:.3f} mm about y0: no restoring motion below "
                     f"amplitude {a_min:.3f} mm (tan_gamma_e = 0, infinite wavelength)")
    return tan, c, f.y0, notes


def _harmonic(y, d, A, lo, hi, nodes, what):
    f = _DeltaR(y, d, what)
    n = 2 * max(int(nodes), 8)
    th = 2 * np.pi * np.arange(n) / n
    s = np.sin(th)
    c_lo = y[0] + A
    c_hi = y[-1] - A
    if np.any(c_lo > c_hi):
        k = int(np.argmax(c_lo > c_hi))
        raise ValueError(f"{what}: amplitude {A[k]:g} mm is wider than the delta_r table "
                         f"(y {y[0]:g}..{y[-1]:g} mm)")

    def mean_dr(c):
        return f.d_at(c[:, None] + A[:, None] * s[None, :]).mean(axis=1)

    m_lo, m_hi = mean_dr(c_lo), mean_dr(c_hi)
    if np.any(m_lo > 0) or np.any(m_hi < 0):
        k = int(np.argmax((m_lo > 0) | (m_hi < 0)))
        raise ValueError(f"{what}: at amplitude {A[k]:g} mm no bias inside the delta_r table "
                         "balances the mean delta_r (the motion leaves the table)")
    # the balancing biases form an interval where delta_r vanishes about y0: take the bias
    # nearest to the equilibrium (a free wheelset does not drift across a flat zone)
    ends = []
    for strict in (True, False):
        a_, b_ = c_lo.copy(), c_hi.copy()
        for _ in range(60):
            mid = 0.5 * (a_ + b_)
            m = mean_dr(mid)
            go_right = (m < 0) if strict else (m <= 0)
            a_ = np.where(go_right, mid, a_)
            b_ = np.where(go_right, b_, mid)
        ends.append(0.5 * (a_ + b_))
    c = np.clip(f.y0, ends[0], np.maximum(ends[0], ends[1]))
    _check_excursion(c - A, c + A, A, lo, hi, what)
    first = (f.d_at(c[:, None] + A[:, None] * s[None, :]) * s[None, :]).mean(axis=1)
    return first / A, c, f.y0, []


def _regression(y, d, A, lo, hi, nodes, what):
    # the regression window is centred where the free wheelset oscillates (the EN 15302
    # centre; 0 for a symmetric pair): about y = 0 an asymmetric pair's offset would bias it
    _, centre, y0, _ = _klingel(y, d, A, None, None, nodes, what)
    _check_excursion(centre - A, centre + A, A, lo, hi, what)
    if np.any(centre - A < y[0] - 1e-9) or np.any(centre + A > y[-1] + 1e-9):
        k = int(np.argmax((centre - A < y[0] - 1e-9) | (centre + A > y[-1] + 1e-9)))
        raise ValueError(f"{what}: amplitude {A[k]:g} mm about {centre[k]:.3f} mm is outside "
                         f"the delta_r table (y {y[0]:g}..{y[-1]:g} mm)")
    f = _DeltaR(y, d, what)
    # least squares over the continuous window: slope = int (y-c) dr dy / int (y-c)**2 dy,
    # both by Gauss-Legendre (exact for a polynomial delta_r of degree < 2 nodes)
    th, wt = _gauss(max(int(nodes), 8))
    x = 2 * th / np.pi                                   # back to (-1, 1)
    w = 2 * wt / np.pi
    yy = centre[:, None] + A[:, None] * x[None, :]
    slope = (w * x * f.d_at(yy)).sum(axis=1) / (A * (w * x * x).sum())
    return 0.5 * slope, centre, y0, ["least-squares line over centre-A..centre+A, the centre "
                                     "being that of the EN 15302 oscillation"]


_METHODS = {"en15302": _klingel, "harmonic": _harmonic, "regression": _regression}


# --------------------------------------------------------------------------------------------
# reference cases
# --------------------------------------------------------------------------------------------
_DATA = os.path.join(os.path.dirname(__file__), "data", "en15302")
#: The EN 15302 Annex E reference cases: left wheel, right wheel, left and right diameters.
EN15302_CASES = {
    "E1": ("A", "A", 920.0, 920.0), "E2": ("B", "B", 920.0, 920.0),
    "E3": ("H", "H", 920.0, 920.0), "E4": ("I", "I", 920.0, 920.0),
    "E5": ("A", "A", 920.0, 918.0), "E6": ("B", "B", 920.0, 918.0),
    "E7": ("H", "H", 920.0, 918.0), "E8": ("I", "I", 920.0, 918.0),
    "E9": ("A", "B", 920.0, 920.0),
}


@dataclass(frozen=True, eq=False)
class EN15302Case:
    """One EN 15302 Annex E reference case: its delta_r table, reference conicity and profiles.

    Attributes
    ----------
    name : str
        ``"E1"`` .. ``"E9"``.
    y_mm, delta_r_mm : numpy.ndarray
        The reference rolling-radius difference (0.1 mm grid).
    amplitude_mm, tan_gamma_e, upper, lower : numpy.ndarray
        Reference equivalent conicity and its tolerance band
        (``tan_gamma_e +- min(0.05, 0.5 tan_gamma_e)``).
    upper_wide, lower_wide : numpy.ndarray
        The data's wider limits (definition not verified; not used by the tests).
    wheel_left, wheel_right, rail : Profile
        The UIC 519 reference profiles of the case (rail A in track axes).
    diameters_mm : tuple of float
        Left and right wheel diameters.
    source : str
        Where the data come from.
    """

    name: str
    y_mm: np.ndarray
    delta_r_mm: np.ndarray
    amplitude_mm: np.ndarray
    tan_gamma_e: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    upper_wide: np.ndarray
    lower_wide: np.ndarray
    wheel_left: Profile
    wheel_right: Profile
    rail: Profile
    diameters_mm: tuple
    source: str

    def geometry_kwargs(self) -> dict:
        """Keyword arguments of :func:`contact_geometry` that rebuild this case from profiles.

        Returns
        -------
        dict
            Wheels, rail A in track axes (``inclination=0``, placed by its origin 32.5 mm
            outward of the gauge point), gauge 1435 mm, flange back 1360 mm, radii.
        """
        return {"wheel": self.wheel_left, "wheel_right": self.wheel_right, "rail": self.rail,
                "gauge_mm": 1435.0, "flange_back_mm": 1360.0, "inclination": 0.0,
                "rail_origin_to_gauge_mm": 32.5, "wheel_radius_mm": self.diameters_mm[0] / 2,
                "wheel_radius_right_mm": self.diameters_mm[1] / 2}


def _csv(name):
    """Columns of a packaged CSV by name (``#`` comment lines, then a header line)."""
    with open(os.path.join(_DATA, name), encoding="utf-8") as fh:
        lines = [ln for ln in fh.read().splitlines() if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def _profile(kind, tag):
    t = _csv(f"uic519_{kind}_{tag}.csv")
    return Profile(t["y_mm"], t["z_mm"], kind, f"UIC519 {kind} {tag}",
                   f"UIC 519 / EN 15302 Annex D reference {kind} {tag} (criogenox/A_WRCC, MIT)",
                   notes=("rail in track axes, origin 32.5 mm outward of the gauge point",)
                   if kind == "rail" else ())


def en15302_case(name: str) -> EN15302Case:
    """An EN 15302 reference case (public copy of Annexes D-F; see ``data/en15302/README.md``).

    Parameters
    ----------
    name : str
        ``"E1"`` .. ``"E9"`` (E1-E4 symmetric pairs, E5-E8 with 920/918 mm wheels, E9
        wheels A/B).

    Returns
    -------
    EN15302Case
        Reference delta_r, conicity, tolerances and profiles.

    Raises
    ------
    ValueError
        Unknown case (the message lists the known ones).
    """
    key = str(name).upper()
    if key not in EN15302_CASES:
        raise ValueError(f"unknown EN 15302 case {name!r}; known: {', '.join(EN15302_CASES)}")
    wl, wr, dl, dr = EN15302_CASES[key]
    t = _csv(f"{key}_delta_r.csv")
    r = _csv(f"{key}_reference.csv")
    return EN15302Case(
        key, t["y_mm"], t["delta_r_mm"], r["amplitude_mm"], r["tan_gamma_e"], r["upper"],
        r["lower"], r["upper_wide"], r["lower_wide"], _profile("wheel", wl),
        _profile("wheel", wr), _profile("rail", "A"), (dl, dr),
        "EN 15302 Annexes D-F as published by criogenox/B_ECC and A_WRCC (MIT)")
