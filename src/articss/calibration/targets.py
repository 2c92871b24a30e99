"""Calibration targets and free parameters: what a model is updated to, and what may move.

A :class:`Target` is one measured or reported number of one consist (its ``n_cars``,
``model`` and ``overrides``), with a tolerance and a weight. A :class:`FreeParameter` is a key
that the fit may change, with its bounds and the source of those bounds. Both can be read from a
TOML file (:func:`load_targets`); :func:`report_targets` gives every lateral number of the report
and its vertical modal ranges, and :data:`PLAUSIBLE_RANGES` the physically plausible ranges of the
parameters the report does not document.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from ..parameters import ParameterError, Parameters, load_parameters
from ..results import result_dict

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["KINDS", "Target", "FreeParameter", "load_targets", "report_targets",
           "PLAUSIBLE_RANGES", "plausible_free"]

#: Target kinds: quantity, unit.
KINDS: Mapping[str, tuple[str, str]] = MappingProxyType({
    "critical_speed": ("critical speed (first crossing)", "km/h"),
    "critical_frequency": ("frequency of the critical mode at the critical speed", "Hz"),
    "critical_location": ("shortfall of the named element(s) in the critical mode: "
                          "1 - |x_e| / max|x| (0 when it is the largest)", "-"),
    "lateral_frequency": ("frequency of the least damped lateral mode at speed_kmh", "Hz"),
    "lateral_damping": ("damping ratio of the least damped lateral mode at speed_kmh", "-"),
    "vertical_frequency": ("frequency of a lightly damped car-body vertical mode", "Hz"),
    "vertical_damping": ("damping ratio of a lightly damped car-body vertical mode", "-"),
})

_SELECT = ("min", "max")


@dataclass(frozen=True)
class Target:
    """One number a calibrated model should reproduce.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    value : float
        The measured or reported value (unit of the kind; 0 for ``critical_location``).
    tolerance : float
        Absolute tolerance (unit of the kind): the target is met when the model is within it.
        The residual of the fit is ``weight * (model - value) / tolerance``.
    weight : float
        Relative weight (default 1); 0 keeps the target in the table but out of the fit.
    n_cars : int
        Articulated cars of the consist (default 10).
    model : str
        ``"II"`` (default) or ``"I"``.
    overrides : Mapping
        Parameter changes of this case (``{"conicity": 0.035}``); they take precedence over
        the free parameters (a free key overridden here has no effect on this target).
    element : tuple of str
        ``critical_location``: coordinate labels accepted as the largest element (any of).
    speed_kmh : float or None
        ``lateral_frequency`` / ``lateral_damping``: the speed of the modal test, km/h.
    select : str
        ``vertical_*``: ``"min"`` or ``"max"`` over the car-body modes (the ends of a reported
        range), or ``"rank:K"`` (the K-th car-body mode by frequency, from 1).
    vmin_kmh, vmax_kmh : float
        Critical-speed search range (default 20-600 km/h).
    name : str
        Label in the residual table.
    source : str
        Where the value comes from.
    """

    kind: str
    value: float
    tolerance: float
    weight: float = 1.0
    n_cars: int = 10
    model: str = "II"
    overrides: Mapping = field(default_factory=dict)
    element: tuple[str, ...] = ()
    speed_kmh: float | None = None
    select: str = "min"
    vmin_kmh: float = 20.0
    vmax_kmh: float = 600.0
    name: str = ""
    source: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"target kind must be one of {tuple(KINDS)}, got {self.kind!r}")
        for label, v in (("value", self.value), ("tolerance", self.tolerance),
                         ("weight", self.weight)):
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"target {self.name or self.kind}: {label} must be a number")
        if self.tolerance <= 0:
            raise ValueError(f"target {self.name or self.kind}: tolerance must be > 0")
        if self.weight < 0:
            raise ValueError(f"target {self.name or self.kind}: weight must be >= 0")
        if self.kind == "critical_location" and not self.element:
            raise ValueError(f"target {self.name or self.kind}: critical_location needs element")
        if self.kind.startswith("lateral_") and not self.speed_kmh:
            raise ValueError(f"target {self.name or self.kind}: {self.kind} needs speed_kmh")
        if self.kind.startswith("vertical_"):
            ok = self.select in _SELECT or (self.select.startswith("rank:")
                                            and self.select[5:].isdigit()
                                            and int(self.select[5:]) >= 1)
            if not ok:
                raise ValueError(f"target {self.name or self.kind}: select must be 'min', "
                                 f"'max' or 'rank:K', got {self.select!r}")
        object.__setattr__(self, "overrides", MappingProxyType(dict(self.overrides)))
        object.__setattr__(self, "element", tuple(self.element))
        if not self.name:
            object.__setattr__(self, "name", self.kind)

    @property
    def unit(self) -> str:
        """Unit of the target's quantity."""
        return KINDS[self.kind][1]

    @property
    def case(self) -> tuple:
        """Hashable key of the consist and overrides this target is computed on."""
        lateral = not self.kind.startswith("vertical_")
        return (("lateral" if lateral else "vertical"), self.n_cars, self.model,
                tuple(sorted(self.overrides.items())), self.vmin_kmh, self.vmax_kmh)

    def to_dict(self) -> dict:
        """JSON-ready description.

        Returns
        -------
        dict
            Every field but the search range, with ``unit`` after ``value`` (``overrides`` as
            a plain dict, ``element`` as a list).
        """
        return result_dict(self, ("name", "kind", "value", "unit", "tolerance", "weight",
                                  "n_cars", "model", "overrides", "element", "speed_kmh",
                                  "select", "source"))


