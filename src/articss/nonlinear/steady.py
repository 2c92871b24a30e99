"""Steady states of the nonlinear consist: centred running and constant curves.

:func:`equilibrium` solves the consist's equations with every rate zero (``q' = 0``, the
dampers relaxed) by Newton's method on the same right-hand side the runs integrate, starting
from the linear curving solution of the lateral model
(:meth:`articss.curving.CurvingBasis.q`). With the constant-conicity contact and linear creep
it is the linear curving of :func:`articss.curve` (tested); with a contact table and a creep
law it is the nonlinear steady curving on the same elements. A solve that does not converge
returns an explicit "no equilibrium" result, not a number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..parallel import blas_limits
from .model import NonlinearConsist, speed_at

__all__ = ["Equilibrium", "equilibrium"]


@dataclass(frozen=True)
class Equilibrium:
    """A steady state of the nonlinear consist.

    Attributes
    ----------
    state : numpy.ndarray
        ``(n_states,)``: coordinates relative to the track, zero rates, relaxed dampers.
    converged : bool
        Newton's residual fell below the tolerance.
    residual : float
        Largest acceleration left (m/s^2, rad/s^2).
    iterations : int
        Newton steps taken.
    speed : float
        m/s.
    curvature, cant : float
        1/m (positive to the left) and m.
    message : str
        "converged" or why there is no equilibrium.
    outputs : dict
        ``{output name: value}`` at the state (forces, Y/Q, strokes); empty without one.
    state_labels : tuple of str
        Names of the states.
    """

    state: np.ndarray = field(repr=False)
    converged: bool
    residual: float
    iterations: int
    speed: float
    curvature: float
    cant: float
    message: str
    outputs: dict = field(repr=False, default_factory=dict)
    state_labels: tuple = field(repr=False, default=())

    def coordinate(self, name: str) -> float:
        """One coordinate of the state, by its label (``"truck1.ws1.y"`` or
        ``"truck1_ws1_y"``).

        Parameters
        ----------
        name : str
            Coordinate label.

        Returns
        -------
        float
        """
        key = str(name).replace(".", "_")
        if key not in self.state_labels:
            raise KeyError(f"no state {name!r}")
        return float(self.state[self.state_labels.index(key)])


def equilibrium(model, *, V, curvature: float = 0.0, cant: float = 0.0, x0=None,
                tol: float = 1e-10, max_iter: int = 40) -> Equilibrium:
    """Steady state of the consist at constant speed on tangent track or a constant curve.

    Parameters
    ----------
    model : NonlinearConsist
        From :func:`articss.nonlinear_model`.
    V : float
        Speed (m/s).
    curvature : float
        Track curvature (1/m), positive for a curve to the left (``1/R``).
    cant : float
        Cant (m).
    x0 : array_like, optional
        Start (``n_states``); default the linear curving solution of the lateral model.
    tol : float
        Convergence on the largest acceleration (m/s^2, rad/s^2).
    max_iter : int
        Newton steps at most.

    Returns
    -------
    Equilibrium
        ``converged=False`` with the reason when Newton does not converge (no equilibrium,
        or one beyond the contact table).

    See Also
    --------
    articss.curve : the linear steady curving.
    """
    if not isinstance(model, NonlinearConsist):
        raise TypeError(f"equilibrium needs a NonlinearConsist, got {type(model).__name__}")
    v = float(speed_at(V, 0.0)[0])
    kappa, h = float(curvature), float(cant)
    if not (math.isfinite(kappa) and math.isfinite(h)):
        raise ValueError("curvature and cant must be finite numbers (1/m, m)")
    dyn = model.core
    n, ns = dyn.n_dof, dyn.n_series
    if x0 is None:
        q = np.zeros(n)
        if kappa or h:
            from ..curving.steady import G as G_CURVE
            from ..curving.steady import curving_basis

            base = float(model.lateral.consist.params["cant_base"])
            q = curving_basis(model.lateral).q(kappa, kappa * v * v - G_CURVE * h / base, v)
        x = np.concatenate([q, np.zeros(n + ns)])
    else:
        x = np.asarray(x0, float).reshape(-1).copy()
        x[n:2 * n] = 0.0
    u = np.zeros(dyn.n_inputs)
    unknown = np.r_[np.arange(n), np.arange(2 * n, 2 * n + ns)]   # coordinates, strokes
    residual_rows = np.r_[np.arange(n, 2 * n), np.arange(2 * n, 2 * n + ns)]
    res, it, message = np.inf, 0, "converged"
    with blas_limits():
        for it in range(max_iter + 1):
            ev = dyn.evaluate(x[:, None], u[:, None], np.array([v]), kappa, h)
            if ev.outside.any():
                message = "no equilibrium within the contact table"
                break
            r = ev.xdot[residual_rows, 0]
            res = float(np.max(np.abs(r)))
            if not np.isfinite(res):
                message = "the residual is not finite"
                break
            if res < tol:
                break
            if it == max_iter:
                message = f"Newton did not converge in {max_iter} steps (residual {res:.3g})"
                break
            J = dyn.jacobian(x, u, v, kappa, h)[np.ix_(residual_rows, unknown)]
            try:
                step = np.linalg.solve(J, -r)
            except np.linalg.LinAlgError:
                message = "singular Jacobian: no unique equilibrium"
                break
            # damped: a step of more than 5 mm (or 5 mrad) at once is cut
            big = float(np.max(np.abs(step[:n]))) if n else 0.0
            x[unknown] += step * (min(1.0, 5e-3 / big) if big > 0 else 1.0)
    ok = message == "converged"
    outs = {}
    if ok:
        y = dyn.outputs(x[:, None], u[:, None], np.array([v]), kappa, h)[:, 0]
        outs = dict(zip(model.output_labels, (float(a) for a in y), strict=True))
    return Equilibrium(x, ok, res, it, v, kappa, h, message, outs, tuple(model.state_labels))
