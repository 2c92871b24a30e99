"""Speed families: any plant parametrised by forward speed, for the speed tools.

The speed tools (:func:`articss.critical_speed`, :func:`articss.modes`,
:func:`articss.stability.locus.speed_locus`) see a model only through the protocol of
:class:`articss.models.base.FirstOrderModel`: its first-order form ``A(V)``, ``dA/dV`` and
the labels of its mode-shape coordinates. An articss model has them exactly
(``A0 + A1/V + A2 V``). A :class:`SpeedFamily` is the model of the protocol made from a plain
callable ``V (m/s) -> control.StateSpace`` (or ``-> (M, C, K)`` second-order matrices), so
that a loop closed with python-control works unchanged::

    lat = articss.lateral_model(articss.articulated(3))
    yaw = [f"truck{k}.yaw_vel" for k in range(1, 5)]
    loop = lambda V: ct.feedback(lat.state_space(V, outputs=yaw), 2e5 * np.eye(4))
    articss.critical_speed(loop)                    # a callable is wrapped on the fly
    fam = articss.speed_family(loop, name="yaw-rate feedback", labels=lat.dof_labels)
    speed_locus(fam, np.linspace(200, 450, 60) / 3.6).plot()

What a callable cannot give is an exact speed derivative: :class:`SpeedFamily` takes
``dA/dV`` by **central differences**, ``(A(V + h) - A(V - h)) / 2h`` with
``h = eps^(1/3) V`` (~6e-6 V: truncation ~(h/V)^2, rounding ~eps |A| / h, both ~1e-10
relative), two more evaluations of the callable per derivative. The derivatives only steer
the critical-speed search (step lengths, Newton steps); every eigenvalue comes from the
callable's own ``A(V)``, so the answer's accuracy is that of the search tolerance. The
search result says so in its ``notes``. Methods that need the second-order matrices
``M, C(V), K`` (``critical_speed(method="sparse")``, ``"track"``) raise for a family.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

import numpy as np

from ..checks import check_speed
from ..signals import resolve_label, signal_name
from .base import FirstOrderForm, FirstOrderModel, state_matrix_of
from .track_input import LESS_TRACK

__all__ = ["FamilyError", "SampledFirstOrder", "SpeedFamily", "speed_family", "as_speed_model",
           "CENTRAL_STEP"]

#: Relative step of the central differences, ``eps^(1/3)`` (balances truncation against
#: rounding for a second-order accurate difference).
CENTRAL_STEP = float(np.finfo(float).eps ** (1.0 / 3.0))

_GENERIC = re.compile(r"^x\[\d+\]$")


def _prefixed(labels: list[str], states: list[str]) -> list[int] | None:
    """Indices of ``<prefix>_<label>`` states, one prefix for all labels (else None)."""
    first = labels[0] if labels else ""
    index = {st: k for k, st in enumerate(states)}
    for s in states:
        if s.endswith("_" + first):
            prefix = s[: len(s) - len(first)]
            found = [index.get(prefix + lab) for lab in labels]
            if all(k is not None for k in found):
                return found
    return None


class FamilyError(ValueError):
    """A speed family's callable failed, returned the wrong kind of object, or changed size."""


def _first_order_matrix(out, speed: float) -> tuple[np.ndarray, list[str] | None]:
    """``A`` and state labels (None for bare matrices) of one callable return value."""
    import control

    if isinstance(out, control.StateSpace):
        if out.dt not in (0, None):
            raise FamilyError(f"speed family: fn({speed:.4g} m/s) returned a discrete-time "
                              f"system (dt = {out.dt}); a continuous-time one is needed")
        return np.asarray(out.A, dtype=float), list(out.state_labels)
    if isinstance(out, (tuple, list)) and len(out) == 3:
        try:
            M, C, K = (np.atleast_2d(np.asarray(x, dtype=float)) for x in out)
        except (TypeError, ValueError):
            M = None
        if M is not None and M.shape == C.shape == K.shape and M.shape[0] == M.shape[1]:
            try:
                Mi = np.linalg.inv(M)
            except np.linalg.LinAlgError:
                raise FamilyError(f"speed family: fn({speed:.4g} m/s) returned a singular "
                                  "mass matrix") from None
            return state_matrix_of(Mi, K, C), None
    raise FamilyError(f"speed family: fn({speed:.4g} m/s) returned {type(out).__name__}; "
                      "expected a control.StateSpace or a tuple (M, C, K) of square matrices")


