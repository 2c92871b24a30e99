"""Kalker's FASTSIM (simplified theory of rolling contact), vectorised over contacts.

The reference the creep-force laws of :mod:`articss.contact.creep` are checked against.
Kalker's simplified theory replaces the elastic half-space by independent springs: the
tangential displacement is the traction times a flexibility ``L`` (Kalker 1973, 1982). In
steady rolling the traction then grows from the leading edge ``x = a(y)`` along each strip
with the rigid slip, until it reaches the traction bound ``mu p(x, y)`` and slides (Coulomb,
the traction's direction kept).

Choices, all stated in ``docs/creep.md`` with their measured effect:

* Flexibilities from the linear coefficients (Kalker 1982): ``L1 = 8a/(3 G C11)`` for the
  longitudinal creepage, ``L2 = 8a/(3 G C22)`` for the lateral, ``L3 = pi a sqrt(a/b) /
  (4 G C23)`` for the spin, so the linear limits of ``Fx(xi)``, ``Fy(eta)`` and ``Fy(phi)``
  are Kalker's by construction (up to the grid). Default ``flexibility="separate"`` (one L
  per creepage); ``"weighted"`` uses one ``L``, the creepage-weighted harmonic mean of the
  three (as Vollebregt's CONTACT combines them), which slides in the creepage's direction.
* Traction bound: ``pressure="parabolic"`` (default), the parabolic normal pressure
  ``2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)`` of the simplified theory, which FASTSIM uses for
  consistency; ``"elliptic"`` is Hertz's ``3N/(2 pi a b) sqrt(...)``. Either is scaled so that
  its discrete sum is exactly ``N`` (full sliding then gives exactly ``mu N``).
* Grid: ``ny`` strips of equal width across the ellipse, ``nx`` equal elements along each
  strip, tractions at element centres, rigid slip at interval midpoints (exact for the
  linear slip field, so the adhesion solution is exact at the centres).
"""

from __future__ import annotations

import math

import numpy as np

from .creep import CreepForces, broadcast_inputs
from .kalker import DEFAULT_POISSON, DEFAULT_SHEAR_MODULUS_PA, check_positive, kalker_coefficients

__all__ = ["fastsim", "FLEXIBILITIES", "PRESSURES"]

#: Flexibility choices of :func:`fastsim`.
FLEXIBILITIES = ("separate", "weighted")
#: Traction-bound (normal-pressure) choices of :func:`fastsim`.
PRESSURES = ("parabolic", "elliptic")