@dataclass(frozen=True)
class FreeParameter:
    """A parameter the fit may change.

    Attributes
    ----------
    key : str
        Parameter key, as :meth:`articss.Parameters.replace` takes it (``"c_sy_end"``,
        ``"truck.last.k_py"``, ``"conventional.c_sy"``).
    lower, upper : float
        Bounds (SI). A parameter whose lower bound is > 0 is fitted in logarithmic
        coordinates (relative changes), otherwise linearly.
    source : str
        Where the bounds come from (written beside the fitted value).
    """

    key: str
    lower: float
    upper: float
    source: str = ""

    def __post_init__(self):
        if not (math.isfinite(self.lower) and math.isfinite(self.upper)):
            raise ValueError(f"free parameter {self.key}: bounds must be finite")
        if not self.upper > self.lower:
            raise ValueError(f"free parameter {self.key}: upper bound {self.upper} must "
                             f"exceed lower bound {self.lower}")

    @property
    def log(self) -> bool:
        """True when fitted in logarithmic coordinates (``lower > 0``)."""
        return self.lower > 0

    def to_unit(self, value: float) -> float:
        """Scaled coordinate in [0, 1] of a value.

        Parameters
        ----------
        value : float
            Parameter value (SI).

        Returns
        -------
        float
            0 at ``lower``, 1 at ``upper`` (logarithmic when :attr:`log`), clipped.
        """
        if self.log:
            u = math.log(max(value, self.lower) / self.lower) / math.log(self.upper / self.lower)
        else:
            u = (value - self.lower) / (self.upper - self.lower)
        return min(1.0, max(0.0, u))

    def from_unit(self, u: float) -> float:
        """Value of a scaled coordinate (inverse of :meth:`to_unit`).

        Parameters
        ----------
        u : float
            Scaled coordinate in [0, 1].

        Returns
        -------
        float
        """
        if self.log:
            return self.lower * (self.upper / self.lower) ** u
        return self.lower + u * (self.upper - self.lower)

    def dvalue_du(self, u: float) -> float:
        """Derivative of :meth:`from_unit`.

        Parameters
        ----------
        u : float
            Scaled coordinate.

        Returns
        -------
        float
        """
        if self.log:
            return self.from_unit(u) * math.log(self.upper / self.lower)
        return self.upper - self.lower

    def to_dict(self) -> dict:
        """JSON-ready description.

        Returns
        -------
        dict
            ``key``, ``lower``, ``upper``, ``log``, ``source``.
        """
        return result_dict(self, ("key", "lower", "upper", "log", "source"))


