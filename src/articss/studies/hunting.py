"""Quasi-linear hunting: the critical speed of a consist against the amplitude of its motion.

At each amplitude ``A`` the wheel-rail contact is linearised over a lateral oscillation of that
amplitude (:func:`articss.contact.linearise_amplitudes`: equivalent conicity, Gamma, Delta,
delta0, r0, and the creep coefficients of every truck's static load), and the critical speed of
the equivalent linear consist is searched (:func:`articss.studies.critical_point`, through
:func:`articss.parallel.run`). The curve ``V_c(A)`` is the classic quasi-linear estimate of the
branch of limit cycles (Hopf bifurcation) of the nonlinear consist: at ``V_c(A)`` a cycle of
amplitude ``A`` neither grows nor decays.

Reading it (``docs/contact.md``): where ``V_c`` **falls** as the amplitude grows from the
smallest amplitude, cycles of finite amplitude exist below the small-amplitude critical speed
(a **subcritical** bifurcation: a large enough disturbance starts hunting there); where it
rises, small cycles grow smoothly from the critical speed (**supercritical**). The lowest point
of the curve estimates the nonlinear critical speed (the speed below which no cycle up to
flange contact exists). Amplitudes whose motion reaches flange contact are refused: beyond it
the tread linearisation does not describe the motion.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..contact.kalker import DEFAULT_POISSON, DEFAULT_SHEAR_MODULUS_PA
from ..contact.linearise import linearise_amplitudes, max_amplitude_mm
from ..contact.spec import ContactSpec, parse_contact
from ..models.factory import ModelPoint
from ..parallel import run
from ..results import nonfinite_as_none, result_dict
from .sweeps import critical_point

__all__ = ["HuntingResult", "quasi_linear_hunting", "default_amplitudes", "BIFURCATIONS",
           "AMPLITUDES", "SMALLEST_AMPLITUDE_MM"]

#: Readings of the curve's start (:attr:`HuntingResult.bifurcation`).
BIFURCATIONS = ("subcritical", "supercritical", "undetermined")
#: Amplitudes of the default curve.
AMPLITUDES = 20
#: Smallest amplitude of the default curve, mm (the stand-in for the linear limit A -> 0).
SMALLEST_AMPLITUDE_MM = 0.1
#: Change of the critical speed (km/h) below which the curve's start is read as flat.
FLAT_KMH = 0.1


@dataclass(frozen=True, eq=False)
class HuntingResult:
    """Critical speed against amplitude (:func:`quasi_linear_hunting`).

    Attributes
    ----------
    amplitude_mm : numpy.ndarray
        Amplitudes, mm, increasing.
    tan_gamma_e : numpy.ndarray
        Equivalent conicity at each amplitude.
    gamma, delta : numpy.ndarray
        Roll and contact-angle coefficients at each amplitude (leading truck).
    critical_speed_kmh : numpy.ndarray
        Critical speed at each amplitude, km/h: NaN where stable throughout the searched
        range, ``vmin_kmh`` (an upper bound) where unstable already at ``vmin_kmh``.
    frequency_hz : numpy.ndarray
        Frequency of the critical mode, Hz (NaN where stable).
    largest_element : tuple of str
        Largest element of each critical mode ("" where stable).
    outcome : tuple of str
        :data:`articss.studies.OUTCOMES` of each search (first crossing only).
    lowest_critical_speed_kmh : float or None
        The lowest critical speed over the amplitudes (None when stable throughout): the
        quasi-linear estimate of the nonlinear critical speed.
    lowest_at_amplitude_mm : float or None
        The amplitude where it occurs.
    lowest_is_upper_bound : bool
        The lowest point is unstable already at ``vmin_kmh``: the value is only an upper
        bound.
    linear_critical_speed_kmh : float or None
        The critical speed at the smallest amplitude (the stand-in for the linear limit).
    bifurcation : str
        :data:`BIFURCATIONS`: the critical speed falls (``"subcritical"``) or rises
        (``"supercritical"``) from the smallest to the next amplitude; ``"undetermined"``
        when either is not a crossing inside the range or the change is below 0.1 km/h.
    below_linear : bool
        Some amplitude's critical speed lies more than 0.1 km/h below the smallest
        amplitude's: limit cycles exist below the linear critical speed.
    stable_throughout : bool
        Stable at every amplitude over the searched range.
    unstable_at_vmin : bool
        Some amplitude is unstable already at ``vmin_kmh``.
    contact : str
        The pair (``"S1002/60E1/40"``).
    method : str
        Linearisation method.
    flange_contact_mm, max_amplitude_mm : float or None
        Lateral play to flange contact, and the largest amplitude on the tread, mm.
    vmin_kmh, vmax_kmh : float
        Searched range.
    consist : str
        Description of the consist.
    linearisations : tuple
        The :class:`articss.contact.LinearisedContact` of each amplitude.
    notes : tuple of str
    """

    amplitude_mm: np.ndarray
    tan_gamma_e: np.ndarray
    gamma: np.ndarray
    delta: np.ndarray
    critical_speed_kmh: np.ndarray
    frequency_hz: np.ndarray
    largest_element: tuple
    outcome: tuple
    lowest_critical_speed_kmh: float | None
    lowest_at_amplitude_mm: float | None
    lowest_is_upper_bound: bool
    linear_critical_speed_kmh: float | None
    bifurcation: str
    below_linear: bool
    stable_throughout: bool
    unstable_at_vmin: bool
    contact: str
    method: str
    flange_contact_mm: float | None
    max_amplitude_mm: float
    vmin_kmh: float
    vmax_kmh: float
    consist: str
    linearisations: tuple = field(repr=False, default=())
    notes: tuple = ()

    def reading(self) -> str:
        """What the curve says, in one sentence.

        Returns
        -------
        str
        """
        if self.stable_throughout:
            return (f"stable at every amplitude up to {self.vmax_kmh:g} km/h: no hunting "
                    "cycle up to flange contact in the searched range")
        low = f"{self.lowest_critical_speed_kmh:.1f} km/h at {self.lowest_at_amplitude_mm:.2f} mm"
        if self.lowest_is_upper_bound:
            low = f"below {self.vmin_kmh:g} km/h at {self.lowest_at_amplitude_mm:.2f} mm"
        start = {"subcritical": "falls with amplitude from the smallest amplitude "
                                "(subcritical Hopf bifurcation: cycles exist below the linear "
                                "critical speed)",
                 "supercritical": "rises with amplitude from the smallest amplitude "
                                  "(supercritical Hopf bifurcation)",
                 "undetermined": "has no readable slope at the smallest amplitudes"
                 }[self.bifurcation]
        text = f"the critical speed {start}; lowest {low}"
        if self.bifurcation == "supercritical" and self.below_linear:
            text += (" — below the small-amplitude critical speed: the branch folds back at "
                     "larger amplitude, so large disturbances start hunting there")
        return text

    def to_dict(self) -> dict:
        """The curve and its flags, JSON-ready.

        Returns
        -------
        dict
            ``amplitude_mm``, ``tan_gamma_e``, ``critical_speed_kmh`` (None where stable),
            ``lowest_critical_speed_kmh`` first (the command line's contract), then the other
            fields and ``reading``; the linearisations as their ``keys`` per amplitude.
        """
        return result_dict(self, (
            "amplitude_mm", "tan_gamma_e",
            ("critical_speed_kmh", nonfinite_as_none("critical_speed_kmh")),
            "lowest_critical_speed_kmh", "lowest_at_amplitude_mm", "lowest_is_upper_bound",
            "linear_critical_speed_kmh", "bifurcation", "below_linear", "stable_throughout",
            "unstable_at_vmin", "reading", "gamma", "delta",
            ("frequency_hz", nonfinite_as_none("frequency_hz")), "largest_element", "outcome",
            "contact", "method", "flange_contact_mm", "max_amplitude_mm", "vmin_kmh",
            "vmax_kmh", "consist",
            ("keys", lambda r: [dict(lin.keys) for lin in r.linearisations]), "notes"))

    def plot(self, ax=None):
        """Critical speed and equivalent conicity against amplitude.

        Parameters
        ----------
        ax : sequence of two matplotlib Axes, optional
            (critical speed, conicity) axes to draw into.

        Returns
        -------
        control.ControlPlot
            See :func:`articss.plotting.hunting_plot`.
        """
        from ..plotting.contact import hunting_plot

        return hunting_plot(self, ax=ax)


def default_amplitudes(max_mm: float, n: int = AMPLITUDES,
                       smallest_mm: float = SMALLEST_AMPLITUDE_MM) -> np.ndarray:
    """``n`` amplitudes from ``smallest_mm`` to the largest on the tread, evenly spaced.

    Parameters
    ----------
    max_mm : float
        The largest amplitude on the tread, mm (:func:`articss.contact.max_amplitude_mm`).
    n : int
        How many (>= 2).
    smallest_mm : float
        The first, mm.

    Returns
    -------
    numpy.ndarray
        mm, rounded to 0.001 mm.
    """
    top = math.floor(1000 * float(max_mm)) / 1000
    lo = min(float(smallest_mm), top / n)
    return np.round(np.linspace(lo, top, int(n)), 3)


def _pair(contact, gauge_mm, wheel_radius_mm):
    """The pair as a spec (gauge and radius applied) or the contact table given."""
    changes = {k: float(v) for k, v in (("gauge_mm", gauge_mm),
                                        ("wheel_radius_mm", wheel_radius_mm)) if v is not None}
    if isinstance(contact, ContactSpec):
        return parse_contact(contact.name, **{"gauge_mm": contact.gauge_mm,
                                              "wheel_radius_mm": contact.wheel_radius_mm,
                                              "flange_back_mm": contact.flange_back_mm,
                                              **changes})
    if isinstance(contact, str):
        return parse_contact(contact, **changes)
    if changes:
        raise ValueError("quasi_linear_hunting: gauge_mm and wheel_radius_mm belong to a spec; "
                         "a contact table has its own")
    return contact


def _critical(keys, point: ModelPoint, vmin_kmh, vmax_kmh, method):
    """The critical speed of the point with one amplitude's keys (picklable with partial)."""
    return critical_point(keys, n_cars=point.n_cars, model=point.consist_model,
                          params=point.params, blocks=point.blocks, vmin_kmh=vmin_kmh,
                          vmax_kmh=vmax_kmh, options=point.options, method=method)


def quasi_linear_hunting(contact, point: ModelPoint | None = None, amplitudes_mm=None, *,
                         method: str = "en15302", vmin_kmh: float = 20.0,
                         vmax_kmh: float = 600.0, poisson: float = DEFAULT_POISSON,
                         shear_modulus_pa: float = DEFAULT_SHEAR_MODULUS_PA,
                         gauge_mm: float | None = None, wheel_radius_mm: float | None = None,
                         search: str = "auto", n_jobs: int | None = None,
                         backend: str | None = None,
                         progress: Callable[[float], None] | None = None) -> HuntingResult:
    """Critical speed of a consist against the amplitude of its lateral motion.

    Parameters
    ----------
    contact : str, ContactSpec or ContactTable
        The wheel-rail pair (``"S1002/60E1/40"``).
    point : ModelPoint, optional
        The consist, its parameters and options (default the baseline 10-car consist).
    amplitudes_mm : sequence of float, optional
        Amplitudes, mm, each > 0 and below flange contact (refused beyond it, naming the
        limit). Default :data:`AMPLITUDES` from 0.1 mm to the largest on the tread.
    method : {"en15302", "harmonic", "regression"}
        Linearisation (:func:`articss.contact.linearise`).
    vmin_kmh, vmax_kmh : float
        Searched speed range, km/h.
    poisson, shear_modulus_pa : float
        Material constants of Hertz and Kalker.
    gauge_mm, wheel_radius_mm : float, optional
        Of a spec (default the spec's).
    search : str
        Critical-speed method (``"auto"``: as :func:`articss.critical_speed`); each search
        stops at the first crossing.
    n_jobs : int, optional
        Parallel workers (:func:`articss.parallel.run`; default one per core, 1 serial).
    backend : str, optional
        joblib backend.
    progress : callable, optional
        Called with the fraction of amplitudes done.

    Returns
    -------
    HuntingResult

    Raises
    ------
    ValueError
        One line: an amplitude beyond flange contact (the limit named), an unknown profile,
        a bad speed range, a contact that is not Hertzian inside a motion.
    """
    point = ModelPoint() if point is None else point
    if not isinstance(point, ModelPoint):
        raise TypeError(f"quasi_linear_hunting: point must be a ModelPoint, got "
                        f"{type(point).__name__}")
    vmin, vmax = float(vmin_kmh), float(vmax_kmh)
    if not (math.isfinite(vmin) and math.isfinite(vmax) and 0 < vmin < vmax):
        raise ValueError(f"quasi_linear_hunting: need 0 < vmin_kmh < vmax_kmh, got "
                         f"{vmin_kmh!r}, {vmax_kmh!r}")
    pair = _pair(contact, gauge_mm, wheel_radius_mm)
    table = pair.table() if isinstance(pair, ContactSpec) else pair
    top = max_amplitude_mm(table, method)
    if amplitudes_mm is None:
        A = default_amplitudes(top)
    else:
        A = np.sort(np.atleast_1d(np.asarray(amplitudes_mm, dtype=float)))
    lins = linearise_amplitudes(pair, point, A, method=method, poisson=poisson,
                                shear_modulus_pa=shear_modulus_pa)
    fn = functools.partial(_critical, point=point, vmin_kmh=vmin, vmax_kmh=vmax, method=search)
    rows = run(fn, [dict(lin.keys) for lin in lins], n_jobs=n_jobs, progress=progress,
               backend=backend)
    v = np.array([np.nan if r["critical_speed_kmh"] is None else r["critical_speed_kmh"]
                  for r in rows], float)
    f = np.array([np.nan if r["frequency_hz"] is None or r["outcome"] == "stable"
                  else r["frequency_hz"] for r in rows], float)
    outcome = tuple(r["outcome"] for r in rows)
    crossing = np.array([o in ("critical", "restabilises") for o in outcome])
    at_vmin = np.array([o == "unstable_at_vmin" for o in outcome])
    lowest = lowest_a = None
    upper = False
    if at_vmin.any():
        k = int(np.argmax(at_vmin))
        lowest, lowest_a, upper = vmin, float(A[k]), True
    elif crossing.any():
        k = int(np.nanargmin(np.where(crossing, v, np.nan)))
        lowest, lowest_a = float(v[k]), float(A[k])
    linear = float(v[0]) if crossing[0] else None
    bif = "undetermined"
    if A.size >= 2 and crossing[0] and crossing[1] and abs(v[1] - v[0]) > FLAT_KMH:
        bif = "subcritical" if v[1] < v[0] else "supercritical"
    below = bool(linear is not None and lowest is not None and lowest < linear - FLAT_KMH)
    notes = []
    for lin in lins:
        for note in lin.notes:
            if note not in notes and "jumps inside" not in note:
                notes.append(note)
    jumps = [j for j in table.jumps_mm if 0 < j <= A.max() + abs(lins[-1].centre_mm)]
    if jumps:
        notes.append("the contact jumps at y = " + ", ".join(f"{j:g}" for j in jumps)
                     + " mm: amplitudes beyond a jump average two contact zones")
    return HuntingResult(
        A, np.array([lin.conicity for lin in lins]), np.array([lin.gamma[0] for lin in lins]),
        np.array([lin.delta[0] for lin in lins]), v, f,
        tuple(r["largest_element"] or "" for r in rows), outcome, lowest, lowest_a, upper,
        linear, bif, below, bool(not crossing.any() and not at_vmin.any()),
        bool(at_vmin.any()), lins[0].contact, lins[0].method, lins[0].flange_contact_mm, top,
        vmin, vmax, point.consist().describe(), lins, tuple(notes))
