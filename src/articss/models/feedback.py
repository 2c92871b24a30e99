"""Closed loops as models of the protocol (:mod:`articss.models.base`): state feedback and
dynamic output feedback.

:class:`ClosedLoopLateral` (``u = -K x``, ``x = [q, q']``, ``K = [Kp, Kv]``) stays a
second-order model in the canonical speed form::

    M q'' + (C0 + B Kv + C1/V + C2 V) q' + (K + B Kp) q = 0

(the feedback does not depend on speed, so it joins the speed-independent terms), so every
analysis applies unchanged, the quadratic-pencil engines included.

:class:`OutputFeedbackLoop` (a strictly proper controller with its own states) is a
first-order model, ``A(V) = A0 + A1/V + A2 V`` of plant plus controller states: the speed
tools (:func:`articss.critical_speed` by dense eigen-solves or scan, :func:`articss.modes`,
:func:`articss.stability.locus.speed_locus`) take it; what needs ``M, C(V), K`` does not.
"""

from __future__ import annotations

import numpy as np

from ..checks import intended_speeds
from ..compat import deprecated_method
from ..signals import signal_names
from .base import FirstOrder, FirstOrderModel, SecondOrderModel

__all__ = ["ClosedLoopLateral", "closed_loop", "actuator_input_matrix", "OutputFeedbackLoop"]


def actuator_input_matrix(model) -> np.ndarray:
    """First-order input matrix ``[0; M^-1 F]`` of a model's force inputs.

    Parameters
    ----------
    model : SecondOrderModel
        The model.

    Returns
    -------
    numpy.ndarray
        ``2n x m``.
    """
    names, F = model.force_inputs()
    n = model.n_dof
    return np.vstack([np.zeros((n, len(names))), np.linalg.solve(model.M, F)])


class ClosedLoopLateral(SecondOrderModel):
    """A lateral model under fixed state feedback ``u = -K x``, usable by every analysis.

    With ``x = [q, q']`` and ``K = [Kp, Kv]`` the loop stays a second-order model in the
    canonical speed form::

        M q'' + (C0 + B Kv + C1/V + C2 V) q' + (K + B Kp) q = 0

    (the feedback does not depend on speed, so it joins the speed-independent terms), and
    :func:`articss.critical_speed`, :func:`articss.modes` and
    :func:`articss.stability.locus.speed_locus` apply unchanged.

    Parameters
    ----------
    model : SecondOrderModel
        The open-loop model (force inputs ``u``).
    K : array_like
        ``(n_inputs, 2 n)`` state-feedback gain.
    name : str, optional
        For plot titles.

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

    kind = "closed_loop"

    def __init__(self, model, K: np.ndarray, name: str | None = None):
        K = np.asarray(K, dtype=float)
        n = model.n_dof
        input_names, B = model.force_inputs()
        B = np.asarray(B, dtype=float)
        if K.shape != (len(input_names), 2 * n):
            raise ValueError(f"K must be {(len(input_names), 2 * n)}, got {K.shape}")
        self.model = model
        self.gain = K
        what = model.consist.describe() if model.consist is not None else (model.name or "")
        fo = model.first_order()
        # The first-order form keeps the feedback arithmetic A0 - B K (the model protocol's
        # ``first_order=`` hook), rather than M^-1 (K + B Kp) recomputed from the sums.
        super().__init__(model.dof_labels, model.M, np.asarray(model.K) + B @ K[:, :n],
                         np.asarray(model.C0) + B @ K[:, n:], model.C1, model.C2,
                         input_names=input_names, B=B, consist=model.consist,
                         name=name or f"closed loop, {what}",
                         first_order=FirstOrder(fo.A0 - actuator_input_matrix(model) @ K,
                                                fo.A1, fo.A2, fo.labels))

    def __repr__(self) -> str:
        what = self.consist.describe() if self.consist is not None else (self.name or "")
        return f"ClosedLoopLateral({what})"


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
        Accepted by :func:`articss.critical_speed` and :func:`articss.stability.locus.speed_locus`.
    """
    return ClosedLoopLateral(model, K)


def _plant_export(model, speed: float, outputs):
    """The plant at ``speed`` with its force inputs only, states ``[q, q']`` (the states the
    controller closes around), whatever track exports the model's kind adds."""
    return SecondOrderModel.state_space(model, speed, outputs)


