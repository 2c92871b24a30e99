"""The fast integrator path of the nonlinear consist: long runs with events.

:func:`simulate` drives one of scipy's ODE solvers step by step (``scipy.integrate.RK45``,
``DOP853``, ``BDF``, ``Radau`` or ``LSODA``) on the consist's vectorised right-hand side
(:class:`articss.nonlinear.dynamics.ConsistDynamics`), with the track under every wheelset at
its exact delay (:class:`articss.nonlinear.track.TrackExcitation`). After each accepted step
it looks at the wheels and stops, with a named event, at

* **flange climb**: a wheel's ``Y/Q`` above Nadal's limit (the flange angle of the contact and
  ``mu``) over ``climb_distance_m`` of running (EN 14363 judges ``Y/Q`` over 2 m), or its
  contact point past the flange's steepest point (the wheel is on its way up);
* **wheel lift**: a vertical wheel load at or below zero;
* **contact range**: a wheel beyond the contact table (the table is never extrapolated: the
  run ends with the last state computed inside it);
* **solver failure**: the solver's own failure, a state that is not finite or beyond any
  physical size, or the evaluation budget spent, with the time and the state norm.

Flange contact (and, without a contact table, the flange clearance of the constant-conicity
contact) and creep forces beyond ``mu N`` under the linear law are recorded as non-terminal
events and notes. ``method="auto"`` chooses the solver by measurement (``docs/nonlinear.md``):
the largest eigenvalue modulus of the Jacobian at the start decides between an explicit
Runge-Kutta method and BDF with the Jacobian's sparsity.
"""

from __future__ import annotations

import math
import time as _time

import numpy as np
from scipy import integrate

from ..parallel import blas_limits
from .model import NonlinearConsist, speed_at
from .results import NonlinearResponse, RunEvent, SolverStats
from .track import TrackExcitation, distance

__all__ = ["simulate", "METHODS", "STIFF_RATE", "DEFAULT_OUTPUT_STEP", "CLIMB_DISTANCE_M"]

#: Solvers :func:`simulate` takes.
METHODS = ("auto", "RK45", "DOP853", "BDF", "Radau", "LSODA")

#: ``method="auto"``: above this largest eigenvalue modulus of the Jacobian (1/s) the run
#: uses BDF with the Jacobian's sparsity, below it RK45 (measured, docs/nonlinear.md).
STIFF_RATE = 2000.0

#: Output sampling of :func:`simulate` when a duration is given (s).
DEFAULT_OUTPUT_STEP = 0.005

#: Running distance over which Y/Q must exceed Nadal's limit for flange climb (m).
CLIMB_DISTANCE_M = 2.0

# a state whose norm exceeds this is no consist any more (m, rad, m/s): the run failed
_STATE_NORM_MAX = 1e3

_SOLVERS = {"RK45": integrate.RK45, "DOP853": integrate.DOP853, "BDF": integrate.BDF,
            "Radau": integrate.Radau, "LSODA": integrate.LSODA}


