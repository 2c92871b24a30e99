"""Static wheel and axle loads of a consist, counted from its masses.

The report types one applied load ``W_app`` (Table 2-2: 1.5e5, labelled "N/wheel", with
8.75e4 for the end trucks) but uses it in eq. 2-5 as the sum over both wheels of an axle,
and prints no load beside its creep coefficients. Every load-based quantity of articss
(creep coefficients from Hertz and Kalker, Prud'homme's limit ``10 + P/3`` kN, Y/Q, the
creep-to-load ratio, the normal loads of the nonlinear consist) takes the load counted here
from the consist's own masses instead: ``docs/modelling.md`` ("The applied load W_app")
gives the readings and their effect.

Counting (lever rule, rigid bodies, level track, no longitudinal forces):

* an articulated car body rests on its two support points (joints, or the end point over a
  Model II end truck) in the ratio ``s_r : s_f``; a conventional body on its two trucks
  alike;
* a joint's own mass rests on the truck under it;
* the truck frame rests on its two wheelsets equally;
* the wheelset's own mass is added to reach the load on the rails.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..consist import Consist
from ..results import jsonable

__all__ = ["StaticLoads", "static_loads", "STANDARD_GRAVITY"]

#: Standard gravity (m/s², CGPM 1901), used for every load articss counts from masses.
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True)
class StaticLoads:
    """Static loads of every truck of a consist (:func:`static_loads`).

    Attributes
    ----------
    trucks : tuple of str
        Truck names, front first (``"truck1"`` ...).
    supported_kg : numpy.ndarray
        Mass carried by each truck's primary suspension (kg): its frame, the joint above it
        and its shares of the car bodies.
    wheelset_kg : numpy.ndarray
        Mass of one wheelset of each truck (kg).
    axle_load_n : numpy.ndarray
        Static load of each wheelset of the truck on the rails (N): half the supported mass
        plus the wheelset's own, times ``g``.
    wheel_load_n : numpy.ndarray
        Static load of one wheel, ``Q0 = axle_load_n / 2`` (N).
    gravity : float
        m/s².
    """

    trucks: tuple[str, ...]
    supported_kg: np.ndarray
    wheelset_kg: np.ndarray
    axle_load_n: np.ndarray
    wheel_load_n: np.ndarray
    gravity: float

    def of(self, truck: str) -> dict:
        """Loads of one truck.

        Parameters
        ----------
        truck : str
            Truck name (``"truck3"``).

        Returns
        -------
        dict
            ``supported_kg``, ``axle_load_n``, ``wheel_load_n``.

        Raises
        ------
        KeyError
            Naming the truck and the valid names.
        """
        if truck not in self.trucks:
            raise KeyError(f"no truck {truck!r}; the consist has {self.trucks[0]} .. "
                           f"{self.trucks[-1]}")
        i = self.trucks.index(truck)
        return {"supported_kg": float(self.supported_kg[i]),
                "axle_load_n": float(self.axle_load_n[i]),
                "wheel_load_n": float(self.wheel_load_n[i])}

    def to_dict(self) -> dict:
        """Per-truck loads, JSON-ready.

        Returns
        -------
        dict
            ``{truck: {"supported_kg", "axle_load_n", "wheel_load_n"}}`` and ``gravity``.
        """
        return jsonable({**{t: self.of(t) for t in self.trucks}, "gravity": self.gravity})


def static_loads(consist: Consist, gravity: float = STANDARD_GRAVITY) -> StaticLoads:
    """Static axle and wheel loads of every truck, counted from the consist's masses.

    Parameters
    ----------
    consist : Consist
        Any consist (articulated, Model I/II, mixed).
    gravity : float
        m/s², > 0 (default standard gravity).

    Returns
    -------
    StaticLoads
        Per truck, front first. The total equals the consist's weight (every body, frame,
        joint and wheelset), which is tested.

    Raises
    ------
    ValueError
        ``gravity`` not a finite positive number.

    See Also
    --------
    articss.curving.prudhomme_limit : the track-shifting limit ``10 + P/3`` kN from P.
    """
    g = float(gravity)
    if not np.isfinite(g) or g <= 0:
        raise ValueError(f"gravity must be a finite number > 0 (m/s²), got {gravity!r}")
    index = {t.number: i for i, t in enumerate(consist.trucks)}
    supported = np.array([t.values["m_t"] for t in consist.trucks], dtype=float)
    joint_truck = {j.number: j.truck for j in consist.joints}
    for j in consist.joints:
        supported[index[j.truck]] += j.mass
    for car in consist.cars:
        m, lf, lr = car.values["m_c"], car.s_r / car.length, car.s_f / car.length
        if car.kind == "articulated":
            front, rear = joint_truck[car.front_joint], joint_truck[car.rear_joint]
        else:
            front, rear = car.trucks[0], car.trucks[-1]
        supported[index[front]] += m * lf
        supported[index[rear]] += m * lr
    wheelset = np.array([t.values["m_w"] for t in consist.trucks], dtype=float)
    axle = g * (supported / 2.0 + wheelset)
    return StaticLoads(tuple(t.name for t in consist.trucks), supported, wheelset, axle,
                       axle / 2.0, g)
