"""Creep-force laws for large creepage: Kalker linear, Shen-Hedrick-Elkins and Polach.

One call shape for all laws, vectorised over contacts (every argument broadcasts)::

    creep_forces(xi, eta, phi_per_m, normal_force_n=N, a_mm=a, b_mm=b, mu=0.3, law="she")

Sign convention (the report's eq. 2-3 and Kalker's): ``Fx``, ``Fy``, ``Mz`` act on the wheel,
opposite to the creepage. At small creepage every law gives Kalker's linear law
``Fx = -f33 xi``, ``Fy = -f11 eta - f12 phi``, ``Mz = f12 eta - f22 phi`` (Polach's reduced
parameter sets on purpose less, by ``(k_A + k_S)/2``). ``xi`` is the longitudinal creepage
(-), ``eta`` the lateral (-), ``phi_per_m`` the spin creepage (1/m).

* ``"linear"``: Kalker's linear theory, unbounded: the small-creepage reference.
* ``"she"``: Shen, Hedrick & Elkins (1983): the linear resultant ``F`` is saturated with
  Johnson and Vermeulen's cubic, ``mu N (beta - beta^2/3 + beta^3/27)`` for
  ``beta = F/(mu N) < 3`` and ``mu N`` beyond, keeping the linear force direction; ``Mz`` is
  reduced by the same factor (an articss choice; the method is defined for the forces).
* ``"polach"``: Polach's method (1999, 2000) with the extension of Polach (2005): reduction
  factors ``k_A``, ``k_S`` and friction falling with the slip velocity
  ``mu = mu0 ((1 - A) exp(-B w) + A)``. Polach gives no spin moment: ``Mz`` is the
  ``"she"`` moment.

Modelling decisions, sources and measured differences to FASTSIM: ``docs/creep.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import warn_if_kmh
from .kalker import (
    DEFAULT_POISSON,
    DEFAULT_SHEAR_MODULUS_PA,
    KalkerCoefficients,
    check_finite,
    check_positive,
    kalker_coefficients,
    semi_axis_m,
)

__all__ = ["CreepForces", "PolachParameters", "POLACH_DRY", "POLACH_WET", "LAWS",
           "creep_forces", "creep_kernel", "polach_friction"]

#: The laws :func:`creep_forces` knows.
LAWS = ("linear", "she", "polach")


@dataclass(frozen=True)
class CreepForces:
    """Creep forces and spin moment on the wheel (SI); unpacks as ``fx, fy, mz = result``.

    Attributes
    ----------
    fx_n : float or numpy.ndarray
        Longitudinal creep force on the wheel (N), opposite to the longitudinal creepage.
    fy_n : float or numpy.ndarray
        Lateral creep force on the wheel (N).
    mz_nm : float or numpy.ndarray
        Spin moment on the wheel about the contact normal (N m).
    law : str
        The law or method that gave them (``"linear"``, ``"she"``, ``"polach"``,
        ``"fastsim"``).
    """

    fx_n: float | np.ndarray
    fy_n: float | np.ndarray
    mz_nm: float | np.ndarray
    law: str

    def __iter__(self):
        return iter((self.fx_n, self.fy_n, self.mz_nm))


@dataclass(frozen=True)
class PolachParameters:
    """Parameters of Polach's method (Polach 2005, Wear 258, 992-1000).

    The defaults (``k_A = k_S = 1``, constant friction) are Polach's original method (1999,
    2000), which tends to Kalker's linear law at small creepage and is what articss checks
    against FASTSIM. :data:`POLACH_DRY` and :data:`POLACH_WET` are Polach's sets fitted to
    locomotive measurements.

    Attributes
    ----------
    k_a : float
        Reduction factor in the area of adhesion, ``0 < k_S <= k_A <= 1``.
    k_s : float
        Reduction factor in the area of slip. The initial slope is Kalker's times
        ``(k_A + k_S)/2``.
    friction_ratio : float
        ``A = mu_inf / mu0``, the friction at infinite slip velocity over the static one
        (``1`` for constant friction).
    decay_s_per_m : float
        ``B`` (s/m), the exponential decrease of friction with the slip velocity.
    source : str
        Where the values come from.
    """

    k_a: float = 1.0
    k_s: float = 1.0
    friction_ratio: float = 1.0
    decay_s_per_m: float = 0.0
    source: str = "Polach 1999/2000: no reduction, constant friction"

    def __post_init__(self):
        for name in ("k_a", "k_s", "friction_ratio"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 < v <= 1):
                raise ValueError(f"PolachParameters.{name} must be within (0, 1], got {v!r}")
        if self.k_s > self.k_a:
            raise ValueError(f"PolachParameters: k_s = {self.k_s} > k_a = {self.k_a}; "
                             "Polach's method needs k_s <= k_a")
        b = self.decay_s_per_m
        if not (isinstance(b, (int, float)) and math.isfinite(b) and b >= 0):
            raise ValueError(f"PolachParameters.decay_s_per_m must be finite and >= 0, got {b!r}")

    @property
    def falling(self) -> bool:
        """True when friction depends on the slip velocity (a speed is then needed).

        Returns
        -------
        bool
        """
        return self.friction_ratio < 1 and self.decay_s_per_m > 0


#: Polach (2005)'s parameters for dry rail, fitted to locomotive measurements; use with
#: ``mu = 0.55`` (his mu0). The values are those quoted from the paper's table of parameters
#: (k_A 1.00, k_S 0.40, A 0.40, B 0.60 s/m); articss could not check them against the paper
#: itself (docs/creep.md).
POLACH_DRY = PolachParameters(k_a=1.0, k_s=0.4, friction_ratio=0.4, decay_s_per_m=0.6,
                              source="Polach 2005, Wear 258, 992-1000: dry, with mu0 = 0.55 "
                                     "(quoted values, not checked against the paper)")
#: Polach (2005)'s parameters for wet rail; use with ``mu = 0.30``. Same caveat.
POLACH_WET = PolachParameters(k_a=0.3, k_s=0.1, friction_ratio=0.4, decay_s_per_m=0.2,
                              source="Polach 2005, Wear 258, 992-1000: wet, with mu0 = 0.30 "
                                     "(quoted values, not checked against the paper)")


def polach_friction(mu0, slip_velocity_m_s, params: PolachParameters = POLACH_DRY):
    """Polach's friction coefficient falling with the slip velocity.

    ``mu = mu0 ((1 - A) exp(-B w) + A)``, ``A = params.friction_ratio``,
    ``B = params.decay_s_per_m``, ``w`` the magnitude of the slip velocity (Polach 2005).

    Parameters
    ----------
    mu0 : float or array_like
        Friction coefficient at zero slip velocity (-).
    slip_velocity_m_s : float or array_like
        Magnitude of the slip velocity ``w`` (m/s), creepage times speed.
    params : PolachParameters
        ``A`` and ``B``.

    Returns
    -------
    float or numpy.ndarray
        The friction coefficient (-).

    See Also
    --------
    creep_forces : uses it with ``law="polach"``.
    """
    mu0 = check_positive(mu0, "mu")
    w = check_finite(slip_velocity_m_s, "slip_velocity_m_s")
    if np.any(w < 0):
        raise ValueError("slip_velocity_m_s must be >= 0 (a magnitude)")
    a = params.friction_ratio
    out = mu0 * ((1 - a) * np.exp(-params.decay_s_per_m * w) + a)
    return float(out) if np.ndim(out) == 0 else out


def creep_forces(xi, eta, phi_per_m, *, normal_force_n, a_mm, b_mm, mu, law="polach",
                 poisson=DEFAULT_POISSON, shear_modulus_pa=DEFAULT_SHEAR_MODULUS_PA,
                 speed_m_s=None, polach: PolachParameters | None = None,
                 kalker: KalkerCoefficients | None = None) -> CreepForces:
    """Creep forces and spin moment on the wheel from a creep-force law (vectorised).

    Parameters
    ----------
    xi : float or array_like
        Longitudinal creepage (-).
    eta : float or array_like
        Lateral creepage (-).
    phi_per_m : float or array_like
        Spin creepage (1/m).
    normal_force_n : float or array_like
        Normal force on the contact (N), > 0.
    a_mm : float or array_like
        Semi-axis of the contact ellipse in the rolling direction (mm).
    b_mm : float or array_like
        Lateral semi-axis (mm); ``a/b`` within Kalker's table, ``[0.1, 10]``.
    mu : float or array_like
        Friction coefficient (-), > 0; Polach's ``mu0`` (static) with a falling law.
    law : {"polach", "she", "linear"}
        Creep-force law (module docstring).
    poisson : float
        Poisson's ratio (-) for Kalker's coefficients.
    shear_modulus_pa : float
        Shear modulus (Pa).
    speed_m_s : float or array_like, optional
        Rolling speed (m/s); needed only by Polach's falling friction (slip velocity =
        creepage times speed).
    polach : PolachParameters, optional
        Polach's parameters; default :class:`PolachParameters()` (Polach's original method:
        no reduction, constant friction). Ignored by the other laws.
    kalker : KalkerCoefficients, optional
        Kalker's coefficients of these ellipses' ``a/b`` and ``poisson``, when the caller
        has them (repeated calls on the same contacts); default computed here.

    Returns
    -------
    CreepForces
        ``fx_n``, ``fy_n`` (N) and ``mz_nm`` (N m), broadcast shape of the inputs.

    See Also
    --------
    articss.contact.fastsim : Kalker's simplified theory, the reference of the laws.
    creep_coefficients : the linear coefficients f11, f12, f22, f33.
    """
    if law not in LAWS:
        raise ValueError(f"law must be one of {LAWS}, got {law!r}")
    if polach is not None and not isinstance(polach, PolachParameters):
        raise ValueError(f"polach must be a PolachParameters, got {type(polach).__name__}")
    params = PolachParameters() if polach is None else polach
    inputs = broadcast_inputs(xi, eta, phi_per_m, normal_force_n, a_mm, b_mm, mu)
    sx, sy, phi, n, a, b, mu0 = inputs
    g_mod = float(check_positive(shear_modulus_pa, "shear_modulus_pa"))
    k = kalker_coefficients(a / b, poisson) if kalker is None else kalker
    speed = None
    if law == "polach" and params.falling:
        if speed_m_s is None:
            raise ValueError("speed_m_s is needed: Polach's friction falls with the slip "
                             "velocity (polach.friction_ratio < 1, decay_s_per_m > 0)")
        speed = check_finite(speed_m_s, "speed_m_s")
        if np.any(speed < 0):
            raise ValueError("speed_m_s must be >= 0")
        warn_if_kmh(speed, "creep_forces(speed_m_s)")
    return _result(*creep_kernel(law, sx, sy, phi, n, a, b, mu0, k, g_mod, params, speed), law)


def creep_kernel(law, xi, eta, phi_per_m, normal_force_n, a_m, b_m, mu, kalker, shear_modulus_pa,
                 polach, speed_m_s=None):
    """The creep-force laws of :func:`creep_forces` on checked inputs, SI (no checks).

    For callers that evaluate the laws many times with inputs they have checked once (the
    nonlinear consist's right-hand side): the same arithmetic as :func:`creep_forces`, with
    Kalker's coefficients given instead of interpolated.

    Parameters
    ----------
    law : {"linear", "she", "polach"}
        Creep-force law.
    xi, eta : numpy.ndarray
        Longitudinal and lateral creepage (-).
    phi_per_m : numpy.ndarray
        Spin creepage (1/m).
    normal_force_n : numpy.ndarray
        Normal force (N), > 0.
    a_m, b_m : numpy.ndarray
        Semi-axes of the contact ellipse (m), rolling direction and lateral.
    mu : float or numpy.ndarray
        Friction coefficient (Polach's ``mu0`` with a falling law), > 0.
    kalker : KalkerCoefficients
        Kalker's coefficients at ``a_m / b_m`` (:func:`kalker_coefficients`).
    shear_modulus_pa : float
        Shear modulus (Pa).
    polach : PolachParameters
        Polach's parameters (used by ``"polach"`` only).
    speed_m_s : float or numpy.ndarray, optional
        Rolling speed (m/s) for Polach's falling friction; None for constant friction.

    Returns
    -------
    tuple of numpy.ndarray
        ``(fx, fy, mz)`` on the wheel (N, N, N m).

    See Also
    --------
    creep_forces : the checked call.
    """
    k, g_mod = kalker, shear_modulus_pa
    sx, sy, phi, n, a, b, mu0 = xi, eta, phi_per_m, normal_force_n, a_m, b_m, mu
    c = np.sqrt(a * b)
    gc2 = g_mod * (c * c)
    gc3 = gc2 * c
    lin_x = -gc2 * k.c11 * sx
    lin_y = -gc2 * k.c22 * sy - gc3 * k.c23 * phi
    lin_mz = gc3 * (k.c23 * sy - c * k.c33 * phi)
    if law == "linear":
        return lin_x, lin_y, lin_mz
    ratio = _she_ratio(np.hypot(lin_x, lin_y) / (mu0 * n))
    if law == "she":
        return ratio * lin_x, ratio * lin_y, ratio * lin_mz
    speed = speed_m_s if polach.falling else None
    fx, fy = _polach(sx, sy, phi, n, a, b, mu0, k, g_mod, polach, speed)
    return fx, fy, ratio * lin_mz


def _she_ratio(beta):
    """``F_saturated / F_linear`` of Johnson-Vermeulen's cubic, 1 at ``beta = 0``."""
    beta = np.asarray(beta, dtype=float)
    cubic = 1 - beta / 3 + beta**2 / 27
    return np.where(beta < 3, cubic, 1.0 / np.maximum(beta, 3.0))   # never divides by 0


def _polach(sx, sy, phi, n, a, b, mu0, k, g_mod, params, speed):
    """Polach's longitudinal and lateral force on the wheel (N), the signs of eq. 2-3."""
    # the spin adds to the lateral creepage at the edge of the ellipse only when it increases
    # it (Polach 1999): s_yC = s_y + phi a if |s_y + phi a| > |s_y|, else s_y
    edge = sy + phi * a
    sy_c = np.where(np.abs(edge) > np.abs(sy), edge, sy)
    s_c = np.hypot(sx, sy_c)
    s = np.hypot(sx, sy)
    mu = mu0 if speed is None else mu0 * ((1 - params.friction_ratio)
                                          * np.exp(-params.decay_s_per_m * s_c * speed)
                                          + params.friction_ratio)
    safe_s = np.where(s > 0, s, 1.0)
    c_j = np.where(s > 0, np.hypot(k.c11 * sx / safe_s, k.c22 * sy / safe_s), 0.0)
    eps = math.pi * g_mod * a * b * c_j * s_c / (4 * n * mu)
    ka, ks = params.k_a, params.k_s
    force = 2 * n * mu / math.pi * (ka * eps / (1 + (ka * eps) ** 2) + np.arctan(ks * eps))
    kk = 1 + 6.3 * (1 - np.exp(-a / b))
    eps_m = 8 / 3 * g_mod * b * np.sqrt(a * b) * k.c23 * np.abs(sy_c) / (kk * n * mu)
    e2 = eps_m * eps_m
    delta = (e2 - 1) / (e2 + 1)
    d2 = delta * delta
    root = np.sqrt(np.maximum(1 - d2, 0.0))
    k_m = np.abs(eps_m) * (d2 * delta / 3 - d2 / 2 + 1 / 6) - root * root * root / 3
    safe_c = np.where(s_c > 0, s_c, 1.0)
    # Polach's spin force, positive with phi in his sign (the creepage's); K_M < 0
    f_spin = np.where(s_c > 0, -9 / 16 * a * n * mu * k_m * kk * phi / safe_c, 0.0)
    fx = np.where(s_c > 0, -force * sx / safe_c, 0.0)
    fy = np.where(s_c > 0, -force * sy / safe_c, 0.0) - f_spin
    return fx, fy


def _result(fx, fy, mz, law) -> CreepForces:
    if np.ndim(fx) == 0:
        return CreepForces(float(fx), float(fy), float(mz), law)
    return CreepForces(np.asarray(fx), np.asarray(fy), np.asarray(mz), law)


def broadcast_inputs(xi, eta, phi_per_m, normal_force_n, a_mm, b_mm, mu):
    """Checked, broadcast inputs of a creep-force call, in SI (semi-axes in m).

    Parameters
    ----------
    xi, eta : float or array_like
        Longitudinal and lateral creepage (-), finite.
    phi_per_m : float or array_like
        Spin creepage (1/m), finite.
    normal_force_n : float or array_like
        Normal force (N), > 0.
    a_mm, b_mm : float or array_like
        Semi-axes (mm), > 0.
    mu : float or array_like
        Friction coefficient (-), > 0.

    Returns
    -------
    tuple of numpy.ndarray
        ``(xi, eta, phi, N, a_m, b_m, mu)`` of one broadcast shape.
    """
    arrays = (check_finite(xi, "xi"), check_finite(eta, "eta"),
              check_finite(phi_per_m, "phi_per_m"),
              check_positive(normal_force_n, "normal_force_n"), semi_axis_m(a_mm, "a_mm"),
              semi_axis_m(b_mm, "b_mm"), check_positive(mu, "mu"))
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(str(np.shape(x)) for x in arrays)
        raise ValueError(f"creep inputs do not broadcast together: shapes {shapes}") from None