class _Run:
    """The right-hand side of one run: inputs at time t, counts, the out-of-table flag."""

    def __init__(self, model: NonlinearConsist, V, track, actuators, curvature, cant,
                 t_end):
        self.dyn = model.core
        self.V, self.track, self.actuators = V, track, actuators
        self.curvature, self.cant = curvature, cant
        self.evaluations = self.calls = 0
        self.outside = False
        if track is not None and callable(V):
            grid = np.linspace(0.0, t_end, max(2, int(math.ceil(t_end / 1e-3)) + 1))
            self._s = (grid, distance(V, grid)[0])
        else:
            self._s = None
        # the speed was checked over the run (simulate); a constant needs no work per call
        self._v = None if callable(V) else np.array([float(V)])
        self._u1 = np.zeros((self.dyn.n_inputs, 1))
        self._rows = None if track is None else track.input_rows(self.dyn.n_ws)
        self._table = self.dyn.wr.geometry is not None    # else no wheel is ever outside

    def speed(self, t):
        if self._v is not None:
            size = np.size(t)
            return self._v if size == 1 else self._v.repeat(size)
        return np.atleast_1d(np.asarray(self.V(t), float)) * np.ones(np.size(t))

    def inputs(self, t, x):
        """Inputs ``(n_inputs, m)`` at times ``t`` (array) for states ``x`` ``(n, m)``."""
        dyn = self.dyn
        t = np.atleast_1d(np.asarray(t, float))
        m = x.shape[1]
        u = np.zeros((dyn.n_inputs, m))
        if self.track is not None:
            v = self.speed(t)
            s = (np.interp(t, *self._s) if self._s is not None else v * t)
            w, wd = self.track.at_distance(s, v)
            if t.size == 1 and m > 1:
                w, wd = np.repeat(w, m, axis=2), np.repeat(wd, m, axis=2)
            u[:3 * dyn.n_ws] = w.reshape(-1, m)
            u[3 * dyn.n_ws:6 * dyn.n_ws] = wd.reshape(-1, m)
        if self.actuators is not None:
            for k in range(m):
                tk = float(t[min(k, t.size - 1)])
                a = np.asarray(self.actuators(tk, x[:, k]), float).reshape(-1)
                if a.size != dyn.n_act:
                    raise ValueError(f"actuators(t, x) must return {dyn.n_act} torques (N m), "
                                     f"got {a.size}")
                u[6 * dyn.n_ws:, k] = a
        return u

    def __call__(self, t, y):
        x = y.reshape(self.dyn.n_states, -1)
        m = x.shape[1]
        self.calls += 1
        self.evaluations += m
        v = self.speed(t)
        if m == 1 and self.actuators is None:
            # the solvers' case: one column, the track rows of a kept input buffer refreshed
            u = self._u1
            if self.track is not None:
                s = np.interp(t, *self._s) if self._s is not None else float(v[0]) * t
                self.track.fill_inputs(s, v, u[:, 0], self._rows)
        else:
            u = self.inputs(t, x)
        ev = self.dyn.evaluate(x, u, v if v.size == m else np.repeat(v, m), self.curvature,
                               self.cant)
        if self._table and ev.outside.any():
            self.outside = True
        return ev.xdot.reshape(y.shape)

    def full(self, t, x):
        """Full evaluation at times ``t`` ``(m,)`` for states ``(n, m)``."""
        t = np.atleast_1d(t)
        u = np.concatenate([self.inputs(t[k:k + 1], x[:, k:k + 1]) for k in range(t.size)],
                           axis=1) if self.actuators is not None else self.inputs(t, x)
        v = self.speed(t)
        return self.dyn.evaluate(x, u, v, self.curvature, self.cant, full=True), u, v


def _initial_state(model, x0):
    n = model.nstates
    if x0 is None:
        return np.zeros(n)
    if isinstance(x0, dict):
        x = np.zeros(n)
        for name, value in x0.items():
            x[model.state_position(name)] = float(value)
        return x
    x = np.asarray(x0, float).reshape(-1)
    if x.size != n:
        raise ValueError(f"x0 must have {n} states, got {x.size}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x0 holds NaN or inf")
    return x


def _times(t, output_step):
    if np.ndim(t) == 0:
        T = float(t)
        if not (math.isfinite(T) and T > 0):
            raise ValueError(f"t: a duration must be finite and > 0 s, got {t!r}")
        step = float(output_step)
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"output_step must be > 0 s, got {output_step!r}")
        n = int(round(T / step))
        return np.linspace(0.0, n * step, n + 1) if n >= 1 else np.array([0.0, T])
    times = np.asarray(t, float).reshape(-1)
    if times.size < 2 or not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0):
        raise ValueError("t: give a duration, or at least two increasing finite times (s)")
    return times


