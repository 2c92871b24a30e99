"""Named inputs and outputs of second-order models: track inputs and output sets.

:class:`TrackInputs` describes how the track enters a model (``D u' + E u`` per wheelset and
track signal); :class:`OutputSet` holds the named outputs (linear combinations of the
coordinates, optionally of the track inputs, with exact ``_vel``/``_acc`` derivatives);
:class:`OutputTerms` is an output selection resolved into coefficient matrices. Re-exported
by :mod:`articss.models.base`.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..checks import check_speed
from ..signals import signal_name

__all__ = ["OutputSet", "OutputTerms", "TrackInputs", "vehicle_outputs"]


@dataclass(frozen=True)
class OutputTerms:
    """Outputs as ``y = sum_k Q[k] q^(k) + W[k] u^(k)`` (k = 0, 1, 2 time derivatives).

    ``u`` are the per-wheelset track inputs (:class:`TrackInputs` column order).

    Attributes
    ----------
    names : list of str
    Q : numpy.ndarray
        ``(3, n_out, n)`` coefficients of ``q, q', q''``.
    W : numpy.ndarray
        ``(3, n_out, m)`` coefficients of ``u, u', u''`` (m = 0 for a model without track).
    pure : numpy.ndarray of bool
        Output ``i`` is ``rows[i] @ q^(orders[i])``: no track part, one derivative order.
    rows : numpy.ndarray
        ``(n_out, n)``: the coordinate row of a pure output (0 otherwise).
    orders : numpy.ndarray
        Derivative order of a pure output (0 otherwise).
    """

    names: list
    Q: np.ndarray
    W: np.ndarray
    pure: np.ndarray
    rows: np.ndarray
    orders: np.ndarray

    def state_rows(self, A_lower: np.ndarray, MiF: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``C`` and ``D`` of these outputs on the states ``[q, q']``, the track at rest.

        Accelerations come from the equations of motion: ``q'' = A_lower [q; q'] + M^-1 F u``.

        Parameters
        ----------
        A_lower : numpy.ndarray
            ``n x 2n``: the lower (acceleration) rows of the state matrix.
        MiF : numpy.ndarray
            ``n x m``: ``M^-1 F`` of the force inputs.

        Returns
        -------
        C : numpy.ndarray
            ``n_out x 2n``.
        D : numpy.ndarray
            ``n_out x m`` (accelerations see the force inputs directly).
        """
        n = A_lower.shape[0]
        C = np.zeros((len(self.names), 2 * n))
        D = np.zeros((len(self.names), MiF.shape[1]))
        for i in range(len(self.names)):
            if not self.pure[i]:  # forces and relative motions; the track is at rest
                C[i, :n], C[i, n:] = self.Q[0, i], self.Q[1, i]
                C[i] += self.Q[2, i] @ A_lower
                D[i] = self.Q[2, i] @ MiF
                continue
            o, k = self.rows[i], self.orders[i]
            if k == 0:
                C[i, :n] = o
            elif k == 1:
                C[i, n:] = o
            else:
                C[i] = o @ A_lower
                D[i] = o @ MiF
        return C, D


