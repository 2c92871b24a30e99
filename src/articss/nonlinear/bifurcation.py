"""Nonlinear critical speed and the stable limit-cycle branch (issue 24, item 4).

* :func:`linear_critical_speed`: the lowest speed at which the linearisation of the nonlinear
  consist at the centred state (``ct.linearize``; with a contact table, the table's slopes at
  the centre) has an eigenvalue with a positive real part, by a scan and bisection.
* :func:`ramp_down`: the ramp-down method. The run starts on a perturbed state at a speed
  above the linear critical speed, holds it until the hunting settles, then decelerates at a
  constant rate; the nonlinear critical speed is the speed at which the amplitude of the
  leading wheelset's lateral displacement (its peaks) falls below a threshold.
* :func:`limit_cycle_branch`: the **stable** limit-cycle branch by long runs at fixed speeds,
  from the highest speed down, each run started from the end of the previous one (natural
  continuation along the attracting branch). Each point is the amplitude and frequency of the
  last measuring window once the amplitude no longer changes; a point whose amplitude decays
  below the threshold ends the branch. **Only attracting cycles are found this way**: the
  unstable branch of a subcritical bifurcation (the saddle cycles between the stable cycle and
  the centred state) comes from shooting (:mod:`articss.nonlinear.shooting`).
* :func:`quasi_linear_estimate`: the quasi-linear estimate of the contact issue
  (:func:`articss.studies.quasi_linear_hunting` on the model's own contact table and consist):
  the lowest critical speed over the amplitude of the tread linearisation.
* :func:`bifurcation`: all of these and the verdict (subcritical when the cycle persists below
  the linear critical speed), and optionally both branches by shooting
  (:func:`articss.nonlinear.shooting.shooting_branch`: Newton on the period map, Floquet
  multipliers, continued in the amplitude through the fold onto the unstable branch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import KMH
from ..results import nonfinite_as_none, result_dict
from .model import NonlinearConsist
from .simulate import simulate

__all__ = ["SpeedRamp", "LinearCritical", "BranchPoint", "RampDown", "BifurcationResult",
           "linear_critical_speed", "ramp_down", "limit_cycle_branch", "bifurcation",
           "amplitude_frequency", "quasi_linear_estimate", "ramp_result",
           "AMPLITUDE_THRESHOLD_M"]

#: Amplitude of the leading wheelset's lateral displacement below which no limit cycle is
#: counted (m): a thousand times the solver's displacement tolerance at the default rtol, and
#: below the smallest cycle measured on S1002/60E1/40 (0.4 mm near the fold, one car): a
#: 0.5 mm threshold would cut the branch above its fold.
AMPLITUDE_THRESHOLD_M = 1e-4


@dataclass(frozen=True)
class SpeedRamp:
    """``V(t)``: ``v_start`` until ``hold_s``, then down at ``decel`` to ``v_end`` (m/s).

    Attributes
    ----------
    v_start, v_end : float
        m/s.
    decel : float
        m/s², > 0.
    hold_s : float
        s.
    """

    v_start: float
    v_end: float
    decel: float
    hold_s: float

    @property
    def duration(self) -> float:
        """Time to reach ``v_end`` (s)."""
        return self.hold_s + (self.v_start - self.v_end) / self.decel

    def __call__(self, t):
        t = np.asarray(t, float)
        return np.clip(self.v_start - self.decel * np.maximum(t - self.hold_s, 0.0),
                       self.v_end, None)


@dataclass(frozen=True)
class LinearCritical:
    """The linear critical speed of the linearised nonlinear consist.

    Attributes
    ----------
    speed : float
        m/s, NaN if no crossing in the range.
    frequency : float
        Hz of the crossing mode, NaN without one.
    found : bool
        A crossing from damped to undamped in the range.
    range : tuple of float
        Searched speeds (m/s).
    """

    speed: float
    frequency: float
    found: bool
    range: tuple

    def to_dict(self) -> dict:
        """``speed_kmh`` (None without a crossing), ``frequency_hz``, ``found``.

        Returns
        -------
        dict
        """
        return result_dict(self, [("speed_kmh", nonfinite_as_none(lambda r: r.speed / KMH)),
                                  ("frequency_hz", nonfinite_as_none("frequency")), "found",
                                  ("range_kmh", lambda r: [v / KMH for v in r.range])])


def _growth(model, V):
    A = model.linearize(model.centred_state(), 0, params={"V": float(V)}).A
    ev = np.linalg.eigvals(A)
    i = int(np.argmax(ev.real))
    return float(ev[i].real), abs(float(ev[i].imag)) / (2 * math.pi)


def linear_critical_speed(model, vmin: float = 5.0, vmax: float = 160.0, n: int = 32,
                          tol: float = 1e-3) -> LinearCritical:
    """Lowest speed where the linearisation at the centred state turns unstable.

    Parameters
    ----------
    model : NonlinearConsist
        The consist.
    vmin, vmax : float
        Searched speeds (m/s).
    n : int
        Scan points before the bisection.
    tol : float
        Bisection tolerance (m/s).

    Returns
    -------
    LinearCritical
        With ``found`` False (and NaN) when the range has no crossing (stable over it, or
        unstable from ``vmin``).

    See Also
    --------
    articss.critical_speed : the linear model's own search (identical without a contact
        table, the linear model being this one's linearisation).
    """
    _check_model(model)
    if not (0 < vmin < vmax):
        raise ValueError(f"need 0 < vmin < vmax (m/s), got {vmin!r}, {vmax!r}")
    grid = np.linspace(vmin, vmax, int(n))
    g = [_growth(model, v)[0] for v in grid]
    idx = [k for k in range(1, len(grid)) if g[k - 1] < 0 <= g[k]]
    if not idx or g[0] >= 0:
        return LinearCritical(math.nan, math.nan, False, (float(vmin), float(vmax)))
    lo, hi = grid[idx[0] - 1], grid[idx[0]]
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _growth(model, mid)[0] < 0 else (lo, mid)
    v = 0.5 * (lo + hi)
    return LinearCritical(float(v), _growth(model, v)[1], True, (float(vmin), float(vmax)))


def amplitude_frequency(t, y):
    """Amplitude (largest peak of ``|y|``) and frequency (upward zero crossings) of a signal.

    Parameters
    ----------
    t, y : numpy.ndarray
        Times (s) and the signal.

    Returns
    -------
    amplitude : float
        Largest ``|y|`` (units of ``y``).
    frequency : float
        Hz from the mean interval between upward zero crossings of ``y - mean(y)``; NaN with
        fewer than two crossings.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    amp = float(np.max(np.abs(y))) if y.size else math.nan
    z = y - np.mean(y)
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    if up.size < 2:
        return amp, math.nan
    tc = t[up] - z[up] * (t[up + 1] - t[up]) / (z[up + 1] - z[up])
    return amp, float((up.size - 1) / (tc[-1] - tc[0]))


