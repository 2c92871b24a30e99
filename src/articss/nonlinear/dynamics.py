"""The numerical core of the nonlinear consist: one vectorised right-hand side.

:class:`ConsistDynamics` evaluates the whole consist at once for ``m`` evaluation points (the
columns of the state and input arrays): a single state for a solver step, many for the
outputs of a whole run or for the finite-difference columns of a Jacobian. Per evaluation:

1. extended coordinates ``X = [q, y_track, crosslevel]`` and their rates from the state and
   the track inputs (the rows the lateral model recorded refer to them);
2. the wheel-rail kinematics (relative displacement, roll from the contact);
3. the suspension: deflections ``D X`` (plus the curve's offsets and the roll correction of a
   contact table), forces by characteristic, generalised forces ``-J_f^T f``;
4. the wheel-rail forces, with the primary roll moment and the suspension's lateral force
   on each wheelset for the quasi-static load transfer;
5. ``q'' = M^-1 (forces + B u + a F_acc)`` with the linear model's ``M`` and ``B``.

The curve (parameters ``curvature`` and ``cant``) enters as in the linear curving of
:mod:`articss.curving.steady`: coordinates relative to the track, every element evaluated in
the tangent frame at its own coordinate (``kappa`` times its deflection on the unit curve),
the wheelsets' yaw rate ``kappa V`` in the creepages and the gyroscopic moment, and the
unbalanced in-plane acceleration ``kappa V^2 - g h / cant_base`` on every mass.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..models.lateral import LateralModel
from ..parallel import blas_limits
from .elements import RowOperator, Suspension
from .wheelrail import WheelRail

__all__ = ["ConsistDynamics", "Evaluation", "OUTPUT_GROUPS", "G"]

#: Output groups (``outputs=`` of :func:`articss.nonlinear_model`).
OUTPUT_GROUPS = {
    "floor": "car-floor lateral accelerations at the centre, front and rear (m/s^2)",
    "wheels": "per wheel Y and Q (N) and Y/Q, per axle the track-shifting force sum Y (N) and "
              "the wheelset displacement relative to the track (m)",
    "suspension": "secondary lateral stroke (m) and force (N), yaw-damper stroke (rad) and "
                  "moment (N m), primary lateral stroke (m)",
}

#: Gravity of the curving model (:data:`articss.curving.steady.G`, m/s^2): the in-plane
#: acceleration of a cant is ``G h / cant_base``, as the linear curving has it.
G = 9.81


class Evaluation:
    """What one evaluation computed (arrays over its ``m`` evaluation points).

    Attributes
    ----------
    xdot : numpy.ndarray
        State derivative ``(n_states, m)``.
    qdd : numpy.ndarray
        Accelerations of the coordinates ``(n_dof, m)``.
    strokes, forces, damper_forces : numpy.ndarray
        Per suspension element ``(n_el, m)``: deflection, total force, damper-branch force.
    wheels : dict or None
        Per-wheel quantities (:meth:`articss.nonlinear.wheelrail.WheelRail.forces`), with
        ``full=True`` only.
    rel : numpy.ndarray
        Wheelset displacement relative to the track ``(n_ws, m)``.
    outside : numpy.ndarray of bool
        Wheels beyond the contact table ``(n_ws, m)``.
    """

    def __init__(self, xdot, qdd, strokes, forces, damper_forces, wheels, rel, outside):
        self.xdot, self.qdd = xdot, qdd
        self.strokes, self.forces, self.damper_forces = strokes, forces, damper_forces
        self.wheels, self.rel, self.outside = wheels, rel, outside


class ConsistDynamics:
    """The right-hand side and outputs of the nonlinear consist.

    Parameters
    ----------
    lateral : LateralModel
        The linear model whose elements, mass matrix and actuators are used.
    suspension : Suspension
        Its spring-dampers with their characteristics.
    wheelrail : WheelRail
        Its wheel-rail elements.
    groups : sequence of str
        Output groups (:data:`OUTPUT_GROUPS`).

    Attributes
    ----------
    n_dof, n_ws, n_states, n_inputs : int
        Coordinates, wheelsets, states ``2 n_dof + n_series``, inputs ``6 n_ws + n_act``.
    state_labels, input_labels, output_labels : tuple of str
        Dotted labels (signal names by :func:`articss.signals.signal_name`).
    output_units : tuple of str
    """

    def __init__(self, lateral: LateralModel, suspension: Suspension, wheelrail: WheelRail,
                 groups: tuple = tuple(OUTPUT_GROUPS)):
        self.lateral, self.susp, self.wr = lateral, suspension, wheelrail
        n, nws = lateral.n_dof, wheelrail.n_ws
        self.n_dof, self.n_ws = n, nws
        self.n_series = suspension.n_series
        self.n_states = 2 * n + self.n_series
        self.actuators = tuple(lateral.input_names)
        self.n_act = len(self.actuators)
        self.n_inputs = 6 * nws + self.n_act
        # the linear model's own inverse, so that the linearisation agrees to round-off
        self.Minv = np.linalg.inv(lateral.M) if n <= 3000 else None
        self.M_lu = None if self.Minv is not None else sla.lu_factor(lateral.M)
        self.B = np.asarray(lateral.B.toarray() if hasattr(lateral.B, "toarray")
                            else lateral.B, dtype=float)
        # the wheelset lateral coordinate of each wheel-rail element (its unit "y" row)
        self.iy = np.array([wheelrail.Ry[w].indices[0] for w in range(nws)])
        # every row the evaluation applies, stacked: suspension deflections, then the
        # wheelsets' lateral, yaw and relative rows (one product for displacements and rates)
        ne = len(suspension.names)
        self._ne = ne
        self.kin_op = RowOperator(sp.vstack([suspension.D, wheelrail.Ry, wheelrail.Ryaw,
                                             wheelrail.Rrel]).tocsr())
        # and the force rows, transposed: -J_f^T for the suspension, the wheelsets' rows for
        # the wheel-rail forces (lateral, yaw, and forces acting through the relative rows)
        self.force_op = RowOperator(sp.hstack([-suspension.F.T, wheelrail.Ry.T, wheelrail.Ryaw.T,
                                               wheelrail.Rrel.T]).tocsr()[:n])
        # the same kinematic rows acting on the stacked [x; u] directly (displacement rows,
        # then the same rows on the rates): one product per evaluation, no assembly of X
        nk = self.kin_op.shape[0]
        n_st = self.n_states
        tr = n_st + np.arange(2 * nws)                     # y_track, crosslevel inputs
        disp_cols = np.concatenate([np.arange(n), tr])
        rate_cols = np.concatenate([n + np.arange(n), tr + 3 * nws])
        ko = self.kin_op
        self._nk = nk
        self.kin_xu = RowOperator(sp.csr_matrix(
            (np.concatenate([ko.data, ko.data]),
             (np.concatenate([ko.row, ko.row + nk]),
              np.concatenate([disp_cols[ko.col], rate_cols[ko.col]]))),
            shape=(2 * nk, n_st + self.n_inputs)))
        # the primary roll moment on each wheelset and the suspension's lateral force on it,
        # both linear in the element forces: one operator
        roll = sp.csr_matrix((-suspension.roll_coef, (suspension.roll_ws, suspension.roll_el)),
                             shape=(nws, ne))
        self.ws_op = RowOperator(sp.vstack([roll, -suspension.F.T.tocsr()[self.iy]]).tocsr())
        self.state_labels = (tuple(lateral.dof_labels) + tuple(f"{d}_dot" for d in
                                                                lateral.dof_labels)
                             + tuple(f"{s}.damper_stroke" for s in suspension.series_names))
        sig = ("y_track", "crosslevel", "gauge")
        self.input_labels = (tuple(f"ws{k + 1}.{s}" for s in sig for k in range(nws))
                             + tuple(f"ws{k + 1}.{s}_vel" for s in sig for k in range(nws))
                             + self.actuators)
        self._curve = None
        self._catalogue(groups)

    # ------------------------------------------------------------------ inputs
    def split_inputs(self, u):
        """Track arrays and actuator torques of an input array ``(n_inputs, m)``.

        Parameters
        ----------
        u : numpy.ndarray
            Inputs in :attr:`input_labels` order.

        Returns
        -------
        track, track_d : numpy.ndarray
            ``(3, n_ws, m)``: alignment (m), cross-level (rad), gauge widening (m), and rates.
        act : numpy.ndarray
            ``(n_act, m)`` (N m).
        """
        nws = self.n_ws
        tr = u[:6 * nws].reshape(2, 3, nws, -1)
        return tr[0], tr[1], u[6 * nws:]

    # ------------------------------------------------------------------ curve
    def curve_terms(self):
        """Unit-curvature deflection of every suspension element and the in-plane load.

        Returns
        -------
        offsets : numpy.ndarray
            ``(n_el,)``: each element's deflection on a curve of unit curvature, in the tangent
            frame at its first coordinate (:meth:`articss.curving.CurvingBasis.row_value`).
        acc : numpy.ndarray
            ``(n_dof,)``: generalised force of a unit in-plane acceleration (the linear
            curving's ``forcing["acc"]``, the wheelsets' roll inertia taken out).
        """
        if self._curve is None:
            from ..curving.steady import curving_basis

            basis = curving_basis(self.lateral)
            zero = np.zeros(self.n_dof)
            off = []
            for row in self.susp.rows:
                first = min(i for i in row if i < self.n_dof)
                off.append(basis.row_value(row, float(basis.s[first]), zero, 1.0))
            self._curve = (np.array(off), np.asarray(basis.forcing["acc"]))
        return self._curve

    # ------------------------------------------------------------------ evaluation
    def evaluate(self, x, u, V, curvature: float = 0.0, cant: float = 0.0,
                 full: bool = False) -> Evaluation:
        """Evaluate the consist at ``m`` points.

        Parameters
        ----------
        x : numpy.ndarray
            States ``(n_states, m)``.
        u : numpy.ndarray
            Inputs ``(n_inputs, m)``.
        V : numpy.ndarray
            Speed (m/s) ``(m,)``, > 0.
        curvature : float
            Track curvature (1/m), positive to the left.
        cant : float
            Cant (m), raising the outer rail.
        full : bool
            Also the per-wheel quantities (outputs, events).

        Returns
        -------
        Evaluation
        """
        n, nws, ne, nk = self.n_dof, self.n_ws, self._ne, self._nk
        m = x.shape[1]
        qd, z = x[n:2 * n], x[2 * n:]
        tr, trd, act = self.split_inputs(u)
        KK = self.kin_xu @ np.concatenate([x, u])
        d, v = KK[:ne], KK[nk:nk + ne]
        y_d = KK[nk + ne:nk + ne + nws]
        yaw, yaw_d = KK[ne + nws:ne + 2 * nws], KK[nk + ne + nws:nk + ne + 2 * nws]
        rel, rel_d = KK[ne + 2 * nws:nk], KK[nk + ne + 2 * nws:]
        wr, susp = self.wr, self.susp
        kin = wr.kinematics(rel, rel_d, tr[1], trd[1], tr[2], trd[2])
        accel = None
        if curvature or cant:
            off, acc_load = self.curve_terms()
            d = d + curvature * off[:, None]
            cant_base = float(self.lateral.consist.params["cant_base"])
            accel = curvature * V * V - G * cant / cant_base
        table = wr.geometry is not None
        if table:
            # the table's roll replaces the linear kinematic roll inside the rows
            susp.correct_roll(d, v, kin.phi_rel - wr.g_a * rel,
                              kin.phi_d - trd[1] - wr.g_a * rel_d)
        f, fd, zdot = susp.forces(d, v, z)
        ws_f = self.ws_op @ f
        m_p, s_y = ws_f[:nws], ws_f[nws:]
        rel_force = 0.0
        if table:
            rel_force = susp.roll_terms(f, kin.slope - wr.g_a, nws)
            s_y = s_y + rel_force
        fy, mz, roll, wheels = wr.forces(kin, y_d, yaw, yaw_d, V, curvature, m_p, s_y,
                                         full=full)
        if roll is not None:
            rel_force = rel_force + roll
        if np.ndim(rel_force) == 0:
            rel_force = np.zeros((nws, m))
        g = self.force_op @ np.concatenate([f, fy, mz, rel_force])
        if self.n_act:
            g += self.B @ act
        if accel is not None:
            g += acc_load[:, None] * accel
        qdd = self.Minv @ g if self.Minv is not None else sla.lu_solve(self.M_lu, g)
        xdot = np.concatenate([qd, qdd, zdot])
        if full:
            wheels = dict(wheels, rel=rel)
        return Evaluation(xdot, qdd, d, f, fd, wheels, rel, kin.outside)

    def rhs(self, x, u, V, curvature: float = 0.0, cant: float = 0.0) -> np.ndarray:
        """State derivative ``(n_states, m)`` (:meth:`evaluate` without the extras).

        Parameters
        ----------
        x, u : numpy.ndarray
            States and inputs, ``(n, m)``.
        V : numpy.ndarray
            Speed (m/s) ``(m,)``.
        curvature, cant : float
            The curve (1/m, m).

        Returns
        -------
        numpy.ndarray
        """
        return self.evaluate(x, u, V, curvature, cant).xdot

    # ------------------------------------------------------------------ outputs
    def _catalogue(self, groups) -> None:
        lat, susp, wr = self.lateral, self.susp, self.wr
        labels, units, spec = [], [], []
        rows = []
        if "floor" in groups:
            for car in lat.consist.cars:
                for part in ("floor_y", "floor_front_y", "floor_rear_y"):
                    labels.append(f"{car.name}.{part}_acc")
                    units.append("m/s^2")
                    spec.append(("qdd", len(rows)))
                    rows.append(np.asarray(lat.outputs.row(f"{car.name}.{part}"))[:self.n_dof])
        if "wheels" in groups:
            for key, lab, unit in (("rel", "y_rel", "m"), ("y_l", "left_y_force", "N"),
                                   ("q_l", "left_q_force", "N"), ("yq_l", "left_y_over_q", "-"),
                                   ("y_r", "right_y_force", "N"), ("q_r", "right_q_force", "N"),
                                   ("yq_r", "right_y_over_q", "-"),
                                   ("sum_y", "sum_y_force", "N")):
                for w, name in enumerate(wr.names):
                    labels.append(f"{name}.{lab}")
                    units.append(unit)
                    spec.append(("wheel", key, w))
        if "suspension" in groups:
            for i, (name, kind) in enumerate(zip(susp.names, susp.kinds, strict=True)):
                if kind == "secondary_lateral":
                    items = (("strokes", f"{name}.lateral_stroke", "m"),
                             ("forces", f"{name}.lateral_force", "N"))
                elif kind == "secondary_yaw":
                    items = (("strokes", name, "rad"),
                             ("damper_forces", f"{name}_damper", "N m"))
                elif kind == "primary_lateral":
                    items = (("strokes", f"{name}.primary_lateral_stroke", "m"),)
                else:
                    continue
                for attr, lab, unit in items:
                    labels.append(lab)
                    units.append(unit)
                    spec.append((attr, i))
        self.output_labels, self.output_units = tuple(labels), tuple(units)
        self._spec = spec
        self._floor = np.array(rows) if rows else np.zeros((0, self.n_dof))

    def outputs(self, x, u, V, curvature: float = 0.0, cant: float = 0.0,
                ev: Evaluation | None = None) -> np.ndarray:
        """The outputs ``(n_out, m)`` in :attr:`output_labels` order.

        Parameters
        ----------
        x, u : numpy.ndarray
            States and inputs, ``(n, m)``.
        V : numpy.ndarray
            Speed (m/s) ``(m,)``.
        curvature, cant : float
            The curve (1/m, m).
        ev : Evaluation, optional
            A full evaluation of the same points, if the caller has one.

        Returns
        -------
        numpy.ndarray
        """
        if ev is None or ev.wheels is None:
            ev = self.evaluate(x, u, V, curvature, cant, full=True)
        floor = self._floor @ ev.qdd if self._floor.size else None
        out = np.empty((len(self._spec), x.shape[1]))
        for k, s in enumerate(self._spec):
            if s[0] == "qdd":
                out[k] = floor[s[1]]
            elif s[0] == "wheel":
                out[k] = ev.wheels[s[1]][s[2]]
            else:
                out[k] = getattr(ev, s[0])[s[1]]
        return out

    # ------------------------------------------------------------------ Jacobian
    def jacobian(self, x, u, V, curvature: float = 0.0, cant: float = 0.0,
                 eps: float = 1e-7) -> np.ndarray:
        """Jacobian ``d xdot / d x`` by forward differences, all columns in one evaluation.

        Parameters
        ----------
        x : numpy.ndarray
            State ``(n_states,)``.
        u : numpy.ndarray
            Inputs ``(n_inputs,)``.
        V : float
            Speed (m/s).
        curvature, cant : float
            The curve (1/m, m).
        eps : float
            Relative step (of ``max(|x_i|, 1e-3)``).

        Returns
        -------
        numpy.ndarray
            ``(n_states, n_states)``.
        """
        x = np.asarray(x, float)
        h = eps * np.maximum(np.abs(x), 1e-3)
        cols = x[:, None] + np.diag(h)
        X = np.concatenate([x[:, None], cols], axis=1)
        U = np.repeat(np.asarray(u, float)[:, None], X.shape[1], axis=1)
        with blas_limits():
            F = self.rhs(X, U, np.full(X.shape[1], float(V)), curvature, cant)
        return (F[:, 1:] - F[:, :1]) / h[None, :]

    def jacobian_sparsity(self, V: float, seed: int = 0) -> np.ndarray:
        """Which entries of the Jacobian can be non-zero (boolean ``(n_states, n_states)``).

        The union of the non-zero patterns of finite-difference Jacobians at two random
        states with random track inputs (every coupling is then exercised; an exact zero
        at both is not a coincidence).

        Parameters
        ----------
        V : float
            Speed (m/s).
        seed : int
            Random state.

        Returns
        -------
        numpy.ndarray of bool
        """
        rng = np.random.default_rng(seed)
        pat = np.zeros((self.n_states,) * 2, dtype=bool)
        y_lim = 1e-3
        if self.wr.geometry is not None:
            y_lim = 0.2 * min(abs(b) for b in self.wr.geometry.y_range_m)
        for _ in range(2):
            x = np.concatenate([rng.uniform(-y_lim, y_lim, self.n_dof),
                                rng.uniform(-1e-2, 1e-2, self.n_dof),
                                rng.uniform(-1e-4, 1e-4, self.n_series)])
            u = np.zeros(self.n_inputs)
            u[:6 * self.n_ws] = rng.uniform(-1e-4, 1e-4, 6 * self.n_ws)
            pat |= self.jacobian(x, u, V) != 0
        return pat