def parameter_value(params: Parameters, key: str) -> float:
    """Value of any key of :meth:`Parameters.replace` (base, section or per-element).

    Parameters
    ----------
    params : Parameters
    key : str

    Returns
    -------
    float
        For ``"truck.last.k_py"``: the element override, or the base value when not overridden.
    """
    parts = key.split(".")
    if len(parts) == 1:
        return float(params[key])
    if len(parts) == 2:
        return float(params.section(parts[0])[parts[1]])
    elem = params.elements.get(f"{parts[0]}.{parts[1]}", {})
    return float(elem[parts[2]]) if parts[2] in elem else float(params[parts[2]])


# ---------------------------------------------------------------------------- plausible ranges
#: Physically plausible ranges (SI) of the parameters the report does not document, with
#: their sources: ``key -> (lower, upper, source)``. Used by :func:`plausible_free` and by
#: ``examples/calibrate_report.py`` for the shipped ``report-calibrated`` set.
PLAUSIBLE_RANGES: Mapping[str, tuple[float, float, str]] = MappingProxyType({
    "c_sy_end": (2.0e4, 7.845e4,
                 "one secondary lateral damper of a high-speed bogie (~20 kN s/m, "
                 "docs/modelling.md) up to the shared truck's c_sy (two car ends)"),
    "k_sy_end": (1.785e5, 7.14e5,
                 "half to twice the shared truck's k_sy (report: 'identical suspension "
                 "characteristics'); air-spring lateral stiffness of that order"),
    "k_yaw_end": (8.8e4, 1.0e6,
                  "half the joint's k_jtm up to 1e6 N m/rad (air-spring yaw stiffness "
                  "2 k_x b^2 of a conventional bogie; docs/modelling.md tried 1e6)"),
    "c_yaw_end": (1.2e5, 9.6e5,
                  "half to four times the joint's c_jtm (conventional high-speed bogies "
                  "carry stronger yaw dampers than an articulation)"),
    "k_sz_end": (1.468e6, 5.872e6, "half to twice the shared truck's k_sz (roll stiffness)"),
    "c_sz_end": (1.965e4, 7.86e4, "half to twice the shared truck's c_sz (roll damping)"),
    "h3_end": (0.0, 0.73, "lateral connection from truck-cg height to twice the joint's h3"),
    "m_j_end": (0.0, 250.0, "no mass up to a full joint mass m_j at the end points"),
    "c_pz": (2.5e4, 3.92e4, "the two readings of the damaged Table 2-2 rows "
             "(docs/vertical.md): c_px/c_py's 2.5e4 and the first unlabelled row 3.92e4"),
    "i_cy": (9.7e5, 1.6e6, "uniform bar m_c L^2/12 (9.7e5) up to +65 % for end masses"),
    "i_ty": (2.0e3, 4.0e3, "m_t (l^2 + h^2)/12 of a 2.5-3.2 m frame, +-35 %"),
})


def plausible_free(keys: Sequence[str]) -> list[FreeParameter]:
    """Free parameters with the bounds of :data:`PLAUSIBLE_RANGES`.

    Parameters
    ----------
    keys : sequence of str
        Keys of :data:`PLAUSIBLE_RANGES`.

    Returns
    -------
    list of FreeParameter

    Raises
    ------
    KeyError
        For a key without a stated range.
    """
    out = []
    for k in keys:
        lo, hi, src = PLAUSIBLE_RANGES[k]
        out.append(FreeParameter(k, lo, hi, src))
    return out