def _envelope(t, y):
    """Peaks of ``|y|`` (times, values): the amplitude's envelope over a run."""
    a = np.abs(np.asarray(y, float))
    i = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])) + 1
    return t[i], a[i]


@dataclass(frozen=True)
class BranchPoint:
    """One point of the limit-cycle branch.

    Attributes
    ----------
    speed : float
        m/s.
    amplitude : float
        Largest ``|y_rel|`` of the leading wheelset over the measuring window (m).
    frequency : float
        Hz.
    stable : bool
        Attracting (found by a long run). The branch holds no unstable points.
    alive : bool
        A limit cycle (amplitude above the threshold and steady); False for the point where
        the cycle died (amplitude decayed), which ends the branch.
    change : float
        Relative change of the peak amplitude between the two halves of the window.
    status : str
        The run's status (an event may end a run: then not alive).
    """

    speed: float
    amplitude: float
    frequency: float
    stable: bool
    alive: bool
    change: float
    status: str

    def to_dict(self) -> dict:
        """``speed_kmh``, ``amplitude_mm``, ``frequency_hz``, ``stable``, ``alive`` ...

        Returns
        -------
        dict
        """
        return result_dict(self, [("speed_kmh", lambda p: p.speed / KMH),
                                  ("amplitude_mm", lambda p: 1e3 * p.amplitude),
                                  ("frequency_hz", nonfinite_as_none("frequency")), "stable",
                                  "alive", ("amplitude_change", nonfinite_as_none("change")),
                                  "status"])


