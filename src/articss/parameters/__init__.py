"""Parameter sets: loading, validation, per-element overrides.

A parameter set is the report's Table 2-2 in SI units, one key per symbol of the report's
nomenclature in lowercase (``m_c``, ``k_py``, ``f11``, ...), plus

* optional end-of-consist keys (``k_sy_end``, ...) that default to their inner counterpart,
* a ``[conventional]`` section (conventional vehicles of mixed consists),
* a ``[coupler]`` section (coupling of a conventional vehicle to its neighbour),
* per-element override sections ``[car.N]``, ``[truck.N]``, ``[joint.N]`` where ``N`` is a
  1-based index counted from the front of the articulated set, or ``first`` / ``last``,
* ``[nonlinear.<kind>]`` sections: nonlinear characteristics of the suspension elements,
  kept as given (numbers and ``[x, F]`` curves) and checked by the nonlinear consist
  (:mod:`articss.nonlinear.elements`), which alone uses them.

The built-in baseline is ``articss/data/baseline.toml``; its comments give each value's source.
"""

from __future__ import annotations

import difflib
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from types import MappingProxyType

from ..results import jsonable

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "ParameterError",
    "ParameterScaleWarning",
    "warn_scale",
    "Parameters",
    "load_parameters",
    "baseline_path",
    "named_set_path",
    "NAMED_SETS",
    "BASE_KEYS",
    "OPTION_KEYS",
    "UNITS",
    "INHERIT",
    "SECTION_SPEC",
    "SPEC",
    "SCALE_FACTOR",
    "LENGTH_FACTOR",
    "CONTACT_BOUND",
    "CONTACT_ANGLE_BOUND",
    "scale_problems",
    "read_toml",
    "unknown_parameter",
    "CAR_KEYS",
    "TRUCK_KEYS",
    "JOINT_KEYS",
]


class ParameterError(ValueError):
    """A parameter key or value is invalid (unknown key, NaN, non-positive mass, ...)."""


class ParameterScaleWarning(UserWarning):
    """A parameter value far outside the physical scale of the baseline
    (:func:`scale_problems`): the analyses run, but their numbers may be round-off."""


# The key tables (units, rules, inheritance, per-element keys) are data of their own module.
from .spec import (  # noqa: E402
    BASE_KEYS,
    CAR_KEYS,
    ELEMENT_KEYS,
    INHERIT,
    JOINT_KEYS,
    OPTION_KEYS,
    SECTION_SPEC,
    SPEC,
    TRUCK_KEYS,
    UNITS,
)


def baseline_path() -> Path:
    """Path of the built-in baseline parameter file (report Table 2-2).

    Returns
    -------
    pathlib.Path
        Location of ``baseline.toml`` inside the installed package.
    """
    return Path(str(resources.files("articss") / "data" / "baseline.toml"))


#: Parameter sets shipped with articss, by name (``load_parameters(name)``, ``--params name``):
#: the documented ``baseline`` (the default: the report's Table 2-2 and the documented
#: readings of ``docs/modelling.md``) and ``report-calibrated`` (the baseline with the
#: undocumented keys fitted to every reported number, ``docs/calibration.md``; a file of the
#: differences only).
NAMED_SETS: Mapping[str, str] = MappingProxyType({
    "baseline": "baseline.toml",
    "report-calibrated": "report-calibrated.toml",
})


def named_set_path(name: str) -> Path:
    """Path of a shipped parameter set.

    Parameters
    ----------
    name : str
        A key of :data:`NAMED_SETS` (``"baseline"``, ``"report-calibrated"``).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    ParameterError
        For an unknown name.
    """
    if name not in NAMED_SETS:
        raise _unknown(name, NAMED_SETS, "shipped parameter sets")
    return Path(str(resources.files("articss") / "data" / NAMED_SETS[name]))


def unknown_parameter(key: str, valid, where: str) -> ParameterError:
    """The one-line error for an unknown key, naming the closest valid ones.

    Parameters
    ----------
    key : str
        The key that was given.
    valid : iterable of str
        The keys that would have been accepted.
    where : str
        Where it was given (``"section [nonlinear.secondary_lateral]"``).

    Returns
    -------
    ParameterError
        To be raised by the caller.
    """
    return _unknown(key, valid, where)


