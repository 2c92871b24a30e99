"""Frequency responses of every model: the solvers of second-order models (pure functions
over arrays), their driver and the response of a first-order export.

Each solver gives the displacement responses ``rows @ q(omega)`` of

    (K - omega^2 M + j omega C) q = (j omega D + E) p(omega)

where ``D``, ``E`` map the inputs' velocities and displacements into generalised forces and
``p`` holds each input's phase (a delayed track input: ``exp(-j omega tau_k)`` per wheelset; a
force input: 1). :meth:`articss.models.base.SecondOrderModel.frequency_response` chooses among them
(:func:`second_order_response` drives them):

* ``modal``: one eigen-decomposition of the first-order system (cached by the model), then two
  matrix products for all frequencies; the cost per frequency grows as outputs x modes.
* ``direct``: a batched dense complex solve per frequency (no Python loop).
* ``sparse``: one sparse LU of the block-banded dynamic stiffness per frequency, so the cost
  grows about linearly with the number of cars.

:func:`feedback_frd` closes a loop on a frequency response by signal names, the
frequency-domain ``control.interconnect`` (which refuses an FRD): a controller around the
exact-delay response of a model.

A frequency response is a transfer function ``H(j omega)``: it exists for an unstable plant
too (a loop-shaping or Nyquist study may want it), but it is then no steady-state response.
Every result is marked (``frd.stable``, ``frd.spectral_abscissa``: True/False and 1/s, None
when not checked) and an :class:`UnstablePlantWarning` says so when the model is unstable at
its speed. The check is free with the modal solver (its eigenvalues) and a dense eigen-solve
up to :data:`STABILITY_CHECK_MAX_STATES` states otherwise. A forced response (PSD, RMS,
comfort) refuses an unstable plant instead (:func:`articss.stability.require_stable`).
"""

from __future__ import annotations

import difflib
import warnings

import numpy as np

from ..checks import check_speed
from ..parallel import blas_limits, limited_blas
from ..signals import resolve_label, signal_name
from .delays import delay_frequency_response, pade_frequency_response

__all__ = [
    "track_phases",
    "batched_solve",
    "direct_response",
    "sparse_response",
    "modal_decomposition",
    "modal_inputs",
    "modal_response",
    "banded_response",
    "second_order_response",
    "state_space_response",
    "descriptor_response",
    "first_order_response",
    "feedback_frd",
    "UnstablePlantWarning",
    "STABILITY_CHECK_MAX_STATES",
]

#: Largest state count whose stability a frequency response checks with a dense eigen-solve
#: when no modal decomposition is at hand (``method="direct"``, ``"sparse"``, ``"banded"``;
#: about 1 s at this size); larger models are marked ``stable = None`` (not checked).
STABILITY_CHECK_MAX_STATES = 1200


class UnstablePlantWarning(UserWarning):
    """A frequency response of a model that is unstable at its speed: a transfer function,
    not a steady-state response (the result is marked ``stable = False``)."""


def _mark_stability(frd, lam, what: str):
    """Mark ``frd`` with the stability of its model (eigenvalues ``lam``; None: unchecked)."""
    if lam is None or np.size(lam) == 0:
        frd.stable = None if lam is None else True
        frd.spectral_abscissa = None
        return frd
    lam = np.asarray(lam)
    alpha = float(lam.real.max())
    stable = bool(alpha < -1e-9 * max(1.0, float(np.abs(lam).max())))
    frd.stable, frd.spectral_abscissa = stable, alpha
    if not stable:
        warnings.warn(f"{what}: the model is unstable (spectral abscissa {alpha:.3g} 1/s): "
                      "this frequency response is its transfer function, not a steady-state "
                      "response (none exists); the result is marked stable=False "
                      "(articss.stability.require_stable names the critical speed)",
                      UnstablePlantWarning, stacklevel=4)
    return frd


