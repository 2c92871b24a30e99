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

import abc
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..checks import check_dense_fits, check_frequencies, check_speed
from ..compat import DeprecatedAttribute
from ..signals import resolve_label, signal_names, speed_tag, state_names
from .assembly import CanonicalMatrices
from .channels import OutputSet, OutputTerms, TrackInputs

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

_SECOND_ORDER_ADVICE = ("ask isinstance(model, articss.SecondOrderModel) (the second-order "
                        "matrices M, C(V), K) instead")


def state_matrix_of(Minv: np.ndarray, K: np.ndarray, C: np.ndarray) -> np.ndarray:
    """First-order state matrix ``[[0, I], [-M^-1 K, -M^-1 C]]`` of states ``[q, q']``.

    Parameters
    ----------
    Minv : numpy.ndarray
        ``M^-1`` (``n x n``).
    K, C : numpy.ndarray
        Stiffness and damping (``n x n``).

    Returns
    -------
    numpy.ndarray
        ``2n x 2n``.
    """
    n = K.shape[0]
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv @ K
    A[n:, n:] = -Minv @ C
    return A


class FirstOrderForm(abc.ABC):
    """The first-order form of a model over speed: ``A(V)``, ``dA/dV``, mode-shape labels.

    What every speed tool reads (:meth:`FirstOrderModel.first_order`). The states are ordered
    with the :attr:`labels` coordinates first, so that the first ``len(labels)`` entries of
    an eigenvector are its mode shape. Two forms: :class:`FirstOrder` (canonical
    ``A0 + A1/V + A2 V``, exact derivative) and
    :class:`articss.models.speed_families.SampledFirstOrder` (``A(V)`` sampled from a
    callable, derivative by central differences).

    Attributes
    ----------
    labels : tuple of str
        Mode-shape coordinate labels (the first states).
    derivative : str
        How :meth:`dA` is computed (repeated in the notes of results).
    """

    labels: tuple[str, ...]
    derivative: ClassVar[str]

    @abc.abstractmethod
    def A(self, speed: float | None) -> np.ndarray:
        """State matrix at ``speed``.

        Parameters
        ----------
        speed : float or None
            m/s; None only for a speed-independent form (its constant matrix).

        Returns
        -------
        numpy.ndarray
        """

    @abc.abstractmethod
    def dA(self, speed: float) -> np.ndarray:
        """Derivative of the state matrix with respect to speed (per m/s).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """

    @property
    @abc.abstractmethod
    def n_states(self) -> int:
        """Number of states."""

    @property
    @abc.abstractmethod
    def speed_dependent(self) -> bool:
        """True if ``A`` depends on speed."""


@dataclass(frozen=True)
class FirstOrder(FirstOrderForm):
    """``A(V) = A0 + A1/V + A2 V`` (V in m/s): the canonical form, exact derivative.

    Attributes
    ----------
    A0, A1, A2 : numpy.ndarray
        ``N x N`` (1/s, m/s², 1/m); ``N = 2n`` for states ``[q, q']``, more for a loop with
        controller states.
    labels : tuple of str
        Coordinate labels (the first ``n`` states).
    """

    A0: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    labels: tuple[str, ...]

    derivative: ClassVar[str] = "exact (canonical A0 + A1/V + A2 V)"

    def A(self, speed: float | None) -> np.ndarray:  # documented by FirstOrderForm.A
        if speed is None:
            if self.speed_dependent:
                raise ValueError("this first-order form depends on speed; give speed (m/s)")
            return self.A0
        return self.A0 + self.A1 / speed + self.A2 * speed

    def dA(self, speed: float) -> np.ndarray:  # documented by FirstOrderForm.dA
        return -self.A1 / speed**2 + self.A2

    @property
    def n_states(self) -> int:
        """Number of states (``A0`` is ``n_states x n_states``)."""
        return int(self.A0.shape[0])

    @property
    def speed_dependent(self) -> bool:
        """True if ``A1`` or ``A2`` is non-zero."""
        return bool(np.any(self.A1) or np.any(self.A2))


