"""The wheel-rail forces of one rigid wheelset from its contact table (vectorised).

A pure function of the wheelset's lateral displacement ``y`` and yaw ``psi`` relative to the
track (and of the curvature, its axle load, the roll moment on it and the creep law), over
arrays of any shape, for steady curving (:mod:`articss.curving.contact`) and the nonlinear
time-domain consist alike::

    wc = wheelset_contact(parse_contact("S1002/60E1/40").table(roll=True))
    f = wc.forces(y_m, yaw_rad, curvature_per_m=1 / 600, axle_load_n=168e3, mu=0.3)
    f.lateral_n, f.yaw_moment_nm, f.y_over_q, f.two_point

Every wheel has up to three contact points. **Tread zones**: the table's contact,
interpolated within its branch of the table (between two jumps of the contact point). Where
the table flags two-point contact around a jump (a second zone within its
``two_point_tol_mm`` of touching), both zones touch: each keeps the geometry of its own
branch (extrapolated linearly into the band) and they share the wheel's tread load, the upper
zone's share rising monotonically (a C1 cubic) from 0 at the band's start through 1/2 at the
jump to 1 at its end. That share stands in for the elastic split, which needs the zones' gaps
the table does not carry. **Flange face**: beyond the last tread point before the contact
jumps onto the flange face (``flange_onset_m``, within one table step of the table's
``flange_contact_mm``) the wheel keeps bearing on that tread point, held there, and the face
touches the rail too (two-point contact) with its geometry 0.05 mm past the jump and a Hertzian
normal force ``N = (d / c)^(3/2)``: ``c`` its Hertz approach per ``N^(2/3)``, ``d`` its normal
approach ``(u - onset)(tan delta_face - tan delta_tread) cos delta_face`` for a wheel that
rides up its tread point's slope (the rail laterally rigid, the tread's own approach left
out). The tread load of each wheel follows from the wheelset's vertical and roll equilibrium
about its axle (the axle load, the moment ``r F_y`` of the lateral contact forces, the face's
normal force, the tangential forces' vertical parts and the external roll moment), the spin
from its pitch equilibrium (no traction: ``sum F_x r = 0``). A tread that the equilibrium
unloads (the flange carries the wheel: it climbs, or the wheel lifts) is flagged
``tread_unloaded``.

Kinematics of each point (rigid wheelset rolling at spin ``Omega = s V / r0``, steady):
``xi = 1 - kappa y_c - s r / r0``, ``eta = -psi (cos delta + s (r / r0) tan delta sin delta)``
(the contact point leads the axle by ``r tan(delta) psi`` on a yawed wheel, which at a
flange makes ``eta ~ -psi / cos delta``), spin ``kappa cos delta -+ (s / r0) sin(delta -+ phi)``
(left, right; ``phi`` the wheelset roll). Creep forces from :func:`articss.contact.creep_forces`
with the Hertz ellipse at the current normal force (``a, b ~ N^(1/3)``, shape from
:func:`articss.contact.hertz_contact`; ratios beyond Kalker's table, ``a/b > 10`` at a flange
face, are clipped to it keeping ``sqrt(ab)``). Signs: track axes, ``y`` left, forces on the
wheelset (``lateral_n``, ``yaw_moment_nm``); ``Y`` and ``Q`` per wheel are the wheel's forces
on its rail, ``Y`` positive toward that rail's field side. Decisions, alternatives and
numbers: ``docs/curving.md`` ("Curving on real wheels and rails").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from ..results import result_dict
from .creep import LAWS, PolachParameters, creep_forces
from .geometry import ContactTable
from .hertz import hertz_contact, hertz_ellipse
from .kalker import (
    DEFAULT_POISSON,
    DEFAULT_SHEAR_MODULUS_PA,
    G_MIN,
    KalkerCoefficients,
    kalker_coefficients,
)

__all__ = ["WheelsetContact", "WheelsetForces", "wheelset_contact", "wheelset_forces",
           "nadal_limit", "FLANGE_POINT_OFFSET_MM", "SATURATION_RATIO", "DEFAULT_MU",
           "POINTS"]

#: Where the flange point's geometry is read: this far (mm) past the last tread point.
FLANGE_POINT_OFFSET_MM = 0.05
#: A contact point is "creep saturated" when its tangential force reaches this share of mu N.
SATURATION_RATIO = 0.95
#: Default friction coefficient (dry rail, a usual design value; always printed with results).
DEFAULT_MU = 0.3
#: The contact points of a wheelset, in the order of the per-point arrays.
POINTS = ("tread_left", "tread_right", "tread2_left", "tread2_right", "flange_left",
          "flange_right")

_SIDE = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
_ITERATIONS = 40
_DS = 1e-7        # step of the spin ratio for the pitch derivative
_GEOM = ("r", "delta", "yc", "a", "b", "n_ref")     # per-point geometry (m, rad, m, mm, mm, N)


def nadal_limit(flange_angle_rad, mu):
    """Nadal's limit of ``Y/Q`` for a flange angle and friction coefficient.

    ``(tan(gamma) - mu) / (1 + mu tan(gamma))`` (Nadal 1908; e.g. Marquis & Greif, "Application
    of Nadal limit in the prediction of wheel climb derailment", ASME JRC2011-56064): the
    wheel climbs when its lateral over vertical force exceeds it with the flange friction
    saturated upward.

    Parameters
    ----------
    flange_angle_rad : float or array_like
        Largest contact angle of the flange (rad).
    mu : float or array_like
        Friction coefficient (-).

    Returns
    -------
    float or numpy.ndarray
    """
    t = np.tan(flange_angle_rad)
    out = (t - mu) / (1 + mu * t)
    return float(out) if np.ndim(out) == 0 else out


@dataclass(frozen=True, eq=False)
class _Side:
    """One wheel's table in its own outward coordinate ``u`` (toward its flange), SI."""

    u: np.ndarray              # table displacements toward this wheel's flange (m), ascending
    geom: np.ndarray           # (6, n): r, delta, yc, a, b, n_ref along u
    hold: float                # beyond this u the tread is held (flange onset or table end)
    flange: dict | None        # the face point: geometry, compliance, approach rate
    bands: tuple               # (b0, j, b1, k_lo, k_hi, share spline) per two-point band
    angle: float               # largest contact angle (Nadal's)
    two_point: np.ndarray      # the table's flags along u


@dataclass(frozen=True, eq=False)
class WheelsetContact:
    """A contact table prepared for :meth:`forces` (SI; built by :func:`wheelset_contact`).

    Attributes
    ----------
    table : ContactTable
        The contact table.
    y_m : numpy.ndarray
        Lateral displacements of the table (m).
    roll_rad : numpy.ndarray
        The table's wheelset roll (rad).
    sides : tuple
        The left and right wheels' prepared tables (internal).
    flange_onset_m : tuple of float or None
        ``(left, right)`` lateral play to two-point flange contact (m, both positive), None
        for a wheel without a flange face in the table.
    flange_angle_rad : tuple of float
        Largest contact angle of each wheel (rad): Nadal's angle.
    bands_m : tuple
        ``(left, right)``: the two-point bands ``(start, jump, end)`` of each wheel (m, in
        the displacement toward that wheel's flange).
    r0_m : float
        Nominal rolling radius (m), the spin's scale.
    reference_load_n : float
        Wheel load of the reference ellipses (N).
    clipped : tuple of bool
        ``(tread, flange)``: ellipse ratios clipped to Kalker's table somewhere.
    notes : tuple of str
        What was assumed.
    """

    table: ContactTable = field(repr=False)
    y_m: np.ndarray = field(repr=False)
    roll_rad: np.ndarray = field(repr=False)
    sides: tuple = field(repr=False)
    flange_onset_m: tuple
    flange_angle_rad: tuple
    bands_m: tuple
    r0_m: float
    reference_load_n: float
    clipped: tuple
    notes: tuple = ()

    @property
    def y_range_m(self) -> tuple[float, float]:
        """The table's range of lateral displacement (m)."""
        return float(self.y_m[0]), float(self.y_m[-1])

    def forces(self, y_m, yaw_rad, *, curvature_per_m=0.0, axle_load_n, mu=DEFAULT_MU,
               law: str = "polach", roll_moment_nm=0.0, roll_stiffness_nm_rad=0.0,
               frame_roll_rad=0.0, speed_m_s=None, polach: PolachParameters | None = None,
               poisson: float = DEFAULT_POISSON,
               shear_modulus_pa: float = DEFAULT_SHEAR_MODULUS_PA,
               start: WheelsetForces | None = None) -> WheelsetForces:
        """Wheel-rail forces on the wheelset (vectorised; see :func:`wheelset_forces`).

        Parameters
        ----------
        y_m : float or array_like
            Lateral displacement relative to the track centreline (m, +y left).
        yaw_rad : float or array_like
            Yaw relative to the track tangent (rad, front to +y positive).
        curvature_per_m : float or array_like
            Signed track curvature (1/m, positive for a curve to the left).
        axle_load_n : float or array_like
            Vertical load of the wheelset on the rails (N): its static axle load.
        mu : float or array_like
            Friction coefficient (-), > 0.
        law : {"polach", "she", "linear"}
            Creep-force law (:func:`articss.contact.creep_forces`).
        roll_moment_nm : float or array_like
            External roll moment on the wheelset about its axle (N m, left side up
            positive), e.g. the gyroscopic moment.
        roll_stiffness_nm_rad : float or array_like
            Roll stiffness of the primary suspension between wheelset and frame (N m/rad):
            adds ``-k (phi(y) - frame_roll)`` with the table's wheelset roll ``phi(y)``.
        frame_roll_rad : float or array_like
            Roll of the frame the primary suspension acts against (rad).
        speed_m_s : float or array_like, optional
            Speed (m/s): only for Polach's friction falling with the slip velocity.
        polach : PolachParameters, optional
            Polach's parameters (default his original method).
        poisson : float
            Poisson's ratio for Kalker's coefficients.
        shear_modulus_pa : float
            Shear modulus (Pa).
        start : WheelsetForces, optional
            Forces of nearby states of the same shape (or of a shape the inputs' tiles):
            their spin ratios and tread loads start the wheelsets' own equilibrium
            iteration (the answer does not depend on it, only the iteration count).

        Returns
        -------
        WheelsetForces
        """
        return _forces(self, y_m, yaw_rad, curvature_per_m, axle_load_n, mu, law,
                       roll_moment_nm, roll_stiffness_nm_rad, frame_roll_rad, speed_m_s,
                       polach, poisson, shear_modulus_pa, start)

    def to_dict(self) -> dict:
        """The prepared contact's scalars, JSON-ready.

        Returns
        -------
        dict
            ``flange_onset_m``, ``flange_angle_rad``, ``bands_m``, ``r0_m``,
            ``reference_load_n``, ``clipped``, ``notes``.
        """
        return result_dict(self, ("flange_onset_m", "flange_angle_rad", "bands_m", "r0_m",
                                  "reference_load_n", "clipped", "notes"))


@dataclass(frozen=True, eq=False)
class WheelsetForces:
    """Wheel-rail forces of wheelsets (arrays of the broadcast input shape; SI).

    Per-point arrays have a last axis of six, :data:`POINTS`: the tread zone of each wheel,
    the second tread zone of a two-point band, the flange face (a point out of contact has
    zero force). Per-wheel arrays have a last axis of two: left, right.

    Attributes
    ----------
    lateral_n : numpy.ndarray
        Lateral force of the rails on the wheelset (N, +y).
    yaw_moment_nm : numpy.ndarray
        Yaw moment of the rails on the wheelset about its centre (N m).
    roll_rad : numpy.ndarray
        The wheelset's roll from the table (rad).
    spin_ratio : numpy.ndarray
        ``Omega r0 / V`` from the pitch equilibrium (-).
    normal_n : numpy.ndarray
        Normal force of every point (N).
    creepage : numpy.ndarray
        ``(..., 6, 3)``: longitudinal, lateral (-) and spin (1/m) creepage of every point.
    creep_n : numpy.ndarray
        ``(..., 6, 3)``: longitudinal force (N), lateral force in the contact plane (N) and
        spin moment (N m) on the wheel at every point.
    contact_angle_rad, radius_m : numpy.ndarray
        ``(..., 6)``: contact angle (track frame) and rolling radius of every point.
    active : numpy.ndarray of bool
        ``(..., 6)``: the point is in contact.
    y_force_n, q_force_n, y_over_q : numpy.ndarray
        ``(..., 2)``: the wheels' lateral (toward the rail's field side) and vertical forces
        on their rails (N) and their ratio.
    track_shift_n : numpy.ndarray
        ΣY, the axle's lateral force on the track (N, +y): ``-lateral_n``.
    wear_n : numpy.ndarray
        Wear number ``sum |F_x xi| + |F_y eta|`` over the points (N).
    saturation : numpy.ndarray
        ``(..., 6)``: ``|(F_x, F_y)| / (mu N)`` of every point (0 where out of contact).
    two_point : numpy.ndarray of bool
        ``(..., 2)``: the wheel touches at two points (two tread zones, or tread and face).
    flange_contact : numpy.ndarray of bool
        ``(..., 2)``: the wheel's flange face carries load.
    tread_unloaded : numpy.ndarray of bool
        ``(..., 2)``: the equilibrium asks for a negative tread normal force (the flange
        carries the wheel: climb; or the wheel lifts). No steady state exists there.
    beyond_table : numpy.ndarray of bool
        ``y`` outside the table on a side without a flange face.
    nadal_limit : numpy.ndarray
        ``(..., 2)``: Nadal's ``Y/Q`` limit of each wheel for its flange angle and ``mu``.
    mu : numpy.ndarray
        The friction coefficient used.
    law : str
        The creep-force law.
    """

    lateral_n: np.ndarray
    yaw_moment_nm: np.ndarray
    roll_rad: np.ndarray
    spin_ratio: np.ndarray
    normal_n: np.ndarray
    creepage: np.ndarray
    creep_n: np.ndarray
    contact_angle_rad: np.ndarray
    radius_m: np.ndarray
    active: np.ndarray
    y_force_n: np.ndarray
    q_force_n: np.ndarray
    y_over_q: np.ndarray
    track_shift_n: np.ndarray
    wear_n: np.ndarray
    saturation: np.ndarray
    two_point: np.ndarray
    flange_contact: np.ndarray
    tread_unloaded: np.ndarray
    beyond_table: np.ndarray
    nadal_limit: np.ndarray
    mu: np.ndarray
    law: str

    def to_dict(self) -> dict:
        """Every field, arrays as (nested) lists, JSON-ready.

        Returns
        -------
        dict
        """
        return result_dict(self)


def _clip_ratio(a, b):
    """Clip ``a/b`` to Kalker's table ``[G_MIN, 1/G_MIN]`` keeping ``sqrt(ab)``."""
    ratio = a / b
    g = np.clip(ratio, G_MIN * (1 + 1e-9), (1 - 1e-9) / G_MIN)
    c = np.sqrt(a * b)
    return c * np.sqrt(g), c / np.sqrt(g), g != ratio


def _band(flags, u, lo_lim, j, hi_lim):
    """The flagged two-point band ``(b0, b1)`` around the jump ``j`` (within the limits), or
    None when the table flags no second zone on both sides of it."""
    k = int(np.searchsorted(u, j))
    if k == 0 or k >= u.size or not (flags[k - 1] and flags[k]):
        return None
    a = k - 1
    while a > 0 and flags[a - 1] and u[a - 1] > lo_lim:
        a -= 1
    b = k
    while b < u.size - 1 and flags[b + 1] and u[b + 1] < hi_lim:
        b += 1
    if u[a] >= j or u[b] <= j:
        return None
    return float(u[a]), float(u[b])


def _side(table, tag, sign, q, theta):
    """Prepare one wheel: its arrays along ``u = sign * y``, bands, flange face."""
    y = np.asarray(table.y_mm, dtype=float)
    order = np.argsort(sign * y)
    u_mm = (sign * y)[order]
    side = "left" if tag == "l" else "right"
    h = hertz_contact(table, q, side=side)
    a, b, n = (np.asarray(v, dtype=float)[order] for v in (h.a_mm, h.b_mm, h.normal_force_n))
    ok = np.asarray(h.valid, dtype=bool)[order]
    notes = []
    if not ok.any():
        raise ValueError(f"wheelset_contact: no Hertzian contact on the {side} wheel")
    if not ok.all():
        a, b = np.interp(u_mm, u_mm[ok], a[ok]), np.interp(u_mm, u_mm[ok], b[ok])
        n = np.where(ok, n, q / np.cos(np.asarray(getattr(table, f"delta_{tag}_rad"))[order]))
        notes.append(f"{side}: {int((~ok).sum())} conformal (non-Hertzian) table points take "
                     "the ellipse of their Hertzian neighbours")
    a, b, clip = _clip_ratio(a, b)
    delta = np.asarray(getattr(table, f"delta_{tag}_rad"), dtype=float)[order]
    geom = np.vstack([np.asarray(getattr(table, f"r_{tag}_mm"))[order] * 1e-3, delta,
                      sign * np.asarray(getattr(table, f"contact_y_track_{tag}"))[order] * 1e-3,
                      a, b, n])
    flags = np.asarray(getattr(table, f"two_point_{tag}"), dtype=bool)[order]
    jumps = sorted(sign * j for j, sd in zip(table.jumps_mm, table.jump_sides, strict=True)
                   if sd == side)
    jumps = [j for j in jumps if j > u_mm[0] and j < u_mm[-1]]
    angle = float(delta[u_mm >= 0].max())
    # the flange face: the first jump after which the contact angle reaches theta
    fc = table.flange_contact_l_mm if tag == "l" else table.flange_contact_r_mm
    flange, hold, face_jump = None, float(u_mm[-1]), None
    if fc is not None:
        tread = np.flatnonzero((u_mm >= 0) & (u_mm < fc) & (delta < theta))
        face = np.flatnonzero((u_mm >= fc + FLANGE_POINT_OFFSET_MM) & (delta >= theta))
        if tread.size and face.size:
            k_a, k_b = tread[np.argmax(u_mm[tread])], face[np.argmin(u_mm[face])]
            hold = float(u_mm[k_a])
            angle = float(delta[u_mm >= hold].max())
            face_jump = next((j for j in jumps if j > hold), None)
            roll = float(np.asarray(table.roll_rad)[order][k_b]) \
                if table.settings.get("roll", False) else 0.0
            r_b, d_b = float(geom[0, k_b]), float(delta[k_b])
            kx = math.cos(d_b - sign * roll) / r_b
            ky = 1e3 * float(np.asarray(getattr(table, f"wheel_curvature_{tag}"))[order][k_b]
                             + np.asarray(getattr(table, f"rail_curvature_{tag}"))[order][k_b])
            if ky <= 0:
                raise ValueError(f"wheelset_contact: the {side} flange face is conformal at "
                                 f"{sign * u_mm[k_b]:.2f} mm (no Hertz ellipse)")
            n_ref = q / math.cos(d_b)
            he = hertz_ellipse(kx, ky, n_ref)
            fa, fb, fclip = _clip_ratio(np.atleast_1d(he.a_mm), np.atleast_1d(he.b_mm))
            rate = (math.tan(d_b) - math.tan(float(delta[k_a]))) * math.cos(d_b)
            if rate <= 0:
                raise ValueError(f"wheelset_contact: the {side} flange face is not steeper "
                                 "than the tread point before it")
            flange = {"geom": np.array([r_b, d_b, float(geom[2, k_b]), float(fa[0]),
                                        float(fb[0]), n_ref]),
                      "compliance": float(he.approach_mm) * 1e-3 / n_ref ** (2 / 3),
                      "rate": rate, "clipped": bool(fclip.any())}
    bands = []
    limits = [-math.inf] + jumps + [math.inf]
    for i, j in enumerate(jumps):
        if j == face_jump or j > hold:
            continue
        bd = _band(flags, u_mm, limits[i], j, min(limits[i + 2], hold))
        if bd is None:
            continue
        b0, b1 = bd
        k_lo = int(np.searchsorted(u_mm, j)) - 1        # last node below the jump
        k_hi = k_lo + 1                                 # first node above it
        if k_lo < 1 or k_hi > u_mm.size - 2:
            continue
        s_lo, s_hi = 0.5 / (j - b0), 0.5 / (b1 - j)
        share = CubicHermiteSpline([b0 * 1e-3, j * 1e-3, b1 * 1e-3], [0.0, 0.5, 1.0],
                                   [0.0, 2e3 * s_lo * s_hi / (s_lo + s_hi), 0.0])
        bands.append((b0 * 1e-3, j * 1e-3, b1 * 1e-3, k_lo, k_hi, share))
    return _Side(u_mm * 1e-3, geom, hold * 1e-3, flange, tuple(bands), angle,
                 flags), notes, bool(clip.any()), bool(flange and flange["clipped"])


def wheelset_contact(table: ContactTable, *, reference_load_n: float = 75e3
                     ) -> WheelsetContact:
    """Prepare a contact table for wheelset forces (branches, two-point bands, flange faces,
    ellipses).

    Parameters
    ----------
    table : ContactTable
        From :func:`articss.contact.contact_geometry`; ``roll=True`` (a rigid wheelset on
        both rails: contact angles in the track frame) is the consistent choice, a no-roll
        table is used as it is (noted).
    reference_load_n : float
        Wheel load at which the ellipse shapes and the flange's Hertz compliance are
        computed (N); the shapes do not depend on it (``a, b ~ N^(1/3)``).

    Returns
    -------
    WheelsetContact

    Raises
    ------
    ValueError
        Not a contact table, a bad load, or a conformal flange face.
    """
    if not isinstance(table, ContactTable):
        raise ValueError(f"wheelset_contact needs a ContactTable, got {type(table).__name__}")
    q = float(reference_load_n)
    if not math.isfinite(q) or q <= 0:
        raise ValueError(f"reference_load_n must be finite and > 0 N, got {reference_load_n!r}")
    notes = []
    if not table.settings.get("roll", False):
        notes.append("table without wheelset roll: its contact angles ignore the roll's tilt "
                     "of the normals")
    theta = math.radians(table.settings.get("flange_angle_deg", 45.0))
    left, n_l, ct_l, cf_l = _side(table, "l", 1.0, q, theta)
    right, n_r, ct_r, cf_r = _side(table, "r", -1.0, q, theta)
    notes += n_l + n_r
    if ct_l or ct_r or cf_l or cf_r:
        notes.append("contact ellipses with a/b beyond Kalker's table (0.1..10) clipped to it "
                     "keeping sqrt(ab)" + (" (flange faces)" if not (ct_l or ct_r) else ""))
    onset = tuple(sd.hold if sd.flange is not None else None for sd in (left, right))
    bands = tuple(tuple((b0, j, b1) for b0, j, b1, *_ in sd.bands) for sd in (left, right))
    r0 = float(table.settings.get("wheel_radius_mm", 460.0)) * 1e-3
    return WheelsetContact(table, np.asarray(table.y_mm, dtype=float) * 1e-3,
                           np.asarray(table.roll_rad, dtype=float), (left, right), onset,
                           (left.angle, right.angle), bands, r0, q,
                           (ct_l or ct_r, cf_l or cf_r), tuple(notes))


def wheelset_forces(contact, y_m, yaw_rad, **kwargs) -> WheelsetForces:
    """Wheel-rail forces of a wheelset from its contact table (vectorised).

    Parameters
    ----------
    contact : WheelsetContact or ContactTable
        A prepared contact (:func:`wheelset_contact`) or a table (prepared on each call).
    y_m : float or array_like
        Lateral displacement relative to the track centreline (m, +y left).
    yaw_rad : float or array_like
        Yaw relative to the track tangent (rad).
    **kwargs
        The keywords of :meth:`WheelsetContact.forces` (``curvature_per_m``,
        ``axle_load_n`` (required), ``mu``, ``law``, ``roll_moment_nm``,
        ``roll_stiffness_nm_rad``, ``frame_roll_rad``, ``speed_m_s``, ``polach``,
        ``poisson``, ``shear_modulus_pa``).

    Returns
    -------
    WheelsetForces

    Raises
    ------
    ValueError
        Bad inputs (one line).
    """
    wc = contact if isinstance(contact, WheelsetContact) else wheelset_contact(contact)
    return wc.forces(y_m, yaw_rad, **kwargs)


def _finite(x, name):
    arr = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"wheelset forces: {name} must be finite")
    return arr