def _eigenvalues(A):
    """Eigenvalues of a state matrix for the stability mark (None above the size limit)."""
    A = np.asarray(A)
    if A.shape[0] > STABILITY_CHECK_MAX_STATES:
        return None
    with blas_limits():
        return np.linalg.eigvals(A)


def track_phases(positions, speed: float, omega, delay: str = "exact", order: int = 6):
    """Phase of each wheelset's track input relative to the leading wheelset.

    Parameters
    ----------
    positions : array_like
        Distance (m) of each wheelset behind the leading one.
    speed : float
        m/s.
    omega : numpy.ndarray
        rad/s.
    delay : {"exact", "pade"}
        ``exp(-j omega x_k / V)``, or the product of the per-gap Padé blocks.
    order : int
        Padé order per gap.

    Returns
    -------
    numpy.ndarray
        Complex ``(n_ws, n_omega)``.
    """
    positions = np.asarray(positions, dtype=float)
    if delay == "exact":
        return delay_frequency_response(positions / speed, omega)
    if delay == "pade":
        gaps = np.diff(positions) / speed
        blocks = [np.ones_like(omega, dtype=complex)]
        for g in gaps:
            blocks.append(blocks[-1] * pade_frequency_response(g, order, omega))
        return np.array(blocks)
    raise ValueError(f"delay must be 'exact' or 'pade', got {delay!r}")


def batched_solve(M, C, K, omega: np.ndarray, rhs_fn, chunk: int = 256) -> np.ndarray:
    """Solve ``(K - w^2 M + j w C) q = rhs(w)`` for all ``omega`` by batched LAPACK.

    Parameters
    ----------
    M, C, K : numpy.ndarray
        ``n x n``.
    omega : numpy.ndarray
        rad/s.
    rhs_fn : callable
        ``rhs_fn(slice, w)`` returning the right-hand sides ``(n_w, n, n_rhs)`` of the
        frequencies ``omega[slice] = w``.
    chunk : int
        Frequencies per batch (bounds the memory).

    Returns
    -------
    numpy.ndarray
        Complex ``(n, n_rhs, n_omega)``.
    """
    n = M.shape[0]
    out = None
    for start in range(0, omega.size, chunk):
        w = omega[start:start + chunk]
        Z = (K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None])
        R = rhs_fn(slice(start, start + w.size), w)  # (nw, n, n_rhs)
        Q = np.linalg.solve(Z, R)  # batched LAPACK: no per-frequency Python loop
        if out is None:
            out = np.empty((n, R.shape[2], omega.size), dtype=complex)
        out[:, :, start:start + chunk] = np.transpose(Q, (1, 2, 0))
    return out


def direct_response(M, C, K, rows, omega, D, E, ph) -> np.ndarray:
    """Displacement responses by a batched dense solve per frequency.

    Parameters
    ----------
    M, C, K : numpy.ndarray
        ``n x n``.
    rows : numpy.ndarray
        ``(n_out, n)`` output rows.
    omega : numpy.ndarray
        rad/s.
    D, E : numpy.ndarray
        ``(n, n_in)`` velocity and displacement input matrices.
    ph : numpy.ndarray
        ``(n_in, n_omega)`` input phases (summed into one right-hand side per frequency).

    Returns
    -------
    numpy.ndarray
        Complex ``(n_out, n_omega)``.
    """
    def rhs(sl, ww):
        p = ph[:, sl]
        forcing = 1j * ww[None, :] * (D @ p) + E @ p  # (n, nw)
        return forcing.T[:, :, None]

    return rows @ batched_solve(M, C, K, omega, rhs)[:, 0, :]