def _choose(method, run: _Run, x0, t0):
    """Solver and the reason; the Jacobian's largest eigenvalue modulus at the start."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    rho = float("nan")
    if method in ("auto", "BDF", "Radau"):
        v = float(run.speed(t0)[0])
        u = run.inputs(np.array([t0]), x0[:, None])[:, 0]
        jac = run.dyn.jacobian(x0, u, v, run.curvature, run.cant)
        run.evaluations += jac.shape[1] + 1
        with blas_limits():
            if jac.shape[0] <= 600:
                rho = float(np.max(np.abs(np.linalg.eigvals(jac))))
            else:  # a long consist: the largest modulus alone, by Arnoldi on the sparse form
                import scipy.sparse as sp
                from scipy.sparse.linalg import eigs

                lam = eigs(sp.csr_matrix(jac), k=1, which="LM", return_eigenvectors=False,
                           tol=1e-3)
                rho = float(np.max(np.abs(lam)))
    if method != "auto":
        return method, "given", rho
    if rho > STIFF_RATE:
        return "BDF", (f"stiff: largest eigenvalue modulus {rho:.0f} 1/s > {STIFF_RATE:g} 1/s "
                       "at the start"), rho
    return "RK45", (f"not stiff: largest eigenvalue modulus {rho:.0f} 1/s <= {STIFF_RATE:g} "
                    "1/s at the start"), rho


def simulate(model, t, *, V, track: TrackExcitation | None = None, x0=None, actuators=None,
             curvature: float = 0.0, cant: float = 0.0, method: str = "auto",
             rtol: float = 1e-4, atol: float | None = None, max_step: float | None = None,
             output_step: float = DEFAULT_OUTPUT_STEP,
             climb_distance_m: float = CLIMB_DISTANCE_M,
             max_evaluations: int = 5_000_000) -> NonlinearResponse:
    """Integrate the nonlinear consist, stopping with a named event where it must.

    Parameters
    ----------
    model : NonlinearConsist
        From :func:`articss.nonlinear_model`.
    t : float or array_like
        Duration (s; outputs every ``output_step`` from 0) or the output times (s).
    V : float or callable
        Speed (m/s), or a function of time for a ramp.
    track : TrackExcitation, optional
        The track under the wheelsets (:func:`articss.nonlinear.track_excitation`); None:
        perfect track.
    x0 : array_like or dict, optional
        Initial state (``n_states``), or ``{state name: value}`` (others zero); default the
        centred state.
    actuators : callable, optional
        ``actuators(t, x) -> (n_act,)`` yaw-actuator torques (N m); default none.
    curvature : float
        Track curvature (1/m, positive to the left), constant over the consist.
    cant : float
        Cant (m).
    method : {"auto", "RK45", "DOP853", "BDF", "Radau", "LSODA"}
        Solver; ``"auto"`` measures the stiffness at the start (:data:`STIFF_RATE`).
    rtol : float
        Relative tolerance (default 1e-4: outputs within 3e-4 of their largest value of a
        run at 1e-9, measured; docs/nonlinear.md).
    atol : float, optional
        Absolute tolerance of the displacements (m, rad); rates get 10 times it and the
        damper strokes the same. Default ``1e-3 rtol``.
    max_step : float, optional
        Largest step (s).
    output_step : float
        Output sampling when ``t`` is a duration (s).
    climb_distance_m : float
        Running distance over which ``Y/Q`` above Nadal's limit is flange climb (m).
    max_evaluations : int
        Budget of right-hand-side evaluations; spent, the run stops as a solver failure.

    Returns
    -------
    NonlinearResponse
        Outputs, states and inputs at the output times up to the end (or the event), with
        ``status``, ``events``, ``stats``, ``notes``.

    Raises
    ------
    ValueError
        One line: a bad speed (km/h for m/s included), times, initial state, method or track.

    See Also
    --------
    control.input_output_response : the same system through python-control (slower; raises
        instead of stopping with an event).
    """
    if not isinstance(model, NonlinearConsist):
        raise TypeError(f"simulate needs a NonlinearConsist (articss.nonlinear_model), got "
                        f"{type(model).__name__}")
    if track is not None and not isinstance(track, TrackExcitation):
        raise ValueError("track must be a TrackExcitation (articss.nonlinear.track_excitation)")
    if actuators is not None and not callable(actuators):
        raise ValueError("actuators must be a function actuators(t, x) -> torques (N m)")
    for name, val in (("rtol", rtol), ("climb_distance_m", climb_distance_m)):
        if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
            raise ValueError(f"{name} must be a number > 0, got {val!r}")
    times = _times(t, output_step)
    t0, t_end = float(times[0]), float(times[-1])
    speed_at(V, np.linspace(t0, t_end, 1001) if callable(V) else t0)  # once, over the run
    x_start = _initial_state(model, x0)
    run = _Run(model, V, track, actuators, float(curvature), float(cant), t_end)
    dyn = model.core
    method, reason, rho = _choose(method, run, x_start, t0)
    a = 1e-3 * rtol if atol is None else float(atol)
    n = dyn.n_dof
    atol_v = np.concatenate([np.full(n, a), np.full(n, 10 * a), np.full(dyn.n_series, a)])
    kw = {"rtol": rtol, "atol": atol_v}
    if max_step is not None:
        kw["max_step"] = float(max_step)
    if method in ("BDF", "Radau"):
        kw["jac_sparsity"] = dyn.jacobian_sparsity(float(run.speed(t0)[0]))
        kw["vectorized"] = True
    clock = _time.perf_counter()
    with blas_limits():
        solver = _SOLVERS[method](run, t0, x_start.copy(), t_end, **kw)
        out = _integrate(solver, run, model, times, x_start, climb_distance_m, max_evaluations)
    wall = _time.perf_counter() - clock
    return _response(model, run, out, method, reason, rho, rtol, a, wall, solver)


#: Accepted steps whose wheels are evaluated together (one vectorised evaluation for the
#: events of this many steps, checked in order afterwards: the same events at the same
#: states as a check after every step, at a fraction of the per-call cost).
EVENT_BATCH = 16


class _Watch:
    """The event checks of a run, step after step (what each step leaves for the next)."""

    def __init__(self, model, run: _Run, climb_distance):
        wr = run.dyn.wr
        self.wr, self.run, self.climb_distance = wr, run, climb_distance
        self.names = [f"{w}.{side}" for side in ("left", "right") for w in wr.names]
        self.nadal = wr.nadal[:, :, 0]                      # (2, n_ws)
        self.above = np.full(self.nadal.shape, np.nan)      # since when Y/Q exceeds Nadal
        self.flange_seen = np.zeros(self.nadal.shape, bool)
        self.clearance = float(model.lateral.consist.params["flange_clearance"])
        self.prev = None
        self.creep_max = (0.0, 0.0, "")

    def steps(self, pending, events):
        """Check the steps ``(t_old, t_new, x_new, dense, evaluations, x_old)`` in order.

        Returns the index of the step that ends the run and its stop ``(time, event)``
        (event None: the evaluation budget), or None.
        """
        wr, names, nadal = self.wr, self.names, self.nadal
        t_new_all = np.array([p[1] for p in pending])
        ev, _, v_all = self.run.full(t_new_all, np.stack([p[2] for p in pending], axis=1))
        wh = ev.wheels
        yq_all = np.stack([wh["yq_l"], wh["yq_r"]])          # (2, n_ws, m)
        q_all = np.stack([wh["q_l"], wh["q_r"]])
        climb_all = np.stack([wh["climb_l"], wh["climb_r"]])
        if wr.geometry is not None:
            fl_all = np.stack([wh["flange_l"], wh["flange_r"]])
        else:
            rel = wh["rel"]
            fl_all = np.stack([rel > self.clearance, -rel > self.clearance])
        ratio_all = wh["creep_ratio"]
        for k, (t_old, t_new, _, _, n_eval, _) in enumerate(pending):
            yq, q = yq_all[:, :, k], q_all[:, :, k]
            stop = None
            # wheel lift: a vertical load at or below zero; its time by linear interpolation
            if np.any(q <= 0):
                i = np.unravel_index(int(np.argmin(q)), q.shape)
                frac = 1.0 if self.prev is None else _crossing(self.prev[1][i], q[i], 0.0)
                tl = t_old + frac * (t_new - t_old)
                where = names[i[0] * wr.n_ws + i[1]]
                stop = (tl, RunEvent("wheel_lift", tl, where, float(q[i]), 0.0,
                                     f"t = {tl:.4g} s: wheel {where} lifts (vertical load "
                                     "<= 0)"))
            # flange climb: Y/Q above Nadal over the climb distance
            over = yq > nadal
            new = over & np.isnan(self.above)
            if np.any(new):
                for i in zip(*np.nonzero(new), strict=True):
                    frac = 0.0 if self.prev is None else _crossing(self.prev[0][i], yq[i],
                                                                    nadal[i])
                    self.above[i] = t_old + frac * (t_new - t_old)
            self.above[~over] = np.nan
            climbing = climb_all[:, :, k]
            if stop is None and np.any(climbing):
                i = np.unravel_index(int(np.argmax(climbing)), climbing.shape)
                where = names[i[0] * wr.n_ws + i[1]]
                stop = (t_new, RunEvent(
                    "flange_climb", t_new, where, float(yq[i]), float(nadal[i]),
                    f"t = {t_new:.4g} s: wheel {where} climbs its flange (its contact passed "
                    f"the flange's steepest point, "
                    f"{np.degrees(wr.geometry.flange_angle[i[0]]):.1f} deg)"))
            if stop is None and np.any(over):
                need = self.climb_distance / float(v_all[k])
                since = np.where(over, self.above, np.inf)
                i = np.unravel_index(int(np.argmin(since)), since.shape)
                if t_new - since[i] >= need:
                    tc = float(since[i] + need)
                    where = names[i[0] * wr.n_ws + i[1]]
                    stop = (tc, RunEvent(
                        "flange_climb", tc, where, float(yq[i]), float(nadal[i]),
                        f"t = {tc:.4g} s: wheel {where} climbs its flange (Y/Q = "
                        f"{yq[i]:.2f} above Nadal's {nadal[i]:.2f} for "
                        f"{self.climb_distance:g} m)"))
            # validity: flange contact (non-terminal) and creep beyond mu N under a linear law
            fl = fl_all[:, :, k]
            for i in zip(*np.nonzero(fl & ~self.flange_seen), strict=True):
                where = names[i[0] * wr.n_ws + i[1]]
                what = ("flange contact" if wr.geometry is not None else
                        f"the flange clearance {1e3 * self.clearance:g} mm of the "
                        "constant-conicity contact, which has no flange: beyond it the model "
                        "is not valid")
                events.append(RunEvent("flange_contact", t_new, where, float(yq[i]),
                                       float("nan"), f"t = {t_new:.4g} s: wheel {where} "
                                                     f"reaches {what}", terminal=False))
            self.flange_seen |= fl
            ratio = ratio_all[:, k]
            if wr.law == "linear" and float(ratio.max()) > self.creep_max[0]:
                self.creep_max = (float(ratio.max()), t_new, wr.names[int(np.argmax(ratio))])
            self.prev = (yq, q)
            if stop is not None:
                return k, stop
            if n_eval > self.budget:
                return k, (t_new, None)
        return None


def _integrate(solver, run: _Run, model, times, x_start, climb_distance, budget):
    """Step the solver, sample the outputs, watch the wheels; returns what happened."""
    wr = run.dyn.wr
    watch = _Watch(model, run, climb_distance)
    watch.budget = budget
    watch.creep_max = (0.0, float(times[0]), "")
    t_samples, x_samples = [times[0]], [x_start.copy()]
    k_next = 1
    events: list[RunEvent] = []
    t_old, x_old = float(times[0]), x_start.copy()
    status = "completed"
    steps = 0
    pending = []
    while solver.status == "running":
        run.outside = False          # set by any evaluation of this step beyond the table
        msg = solver.step()
        steps += 1
        final = None                 # an end found by this step itself, after the pending
        if solver.status == "failed" or not np.all(np.isfinite(solver.y)):
            why = msg or "the state became non-finite"
            final = ("solver_failure", _failure(
                t_old, x_old, f"solver {solver.__class__.__name__} failed: {why}"))
        elif run.outside:
            final = ("contact_range", None)
        else:
            t_new, x_new = float(solver.t), solver.y.copy()
            norm = float(np.linalg.norm(x_new))
            if norm > _STATE_NORM_MAX:
                final = ("solver_failure", _failure(
                    t_new, x_new, f"state norm {norm:.3g} beyond any consist's "
                                  f"({_STATE_NORM_MAX:g}): the run diverged"))
            else:
                dense = solver.dense_output()
                while k_next < len(times) and times[k_next] <= t_new + 1e-12:
                    t_samples.append(times[k_next])
                    x_samples.append(dense(times[k_next]))
                    k_next += 1
                pending.append((t_old, t_new, x_new, dense, run.evaluations, x_old))
                t_old, x_old = t_new, x_new
        if pending and (final is not None or len(pending) >= EVENT_BATCH
                        or solver.status != "running"):
            hit = watch.steps(pending, events)
            if hit is not None:
                k, (ts, event) = hit
                t_step, x_step, dense = pending[k][1], pending[k][2], pending[k][3]
                # as if the run had stopped right after step k
                t_old, x_old = pending[k][0], pending[k][5]
                if event is None:     # the budget, spent at the end of step k
                    while t_samples and t_samples[-1] > t_step:
                        t_samples.pop()
                        x_samples.pop()
                    events.append(_failure(t_step, x_step, f"the budget of {budget} "
                                                           "right-hand-side evaluations is "
                                                           "spent"))
                    status = "solver_failure"
                else:
                    ts = min(max(ts, t_old), t_step)
                    while t_samples and t_samples[-1] > ts:
                        t_samples.pop()
                        x_samples.pop()
                    t_samples.append(ts)
                    x_samples.append(dense(ts))
                    events.append(event)
                    status = event.name
                break
            pending = []
        if final is not None:
            status, event = final
            if status == "contact_range":
                lo, hi = wr.geometry.y_range_m
                ev, _, _ = run.full(np.array([t_old]), x_old[:, None])
                w = int(np.argmax(np.abs(ev.rel[:, 0])))
                event = RunEvent(
                    "contact_range", t_old, wr.names[w], float(ev.rel[w, 0]),
                    float(max(-lo, hi)),
                    f"t = {t_old:.4g} s: {wr.names[w]} reached the edge of the contact table "
                    f"({1e3 * lo:g} to {1e3 * hi:g} mm) within the next step; the table is not "
                    "extrapolated")
            events.append(event)
            break
    if status in ("solver_failure", "contact_range") and t_samples[-1] < t_old:
        t_samples.append(t_old)
        x_samples.append(x_old)
    return {"t": np.array(t_samples), "x": np.array(x_samples).T, "events": events,
            "status": status, "creep_max": watch.creep_max, "steps": steps}


def _crossing(a, b, level):
    """Fraction of a step at which a linear change from ``a`` to ``b`` crosses ``level``."""
    if not (np.isfinite(a) and np.isfinite(b)) or a == b:
        return 1.0
    return float(np.clip((level - a) / (b - a), 0.0, 1.0))


def _failure(t, x, why: str) -> RunEvent:
    norm = float(np.linalg.norm(x))
    return RunEvent("solver_failure", float(t), "", norm, float("nan"),
                    f"t = {float(t):.4g} s, state norm {norm:.4g}: {why}")


def _response(model, run: _Run, out, method, reason, rho, rtol, atol, wall, solver):
    dyn = run.dyn
    t, x = out["t"], out["x"]
    clock = _time.perf_counter()
    ys, us = [], []
    chunk = 2000
    with blas_limits():
        for k in range(0, t.size, chunk):
            sl = slice(k, k + chunk)
            ev, u, v = run.full(t[sl], x[:, sl])
            ys.append(dyn.outputs(x[:, sl], u, v, run.curvature, run.cant, ev=ev))
            us.append(u)
    y = np.concatenate(ys, axis=1)
    u = np.concatenate(us, axis=1)
    out_time = _time.perf_counter() - clock
    # the cost of one single-column evaluation, measured now
    probe = x[:, -1:]
    clock = _time.perf_counter()
    reps = 20
    for _ in range(reps):
        dyn.evaluate(probe, u[:, -1:], run.speed(t[-1:]), run.curvature, run.cant)
    cost = (_time.perf_counter() - clock) / reps
    notes = list(model.notes)
    ratio, t_r, where = out["creep_max"]
    if ratio > 1.0:
        notes.append(f"linear creep beyond mu N: |F|/(mu N) = {ratio:.2f} at t = {t_r:.4g} s "
                     f"on {where} (a saturating law would bound it)")
    flanges = [e for e in out["events"] if e.name == "flange_contact"]
    if flanges:
        notes.append(f"flange contact: {len(flanges)} wheel(s), first {flanges[0].where} at "
                     f"t = {flanges[0].time:.4g} s")
    stats = SolverStats(method, reason, int(run.evaluations), int(run.calls),
                        int(out["steps"]), int(getattr(solver, "njev", 0) or 0),
                        int(getattr(solver, "nlu", 0) or 0),
                        wall, out_time, cost, rho, rtol, atol)
    limits = {}
    for side, k in (("left", 0), ("right", 1)):
        for w, name in enumerate(dyn.wr.names):
            limits[f"{name}.{side}_y_over_q".replace(".", "_")] = float(dyn.wr.nadal[k, w, 0])
    return NonlinearResponse(
        t, y, x, u, output_labels=model.output_labels, state_labels=model.state_labels,
        input_labels=model.input_labels, units=dyn.output_units, speed=run.speed(t),
        status=out["status"], events=out["events"], stats=stats, notes=notes, limits=limits,
        sysname=model.name, params={"V": run.V, "curvature": run.curvature, "cant": run.cant})