def _unknown(key: str, valid, where: str) -> ParameterError:
    close = difflib.get_close_matches(key, sorted(valid), n=3, cutoff=0.5)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    return ParameterError(f"unknown parameter {key!r} in {where}{hint}")


def _check_value(key: str, value, rule: str) -> float:
    if isinstance(value, bool):
        raise ParameterError(f"parameter {key!r}: {value!r} is not a number")
    if not isinstance(value, (int, float)):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {key!r}: {value!r} is not a number") from None
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"parameter {key!r}: value {value} is not finite")
    if rule == "pos" and value <= 0.0:
        raise ParameterError(f"parameter {key!r}: must be > 0, got {value}")
    if rule == "nonneg" and value < 0.0:
        raise ParameterError(f"parameter {key!r}: must be >= 0, got {value}")
    return value


def _parse_element_section(name: str) -> tuple[str, str]:
    kind, _, idx = name.partition(".")
    if kind not in ELEMENT_KEYS or not idx:
        raise ParameterError(f"unknown section {name!r}")
    if idx not in ("first", "last"):
        try:
            if int(idx) < 1:
                raise ValueError
        except ValueError:
            raise ParameterError(
                f"section {name!r}: index must be a positive integer, 'first' or 'last'"
            ) from None
    return kind, idx


@dataclass(frozen=True)
class Parameters:
    """A validated parameter set (SI units).

    Use :func:`load_parameters` to build one. Base values are read with ``params["k_py"]`` or
    ``params.k_py``; per-element values with :meth:`car`, :meth:`truck`, :meth:`joint`.

    Attributes
    ----------
    values : Mapping[str, float]
        Base values, by key (see ``articss.parameters.UNITS`` for units).
    sections : Mapping[str, Mapping[str, float]]
        ``conventional`` and ``coupler`` values.
    elements : Mapping[str, Mapping[str, float]]
        Per-element overrides keyed ``"car.3"``, ``"truck.last"``, ``"joint.first"``...
    source : str
        Where the set came from (file path, plus ``"+overrides"`` when changed).
    nonlinear : Mapping[str, Mapping[str, object]]
        ``[nonlinear.<kind>]`` characteristics by element kind: numbers, and curves as tuples
        of ``(x, F)`` pairs (checked by :mod:`articss.nonlinear.elements`; unused by the
        linear models).
    """

    values: Mapping[str, float]
    sections: Mapping[str, Mapping[str, float]]
    elements: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    source: str = "<memory>"
    nonlinear: Mapping[str, Mapping[str, object]] = field(default_factory=dict)

    def __getitem__(self, key: str) -> float:
        if key in self.values:
            return self.values[key]
        if key in INHERIT:
            return self.values[INHERIT[key]]
        raise _unknown(key, SPEC, "parameter set")

    def __getattr__(self, key: str) -> float:
        if key.startswith("_"):
            raise AttributeError(key)
        try:
            return self[key]
        except ParameterError as exc:
            raise AttributeError(str(exc)) from None

    def section(self, name: str) -> Mapping[str, float]:
        """Values of the ``conventional`` or ``coupler`` section.

        Parameters
        ----------
        name : str
            ``"conventional"`` or ``"coupler"``.

        Returns
        -------
        Mapping[str, float]
        """
        if name not in SECTION_SPEC:
            raise _unknown(name, SECTION_SPEC, "sections")
        return self.sections[name]

    def _element(self, kind: str, index: int, count: int) -> dict[str, float]:
        if not 1 <= index <= count:
            raise ParameterError(f"{kind} index {index} out of range 1..{count}")
        keys = ELEMENT_KEYS[kind]
        out = {k: self[k] for k in keys if k in self.values}
        for tag in _tags(index, count):
            out.update(self.elements.get(f"{kind}.{tag}", {}))
        return out

    def overridden(self, kind: str, index: int, count: int) -> set[str]:
        """Keys set explicitly for one element by ``[kind.N]``, ``[kind.first]``/``[kind.last]``.

        Parameters
        ----------
        kind : {"car", "truck", "joint"}
        index : int
            1-based element number.
        count : int
            Number of such elements.

        Returns
        -------
        set of str
        """
        out: set[str] = set()
        for tag in _tags(index, count):
            out |= set(self.elements.get(f"{kind}.{tag}", {}))
        return out

    def car(self, index: int, count: int) -> dict[str, float]:
        """Values for articulated car ``index`` (1-based, from the front) of ``count`` cars.

        Parameters
        ----------
        index : int
            Car number, 1 = front car.
        count : int
            Number of articulated cars.

        Returns
        -------
        dict
            The car keys (``CAR_KEYS``) with any ``[car.N]`` overrides applied.
        """
        return self._element("car", index, count)

    def truck(self, index: int, count: int) -> dict[str, float]:
        """Values for truck ``index`` (1-based, from the front) of ``count`` trucks.

        Parameters
        ----------
        index : int
            Truck number, 1 = front truck.
        count : int
            Number of trucks of the articulated set.

        Returns
        -------
        dict
            The truck keys (``TRUCK_KEYS``) with any ``[truck.N]`` overrides applied.
        """
        return self._element("truck", index, count)

    def joint(self, index: int, count: int) -> dict[str, float]:
        """Values for joint ``index`` (1-based) of ``count`` joints (``m_j``).

        Parameters
        ----------
        index : int
            Joint number, 1 = front joint.
        count : int
            Number of joints (cars + 1).

        Returns
        -------
        dict
        """
        return self._element("joint", index, count)

    def replace(self, **overrides) -> Parameters:
        """Return a copy with some values changed (validated like :func:`load_parameters`).

        Parameters
        ----------
        **overrides
            ``key=value`` for base keys; ``"conventional.m_c"``, ``"coupler.k_y"``,
            ``"car.3.m_c"``, ``"truck.last.w_app"`` (pass them with ``**{...}``) for sections
            and elements.

        Returns
        -------
        Parameters
        """
        if not overrides:
            return self
        values = dict(self.values)
        sections = {k: dict(v) for k, v in self.sections.items()}
        elements = {k: dict(v) for k, v in self.elements.items()}
        nonlinear = {k: dict(v) for k, v in self.nonlinear.items()}
        for key, value in overrides.items():
            if key.startswith("nonlinear."):
                _apply_nonlinear(key, value, nonlinear)
            else:
                _apply(key, value, values, sections, elements)
        return _freeze(values, sections, elements, self.source.split("+")[0] + "+overrides",
                       nonlinear)

    def to_dict(self) -> dict:
        """Plain nested dictionary (TOML-shaped, JSON-ready) of the whole set.

        Returns
        -------
        dict
            The base values, then one table per section and per element.
        """
        out = {**self.values, **self.sections, **self.elements}
        if self.nonlinear:
            out["nonlinear"] = {k: {kk: ([list(p) for p in vv] if isinstance(vv, tuple) else vv)
                                    for kk, vv in v.items()} for k, v in self.nonlinear.items()}
        return jsonable(out)

    def __repr__(self) -> str:
        return f"Parameters(source={self.source!r}, {len(self.values)} values)"