def sparse_response(M, C, K, rows, omega, D, E, ph) -> np.ndarray:
    """Displacement responses by one sparse LU per frequency (cost ~ linear in n).

    The coordinates of a chain of cars couple only neighbours, so ``K - w^2 M + j w C`` is
    sparse with a bandwidth independent of the consist length; the phased inputs are summed
    into one right-hand side first.

    Parameters
    ----------
    M, C, K, rows, omega, D, E, ph
        As :func:`direct_response`.

    Returns
    -------
    numpy.ndarray
        Complex ``(n_out, n_omega)``.
    """
    import scipy.sparse as sps
    from scipy.sparse.linalg import splu

    Ms, Cs, Ks = (sps.csc_matrix(m) for m in (M, C, K))
    R = sps.csr_matrix(rows)
    forcing_d, forcing_e = D @ ph, E @ ph  # (n, nf)
    out = np.empty((rows.shape[0], omega.size), dtype=complex)
    for i, ww in enumerate(omega):
        Z = (Ks - ww * ww * Ms + 1j * ww * Cs).tocsc()
        q = splu(Z).solve(1j * ww * forcing_d[:, i] + forcing_e[:, i])
        out[:, i] = R @ q
    return out


def modal_decomposition(A: np.ndarray, n: int):
    """Eigen-decomposition ``A = V diag(lambda) V^-1`` of a first-order state matrix.

    Parameters
    ----------
    A : numpy.ndarray
        ``2n x 2n`` state matrix for states ``[q, q']``.
    n : int
        Number of coordinates.

    Returns
    -------
    lam, V, Vi : numpy.ndarray
        Eigenvalues, eigenvectors and their inverse.

    Raises
    ------
    ValueError
        If the eigenvectors are ill-conditioned (a near-defective system).
    """
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) > 1e10:
        raise ValueError("eigenvectors are ill-conditioned (near-defective system); "
                         "use method='direct'")
    return lam, V, np.linalg.inv(V)


def modal_inputs(decomposition, Minv: np.ndarray, D: np.ndarray, E: np.ndarray):
    """Modal forms of the position part of the eigenvectors and of the inputs.

    Parameters
    ----------
    decomposition : tuple
        From :func:`modal_decomposition`.
    Minv : numpy.ndarray
        ``M^-1``.
    D, E : numpy.ndarray
        ``(n, n_in)`` input matrices.

    Returns
    -------
    tuple
        ``(lam, V[:n], V^-1 [0; M^-1 D], V^-1 [0; M^-1 E])``.
    """
    lam, V, Vi = decomposition
    n = Minv.shape[0]
    BD = np.vstack([np.zeros_like(D), Minv @ D])
    BE = np.vstack([np.zeros_like(E), Minv @ E])
    return lam, V[:n], Vi @ BD, Vi @ BE


def modal_response(basis, rows, omega, ph) -> np.ndarray:
    """Displacement responses by modal superposition of the first-order system.

    ``(j w I - A)^-1 = V diag(1/(j w - lambda)) V^-1``, so every frequency costs two small
    matrix products: no factorisation per frequency.

    Parameters
    ----------
    basis : tuple
        ``(decomposition, modal inputs)``; the model caches it
        (:func:`modal_decomposition`, :func:`modal_inputs`).
    rows : numpy.ndarray
        ``(n_out, n)`` output rows.
    omega : numpy.ndarray
        rad/s.
    ph : numpy.ndarray
        ``(n_in, n_omega)`` input phases.

    Returns
    -------
    numpy.ndarray
        Complex ``(n_out, n_omega)``.
    """
    _, (lam, Vq, WD, WE) = basis
    out = np.empty((rows.shape[0], omega.size), dtype=complex)
    OV = rows @ Vq
    for start in range(0, omega.size, 4096):  # chunks bound the memory, not the speed
        sl = slice(start, start + 4096)
        ww, p = omega[sl], ph[:, sl]
        g = 1j * ww[None, :] * (WD @ p) + WE @ p  # modal forcing (2n, nw)
        g /= 1j * ww[None, :] - lam[:, None]
        out[:, sl] = OV @ g
    return out