def _lead(model) -> str:
    return model.core.wr.names[0].replace(".", "_") + "_y_rel"


def _perturbed(model, perturb_m: float) -> np.ndarray:
    x = model.centred_state()
    x[model.state_position(f"{model.core.wr.names[0]}.y")] = float(perturb_m)
    return x


def limit_cycle_branch(model, speeds, *, x0=None, perturb_m: float = 0.005,
                       settle_s: float = 3.0, measure_s: float = 2.0,
                       threshold_m: float = AMPLITUDE_THRESHOLD_M,
                       steady_tol: float = 0.05, rtol: float = 1e-4) -> tuple:
    """The stable limit-cycle branch by long runs, from the highest speed down.

    Parameters
    ----------
    model : NonlinearConsist
        With a contact table (the constant-conicity consist is linear in its wheel-rail
        element: it has no limit cycle).
    speeds : sequence of float
        Speeds (m/s), visited from the highest down.
    x0 : array_like, optional
        Start of the first run (default the leading wheelset displaced by ``perturb_m``).
    perturb_m : float
        m.
    settle_s, measure_s : float
        Run time before the measuring window, and the window (s). A run whose amplitude still
        changes by more than ``steady_tol`` between the window's halves is run once more.
    threshold_m : float
        Amplitude below which there is no cycle (m).
    steady_tol : float
        Relative change of the peaks between the window's halves counted as steady.
    rtol : float
        Solver tolerance.

    Returns
    -------
    tuple of BranchPoint
        Highest speed first; the last point is the one where the cycle died (``alive``
        False), if it did within the speeds.
    """
    _check_model(model)
    v_all = sorted((float(v) for v in speeds), reverse=True)
    if not v_all:
        raise ValueError("limit_cycle_branch: give at least one speed")
    x = _perturbed(model, perturb_m) if x0 is None else np.asarray(x0, float)
    lead = _lead(model)
    out = []
    for v in v_all:
        change = math.inf
        status = "completed"
        for _attempt in range(2):
            run = simulate(model, settle_s + measure_s, V=v, x0=x, rtol=rtol)
            status = run.status
            x = np.asarray(run.states)[:, -1]
            if status != "completed":
                break
            t = np.asarray(run.time)
            y = run.signal(lead)
            w = t >= t[-1] - measure_s
            tp, ap = _envelope(t[w], y[w])
            half = tp < t[-1] - 0.5 * measure_s
            if ap.size < 4 or not half.any() or half.all():
                change = math.inf if ap.size else 0.0
                amp, freq = amplitude_frequency(t[w], y[w])
            else:
                a1, a2 = ap[half].max(), ap[~half].max()
                change = abs(a2 - a1) / max(a1, a2)
                amp, freq = amplitude_frequency(t[w], y[w])
            if amp < threshold_m or change <= steady_tol:
                break
        alive = status == "completed" and amp >= threshold_m and change <= steady_tol
        out.append(BranchPoint(v, float(amp) if status == "completed" else math.nan,
                               freq if status == "completed" else math.nan, alive, alive,
                               float(change), status))
        if not alive:
            break
    return tuple(out)


@dataclass(frozen=True)
class RampDown:
    """A ramp-down run and the speed where its limit cycle died.

    Attributes
    ----------
    speed : float
        Nonlinear critical speed (m/s): the speed at the last peak above the threshold; NaN if
        the cycle never formed or never died (see ``found``).
    found : bool
        The cycle formed and died within the ramp.
    ramp : SpeedRamp
        The speed profile.
    status : str
        The run's status.
    message : str
        What happened, one line.
    time, speed_profile, envelope : numpy.ndarray
        Peak times (s), the speed there (m/s) and the peak amplitudes (m).
    wall_time_s : float
        Wall time of the run's integration (s).
    """

    speed: float
    found: bool
    ramp: SpeedRamp
    status: str
    message: str
    time: np.ndarray
    speed_profile: np.ndarray
    envelope: np.ndarray
    wall_time_s: float

    def to_dict(self) -> dict:
        """``speed_kmh`` (None when not found), ``found``, ``message``, the ramp.

        Returns
        -------
        dict
        """
        return result_dict(self, [
            ("speed_kmh", nonfinite_as_none(lambda r: r.speed / KMH)), "found", "status",
            "message", ("start_kmh", lambda r: r.ramp.v_start / KMH),
            ("end_kmh", lambda r: r.ramp.v_end / KMH),
            ("deceleration_m_s2", "ramp.decel"), ("hold_s", "ramp.hold_s"), "wall_time_s"])


