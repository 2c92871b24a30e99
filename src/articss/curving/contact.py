"""Steady curving on real wheels and rails: the consist's equilibrium with the contact table.

The linear curving (:mod:`articss.curving.steady`) solves ``K q = f`` with the report's
constant conicity and linear creep. Here the wheel-rail element of the lateral model is taken
out and replaced by the forces of every wheelset computed from a contact table
(:func:`articss.contact.wheelset.wheelset_contact`: rolling radii, contact angles, roll and
the two-point flange contact of both wheels, normal loads from the static loads and the
wheelset's own roll equilibrium, creep forces from a chosen law)::

    K_s q - f_s(kappa, a) - F(q, kappa) = 0

``K_s`` and ``f_s`` are the same model's stiffness and curving forcing without the
wheel-rail element (the suspension, the bodies, the inertial load of the cant deficiency,
each row in its own tangent frame, as the linear curving), ``F`` the wheelsets' lateral forces
and yaw moments and, on the truck frames, the primary roll springs' moments through the
table's wheelset roll. Newton's method with the sparse Jacobian ``K_s - dF/dq`` (the
wheelsets' derivatives by finite differences, all wheelsets at once: three extra evaluations)
starts from the linear curving of the model; when it fails, a continuation in curvature and
cant deficiency together from the straight track takes over. An equilibrium in which a tread
point is unloaded (the flange carries the wheel: it climbs) or a wheel leaves the table is
returned as ``equilibrium=False`` with the reason, without numbers.

Modelling decisions and measured numbers: ``docs/curving.md`` ("Curving on real wheels and
rails").
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..contact.wheelset import DEFAULT_MU, SATURATION_RATIO
from .results import Y_OVER_Q_LIMIT, ContactCurvingResult, ContactWheelsetCurving, WheelCurving
from .steady import (
    CurvingError,
    FlangeLimit,
    curving_basis,
    element_states,
    prudhomme_limit,
    resolve_curve,
    unfactored_basis,
)

__all__ = ["ContactSetup", "contact_setup", "curve_contact", "min_radius_no_flange_contact",
           "Y_OVER_Q_LIMIT", "NEWTON_ITERATIONS"]

#: Newton iterations per solve before the continuation takes over.
NEWTON_ITERATIONS = 40

_H = 1e-7                 # finite-difference steps: m (y), rad (yaw, frame roll)
_WHEEL_RAIL_ZERO = {"f11": 0.0, "f12": 0.0, "f22": 0.0, "f33": 0.0, "w_app": 0.0,
                    "conicity": 0.0, "delta": 0.0, "gamma": 0.0, "delta0": 0.0}


def _without_wheel_rail(consist):
    """The consist with every truck's wheel-rail element removed (creep, gravitational
    stiffness, kinematic roll): what remains is the suspension, the bodies and the masses."""
    trucks = tuple(dataclasses.replace(t, values={**t.values, **_WHEEL_RAIL_ZERO})
                   for t in consist.trucks)
    return dataclasses.replace(consist, trucks=trucks)


def _wheelset_contact_of(contact):
    from ..contact.geometry import ContactTable
    from ..contact.spec import parse_contact
    from ..contact.wheelset import WheelsetContact, wheelset_contact

    if isinstance(contact, WheelsetContact):
        return contact, None
    if isinstance(contact, ContactTable):
        return wheelset_contact(contact), None
    spec = parse_contact(contact)
    return wheelset_contact(spec.table(roll=True)), spec.name


@dataclass(frozen=True, eq=False)
class ContactSetup:
    """Everything a contact curving reuses between curves (:func:`contact_setup`).

    Attributes
    ----------
    model : LateralModel
        The lateral model curved (its wheel-rail element is replaced).
    suspension : CurvingBasis
        Positions, kinds and unit forcings of the model without the wheel-rail element
        (``suspension.model`` is that model).
    stiffness : scipy.sparse.csr_matrix
        Its stiffness ``K_s``.
    linear : CurvingBasis
        The linear curving of ``model``, Newton's start.
    contact : WheelsetContact
        The prepared contact table (every wheelset runs on it).
    contact_name : str or None
        The pair as written (``"S1002/60E1/40"``), None for a table given directly.
    names : tuple of str
        Wheelsets, ``truckK.wsJ``.
    iy, ipsi : numpy.ndarray
        Their lateral and yaw coordinates.
    roll_rows : scipy.sparse.csr_matrix
        ``(n_wheelsets, n)``: each wheelset's frame roll as a row of the coordinates.
    roll_stiffness : numpy.ndarray
        Primary roll stiffness ``2 k_pz b^2`` of each wheelset (N m/rad).
    roll_on_wheelset : bool
        The primary roll moment loads the wheelset (``wheelset_roll="consistent"``).
    axle_load : numpy.ndarray
        Static axle loads (N, :func:`articss.contact.static_loads`).
    positions : numpy.ndarray
        Distance of each wheelset behind the leading one (m).
    law : str
    mu : float
    polach : PolachParameters or None
    """

    model: object = field(repr=False)
    suspension: object = field(repr=False)
    stiffness: object = field(repr=False)
    linear: object = field(repr=False)
    contact: object = field(repr=False)
    contact_name: str | None
    names: tuple
    iy: np.ndarray = field(repr=False)
    ipsi: np.ndarray = field(repr=False)
    roll_rows: object = field(repr=False)
    roll_stiffness: np.ndarray = field(repr=False)
    roll_on_wheelset: bool
    axle_load: np.ndarray = field(repr=False)
    positions: np.ndarray = field(repr=False)
    spin_inertia: np.ndarray = field(repr=False)
    model_r0: np.ndarray = field(repr=False)
    law: str = "polach"
    mu: float = 0.3
    polach: object = None

    def wheel_forces(self, q, kappa, speed=None, start=None):
        """The wheelsets' contact forces at coordinates ``q`` (one vectorised call).

        Parameters
        ----------
        q : numpy.ndarray
            ``(n,)`` or ``(m, n)`` coordinates relative to the curve.
        kappa : float
            Signed curvature (1/m).
        speed : float, optional
            m/s (gyroscopic roll moment; Polach's falling friction).
        start : WheelsetForces, optional
            Forces of a nearby state, to start the wheelsets' own iteration.

        Returns
        -------
        WheelsetForces
            Shape ``(n_wheelsets,)`` or ``(m, n_wheelsets)``.
        """
        q = np.asarray(q, dtype=float)
        y, psi = q[..., self.iy], q[..., self.ipsi]
        frame = (self.roll_rows @ q.T).T
        return self._forces(y, psi, frame, kappa, speed, start)

    def _forces(self, y, psi, frame, kappa, speed, start=None):
        gyro = 0.0
        if speed is not None and self.model.options.gyroscopic == "complete":
            gyro = self.spin_inertia * (speed / self.model_r0) * kappa * speed
        k_r = self.roll_stiffness if self.roll_on_wheelset else 0.0
        return self.contact.forces(
            y, psi, curvature_per_m=kappa, axle_load_n=self.axle_load, mu=self.mu,
            law=self.law, roll_moment_nm=gyro, roll_stiffness_nm_rad=k_r,
            frame_roll_rad=frame, speed_m_s=speed, polach=self.polach, start=start)

    def forcing(self, kappa: float, accel: float, speed: float | None) -> np.ndarray:
        """The suspension's curving forcing ``f_s`` (N, N m).

        Parameters
        ----------
        kappa : float
            Signed curvature (1/m).
        accel : float
            Signed in-plane lateral acceleration (m/s², +y).
        speed : float or None
            m/s: adds the speed-proportional terms.

        Returns
        -------
        numpy.ndarray
        """
        f = self.suspension.forcing
        out = kappa * f["kappa"] + accel * f["acc"]
        if speed is not None:
            out = out + kappa * speed * f["damp"] + kappa * speed ** 2 * f["gyro"]
        return out

    def residual(self, q, kappa, accel, speed=None):
        """``K_s q - f_s - F(q)`` and the wheelsets' forces there.

        Parameters
        ----------
        q : numpy.ndarray
            Coordinates (m, rad).
        kappa, accel : float
            Signed curvature (1/m) and in-plane acceleration (m/s²).
        speed : float, optional
            m/s.

        Returns
        -------
        (numpy.ndarray, WheelsetForces)
        """
        wf = self.wheel_forces(q, kappa, speed)
        return self._residual(q, wf, self.forcing(kappa, accel, speed)), wf

    def _generalised(self, wf):
        n = self.stiffness.shape[0]
        out = np.zeros(n)
        np.add.at(out, self.iy, wf.lateral_n)
        np.add.at(out, self.ipsi, wf.yaw_moment_nm)
        out += self.roll_rows.T @ (self.roll_stiffness * wf.roll_rad)
        return out

    def _residual(self, q, wf, f_s):
        return self.stiffness @ q - f_s - self._generalised(wf)

    def jacobian(self, q, kappa, speed=None, start=None):
        """The sparse Jacobian ``K_s - dF/dq`` at ``q``.

        Parameters
        ----------
        q : numpy.ndarray
            Coordinates.
        kappa : float
            Signed curvature (1/m).
        speed : float, optional
            m/s.
        start : WheelsetForces, optional
            The forces at ``q``, to start the wheelsets' own iteration.

        Returns
        -------
        scipy.sparse.csc_matrix
        """
        q = np.asarray(q, dtype=float)
        y, psi = q[self.iy], q[self.ipsi]
        frame = self.roll_rows @ q
        ys = np.stack([y, y + _H, y, y])
        ps = np.stack([psi, psi, psi + _H, psi])
        fs = np.stack([frame, frame, frame, frame + _H])
        wf = self._forces(ys, ps, fs, kappa, speed, start)
        d = {k: (getattr(wf, k)[1:] - getattr(wf, k)[0]) / _H
             for k in ("lateral_n", "yaw_moment_nm", "roll_rad")}
        rows, cols, vals = [], [], []

        def put(r, c, v):
            rows.append(np.asarray(r)), cols.append(np.asarray(c)), vals.append(np.asarray(v))

        for key, r_idx in (("lateral_n", self.iy), ("yaw_moment_nm", self.ipsi)):
            put(r_idx, self.iy, d[key][0])
            put(r_idx, self.ipsi, d[key][1])
            rr = self.roll_rows.tocoo()
            put(r_idx[rr.row], rr.col, d[key][2][rr.row] * rr.data)
        rr = self.roll_rows.tocoo()            # truck rows: k_r d(phi_w)/dy
        put(rr.col, self.iy[rr.row], rr.data * self.roll_stiffness[rr.row]
            * d["roll_rad"][0][rr.row])
        n = self.stiffness.shape[0]
        dF = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(n, n))
        return (self.stiffness - dF).tocsc()


def contact_setup(model_or_consist, contact, *, law: str = "polach", mu: float | None = None,
                  polach=None) -> ContactSetup:
    """Prepare a consist for curving on a contact table.

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
        The lateral model (its options are kept) or a consist (default options,
        :class:`articss.models.factory.ModelPoint`).
    contact : str, ContactSpec, ContactTable or WheelsetContact
        The wheel-rail pair (``"S1002/60E1/40"``; its table is built with ``roll=True``), a
        contact table, or a prepared contact.
    law : {"polach", "she", "linear"}
        Creep-force law (:func:`articss.contact.creep_forces`).
    mu : float, optional
        Friction coefficient; default :data:`articss.contact.wheelset.DEFAULT_MU` (0.3).
    polach : PolachParameters, optional
        Polach's parameters (default his original method, constant friction).

    Returns
    -------
    ContactSetup

    Raises
    ------
    TypeError
        Not a lateral model or consist (a closed loop: curve its open loop).
    ValueError
        A bad contact, law or friction coefficient (one line).
    """
    from ..consist import Consist
    from ..contact.creep import LAWS
    from ..contact.loads import static_loads
    from ..models.factory import ModelPoint
    from ..models.lateral import LateralModel

    if isinstance(model_or_consist, Consist):
        model = ModelPoint.of(model_or_consist).model()
    elif isinstance(model_or_consist, LateralModel):
        model = model_or_consist
    else:
        raise TypeError("curving with a contact needs a lateral model (articss.lateral_model) "
                        f"or a consist, got {type(model_or_consist).__name__}; a closed loop: "
                        "curve its open loop (loop.model)")
    if law not in LAWS:
        raise ValueError(f"law must be one of {', '.join(LAWS)}, got {law!r}")
    mu = DEFAULT_MU if mu is None else mu
    if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not 0 < mu <= 1.0:
        raise ValueError(f"mu must be a friction coefficient in (0, 1], got {mu!r}")
    wc, name = _wheelset_contact_of(contact)
    consist = model.consist
    susp_model = ModelPoint.of(_without_wheel_rail(consist), options=model.options).model()
    susp = unfactored_basis(susp_model)
    K = sp.csr_matrix(susp_model.sparse_matrices()["K0"])
    loads = static_loads(consist)
    index = {lab: i for i, lab in enumerate(model.dof_labels)}
    parts = susp_model.body_rows()
    n = model.n_dof
    names, iy, ipsi, k_r, axle, pos, iwy, r0 = [], [], [], [], [], [], [], []
    rr, rc, rv = [], [], []
    x0 = consist.trucks[0].wheelset_x[0]
    for i_t, t in enumerate(consist.trucks):
        v = t.values
        row = parts["trucks"][t.number].roll
        for k, xw in zip((1, 2), t.wheelset_x, strict=True):
            w = len(names)
            names.append(f"{t.name}.ws{k}")
            iy.append(index[f"{t.name}.ws{k}.y"])
            ipsi.append(index[f"{t.name}.ws{k}.yaw"])
            k_r.append(2 * v["k_pz"] * v["b"] ** 2)
            axle.append(float(loads.axle_load_n[i_t]))
            pos.append(float(xw - x0))
            iwy.append(v["i_wy"])
            r0.append(v["r0"])
            for idx, coef in row.items():
                if idx < n:
                    rr.append(w), rc.append(idx), rv.append(coef)
    rows = sp.csr_matrix((rv, (rr, rc)), shape=(len(names), n))
    return ContactSetup(model, susp, K, curving_basis(model), wc, name, tuple(names),
                        np.array(iy), np.array(ipsi), rows, np.array(k_r),
                        model.options.wheelset_roll == "consistent", np.array(axle),
                        np.array(pos), np.array(iwy), np.array(r0), law, float(mu), polach)


# --------------------------------------------------------------------------- Newton
@dataclass
class _Solve:
    q: np.ndarray
    ok: bool
    iterations: int
    residual: float
    message: str = ""
    beyond: bool = False
    climb: bool = False


def _newton(setup, q, kappa, accel, speed, max_iter=NEWTON_ITERATIONS) -> _Solve:
    """Damped Newton on the equilibrium from ``q``; gives up when the residual stalls (its
    norm not halved in eight iterations) or after ``max_iter`` iterations."""
    f_s = setup.forcing(kappa, accel, speed)
    scale = float(np.min(setup.axle_load))
    wf = setup.wheel_forces(q, kappa, speed)
    r = setup._residual(q, wf, f_s)
    merit = float(np.linalg.norm(r))
    history = [merit]
    for it in range(1, max_iter + 1):
        try:
            step = spla.spsolve(setup.jacobian(q, kappa, speed, wf), -r)
        except RuntimeError:
            return _Solve(q, False, it, merit, "singular Jacobian")
        if not np.all(np.isfinite(step)):
            return _Solve(q, False, it, merit, "singular Jacobian")
        # no wheelset moves by more than 2 mm in one step (a third of the flange play)
        big = float(np.max(np.abs(step[setup.iy]))) if setup.iy.size else 0.0
        alpha = min(1.0, 2e-3 / big) if big > 0 else 1.0
        while True:
            q_new = q + alpha * step
            wf_new = setup.wheel_forces(q_new, kappa, speed, wf)
            r_new = setup._residual(q_new, wf_new, f_s)
            m_new = float(np.linalg.norm(r_new))
            if m_new < (1 - 1e-4 * alpha) * merit or m_new < 1e-9 * scale:
                break
            alpha *= 0.5
            if alpha < 1e-6:
                return _Solve(q, False, it, merit, "line search failed (no descent)")
        q, r, merit, wf = q_new, r_new, m_new, wf_new
        history.append(merit)
        if np.any(wf.beyond_table):
            w = int(np.argmax(wf.beyond_table))
            return _Solve(q, False, it, merit, f"{setup.names[w]} leaves the contact table "
                          f"({1e3 * q[setup.iy[w]]:.1f} mm)", beyond=True)
        if np.max(np.abs(r)) < 1e-9 * scale or (np.max(np.abs(r)) < 1e-7 * scale
                                                and np.max(np.abs(alpha * step)) < 1e-9):
            return _Solve(q, True, it, merit)
        if len(history) > 8 and merit > 0.5 * history[-9]:
            return _Solve(q, False, it, merit, "Newton stalled",
                          climb=bool(np.any(wf.tread_unloaded)))
    return _Solve(q, False, max_iter, merit, f"no convergence in {max_iter} iterations",
                  climb=bool(np.any(wf.tread_unloaded)))


def _climbing(setup, q, kappa, speed):
    """The wheelset and side whose tread the state ``q`` unloads, or None."""
    wf = setup.wheel_forces(q, kappa, speed)
    unl = np.asarray(wf.tread_unloaded)
    if not unl.any():
        return None
    w, side = np.argwhere(unl)[0]
    return f"the {('left', 'right')[side]} tread of {setup.names[w]}"


def _within_play(setup, q) -> bool:
    """Every wheelset of ``q`` within 90 % of its flange play and of the table (a linear
    answer is usable as a start)."""
    lo, hi = setup.contact.y_range_m
    on = [o if o is not None else math.inf for o in setup.contact.flange_onset_m]
    y = q[setup.iy]
    return bool(np.all((y < 0.9 * min(on[0], hi)) & (-y < 0.9 * min(on[1], -lo))))


def _solve(setup, curve, start):
    """Newton from ``start`` (a neighbour's answer, or the linear curving when within the
    flange play); else from the straight-track equilibrium (whose first step is the linear
    curving with the contact's tangent at the centre); else a continuation in ``t`` (the
    curvature and the cant deficiency scaled together) from the straight track.

    Returns (solve, continuation steps)."""
    kappa, accel, speed = curve["kappa"], curve["accel_y"], curve["speed"]
    total = 0
    if start is not None:
        first = _newton(setup, start, kappa, accel, speed, max_iter=15)
        if first.ok:
            return first, 0
        total += first.iterations
    zero = np.zeros(setup.stiffness.shape[0])
    straight = _newton(setup, zero, 0.0, 0.0, None)
    if not straight.ok:
        return _Solve(zero, False, straight.iterations, straight.residual,
                      "no equilibrium on straight track: " + straight.message), 0
    res = _newton(setup, straight.q, kappa, accel, speed)
    total += straight.iterations + res.iterations
    if res.ok:
        res.iterations = total
        return res, 0
    q, t, dt, steps = straight.q, 0.0, 0.25, 0
    q_prev, t_prev = None, None
    while t < 1.0:
        t_new = min(1.0, t + dt)
        guess = q if q_prev is None else q + (q - q_prev) * (t_new - t) / (t - t_prev)
        res = _newton(setup, guess, t_new * kappa, t_new * accel, speed)
        steps += 1
        total += res.iterations
        if res.ok:
            climb = _climbing(setup, res.q, t_new * kappa, speed)
            if climb is not None:
                return _Solve(res.q, False, total, res.residual,
                              f"at {100 * t_new:.1f} % of the curvature and cant deficiency "
                              f"{climb} is unloaded (its flange would carry the whole wheel "
                              "load: flange climb or wheel lift)", climb=True), steps
            q_prev, t_prev, q, t = q, t, res.q, t_new
            dt = min(0.5, 1.5 * dt)
            continue
        dt *= 0.5
        if dt < (1 / 64 if (res.beyond or res.climb) else 1 / 512) or total > 200:
            if res.beyond:
                where = f"at {100 * t_new:.1f} % of the curvature and cant deficiency " \
                        f"{res.message}"
            elif res.climb:
                where = (f"beyond {100 * t:.1f} % of the curvature and cant deficiency a "
                         "tread unloads (flange climb or wheel lift)")
            else:
                where = (f"continuation stalled at {100 * t:.1f} % of the curvature and "
                         f"cant deficiency ({res.message})")
            return _Solve(q, False, total, res.residual, where, res.beyond,
                          res.climb), steps
    res.iterations = total
    return res, steps


# --------------------------------------------------------------------------- results
def curve_contact(model_or_consist, radius_m, contact=None, *, speed=None, cant_m=None,
                  cant_deficiency_m=None, direction: str = "left", law: str = "polach",
                  mu: float | None = None, polach=None, setup: ContactSetup | None = None,
                  start=None) -> ContactCurvingResult:
    """Steady curving of a consist on real wheels and rails (the contact table).

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
        As :func:`contact_setup` (ignored when ``setup`` is given).
    radius_m : float
        Curve radius (m), >= :data:`articss.curving.MIN_RADIUS_M`.
    contact : str, ContactSpec, ContactTable or WheelsetContact, optional
        The wheel-rail pair (``"S1002/60E1/40"``); needed unless ``setup`` is given.
    speed : float, optional
        m/s, > 0.
    cant_m, cant_deficiency_m : float, optional
        Cant and cant deficiency (m): give the cant deficiency, or the speed and the cant.
    direction : {"left", "right"}
        Curve toward +y (left) or -y.
    law : {"polach", "she", "linear"}
        Creep-force law.
    mu : float, optional
        Friction coefficient (default 0.3).
    polach : PolachParameters, optional
        Polach's parameters.
    setup : ContactSetup, optional
        A prepared consist and contact (:func:`contact_setup`), for many curves; its law and
        friction are used.
    start : ContactCurvingResult or numpy.ndarray, optional
        Newton's start (a neighbouring curve's result); default the linear curving.

    Returns
    -------
    ContactCurvingResult
        ``equilibrium=False`` with ``reason`` (and no wheelsets) when no steady state exists:
        Newton and the continuation fail, a tread is unloaded (flange climb or wheel lift),
        or a wheel leaves the contact table.

    Raises
    ------
    CurvingError
        Bad radius, speed, cant or cant deficiency (as :func:`articss.curving.curve`).
    ValueError
        Bad contact, law or friction coefficient.
    """
    if setup is None:
        if contact is None:
            raise CurvingError("curve_contact needs a contact ('S1002/60E1/40') or a setup")
        setup = contact_setup(model_or_consist, contact, law=law, mu=mu, polach=polach)
    p = setup.model.consist.params
    curve = resolve_curve(radius_m, speed=speed, cant_m=cant_m,
                          cant_deficiency_m=cant_deficiency_m, direction=direction,
                          cant_base=p["cant_base"])
    if start is None:
        q0 = setup.linear.q(curve["kappa"], curve["accel_y"], curve["speed"])
        q0 = q0 if _within_play(setup, q0) else None
    elif isinstance(start, ContactCurvingResult):
        q0 = None if not start.equilibrium else start.q * (
            1.0 if np.sign(start.kappa) == np.sign(curve["kappa"]) else -1.0)
    else:
        q0 = np.asarray(start, dtype=float)
    solve, steps = _solve(setup, curve, q0)
    return _result(setup, curve, solve, steps)


def _result(setup, curve, solve, steps) -> ContactCurvingResult:
    kappa, speed = curve["kappa"], curve["speed"]
    wc = setup.contact
    notes = [f"creep law {setup.law}, mu = {setup.mu:g}; normal loads from the static axle "
             "loads and each wheelset's roll equilibrium"]
    notes += list(wc.notes)
    if speed is None:
        notes.append("speed not given: the gyroscopic roll moment is left out")
    common = dict(radius_m=curve["radius_m"], direction=curve["direction"], speed=speed,
                  cant_m=curve["cant_m"], cant_deficiency_m=curve["cant_deficiency_m"],
                  accel=curve["accel"], kappa=kappa, contact=setup.contact_name, law=setup.law,
                  mu=setup.mu, flange_onset_m=tuple(wc.flange_onset_m),
                  iterations=solve.iterations, continuation_steps=steps)
    if not solve.ok:
        what = ("no equilibrium within the contact table" if solve.beyond
                else "no equilibrium")
        return ContactCurvingResult(**common, equilibrium=False,
                                    reason=f"{what}: {solve.message}", wheelsets=(),
                                    elements=(), q=None, labels=setup.model.dof_labels,
                                    notes=tuple(notes))
    q = solve.q
    wf = setup.wheel_forces(q, kappa, speed)
    reason = None
    unl = np.asarray(wf.tread_unloaded)
    if unl.any():
        w, side = np.argwhere(unl)[0]
        reason = (f"no equilibrium: the {('left', 'right')[side]} tread of "
                  f"{setup.names[w]} is unloaded (its flange would carry the whole wheel load: "
                  "flange climb or wheel lift)")
    elif np.asarray(wf.beyond_table).any():
        w = int(np.argmax(wf.beyond_table))
        reason = (f"no equilibrium within the contact table: {setup.names[w]} at "
                  f"{1e3 * q[setup.iy[w]]:.2f} mm is beyond the table "
                  f"({1e3 * wc.y_range_m[0]:.1f} to {1e3 * wc.y_range_m[1]:.1f} mm)")
    if reason is not None:
        return ContactCurvingResult(**common, equilibrium=False, reason=reason, wheelsets=(),
                                    elements=(), q=None, labels=setup.model.dof_labels,
                                    notes=tuple(notes))
    wheelsets = tuple(_wheelset(setup, wf, w, q, kappa) for w in range(len(setup.names)))
    elements = _elements(setup, q, kappa, wf)
    if any(w.flange_contact for w in wheelsets):
        notes.append("flange contact is two-point contact: the tread keeps the wheel load, the "
                     "flange face takes the guiding force (Y/Q against Nadal)")
    return ContactCurvingResult(**common, equilibrium=True, reason=None, wheelsets=wheelsets,
                                elements=elements, q=q, labels=setup.model.dof_labels,
                                notes=tuple(notes))


def _wheelset(setup, wf, w, q, kappa) -> ContactWheelsetCurving:
    sgn = 1.0 if kappa > 0 else -1.0
    y, psi = float(q[setup.iy[w]]), float(q[setup.ipsi[w]])
    wheels = []
    for j, side in enumerate(("left", "right")):
        pts = (j, 2 + j, 4 + j)                 # tread zone, second tread zone, flange face
        normal = wf.normal_n[w]
        cr, cp, sat = wf.creep_n[w], wf.creepage[w], wf.saturation[w]
        flange = bool(wf.flange_contact[w, j])
        wheels.append(WheelCurving(
            side=side, outer=(side == "right") == (kappa > 0),
            y_force=float(wf.y_force_n[w, j]), q_force=float(wf.q_force_n[w, j]),
            y_over_q=float(wf.y_over_q[w, j]), nadal_limit=float(wf.nadal_limit[w, j]),
            flange_contact=flange, two_point=bool(wf.two_point[w, j]),
            tread_normal=float(normal[j] + normal[2 + j]), flange_normal=float(normal[4 + j]),
            contact_angle_deg=float(np.degrees(wf.contact_angle_rad[w, j])),
            rolling_radius=float(wf.radius_m[w, j]),
            creepage=tuple(float(x) for x in cp[j]),
            creep_force=tuple(float(x) for x in cr[j, :2] + cr[2 + j, :2]),
            flange_creep_force=(tuple(float(x) for x in cr[4 + j, :2]) if flange else None),
            saturation=float(max(sat[p] for p in pts))))
    rail = float(wf.lateral_n[w])
    shift = float(wf.track_shift_n[w])
    axle = float(setup.axle_load[w])
    fx = wf.creep_n[w, :, 0]
    creep_lat = float(np.sum(wf.creep_n[w, :, 1] * np.cos(wf.contact_angle_rad[w])))
    ratio = float(np.max(np.where(wf.active[w], np.hypot(wf.creep_n[w, :, 0],
                                                         wf.creep_n[w, :, 1])
                                  / np.maximum(wf.normal_n[w], 1e-12), 0.0)))
    return ContactWheelsetCurving(
        name=setup.names[w], position_m=float(setup.positions[w]), y_rel=y,
        y_outward=-sgn * y, yaw_rel=psi, attack_angle=-sgn * psi,
        flange_contact=bool(np.any(wf.flange_contact[w])),
        two_point=bool(np.any(wf.two_point[w])), wheels=tuple(wheels),
        force_long=(float(fx[0] + fx[2] + fx[4]), float(fx[1] + fx[3] + fx[5])),
        creep_lateral=creep_lat,
        rail_lateral=rail, track_shift_force=shift, wear_number=float(wf.wear_n[w]),
        axle_load=axle, prudhomme_limit=prudhomme_limit(axle), creep_load_ratio=ratio,
        creep_saturated=bool(np.any(wf.saturation[w] >= SATURATION_RATIO)),
        roll=float(wf.roll_rad[w]), spin_ratio=float(wf.spin_ratio[w]))


def _elements(setup, q, kappa, wf) -> tuple:
    """The suspension's elements; the primary roll deflection takes the table's roll."""
    out = []
    roll = dict(zip(setup.names, np.asarray(wf.roll_rad), strict=True))
    for e in element_states(setup.suspension, q, kappa):
        stem, found, ws = e.name.rpartition(".primary_roll_")
        if found:
            phi = float(roll[f"{stem}.{ws}"])
            k = e.force / e.deflection if e.deflection else None
            d = e.deflection + phi
            force = (k * d if k is not None else
                     setup.roll_stiffness[setup.names.index(f"{stem}.{ws}")] * d)
            e = dataclasses.replace(e, deflection=d, force=force)
        out.append(e)
    return tuple(out)


# --------------------------------------------------------------------------- flange limit
def min_radius_no_flange_contact(setup: ContactSetup, *, cant_deficiency_m: float,
                                 direction: str = "left", tol: float = 1e-3,
                                 known: ContactCurvingResult | None = None) -> FlangeLimit:
    """Smallest radius at which no wheel touches its flange, on the contact table.

    The largest flange approach ``g = max(y - onset)`` over every wheel is a continuous
    function of the curvature ``u = 1/R``, negative without flange contact, ``-onset`` on
    straight track (a curve without equilibrium counts as in contact). Secant steps in ``u``
    from the straight track (each curve solved from the previous one) bracket its root, the
    Illinois variant of regula falsi closes it, at a fixed cant deficiency.

    Parameters
    ----------
    setup : ContactSetup
        The prepared consist and contact.
    cant_deficiency_m : float
        Cant deficiency (m).
    direction : {"left", "right"}
        Curve direction.
    tol : float
        Relative tolerance on the radius.
    known : ContactCurvingResult, optional
        A curve already solved at this cant deficiency (its radius starts the search).

    Returns
    -------
    FlangeLimit
        ``radius_m`` None when a flange is touched on straight track with this cant
        deficiency (every radius has contact); :data:`articss.curving.MIN_RADIUS_M` with
        ``wheelset`` None when no flange is touched down to that radius.
    """
    from .steady import MIN_RADIUS_M

    onset = np.array([o if o is not None else math.inf for o in setup.contact.flange_onset_m])
    u_max = 1.0 / MIN_RADIUS_M

    def approach(u, start):
        res = curve_contact(None, 1.0 / u, setup=setup, cant_deficiency_m=cant_deficiency_m,
                            direction=direction, start=start)
        if not res.equilibrium:
            return 1e-3, None, None
        y = res.q[setup.iy]
        out = np.maximum(y - onset[0], -y - onset[1])
        return float(np.max(out)), res, setup.names[int(np.argmax(out))]

    u0, g0, res0, name = 0.0, -float(np.min(onset)), None, None
    if not np.isfinite(g0):
        return FlangeLimit(MIN_RADIUS_M, None, cant_deficiency_m, None, None)
    if known is not None and known.equilibrium and math.isclose(
            known.cant_deficiency_m, cant_deficiency_m, abs_tol=1e-12):
        u1, start = 1.0 / known.radius_m, known
    else:
        u1, start = min(1.0 / 2000.0, u_max), None
    g1, res1, name1 = approach(u1, start)
    if cant_deficiency_m != 0.0:
        # straight track with this cant deficiency: the consist leans on one rail already
        g_s, res_s, name_s = approach(1.0 / 1e6, None)
        if g_s >= 0:
            return FlangeLimit(None, name_s, cant_deficiency_m, None, None)
        u0, g0, res0 = 1.0 / 1e6, g_s, res_s
    while g1 < 0:                          # bracket: secant steps toward the root
        if u1 >= u_max:
            return FlangeLimit(MIN_RADIUS_M, None, cant_deficiency_m, None, None)
        guess = u1 - g1 * (u1 - u0) / (g1 - g0) if g1 != g0 else 2 * u1
        u_next = min(max(1.2 * guess, 1.25 * u1), 4 * u1, u_max)
        u0, g0, res0 = u1, g1, res1
        u1, (g1, res1, name1) = u_next, approach(u_next, res1)
    lo, g_lo, r_lo = u0, g0, res0            # no contact
    hi, g_hi, r_hi, name = u1, g1, res1, name1   # contact
    side = 0
    while hi - lo > tol * lo:
        mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        mid = min(max(mid, lo + 0.02 * (hi - lo)), hi - 0.02 * (hi - lo))
        near = r_lo if (mid - lo) < (hi - mid) or r_hi is None else r_hi
        g_mid, r_mid, n_mid = approach(mid, near)
        if g_mid >= 0:
            hi, g_hi, r_hi, name = mid, g_mid, r_mid, n_mid
            if side == 1:
                g_lo *= 0.5
            side = 1
        else:
            lo, g_lo, r_lo = mid, g_mid, r_mid
            if side == -1:
                g_hi *= 0.5
            side = -1
    return FlangeLimit(float(1.0 / lo), name, cant_deficiency_m, None, None)