def banded_response(M, C, K, rows, omega, inputs) -> list:
    """Displacement responses by one banded LU per frequency (LAPACK ``zgbsv``), every input
    a right-hand side of the same factorisation.

    A consist is a chain: in a reverse Cuthill-McKee order of the coordinates the dynamic
    stiffness ``K - w^2 M + j w C`` is banded with a bandwidth independent of the consist
    length (vertical: 6 at any length), so each frequency costs O(n) with a LAPACK call and
    no sparse symbolic analysis (the cost of ``splu`` per frequency).

    Parameters
    ----------
    M, C, K, rows, omega
        As :func:`direct_response`; ``M, C, K`` may be scipy sparse.
    inputs : sequence of (D, E, ph)
        Per input: its ``(n, n_in)`` velocity and displacement matrices and ``(n_in, nf)``
        phases, as :func:`direct_response`.

    Returns
    -------
    list of numpy.ndarray
        Complex ``(n_out, n_omega)`` per input.
    """
    import scipy.sparse as sps
    from scipy.linalg.lapack import get_lapack_funcs
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    Ms, Cs, Ks = (sps.csr_matrix(m) for m in (M, C, K))
    n = Ms.shape[0]
    pattern = (abs(Ms) + abs(Cs) + abs(Ks)).tocsr()
    perm = reverse_cuthill_mckee(pattern + pattern.T, symmetric_mode=True)
    P = pattern[perm][:, perm].tocoo()
    kl = int(max(0, (P.row - P.col).max(initial=0)))
    ku = int(max(0, (P.col - P.row).max(initial=0)))
    ld = 2 * kl + ku + 1

    def band(a):
        c = sps.csr_matrix(a)[perm][:, perm].tocoo()
        out = np.zeros((ld, n))
        np.add.at(out, (kl + ku + c.row - c.col, c.col), c.data)
        return out

    Mb, Cb, Kb = band(Ms), band(Cs), band(Ks)
    gbsv = get_lapack_funcs("gbsv", dtype=complex)
    # the input matrices are sparse too (a few entries per wheelset): dense products with
    # the (n_ws, nf) phases would cost more than every LU together
    fd = np.stack([(sps.csr_matrix(D)[perm] @ ph).T for D, _, ph in inputs], axis=2)
    fe = np.stack([(sps.csr_matrix(E)[perm] @ ph).T for _, E, ph in inputs], axis=2)
    R = sps.csr_matrix(rows)[:, perm]
    out = np.empty((len(inputs), rows.shape[0], omega.size), dtype=complex)
    for i, ww in enumerate(omega):
        ab = Kb - ww * ww * Mb + 1j * ww * Cb
        _, _, x, info = gbsv(kl, ku, ab, 1j * ww * fd[i] + fe[i], overwrite_ab=True,
                             overwrite_b=True)
        if info != 0:
            raise ValueError(f"dynamic stiffness singular at {ww / (2 * np.pi):.6g} Hz "
                             f"(LAPACK zgbsv info {info}); use method='direct'")
        out[:, :, i] = (R @ x).T
    return list(out)


