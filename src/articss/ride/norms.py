"""H2 norms and output variances: the one H2 path of articss (ride, design and response).

For a stable, strictly proper system driven by unit-intensity white noise, the variance of
every output is ``diag(C W C^T)`` with the controllability Gramian ``W`` (``A W + W A^T +
B B^T = 0``, one Bartels-Stewart solve, :func:`scipy.linalg.solve_continuous_lyapunov`), and
the H2 norm is the square root of their sum. ``control.norm(sys, 2)`` gives the same number
but returns ``inf`` with only a warning for a direct feedthrough or a pole on the imaginary
axis (e.g. an FRA track filter's pole at s = 0); these functions raise instead.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from ..parallel import limited_blas

__all__ = ["NormError", "output_variances", "h2_norm"]


class NormError(ValueError):
    """An H2 norm is infinite (feedthrough, pole on or right of the axis) or not finite."""


@limited_blas
def output_variances(sys, what: str = "system", error: type[Exception] = NormError
                     ) -> np.ndarray:
    """Variance of every output for unit-intensity white-noise inputs (one Lyapunov solve).

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system (or anything with ``A, B, C, D``).
    what : str
        Name used in error messages.
    error : type
        Exception class raised (a ``ValueError`` subclass; :class:`NormError` by default).

    Returns
    -------
    numpy.ndarray
        Output variances (output units² per unit noise intensity); their sum is the squared
        H2 norm.

    Raises
    ------
    NormError
        Direct feedthrough, a pole on or right of the imaginary axis, or a non-finite result.

    See Also
    --------
    control.norm, control.gram, scipy.linalg.solve_continuous_lyapunov
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (sys.A, sys.B, sys.C, sys.D))
    if np.any(D != 0):
        raise error(f"{what}: direct feedthrough D != 0, the H2 norm is infinite "
                    "(filter the output, e.g. with an ISO weighting)")
    n = np.asarray(sys.A).shape[0] if np.ndim(sys.A) else 0
    if n == 0:
        return np.zeros(C.shape[0])
    poles = np.linalg.eigvals(A)
    if poles.real.max() >= -1e-9 * max(1.0, np.abs(poles).max()):
        raise error(f"{what}: pole at Re = {poles.real.max():.3g} 1/s (unstable or on the "
                    "imaginary axis, e.g. an FRA spectrum's pole at s = 0): H2 norm is "
                    "infinite")
    W = sla.solve_continuous_lyapunov(A, -B @ B.T)
    var = np.einsum("ij,jk,ik->i", C, W, C)
    if not np.all(np.isfinite(var)):
        raise error(f"{what}: H2 norm is not finite")
    return np.maximum(var, 0.0)


@limited_blas
def h2_norm(sys, what: str = "system", error: type[Exception] = NormError) -> float:
    """H2 norm ``sqrt(sum of output variances)``, raising where python-control returns inf.

    Parameters
    ----------
    sys : control.StateSpace
        Continuous-time system.
    what : str
        Name used in error messages.
    error : type
        Exception class raised.

    Returns
    -------
    float
        Output units per unit-intensity white noise.

    See Also
    --------
    control.norm
    """
    return float(np.sqrt(np.sum(output_variances(sys, what, error))))
