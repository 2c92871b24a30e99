"""Periodic orbits of the nonlinear consist by shooting, with their Floquet multipliers.

A limit cycle of the running consist on perfect track crosses the Poincaré section
``y_lead = 0`` (the leading wheelset's lateral displacement) once upward per period. Shooting
solves, for the state ``x`` on the section, the period ``T`` and the speed ``V``,

* ``phi_T(x; V) - x = 0`` (periodicity, ``n`` equations),
* ``x[y_lead] = 0`` (the section, the phase condition),
* ``x[y_lead'] = c`` (the crossing rate: the branch's parameter),

by Newton's method. The branch is parametrised by the crossing rate ``c`` (an amplitude
measure), not by the speed: a fold of the branch in speed (the subcritical bifurcation's
turning point) is then a regular point, and the unstable cycles between the fold and the
Hopf point are found as the stable ones. The Jacobian is by forward differences, all columns
(``x + eps e_j``, ``V + dV``) integrated together as one stacked system so that they share the
solver's steps (the differences are then smooth in ``x``). The Floquet multipliers are the
eigenvalues of the monodromy ``d phi_T/dx`` at the solution, less the trivial one nearest 1;
the cycle is stable when all others lie inside the unit circle.

Cost: one Newton step integrates ``n + 2`` trajectories over one period (one car: 37 states,
about 0.25 s of simulated time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import integrate

from ..checks import KMH
from ..results import nonfinite_as_none, result_dict
from .model import NonlinearConsist

__all__ = ["PeriodicOrbit", "periodic_orbit", "orbit_branch", "section_state", "shooting_branch"]


@dataclass(frozen=True)
class PeriodicOrbit:
    """A limit cycle found by shooting.

    Attributes
    ----------
    speed : float
        m/s.
    period : float
        s.
    state : numpy.ndarray
        The state on the section (``y_lead = 0``, upward).
    rate : float
        The crossing rate ``y_lead'`` on the section (m/s): the branch parameter.
    amplitude : float
        Largest ``|y_rel|`` of the leading wheelset over the period (m).
    multipliers : numpy.ndarray
        Floquet multipliers (complex), the trivial one removed, largest modulus first.
    trivial : complex
        The multiplier nearest 1 (its distance from 1 measures the monodromy's accuracy).
    converged : bool
        Newton's residual below the tolerance.
    iterations : int
    residual : float
        Largest periodicity residual (m, m/s).
    """

    speed: float
    period: float
    state: np.ndarray
    rate: float
    amplitude: float
    multipliers: np.ndarray
    trivial: complex
    converged: bool
    iterations: int
    residual: float

    @property
    def frequency(self) -> float:
        """Hz."""
        return 1.0 / self.period

    @property
    def accuracy(self) -> float:
        """``|trivial - 1|``: how far the differenced monodromy is from exact (-)."""
        return abs(self.trivial - 1.0)

    @property
    def stable(self) -> bool | None:
        """Every non-trivial multiplier inside the unit circle by more than the monodromy's
        accuracy (True), one outside by more (False), else undecided (None)."""
        top = float(np.max(np.abs(self.multipliers)))
        if top < 1.0 - self.accuracy:
            return True
        if top > 1.0 + self.accuracy:
            return False
        return None

    def to_dict(self) -> dict:
        """``speed_kmh``, ``amplitude_mm``, ``frequency_hz``, ``stable``, the largest multiplier.

        Returns
        -------
        dict
        """
        return result_dict(self, [
            ("speed_kmh", lambda o: o.speed / KMH), ("amplitude_mm", lambda o: 1e3 * o.amplitude),
            ("frequency_hz", "frequency"), "stable",
            ("largest_multiplier", lambda o: float(np.max(np.abs(o.multipliers)))),
            ("trivial_multiplier_error", "accuracy"),
            "converged", "iterations", ("residual", nonfinite_as_none("residual"))])


def _indices(model):
    lead = model.core.wr.names[0]
    iy = model.state_position(f"{lead}.y")
    return iy, iy + model.core.n_dof


def _flow(core, X0, V, T, rtol, dense=False):
    n, m = X0.shape
    u = np.zeros((core.n_inputs, m))

    def f(t, y):
        return core.rhs(y.reshape(n, m), u, V).reshape(-1)

    sol = integrate.solve_ivp(f, (0.0, T), X0.reshape(-1), method="RK45", rtol=rtol,
                              atol=1e-3 * rtol, dense_output=dense)
    if not sol.success:
        raise RuntimeError(f"shooting: the integration failed ({sol.message})")
    return sol.y[:, -1].reshape(n, m), sol


def section_state(model, x, V, t_max: float = 1.0, rtol: float = 1e-7):
    """Run from ``x`` to the next upward crossing of ``y_lead = 0``.

    Parameters
    ----------
    model : NonlinearConsist
    x : array_like
        Start state (near a cycle).
    V : float
        m/s.
    t_max : float
        Longest time to look (s).
    rtol : float

    Returns
    -------
    state : numpy.ndarray
        On the section.
    period : float
        Time between the first two upward crossings (s), an estimate of the period.
    """
    core = model.core
    iy, _ = _indices(model)
    u = np.zeros((core.n_inputs, 1))
    Vv = np.array([float(V)])

    def f(t, y):
        return core.rhs(y.reshape(-1, 1), u, Vv)[:, 0]

    def cross(t, y):
        return y[iy]

    cross.direction = 1.0
    sol = integrate.solve_ivp(f, (0.0, t_max), np.asarray(x, float), method="RK45",
                              rtol=rtol, atol=1e-3 * rtol, events=cross)
    te, ye = sol.t_events[0], sol.y_events[0]
    te, ye = te[te > 1e-6], ye[te > 1e-6]
    if te.size < 2:
        raise ValueError("section_state: fewer than two upward crossings of the section: no "
                         "oscillation to start from")
    return ye[0], float(te[1] - te[0])


def periodic_orbit(model, state, period, speed, *, rate=None, tol: float = 1e-7,
                   max_iter: int = 10, rtol: float = 1e-7) -> PeriodicOrbit:
    """Newton's method on the period map for a cycle of a given crossing rate.

    Parameters
    ----------
    model : NonlinearConsist
        On perfect track.
    state : array_like
        Initial guess on the section.
    period, speed : float
        Initial guesses (s, m/s).
    rate : float, optional
        The crossing rate to hold (m/s); default that of ``state``.
    tol : float
        Residual tolerance (m, m/s).
    max_iter : int
    rtol : float
        Integration tolerance.

    Returns
    -------
    PeriodicOrbit
        ``converged`` False (with the last iterate) when Newton does not converge.
    """
    if not isinstance(model, NonlinearConsist):
        raise ValueError("periodic_orbit needs a NonlinearConsist")
    core = model.core
    iy, iyd = _indices(model)
    x = np.asarray(state, float).copy()
    c = float(x[iyd]) if rate is None else float(rate)
    x[iy] = 0.0
    x[iyd] = c
    T, V = float(period), float(speed)
    n = x.size
    res = math.inf
    iterations = 0
    M = np.eye(n)
    for it in range(1, max_iter + 1):
        iterations = it
        eps = 1e-5  # measured: |trivial - 1| 3e-3 at 1e-5, 3e-2 at 1e-6 (rtol 1e-7)
        dV = 1e-6 * V
        X0 = np.repeat(x[:, None], n + 2, axis=1)
        X0[:, 1:n + 1] += eps * np.eye(n)
        Vs = np.full(n + 2, V)
        Vs[-1] += dV
        XT, _ = _flow(core, X0, Vs, T, rtol)
        phi = XT[:, 0]
        g = phi - x
        res = float(np.abs(g).max())
        M = (XT[:, 1:n + 1] - phi[:, None]) / eps
        if res < tol:
            break
        fT = core.rhs(phi[:, None], np.zeros((core.n_inputs, 1)), np.array([V]))[:, 0]
        dphidV = (XT[:, -1] - phi) / dV
        J = np.zeros((n + 2, n + 2))
        J[:n, :n] = M - np.eye(n)
        J[:n, n] = fT
        J[:n, n + 1] = dphidV
        J[n, iy] = 1.0
        J[n + 1, iyd] = 1.0
        rhs = np.concatenate([-g, [-x[iy], c - x[iyd]]])
        step = np.linalg.solve(J, rhs)
        # a damped step: the period and speed stay positive
        lam = 1.0
        while T + lam * step[n] <= 0 or V + lam * step[n + 1] <= 0:
            lam *= 0.5
        x = x + lam * step[:n]
        T += lam * step[n]
        V += lam * step[n + 1]
    mu = np.linalg.eigvals(M)
    k = int(np.argmin(np.abs(mu - 1.0)))
    others = np.delete(mu, k)
    others = others[np.argsort(-np.abs(others))]
    _, sol = _flow(core, x[:, None], np.array([V]), T, rtol, dense=True)
    tt = np.linspace(0.0, T, 400)
    amp = float(np.abs(sol.sol(tt)[iy]).max())
    return PeriodicOrbit(V, T, x, c, amp, others, complex(mu[k]), res < tol, iterations, res)


def orbit_branch(model, start: PeriodicOrbit, rates, *, tol: float = 1e-7, max_iter: int = 10,
                 rtol: float = 1e-7) -> tuple:
    """Continue a cycle along its branch in the crossing rate (through folds in speed).

    Parameters
    ----------
    model : NonlinearConsist
    start : PeriodicOrbit
        A converged cycle.
    rates : sequence of float
        Crossing rates to visit in order (m/s), starting near ``start.rate``.
    tol, max_iter, rtol
        As :func:`periodic_orbit`.

    Returns
    -------
    tuple of PeriodicOrbit
        Up to the first that does not converge (included).
    """
    out = []
    prev, prev2 = start, None
    for c in rates:
        x, T, V = prev.state, prev.period, prev.speed
        if prev2 is not None and prev2.rate != prev.rate:
            # secant predictor in the rate
            s = (c - prev.rate) / (prev.rate - prev2.rate)
            x = prev.state + s * (prev.state - prev2.state)
            T = prev.period + s * (prev.period - prev2.period)
            V = prev.speed + s * (prev.speed - prev2.speed)
        orb = periodic_orbit(model, x, T, V, rate=c, tol=tol, max_iter=max_iter, rtol=rtol)
        out.append(orb)
        if not orb.converged:
            break
        prev2, prev = prev, orb
    return tuple(out)


def shooting_branch(model, speed: float, n_points: int = 8, *, settle_s: float = 3.0,
                    perturb_m: float = 0.005, lowest_fraction: float = 0.12,
                    tol: float = 1e-7, max_iter: int = 10, rtol: float = 1e-7) -> tuple:
    """Both branches of the cycle: from a long run's cycle at ``speed``, continued in the
    crossing rate down to ``lowest_fraction`` of its rate (through the fold, onto the unstable
    branch towards the Hopf point).

    Parameters
    ----------
    model : NonlinearConsist
    speed : float
        A speed with a stable cycle (m/s).
    n_points : int
        Orbits after the first. The rate steps are an eighth of the way to
        ``lowest_fraction`` (or finer with more than 8 points), so fewer points cover only the
        first part of the branch: Newton needs steps that small near the fold.
    settle_s : float
        Long run before the first orbit (s).
    perturb_m : float
        Initial displacement of the leading wheelset (m).
    lowest_fraction : float
        Last rate over the first.
    tol, max_iter, rtol
        As :func:`periodic_orbit`.

    Returns
    -------
    tuple of PeriodicOrbit
        The first orbit then the continued ones (up to the first not converged).
    """
    from .simulate import simulate

    x0 = model.centred_state()
    iy, _ = _indices(model)
    x0[iy] = float(perturb_m)
    run = simulate(model, settle_s, V=speed, x0=x0)
    xs, T = section_state(model, np.asarray(run.states)[:, -1], speed)
    kw = {"tol": tol, "max_iter": max_iter, "rtol": rtol}
    first = periodic_orbit(model, xs, T, speed, **kw)
    if not first.converged:
        return (first,)
    n = int(n_points)
    rates = first.rate * np.linspace(1.0, lowest_fraction, max(n, 8) + 1)[1:n + 1]
    return (first,) + orbit_branch(model, first, rates, **kw)
