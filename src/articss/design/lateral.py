"""Lateral design: passive car-to-truck yaw damping and active yaw LQR.

:func:`optimal_yaw_damping` (passive yaw damping that maximises the critical speed),
:func:`yaw_damping_sweep`, and :func:`lqr_yaw_control` (state feedback through the
``truckK.yaw_actuator`` torques, designed at one speed, evaluated at every speed through
:func:`articss.models.feedback.closed_loop`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize_scalar

from ..checks import KMH
from ..consist import Consist
from ..models.factory import ModelPoint
from ..models.feedback import ClosedLoopLateral
from ..parallel import run
from ..stability.search import critical_speed
from .base import DampingOptimum, DesignError

__all__ = ["optimal_yaw_damping", "yaw_damping_sweep", "LQRDesign", "lqr_yaw_control",
           "default_lqr_weights"]


def _yaw_overrides(c_jt: float, include_end: bool) -> dict:
    # c_jtm and c_jtf move together; c_yaw_end inherits from c_jtm only while it is not set
    # explicitly, so set it explicitly (include_end=True) or pin it at its current value.
    out = {"c_jtm": float(c_jt), "c_jtf": float(c_jt)}
    if include_end:
        out["c_yaw_end"] = float(c_jt)
    return out


def _critical_kmh(consist: Consist, overrides: dict, vmin_kmh: float, vmax_kmh: float
                  ) -> float:
    model = ModelPoint.of(consist).replace(overrides).model()
    res = critical_speed(model, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    # Stable throughout: the search range is a lower bound; use it so the optimiser still
    # sees a finite, monotone objective.
    return vmax_kmh if res.speed_kmh is None else float(res.speed_kmh)


def _pinned_end(consist: Consist, include_end: bool) -> dict:
    if include_end:
        return {}
    return {"c_yaw_end": float(consist.params["c_yaw_end"])}


def yaw_damping_sweep(consist: Consist, values, include_end: bool = True, vmin_kmh: float = 100.0,
                      vmax_kmh: float = 600.0, n_jobs: int | None = None) -> np.ndarray:
    """Critical speed over a sweep of the car-to-truck yaw damping (in parallel).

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
    vals = np.asarray(values, dtype=float).ravel()
    jobs = n_jobs if n_jobs is not None else (1 if vals.size < 4 else 2)
    point = functools.partial(_yaw_point, consist, include_end, vmin_kmh, vmax_kmh)
    return np.array(run(point, list(vals), n_jobs=jobs), dtype=float)


def _yaw_point(consist: Consist, include_end: bool, vmin_kmh: float, vmax_kmh: float,
               c: float) -> float:
    pin = _pinned_end(consist, include_end)
    return _critical_kmh(consist, {**_yaw_overrides(c, include_end), **pin}, vmin_kmh,
                         vmax_kmh)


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
        return _critical_kmh(consist, {**_yaw_overrides(c, include_end), **pin}, vmin_kmh,
                             vmax_kmh)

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
    v_nom = _critical_kmh(consist, {}, vmin_kmh, vmax_kmh)
    name = "c_jtm=c_jtf" + ("=c_yaw_end" if include_end else "")
    return DampingOptimum(name, c_opt, float(-res.fun), c_nom, v_nom, (lo, hi), count[0], True,
                          "N m s/rad", "km/h")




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