def fastsim(a_mm, b_mm, normal_force_n, xi, eta, phi_per_m, *, mu,
            shear_modulus_pa=DEFAULT_SHEAR_MODULUS_PA, poisson=DEFAULT_POISSON, grid=(40, 40),
            flexibility="separate", pressure="parabolic") -> CreepForces:
    """Creep forces and spin moment on the wheel by Kalker's FASTSIM, for many contacts.

    Every array argument broadcasts against the others; the grid is looped over, the
    contacts are not.

    Parameters
    ----------
    a_mm : float or array_like
        Semi-axis of the contact ellipse in the rolling direction (mm).
    b_mm : float or array_like
        Lateral semi-axis (mm); ``a/b`` within Kalker's table, ``[0.1, 10]``.
    normal_force_n : float or array_like
        Normal force (N), > 0.
    xi : float or array_like
        Longitudinal creepage (-).
    eta : float or array_like
        Lateral creepage (-).
    phi_per_m : float or array_like
        Spin creepage (1/m).
    mu : float or array_like
        Coulomb friction coefficient (-), constant over the contact, > 0.
    shear_modulus_pa : float
        Shear modulus ``G`` (Pa).
    poisson : float
        Poisson's ratio (-), for the Kalker coefficients that give the flexibilities.
    grid : tuple of int
        ``(nx, ny)``: elements along each strip (rolling direction) and strips across.
    flexibility : {"separate", "weighted"}
        One flexibility per creepage (``L1``, ``L2``, ``L3``), or one for all: their harmonic
        mean weighted by the squared creepages ``(xi^2 + eta^2 + s^2) / (xi^2/L1 + eta^2/L2 +
        s^2/L3)``, ``s = 3 pi a phi / 32`` (CONTACT's combination). "separate" reproduces the
        linear coefficients exactly but slides in the direction of ``(C11 xi, C22 eta)``
        rather than of the creepage; "weighted" slides in the creepage's direction.
    pressure : {"parabolic", "elliptic"}
        Normal pressure ``p`` of the traction bound ``mu p``: parabolic ``2N/(pi a b) (1 -
        x^2/a^2 - y^2/b^2)`` (the simplified theory's) or elliptic (Hertz's) ``3N/(2 pi a b)
        sqrt(1 - x^2/a^2 - y^2/b^2)``.

    Returns
    -------
    CreepForces
        ``fx_n``, ``fy_n`` (N), ``mz_nm`` (N m), on the wheel (signs of the report's eq. 2-3);
        the broadcast shape of the inputs.

    Notes
    -----
    Traction bound: at every element the tangential traction is at most ``mu p(x, y)``; where
    the adhesion traction would exceed it, it slides at ``mu p`` in its own direction. The
    discrete ``p`` is scaled to sum to ``N`` exactly, so ``|(Fx, Fy)| <= mu N`` for any
    creepage, with equality at full sliding without spin (with spin the sliding directions
    vary over the ellipse and the resultant stays below ``mu N``). Small creepage gives
    Kalker's linear forces up to the strip quadrature, ``+1/(2 ny^2)`` for ``xi`` and ``eta``
    (3.1e-4 at the default grid).

    See Also
    --------
    articss.contact.creep_forces : the saturation laws checked against it.
    articss.contact.kalker_coefficients : the coefficients behind the flexibilities.
    """
    if flexibility not in FLEXIBILITIES:
        raise ValueError(f"flexibility must be one of {FLEXIBILITIES}, got {flexibility!r}")
    if pressure not in PRESSURES:
        raise ValueError(f"pressure must be one of {PRESSURES}, got {pressure!r}")
    nx, ny = _grid(grid)
    sx, sy, phi, n, a, b, mu_ = broadcast_inputs(xi, eta, phi_per_m, normal_force_n, a_mm,
                                                 b_mm, mu)
    shape = sx.shape
    g_mod = float(check_positive(shear_modulus_pa, "shear_modulus_pa"))
    k = kalker_coefficients(a / b, poisson)
    # contacts along axis 0, strips along axis 1
    sx, sy, phi, n, a, b, mu_ = (np.reshape(v, (-1, 1)) for v in (sx, sy, phi, n, a, b, mu_))
    c11, c22, c23 = (np.reshape(v, (-1, 1)) for v in (k.c11, k.c22, k.c23))
    l1 = 8 * a / (3 * g_mod * c11)
    l2 = 8 * a / (3 * g_mod * c22)
    l3 = math.pi * a * np.sqrt(a / b) / (4 * g_mod * c23)
    if flexibility == "weighted":
        # one flexibility for all creepages: the mean of L1, L2, L3 weighted by the squared
        # creepages, harmonic (Vollebregt's CONTACT, "Modified Fastsim"); the spin is made
        # a creepage by the length (pi a^2/4)/(8a/3) = 3 pi a/32 of the flexibility ratios
        ws = (phi * 3 * math.pi * a / 32) ** 2
        num = sx**2 + sy**2 + ws
        den = sx**2 / l1 + sy**2 / l2 + ws / l3
        l_w = np.where(num > 0, num / np.where(den > 0, den, 1.0), l1)
        l1 = l2 = l3 = l_w

    eta_y = -1 + (2 * np.arange(ny) + 1) / ny  # strip centres, y / b
    y = b * eta_y[None, :]
    dy = 2 * b / ny
    half = a * np.sqrt(1 - eta_y[None, :] ** 2)  # a(y): leading edge at +a(y)
    dx = 2 * half / nx
    area = dx * dy
    # the discrete pressure sums to N exactly, so that full sliding gives exactly mu N
    u = (np.arange(nx) + 0.5) / nx * 2 - 1  # element centres along a strip, x / a(y)
    depth = (1 - eta_y[:, None] ** 2) * (1 - u[None, :] ** 2)  # 1 - x^2/a^2 - y^2/b^2
    shape_p = depth if pressure == "parabolic" else np.sqrt(depth)
    width = np.sqrt(1 - eta_y**2)[:, None]
    total = (shape_p * width * (2 / nx) * (2 / ny)).sum()  # its integral, in units of a b
    bound_scale = mu_ * n / (a * b * total)  # times shape_p gives mu p (Pa)

    # rigid slip over the flexibility times the element length; w_y = eta/L2 + phi x/L3
    wx_dx = (sx / l1 - phi * y / l3) * dx
    wy0_dx = sy / l2 * dx
    wy1_dx = phi / l3 * half * dx  # times x / a(y)
    px = np.zeros(np.broadcast(wx_dx, wy0_dx).shape)
    py = np.zeros_like(px)
    # the area of an element is constant along a strip: sum the tractions first
    sum_px, sum_py, sum_upy = np.zeros_like(px), np.zeros_like(px), np.zeros_like(px)
    mag = np.empty_like(px)
    for i in range(nx):
        u_i = 1 - (2 * i + 1) / nx  # x / a(y) of the element centre
        frac = 0.5 if i == 0 else 1.0  # from the leading edge, half an element first
        u_mid = u_i + frac / nx  # the slip is linear in x: its midpoint integrates exactly
        # traction on the wheel opposes the rigid slip: p(x) = -(1/L) int_x^a(y) w dx'
        px -= frac * wx_dx
        py -= frac * (wy0_dx + wy1_dx * u_mid)
        bound = bound_scale * shape_p[:, nx - 1 - i]
        np.hypot(px, py, out=mag)
        # Coulomb: beyond the bound the traction keeps its direction at magnitude mu p
        with np.errstate(divide="ignore", over="ignore"):  # mag = 0 gives inf, then 1
            ratio = np.minimum(bound / mag, 1.0)
        px *= ratio
        py *= ratio
        sum_px += px
        sum_py += py
        sum_upy += u_i * py
    fx = (sum_px * area).sum(axis=1)
    fy = (sum_py * area).sum(axis=1)
    mz = (area * (half * sum_upy - y * sum_px)).sum(axis=1)
    out = [v.reshape(shape) for v in (fx, fy, mz)]
    if len(shape) == 0:
        return CreepForces(float(out[0]), float(out[1]), float(out[2]), "fastsim")
    return CreepForces(out[0], out[1], out[2], "fastsim")


def _grid(grid) -> tuple[int, int]:
    try:
        nx, ny = (int(v) for v in grid)
        ok = all(float(v) == int(v) for v in grid)
    except (TypeError, ValueError):
        raise ValueError(f"grid must be (nx, ny), two integers >= 2, got {grid!r}") from None
    if not ok or nx < 2 or ny < 2:
        raise ValueError(f"grid must be (nx, ny), two integers >= 2, got {grid!r}")
    return nx, ny
