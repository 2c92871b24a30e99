"""Signal names of exported python-control systems.

python-control (0.10) reserves ``.`` in signal names (``subsystem.signal`` in
``interconnect``) and rejects names containing it. articss labels keep the readable dotted
form (``truck3.ws1.y``, ``truck3.yaw_actuator``, ``car6.z_acc``); every exported
``StateSpace``/``FrequencyResponseData`` uses the same label with ``.`` replaced by ``_``
(``truck3_ws1_y``, ``truck3_yaw_actuator``, ``car6_z_acc``). Functions of articss that take a
signal accept either form.
"""

from __future__ import annotations

__all__ = ["signal_name", "signal_names"]


def signal_name(label: str) -> str:
    """python-control signal name of an articss label.

    Parameters
    ----------
    label : str
        Dotted articss label, e.g. ``"car6.z_acc"``.

    Returns
    -------
    str
        ``"car6_z_acc"``; a name without dots is returned unchanged.
    """
    return str(label).replace(".", "_")


def signal_names(labels) -> list[str]:
    """:func:`signal_name` of each label.

    Parameters
    ----------
    labels : iterable of str

    Returns
    -------
    list of str
    """
    return [signal_name(s) for s in labels]