def _tags(index: int, count: int) -> list[str]:
    """Section tags that address element ``index`` of ``count``, weakest first, so that an
    explicit ``car.3`` beats ``car.last`` for a 3-car consist."""
    tags = []
    if index == 1:
        tags.append("first")
    if index == count:
        tags.append("last")
    tags.append(str(index))
    return tags


def _apply(key: str, value, values: dict, sections: dict, elements: dict) -> None:
    parts = key.split(".")
    if len(parts) == 1:
        if key not in SPEC:
            raise _unknown(key, SPEC, "parameter set")
        values[key] = _check_value(key, value, SPEC[key][2])
    elif len(parts) == 2 and parts[0] in SECTION_SPEC:
        spec = SECTION_SPEC[parts[0]]
        if parts[1] not in spec:
            raise _unknown(parts[1], spec, f"section [{parts[0]}]")
        sections[parts[0]][parts[1]] = _check_value(key, value, spec[parts[1]][2])
    elif len(parts) == 3:
        kind, idx = _parse_element_section(f"{parts[0]}.{parts[1]}")
        keys = ELEMENT_KEYS[kind]
        if parts[2] not in keys:
            raise _unknown(parts[2], keys, f"section [{kind}.{idx}]")
        elements.setdefault(f"{kind}.{idx}", {})[parts[2]] = _check_value(
            key, value, SPEC[parts[2]][2]
        )
    else:
        raise _unknown(key, list(SPEC) + list(SECTION_SPEC), "parameter set")