class SampledFirstOrder(FirstOrderForm):
    """First-order form of a speed family: ``A(V)`` from a callable, ``dA/dV`` by differences.

    A :class:`articss.models.base.FirstOrderForm` like the canonical
    :class:`~articss.models.base.FirstOrder`. States are reordered so that the mode-shape
    coordinates ``labels`` come first (a permutation: the eigenvalues are those of the
    callable's ``A(V)`` exactly).

    Parameters
    ----------
    matrix : callable
        ``V (m/s) -> A`` (square, the callable's state order).
    order : sequence of int
        State permutation, the ``len(labels)`` mode-shape coordinates first.
    labels : sequence of str
        Mode-shape coordinate labels.
    step : float
        Relative step ``h / V`` of the central differences.
    labels_at : callable, optional
        ``V -> labels`` when the labels are the system's state names at each speed.

    Attributes
    ----------
    labels : tuple of str
    derivative : str
        How :meth:`dA` is computed (for notes of results).
    """

    def __init__(self, matrix: Callable[[float], np.ndarray], order: Sequence[int],
                 labels: Sequence[str], step: float = CENTRAL_STEP,
                 labels_at: Callable[[float], Sequence[str]] | None = None):
        self._matrix = matrix
        self._order = np.asarray(order, dtype=int)
        self.labels = tuple(labels)
        self.step = float(step)
        self._labels_at = labels_at

    def labels_at(self, speed: float | None) -> tuple[str, ...]:
        """Mode-shape labels of the callable's system at ``speed`` (its state names there
        when the labels are state names; else :attr:`labels`).

        Parameters
        ----------
        speed : float or None
            m/s.

        Returns
        -------
        tuple of str
        """
        if self._labels_at is None or speed is None:
            return self.labels
        return tuple(self._labels_at(float(speed)))

    @property
    def derivative(self) -> str:
        """How :meth:`dA` is computed (for the notes of results)."""
        return (f"central differences of the callable's A(V), h = {self.step:.2g} V "
                "(two extra evaluations per derivative)")

    @property
    def n_states(self) -> int:
        """Number of states."""
        return len(self._order)

    @property
    def speed_dependent(self) -> bool:
        """True: a callable is taken to depend on speed."""
        return True

    def A(self, speed: float) -> np.ndarray:
        """State matrix at ``speed`` (states reordered, coordinates first).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """
        if speed is None:
            raise ValueError("a speed family depends on speed; give speed (m/s)")
        a = self._matrix(float(speed))
        return a[np.ix_(self._order, self._order)]

    def dA(self, speed: float) -> np.ndarray:
        """``dA/dV`` (per m/s) by central differences (see the module docstring).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """
        v = float(speed)
        up, down = v * (1 + self.step), v * (1 - self.step)
        return (self.A(up) - self.A(down)) / (up - down)