# ---------------------------------------------------------------------------- files
_TARGET_FIELDS = {"kind", "value", "tolerance", "rel_tolerance", "weight", "n_cars", "model",
                  "overrides", "element", "speed_kmh", "select", "vmin_kmh", "vmax_kmh",
                  "name", "source"}


def target_from_dict(d: Mapping, defaults: Mapping | None = None) -> Target:
    """A :class:`Target` from a TOML table (``rel_tolerance`` allowed instead of ``tolerance``).

    Parameters
    ----------
    d : Mapping
        The ``[[target]]`` table.
    defaults : Mapping, optional
        The file's ``[defaults]`` table, applied first.

    Returns
    -------
    Target
    """
    t = {**dict(defaults or {}), **dict(d)}
    unknown = sorted(set(t) - _TARGET_FIELDS)
    if unknown:
        raise ValueError(f"target {t.get('name', '?')}: unknown field(s) {', '.join(unknown)}")
    if "kind" not in t:
        raise ValueError(f"target {t.get('name', '?')}: missing 'kind'")
    if t["kind"] == "critical_location":
        t.setdefault("value", 0.0)
        t.setdefault("tolerance", 0.1)
        el = t.get("element", ())
        t["element"] = (el,) if isinstance(el, str) else tuple(el)
    rel = t.pop("rel_tolerance", None)
    if "value" not in t:
        raise ValueError(f"target {t.get('name', '?')}: missing 'value'")
    if rel is not None:
        if "tolerance" in d:
            raise ValueError(f"target {t.get('name', '?')}: give tolerance or rel_tolerance")
        t["tolerance"] = abs(float(rel) * float(t["value"]))
    if "tolerance" not in t:
        raise ValueError(f"target {t.get('name', '?')}: missing 'tolerance' or "
                         "'rel_tolerance'")
    return Target(**t)