def _interp(u_nodes, vals, u, k_lo, k_hi):
    """Linear interpolation between nodes ``k`` and ``k + 1`` (``k`` clipped to
    ``[k_lo, k_hi - 1]``: extrapolation from a branch's end nodes)."""
    k = np.clip(np.searchsorted(u_nodes, u, side="right") - 1, k_lo, k_hi - 1)
    w = (u - u_nodes[k]) / (u_nodes[k + 1] - u_nodes[k])
    return vals[:, k] * (1 - w) + vals[:, k + 1] * w


def _wheel_points(sd: _Side, u):
    """Geometry of a wheel's three points at ``u`` (toward its flange): arrays (6, m) for the
    tread zone, the second tread zone and the face; the tread share of the second zone;
    the face's normal force; the face's activity; whether ``u`` is beyond the table."""
    m = u.size
    uh = np.minimum(u, sd.hold)
    n_nodes = sd.u.size
    p1 = _interp(sd.u, sd.geom, np.clip(uh, sd.u[0], sd.u[-1]), 0, n_nodes - 1)
    p2 = p1.copy()
    share = np.zeros(m)
    for b0, _j, b1, k_lo, k_hi, spline in sd.bands:
        inside = (uh > b0) & (uh < b1)
        if not inside.any():
            continue
        ui = uh[inside]
        p1[:, inside] = _interp(sd.u, sd.geom, ui, k_lo - 1, k_lo)    # lower branch
        p2[:, inside] = _interp(sd.u, sd.geom, ui, k_hi, k_hi + 1)    # upper branch
        share[inside] = spline(ui)
    if sd.flange is None:
        return (p1, p2, share, p1.copy(), np.zeros(m), np.zeros(m, dtype=bool),
                (u > sd.u[-1]) | (u < sd.u[0]))
    fl = sd.flange
    face = np.repeat(fl["geom"][:, None], m, axis=1)
    d = np.maximum(u - sd.hold, 0.0) * fl["rate"]
    n_face = (d / fl["compliance"]) ** 1.5
    return p1, p2, share, face, n_face, n_face > 0, u < sd.u[0]


