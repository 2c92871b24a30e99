"""Rigid wheel-rail contact geometry of a wheelset on a straight track: the contact table.

Track axes: ``y`` lateral, positive to the **left**; ``z`` up; seen from behind. The wheelset
moves laterally by ``y`` relative to the track; each profile is read in its own outward
coordinate (positive towards its field side), so ``y > 0`` moves the left wheel towards its
flange and the right wheel towards its field side. ``delta_r = r_left - r_right`` is then
positive for ``y > 0`` on a restoring (coned) pair, and contact angles are positive towards
each wheel's flange.

Method: each wheel is lowered onto its rail until the first point touches (rigid profiles,
no penetration); the contact point minimises the vertical gap. A global search on a coarse
wheel grid (0.2 mm) finds the two lowest local minima of the gap for every ``y`` at once
(vectorised over the table), Newton's method refines both on cubic splines of the profiles,
and the lower one is the contact. With ``roll=True`` the wheelset is a rigid body: its roll
angle is solved (Newton, exact rotation of the wheel profiles) so that both wheels touch at
once. Decisions and measured numbers: ``docs/contact.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import make_interp_spline

from articss.checks import positive_scalar

from ..results import result_dict
from .profiles import Profile

__all__ = ["ContactTable", "contact_geometry"]

#: Coarse wheel grid of the global search, mm (refined by Newton afterwards).
COARSE_STEP_MM = 0.4
#: Two local minima of the gap closer than this (mm along the wheel) are one contact zone.
SEPARATE_ZONES_MM = 1.0
#: Steepest part of a rail kept for the contact search (deg); a flange face is <= 70-75 deg.
MAX_RAIL_SLOPE_DEG = 80.0


@dataclass(frozen=True, eq=False)
class ContactTable:
    """Contact points, rolling radii and contact angles against the wheelset's lateral shift.

    All lateral and vertical quantities are mm; angles rad. Arrays run over ``y_mm``. Suffix
    ``_l`` is the left wheel/rail, ``_r`` the right one. Positions on a profile are in that
    profile's own axes (see :mod:`articss.contact.profiles`); ``contact_y_track_*`` is the
    lateral distance of the contact point from the track centre.

    Attributes
    ----------
    y_mm : numpy.ndarray
        Lateral displacement of the wheelset, mm, positive to the left.
    wheel_y_l, wheel_y_r, wheel_z_l, wheel_z_r : numpy.ndarray
        Contact point on each wheel profile, mm.
    rail_y_l, rail_y_r, rail_z_l, rail_z_r : numpy.ndarray
        Contact point on each rail profile (upright rail axes), mm.
    contact_y_track_l, contact_y_track_r : numpy.ndarray
        Distance of each contact point from the track centre, mm (both positive).
    r_l_mm, r_r_mm : numpy.ndarray
        Rolling radii, mm.
    delta_l_rad, delta_r_rad : numpy.ndarray
        Contact angles relative to the track plane, rad, positive towards each flange.
    roll_rad : numpy.ndarray
        Wheelset roll angle, rad, positive with the left wheel up. With ``roll=False`` it is
        the roll that would seat both wheels (one Newton step), not used for the contacts.
    wheel_curvature_l, wheel_curvature_r, rail_curvature_l, rail_curvature_r : numpy.ndarray
        Lateral profile curvatures at the contact points, 1/mm, positive when convex towards
        the other body.
    two_point_l, two_point_r : numpy.ndarray of bool
        A second, separate zone of the wheel is within ``two_point_tol_mm`` of touching.
    second_wheel_y_l, second_wheel_y_r : numpy.ndarray
        Wheel position of that second zone, mm (NaN where there is none).
    jumps_mm : tuple of float
        ``y`` (mm, midway between table points) where a contact point jumps along its wheel.
    jump_sides : tuple of str
        ``"left"``/``"right"`` for each jump.
    flange_contact_l_mm, flange_contact_r_mm : float or None
        Smallest displacement towards the left (``y > 0``) / right (``y < 0``, given as a
        positive number) at which the contact angle of the wheel moving to its rail reaches
        ``flange_angle_deg``. None if not reached within the table.
    flange_contact_mm : float or None
        The smaller of the two: the lateral play to flange contact.
    settings : dict
        Inputs: gauge, inclinations, flange back, radii, roll, thresholds, profile names.
    profiles : dict
        The four profiles used (``wheel_l``, ``wheel_r``, ``rail_l``, ``rail_r``).
    placement : dict
        Lateral position of the wheel origin and each rail's transform to track axes
        (``angle_rad``, ``dU_mm``, ``dZ_mm``), for drawing.
    notes : tuple of str
        What was assumed or cut (e.g. the table ends where a contact leaves a profile).
    """

    y_mm: np.ndarray
    wheel_y_l: np.ndarray
    wheel_y_r: np.ndarray
    wheel_z_l: np.ndarray
    wheel_z_r: np.ndarray
    rail_y_l: np.ndarray
    rail_y_r: np.ndarray
    rail_z_l: np.ndarray
    rail_z_r: np.ndarray
    contact_y_track_l: np.ndarray
    contact_y_track_r: np.ndarray
    r_l_mm: np.ndarray
    r_r_mm: np.ndarray
    delta_l_rad: np.ndarray
    delta_r_rad: np.ndarray
    roll_rad: np.ndarray
    wheel_curvature_l: np.ndarray
    wheel_curvature_r: np.ndarray
    rail_curvature_l: np.ndarray
    rail_curvature_r: np.ndarray
    two_point_l: np.ndarray
    two_point_r: np.ndarray
    second_wheel_y_l: np.ndarray
    second_wheel_y_r: np.ndarray
    jumps_mm: tuple
    jump_sides: tuple
    flange_contact_l_mm: float | None
    flange_contact_r_mm: float | None
    settings: dict
    profiles: dict = field(repr=False)
    placement: dict = field(repr=False)
    notes: tuple = ()

    _ARRAYS = ("wheel_y_l", "wheel_y_r", "wheel_z_l", "wheel_z_r", "rail_y_l", "rail_y_r",
               "rail_z_l", "rail_z_r", "contact_y_track_l", "contact_y_track_r", "r_l_mm",
               "r_r_mm", "delta_l_rad", "delta_r_rad", "roll_rad", "wheel_curvature_l",
               "wheel_curvature_r", "rail_curvature_l", "rail_curvature_r")

    def __post_init__(self):
        for name in ("y_mm", "two_point_l", "two_point_r", "second_wheel_y_l",
                     "second_wheel_y_r") + self._ARRAYS:
            arr = np.array(getattr(self, name))
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def delta_r_mm(self) -> np.ndarray:
        """Rolling-radius difference ``r_l - r_r`` over ``y_mm``, mm."""
        return self.r_l_mm - self.r_r_mm

    @property
    def flange_contact_mm(self) -> float | None:
        """Lateral play to flange contact, mm: the smaller of the left and right values."""
        vals = [v for v in (self.flange_contact_l_mm, self.flange_contact_r_mm) if v is not None]
        return min(vals) if vals else None

    @property
    def e_mm(self) -> float:
        """Half the distance between the two contact points of the centred wheelset, mm."""
        k = int(np.argmin(np.abs(self.y_mm)))
        return 0.5 * float(self.contact_y_track_l[k] + self.contact_y_track_r[k])

    def _check_y(self, y):
        y = np.asarray(y, dtype=float)
        lo, hi = float(self.y_mm[0]), float(self.y_mm[-1])
        if not np.all(np.isfinite(y)) or np.any(y < lo - 1e-9) or np.any(y > hi + 1e-9):
            bad = y[~np.isfinite(y) | (y < lo - 1e-9) | (y > hi + 1e-9)].ravel()[0]
            raise ValueError(f"y = {bad} mm is outside the contact table ({lo:g} to {hi:g} mm)")
        return y

    def delta_r(self, y_mm):
        """Rolling-radius difference at lateral displacements (linear interpolation).

        Parameters
        ----------
        y_mm : float or array_like
            Lateral displacements, mm, within the table.

        Returns
        -------
        float or numpy.ndarray
            ``r_l - r_r``, mm.

        Raises
        ------
        ValueError
            A displacement outside the table.
        """
        y = self._check_y(y_mm)
        out = np.interp(y, self.y_mm, self.delta_r_mm)
        return float(out) if out.ndim == 0 else out

    def at(self, y_mm: float) -> dict:
        """Every quantity of the table at one lateral displacement (linear interpolation).

        Parameters
        ----------
        y_mm : float
            Lateral displacement, mm, within the table. At a contact jump the interpolation
            mixes the two sides of the jump over one table step.

        Returns
        -------
        dict
            The array fields by name (floats), ``delta_r_mm``, and the two-point flags of
            the nearest table point.

        Raises
        ------
        ValueError
            A displacement outside the table.
        """
        y = float(self._check_y(y_mm))
        out = {"y_mm": y}
        for name in self._ARRAYS:
            out[name] = float(np.interp(y, self.y_mm, getattr(self, name)))
        out["delta_r_mm"] = out["r_l_mm"] - out["r_r_mm"]
        k = int(np.argmin(np.abs(self.y_mm - y)))
        out["two_point_l"] = bool(self.two_point_l[k])
        out["two_point_r"] = bool(self.two_point_r[k])
        return out

    def to_dict(self) -> dict:
        """The table as plain lists and numbers (JSON-friendly).

        Returns
        -------
        dict
            Arrays as lists, ``delta_r_mm``, jumps, flange contact, settings and notes.
        """
        return result_dict(self, ("y_mm", *self._ARRAYS, "delta_r_mm", "two_point_l",
                                  "two_point_r", "jumps_mm", "jump_sides", "flange_contact_mm",
                                  "flange_contact_l_mm", "flange_contact_r_mm", "settings",
                                  "notes"))

    def plot(self, y_show_mm=None, ax=None):
        """Contact points on the profiles and the rolling-radius difference.

        Parameters
        ----------
        y_show_mm : sequence of float, optional
            Displacements at which the left wheel is drawn on its rail (default: 0, half
            the flange play, the flange contact).
        ax : sequence of two matplotlib Axes, optional
            Axes to draw into (profiles, delta_r); new ones by default.

        Returns
        -------
        control.ControlPlot
            See :func:`articss.plotting.contact_table_plot`.
        """
        from ..plotting.contact import contact_table_plot

        return contact_table_plot(self, y_show_mm=y_show_mm, ax=ax)


# --------------------------------------------------------------------------------------------
# placement
# --------------------------------------------------------------------------------------------
class _Curve:
    """A profile as a C2 cubic z(u), resampled on a uniform grid for fast evaluation.

    The points are first interpolated by a not-a-knot cubic spline; that spline is sampled
    every ``H`` mm and re-interpolated (error of order H**4 times the fourth derivative, far
    below 1e-6 mm), so that value, slope and curvature come from one index computation
    instead of a search.
    """

    H = 0.02

    def __init__(self, u, z):
        from scipy.interpolate import CubicSpline

        first = make_interp_spline(u, z, k=3)
        self.lo, self.hi = float(u[0]), float(u[-1])
        n = max(int(math.ceil((self.hi - self.lo) / self.H)), 4)
        self.h = (self.hi - self.lo) / n
        grid = self.lo + self.h * np.arange(n + 1)
        grid[-1] = self.hi
        self.c = CubicSpline(grid, first(grid)).c
        self.n = n

    @classmethod
    def fit(cls, u, z):
        return cls(u, z)

    def _local(self, x):
        j = np.clip(((x - self.lo) / self.h).astype(np.int64), 0, self.n - 1)
        return j, x - (self.lo + self.h * j)

    def s0(self, x):
        j, t = self._local(np.asarray(x, dtype=float))
        c = self.c
        return ((c[0, j] * t + c[1, j]) * t + c[2, j]) * t + c[3, j]

    def all(self, x):
        """Value, first and second derivatives at x."""
        j, t = self._local(np.asarray(x, dtype=float))
        c0, c1, c2, c3 = self.c[0, j], self.c[1, j], self.c[2, j], self.c[3, j]
        return (((c0 * t + c1) * t + c2) * t + c3, (3 * c0 * t + 2 * c1) * t + c2,
                6 * c0 * t + 2 * c1)


def _rotate(u, z, angle):
    c, s = math.cos(angle), math.sin(angle)
    return c * u - s * z, s * u + c * z


def _place_rail(rail: Profile, inclination: float, gauge_mm: float, depth_mm: float,
                origin_to_gauge_mm: float | None, what: str):
    """Incline a rail (top towards the track centre) and put its gauge point at gauge/2.

    Returns the rail as a spline in track axes (outward lateral U from the track centre,
    Z up with the rail top at 0) over its contact part, and the transform (angle, dU, dZ).
    """
    alpha = math.atan(inclination)
    U, Z = _rotate(rail.y_mm, rail.z_mm, alpha)
    top = int(np.argmax(Z))
    z_gauge = Z[top] - depth_mm
    if origin_to_gauge_mm is None:
        k = top
        while k > 0 and Z[k - 1] > z_gauge:
            k -= 1
        if k == 0:
            raise ValueError(f"{what}: the rail profile {rail.name!r} does not reach "
                             f"{depth_mm:g} mm below its top on the gauge side (gauge point)")
        t = (z_gauge - Z[k - 1]) / (Z[k] - Z[k - 1])
        u_gauge = U[k - 1] + t * (U[k] - U[k - 1])
        dU = gauge_mm / 2 - u_gauge
    else:
        dU = gauge_mm / 2 + origin_to_gauge_mm
    dZ = -Z[top]
    U, Z = U + dU, Z + dZ
    # the contact part: a graph in U, no steeper than MAX_RAIL_SLOPE_DEG, around the top
    dU_ = np.diff(U)
    slope = np.diff(Z) / np.where(dU_ > 0, dU_, np.nan)
    ok = np.isfinite(slope) & (np.abs(slope) <= math.tan(math.radians(MAX_RAIL_SLOPE_DEG)))
    lo = hi = min(top, ok.size - 1)
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < ok.size and ok[hi]:
        hi += 1
    curve = _Curve.fit(U[lo:hi + 1], Z[lo:hi + 1])
    return curve, {"angle_rad": alpha, "dU_mm": dU, "dZ_mm": dZ}


def _wheel_curve(wheel: Profile):
    """The wheel from its flange tip to its field side (the back of the flange never touches)."""
    tip = int(np.argmin(wheel.z_mm))
    if wheel.y_mm.size - tip < 10:
        raise ValueError(f"wheel {wheel.name!r}: fewer than 10 points field-side of its lowest "
                         "point; is it mirrored (flange on the field side)?")
    return _Curve.fit(wheel.y_mm[tip:], wheel.z_mm[tip:])


def _flange_face(wc: _Curve):
    """Steepest point of the flange front (wheel y, mm), or None for a wheel without one."""
    u = np.arange(wc.lo, min(wc.hi, 0.0), 0.05)
    if u.size < 3:
        return None
    _, z1, _ = wc.all(u)          # the front rises from the tip towards the tread
    k = int(np.argmax(z1))
    return float(u[k]) if z1[k] >= 1.0 else None


# --------------------------------------------------------------------------------------------
# contact search
# --------------------------------------------------------------------------------------------
def _coarse(y, sigma, wc: _Curve, rc: _Curve, Yw0, step):
    """Two lowest separate local minima of the vertical gap, on a coarse wheel grid.

    ``sigma`` is +1 (left: the wheel moves outward by y) or -1 (right: inward by y).
    """
    n = max(1, int(round(COARSE_STEP_MM / step)))
    hc = n * step
    ymin, ymax = float(y[0]), float(y[-1])
    shift_lo = sigma * (ymin if sigma > 0 else ymax)  # the smallest sigma*y
    shift_hi = sigma * (ymax if sigma > 0 else ymin)
    u_lo = max(wc.lo, rc.lo - Yw0 - shift_hi)
    u_hi = min(wc.hi, rc.hi - Yw0 - shift_lo)
    if u_hi - u_lo < 2 * hc:
        return None
    K = int(math.floor((u_hi - u_lo) / hc)) + 1
    uk = u_lo + hc * np.arange(K)
    zk = wc.s0(uk).astype(np.float32)
    U0 = Yw0 + u_lo + shift_lo
    J = n * (K - 1) + y.size
    Uj = U0 + step * np.arange(J)
    inside = (Uj >= rc.lo) & (Uj <= rc.hi)
    Zt = np.full(J, -1e9, dtype=np.float32)
    Zt[inside] = rc.s0(Uj[inside])
    # row i of the left table reads Zt[n k + i]; the right one the same rows reversed
    idx = (n * np.arange(K, dtype=np.int32))[None, :] + np.arange(y.size, dtype=np.int32)[:, None]
    g = zk[None, :] - np.take(Zt, idx)
    if sigma < 0:
        g = g[::-1]
    rows = np.arange(y.size)
    k1 = np.argmin(g, axis=1)
    local = np.zeros(g.shape, dtype=bool)
    np.less_equal(g[:, 1:-1], g[:, :-2], out=local[:, 1:-1])
    local[:, 1:-1] &= g[:, 1:-1] < g[:, 2:]
    sep = int(math.ceil(SEPARATE_ZONES_MM / hc))
    kk = np.arange(K, dtype=np.int32)[None, :]
    local &= (kk < (k1 - sep)[:, None]) | (kk > (k1 + sep)[:, None])
    local &= g < 1e8
    g2 = np.where(local, g, np.inf)
    k2 = np.argmin(g2, axis=1)
    has2 = np.isfinite(g2[rows, k2])
    touch = g[rows, k1] < 1e8
    return uk[k1], np.where(has2, uk[k2], uk[k1]), has2, touch, hc, (u_lo, u_hi)


def _gap(u, y, sigma, c, s, wc: _Curve, rc: _Curve, Yw0):
    """Vertical wheel-rail gap at wheel point u (rolled wheelset), and the rail point."""
    z = wc.s0(u)
    U = sigma * y + c * (Yw0 + u) - sigma * s * z
    Uc = np.clip(U, rc.lo, rc.hi)
    gap = sigma * s * (Yw0 + u) + c * z - rc.s0(Uc)
    return np.where(U == Uc, gap, np.inf)


def _newton(u, y, sigma, c, s, wc: _Curve, rc: _Curve, Yw0, lo, hi, iters):
    """Newton on d(gap)/du = 0 within [lo, hi]; also whether it settled on a minimum."""
    step = np.zeros_like(u)
    for it in range(iters + 1):
        z, z1, z2 = wc.all(u)
        U = np.clip(sigma * y + c * (Yw0 + u) - sigma * s * z, rc.lo, rc.hi)
        _, r1, r2 = rc.all(U)
        dU = c - sigma * s * z1
        f = sigma * s + c * z1 - r1 * dU
        fp = c * z2 - r2 * dU ** 2 + r1 * sigma * s * z2
        if it == iters or (it and np.max(np.abs(step)) < 1e-10):
            break
        step = np.where(fp > 0, -f / np.where(fp > 0, fp, 1.0), 0.0)
        u = np.clip(u + step, lo, hi)
    return u, (fp > 0) & (np.abs(f) < 1e-7)


def _refine(u, y, sigma, phi, wc: _Curve, rc: _Curve, Yw0, hc, iters=6):
    """Newton on d(gap)/du = 0 near u (clipped to +-2 coarse steps); returns u, gap, dgap/dphi.

    Where Newton does not settle on a minimum (a conformal patch: the gap is flat or its
    curvature negative), the lowest point of a fine local scan is taken instead.
    """
    c, s = np.cos(phi) * np.ones_like(u), np.sin(phi) * np.ones_like(u)
    lo, hi = np.maximum(u - 2 * hc, wc.lo), np.minimum(u + 2 * hc, wc.hi)
    u, ok = _newton(u.copy(), y, sigma, c, s, wc, rc, Yw0, lo, hi, iters)
    if not ok.all():
        k = np.flatnonzero(~ok)
        t = np.linspace(0.0, 1.0, 81)
        cand = lo[k, None] + (hi[k] - lo[k])[:, None] * t[None, :]
        g = _gap(cand, y[k, None], sigma, c[k, None], s[k, None], wc, rc, Yw0)
        best = cand[np.arange(k.size), np.argmin(g, axis=1)]
        width = (hi[k] - lo[k]) / 80
        uk, _ = _newton(best.copy(), y[k], sigma, c[k], s[k], wc, rc, Yw0,
                        np.maximum(best - width, lo[k]), np.minimum(best + width, hi[k]), iters)
        keep = _gap(uk, y[k], sigma, c[k], s[k], wc, rc, Yw0) <= \
            _gap(best, y[k], sigma, c[k], s[k], wc, rc, Yw0)
        u[k] = np.where(keep, uk, best)
    z = wc.s0(u)
    U = sigma * y + c * (Yw0 + u) - sigma * s * z
    Uc = np.clip(U, rc.lo, rc.hi)
    r0_, r1, _ = rc.all(Uc)
    gap = sigma * s * (Yw0 + u) + c * z - r0_
    gap = np.where(U == Uc, gap, np.inf)
    dg_dphi = sigma * c * (Yw0 + u) - s * z - r1 * (-s * (Yw0 + u) - sigma * c * z)
    return u, Uc, gap, dg_dphi


def _side_contacts(y, sigma, phi, wc, rc, Yw0, coarse, start=None):
    """Refine both candidate zones; ``start`` = (u_a, u_b) warm-starts them (roll iterations)."""
    u1, u2, has2, touch, hc, _ = coarse
    ua, ub = (u1, u2) if start is None else start
    a = _refine(ua, y, sigma, phi, wc, rc, Yw0, hc)
    b = _refine(ub, y, sigma, phi, wc, rc, Yw0, hc)
    use_b = has2 & (b[2] < a[2])
    pick = [np.where(use_b, bb, aa) for aa, bb in zip(a, b, strict=True)]
    other = [np.where(use_b, aa, bb) for aa, bb in zip(a, b, strict=True)]
    other_ok = has2 & (np.abs(other[0] - pick[0]) > SEPARATE_ZONES_MM)
    return pick, other, other_ok, (a[0], b[0])


def contact_geometry(wheel: Profile, rail: Profile, *, gauge_mm: float = 1435.0,
                     inclination: float = 1 / 40, flange_back_mm: float = 1360.0,
                     wheel_radius_mm: float = 460.0, wheel_right: Profile | None = None,
                     rail_right: Profile | None = None,
                     wheel_radius_right_mm: float | None = None,
                     inclination_right: float | None = None, y_max_mm: float = 15.0,
                     step_mm: float = 0.01, roll: bool = False, flange_angle_deg: float = 45.0,
                     two_point_tol_mm: float = 0.05, gauge_depth_mm: float = 14.0,
                     rail_origin_to_gauge_mm: float | None = None,
                     tape_circle_mm: float = 70.0) -> ContactTable:
    """Contact table of a wheelset on a straight track over its lateral displacement.

    Parameters
    ----------
    wheel : Profile
        Wheel profile (left wheel, and the right one unless ``wheel_right`` is given).
    rail : Profile
        Rail profile, upright in its own axes (left rail, and right unless ``rail_right``).
    gauge_mm : float
        Track gauge, mm, between the gauge points ``gauge_depth_mm`` below the rail tops.
    inclination : float
        Rail inclination (tangent: 1/40, 1/30, 1/20; 0 for a rail already in track axes),
        the top tilted towards the track centre.
    flange_back_mm : float
        Distance between the backs of the flanges, mm.
    wheel_radius_mm : float
        Radius of the (left) wheel's tape circle ``y = 0``, mm.
    wheel_right, rail_right : Profile, optional
        Right-side profiles, in the same outward-positive axes as the left ones.
    wheel_radius_right_mm : float, optional
        Right tape-circle radius, mm (default: ``wheel_radius_mm``).
    inclination_right : float, optional
        Right rail inclination (default: ``inclination``).
    y_max_mm : float
        The table covers ``-y_max_mm`` to ``+y_max_mm``; it stops earlier, with a note, where
        a contact point would leave a profile.
    step_mm : float
        Table step, mm.
    roll : bool
        False (default): each wheel is lowered onto its rail on its own, without wheelset
        roll, as the reference rolling-radius tables of EN 15302 are. True: rigid wheelset,
        the roll angle is solved so that both wheels touch.
    flange_angle_deg : float
        Contact angle that defines flange contact, deg.
    two_point_tol_mm : float
        A second contact zone within this vertical distance of touching counts as a second
        contact point, mm (of the order of the elastic approach of a loaded wheel).
    gauge_depth_mm : float
        Depth of the gauge point below the rail top, mm (EN 13848-1: 14 mm).
    rail_origin_to_gauge_mm : float, optional
        If given, the rail is placed by its origin instead of by its gauge point: the origin
        lies this far outward from the nominal gauge point (UIC 519 / EN 15302 and GENSYS
        reference profiles: 32.5 mm).
    tape_circle_mm : float
        Distance from the back of the flange to the wheel profile's ``y = 0``, mm (EN 13715:
        70 mm).

    Returns
    -------
    ContactTable
        Frozen table; see its attributes.

    Raises
    ------
    ValueError
        One line: inputs out of range, profiles that never touch, a gauge and flange-back
        spacing that put the centred wheelset on a flange or off the tread.

    See Also
    --------
    equivalent_conicity : EN 15302 conicity from the table.
    hertz_contact : contact ellipses at the contact points.
    """
    what = "contact_geometry"
    gauge_mm = positive_scalar(gauge_mm, "gauge_mm")
    flange_back_mm = positive_scalar(flange_back_mm, "flange_back_mm")
    r0l = positive_scalar(wheel_radius_mm, "wheel_radius_mm")
    r0r = r0l if wheel_radius_right_mm is None else positive_scalar(
        wheel_radius_right_mm, "wheel_radius_right_mm")
    y_max_mm = positive_scalar(y_max_mm, "y_max_mm")
    step_mm = positive_scalar(step_mm, "step_mm")
    positive_scalar(two_point_tol_mm, "two_point_tol_mm")
    if not 0 < flange_angle_deg < 90:
        raise ValueError(f"{what}: flange_angle_deg must be between 0 and 90, got "
                         f"{flange_angle_deg!r}")
    if flange_back_mm >= gauge_mm:
        raise ValueError(f"{what}: flange back {flange_back_mm:g} mm is not less than the gauge "
                         f"{gauge_mm:g} mm")
    incl_l = float(inclination)
    incl_r = incl_l if inclination_right is None else float(inclination_right)
    for v, n in ((incl_l, "inclination"), (incl_r, "inclination_right")):
        if not (math.isfinite(v) and abs(v) < 0.2):
            raise ValueError(f"{what}: {n} must be a small slope such as 1/40, got {v!r}")
    wl, wr = wheel, wheel if wheel_right is None else wheel_right
    rl, rr = rail, rail if rail_right is None else rail_right
    for p, k, n in ((wl, "wheel", "wheel"), (wr, "wheel", "wheel_right"), (rl, "rail", "rail"),
                    (rr, "rail", "rail_right")):
        if not isinstance(p, Profile) or p.kind != k:
            raise ValueError(f"{what}: {n} must be a {k} Profile, got "
                             f"{getattr(p, 'kind', type(p).__name__)!r}")
    n_half = int(round(y_max_mm / step_mm))
    y = step_mm * np.arange(-n_half, n_half + 1)
    Yw0 = flange_back_mm / 2 + tape_circle_mm
    wcl, wcr = _wheel_curve(wl), _wheel_curve(wr)
    rcl, tl = _place_rail(rl, incl_l, gauge_mm, gauge_depth_mm, rail_origin_to_gauge_mm, what)
    rcr, tr = _place_rail(rr, incl_r, gauge_mm, gauge_depth_mm, rail_origin_to_gauge_mm, what)
    sides = ((1, wcl, rcl, wl, rl), (-1, wcr, rcr, wr, rr))
    coarse = []
    for sigma, wc, rc, wp, rp in sides:
        c = _coarse(y, sigma, wc, rc, Yw0, step_mm)
        if c is None or not c[3][n_half]:
            raise ValueError(f"{what}: wheel {wp.name!r} and rail {rp.name!r} never touch: the "
                             f"wheel (y from {wc.lo:.1f} to {wc.hi:.1f} mm at {Yw0:g} mm from the "
                             f"track centre) misses the rail ({rc.lo:.1f} to {rc.hi:.1f} mm); "
                             "check the profile origins")
        coarse.append(c)
    phi = np.zeros_like(y)
    starts = [None, None]
    for _ in range(8 if roll else 1):
        phi_used = phi
        res = [_side_contacts(y, sg, phi, wc, rc, Yw0, cs, st)
               for (sg, wc, rc, _, _), cs, st in zip(sides, coarse, starts, strict=True)]
        starts = [r[3] for r in res]
        pl, pr = res[0][0], res[1][0]
        with np.errstate(invalid="ignore", divide="ignore"):
            dphi = -(pl[2] - pr[2]) / (pl[3] - pr[3])
        dphi = np.where(np.isfinite(dphi), dphi, 0.0)
        if not roll or np.max(np.abs(dphi)) < 1e-13:
            break
        phi = phi + dphi
    roll_out = phi_used if roll else dphi
    sgn_l = res[0][:3]
    sgn_r = res[1][:3]
    # validity: both contacts strictly inside the searched parts of both profiles
    valid = np.isfinite(pl[2]) & np.isfinite(pr[2])
    for (_, wc, rc, _, _), cs, (pick, _, _) in zip(sides, coarse, (sgn_l, sgn_r), strict=True):
        ulo, uhi = cs[5]
        margin = cs[4]
        valid &= (pick[0] > max(wc.lo, ulo) + margin) & (pick[0] < min(wc.hi, uhi) - margin)
        valid &= (pick[1] > rc.lo + margin) & (pick[1] < rc.hi - margin)
        valid &= cs[3]
    if not valid[n_half]:
        raise ValueError(f"{what}: with gauge {gauge_mm:g} mm and flange back "
                         f"{flange_back_mm:g} mm the centred wheelset touches the end of a "
                         "profile (off the tread or over the flange): the gauge makes this "
                         "wheel-rail pair impossible")
    for wc, pick, wp in ((wcl, sgn_l[0], wl), (wcr, sgn_r[0], wr)):
        face = _flange_face(wc)
        if face is not None and pick[0][n_half] < face:
            raise ValueError(f"{what}: with gauge {gauge_mm:g} mm and flange back "
                             f"{flange_back_mm:g} mm the centred wheel {wp.name!r} rides on its "
                             f"flange (contact at y = {pick[0][n_half]:.1f} mm, flange face at "
                             f"{face:.1f} mm): the gauge makes this wheel-rail pair impossible")
    lo = n_half
    while lo > 0 and valid[lo - 1]:
        lo -= 1
    hi = n_half
    while hi < y.size - 1 and valid[hi + 1]:
        hi += 1
    notes = []
    if roll:
        unsettled = np.abs(dphi[lo:hi + 1]) > 1e-9
        if unsettled.any():
            notes.append(f"roll not converged to 1e-9 rad at {int(unsettled.sum())} points "
                         f"(largest last correction {np.abs(dphi[lo:hi + 1]).max():.1e} rad)")
    if lo > 0 or hi < y.size - 1:
        notes.append(f"table cut to y = {y[lo]:.2f} .. {y[hi]:.2f} mm (of +-{y_max_mm:g}): "
                     "beyond, a contact point leaves a profile (flange climbed or tread end)")
    sl = slice(lo, hi + 1)
    y = y[sl]
    out = {}
    for tag, (wc, rc), (pick, other, other_ok), r0, t in (
            ("l", (wcl, rcl), sgn_l, r0l, tl), ("r", (wcr, rcr), sgn_r, r0r, tr)):
        u, U = pick[0][sl], pick[1][sl]
        zw, z1w, z2w = wc.all(u)
        Z, r1, r2 = rc.all(U)
        ur, zr = _rotate(U - t["dU_mm"], Z - t["dZ_mm"], -t["angle_rad"])
        out[f"wheel_y_{tag}"], out[f"wheel_z_{tag}"] = u, zw
        out[f"rail_y_{tag}"], out[f"rail_z_{tag}"] = ur, zr
        out[f"contact_y_track_{tag}"] = U
        out[f"r_{tag}_mm"] = r0 - zw
        out[f"delta_{tag}_rad"] = np.arctan(r1)
        out[f"wheel_curvature_{tag}"] = z2w / (1 + z1w ** 2) ** 1.5
        out[f"rail_curvature_{tag}"] = -r2 / (1 + r1 ** 2) ** 1.5
        two = other_ok[sl] & (other[2][sl] - pick[2][sl] <= two_point_tol_mm)
        out[f"two_point_{tag}"] = two
        out[f"second_wheel_y_{tag}"] = np.where(two, other[0][sl], np.nan)
    jumps, jsides = [], []
    thr = np.maximum(SEPARATE_ZONES_MM, 20 * step_mm)
    for tag, name in (("l", "left"), ("r", "right")):
        d = np.abs(np.diff(out[f"wheel_y_{tag}"]))
        for k in np.flatnonzero(d > thr):
            jumps.append(float(0.5 * (y[k] + y[k + 1])))
            jsides.append(name)
    order = np.argsort(jumps)
    fc_l = _first_crossing(y, out["delta_l_rad"], math.radians(flange_angle_deg), +1)
    fc_r = _first_crossing(y, out["delta_r_rad"], math.radians(flange_angle_deg), -1)
    for fc, name in ((fc_l, "left"), (fc_r, "right")):
        if fc == 0.0:
            raise ValueError(f"{what}: the centred wheelset already bears on the {name} flange "
                             f"(contact angle >= {flange_angle_deg:g} deg at y = 0): gauge "
                             f"{gauge_mm:g} mm with flange back {flange_back_mm:g} mm leaves no "
                             "lateral play for these profiles")
    settings = {"gauge_mm": gauge_mm, "inclination": incl_l, "inclination_right": incl_r,
                "flange_back_mm": flange_back_mm, "wheel_radius_mm": r0l,
                "wheel_radius_right_mm": r0r, "roll": bool(roll),
                "flange_angle_deg": float(flange_angle_deg),
                "two_point_tol_mm": float(two_point_tol_mm), "step_mm": step_mm,
                "gauge_depth_mm": gauge_depth_mm,
                "rail_origin_to_gauge_mm": rail_origin_to_gauge_mm,
                "tape_circle_mm": tape_circle_mm, "wheel": wl.name, "wheel_right": wr.name,
                "rail": rl.name, "rail_right": rr.name}
    return ContactTable(
        y_mm=y, roll_rad=roll_out[sl], jumps_mm=tuple(np.asarray(jumps)[order].tolist()),
        jump_sides=tuple(np.asarray(jsides, dtype=object)[order].tolist()),
        flange_contact_l_mm=fc_l, flange_contact_r_mm=fc_r, settings=settings,
        profiles={"wheel_l": wl, "wheel_r": wr, "rail_l": rl, "rail_r": rr},
        placement={"wheel_origin_mm": Yw0, "rail_l": tl, "rail_r": tr},
        notes=tuple(notes), **out)


def _first_crossing(y, delta, threshold, direction):
    """Smallest |y| in ``direction`` at which ``delta >= threshold`` (interpolated), or None."""
    k0 = int(np.argmin(np.abs(y)))
    idx = np.arange(k0, y.size) if direction > 0 else np.arange(k0, -1, -1)
    above = delta[idx] >= threshold
    if not above.any():
        return None
    j = int(np.argmax(above))
    if j == 0:
        return 0.0
    a, b = idx[j - 1], idx[j]
    t = (threshold - delta[a]) / (delta[b] - delta[a])
    return float(abs(y[a] + t * (y[b] - y[a])))