def ramp_down(model, v_start: float, v_end: float, *, decel: float = 1.0,
              hold_s: float = 3.0, x0=None, perturb_m: float = 0.005,
              threshold_m: float = AMPLITUDE_THRESHOLD_M, rtol: float = 1e-4,
              actuators=None) -> RampDown:
    """The ramp-down method: decelerate from a hunting state, record where hunting dies.

    Parameters
    ----------
    model : NonlinearConsist
        With a contact table.
    v_start, v_end : float
        Start (above the linear critical speed) and end speeds (m/s), ``v_end < v_start``.
    decel : float
        Deceleration (m/s²). A slower ramp follows the branch more closely: the amplitude
        lags the speed by about the decay time of the least-damped mode.
    hold_s : float
        Time at ``v_start`` before the ramp (s), for the hunting to settle.
    x0 : array_like, optional
        Initial state (default the leading wheelset displaced by ``perturb_m``).
    perturb_m : float
        m.
    threshold_m : float
        Amplitude below which the cycle has died (m).
    rtol : float
        Solver tolerance.
    actuators : callable, optional
        ``actuators(t, x)`` yaw-actuator torques (N m), as :func:`simulate`: the nonlinear
        critical speed of a closed loop.

    Returns
    -------
    RampDown
    """
    _check_model(model)
    if not (0 < v_end < v_start):
        raise ValueError(f"need 0 < v_end < v_start (m/s), got {v_start!r}, {v_end!r}")
    if not (decel > 0 and hold_s >= 0):
        raise ValueError(f"need decel > 0 (m/s^2) and hold_s >= 0 (s), got {decel!r}, "
                         f"{hold_s!r}")
    ramp = SpeedRamp(float(v_start), float(v_end), float(decel), float(hold_s))
    x = _perturbed(model, perturb_m) if x0 is None else np.asarray(x0, float)
    run = simulate(model, ramp.duration, V=ramp, x0=x, rtol=rtol, actuators=actuators)
    return ramp_result(np.asarray(run.time), run.signal(_lead(model)), ramp, run.status,
                       run.message, run.stats.wall_time_s, threshold_m)


def ramp_result(t, y, ramp: SpeedRamp, status: str, message: str = "",
                wall_time_s: float = math.nan,
                threshold_m: float = AMPLITUDE_THRESHOLD_M) -> RampDown:
    """Read a ramp-down run: the speed at the last peak above the threshold.

    The one reading of :func:`ramp_down`, also for a run made elsewhere (a closed loop
    through ``control.input_output_response``).

    Parameters
    ----------
    t : array_like
        Times of the run (s).
    y : array_like
        The leading wheelset's ``y_rel`` (m).
    ramp : SpeedRamp
        The run's speed profile.
    status : str
        ``"completed"`` or the event that ended the run.
    message : str
        The run's own message (for a run that did not complete).
    wall_time_s : float
        s.
    threshold_m : float
        Amplitude below which the cycle has died (m).

    Returns
    -------
    RampDown
    """
    t = np.asarray(t, float)
    v_start, v_end, hold_s = ramp.v_start, ramp.v_end, ramp.hold_s
    tp, ap = _envelope(t, y)
    vp = ramp(tp)
    on_ramp = tp >= hold_s
    if status != "completed":
        msg = f"the run ended with {status} at {t[-1]:.2f} s ({message})"
        return RampDown(math.nan, False, ramp, status, msg, tp, vp, ap, wall_time_s)
    if not on_ramp.any() or ap[on_ramp][0] < threshold_m:
        msg = (f"no hunting at the start ({v_start / KMH:.0f} km/h): the amplitude is below "
               f"{1e3 * threshold_m:g} mm when the ramp begins; start higher")
        return RampDown(math.nan, False, ramp, status, msg, tp, vp, ap, wall_time_s)
    above = np.flatnonzero(on_ramp & (ap >= threshold_m))
    last = above[-1]
    if last == ap.size - 1 or not np.any(on_ramp[last + 1:] & (ap[last + 1:] < threshold_m)):
        msg = f"the hunting did not die down to {v_end / KMH:.0f} km/h"
        return RampDown(math.nan, False, ramp, status, msg, tp, vp, ap, wall_time_s)
    v = float(vp[last])
    return RampDown(v, True, ramp, status, f"hunting dies at {v / KMH:.1f} km/h", tp, vp, ap,
                    wall_time_s)