def _check_creep(values: Mapping, elements: Mapping) -> None:
    """Refuse one of the creep coefficients f11, f33 at 0 while the other is not.

    Kalker's coefficients are the contact's shear modulus times its area times his factors:
    they vanish together with the contact. Both 0 removes creep (a structural check: no
    guidance, no hunting); one alone is no contact at all, and the creep ratio f11/f33 of
    the kinematic truck frequency divides by it. Checked on the base values and on every
    truck section over them.
    """
    for where, vals in [("", values)] + [
            (f" in [{name}]", {**values, **over}) for name, over in elements.items()
            if name.startswith("truck.") and ({"f11", "f33"} & set(over))]:
        f11, f33 = vals.get("f11"), vals.get("f33")
        if f11 is None or f33 is None or (f11 > 0) == (f33 > 0):
            continue
        zero, other, val = ("f33", "f11", f11) if f33 == 0 else ("f11", "f33", f33)
        raise ParameterError(
            f"parameter {zero!r}{where}: 0 while {other} = {val:g} N is not a wheel on a rail "
            "(Kalker's creep coefficients vanish together, with the contact area; the creep "
            f"ratio f11/f33 divides by f33); give {zero} > 0, or set f11, f12, f22 and f33 "
            "all to 0 to remove creep")


def _nonlinear_value(key: str, value):
    """A ``[nonlinear]`` entry as given: a finite number, or a curve of ``[x, F]`` pairs."""
    if isinstance(value, (list, tuple)):
        pairs = []
        for i, pt in enumerate(value):
            if not (isinstance(pt, (list, tuple)) and len(pt) == 2):
                raise ParameterError(f"parameter {key!r}: point {i + 1} is not an [x, F] pair")
            pairs.append(tuple(_check_value(f"{key}[{i + 1}]", x, "any") for x in pt))
        return tuple(pairs)
    return _check_value(key, value, "any")


def _apply_nonlinear(key: str, value, nonlinear: dict) -> None:
    parts = key.split(".")
    if len(parts) != 3 or parts[0] != "nonlinear":
        raise ParameterError(f"parameter {key!r}: nonlinear characteristics are addressed as "
                             "'nonlinear.<element kind>.<key>'")
    nonlinear.setdefault(parts[1], {})[parts[2]] = _nonlinear_value(key, value)


def _freeze(values, sections, elements, source, nonlinear=None) -> Parameters:
    missing = sorted(BASE_KEYS - set(values))
    if missing:
        raise ParameterError(f"parameter set is missing keys: {', '.join(missing)}")
    _check_creep(values, elements)
    for name, spec in SECTION_SPEC.items():
        absent = sorted(set(spec) - set(sections.get(name, {})))
        # Optional section keys default from the base set where one exists.
        for k in absent:
            if k in ("k_sz", "c_sz", "i_cy") and k in values:
                sections.setdefault(name, {})[k] = values[k]
            elif k in ("k_z", "c_z"):
                sections.setdefault(name, {})[k] = 0.0
            else:
                raise ParameterError(f"section [{name}] is missing key {k!r}")
    return Parameters(
        values=MappingProxyType(dict(values)),
        sections=MappingProxyType({k: MappingProxyType(dict(v)) for k, v in sections.items()}),
        elements=MappingProxyType({k: MappingProxyType(dict(v)) for k, v in elements.items()}),
        source=source,
        nonlinear=MappingProxyType({k: MappingProxyType(dict(v))
                                    for k, v in (nonlinear or {}).items()}),
    )


def _from_toml(data: dict, source: str, base: Parameters | None) -> Parameters:
    values = dict(base.values) if base else {}
    sections = {k: dict(v) for k, v in base.sections.items()} if base else {}
    for name in SECTION_SPEC:
        sections.setdefault(name, {})
    elements = {k: dict(v) for k, v in base.elements.items()} if base else {}
    nonlinear = {k: dict(v) for k, v in base.nonlinear.items()} if base else {}
    for key, value in data.items():
        if isinstance(value, dict):
            if key == "nonlinear":
                for kind, table in value.items():
                    if not isinstance(table, dict):
                        raise ParameterError(f"section [nonlinear.{kind}] must be a table")
                    for nk, nv in table.items():
                        _apply_nonlinear(f"nonlinear.{kind}.{nk}", nv, nonlinear)
            elif key in SECTION_SPEC:
                for sk, sv in value.items():
                    _apply(f"{key}.{sk}", sv, values, sections, elements)
            elif key in ELEMENT_KEYS:
                # TOML parses [car.3] as {"car": {"3": {...}}}
                for idx, table in value.items():
                    if not isinstance(table, dict):
                        raise ParameterError(f"section [{key}.{idx}] must be a table")
                    for ek, ev in table.items():
                        _apply(f"{key}.{idx}.{ek}", ev, values, sections, elements)
            else:
                raise _unknown(key, list(SECTION_SPEC) + list(ELEMENT_KEYS) + ["nonlinear"],
                               source)
        else:
            _apply(key, value, values, sections, elements)
    return _freeze(values, sections, elements, source, nonlinear)