def load_targets(path) -> tuple[list[Target], list[FreeParameter]]:
    """Read targets (and optionally free parameters) from a TOML file.

    The file holds ``[[target]]`` tables (fields of :class:`Target`; ``rel_tolerance`` may
    replace ``tolerance``), an optional ``[defaults]`` table applied to every target and
    optional ``[free.KEY]`` tables with ``lower``, ``upper`` and ``source``::

        [defaults]
        n_cars = 10

        [[target]]
        name = "measured hunting speed"
        kind = "critical_speed"
        value = 311.0
        rel_tolerance = 0.03

        [free.c_sy_end]
        lower = 2.0e4
        upper = 7.845e4
        source = "damper catalogue"

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    targets : list of Target
    free : list of FreeParameter
        Empty when the file has no ``[free]`` tables.

    Raises
    ------
    ValueError
        Unreadable or invalid file, unknown fields, no targets.
    """
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise ValueError(f"cannot read targets file {path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"targets file {path} is not valid TOML: {exc}") from None
    unknown = sorted(set(data) - {"target", "defaults", "free"})
    if unknown:
        raise ValueError(f"targets file {path}: unknown table(s) {', '.join(unknown)}")
    rows = data.get("target", [])
    if not rows:
        raise ValueError(f"targets file {path} has no [[target]] tables")
    targets = [target_from_dict(r, data.get("defaults")) for r in rows]
    free = [FreeParameter(k, float(v["lower"]), float(v["upper"]), str(v.get("source", "")))
            for k, v in data.get("free", {}).items()]
    return targets, free


# ---------------------------------------------------------------------------- the report
def report_targets(speed_rel_tol: float = 0.03, frequency_rel_tol: float = 0.05,
                   include_vertical: bool = True) -> list[Target]:
    """Every lateral number of the report, and its vertical modal ranges, as targets.

    Table 2-3 (five conicities: critical speed, frequency, critical-mode location), §2.5.2
    (yaw stiffness, damping and both set to 0), §2.5.3 (wheelset mass 1000 kg), §2.5.6 (5 cars
    "almost the same" as 10), and the range of Table 3-3 (car-body modes 1.19-2.1 Hz,
    ζ 0.155-0.26). Values from :data:`articss.calibration.report_values.REPORT_VALUES`.

    Parameters
    ----------
    speed_rel_tol : float
        Relative tolerance of the critical speeds (default 3 %, the acceptance of issue 12).
    frequency_rel_tol : float
        Relative tolerance of the frequencies (default 5 %).
    include_vertical : bool
        Also the vertical modal-range targets.

    Returns
    -------
    list of Target
    """
    from .report_values import REPORT_VALUES

    rv = REPORT_VALUES
    out: list[Target] = []
    locations = {0.015: ("joint10.y",), 0.025: ("truck10.y",), 0.035: ("truck9.y",),
                 0.045: ("truck11.ws1.y",), 0.055: ("truck11.ws1.y",)}
    for lam, (v, where, f) in rv["table_2_3"].items():
        ov = {"conicity": lam}
        tag = f"T2-3 lambda={lam:g}"
        out.append(Target("critical_speed", v, speed_rel_tol * v, overrides=ov,
                          name=f"{tag} speed", source="report Table 2-3"))
        out.append(Target("critical_frequency", f, frequency_rel_tol * f, overrides=ov,
                          name=f"{tag} frequency", source="report Table 2-3"))
        out.append(Target("critical_location", 0.0, 0.1, weight=0.5, overrides=ov,
                          element=locations[lam], name=f"{tag} location",
                          source=f"report Table 2-3: {where}"))
    yaw = rv["yaw"]
    zero_k = {"k_jtf": 0.0, "k_jtm": 0.0, "k_yaw_end": 0.0}
    zero_c = {"c_jtf": 0.0, "c_jtm": 0.0, "c_yaw_end": 0.0}
    for key, ov, label in (("zero_stiffness_kmh", zero_k, "k_jt = 0"),
                           ("zero_damping_kmh", zero_c, "C_jt = 0"),
                           ("zero_both_kmh", {**zero_k, **zero_c}, "k_jt = C_jt = 0")):
        v = yaw[key]
        out.append(Target("critical_speed", v, speed_rel_tol * v, overrides=ov,
                          name=f"{label} speed", source="report §2.5.2.1"))
    v = rv["masses"]["m_w_1000_kmh"]
    out.append(Target("critical_speed", v, speed_rel_tol * v, overrides={"m_w": 1000.0},
                      name="m_w = 1000 kg speed", source="report §2.5.3 ('about 378')"))
    v = rv["baseline"]["critical_speed_kmh"]
    out.append(Target("critical_speed", v, speed_rel_tol * v, n_cars=5,
                      name="5 cars speed", source="report §2.5.6: 5 cars 'almost the same' "
                      "as 10 (311 km/h)"))
    if include_vertical:
        vm = rv["vertical_modes"]
        for kind, sel, val, tol, label in (
                ("vertical_frequency", "min", vm["f_min_hz"], 0.06, "lowest body-mode f"),
                ("vertical_frequency", "max", vm["f_max_hz"], 0.1, "highest body-mode f"),
                ("vertical_damping", "min", vm["zeta_min"], 0.02, "smallest body-mode zeta"),
                ("vertical_damping", "max", vm["zeta_max"], 0.03, "largest body-mode zeta")):
            out.append(Target(kind, val, tol, select=sel, name=label,
                              source="report Table 3-3 and §3 text (range)"))
    return out


def base_parameters(params) -> Parameters:
    """The base parameter set: a :class:`Parameters`, a file or set name, or None (baseline).

    Parameters
    ----------
    params : Parameters, str, pathlib.Path or None

    Returns
    -------
    Parameters
    """
    if params is None or isinstance(params, (str, Path)):
        return load_parameters(params)
    if not isinstance(params, Parameters):
        raise ParameterError(f"params must be a Parameters, a file or None, got "
                             f"{type(params).__name__}")
    return params
