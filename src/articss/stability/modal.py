"""Modes of any model of the protocol: one :func:`modes`, one :class:`Mode` and one
:class:`ModalResult` for all.

The lateral model's modes at a speed, the vertical model's modes (speed-independent), a
critical-speed result's critical mode and a closed loop's or a speed family's modes are the
same objects made by the same function, so a script that prints, plots or serialises one
kind handles every kind.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..checks import KMH, check_speed, warn_if_kmh
from ..plotting.stability import mode_shape_plot
from ..results import result_dict
from ..signals import resolve_label

__all__ = ["Mode", "ModalResult", "mode_from_eigenpair", "modal_result", "modes"]


@dataclass(frozen=True)
class Mode:
    """One eigen-solution.

    Attributes
    ----------
    eigenvalue : complex
        1/s; the member with non-negative imaginary part of a conjugate pair.
    frequency_hz : float
        Natural (undamped) frequency ``|lambda| / 2 pi`` (Hz); at a critical speed (zero
        damping) it equals the oscillation frequency.
    damped_frequency_hz : float
        Damped frequency ``|Im(lambda)| / 2 pi`` (Hz); 0 for a real eigenvalue.
    damping_ratio : float
        ``-Re(lambda) / |lambda|``; negative for an unstable mode.
    shape : numpy.ndarray
        Complex coordinate vector (positions only), normalised so that its largest element is
        ``1∠0`` (report §2.5.1).
    largest_element : str
        Label of that element.
    labels : tuple of str
        Coordinate labels of ``shape``.
    kind : str
        ``"lateral"`` or ``"vertical"``: which report figure style :meth:`plot` draws.
    """

    eigenvalue: complex
    frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    shape: np.ndarray = field(repr=False)
    largest_element: str
    labels: tuple[str, ...] = field(repr=False)
    kind: str = field(default="lateral", repr=False)

    @property
    def largest(self) -> str:
        """Same as :attr:`largest_element` (the vertical model's former name)."""
        return self.largest_element

    def component(self, label: str) -> complex:
        """Element of the mode shape for coordinate ``label``.

        Parameters
        ----------
        label : str
            Coordinate label, dotted (``"truck1.ws1.y"``) or in the signal form of exported
            systems (``"truck1_ws1_y"``, :func:`articss.signals.signal_name`).

        Returns
        -------
        complex

        Raises
        ------
        ValueError
            ``label`` names no coordinate of the mode.
        """
        return complex(self.shape[self.labels.index(resolve_label(label, self.labels,
                                                                   "coordinate"))])

    def to_dict(self) -> dict:
        """JSON-ready summary (no shape).

        Returns
        -------
        dict
            ``frequency_hz``, ``damped_frequency_hz``, ``damping_ratio``, the eigenvalue as
            ``real`` and ``imag`` (1/s, rad/s) and ``largest_element``.
        """
        return result_dict(self, ("frequency_hz", "damped_frequency_hz", "damping_ratio",
                                  ("real", "eigenvalue.real"), ("imag", "eigenvalue.imag"),
                                  "largest_element"))

    def plot(self, ax=None, *, model=None, consist=None, **kw):
        """Report-style mode-shape plot: :func:`articss.plotting.mode_shape_plot`.

        Figure 2-12 (lateral) or Figures 3-3..3-5 (vertical).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.
        model : SecondOrderModel, optional
            The model of the mode (needed for a vertical mode: body positions and rows).
        consist : Consist, optional
            Lateral modes: true positions along the train (default ``model.consist``).
        **kw
            Passed to :func:`articss.plotting.mode_shape_plot` (``title``, ``trucks``).

        Returns
        -------
        control.ControlPlot
            ``cplt.figure``, ``cplt.axes[0, 0]``, ``cplt.lines``.
        """
        return mode_shape_plot(self, ax=ax, consist=consist, model=model, **kw)


@dataclass(frozen=True)
class ModalResult:
    """Modes of a model (at one speed, for a speed-dependent model), least damped first.

    Attributes
    ----------
    speed : float or None
        m/s; None for a speed-independent model.
    modes : tuple of Mode
    labels : tuple of str
        Coordinate labels of the mode shapes.
    """

    speed: float | None
    modes: tuple[Mode, ...]
    labels: tuple[str, ...] = field(default=(), repr=False)

    @property
    def speed_kmh(self) -> float | None:
        """Speed in km/h (None for a speed-independent model)."""
        return None if self.speed is None else self.speed / KMH

    def __len__(self) -> int:
        return len(self.modes)

    def __getitem__(self, i) -> Mode:
        return self.modes[i]

    def __iter__(self):
        return iter(self.modes)

    @property
    def least_damped(self) -> Mode:
        """The mode with the smallest damping ratio."""
        return self.modes[0]

    def to_list(self) -> list[dict]:
        """JSON-ready list of mode summaries (:meth:`Mode.to_dict`).

        Returns
        -------
        list of dict
        """
        return [m.to_dict() for m in self.modes]

    def to_rows(self) -> list[dict]:
        """Rows ``{frequency_hz, damping_ratio, largest}`` (for printing or CSV).

        Returns
        -------
        list of dict
        """
        return [result_dict(m, ("frequency_hz", "damping_ratio", ("largest", "largest_element")))
                for m in self.modes]

    def body_modes(self) -> tuple[Mode, ...]:
        """Modes whose largest element is a joint or a conventional body (car-body modes).

        Returns
        -------
        tuple of Mode
        """
        return tuple(m for m in self.modes if m.largest_element.startswith(("joint", "conv")))

    def plot(self, index: int = 0, model=None, ax=None, **kw):
        """Plot mode ``index`` (see :meth:`Mode.plot`).

        Parameters
        ----------
        index : int
            Mode number in this result.
        model : SecondOrderModel, optional
            The model (needed for vertical modes).
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.
        **kw
            Passed to :meth:`Mode.plot`.

        Returns
        -------
        control.ControlPlot
        """
        return self.modes[index].plot(ax=ax, model=model, **kw)


def mode_from_eigenpair(lam: complex, vec: np.ndarray, labels, kind: str = "lateral") -> Mode:
    """A :class:`Mode` from an eigenvalue and its (state or position) eigenvector.

    Parameters
    ----------
    lam : complex
        Eigenvalue (1/s).
    vec : numpy.ndarray
        Eigenvector; its first ``len(labels)`` entries are the coordinates.
    labels : sequence of str
        Coordinate labels.
    kind : str
        ``"lateral"`` or ``"vertical"``.

    Returns
    -------
    Mode
        Shape normalised to its largest element ``1∠0``.
    """
    n = len(labels)
    x = vec[:n]
    k = int(np.argmax(np.abs(x)))
    shape = x / x[k] if abs(x[k]) > 0 else x
    mag = abs(lam)
    zeta = -lam.real / mag + 0.0 if mag > 0 else 1.0  # + 0.0: no "-0.0" on the axis
    return Mode(complex(lam), mag / (2 * np.pi), abs(lam.imag) / (2 * np.pi), float(zeta), shape,
                labels[k], tuple(labels), kind)


def _modal_table(A: np.ndarray, labels, speed, include_overdamped: bool,
                 kind: str) -> ModalResult:
    """The one modal table: eigen-solve, one mode per conjugate pair, least damped first."""
    from ..parallel import blas_limits

    labels = tuple(labels)
    with blas_limits():
        lam, vec = np.linalg.eig(A)
    out = []
    for i in np.flatnonzero(lam.imag >= 0):
        lk = lam[i]
        # An overdamped eigenvalue is real (or a near-real pair of rounding) and decays; an
        # unstable real one is a divergence and always listed.
        if (not include_overdamped and lk.real < 0
                and (lk.imag == 0 or lk.imag < 1e-9 * abs(lk))):
            continue
        out.append(mode_from_eigenpair(lk, vec[:, i], labels, kind))
    out.sort(key=lambda m: (m.damping_ratio, -m.frequency_hz))
    return ModalResult(speed, tuple(out), labels)


def modal_result(A: np.ndarray, labels, include_overdamped: bool = False) -> ModalResult:
    """Modes of a speed-independent model from its state matrix (vertical mode shapes).

    The table of :func:`modes` for a bare state matrix.

    Parameters
    ----------
    A : numpy.ndarray
        ``2n x 2n`` state matrix for states ``[q, q']``.
    labels : sequence of str
        Coordinate labels.
    include_overdamped : bool
        Also list the real (overdamped) eigenvalues (damping ratio 1).

    Returns
    -------
    ModalResult
        Least damped first (then by decreasing frequency); shapes normalised so that the
        largest element is ``1∠0``.
    """
    return _modal_table(A, labels, None, include_overdamped, "vertical")


def modes(model, speed: float | None = None, *,
          include_overdamped: bool | None = None) -> ModalResult:
    """Eigenvalues, frequencies, damping ratios and mode shapes of any model.

    Parameters
    ----------
    model : FirstOrderModel, Consist or callable
        Any model of the protocol (:class:`articss.models.base.FirstOrderModel`: the lateral
        and vertical models, closed loops, output-feedback loops, speed families, a user's
        own matrices); a consist is assembled as a lateral model with default options; a
        callable ``V (m/s) -> control.StateSpace`` is wrapped as a speed family (mode shapes
        over its coordinates, :class:`articss.models.speed_families.SpeedFamily`).
    speed : float, optional
        Forward speed, m/s (> 0); above :data:`articss.checks.MAX_SPEED` (170 m/s) a
        :class:`~articss.checks.SpeedUnitWarning` asks whether km/h were meant. Required for
        a speed-dependent model. Optional for a speed-independent one (the vertical model,
        whose speed moves only its track inputs): its modes are the same at every speed, so
        a given speed is checked and then ignored, and the result's ``speed`` is None.
    include_overdamped : bool, optional
        List the overdamped modes (real decaying eigenvalues, damping ratio 1). Default:
        yes for a speed-dependent model (a stability question: every eigenvalue, as the
        speed tools see it), no for a speed-independent one (a table of its vibration modes,
        the report's Table 3-3). An unstable real eigenvalue is always listed.

    Returns
    -------
    ModalResult
        One entry per conjugate pair (and per listed real eigenvalue), least damped first,
        then by decreasing frequency; shapes normalised so that the largest element is
        ``1∠0``; each mode's ``kind`` is the model's ``mode_kind`` (figure style).

    Raises
    ------
    ValueError
        No speed for a speed-dependent model, or a bad speed.

    See Also
    --------
    control.damp : the same quantities for a ``control.StateSpace``.
    control.StateSpace.poles
    """
    from ..models.speed_families import as_speed_model
    from .scaling import warn_if_ill_conditioned

    model = as_speed_model(model)
    v = None
    if speed is not None:
        v = check_speed(speed)
        warn_if_kmh(v, "modes(speed)")
    elif model.speed_dependent:
        raise ValueError("modes: this model depends on speed; give speed (m/s)")
    warn_if_ill_conditioned(model, "modes")
    if not model.speed_dependent:
        v = None  # the same modes at every speed
    if include_overdamped is None:
        include_overdamped = model.speed_dependent
    fo = model.first_order()
    return _modal_table(fo.A(v), fo.labels, v, include_overdamped, model.mode_kind)