class OutputSet:
    """Named outputs ``y = o q`` of a model, with ``_vel`` and ``_acc`` derivatives.

    An output may also see the per-wheelset track inputs ``u`` (``y = o q + t u``: the
    wheelset displacement relative to the track), and a *combination* output (a force)
    ``y = o0 q + V^p o1 q' + t0 u + V^p t1 u'`` has no derivatives.

    Parameters
    ----------
    n_dof : int
        Number of coordinates.
    n_track : int
        Number of per-wheelset track inputs (columns of the track rows).
    """

    def __init__(self, n_dof: int, n_track: int = 0):
        self.n_dof = int(n_dof)
        self.n_track = int(n_track)
        # Rows are kept sparse ({dof index: coefficient}: a few entries each), so that a
        # 1000-car model's thousands of outputs cost O(n) memory; dense on request.
        self._rows: dict[str, dict] = {}
        self._track: dict[str, dict] = {}
        self._combos: dict[str, tuple] = {}
        self._units: dict[str, str] = {}

    def _vec(self, row, size) -> dict:
        if isinstance(row, Mapping):
            out: dict = {}
            for i, coef in row.items():
                out[int(i)] = out.get(int(i), 0.0) + float(coef)
            return out
        vec = np.asarray(row, dtype=float).reshape(size)
        return {int(i): float(vec[i]) for i in np.flatnonzero(vec)}

    def _dense(self, row: dict) -> np.ndarray:
        vec = np.zeros(self.n_dof)
        for i, coef in row.items():
            vec[i] += coef
        return vec

    def _check_new(self, name: str) -> None:
        if name in self._rows or name in self._combos:
            raise ValueError(f"output {name!r} already defined")

    def add(self, name: str, row: Mapping[int, float] | np.ndarray,
            track: Mapping[int, float] | None = None, unit: str | None = None) -> str:
        """Define output ``name`` from a row ``{dof index: coefficient}`` or a dense vector.

        Parameters
        ----------
        name : str
            Output name (dotted articss label form).
        row : mapping or numpy.ndarray
            The combination of coordinates.
        track : mapping, optional
            ``{track input column: coefficient}``: a part seen directly from the track
            inputs (e.g. ``-1`` on the wheelset's alignment for a relative displacement).
        unit : str, optional
            Unit of the displacement output (documentation, :meth:`unit`).

        Returns
        -------
        str
            ``name``.
        """
        self._check_new(name)
        self._rows[name] = self._vec(row, self.n_dof)
        if track:
            self._track[name] = dict(track)
        if unit:
            self._units[name] = unit
        return name

    def add_combination(self, name: str, q=None, qdot=None, track=None, track_dot=None,
                        speed_power: int = 0, unit: str | None = None) -> str:
        """Define an output of displacements and velocities (a force); no derivatives.

        ``y = q @ x + V^p qdot @ x' + track @ u + V^p track_dot @ u'``.

        Parameters
        ----------
        name : str
            Output name.
        q, qdot : mapping, optional
            Coordinate rows of the displacement and the velocity parts.
        track, track_dot : mapping, optional
            Track-input rows of the displacement and velocity parts (``{column: coef}``).
        speed_power : int
            ``p``: the velocity parts scale with ``V^p`` (``-1`` for creep forces).
        unit : str, optional
            Unit (documentation).

        Returns
        -------
        str
        """
        self._check_new(name)
        self._combos[name] = (self._vec(q or {}, self.n_dof), self._vec(qdot or {}, self.n_dof),
                              dict(track or {}), dict(track_dot or {}), int(speed_power))
        if unit:
            self._units[name] = unit
        return name

    @property
    def base_names(self) -> tuple[str, ...]:
        """Displacement outputs, in definition order."""
        return tuple(self._rows)

    @property
    def names(self) -> tuple[str, ...]:
        """Every output: displacements, then ``_vel``, then ``_acc``, then combinations."""
        base = list(self._rows)
        return tuple(base + [f"{b}_vel" for b in base] + [f"{b}_acc" for b in base]
                     + list(self._combos))

    def unit(self, name: str) -> str | None:
        """Unit of an output if it was given (``_vel``/``_acc`` add ``/s``, ``/s^2``).

        Parameters
        ----------
        name : str

        Returns
        -------
        str or None
        """
        base, order = self._split(name)
        u = self._units.get(base)
        if u is None:
            return None
        return u + ("", "/s", "/s^2")[order]

    def row(self, name: str) -> np.ndarray:
        """Displacement row of a base output (a copy).

        Parameters
        ----------
        name : str
            Base output name (no ``_vel``/``_acc`` suffix).

        Returns
        -------
        numpy.ndarray
        """
        if name not in self._rows:
            close = difflib.get_close_matches(name, list(self._rows), n=3)
            raise ValueError(f"unknown output {name!r}; close matches: {close}")
        return self._dense(self._rows[name])

    def _split(self, name: str) -> tuple[str, int]:
        if name in self._combos:
            return name, 0
        base, order = name, 0
        if name.endswith("_acc"):
            base, order = name[:-4], 2
        elif name.endswith("_vel"):
            base, order = name[:-4], 1
        if base not in self._rows:
            close = difflib.get_close_matches(name, self.names, n=3)
            raise ValueError(f"unknown output {name!r}; close matches: {close}")
        return base, order

    def _names(self, outputs) -> list[str]:
        if outputs is None:
            names = list(self._rows)
        elif isinstance(outputs, str):
            names = [outputs]
        else:
            names = list(outputs)
        if not names:
            raise ValueError("no outputs requested")
        alias = {signal_name(n): n for n in self.names}
        out = []
        for n in names:
            if not isinstance(n, str):
                raise ValueError(f"output names must be strings, got {n!r}")
            out.append(alias.get(n, n))
        return out

    def resolve(self, outputs) -> tuple[list[str], np.ndarray, np.ndarray]:
        """Names, displacement rows ``(n_out, n)`` and derivative orders of ``outputs``.

        Parameters
        ----------
        outputs : None, str or sequence of str
            ``None``: every displacement output. Names in the dotted or the signal
            (``_``) form.

        Returns
        -------
        names : list of str
        rows : numpy.ndarray
        orders : numpy.ndarray
            0 (displacement), 1 (``_vel``) or 2 (``_acc``) per output.

        Raises
        ------
        ValueError
            An unknown name, or an output with a track or velocity part (use
            :meth:`terms`).
        """
        names = self._names(outputs)
        rows, orders = [], []
        for name in names:
            base, order = self._split(name)
            if base in self._combos or base in self._track:
                raise ValueError(f"output {name!r} depends on the track inputs or on velocities; "
                                 "it needs the full output terms (OutputSet.terms)")
            rows.append(self._dense(self._rows[base]))
            orders.append(order)
        return names, np.array(rows).reshape(len(names), self.n_dof), np.array(orders)

    def terms(self, outputs, speed: float | None = None) -> OutputTerms:
        """Full output terms of ``outputs`` (:class:`OutputTerms`) at ``speed``.

        Parameters
        ----------
        outputs : None, str or sequence of str
            As :meth:`resolve`.
        speed : float, optional
            m/s; needed by combination outputs whose velocity part scales with speed.

        Returns
        -------
        OutputTerms
        """
        names = self._names(outputs)
        k = len(names)
        Q = np.zeros((3, k, self.n_dof))
        W = np.zeros((3, k, self.n_track))
        pure = np.zeros(k, dtype=bool)
        rows = np.zeros((k, self.n_dof))
        orders = np.zeros(k, dtype=int)
        for i, name in enumerate(names):
            base, order = self._split(name)
            if base in self._combos:
                q, qd, t, td, p = self._combos[base]
                q, qd = self._dense(q), self._dense(qd)
                scale = 1.0
                if p != 0 and (np.any(qd) or td):
                    scale = check_speed(speed) ** p
                Q[0, i], Q[1, i] = q, qd * scale
                for j, c in t.items():
                    W[0, i, j] += c
                for j, c in td.items():
                    W[1, i, j] += c * scale
                continue
            Q[order, i] = self._dense(self._rows[base])
            if base in self._track:
                for j, c in self._track[base].items():
                    W[order, i, j] += c
            else:
                pure[i] = True
                rows[i] = Q[order, i]
                orders[i] = order
        return OutputTerms(names, Q, W, pure, rows, orders)


