"""Wheel and rail profiles: the standard S1002 wheel and 60E1 rail, profile files, mirroring
and smoothing.

Coordinates (mm, the field's unit for profiles) are those of one profile seen from behind
the wheelset, for **either side of the track**:

* ``y_mm`` lateral, positive towards the **field side** (away from the track centre);
* ``z_mm`` vertical, positive **upwards**.

A wheel profile has its origin on the nominal rolling (tape) circle, with the flange on the
negative side; its rolling radius at ``y`` is ``r0 - z(y)`` (the flange, below the tape
circle, has ``z < 0``). EN 13715 profiles put the tape circle 70 mm from the back of the
flange, so their flange back is at ``y = -70``. A rail profile is given in its own axes
(head centre line, origin on the top of the head), upright: the inclination is applied by
:func:`articss.contact.contact_geometry`.

Sources: S1002 after EN 13715, coefficients of the widely reproduced routine credited to
H. Netter (DLR Oberpfaffenhofen); 60E1 after EN 13674-1 with the head breakpoints of the
GENSYS manual (``gensys.se/doc_html/kpf/create_UIC60.html``). Details in ``docs/contact.md``.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field, replace

import numpy as np

from ..results import result_dict

__all__ = ["Profile", "standard_profile", "read_profile", "mirror", "smooth",
           "STANDARD_PROFILES"]

#: Fewest points accepted for a profile.
MIN_POINTS = 10
#: A profile whose lateral extent is below this (mm) is taken for metres.
MIN_EXTENT_MM = 5.0
#: Depth (mm) of the flange tip below the tape circle below which a wheel "has no flange".
#: EN 13715 flanges are 28 mm (S1002) to 32 mm high; worn-flange limits (EN 15313) are near
#: 27.5-36 mm; 15 mm keeps tram-like low flanges and rejects a cylinder or a plain cone.
MIN_FLANGE_HEIGHT_MM = 15.0
#: y may turn back (and is trimmed there) only where the profile is this steep (deg): the
#: vertical back of a flange or side of a rail, never the tread or the head.
MIN_TURN_ANGLE_DEG = 60.0


@dataclass(frozen=True, eq=False)
class Profile:
    """A wheel or rail profile (mm; y towards the field side, z upwards).

    Parameters
    ----------
    y_mm : array_like
        Lateral coordinates, mm, strictly increasing, positive towards the field side.
    z_mm : array_like
        Heights, mm, positive upwards. A wheel's ``z`` is 0 on its tape circle (``y = 0``)
        and its rolling radius is ``r0 - z``.
    kind : {"wheel", "rail"}
        What the profile is.
    name : str
        Name used in messages and plots.
    source : str
        Where the profile comes from (standard, file, transformations).
    notes : tuple of str, optional
        What was done to it (sampling, trimming, mirroring, smoothing).

    Raises
    ------
    ValueError
        One line naming the profile: NaN or inf, too few points, lateral extent that looks
        like metres, ``y`` not strictly increasing, unknown kind.
    """

    y_mm: np.ndarray
    z_mm: np.ndarray
    kind: str
    name: str = "profile"
    source: str = ""
    notes: tuple = field(default_factory=tuple)

    def __post_init__(self):
        y = np.asarray(self.y_mm, dtype=float)
        z = np.asarray(self.z_mm, dtype=float)
        where = f"profile {self.name!r}"
        if self.kind not in ("wheel", "rail"):
            raise ValueError(f"{where}: kind must be 'wheel' or 'rail', got {self.kind!r}")
        if y.ndim != 1 or z.shape != y.shape:
            raise ValueError(f"{where}: y_mm and z_mm must be 1-D arrays of one length, "
                             f"got shapes {y.shape} and {z.shape}")
        _check_points(y, z, where)
        if np.any(np.diff(y) <= 0):
            k = int(np.argmax(np.diff(y) <= 0))
            raise ValueError(f"{where}: y must be strictly increasing, it is not at "
                             f"y = {y[k]:.3f} mm (point {k + 1}); read_profile() sorts and "
                             "trims measured profiles")
        y.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "y_mm", y)
        object.__setattr__(self, "z_mm", z)
        object.__setattr__(self, "notes", tuple(self.notes))

    def z_at(self, y_mm):
        """Height of the profile at lateral positions (linear interpolation).

        Parameters
        ----------
        y_mm : float or array_like
            Lateral positions, mm, inside the profile's range.

        Returns
        -------
        float or numpy.ndarray
            Heights, mm (NaN outside the profile's range).
        """
        return np.interp(y_mm, self.y_mm, self.z_mm, left=np.nan, right=np.nan)

    def flange_tip_mm(self) -> tuple[float, float]:
        """The lowest point of a wheel profile (its flange tip).

        Returns
        -------
        tuple of float
            ``(y, z)`` of the lowest point, mm.
        """
        k = int(np.argmin(self.z_mm))
        return float(self.y_mm[k]), float(self.z_mm[k])

    def to_dict(self) -> dict:
        """The profile as plain lists (JSON-friendly).

        Returns
        -------
        dict
            ``name``, ``kind``, ``source``, ``y_mm``, ``z_mm``, ``notes``.
        """
        return result_dict(self, ("name", "kind", "source", "y_mm", "z_mm", "notes"))


def _check_points(y, z, where):
    if y.size < MIN_POINTS:
        raise ValueError(f"{where}: too few points ({y.size}); at least {MIN_POINTS} are needed")
    bad = ~(np.isfinite(y) & np.isfinite(z))
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(f"{where}: NaN or inf at point {k + 1} of {y.size}")
    extent = float(y.max() - y.min())
    if extent < MIN_EXTENT_MM:
        raise ValueError(f"{where}: lateral extent {extent:.4g} is below {MIN_EXTENT_MM} mm: "
                         "coordinates in metres? profiles are in mm (multiply by 1000)")


# --------------------------------------------------------------------------------------------
# S1002 (EN 13715)
# --------------------------------------------------------------------------------------------
# Section coefficients of the S1002 routine credited to H. Netter (DLR Oberpfaffenhofen),
# reproduced in many public codes; F(s) is positive downwards (into the flange), s from the
# flange back (-70) to the field side (+60), origin on the tape circle. Published data, not code.
_S1002_A = (1.364323640, 0.066666667)
_S1002_B = (0.0, 3.358537058e-02, 1.565681624e-03, 2.810427944e-05, 5.844240864e-08,
            1.562379023e-08, 5.309217349e-15, 5.957839843e-12, 2.646656573e-13)
_S1002_C = (4.320221063e+03, 1.038384026e+03, 1.065501873e+02, 6.051367875,
            2.054332446e-01, 4.169739389e-03, 4.687195829e-05, 2.252755540e-07)
_S1002_D = (16.446, 13.0, 26.210665)
_S1002_E = (93.576667419, 2.747477419)
_S1002_F = (8.834924130, 20.0, 58.558326413)
_S1002_G = (16.0, 12.0, 55.0)
_S1002_H = (9.519259302, 20.5, 49.5)
_S1002_BOUNDS = (-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071,
                 -35.0, -26.0, 32.15796, 60.0)


def _s1002_depth(s):
    """S1002 depth F(s) below the tape circle (mm, positive downwards)."""
    s = np.asarray(s, dtype=float)
    b = _S1002_BOUNDS
    sign_b = np.array([1, -1, 1, -1, 1, -1, 1, -1, 1], dtype=float)  # alternating signs
    f = np.empty_like(s)

    def arc(a, r, c, sgn):
        return a + sgn * np.sqrt(np.clip(r * r - (s + c) ** 2, 0.0, None))

    sections = [
        (s < b[1], arc(*_S1002_H, 1.0)),
        ((s >= b[1]) & (s < b[2]), arc(*_S1002_G, 1.0)),
        ((s >= b[2]) & (s < b[3]), arc(*_S1002_F, 1.0)),
        ((s >= b[3]) & (s < b[4]), -_S1002_E[0] - _S1002_E[1] * s),
        ((s >= b[4]) & (s < b[5]), arc(*_S1002_D, -1.0)),
        ((s >= b[5]) & (s < b[6]), -np.polyval(_S1002_C[::-1], s)),
        ((s >= b[6]) & (s < b[7]), np.polyval((np.array(_S1002_B) * sign_b)[::-1], s)),
        (s >= b[7], _S1002_A[0] - _S1002_A[1] * s),
    ]
    for mask, val in sections:
        f[mask] = val[mask]
    return f


def _s1002(step_mm=0.05) -> Profile:
    # Dense near the flange back, whose tangent turns vertical at s = -70.
    s = np.unique(np.concatenate([
        -70.0 + 5.0 * (1.0 - np.cos(np.linspace(0.0, np.pi / 2, 60))),
        np.arange(-65.0, 60.0 + step_mm / 2, step_mm)]))
    s = s[(s >= -70.0) & (s <= 60.0)]
    return Profile(s, -_s1002_depth(s), "wheel", "S1002",
                   "EN 13715 S1002, sections A-H (line, polynomials of degree 8 and 7, arcs "
                   "R13, R20, R12, R20.5 and a line); coefficients of the routine credited to "
                   "H. Netter, DLR Oberpfaffenhofen",
                   notes=(f"sampled at {step_mm} mm from the analytic definition",))


# --------------------------------------------------------------------------------------------
# 60E1 (EN 13674-1)
# --------------------------------------------------------------------------------------------
# Head of 60E1 (= UIC60): arcs R300 (crown), R80, R13 and a 1:20 side; breakpoint widths
# 20.456, 52.053 and 72.000 mm (GENSYS manual, "Creation of a rail profile from a drawing").
_60E1 = {"radii": (300.0, 80.0, 13.0), "widths": (20.456, 52.053, 72.000), "side": 1 / 20}


def _rail_head(radii, widths, side_slope, depth_mm=40.0, step_mm=0.05) -> tuple:
    """Half-head (field side, y >= 0) by arcs tangent at the breakpoints, then a straight side.

    Returns the sampled right half (y, z) with z = 0 on the crown, and the arc centres.
    """
    r1, r2, r3 = radii
    x1, x2, x3 = (w / 2 for w in widths)
    c1 = (0.0, -r1)
    fi1 = math.asin(x1 / r1)
    c2 = (c1[0] + (r1 - r2) * math.sin(fi1), c1[1] + (r1 - r2) * math.cos(fi1))
    fi2 = math.asin((x2 - c2[0]) / r2)
    c3 = (c2[0] + (r2 - r3) * math.sin(fi2), c2[1] + (r2 - r3) * math.cos(fi2))
    fi3 = math.asin((x3 - c3[0]) / r3)
    pts = []
    # sample every arc by angle so that the steep R13 part is as dense as the crown
    for (cx, cz), r, a0, a1 in ((c1, r1, 0.0, fi1), (c2, r2, fi1, fi2), (c3, r3, fi2, fi3)):
        n = max(int(math.ceil(r * (a1 - a0) / step_mm)), 2)
        a = np.linspace(a0, a1, n + 1)[:-1] if r != r3 else np.linspace(a0, a1, n + 1)
        pts.append(np.c_[cx + r * np.sin(a), cz + r * np.cos(a)])
    y3, z3 = pts[-1][-1]
    zs = np.linspace(z3, -depth_mm, int(math.ceil((z3 + depth_mm) / step_mm)) + 1)[1:]
    pts.append(np.c_[y3 + (z3 - zs) * side_slope, zs])
    half = np.vstack(pts)
    return half, (c1, c2, c3)


def _60e1(step_mm=0.05) -> Profile:
    half, _ = _rail_head(_60E1["radii"], _60E1["widths"], _60E1["side"], step_mm=step_mm)
    y = np.concatenate([-half[:0:-1, 0], half[:, 0]])
    z = np.concatenate([half[:0:-1, 1], half[:, 1]])
    return Profile(y, z, "rail", "60E1",
                   "EN 13674-1 60E1 (= UIC60) head: R300, R80, R13 and 1:20 sides, breakpoint "
                   "widths 20.456 / 52.053 / 72.000 mm (GENSYS manual, create_UIC60)",
                   notes=("upright, origin on the crown; sides to 40 mm below the crown",))


def _missing_60e2(name):
    raise ValueError("60E2: no public source of its head geometry was found (EN 13674-1 is not "
                     "public and no public digitisation was available): read a drawn or measured "
                     "60E2 with read_profile()")


_BUILDERS = {"S1002": _s1002, "60E1": _60e1, "UIC60": _60e1, "60E2": _missing_60e2}
#: Names accepted by :func:`standard_profile` (60E2 is listed and refused, see its message).
STANDARD_PROFILES = ("S1002", "60E1", "UIC60")


def standard_profile(name: str) -> Profile:
    """A standard wheel or rail profile from its published definition.

    Parameters
    ----------
    name : str
        ``"S1002"`` (wheel, EN 13715), ``"60E1"`` or its alias ``"UIC60"`` (rail, EN 13674-1).
        Case and spaces are ignored. ``"60E2"`` is refused with an explanation (no public
        source of its geometry was found).

    Returns
    -------
    Profile
        Sampled at 0.05 mm (arcs by angle), in the axes of this module.

    Raises
    ------
    ValueError
        Unknown name (the message lists the known ones), or 60E2.

    See Also
    --------
    read_profile : profiles from files.
    contact_geometry : wheel on rail.
    """
    key = re.sub(r"[\s_-]", "", str(name)).upper()
    builder = _BUILDERS.get(key)
    if builder is None:
        raise ValueError(f"unknown standard profile {name!r}; known: "
                         f"{', '.join(STANDARD_PROFILES)}")
    profile = builder(key) if builder is _missing_60e2 else builder()
    if key == "UIC60":
        profile = replace(profile, name="UIC60")
    return profile


# --------------------------------------------------------------------------------------------
# files
# --------------------------------------------------------------------------------------------
_NUM = re.compile(r"^[+-]?((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|nan|inf)$", re.IGNORECASE)


def _numbers(line):
    parts = [p for p in re.split(r"[\s,;]+", line.strip().lstrip('"').strip()) if p]
    if len(parts) >= 2 and all(_NUM.match(p) for p in parts):
        return [float(p) for p in parts]
    return None


def _parse(path):
    header, rows = {}, []
    with open(path, encoding="utf-8", errors="replace") as fh:
        for n, raw in enumerate(fh, 1):
            line = raw.strip()
            if not line or line.startswith(("#", "!", "%")):
                continue
            values = _numbers(line)
            if values is not None:
                rows.append((n, values))
            elif "=" in line and not rows:
                k, v = line.split("=", 1)
                header[k.strip().lower()] = v.strip()
            elif rows:
                raise ValueError(f"{path}: line {n} is not numeric ({line[:40]!r})")
    if not rows:
        raise ValueError(f"{path}: no numeric (y, z) columns found")
    width = min(len(v) for _, v in rows)
    data = np.array([v[:width] for _, v in rows], dtype=float)
    return header, data


def read_profile(path, kind: str, *, name: str | None = None, mirror: bool = False,
                 z_down: bool = False, y_offset_mm: float | None = None) -> Profile:
    """Read a wheel or rail profile from a text file.

    Parameters
    ----------
    path : str or os.PathLike
        ``.whl`` / ``.ban`` (MiniProf: ``key=value`` header lines, then X, Y columns; a
        leading ``"`` on a data line is ignored) or any text/CSV file with two columns y, z in
        mm (comma, semicolon, tab or space separated; lines starting with ``#``, ``!`` or
        ``%`` are comments).
    kind : {"wheel", "rail"}
        What the file holds.
    name : str, optional
        Name for messages and plots (default: the file name).
    mirror : bool
        Mirror the profile (``y -> -y``) after conversion, e.g. for a file measured on the
        other side of the track.
    z_down : bool
        Plain text files only: the second column is positive downwards.
    y_offset_mm : float, optional
        Added to the lateral coordinate after conversion. Default: MiniProf wheels ``-X`` of
        the tape line (``WheelDiameterTaperline`` in the header, else 70 mm from the flange
        back); 0 otherwise.

    Returns
    -------
    Profile
        Sorted by ``y``; a wheel is shifted so that ``z(0) = 0`` (its rolling radius is that
        of the profile's ``y = 0`` circle). Parts that cannot touch are dropped and noted in
        ``Profile.notes``: the back of a wheel flange where it turns vertical, rail sides where
        they turn vertical.

    Raises
    ------
    ValueError
        One line naming the file: not found, no numbers, NaN, too few points, metres instead
        of mm, ``y`` not monotonic where the profile must be (wheel: from the flange tip to
        the field side; rail: across the head down to the gauge point), a wheel with no flange
        or with its flange on the field side (mirrored), a wheel that misses ``y = 0``.

    Notes
    -----
    MiniProf conventions assumed (as in the Manchester-benchmark files distributed with
    CONTACT): X lateral, Y positive downwards; wheels with X from the flange back towards
    the field side; rails with X towards the gauge side (so ``y = -X``). Pass ``mirror=True``
    for a file with the other orientation.

    See Also
    --------
    standard_profile, mirror, smooth
    """
    path = os.fspath(path)
    if kind not in ("wheel", "rail"):
        raise ValueError(f"{path}: kind must be 'wheel' or 'rail', got {kind!r}")
    if not os.path.exists(path):
        raise ValueError(f"{path}: no such file")
    header, data = _parse(path)
    ext = os.path.splitext(path)[1].lower()
    miniprof = ext in (".whl", ".ban")
    where = f"{path}"
    notes = []
    if miniprof:
        cols = [c.strip().upper() for c in header.get("columndef", "X,Y").split(",")]
        ix = cols.index("X") if "X" in cols else 0
        iy = cols.index("Y") if "Y" in cols else 1
        x, yy = data[:, ix], data[:, iy]
        z = -yy
        if kind == "wheel":
            taper = float(header.get("wheeldiametertaperline", 70.0))
            y = x - (taper if y_offset_mm is None else -y_offset_mm)
            notes.append(f"MiniProf wheel: y = X - {taper:g} mm, z = -Y")
        else:
            y = -x + (0.0 if y_offset_mm is None else y_offset_mm)
            notes.append("MiniProf rail: y = -X, z = -Y")
    else:
        y = data[:, 0] + (0.0 if y_offset_mm is None else y_offset_mm)
        z = -data[:, 1] if z_down else data[:, 1]
    if mirror:
        y = -y
        notes.append("mirrored")
    _check_points(y, z, where)
    if np.all(np.diff(y) < 0):
        y, z = y[::-1], z[::-1]
    y, z, dropped = _monotone_part(y, z, kind, where)
    notes.extend(dropped)
    if kind == "wheel":
        z = z - _check_wheel(y, z, where)
    profile = Profile(y, z, kind, name or os.path.basename(path), f"file {path}",
                      notes=tuple(notes))
    return profile


def _monotone_part(y, z, kind, where):
    """The strictly increasing run of y around the part that must be monotonic."""
    d = np.diff(y)
    if kind == "wheel":
        anchor = int(np.argmin(np.abs(y)))
    else:
        anchor = int(np.argmax(z))
    lo = anchor
    while lo > 0 and d[lo - 1] > 0:
        lo -= 1
    hi = anchor
    while hi < d.size and d[hi] > 0:
        hi += 1
    dropped = []
    for k in (lo - 1, hi):               # the segment where y turns back, if any
        if 0 <= k < d.size:
            seg = slice(max(k - 2, 0), min(k + 3, d.size))
            angle = np.degrees(np.arctan2(np.abs(np.diff(z)[seg]), np.abs(d[seg]))).max()
            if angle < MIN_TURN_ANGLE_DEG:
                raise ValueError(f"{where}: y is not monotonic at y = {y[k]:.2f} mm where the "
                                 f"profile is not steep ({angle:.0f} deg): a reversed or "
                                 "duplicated point?")
    if kind == "wheel":
        tip = int(np.argmin(z))
        if not lo <= tip <= hi:
            raise ValueError(f"{where}: y is not monotonic between the flange tip "
                             f"(y = {y[tip]:.2f} mm) and the tape circle")
    else:
        top = z[anchor]
        gauge_side = z[lo:anchor + 1]
        if gauge_side.size == 0 or gauge_side.min() > top - 14.0:
            raise ValueError(f"{where}: y is not monotonic across the rail head down to the "
                             f"gauge point (14 mm below the top); it turns at "
                             f"y = {y[lo]:.2f} mm")
    if lo > 0 or hi < y.size - 1:
        dropped.append(f"kept points {lo + 1}-{hi + 1} of {y.size} (the rest turns back "
                       "laterally and cannot touch)")
    return y[lo:hi + 1], z[lo:hi + 1], dropped


def _check_wheel(y, z, where):
    """Height of the tape circle; refuses wheels without a flange or mirrored."""
    if not y[0] <= 0.0 <= y[-1]:
        raise ValueError(f"{where}: the wheel profile (y from {y[0]:.1f} to {y[-1]:.1f} mm) "
                         "does not contain the tape circle y = 0; set y_offset_mm")
    z0 = float(np.interp(0.0, y, z))
    tip = int(np.argmin(z))
    depth = z0 - z[tip]
    if depth < MIN_FLANGE_HEIGHT_MM:
        raise ValueError(f"{where}: the wheel has no flange: its lowest point is "
                         f"{depth:.1f} mm below the tape circle (a flange is at least "
                         f"{MIN_FLANGE_HEIGHT_MM:g} mm)")
    if y[tip] > 0:
        raise ValueError(f"{where}: the flange is on the field side (y = {y[tip]:.1f} mm > 0): "
                         "mirrored profile? pass mirror=True")
    return z0


def mirror(profile: Profile) -> Profile:
    """The profile mirrored about ``y = 0`` (``y -> -y``).

    Parameters
    ----------
    profile : Profile
        Profile to mirror.

    Returns
    -------
    Profile
        Same kind, name suffixed ``" (mirrored)"``.
    """
    return Profile(-profile.y_mm[::-1], profile.z_mm[::-1], profile.kind,
                   f"{profile.name} (mirrored)", profile.source,
                   notes=profile.notes + ("mirrored",))


def smooth(profile: Profile, tol_mm: float = 0.01, step_mm: float | None = None) -> Profile:
    """A smoothed profile for curvatures: a cubic smoothing spline within an RMS tolerance.

    Parameters
    ----------
    profile : Profile
        Profile to smooth (measured profiles carry noise whose second derivative swamps the
        curvature Hertz needs).
    tol_mm : float
        RMS distance (mm) allowed between the points and the spline (FITPACK smoothing
        factor ``s = n * tol_mm**2``). 0.01 mm is the order of a profilometer's resolution.
    step_mm : float, optional
        Resample at this lateral step (mm); default: at the profile's own points.

    Returns
    -------
    Profile
        The spline sampled, with the tolerance noted.

    Raises
    ------
    ValueError
        ``tol_mm`` not a finite value >= 0.
    """
    from scipy.interpolate import UnivariateSpline

    if not (np.isfinite(tol_mm) and tol_mm >= 0):
        raise ValueError(f"smooth: tol_mm must be finite and >= 0, got {tol_mm!r}")
    y, z = profile.y_mm, profile.z_mm
    spline = UnivariateSpline(y, z, k=3, s=y.size * tol_mm ** 2)
    ys = y if step_mm is None else np.arange(y[0], y[-1] + step_mm / 2, step_mm)
    return Profile(ys, spline(ys), profile.kind, profile.name, profile.source,
                   notes=profile.notes + (f"smoothed: cubic smoothing spline, RMS residual "
                                          f"<= {tol_mm:g} mm",))