class FirstOrderModel(abc.ABC):
    """A linear model over forward speed known by its first-order form: the protocol.

    ``x' = A(V) x + B(V) u``, ``y = C(V) x + D(V) u`` with named states, inputs and
    outputs; the first :attr:`n_dof` states are the mode-shape coordinates
    :attr:`dof_labels`. See the module docstring for the kinds and who reads what.

    A subclass gives :meth:`first_order`, :attr:`state_labels`, :attr:`output_names` and
    :meth:`state_space`, and sets :attr:`dof_labels`, :attr:`input_names`, :attr:`name` and
    :attr:`consist`; everything else here follows from them.

    Attributes
    ----------
    kind : str
        Short kind used in system names and messages (``"lateral"``, ``"family"`` ...).
    mode_kind : str
        ``"lateral"`` or ``"vertical"``: the report figure style of its modes
        (:attr:`articss.stability.modal.Mode.kind`).
    dof_labels : tuple of str
        Mode-shape coordinates, the first states.
    input_names : tuple of str
        Named inputs of the default export :meth:`state_space` (actuators, or the vertical
        model's per-wheelset track inputs); empty for a model without.
    name : str or None
        Used in system names and plot titles.
    consist : Consist or None
        The consist the model describes (positions, plots); None for a model without one.
    """

    kind = "model"
    mode_kind = "lateral"
    dof_labels: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()
    name: str | None = None
    consist = None
    #: Deprecated (``FutureWarning``): ``isinstance(model, SecondOrderModel)``.
    second_order = DeprecatedAttribute(False, _SECOND_ORDER_ADVICE)

    # ------------------------------------------------------------------ what a kind gives
    @abc.abstractmethod
    def first_order(self) -> FirstOrderForm:
        """The first-order form: ``A(V)``, ``dA/dV``, the mode-shape labels.

        Returns
        -------
        FirstOrderForm
            :class:`FirstOrder` (exact) or a sampled form; states with the coordinates first.
        """

    @property
    @abc.abstractmethod
    def state_labels(self) -> tuple[str, ...]:
        """State names of :meth:`state_space` (the order of :meth:`state_matrix`)."""

    @property
    @abc.abstractmethod
    def output_names(self) -> tuple[str, ...]:
        """Named outputs :meth:`state_space` can export."""

    @abc.abstractmethod
    def state_space(self, speed: float | None = None, outputs=None):
        """Export the model at ``speed`` as a named ``control.StateSpace``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.
        outputs : str or sequence of str, optional
            Output names (:attr:`output_names`), or ``"states"``; the default is the kind's.

        Returns
        -------
        control.StateSpace
            States :attr:`state_labels`, inputs :attr:`input_names`, named outputs (every
            name by :func:`articss.signals.signal_name`).

        See Also
        --------
        control.ss
        """

    # ------------------------------------------------------------------ what follows
    @property
    def n_dof(self) -> int:
        """Number of mode-shape coordinates."""
        return len(self.dof_labels)

    @property
    def n_states(self) -> int:
        """Number of states."""
        return self.first_order().n_states

    @property
    def speed_dependent(self) -> bool:
        """True if the state matrix depends on speed."""
        return self.first_order().speed_dependent

    def _speed(self, speed, what: str):
        if speed is None:
            if self.speed_dependent:
                raise ValueError(f"{what}: this model depends on speed; give speed (m/s)")
            return None
        return check_speed(speed)

    def state_matrix(self, speed: float | None = None) -> np.ndarray:
        """State matrix ``A`` at ``speed``, states :attr:`state_labels`.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.

        Returns
        -------
        numpy.ndarray
            ``n_states x n_states``.
        """
        return self.first_order().A(self._speed(speed, "state_matrix"))

    def dof_index(self, label: str) -> int:
        """Index of mode-shape coordinate ``label``.

        Parameters
        ----------
        label : str
            Coordinate label, dotted (``truck1.ws1.y``) or in the signal form of the
            exported systems (``truck1_ws1_y``, :mod:`articss.signals`).

        Returns
        -------
        int
        """
        return self.dof_labels.index(resolve_label(label, self.dof_labels, "coordinate"))

    def dof_positions(self) -> np.ndarray | None:
        """Longitudinal position (m, rearward from truck 1) of each coordinate's body.

        Returns
        -------
        numpy.ndarray or None
            One position per coordinate; None for a model without a consist.
        """
        c = self.consist
        if c is None:
            return None
        pos = c.body_positions()
        try:
            return np.array([pos[label.split(".")[0]] for label in self.dof_labels], dtype=float)
        except KeyError as exc:  # pragma: no cover - labels and consist come from one place
            raise ValueError(f"coordinate {exc.args[0]!r} has no body position") from exc

    def system_name(self, speed: float | None = None, tag: str | None = None) -> str:
        """Name of an exported system: the model kind, a tag and the speed.

        Parameters
        ----------
        speed : float, optional
            m/s.
        tag : str, optional
            Extra fragment (e.g. ``"pade6"``).

        Returns
        -------
        str
            ``kind[_tag][_speed]``, e.g. ``vertical_pade6_300kmh``.
        """
        parts = [self.kind] + ([tag] if tag else []) + ([speed_tag(speed)] if speed else [])
        return "_".join(parts)

    def _omega(self, omega, frequencies_hz) -> np.ndarray:
        """Angular frequencies (rad/s) from exactly one of ``omega`` and ``frequencies_hz``."""
        if (omega is None) == (frequencies_hz is None):
            raise ValueError("frequency_response: give exactly one of omega= (rad/s) and "
                             "frequencies_hz= (Hz)")
        if omega is not None:
            return check_frequencies(omega, "omega (rad/s)")
        return 2 * np.pi * check_frequencies(frequencies_hz, "frequencies_hz")

    def frequency_response(self, speed: float | None = None, *, omega=None,
                           frequencies_hz=None, outputs=None, inputs=None):
        """Frequency responses of :meth:`state_space` at ``speed``: ``C (jwI - A)^-1 B + D``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.
        omega : array_like, optional
            Angular frequencies (rad/s), >= 0 (exactly one of ``omega`` and
            ``frequencies_hz``).
        frequencies_hz : array_like, optional
            Frequencies (Hz), >= 0.
        outputs : str or sequence of str, optional
            As :meth:`state_space` (default its default outputs).
        inputs : str or sequence of str, optional
            Input names (:attr:`input_names`, dotted or signal form); default all.

        Returns
        -------
        control.FrequencyResponseData
            Named inputs and outputs, frequencies ``omega`` (rad/s).

        See Also
        --------
        control.frequency_response, control.FrequencyResponseData
        """
        from .frequency import first_order_response

        w = self._omega(omega, frequencies_hz)
        sys = self.state_space(speed) if outputs is None else self.state_space(speed, outputs)
        return first_order_response(sys, w, inputs, self.system_name(speed))

    def __repr__(self) -> str:
        what = self.consist.describe() if self.consist is not None else (self.name or "")
        return f"{type(self).__name__}({what}, {self.n_dof} DOF)"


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
    second_order = DeprecatedAttribute(True, _SECOND_ORDER_ADVICE)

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
    def descriptor(self, speed: float | None = None, outputs="states"):
        """Descriptor export ``E x' = A x + B u`` with ``E = blockdiag(I, M)``: no ``M^-1``.

        Parameters
        ----------
        speed : float, optional
            m/s; may be omitted for a speed-independent model.
        outputs : {"states", "positions"} or str or sequence of str
            As :meth:`state_space`; ``_acc`` outputs add algebraic acceleration states.

        Returns
        -------
        articss.models.descriptor.Descriptor
            Named matrices, ``.frequency_response(omega)`` and ``.to_statespace()``.

        See Also
        --------
        control.ss
        """
        from .descriptor import descriptor

        return descriptor(self, speed, outputs)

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
