"""Descriptor (second-order, no inverse of M) export of any model of the protocol.

python-control 0.10.2 has no descriptor system class (``control.StateSpace`` needs ``E = I``;
``control.dss`` does not exist in it), so articss gives one: :class:`Descriptor`, a
``control.LTI``::

    E x' = A x + B u,   y = C x + D u

``control.frequency_response(d, omega)``, ``control.bode_plot(d)``, ``d.poles()`` (the finite
generalised eigenvalues of ``(A, E)``), ``d.zeros()``, ``d.dcgain()`` and ``d(s)`` work on it
directly: every evaluation solves ``(s E - A) X = B``, and ``M`` is never inverted, which keeps
the sparsity and the conditioning of a long consist (``M`` is block diagonal, ``M^-1 K`` is not
banded the same way). :meth:`Descriptor.to_statespace` eliminates the algebraic states (and
inverts ``M``) into a named ``control.StateSpace``.

Two forms, by the inputs:

* **force inputs** (``delay=None``, the default): ``x = [q, v]`` or ``[q, v, a]`` with
  ``E = blockdiag(I, M)``, ``A = [[0, I], [-K, -C(V)]]``, ``B = [[0], [F]]``. An acceleration
  output adds the accelerations ``a = q''`` as algebraic states (``0 = -K q - C v - M a + F u``,
  a zero block of ``E``: index 1), so that every output stays ``C x + D u``.
* **track inputs** (``delay="none"``: one input per wheelset; ``delay="pade"``: one per track
  signal through the per-gap Padé cascade of :mod:`articss.models.track_input`, its states
  first with ``E = I``): the track's velocity term ``D u'`` is absorbed by the generalised
  momentum ``p = M q' - D u`` (state ``<q>_mom``, dynamic), with the velocity ``v = q'`` an
  algebraic state (``0 = M v - p - D u``)::

      q' = v,   p' = -K q - C v + E u + F f,   0 = M v - p - D u

  so ``<q>_dot`` is the velocity itself. An acceleration output is exact where the track's
  velocity term does not reach it (``o M^-1 D = 0``: car bodies, joints); elsewhere it is
  improper for a displacement input and raises, as the state-space export does.
"""

from __future__ import annotations

import warnings

import control
import numpy as np

from ..signals import signal_name, signal_names, state_names

__all__ = ["Descriptor", "DescriptorResponse", "descriptor", "DESCRIPTOR_DELAYS"]

#: Inputs of a descriptor export: force inputs only (``None``), per-wheelset track inputs
#: (``"none"``), or the track signals through per-gap Padé blocks (``"pade"``).
DESCRIPTOR_DELAYS = (None, "none", "pade")


class DescriptorResponse(control.FrequencyResponseData):
    """The frequency response of a :class:`Descriptor`: a ``control.FrequencyResponseData``.

    Until issue 25 ``Descriptor.frequency_response`` returned the complex array
    ``(n_outputs, n_inputs, n_omega)``; array use (``H[:, :, k]``, ``numpy.asarray(H)``)
    still gives it for one release, with a ``FutureWarning`` (use ``.frdata``).

    Parameters
    ----------
    *args, **kwargs
        As ``control.FrequencyResponseData``.
    """

    def _legacy(self):
        warnings.warn("Descriptor.frequency_response now returns a control."
                      "FrequencyResponseData: use .frdata for the complex array "
                      "(n_outputs, n_inputs, n_omega)", FutureWarning, stacklevel=3)
        return np.asarray(self.frdata)

    def __getitem__(self, key):
        if isinstance(key, tuple) and len(key) == 3 or isinstance(key, type(Ellipsis)):
            return self._legacy()[key]
        return super().__getitem__(key)

    def __array__(self, dtype=None, copy=None):
        out = self._legacy()
        return out if dtype is None else out.astype(dtype)


