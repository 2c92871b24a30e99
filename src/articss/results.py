"""One serialisation for every result: JSON-ready values, ``to_dict`` from declared keys, and one
CSV writer.

Every ``to_dict()`` of articss goes through :func:`result_dict` (or, for a dictionary built
another way, :func:`jsonable`), every ``to_csv()`` through :func:`csv_text`, and the CLI's JSON
through :func:`strict_json`. So one policy holds everywhere:

* **Types.** A ``to_dict()`` holds only ``dict`` (string keys), ``list``, ``str``, ``int``,
  ``float``, ``bool`` and ``None``: numpy scalars become Python numbers, arrays and tuples
  lists, mappings dicts, a complex number ``{"real": x, "imag": y}``, and a nested frozen
  dataclass its own ``to_dict()`` (or, without one, every field). Anything else is a
  :class:`TypeError` naming where it sits, never a silent ``str()``.
* **NaN and infinity are kept** as Python floats by :func:`jsonable`: a NaN in a result is a
  number that broke down, and the one who reads a ``to_dict()`` in Python should see it
  (``math.isfinite``). Where a result uses NaN to mean *no value* (a stable point's critical
  speed in a study table, no flange-free radius), its declaration says so with
  :func:`nonfinite_as_none` and the key holds ``None``. JSON itself (RFC 8259) has no NaN or
  Infinity: :func:`strict_json` replaces each remaining non-finite number with ``null`` and
  returns where, so the CLI writes valid JSON and warns (``json.dumps(..., allow_nan=False)``
  then always succeeds).
* **Units in key names**, as the result classes declare them (``speed_m_s``,
  ``max_wear_n``); a renamed or derived key is declared beside the class's other keys.
* **CSV** (:func:`csv_text`): a header row, then one row per record; ``None`` and NaN an empty
  cell, booleans ``true``/``false``, floats by ``repr`` (shortest text that reads back the same
  double) unless a column declares a format, text quoted as RFC 4180 asks.

This module is a foundation: it imports nothing of articss.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np

__all__ = ["jsonable", "result_dict", "field_keys", "nonfinite_as_none", "strict_json",
           "csv_text"]

#: What :func:`jsonable` does with NaN and infinity: keep them (``"keep"``) or give ``None``.
NONFINITE = ("keep", "none")


def jsonable(value, nonfinite: str = "keep", path: str = "$"):
    """``value`` in JSON types (the module's policy).

    Parameters
    ----------
    value : object
        None, bool, str, a number (Python or numpy, complex included), a numpy array, a
        sequence or a mapping of these, or an object with a ``to_dict()`` (a result) or a
        dataclass.
    nonfinite : {"keep", "none"}
        NaN and infinity kept as floats (default) or given as ``None``.
    path : str
        Where ``value`` sits, for the error message (``$`` the top).

    Returns
    -------
    object
        ``None``, ``bool``, ``str``, ``int``, ``float``, ``list`` or ``dict`` with string keys;
        a complex number is ``{"real": float, "imag": float}``.

    Raises
    ------
    TypeError
        A value JSON cannot hold (a set, a model, a mapping key that is not a string or a
        whole number), with its path.
    """
    if nonfinite not in NONFINITE:
        raise ValueError(f"nonfinite must be one of {NONFINITE}, got {nonfinite!r}")
    # bool before int: bool is an int subclass; np.bool_ is neither
    if value is None or isinstance(value, (bool, np.bool_)):
        return None if value is None else bool(value)
    if isinstance(value, str):
        return str(value)  # np.str_ as well
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        return None if nonfinite == "none" and not math.isfinite(x) else x
    if isinstance(value, (complex, np.complexfloating)):
        return {"real": jsonable(value.real, nonfinite), "imag": jsonable(value.imag, nonfinite)}
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist(), nonfinite, path)
    if isinstance(value, Mapping):
        return {_key(k, path): jsonable(v, nonfinite, f"{path}.{k}") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v, nonfinite, f"{path}[{i}]") for i, v in enumerate(value)]
    to_dict = getattr(value, "to_dict", None)
    if callable(to_dict) and not isinstance(value, type):
        return jsonable(to_dict(), nonfinite, path)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return jsonable(result_dict(value), nonfinite, path)
    raise TypeError(f"{path}: a {type(value).__name__} has no JSON form (give the result class "
                    "a to_dict, or leave the value out of its keys)")


def _key(k, path: str) -> str:
    """A mapping key as JSON's string key (whole numbers as their digits, as json does)."""
    if isinstance(k, str):
        return str(k)
    if isinstance(k, (int, np.integer)) and not isinstance(k, (bool, np.bool_)):
        return str(int(k))
    raise TypeError(f"{path}: mapping key {k!r} ({type(k).__name__}) is not a string")


def field_keys(obj, omit: Sequence[str] = ()) -> tuple[str, ...]:
    """The dataclass fields of ``obj`` in declaration order, less ``omit``: the default keys of
    :func:`result_dict`.

    Parameters
    ----------
    obj : dataclass instance or class
        A result.
    omit : sequence of str
        Fields left out (mode shapes, the blocks a result was computed from ...).

    Returns
    -------
    tuple of str

    Raises
    ------
    ValueError
        ``omit`` names a field the class does not have.
    """
    names = tuple(f.name for f in dataclasses.fields(obj))
    unknown = [n for n in omit if n not in names]
    if unknown:
        raise ValueError(f"{type(obj).__name__} has no field {unknown[0]!r} to omit")
    return tuple(n for n in names if n not in omit)


def nonfinite_as_none(source: str | Callable) -> Callable:
    """A key source whose NaN or infinite numbers mean *no value*: ``None`` in the dict.

    Parameters
    ----------
    source : str or callable
        As in :func:`result_dict` (an attribute path, or a function of the result).

    Returns
    -------
    callable
        ``f(result)``, the source's value with every non-finite number ``None``.
    """
    def value(obj):
        return jsonable(_resolve(obj, source), nonfinite="none")

    return value


def _resolve(obj, source):
    """The value of a key source: a function of ``obj``, or a dotted attribute (or mapping key)
    path; a method at the end of the path is called without arguments."""
    if callable(source):
        return source(obj)
    value = obj
    for part in source.split("."):
        value = value[part] if isinstance(value, Mapping) else getattr(value, part)
    return value() if inspect.ismethod(value) else value


def result_dict(obj, keys: Iterable | None = None) -> dict:
    """The JSON-ready dictionary of a result: its declared keys, in order, with JSON values.

    Parameters
    ----------
    obj : object
        A result (usually a frozen dataclass) or a mapping (a row, another result's
        ``to_dict()``).
    keys : iterable, optional
        The keys in output order, each a name (the attribute, property or mapping key of that
        name; a method is called) or a pair ``(key, source)``: ``source`` a dotted path
        (``"eigenvalue.real"``) or a function of ``obj`` (``nonfinite_as_none("rms")``,
        ``lambda r: r.speed / KMH``). Default: every dataclass field (:func:`field_keys`).

    Returns
    -------
    dict
        ``{key: jsonable(value)}``, in the order of ``keys``.

    Raises
    ------
    ValueError
        A key declared twice.
    """
    out: dict = {}
    for entry in (field_keys(obj) if keys is None else keys):
        key, source = (entry, entry) if isinstance(entry, str) else entry
        if key in out:
            raise ValueError(f"{type(obj).__name__}: key {key!r} declared twice")
        out[key] = jsonable(_resolve(obj, source), path=f"$.{key}")
    return out


def strict_json(value) -> tuple[object, list[str]]:
    """``value`` as strict JSON (RFC 8259: no NaN or Infinity) and where numbers were replaced.

    Parameters
    ----------
    value : object
        Anything :func:`jsonable` takes (a ``to_dict()``, a list of rows ...).

    Returns
    -------
    object
        :func:`jsonable` of ``value`` with every NaN or infinite number ``None``:
        ``json.dumps(..., allow_nan=False)`` takes it.
    list of str
        The paths (``$.table[2].fitted_rel``) of the numbers replaced, for a warning.
    """
    bad: list[str] = []

    def clean(v, path):
        if isinstance(v, float) and not math.isfinite(v):
            bad.append(path)
            return None
        if isinstance(v, dict):
            return {k: clean(x, f"{path}.{k}") for k, x in v.items()}
        if isinstance(v, list):
            return [clean(x, f"{path}[{i}]") for i, x in enumerate(v)]
        return v

    return clean(jsonable(value), "$"), bad


def _cell(value, spec: str | None) -> str:
    """One CSV cell (see :func:`csv_text`)."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        x = float(value)
        if math.isnan(x):
            return ""
        return format(x, spec) if spec else repr(x)
    if isinstance(value, str):
        text = str(value)
        if any(ch in text for ch in ',"\n\r'):
            text = '"' + text.replace('"', '""') + '"'
        return text
    raise TypeError(f"a CSV cell holds a number, a string, a boolean or None, not a "
                    f"{type(value).__name__} ({value!r})")


def csv_text(rows: Iterable[Mapping], columns: Sequence[str] | None = None, *,
             formats: Mapping[str, str] | None = None, path=None) -> str:
    """CSV text of rows of dicts: the one CSV writer of articss.

    Parameters
    ----------
    rows : iterable of Mapping
        One mapping per row, ``{column: value}``; values are numbers (Python or numpy),
        strings, booleans or None.
    columns : sequence of str, optional
        The header, in order (default: the first row's keys; no rows and no columns give an
        empty text).
    formats : Mapping of str -> str, optional
        A format spec per column for its floats (``{"critical_speed_kmh": ".4f"}``); default
        ``repr``, the shortest text that reads back the same double.
    path : str or pathlib.Path, optional
        File to write (UTF-8, overwritten); default: only return the text.

    Returns
    -------
    str
        The header row, then one line per row, each ended by ``"\\n"``; ``None`` and NaN are
        empty cells, booleans ``true``/``false``, text with a comma, quote or line break
        quoted (RFC 4180).

    Raises
    ------
    KeyError
        A row lacks a column.
    TypeError
        A cell value that is not a number, string, boolean or None.
    """
    rows = list(rows)
    if columns is None:
        columns = list(rows[0]) if rows else []
    formats = dict(formats or {})
    lines = [",".join(_cell(c, None) for c in columns)] if columns else []
    for row in rows:
        lines.append(",".join(_cell(row[c], formats.get(c)) for c in columns))
    text = "".join(line + "\n" for line in lines)
    if path is not None:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return text
