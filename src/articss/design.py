"""Control design on the exported consists: damper optimisation, active yaw LQR, H2 ride.

Everything here reuses python-control where it has the function (``lqr``, ``h2syn``,
``interconnect``, ``norm``) and scipy for the scalar optimisations; articss only supplies the
plants, the speed dependence and the checks python-control leaves out.

Lateral
    :func:`optimal_yaw_damping` (passive car-to-truck yaw damping that maximises the critical
    speed), :func:`lqr_yaw_control` (state feedback through the ``truckK.yaw_actuator``
    torques, designed at one speed, evaluated at every speed through :func:`closed_loop`).
Vertical
    :func:`ride_h2` (RMS as an H2 norm of track filter x Padé consist x ISO weighting, built
    with ``control.interconnect`` so signal names survive), :func:`optimal_secondary_damping`,
    :func:`skyhook_suspension` and :func:`h2_suspension` (force actuators between each joint
    and the truck under it).

Units: SI inside (m/s, N, N m, N s/m); ``_kmh`` arguments and attributes are km/h.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize_scalar

from .consist import Consist, articulated
from .stability import KMH, FirstOrder, critical_speed, first_order

__all__ = [
    "DesignError",
    "DampingOptimum",
    "optimal_yaw_damping",
    "yaw_damping_sweep",
    "ClosedLoopLateral",
    "closed_loop",
    "LQRDesign",
    "lqr_yaw_control",
    "RideH2",
    "ride_system",
    "ride_h2",
    "h2_norm",
    "optimal_secondary_damping",
    "actuated_plant",
    "SuspensionResult",
    "passive_suspension",
    "skyhook_suspension",
    "h2_suspension",
]


class DesignError(ValueError):
    """A design computation cannot give a meaningful number (infinite norm, unstable loop...)."""


def _signal(label: str) -> str:
    # python-control 0.10.2 rejects '.' in signal names (reserved for sys.signal in
    # interconnect), so articss labels are exported with '_' (as articss.vertical does).
    return label.replace(".", "_")


def _rebuild(consist: Consist, **overrides) -> Consist:
    """The same articulated consist with parameter overrides (Model I/II only)."""
    if consist.model not in ("I", "II"):
        raise ValueError("parameter redesign needs an articulated consist (articulated(n)); "
                         f"got a {consist.model!r} consist")
    return articulated(consist.n_articulated, consist.model, consist.params.replace(**overrides))


# ============================================================================ lateral: passive
def _yaw_overrides(c_jt: float, include_end: bool) -> dict:
    # c_jtm and c_jtf move together; c_yaw_end inherits from c_jtm only while it is not set
    # explicitly, so set it explicitly (include_end=True) or pin it at its current value.
    out = {"c_jtm": float(c_jt), "c_jtf": float(c_jt)}
    if include_end:
        out["c_yaw_end"] = float(c_jt)
    return out


def _critical_kmh(consist: Consist, vmin_kmh: float, vmax_kmh: float) -> float:
    from .lateral import lateral_model

    res = critical_speed(lateral_model(consist), vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    # Stable throughout: the search range is a lower bound; use it so the optimiser still
    # sees a finite, monotone objective.
    return vmax_kmh if res.speed_kmh is None else float(res.speed_kmh)


def _pinned_end(consist: Consist, include_end: bool) -> dict:
    if include_end:
        return {}
    return {"c_yaw_end": float(consist.params["c_yaw_end"])}


def yaw_damping_sweep(consist: Consist, values, include_end: bool = True, vmin_kmh: float = 100.0,
                      vmax_kmh: float = 600.0, n_jobs: int | None = None) -> np.ndarray:
    """Critical speed over a sweep of the car-to-truck yaw damping (in parallel, joblib).

    Parameters
    ----------
    consist : Consist
        Articulated consist (its parameter set is the base).
    values : array_like
        Yaw damping values ``c_jtm = c_jtf`` (N m s/rad).
    include_end : bool
        Also set the end-truck yaw damping ``c_yaw_end`` (default True; it inherits from
        ``c_jtm`` in the baseline). False pins it at its current value.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).
    n_jobs : int, optional
        joblib workers (default: 2, or 1 for fewer than 4 points).

    Returns
    -------
    numpy.ndarray
        Critical speed (km/h) per value; ``vmax_kmh`` where stable throughout.
    """
    from joblib import Parallel, delayed

    vals = np.asarray(values, dtype=float).ravel()
    pin = _pinned_end(consist, include_end)
    jobs = n_jobs if n_jobs is not None else (1 if vals.size < 4 else 2)
    out = Parallel(n_jobs=jobs)(
        delayed(_critical_kmh)(_rebuild(consist, **{**_yaw_overrides(c, include_end), **pin}),
                               vmin_kmh, vmax_kmh) for c in vals)
    return np.array(out, dtype=float)


@dataclass(frozen=True)
class DampingOptimum:
    """Outcome of a scalar damper optimisation.

    Attributes
    ----------
    parameter : str
        What was varied (e.g. ``"c_jtm=c_jtf=c_yaw_end"``).
    value : float
        Optimal damping (N m s/rad or N s/m).
    objective : float
        Objective at the optimum (critical speed km/h, or RMS m/s²).
    nominal_value, nominal_objective : float
        The consist's own value and its objective.
    bounds : (float, float)
        Search bounds.
    evaluations : int
        Objective evaluations used by the optimiser.
    maximise : bool
        True when the objective is maximised (critical speed).
    unit, objective_unit : str
        Units of ``value`` and ``objective``.
    """

    parameter: str
    value: float
    objective: float
    nominal_value: float
    nominal_objective: float
    bounds: tuple[float, float]
    evaluations: int
    maximise: bool
    unit: str = ""
    objective_unit: str = ""

    @property
    def improvement(self) -> float:
        """Gain over nominal in the objective's unit (positive = better)."""
        d = self.objective - self.nominal_objective
        return d if self.maximise else -d

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
        """
        return {k: getattr(self, k) for k in ("parameter", "value", "objective", "nominal_value",
                                              "nominal_objective", "bounds", "evaluations",
                                              "maximise", "unit", "objective_unit")}


def optimal_yaw_damping(consist: Consist, bounds=(2e4, 2e6), include_end: bool = True,
                        vmin_kmh: float = 100.0, vmax_kmh: float = 600.0,
                        xatol: float = 2e3, log: bool = True) -> DampingOptimum:
    """Car-to-truck yaw damping that maximises the critical speed (report Figure 2-16).

    The male and female joint-to-truck yaw dampers ``c_jtm``, ``c_jtf`` move together, and with
    ``include_end`` the Model II end-truck yaw damper ``c_yaw_end`` too (it inherits from
    ``c_jtm`` unless set). :func:`scipy.optimize.minimize_scalar` (bounded) on ``-V_crit``.

    Parameters
    ----------
    consist : Consist
        Articulated consist; its parameters are the base.
    bounds : (float, float)
        Search interval of the damping (N m s/rad), > 0.
    include_end : bool
        Vary ``c_yaw_end`` too (default True).
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h). A stable-throughout design scores ``vmax_kmh``.
    xatol : float
        Absolute tolerance on the damping (N m s/rad); on a log scale it is converted at the
        optimum's magnitude.
    log : bool
        Search on ``log10(c)`` (default; the optimum spans decades).

    Returns
    -------
    DampingOptimum
        ``value`` in N m s/rad, ``objective`` the critical speed in km/h.
    """
    lo, hi = (float(b) for b in bounds)
    if not (0 < lo < hi) or not np.isfinite(hi):
        raise ValueError(f"bounds must satisfy 0 < lo < hi < inf (N m s/rad), got {bounds!r}")
    pin = _pinned_end(consist, include_end)
    count = [0]

    def vcrit(c):
        count[0] += 1
        return _critical_kmh(_rebuild(consist, **{**_yaw_overrides(c, include_end), **pin}),
                             vmin_kmh, vmax_kmh)

    if log:
        res = minimize_scalar(lambda x: -vcrit(10.0 ** x), bounds=(np.log10(lo), np.log10(hi)),
                              method="bounded",
                              options={"xatol": xatol / (np.log(10) * np.sqrt(lo * hi))})
        c_opt = float(10.0 ** res.x)
    else:
        res = minimize_scalar(lambda x: -vcrit(x), bounds=(lo, hi), method="bounded",
                              options={"xatol": xatol})
        c_opt = float(res.x)
    c_nom = float(consist.params["c_jtm"])
    v_nom = _critical_kmh(consist, vmin_kmh, vmax_kmh)
    name = "c_jtm=c_jtf" + ("=c_yaw_end" if include_end else "")
    return DampingOptimum(name, c_opt, float(-res.fun), c_nom, v_nom, (lo, hi), count[0], True,
                          "N m s/rad", "km/h")


# ============================================================================ lateral: active
def _input_matrix(model) -> np.ndarray:
    n = model.n_dof
    return np.vstack([np.zeros((n, len(model.input_names))), np.linalg.solve(model.M, model.B)])


class ClosedLoopLateral:
    """A lateral model under fixed state feedback ``u = -K x``, usable by every analysis.

    With ``x = [q, q']`` and ``K = [Kp, Kv]`` the loop stays a second-order model in the
    canonical speed form::

        M q'' + (C0 + B Kv + C1/V + C2 V) q' + (K + B Kp) q = 0

    (the feedback does not depend on speed, so it joins the speed-independent terms), and
    :func:`articss.critical_speed`, :func:`articss.modes` and
    :func:`articss.locus.speed_locus` apply unchanged.

    Attributes
    ----------
    model : LateralModel
        The open-loop model.
    gain : numpy.ndarray
        ``(n_inputs, 2 n)`` state-feedback gain (N m per m, rad, m/s, rad/s).
    M, K, C0, C1, C2, B : numpy.ndarray
        Closed-loop second-order matrices (``K``, ``C0`` include the feedback).
    consist, dof_labels, input_names, n_dof
        As the open-loop model.
    name : str
        For plot titles.
    """

    def __init__(self, model, K: np.ndarray, name: str | None = None):
        K = np.asarray(K, dtype=float)
        n = model.n_dof
        if K.shape != (len(model.input_names), 2 * n):
            raise ValueError(f"K must be {(len(model.input_names), 2 * n)}, got {K.shape}")
        self.model = model
        self.gain = K
        self.consist = model.consist
        self.dof_labels = model.dof_labels
        self.input_names = model.input_names
        self.n_dof = n
        self.name = name or f"closed loop, {model.consist.describe()}"
        B = np.asarray(model.B, dtype=float)
        self.B = B
        self.M = np.asarray(model.M)
        self.K = np.asarray(model.K) + B @ K[:, :n]
        self.C0 = np.asarray(model.C0) + B @ K[:, n:]
        self.C1 = np.asarray(model.C1)
        self.C2 = np.asarray(model.C2)
        fo = first_order(model)
        self._fo = FirstOrder(fo.A0 - _input_matrix(model) @ K, fo.A1, fo.A2, fo.labels)

    def first_order(self) -> FirstOrder:
        """Canonical form ``A(V) = A0 + A1/V + A2 V`` of the closed loop.

        Returns
        -------
        FirstOrder
        """
        return self._fo

    def state_matrix(self, speed: float) -> np.ndarray:
        """Closed-loop state matrix at ``speed`` (m/s).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """
        return self._fo.A(float(speed))

    def damping(self, speed: float) -> np.ndarray:
        """Closed-loop damping matrix at ``speed`` (m/s).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """
        v = float(speed)
        return self.C0 + self.C1 / v + self.C2 * v

    def __repr__(self) -> str:
        return f"ClosedLoopLateral({self.consist.describe()})"


def closed_loop(model, K) -> ClosedLoopLateral:
    """Wrap a lateral model and a fixed state-feedback gain ``u = -K x`` as a model.

    Parameters
    ----------
    model : LateralModel
        Open-loop model.
    K : array_like
        ``(n_inputs, 2 n_dof)`` gain (N m per m, rad, m/s, rad/s).

    Returns
    -------
    ClosedLoopLateral
        Accepted by :func:`articss.critical_speed` and :func:`articss.locus.speed_locus`.
    """
    return ClosedLoopLateral(model, K)


@dataclass(frozen=True)
class LQRDesign:
    """An LQR design of the active yaw actuators.

    Attributes
    ----------
    K : numpy.ndarray
        ``(n_actuators, 2 n)`` gain, ``u = -K x`` (N m per state unit).
    S : numpy.ndarray
        Riccati solution at the design speed.
    design_speed : float
        m/s.
    Q, R : numpy.ndarray
        Weights used.
    poles : numpy.ndarray
        Closed-loop eigenvalues at the design speed (1/s).
    closed_loop : ClosedLoopLateral
        The closed-loop "model" for speed analyses.
    passive_critical_kmh, active_critical_kmh : float or None
        Critical speeds (km/h) of the open and closed loop in the searched range; ``None``
        when stable throughout.
    vmax_kmh : float
        Upper end of the search (km/h).
    x0 : numpy.ndarray
        Initial state used for the effort figures.
    effort : float
        ``sqrt(int |u|^2 dt)`` from ``x0`` at the design speed (N m s^0.5), by a Lyapunov
        equation (exact, no simulation).
    cost : float
        LQR cost ``x0' S x0`` (-).
    peak_gain : float
        Largest gain entry (N m per state unit).
    """

    K: np.ndarray = field(repr=False)
    S: np.ndarray = field(repr=False)
    design_speed: float
    Q: np.ndarray = field(repr=False)
    R: np.ndarray = field(repr=False)
    poles: np.ndarray = field(repr=False)
    closed_loop: ClosedLoopLateral = field(repr=False)
    passive_critical_kmh: float | None
    active_critical_kmh: float | None
    vmax_kmh: float
    x0: np.ndarray = field(repr=False)
    effort: float
    cost: float
    peak_gain: float

    @property
    def design_speed_kmh(self) -> float:
        """Design speed (km/h)."""
        return self.design_speed / KMH

    @property
    def gain_kmh(self) -> float:
        """Critical-speed gain over the passive consist (km/h); a lower bound when the closed
        loop is stable up to ``vmax_kmh``."""
        act = self.vmax_kmh if self.active_critical_kmh is None else self.active_critical_kmh
        pas = self.vmax_kmh if self.passive_critical_kmh is None else self.passive_critical_kmh
        return act - pas

    def effort_at(self, speed: float, x0=None) -> float:
        """``sqrt(int |u|^2 dt)`` (N m s^0.5) from ``x0`` with the fixed gain at ``speed``.

        Parameters
        ----------
        speed : float
            m/s.
        x0 : array_like, optional
            Initial state (default :attr:`x0`).

        Returns
        -------
        float
            ``inf`` if the closed loop is unstable at ``speed``.
        """
        A = self.closed_loop.state_matrix(speed)
        if np.linalg.eigvals(A).real.max() >= 0:
            return float("inf")
        x = self.x0 if x0 is None else np.asarray(x0, dtype=float)
        W = sla.solve_continuous_lyapunov(A.T, -(self.K.T @ self.K))
        return float(np.sqrt(max(x @ W @ x, 0.0)))


def default_lqr_weights(model, position_scale: float = 1e-3, torque_scale: float = 100.0):
    """Bryson-rule LQR weights for the lateral model.

    Parameters
    ----------
    model : LateralModel
        The model.
    position_scale : float
        Acceptable displacement, m (and rad for yaw/roll): ``Q = I/scale^2`` on positions,
        0 on velocities.
    torque_scale : float
        Acceptable actuator torque (N m): ``R = I/scale^2``.

    Returns
    -------
    Q, R : numpy.ndarray
    """
    n = model.n_dof
    Q = np.diag(np.r_[np.full(n, 1.0 / position_scale**2), np.zeros(n)])
    R = np.eye(len(model.input_names)) / torque_scale**2
    return Q, R


def _default_x0(model, amplitude: float = 1e-3) -> np.ndarray:
    # A 1 mm lateral offset of every leading wheelset: a hunting-like initial disturbance.
    x0 = np.zeros(2 * model.n_dof)
    for i, lab in enumerate(model.dof_labels):
        if lab.endswith("ws1.y"):
            x0[i] = amplitude
    return x0


def lqr_yaw_control(model, design_speed: float, Q=None, R=None, vmin_kmh: float = 100.0,
                    vmax_kmh: float = 800.0, x0=None) -> LQRDesign:
    """LQR gain for the truck yaw actuators at a design speed, evaluated over speed.

    The plant is the lateral model at ``design_speed`` (inputs ``truckK.yaw_actuator``, N m,
    in parallel with the yaw dampers; all states measured). ``control.lqr`` (slycot) gives
    ``K``; the fixed gain is then applied at every speed, ``A(V) - B K``, and the closed-loop
    critical speed found with :func:`articss.critical_speed` on :func:`closed_loop`.

    Parameters
    ----------
    model : LateralModel
        Open-loop model.
    design_speed : float
        m/s (e.g. ``350/3.6``, above the passive critical speed: LQR stabilises it).
    Q, R : array_like, optional
        State and input weights; default :func:`default_lqr_weights` (1 mm / 1 mrad
        positions, 100 N m torques).
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).
    x0 : array_like, optional
        Initial state for the effort figures (default 1 mm lateral offset of every leading
        wheelset).

    Returns
    -------
    LQRDesign
    """
    v = float(design_speed)
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"design_speed must be finite and > 0 (m/s), got {design_speed!r}")
    Qd, Rd = default_lqr_weights(model)
    Q = Qd if Q is None else np.asarray(Q, dtype=float)
    R = Rd if R is None else np.asarray(R, dtype=float)
    plant = model.state_space(v)  # named: truckK_yaw_actuator inputs, all states out
    K, S, E = control.lqr(plant, Q, R)
    K = np.asarray(K)
    if np.max(np.real(E)) >= 0:
        raise DesignError("LQR closed loop is not stable at the design speed")
    cl = ClosedLoopLateral(model, K, name=f"LQR at {v / KMH:.0f} km/h")
    passive = critical_speed(model, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    active = critical_speed(cl, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    x = _default_x0(model) if x0 is None else np.asarray(x0, dtype=float)
    A = cl.state_matrix(v)
    W = sla.solve_continuous_lyapunov(A.T, -(K.T @ K))
    return LQRDesign(K, np.asarray(S), v, Q, R, np.asarray(E), cl, passive.speed_kmh,
                     active.speed_kmh, float(vmax_kmh), x, float(np.sqrt(max(x @ W @ x, 0.0))),
                     float(x @ S @ x), float(np.abs(K).max()))


# ============================================================================ vertical: H2 ride
def h2_norm(sys, what: str = "system") -> float:
    """``control.norm(sys, 2)`` with the checks python-control leaves to a warning.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    what : str
        Name used in error messages.

    Returns
    -------
    float
        The H2 norm (output units per unit-intensity white noise).

    Raises
    ------
    DesignError
        Direct feedthrough (infinite norm), an unstable or marginally stable system, or a
        non-finite result.
    """
    D = np.asarray(sys.D)
    if np.any(D != 0):
        raise DesignError(f"{what}: direct feedthrough D != 0, the H2 norm is infinite "
                          "(filter the output, e.g. with an ISO weighting)")
    poles = np.linalg.eigvals(np.asarray(sys.A)) if sys.nstates else np.array([])
    if poles.size and poles.real.max() >= -1e-9 * max(1.0, np.abs(poles).max()):
        raise DesignError(f"{what}: pole at Re = {poles.real.max():.3g} 1/s (unstable or on the "
                          "imaginary axis, e.g. an FRA spectrum's pole at s = 0): H2 norm is "
                          "infinite")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        val = float(control.norm(sys, 2))
    if not np.isfinite(val):
        raise DesignError(f"{what}: H2 norm is not finite")
    return val


def _vertical(consist_or_model, options=None):
    from .vertical import VerticalModel, vertical_model

    if isinstance(consist_or_model, VerticalModel):
        return consist_or_model
    if isinstance(consist_or_model, Consist):
        return vertical_model(consist_or_model, **dict(options or {}))
    raise TypeError(f"expected a Consist or a VerticalModel, got {type(consist_or_model).__name__}")


def _track(track):
    from .track import track_spectrum

    return track_spectrum(track) if isinstance(track, str) else track


def _outputs(vmodel, outputs) -> list[str]:
    if outputs is None:
        return [f"{c.name}.z_acc" for c in vmodel.consist.cars]
    return [outputs] if isinstance(outputs, str) else list(outputs)


def _weights(names_in: Sequence[str], weighting: str | None):
    """ISO weighting blocks, one per signal, named ``<signal>_w``."""
    from .ride import iso_weighting

    if weighting is None:
        return [], list(names_in)
    blocks = [iso_weighting(weighting, inputs=s, outputs=s + "_w", sysname=f"{weighting}_{s}")
              for s in names_in]
    return blocks, [s + "_w" for s in names_in]


def ride_system(vmodel, speed: float, track, outputs=None, weighting: str | None = None,
                order: int = 6) -> control.StateSpace:
    """Named system: white noise ``w`` -> track filter -> Padé consist -> [ISO weighting].

    Built with ``control.interconnect`` from three named blocks, so the output names survive
    (``car6_z_acc`` or, weighted, ``car6_z_acc_w``).

    Parameters
    ----------
    vmodel : VerticalModel
        The model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Track spectrum with a rational shaping filter (``"seed6"``, ``"erri-low"``...).
    outputs : str or sequence of str, optional
        Output names (default every car body's cg acceleration ``carK.z_acc``).
    weighting : {None, "Wk", "Wb", "Wd", "Wc"}
        ISO weighting applied to every output.
    order : int
        Padé order per wheelset gap.

    Returns
    -------
    control.StateSpace
        Input ``"w"`` (unit-intensity white noise), named outputs.
    """
    spec = _track(track)
    v = float(speed)
    names = _outputs(vmodel, outputs)
    filt = spec.shaping_filter(v)  # input w, output z_track (named)
    cons = vmodel.state_space(v, delay="pade", order=order, outputs=names)
    sig = list(cons.output_labels)
    blocks, outs = _weights(sig, weighting)
    # inputs=/outputs= name the external signals (interconnect would call them u[0], y[i]).
    sysname = f"ride_{spec.name}".replace("-", "_").replace(".", "_")
    return control.interconnect([filt, cons, *blocks], inplist=["w"], outlist=outs,
                                inputs=["w"], outputs=outs, name=sysname)


@dataclass(frozen=True)
class RideH2:
    """RMS responses on a random track from H2 norms.

    Attributes
    ----------
    rms : dict
        ``{output: rms}`` (output units, m/s² for accelerations), over all frequencies.
    speed : float
        m/s.
    track : str
        Spectrum name.
    weighting : str or None
        ISO weighting.
    order : int
        Padé order per gap.
    """

    rms: dict
    speed: float
    track: str
    weighting: str | None
    order: int

    @property
    def mean_rms(self) -> float:
        """Root-mean-square over the outputs, ``sqrt(mean(rms^2))`` (output units)."""
        return float(np.sqrt(np.mean(np.square(list(self.rms.values())))))

    @property
    def max_rms(self) -> float:
        """Largest output RMS (output units)."""
        return float(max(self.rms.values()))


def ride_h2(consist, speed: float, track, outputs=None, weighting: str | None = None,
            order: int = 6, options=None) -> RideH2:
    """RMS accelerations as H2 norms of (track filter) x (Padé consist) x (ISO weighting).

    Uses :func:`ride_system` (``control.interconnect``, named) and ``control.norm(..., 2)``
    through :func:`h2_norm`, which raises instead of returning ``inf``. It agrees with
    :func:`articss.response.h2_rms` (same blocks, unnamed) and, within the Padé accuracy,
    with the exact-delay PSD integral of :func:`articss.response.rms`.

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist (a vertical model is assembled) or an assembled vertical model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational spectrum (not ``fra*``: its filter has a pole at s = 0, infinite variance).
    outputs : str or sequence of str, optional
        Default every car body's cg acceleration.
    weighting : {None, "Wk", ...}
        ISO weighting of every output. Unweighted accelerations of bodies behind a spring
        have a finite norm; truck accelerations need the filter's states (handled by the
        model) and a weighting.
    order : int
        Padé order per gap.
    options : mapping, optional
        :class:`articss.vertical.VerticalOptions` fields when a consist is given.

    Returns
    -------
    RideH2

    Raises
    ------
    DesignError
        Infinite or non-finite norm.
    """
    vm = _vertical(consist, options)
    spec = _track(track)
    sys = ride_system(vm, speed, spec, outputs, weighting, order)
    rms = {}
    for i, (name, lab) in enumerate(zip(_outputs(vm, outputs), sys.output_labels, strict=True)):
        sub = control.ss(sys.A, sys.B, sys.C[i:i + 1], sys.D[i:i + 1])
        rms[name] = h2_norm(sub, lab)
    return RideH2(rms, float(speed), spec.name, weighting, int(order))


def _mean_h2(sys, what: str) -> float:
    # ||G||_2^2 is the sum of the output variances. In optimisation loops one scipy
    # Bartels-Stewart solve (_output_variances) is used: control.norm(sys, 2) on the ~270-state
    # 10-car system took ~8 s here against ~0.8 s (the values agree to 1e-9, see the tests).
    return float(np.sqrt(np.mean(_output_variances(sys, what))))


def optimal_secondary_damping(consist: Consist, speed: float, track, bounds=(5e3, 2e5),
                              outputs=None, weighting: str = "Wk", order: int = 6,
                              xatol: float = 200.0) -> DampingOptimum:
    """Secondary vertical damping ``c_sz`` (per damper) minimising the weighted body RMS.

    ``c_sz`` and the end-truck ``c_sz_end`` move together. Objective: the root-mean-square
    over ``outputs`` of the weighted RMS accelerations (one H2 norm of the multi-output
    :func:`ride_system`). :func:`scipy.optimize.minimize_scalar` (bounded).

    Parameters
    ----------
    consist : Consist
        Articulated consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    bounds : (float, float)
        Search interval (N s/m).
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting (default ``"Wk"``, vertical comfort).
    order : int
        Padé order per gap.
    xatol : float
        Tolerance on ``c_sz`` (N s/m).

    Returns
    -------
    DampingOptimum
        ``value`` in N s/m, ``objective`` the mean weighted RMS in m/s².
    """
    lo, hi = (float(b) for b in bounds)
    if not (0 < lo < hi) or not np.isfinite(hi):
        raise ValueError(f"bounds must satisfy 0 < lo < hi < inf (N s/m), got {bounds!r}")
    spec = _track(track)
    count = [0]

    def objective(c):
        count[0] += 1
        vm = _vertical(_rebuild(consist, c_sz=float(c), c_sz_end=float(c)))
        return _mean_h2(ride_system(vm, speed, spec, outputs, weighting, order), "ride")

    res = minimize_scalar(objective, bounds=(lo, hi), method="bounded",
                          options={"xatol": xatol})
    c_nom = float(consist.params["c_sz"])
    nominal = _mean_h2(ride_system(_vertical(consist), speed, spec, outputs, weighting, order),
                       "ride")
    return DampingOptimum("c_sz=c_sz_end", float(res.x), float(res.fun), c_nom, nominal,
                          (lo, hi), count[0], False, "N s/m", "m/s^2")


# ---------------------------------------------------------------------- active suspension
def actuated_plant(vmodel, speed: float, track, outputs=None, order: int = 6):
    """Padé consist driven by the track filter and by vertical force actuators.

    One actuator per truck, ``truckK_z_force`` (N): a force between joint K (the car-body
    ends resting on truck K) and the centre of truck K, pushing the joint up and the truck
    down, i.e. in parallel with the secondary suspension
    (:meth:`articss.vertical.VerticalModel.force_inputs`).

    Parameters
    ----------
    vmodel : VerticalModel
        The model.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    outputs : sequence of str, optional
        Performance outputs (default every car body's cg acceleration). The measurements
        ``jointK_z_vel`` (absolute joint velocities, m/s) are appended.
    order : int
        Padé order per gap.

    Returns
    -------
    control.StateSpace
        Inputs ``["w", "truck1_z_force", ...]``; outputs the performance signals then
        ``jointK_z_vel``.
    """
    spec = _track(track)
    perf = _outputs(vmodel, outputs)
    trucks = [t for t in vmodel.consist.trucks if t.joint is not None]
    if not trucks:
        raise ValueError("no truck carries a joint: the actuator layout needs articulated trucks")
    meas = [f"joint{t.joint}.z_vel" for t in trucks]
    sys = vmodel.state_space(float(speed), delay="pade", order=order, outputs=perf + meas,
                             prefilter=spec.shaping_filter(float(speed)), forces=True)
    return control.ss(sys.A, sys.B, sys.C, sys.D, inputs=list(sys.input_labels),
                      outputs=list(sys.output_labels), states=list(sys.state_labels),
                      name="actuated_consist")


@dataclass(frozen=True)
class SuspensionResult:
    """Ride of one suspension design on one track (all from H2 norms, same measure).

    Attributes
    ----------
    label : str
        ``"passive"``, ``"skyhook"``, ``"h2"``...
    mean_rms : float
        Root-mean-square over the cars of the weighted cg accelerations (m/s²).
    rms : dict
        ``{output: weighted RMS}`` (m/s²).
    force_rms : float
        Root-mean-square over the actuators of the RMS force (N); 0 for passive.
    parameter : float or None
        ``c_sz`` (N s/m) for passive, ``c_sky`` (N s/m) for skyhook, ``rho`` for H2.
    controller : control.StateSpace or None
        H2 controller (inputs joint velocities, outputs forces).
    """

    label: str
    mean_rms: float
    rms: dict
    force_rms: float
    parameter: float | None = None
    controller: object = field(default=None, repr=False)


def _output_variances(sys, what: str) -> np.ndarray:
    """Variance of every output for unit-intensity white noise inputs: one Lyapunov solve.

    ``control.norm(sys, 2)`` would give only the total (or need one solve per output); the
    controllability Gramian ``W`` (``A W + W A' + B B' = 0``) gives them all as
    ``diag(C W C')``, with the same checks as :func:`h2_norm`.
    """
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    if np.any(D != 0):
        raise DesignError(f"{what}: direct feedthrough D != 0, the H2 norm is infinite")
    if A.shape[0] and np.linalg.eigvals(A).real.max() >= 0:
        raise DesignError(f"{what}: unstable or marginally stable system, H2 norm infinite")
    W = sla.solve_continuous_lyapunov(A, -B @ B.T)
    var = np.einsum("ij,jk,ik->i", C, W, C)
    if not np.all(np.isfinite(var)):
        raise DesignError(f"{what}: H2 norm is not finite")
    return np.maximum(var, 0.0)


def _ride_measures(sys, names: Sequence[str], n_perf: int, label, parameter=None,
                   controller=None) -> SuspensionResult:
    rms = np.sqrt(_output_variances(sys, label))
    perf, frc = rms[:n_perf], rms[n_perf:]
    mean = float(np.sqrt(np.mean(perf**2)))
    force = float(np.sqrt(np.mean(frc**2))) if frc.size else 0.0
    return SuspensionResult(label, mean, dict(zip(names[:n_perf], perf.tolist(), strict=True)),
                            force, parameter, controller)


def passive_suspension(consist, speed: float, track, outputs=None, weighting: str = "Wk",
                       order: int = 6) -> SuspensionResult:
    """Weighted ride of the passive consist (the reference for the active designs).

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
    """
    vm = _vertical(consist)
    names = _outputs(vm, outputs)
    sys = ride_system(vm, speed, track, names, weighting, order)
    return _ride_measures(sys, names, len(names), "passive",
                          float(vm.consist.params["c_sz"]))


def _closed_ride(plant, names, weighting, controller, label, parameter):
    """Close ``plant`` (inputs w, forces; outputs perf, joint velocities) with ``controller``."""
    n_perf = len(names)
    perf_sig = list(plant.output_labels)[:n_perf]
    force = list(plant.input_labels)[1:]
    blocks, outs = _weights(perf_sig, weighting)
    sysname = "closed_" + label
    cl = control.interconnect([plant, controller, *blocks], inplist=["w"],
                              outlist=outs + force, inputs=["w"], outputs=outs + force,
                              name=sysname)
    poles = np.linalg.eigvals(np.asarray(cl.A))
    if poles.real.max() >= 0:
        raise DesignError(f"{label}: closed loop unstable (max Re = {poles.real.max():.3g} 1/s)")
    return _ride_measures(cl, list(names) + force, n_perf, label, parameter, controller)


def skyhook_suspension(consist, speed: float, track, c_sky: float = 1e5, outputs=None,
                       weighting: str = "Wk", order: int = 6) -> SuspensionResult:
    """Skyhook damping ``u_K = -c_sky * (absolute velocity of joint K)`` on every truck.

    The actuators of :func:`actuated_plant` act between the joints and the trucks, in
    parallel with the passive secondary dampers, which stay. Without an effort penalty the
    ride keeps improving with ``c_sky`` (the force grows with it), so there is no optimum to
    search: compare designs at equal force RMS (``SuspensionResult.force_rms``).

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    c_sky : float
        Skyhook damping per truck (N s/m), >= 0; default 1e5 (of the order of the passive
        secondary damping per truck, 4 c_sz = 1.6e5).
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
        ``parameter`` is ``c_sky`` (N s/m).
    """
    c_sky = float(c_sky)
    if not np.isfinite(c_sky) or c_sky < 0:
        raise ValueError(f"c_sky must be finite and >= 0 (N s/m), got {c_sky!r}")
    vm = _vertical(consist)
    names = _outputs(vm, outputs)
    plant = actuated_plant(vm, speed, track, names, order)
    meas = list(plant.output_labels)[len(names):]
    force = list(plant.input_labels)[1:]
    gain = control.ss(np.zeros((0, 0)), np.zeros((0, len(meas))), np.zeros((len(force), 0)),
                      -c_sky * np.eye(len(force)), inputs=meas, outputs=force, name="skyhook")
    return _closed_ride(plant, names, weighting, gain, "skyhook", c_sky)


def h2_suspension(consist, speed: float, track, rho: float = 1e-4, noise: float = 1e-3,
                  outputs=None, weighting: str = "Wk", order: int = 6) -> SuspensionResult:
    """H2-optimal output feedback of the joint velocities to the joint-truck forces.

    Generalised plant (``control.interconnect``, named signals): exogenous inputs ``w``
    (track filter white noise) and ``n_K`` (sensor noise), control ``truckK_z_force``;
    performance ``z = [Wk-weighted car accelerations; rho * u]``; measurements
    ``y_K = jointK_z_vel + noise * n_K``. ``control.h2syn`` (slycot ``sb10hd``) gives the
    controller; it is evaluated, like the passive and skyhook designs, on the weighted car
    accelerations driven by ``w`` alone.

    Parameters
    ----------
    consist : Consist or VerticalModel
        The consist.
    speed : float
        m/s.
    track : str or TrackSpectrum
        Rational track spectrum.
    rho : float
        Control weight (m/s² per N): larger = gentler controller.
    noise : float
        Sensor noise intensity (m/s per unit white noise); makes ``D21`` full row rank.
    outputs : sequence of str, optional
        Default every car body's cg acceleration.
    weighting : str
        ISO weighting.
    order : int
        Padé order per gap.

    Returns
    -------
    SuspensionResult
        ``parameter`` is ``rho``; ``controller`` the H2 controller.
    """
    vm = _vertical(consist)
    names = _outputs(vm, outputs)
    plant = actuated_plant(vm, speed, track, names, order)
    n_perf = len(names)
    perf_sig = list(plant.output_labels)[:n_perf]
    meas = list(plant.output_labels)[n_perf:]
    force = list(plant.input_labels)[1:]
    blocks, zw = _weights(perf_sig, weighting)
    nu, ny = len(force), len(meas)
    noise_sig = [f"n{k}" for k in range(ny)]
    ymeas = [f"y{k}" for k in range(ny)]
    rho_blk = control.ss(np.zeros((0, 0)), np.zeros((0, nu)), np.zeros((nu, 0)),
                         rho * np.eye(nu), inputs=force, outputs=[f + "_w" for f in force],
                         name="rho")
    sensor = control.ss(np.zeros((0, 0)), np.zeros((0, 2 * ny)), np.zeros((ny, 0)),
                        np.hstack([np.eye(ny), noise * np.eye(ny)]), inputs=meas + noise_sig,
                        outputs=ymeas, name="sensor")
    ins = ["w", *noise_sig, *force]
    outs = zw + [f + "_w" for f in force] + ymeas
    P = control.interconnect([plant, rho_blk, sensor, *blocks], inplist=ins, outlist=outs,
                             inputs=ins, outputs=outs, name="generalised")
    K = control.h2syn(P, ny, nu)
    ctrl = control.ss(K.A, K.B, K.C, K.D, inputs=meas, outputs=force, name="h2_controller")
    return _closed_ride(plant, names, weighting, ctrl, "h2", float(rho))