class Descriptor(control.LTI):
    """Named descriptor system ``E x' = A x + B u``, ``y = C x + D u``: a ``control.LTI``.

    Parameters
    ----------
    E, A, B, C, D : array_like
        The matrices (SI).
    states, inputs, outputs : sequence of str
        Signal names (:func:`articss.signals.signal_name`).
    n_dynamic : int
        The first ``n_dynamic`` states (and equations) are dynamic; the rest algebraic.
    name : str
        System name.
    pade_band : articss.models.track_input.PadeBand, optional
        The band of a Padé export.

    Attributes
    ----------
    E, A, B, C, D : numpy.ndarray
        The matrices (SI).
    states, inputs, outputs : tuple of str
        Names, all in the python-control signal form (``truck1_ws1_y``, ``truck1_ws1_y_dot``,
        ``truck1_ws1_y_mom``, ``truck1_ws1_y_ddot``); also ``state_labels`` ...
    n_dynamic : int
        The first ``n_dynamic`` states are dynamic; the rest are algebraic (velocities of a
        track export, accelerations).
    pade_band : PadeBand or None
        The band of a Padé export.
    """

    def __init__(self, E, A, B, C, D, states, inputs, outputs, n_dynamic: int, name: str,
                 pade_band=None, *, mass=None, track_velocity=None):
        super().__init__(inputs=list(inputs), outputs=list(outputs), states=list(states),
                         name=name)
        self.E, self.A, self.B, self.C, self.D = (np.asarray(x, dtype=float)
                                                  for x in (E, A, B, C, D))
        self.n_dynamic = int(n_dynamic)
        self.pade_band = pade_band
        # track form: M and D, to map p = M q' - D u to the state export's q' - M^-1 D u
        self._mass = None if mass is None else np.asarray(mass, dtype=float)
        self._track_velocity = None if track_velocity is None else np.asarray(track_velocity,
                                                                              dtype=float)

    @property
    def states(self) -> tuple:
        """State names (``state_labels`` as a tuple)."""
        return tuple(self.state_labels)

    @property
    def inputs(self) -> tuple:
        """Input names (``input_labels`` as a tuple)."""
        return tuple(self.input_labels)

    @property
    def outputs(self) -> tuple:
        """Output names (``output_labels`` as a tuple)."""
        return tuple(self.output_labels)

    def __call__(self, x, squeeze=None, warn_infinite=True):
        """``C (x E - A)^-1 B + D`` at complex points ``x`` (``control.LTI.__call__``).

        Parameters
        ----------
        x : complex or array_like
            Points of the complex plane (``1j * omega`` for frequencies).
        squeeze : bool, optional
            As python-control: a SISO system gives the shape of ``x`` unless False.
        warn_infinite : bool
            Warn where ``x E - A`` is singular (a pole), where the response is inf.

        Returns
        -------
        complex or numpy.ndarray
            ``(n_outputs, n_inputs) + x.shape``, squeezed as python-control does.
        """
        from .frequency import descriptor_response

        pts = np.asarray(x, dtype=complex)
        H = descriptor_response(self.E, self.A, self.B, self.C, self.D, pts.ravel(),
                                warn_infinite)
        H = H.reshape(self.noutputs, self.ninputs, *pts.shape)
        if squeeze is None:
            squeeze = control.config.defaults["control.squeeze_frequency_response"]
        if squeeze is None:
            return H[0, 0] if self.issiso() else H
        return np.squeeze(H) if squeeze else H

    def frequency_response(self, omega=None, squeeze=None):
        """Frequency response as a named FRD (``control.frequency_response(d, omega)``).

        Parameters
        ----------
        omega : array_like, optional
            rad/s (default python-control's range from the poles and zeros).
        squeeze : bool, optional
            As python-control.

        Returns
        -------
        DescriptorResponse
            A ``control.FrequencyResponseData`` (named inputs and outputs, ``omega`` rad/s).
        """
        from ..parallel import blas_limits
        from .track_input import check_pade_band

        with blas_limits():
            resp = super().frequency_response(omega, squeeze=squeeze)
        if self.pade_band is not None and np.size(resp.omega):
            check_pade_band(self, float(np.max(resp.omega)) / (2 * np.pi),
                            f"the frequency response of {self.name}")
        return DescriptorResponse(resp.frdata, resp.omega, inputs=list(self.input_labels),
                                  outputs=list(self.output_labels), name=self.name,
                                  squeeze=squeeze)

    def poles(self) -> np.ndarray:
        """Finite generalised eigenvalues of ``(A, E)`` (1/s): no ``M^-1``.

        Returns
        -------
        numpy.ndarray
            Complex, ``n_dynamic`` of them (the algebraic states give infinite ones).
        """
        import scipy.linalg as sla

        from ..parallel import blas_limits

        with blas_limits():
            lam = sla.eigvals(self.A, self.E)
        return lam[np.isfinite(lam)]

    def zeros(self) -> np.ndarray:
        """Invariant zeros (square systems): finite generalised eigenvalues of the pencil
        ``([[A, B], [C, D]], [[E, 0], [0, 0]])``.

        Returns
        -------
        numpy.ndarray
            Complex; empty for a non-square system.
        """
        import scipy.linalg as sla

        from ..parallel import blas_limits

        if self.ninputs != self.noutputs or self.ninputs == 0:
            return np.array([], dtype=complex)
        n = self.A.shape[0]
        big = np.block([[self.A, self.B], [self.C, self.D]])
        Eb = np.zeros_like(big)
        Eb[:n, :n] = self.E
        with blas_limits():
            z = sla.eigvals(big, Eb)
        return z[np.isfinite(z)]

    def dcgain(self, warn_infinite: bool = False):
        """Zero-frequency gain ``C (-A)^-1 B + D``.

        Parameters
        ----------
        warn_infinite : bool
            Warn if ``A`` is singular (a pole at 0; the gain is inf).

        Returns
        -------
        numpy.ndarray or float
            As ``control.StateSpace.dcgain``.
        """
        return self._dcgain(warn_infinite)

    def to_statespace(self):
        """The equivalent named ``control.StateSpace`` (eliminates the algebraic states).

        Returns
        -------
        control.StateSpace
            The dynamic states, ``[q, v]`` (force inputs), or, with track inputs,
            ``[pade*, q, M^-1 p]`` named as the state-space export (``<q>_dot`` or
            ``<q>_dot_less_track``); ``M`` is inverted here. Equal to
            ``model.state_space(V, outputs)`` (force inputs) or ``model.state_space(V,
            outputs, delay=...)`` (track inputs) to round-off.

        See Also
        --------
        control.ss
        """
        nd = self.n_dynamic
        E, A, B, C, D = self.E, self.A, self.B, self.C, self.D
        Add, Bd, Cd, Dm = A[:nd, :nd], B[:nd], C[:, :nd], D
        if A.shape[0] > nd:
            # 0 = A_ad x_d + A_aa x_a + B_a u: x_a = G [x_d; u], substituted everywhere
            G = -np.linalg.solve(A[nd:, nd:], np.hstack([A[nd:, :nd], B[nd:]]))
            Ada, Ca = A[:nd, nd:], C[:, nd:]
            Add = Add + Ada @ G[:, :nd]
            Bd = Bd + Ada @ G[:, nd:]
            Cd = Cd + Ca @ G[:, :nd]
            Dm = Dm + Ca @ G[:, nd:]
        Ed = E[:nd, :nd]
        states = list(self.state_labels[:nd])
        if self._mass is not None:  # track form [pade*, q, p], E = I: p -> x2 = M^-1 p
            from .track_input import track_state_names

            M = self._mass
            n = M.shape[0]
            p = slice(nd - n, nd)
            Minv = np.linalg.inv(M)
            As, Bs = Add.copy(), Bd.copy()
            As[:, p] = As[:, p] @ M
            As[p] = Minv @ As[p]
            Bs[p] = Minv @ Bs[p]
            Cd = Cd.copy()
            Cd[:, p] = Cd[:, p] @ M
            q_names = states[nd - 2 * n:nd - n]
            states[nd - 2 * n:] = track_state_names(q_names, Minv @ self._track_velocity)
        elif np.array_equal(Ed, np.eye(nd)):
            As, Bs = Add, Bd
        else:  # force form: E = blockdiag(I, M), M inverted here
            n = nd // 2
            Minv = np.linalg.inv(Ed[n:, n:])
            As = np.vstack([Add[:n], Minv @ Add[n:]])
            Bs = np.vstack([Bd[:n], Minv @ Bd[n:]])
        return control.ss(As, Bs, Cd, Dm, states=states,
                          inputs=list(self.input_labels), outputs=list(self.output_labels),
                          name=self.name)


