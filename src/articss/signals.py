"""Signal names of exported python-control systems: one rule for states, inputs and outputs.

articss labels are dotted (``truck3.ws1.y``, ``truck3.yaw_actuator``, ``car6.z_acc``) because
they read as paths into the consist. python-control (0.10) cannot take them as they are:

* it rejects ``.`` in input and output names (``'.' not allowed``), and
* ``interconnect`` reads ``.`` in a connection string as ``system.signal``
  (``"lateral_300kmh.car5_y_acc"``), and names the states of an interconnected system
  ``<system><iosys.state_name_delim><state>`` (``lateral_300kmh_truck1_ws1_y``); a dotted
  state would come out half dotted, half underscored.

**The rule**: every exported system (``StateSpace``, ``FrequencyResponseData``, descriptor,
Padé-augmented plants of :mod:`articss.models.track_input`) names its states, inputs and outputs
with
:func:`signal_name` of the articss label, i.e. ``.`` replaced by ``_``:
``truck3_ws1_y``, ``truck3_ws1_y_dot`` (states), ``truck3_yaw_actuator``, ``track_alignment``
(inputs), ``car6_z_acc`` (outputs). Every result is a Python identifier, so it survives
``interconnect``, indexing (``sys['car6_z_acc', 'z_track']``) and ``sysname.signal``
connection strings. The velocity state of coordinate ``q`` is ``<q>_dot`` (and, in a
descriptor with accelerations, ``<q>_ddot``); Padé states are ``pade<i>`` (one track signal)
or ``<signal>_pade<i>``.

Functions of articss that take a label accept either form (:func:`resolve_label`), and results
keyed by output (``h2_rms``, ``lateral_ride_rms``, ``ResponsePSD.rms``, ``TimeResponse.rms``)
are :class:`SignalDict` by signal name.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence

__all__ = ["signal_name", "signal_names", "state_names", "resolve_label", "speed_tag",
           "SignalDict"]


def signal_name(label: str) -> str:
    """python-control signal name of an articss label (the one naming rule).

    Parameters
    ----------
    label : str
        Dotted articss label, e.g. ``"car6.z_acc"``, ``"truck1.ws1.y"``.

    Returns
    -------
    str
        ``"car6_z_acc"``, ``"truck1_ws1_y"``; a name without dots is returned unchanged.
    """
    return str(label).replace(".", "_")


def signal_names(labels: Iterable[str], what: str = "signal") -> list[str]:
    """:func:`signal_name` of each label, checked to stay distinct.

    Parameters
    ----------
    labels : iterable of str
        articss labels (dotted or not).
    what : str
        What the names are (``"state"``, ``"input"``, ``"output"``), for the error message.

    Returns
    -------
    list of str

    Raises
    ------
    ValueError
        Two labels map to the same name (``a.b`` and ``a_b``).
    """
    out = [signal_name(s) for s in labels]
    if len(set(out)) != len(out):
        seen, dup = set(), []
        for s in out:
            if s in seen:
                dup.append(s)
            seen.add(s)
        raise ValueError(f"{what} names are not distinct after replacing '.' by '_': {dup[:3]}")
    return out


def state_names(labels: Sequence[str], derivatives: int = 1) -> list[str]:
    """State names of a second-order model's first-order form ``[q, q', (q'')]``.

    Parameters
    ----------
    labels : sequence of str
        Coordinate labels (``dof_labels``).
    derivatives : {1, 2}
        1: ``[q, q']`` (``<q>``, ``<q>_dot``); 2: also ``<q>_ddot`` (descriptor with
        algebraic accelerations).

    Returns
    -------
    list of str
        e.g. ``["truck1_ws1_y", ..., "truck1_ws1_y_dot", ...]``.
    """
    base = signal_names(labels, "state")
    suffixes = ["", "_dot", "_ddot"][: derivatives + 1]
    return [f"{b}{s}" for s in suffixes for b in base]


def resolve_label(name: str, labels: Sequence[str], what: str = "label") -> str:
    """The articss label that ``name`` means, given in the dotted or the signal form.

    Parameters
    ----------
    name : str
        ``"truck1.ws1.y"`` or ``"truck1_ws1_y"``.
    labels : sequence of str
        Valid articss labels.
    what : str
        Kind of label, for the error message (``"coordinate"``, ``"output"`` ...).

    Returns
    -------
    str
        The matching entry of ``labels``.

    Raises
    ------
    ValueError
        ``name`` matches no label (the message lists close matches).
    """
    if not isinstance(name, str):
        raise ValueError(f"{what} names must be strings, got {name!r}")
    if name in labels:
        return name
    alias = {signal_name(s): s for s in labels}
    if name in alias:
        return alias[name]
    close = difflib.get_close_matches(name, list(labels), n=3)
    raise ValueError(f"unknown {what} {name!r}" + (f"; close: {close}" if close else ""))


def speed_tag(speed: float) -> str:
    """System-name fragment for a speed (python-control rejects '.' in names).

    Parameters
    ----------
    speed : float
        m/s.

    Returns
    -------
    str
        e.g. ``"300kmh"``, ``"83p33kmh"``.
    """
    return f"{speed * 3.6:.4g}kmh".replace(".", "p")


class SignalDict(dict):
    """``{signal name: value}``: a result keyed by output, by the one naming rule.

    Keys are python-control signal names (``"car2_floor_y_acc"``), as every exported system
    names its outputs. Until issue 25 these results were keyed by the dotted articss label
    (``"car2.floor_y_acc"``); that spelling still reads for one release (``d[label]``,
    ``d.get(label)``, ``label in d``) with a ``FutureWarning``.

    Parameters
    ----------
    items : mapping or iterable of (str, object), optional
        Entries; dotted keys are stored under their signal name.
    """

    def __init__(self, items=()):
        pairs = items.items() if hasattr(items, "items") else items
        super().__init__((signal_name(k), v) for k, v in pairs)

    def _legacy(self, key):
        alt = signal_name(key) if isinstance(key, str) else key
        if alt != key and dict.__contains__(self, alt):
            import warnings

            from .checks import user_stacklevel

            warnings.warn(f"{key!r}: results are keyed by signal name now ({alt!r}, the "
                          "names of the exported systems); the dotted key reads until the next "
                          "release", FutureWarning, stacklevel=user_stacklevel())
            return alt
        return None

    def __getitem__(self, key):
        if dict.__contains__(self, key):
            return dict.__getitem__(self, key)
        alt = self._legacy(key)
        return dict.__getitem__(self, key if alt is None else alt)

    def __contains__(self, key):
        return dict.__contains__(self, key) or self._legacy(key) is not None

    def get(self, key, default=None):
        """``self[key]`` (signal name, or the former dotted label), else ``default``.

        Parameters
        ----------
        key : str
        default : object, optional

        Returns
        -------
        object
        """
        return self[key] if key in self else default
