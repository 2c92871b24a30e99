"""Sensitivity of the critical (hunting) speed to the parameters, from eigenvalue derivatives.

At the critical speed ``V_c`` the critical eigenvalue ``lambda`` of the first-order state matrix
``A(V, p)`` has ``Re(lambda) = 0``. Along the stability boundary ``Re(lambda(V_c(p), p)) = 0``,
so by the implicit-function theorem

    dV_c/dp = -Re(dlambda/dp) / Re(dlambda/dV),

with the first-order eigenvalue perturbation ``dlambda/dx = w^H (dA/dx) v / (w^H v)`` for the
right and left eigenvectors ``v``, ``w`` of ``lambda``. ``dA/dV`` is exact (canonical speed form
``A0 + A1/V + A2 V``). ``dA/dp`` is a central difference of the *assembled* matrices at
``p (1 +- h)``: every stiffness, damping, creep coefficient and conicity enters ``M^-1 K`` and
``M^-1 C`` linearly, so for those the difference is exact up to rounding; masses and lengths
enter non-linearly and carry an ``O(h^2)`` error (``h = 1e-4`` by default, so ~1e-8 relative).
One eigen-solve at ``V_c`` then gives the derivative for every parameter at once, instead of two
critical-speed searches per parameter for finite differences.

The derivative is that of the *current* critical mode. Where two modes cross the stability
boundary at nearly the same speed the critical speed has a kink, and the derivative holds on one
side only (:attr:`SensitivityResult.margin_kmh` tells how close the next mode is).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ..checks import KMH
from ..compat import moved_names
from ..consist import Consist
from ..models.factory import ModelPoint
from ..parameters import BASE_KEYS, INHERIT, SECTION_SPEC, UNITS, Parameters
from ..plotting.stability import tornado_plot
from ..results import csv_text, result_dict
from .search import critical_speed

__all__ = ["Sensitivity", "SensitivityResult", "sensitivities", "critical_speed_derivative"]

__getattr__ = moved_names(__name__, {"rebuild": "articss.consist:rebuild",
                                     "plot_tornado": "articss.plotting.stability:tornado_plot"})

# Absolute forward-difference step for keys whose baseline value is 0, by unit: a central
# relative step is impossible there (and most are non-negative). Linear keys make the size
# irrelevant; the few non-linear ones (a zero mass) get a step negligible against real masses.
_ZERO_STEP = {"N/m": 1e2, "N s/m": 1e1, "N m/rad": 1e2, "N m s/rad": 1e2, "kg": 1e-1,
              "kg m^2": 1e-1, "N m^2": 1.0, "N": 1.0, "N m": 1e-2, "m": 1e-4, "rad": 1e-6,
              "-": 1e-6}


@dataclass(frozen=True)
class Sensitivity:
    """Critical-speed sensitivity to one parameter.

    Attributes
    ----------
    key : str
        Parameter key (``"c_jtm"``, ``"conventional.k_sy"``, ...).
    value : float
        Its value in the analysed set (SI, unit ``unit``).
    unit : str
        Unit of the parameter.
    derivative_kmh : float
        ``dV_c/dp`` in km/h per unit of the parameter.
    elasticity : float
        ``(p / V_c) dV_c/dp`` (dimensionless): the relative change of the critical speed per
        relative change of the parameter. 0 when ``p = 0``.
    dlambda_dp : complex
        Derivative of the critical eigenvalue (1/s per unit of the parameter).
    """

    key: str
    value: float
    unit: str
    derivative_kmh: float
    elasticity: float
    dlambda_dp: complex

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``key``, ``value`` (SI, unit ``unit``), ``unit``, ``derivative_kmh`` (km/h per
            unit of the parameter), ``elasticity`` and the derivative of the critical
            eigenvalue split into ``dlambda_dp_real`` and ``dlambda_dp_imag`` (1/s per unit
            of the parameter).
        """
        return result_dict(self, ("key", "value", "unit", "derivative_kmh", "elasticity",
                                  ("dlambda_dp_real", "dlambda_dp.real"),
                                  ("dlambda_dp_imag", "dlambda_dp.imag")))