def _select(names, wanted, what):
    """Column indices of ``wanted`` (signal or dotted form) among ``names``."""
    if wanted is None:
        return list(range(len(names)))
    wanted = [wanted] if isinstance(wanted, str) else list(wanted)
    alias = {signal_name(n): i for i, n in enumerate(names)}
    alias.update({n: i for i, n in enumerate(names)})
    bad = [w for w in wanted if w not in alias]
    if bad or not wanted:
        raise ValueError(f"descriptor: unknown {what} {bad or wanted}; {what}s: "
                         f"{[signal_name(n) for n in names][:6]}")
    return [alias[w] for w in wanted]


def descriptor(model, speed=None, outputs="states", *, inputs=None, delay=None,
               order: int | None = None) -> Descriptor:
    """Descriptor form of a model at ``speed`` (see the module description).

    Parameters
    ----------
    model : SecondOrderModel
        Any model of the protocol.
    speed : float, optional
        m/s; may be omitted for a speed-independent model driven by its force inputs.
    outputs : {"states", "positions"} or str or sequence of str
        ``"states"``: every state; ``"positions"``: the coordinates; or output names
        (:attr:`~articss.models.base.SecondOrderModel.output_names`); ``_acc`` outputs add
        algebraic accelerations.
    inputs : str or sequence of str, optional
        Input names (signal or dotted form) among the export's inputs; default all.
    delay : {None, "none", "pade"}
        ``None``: the force inputs. ``"none"``: the per-wheelset track inputs, then the force
        inputs. ``"pade"``: one input per track signal at the leading wheelset, the delays by
        per-gap Padé blocks, then the force inputs.
    order : int, optional
        Padé order per gap (``delay="pade"``; default
        :data:`articss.models.track_input.DEFAULT_PADE_ORDER`).

    Returns
    -------
    Descriptor

    Raises
    ------
    ValueError
        Bad names, a model without track inputs, or an output that is improper for a
        displacement track input.
    """
    if delay not in DESCRIPTOR_DELAYS:
        raise ValueError(f"delay must be None, 'none' or 'pade', got {delay!r}")
    if order is not None and delay != "pade":
        raise ValueError("order applies to delay='pade' only")
    if delay is None:
        return _force_descriptor(model, speed, outputs, inputs)
    return _track_descriptor(model, speed, outputs, inputs, delay, order)


