"""Curving studies: sweeps over radius and cant deficiency, the equivalent conventional
consist, and the stability-curving trade-off (issue 15; docs/curving.md).

:func:`curving_sweep`
    Worst-wheelset outputs over a grid of radii and cant deficiencies, from one
    factorisation (every curve is a combination of the unit solutions).
:func:`equivalent_conventional`
    A consist of conventional vehicles with the same length over couplers, the same number of
    car bodies and the same axle load as an articulated one.
:func:`compare_conventional`
    Articulated against its equivalent conventional consist: curving at a stated curve and
    critical speed.
:func:`curving_tradeoff`
    Critical speed against curving (largest angle of attack, or wear number, at a stated
    curve) over the primary yaw (longitudinal) stiffness and the car-to-truck yaw stiffness,
    in parallel (:func:`articss.parallel.run`), with the Pareto front.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..consist import Consist
from ..models.factory import ModelPoint
from ..parallel import run
from ..plotting.curving import curving_sweep_plot
from ..results import nonfinite_as_none, result_dict
from ..studies.tradeoff import Tradeoff, pareto_front
from .steady import CurvingResult, check_curve, curve, curving_basis, min_radius_no_flange

__all__ = ["CurvingSweep", "curving_sweep", "equivalent_conventional", "ConsistComparison",
           "compare_conventional", "CurvingTradeoff", "curving_tradeoff", "TRADEOFF_CURVE"]

#: Default curve of the trade-off and the comparison: R = 8000 m, 50 mm cant deficiency (the
#: baseline conicity 0.025 keeps the wheelsets off the flange only on curves this gentle:
#: pure rolling alone needs a r0 / (lambda R) = 1.6 mm here, a rigid bogie 5.6 mm).
TRADEOFF_CURVE = {"radius_m": 8000.0, "cant_deficiency_m": 0.05}


# --------------------------------------------------------------------------- sweeps
@dataclass(frozen=True)
class CurvingSweep:
    """Worst-wheelset curving outputs over radius (axis 1) and cant deficiency (axis 0).

    Attributes
    ----------
    radii_m : numpy.ndarray
        Radii (m).
    cant_deficiencies_m : numpy.ndarray
        Cant deficiencies (m).
    max_y : numpy.ndarray
        Largest ``|y_rel|`` (m).
    max_attack : numpy.ndarray
        Largest angle-of-attack magnitude (rad).
    max_wear : numpy.ndarray
        Largest wear number (N).
    max_shift_ratio : numpy.ndarray
        Largest ``|ΣY|`` over its Prud'homme limit (-).
    valid : numpy.ndarray of bool
        No flange contact.
    flange_clearance : float
        m.
    min_radius_m : numpy.ndarray
        Per cant deficiency, the smallest radius without flange contact (m; nan if none).
    """

    radii_m: np.ndarray
    cant_deficiencies_m: np.ndarray
    max_y: np.ndarray = field(repr=False)
    max_attack: np.ndarray = field(repr=False)
    max_wear: np.ndarray = field(repr=False)
    max_shift_ratio: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    flange_clearance: float
    min_radius_m: np.ndarray = field(repr=False)

    def to_dict(self) -> dict:
        """JSON-ready grid (SI units).

        Returns
        -------
        dict
            Every field, units in the key names; ``min_radius_m`` None where no radius of
            the sweep is free of flange contact.
        """
        return result_dict(self, (
            "radii_m", "cant_deficiencies_m", ("max_y_m", "max_y"),
            ("max_attack_rad", "max_attack"), ("max_wear_n", "max_wear"), "max_shift_ratio",
            "valid", ("flange_clearance_m", "flange_clearance"),
            ("min_radius_m", nonfinite_as_none("min_radius_m"))))

    def plot(self, axes=None, title: str | None = None):
        """Four panels over radius, one line per cant deficiency:
        :func:`articss.plotting.curving_sweep_plot`.

        Parameters
        ----------
        axes : 2x2 array of matplotlib.axes.Axes, optional
            Axes to draw on (default a new figure).
        title : str, optional
            Figure title (default says what the crosses mean).

        Returns
        -------
        control.ControlPlot
            Axes ``[[offset, attack], [wear, ΣY ratio]]``.
        """
        return curving_sweep_plot(self, axes=axes, title=title)


def curving_sweep(model_or_consist, radii_m, cant_deficiencies_m) -> CurvingSweep:
    """Worst-wheelset curving outputs over radii and cant deficiencies (one factorisation).

    Parameters
    ----------
    model_or_consist : LateralModel or Consist
    radii_m : array_like
        Radii (m), each valid for :func:`articss.curving.curve`.
    cant_deficiencies_m : array_like
        Cant deficiencies (m).

    Returns
    -------
    CurvingSweep
    """
    radii = np.asarray(radii_m, dtype=float).ravel()
    hds = np.asarray(cant_deficiencies_m, dtype=float).ravel()
    if radii.size == 0 or hds.size == 0:
        raise ValueError("radii_m and cant_deficiencies_m must be non-empty")
    basis = curving_basis(model_or_consist)
    shape = (hds.size, radii.size)
    my, ma, mw, ms = (np.empty(shape) for _ in range(4))
    valid = np.empty(shape, dtype=bool)
    rmin = np.empty(hds.size)
    clearance = float("nan")
    for i, hd in enumerate(hds):
        for j, r in enumerate(radii):
            res = curve(basis.model, r, cant_deficiency_m=hd, basis=basis)
            my[i, j], ma[i, j], mw[i, j] = res.max_y, res.max_attack, res.max_wear
            ms[i, j] = max(abs(w.track_shift_force) / w.prudhomme_limit
                           for w in res.wheelsets)
            valid[i, j] = res.linear_valid
            clearance = res.flange_clearance
        lim = min_radius_no_flange(basis.model, cant_deficiency_m=hd, basis=basis)
        rmin[i] = np.nan if lim.radius_m is None else lim.radius_m
    return CurvingSweep(radii, hds, my, ma, mw, ms, valid, clearance, rmin)


# --------------------------------------------------------------------------- equivalence
def _length(consist: Consist) -> float:
    """Length over the coupler faces (m)."""
    from ..consist import end_offset

    p = consist.params
    first, last = consist.cars[0], consist.cars[-1]
    front = first.x_cg - end_offset(first, "front", p)
    rear = last.x_cg + end_offset(last, "rear", p)
    return rear - front


def _mass_per_axle(consist: Consist) -> float:
    """Static mass per axle (kg) from the bodies, trucks and wheelsets."""
    m = sum(c.values["m_c"] for c in consist.cars)
    m += sum(t.values["m_t"] + 2 * t.values["m_w"] for t in consist.trucks)
    return m / (2 * len(consist.trucks))


def equivalent_conventional(consist: Consist) -> Consist:
    """A conventional consist equivalent to an articulated one for curving and stability.

    Equivalence: the same number of car bodies, the same length over the coupler faces
    (each vehicle ``2 l_end`` long, coupled face to face), the same static mass per axle
    (the body mass is ``4 m_axle - 2 m_t - 4 m_w``) and the same wheel load ``w_app`` of
    the contact model as the articulated inner trucks; trucks, wheelsets and the secondary
    suspension (``[conventional]`` ``k_sy``, ``c_sy``, ``k_yaw``, ``c_yaw``) as the parameter
    set gives them. The body yaw and roll inertias scale with the body mass; the bogie
    half-spacing ``s_t`` keeps its ``[conventional]`` value (power-car-like 7 m) unless the
    vehicle is too short for it. Couplers are the ``[coupler]`` section.

    Parameters
    ----------
    consist : Consist
        An articulated (or mixed) consist.

    Returns
    -------
    Consist
        ``mixed(["conventional"] * n_cars)`` with the adjusted ``[conventional]`` section.
    """
    p = consist.params
    n = consist.n_cars
    length = _length(consist)
    conv = p.section("conventional")
    m_axle = _mass_per_axle(consist)
    t0 = consist.trucks[min(1, len(consist.trucks) - 1)].values
    m_body = 4 * m_axle - 2 * t0["m_t"] - 4 * t0["m_w"]
    if m_body <= 0:
        raise ValueError("no positive conventional body mass gives the same axle load")
    scale = m_body / conv["m_c"]
    l_end = length / (2 * n)
    s_t = min(conv["s_t"], l_end - max(t0["d_f"], t0["d_r"]) - 0.5)
    over = {"conventional.m_c": m_body, "conventional.i_cz": conv["i_cz"] * scale,
            "conventional.i_cx": conv["i_cx"] * scale, "conventional.l_end": l_end,
            "conventional.s_t": s_t, "conventional.w_app": t0["w_app"]}
    return ModelPoint(p, blocks=["conventional"] * n).replace(over).consist()


def _critical(model, vmin_kmh, vmax_kmh) -> float:
    from ..stability.search import critical_speed

    res = critical_speed(model, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh)
    return vmax_kmh if res.speed_kmh is None else float(res.speed_kmh)


@dataclass(frozen=True)
class ConsistComparison:
    """An articulated consist against its equivalent conventional one.

    Attributes
    ----------
    articulated, conventional : CurvingResult
        Curving at the stated curve.
    critical_kmh : dict
        ``{"articulated": km/h, "conventional": km/h}`` (``vmax_kmh`` when stable).
    min_radius_m : dict
        Smallest radius without flange contact at the stated cant deficiency (m or None).
    equivalence : dict
        Length (m), mass per axle (kg), wheel load (N), bodies and axles of each consist.
    """

    articulated: CurvingResult = field(repr=False)
    conventional: CurvingResult = field(repr=False)
    critical_kmh: dict
    min_radius_m: dict
    equivalence: dict

    def summary(self) -> dict:
        """Worst-wheelset numbers of both consists side by side.

        Returns
        -------
        dict
            Per consist: ``max_attack_mrad``, ``max_wear_n``, ``max_y_mm``, ``linear_valid``,
            ``critical_kmh``, ``min_radius_no_flange_m``.
        """
        out = {}
        for name, res in (("articulated", self.articulated),
                          ("conventional", self.conventional)):
            out[name] = {"max_attack_mrad": 1e3 * res.max_attack, "max_wear_n": res.max_wear,
                         "max_y_mm": 1e3 * res.max_y, "linear_valid": res.linear_valid,
                         "critical_kmh": self.critical_kmh[name],
                         "min_radius_no_flange_m": self.min_radius_m[name]}
        return out

    def to_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            ``summary`` (:meth:`summary`), ``equivalence`` and both consists' curving
            (:meth:`CurvingResult.to_dict`).
        """
        return result_dict(self, ("summary", "equivalence", "articulated", "conventional"))


