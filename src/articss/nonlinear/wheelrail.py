"""The wheel-rail elements of the nonlinear consist: geometry, normal loads, creep forces.

One :class:`WheelRail` evaluates the wheel-rail element of every wheelset at once (arrays over
wheelsets and evaluation points), from the elements the linear lateral model recorded
(:meth:`articss.models.lateral.LateralModel.elements`, kind ``"wheel_rail"``: the rows of the
wheelset's lateral displacement, yaw, kinematic roll and displacement relative to the track,
and its contact parameters). Per wheel it computes the creepages in the contact plane, the
creep forces of the chosen law, the normal force, and from them the forces on the wheelset,
the wheel-rail forces ``Y``, ``Q`` and ``Y/Q``.

Two geometries:

* ``contact=None`` (:class:`LinearGeometry` terms): the parameter set's conicity, ``Delta``,
  ``Gamma``, ``delta0`` with small angles, the typed ``w_app`` as the axle load of eq. 2-5
  and Kalker's linear law with the typed ``f11 .. f33``; its linearisation is the linear
  model, exactly.
* a contact table (:class:`TableGeometry`): rolling radii, contact angles, contact positions
  and wheelset roll interpolated from :class:`articss.contact.ContactTable`; normal loads from
  the static axle loads (:func:`articss.contact.static_loads`) with the quasi-static load
  transfer; Hertz ellipses at the current normal load; the chosen creep law
  (:func:`articss.contact.creep_kernel`).

Signs: y left, z up, yaw turning the front to +y, roll with the left wheel up; forces on the
wheel opposite to the creepage. Decisions, alternatives and measured numbers:
``docs/nonlinear.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..contact import (
    ContactTable,
    KalkerCoefficients,
    hertz_contact,
    kalker_coefficients,
    parse_contact,
)
from ..contact.creep import LAWS, PolachParameters, creep_kernel
from ..contact.kalker import DEFAULT_POISSON, DEFAULT_SHEAR_MODULUS_PA
from ..contact.wheelset import DEFAULT_MU, nadal_limit
from .elements import rows_matrix

__all__ = ["ContactRangeError", "WheelLiftError", "TableGeometry", "WheelRail",
           "contact_table", "nadal_limit", "DEFAULT_MU", "DEFAULT_SMOOTHING_MM",
           "LINEAR_FLANGE_ANGLE"]

# DEFAULT_MU and nadal_limit are the contact package's (one friction default, one Nadal).

#: Width (mm) over which a contact table's jumps are spread (a triangular kernel of this
#: half-width): the rigid table turns from tread to flange within one 0.01 mm step, a lateral
#: stiffness of 1.7e10 N/m that would force microsecond steps; an elastic contact shares the
#: load of the two points over a few tenths of a millimetre (docs/nonlinear.md, measured).
DEFAULT_SMOOTHING_MM = 0.25

#: Flange angle (deg) assumed by the Nadal limit of the constant-conicity contact (no profile):
#: that of S1002 (about 70 deg).
LINEAR_FLANGE_ANGLE = 70.0

# quantities interpolated from a table, per side
_Q = ("r", "delta", "arm", "roll", "a_ref", "b_ref", "n_ref", "c11", "c22", "c23", "c33")


class ContactRangeError(ValueError):
    """A wheel moved beyond the lateral range of the contact table (no extrapolation)."""


class WheelLiftError(ValueError):
    """A wheel's vertical load fell to zero or below (wheel lift)."""


def contact_table(spec, r0_m: float, *, y_max_mm: float = 15.0) -> ContactTable:
    """The contact table of a pair named as the command line names it, for a rigid wheelset.

    The spec is read by :func:`articss.contact.parse_contact` (``"S1002/60E1/40"``, files
    with commas) with the model's rolling radius as the tape-circle radius, and its table built
    with ``roll=True`` (:meth:`articss.contact.ContactSpec.table`, cached).

    Parameters
    ----------
    spec : str or articss.contact.ContactSpec
        The pair; a ``ContactSpec`` keeps its own radius (it must match ``r0``).
    r0_m : float
        Rolling radius of the model (m).
    y_max_mm : float
        Lateral range of the table (mm).

    Returns
    -------
    articss.contact.ContactTable

    Raises
    ------
    ValueError
        What :func:`articss.contact.parse_contact` or the contact functions refuse (one line).
    """
    pair = parse_contact(spec, wheel_radius_mm=1e3 * r0_m)
    return pair.table(roll=True, y_max_mm=y_max_mm)