class OutputFeedbackLoop(FirstOrderModel):
    """A lateral model under a fixed dynamic output-feedback controller, over speed.

    With plant states ``x = [q, q']``, measurements ``y = C(V) x + D u`` and a strictly
    proper controller ``xc' = Ak xc + Bk y``, ``u = Ck xc`` (positive feedback, the
    ``control.h2syn`` convention; ``Ak`` designed for ``D = 0``, i.e. the controller
    subtracts ``D u`` from its input), the closed loop is::

        [x ]'   [ A(V)      B Ck ] [x ]   [ B ]
        [xc]  = [ Bk C(V)   Ak   ] [xc] + [ 0 ] w

    ``A(V)`` and ``C(V)`` (accelerations are rows of ``A(V)``) are affine in ``1, 1/V, V``,
    so the loop has the exact canonical first-order form ``A0 + A1/V + A2 V``
    (:meth:`first_order`). Its inputs ``w`` are torques added to the controller's at the
    actuators (:attr:`input_names`, the plant's force inputs); its outputs are the plant's
    named outputs (:meth:`state_space`). It is a first-order model of the protocol, not a
    second-order one (the controller states have no mass matrix), so
    :func:`articss.critical_speed` uses dense eigen-solves of ``A(V)`` (``"dense"``,
    :class:`articss.stability.engines.FirstOrderSpectrum`) or ``"scan"``; ``"sparse"`` and
    ``"track"`` raise.

    Parameters
    ----------
    model : LateralModel
        Open-loop model (force inputs ``truckK_yaw_actuator``).
    controller : control.StateSpace
        Strictly proper controller, inputs the measurement signal names, outputs the
        actuator signal names.
    measurements : sequence of str
        Output names of ``model`` (``truckK.yaw_vel``, ``carK.y_acc``...), in the
        controller's input order.
    name : str, optional
        For titles.

    Attributes
    ----------
    model : LateralModel
        The open-loop plant.
    controller : control.StateSpace
    measurements : tuple of str
    n_controller_states : int
    dof_labels, input_names, consist
        As the plant.
    """

    kind = "output_feedback"

    def __init__(self, model, controller, measurements, name=None):
        Ak, Bk, Ck, Dk = (np.asarray(x, dtype=float) for x in
                          (controller.A, controller.B, controller.C, controller.D))
        if np.any(Dk != 0):
            raise ValueError("the controller must be strictly proper (D = 0)")
        self.model = model
        self.controller = controller
        self.measurements = tuple(measurements)
        names_in, F = model.force_inputs()
        if Ck.shape[0] != len(names_in) or Bk.shape[1] != len(self.measurements):
            raise ValueError(f"controller is {Ck.shape[0]}x{Bk.shape[1]}, expected "
                             f"{len(names_in)} outputs x {len(self.measurements)} inputs")
        fo = model.first_order()
        n2, nc = 2 * model.n_dof, Ak.shape[0]
        self._Bp = actuator_input_matrix(model)
        self._Ck = Ck
        # C(V) of the measurements: exact in the basis 1, 1/V, V (three speeds, one solve).
        sp = np.array([50.0, 100.0, 200.0])
        basis = np.column_stack([np.ones(3), 1 / sp, sp])
        with intended_speeds():  # sample speeds, not a user's (200 m/s is past the record)
            Cs = np.stack([np.asarray(_plant_export(model, v, list(self.measurements)).C)
                           for v in sp])
        coef = np.linalg.solve(basis, Cs.reshape(3, -1)).reshape(3, *Cs.shape[1:])
        check = np.asarray(_plant_export(model, 137.0, list(self.measurements)).C)
        if not np.allclose(coef[0] + coef[1] / 137.0 + coef[2] * 137.0, check,
                           rtol=1e-9, atol=1e-9 * max(1.0, np.abs(check).max())):
            raise ValueError("measurements are not affine in 1, 1/V, V")

        def block(Ap, Cm, with_ctrl):
            out = np.zeros((n2 + nc, n2 + nc))
            out[:n2, :n2] = Ap
            out[n2:, :n2] = Bk @ Cm
            if with_ctrl:
                out[:n2, n2:] = self._Bp @ Ck
                out[n2:, n2:] = Ak
            return out

        # plant plus controller states (2 n + n_c; the mode-shape labels are the plant
        # coordinates, the first n)
        self._fo = FirstOrder(block(fo.A0, coef[0], True), block(fo.A1, coef[1], False),
                              block(fo.A2, coef[2], False), fo.labels)
        self.dof_labels = tuple(model.dof_labels)
        self.input_names = tuple(names_in)
        self.consist = model.consist
        self.name = name or "output feedback"
        self.n_controller_states = nc
        ctrl = getattr(controller, "name", None) or "controller"
        self._states = tuple(model.state_labels) + tuple(
            signal_names(f"{ctrl}_{s}" for s in controller.state_labels))

    def first_order(self) -> FirstOrder:
        """Exact canonical form of plant plus controller states.

        Returns
        -------
        FirstOrder
            ``(2 n + n_c)`` states, the plant coordinates first.
        """
        return self._fo

    @property
    def state_labels(self) -> tuple[str, ...]:
        """Plant states ``<q>``, ``<q>_dot``, then ``<controller>_<state>``."""
        return self._states

    @property
    def output_names(self) -> tuple[str, ...]:
        """The plant's named outputs (seen through the loop)."""
        return tuple(self.model.output_names)

    def state_space(self, speed: float, outputs=None):
        """The closed loop at ``speed`` as a named ``control.StateSpace``.

        Parameters
        ----------
        speed : float
            m/s.
        outputs : str or sequence of str, optional
            ``"states"`` (default): every state, the controller's included; ``"positions"``
            or output names of the plant (:attr:`output_names`, with ``_vel``/``_acc``).

        Returns
        -------
        control.StateSpace
            States :attr:`state_labels`; inputs the actuator torques added to the
            controller's (:attr:`input_names`); outputs as requested (accelerations see the
            added torques directly).

        See Also
        --------
        control.ss
        """
        import control

        A = self.state_matrix(speed)
        m = len(self.input_names)
        B = np.vstack([self._Bp, np.zeros((self.n_controller_states, m))])
        if outputs is None or (isinstance(outputs, str) and outputs == "states"):
            C, D, names = np.eye(A.shape[0]), np.zeros((A.shape[0], m)), self._states
        else:
            plant = _plant_export(self.model, speed, outputs)
            Cp, Dp = np.asarray(plant.C), np.asarray(plant.D)
            # u = Ck xc + w: the controller's torques pass the plant's feedthrough too
            C, D = np.hstack([Cp, Dp @ self._Ck]), Dp
            names = list(plant.output_labels)
        return control.ss(A, B, C, D, states=list(self._states),
                          inputs=signal_names(self.input_names, "input"),
                          outputs=signal_names(names, "output"), name=self.system_name(speed))

    def spectral_abscissa(self, speed: float) -> float:
        """Deprecated (``FutureWarning``): call
        :func:`articss.stability.search.spectral_abscissa` ``(loop, speed)``.

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        float
            Largest real part of the closed-loop eigenvalues (1/s).
        """
        alpha = deprecated_method("OutputFeedbackLoop.spectral_abscissa()",
                                  "articss.stability.search:spectral_abscissa",
                                  "articss.stability.search.spectral_abscissa(loop, speed)")
        return alpha(self, speed)

    def critical_speed(self, vmin_kmh: float = 100.0, vmax_kmh: float = 600.0,
                       step_kmh: float = 10.0, tol_kmh: float = 0.01):
        """Deprecated (``FutureWarning``): call :func:`articss.critical_speed` ``(loop,
        vmin_kmh=100, vmax_kmh=600, step_kmh=10, method="scan")``, which this returns.

        Parameters
        ----------
        vmin_kmh, vmax_kmh : float
            Range (km/h).
        step_kmh : float
            Grid step (km/h).
        tol_kmh : float
            Root tolerance (km/h).

        Returns
        -------
        CriticalSpeedResult
        """
        search = deprecated_method(
            "OutputFeedbackLoop.critical_speed()", "articss.stability.search:critical_speed",
            "articss.critical_speed(loop, vmin_kmh=100, vmax_kmh=600, step_kmh=10, "
            "method='scan')")
        return search(self, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh, tol_kmh=tol_kmh,
                      step_kmh=step_kmh, method="scan")

    def __repr__(self) -> str:
        what = self.consist.describe() if self.consist is not None else (self.name or "")
        return f"OutputFeedbackLoop({what}, {self.n_controller_states} controller states)"