@dataclass(frozen=True)
class BifurcationResult:
    """Linear and nonlinear critical speeds and the stable limit-cycle branch.

    Attributes
    ----------
    linear : LinearCritical
    ramp : RampDown
    branch : tuple of BranchPoint
    notes : tuple of str
    orbits : tuple of PeriodicOrbit
        Cycles by shooting (stable and unstable), empty when not asked for.
    quasi_linear : articss.studies.HuntingResult or None
        The quasi-linear hunting curve of the same consist and contact table
        (:func:`quasi_linear_estimate`); None without a table or when not asked for.
    """

    linear: LinearCritical
    ramp: RampDown
    branch: tuple
    notes: tuple
    orbits: tuple = ()
    quasi_linear: object = None

    @property
    def quasi_linear_critical_speed(self) -> float:
        """Lowest point of the quasi-linear hunting curve (m/s); NaN without the curve, when
        it is stable throughout or when the lowest point is only an upper bound (unstable
        already at the search's lowest speed)."""
        q = self.quasi_linear
        if q is None or q.lowest_critical_speed_kmh is None or q.lowest_is_upper_bound:
            return math.nan
        return q.lowest_critical_speed_kmh * KMH

    @property
    def fold_speed(self) -> float:
        """Lowest speed of the converged shooting orbits (m/s): the fold to the orbits'
        resolution; NaN without orbits."""
        v = [o.speed for o in self.orbits if o.converged]
        return min(v) if v else math.nan

    def plot(self, ax=None):
        """Amplitude against speed (:func:`articss.plotting.nonlinear.plot_bifurcation`).

        Parameters
        ----------
        ax : matplotlib Axes, optional

        Returns
        -------
        control.ControlPlot
        """
        from ..plotting.nonlinear import plot_bifurcation

        return plot_bifurcation(self, ax=ax)

    @property
    def lowest_branch_speed(self) -> float:
        """Lowest speed of the branch with a limit cycle (m/s), NaN if none."""
        alive = [p.speed for p in self.branch if p.alive]
        return min(alive) if alive else math.nan

    @property
    def subcritical(self) -> bool | None:
        """The cycle persists below the linear critical speed; None without both speeds."""
        v = self.lowest_branch_speed
        if not (self.linear.found and math.isfinite(v)):
            return None
        return bool(v < self.linear.speed)

    def to_dict(self) -> dict:
        """The contract of ``articss bifurcation --json`` and the detail.

        Returns
        -------
        dict
            ``linear_critical_speed_kmh``, ``nonlinear_critical_speed_kmh`` (the ramp-down's),
            ``quasi_linear_critical_speed_kmh`` (the quasi-linear curve's lowest point; None
            without a table, stable throughout or only an upper bound: ``quasi_linear`` says
            which), ``branch`` (``speed_kmh``, ``amplitude_mm``, ``frequency_hz``, ``stable``
            ...); ``lowest_branch_speed_kmh``, ``subcritical``, ``ramp``, ``linear``,
            ``quasi_linear``, ``notes``.
        """
        low = self.lowest_branch_speed
        out = {"linear_critical_speed_kmh": (self.linear.speed / KMH if self.linear.found
                                             else None),
               "nonlinear_critical_speed_kmh": (self.ramp.speed / KMH if self.ramp.found
                                                else None),
               "quasi_linear_critical_speed_kmh": (self.quasi_linear_critical_speed / KMH
                                                   if math.isfinite(
                                                       self.quasi_linear_critical_speed)
                                                   else None),
               "branch": [p.to_dict() for p in self.branch],
               "lowest_branch_speed_kmh": low / KMH if math.isfinite(low) else None,
               "subcritical": self.subcritical,
               "unstable_branch": ("by shooting: see shooting_branch" if self.orbits else
                                   "not computed (long runs find attracting cycles only)"),
               "shooting_branch": [o.to_dict() for o in self.orbits],
               "fold_speed_kmh": (self.fold_speed / KMH if math.isfinite(self.fold_speed)
                                  else None),
               "ramp": self.ramp.to_dict(), "linear": self.linear.to_dict(),
               "quasi_linear": _quasi_summary(self.quasi_linear),
               "notes": list(self.notes)}
        return result_dict(out, list(out))