def _force_descriptor(model, speed, outputs, inputs) -> Descriptor:
    M, Cm, K = model.matrices(speed)
    n = model.n_dof
    names_in, F = model.force_inputs()
    cols = _select(names_in, inputs, "input")
    names_in, F = [names_in[j] for j in cols], F[:, cols]
    m = len(names_in)
    labels = list(model.dof_labels)
    if isinstance(outputs, str) and outputs in ("states", "positions"):
        rows = np.eye(2 * n) if outputs == "states" else np.hstack([np.eye(n), np.zeros((n, n))])
        out_names = state_names(labels) if outputs == "states" else signal_names(labels)
        orders = None
    else:
        names, orows, orders = model.resolve_outputs(outputs)
        out_names = signal_names(names)
    with_acc = orders is not None and np.any(orders == 2)
    ns = 3 * n if with_acc else 2 * n
    E = np.zeros((ns, ns))
    A = np.zeros((ns, ns))
    B = np.zeros((ns, m))
    E[:n, :n] = np.eye(n)
    E[n:2 * n, n:2 * n] = M
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -K
    A[n:2 * n, n:2 * n] = -Cm
    B[n:2 * n] = F
    if with_acc:
        A[2 * n:, :n] = -K
        A[2 * n:, n:2 * n] = -Cm
        A[2 * n:, 2 * n:] = -M
        B[2 * n:] = F
    if orders is None:
        C = np.zeros((rows.shape[0], ns))
        C[:, :2 * n] = rows
    else:
        C = np.zeros((len(orders), ns))
        for i, (o, k) in enumerate(zip(orows, orders, strict=True)):
            C[i, k * n:(k + 1) * n] = o
    D = np.zeros((C.shape[0], m))
    states = state_names(labels, 2 if with_acc else 1)
    return Descriptor(E, A, B, C, D, states, signal_names(names_in), out_names, 2 * n,
                      model.system_name(speed, "descriptor"))


