"""Linear wheel-rail parameters of the lateral model from a real wheel-rail pair.

:func:`linearise` turns a contact (profiles, gauge, inclination: a ``"S1002/60E1/40"`` spec,
a :class:`~articss.contact.ContactSpec` or a :class:`~articss.contact.ContactTable`) and a
consist (its masses give the loads) into the parameter keys the lateral model takes, at one
amplitude of lateral motion::

    lin = linearise("S1002/60E1/40", articss.articulated(10), amplitude_mm=3.0)
    params = articss.load_parameters(**lin.keys)      # or ModelPoint(...).with_contact(...)

The keys, defined as the report's eq. 2-2 defines them (``docs/modelling.md``, "Linear
parameters from the contact"):

* ``conicity``: the equivalent conicity at the amplitude (``method``: EN 15302 by default);
* ``gamma``: ``Gamma = a * d(phi_w)/dy`` (eq. 2-2, ``phi_w = Gamma y / a``), and ``delta``:
  ``Delta = a * d((delta_l - delta_r)/2)/dy`` (contact angles relative to the axle), both as
  first-harmonic (describing-function) gains of the table's roll and contact-angle
  difference over the oscillation ``y = c + A sin(theta)`` of the conicity method (its centre
  ``c``); with the EN 15302 method they are scaled by ``tan_gamma_e / lambda_h`` (the
  standard's conicity over the describing function's, on that oscillation), so that all
  three carry one weighting of the same motion and a cone keeps its exact values;
* ``delta0`` (mean contact angle) and ``r0`` (mean rolling radius) over the oscillation;
* ``f11 f12 f22 f33``: Kalker's coefficients of the Hertz ellipse of each truck's static wheel
  load from the masses (:func:`articss.contact.static_loads`), averaged over the oscillation
  and over the two wheels;
* ``w_app``: each truck's static axle load on the rails (both wheels, the wheelset's own
  weight included), the load eq. 2-5 multiplies.

Keys equal for all trucks are base keys; trucks that differ get per-element keys
(``truck.1.f11``), chosen so that the consist built from them carries every truck's own
value (checked before returning).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from ..consist import Consist, articulated, rebuild
from ..parameters import UNITS
from ..results import result_dict
from .conicity import METHODS, equivalent_conicity
from .geometry import ContactTable
from .hertz import hertz_contact
from .kalker import DEFAULT_POISSON, DEFAULT_SHEAR_MODULUS_PA, creep_coefficients
from .loads import static_loads
from .spec import ContactSpec, parse_contact

__all__ = ["LinearisedContact", "linearise", "linearise_amplitudes", "max_amplitude_mm",
           "mean_creep_coefficients", "CONTACT_KEYS", "DEFAULT_AMPLITUDE_MM"]

#: Amplitude (mm) of :func:`linearise` by default: EN 15302's and UIC 518's reference.
DEFAULT_AMPLITUDE_MM = 3.0

#: Parameter keys :func:`linearise` sets (per truck where trucks differ).
CONTACT_KEYS = ("conicity", "gamma", "delta", "delta0", "r0", "f11", "f12", "f22", "f33",
                "w_app")

_GEOMETRY = ("conicity", "gamma", "delta", "delta0", "r0")
_CREEP = ("f11", "f12", "f22", "f33")
#: Samples of the oscillation per period (the describing function's and the means').
SAMPLES = 512


@dataclass(frozen=True, eq=False)
class LinearisedContact:
    """The lateral model's wheel-rail parameters of a contact at one amplitude.

    Attributes
    ----------
    keys : Mapping[str, float]
        Parameter keys (SI), base and per-element (``"truck.1.f11"``), ready for
        ``articss.load_parameters(**keys)`` or ``ModelPoint.replace(keys)``.
    provenance : Mapping[str, str]
        For every key: where its value comes from.
    contact : str
        The pair, ``"S1002/60E1/40"`` (as :func:`articss.contact.parse_contact` reads it).
    settings : Mapping[str, object]
        Gauge, inclinations, flange back, wheel radii, roll, profiles of the contact table.
    amplitude_mm : float
        Amplitude of the lateral motion, mm.
    centre_mm : float
        Centre of that motion, mm (non-zero for an asymmetric pair).
    method : str
        Conicity method (``"en15302"``, ``"harmonic"``, ``"regression"``).
    conicity : float
        Equivalent conicity ``tan_gamma_e`` at the amplitude.
    harmonic_conicity : float
        The describing function's conicity on the same oscillation (the scale of ``gamma``
        and ``delta`` with the EN 15302 method is ``conicity / harmonic_conicity``).
    roll_gain_per_m, angle_gain_per_m : float
        First-harmonic gains of the roll ``phi_w`` and of ``(delta_l - delta_r)/2`` (rad per
        m of lateral motion, scaled as ``gamma``, ``delta``): ``gamma = a * roll_gain``,
        ``delta = a * angle_gain`` for a truck of semi-gauge ``a``.
    delta0 : float
        Mean contact angle relative to the axle over the oscillation, rad.
    r0_m : float
        Mean rolling radius over the oscillation, m.
    e_mm : float
        Half the distance between the contact points of the centred wheelset, mm.
    flange_contact_mm : float or None
        Lateral play to flange contact of the pair, mm.
    trucks : tuple of str
        Truck names, front first.
    gamma, delta : numpy.ndarray
        Per truck (each truck's own ``a``).
    wheel_load_n, axle_load_n : numpy.ndarray
        Static loads per truck from the masses, N (``axle_load_n`` is ``w_app``).
    f11_n, f12_nm, f22_nm2, f33_n : numpy.ndarray
        Creep coefficients per wheel, per truck (NaN when ``creep`` was off).
    a_over_b : numpy.ndarray
        Mean ellipse semi-axis ratio over the oscillation per truck (``a`` rolling).
    poisson, shear_modulus_pa, young_pa : float
        Material constants of Hertz and Kalker (``E = 2 G (1 + nu)``).
    creep, loads : bool
        Whether the creep coefficients and ``w_app`` were set from the contact.
    notes : tuple of str
        Assumptions (two-point contact, jumps inside the motion, ...).
    """

    keys: Mapping[str, float]
    provenance: Mapping[str, str]
    contact: str
    settings: Mapping[str, object]
    amplitude_mm: float
    centre_mm: float
    method: str
    conicity: float
    harmonic_conicity: float
    roll_gain_per_m: float
    angle_gain_per_m: float
    delta0: float
    r0_m: float
    e_mm: float
    flange_contact_mm: float | None
    trucks: tuple
    gamma: np.ndarray
    delta: np.ndarray
    wheel_load_n: np.ndarray
    axle_load_n: np.ndarray
    f11_n: np.ndarray
    f12_nm: np.ndarray
    f22_nm2: np.ndarray
    f33_n: np.ndarray
    a_over_b: np.ndarray
    poisson: float
    shear_modulus_pa: float
    young_pa: float
    creep: bool = True
    loads: bool = True
    notes: tuple = field(default=())

    def truck(self, name: str) -> dict:
        """Every value of one truck.

        Parameters
        ----------
        name : str
            Truck name (``"truck1"``).

        Returns
        -------
        dict
            ``conicity``, ``gamma``, ``delta``, ``delta0``, ``r0``, ``f11`` ... ``f33``,
            ``w_app`` (SI) and ``wheel_load_n``.

        Raises
        ------
        KeyError
            Naming the valid trucks.
        """
        if name not in self.trucks:
            raise KeyError(f"no truck {name!r}; the consist has {self.trucks[0]} .. "
                           f"{self.trucks[-1]}")
        i = self.trucks.index(name)
        return {"conicity": self.conicity, "gamma": float(self.gamma[i]),
                "delta": float(self.delta[i]), "delta0": self.delta0, "r0": self.r0_m,
                "f11": float(self.f11_n[i]), "f12": float(self.f12_nm[i]),
                "f22": float(self.f22_nm2[i]), "f33": float(self.f33_n[i]),
                "w_app": float(self.axle_load_n[i]),
                "wheel_load_n": float(self.wheel_load_n[i])}

    def summary(self) -> str:
        """One line: the pair, the amplitude and the values.

        Returns
        -------
        str
        """
        text = (f"contact {self.contact} (gauge {self.settings['gauge_mm']:g} mm) at "
                f"{self.amplitude_mm:g} mm ({self.method}): conicity {self.conicity:.4g}, "
                f"gamma {float(self.gamma[0]):.4g}, delta {float(self.delta[0]):.4g}, "
                f"delta0 {self.delta0:.4g} rad, r0 {self.r0_m:.4f} m")
        if self.creep:
            text += (f"; f11 {np.nanmin(self.f11_n):.4g}..{np.nanmax(self.f11_n):.4g} N, "
                     f"f33 {np.nanmin(self.f33_n):.4g}..{np.nanmax(self.f33_n):.4g} N "
                     "(Hertz and Kalker")
            text += (f" at the static wheel loads {1e-3 * self.wheel_load_n.min():.1f}.."
                     f"{1e-3 * self.wheel_load_n.max():.1f} kN)")
        if self.loads:
            text += (f"; w_app = axle loads {1e-3 * self.axle_load_n.min():.1f}.."
                     f"{1e-3 * self.axle_load_n.max():.1f} kN")
        return text

    def to_dict(self) -> dict:
        """The linearisation, JSON-ready.

        Returns
        -------
        dict
            Every field (arrays as lists, NaN kept where creep was off).
        """
        return result_dict(self)

    def to_toml(self, path=None) -> str:
        """The keys as a parameter file, each with its provenance comment.

        The file holds only the contact's keys; ``articss.load_parameters(path)`` puts them
        on the baseline (per-element sections ``[truck.N]`` included).

        Parameters
        ----------
        path : str or pathlib.Path, optional
            Where to write (UTF-8); default only return the text.

        Returns
        -------
        str
            TOML text.
        """
        lines = [f"# articss wheel-rail parameters of {self.contact} (articss.contact."
                 "linearise)",
                 f"# amplitude {self.amplitude_mm:g} mm, method {self.method}; gauge "
                 f"{self.settings['gauge_mm']:g} mm, flange back "
                 f"{self.settings['flange_back_mm']:g} mm, wheel radius "
                 f"{self.settings['wheel_radius_mm']:g} mm; nu {self.poisson:g}, G "
                 f"{self.shear_modulus_pa:.4g} Pa", ""]
        sections: dict[str, list[str]] = {}
        for key, value in self.keys.items():
            parts = key.split(".")
            name = parts[-1]
            unit = UNITS.get(name, "")
            # three significant digits beyond what any input is known to
            line = f"{name} = {float(f'{value:.9g}')!r}  # {unit} [contact] " \
                   f"{self.provenance[key]}"
            if len(parts) == 1:
                lines.append(line)
            else:
                sections.setdefault(".".join(parts[:-1]), []).append(line)
        for sec, entries in sections.items():
            lines += ["", f"[{sec}]", *entries]
        text = "\n".join(lines) + "\n"
        if path is not None:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text)
        return text


# ----------------------------------------------------------------------------- inputs
def _table_of(contact, gauge_mm, wheel_radius_mm) -> tuple[ContactTable, str]:
    """The contact table and the pair's name."""
    if isinstance(contact, ContactTable):
        if gauge_mm is not None or wheel_radius_mm is not None:
            raise ValueError("linearise: gauge_mm and wheel_radius_mm belong to a spec; a "
                             "contact table has its own (build it with them)")
        s = contact.settings
        incl = s["inclination"]
        n = round(1 / incl) if incl else 0
        return contact, f"{s['wheel']}/{s['rail']}/{n}"
    if isinstance(contact, ContactSpec):
        spec = contact
        changes = {k: float(v) for k, v in (("gauge_mm", gauge_mm),
                                            ("wheel_radius_mm", wheel_radius_mm))
                   if v is not None}
        if changes:
            spec = parse_contact(spec.name, **{"gauge_mm": spec.gauge_mm,
                                               "wheel_radius_mm": spec.wheel_radius_mm,
                                               "flange_back_mm": spec.flange_back_mm,
                                               **changes})
    elif isinstance(contact, str):
        kw = {k: float(v) for k, v in (("gauge_mm", gauge_mm),
                                       ("wheel_radius_mm", wheel_radius_mm)) if v is not None}
        spec = parse_contact(contact, **kw)
    else:
        raise TypeError("linearise: contact must be a spec such as 'S1002/60E1/40', a "
                        f"ContactSpec or a ContactTable, got {type(contact).__name__}")
    return spec.table(), spec.name


def _consist_of(source) -> Consist:
    if source is None:
        return articulated(10)
    if isinstance(source, Consist):
        return source
    if callable(getattr(source, "consist", None)):  # a parameter point (models.factory)
        return source.consist()
    raise TypeError("linearise: consist must be a Consist or a parameter point (ModelPoint), "
                    f"got {type(source).__name__}")


def max_amplitude_mm(table: ContactTable, method: str = "en15302") -> float:
    """The largest amplitude whose motion stays off flange contact (and inside the table).

    Parameters
    ----------
    table : ContactTable
        A contact table.
    method : str
        Conicity method (its oscillation's centre decides).

    Returns
    -------
    float
        mm, rounded down to 0.001 mm: the motion ``c - A .. c + A`` of
        :func:`articss.contact.equivalent_conicity` stays within the flange-contact points
        (two vectorised calls: a 0.05 mm grid, then 0.001 mm inside the bracket).

    Raises
    ------
    ValueError
        No amplitude at all is possible (e.g. no restoring motion).
    """
    first = equivalent_conicity(table, [1e-3], method=method)  # its own error if none
    hi_l = table.flange_contact_l_mm
    hi_r = table.flange_contact_r_mm
    top = float(first.max_amplitude_mm) if np.isfinite(first.max_amplitude_mm) else \
        float(min(-table.y_mm[0], table.y_mm[-1]))
    top = min(top, float(min(-table.y_mm[0], table.y_mm[-1]))) - 1e-6

    def last_ok(grid):
        res = equivalent_conicity(table, grid, method=method, allow_flange=True)
        c = np.asarray(res.centre_mm)
        ok = np.ones(grid.size, bool)
        if hi_l is not None:
            ok &= c + grid <= hi_l + 1e-9
        if hi_r is not None:
            ok &= c - grid >= -hi_r - 1e-9
        bad = np.flatnonzero(~ok)
        return grid.size - 1 if bad.size == 0 else int(bad[0]) - 1

    coarse = np.arange(1, int(top / 0.05) + 1) * 0.05
    coarse = np.append(coarse[coarse < top], top)
    k = last_ok(coarse)
    if k < 0:
        lo, hi = 1e-3, coarse[0]
    elif k == coarse.size - 1:
        return math.floor(top * 1000.0) / 1000.0
    else:
        lo, hi = coarse[k], coarse[k + 1]
    fine = np.linspace(lo, hi, 51)
    j = last_ok(fine)
    return math.floor(max(fine[max(j, 0)], 1e-3) * 1000.0 + 1e-9) / 1000.0


# ----------------------------------------------------------------------------- the gains
@functools.lru_cache(maxsize=64)
def _hertz(table: ContactTable, wheel_load_n: float, young: float, nu: float):
    """Hertz semi-axes of both wheels over the table (cached: hunting reuses them)."""
    out = []
    for side in ("left", "right"):
        h = hertz_contact(table, wheel_load_n, side=side, young_pa=young, poisson=nu)
        out.append((np.asarray(h.a_mm), np.asarray(h.b_mm)))
    return tuple(out)


def _at(table, values, y):
    return np.interp(y, table.y_mm, values)


def _gains(table, values, c, A, y, s, method):
    """First-harmonic gains (per mm) over ``y = c + A sin(theta)``, one per amplitude; the
    least-squares slopes over ``c - A .. c + A`` for ``"regression"``."""
    if method == "regression":
        from scipy.special import roots_legendre

        x, w = roots_legendre(256)
        v = _at(table, values, c[:, None] + A[:, None] * x[None, :])
        return np.sum(w * x * v, axis=1) / (A * np.sum(w * x * x))
    return 2.0 * np.mean(_at(table, values, y) * s, axis=1) / A


def _creep_means(table, y, Q, young, nu, G, where):
    """Creep coefficients per wheel (rows f11 f12 f22 f33) averaged over each motion (rows of
    ``y``) and the two wheels, and the mean a/b."""
    acc = np.zeros((4, y.shape[0]))
    ratio = np.zeros(y.shape[0])
    for (a_mm, b_mm), side in zip(_hertz(table, float(Q), young, nu), ("left", "right"),
                                  strict=True):
        a, b = _at(table, a_mm, y), _at(table, b_mm, y)
        bad = ~(np.isfinite(a) & np.isfinite(b))
        if bad.any():
            raise ValueError(f"{where}: the {side} contact is not Hertzian (conformal) at "
                             f"y = {y[bad][0]:.2f} mm inside the motion: no creep "
                             "coefficients (creep=False keeps the point's)")
        r = a / b
        out = (r < 0.1) | (r > 10.0)
        if out.any():
            raise ValueError(f"{where}: the {side} contact ellipse at y = {y[out][0]:.2f} mm "
                             f"has a/b = {r[out][0]:.3g}, outside Kalker's table (0.1..10): "
                             "no creep coefficients (creep=False keeps the point's)")
        cc = creep_coefficients(a, b, poisson=nu, shear_modulus_pa=G)
        acc += [np.mean(f, axis=1) for f in (cc.f11_n, cc.f12_nm, cc.f22_nm2, cc.f33_n)]
        ratio += np.mean(r, axis=1)
    return acc / 2.0, ratio / 2.0


def mean_creep_coefficients(contact, wheel_load_n: float,
                            amplitude_mm: float = DEFAULT_AMPLITUDE_MM, *,
                            method: str = "en15302", poisson: float = DEFAULT_POISSON,
                            shear_modulus_pa: float = DEFAULT_SHEAR_MODULUS_PA) -> dict:
    """Creep coefficients of one wheel load, averaged over the motion as :func:`linearise` does.

    Parameters
    ----------
    contact : str, ContactSpec or ContactTable
        The pair.
    wheel_load_n : float
        Static wheel load, N (> 0).
    amplitude_mm : float
        Amplitude of the motion, mm.
    method, poisson, shear_modulus_pa
        As :func:`linearise`.

    Returns
    -------
    dict
        ``f11_n``, ``f12_nm``, ``f22_nm2``, ``f33_n`` per wheel and the mean ``a_over_b``.

    Raises
    ------
    ValueError
        As :func:`linearise`, or a load that is not a positive finite number.
    """
    q = float(wheel_load_n)
    if not math.isfinite(q) or q <= 0:
        raise ValueError(f"mean_creep_coefficients: wheel_load_n must be > 0 (N), got "
                         f"{wheel_load_n!r}")
    method, nu, G, table, _, _ = _prepared(contact, articulated(1), method, poisson,
                                           shear_modulus_pa, None, None)
    A = _amplitudes(amplitude_mm)[:1]
    cone = equivalent_conicity(table, A, method=method)
    y = cone.centre_mm[:, None] + A[:, None] * np.sin(2 * np.pi * np.arange(SAMPLES)
                                                      / SAMPLES)[None, :]
    f, ratio = _creep_means(table, y, q, 2.0 * G * (1.0 + nu), nu, G, "mean_creep_coefficients")
    return {"f11_n": float(f[0, 0]), "f12_nm": float(f[1, 0]), "f22_nm2": float(f[2, 0]),
            "f33_n": float(f[3, 0]), "a_over_b": float(ratio[0])}


# ----------------------------------------------------------------------------- the keys
def _rounded(v: float) -> float:
    return float(f"{v:.12g}")


def _mode(values):
    """The most frequent value (to 12 digits; the first of a tie), as first met."""
    counts: dict = {}
    first: dict = {}
    for v in values:
        counts[_rounded(v)] = counts.get(_rounded(v), 0) + 1
        first.setdefault(_rounded(v), v)
    return first[max(counts, key=lambda k: (counts[k], -list(counts).index(k)))]


def _element_keys(consist: Consist, per_truck: list[dict]) -> dict:
    """Base and per-element keys under which every truck of the consist reads its value."""
    trucks = consist.trucks
    names = per_truck[0].keys()
    conv = [i for i, t in enumerate(trucks) if t.kind == "conventional"]
    ends = [i for i, t in enumerate(trucks) if t.kind == "end"]
    inner = [i for i, t in enumerate(trucks) if t.kind not in ("conventional", "end")]
    keys: dict = {}
    for k in names:
        if len({_rounded(per_truck[i][k]) for i in conv}) > 1:
            raise ValueError(f"linearise: the conventional vehicles' trucks need different "
                             f"{k!r}, and per-element keys address articulated trucks only")
        if k == "w_app":
            if conv:
                keys["conventional.w_app"] = per_truck[conv[0]][k]
            if inner:
                keys["w_app"] = _mode(per_truck[i][k] for i in inner)
            if ends:
                keys["w_app_end"] = _mode(per_truck[i][k] for i in ends)
        elif conv:
            keys[k] = per_truck[conv[0]][k]
        else:
            keys[k] = _mode(per_truck[i][k] for i in range(len(trucks)))
    built = rebuild(consist, consist.params.replace(**keys))
    art = 0
    for i, t in enumerate(built.trucks):
        if t.kind == "conventional":
            continue
        art += 1
        for k in names:
            if _rounded(t.values[k]) != _rounded(per_truck[i][k]):
                keys[f"truck.{art}.{k}"] = per_truck[i][k]
    check = rebuild(consist, consist.params.replace(**keys))
    for i, t in enumerate(check.trucks):
        for k in names:
            if not math.isclose(t.values[k], per_truck[i][k], rel_tol=1e-9, abs_tol=1e-300):
                raise RuntimeError(f"linearise: {t.name} reads {k} = {t.values[k]!r} instead "
                                   f"of {per_truck[i][k]!r} (a defect of articss)")
    return keys


def _provenance(keys, geometry_text, consist, wheel_loads, axle_loads, coeff_text) -> dict:
    """One line per key: where its value comes from."""
    art = [i for i, t in enumerate(consist.trucks) if t.kind != "conventional"]
    kinds = {"conventional": [i for i, t in enumerate(consist.trucks)
                              if t.kind == "conventional"],
             "end": [i for i, t in enumerate(consist.trucks) if t.kind == "end"]}
    out = {}
    for key in keys:
        parts = key.split(".")
        name = parts[-1]
        if parts[0] == "truck":
            idx = [art[int(parts[1]) - 1]]
            where = consist.trucks[idx[0]].name
        elif parts[0] == "conventional":
            idx, where = kinds["conventional"], "the conventional vehicles' trucks"
        elif name == "w_app_end":
            idx, where = kinds["end"], "the Model II end trucks"
        else:
            idx, where = None, "the trucks without their own key"
        if name in _GEOMETRY:
            out[key] = geometry_text[name]
            continue
        loads = axle_loads if name in ("w_app", "w_app_end") else wheel_loads
        v = (keys[key] if name in ("w_app", "w_app_end") else None)
        if idx is None:  # a base key: the load whose value it is
            shown = (f"{1e-3 * v:.1f} kN" if v is not None else "the common load")
        else:
            shown = f"{1e-3 * float(loads[idx[0]]):.1f} kN"
        if name in ("w_app", "w_app_end"):
            out[key] = (f"static axle load of {where} from the masses, {shown} (both wheels, "
                        "the wheelset's weight included: eq. 2-5's W_app; contact.static_loads)")
        else:
            if idx is None:  # read by the conventional trucks and those without their own key
                readers = kinds["conventional"] + [i for n, i in enumerate(art, start=1)
                                                   if f"truck.{n}.{name}" not in keys]
                shown = ", ".join(sorted({f"{1e-3 * float(wheel_loads[i]):.1f} kN"
                                          for i in readers})) or shown
            out[key] = f"{coeff_text} at the static wheel load {shown} ({where})"
    return out


# ----------------------------------------------------------------------------- linearise
def _prepared(contact, consist, method, poisson, shear_modulus_pa, gauge_mm, wheel_radius_mm):
    where = "linearise"
    method = str(method).lower()
    if method not in METHODS:
        raise ValueError(f"{where}: unknown method {method!r}; known: {', '.join(METHODS)}")
    nu, G = float(poisson), float(shear_modulus_pa)
    if not 0.0 <= nu < 0.5:
        raise ValueError(f"{where}: poisson must be in [0, 0.5), got {poisson!r}")
    if not math.isfinite(G) or not 1e9 <= G <= 1e12:
        raise ValueError(f"{where}: shear_modulus_pa = {shear_modulus_pa!r} is not a metal's "
                         "(steel: 8.1e10 Pa); GPa given where Pa are expected?")
    table, name = _table_of(contact, gauge_mm, wheel_radius_mm)
    return method, nu, G, table, name, _consist_of(consist)


def _amplitudes(amplitude_mm) -> np.ndarray:
    try:
        A = np.atleast_1d(np.asarray(amplitude_mm, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"linearise: amplitude_mm must be a number (mm), got "
                         f"{amplitude_mm!r}") from None
    if A.ndim != 1 or A.size == 0 or not np.all(np.isfinite(A)) or np.any(A <= 0):
        raise ValueError(f"linearise: amplitude_mm must be finite and > 0 (mm), got "
                         f"{amplitude_mm!r}")
    return A


def linearise_amplitudes(contact, consist=None, amplitudes_mm=(DEFAULT_AMPLITUDE_MM,), *,
                         method: str = "en15302", poisson: float = DEFAULT_POISSON,
                         shear_modulus_pa: float = DEFAULT_SHEAR_MODULUS_PA,
                         creep: bool = True, loads: bool = True,
                         gauge_mm: float | None = None,
                         wheel_radius_mm: float | None = None) -> tuple[LinearisedContact, ...]:
    """:func:`linearise` at several amplitudes at once (one conicity and Hertz computation).

    Parameters
    ----------
    contact, consist
        As :func:`linearise`.
    amplitudes_mm : sequence of float
        Amplitudes, mm, each > 0 and below flange contact.
    method, poisson, shear_modulus_pa, creep, loads, gauge_mm, wheel_radius_mm
        As :func:`linearise`.

    Returns
    -------
    tuple of LinearisedContact
        One per amplitude, in order.

    Raises
    ------
    ValueError, TypeError
        As :func:`linearise`.
    """
    where = "linearise"
    method, nu, G, table, name, c_obj = _prepared(contact, consist, method, poisson,
                                                  shear_modulus_pa, gauge_mm, wheel_radius_mm)
    A = _amplitudes(amplitudes_mm)
    young = 2.0 * G * (1.0 + nu)
    try:
        cone = equivalent_conicity(table, A, method=method)
    except ValueError as exc:
        if "flange contact" in str(exc) or "table" in str(exc):
            limit = max_amplitude_mm(table, method)
            bad = A[A > limit]
            shown = f"{bad.max():g}" if bad.size else f"{A.max():g}"
            raise ValueError(f"{where}: amplitude {shown} mm of {name} reaches flange contact "
                             f"or leaves the contact table; the largest amplitude on the tread "
                             f"is {limit:g} mm") from None
        raise
    lam = np.asarray(cone.tan_gamma_e, float)
    c = np.asarray(cone.centre_mm, float)
    theta = 2 * np.pi * np.arange(SAMPLES) / SAMPLES
    s = np.sin(theta)[None, :]
    y = c[:, None] + A[:, None] * s
    lam_h = np.mean(_at(table, table.delta_r_mm, y) * s, axis=1) / A
    roll = np.asarray(table.roll_rad)
    rolled = roll if table.settings["roll"] else 0.0  # a rolled table's angles: track plane
    angle_l, angle_r = table.delta_l_rad - rolled, table.delta_r_rad + rolled
    if method == "en15302":
        scale = np.where(lam_h != 0, lam / np.where(lam_h != 0, lam_h, 1.0), 1.0)
    else:
        scale = np.ones_like(A)
    g_roll = scale * _gains(table, roll, c, A, y, s, method)
    g_angle = scale * _gains(table, 0.5 * (angle_l - angle_r), c, A, y, s, method)
    delta0 = np.mean(_at(table, 0.5 * (angle_l + angle_r), y), axis=1)
    r0 = 1e-3 * np.mean(_at(table, 0.5 * (table.r_l_mm + table.r_r_mm), y), axis=1)
    two = _at(table, (table.two_point_l | table.two_point_r).astype(float), y) > 0.5

    sl = static_loads(c_obj)
    wheel = np.asarray(sl.wheel_load_n, float)
    coeff = np.full((len(c_obj.trucks), 4, A.size), np.nan)
    ratio = np.full((len(c_obj.trucks), A.size), np.nan)
    if creep:
        done: dict = {}
        for i, Q in enumerate(wheel):
            key = _rounded(float(Q))
            if key not in done:
                done[key] = _creep_means(table, y, Q, young, nu, G, where)
            coeff[i], ratio[i] = done[key]

    desc = f"{name} (gauge {table.settings['gauge_mm']:g} mm)"
    how = {"en15302": "EN 15302", "harmonic": "describing-function",
           "regression": "regression"}[method]
    out = []
    for k, a_k in enumerate(A):
        per_truck = []
        for i, t in enumerate(c_obj.trucks):
            a_m = t.values["a"]
            vals = {"conicity": float(lam[k]), "gamma": a_m * 1e3 * float(g_roll[k]),
                    "delta": a_m * 1e3 * float(g_angle[k]), "delta0": float(delta0[k]),
                    "r0": float(r0[k])}
            if creep:
                vals.update(zip(_CREEP, (float(x) for x in coeff[i, :, k]), strict=True))
            if loads:
                vals["w_app"] = float(sl.axle_load_n[i])
            per_truck.append(vals)
        keys = _element_keys(c_obj, per_truck)
        centre = 0.0 if abs(c[k]) < 5e-4 else float(c[k])
        osc = f"over the {a_k:g} mm motion about y = {centre:.3f} mm"
        scaled = (f", scaled by tan_gamma_e/lambda_h = {scale[k]:.4f}"
                  if method == "en15302" else "")
        gain = "least-squares slope" if method == "regression" else "first-harmonic gain"
        geometry_text = {
            "conicity": f"{how} equivalent conicity of {desc} at {a_k:g} mm",
            "gamma": f"a x {gain} of the wheelset roll of {desc} {osc}{scaled} (eq. 2-2)",
            "delta": f"a x {gain} of (delta_l - delta_r)/2 of {desc} {osc}{scaled} (eq. 2-2)",
            "delta0": f"mean contact angle of {desc} {osc}",
            "r0": f"mean rolling radius of {desc} {osc}",
        }
        coeff_text = (f"Kalker (Hertz ellipse of {desc}, nu {nu:g}, G {G:.3g} Pa; mean over the "
                      f"{a_k:g} mm motion and both wheels)")
        prov = _provenance(keys, geometry_text, c_obj, wheel, sl.axle_load_n, coeff_text)
        notes = list(cone.notes)
        lo, hi = float(y[k].min()), float(y[k].max())
        inside = [j for j in table.jumps_mm if lo <= j <= hi]
        if inside:
            notes.append("the contact jumps inside the motion at y = "
                         + ", ".join(f"{j:g}" for j in inside) + " mm: the linear parameters "
                         "average two contact zones")
        if two[k].any():
            notes.append("near two-point contact inside the motion (a second zone within "
                         f"{table.settings['two_point_tol_mm']:g} mm): one contact point is "
                         "used")
        out.append(LinearisedContact(
            MappingProxyType(keys), MappingProxyType(prov), name,
            MappingProxyType(dict(table.settings)), float(a_k), float(c[k]), method,
            float(lam[k]), float(lam_h[k]), 1e3 * float(g_roll[k]), 1e3 * float(g_angle[k]),
            float(delta0[k]), float(r0[k]), table.e_mm, table.flange_contact_mm,
            tuple(t.name for t in c_obj.trucks),
            np.array([p["gamma"] for p in per_truck]),
            np.array([p["delta"] for p in per_truck]), wheel.copy(),
            np.asarray(sl.axle_load_n, float).copy(), coeff[:, 0, k].copy(),
            coeff[:, 1, k].copy(), coeff[:, 2, k].copy(), coeff[:, 3, k].copy(),
            ratio[:, k].copy(), nu, G, young, bool(creep), bool(loads), tuple(notes)))
    return tuple(out)


def linearise(contact, consist=None, *, amplitude_mm: float = DEFAULT_AMPLITUDE_MM,
              method: str = "en15302", poisson: float = DEFAULT_POISSON,
              shear_modulus_pa: float = DEFAULT_SHEAR_MODULUS_PA, creep: bool = True,
              loads: bool = True, gauge_mm: float | None = None,
              wheel_radius_mm: float | None = None) -> LinearisedContact:
    """The lateral model's wheel-rail parameters of a contact at one amplitude.

    Parameters
    ----------
    contact : str, ContactSpec or ContactTable
        The pair: ``"S1002/60E1/40"`` (:func:`articss.contact.parse_contact`), a spec, or a
        contact table (:func:`articss.contact.contact_geometry`, any options).
    consist : Consist or ModelPoint, optional
        Whose masses give the loads and whose trucks get the keys (default the baseline
        10-car Model II consist).
    amplitude_mm : float
        Amplitude of the lateral motion, mm, > 0 and below flange contact (default 3 mm,
        EN 15302's reference).
    method : {"en15302", "harmonic", "regression"}
        Linearisation: the conicity method of :func:`articss.contact.equivalent_conicity`;
        ``gamma`` and ``delta`` use the same oscillation (module docstring).
    poisson : float
        Poisson's ratio of wheel and rail (Hertz and Kalker), default 0.28.
    shear_modulus_pa : float
        Shear modulus G, Pa (default 8.1e10); Hertz takes ``E = 2 G (1 + poisson)``.
    creep : bool
        Set ``f11 f12 f22 f33`` from Hertz and Kalker (default); False keeps the consist's.
    loads : bool
        Set ``w_app`` to the static axle loads (default); False keeps the consist's.
    gauge_mm, wheel_radius_mm : float, optional
        Gauge and nominal wheel radius of a spec (default the spec's: 1435, 460 mm).

    Returns
    -------
    LinearisedContact
        ``.keys`` for :func:`articss.load_parameters` / ``ModelPoint.replace``, with
        ``.provenance`` and every intermediate value.

    Raises
    ------
    ValueError
        One line: an unknown profile or method, an amplitude that is not a positive number or
        whose motion reaches flange contact (the largest allowed is named), a contact that is
        not Hertzian or an ellipse outside Kalker's table inside the motion.
    TypeError
        ``contact`` or ``consist`` of the wrong kind.

    See Also
    --------
    linearise_amplitudes : several amplitudes at once.
    articss.models.factory.ModelPoint.with_contact : the same, applied to a parameter point.
    articss.studies.hunting.quasi_linear_hunting : the critical speed over the amplitude.
    """
    if np.ndim(amplitude_mm) != 0:
        raise ValueError(f"linearise: amplitude_mm must be one number (mm), got "
                         f"{amplitude_mm!r}; linearise_amplitudes takes several")
    return linearise_amplitudes(contact, consist, [_amplitudes(amplitude_mm)[0]],
                                method=method, poisson=poisson,
                                shear_modulus_pa=shear_modulus_pa, creep=creep, loads=loads,
                                gauge_mm=gauge_mm, wheel_radius_mm=wheel_radius_mm)[0]
