"""Arrangement study: how the order of conventional and articulated vehicles, and the model of
the coupling between them, change the critical speed (issue 15; report ch. 4, future work).

The report closes: "the arrangement of vehicles in the consist can have a significant effect
on the stability of the consist ... The issues that are important refer to the coupling
between the vehicles and how it is to be modeled." This module runs the critical-speed search
of :func:`articss.critical_speed` for every arrangement of a list (power cars at both ends
``"C+8+C"``, a power car inside ``"4+C+4"``, two articulated sets ``"5+5"``, a pure
articulated set ``"10"``) and every coupler model (:func:`coupler_models`: the named choices
of ``articss/data/couplers.toml``, each with its source), in parallel through
:func:`articss.parallel.run` like :mod:`articss.studies`, and reports where the critical mode
lives: the block holding its largest element, the part of that block, and the share of the
mode's lateral amplitude in it.

Results are a :class:`articss.studies.StudyTable` (keys ``arrangement`` and ``coupler``), so
``.records()`` (JSON) and ``.to_csv()`` work as for the other studies. This module imports
:mod:`articss.studies`, so ``studies`` cannot re-export it (the import graph has no cycles):
use ``articss.studies.arrangement.arrangement_study``.
"""

from __future__ import annotations

import difflib
import functools
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from types import MappingProxyType

import numpy as np

from ..compat import moved_names
from ..consist import Consist, ConsistError, block_index
from ..models.factory import ModelPoint
from ..parallel import run
from ..parameters import SECTION_SPEC, Parameters, load_parameters
from .sweeps import StudyTable, add_outcome_columns

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["ArrangementError", "CouplerModel", "Arrangement", "coupler_models",
           "parse_arrangement", "standard_arrangements", "block_map", "arrangement_study",
           "LOCATION_COLUMNS"]

__getattr__ = moved_names(__name__, {
    "plot_arrangements": "articss.plotting.studies:arrangement_plot",
    "plot_coupler_sweep": "articss.plotting.studies:coupler_sweep_plot",
})

#: Columns of an arrangement study beyond those of :class:`~articss.studies.StudyTable`.
LOCATION_COLUMNS = ("critical_block", "critical_block_kind", "critical_part",
                    "critical_location", "critical_block_share")


class ArrangementError(ConsistError):
    """An arrangement or coupler model that cannot be studied (one-line message)."""


@dataclass(frozen=True)
class CouplerModel:
    """One model of the coupling between two vehicles of different blocks.

    Attributes
    ----------
    name : str
        Short name (``"pinned"``), the ``coupler`` column of the study.
    values : Mapping[str, float]
        Keys of the ``[coupler]`` section it sets (``k_y`` N/m, ``c_y`` N s/m, ``k_yaw``
        N m/rad, ``c_yaw`` N m s/rad, ...); keys it leaves out keep the parameter set's value.
    description : str
        What it models.
    source : str
        Where the values come from (``[assumed]``, ``[limit]`` ...).
    range : str
        The range of validity or of plausible values.
    """

    name: str
    values: Mapping[str, float] = field(default_factory=dict)
    description: str = ""
    source: str = ""
    range: str = ""

    def overrides(self) -> dict:
        """The model as parameter overrides (``{"coupler.k_y": ...}``).

        Returns
        -------
        dict
            Dotted keys for :meth:`articss.Parameters.replace`.
        """
        return {f"coupler.{k}": float(v) for k, v in self.values.items()}


_COUPLERS: Mapping[str, CouplerModel] | None = None


def coupler_models() -> Mapping[str, CouplerModel]:
    """The named coupler models shipped with articss (``articss/data/couplers.toml``).

    ``baseline`` (the parameter set's own ``[coupler]`` section: a centring spring), ``free``
    (a pin-jointed drawbar: no restraint), ``pinned`` (a laterally rigid pin, free in yaw)
    and ``buffered`` (screw coupling with side buffers: laterally free, yaw restrained).
    Their sources and ranges are in the file and in ``docs/arrangement.md``.

    Returns
    -------
    Mapping of str -> CouplerModel
        In the file's order.
    """
    global _COUPLERS
    if _COUPLERS is None:
        path = resources.files("articss") / "data" / "couplers.toml"
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        out = {}
        for name, table in data.items():
            vals = {k: v for k, v in table.items()
                    if k not in ("description", "source", "range")}
            out[name] = _checked(CouplerModel(name, MappingProxyType(vals),
                                              table.get("description", ""),
                                              table.get("source", ""), table.get("range", "")))
        _COUPLERS = MappingProxyType(out)
    return _COUPLERS