def _track_descriptor(model, speed, outputs, inputs, delay, order) -> Descriptor:
    from ..checks import check_speed
    from .track_input import DEFAULT_PADE_ORDER, pade_band, track_source

    track = model.track_inputs()
    if track is None:
        raise ValueError(f"{type(model).__name__} has no track inputs (delay=None: the force "
                         "inputs)")
    v = check_speed(speed, "descriptor(speed)") if (
        speed is not None or delay == "pade" or model.speed_dependent) else None
    order = DEFAULT_PADE_ORDER if order is None else order
    M, Cm, K = model.matrices(v)
    Dt, Et = track.velocity_matrix(v), track.E
    n, mt = model.n_dof, len(track.names)
    As, Bs, Cs, Ds, states_s, src_in = track_source(track, v, delay, order)
    f_names, F = model.force_inputs()
    ns, nw, nf = As.shape[0], Bs.shape[1], F.shape[1]
    labels = list(model.dof_labels)
    qn = signal_names(labels, "state")
    if isinstance(outputs, str) and outputs in ("states", "positions"):
        terms = None
    else:
        terms = model.outputs.terms(outputs, v)
    # u' = Cs As xs + Cs Bs w (+ Ds w', improper), u'' = Cs As^2 xs + Cs As Bs w (+ ...)
    with_acc = terms is not None and bool(np.any(terms.Q[2]))
    if terms is not None:
        bad = []
        # q'' = a + M^-1 D u' with a the algebraic acceleration below: exact only where the
        # track velocity term does not reach the output (o M^-1 D = 0), checked by a solve
        reach = np.linalg.solve(M.T, terms.Q[2].T).T @ Dt if with_acc else np.zeros((0, mt))
        for i, nm in enumerate(terms.names):
            lead = reach[i] if with_acc else np.zeros(mt)
            w1 = terms.W[1, i] + lead
            scale = max(1.0, float(np.abs(terms.Q[:, i]).max()) * float(np.abs(Dt).max()))
            if (np.abs(w1 @ Ds).max(initial=0.0) > 1e-9 * scale
                    or np.abs(terms.W[2, i] @ np.hstack([Ds, Cs @ Bs])).max(initial=0.0) > 0):
                bad.append(nm)
        if bad:
            raise ValueError(f"descriptor: outputs {bad} are improper for a displacement track "
                             "input (the track velocity reaches them directly); use "
                             "frequency_response() or the force-input descriptor")
    # states: [xs, q, p] dynamic, [v, (a)] algebraic; equations in the same order
    nd = ns + 2 * n
    nt = nd + n + (n if with_acc else 0)
    E = np.zeros((nt, nt))
    A = np.zeros((nt, nt))
    B = np.zeros((nt, nw + nf))
    iq, ip, iv, ia = ns, ns + n, nd, nd + n
    E[:ns, :ns] = np.eye(ns)
    A[:ns, :ns] = As
    B[:ns, :nw] = Bs
    E[iq:iq + n, iq:iq + n] = np.eye(n)
    A[iq:iq + n, iv:iv + n] = np.eye(n)  # q' = v
    E[ip:ip + n, ip:ip + n] = np.eye(n)  # p' = -K q - C v + E u + F f
    A[ip:ip + n, iq:iq + n] = -K
    A[ip:ip + n, iv:iv + n] = -Cm
    A[ip:ip + n, :ns] = Et @ Cs
    B[ip:ip + n, :nw] = Et @ Ds
    B[ip:ip + n, nw:] = F
    A[iv:iv + n, iv:iv + n] = M  # 0 = M v - p - D u
    A[iv:iv + n, ip:ip + n] = -np.eye(n)
    A[iv:iv + n, :ns] = -Dt @ Cs
    B[iv:iv + n, :nw] = -Dt @ Ds
    if with_acc:  # 0 = -K q - C v - M a + E u + F f
        A[ia:, iq:iq + n] = -K
        A[ia:, iv:iv + n] = -Cm
        A[ia:, ia:] = -M
        A[ia:, :ns] = Et @ Cs
        B[ia:, :nw] = Et @ Ds
        B[ia:, nw:] = F
    states = (list(states_s) + qn + [f"{s}_mom" for s in qn] + [f"{s}_dot" for s in qn]
              + ([f"{s}_ddot" for s in qn] if with_acc else []))
    if terms is None:
        if outputs == "states":
            C, out_names = np.eye(nt), list(states)
        else:
            C = np.zeros((n, nt))
            C[:, iq:iq + n] = np.eye(n)
            out_names = qn
        Dm = np.zeros((C.shape[0], nw + nf))
    else:
        k = len(terms.names)
        C = np.zeros((k, nt))
        Dm = np.zeros((k, nw + nf))
        C[:, iq:iq + n] = terms.Q[0]
        C[:, iv:iv + n] = terms.Q[1]
        if with_acc:
            C[:, ia:] = terms.Q[2]
        # track parts: W0 u + W1 u' (+ the proper part of M^-1 D u' on accelerations)
        w1 = terms.W[1] + (reach if with_acc else 0.0)
        C[:, :ns] = terms.W[0] @ Cs + w1 @ Cs @ As + terms.W[2] @ Cs @ As @ As
        Dm[:, :nw] = terms.W[0] @ Ds + w1 @ Cs @ Bs + terms.W[2] @ Cs @ As @ Bs
        out_names = signal_names(terms.names, "output")
    in_names = signal_names(list(src_in) + list(f_names), "input")
    cols = _select(in_names, inputs, "input")
    band = pade_band(track, v, order) if delay == "pade" else None
    tag = "descriptor" if delay == "none" else f"descriptor_pade{order}"
    return Descriptor(E, A, B[:, cols], C, Dm[:, cols], states, [in_names[j] for j in cols],
                      out_names, nd, model.system_name(v, tag), pade_band=band, mass=M,
                      track_velocity=Dt)
