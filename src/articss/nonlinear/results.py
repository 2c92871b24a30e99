"""Results of nonlinear runs: a ``control.TimeResponseData`` with events, statistics, notes.

:class:`NonlinearResponse` is what :func:`articss.nonlinear.simulate` returns: python-control's
time response (``.time``, ``.outputs``, ``.states``, ``.inputs``, named signals,
``response['car5_floor_y_acc']`` ...) plus

* ``status`` (``"completed"`` or the name of the event that ended the run) and ``events``
  (:class:`RunEvent`: flange climb, wheel lift, contact range, solver failure, each with its
  time, where, value and limit);
* ``stats`` (:class:`SolverStats`: method, right-hand-side evaluations, steps, Jacobians,
  wall time, the measured cost of one evaluation);
* ``notes``: the model's validity notes and what the run found (flange contact, creep beyond
  ``mu N`` with the linear law);
* ``units`` of every output and ``.plot()`` (:func:`articss.plotting.nonlinear.plot_response`).

A run that stops early holds only the states it computed: no NaN, no extrapolation.
"""

from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np

from ..results import nonfinite_as_none, result_dict

__all__ = ["RunEvent", "SolverStats", "NonlinearResponse", "EVENTS", "STATUSES"]

#: Events a run may report (the terminal ones end it).
EVENTS = ("flange_climb", "wheel_lift", "contact_range", "solver_failure")

#: Values of :attr:`NonlinearResponse.status`.
STATUSES = ("completed",) + EVENTS


@dataclass(frozen=True)
class RunEvent:
    """Something that happened in a run.

    Attributes
    ----------
    name : str
        One of :data:`EVENTS`.
    time : float
        When (s).
    where : str
        Which wheel or wheelset (``"truck1.ws1.left"``), or ``""``.
    value : float
        The quantity that triggered it (``Y/Q``, ``Q`` in N, ``y_rel`` in m, the state norm).
    limit : float
        Its limit (Nadal's ``Y/Q``, 0 N, the table's edge in m; NaN where none).
    message : str
        One line for the user.
    terminal : bool
        The event ended the run.
    """

    name: str
    time: float
    where: str
    value: float
    limit: float
    message: str
    terminal: bool = True

    def to_dict(self) -> dict:
        """The event as plain values (JSON-ready; a value or limit that does not apply is None).

        Returns
        -------
        dict
            ``name``, ``time_s``, ``where``, ``value``, ``limit``, ``message``, ``terminal``.
        """
        return result_dict(self, ["name", ("time_s", "time"), "where",
                                  ("value", nonfinite_as_none("value")),
                                  ("limit", nonfinite_as_none("limit")), "message", "terminal"])


@dataclass(frozen=True)
class SolverStats:
    """How a run was integrated.

    Attributes
    ----------
    method : str
        The scipy solver (``"RK45"``, ``"DOP853"``, ``"BDF"``, ``"Radau"``, ``"LSODA"``).
    reason : str
        Why that method (the measurement of ``method="auto"``, or "given").
    evaluations : int
        Right-hand-side evaluations (state columns evaluated; a Jacobian by differences
        counts its columns).
    calls : int
        Calls of the right-hand side (a vectorised call evaluates several columns).
    steps : int
        Accepted steps.
    jacobians : int
        Jacobian evaluations (implicit methods).
    lu : int
        LU decompositions (implicit methods).
    wall_time_s : float
        Time of the integration (s), outputs excluded.
    output_time_s : float
        Time of the outputs (s).
    rhs_cost_s : float
        Measured mean cost of one single-column evaluation (s).
    stiffness : float
        Largest eigenvalue modulus of the Jacobian at the start (1/s), NaN if not measured.
    rtol, atol : float
        Tolerances (atol: the one of the displacements).
    """

    method: str
    reason: str
    evaluations: int
    calls: int
    steps: int
    jacobians: int
    lu: int
    wall_time_s: float
    output_time_s: float
    rhs_cost_s: float
    stiffness: float
    rtol: float
    atol: float

    def to_dict(self) -> dict:
        """The statistics as plain values (the stiffness None where not measured).

        Returns
        -------
        dict
        """
        return result_dict(self, ["method", "reason", "evaluations", "calls", "steps",
                                  "jacobians", "lu", "wall_time_s", "output_time_s",
                                  "rhs_cost_s", ("stiffness_per_s",
                                                 nonfinite_as_none("stiffness")),
                                  "rtol", "atol"])