def compare_conventional(consist: Consist, radius_m: float = TRADEOFF_CURVE["radius_m"],
                         cant_deficiency_m: float = TRADEOFF_CURVE["cant_deficiency_m"],
                         vmin_kmh: float = 100.0, vmax_kmh: float = 600.0
                         ) -> ConsistComparison:
    """Curving and critical speed of a consist and of its equivalent conventional consist.

    Parameters
    ----------
    consist : Consist
        Articulated consist.
    radius_m : float
        Curve radius (m), default 8000.
    cant_deficiency_m : float
        Cant deficiency (m), default 0.05.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).

    Returns
    -------
    ConsistComparison
    """
    conv = equivalent_conventional(consist)
    res, crit, rmin, eq = {}, {}, {}, {}
    for name, c in (("articulated", consist), ("conventional", conv)):
        m = ModelPoint.of(c).model()
        b = curving_basis(m)
        res[name] = curve(m, radius_m, cant_deficiency_m=cant_deficiency_m, basis=b)
        crit[name] = _critical(m, vmin_kmh, vmax_kmh)
        rmin[name] = min_radius_no_flange(m, cant_deficiency_m=cant_deficiency_m,
                                          basis=b).radius_m
        eq[name] = {"length_m": _length(c), "mass_per_axle_kg": _mass_per_axle(c),
                    "w_app_n": float(c.trucks[min(1, len(c.trucks) - 1)].values["w_app"]),
                    "bodies": c.n_cars, "axles": 2 * len(c.trucks)}
    return ConsistComparison(res["articulated"], res["conventional"], crit, rmin, eq)