def read_toml(path, what: str = "file") -> dict:
    """Read a TOML file; every way it can fail is one error naming the file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the message (``"parameter file"``, ``"targets file"``).

    Returns
    -------
    dict
        The parsed tables.

    Raises
    ------
    ParameterError
        An empty path, a file that cannot be read (missing, a directory, no permission),
        text that is not UTF-8 (TOML's encoding) or not valid TOML; the message names the
        file.
    """
    if not str(path).strip():
        raise ParameterError(f"{what}: empty file name")
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise ParameterError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise ParameterError(
            f"{what} {path} is not UTF-8 text (byte 0x{raw[exc.start]:02x} on line {line}); "
            "TOML files are UTF-8: save it with that encoding") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{what} {path} is not valid TOML: {exc}") from None


_BASELINE: Parameters | None = None


def _baseline() -> Parameters:
    global _BASELINE
    if _BASELINE is None:
        path = baseline_path()
        with open(path, "rb") as fh:
            _BASELINE = _from_toml(tomllib.load(fh), str(path), None)
    return _BASELINE


def load_parameters(path=None, overrides: Mapping | None = None, **kw) -> Parameters:
    """Load and validate a parameter set.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        A TOML parameter file, or the name of a shipped set (:data:`NAMED_SETS`:
        ``"baseline"``, ``"report-calibrated"``; the name wins over a file of the same name
        without a suffix). Keys a file leaves out keep their baseline
        value, so a file may hold only what differs from the baseline. ``None`` (default)
        gives the built-in baseline (report Table 2-2).
    overrides : Mapping, optional
        Further ``key: value`` changes, including dotted keys (``"car.3.m_c"``,
        ``"truck.last.w_app"``, ``"conventional.m_c"``, ``"coupler.k_y"``).
    **kw
        Base-key changes, e.g. ``conicity=0.035``.

    Returns
    -------
    Parameters

    Raises
    ------
    ParameterError
        Unknown key (the message names the closest valid keys), a value that is not a finite
        number, a non-positive mass, inertia or length, a negative stiffness or damping, or a
        file that cannot be read.

    Examples
    --------
    >>> p = load_parameters(conicity=0.035)
    >>> p.conicity
    0.035
    """
    params = _baseline()
    if isinstance(path, str) and path in NAMED_SETS:
        path = None if path == "baseline" else named_set_path(path)
    if path is not None:
        params = _from_toml(read_toml(path, "parameter file"), str(path), params)
    changes = dict(overrides or {})
    changes.update(kw)
    return params.replace(**changes)


#: Default factor of :func:`scale_problems`: a stiffness, damping, creep coefficient, mass
#: or inertia more than this many times above or below its baseline value is refused by the
#: command line (the assembled matrices would mix scales beyond what double precision
#: resolves; the answers would be round-off).
SCALE_FACTOR = 1e6

_SCALED_UNITS = frozenset({"N/m", "N s/m", "N m/rad", "N m s/rad", "N", "N m", "N m^2", "kg",
                           "kg m^2"})


#: Lengths (m) are refused more than this many times above or below their baseline value
#: (a 1.25 m half wheelbase may go from 1.25 cm to 125 m).
LENGTH_FACTOR = 100.0

#: Dimensionless contact coefficients (conicity, delta, gamma) and the contact angle offset
#: (rad) are refused above this magnitude (the linear contact model's range is far below).
CONTACT_BOUND = 1.0
#: ... except the contact angle coefficient ``delta`` (``a d((delta_l - delta_r)/2)/dy``),
#: bounded by this instead: nearly conformal real profiles have tens (S1002 on 60E1 at 1:40:
#: 10 at 3 mm, 38 at 0.44 mm; ``docs/modelling.md``).
CONTACT_ANGLE_BOUND = 1000.0