@dataclass(frozen=True)
class SensitivityResult:
    """Sensitivities of the critical speed of one consist.

    Attributes
    ----------
    critical_speed_kmh : float
        ``V_c`` of the analysed consist, km/h.
    frequency_hz : float
        Frequency of the critical mode, Hz.
    eigenvalue : complex
        Critical eigenvalue at ``V_c`` (1/s), real part ~ 0.
    dlambda_dv : complex
        Its speed derivative, 1/s per m/s; ``Re > 0`` (the mode destabilises with speed).
    items : tuple of Sensitivity
        One per relevant parameter, largest ``|elasticity|`` first.
    irrelevant : tuple of str
        Keys examined that do not enter the lateral model of this consist (``dA/dp = 0``).
    margin_kmh : float or None
        Distance (km/h) from ``V_c`` to the speed at which the next least stable mode would
        cross, estimated linearly; small values warn that the critical mode may switch.
    """

    critical_speed_kmh: float
    frequency_hz: float
    eigenvalue: complex
    dlambda_dv: complex
    items: tuple[Sensitivity, ...]
    irrelevant: tuple[str, ...] = ()
    margin_kmh: float | None = field(default=None)

    def __getitem__(self, key: str) -> Sensitivity:
        for s in self.items:
            if s.key == key:
                return s
        raise KeyError(key)

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self):
        return iter(self.items)

    def records(self) -> list[dict]:
        """Rows as dictionaries (largest ``|elasticity|`` first).

        Returns
        -------
        list of dict
            One :meth:`Sensitivity.to_dict` per item.
        """
        return [s.to_dict() for s in self.items]

    def to_csv(self, path=None) -> str:
        """Write (and return) the sensitivities as CSV text.

        Parameters
        ----------
        path : str or pathlib.Path, optional
            File to write (UTF-8, overwritten); default: only return the text.

        Returns
        -------
        str
            A header row (the :meth:`records` keys; only ``key`` when there are no items),
            then one row per item (:func:`articss.results.csv_text`).
        """
        rows = self.records()
        return csv_text(rows, None if rows else ["key"], path=path)

    def plot(self, top: int = 15, ax=None):
        """Tornado chart: :func:`articss.plotting.tornado_plot`.

        Parameters
        ----------
        top : int
            Number of parameters shown (default 15), largest ``|elasticity|`` first.
        ax : matplotlib.axes.Axes, optional
            Axes to draw on.

        Returns
        -------
        control.ControlPlot
        """
        return tornado_plot(self, top=top, ax=ax)


def _default_keys(consist: Consist) -> list[str]:
    keys = sorted(BASE_KEYS) + sorted(INHERIT)
    p = consist.params
    if any(c.kind == "conventional" for c in consist.cars):
        keys += [f"conventional.{k}" for k in sorted(p.section("conventional"))]
    if consist.couplers:
        keys += [f"coupler.{k}" for k in sorted(p.section("coupler"))]
    return keys


def _value(params: Parameters, key: str) -> float:
    if "." in key:
        sec, sub = key.split(".", 1)
        return float(params.section(sec)[sub])
    return float(params[key])


def _unit(key: str) -> str:
    if "." in key:
        sec, sub = key.split(".", 1)
        return SECTION_SPEC[sec][sub][0]
    return UNITS[key]


def _state_matrix(point: ModelPoint, overrides: Mapping, speed: float) -> np.ndarray:
    return point.replace(overrides).model().first_order().A(speed)


def _dA_dp(point: ModelPoint, key: str, speed: float, rel_step: float):
    """(dA/dp, p) by central (or, at p = 0, forward) difference of the assembled matrices."""
    p = _value(point.params, key)
    if p != 0.0:
        h = rel_step * abs(p)
        lo, hi = p - h, p + h
    else:
        h = _ZERO_STEP.get(_unit(key), 1e-6)
        lo, hi = 0.0, h
    try:
        A_hi = _state_matrix(point, {key: hi}, speed)
        A_lo = _state_matrix(point, {key: lo}, speed)
    except ValueError:
        # e.g. a strictly positive key whose lower point is rejected: fall back to forward.
        A_hi = _state_matrix(point, {key: p + h}, speed)
        A_lo = _state_matrix(point, {}, speed)
        lo, hi = p, p + h
    return (A_hi - A_lo) / (hi - lo), p