@limited_blas
def second_order_response(model, speed, omega, outputs, inputs, delay: str, order: int,
                          method: str, modal_cache: dict):
    """Frequency responses of a second-order model (the driver of
    :meth:`articss.models.base.SecondOrderModel.frequency_response`).

    Parameters
    ----------
    model : SecondOrderModel
        The model.
    speed : float or None
        m/s; None for a speed-independent model driven by its force inputs.
    omega : numpy.ndarray
        Checked angular frequencies (rad/s).
    outputs, inputs : str or sequence of str or None
        As the method.
    delay : {"exact", "pade"}
        Track delays.
    order : int
        Padé order of ``delay="pade"``.
    method : {"modal", "direct", "sparse", "banded"}
        Solver (resolved).
    modal_cache : dict
        The model's cache of modal decompositions by speed (``method="modal"``).

    Returns
    -------
    control.FrequencyResponseData
        Marked ``stable`` and ``spectral_abscissa`` (module docstring).
    """
    import control

    w = omega
    track = model.track_inputs()
    in_names = _response_inputs(model, inputs, track)
    signals = track.signals if track is not None else ()
    v = None
    if speed is not None or any(nm in signals for nm in in_names):
        v = check_speed(speed, "frequency_response(speed)")
    elif model.speed_dependent:
        raise ValueError("frequency_response: this model depends on speed; give speed (m/s)")
    terms = model.outputs.terms(outputs, v)
    names = terms.names
    pure = bool(np.all(terms.pure))
    if pure:
        rows, orders = terms.rows, terms.orders
    else:  # every output from the responses of q, q', q'' plus its track feedthrough
        rows = np.vstack(list(terms.Q))
    if method == "banded":
        # sparse forms: no dense n x n matrix of a long consist is ever made
        sm = model.sparse_matrices()
        M, K = sm["M"], sm["K0"]
        C = sm["C0"] if v is None or not model.speed_dependent else (
            sm["C0"] + sm["C1"] / v + sm["C2"] * v)
    else:
        M, C, K = model.matrices(v)
    f_names, F = model.force_inputs()
    Dv = track.velocity_matrix(v) if track is not None else None
    if delay == "pade" and any(nm in signals for nm in in_names):
        from .track_input import check_pade_band, pade_band

        # the comparison a user asked for, but past the band it is not the delay
        check_pade_band(pade_band(track, v, order), float(np.max(w)) / (2 * np.pi),
                        "frequency_response(delay='pade')")
    jw = 1j * w
    per_input = []
    for name in in_names:
        U = None
        if name in signals:
            ph = track_phases(track.positions, v, w, delay, order)
            sl = track.columns(name)
            D, E = Dv[:, sl], track.E[:, sl]
            if len(signals) == 1:
                D, E = Dv, track.E
            U = np.zeros((len(track.names), w.size), dtype=complex)
            U[sl] = ph
        else:
            j = f_names.index(name)
            D, E = np.zeros((model.n_dof, 1)), F[:, j:j + 1]
            ph = np.ones((1, w.size), dtype=complex)
        per_input.append((name, D, E, ph, U))
    if method == "banded":  # every input a right-hand side of one LU per frequency
        banded = banded_response(M, C, K, rows, w, [(D, E, ph) for _, D, E, ph, _ in per_input])
    cols = []
    for k_in, (name, D, E, ph, U) in enumerate(per_input):
        if method == "modal":
            # (one BLAS thread, the decorator's: multi-threaded eig and products of a
            # 600-coordinate model ran 10x slower on the 2-core machine, docs/performance.md)
            basis = _modal_basis(model, modal_cache, v, D, E, name)
            H = modal_response(basis, rows, w, ph)
        elif method == "banded":
            H = banded[k_in]
        elif method == "sparse":
            H = sparse_response(M, C, K, rows, w, D, E, ph)
        else:
            H = direct_response(M, C, K, rows, w, D, E, ph)
        if pure:
            cols.append(H * (jw[None, :] ** orders[:, None]))
            continue
        k = len(names)
        H = H[:k] + jw * H[k:2 * k] + jw**2 * H[2 * k:]
        if U is not None:
            H = H + terms.W[0] @ U + jw * (terms.W[1] @ U) + jw**2 * (terms.W[2] @ U)
        cols.append(H)
    H = np.stack(cols, axis=1)
    frd = control.FrequencyResponseData(H, w, inputs=[signal_name(n) for n in in_names],
                                        outputs=[signal_name(n) for n in names],
                                        name=model.system_name(v))
    vkey = None if not model.speed_dependent else (None if v is None else float(v))
    if method == "modal" and vkey in modal_cache:
        lam = modal_cache[vkey][0][0]
    else:
        lam = _eigenvalues(model.state_matrix(v)) if (
            v is not None or not model.speed_dependent) else None
    return _mark_stability(frd, lam, f"frequency_response of {model.system_name(v)}")