def _smooth(arr: np.ndarray, half: int) -> np.ndarray:
    """Moving average with a triangular kernel of half-width ``half`` points (edges held)."""
    if half < 1:
        return arr
    k = np.concatenate([np.arange(1, half + 2), np.arange(half, 0, -1)]).astype(float)
    k /= k.sum()
    pad = np.pad(arr, (half, half), mode="edge")
    return np.convolve(pad, k, mode="valid")


@dataclass(frozen=True)
class TableGeometry:
    """A contact table prepared for evaluation: uniform grid, smoothed, Hertz and Kalker.

    Attributes
    ----------
    table : articss.contact.ContactTable
        The table given.
    y0_mm, step_mm : float
        First point and step of the uniform grid.
    values : numpy.ndarray
        ``(len(_Q), 2, n_y)``: per side (left, right) the rolling radius (m), contact angle to
        the track plane (rad), contact-point distance from the track centre (m), wheelset roll
        (rad), the ellipse semi-axes (m) at the reference normal force (N) and Kalker's C11,
        C22, C23, C33 (Hertz and Kalker at each point: ``a/b`` does not depend on the load).
    r0 : float
        Centred rolling radius (m), mean of both wheels.
    flange_angle : tuple of float
        Largest contact angle of the left and right wheel in the table (rad), for Nadal.
    flange_peak_m : tuple of float
        Wheelset displacement (m) at which each wheel's contact reaches that angle (the
        flange's steepest point): beyond it the wheel climbs.
    flange_threshold : float
        Contact angle (rad) beyond which a wheel is in flange contact (the table's).
    roll_table : bool
        The table's contact angles include the wheelset roll (``roll=True``).
    smoothing_mm : float
        Half-width of the jump smoothing.
    notes : tuple of str
        What was assumed (conformal points, clipped ellipse ratios, smoothing).
    """

    table: ContactTable
    y0_mm: float
    step_mm: float
    values: np.ndarray
    r0: float
    flange_angle: tuple
    flange_peak_m: tuple
    flange_threshold: float
    roll_table: bool
    smoothing_mm: float
    notes: tuple

    @property
    def y_range_m(self) -> tuple[float, float]:
        """Lateral range of the table (m)."""
        n = self.values.shape[2]
        return 1e-3 * self.y0_mm, 1e-3 * (self.y0_mm + self.step_mm * (n - 1))

    @classmethod
    def prepare(cls, table: ContactTable, r0_model: float, *,
                smoothing_mm: float = DEFAULT_SMOOTHING_MM,
                poisson: float = DEFAULT_POISSON) -> TableGeometry:
        """Check a table against the model and tabulate everything the evaluation needs.

        Parameters
        ----------
        table : articss.contact.ContactTable
            From :func:`articss.contact.contact_geometry` or :func:`contact_table`.
        r0_model : float
            The model's rolling radius (m): the table's centred radius must be within 2 mm.
        smoothing_mm : float
            Half-width (mm) of the jump smoothing, >= 0.
        poisson : float
            Poisson's ratio for Kalker's coefficients.

        Returns
        -------
        TableGeometry

        Raises
        ------
        ValueError
            A table on a non-uniform grid, one that does not contain the centred wheelset, or
            whose radius does not match the model's.
        """
        if not isinstance(table, ContactTable):
            raise TypeError(f"contact must be a ContactTable or a spec string, got "
                            f"{type(table).__name__}")
        y = np.asarray(table.y_mm, dtype=float)
        step = float(np.mean(np.diff(y)))
        if y.size < 3 or np.ptp(np.diff(y)) > 1e-6 * step:
            raise ValueError("contact table: the nonlinear consist needs a uniform y grid")
        if not (y[0] < 0 < y[-1]):
            raise ValueError(f"contact table covers {y[0]:g} to {y[-1]:g} mm: it must contain "
                             "the centred wheelset")
        if not (np.isfinite(smoothing_mm) and smoothing_mm >= 0):
            raise ValueError(f"contact smoothing must be >= 0 mm, got {smoothing_mm!r}")
        k0 = int(np.argmin(np.abs(y)))
        r0 = 0.5e-3 * float(table.r_l_mm[k0] + table.r_r_mm[k0])
        if abs(r0 - r0_model) > 2e-3:
            raise ValueError(f"contact table: centred rolling radius {1e3 * r0:.1f} mm differs "
                             f"from the parameter set's r0 = {1e3 * r0_model:.1f} mm by more "
                             "than 2 mm; build the table with wheel_radius_mm = 1000 r0")
        half = int(round(smoothing_mm / step))
        notes = [f"contact table smoothed over +-{half * step:.2f} mm (triangular kernel) to "
                 "spread its jumps"] if half else []
        roll = bool(table.settings.get("roll", False))
        if not roll:
            notes.append("contact table without wheelset roll: the contact angles get the "
                         "table's seating roll added (build with roll=True for a rigid "
                         "wheelset)")
        sides = []
        q_ref = 8e4  # reference wheel load of the ellipse shapes (any: a/b does not depend on it)
        for side, t in (("left", "l"), ("right", "r")):
            h = hertz_contact(table, q_ref, side=side)
            a, b, nf = (np.array(h.a_mm, float), np.array(h.b_mm, float),
                        np.array(h.normal_force_n, float))
            ok = np.asarray(h.valid, bool)
            if not ok.all():
                bad = y[~ok]
                notes.append(f"{side} wheel: not Hertzian (conformal) from {bad.min():.2f} to "
                             f"{bad.max():.2f} mm; the ellipse of the nearest Hertzian point "
                             "is used")
                for arr in (a, b):
                    arr[~ok] = np.interp(y[~ok], y[ok], arr[ok])
            cols = {"r": 1e-3 * np.asarray(getattr(table, f"r_{t}_mm")),
                    "delta": np.asarray(getattr(table, f"delta_{t}_rad")),
                    "arm": 1e-3 * np.asarray(getattr(table, f"contact_y_track_{t}")),
                    "roll": np.asarray(table.roll_rad), "a_ref": 1e-3 * a, "b_ref": 1e-3 * b}
            cols = {k: _smooth(np.asarray(v, float), half) for k, v in cols.items()}
            cols["n_ref"] = nf
            ratio = cols["a_ref"] / cols["b_ref"]
            clipped = np.clip(ratio, 0.1, 10.0)
            if np.any(clipped != ratio):
                notes.append(f"{side} wheel: ellipse ratio a/b beyond Kalker's table "
                             "(0.1..10) at some points, clipped")
            kal = kalker_coefficients(clipped, poisson)
            cols.update(c11=kal.c11, c22=kal.c22, c23=kal.c23, c33=kal.c33)
            sides.append(np.vstack([np.broadcast_to(cols[q], y.shape) for q in _Q]))
        flange = (float(np.max(table.delta_l_rad)), float(np.max(table.delta_r_rad)))
        peak = (1e-3 * float(y[int(np.argmax(table.delta_l_rad))]),
                1e-3 * float(y[int(np.argmax(table.delta_r_rad))]))
        threshold = math.radians(float(table.settings.get("flange_angle_deg", 45.0)))
        if min(flange) < threshold:
            notes.append(f"the table does not reach flange contact (largest contact angle "
                         f"{math.degrees(min(flange)):.1f} deg): Nadal's limit with a "
                         f"{LINEAR_FLANGE_ANGLE:g} deg flange")
            flange = (math.radians(LINEAR_FLANGE_ANGLE),) * 2
            peak = (math.inf, -math.inf)
        values = np.stack(sides, axis=1)
        # the nominal radius of the smoothed table: no longitudinal creepage when centred
        r0 = float(np.interp(0.0, y, 0.5 * (values[0, 0] + values[0, 1])))
        return cls(table, float(y[0]), step, values, r0, flange, peak, threshold, roll,
                   half * step, tuple(notes))

    def lookup(self, y_m: np.ndarray):
        """Values and slopes of both wheels' quantities at their lateral displacements.

        Parameters
        ----------
        y_m : numpy.ndarray
            ``(2, ...)``: displacement of the left and of the right wheel relative to its
            rail (m).

        Returns
        -------
        vals, slopes : numpy.ndarray
            ``(len(_Q),) + y_m.shape``; slopes per m.
        outside : numpy.ndarray of bool
            Points beyond the table (their values are the end values: callers must stop).
        """
        u = (1e3 * y_m - self.y0_mm) / self.step_mm
        n = self.values.shape[2]
        outside = (u < 0) | (u > n - 1)
        j = u.astype(np.intp)                          # u >= 0 inside: truncation is floor
        np.minimum(np.maximum(j, 0, out=j), n - 2, out=j)
        f = u - j                                      # in [0, 1] inside the table
        np.minimum(np.maximum(f, 0.0, out=f), 1.0, out=f)   # the end values outside
        side = np.arange(2).reshape((2,) + (1,) * (y_m.ndim - 1))
        lo, hi = self.values[:, side, j], self.values[:, side, j + 1]
        return lo + (hi - lo) * f, (hi - lo) * (1e3 / self.step_mm), outside


