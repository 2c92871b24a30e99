"""Steady-state linear curving of any lateral consist (issue 15; derivation in docs/curving.md).

It takes a lateral model, a closed loop of one whose feedback acts on relative motions only,
or a consist (:func:`curving_basis` says why it refuses other kinds: a vertical model has no
lateral geometry, a first-order-only model no stiffness, a loop on absolute motion no steady
state in a curve).

A consist running at constant speed ``V`` on a curve of constant radius ``R`` and cant ``h``
settles, in the linear model, into an equilibrium ``q`` relative to the track: every body's
lateral displacement relative to the track centreline under its reference point, and its yaw
relative to the local track tangent. It solves

    K q = kappa F_kappa + kappa V F_damp + kappa V^2 F_gyro + a F_acc

with the lateral model's own stiffness ``K`` (suspension, creep "stiffness", gravitational
stiffness) and a right-hand side that is the *same* assembled model evaluated on the rigid
motion that follows the curve (``kappa = 1/R`` signed, positive for a curve to the left, +y):
``f = E w_c + D(V) w_c' - M q_c'' - C(V) q_c' - K q_c``, where ``q_c`` puts every body on the
curve (lateral ``kappa d^2/2``, yaw ``kappa d`` at a distance ``d`` along the track) and
``w_c`` is the curved track under every wheelset. Written element by element, this is the
rolling-radius difference a wheelset needs to roll radially (the longitudinal creep of the
yaw rate ``kappa V``, ``-2 a^2 f33 kappa``), the spin creepage ``kappa``, the offsets the
curve imposes on every element (bodies as chords, trucks at the joints, car-to-truck yaw
geometry, primary yaw ``kappa d`` between wheelsets and truck, couplers) and the unbalanced
lateral acceleration ``a = V^2/R - g h / cant_base`` on every mass. Each row is evaluated in
the tangent frame at its own coordinate, so a 200-car train (4 km of curve) loses no digits.

Damper forces vanish in steady state (every deflection is constant), so yaw dampers do
nothing here: the damper terms (``F_damp``) are computed and are zero to round-off.

Sign conventions: x forward, y left, z up; ``direction="left"`` curves to +y. Per wheelset,
``y_rel`` is in the model frame (+y left) and ``y_outward`` toward the outer rail;
``attack_angle`` is positive when the wheelset's front points toward the outer rail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .results import CurvingResult, ElementCurving, FlangeLimit, WheelsetCurving

__all__ = ["CurvingError", "G", "CANT_MAX_M", "CANT_DEFICIENCY_MAX_M", "MIN_RADIUS_M",
           "CurvingBasis", "curving_basis", "WheelsetCurving", "ElementCurving",
           "CurvingResult", "curve", "FlangeLimit", "min_radius_no_flange",
           "cant_deficiency", "prudhomme_limit", "check_curve"]

#: Gravitational acceleration (m/s²).
G = 9.81

#: Largest cant accepted (m): EN 13803 allows 160-180 mm on ballasted, up to 200 mm on slab
#: track for passenger lines; more is not built.
CANT_MAX_M = 0.20

#: Largest magnitude of cant deficiency (or excess) accepted (m): 300 mm is the range of
#: tilting trains (EN 13803 / TSI); beyond it the small-angle in-plane acceleration
#: ``g h_d / cant_base`` is no longer a fair linearisation and no line runs so.
CANT_DEFICIENCY_MAX_M = 0.30

#: Smallest radius accepted (m): the model's bodies are chords of small angle (a 21.6 m car on
#: 50 m is 0.43 rad), and no running line is tighter (EN 13803: 150 m; depots ~80 m).
MIN_RADIUS_M = 50.0


class CurvingError(ValueError):
    """Bad curving input: a radius, speed, cant or combination that cannot be solved."""


def prudhomme_limit(axle_load_n: float) -> float:
    """Prud'homme limit of the track-shifting force, ``10 + P/3`` kN (P the axle load, kN).

    Parameters
    ----------
    axle_load_n : float
        Static axle load (N).

    Returns
    -------
    float
        The limit (N).
    """
    return 1e3 * (10.0 + axle_load_n / 3e3)


def cant_deficiency(radius_m: float, speed: float, cant_m: float, cant_base: float = 1.5
                    ) -> float:
    """Cant deficiency ``cant_base V^2 / (g R) - h`` (m).

    Parameters
    ----------
    radius_m : float
        Curve radius (m), > 0.
    speed : float
        Speed (m/s).
    cant_m : float
        Cant (m).
    cant_base : float
        Rail-centre distance of the cant (m), default 1.5.

    Returns
    -------
    float
        m; negative for a cant excess.
    """
    return cant_base * speed ** 2 / (G * radius_m) - cant_m


# --------------------------------------------------------------------------- unit solutions
def _curvable(model_or_consist):
    """``(model, lateral)``: the model whose steady state is solved and the lateral model whose
    geometry (wheelset positions, each wheelset's contact values, body and suspension rows)
    is read; the same for a lateral model, the open loop for a closed loop."""
    from ..consist import Consist
    from ..models.factory import ModelPoint
    from ..models.feedback import ClosedLoopLateral
    from ..models.lateral import LateralModel

    m = model_or_consist
    if isinstance(m, Consist):
        m = ModelPoint.of(m).model()
    if isinstance(m, LateralModel):
        return m, m
    if isinstance(m, ClosedLoopLateral) and isinstance(m.model, LateralModel):
        _check_relative_feedback(m)
        return m, m.model
    raise TypeError(_refusal(m))


def _refusal(model) -> str:
    """Why curving cannot take ``model`` (one line): what it needs, and what to give."""
    from ..models.base import FirstOrderModel, SecondOrderModel

    kind = getattr(model, "kind", None)
    name = type(model).__name__
    if kind == "vertical":
        return (f"curving needs a lateral model (wheelset positions, each wheelset's conicity "
                f"and the lateral stiffness K of K q = f); a vertical model ({name}) has none: "
                "curve the consist's lateral model (articss.lateral_model)")
    if isinstance(model, FirstOrderModel) and not isinstance(model, SecondOrderModel):
        inner = " (its .model)" if getattr(model, "model", None) is not None else ""
        return (f"curving solves the steady state K q = f of a second-order lateral model; "
                f"{name} (kind {kind!r}) is known by its first-order form A(V) only (no "
                f"stiffness K): curve its open-loop lateral model{inner}")
    return ("curving needs a Consist, a lateral model (articss.lateral_model) or a closed loop "
            f"of one under relative feedback (articss.design.closed_loop), got {name}")


def _rigid_motions(model) -> np.ndarray:
    """Rigid lateral translation and rigid yaw rotation of the whole consist (rows)."""
    s, kinds, _, _ = _geometry(model)
    return np.vstack([(kinds == 0).astype(float), np.where(kinds == 0, s, (kinds == 1) * 1.0)])


def _check_relative_feedback(loop) -> None:
    """A closed loop has a steady curving state only if its feedback acts on relative motion:
    a curve turns the whole consist, which absolute positions and rates grow with."""
    n = loop.n_dof
    _, B = loop.model.force_inputs()
    F = np.asarray(B) @ np.asarray(loop.gain)
    rigid = _rigid_motions(loop.model)
    for part in (F[:, :n], F[:, n:]):
        scale = np.linalg.norm(part) * np.linalg.norm(rigid, axis=1)
        if np.any(np.linalg.norm(part @ rigid.T, axis=0) > 1e-9 * scale):
            raise CurvingError(
                "curving: the closed loop's gain does not vanish on a rigid translation or "
                "rotation of the consist (it feeds back absolute positions or rates, as an "
                "LQR state feedback does), and a curve turns the whole consist, so the loop "
                "has no steady curving state in this linear model; curve its open-loop model "
                "(loop.model), or close the loop on relative motions (suspension deflections)")


def _geometry(model):
    """Forward position (m) and kind (0 lateral, 1 yaw, 2 roll) of coordinates and track
    columns: the curve's rigid motion is ``kappa d^2/2`` (lateral), ``kappa d`` (yaw)."""
    c = model.consist
    x = np.asarray(model.dof_positions(), dtype=float)
    ws_x = {}
    for t in c.trucks:
        for k, xx in zip((1, 2), t.wheelset_x, strict=True):
            ws_x[f"{t.name}.ws{k}"] = xx
    kinds = np.empty(model.n_dof, dtype=int)
    for i, lab in enumerate(model.dof_labels):
        stem, _, last = lab.rpartition(".")
        if stem in ws_x:
            x[i] = ws_x[stem]
        kinds[i] = {"y": 0, "yaw": 1, "roll": 2}[last]
    wx = np.array([xx for t in c.trucks for xx in t.wheelset_x])
    tr = model.track_inputs()
    n_ws = tr.n_wheelsets
    x_tr = np.concatenate([wx, wx])
    k_tr = np.array([0] * n_ws + [2] * n_ws)  # alignment follows the curve; cross-level 0
    # forward distance s = -x (consist positions run rearward)
    return -x, kinds, -x_tr, k_tr


def _rigid(kinds, d, order):
    """Unit-curvature rigid motion at forward distance ``d`` (order 0) and its rate per unit
    speed (order 1)."""
    if order == 0:
        return np.where(kinds == 0, 0.5 * d * d, np.where(kinds == 1, d, 0.0))
    return np.where(kinds == 0, d, np.where(kinds == 1, 1.0, 0.0))


def _apply(X, s_rows, s_cols, k_cols, order) -> np.ndarray:
    """``sum_j X_ij g(s_j - s_i)``: each row in the tangent frame at its own coordinate."""
    if X is None:
        return np.zeros(len(s_rows))
    coo = sp.coo_matrix(X)
    d = s_cols[coo.col] - s_rows[coo.row]
    vals = coo.data * _rigid(k_cols[coo.col], d, order)
    return np.bincount(coo.row, vals, minlength=len(s_rows))


@dataclass(frozen=True)
class CurvingBasis:
    """The lateral model's steady curving response to unit forcings (one LU of ``K``).

    Every curve is a linear combination ``kappa q_kappa + kappa V q_damp + kappa V^2 q_gyro
    + a q_acc`` (``kappa`` signed curvature 1/m, ``a`` signed in-plane lateral acceleration
    m/s², toward +y), so sweeps cost no further solve.

    Attributes
    ----------
    model : LateralModel or ClosedLoopLateral
        The model whose steady state is solved (a closed loop's stiffness includes its
        position feedback).
    s, kinds : numpy.ndarray
        Forward position (m) and kind (0 lateral, 1 yaw, 2 roll) of each coordinate.
    s_track, kinds_track : numpy.ndarray
        The same for the per-wheelset track inputs.
    forcing : dict of str -> numpy.ndarray
        ``"kappa"`` (N per 1/m), ``"damp"`` (per m/s·1/m), ``"gyro"``, ``"acc"`` (N per m/s²).
    solution : dict of str -> numpy.ndarray
        ``K^-1`` times each forcing.
    lateral : LateralModel
        The lateral model whose geometry and elements the results are read from: ``model``
        itself, or a closed loop's open loop (default ``model``).
    """

    model: object = field(repr=False)
    s: np.ndarray = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    s_track: np.ndarray = field(repr=False)
    kinds_track: np.ndarray = field(repr=False)
    forcing: dict = field(repr=False)
    solution: dict = field(repr=False)
    lateral: object = field(default=None, repr=False)

    def __post_init__(self):
        if self.lateral is None:
            object.__setattr__(self, "lateral", self.model)

    def q(self, kappa: float, accel: float, speed: float | None = None) -> np.ndarray:
        """Relative coordinates of a curve.

        Parameters
        ----------
        kappa : float
            Signed curvature (1/m), positive to the left.
        accel : float
            Signed in-plane lateral acceleration (m/s², +y).
        speed : float, optional
            m/s: adds the speed-proportional terms (zero dampers, gyroscopic).

        Returns
        -------
        numpy.ndarray
            m and rad per coordinate.
        """
        sol = self.solution
        q = kappa * sol["kappa"] + accel * sol["acc"]
        if speed is not None:
            q = q + kappa * speed * sol["damp"] + kappa * speed ** 2 * sol["gyro"]
        return q

    def row_value(self, row: dict, origin: float, q: np.ndarray, kappa: float) -> float:
        """A displacement row of the model (``{index: coef}``, track columns at ``>= n``)
        evaluated on the curve in the tangent frame at ``origin`` (forward m).

        Parameters
        ----------
        row : dict
            Row as :meth:`articss.models.lateral.LateralModel.body_rows` gives them.
        origin : float
            Forward position (m) of the frame.
        q : numpy.ndarray
            Relative coordinates (:meth:`q`).
        kappa : float
            Signed curvature (1/m).

        Returns
        -------
        float
        """
        n = len(q)
        out = 0.0
        for i, c in row.items():
            if i < n:
                g = _rigid(self.kinds[i:i + 1], np.array([self.s[i] - origin]), 0)[0]
                out += c * (q[i] + kappa * g)
            else:
                j = i - n
                g = _rigid(self.kinds_track[j:j + 1], np.array([self.s_track[j] - origin]), 0)
                out += c * kappa * g[0]
        return float(out)


def _roll_inertia_load(model, lat: np.ndarray) -> np.ndarray:
    """The wheelsets' roll-inertia part of ``M @ lat``, to be taken back out of the in-plane
    load: with ``gyroscopic="complete"`` the mass matrix carries ``I_wx (Gamma/a)^2`` on every
    ``y_w`` (the wheelset's roll relative to the track), which is constant in steady curving
    and so carries no load (found by the independent model of
    tests/curving/test_independent_vehicle.py: 1.82 kg per wheelset, 8.5e-5 of a vehicle)."""
    n = model.n_dof
    out = np.zeros(n)
    if model.options.gyroscopic != "complete":
        return out
    trucks = {t.number: t for t in model.consist.trucks}
    for (number, _k), wb in model.body_rows()["wheelsets"].items():
        J = np.zeros(n)
        for i, c in wb.roll.items():
            if i < n:
                J[i] = c
        out += trucks[number].values["i_wx"] * J * (J @ lat)
    return out


def curving_basis(model_or_consist) -> CurvingBasis:
    """Factor ``K`` once and solve the four unit curving forcings.

    Parameters
    ----------
    model_or_consist : LateralModel, ClosedLoopLateral or Consist
        A lateral model; a closed loop of one (:func:`articss.design.closed_loop`) whose
        feedback acts on relative motions only (its gain vanishes on rigid translation and
        rotation of the consist: feedback of absolute motion has no steady curving state);
        or a consist, assembled with the default options
        (:class:`articss.models.factory.ModelPoint`).

    Returns
    -------
    CurvingBasis

    Raises
    ------
    TypeError
        Any other kind of model (a vertical model, a first-order-only model such as an
        output-feedback loop or a speed family), with what curving needs and why.
    CurvingError
        When ``K`` is singular (a body without lateral or yaw restraint), or a closed loop
        feeds back absolute motion.
    """
    import scipy.sparse.linalg as spla

    model, lateral = _curvable(model_or_consist)
    s, kinds, s_tr, k_tr = _geometry(lateral)
    mats = model.sparse_matrices()
    tr = lateral.track_inputs()
    E = sp.csr_matrix(tr.E)
    D0 = sp.csr_matrix(tr.D)
    D1 = None if tr.D1 is None else sp.csr_matrix(tr.D1)
    D2 = None if tr.D2 is None else sp.csr_matrix(tr.D2)
    lat = (kinds == 0).astype(float)
    forcing = {
        "kappa": (-_apply(mats["K0"], s, s, kinds, 0) - _apply(mats["C1"], s, s, kinds, 1)
                  + _apply(E, s, s_tr, k_tr, 0) + _apply(D1, s, s_tr, k_tr, 1)),
        "damp": -_apply(mats["C0"], s, s, kinds, 1) + _apply(D0, s, s_tr, k_tr, 1),
        "gyro": -_apply(mats["C2"], s, s, kinds, 1) + _apply(D2, s, s_tr, k_tr, 1),
        "acc": -(mats["M"] @ lat) + _roll_inertia_load(lateral, lat),
    }
    K = sp.csc_matrix(mats["K0"])
    try:
        lu = spla.splu(K)
    except RuntimeError as exc:
        raise CurvingError(f"the stiffness matrix is singular ({exc}): some body has no "
                           "lateral or yaw restraint, so no steady curving state exists") \
            from None
    solution = {k: lu.solve(v) for k, v in forcing.items()}
    if not all(np.all(np.isfinite(v)) for v in solution.values()):
        raise CurvingError("the stiffness matrix is singular: no steady curving state exists")
    return CurvingBasis(model, s, kinds, s_tr, k_tr, forcing, solution, lateral)


# --------------------------------------------------------------------------- inputs
def _radius(radius_m) -> float:
    try:
        r = float(radius_m)
    except (TypeError, ValueError):
        raise CurvingError(f"radius must be a number (m), got {radius_m!r}") from None
    if isinstance(radius_m, bool) or not math.isfinite(r) or r <= 0:
        raise CurvingError(f"radius must be finite and > 0 m, got {radius_m!r}")
    if r < MIN_RADIUS_M:
        raise CurvingError(f"radius {r:g} m is below {MIN_RADIUS_M:g} m: the linear chord "
                           "geometry does not hold and no running line is that tight")
    return r


def _finite(x, name: str) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise CurvingError(f"{name} must be a number, got {x!r}") from None
    if isinstance(x, bool) or not math.isfinite(v):
        raise CurvingError(f"{name} must be a finite number, got {x!r}")
    return v


def _resolve_cant(radius, speed, cant_m, cant_deficiency_m, cant_base):
    """(speed or None, cant or None, cant deficiency) from one of the two input pairs."""
    if speed is not None:
        speed = _finite(speed, "speed (m/s)")
        if speed <= 0:
            raise CurvingError(f"speed must be > 0 m/s, got {speed:g}")
    if cant_m is not None:
        cant_m = _finite(cant_m, "cant (m)")
        if not 0.0 <= cant_m <= CANT_MAX_M:
            raise CurvingError(f"cant must be in [0, {1e3 * CANT_MAX_M:g}] mm, got "
                               f"{1e3 * cant_m:g} mm")
    if cant_deficiency_m is not None:
        if cant_m is not None:
            raise CurvingError("give either cant_deficiency_m or speed with cant_m, not both")
        hd = _finite(cant_deficiency_m, "cant deficiency (m)")
    elif cant_m is not None and speed is not None:
        hd = cant_deficiency(radius, speed, cant_m, cant_base) if radius else None
    else:
        raise CurvingError("give cant_deficiency_m, or speed together with cant_m")
    if hd is not None and abs(hd) > CANT_DEFICIENCY_MAX_M + 1e-12:
        raise CurvingError(f"cant deficiency {1e3 * hd:.0f} mm is beyond +-"
                           f"{1e3 * CANT_DEFICIENCY_MAX_M:.0f} mm (the range of tilting "
                           "trains); the linear in-plane acceleration does not hold")
    return speed, cant_m, hd


def check_curve(radius_m, *, speed=None, cant_m=None, cant_deficiency_m=None,
                cant_base: float = 1.5) -> tuple[float, float | None, float | None, float]:
    """Validate a curve as :func:`curve` does, without assembling anything.

    Parameters
    ----------
    radius_m : float
        Curve radius (m).
    speed : float, optional
        m/s.
    cant_m, cant_deficiency_m : float, optional
        Cant and cant deficiency (m): give the cant deficiency, or the speed and the cant.
    cant_base : float
        Distance between the rail contact points the cant is measured over (m).

    Returns
    -------
    tuple
        ``(radius_m, speed, cant_m, cant_deficiency_m)``, SI.

    Raises
    ------
    CurvingError
        As :func:`curve`.
    """
    r = _radius(radius_m)
    speed, cant_m, hd = _resolve_cant(r, speed, cant_m, cant_deficiency_m, cant_base)
    return r, speed, cant_m, float(hd)


def _sign(direction: str) -> float:
    if direction not in ("left", "right"):
        raise CurvingError(f"direction must be 'left' or 'right', got {direction!r}")
    return 1.0 if direction == "left" else -1.0


# --------------------------------------------------------------------------- the solve
def curve(model_or_consist, radius_m, *, speed=None, cant_m=None, cant_deficiency_m=None,
          direction: str = "left", basis: CurvingBasis | None = None) -> CurvingResult:
    """Steady-state linear curving of a consist on a curve of constant radius.

    Give the cant deficiency, or the speed and the cant (the deficiency then follows,
    :func:`cant_deficiency`). Creep forces follow creepages, so the steady state depends on
    speed only through the cant deficiency and, with the default ``gyroscopic="complete"``,
    the spinning wheelset's roll moment ``I_wy (V/r0)(V/R)`` (mapped to ``y_w`` by
    ``Gamma/a``): that term is added when ``speed`` is given and left out, with a note in
    the result, when only the cant deficiency is (it is below 1 % of the offsets at 80 m/s on
    3 km; docs/curving.md).

    Parameters
    ----------
    model_or_consist : LateralModel, ClosedLoopLateral or Consist
        Any lateral consist (Model I/II, mixed); a consist is assembled with default options;
        a closed loop under relative feedback, as :func:`curving_basis`.
    radius_m : float
        Curve radius (m), >= :data:`MIN_RADIUS_M`.
    speed : float, optional
        m/s, > 0.
    cant_m : float, optional
        Cant (m), in ``[0, CANT_MAX_M]``; needs ``speed``.
    cant_deficiency_m : float, optional
        Cant deficiency (m), ``|h_d| <= CANT_DEFICIENCY_MAX_M``; negative for an excess.
    direction : {"left", "right"}
        Curve toward +y (left) or -y.
    basis : CurvingBasis, optional
        A factorisation of the same model (:func:`curving_basis`), for many curves.

    Returns
    -------
    CurvingResult
        Flagged ``linear_valid=False`` when any wheelset passes the flange clearance.

    Raises
    ------
    CurvingError
        Bad radius, speed, cant or cant deficiency; neither or both input pairs.
    """
    r = _radius(radius_m)
    sgn = _sign(direction)
    basis = basis or curving_basis(model_or_consist)
    model = basis.lateral
    p = model.consist.params
    speed, cant_m, hd = _resolve_cant(r, speed, cant_m, cant_deficiency_m, p["cant_base"])
    a_out = G * hd / p["cant_base"]
    kappa, accel = sgn / r, sgn * a_out
    q = basis.q(kappa, accel, speed)
    clearance = float(p["flange_clearance"])
    wheelsets = _wheelsets(basis, q, kappa, clearance)
    elements = _elements(basis, q, kappa)
    notes = []
    if speed is None:
        notes.append("speed not given: speed-proportional terms left out (zero for dampers; "
                     "the complete gyroscopic option's roll moment)")
    if basis.model is not basis.lateral:
        notes.append(_feedback_note(basis, q, kappa))
    if any(w.flange_contact for w in wheelsets):
        worst = max(wheelsets, key=lambda w: abs(w.y_rel))
        notes.append(f"flange contact: {worst.name} at {1e3 * abs(worst.y_rel):.2f} mm > "
                     f"{1e3 * clearance:.2f} mm; the linear result is invalid")
    return CurvingResult(r, direction, speed, cant_m, float(hd), float(a_out), clearance,
                         tuple(wheelsets), tuple(elements), q, model.dof_labels, tuple(notes))


def _feedback_note(basis, q, kappa) -> str:
    """The steady actuator torques of a closed loop: its gain on the coordinates relative to
    the curve (the rigid curve motion adds nothing: the gain vanishes on rigid motion, and
    every relative rate is zero in steady state)."""
    loop = basis.model
    names, _ = basis.lateral.force_inputs()
    u = -np.asarray(loop.gain)[:, :loop.n_dof] @ (q + kappa * _rigid(basis.kinds, basis.s, 0))
    k = int(np.argmax(np.abs(u))) if u.size else None
    worst = "" if k is None else f" (largest |u| {abs(u[k]):.4g} N m, {names[k]})"
    return ("closed loop: its feedback acts in the equilibrium" + worst + "; the elements "
            "list the passive suspension only")


def _wheelsets(basis, q, kappa, clearance) -> list:
    from ..models.assembly import combine

    model = basis.lateral
    parts = model.body_rows()
    index = {lab: i for i, lab in enumerate(model.dof_labels)}
    sgn = 1.0 if kappa > 0 else -1.0
    x0 = model.consist.trucks[0].wheelset_x[0]
    out = []
    for t in model.consist.trucks:
        v = t.values
        a, r0, lam, dlt, gam = v["a"], v["r0"], v["conicity"], v["delta"], v["gamma"]
        w = v["w_app"]
        for k, xw in zip((1, 2), t.wheelset_x, strict=True):
            y = float(q[index[f"{t.name}.ws{k}.y"]])
            psi = float(q[index[f"{t.name}.ws{k}.yaw"]])
            # creepages in the rail frame (docs/curving.md): the wheelset yaws at kappa V
            xi_l = -(a * kappa + lam * y / r0)
            xi_r = -xi_l
            xi_y = -psi
            xi_sp = kappa - dlt * y / (a * r0)
            fx = (-v["f33"] * xi_l, -v["f33"] * xi_r)
            fy_wheel = -v["f11"] * xi_y - v["f12"] * xi_sp
            fy = 2 * fy_wheel
            rail = fy - w * (dlt + gam) / a * y
            # The kinematic roll gamma y / a is imposed by the rails: with wheelset_roll=
            # "consistent" the primary roll moment reaches the track as a lateral force too.
            roll_reaction = 0.0
            if model.options.wheelset_roll == "consistent":
                wb, tb = parts["wheelsets"][(t.number, k)], parts["trucks"][t.number]
                d_roll = basis.row_value(combine((1.0, wb.roll), (-1.0, tb.roll)), -xw, q,
                                         kappa)
                roll_reaction = -2 * v["k_pz"] * v["b"] ** 2 * d_roll * gam / a
            wear = sum(abs(f * xi) for f, xi in zip(fx, (xi_l, xi_r), strict=True))
            wear += 2 * abs(fy_wheel * xi_y)
            ratio = max(math.hypot(fx[0], fy_wheel), math.hypot(fx[1], fy_wheel)) / w \
                if w > 0 else math.inf
            axle = 2 * w
            out.append(WheelsetCurving(
                f"{t.name}.ws{k}", float(xw - x0), y, -sgn * y, psi, -sgn * psi,
                bool(abs(y) > clearance), (xi_l, xi_r), xi_y, xi_sp, fx, fy, rail,
                -(rail + roll_reaction),
                wear, axle, prudhomme_limit(axle), ratio))
    return out


def _elements(basis, q, kappa) -> list:
    """Primary, secondary, inter-car and coupler springs, and body poses, each evaluated in
    the tangent frame at its own place."""
    from ..consist import end_offset
    from ..models.assembly import combine

    model = basis.lateral
    c = model.consist
    parts = model.body_rows()
    trucks, wheelsets, cars = parts["trucks"], parts["wheelsets"], parts["cars"]
    val = basis.row_value
    suspension = model.suspension_rows()
    out = []
    for t in c.trucks:
        v = t.values
        o = -t.x
        tb = trucks[t.number]
        for k, xw in ((1, v["d_f"]), (2, -v["d_r"])):
            wb = wheelsets[(t.number, k)]
            lat = val(combine((1.0, tb.point(xw, v["h4"])), (-1.0, wb.y)), o, q, kappa)
            yaw = val(combine((1.0, wb.yaw), (-1.0, tb.yaw)), o, q, kappa)
            out.append(ElementCurving(f"{t.name}.primary_lateral_ws{k}", "primary", lat, "m",
                                      2 * v["k_py"] * lat))
            out.append(ElementCurving(f"{t.name}.primary_yaw_ws{k}", "primary", yaw, "rad",
                                      2 * v["k_px"] * v["b"] ** 2 * yaw))
            roll = val(combine((1.0, wb.roll), (-1.0, tb.roll)), o, q, kappa)
            out.append(ElementCurving(f"{t.name}.primary_roll_ws{k}", "primary", roll, "rad",
                                      2 * v["k_pz"] * v["b"] ** 2 * roll))
        rec = suspension[t.number]
        row, k_y, _ = rec["lateral"]
        d = val(row, o, q, kappa)
        out.append(ElementCurving(f"{t.name}.lateral", "secondary", d, "m", k_y * d))
        if t.joint is not None:
            out.append(ElementCurving(f"joint{t.joint}.lateral", "secondary", d, "m", k_y * d))
        for side, yrow, k_z, _c in rec["yaw"]:
            d = val(yrow, o, q, kappa)
            out.append(ElementCurving(f"{t.name}.yaw_{side}", "secondary", d, "rad", k_z * d))
    for j in c.joints:
        if j.front_car is None or j.rear_car is None:
            continue
        cv = c.car(j.rear_car).values
        d = val(combine((1.0, cars[j.front_car].yaw), (-1.0, cars[j.rear_car].yaw)), -j.x, q,
                kappa)
        out.append(ElementCurving(f"{j.name}.inter_car_yaw", "inter-car", d, "rad",
                                  cv["k_cz"] * d))
    for n, cp in enumerate(c.couplers, start=1):
        front, rear = c.car(cp.front_car), c.car(cp.rear_car)
        fb, rb = cars[front.number], cars[rear.number]
        lat = combine((1.0, fb.point(-end_offset(front, "rear", c.params))),
                      (-1.0, rb.point(end_offset(rear, "front", c.params))))
        d = val(lat, -cp.x, q, kappa)
        out.append(ElementCurving(f"coupler{n}.lateral", "coupler", d, "m", cp.values["k_y"] * d))
        d = val(combine((1.0, fb.yaw), (-1.0, rb.yaw)), -cp.x, q, kappa)
        out.append(ElementCurving(f"coupler{n}.yaw", "coupler", d, "rad",
                                  cp.values["k_yaw"] * d))
    for car in c.cars:
        cb = cars[car.number]
        o = -car.x_cg
        out.append(ElementCurving(f"{car.name}.pose_y", "body", val(cb.y, o, q, kappa), "m",
                                  0.0))
        out.append(ElementCurving(f"{car.name}.pose_yaw", "body", val(cb.yaw, o, q, kappa),
                                  "rad", 0.0))
    return out


# --------------------------------------------------------------------------- flange limit
def min_radius_no_flange(model_or_consist, *, cant_deficiency_m=None, speed=None, cant_m=None,
                         direction: str = "left", basis: CurvingBasis | None = None
                         ) -> FlangeLimit:
    """Smallest curve radius at which no wheelset passes the flange clearance.

    Closed form from the unit solutions: every ``y_rel`` is ``u A_i + B_i`` in the curvature
    ``u = 1/R``, at fixed cant deficiency (``B_i`` its part) and at fixed speed and cant
    alike (the cant deficiency is then linear in ``u``). No root finding is needed.

    Parameters
    ----------
    model_or_consist : LateralModel, ClosedLoopLateral or Consist
        As :func:`curving_basis`.
    cant_deficiency_m : float, optional
        Fixed cant deficiency (m).
    speed : float, optional
        m/s; with ``cant_m`` the cant deficiency varies with the radius.
    cant_m : float, optional
        Cant (m), with ``speed``.
    direction : {"left", "right"}
        Curve direction (the limit is the same for a symmetric consist).
    basis : CurvingBasis, optional
        Reused factorisation.

    Returns
    -------
    FlangeLimit
        ``radius_m`` may lie below :data:`MIN_RADIUS_M` (outside the range :func:`curve`
        accepts): it is then the linear extrapolation, and the limit is not binding.

    Raises
    ------
    CurvingError
        Neither or both input pairs, or bad values.
    """
    sgn = _sign(direction)
    basis = basis or curving_basis(model_or_consist)
    p = basis.lateral.consist.params
    speed, cant_m, hd = _resolve_cant(None, speed, cant_m, cant_deficiency_m, p["cant_base"])
    cb = p["cant_base"]
    clearance = float(p["flange_clearance"])
    sol = basis.solution
    v = 0.0 if speed is None else speed
    # y (model frame) = sgn [u (s_k + V s_d + V^2 s_g + c_a V^2 s_a) + a0 s_a]
    if hd is not None:
        A = sol["kappa"] + v * sol["damp"] + v * v * sol["gyro"]
        B = (G * hd / cb) * sol["acc"]
    else:
        A = sol["kappa"] + v * sol["damp"] + v * v * (sol["gyro"] + sol["acc"])
        B = -(G * cant_m / cb) * sol["acc"]
    index = {lab: i for i, lab in enumerate(basis.lateral.dof_labels)}
    idx = [index[f"{t.name}.ws{k}.y"] for t in basis.lateral.consist.trucks for k in (1, 2)]
    names = [f"{t.name}.ws{k}" for t in basis.lateral.consist.trucks for k in (1, 2)]
    lo, hi, first = 0.0, math.inf, None
    for name, i in zip(names, idx, strict=True):
        a_i, b_i = sgn * A[i], sgn * B[i]
        if abs(a_i) < 1e-300:
            if abs(b_i) > clearance:
                return FlangeLimit(None, name, hd, speed, cant_m)
            continue
        u1, u2 = sorted(((-clearance - b_i) / a_i, (clearance - b_i) / a_i))
        lo = max(lo, u1)
        if u2 < hi:
            hi, first = u2, name
    if hi <= lo or hi <= 0:
        return FlangeLimit(None, first, hd, speed, cant_m)
    radius = 1.0 / hi
    hd_at = hd if hd is not None else cant_deficiency(radius, speed, cant_m, cb)
    upper = 1.0 / lo if lo > 0 else None
    return FlangeLimit(float(radius), first, float(hd_at), speed, cant_m,
                       None if upper is None else float(upper))
