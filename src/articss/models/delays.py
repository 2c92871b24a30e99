"""Pure time delays: Padé approximants in state space, per-gap cascades, exact responses.

A train's wheelsets all see the same track, each later than the one ahead. In the frequency
domain the delay is exact (``exp(-j omega tau)``, :func:`delay_frequency_response`); a
``control.StateSpace`` needs a rational approximation. Two rules keep it accurate:

* **Realise each Padé block directly in state space** as a cascade of first- and second-order
  *all-pass* sections in balanced (lossless) form. ``control.pade`` returns polynomial
  coefficients which overflow/underflow at high order (they span ``tau**order``); the section
  cascade only needs the roots of the normalised Padé polynomial, so it is stable and
  well-conditioned, and its magnitude is exactly 1 at every frequency whatever the order.
* **Approximate each gap between consecutive wheelsets, not each absolute delay.** A Padé
  approximant of order ``m`` follows the phase of ``exp(-j omega tau)`` up to about
  ``omega tau ~ m`` (see :func:`pade_phase_limit`); the gaps of a trainset are at most
  ``(s_f + s_r - d_f - d_r)/V`` (0.23 s at 300 km/h) while the absolute delay of the last
  wheelset of a ten-car set is 2.6 s. A cascade ``u_k = P(tau_k) u_{k-1}`` keeps every block in
  its valid range, and the errors of the blocks in a chain add up only linearly.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import control
import numpy as np

__all__ = [
    "pade_poles",
    "pade_ss",
    "delay_cascade",
    "delay_frequency_response",
    "pade_frequency_response",
    "pade_phase_limit",
    "pade_phase_error",
    "series_matrices",
]


def _check_order(order) -> int:
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)):
        raise ValueError(f"Padé order must be an integer >= 1, got {order!r}")
    if order < 1:
        raise ValueError(f"Padé order must be an integer >= 1, got {order}")
    return int(order)


def _check_tau(tau, name="tau") -> float:
    try:
        val = float(tau)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number (s), got {tau!r}") from None
    if not math.isfinite(val) or val < 0.0:
        raise ValueError(f"{name} must be finite and >= 0 s, got {tau!r}")
    return val


def pade_poles(order: int) -> np.ndarray:
    """Poles of the ``[order/order]`` Padé approximant of ``exp(-s)`` (unit delay).

    Parameters
    ----------
    order : int
        Approximation order ``m`` >= 1.

    Returns
    -------
    numpy.ndarray
        ``m`` complex poles (rad/s for a 1 s delay), all in the open left half-plane; divide
        by ``tau`` for a delay of ``tau`` seconds. The zeros are their mirror images ``-p``.
    """
    m = _check_order(order)
    # N(s) = sum_k c_k s^k, c_k = (2m-k)! m! / ((2m)! k! (m-k)!), in log form (no overflow).
    lg = math.lgamma
    logc = np.array([lg(2 * m - k + 1) + lg(m + 1) - lg(2 * m + 1) - lg(k + 1) - lg(m - k + 1)
                     for k in range(m + 1)])
    c = np.exp(logc - logc.max())
    roots = np.roots(c[::-1])  # np.roots wants the highest power first
    return roots[np.argsort(roots.imag)]


def _sections(order: int, tau: float):
    """Balanced all-pass sections ``(A, B, C, D)`` whose product is the Padé block."""
    poles = pade_poles(order) / tau
    secs = []
    real = poles[np.abs(poles.imag) <= 1e-9 * np.abs(poles)]
    upper = poles[poles.imag > 1e-9 * np.abs(poles)]
    for p in real:
        a = -p.real
        # (a - s)/(s + a) = -1 + 2a/(s + a); Gramians equal to 1 (balanced, lossless).
        r = math.sqrt(2 * a)
        secs.append((np.array([[-a]]), np.array([[r]]), np.array([[r]]), np.array([[-1.0]])))
    for p in upper:
        a1, a0 = -2.0 * p.real, abs(p) ** 2
        w, r = math.sqrt(a0), math.sqrt(2 * a1)
        # (s^2 - a1 s + a0)/(s^2 + a1 s + a0) = 1 - 2 a1 s/(s^2 + a1 s + a0); A + A^T = -B B^T
        # and C = -B^T: an orthogonal (balanced) realisation of an all-pass section.
        A = np.array([[-a1, -w], [w, 0.0]])
        secs.append((A, np.array([[r], [0.0]]), np.array([[-r, 0.0]]), np.array([[1.0]])))
    return secs


def series_matrices(first, second):
    """``second(first(u))`` for chainable ``(A, B, C, D)`` tuples (``second`` has one input).

    Parameters
    ----------
    first, second : tuple of numpy.ndarray
        ``(A, B, C, D)`` of the two blocks; ``first``'s output drives ``second``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(A, B, C, D)`` of the series connection, states of ``first`` first.
    """
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    n1, n2 = A1.shape[0], A2.shape[0]
    A = np.zeros((n1 + n2, n1 + n2))
    A[:n1, :n1] = A1
    A[n1:, :n1] = B2 @ C1
    A[n1:, n1:] = A2
    B = np.vstack([B1, B2 @ D1])
    C = np.hstack([D2 @ C1, C2])
    return A, B, C, D2 @ D1


def _block(tau: float, order: int):
    if tau == 0.0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    secs = _sections(order, tau)
    out = secs[0]
    for s in secs[1:]:
        out = series_matrices(out, s)
    return out


def pade_ss(tau: float, order: int, *, input_name: str = "u", output_name: str = "y"):
    """State-space Padé approximant of a pure delay ``exp(-s tau)``.

    Parameters
    ----------
    tau : float
        Delay (s), >= 0. ``tau = 0`` gives a static unit gain.
    order : int
        Order (number of states) >= 1.
    input_name, output_name : str
        Signal names.

    Returns
    -------
    control.StateSpace
        ``order`` states; an exact all-pass (``|P(j omega)| = 1``) whose phase follows
        ``-omega tau`` for ``omega tau`` below about :func:`pade_phase_limit`.

    Raises
    ------
    ValueError
        ``tau`` negative or not finite, or ``order`` not an integer >= 1.
    """
    tau = _check_tau(tau)
    order = _check_order(order)
    A, B, C, D = _block(tau, order)
    states = [f"pade{i}" for i in range(A.shape[0])]
    return control.ss(A, B, C, D, inputs=[input_name], outputs=[output_name], states=states)


def delay_cascade_matrices(gaps: Sequence[float], order: int):
    """Matrices ``(A, B, C, D)`` of :func:`delay_cascade` (one input, ``len(gaps)+1`` outputs).

    Parameters
    ----------
    gaps : sequence of float
        Delays between consecutive outputs (s), each >= 0.
    order : int
        Padé order per gap.

    Returns
    -------
    A, B, C, D : numpy.ndarray
    """
    order = _check_order(order)
    gaps = [_check_tau(g, "gap") for g in gaps]
    n_out = len(gaps) + 1
    blocks = [_block(g, order) for g in gaps]
    n = sum(b[0].shape[0] for b in blocks)
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    C = np.zeros((n_out, n))
    D = np.zeros((n_out, 1))
    # Output k as a row over [states, input]: y_0 = u, y_k = C_k x_k + D_k y_{k-1}.
    prev_c, prev_d = np.zeros((1, n)), np.ones((1, 1))
    D[0] = 1.0
    pos = 0
    for k, (Ak, Bk, Ck, Dk) in enumerate(blocks, start=1):
        nk = Ak.shape[0]
        sl = slice(pos, pos + nk)
        A[sl, sl] += Ak
        A[sl, :] += Bk @ prev_c  # block input is the previous output
        B[sl] += Bk @ prev_d
        row_c = Dk @ prev_c
        row_c[:, sl] += Ck
        row_d = Dk @ prev_d
        C[k], D[k] = row_c, row_d
        prev_c, prev_d = row_c, row_d
        pos += nk
    return A, B, C, D


def delay_cascade(gaps: Sequence[float], order: int, *, input_name: str = "u",
                  output_names: Sequence[str] | None = None):
    """Cascade of Padé blocks, one per gap: ``y_0 = u``, ``y_k = P(gaps[k-1]) y_{k-1}``.

    Output ``k`` approximates ``u(t - sum(gaps[:k]))``.

    Parameters
    ----------
    gaps : sequence of float
        Delays between consecutive outputs (s), each >= 0.
    order : int
        Padé order of every block (states per non-zero gap), >= 1.
    input_name : str
        Name of the input.
    output_names : sequence of str, optional
        ``len(gaps) + 1`` names; default ``y0, y1, ...``.

    Returns
    -------
    control.StateSpace
        One input, ``len(gaps) + 1`` outputs, ``order * (number of non-zero gaps)`` states.

    Raises
    ------
    ValueError
        A negative or non-finite gap, a bad order, or a wrong number of output names.
    """
    A, B, C, D = delay_cascade_matrices(gaps, order)
    n_out = C.shape[0]
    names = list(output_names) if output_names is not None else [f"y{k}" for k in range(n_out)]
    if len(names) != n_out:
        raise ValueError(f"need {n_out} output names, got {len(names)}")
    states = [f"pade{i}" for i in range(A.shape[0])]
    return control.ss(A, B, C, D, inputs=[input_name], outputs=names, states=states)


def delay_frequency_response(taus, omega) -> np.ndarray:
    """Exact frequency response ``exp(-j omega tau)`` of pure delays.

    Parameters
    ----------
    taus : array_like
        Delays (s), shape ``(n,)``.
    omega : array_like
        Angular frequencies (rad/s), shape ``(nf,)``.

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(n, nf)``.
    """
    taus = np.atleast_1d(np.asarray(taus, dtype=float))
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if not (np.all(np.isfinite(taus)) and np.all(np.isfinite(omega))):
        raise ValueError("delays and frequencies must be finite")
    return np.exp(-1j * np.outer(taus, omega))


def pade_frequency_response(tau: float, order: int, omega) -> np.ndarray:
    """Frequency response of the order-``order`` Padé block, evaluated from its poles.

    Parameters
    ----------
    tau : float
        Delay (s).
    order : int
        Padé order.
    omega : array_like
        Angular frequencies (rad/s).

    Returns
    -------
    numpy.ndarray
        Complex response, same shape as ``omega``.
    """
    tau = _check_tau(tau)
    omega = np.asarray(omega, dtype=float)
    if tau == 0.0:
        return np.ones_like(omega, dtype=complex)
    p = pade_poles(_check_order(order)) / tau
    s = 1j * omega[..., None]
    return np.prod((-s - p) / (s - p), axis=-1)


def pade_phase_error(tau: float, order: int, omega) -> np.ndarray:
    """Phase error (rad) of the order-``order`` Padé block against ``exp(-j omega tau)``.

    The block is all-pass (unit magnitude), so its whole error is this phase: positive, the
    block lags less than the delay, and growing like ``(omega tau)^(2 order + 1)``. The errors
    of a cascade's blocks add: the rear wheelset of a train sees the sum of every gap's.

    Parameters
    ----------
    tau : float
        Delay (s).
    order : int
        Padé order.
    omega : array_like
        Angular frequencies (rad/s).

    Returns
    -------
    numpy.ndarray
        ``angle(P(j omega) exp(j omega tau))``, same shape as ``omega`` (valid while below
        pi, i.e. well past any useful band).
    """
    omega = np.asarray(omega, dtype=float)
    return np.angle(pade_frequency_response(tau, order, omega) * np.exp(1j * omega * tau))


def pade_phase_limit(order: int, tol_rad: float = 0.1) -> float:
    """Largest ``omega*tau`` up to which the Padé phase error stays below ``tol_rad``.

    Parameters
    ----------
    order : int
        Padé order.
    tol_rad : float
        Phase tolerance (rad).

    Returns
    -------
    float
        ``(omega tau)_max`` (dimensionless); for a delay ``tau`` the approximation is valid
        below ``omega = (omega tau)_max / tau`` rad/s.
    """
    order = _check_order(order)
    x = np.linspace(1e-3, 4.0 * order + 10.0, 20000)
    err = np.abs(np.angle(pade_frequency_response(1.0, order, x) * np.exp(1j * x)))
    bad = np.nonzero(err > tol_rad)[0]
    return float(x[bad[0] - 1]) if bad.size else float(x[-1])