def _largest_by_unit(base: Parameters) -> dict[str, float]:
    out: dict[str, float] = {}
    pairs = [(SPEC[k][0], v) for k, v in base.values.items()]
    pairs += [(SECTION_SPEC[s][k][0], v) for s, vals in base.sections.items()
              for k, v in vals.items()]
    for unit, v in pairs:
        out[unit] = max(out.get(unit, 0.0), abs(float(v)))
    return out


def scale_problems(params: Parameters, factor: float = SCALE_FACTOR) -> list[str]:
    """Values far outside the physical scale of the baseline (the command line's rule).

    The rule, for base keys, the ``[conventional]`` and ``[coupler]`` sections and
    per-element overrides alike:

    * a stiffness, damping, creep coefficient, mass or inertia that is non-zero and more than
      ``factor`` (1e6) times larger or smaller than its baseline value is out of scale; a key
      whose baseline value is zero (an element absent in the baseline) is bounded above by
      ``factor`` times the largest baseline value of the same unit; zero itself is allowed
      (it removes the element);
    * a length more than :data:`LENGTH_FACTOR` (100) times off its baseline value;
    * a dimensionless contact coefficient (``conicity``, ``gamma``) or ``delta0`` (rad)
      above :data:`CONTACT_BOUND` (1) in magnitude, ``delta`` above
      :data:`CONTACT_ANGLE_BOUND` (1000).

    Parameters
    ----------
    params : Parameters
        The set to check.
    factor : float
        Allowed ratio to the baseline (default :data:`SCALE_FACTOR`, 1e6).

    Returns
    -------
    list of str
        One message per out-of-scale value, naming the key, its value and unit, the baseline
        value and the rule; empty when every value is within scale.
    """
    base = _baseline()
    largest = _largest_by_unit(base)
    out = []

    def check(name, key, value, spec, base_values):
        unit = spec[key][0]
        bound = CONTACT_ANGLE_BOUND if key == "delta" else CONTACT_BOUND
        if unit in ("-", "rad") and abs(value) > bound:
            shown = f"{value:g} rad" if unit == "rad" else f"{value:g}"
            out.append(f"parameter {name!r} = {shown} exceeds {bound:g} in "
                       "magnitude, outside the range of the linear wheel-rail contact model")
            return
        if unit == "m" and value:
            own = abs(float(base_values.get(key) or 0.0))
            ref = own or largest.get(unit)
            mag = abs(float(value))
            if ref and (mag > LENGTH_FACTOR * ref or (own > 0 and mag < own / LENGTH_FACTOR)):
                out.append(f"parameter {name!r} = {value:g} m is more than {LENGTH_FACTOR:g} "
                           f"times off its baseline {own:g} m; not a railway-vehicle "
                           "dimension")
            return
        if unit not in _SCALED_UNITS or not value:
            return
        own = abs(float(base_values.get(key) or 0.0))
        ref = own or largest.get(unit)
        if not ref:
            return
        mag = abs(float(value))
        if mag > factor * ref or (own > 0 and mag < own / factor):
            shown = f"{own:g} {unit}" if own else f"0 (largest baseline {unit} value {ref:g})"
            out.append(f"parameter {name!r} = {value:g} {unit} is more than {factor:g} times "
                       f"off its baseline {shown}; such a value is outside a physical scale "
                       "and makes the matrices ill-conditioned")

    for key, value in params.values.items():
        check(key, key, value, SPEC, base.values)
    for sec, vals in params.sections.items():
        for key, value in vals.items():
            check(f"{sec}.{key}", key, value, SECTION_SPEC[sec], base.sections.get(sec, {}))
    for el, vals in params.elements.items():
        for key, value in vals.items():
            check(f"{el}.{key}", key, value, SPEC, base.values)
    return out


def warn_scale(params: Parameters, stacklevel: int = 3) -> None:
    """Warn (:class:`ParameterScaleWarning`) about the values :func:`scale_problems` finds.

    Called when a consist is built, so that the Python API says which parameter is out of
    scale before any NumPy warning it may cause (the command line refuses such values).

    Parameters
    ----------
    params : Parameters
        The set to check (the built-in baseline is not checked).
    stacklevel : int
        As :func:`warnings.warn`.
    """
    if params is _BASELINE:
        return
    problems = scale_problems(params)
    if problems:
        import warnings

        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        warnings.warn(problems[0] + more + "; results may be round-off",
                      ParameterScaleWarning, stacklevel=stacklevel)
