"""Consist topology: cars, trucks, articulation joints and couplers, front to rear.

A consist is plain data: which bodies exist, which values each carries, where each sits
along the train and what is connected to what. The lateral and vertical models read it; they
never build topology themselves.

Numbering is 1-based and runs from the front of the train. Articulated cars, trucks and
joints are numbered over the whole consist (conventional vehicles' own trucks included in the
truck numbering); per-element parameter sections ``[car.N]``, ``[truck.N]``, ``[joint.N]``
count articulated elements only (see :mod:`articss.parameters`).

Layout of an articulated set of ``n`` cars (Figure 2-1, 2-2 of the report)::

    truck:   T1        T2        T3   ...   Tn        Tn+1
    joint:   J1        J2        J3   ...   Jn        Jn+1
    car:       car 1     car 2     ...        car n

Car ``i`` spans joints ``i`` (front, male end) and ``i+1`` (rear, female end). Truck ``i``
sits under joint ``i``. In Model II the outer "joints" J1 and Jn+1 are not articulations:
they are the points of the end cars above their conventional end trucks (no mass by
default). In Model I they are real joints on shared-type trucks carrying one car only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

from .parameters import TRUCK_KEYS, Parameters, load_parameters, warn_scale

__all__ = [
    "Car",
    "Truck",
    "Joint",
    "Coupler",
    "Consist",
    "ConsistError",
    "articulated",
    "mixed",
    "rebuild",
    "blocks_of",
    "block_index",
    "end_offset",
    "check_element_overrides",
]


class ConsistError(ValueError):
    """A consist that cannot be built (bad number of cars, unknown model or block)."""


@dataclass(frozen=True)
class Car:
    """One car body.

    Attributes
    ----------
    number : int
        Position in the consist, 1 = front vehicle (conventional vehicles included).
    name : str
        Label stem, ``"car3"`` (articulated car 3) or ``"conv1"`` (conventional vehicle 1).
    kind : str
        ``"articulated"`` or ``"conventional"``.
    values : Mapping[str, float]
        Resolved body values (``m_c``, ``i_cz``, ...).
    s_f, s_r : float
        Distance (m) from the cg forward to the front support point and rearward to the rear
        support point: joints for an articulated car, truck centres for a conventional one.
    x_cg : float
        Longitudinal position of the cg (m, rearward from truck 1's centre).
    front_joint, rear_joint : int or None
        Joint numbers at the car ends (articulated cars).
    trucks : tuple of int
        Trucks carrying the car, front first.
    """

    number: int
    name: str
    kind: str
    values: Mapping[str, float]
    s_f: float
    s_r: float
    x_cg: float
    front_joint: int | None
    rear_joint: int | None
    trucks: tuple[int, ...]

    @property
    def length(self) -> float:
        """Distance between the two support points, ``s_f + s_r`` (m)."""
        return self.s_f + self.s_r


@dataclass(frozen=True)
class Truck:
    """One truck (bogie) with two wheelsets.

    Attributes
    ----------
    number : int
        1 = front truck.
    name : str
        ``"truck3"``.
    kind : str
        ``"shared"`` (under an articulation joint, or a Model I end), ``"end"`` (Model II
        conventional end truck under an articulated end car) or ``"conventional"`` (truck of a
        conventional vehicle).
    values : Mapping[str, float]
        Resolved truck values. For ``"end"`` trucks the connection keys (``k_sy``, ``c_sy``,
        ``k_jtm``/``k_jtf``, ``c_jtm``/``c_jtf``, ``k_sz``, ``c_sz``, ``h3``, ``w_app``) already
        hold the end values.
    x : float
        Position of the truck centre (m, rearward from truck 1).
    joint : int or None
        Joint carried by the truck (articulated trucks).
    front_car, rear_car : int or None
        Car numbers whose rear end (front_car, female side) and front end (rear_car, male
        side) rest on this truck; the car ahead of it and the car behind it.
    """

    number: int
    name: str
    kind: str
    values: Mapping[str, float]
    x: float
    joint: int | None
    front_car: int | None
    rear_car: int | None

    @property
    def wheelset_x(self) -> tuple[float, float]:
        """Positions (m, rearward) of the front and rear wheelsets."""
        return (self.x - self.values["d_f"], self.x + self.values["d_r"])


@dataclass(frozen=True)
class Joint:
    """An articulation joint, or (Model II) the end point of an end car above its truck.

    Attributes
    ----------
    number : int
        1 = front.
    name : str
        ``"joint3"``.
    mass : float
        kg.
    x : float
        Position (m, rearward from truck 1).
    truck : int
        Truck under the joint.
    front_car, rear_car : int or None
        Car ahead (its rear, female end) and car behind (its front, male end).
    articulation : bool
        True for a real joint between two cars or a Model I end joint.
    """

    number: int
    name: str
    mass: float
    x: float
    truck: int
    front_car: int | None
    rear_car: int | None
    articulation: bool


@dataclass(frozen=True)
class Coupler:
    """Coupling between two adjacent vehicles of different blocks.

    Attributes
    ----------
    front_car, rear_car : int
        Car numbers of the coupled vehicles.
    values : Mapping[str, float]
        The ``[coupler]`` section.
    x : float
        Position of the coupling point (m, rearward from truck 1).
    """

    front_car: int
    rear_car: int
    values: Mapping[str, float]
    x: float


@dataclass(frozen=True)
class Consist:
    """A train consist: cars, trucks, joints and couplers, front to rear.

    Build one with :func:`articulated` or :func:`mixed`.

    Attributes
    ----------
    cars, trucks, joints, couplers : tuple
        The elements, front to rear.
    model : str
        ``"II"``, ``"I"`` or ``"mixed"``.
    params : Parameters
        The parameter set it was built from.
    """

    cars: tuple[Car, ...]
    trucks: tuple[Truck, ...]
    joints: tuple[Joint, ...]
    couplers: tuple[Coupler, ...]
    model: str
    params: Parameters = field(repr=False)

    @property
    def n_cars(self) -> int:
        """Number of car bodies (all kinds)."""
        return len(self.cars)

    @property
    def n_articulated(self) -> int:
        """Number of articulated car bodies."""
        return sum(c.kind == "articulated" for c in self.cars)

    def car(self, number: int) -> Car:
        """Car by its 1-based number.

        Parameters
        ----------
        number : int
            1 = front car (conventional vehicles included), up to ``n_cars``.

        Returns
        -------
        Car
        """
        return self.cars[number - 1]

    def truck(self, number: int) -> Truck:
        """Truck by its 1-based number.

        Parameters
        ----------
        number : int
            1 = front truck, up to ``len(trucks)``.

        Returns
        -------
        Truck
        """
        return self.trucks[number - 1]

    def joint(self, number: int) -> Joint:
        """Joint by its 1-based number.

        Parameters
        ----------
        number : int
            1 = front joint, up to ``len(joints)``.

        Returns
        -------
        Joint
        """
        return self.joints[number - 1]

    def wheelset_positions(self):
        """Positions (m, rearward from the leading wheelset) of all wheelsets, front first.

        Returns
        -------
        numpy.ndarray
            ``2 * len(trucks)`` positions, starting at 0.
        """
        import numpy as np

        x = np.array([xx for t in self.trucks for xx in t.wheelset_x])
        return x - x[0]

    def body_positions(self) -> dict[str, float]:
        """Longitudinal position (m, rearward from truck 1) of every body, by name.

        Returns
        -------
        dict of str -> float
            Trucks and joints at their ``x``, car bodies at their centre of gravity.
        """
        pos = {t.name: t.x for t in self.trucks}
        pos.update({j.name: j.x for j in self.joints})
        pos.update({c.name: c.x_cg for c in self.cars})
        return pos

    def describe(self) -> str:
        """One-line human description, e.g. ``"Model II, 10 articulated cars, 11 trucks"``.

        Returns
        -------
        str
            Model (or ``"mixed consist"``), number of articulated cars, of conventional
            vehicles (when there are any) and of trucks.
        """
        conv = self.n_cars - self.n_articulated
        text = f"Model {self.model}" if self.model != "mixed" else "mixed consist"
        text += f", {_plural(self.n_articulated, 'articulated car')}"
        if conv:
            text += f", {_plural(conv, 'conventional vehicle')}"
        return text + f", {_plural(len(self.trucks), 'truck')}"


def _plural(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def check_element_overrides(params: Parameters, n_cars: int, n_trucks: int,
                            where: str = "this consist") -> None:
    """Refuse per-element overrides that name an element the consist does not have.

    Per-element sections (``[car.N]``, ``[truck.N]``, ``[joint.N]``, ``first``/``last``)
    count articulated elements only. An override of an element that does not exist would
    otherwise be silently ignored (the baseline answer under a changed input).

    Parameters
    ----------
    params : Parameters
        The parameter set (its :attr:`~articss.Parameters.elements`).
    n_cars : int
        Articulated cars of the consist.
    n_trucks : int
        Articulated trucks (= joints) of the consist.
    where : str
        How the message names the consist.

    Raises
    ------
    ConsistError
        Naming the section, the key it sets and the valid range of that element kind.
    """
    counts = {"car": n_cars, "truck": n_trucks, "joint": n_trucks}
    names = {"car": "articulated cars", "truck": "articulated trucks",
             "joint": "joints"}
    for section, table in params.elements.items():
        kind, _, idx = section.partition(".")
        count = counts.get(kind)
        if count is None:  # pragma: no cover - parameters validates the kinds
            continue
        if idx in ("first", "last"):
            ok = count >= 1
        else:
            ok = 1 <= int(idx) <= count
        if ok:
            continue
        keys = ", ".join(f"{section}.{k}" for k in sorted(table))
        if count == 0:
            raise ConsistError(f"override {keys}: {where} has no {names[kind]}, so no "
                               f"[{kind}.N] section applies")
        raise ConsistError(f"override {keys}: {where} has no {kind} {idx} (valid: "
                           f"{kind}.1..{kind}.{count}, {kind}.first, {kind}.last; "
                           f"{names[kind]} are counted from the front)")


def _check_n(n) -> int:
    if isinstance(n, bool) or not hasattr(n, "__index__"):  # ints and numpy integers only
        raise ConsistError(f"number of cars must be an integer >= 1, got {n!r}")
    n = int(n)
    if n < 1:
        raise ConsistError(f"number of cars must be an integer >= 1, got {n}")
    return n


class _Builder:
    """Accumulates elements block by block, keeping global numbering and positions."""

    def __init__(self, params: Parameters, n_art_total: int, n_art_trucks: int):
        self.p = params
        self.cars: list[Car] = []
        self.trucks: list[Truck] = []
        self.joints: list[Joint] = []
        self.couplers: list[Coupler] = []
        self.n_art_total = n_art_total
        self.n_art_trucks = n_art_trucks
        self.art_car = 0  # articulated counters, for [car.N] style overrides
        self.art_truck = 0
        self.x_next = 0.0  # where the next block's first support point goes

    def _truck_values(self, kind: str, end: bool, w_app: float | None = None) -> dict:
        if kind == "conventional":
            # Element overrides address articulated trucks only: take base values.
            vals = {k: self.p[k] for k in TRUCK_KEYS if k in self.p.values}
            vals["w_app"] = w_app
            return vals
        self.art_truck += 1
        vals = self.p.truck(self.art_truck, self.n_art_trucks)
        set_here = self.p.overridden("truck", self.art_truck, self.n_art_trucks)
        if end:
            for key, end_key in (
                ("w_app", "w_app_end"),
                ("k_sy", "k_sy_end"),
                ("c_sy", "c_sy_end"),
                ("k_jtm", "k_yaw_end"),
                ("k_jtf", "k_yaw_end"),
                ("c_jtm", "c_yaw_end"),
                ("c_jtf", "c_yaw_end"),
                ("k_sz", "k_sz_end"),
                ("c_sz", "c_sz_end"),
                ("h3", "h3_end"),
                ("k_s", "k_s_end"),
                ("c_s", "c_s_end"),
            ):
                if key not in set_here:
                    vals[key] = self.p[end_key]
        return vals

    def articulated_block(self, n: int, ends: str) -> tuple[int, int]:
        """Add ``n`` articulated cars; ``ends`` is "II" (conventional end trucks) or "I"."""
        first_car = len(self.cars) + 1
        first_truck = len(self.trucks) + 1
        first_joint = len(self.joints) + 1
        x = self.x_next
        for i in range(n + 1):  # trucks and joints
            is_end = i in (0, n)
            tnum = first_truck + i
            jnum = first_joint + i
            kind = "end" if (is_end and ends == "II") else "shared"
            tv = self._truck_values(kind, is_end and ends == "II")
            front_car = first_car + i - 1 if i > 0 else None
            rear_car = first_car + i if i < n else None
            self.trucks.append(
                Truck(tnum, f"truck{tnum}", kind, MappingProxyType(tv), x, jnum, front_car,
                      rear_car)
            )
            mass = self._joint_mass(i, n, ends)
            self.joints.append(
                Joint(jnum, f"joint{jnum}", mass, x, tnum, front_car, rear_car,
                      articulation=not (is_end and ends == "II"))
            )
            if i < n:
                self.art_car += 1
                cv = self.p.car(self.art_car, self.n_art_total)
                s_f, s_r = cv["s_f"], cv["s_r"]
                explicit = self.p.overridden("car", self.art_car, self.n_art_total)
                if ends == "II" and i == 0 and "s_f" not in explicit:
                    s_f = self.p["s_end"]
                if ends == "II" and i == n - 1 and "s_r" not in explicit:
                    s_r = self.p["s_end"]
                cnum = first_car + i
                self.cars.append(
                    Car(cnum, f"car{self.art_car}", "articulated", MappingProxyType(cv), s_f,
                        s_r, x + s_f, jnum, jnum + 1, (tnum, tnum + 1))
                )
                x += s_f + s_r
        self.x_next = x
        return first_car, len(self.cars)

    def _joint_mass(self, i: int, n: int, ends: str) -> float:
        # Each articulated truck carries one joint, so they share their numbering.
        count = self.n_art_trucks
        idx = self.art_truck
        vals = self.p.joint(idx, count)
        explicit = self.p.overridden("joint", idx, count)
        if ends == "II" and i in (0, n) and "m_j" not in explicit:
            return self.p["m_j_end"]
        return vals["m_j"]

    def conventional_vehicle(self) -> int:
        cv = dict(self.p.section("conventional"))
        s_t = cv["s_t"]
        num = len(self.cars) + 1
        conv_count = sum(c.kind == "conventional" for c in self.cars) + 1
        x_cg = self.x_next + s_t
        t1 = len(self.trucks) + 1
        for k, xt in enumerate((x_cg - s_t, x_cg + s_t)):
            tv = self._truck_values("conventional", False, w_app=cv["w_app"])
            self.trucks.append(
                Truck(t1 + k, f"truck{t1 + k}", "conventional", MappingProxyType(tv), xt, None,
                      num if k == 1 else None, num if k == 0 else None)
            )
        self.cars.append(
            Car(num, f"conv{conv_count}", "conventional", MappingProxyType(cv), s_t, s_t, x_cg,
                None, None, (t1, t1 + 1))
        )
        return num


def end_offset(car: Car, side: str, params: Parameters) -> float:
    """Distance from the cg to the coupler face of a car.

    Parameters
    ----------
    car : Car
        The car.
    side : {"front", "rear"}
        Which end.
    params : Parameters
        Parameter set (coupler overhang).

    Returns
    -------
    float
        m.
    """
    if car.kind == "conventional":
        return car.values["l_end"]
    over = params.section("coupler")["l_overhang"]
    return (car.s_f if side == "front" else car.s_r) + over


def articulated(n_cars: int, model: str = "II", params: Parameters | None = None) -> Consist:
    """An all-articulated consist of ``n_cars`` car bodies and ``n_cars + 1`` trucks.

    Parameters
    ----------
    n_cars : int
        Number of articulated car bodies, >= 1.
    model : {"II", "I"}
        ``"II"`` (default, the report's Model II): conventional end trucks under the first and
        last car, connected through lateral, yaw and roll suspension (the ``*_end`` keys), with
        the end geometry ``s_end`` and load ``w_app_end``. ``"I"``: a subset of a longer
        consist; its end trucks are shared-type trucks carrying one car, with real end joints.
    params : Parameters, optional
        Parameter set; default the built-in baseline.

    Returns
    -------
    Consist

    Raises
    ------
    ConsistError
        ``n_cars`` not an integer >= 1, or an unknown model.
    """
    n = _check_n(n_cars)
    model = str(model).upper()
    if model not in ("I", "II"):
        raise ConsistError(f"model must be 'I' or 'II', got {model!r}")
    params = params if params is not None else load_parameters()
    check_element_overrides(params, n, n + 1, f"Model {model} with {_plural(n, 'car')}")
    warn_scale(params)
    b = _Builder(params, n, n + 1)
    b.articulated_block(n, model)
    return Consist(tuple(b.cars), tuple(b.trucks), tuple(b.joints), (), model, params)


def mixed(blocks: Sequence, params: Parameters | None = None) -> Consist:
    """A consist of conventional vehicles and articulated sets, coupled in the given order.

    Parameters
    ----------
    blocks : sequence
        Front to rear. Each item is ``"conventional"`` (or ``"C"``): a conventional vehicle,
        car body on two trucks of its own (the ``[conventional]`` section); or an integer
        ``n``: an articulated set of ``n`` cars with Model II ends. Adjacent blocks are joined
        by a coupler (the ``[coupler]`` section). Example, TGV-like:
        ``["conventional", 8, "conventional"]``.
    params : Parameters, optional
        Parameter set; default the built-in baseline.

    Returns
    -------
    Consist

    Raises
    ------
    ConsistError
        Empty ``blocks`` or an item that is neither ``"conventional"`` nor a positive integer.
    """
    if isinstance(blocks, (str, bytes)) or not isinstance(blocks, Sequence) or not blocks:
        raise ConsistError(
            "blocks must be a non-empty list like ['conventional', 8, 'conventional']"
        )
    kinds = []
    for blk in blocks:
        if isinstance(blk, str):
            if blk.lower() not in ("conventional", "c"):
                raise ConsistError(
                    f"unknown block {blk!r}: use 'conventional' or a number of articulated cars"
                )
            kinds.append(("C", 0))
        else:
            kinds.append(("A", _check_n(blk)))
    params = params if params is not None else load_parameters()
    n_art = sum(n for k, n in kinds if k == "A")
    n_art_trucks = sum(n + 1 for k, n in kinds if k == "A")
    check_element_overrides(params, n_art, n_art_trucks,
                            f"the mixed consist {list(blocks)}")
    warn_scale(params)
    b = _Builder(params, n_art, n_art_trucks)
    last_car: Car | None = None
    cpl = params.section("coupler")
    for kind, n in kinds:
        if last_car is not None:
            # Leave the coupler gap: from the previous rear coupler face to this block's front.
            x_face = last_car.x_cg + end_offset(last_car, "rear", params)
            if kind == "C":
                b.x_next = x_face + params.section("conventional")["l_end"] - params.section(
                    "conventional"
                )["s_t"]
            else:
                b.x_next = x_face + cpl["l_overhang"]
        first = len(b.cars) + 1
        if kind == "C":
            b.conventional_vehicle()
        else:
            b.articulated_block(n, "II")
        if last_car is not None:
            b.couplers.append(
                Coupler(last_car.number, first, cpl, last_car.x_cg + end_offset(last_car, "rear",
                                                                               params))
            )
        last_car = b.cars[-1]
        if kind == "C":
            b.x_next = last_car.x_cg + last_car.s_r
    model = "mixed" if len(kinds) > 1 or kinds[0][0] == "C" else "II"
    return Consist(tuple(b.cars), tuple(b.trucks), tuple(b.joints), tuple(b.couplers), model,
                   params)


def block_index(consist: Consist) -> dict[int, int]:
    """Which block (0-based, front first) each car of a consist belongs to.

    A conventional vehicle is a block of its own; a run of articulated cars is one block
    until a coupler separates it from the next (the one rule of :func:`blocks_of`,
    :func:`rebuild` and :func:`articss.studies.arrangement.block_map`).

    Parameters
    ----------
    consist : Consist
        From :func:`articulated` or :func:`mixed`.

    Returns
    -------
    dict of int -> int
        Car number to block index.
    """
    coupled = {(c.front_car, c.rear_car) for c in consist.couplers}
    out: dict[int, int] = {}
    block, prev = -1, None
    for car in consist.cars:
        if (car.kind == "conventional" or prev is None or prev.kind == "conventional"
                or (prev.number, car.number) in coupled):
            block += 1
        out[car.number] = block
        prev = car
    return out


def blocks_of(consist: Consist) -> list:
    """The blocks of a consist, as :func:`mixed` takes them (split by :func:`block_index`).

    Parameters
    ----------
    consist : Consist
        As :func:`block_index`.

    Returns
    -------
    list
        Front to rear, ``"conventional"`` or a number of articulated cars, e.g.
        ``["conventional", 8, "conventional"]`` (``[10]`` for a 10-car Model II consist).
    """
    index = block_index(consist)
    blocks: list = []
    for car in consist.cars:
        if index[car.number] == len(blocks):
            blocks.append("conventional" if car.kind == "conventional" else 0)
        if car.kind != "conventional":
            blocks[-1] += 1
    return blocks


def rebuild(consist: Consist, params: Parameters) -> Consist:
    """The same consist layout built from another parameter set.

    For a parameter point in general (overrides, the layout, the model options and the
    model itself) use :class:`articss.models.factory.ModelPoint`, which builds its consist
    the same way.

    Parameters
    ----------
    consist : Consist
        From :func:`articulated` or :func:`mixed`.
    params : Parameters
        The new parameter set.

    Returns
    -------
    Consist
    """
    if consist.model in ("I", "II"):
        return articulated(consist.n_articulated, consist.model, params)
    return mixed(blocks_of(consist), params)