def _forces(wc, y_m, yaw_rad, kappa, axle_load, mu, law, roll_moment, roll_k, frame_roll,
            speed, polach, poisson, shear, start=None) -> WheelsetForces:
    if law not in LAWS:
        raise ValueError(f"law must be one of {LAWS}, got {law!r}")
    ins = [_finite(v, n) for v, n in ((y_m, "y_m"), (yaw_rad, "yaw_rad"),
                                      (kappa, "curvature_per_m"), (axle_load, "axle_load_n"),
                                      (mu, "mu"), (roll_moment, "roll_moment_nm"),
                                      (roll_k, "roll_stiffness_nm_rad"),
                                      (frame_roll, "frame_roll_rad"))]
    if np.any(ins[3] <= 0):
        raise ValueError("wheelset forces: axle_load_n must be > 0 N")
    if np.any(ins[4] <= 0):
        raise ValueError("wheelset forces: mu must be > 0")
    shape = np.broadcast_shapes(*(v.shape for v in ins))
    y, psi, kap, load, mu_, m_ext, k_r, phi_t = (np.broadcast_to(v, shape).ravel() for v in ins)
    sp = None if speed is None else np.broadcast_to(_finite(speed, "speed_m_s"), shape).ravel()
    n = y.size
    lo, hi = float(wc.y_m[0]), float(wc.y_m[-1])
    roll = np.interp(np.clip(y, max(-wc.sides[1].hold, lo), min(wc.sides[0].hold, hi)),
                     wc.y_m, wc.roll_rad)
    m_ext = m_ext - k_r * (roll - phi_t)
    geo = np.empty((6, n, 6))          # field, wheelset, point
    share = np.zeros((n, 6))
    n_face = np.zeros((n, 2))
    active = np.zeros((n, 6), dtype=bool)
    beyond = np.zeros(n, dtype=bool)
    for j, (sd, sign) in enumerate(zip(wc.sides, (1.0, -1.0), strict=True)):
        p1, p2, w2, face, nf, on, out = _wheel_points(sd, sign * y)
        geo[:, :, j], geo[:, :, 2 + j], geo[:, :, 4 + j] = p1, p2, face
        share[:, j], share[:, 2 + j] = 1.0 - w2, w2
        n_face[:, j] = nf
        active[:, j], active[:, 2 + j], active[:, 4 + j] = True, w2 > 0, on
        beyond |= out
    r, dlt, yc, a_ref, b_ref, n_ref = geo
    c, s = np.cos(dlt), np.sin(dlt)
    r0 = wc.r0_m
    rel = yc - y[:, None]                           # contact relative to the wheelset centre
    mom_n = rel * c - _SIDE * r * s                 # roll moment about the axle of a unit N
    mom_t = rel * _SIDE * s + r * c                 # ... and of a unit tangential force
    cap = 100.0 / np.maximum(a_ref, b_ref)          # an absurd load keeps its ellipse < 100 mm
    eta = -psi[:, None] * (c + (r / r0) * np.tan(dlt) * s)
    phi_w = np.where(_SIDE > 0, dlt - roll[:, None], dlt + roll[:, None])
    kw = {"law": law, "poisson": poisson, "shear_modulus_pa": shear, "polach": polach}
    # an ellipse's shape does not change with its load: Kalker's coefficients once per call
    kal = kalker_coefficients(a_ref / b_ref, poisson)
    mu6 = np.broadcast_to(mu_[:, None], (n, 6))
    sp6 = None if sp is None else np.broadcast_to(sp[:, None], (n, 6))
    face_n = np.zeros((n, 6))
    face_n[:, 4:] = n_face

    def normals(tread):
        """Point normal forces from the wheels' tread loads ``tread`` (m, 2)."""
        m = tread.shape[0] // n
        out = np.tile(face_n, (m, 1))
        sh = np.tile(share, (m, 1))
        out[:, :4] = sh[:, :4] * np.tile(tread, (1, 2))
        return out

    def creep(spin_ratio, nrm, m):
        t = (lambda a: np.tile(a, (m, 1))) if m > 1 else (lambda a: a)
        act = t(active)
        xi = 1.0 - np.tile(kap, m)[:, None] * t(yc) - spin_ratio[:, None] * t(r) / r0
        phi = (np.tile(kap, m)[:, None] * t(c)
               - _SIDE * (spin_ratio[:, None] / r0) * np.sin(t(phi_w)))
        ld = np.tile(load, m)[:, None]
        nn = np.where(act, np.maximum(nrm, 1e-9 * ld), t(n_ref))
        scale = np.minimum(np.cbrt(np.maximum(nn, 1e-3 * t(n_ref)) / t(n_ref)), t(cap))
        k = kal if m == 1 else KalkerCoefficients(
            t(kal.c11), t(kal.c22), t(kal.c23), t(kal.c33), t(kal.a_over_b), kal.poisson)
        f = creep_forces(xi, t(eta), phi, normal_force_n=nn, a_mm=t(a_ref) * scale,
                         b_mm=t(b_ref) * scale, mu=t(mu6),
                         speed_m_s=None if sp6 is None else t(sp6), kalker=k, **kw)
        return xi, phi, nn, f.fx_n * act, f.fy_n * act, f.mz_nm * act

    def residual(x):
        """(pitch, vertical, roll) residuals of states ``x`` (m n, 3)."""
        m = x.shape[0] // n
        t = lambda a: np.tile(a, (m, 1))           # noqa: E731
        nrm = np.where(t(active), normals(x[:, 1:]), 0.0)
        _, _, _, fx, fy, _ = creep(x[:, 0], nrm, m)
        return np.column_stack([
            np.sum(fx * t(r), axis=1),
            np.sum(nrm * t(c) + _SIDE * fy * t(s), axis=1) - np.tile(load, m),
            np.sum(nrm * t(mom_n) + fy * t(mom_t), axis=1) + np.tile(m_ext, m)])

    # Newton on (spin, tread load left, tread load right): pitch, vertical and roll
    # equilibrium, its Jacobian by finite differences stacked into one creep-force call
    tread0 = np.column_stack([0.5 * load / c[:, 0], 0.5 * load / c[:, 1]])
    spin0 = r0 * (2.0 - kap * (yc[:, 0] + yc[:, 1])) / (r[:, 0] + r[:, 1])
    x = np.column_stack([spin0, tread0])
    if start is not None:
        nrm = np.asarray(start.normal_n, dtype=float).reshape(-1, 6)
        prev = np.column_stack([np.ravel(start.spin_ratio), nrm[:, 0] + nrm[:, 2],
                                nrm[:, 1] + nrm[:, 3]])
        if prev.shape[0] and n % prev.shape[0] == 0:
            prev = np.tile(prev, (n // prev.shape[0], 1))
            x = np.where(np.all(prev[:, 1:] > 0, axis=1)[:, None], prev, x)
    steps = np.column_stack([np.full(n, _DS), 1e-7 * load, 1e-7 * load])
    for _ in range(_ITERATIONS):
        pert = [x] + [x + np.where(np.arange(3) == k, steps, 0.0) for k in range(3)]
        res = residual(np.concatenate(pert))
        f0 = res[:n]
        jac = np.stack([(res[(k + 1) * n:(k + 2) * n] - f0) / steps[:, k:k + 1]
                        for k in range(3)], axis=-1)
        step = -np.linalg.solve(jac, f0[..., None])[..., 0]
        step[:, 0] = np.clip(step[:, 0], -1e-2, 1e-2)
        x = x + step
        if np.all((np.max(np.abs(step[:, 1:]), axis=1) < 1e-12 * load)
                  & (np.abs(step[:, 0]) < 1e-14)):
            break
    spin = x[:, 0]
    unloaded = x[:, 1:] <= 0
    normal = np.where(active, normals(x[:, 1:]), 0.0)
    xi, phi, nn, fx, fy, mz = creep(spin, normal, 1)
    f_lat = -_SIDE * normal * s + fy * c             # track-lateral force of every point
    f_vert = normal * c + _SIDE * fy * s
    lead = _SIDE * r * np.tan(dlt) * psi[:, None]
    lateral = f_lat.sum(axis=1)
    yaw = np.sum(-rel * fx + lead * f_lat + mz * c, axis=1)
    left, right = [0, 2, 4], [1, 3, 5]
    y_wheel = np.column_stack([-f_lat[:, left].sum(axis=1), f_lat[:, right].sum(axis=1)])
    q_wheel = np.column_stack([f_vert[:, left].sum(axis=1), f_vert[:, right].sum(axis=1)])
    with np.errstate(divide="ignore", invalid="ignore"):
        yq = np.where(q_wheel > 0, y_wheel / q_wheel, np.inf)
        sat = np.where(active, np.hypot(fx, fy) / (mu6 * nn), 0.0)
    wear = np.sum(np.abs(fx * xi) + np.abs(fy * eta), axis=1)
    flange_on = active[:, 4:]
    two = (active[:, 2:4] & (share[:, 2:4] < 1.0)) | flange_on
    nad = np.column_stack([nadal_limit(wc.flange_angle_rad[0], mu_),
                           nadal_limit(wc.flange_angle_rad[1], mu_)])

    def out(a, extra=()):
        return np.asarray(a).reshape(shape + tuple(extra))

    return WheelsetForces(
        lateral_n=out(lateral), yaw_moment_nm=out(yaw), roll_rad=out(roll),
        spin_ratio=out(spin), normal_n=out(normal, (6,)),
        creepage=out(np.stack([xi, eta, phi], axis=-1), (6, 3)),
        creep_n=out(np.stack([fx, fy, mz], axis=-1), (6, 3)),
        contact_angle_rad=out(dlt, (6,)), radius_m=out(r, (6,)), active=out(active, (6,)),
        y_force_n=out(y_wheel, (2,)), q_force_n=out(q_wheel, (2,)), y_over_q=out(yq, (2,)),
        track_shift_n=out(-lateral), wear_n=out(wear), saturation=out(sat, (6,)),
        two_point=out(two, (2,)), flange_contact=out(flange_on, (2,)),
        tread_unloaded=out(unloaded, (2,)), beyond_table=out(beyond), nadal_limit=out(nad, (2,)),
        mu=out(mu_), law=law)