def _critical_eigen(A: np.ndarray, target: complex):
    lam, wl, vr = sla.eig(A, left=True, right=True)
    i = int(np.argmin(np.abs(lam - target)))
    return lam, lam[i], wl[:, i], vr[:, i]


def sensitivities(consist: Consist, keys: Iterable[str] | None = None, vmin_kmh: float = 20.0,
                  vmax_kmh: float = 600.0, rel_step: float = 1e-4,
                  options: Mapping | None = None, critical=None) -> SensitivityResult:
    """Sensitivity of the critical speed to many parameters at once.

    Parameters
    ----------
    consist : Consist
        The consist analysed (its ``params`` are the operating point).
    keys : iterable of str, optional
        Parameter keys, including ``"conventional.*"`` / ``"coupler.*"``. Default: every base
        key, every ``*_end`` key and, for mixed consists, the conventional and coupler keys;
        those that do not enter the lateral model are reported in ``irrelevant``. A key that
        another one inherits from (``k_sy`` -> ``k_sy_end`` when the latter is not set) is
        varied everywhere it applies.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range, km/h.
    rel_step : float
        Relative step of the matrix difference (default 1e-4).
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.
    critical : CriticalSpeedResult, optional
        A critical-speed result already computed for this consist and options (saves the
        search).

    Returns
    -------
    SensitivityResult
        Items sorted by decreasing ``|elasticity|``.

    Raises
    ------
    ValueError
        If the consist is stable throughout the range (no critical speed), or is already
        unstable at ``vmin_kmh`` (the boundary lies outside the range).
    """
    point = ModelPoint.of(consist, options)
    model = point.model()
    crit = critical if critical is not None else critical_speed(model, vmin_kmh, vmax_kmh,
                                                                tol_kmh=1e-4)
    if crit.speed_kmh is None:
        raise ValueError(f"no critical speed in {vmin_kmh:g}-{vmax_kmh:g} km/h: nothing to "
                         "differentiate")
    if crit.unstable_at_vmin:
        raise ValueError(f"already unstable at {vmin_kmh:g} km/h: lower vmin_kmh")
    v = crit.speed_kmh * KMH
    fo = model.first_order()
    lam_all, lam, w, x = _critical_eigen(fo.A(v), crit.mode.eigenvalue)
    wx = w.conj() @ x
    dlam_dv = complex((w.conj() @ fo.dA(v) @ x) / wx)
    if dlam_dv.real <= 0:
        raise ValueError("the critical eigenvalue does not destabilise with speed at V_c")

    # Margin: for every other eigenvalue, the speed change that would bring it to Re = 0 at
    # the same rate as the critical one; a rough warning of mode switching.
    others = np.sort(-lam_all.real[(np.abs(lam_all - lam) > 1e-6)
                                   & (np.abs(lam_all - lam.conjugate()) > 1e-6)])
    margin = float(others[0] / dlam_dv.real / KMH) if others.size else None

    items, irrelevant = [], []
    for key in (list(keys) if keys is not None else _default_keys(consist)):
        dA, p = _dA_dp(point, key, v, rel_step)
        if not np.any(dA):
            irrelevant.append(key)
            continue
        dlam_dp = complex((w.conj() @ dA @ x) / wx)
        dv_dp = -dlam_dp.real / dlam_dv.real  # m/s per unit
        items.append(Sensitivity(key, p, _unit(key), dv_dp / KMH, p * dv_dp / v, dlam_dp))
    items.sort(key=lambda s: -abs(s.elasticity))
    return SensitivityResult(float(crit.speed_kmh), float(crit.frequency_hz), complex(lam),
                             dlam_dv, tuple(items), tuple(irrelevant), margin)


def critical_speed_derivative(consist: Consist, key: str, **kw) -> float:
    """``dV_c/dp`` (km/h per unit of ``key``) of one parameter.

    Parameters
    ----------
    consist : Consist
    key : str
        Parameter key.
    **kw
        As :func:`sensitivities`.

    Returns
    -------
    float
        km/h per unit of the parameter (0 if the key does not enter the lateral model).
    """
    res = sensitivities(consist, keys=[key], **kw)
    return res[key].derivative_kmh if res.items else 0.0