def _response_inputs(model, inputs, track) -> list[str]:
    f_names = model.force_inputs()[0]
    valid = (list(track.signals) if track is not None else []) + list(f_names)
    if inputs is None:
        if track is not None:
            return list(track.signals)
        if not f_names:
            raise ValueError("the model has neither track nor force inputs")
        return list(f_names)
    names = [inputs] if isinstance(inputs, str) else list(inputs)
    alias = {signal_name(n): n for n in valid}
    out = []
    for nm in names:
        nm = alias.get(nm, nm) if isinstance(nm, str) else nm
        if nm not in valid:
            close = difflib.get_close_matches(str(nm), valid, n=3)
            raise ValueError(f"unknown input {nm!r}; inputs: {valid[:6]}"
                             + (f"; close: {close}" if close else ""))
        out.append(nm)
    if not out:
        raise ValueError("no inputs requested")
    return out


def _modal_basis(model, cache: dict, speed, D, E, key):
    """Modal decomposition at ``speed`` and the modal input matrices (cached in ``cache``)."""
    vkey = None if not model.speed_dependent else float(speed)
    if vkey not in cache:
        if len(cache) > 8:
            cache.clear()
        cache[vkey] = (modal_decomposition(model.state_matrix(speed), model.n_dof), {})
    decomposition, inputs = cache[vkey]
    if key not in inputs:
        inputs[key] = modal_inputs(decomposition, model.mass_inverse(), D, E)
    return decomposition, inputs[key]


@limited_blas
def descriptor_response(E, A, B, C, D, s, warn_infinite: bool = True, chunk: int = 256
                        ) -> np.ndarray:
    """``C (s E - A)^-1 B + D`` at complex points ``s``: one batched LAPACK solve per chunk.

    Parameters
    ----------
    E, A, B, C, D : numpy.ndarray
        Descriptor matrices (``E`` may be singular: algebraic states).
    s : array_like
        Complex points (``1j * omega``), 1-D.
    warn_infinite : bool
        Warn (``RuntimeWarning``) where ``s E - A`` is singular; the response is inf there.
    chunk : int
        Points per batched solve.

    Returns
    -------
    numpy.ndarray
        Complex ``(n_outputs, n_inputs, n_points)``.
    """
    E, A, B, C, D = (np.asarray(x, dtype=float) for x in (E, A, B, C, D))
    s = np.atleast_1d(np.asarray(s, dtype=complex))
    out = np.empty((C.shape[0], B.shape[1], s.size), dtype=complex)
    for k in range(0, s.size, chunk):
        z = s[k:k + chunk]
        Z = z[:, None, None] * E - A
        rhs = np.broadcast_to(B, (z.size, *B.shape))
        try:
            X = np.linalg.solve(Z, rhs)
            out[:, :, k:k + chunk] = np.moveaxis(C @ X, 0, -1) + D[:, :, None]
        except np.linalg.LinAlgError:  # a point on a pole: one at a time, inf there
            for i, zi in enumerate(z):
                try:
                    out[:, :, k + i] = C @ np.linalg.solve(Z[i], B) + D
                except np.linalg.LinAlgError:
                    if warn_infinite:
                        import warnings

                        warnings.warn(f"singular (s E - A) at s = {zi:.6g}: a pole; response "
                                      "is inf", RuntimeWarning, stacklevel=3)
                    out[:, :, k + i] = np.inf
    return out


def state_space_response(A, B, C, D, omega: np.ndarray, E=None, chunk: int = 256) -> np.ndarray:
    """``C (j w E - A)^-1 B + D`` of a state-space (or descriptor) model for all ``omega``.

    Parameters
    ----------
    A, B, C, D : numpy.ndarray
        State-space matrices.
    omega : numpy.ndarray
        rad/s.
    E : numpy.ndarray, optional
        Descriptor matrix (default the identity).
    chunk : int
        Frequencies per batched LAPACK solve.

    Returns
    -------
    numpy.ndarray
        Complex ``(n_outputs, n_inputs, n_omega)``.
    """
    A = np.asarray(A, dtype=float)
    Em = np.eye(A.shape[0]) if E is None else E
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    return descriptor_response(Em, A, B, C, D, 1j * omega, chunk=chunk)


