"""The nonlinear consist as a ``control.NonlinearIOSystem``, built from the lateral model.

:func:`nonlinear_model` assembles the linear lateral model of a consist
(:func:`articss.lateral_model`) and evaluates the elements it recorded with nonlinear
characteristics (:mod:`articss.nonlinear.elements`, :mod:`articss.nonlinear.wheelrail`), its
mass matrix and its yaw actuators (:mod:`articss.nonlinear.dynamics`). So the linear model is
the nonlinear consist's linearisation at the centred running state (tested to round-off).

Signals (names by :func:`articss.signals.signal_name`):

* states ``[q, q', s]``: the lateral model's coordinates and rates, named as its
  ``state_space`` (``truck1_ws1_y``, ``truck1_ws1_y_dot``), then the stroke of every damper
  with a series stiffness (``truck3_yaw_front_damper_stroke``);
* inputs: per wheelset the track alignment ``wsK_y_track`` (m), cross-level
  ``wsK_crosslevel`` (rad: rail-height difference over ``2a``) and gauge widening
  ``wsK_gauge`` (m), then their rates ``wsK_y_track_vel``, ``wsK_crosslevel_vel``,
  ``wsK_gauge_vel`` (the creepages and dampers see the track's velocity; build both from one
  profile with :func:`articss.nonlinear.track_excitation`), then the yaw actuators
  ``truckK_yaw_actuator`` (N m);
* outputs (:data:`articss.nonlinear.dynamics.OUTPUT_GROUPS`): car-floor accelerations
  ``carK_floor_y_acc``, per wheel ``truckK_wsJ_left_y_force``, ``..._left_q_force``,
  ``..._left_y_over_q`` (and ``right``), per axle ``truckK_wsJ_sum_y_force`` and
  ``truckK_wsJ_y_rel``, suspension strokes and forces;
* parameters: ``V`` (m/s, a number or a function of time), ``curvature`` (1/m, positive to
  the left, one value for the whole consist) and ``cant`` (m).
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from ..consist import Consist
from ..contact import ContactSpec, ContactTable, static_loads
from ..models.lateral import LateralModel, LateralOptions, lateral_model
from ..signals import signal_names
from .dynamics import OUTPUT_GROUPS, ConsistDynamics
from .elements import Suspension, characteristics
from .wheelrail import (
    DEFAULT_MU,
    DEFAULT_SMOOTHING_MM,
    ContactRangeError,
    TableGeometry,
    WheelLiftError,
    WheelRail,
    contact_table,
)

__all__ = ["NonlinearConsist", "nonlinear_model", "speed_at"]


def speed_at(V, t):
    """Speed (m/s) at time(s) ``t`` of a constant or a function of time, checked.

    Parameters
    ----------
    V : float or callable
        m/s, or ``V(t)``.
    t : float or numpy.ndarray
        Time (s).

    Returns
    -------
    numpy.ndarray
        ``V`` at ``t`` (1-D).

    Raises
    ------
    ValueError
        No speed, a speed <= 0 or not finite, or one above :data:`articss.checks.MAX_SPEED`
        (km/h given for m/s).
    """
    from ..checks import KMH, MAX_SPEED

    if V is None:
        raise ValueError("the nonlinear consist needs its speed: params={'V': speed in m/s}")
    if isinstance(V, bool):
        raise ValueError(f"speed V must be a number (m/s) or a function of time, got {V!r}")
    try:
        v = np.atleast_1d(np.asarray(V(t) if callable(V) else V, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"speed V must be a number (m/s) or a function of time, got {V!r}") \
            from None
    if v.size == 1 and np.ndim(t) > 0:
        v = np.full(np.size(t), float(v[0]))
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ValueError(f"speed V must be finite and > 0 m/s, got {np.min(v):g}")
    if np.any(v > MAX_SPEED):
        top = float(np.max(v))
        raise ValueError(f"speed {top:.4g} m/s = {top / KMH:.0f} km/h is faster than any "
                         f"train (limit {MAX_SPEED:g} m/s): km/h given where m/s are expected? "
                         "Divide by 3.6")
    return v


class NonlinearConsist(ct.NonlinearIOSystem):
    """The nonlinear lateral consist (build it with :func:`nonlinear_model`).

    A ``control.NonlinearIOSystem``: ``ct.linearize``, ``ct.input_output_response`` and
    ``ct.interconnect`` take it as any other. The fast path for long runs is
    :func:`articss.nonlinear.simulate`.

    Parameters
    ----------
    dynamics : ConsistDynamics
        The numerical core.
    notes : tuple of str
        The model's validity notes (what it assumes).
    name : str
        System name.
    params : dict
        Default parameters (``V``, ``curvature``, ``cant``).

    Attributes
    ----------
    core : ConsistDynamics
        The numerical core (``dynamics`` is python-control's method).
    lateral : articss.models.lateral.LateralModel
        The linear model it was built from (its linearisation with ``contact=None``).
    contact : TableGeometry or None
        The contact table as evaluated, or None (constant conicity).
    notes : tuple of str
    output_units : tuple of str
        Unit of each output.
    """

    def __init__(self, dynamics: ConsistDynamics, notes: tuple, name: str, params: dict):
        self.core = dynamics
        self.lateral = dynamics.lateral
        self.contact = dynamics.wr.geometry
        self.notes = tuple(notes)
        self.output_units = dynamics.output_units
        super().__init__(
            self._update, self._output, name=name, params=params,
            states=signal_names(dynamics.state_labels, "state"),
            inputs=signal_names(dynamics.input_labels, "input"),
            outputs=signal_names(dynamics.output_labels, "output"))

    # python-control's update and output functions: one evaluation point
    def _point(self, t, x, u, params):
        V = speed_at(params.get("V"), t)
        return (np.asarray(x, float).reshape(-1, 1), np.asarray(u, float).reshape(-1, 1), V,
                float(params.get("curvature", 0.0)), float(params.get("cant", 0.0)))

    def _update(self, t, x, u, params):
        x, u, V, kappa, cant = self._point(t, x, u, params)
        ev = self.core.evaluate(x, u, V, kappa, cant)
        self.check_contact(ev, t)
        return ev.xdot[:, 0]

    def _output(self, t, x, u, params):
        x, u, V, kappa, cant = self._point(t, x, u, params)
        ev = self.core.evaluate(x, u, V, kappa, cant, full=True)
        self.check_contact(ev, t)
        return self.core.outputs(x, u, V, kappa, cant, ev=ev)[:, 0]

    def check_contact(self, ev, t) -> None:
        """Refuse an evaluation beyond the contact table or with a lifted wheel.

        python-control's solvers cannot stop with an event, so the system raises; the fast
        path :func:`articss.nonlinear.simulate` stops with a named event instead.

        Parameters
        ----------
        ev : articss.nonlinear.dynamics.Evaluation
            The evaluation.
        t : float
            Its time (s), for the message.

        Raises
        ------
        ContactRangeError
            A wheel beyond the contact table (the table is never extrapolated).
        WheelLiftError
            A vertical wheel load at or below zero (full evaluations only).
        """
        if ev.outside.any():
            w = int(np.argmax(ev.outside.any(axis=1)))
            lo, hi = self.contact.y_range_m
            raise ContactRangeError(
                f"t = {float(t):.4g} s: {self.core.wr.names[w]} at y_rel = "
                f"{1e3 * ev.rel[w, 0]:.2f} mm is beyond the contact table ({1e3 * lo:g} to "
                f"{1e3 * hi:g} mm)")
        if ev.wheels is not None and ev.wheels["lift"].any():
            w = int(np.argmax(ev.wheels["lift"].any(axis=1)))
            raise WheelLiftError(f"t = {float(t):.4g} s: a wheel of {self.core.wr.names[w]} "
                                 "lifts (vertical load <= 0)")

    def linearize(self, x0, u0=None, t=0, params=None, eps=1e-6, copy_names=True, **kwargs):
        """python-control's linearisation, keeping the signal names by default.

        Parameters
        ----------
        x0 : array_like or control.OperatingPoint
            State (e.g. :meth:`centred_state`).
        u0 : array_like, optional
            Inputs (default zero).
        t : float
            Time (s).
        params : dict, optional
            ``{"V": m/s, "curvature": 1/m, "cant": m}``.
        eps : float
            Forward-difference step.
        copy_names : bool
            Name states, inputs and outputs as this system's (default True, unlike
            python-control's False: the project's naming rule).
        **kwargs
            Passed to ``control.NonlinearIOSystem.linearize``.

        Returns
        -------
        control.StateSpace
        """
        return super().linearize(x0, u0, t=t, params=params, eps=eps, copy_names=copy_names,
                                 **kwargs)

    def centred_state(self) -> np.ndarray:
        """The centred running state (all zero), ``(n_states,)``.

        Returns
        -------
        numpy.ndarray
        """
        return np.zeros(self.nstates)

    def state_position(self, name: str) -> int:
        """Position of a state by name (signal or dotted form).

        Parameters
        ----------
        name : str
            ``"truck1_ws1_y"`` or ``"truck1.ws1.y"``.

        Returns
        -------
        int

        Raises
        ------
        ValueError
            An unknown state, naming the closest ones.
        """
        from ..signals import resolve_label

        label = resolve_label(name, self.core.state_labels, "state")
        return self.core.state_labels.index(label)


def _geometry(contact, lat: LateralModel, smoothing_mm: float):
    if contact is None:
        return None
    r0 = {float(t.values["r0"]) for t in lat.consist.trucks}
    if len(r0) > 1 and max(r0) - min(r0) > 2e-3:
        raise ValueError("one contact table for trucks whose rolling radii r0 differ by more "
                         "than 2 mm")
    r0_model = sum(r0) / len(r0)
    if isinstance(contact, (str, ContactSpec)):
        contact = contact_table(contact, r0_model)
    elif not isinstance(contact, ContactTable):
        raise TypeError("contact must be None, a ContactTable, a ContactSpec or a spec such "
                        f"as 'S1002/60E1/40', got {type(contact).__name__}")
    return TableGeometry.prepare(contact, r0_model, smoothing_mm=smoothing_mm)


def nonlinear_model(consist, contact=None, *, creep_law: str = "linear",
                    suspension: Mapping | None = None, options: LateralOptions | None = None,
                    mu: float = DEFAULT_MU, polach=None,
                    smoothing_mm: float = DEFAULT_SMOOTHING_MM, outputs=None,
                    name: str | None = None) -> NonlinearConsist:
    """The nonlinear lateral consist, from the same elements as the linear model.

    Parameters
    ----------
    consist : Consist or LateralModel
        The consist (assembled with ``options``), or its assembled lateral model.
    contact : None, ContactTable, ContactSpec or str
        None (default): the parameter set's constant conicity, Gamma, Delta and Kalker's
        linear creep with the typed coefficients and ``w_app`` (eq. 2-5's axle load): the
        linearisation is the linear model. A :class:`articss.contact.ContactTable` (built
        with the model's ``r0``; ``roll=True`` for a rigid wheelset), or a pair as
        :func:`articss.contact.parse_contact` reads it, such as ``"S1002/60E1/40"``
        (:func:`articss.nonlinear.wheelrail.contact_table`: the model's ``r0``, ``roll=True``):
        rolling radii, contact angles, contact positions and roll from the table, normal
        loads from the static loads (:func:`articss.contact.static_loads`) with the
        quasi-static load transfer, Hertz ellipses at the current load.
    creep_law : {"linear", "she", "polach"}
        Creep-force law (:func:`articss.contact.creep_forces`); the saturating laws need a
        contact.
    suspension : mapping, optional
        ``{kind: {key: value}}`` characteristics added to the parameter set's
        ``[nonlinear.<kind>]`` sections (:mod:`articss.nonlinear.elements`).
    options : LateralOptions, optional
        Options of the lateral model (a consist is assembled with them). ``yaw_creep=
        "printed"`` (eq. 2-7's erratum) is refused: the nonlinear element is the
        dimensionally correct one.
    mu : float
        Friction coefficient (-), for the saturating laws and Nadal's limit.
    polach : articss.contact.PolachParameters, optional
        Polach's parameters (default: his original method).
    smoothing_mm : float
        Half-width (mm) over which the contact table's jumps are spread (0: none).
    outputs : sequence of str, optional
        Output groups (:data:`articss.nonlinear.dynamics.OUTPUT_GROUPS`; default all).
    name : str, optional
        System name (default ``"nonlinear"``).

    Returns
    -------
    NonlinearConsist

    Raises
    ------
    ValueError
        One line: an unknown creep law, a saturating law without a contact, a bad
        characteristic (:class:`articss.ParameterError`), a contact table that does not fit
        the model.

    See Also
    --------
    articss.nonlinear.simulate : the fast integrator path.
    articss.lateral_model : the linear model it is built from.

    Examples
    --------
    >>> import articss, control as ct
    >>> nl = articss.nonlinear_model(articss.articulated(1))
    >>> lin = ct.linearize(nl, nl.centred_state(), 0, params={"V": 80.0})
    """
    if isinstance(consist, LateralModel):
        if options is not None:
            raise ValueError("options= applies to a consist; the model given has its own")
        lat = consist
    elif isinstance(consist, Consist):
        lat = lateral_model(consist, options)
    else:
        raise TypeError(f"nonlinear_model needs a Consist or a LateralModel, got "
                        f"{type(consist).__name__}")
    if lat.options.yaw_creep != "corrected":
        raise ValueError("yaw_creep='printed' is eq. 2-7's erratum (a moment missing a length); "
                         "the nonlinear consist has the dimensionally correct element only")
    groups = tuple(OUTPUT_GROUPS) if outputs is None else tuple(outputs)
    bad = [g for g in groups if g not in OUTPUT_GROUPS]
    if bad:
        raise ValueError(f"unknown output group {bad[0]!r}; groups: {', '.join(OUTPUT_GROUPS)}")
    geometry = _geometry(contact, lat, smoothing_mm)
    chars = characteristics(lat.consist.params, suspension)
    elements = lat.elements()
    n, n_ws = lat.n_dof, len(lat.wheelset_positions)
    n_ext = n + 2 * n_ws
    susp = Suspension(elements, n, n_ext, chars)
    loads = static_loads(lat.consist)
    axle = np.repeat(np.asarray(loads.axle_load_n, float), 2)
    wr_elements = [e for e in elements if e.kind == "wheel_rail"]
    wr = WheelRail(wr_elements, n, n_ext, geometry, creep_law, axle, mu=mu, polach=polach,
                   gyroscopic=lat.options.gyroscopic)
    dyn = ConsistDynamics(lat, susp, wr, groups)
    notes = _notes(lat, geometry, creep_law, chars, axle, mu)
    return NonlinearConsist(dyn, notes, name or "nonlinear",
                            {"V": None, "curvature": 0.0, "cant": 0.0})


def _notes(lat, geometry, law, chars, axle, mu) -> tuple:
    """What the model assumes, for every result it gives."""
    p = lat.consist.trucks[0].values
    out = ["inertia: the linear model's mass matrix (wheelset roll inertia through the "
           "linear kinematic roll); no vertical dynamics"]
    if geometry is None:
        out.append(f"contact: constant conicity {p['conicity']:g}, Gamma {p['gamma']:g}, "
                   f"Delta {p['delta']:g}, Kalker's linear creep with the typed f11..f33; "
                   f"gravitational stiffness with w_app = {p['w_app']:.4g} N as eq. 2-5's "
                   "axle load (the linear model's)")
        out.append(f"Q and Y/Q: static loads counted from the masses ({axle.min() / 1e3:.0f}"
                   f" to {axle.max() / 1e3:.0f} kN per axle) with the quasi-static load "
                   "transfer, an output only (the forces use w_app)")
        out.append("creep: linear at any creepage (no saturation at mu N): see creep_ratio")
    else:
        settings = geometry.table.settings
        out.append(f"contact: table {settings.get('wheel', '')}/{settings.get('rail', '')} "
                   f"(gauge {settings.get('gauge_mm', '')} mm), creep law {law!r}, "
                   f"mu = {mu:g}; normal loads from the static axle loads "
                   f"({axle.min() / 1e3:.0f} to {axle.max() / 1e3:.0f} kN) with the "
                   "quasi-static load transfer (the wheelset's roll balance, its lateral "
                   "inertia left out)")
        out.extend(geometry.notes)
        if law == "linear":
            out.append("creep: linear at any creepage (no saturation at mu N): see "
                       "creep_ratio")
    for kind, ch in chars.items():
        if not ch.linear:
            out.append(f"suspension: {kind} has a nonlinear characteristic")
    return tuple(out)