def _checked(model: CouplerModel) -> CouplerModel:
    """A coupler model whose keys and values the ``[coupler]`` section accepts."""
    spec = SECTION_SPEC["coupler"]
    for k in model.values:
        if k not in spec:
            close = difflib.get_close_matches(k, sorted(spec), n=2, cutoff=0.5)
            hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
            raise ArrangementError(f"coupler model {model.name!r}: unknown [coupler] key "
                                   f"{k!r}{hint}")
    load_parameters().replace(**model.overrides())  # values: numbers, >= 0 (one line)
    return model


def _coupler(spec) -> CouplerModel:
    if isinstance(spec, CouplerModel):
        return _checked(spec)
    models = coupler_models()
    if isinstance(spec, str) and spec in models:
        return models[spec]
    close = difflib.get_close_matches(str(spec), list(models), n=2, cutoff=0.5)
    hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
    raise ArrangementError(f"unknown coupler model {spec!r} (known: {', '.join(models)}, or "
                           f"a CouplerModel){hint}")


@dataclass(frozen=True)
class Arrangement:
    """An order of blocks, front to rear, as :func:`articss.mixed` takes it.

    Attributes
    ----------
    blocks : tuple
        ``"conventional"`` or a number of articulated cars (Model II ends), front first.
    name : str
        Compact form, ``"C+8+C"``: ``C`` a conventional vehicle, a number an articulated set.
    """

    blocks: tuple
    name: str

    @property
    def n_couplers(self) -> int:
        """Couplers between the blocks (``len(blocks) - 1``)."""
        return len(self.blocks) - 1

    @property
    def n_bodies(self) -> int:
        """Car bodies of every kind."""
        return sum(1 if b == "conventional" else b for b in self.blocks)


def parse_arrangement(spec) -> Arrangement:
    """An arrangement from its text (``"C+8+C"``) or its blocks (``["conventional", 8, "C"]``).

    Parameters
    ----------
    spec : str or sequence or Arrangement
        Text: blocks separated by ``+``, each ``C`` (or ``conventional``, any case) or a
        whole number >= 1 of articulated cars. A sequence: the same items, as
        :func:`articss.mixed`.

    Returns
    -------
    Arrangement

    Raises
    ------
    ArrangementError
        An empty arrangement, or a block that is neither a conventional vehicle nor a whole
        number >= 1 (one line naming it).
    """
    if isinstance(spec, Arrangement):
        return spec
    if isinstance(spec, str):
        items: list = [tok.strip() for tok in spec.split("+")]
    elif isinstance(spec, Sequence) and not isinstance(spec, bytes):
        items = list(spec)
    else:
        raise ArrangementError(f"arrangement {spec!r}: give a text like 'C+8+C' or a list of "
                               "blocks like ['conventional', 8, 'conventional']")
    if not items or items == [""]:
        raise ArrangementError("arrangement is empty: give at least one block, e.g. 'C+8+C'")
    blocks = []
    for item in items:
        if isinstance(item, str) and item.lower() in ("c", "conventional"):
            blocks.append("conventional")
            continue
        n = item
        if isinstance(item, str) and item.isdigit():
            n = int(item)
        if isinstance(n, bool) or not hasattr(n, "__index__") or int(n) < 1:
            raise ArrangementError(
                f"arrangement {spec!r}: block {item!r} is neither 'C' (a conventional vehicle)"
                " nor a whole number >= 1 of articulated cars")
        blocks.append(int(n))
    name = "+".join("C" if b == "conventional" else str(b) for b in blocks)
    return Arrangement(tuple(blocks), name)


def standard_arrangements(n_bodies: int = 10) -> list[Arrangement]:
    """The arrangements of the report's study, for consists of ``n_bodies`` car bodies.

    Parameters
    ----------
    n_bodies : int
        Car bodies of every arrangement, >= 4 (default 10, the report's consist).

    Returns
    -------
    list of Arrangement
        ``n`` (pure articulated, the reference), ``C+m+C`` (power cars at both ends, TGV),
        ``C+m`` and ``m+C`` (one power car leading or trailing), ``C+C+m`` (both power cars
        leading), ``k+C+C+l`` (power cars inside) and ``k+l`` (two articulated sets), with
        ``m = n - 2``, ``k = m // 2``, ``l = m - k``. ``C+m`` and ``m+C`` have ``n - 1``
        bodies and ``k+l`` has ``n - 2``: the same articulated sets as ``C+m+C``, so that the
        power cars are what changes.
    """
    n = int(n_bodies)
    if n < 4:
        raise ArrangementError(f"standard arrangements need n_bodies >= 4, got {n_bodies!r}")
    m = n - 2
    k = m // 2
    texts = [str(n), f"C+{m}+C", f"C+{m}", f"{m}+C", f"C+C+{m}", f"{k}+C+C+{m - k}",
             f"{k}+{m - k}"]
    return [parse_arrangement(t) for t in texts]


