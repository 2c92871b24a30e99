"""The model protocol of every analysis: one first-order base, one second-order extension.

:class:`FirstOrderModel` is the protocol: a linear model over forward speed ``V`` (m/s),
``x' = A(V) x + B(V) u``, ``y = C(V) x + D(V) u``, known by its first-order form
(:meth:`~FirstOrderModel.first_order`: ``A(V)``, ``dA/dV``, the labels of the mode-shape
coordinates, which are the first states), named states, inputs and outputs, its export at a
speed (:meth:`~FirstOrderModel.state_space`) and its frequency response. The speed tools
(:func:`articss.modes`, :func:`articss.critical_speed` by dense eigen-solves or scan,
:func:`articss.stability.locus.speed_locus`) need nothing more. Kinds known by this form
only: :class:`articss.models.feedback.OutputFeedbackLoop` (controller states) and
:class:`articss.models.speed_families.SpeedFamily` (a callable ``V -> control.StateSpace``).

:class:`SecondOrderModel` extends it with the second-order form that describes every state::

    M q'' + (C0 + C1/V + C2 V) q' + K q = F u + D(V) w' + E w

with coordinates ``q`` (:attr:`~SecondOrderModel.dof_labels`), force inputs ``u``
(:meth:`~SecondOrderModel.force_inputs`) and per-wheelset track inputs ``w``
(:meth:`~SecondOrderModel.track_inputs`, :class:`articss.models.channels.TrackInputs`,
``D(V) = D0 + D1/V + D2 V``): matrices at a speed, sparse forms, named outputs over the
coordinates (:class:`OutputSet`: ``name``, and exact derivatives ``name_vel``,
``name_acc``), the descriptor export and track-driven frequency responses. Its kinds: the
lateral and vertical models, :class:`articss.models.feedback.ClosedLoopLateral`, a user's own
matrices. Analyses that need the second-order form (the quadratic-pencil engines of
:func:`articss.critical_speed`, forced responses, design) ask
``isinstance(model, SecondOrderModel)``. Speed enters in canonical form only, so analyses over
speed never re-assemble and have exact speed derivatives (:class:`FirstOrder`).

A new kind is one subclass of either: a first-order kind gives :meth:`first_order`,
:attr:`state_labels`, :attr:`output_names` and :meth:`state_space`; a second-order kind gives
its matrices to the constructor and overrides what differs. No subclass switches off what it
inherits (``tests/models/test_base.py`` checks it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..checks import check_dense_fits
from ..compat import DeprecatedAttribute
from ..signals import signal_names, speed_tag, state_names
from .assembly import CanonicalMatrices
from .channels import OutputSet, OutputTerms, TrackInputs
from .protocol import (
    SECOND_ORDER_ADVICE,
    FirstOrder,
    FirstOrderForm,
    FirstOrderModel,
    state_matrix_of,
)

__all__ = ["FirstOrderForm", "FirstOrder", "FirstOrderModel", "OutputSet", "OutputTerms",
           "TrackInputs", "SecondOrderModel", "DELAYS", "speed_tag", "state_matrix_of"]

#: Delay treatments, one vocabulary for every export: ``"none"`` (one input per wheelset and
#: track signal, each to be driven by its own delayed track), ``"pade"`` (per-gap Padé blocks,
#: one input per track signal; :mod:`articss.models.track_input`), ``"exact"``
#: (``exp(-j omega tau)``, frequency domain only).
DELAYS = ("none", "pade", "exact")

#: Frequency-response solvers (:mod:`articss.models.frequency`).
FR_METHODS = ("auto", "modal", "direct", "sparse", "banded")

# ``method="auto"`` of the frequency response: modal superposition up to this many
# coordinates (about 120 vertical cars), banded LUs above (docs/performance.md).
_AUTO_MODAL_MAX_DOF = 360


class SecondOrderModel(FirstOrderModel):
    """A linear second-order model in canonical speed form: the protocol's extension.

    Parameters
    ----------
    dof_labels : sequence of str
        Coordinate labels, matrix order.
    M, K, C0 : array_like
        Mass, stiffness and speed-independent damping matrices (SI, ``n x n``).
    C1, C2 : array_like, optional
        Damping terms ``C1/V`` and ``C2 V`` (default zero: a speed-independent model).
    input_names : sequence of str, optional
        Force (actuator) input labels.
    B : array_like, optional
        ``n x m`` generalised-force matrix of the force inputs.
    consist : Consist, optional
        The consist the model describes (positions, plots); None for a user's own matrices.
    sparse : mapping, optional
        Sparse forms of ``M, K0, C0, C1, C2`` if the caller has them (else made from the dense
        ones on first use).
    name : str, optional
        Used in system names and plot titles.
    first_order : FirstOrder, optional
        The first-order form of the states ``[q, q']``, when the caller has it exactly (a
        closed loop keeps its feedback arithmetic ``A0 - B K``): returned by
        :meth:`first_order` and used by :meth:`state_matrix` instead of one made from
        ``M, C, K``. A model with more states than ``[q, q']`` (controller states) is a
        :class:`FirstOrderModel`, not a second-order one.

    Attributes
    ----------
    dof_labels : tuple of str
    M, K, C0, C1, C2 : numpy.ndarray
    input_names : tuple of str
        Force inputs.
    B : numpy.ndarray
    consist : Consist or None
    outputs : OutputSet
        Named outputs; every coordinate is one (displacement) output by default.
    """

    #: Deprecated (``FutureWarning``): ``isinstance(model, SecondOrderModel)``.
    second_order = DeprecatedAttribute(True, SECOND_ORDER_ADVICE)

    def __init__(self, dof_labels: Sequence[str], M, K, C0, C1=None, C2=None, *,
                 input_names: Sequence[str] = (), B=None, consist=None,
                 sparse: Mapping | None = None, name: str | None = None,
                 first_order: FirstOrder | None = None):
        self.dof_labels = tuple(str(s) for s in dof_labels)
        n = len(self.dof_labels)
        if len(set(self.dof_labels)) != n:
            raise ValueError("coordinate labels must be unique")

        self._mats = CanonicalMatrices(n, {"M": M, "K0": K, "C0": C0, "C1": C1, "C2": C2},
                                       sparse)
        self.input_names = tuple(input_names)
        import scipy.sparse as sp

        self._B = (np.zeros((n, 0)) if B is None else
                   (sp.csr_matrix(B, dtype=float) if sp.issparse(B) else
                    np.asarray(B, dtype=float)))
        if self._B.shape != (n, len(self.input_names)):
            raise ValueError(f"B must be {n} x {len(self.input_names)}, got {self._B.shape}")
        self.consist = consist
        self.name = name
        self._minv = None
        if first_order is not None and first_order.A0.shape != (2 * n, 2 * n):
            raise ValueError(f"first_order must describe the states [q, q'] ({2 * n} x {2 * n}), "
                             f"got {first_order.A0.shape}: a model with more states is a "
                             "FirstOrderModel")
        self._first_order = first_order
        self._given_first_order = first_order is not None
        self._modal: dict = {}
        self.outputs = OutputSet(n)
        for i, label in enumerate(self.dof_labels):
            self.outputs.add(label, {i: 1.0})

    # ------------------------------------------------------------------ matrices
    @property
    def B(self) -> np.ndarray:
        """``n x m`` generalised-force matrix of the force inputs, dense (made on first use)."""
        if not isinstance(self._B, np.ndarray):
            check_dense_fits(self.n_dof, len(self.input_names), "force-input matrix")
            self._B = self._B.toarray()
        return self._B

    @property
    def M(self) -> np.ndarray:
        """Mass matrix (kg, kg m^2), dense (made on first use for a sparse model)."""
        return self._mats.dense("M")

    @property
    def K(self) -> np.ndarray:
        """Stiffness matrix (N/m ...), dense."""
        return self._mats.dense("K0")

    @property
    def C0(self) -> np.ndarray:
        """Speed-independent damping matrix (N s/m ...), dense."""
        return self._mats.dense("C0")

    @property
    def C1(self) -> np.ndarray:
        """Damping ``C1/V`` term (N ...), dense."""
        return self._mats.dense("C1")

    @property
    def C2(self) -> np.ndarray:
        """Damping ``C2 V`` term (N s^2/m ...), dense."""
        return self._mats.dense("C2")

    @property
    def speed_dependent(self) -> bool:
        """True if the matrices depend on speed (``C1`` or ``C2`` non-zero)."""
        return self._mats.speed_dependent

    @property
    def n_states(self) -> int:
        """Number of states, ``2 n`` (``[q, q']``)."""
        return 2 * self.n_dof

    @property
    def state_labels(self) -> tuple[str, ...]:
        """State names ``<q>``, ``<q>_dot`` (:func:`articss.signals.state_names`)."""
        return tuple(state_names(self.dof_labels))

    def damping(self, speed: float | None = None) -> np.ndarray:
        """Damping matrix ``C0 + C1/V + C2 V`` at ``speed``.

        Parameters
        ----------
        speed : float, optional
            m/s (> 0); may be omitted for a speed-independent model.

        Returns
        -------
        numpy.ndarray
            N s/m and consistent units.
        """
        v = self._speed(speed, "damping")
        if v is None or not self.speed_dependent:
            return self.C0
        return self.C0 + self.C1 / v + self.C2 * v

    def matrices(self, speed: float | None = None):
        """Second-order matrices at a forward speed.

        Parameters
        ----------
        speed : float, optional
            m/s (> 0); may be omitted for a speed-independent model.

        Returns
        -------
        M, C, K : numpy.ndarray
            ``M q'' + C q' + K q = F u + D w' + E w`` (SI).
        """
        self._speed(speed, "matrices")
        return self.M, self.damping(speed), self.K

    def sparse_matrices(self) -> dict:
        """The canonical matrices as scipy CSR matrices (for long consists).

        Returns
        -------
        dict of str -> scipy.sparse.csr_matrix
            Keys ``"M", "K0", "C0", "C1", "C2"``.
        """
        return self._mats.sparse()

    def mass_inverse(self) -> np.ndarray:
        """``M^-1`` (cached; ``numpy.linalg.inv``).

        Returns
        -------
        numpy.ndarray
        """
        if self._minv is None:
            self._minv = np.linalg.inv(self.M)
        return self._minv

    def first_order(self) -> FirstOrder:
        """Canonical first-order form ``A(V) = A0 + A1/V + A2 V`` (cached).

        Returns
        -------
        FirstOrder
            States ``[q, q']``.
        """
        if self._first_order is None:
            n = self.n_dof
            check_dense_fits(2 * n, 2 * n, f"first-order form of a {n}-coordinate model",
                             count=4)
            Minv = np.linalg.inv(self.M)
            A0 = state_matrix_of(Minv, self.K, self.C0)
            A1 = np.zeros_like(A0)
            A1[n:, n:] = -Minv @ self.C1
            A2 = np.zeros_like(A0)
            A2[n:, n:] = -Minv @ self.C2
            self._first_order = FirstOrder(A0, A1, A2, self.dof_labels)
        return self._first_order

    def state_matrix(self, speed: float | None = None) -> np.ndarray:
        """First-order state matrix ``A`` for states ``[q, q']``, from ``M, C(V), K``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.

        Returns
        -------
        numpy.ndarray
            ``2n x 2n``: ``[[0, I], [-M^-1 K, -M^-1 C(V)]]``, or the given exact form.
        """
        if self._given_first_order:
            return super().state_matrix(speed)
        M, C, K = self.matrices(speed)
        return state_matrix_of(self.mass_inverse(), K, C)

    # ------------------------------------------------------------------ inputs, outputs
    def force_inputs(self) -> tuple[tuple[str, ...], np.ndarray]:
        """Force (actuator) inputs.

        Returns
        -------
        names : tuple of str
        F : numpy.ndarray
            ``n x m`` generalised-force matrix.
        """
        return self.input_names, self.B

    def track_inputs(self) -> TrackInputs | None:
        """Track inputs (one per wheelset), or None if the model has none.

        Returns
        -------
        TrackInputs or None
        """
        return None

    @property
    def output_names(self) -> tuple[str, ...]:
        """All output names (displacements, then ``_vel``, then ``_acc``)."""
        return self.outputs.names

    def resolve_outputs(self, outputs=None) -> tuple[list[str], np.ndarray, np.ndarray]:
        """Names, displacement rows and derivative orders of ``outputs``.

        Parameters
        ----------
        outputs : None, str or sequence of str
            See :meth:`OutputSet.resolve`.

        Returns
        -------
        names : list of str
        rows : numpy.ndarray
        orders : numpy.ndarray
        """
        return self.outputs.resolve(outputs)

    # ------------------------------------------------------------------ exports
    def descriptor(self, speed: float | None = None, outputs="states", *, inputs=None,
                   delay: str | None = None, order: int | None = None):
        """Descriptor export ``E x' = A x + B u``, a ``control.LTI``: no ``M^-1``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model driven by its force inputs.
        outputs : {"states", "positions"} or str or sequence of str
            As :meth:`state_space`; ``_acc`` outputs add algebraic acceleration states.
        inputs : str or sequence of str, optional
            Input names (signal or dotted form); default every input of the export.
        delay : {None, "none", "pade"}
            ``None`` (default): the force inputs, ``E = blockdiag(I, M)``. ``"none"``: the
            per-wheelset track inputs, then the force inputs. ``"pade"``: the track signals
            at the leading wheelset through per-gap Padé blocks, then the force inputs. With
            track inputs the states are ``[pade*, q, p]`` (``p = M q' - D u``, ``<q>_mom``)
            and the algebraic velocities ``<q>_dot`` (:mod:`articss.models.descriptor`).
        order : int, optional
            Padé order per gap (``delay="pade"``).

        Returns
        -------
        articss.models.descriptor.Descriptor
            A ``control.LTI``: ``control.frequency_response(d, omega)`` (a named FRD),
            ``control.bode_plot(d)``, ``d.poles()`` (generalised eigenvalues),
            ``d.dcgain()``, ``d.to_statespace()``.

        See Also
        --------
        control.ss, control.frequency_response
        """
        from .descriptor import descriptor

        self._speed(speed, "descriptor")
        return descriptor(self, speed, outputs, inputs=inputs, delay=delay, order=order)

    def state_space(self, speed: float | None = None, outputs="states"):
        """Export the model at ``speed`` as a named ``control.StateSpace``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.
        outputs : {"states", "positions"} or str or sequence of str
            ``"states"`` (default): every state is an output; ``"positions"``: the
            coordinates; or output names (:attr:`output_names`, with ``_vel``/``_acc``).
            Outputs with a track part (relative displacements, wheel-rail forces) see the
            track at rest: this export has the force inputs only.

        Returns
        -------
        control.StateSpace
            States ``<q>`` and ``<q>_dot`` (``truck1_ws1_y``, ``truck1_ws1_y_dot``: every
            name by :func:`articss.signals.signal_name`); the force inputs; outputs as
            requested. Accelerations see the force inputs directly (feedthrough
            ``o M^-1 F``).

        See Also
        --------
        control.ss
        """
        import control

        self._speed(speed, "state_space")
        A = self.state_matrix(speed)
        n = self.n_dof
        Minv = self.mass_inverse()
        names_in, F = self.force_inputs()
        MiF = Minv @ F
        B = np.vstack([np.zeros((n, len(names_in))), MiF])
        # one naming rule for states, inputs and outputs (articss.signals): python-control
        # forbids '.' in signals and interconnect prefixes states with "<system>_"
        states = state_names(self.dof_labels)
        if isinstance(outputs, str) and outputs == "states":
            C = np.eye(2 * n)
            out_names = list(states)
            D = np.zeros((C.shape[0], B.shape[1]))
        elif isinstance(outputs, str) and outputs == "positions":
            C = np.hstack([np.eye(n), np.zeros((n, n))])
            out_names = signal_names(self.dof_labels)
            D = np.zeros((C.shape[0], B.shape[1]))
        else:
            terms = self.outputs.terms(outputs, speed)
            names = terms.names
            C, D = terms.state_rows(A[n:], MiF)
            out_names = signal_names(names)
        return control.ss(A, B, C, D, states=states, inputs=signal_names(names_in, "input"),
                          outputs=signal_names(out_names, "output"),
                          name=self.system_name(speed))

    def frequency_response(self, speed: float | None, *legacy, omega=None, frequencies_hz=None,
                           outputs=None, inputs=None, delay: str = "exact",
                           order: int | None = None, method: str = "auto"):
        """Frequency responses from the track or the force inputs to named outputs.

        The frequencies are keyword-only: ``omega=`` in rad/s as in python-control's
        ``control.frequency_response(sys, omega)``, or ``frequencies_hz=`` in Hz (exactly
        one). The former positional form ``frequency_response(V, f_hz, outputs)`` still
        reads ``f_hz`` in Hz, with a ``FutureWarning``, and becomes an error in the next
        release (never silently rad/s).

        Parameters
        ----------
        speed : float
            Forward speed (m/s), > 0 (may be None for a speed-independent model driven by
            its force inputs only).
        *legacy
            Deprecated positional ``frequencies_hz`` (Hz) and ``outputs``.
        omega : array_like, optional
            Angular frequencies (rad/s), >= 0.
        frequencies_hz : array_like, optional
            Frequencies (Hz), >= 0.
        outputs : str or sequence of str, optional
            Output names; default all displacement outputs. ``_acc`` outputs are
            ``-omega^2`` times the displacement, ``_vel`` outputs ``j omega`` times; outputs
            that see the track directly (relative displacements, wheel-rail forces) add
            their feedthrough of the delayed per-wheelset track inputs.
        inputs : str or sequence of str, optional
            Input names: track signals (``"z_track"`` of the vertical model,
            ``"track_alignment"``, ``"track_crosslevel"`` of the lateral one: the track under
            the leading wheelset, each wheelset seeing it later by its delay) and/or force
            inputs. Default: every track signal if the model has track inputs, else every
            force input.
        delay : {"exact", "pade"}
            Track delays: ``exp(-j omega tau_k)`` per wheelset (default), or the per-gap
            Padé cascade of :meth:`state_space` (for comparison).
        order : int, optional
            Padé order for ``delay="pade"`` (default
            :data:`articss.models.track_input.DEFAULT_PADE_ORDER`, as :meth:`state_space`).
        method : {"auto", "modal", "direct", "sparse", "banded"}
            Solver (:mod:`articss.models.frequency`): ``"modal"`` (one eigen-decomposition, cached;
            cost per frequency ~ outputs x modes), ``"direct"`` (batched dense solves),
            ``"sparse"`` (one sparse LU per frequency), ``"banded"`` (one banded LAPACK LU
            per frequency after a bandwidth-reducing order, O(n)). ``"auto"``: ``"modal"`` up
            to 360 coordinates, ``"banded"`` above.

        Returns
        -------
        control.FrequencyResponseData
            Named inputs and outputs (:func:`articss.signals.signal_name`), frequencies
            ``omega`` (rad/s).

        Raises
        ------
        ValueError
            Neither or both of ``omega`` and ``frequencies_hz``, bad frequencies, names or
            speed.

        See Also
        --------
        control.frequency_response, control.FrequencyResponseData
        """
        from . import frequency
        from .track_input import DEFAULT_PADE_ORDER

        if speed is not None:
            self._speed(speed, "frequency_response")
        if legacy:
            from ..compat import legacy_positional

            old = legacy_positional(
                f"{type(self).__name__}.frequency_response", legacy,
                ("frequencies_hz", "outputs"),
                {"frequencies_hz": frequencies_hz, "outputs": outputs},
                "pass omega= (rad/s, as python-control) or frequencies_hz= (Hz) by keyword")
            if omega is not None and "frequencies_hz" in old:
                raise TypeError("frequency_response: positional frequencies (Hz) and omega= "
                                "both given")
            frequencies_hz = old.get("frequencies_hz", frequencies_hz)
            outputs = old.get("outputs", outputs)
        w = self._omega(omega, frequencies_hz)
        if method not in FR_METHODS:
            raise ValueError(f"method must be one of {FR_METHODS}, got {method!r}")
        if method == "auto":
            method = "modal" if self.n_dof <= _AUTO_MODAL_MAX_DOF else "banded"
        return frequency.second_order_response(self, speed, w, outputs, inputs, delay,
                                               DEFAULT_PADE_ORDER if order is None else order,
                                               method, self._modal)