class SpeedFamily(FirstOrderModel):
    """A plant parametrised by forward speed: the model of the protocol made from a callable.

    A :class:`articss.models.base.FirstOrderModel`: :meth:`first_order` (``A(V)`` from the
    callable, ``dA/dV`` by central differences, the mode-shape coordinates first),
    :meth:`state_matrix` and :meth:`state_space` (the callable's own system and state
    order), its named inputs and outputs and :meth:`frequency_response`. It has no
    second-order matrices ``M, C(V), K`` (it is not a
    :class:`~articss.models.base.SecondOrderModel`), so the critical-speed search uses dense
    eigen-solves of ``A(V)``; ``method="sparse"``/``"track"`` raise.

    Parameters
    ----------
    fn : callable
        ``V (m/s) -> control.StateSpace`` (continuous time) or ``-> (M, C, K)`` (square
        second-order matrices, states ``[q, q']``). Same number of states at every speed.
    name : str, optional
        For titles and results (default the function's name, or ``"speed family"``).
    labels : sequence of str, optional
        Mode-shape coordinates: state names of the system, or the same behind one prefix
        (``control.interconnect`` names them ``<subsystem>_<state>``), or, when its states
        have python-control's generic names (``x[0]``... after ``control.feedback``), labels
        for its first ``len(labels)`` states. ``model.dof_labels`` of the plant inside the
        loop works in all three cases. Default: the states named ``s`` that have an
        ``s_dot`` (or ``s_dot_less_track``) partner (articss exports), else every state.
    reference_speed : float
        Speed (m/s) at which ``fn`` is first evaluated, to learn its size and signal names.
    step : float
        Relative central-difference step ``h / V``.

    Attributes
    ----------
    fn : callable
    name : str
    n_states : int
    state_labels : tuple of str
        State names of the system at ``reference_speed``.
    dof_labels : tuple of str
        Mode-shape coordinates.
    input_names, output_names : tuple of str
        Signal names of the system at ``reference_speed`` (none and every state for bare
        matrices).
    derivative : str
        How ``dA/dV`` is computed.
    """

    kind = "family"

    def __init__(self, fn: Callable, *, name: str | None = None,
                 labels: Sequence[str] | None = None, reference_speed: float = 50.0,
                 step: float = CENTRAL_STEP):
        import control

        if not callable(fn):
            raise TypeError(f"speed family: fn must be callable V (m/s) -> control.StateSpace, "
                            f"got {type(fn).__name__}")
        self.fn = fn
        default = getattr(fn, "__name__", "")
        self.name = name or (default if default and default != "<lambda>" else "speed family")
        v0 = check_speed(reference_speed, "speed_family(reference_speed)")
        out = self._call(v0)
        A, states = _first_order_matrix(out, v0)
        if A.shape[0] != A.shape[1] or A.shape[0] == 0:
            raise FamilyError(f"speed family: fn({v0:.4g} m/s) has a {A.shape} state matrix")
        if not np.all(np.isfinite(A)):
            raise FamilyError(f"speed family: fn({v0:.4g} m/s) has non-finite entries")
        n = A.shape[0]
        if states is None:
            half = n // 2
            states = [f"q[{i}]" for i in range(half)] + [f"q[{i}]_dot" for i in range(half)]
        self._states = tuple(states)
        system = isinstance(out, control.StateSpace)
        self.input_names = tuple(out.input_labels) if system else ()
        # bare matrices are exported with every state as an output (python-control's names)
        self._outputs = tuple(out.output_labels) if system else tuple(f"y[{i}]" for i in
                                                                      range(n))
        order, coords = self._coordinates(labels)
        self.dof_labels = tuple(coords)
        self._cache: dict[float, np.ndarray] = {v0: A}
        self._states_by_speed: dict[float, tuple] = {v0: self._states}
        # python-control's generic names (x[i], after control.feedback): nothing to name the
        # mode shapes by; the search results say so
        self.generic_labels = labels is None and all(_GENERIC.match(s) for s in self._states)
        by_states = None
        if labels is None and system:
            head = list(order[:len(coords)])

            def by_states(v):  # the state names of the system at v (speed-stamped prefixes)
                return [self._states_at(v)[i] for i in head]

        self._fo = SampledFirstOrder(self._matrix, order, coords, step, labels_at=by_states)
        self.derivative = self._fo.derivative

    @property
    def state_labels(self) -> tuple[str, ...]:
        """State names of the system (its own order, that of :meth:`state_matrix`)."""
        return self._states

    @property
    def output_names(self) -> tuple[str, ...]:
        """Output names of the system."""
        return self._outputs

    def _coordinates(self, labels) -> tuple[list[int], list[str]]:
        states = list(self.state_labels)
        index = {s: i for i, s in enumerate(states)}
        if labels is None:
            # the velocity partner; in a track export q' - M^-1 D u where the track reaches
            pos = [i for i, s in enumerate(states)
                   if f"{s}_dot" in index or f"{s}{LESS_TRACK}" in index]
            if not pos:
                pos = list(range(len(states)))
        else:
            labels = [str(s) for s in labels]
            # exported systems name states by the one naming rule (dots -> underscores), so
            # the articss labels are matched in that form and the shapes keep the user's form
            names = [signal_name(s) for s in labels]
            prefixed = _prefixed(names, states)
            if all(s in index for s in labels):
                pos = [index[s] for s in labels]
            elif all(s in index for s in names) or prefixed is not None:
                # control.interconnect prefixes "<subsystem>_" to every state
                pos = [index[s] for s in names] if prefixed is None else prefixed
                states = list(states)
                for i, s in zip(pos, labels, strict=True):
                    states[i] = s
            elif all(_GENERIC.match(s) for s in states) and len(labels) <= len(states):
                pos = list(range(len(labels)))
                states = labels + states[len(labels):]
            else:
                bad = [s for s in labels if s not in index][:3]
                raise FamilyError(f"speed family: labels {bad} are not states of the system "
                                  f"(states {states[:3]}...)")
        if len(set(pos)) != len(pos):
            raise FamilyError("speed family: labels name a state twice")
        chosen = set(pos)
        rest = [i for i in range(len(states)) if i not in chosen]
        return pos + rest, [states[i] for i in pos]

    def _call(self, speed: float):
        try:
            return self.fn(speed)
        except Exception as exc:  # the user's callable: name it and its speed, keep the cause
            raise FamilyError(f"speed family: fn({speed:.4g} m/s) raised "
                              f"{type(exc).__name__}: {exc}") from exc

    def _states_at(self, speed: float) -> tuple:
        if speed not in self._states_by_speed:
            self._matrix(speed)
        return self._states_by_speed.get(speed, self._states)

    def _matrix(self, speed: float) -> np.ndarray:
        if speed in self._cache:
            return self._cache[speed]
        A, states = _first_order_matrix(self._call(speed), speed)
        if A.shape != (self.n_states, self.n_states):
            raise FamilyError(f"speed family: fn({speed:.4g} m/s) has {A.shape[0]} states, "
                              f"{self.n_states} at the reference speed; the size must not "
                              "change with speed")
        if not np.all(np.isfinite(A)):
            raise FamilyError(f"speed family: fn({speed:.4g} m/s) has non-finite entries")
        if len(self._cache) > 16:
            self._cache.clear()
            self._states_by_speed.clear()
        self._cache[speed] = A
        if states is not None:
            self._states_by_speed[speed] = tuple(states)
        return A

    def first_order(self) -> SampledFirstOrder:
        """First-order form: ``A(V)`` from the callable, ``dA/dV`` by central differences.

        Returns
        -------
        SampledFirstOrder
            States reordered, the mode-shape coordinates first.
        """
        return self._fo

    def state_matrix(self, speed: float) -> np.ndarray:
        """The callable's state matrix at ``speed`` (its own state order).

        Parameters
        ----------
        speed : float
            m/s.

        Returns
        -------
        numpy.ndarray
        """
        return self._matrix(check_speed(speed, "state_matrix(speed)")).copy()

    def state_space(self, speed: float, outputs=None):
        """The callable's system at ``speed`` (for bare matrices: every state an output).

        Parameters
        ----------
        speed : float
            m/s.
        outputs : str or sequence of str, optional
            None (default): the system's own outputs; ``"states"``: every state; or output
            names of :attr:`output_names` (signal or dotted form).

        Returns
        -------
        control.StateSpace

        See Also
        --------
        control.ss
        """
        import control

        v = check_speed(speed, "state_space(speed)")
        out = self._call(v)
        A = self._matrix(v)  # the same checks as the analyses
        if isinstance(out, control.StateSpace):
            sys = out
        else:
            n = A.shape[0]
            sys = control.ss(A, np.zeros((n, 0)), np.eye(n), np.zeros((n, 0)),
                             states=list(self._states), name=self.name.replace(" ", "_"))
        if outputs is None:
            return sys
        B = np.asarray(sys.B)
        if isinstance(outputs, str) and outputs == "states":
            n = A.shape[0]
            C, D, names = np.eye(n), np.zeros((n, B.shape[1])), list(sys.state_labels)
        else:
            labels = list(sys.output_labels)
            wanted = [outputs] if isinstance(outputs, str) else list(outputs)
            # python-control names carry no dots: a dotted articss name is matched in signal form
            rows = [labels.index(resolve_label(signal_name(nm), labels, "output"))
                    for nm in wanted]
            C, D = np.asarray(sys.C)[rows], np.asarray(sys.D)[rows]
            names = [labels[i] for i in rows]
        return control.ss(sys.A, B, C, D, states=list(sys.state_labels),
                          inputs=list(sys.input_labels), outputs=names, name=sys.name)

    def __repr__(self) -> str:
        return f"SpeedFamily({self.name!r}, {self.n_states} states)"