def block_map(consist: Consist) -> dict[str, int]:
    """Which block (0-based, front first) each body of a mixed consist belongs to.

    Blocks are found by :func:`articss.consist.block_index`: a conventional vehicle is
    a block; articulated cars are one block until a coupler separates them.

    Parameters
    ----------
    consist : Consist
        From :func:`articss.mixed` or :func:`articss.articulated`.

    Returns
    -------
    dict of str -> int
        Body name (``"truck3"``, ``"joint4"``, ``"car2"``, ``"conv1"``) to block index.
    """
    of_car = block_index(consist)
    out = {car.name: of_car[car.number] for car in consist.cars}
    for t in consist.trucks:
        out[t.name] = of_car[t.front_car if t.front_car is not None else t.rear_car]
    for j in consist.joints:
        out[j.name] = of_car[j.front_car if j.front_car is not None else j.rear_car]
    return out


def _locate(consist: Consist, arr: Arrangement, mode) -> dict:
    """Block, part and amplitude share of a mode's largest element."""
    none = {"critical_block": 0, "critical_block_kind": "", "critical_part": "",
            "critical_location": "", "critical_block_share": None}
    if mode is None:
        return none
    blocks = block_map(consist)
    body = mode.largest_element.split(".")[0]
    b = blocks[body]
    kind = "conventional" if arr.blocks[b] == "conventional" else "articulated"
    nb = len(arr.blocks)
    where = ("alone" if nb == 1 else "front" if b == 0 else "rear" if b == nb - 1
             else "inner")
    if kind == "articulated":
        # The part of the set: its front or rear third, or between (by position along it).
        pos = consist.body_positions()
        xs = [pos[name] for name, bb in blocks.items() if bb == b]
        lo, hi = min(xs), max(xs)
        frac = (pos[body] - lo) / (hi - lo) if hi > lo else 0.0
        part = "front end" if frac < 1 / 3 else "rear end" if frac > 2 / 3 else "interior"
        label = f"articulated {part}"
        text = f"block {b + 1} of {nb} ({arr.blocks[b]} articulated, {where}), {part}"
    else:
        label = f"conventional {where}" if nb > 1 else "conventional"
        text = f"block {b + 1} of {nb} (conventional, {where})"
    # Share of the mode's lateral amplitude (the .y coordinates, all m) in that block.
    amp = np.abs(np.asarray(mode.shape)) ** 2
    lat = [i for i, lab in enumerate(mode.labels) if lab.endswith(".y")]
    in_b = [i for i in lat if blocks[mode.labels[i].split(".")[0]] == b]
    total = float(amp[lat].sum())
    share = float(amp[in_b].sum()) / total if total > 0 else None
    return {"critical_block": b + 1, "critical_block_kind": kind, "critical_part": label,
            "critical_location": text, "critical_block_share": share}


def _point(item, params: Parameters, vmin_kmh, vmax_kmh, options, method, step_kmh,
           full_search) -> dict:
    """One arrangement with one coupler model (a pure function of its inputs)."""
    from ..stability.search import critical_speed

    arr, overrides = item
    model = ModelPoint(params, blocks=arr.blocks, options=options).replace(overrides).model()
    consist = model.consist
    first_only = method != "scan" and not full_search
    res = critical_speed(model, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh, method=method,
                         step_kmh=step_kmh, first_crossing_only=first_only, limit_blas=False)
    row = res.row()
    # The mode is located wherever the search reports one: at the critical speed, or at
    # vmin when already unstable there; none when stable throughout.
    row.update(_locate(consist, arr, res.mode if not res.stable else None))
    return row