def bifurcation(model, speeds, *, v_start: float | None = None, v_end: float | None = None,
                decel: float = 1.0, hold_s: float = 3.0, settle_s: float = 3.0,
                measure_s: float = 2.0, threshold_m: float = AMPLITUDE_THRESHOLD_M,
                vmax_linear: float = 160.0, shooting_points: int = 0,
                quasi_linear: bool = True) -> BifurcationResult:
    """Linear critical speed, ramp-down nonlinear critical speed and the stable branch.

    Parameters
    ----------
    model : NonlinearConsist
        With a contact table.
    speeds : sequence of float
        Speed grid of the branch (m/s).
    v_start, v_end : float, optional
        Ramp (m/s); default the grid's highest and lowest speeds.
    decel, hold_s : float
        As :func:`ramp_down`.
    settle_s, measure_s : float
        As :func:`limit_cycle_branch`.
    threshold_m : float
        Amplitude below which there is no cycle (m), both methods.
    vmax_linear : float
        Highest speed of the linear search (m/s).
    shooting_points : int
        Orbits by shooting (0: none), from the cycle at the lowest speed of the long-run
        branch, continued in amplitude through the fold
        (:func:`articss.nonlinear.shooting.shooting_branch`).
    quasi_linear : bool
        Add the quasi-linear estimate (:func:`quasi_linear_estimate`; a fraction of a second
        for one car) when the model has a contact table.

    Returns
    -------
    BifurcationResult

    See Also
    --------
    quasi_linear_estimate, articss.studies.quasi_linear_hunting
    """
    _check_model(model)
    grid = sorted(float(v) for v in speeds)
    if len(grid) < 2:
        raise ValueError("bifurcation: give at least two speeds for the branch")
    lin = linear_critical_speed(model, vmin=min(5.0, grid[0]), vmax=max(vmax_linear, grid[-1]))
    ramp = ramp_down(model, grid[-1] if v_start is None else v_start,
                     grid[0] if v_end is None else v_end, decel=decel, hold_s=hold_s,
                     threshold_m=threshold_m)
    branch = limit_cycle_branch(model, grid, settle_s=settle_s, measure_s=measure_s,
                                threshold_m=threshold_m)
    notes = list(model.notes)
    notes.append(f"branch: attracting limit cycles by long runs ({settle_s:g} s + "
                 f"{measure_s:g} s per speed, continued from the highest speed down)")
    if branch and branch[-1].alive:
        notes.append(f"the cycle lives down to the lowest speed of the grid "
                     f"({grid[0] / KMH:.0f} km/h): extend the grid")
    if not ramp.found:
        notes.append(f"ramp-down: {ramp.message}")
    orbits = ()
    alive = [p.speed for p in branch if p.alive]
    if shooting_points and alive:
        from .shooting import shooting_branch

        orbits = shooting_branch(model, min(alive), int(shooting_points))
        if not orbits[-1].converged:
            notes.append(f"shooting: Newton did not converge at the crossing rate "
                         f"{orbits[-1].rate:.3g} m/s; the branch stops there")
        undecided = sum(o.stable is None for o in orbits if o.converged)
        if undecided:
            notes.append(f"shooting: {undecided} orbit(s) with a multiplier within the "
                         "monodromy's accuracy of the unit circle: stability undecided")
    elif shooting_points:
        notes.append("shooting: no stable cycle on the grid to start from")
    else:
        notes.append("the unstable branch is not computed (give shooting points)")
    quasi = None
    if quasi_linear and model.contact is not None:
        quasi = quasi_linear_estimate(model)
        notes.extend(_quasi_notes(model, quasi))
    elif quasi_linear:
        notes.append("quasi-linear estimate: not computed (constant conicity: no amplitude "
                     "dependence)")
    return BifurcationResult(lin, ramp, branch, tuple(notes), tuple(orbits), quasi)