# --------------------------------------------------------------------------- trade-off
def _yaw_overrides(k_px: float, k_yaw: float) -> dict:
    # One car-to-truck yaw stiffness for every kind of truck: the shared trucks' female and
    # male sides, the Model II end trucks and the conventional vehicles' trucks.
    return {"k_px": float(k_px), "k_jtm": float(k_yaw), "k_jtf": float(k_yaw),
            "k_yaw_end": float(k_yaw), "conventional.k_yaw": float(k_yaw)}


def _tradeoff_point(consist, radius_m, cant_deficiency_m, vmin_kmh, vmax_kmh, point):
    k_px, k_yaw = point
    m = ModelPoint.of(consist).replace(_yaw_overrides(k_px, k_yaw)).model()
    res = curve(m, radius_m, cant_deficiency_m=cant_deficiency_m)
    return (_critical(m, vmin_kmh, vmax_kmh), res.max_attack, res.max_wear,
            res.linear_valid)


@dataclass(frozen=True)
class CurvingTradeoff(Tradeoff):
    """Critical speed against curving over primary and car-to-truck yaw stiffness.

    A :class:`~articss.studies.tradeoff.Tradeoff` (``parameters`` ``("k_px", "k_yaw")``,
    ``criteria`` ``("critical_kmh", "max_attack" or "max_wear")``, goals ``("stability",
    "curving")``) with the attributes of this study.

    Attributes
    ----------
    k_px : numpy.ndarray
        Primary longitudinal stiffness per axle box (N/m), axis 0 (the primary yaw
        stiffness per wheelset is ``2 k_px b^2``).
    k_yaw : numpy.ndarray
        Car-to-truck yaw stiffness (N m/rad), axis 1: ``k_jtm = k_jtf = k_yaw_end`` and the
        conventional vehicles' ``k_yaw``.
    critical_kmh : numpy.ndarray
        Critical speeds (km/h; ``vmax_kmh`` where stable).
    max_attack : numpy.ndarray
        Largest angle of attack (rad) at the stated curve.
    max_wear : numpy.ndarray
        Largest wear number (N) at the stated curve.
    valid : numpy.ndarray of bool
        No flange contact at the stated curve.
    criterion : str
        ``"attack"`` or ``"wear"``: the curving objective of the front.
    pareto : tuple of (int, int)
        Non-dominated grid points (max critical speed, min criterion) by critical speed;
        points with flange contact are excluded.
    radius_m, cant_deficiency_m : float
        The stated curve.
    nominal : dict
        The consist's own point.
    n_cars : int
    """

    criterion: str
    radius_m: float
    cant_deficiency_m: float
    n_cars: int

    @property
    def k_px(self) -> np.ndarray:
        """Primary longitudinal stiffness values (N/m), axis 0."""
        return self.values[0]

    @property
    def k_yaw(self) -> np.ndarray:
        """Car-to-truck yaw stiffness values (N m/rad), axis 1."""
        return self.values[1]

    @property
    def critical_kmh(self) -> np.ndarray:
        """Critical speeds (km/h)."""
        return self.data["critical_kmh"]

    @property
    def max_attack(self) -> np.ndarray:
        """Largest angle of attack (rad) at the stated curve."""
        return self.data["max_attack"]

    @property
    def max_wear(self) -> np.ndarray:
        """Largest wear number (N) at the stated curve."""
        return self.data["max_wear"]

    def to_dict(self) -> dict:
        """JSON-ready grid and front.

        Returns
        -------
        dict
            ``k_px``, ``k_yaw``, ``critical_kmh``, ``max_attack_rad``, ``max_wear_n``,
            ``valid``, ``criterion``, ``pareto``, the curve, ``nominal`` and ``n_cars``.
        """
        return result_dict(self, ("k_px", "k_yaw", "critical_kmh",
                                  ("max_attack_rad", "max_attack"), ("max_wear_n", "max_wear"),
                                  "valid", "criterion", "pareto", "radius_m",
                                  "cant_deficiency_m", "nominal", "n_cars"))