def first_order_response(sys, omega: np.ndarray, inputs, name: str):
    """Frequency response of an exported system, as a named FRD (any first-order model).

    Parameters
    ----------
    sys : control.StateSpace
        The export at one speed.
    omega : numpy.ndarray
        Checked angular frequencies (rad/s).
    inputs : str or sequence of str or None
        Input names (signal or dotted form); None for all.
    name : str
        Name of the result.

    Returns
    -------
    control.FrequencyResponseData
        Outputs of ``sys``, the requested inputs, frequencies ``omega`` (rad/s); marked
        ``stable`` and ``spectral_abscissa`` (module docstring).
    """
    import control

    labels = list(sys.input_labels)
    if inputs is None:
        cols = list(range(len(labels)))
        if not cols:
            raise ValueError("frequency_response: the model has no inputs")
    else:
        names = [inputs] if isinstance(inputs, str) else list(inputs)
        if not names:
            raise ValueError("no inputs requested")
        # python-control names carry no dots: a dotted articss name is matched in signal form
        cols = [labels.index(resolve_label(signal_name(nm), labels, "input")) for nm in names]
    H = state_space_response(sys.A, np.asarray(sys.B)[:, cols], sys.C,
                             np.asarray(sys.D)[:, cols], omega)
    frd = control.FrequencyResponseData(H, omega, inputs=[labels[j] for j in cols],
                                        outputs=list(sys.output_labels), name=name)
    return _mark_stability(frd, _eigenvalues(sys.A), f"frequency_response of {name}")



def _controller_response(controller, omega: np.ndarray) -> np.ndarray:
    """``(n_out, n_in, n_omega)`` response of a controller on ``omega`` (rad/s)."""
    import control

    if isinstance(controller, control.FrequencyResponseData):
        w = np.asarray(controller.omega, dtype=float)
        if w.shape != omega.shape or not np.allclose(w, omega, rtol=1e-12, atol=0.0):
            raise ValueError("feedback_frd: a controller given as an FRD must have the plant's "
                             "frequencies (omega)")
        return np.asarray(controller.frdata, dtype=complex).reshape(
            controller.noutputs, controller.ninputs, omega.size)
    if not isinstance(controller, control.LTI):
        raise ValueError("feedback_frd: the controller must be a control.LTI with named inputs "
                         f"and outputs (StateSpace, TransferFunction, FRD), got "
                         f"{type(controller).__name__}")
    if controller.isdtime(strict=True):
        raise ValueError("feedback_frd: the controller must be continuous-time")
    H = controller(1j * omega, squeeze=False)
    return np.asarray(H, dtype=complex).reshape(controller.noutputs, controller.ninputs,
                                                omega.size)