def quasi_linear_estimate(model, amplitudes_mm=None, *, vmin_kmh: float = 20.0,
                          vmax_kmh: float = 600.0):
    """The quasi-linear hunting curve of the model's own consist and contact table.

    :func:`articss.studies.quasi_linear_hunting` on ``model.contact.table`` (the table the
    nonlinear consist evaluates, built for its ``r0``, before its jump smoothing) and the point
    of its linear model (:meth:`articss.models.ModelPoint.of`): every amplitude's contact
    linearised (EN 15302 conicity, Γ, Δ, Kalker's creep coefficients at the static loads) and
    the linear consist's critical speed searched. Its lowest point
    (``lowest_critical_speed_kmh``) is the classic estimate of the nonlinear critical speed.

    Parameters
    ----------
    model : NonlinearConsist
        With a contact table.
    amplitudes_mm : sequence of float, optional
        Amplitudes (mm); default the study's 20 from 0.1 mm to the largest on the tread.
    vmin_kmh, vmax_kmh : float
        Searched speed range (km/h).

    Returns
    -------
    articss.studies.HuntingResult

    Raises
    ------
    ValueError
        A model without a contact table.

    See Also
    --------
    bifurcation : beside the linear and nonlinear critical speeds.
    """
    from ..models.factory import ModelPoint
    from ..studies.hunting import quasi_linear_hunting

    _check_model(model)
    if model.contact is None:
        raise ValueError("quasi_linear_estimate: the model has no contact table (constant "
                         "conicity has no amplitude dependence)")
    return quasi_linear_hunting(model.contact.table, ModelPoint.of(model.lateral),
                                amplitudes_mm, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh, n_jobs=1)


def _quasi_notes(model, quasi) -> list:
    """What the quasi-linear estimate leaves out of the nonlinear model, and its validity."""
    out = []
    if quasi.lowest_critical_speed_kmh is None:
        out.append(f"quasi-linear estimate: stable at every amplitude up to "
                   f"{quasi.vmax_kmh:g} km/h")
    elif quasi.lowest_is_upper_bound:
        out.append(f"quasi-linear estimate: unstable already at {quasi.vmin_kmh:g} km/h "
                   "(only an upper bound: no value given)")
    else:
        out.append(f"quasi-linear estimate: lowest critical speed "
                   f"{quasi.lowest_critical_speed_kmh:.1f} km/h at "
                   f"{quasi.lowest_at_amplitude_mm:.3f} mm ({quasi.amplitude_mm.size} "
                   f"amplitudes, {quasi.method} linearisation of the unsmoothed table, "
                   "Kalker's linear creep at the static loads, linear suspension)")
    if model.core.wr.law != "linear":
        out.append(f"quasi-linear estimate: Kalker's linear creep, the nonlinear model's "
                   f"{model.core.wr.law!r} law is not in it")
    return out


def _quasi_summary(quasi) -> dict | None:
    if quasi is None:
        return None
    return {"lowest_critical_speed_kmh": quasi.lowest_critical_speed_kmh,
            "lowest_at_amplitude_mm": quasi.lowest_at_amplitude_mm,
            "lowest_is_upper_bound": quasi.lowest_is_upper_bound,
            "small_amplitude_critical_speed_kmh": quasi.linear_critical_speed_kmh,
            "bifurcation": quasi.bifurcation, "stable_throughout": quasi.stable_throughout,
            "method": quasi.method, "amplitude_mm": [float(a) for a in quasi.amplitude_mm],
            "critical_speed_kmh": [None if not math.isfinite(v) else float(v)
                                   for v in quasi.critical_speed_kmh],
            "reading": quasi.reading()}


def _check_model(model) -> None:
    if not isinstance(model, NonlinearConsist):
        raise ValueError("needs a NonlinearConsist (articss.nonlinear_model), got "
                         f"{type(model).__name__}")