def speed_family(fn: Callable, name: str | None = None, labels: Sequence[str] | None = None,
                 reference_speed: float = 50.0) -> SpeedFamily:
    """Wrap a callable ``V (m/s) -> control.StateSpace`` (or ``(M, C, K)``) for the speed tools.

    Parameters
    ----------
    fn : callable
        ``V (m/s) -> control.StateSpace`` or ``-> (M, C, K)``; e.g. a loop closed with
        ``control.feedback`` or ``control.interconnect`` around ``model.state_space(V)``.
    name : str, optional
        For titles and results.
    labels : sequence of str, optional
        Mode-shape coordinates (see :class:`SpeedFamily`).
    reference_speed : float
        First evaluation speed (m/s).

    Returns
    -------
    SpeedFamily
        Accepted by :func:`articss.critical_speed`, :func:`articss.modes` and
        :func:`articss.stability.locus.speed_locus`; ``dA/dV`` by central differences.

    See Also
    --------
    control.feedback, control.interconnect
    """
    return SpeedFamily(fn, name=name, labels=labels, reference_speed=reference_speed)


def as_speed_model(obj):
    """What the speed tools analyse: a model, a consist's lateral model, or a speed family.

    Parameters
    ----------
    obj : FirstOrderModel, Consist or callable
        Any model of the protocol (:class:`articss.models.base.FirstOrderModel`: second-order
        models, loops, speed families); a callable ``V (m/s) -> control.StateSpace`` is
        wrapped as a :class:`SpeedFamily`.

    Returns
    -------
    FirstOrderModel

    Raises
    ------
    TypeError
        For a single ``control.StateSpace`` (one speed, not a family) or anything else.
    """
    import control

    if isinstance(obj, FirstOrderModel):
        return obj
    if isinstance(obj, control.InputOutputSystem):
        raise TypeError(f"a {type(obj).__name__} is the plant at one speed; the speed tools "
                        "need it over speed: pass a callable, e.g. lambda V: ... (V in m/s)")
    if callable(obj) and not isinstance(obj, type):
        return SpeedFamily(obj)
    from .lateral import as_model

    try:
        return as_model(obj)
    except TypeError:
        raise TypeError(f"expected a model (articss.models.base.FirstOrderModel, e.g. a "
                        f"SecondOrderModel), a Consist, a speed family or a callable V (m/s) -> "
                        f"control.StateSpace, got {type(obj).__name__}") from None