@dataclass(frozen=True)
class TrackInputs:
    """Track inputs of a model: one per wheelset and track signal, ``D w' + E w``.

    A model may see several track signals (the vertical model one, ``z_track``; the lateral
    model two, ``track_alignment`` and ``track_crosslevel``). The per-wheelset inputs are
    ordered signal by signal: column ``s * n_ws + k`` is signal ``signals[s]`` under wheelset
    ``k`` (:meth:`columns`).

    Attributes
    ----------
    names : tuple of str
        Per-wheelset input labels, signal by signal, front to rear (``ws1.z`` ...).
    D, E : numpy.ndarray
        ``n x (n_signals n_ws)`` generalised forces per unit input velocity and displacement
        (N s/m, N/m, or per rad). ``D`` is the speed-independent part of the velocity
        matrix; :meth:`velocity_matrix` adds the parts ``D1 / V + D2 V`` of a speed-dependent
        model (the lateral model's creep and gyroscopic terms).
    positions : numpy.ndarray
        Distance (m) of each wheelset behind the leading one; wheelset k sees the track at
        ``t - positions[k] / V``.
    signal : str
        The first track signal (the only one of a single-signal model, ``"z_track"``).
    signals : tuple of str
        Every track signal, in column order (default ``(signal,)``).
    D1, D2 : numpy.ndarray, optional
        Speed-dependent parts of the velocity matrix (``D1 / V``, ``D2 V``); None if absent.
    """

    names: tuple[str, ...]
    D: np.ndarray
    E: np.ndarray
    positions: np.ndarray
    signal: str = "z_track"
    signals: tuple[str, ...] | None = None
    D1: np.ndarray | None = None
    D2: np.ndarray | None = None

    def __post_init__(self):
        sig = (self.signal,) if self.signals is None else tuple(self.signals)
        if not sig or len(set(sig)) != len(sig):
            raise ValueError("track signals must be unique and at least one")
        object.__setattr__(self, "signals", sig)
        object.__setattr__(self, "signal", sig[0])
        m = len(sig) * len(self.positions)
        if len(self.names) != m:
            raise ValueError(f"need {m} per-wheelset input names, got {len(self.names)}")
        for what in ("D", "E", "D1", "D2"):
            x = getattr(self, what)
            if x is not None and np.shape(x)[1] != m:
                raise ValueError(f"{what} must have {m} columns, got {np.shape(x)}")

    @property
    def n_wheelsets(self) -> int:
        """Number of wheelsets."""
        return len(self.positions)

    def columns(self, signal: str) -> slice:
        """Columns of the per-wheelset inputs of one track signal.

        Parameters
        ----------
        signal : str
            One of :attr:`signals`.

        Returns
        -------
        slice
        """
        s = self.signals.index(signal)
        n = self.n_wheelsets
        return slice(s * n, (s + 1) * n)

    @property
    def speed_dependent(self) -> bool:
        """True if the velocity matrix depends on speed."""
        return self.D1 is not None or self.D2 is not None

    def velocity_matrix(self, speed: float | None = None) -> np.ndarray:
        """Velocity input matrix at ``speed``: ``D + D1 / V + D2 V``.

        Parameters
        ----------
        speed : float, optional
            m/s; needed only when :attr:`speed_dependent`.

        Returns
        -------
        numpy.ndarray
            ``D`` itself for a speed-independent model.
        """
        if not self.speed_dependent:
            return self.D
        v = check_speed(speed, "velocity_matrix(speed)")
        out = self.D.copy()
        if self.D1 is not None:
            out = out + self.D1 / v
        if self.D2 is not None:
            out = out + self.D2 * v
        return out


