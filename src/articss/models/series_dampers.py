"""Dampers with a series stiffness: the lateral model with one internal state per damper.

A hydraulic damper is not a pure dashpot: its oil column and rubber end bushes put a
stiffness ``k_s`` in series with the damping ``c`` (a Maxwell element). In the lateral model
each damper acts on a deflection ``d = r q + r_b u`` (``r`` its row over the coordinates,
``r_b`` over the track inputs, non-zero where the element reaches the track); with the series
stiffness the damper branch carries ``F = k_s (d - z)`` and its own stroke ``z`` moves as
``z' = F / c``, one first-order state per damper. So::

    M q'' + (C(V) - R_f^T C_d R) q' + (K + R_f^T K_s R) q - R_f^T K_s z = F u + (track)
    z' = K_s C_d^-1 (R q + R_b u - z)

with ``R`` (``R_f``) the deflection (force) rows of the dampers, ``C_d`` and ``K_s`` their
damping and series stiffness. The damper's track term is then a displacement, not a velocity:
where the pure damper passes ``c r_b u'`` into the bodies, the series element passes
``k_s r_b u`` through the lag ``c / k_s``, so the direct feedthrough from a track
displacement to a body acceleration (docs/python-control.md, "Direct feedthrough") goes.
``k_s -> inf`` is the pure damper of :class:`articss.models.lateral.LateralModel` (the
report's model).

Two element families, each an option of the parameters (0 = none, the default, so numbers do
not change):

* ``k_series_pz`` (N/m per axle box): in series with each primary vertical damper ``c_pz``,
  i.e. with the wheelset-to-truck roll element ``2 b^2 c_pz`` (series stiffness
  ``2 b^2 k_series_pz``), the element through which a track displacement reaches the bodies;
* ``k_series_yaw`` (N m/rad): in series with each car-to-truck yaw damper.

The states ``[q, q', z]`` are more than a second-order model's ``[q, q']``, so this is a
:class:`articss.models.base.FirstOrderModel` (``A(V) = A0 + A1/V + A2 V``, exact): modes,
critical speed (dense or scan), speed loci, the force-input state space and frequency
response, and the track export ``state_space(V, delay="none"|"pade", prefilter=...)`` built
by :func:`articss.models.track_input.track_state_space`. The ride functions of
:mod:`articss.ride` take second-order models and stay with the pure-damper model.
"""

from __future__ import annotations

import numpy as np

from ..signals import signal_names, state_names
from .protocol import FirstOrder, FirstOrderModel

__all__ = ["SeriesDamperLateral", "series_damper_model", "SERIES_KEYS"]

#: Parameter keys of the series stiffnesses: yaw dampers (N m/rad) and primary vertical
#: dampers (N/m per axle box); 0: none.
SERIES_KEYS = ("k_series_yaw", "k_series_pz")