@dataclass
class Kinematics:
    """The wheelset kinematics of one evaluation (arrays ``(n_ws, m)``), before the forces.

    Attributes
    ----------
    rel, rel_d : numpy.ndarray
        Lateral displacement relative to the track (m) and its rate.
    cl : numpy.ndarray
        Track cross-level angle under the wheelset (rad).
    phi_rel : numpy.ndarray
        Wheelset roll relative to the track (rad); the absolute roll is ``phi_rel + cl``.
    slope : numpy.ndarray
        ``d phi_rel / d rel``.
    phi_d : numpy.ndarray
        Absolute roll rate (rad/s).
    geo : dict or None
        Per side table values (table geometry only).
    outside : numpy.ndarray of bool
        A wheel beyond the contact table.
    """

    rel: np.ndarray
    rel_d: np.ndarray
    cl: np.ndarray
    phi_rel: np.ndarray
    slope: np.ndarray
    phi_d: np.ndarray
    geo: dict | None
    outside: np.ndarray


#: Side signs, left then right (arrays over sides are ``(2, n_ws, m)``).
_SIDE = np.array([1.0, -1.0])[:, None, None]
# "no wheel beyond the table" of the constant-conicity contact (broadcasts)
_NONE = np.zeros((1, 1), dtype=bool)