def arrangement_study(arrangements: Sequence, couplers: Sequence = ("baseline",),
                      params: Parameters | None = None, vmin_kmh: float = 20.0,
                      vmax_kmh: float = 600.0, n_jobs: int | None = None,
                      backend: str | None = None,
                      progress: Callable[[float], None] | None = None,
                      options: Mapping | None = None, method: str = "auto",
                      step_kmh: float | None = None, full_search: bool = False) -> StudyTable:
    """Critical speed, critical-mode location and frequency of every arrangement and coupler.

    Every arrangement is studied with every coupler model; an arrangement of one block has no
    coupler and is studied once (coupler ``"none"``).

    Parameters
    ----------
    arrangements : sequence
        Arrangements as :func:`parse_arrangement` reads them (``"C+8+C"``,
        ``["conventional", 8, "conventional"]``, :class:`Arrangement`), or
        :func:`standard_arrangements`.
    couplers : sequence of str or CouplerModel
        Coupler models: names of :func:`coupler_models` (``"baseline"``, ``"free"``,
        ``"pinned"``, ``"buffered"``) or :class:`CouplerModel` objects. Default the parameter
        set's own ``[coupler]`` section.
    params : Parameters, optional
        Base set (default the baseline); its ``[conventional]`` section is the conventional
        vehicle.
    vmin_kmh, vmax_kmh : float
        Search range, km/h.
    n_jobs : int, optional
        Parallel workers (default one per core); 1 runs serially.
    backend : str, optional
        joblib backend, as :func:`articss.studies.sweep`.
    progress : callable, optional
        Called with the completed fraction.
    options : Mapping, optional
        :class:`articss.LateralOptions` fields.
    method : str
        Critical-speed method, as :func:`articss.critical_speed`.
    step_kmh : float, optional
        Largest scan step, as :func:`articss.studies.critical_point`.
    full_search : bool
        Search the whole range (re-stabilisation found); default first crossing only.

    Returns
    -------
    StudyTable
        Keys ``("arrangement", "coupler")`` (text); columns ``n_bodies``, ``n_articulated``,
        ``n_conventional``, ``critical_speed_kmh`` (NaN when stable), ``frequency_hz``,
        ``damping_ratio``, ``largest_element``, ``critical_block`` (1-based block holding
        the largest element, 0 when stable), ``critical_block_kind`` (``"conventional"`` or
        ``"articulated"``), ``critical_part`` (``"conventional front"``, ``"articulated rear
        end"`` ...: the block's kind and, for an articulated set, its front third, interior
        or rear third), ``critical_location`` (in words), ``critical_block_share`` (share of
        the mode's lateral amplitude squared in that block, 0..1), ``vmin_kmh``,
        ``vmax_kmh``, then the outcome columns of :class:`~articss.studies.StudyTable`.

    Raises
    ------
    ArrangementError
        An empty list, a bad arrangement or an unknown coupler model (one line).
    ConsistError, ParameterError
        A parameter set that does not fit an arrangement (checked before any work).
    """
    if isinstance(arrangements, (str, Arrangement)):
        arrangements = [arrangements]
    arrs = [parse_arrangement(a) for a in arrangements]
    if not arrs:
        raise ArrangementError("no arrangements given")
    if isinstance(couplers, (str, CouplerModel)):
        couplers = [couplers]
    models = [_coupler(c) for c in couplers]
    if not models:
        raise ArrangementError("no coupler models given")
    base = params or load_parameters()
    items, labels = [], []
    for arr in arrs:
        for model in (models if arr.n_couplers else models[:1]):
            point = ModelPoint(base, blocks=arr.blocks).replace(model.overrides())
            try:
                point.consist()  # cheap: overrides that miss an element fail here
            except ConsistError as exc:
                raise ConsistError(f"arrangement {arr.name}: {exc}") from None
            items.append((arr, model.overrides()))
            labels.append((arr, model.name if arr.n_couplers else "none"))
    res = run(functools.partial(_point, params=base, vmin_kmh=vmin_kmh, vmax_kmh=vmax_kmh,
                                options=options, method=method, step_kmh=step_kmh,
                                full_search=full_search),
              items, n_jobs=n_jobs, progress=progress, backend=backend)
    return _table(labels, res, vmin_kmh, vmax_kmh)


def _ints(values) -> np.ndarray:
    out = np.empty(len(values), dtype=object)
    out[:] = [int(v) for v in values]
    return out


def _table(labels, results, vmin_kmh, vmax_kmh) -> StudyTable:
    cols: dict[str, np.ndarray] = {
        "arrangement": np.array([a.name for a, _ in labels]),
        "coupler": np.array([c for _, c in labels]),
        # Whole numbers as Python ints (object arrays), so that .records() is JSON-ready.
        "n_bodies": _ints([a.n_bodies for a, _ in labels]),
        "n_articulated": _ints([sum(b for b in a.blocks if b != "conventional")
                                for a, _ in labels]),
        "n_conventional": _ints([a.blocks.count("conventional") for a, _ in labels]),
    }
    for name in ("critical_speed_kmh", "frequency_hz", "damping_ratio"):
        cols[name] = np.array([np.nan if r[name] is None else r[name] for r in results], float)
    cols["largest_element"] = np.array([r["largest_element"] or "" for r in results])
    cols["critical_block"] = _ints([r["critical_block"] for r in results])
    for name in ("critical_block_kind", "critical_part", "critical_location"):
        cols[name] = np.array([r[name] for r in results])
    cols["critical_block_share"] = np.array(
        [np.nan if r["critical_block_share"] is None else r["critical_block_share"]
         for r in results], float)
    cols["vmin_kmh"] = np.full(len(results), float(vmin_kmh))
    cols["vmax_kmh"] = np.full(len(results), float(vmax_kmh))
    add_outcome_columns(cols, results)
    return StudyTable(cols, ("arrangement", "coupler"))
