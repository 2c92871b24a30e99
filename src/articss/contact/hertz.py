"""Hertz contact ellipses at the wheel-rail contact points.

Two elastic bodies touching at a point with relative principal curvatures ``2A`` (rolling
direction x) and ``2B`` (lateral y) along common axes make an elliptic contact; with
``e**2 = 1 - (minor/major)**2`` and the complete elliptic integrals K(e), E(e)
(``scipy.special.ellipk/ellipe``, parameter ``m = e**2``), Hertz's equations are (Johnson,
*Contact Mechanics*, 1985, ch. 4)::

    A'/B' = (K - E) / ((major/minor)**2 E - K),       A' <= B' the two curvatures
    major**3 = 3 N (K - E) / (2 pi E* e**2 A')
    p0 = 3 N / (2 pi a b),   approach = 3 N K / (2 pi major E*)

with ``E* = E / (2 (1 - nu**2))`` for two bodies of one steel. The major axis lies along the
direction of the smaller relative curvature. The eccentricity is solved by bisection, all
points at once.

At a wheel-rail contact (:func:`hertz_contact`): ``2A = cos(delta_w) / r`` (the wheel's
rolling radius seen in the contact plane, ``delta_w`` the contact angle relative to the
axle; a straight rail adds nothing) and ``2B = k_wheel + k_rail`` (lateral profile
curvatures, positive when convex towards the other body). The normal force balances a
vertical wheel load alone: ``N = Q / cos(delta)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import ellipe, ellipk

from articss.checks import positive_scalar

from ..results import nonfinite_as_none, result_dict
from .geometry import ContactTable

__all__ = ["HertzResult", "hertz_ellipse", "hertz_contact", "STEEL_YOUNG_PA", "STEEL_POISSON"]

#: Young's modulus of wheel and rail steel, Pa (the usual 210 GPa of railway texts, e.g.
#: Iwnicki (ed.), *Handbook of Railway Vehicle Dynamics*, 2006; G = E/(2(1+nu)) = 80.8 GPa).
STEEL_YOUNG_PA = 2.1e11
#: Poisson's ratio of wheel and rail steel (same source).
STEEL_POISSON = 0.3


@dataclass(frozen=True, eq=False)
class HertzResult:
    """Hertz contact ellipses (arrays broadcast from the inputs).

    Attributes
    ----------
    a_mm : numpy.ndarray
        Semi-axis in the rolling direction x, mm.
    b_mm : numpy.ndarray
        Lateral semi-axis, mm.
    a_over_b : numpy.ndarray
        ``a_mm / b_mm``.
    p0_pa : numpy.ndarray
        Maximum contact pressure, Pa.
    approach_mm : numpy.ndarray
        Elastic approach of the two bodies, mm.
    normal_force_n : numpy.ndarray
        Normal force, N.
    eccentricity : numpy.ndarray
        ``sqrt(1 - (minor/major)**2)``.
    valid : numpy.ndarray of bool
        False where a relative curvature is not positive (conformal or concave contact:
        not Hertzian); the other fields are NaN there.
    y_mm : numpy.ndarray or None
        Lateral displacements of the wheelset (``hertz_contact`` only).
    side : str or None
        ``"left"`` or ``"right"`` (``hertz_contact`` only).
    notes : tuple of str
        Assumptions and invalid ranges.
    """

    a_mm: np.ndarray
    b_mm: np.ndarray
    a_over_b: np.ndarray
    p0_pa: np.ndarray
    approach_mm: np.ndarray
    normal_force_n: np.ndarray
    eccentricity: np.ndarray
    valid: np.ndarray
    y_mm: np.ndarray | None = None
    side: str | None = None
    notes: tuple = ()

    def to_dict(self) -> dict:
        """The result as plain lists (JSON-friendly; NaN as None).

        Returns
        -------
        dict
            Every field, arrays flattened to lists (NaN, where not Hertzian, as None).
        """
        return result_dict(self, (*((n, _flat(n)) for n in _ARRAYS),
                                  ("valid", lambda r: np.ravel(r.valid)), ("y_mm", _flat("y_mm")),
                                  "side", "notes"))


#: The float arrays of :class:`HertzResult`, in its field order.
_ARRAYS = ("a_mm", "b_mm", "a_over_b", "p0_pa", "approach_mm", "normal_force_n", "eccentricity")


def _flat(name: str):
    """A :func:`articss.results.result_dict` source: field ``name`` flattened to one list (None
    stays None), NaN as None (not Hertzian there)."""
    def flat(r):
        a = getattr(r, name)
        return None if a is None else np.ravel(a)

    return nonfinite_as_none(flat)


def _ratio(m):
    """B'/A' of an ellipse of eccentricity sqrt(m) (>= 1)."""
    k, e = ellipk(m), ellipe(m)
    return (e / (1.0 - m) - k) / (k - e)


def _solve(kx, ky, force, young, poisson):
    A, B = 0.5 * kx, 0.5 * ky
    valid = (A > 0) & (B > 0) & np.isfinite(A) & np.isfinite(B) & (force > 0)
    small = np.where(valid, np.minimum(A, B), 1.0)
    rho = np.where(valid, np.maximum(A, B), 1.0) / small
    # bisection on t = -ln(1 - m): the ratio grows from 1 (m = 0) without bound (m -> 1)
    lo, hi = np.zeros_like(rho), np.full_like(rho, 60.0)
    for _ in range(90):
        mid = 0.5 * (lo + hi)
        up = _ratio(-np.expm1(-mid)) < rho
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    m = -np.expm1(-0.5 * (lo + hi))
    m = np.where(rho < 1 + 1e-9, 0.0, m)
    k, e = ellipk(m), ellipe(m)
    # (K - E)/m, with its limit pi/4 (1 + 3m/8) at small m
    k_minus_e = np.where(m > 1e-6, (k - e) / np.where(m > 1e-6, m, 1.0),
                         0.25 * np.pi * (1 + 0.375 * m))
    e_star = young / (2.0 * (1.0 - poisson ** 2))
    major = np.cbrt(3.0 * force * k_minus_e / (2.0 * np.pi * e_star * small))
    minor = major * np.sqrt(1.0 - m)
    along_x = A <= B
    a = np.where(along_x, major, minor)
    b = np.where(along_x, minor, major)
    p0 = 3.0 * force / (2.0 * np.pi * a * b)
    approach = 3.0 * force * k / (2.0 * np.pi * major * e_star)
    nan = np.nan
    return (np.where(valid, a, nan), np.where(valid, b, nan), np.where(valid, p0, nan),
            np.where(valid, approach, nan), np.where(valid, np.sqrt(m), nan), valid)


def hertz_ellipse(curvature_x_per_m, curvature_y_per_m, normal_force_n, *,
                  young_pa: float = STEEL_YOUNG_PA,
                  poisson: float = STEEL_POISSON) -> HertzResult:
    """Hertz ellipse of two steel bodies from their summed principal curvatures.

    Parameters
    ----------
    curvature_x_per_m : float or array_like
        Sum of the two bodies' curvatures in the rolling direction, 1/m (``2A``; a wheel
        of rolling radius r on a straight rail: ``1/r``).
    curvature_y_per_m : float or array_like
        Sum of the lateral curvatures, 1/m (``2B``; convex positive).
    normal_force_n : float or array_like
        Normal force, N.
    young_pa : float
        Young's modulus of both bodies, Pa.
    poisson : float
        Poisson's ratio of both bodies.

    Returns
    -------
    HertzResult
        Broadcast over the inputs.

    Raises
    ------
    ValueError
        A curvature sum or force that is not positive (not a Hertzian contact), or bad
        material constants.

    See Also
    --------
    hertz_contact : the ellipses along a contact table.
    """
    young = positive_scalar(young_pa, "young_pa")
    if not 0 <= float(poisson) < 0.5:
        raise ValueError(f"hertz_ellipse: poisson must be in [0, 0.5), got {poisson!r}")
    kx, ky, n = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        curvature_x_per_m, curvature_y_per_m, normal_force_n)))
    a, b, p0, approach, ecc, valid = _solve(kx, ky, n, young, float(poisson))
    if not np.all(valid):
        raise ValueError("hertz_ellipse: curvature sums and normal force must be finite and > 0 "
                         "(a conformal or concave contact is not Hertzian)")
    return HertzResult(a * 1e3, b * 1e3, a / b, p0, approach * 1e3, n, ecc, valid)


def hertz_contact(table: ContactTable, wheel_load_n: float, *, side: str = "left",
                  young_pa: float = STEEL_YOUNG_PA,
                  poisson: float = STEEL_POISSON) -> HertzResult:
    """Hertz ellipses at one wheel's contact points along a contact table.

    Parameters
    ----------
    table : ContactTable
        From :func:`articss.contact.contact_geometry`.
    wheel_load_n : float
        Vertical wheel load Q, N (static: the axle load over 2); the normal force is
        ``Q / cos(delta)`` (no lateral force).
    side : {"left", "right"}
        Which wheel.
    young_pa : float
        Young's modulus, Pa.
    poisson : float
        Poisson's ratio.

    Returns
    -------
    HertzResult
        Over ``table.y_mm``; NaN and ``valid = False`` where the lateral curvature sum is not
        positive (conformal contact), with the range noted.

    Raises
    ------
    ValueError
        Bad load, side or material constants.

    See Also
    --------
    hertz_ellipse
    """
    q = positive_scalar(wheel_load_n, "wheel_load_n")
    young = positive_scalar(young_pa, "young_pa")
    if side not in ("left", "right"):
        raise ValueError(f"hertz_contact: side must be 'left' or 'right', got {side!r}")
    if not 0 <= float(poisson) < 0.5:
        raise ValueError(f"hertz_contact: poisson must be in [0, 0.5), got {poisson!r}")
    t = "l" if side == "left" else "r"
    sigma = 1.0 if side == "left" else -1.0
    delta = getattr(table, f"delta_{t}_rad")
    roll = table.roll_rad if table.settings["roll"] else 0.0
    delta_w = delta - sigma * roll
    r_m = getattr(table, f"r_{t}_mm") * 1e-3
    kx = np.cos(delta_w) / r_m
    ky = (getattr(table, f"wheel_curvature_{t}") + getattr(table, f"rail_curvature_{t}")) * 1e3
    force = q / np.cos(delta)
    a, b, p0, approach, ecc, valid = _solve(kx, ky, force, young, float(poisson))
    notes = ["normal force Q/cos(delta): vertical load only, no lateral force",
             f"E = {young:.3g} Pa, nu = {float(poisson):g} for wheel and rail"]
    if not valid.all():
        bad = table.y_mm[~valid]
        notes.append(f"not Hertzian (lateral curvature sum <= 0, conformal) at {bad.size} of "
                     f"{valid.size} points, y from {bad.min():.2f} to {bad.max():.2f} mm")
    with np.errstate(invalid="ignore"):
        ratio = a / b
    return HertzResult(a * 1e3, b * 1e3, ratio, p0, approach * 1e3, force, ecc, valid,
                       y_mm=np.asarray(table.y_mm), side=side, notes=tuple(notes))
