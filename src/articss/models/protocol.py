"""The first-order protocol of every model: ``FirstOrderModel``, ``FirstOrderForm``, ``FirstOrder``.

:class:`FirstOrderModel` is the protocol: a linear model over forward speed ``V`` (m/s),
``x' = A(V) x + B(V) u``, ``y = C(V) x + D(V) u``, known by its first-order form
(:meth:`~FirstOrderModel.first_order`: ``A(V)``, ``dA/dV``, the labels of the mode-shape
coordinates, which are the first states), named states, inputs and outputs, its export at a
speed (:meth:`~FirstOrderModel.state_space`) and its frequency response. The speed tools
(:func:`articss.modes`, :func:`articss.critical_speed` by dense eigen-solves or scan,
:func:`articss.stability.locus.speed_locus`) need nothing more. Kinds known by this form
only: :class:`articss.models.feedback.OutputFeedbackLoop` (controller states) and
:class:`articss.models.speed_families.SpeedFamily` (a callable ``V -> control.StateSpace``).
Its second-order extension is :class:`articss.models.base.SecondOrderModel`, which also
re-exports every name of this module (the old import path).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..checks import check_frequencies, check_speed
from ..compat import DeprecatedAttribute
from ..signals import resolve_label, speed_tag

__all__ = ["FirstOrderForm", "FirstOrder", "FirstOrderModel", "state_matrix_of",
           "SECOND_ORDER_ADVICE"]

#: What the deprecated ``second_order`` attribute advises instead.
SECOND_ORDER_ADVICE = ("ask isinstance(model, articss.SecondOrderModel) (the second-order "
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

    def labels_at(self, speed: float | None) -> tuple[str, ...]:
        """Mode-shape labels of the system at ``speed`` (``labels`` unless they change).

        A speed family whose labels are its state names takes them from the system at that
        speed (an interconnected system's states carry its subsystems' speed-stamped names).

        Parameters
        ----------
        speed : float or None
            m/s.

        Returns
        -------
        tuple of str
        """
        return self.labels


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
    second_order = DeprecatedAttribute(False, SECOND_ORDER_ADVICE)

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
        return check_speed(speed, f"{what}(speed)")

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

        self._speed(speed, "frequency_response")
        w = self._omega(omega, frequencies_hz)
        sys = self.state_space(speed) if outputs is None else self.state_space(speed, outputs)
        return first_order_response(sys, w, inputs, self.system_name(speed))

    def __repr__(self) -> str:
        what = self.consist.describe() if self.consist is not None else (self.name or "")
        return f"{type(self).__name__}({what}, {self.n_dof} DOF)"