def vehicle_outputs(terms, A, B, MiD, n):
    """Output matrices of a vehicle part whose states start ``[q, q' - M^-1 D u]``.

    Parameters
    ----------
    terms : OutputTerms
        The requested outputs.
    A, B : numpy.ndarray
        The vehicle part (``N >= 2 n`` states; rows ``n:2n`` give ``q''`` less ``M^-1 D u'``).
    MiD : numpy.ndarray
        ``M^-1 D``.
    n : int
        Number of coordinates.

    Returns
    -------
    Cv, Dv, Dd, Ddd : numpy.ndarray
        ``y = Cv x + Dv u + Dd u' + Ddd u''``.
    """
    acc_A, acc_B = A[n:2 * n], B[n:2 * n]
    n_out, m = len(terms.names), B.shape[1]
    Cv = np.zeros((n_out, A.shape[0]))
    Dv = np.zeros((n_out, m))
    Dd = np.zeros((n_out, m))
    Ddd = np.zeros((n_out, m))
    for i in range(n_out):
        if terms.pure[i]:  # one row, one derivative order (the vertical model's outputs)
            o, order = terms.rows[i], terms.orders[i]
            if order == 0:
                Cv[i, :n] = o
            elif order == 1:
                Cv[i, n:2 * n] = o
                Dv[i] = o @ MiD
            else:
                Cv[i] = o @ acc_A
                Dv[i] = o @ acc_B
                Dd[i] = o @ MiD
            continue
        q0, q1, q2 = terms.Q[:, i]
        w0, w1, w2 = terms.W[:, i]
        # q' = x2 + M^-1 D u;  q'' = x2' + M^-1 D u' = A[n:2n] x + B[n:2n] u + M^-1 D u'
        Cv[i, :n] = q0
        Cv[i, n:2 * n] = q1
        Cv[i] += q2 @ acc_A
        Dv[i] = q1 @ MiD + q2 @ acc_B + w0
        Dd[i] = q2 @ MiD + w1
        Ddd[i] = w2
    return Cv, Dv, Dd, Ddd