def curving_tradeoff(consist: Consist, k_px_values=None, k_yaw_values=None, *,
                     radius_m: float = TRADEOFF_CURVE["radius_m"],
                     cant_deficiency_m: float = TRADEOFF_CURVE["cant_deficiency_m"],
                     criterion: str = "attack", vmin_kmh: float = 100.0,
                     vmax_kmh: float = 600.0, n_jobs: int | None = None,
                     progress=None) -> CurvingTradeoff:
    """The stability-curving trade-off over primary and car-to-truck yaw stiffness.

    Every point rebuilds the consist with ``k_px`` and the car-to-truck yaw stiffness
    (:class:`articss.models.factory.ModelPoint`), finds its critical speed
    (:func:`articss.critical_speed`) and its steady curving at the stated curve; points run
    in parallel (:func:`articss.parallel.run`).

    Parameters
    ----------
    consist : Consist
        Base consist (articulated, mixed or conventional).
    k_px_values : array_like, optional
        Primary longitudinal stiffness per axle box (N/m), > 0; default 0.1, 0.3, 1 times
        the base value.
    k_yaw_values : array_like, optional
        Car-to-truck yaw stiffness (N m/rad), >= 0; default 0, 1, 4 times the base
        ``k_jtm``.
    radius_m : float
        Curve radius (m).
    cant_deficiency_m : float
        Cant deficiency (m).
    criterion : {"attack", "wear"}
        Curving objective of the front.
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (km/h).
    n_jobs : int, optional
        Workers (default one per core).
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    CurvingTradeoff
    """
    if criterion not in ("attack", "wear"):
        raise ValueError(f"criterion must be 'attack' or 'wear', got {criterion!r}")
    p = consist.params
    kp = np.asarray([0.1, 0.3, 1.0] if k_px_values is None else k_px_values, dtype=float)
    ky = np.asarray([0.0, 1.0, 4.0] if k_yaw_values is None else k_yaw_values, dtype=float)
    if k_px_values is None:
        kp = kp * p["k_px"]
    if k_yaw_values is None:
        ky = ky * p["k_jtm"]
    kp, ky = kp.ravel(), ky.ravel()
    if kp.size == 0 or ky.size == 0 or np.any(kp <= 0) or np.any(ky < 0) or \
            not (np.all(np.isfinite(kp)) and np.all(np.isfinite(ky))):
        raise ValueError("k_px_values must be finite and > 0, k_yaw_values finite and >= 0")
    check_curve(radius_m, cant_deficiency_m=cant_deficiency_m, cant_base=p["cant_base"])
    fn = functools.partial(_tradeoff_point, consist, float(radius_m), float(cant_deficiency_m),
                           vmin_kmh, vmax_kmh)
    grid = [(a, b) for a in kp for b in ky]
    nom_pt = (float(p["k_px"]), float(p["k_jtm"]))
    out = run(fn, grid + [nom_pt], n_jobs=n_jobs, progress=progress)
    shape = (kp.size, ky.size)
    vc = np.array([o[0] for o in out[:-1]]).reshape(shape)
    att = np.array([o[1] for o in out[:-1]]).reshape(shape)
    wear = np.array([o[2] for o in out[:-1]]).reshape(shape)
    valid = np.array([o[3] for o in out[:-1]]).reshape(shape)
    key = "max_attack" if criterion == "attack" else "max_wear"
    data = {"critical_kmh": vc, "max_attack": att, "max_wear": wear, "valid": valid}
    nominal = {"k_px": nom_pt[0], "k_yaw": nom_pt[1], "critical_kmh": out[-1][0],
               "max_attack": out[-1][1], "max_wear": out[-1][2], "valid": out[-1][3]}
    label, scale = (("largest angle of attack (mrad)", 1e3) if criterion == "attack" else
                    ("largest wear number T·γ (N)", 1.0))
    labels = {"critical_kmh": ("critical speed (km/h)", 1.0),
              key: (f"{label} at R = {float(radius_m):g} m, h_d = "
                    f"{1e3 * float(cant_deficiency_m):.0f} mm", scale)}
    title = (f"{consist.n_cars} cars: k_px grows along each line ({kp.min():.3g}.."
             f"{kp.max():.3g} N/m); x: flange contact")
    return CurvingTradeoff(("k_px", "k_yaw"), ("N/m", "N m/rad"), (kp, ky),
                           ("critical_kmh", key), ("stability", "curving"), data, valid,
                           pareto_front(vc, data[key], valid), nominal, labels, title,
                           criterion, float(radius_m), float(cant_deficiency_m),
                           consist.n_cars)