class NonlinearResponse(ct.TimeResponseData):
    """A nonlinear run: python-control's time response with events, statistics and notes.

    Parameters
    ----------
    time : numpy.ndarray
        Output times (s).
    outputs, states, inputs : numpy.ndarray
        ``(n, n_t)`` each.
    output_labels, state_labels, input_labels : sequence of str
        Signal names.
    units : sequence of str
        Unit of each output.
    speed : numpy.ndarray
        Speed (m/s) at each output time.
    status : str
        One of :data:`STATUSES`.
    events : sequence of RunEvent
        Everything that happened, in time order.
    stats : SolverStats
        How it was integrated.
    notes : sequence of str
        Validity notes: the model's and the run's.
    limits : dict
        ``{output name: limit}`` the plots draw (Nadal's ``Y/Q`` per wheel).
    sysname : str
        Name of the system.
    params : dict
        The parameters of the run (``V``, ``curvature``, ``cant``).

    Attributes
    ----------
    status, events, stats, notes, units, speed, limits
        As given.
    """

    def __init__(self, time, outputs, states, inputs, *, output_labels, state_labels,
                 input_labels, units, speed, status, events, stats, notes, limits, sysname,
                 params):
        last = events[-1] if events and events[-1].terminal else None
        super().__init__(time, outputs, states, inputs, output_labels=list(output_labels),
                         state_labels=list(state_labels), input_labels=list(input_labels),
                         title=f"Nonlinear run of {sysname}", sysname=sysname, params=params,
                         success=status == "completed", plot_inputs=False,
                         message=None if last is None else last.message)
        self.status = status
        self.events = tuple(events)
        self.stats = stats
        self.notes = tuple(notes)
        self.units = dict(zip(output_labels, units, strict=True))
        self.speed = np.asarray(speed, float)
        self.limits = dict(limits)

    def signal(self, name: str) -> np.ndarray:
        """One output or state over time, by name (signal or dotted form).

        Parameters
        ----------
        name : str
            ``"car5_floor_y_acc"`` or ``"car5.floor_y_acc"``; a state name also works.

        Returns
        -------
        numpy.ndarray
            ``(n_t,)``.

        Raises
        ------
        KeyError
            An unknown name, naming the closest ones.
        """
        key = str(name).replace(".", "_")
        if key in self.output_labels:
            return np.asarray(self.outputs)[self.output_labels.index(key)]
        if key in self.state_labels:
            return np.asarray(self.states)[self.state_labels.index(key)]
        import difflib

        close = difflib.get_close_matches(key, self.output_labels + self.state_labels, n=3)
        raise KeyError(f"no signal {name!r}" + (f"; did you mean {', '.join(close)}?"
                                                if close else ""))

    def plot(self, signals=None, ax=None, **kwargs):
        """Plot signals against time with their units, limits and the events.

        Parameters
        ----------
        signals : sequence of str, optional
            Output or state names, one axes each (default: a floor acceleration, the leading
            wheelset's displacement, its Y/Q against Nadal, its sum Y).
        ax : sequence of matplotlib Axes, optional
            Axes to draw into.
        **kwargs
            Passed to ``matplotlib.axes.Axes.plot``.

        Returns
        -------
        control.ControlPlot
            See :func:`articss.plotting.nonlinear.plot_response`.
        """
        from ..plotting.nonlinear import plot_response

        return plot_response(self, signals=signals, ax=ax, **kwargs)

    def to_dict(self) -> dict:
        """Summary of the run (no time series): status, events, statistics, notes.

        Returns
        -------
        dict
        """
        return result_dict(self, ["status", ("duration_s", lambda r: r.time[-1] - r.time[0]),
                                  "events", "stats", "notes"])