def _split(row: dict, n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """An assembler row as its coordinate part (n) and its track part (m)."""
    q, b = np.zeros(n), np.zeros(m)
    for i, coef in row.items():
        if i < n:
            q[i] += coef
        else:
            b[i - n] += coef
    return q, b


class SeriesDamperLateral(FirstOrderModel):
    """The lateral model with a stiffness in series with chosen dampers.

    Build with :func:`series_damper_model`.

    Parameters
    ----------
    model : LateralModel
        The pure-damper model (its elements, matrices, track inputs and outputs).
    k_series : mapping of str to float
        Series stiffness of each damper by element name, > 0: ``"truck3.yaw_front"`` (N m/rad,
        the yaw damper between truck 3 and the car ahead of it) or ``"truck3.ws1.primary_roll"``
        (N/m per axle box, the primary vertical dampers of truck 3's first wheelset).

    Attributes
    ----------
    model : LateralModel
    dampers : tuple of str
        Element names of the dampers with a series stiffness, in the order of their states.
    k_series, c_damper : numpy.ndarray
        Their series stiffness and damping in the element's deflection (N m/rad, N m s/rad).
    dof_labels, input_names, consist, name
        Those of ``model``.
    """

    kind = "lateral_series"
    mode_kind = "lateral"

    def __init__(self, model, k_series):
        self.model = model
        self.dof_labels = model.dof_labels
        self.input_names = model.input_names
        self.consist = model.consist
        self.name = model.name
        n = model.n_dof
        track = model.track_inputs()
        m = len(track.names)
        trucks = {t.number: t for t in model.consist.trucks}
        elements = []  # (name, row, force row, c, stiffness factor)
        for truck, rec in sorted(model.suspension_rows().items()):
            for side, row, _k, c in rec["yaw"]:
                elements.append((f"truck{truck}.yaw_{side}", row, row, c, 1.0))
        for (truck, ws), (row, force_row, lever) in sorted(model.primary_roll_rows().items()):
            elements.append((f"truck{truck}.ws{ws}.primary_roll", row, force_row,
                             lever * trucks[truck].values["c_pz"], lever))
        known = {e[0] for e in elements}
        unknown = sorted(set(k_series) - known)
        if unknown:
            raise ValueError(f"series stiffness for unknown dampers {unknown}; known: "
                             "truckK.yaw_front/rear, truckK.wsJ.primary_roll")
        names, rows, brows, frows, ks, cs = [], [], [], [], [], []
        for name, row, force_row, c, factor in elements:
            k = k_series.get(name)
            if k is None or k <= 0 or c <= 0:
                continue
            q, b = _split(row, n, m)
            fq, _ = _split(force_row, n, m)  # reactions on the track are dropped
            names.append(name)
            rows.append(q)
            brows.append(b)
            frows.append(fq)
            ks.append(float(k) * factor)
            cs.append(float(c))
        self.dampers = tuple(names)
        self.k_series = np.array(ks)
        self.c_damper = np.array(cs)
        self._R = np.array(rows).reshape(len(names), n)
        self._Rb = np.array(brows).reshape(len(names), m)
        self._Rf = np.array(frows).reshape(len(names), n)
        self._fo = None

    @property
    def stroke_labels(self) -> tuple[str, ...]:
        """Labels of the damper strokes (``truck3.yaw_front.damper_stroke``: rad, m)."""
        return tuple(f"{d}.damper_stroke" for d in self.dampers)

    @property
    def state_labels(self) -> tuple[str, ...]:
        """``<q>``, ``<q>_dot``, then ``<damper>_damper_stroke`` (signal names)."""
        return tuple(state_names(self.dof_labels)
                     + signal_names(self.stroke_labels, "state"))

    @property
    def output_names(self) -> tuple[str, ...]:
        """The lateral model's named outputs."""
        return self.model.output_names

    def _rate(self) -> np.ndarray:
        return self.k_series / self.c_damper  # 1/s: the damper's corner frequency times 2 pi

    def first_order(self) -> FirstOrder:
        """``A(V) = A0 + A1/V + A2 V`` of the states ``[q, q', z]`` (exact, cached).

        Returns
        -------
        FirstOrder
        """
        if self._fo is None:
            m = self.model
            n, nz = m.n_dof, len(self.dampers)
            R, Rf, ks, cd = self._R, self._Rf, self.k_series, self.c_damper
            Minv = m.mass_inverse()
            K = m.K + Rf.T @ (ks[:, None] * R)
            C0 = m.C0 - Rf.T @ (cd[:, None] * R)  # the damper leaves the direct connection
            N = 2 * n + nz
            A0, A1, A2 = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
            A0[:n, n:2 * n] = np.eye(n)
            A0[n:2 * n, :n] = -Minv @ K
            A0[n:2 * n, n:2 * n] = -Minv @ C0
            A0[n:2 * n, 2 * n:] = Minv @ (Rf.T * ks[None, :])
            A0[2 * n:, :n] = self._rate()[:, None] * R
            A0[2 * n:, 2 * n:] = -np.diag(self._rate())
            A1[n:2 * n, n:2 * n] = -Minv @ m.C1
            A2[n:2 * n, n:2 * n] = -Minv @ m.C2
            self._fo = FirstOrder(A0, A1, A2, tuple(self.dof_labels))
        return self._fo

    def _vehicle_parts(self, model, speed, track, terms):
        """The track export's vehicle part with the damper strokes after ``[q, q' - M^-1 D u]``
        (:func:`articss.models.track_input.track_state_space`'s ``parts``)."""
        from .channels import vehicle_outputs
        from .track_input import track_state_names

        n, Mi = model.n_dof, model.mass_inverse()
        _, C, K = model.matrices(speed)
        R, Rb, Rf, ks, cd = self._R, self._Rb, self._Rf, self.k_series, self.c_damper
        # the dampers leave the direct connection, with their track velocity term c r_b u'
        C = C - Rf.T @ (cd[:, None] * R)
        D = track.velocity_matrix(speed) + Rf.T @ (cd[:, None] * Rb)
        K = K + Rf.T @ (ks[:, None] * R)
        E = track.E - Rf.T @ (ks[:, None] * Rb)
        MiD = Mi @ D
        nz = len(self.dampers)
        rate = self._rate()
        A = np.zeros((2 * n + nz, 2 * n + nz))
        A[:n, n:2 * n] = np.eye(n)
        A[n:2 * n, :n] = -Mi @ K
        A[n:2 * n, n:2 * n] = -Mi @ C
        A[n:2 * n, 2 * n:] = Mi @ (Rf.T * ks[None, :])
        # the stroke sees the deflection q, not the state q' - M^-1 D u: no velocity term
        A[2 * n:, :n] = rate[:, None] * R
        A[2 * n:, 2 * n:] = -np.diag(rate)
        B = np.vstack([MiD, Mi @ (E - C @ MiD), rate[:, None] * Rb])
        Cv, Dv, Dd, Ddd = vehicle_outputs(terms, A, B, MiD, n)
        states = (track_state_names(model.dof_labels, MiD)
                  + signal_names(self.stroke_labels, "state"))
        return A, B, Cv, Dv, Dd, Ddd, MiD, states

    def state_space(self, speed: float | None = None, outputs="states", *,
                    delay: str | None = None, order: int | None = None, prefilter=None,
                    forces: bool = True, band_hz: float | None = None):
        """Export at ``speed``: a named ``control.StateSpace``.

        Parameters
        ----------
        speed : float
            m/s.
        outputs : {"states", "positions"} or str or sequence of str
            Every state, the coordinates (force inputs only), or output names of the lateral
            model (``car5.floor_y_acc`` ...).
        delay : {None, "none", "pade"}
            ``None`` (default): the force inputs, the track at rest. ``"none"``: per-wheelset
            track inputs; ``"pade"``: the track signals through the per-gap Padé cascade, as
            :meth:`articss.models.lateral.LateralModel.state_space`; then the force inputs if
            ``forces``.
        order : int, optional
            Padé order per gap (``delay="pade"``).
        prefilter : control.StateSpace, optional
            Strictly proper track filter (``delay="pade"``).
        forces : bool
            With track inputs, append the yaw actuators.
        band_hz : float, optional
            Band the Padé export must represent (Hz).

        Returns
        -------
        control.StateSpace
            States :attr:`state_labels` (force inputs) or the track export's states and the
            damper strokes; inputs ``truckK_yaw_actuator`` (N m) and/or the track signals;
            name ``lateral_series_<speed>``.

        See Also
        --------
        control.ss, articss.models.track_input.track_state_space
        """
        import control

        v = self._speed(speed, "state_space")
        if delay is not None:
            from .track_input import track_state_space

            return track_state_space(self.model, v, delay, order, outputs, prefilter, forces,
                                     self.system_name(v), band_hz=band_hz,
                                     parts=self._vehicle_parts)
        A = self.first_order().A(v)
        m = self.model
        n, N = m.n_dof, A.shape[0]
        names_in, F = m.force_inputs()
        MiF = m.mass_inverse() @ F
        B = np.zeros((N, F.shape[1]))
        B[n:2 * n] = MiF
        if isinstance(outputs, str) and outputs in ("states", "positions"):
            C = np.eye(N) if outputs == "states" else np.eye(N)[:n]
            out = list(self.state_labels[:C.shape[0]])
            D = np.zeros((C.shape[0], B.shape[1]))
        else:
            terms = m.outputs.terms(outputs, v)
            C = np.zeros((len(terms.names), N))
            C[:, :n], C[:, n:2 * n] = terms.Q[0], terms.Q[1]
            C += terms.Q[2] @ A[n:2 * n]
            D = terms.Q[2] @ MiF
            out = signal_names(terms.names, "output")
        return control.ss(A, B, C, D, states=list(self.state_labels),
                          inputs=signal_names(names_in, "input"), outputs=out,
                          name=self.system_name(v))


def series_damper_model(model_or_consist, k_series_yaw=None, k_series_pz=None
                        ) -> SeriesDamperLateral:
    """The lateral model with a stiffness in series with its yaw and/or primary dampers.

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
        The pure-damper lateral model, or a consist (assembled with the default options).
    k_series_yaw : float or mapping, optional
        Series stiffness of the yaw dampers (N m/rad): one value for every one, or ``{element
        name: value}`` (``"truck3.yaw_front"``).
    k_series_pz : float or mapping, optional
        Series stiffness of the primary vertical dampers (N/m per axle box): one value for
        every wheelset, or ``{"truck3.ws1.primary_roll": value}``. When both are None, each
        truck's parameters ``k_series_yaw`` and ``k_series_pz`` are used (``--set
        k_series_pz=5e6``, ``truck.3.k_series_pz``); a damper whose value is 0 stays pure.

    Returns
    -------
    SeriesDamperLateral

    Raises
    ------
    ValueError
        No damper with a series stiffness, a negative or non-finite value, or an unknown
        element.
    """
    from ..consist import Consist
    from .lateral import LateralModel

    model = model_or_consist
    if isinstance(model, Consist):
        model = LateralModel(model)
    if not isinstance(model, LateralModel):
        raise TypeError(f"series_damper_model needs a LateralModel or a Consist, got "
                        f"{type(model).__name__}")
    yaw = [f"truck{t}.yaw_{side}" for t, rec in model.suspension_rows().items()
           for side, *_ in rec["yaw"]]
    prim = [f"truck{t}.ws{k}.primary_roll" for t, k in model.primary_roll_rows()]
    values: dict[str, float] = {}
    if k_series_yaw is None and k_series_pz is None:
        trucks = {t.number: t for t in model.consist.trucks}
        for name in yaw + prim:
            key = "k_series_yaw" if ".yaw_" in name else "k_series_pz"
            values[name] = float(trucks[int(name.split(".")[0][5:])].values.get(key, 0.0))
    for given, names in ((k_series_yaw, yaw), (k_series_pz, prim)):
        if isinstance(given, dict):
            values.update({str(k): float(v) for k, v in given.items()})
        elif given is not None:
            values.update({nm: float(given) for nm in names})
    bad = {k: v for k, v in values.items() if not np.isfinite(v) or v < 0}
    if bad:
        raise ValueError(f"series stiffness must be finite and >= 0 (N m/rad for yaw, N/m "
                         f"per axle box for primary), got {bad}")
    out = SeriesDamperLateral(model, values)
    if not out.dampers:
        raise ValueError("no damper has a series stiffness (k_series_yaw and k_series_pz are 0 "
                         "for every truck): give k_series_yaw= or k_series_pz=, or set the "
                         "parameters")
    return out