class WheelRail:
    """Every wheelset's wheel-rail element, evaluated together (vectorised).

    Per wheel ``s`` (left ``+1``, right ``-1``), with ``theta`` the contact angle to the
    horizontal, ``delta_w`` to the wheelset axle, ``N`` the normal force and ``F`` the creep
    forces in the contact plane, the forces on the wheelset are ``sum(-s N sin(theta) +
    F_lat cos(theta))`` laterally and ``sum(-s arm F_long + M_spin cos(theta) + yaw arm N
    sin(delta_w))`` in yaw (``sin = identity``, ``cos = 1`` for the constant-conicity contact).

    Parameters
    ----------
    elements : sequence of articss.models.assembly.Element
        The ``"wheel_rail"`` records, one per wheelset, in wheelset order.
    n_dof, n_ext : int
        Coordinates, and extended coordinates ``[q, y_track, crosslevel]``.
    geometry : TableGeometry or None
        None: the parameter set's constant conicity, Delta, Gamma (linear geometry).
    creep_law : {"linear", "she", "polach"}
        Creep-force law (the linear geometry takes ``"linear"`` only).
    axle_loads : numpy.ndarray
        Static axle load of each wheelset on the rails (N): the normal loads of the table
        geometry, and the vertical loads ``Q`` of both geometries' outputs.
    mu : float
        Friction coefficient (-).
    polach : PolachParameters, optional
        Polach's parameters.
    gyroscopic : {"complete", "report", "none"}
        The lateral model's option.

    Attributes
    ----------
    Ry, Ryaw, Rrel : scipy.sparse.csr_matrix
        ``(n_ws, n_ext)`` rows of the wheelsets' lateral displacement, yaw and displacement
        relative to the track.
    nadal : numpy.ndarray
        Nadal's limit of ``Y/Q`` of the left and right wheels, ``(2, n_ws, 1)``.
    """

    def __init__(self, elements, n_dof: int, n_ext: int, geometry: TableGeometry | None,
                 creep_law: str, axle_loads, mu: float = DEFAULT_MU,
                 polach: PolachParameters | None = None, gyroscopic: str = "complete"):
        if creep_law not in LAWS:
            raise ValueError(f"creep_law must be one of {LAWS}, got {creep_law!r}")
        if geometry is None and creep_law != "linear":
            raise ValueError(f"creep_law={creep_law!r} needs a contact (a table or a spec such "
                             "as 'S1002/60E1/40'): the saturation needs the normal load and the "
                             "contact ellipse")
        if isinstance(mu, bool) or not (isinstance(mu, (int, float)) and math.isfinite(mu)
                                        and mu > 0):
            raise ValueError(f"mu must be a friction coefficient > 0, got {mu!r}")
        if polach is not None and not isinstance(polach, PolachParameters):
            raise ValueError(f"polach must be a PolachParameters, got {type(polach).__name__}")
        self.n_dof, self.n_ext, self.n_ws = n_dof, n_ext, len(elements)
        self.names = tuple(e.name for e in elements)
        self.geometry, self.law, self.mu = geometry, creep_law, float(mu)
        self.polach = PolachParameters() if polach is None else polach
        self.gyroscopic = gyroscopic
        rows = [[e.rows[k] for e in elements] for k in ("y", "yaw", "rel")]
        self.Ry, self.Ryaw, self.Rrel = (rows_matrix(r, n_ext) for r in rows)
        self.cl = n_dof + self.n_ws + np.arange(self.n_ws)  # cross-level columns of X
        self.p = {k: np.array([e.values[k] for e in elements])[:, None]
                  for k in elements[0].values}
        self.g_a = self.p["gamma"] / self.p["a"]
        self.axle = np.asarray(axle_loads, float).reshape(-1, 1)
        if self.axle.shape[0] != self.n_ws:
            raise ValueError("axle_loads: one static load per wheelset")
        if geometry is None:
            self.r0 = self.p["r0"]
            flange = np.full((2, self.n_ws, 1), math.radians(LINEAR_FLANGE_ANGLE))
        else:
            self.r0 = np.full((self.n_ws, 1), geometry.r0)
            flange = np.array(geometry.flange_angle)[:, None, None] * np.ones((2, self.n_ws, 1))
        self.nadal = nadal_limit(flange, self.mu)
        self.g_mod = DEFAULT_SHEAR_MODULUS_PA
        p = self.p
        # constant-conicity terms, per wheelset (n_ws, 1)
        self._lin = {"dlt_a": p["delta"] / p["a"], "lam_r0": p["conicity"] / p["r0"],
                     "half": 0.5 * p["w_app"], "arm": np.stack([p["a"], p["a"]])}
        # the two wheels' sums of :meth:`_linear_sums`
        half = self._lin["half"]
        self._lin.update({"m2n": -2.0 * half, "2f11": 2.0 * p["f11"], "2f12": 2.0 * p["f12"],
                          "2f22": 2.0 * p["f22"], "m2af33": -2.0 * p["a"] * p["f33"],
                          "2and0": 2.0 * p["a"] * half * p["delta0"]})

    # ------------------------------------------------------------------ kinematics
    def kinematics(self, rel, rel_d, cl, cl_d, gauge, gauge_d) -> Kinematics:
        """Roll and roll rate of every wheelset from its displacement relative to the track.

        Parameters
        ----------
        rel, rel_d : numpy.ndarray
            Displacement relative to the track (m) and its rate, ``(n_ws, m)``.
        cl, cl_d : numpy.ndarray
            Track cross-level (rad) and its rate under each wheelset.
        gauge, gauge_d : numpy.ndarray
            Gauge widening (m) and its rate.

        Returns
        -------
        Kinematics
        """
        g = self.geometry
        if g is None:
            return Kinematics(rel, rel_d, cl, self.g_a * rel, self.g_a, self.g_a * rel_d + cl_d,
                              None, _NONE)
        ys = rel - 0.5 * _SIDE * gauge                     # each wheel against its rail
        vals, slopes, out = g.lookup(ys)
        i = _Q.index("roll")
        phi = 0.5 * (vals[i, 0] + vals[i, 1])
        slope = 0.5 * (slopes[i, 0] + slopes[i, 1])
        phi_d = slope * rel_d + 0.25 * (slopes[i, 1] - slopes[i, 0]) * gauge_d + cl_d
        return Kinematics(rel, rel_d, cl, phi, slope, phi_d, {"vals": vals, "ys": ys},
                          out[0] | out[1])

    # ------------------------------------------------------------------ forces
    def forces(self, kin: Kinematics, y_d, yaw, yaw_d, V, kappa, m_primary, s_susp,
               full: bool = False):
        """Forces of the wheel-rail elements on the wheelsets (and the per-wheel quantities).

        Parameters
        ----------
        kin : Kinematics
            From :meth:`kinematics`.
        y_d, yaw, yaw_d : numpy.ndarray
            Lateral velocity (m/s), yaw relative to the track (rad) and its rate, ``(n_ws, m)``.
        V : numpy.ndarray
            Speed (m/s), ``(m,)``.
        kappa : float
            Track curvature (1/m): the wheelsets' yaw rate on the curve is ``kappa V``.
        m_primary : numpy.ndarray
            Roll moment of the primary suspension on each wheelset (N m), ``(n_ws, m)``.
        s_susp : numpy.ndarray
            Lateral force of the suspension on each wheelset (N), ``(n_ws, m)``: with the
            wheelset's inertia left out it balances the rail forces (quasi-static transfer).
        full : bool
            Also return the per-wheel quantities.

        Returns
        -------
        fy, mz : numpy.ndarray
            Lateral force and yaw moment on each wheelset, ``(n_ws, m)`` (N, N m).
        roll : numpy.ndarray or None
            The gyroscopic roll moment times ``d phi / d rel`` (N), to act through the ``rel``
            rows; None without it.
        wheels : dict or None
            With ``full``, per wheelset ``(n_ws, m)``: ``y_l``, ``y_r`` (lateral force of the
            wheel on the rail, positive towards that rail's field side), ``q_l``, ``q_r``
            (vertical), ``yq_l``, ``yq_r``, ``sum_y`` (track-shifting force, +y, with the
            reaction of the primary roll moment through the roll constraint), ``rail_y``,
            ``creep_y`` (on the wheelset, +y), ``creep_ratio`` (largest ``|F|/(mu N)``),
            ``flange_l``, ``flange_r`` (contact angle beyond the flange angle), ``climb_l``,
            ``climb_r`` (contact beyond the flange's steepest point), ``lift``.
        """
        om = V / self.r0                        # wheel spin (rad/s), the nominal rolling
        yaw_abs_d = yaw_d + kappa * V if kappa else yaw_d   # the wheelset follows the curve
        table = self.geometry is not None
        if not (full or table):
            return self._linear_sums(kin, y_d, yaw, yaw_abs_d, V, om)
        if table:
            w = self.wheels_table(kin, y_d, yaw, yaw_abs_d, V, om, m_primary, s_susp, full)
            sin_t, cos_t, sin_dw = w["sin_t"], w["cos_t"], w["sin_dw"]
        else:
            w = self.wheels_linear(kin, y_d, yaw, yaw_abs_d, V)
            sin_t, cos_t, sin_dw = w["theta"], 1.0, w["dw"]
        n, fx, fl, ms, arm = w["n"], w["fx"], w["fy"], w["mz"], w["arm"]
        fy = (-_SIDE * n * sin_t + fl * cos_t).sum(axis=0)
        mz = (-_SIDE * arm * fx + ms * cos_t + yaw * arm * n * sin_dw).sum(axis=0)
        roll = None
        if self.gyroscopic != "none":
            i_wy = self.p["i_wy"]
            mz = mz - i_wy * om * kin.phi_d          # -I_wy Omega d(phi_w)/dt
            if self.gyroscopic == "complete":
                roll = i_wy * om * yaw_abs_d * kin.slope  # roll moment, through d phi/d rel
        if not full:
            return fy, mz, roll, None
        y_out = n * sin_t - _SIDE * fl * cos_t
        # Q: the vertical wheel load of the quasi-static roll balance (the table geometry's
        # normal forces are made to carry it; the constant-conicity forces use w_app instead)
        q_out = w["z"] if table else np.stack(self.vertical(w["arm"][0], w["arm"][1],
                                                             m_primary, s_susp))
        with np.errstate(divide="ignore", invalid="ignore"):
            yq = y_out / q_out
        thr = self.geometry.flange_threshold if table else math.radians(45.0)
        flange = w["theta"] - _SIDE * kin.cl > thr
        if table:  # the contact beyond the flange's steepest point: the wheel climbs
            pk = self.geometry.flange_peak_m
            climb = flange & np.stack([kin.geo["ys"][0] > pk[0], kin.geo["ys"][1] < pk[1]])
        else:
            climb = np.zeros(flange.shape, bool)
        # sum Y, the lateral force of the axle on the track, also carries the reaction of the
        # primary roll moment through the rail-imposed roll (d phi / d rel times it), as the
        # linear curving's track-shifting force (articss.curving): the axles then balance
        # the inertial loads exactly
        wheels = {"y_l": y_out[0], "y_r": y_out[1], "q_l": q_out[0], "q_r": q_out[1],
                  "yq_l": yq[0], "yq_r": yq[1], "sum_y": -fy - kin.slope * m_primary,
                  "rail_y": fy,
                  "creep_y": (fl * cos_t).sum(axis=0), "creep_ratio": w["ratio"],
                  "flange_l": flange[0], "flange_r": flange[1], "climb_l": climb[0],
                  "climb_r": climb[1],
                  "lift": w["lift"] | (q_out <= 0).any(axis=0)}
        return fy, mz, roll, wheels

    def _linear_sums(self, kin, y_d, yaw, yaw_abs_d, V, om):
        """:meth:`forces` of the constant-conicity contact without the per-wheel quantities.

        The two wheels of :meth:`wheels_linear` summed by hand (the same small-angle
        expressions; the wheels differ only in the sign ``s`` of their terms): a third of the
        numpy calls of the per-wheel form, for the solvers' evaluations. Equal to it to
        round-off (``tests/nonlinear/test_model.py``).
        """
        p, c = self.p, self._lin
        yv = yaw_abs_d / V
        eta = (y_d + p["r0"] * kin.phi_d) / V - yaw
        dr = c["dlt_a"] * kin.rel                 # (dw_left - dw_right) / 2
        spin = yv - dr / p["r0"]                  # mean spin creepage of the two wheels
        # lateral: normal forces -s N theta and creep forces; yaw: longitudinal creep forces
        # -s a F_x, spin moments, and the gravitational stiffness yaw a N sin(delta_w)
        fy = c["m2n"] * (dr + kin.phi_rel + kin.cl) - c["2f11"] * eta - c["2f12"] * spin
        mz = (c["m2af33"] * (c["lam_r0"] * kin.rel + p["a"] * yv) + c["2f12"] * eta
              - c["2f22"] * spin + c["2and0"] * yaw)
        roll = None
        if self.gyroscopic != "none":
            i_om = p["i_wy"] * om
            mz = mz - i_om * kin.phi_d
            if self.gyroscopic == "complete":
                roll = i_om * yaw_abs_d * kin.slope
        return fy, mz, roll, None

    def vertical(self, arm_l, arm_r, m_primary, s_susp):
        """Vertical wheel loads from the static axle load and the wheelset's roll balance.

        ``arm_l Z_l - arm_r Z_r + r0 (Y_l + Y_r) + M_p = 0`` about the axle, with
        ``Z_l + Z_r = W`` and the rail lateral forces ``Y_l + Y_r = -S`` balancing the
        suspension's lateral force (the wheelset's own inertia left out: quasi-static).

        Parameters
        ----------
        arm_l, arm_r : numpy.ndarray
            Lateral distances of the contact points from the wheelset centre (m).
        m_primary : numpy.ndarray
            Primary roll moment on the wheelset (N m).
        s_susp : numpy.ndarray
            Suspension lateral force on the wheelset (N).

        Returns
        -------
        z_l, z_r : numpy.ndarray
            Vertical loads (N).
        """
        w = self.axle
        z_l = (arm_r * w + self.r0 * s_susp - m_primary) / (arm_l + arm_r)
        return z_l, w - z_l

    def wheels_linear(self, kin, y_d, yaw, yaw_abs_d, V) -> dict:
        """Per-wheel forces of the constant-conicity contact (small angles, linear creep).

        Parameters
        ----------
        kin : Kinematics
            Wheelset kinematics.
        y_d, yaw, yaw_abs_d : numpy.ndarray
            Lateral velocity, yaw relative to the track and absolute yaw rate.
        V : numpy.ndarray
            Speed (m/s).

        Returns
        -------
        dict
            ``(2, n_ws, m)`` per wheel: normal force ``n``, angles ``theta`` (to the
            horizontal) and ``dw`` (to the wheelset axle), creep forces ``fx``, ``fy``, spin
            moment ``mz``, arm ``arm``; ``(n_ws, m)``: ``ratio``, ``lift``.
        """
        p, c = self.p, self._lin
        r0 = p["r0"]
        rel = kin.rel
        dw = p["delta0"] + _SIDE * (c["dlt_a"] * rel)             # contact angles to the axle
        theta = dw + _SIDE * (kin.phi_rel + kin.cl)
        eta = (y_d + r0 * kin.phi_d) / V - yaw
        # longitudinal: -s (lambda rel / r0 + a yaw'/V); spin: yaw'/V - s delta_w / r0
        xi = -_SIDE * (c["lam_r0"] * rel + p["a"] * yaw_abs_d / V)
        spin = yaw_abs_d / V - _SIDE * dw / r0
        fx = -p["f33"] * xi
        fl = -p["f11"] * eta - p["f12"] * spin
        mz = p["f12"] * eta - p["f22"] * spin
        n = c["half"]                          # eq. 2-5's W_app over the two wheels
        ratio = np.hypot(fx, fl).max(axis=0) / (self.mu * n)
        return {"n": n, "theta": theta, "dw": dw, "fx": fx, "fy": fl, "mz": mz,
                "arm": c["arm"], "ratio": ratio, "lift": np.zeros(rel.shape, bool)}

    def wheels_table(self, kin, y_d, yaw, yaw_abs_d, V, om, m_primary, s_susp,
                     full: bool = True) -> dict:
        """Per-wheel forces from the contact table, the normal loads and the creep law.

        Parameters
        ----------
        kin : Kinematics
            Wheelset kinematics (with the table values).
        y_d, yaw, yaw_abs_d : numpy.ndarray
            Lateral velocity, yaw relative to the track and absolute yaw rate.
        V, om : numpy.ndarray
            Speed (m/s) and wheel spin (rad/s).
        m_primary, s_susp : numpy.ndarray
            Primary roll moment and suspension lateral force on each wheelset.
        full : bool
            Also ``ratio`` (the outputs' and events' evaluations; the solvers' do without).

        Returns
        -------
        dict
            As :meth:`wheels_linear`, with ``sin_t``, ``cos_t`` and ``sin_dw`` (the sines and
            cosine of the angles).
        """
        g = self.geometry
        v = kin.geo["vals"]
        iq = _IQ
        r = v[iq["r"]]
        arm = v[iq["arm"]] - _SIDE * kin.geo["ys"]          # contact point from the wheelset
        # angles to the horizontal: the table's are to the track plane (with the wheelset's
        # roll when it was solved with roll=True)
        theta = (v[iq["delta"]] if g.roll_table else v[iq["delta"]] + kin.phi_rel) \
            + _SIDE * kin.cl
        dw = theta - _SIDE * (kin.phi_rel + kin.cl)           # to the wheelset axle
        sin_t, cos_t = np.sin(theta), np.cos(theta)
        sin_dw = np.sin(dw)
        r0 = self.r0
        eta = ((y_d + r * kin.phi_d) / V - yaw) / cos_t
        xi = 1.0 - r / r0 - _SIDE * arm * yaw_abs_d / V
        spin = (yaw_abs_d * cos_t - _SIDE * om * sin_dw) / V
        z_bal = np.stack(self.vertical(arm[0], arm[1], m_primary, s_susp))
        lift = (z_bal <= 0).any(axis=0)
        z = np.maximum(z_bal, 1e-3 * 0.5 * self.axle)   # a lifted wheel: the run stops
        kal = KalkerCoefficients(v[iq["c11"]], v[iq["c22"]], v[iq["c23"]], v[iq["c33"]],
                                 None, None)

        def creep(n, law):
            scale = np.cbrt(n / v[iq["n_ref"]])
            return creep_kernel(law, xi, eta, spin, n, v[iq["a_ref"]] * scale,
                                v[iq["b_ref"]] * scale, self.mu, kal, self.g_mod,
                                self.polach, V)

        # normal force from N cos(theta) + s F sin(theta) = Z (the creep force carries part of
        # the load, much of it in flange contact): F/N from Kalker's linear law at
        # N = Z / cos(theta), bounded by mu (the saturated value), then the chosen law at N
        n = z / np.maximum(cos_t, 0.1)
        # Kalker's lateral force alone (creep_kernel's lin_y: -G c^2 (C22 eta + c C23 spin),
        # c = sqrt(a b) of the ellipse at this load)
        c1 = np.sqrt(v[iq["a_ref"]] * v[iq["b_ref"]]) * np.cbrt(n / v[iq["n_ref"]])
        lin_y = (-self.g_mod * (c1 * c1)) * (v[iq["c22"]] * eta + c1 * v[iq["c23"]] * spin)
        share = np.minimum(np.maximum(lin_y / n, -self.mu), self.mu)
        n = z / np.maximum(cos_t + _SIDE * share * sin_t, 0.1)
        fx, fl, mz = creep(n, self.law)
        ratio = (np.hypot(fx, fl) / n).max(axis=0) / self.mu if full else None
        return {"n": n, "theta": theta, "dw": dw, "fx": fx, "fy": fl, "mz": mz, "arm": arm,
                "ratio": ratio, "lift": lift, "z": z_bal, "sin_t": sin_t, "cos_t": cos_t,
                "sin_dw": sin_dw}


_IQ = {q: i for i, q in enumerate(_Q)}