@limited_blas
def feedback_frd(plant, controller, inputs=None, outputs=None, name: str | None = None):
    """Close a loop on a frequency response by signal names (exact delays in a loop).

    ``control.interconnect`` refuses a ``FrequencyResponseData``; this is its
    frequency-domain counterpart for one plant and one controller, connected the same way:
    every controller input is the plant output of the same name, every controller output
    is added to the plant input of the same name, and signs are in the controller
    (``u = K y``: give ``-k`` for negative feedback, as with ``interconnect``). At each
    frequency ``y = (I - P_d K S_m)^-1 P_e e``: ``P_e`` the plant's columns of the external
    inputs, ``P_d`` those of the driven inputs, ``S_m`` the measured outputs. For a plant from
    ``model.frequency_response`` (exact delays) this is the loop with exact delays; on the
    Padé response it equals ``control.interconnect`` of the Padé export to round-off.

    Parameters
    ----------
    plant : control.FrequencyResponseData
        Open loop, named inputs and outputs (e.g. ``model.frequency_response(V, omega=w,
        outputs=[...], inputs=["track_alignment", "truck2_yaw_actuator"])``).
    controller : control.LTI
        ``StateSpace``, ``TransferFunction`` (evaluated at ``j omega``) or an FRD on the
        plant's frequencies; inputs named after plant outputs, outputs after plant inputs.
    inputs : str or sequence of str, optional
        External inputs, plant input names (a driven one adds to the controller's output).
        Default: the plant inputs the controller does not drive.
    outputs : str or sequence of str, optional
        Outputs of the loop: plant outputs and/or controller outputs. Default: the plant's
        outputs.
    name : str, optional
        Name of the result (default ``<plant>_loop``).

    Returns
    -------
    control.FrequencyResponseData
        Named inputs and outputs, the plant's frequencies (rad/s).

    Raises
    ------
    ValueError
        Unknown or missing signal names, a controller of another kind, other frequencies,
        or a loop that is singular at some frequency.

    See Also
    --------
    control.interconnect, control.feedback
    """
    import control

    if not isinstance(plant, control.FrequencyResponseData):
        raise ValueError("feedback_frd: plant must be a control.FrequencyResponseData (for a "
                         "StateSpace use control.interconnect)")
    omega = np.asarray(plant.omega, dtype=float)
    p_in, p_out = list(plant.input_labels), list(plant.output_labels)
    k_in, k_out = list(controller.input_labels), list(controller.output_labels)
    for sig, pool, what in ((k_in, p_out, "controller input"), (k_out, p_in,
                                                                  "controller output")):
        missing = [s for s in sig if s not in pool]
        if missing:
            raise ValueError(f"feedback_frd: {what}s {missing} are not plant "
                             f"{'outputs' if pool is p_out else 'inputs'} ({pool[:6]})")
    ext = [s for s in p_in if s not in k_out] if inputs is None else (
        [inputs] if isinstance(inputs, str) else list(inputs))
    bad = [s for s in ext if s not in p_in]
    if bad or not ext:
        raise ValueError(f"feedback_frd: inputs {bad or ext} must be plant inputs ({p_in[:6]})")
    outs = p_out if outputs is None else ([outputs] if isinstance(outputs, str)
                                          else list(outputs))
    bad = [s for s in outs if s not in p_out and s not in k_out]
    if bad or not outs:
        raise ValueError(f"feedback_frd: outputs {bad or outs} must be plant or controller "
                         "outputs")
    P = np.moveaxis(np.asarray(plant.frdata, dtype=complex).reshape(
        len(p_out), len(p_in), omega.size), -1, 0)  # (nw, ny, nu)
    Kw = np.moveaxis(_controller_response(controller, omega), -1, 0)  # (nw, nd, nm)
    Pe = P[:, :, [p_in.index(s) for s in ext]]
    Pd = P[:, :, [p_in.index(s) for s in k_out]]
    Sm = np.zeros((len(k_in), len(p_out)))
    Sm[np.arange(len(k_in)), [p_out.index(s) for s in k_in]] = 1.0
    KS = Kw @ Sm  # (nw, nd, ny): u_d = K S_m y
    L = np.eye(len(p_out))[None] - Pd @ KS
    try:
        Y = np.linalg.solve(L, Pe)  # (nw, ny, ne)
    except np.linalg.LinAlgError:
        raise ValueError("feedback_frd: I - P K is singular at some frequency (the loop has a "
                         "pole on the imaginary axis there)") from None
    U = KS @ Y  # controller outputs (nw, nd, ne), as interconnect's "K.<output>"
    rows = [Y[:, p_out.index(s)] if s in p_out else U[:, k_out.index(s)] for s in outs]
    H = np.moveaxis(np.stack(rows, axis=1), 0, -1)  # (n_out, ne, nw)
    return control.FrequencyResponseData(H, omega, inputs=ext, outputs=outs,
                                         name=name or f"{plant.name}_loop")
