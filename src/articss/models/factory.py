"""One path from a parameter point to a model: :class:`ModelPoint`.

A *parameter point* is everything a model is a function of: a parameter set with the
point's overrides (base keys ``conicity=0.035``, per-element keys ``truck.first.conicity``,
``car.3.m_c``, ``joint.last.m_j``, sections ``conventional.m_c``, ``coupler.k_y``: the one
parser of :meth:`articss.Parameters.replace`, which ``load_parameters`` and ``--set`` use too),
the consist description (articulated cars with Model II or Model I ends, or the blocks of a
mixed consist) and the model options. Every study, sensitivity, design, curving and
calibration path and the command line build their models here::

    point = ModelPoint(n_cars=3).replace(**{"truck.first.conicity": 0.05})
    model = point.model()              # LateralModel (point.model("vertical"): VerticalModel)
    consist = point.consist()          # the consist alone (cheap: no matrices)

Anything that produces parameter values (a calibration, a wheel-rail contact computation
giving ``conicity``, ``gamma``, ``delta``, creep coefficients and loads per truck) enters
through :meth:`ModelPoint.replace`, so that every derived quantity (the kinematic frequencies
of :func:`articss.models.kinematics.truck_kinematics`, the loads) reads the same values as
the model.

The speed is not part of a point: every model of articss is in canonical speed form
(``A(V) = A0 + A1/V + A2 V``), so one assembled model serves every speed; pass the speed to
the model's methods (``model.first_order().A(V)``, ``model.state_space(V)``) or to the
analysis.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

from ..consist import Consist, ConsistError, articulated, blocks_of, mixed
from ..parameters import Parameters, load_parameters
from . import lateral, vertical
from .lateral import LateralModel, LateralOptions
from .vertical import VerticalModel, VerticalOptions

__all__ = ["ModelPoint", "MODEL_KINDS"]

#: Kinds of model a point builds (:meth:`ModelPoint.model`).
MODEL_KINDS = ("lateral", "vertical")


def _options(value, cls, what: str):
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        return cls(**value)
    raise TypeError(f"{what} must be a {cls.__name__} or a mapping of its fields, got "
                    f"{type(value).__name__}")


def _layout(source) -> dict:
    """The layout fields of a consist or of a point."""
    if isinstance(source, Consist):
        if source.model in ("I", "II"):
            return {"n_cars": source.n_articulated, "consist_model": source.model}
        return {"blocks": tuple(blocks_of(source))}
    if source.blocks is not None:
        return {"blocks": source.blocks}
    return {"n_cars": source.n_cars, "consist_model": source.consist_model}


@dataclass(frozen=True)
class ModelPoint:
    """A parameter point: parameters, consist description and model options.

    Parameters
    ----------
    params : Parameters, optional
        The parameter set, overrides included (default: the built-in baseline). Change it
        with :meth:`replace`.
    n_cars : int
        Articulated cars (ignored when ``blocks`` is given), >= 1 (checked, with the rest of
        the layout, by :meth:`consist`).
    consist_model : {"II", "I"}
        Ends of an all-articulated consist, as :func:`articss.articulated` (ignored when
        ``blocks`` is given).
    blocks : sequence, optional
        A mixed consist, as :func:`articss.mixed` (``["conventional", 8, "conventional"]``).
    options : LateralOptions or mapping, optional
        Lateral model options (or their fields); default the library's.
    vertical_options : VerticalOptions or mapping, optional
        Vertical model options (or their fields); default the library's.

    Attributes
    ----------
    params : Parameters
    n_cars : int
    consist_model : str
    blocks : tuple or None
    options : LateralOptions
    vertical_options : VerticalOptions

    See Also
    --------
    articss.Parameters.replace : the override syntax.
    articss.consist.check_element_overrides : overrides of elements a consist lacks.
    """

    params: Parameters | None = None
    n_cars: int = 10
    consist_model: str = "II"
    blocks: tuple | None = None
    options: LateralOptions | Mapping | None = None
    vertical_options: VerticalOptions | Mapping | None = None
    # The consist a point was made from (ModelPoint.of), reused while the point is unchanged
    # so that its model is built on that very consist.
    _consist: Consist | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        put = object.__setattr__
        params = load_parameters() if self.params is None else self.params
        if not isinstance(params, Parameters):
            raise TypeError(f"params must be a Parameters set (articss.load_parameters), got "
                            f"{type(params).__name__}")
        put(self, "params", params)
        # the layout itself is checked where the consist is built (ModelPoint.consist)
        put(self, "consist_model", str(self.consist_model).upper())
        if self.blocks is not None:
            if isinstance(self.blocks, (str, bytes)):
                raise ConsistError("blocks must be a list like ['conventional', 8, "
                                   f"'conventional'], got {self.blocks!r}")
            put(self, "blocks", tuple(self.blocks))
        put(self, "options", _options(self.options, LateralOptions, "options"))
        put(self, "vertical_options", _options(self.vertical_options, VerticalOptions,
                                               "vertical_options"))
        if self._consist is not None and (self._consist.params is not self.params
                                          or _layout(self._consist) != _layout(self)):
            put(self, "_consist", None)  # e.g. dataclasses.replace(point, n_cars=3)

    @classmethod
    def of(cls, source, options: LateralOptions | Mapping | None = None,
           vertical_options: VerticalOptions | Mapping | None = None) -> ModelPoint:
        """The point of a consist or of a lateral model (its consist and options).

        Parameters
        ----------
        source : Consist or LateralModel
            A consist (:func:`articss.articulated`, :func:`articss.mixed`), or a lateral
            model, whose options become the point's unless ``options`` is given.
        options : LateralOptions or mapping, optional
            Lateral model options (default: the model's, else the library's).
        vertical_options : VerticalOptions or mapping, optional
            Vertical model options (default the library's).

        Returns
        -------
        ModelPoint
            Its :meth:`consist` is ``source``'s consist itself until the point is changed.

        Raises
        ------
        TypeError
            For anything but a consist or a lateral model.
        """
        if isinstance(source, LateralModel):
            consist = source.consist
            options = source.options if options is None else options
        elif isinstance(source, Consist):
            consist = source
        else:
            raise TypeError("ModelPoint.of needs a Consist or a LateralModel, got "
                            f"{type(source).__name__}")
        return cls(consist.params, options=options, vertical_options=vertical_options,
                   _consist=consist, **_layout(consist))

    def replace(self, overrides: Mapping | None = None, /, **more) -> ModelPoint:
        """The point with parameter values changed.

        Parameters
        ----------
        overrides : Mapping, optional
            ``{key: value}``, keys as :meth:`articss.Parameters.replace` takes them (base
            keys, ``"truck.first.conicity"``, ``"car.3.m_c"``, ``"conventional.m_c"``,
            ``"coupler.k_y"``).
        **more
            Further ``key=value`` changes of base keys.

        Returns
        -------
        ModelPoint
            ``self`` when nothing changes.

        Raises
        ------
        articss.ParameterError
            An unknown key or an invalid value (an element the consist lacks is refused by
            :meth:`consist`).
        """
        changes = {**dict(overrides or {}), **more}
        if not changes:
            return self
        return replace(self, params=self.params.replace(**changes), _consist=None)

    def consist(self) -> Consist:
        """The consist of the point (cheap: no matrices; validates the overrides).

        Returns
        -------
        Consist

        Raises
        ------
        ConsistError
            An override of an element the consist does not have, or a bad layout.
        """
        if self._consist is not None:
            return self._consist
        if self.blocks is not None:
            return mixed(list(self.blocks), self.params)
        return articulated(self.n_cars, self.consist_model, self.params)

    def model(self, kind: str = "lateral", *,
              progress: Callable[[float], None] | None = None
              ) -> LateralModel | VerticalModel:
        """The assembled model of the point.

        Parameters
        ----------
        kind : {"lateral", "vertical"}
            :func:`articss.lateral_model` with :attr:`options`, or
            :func:`articss.vertical_model` with :attr:`vertical_options`.
        progress : callable, optional
            Build progress (0..1) of a lateral model, as :func:`articss.lateral_model`.

        Returns
        -------
        LateralModel or VerticalModel

        Raises
        ------
        ValueError
            An unknown ``kind``, or ``progress`` with a vertical model.
        """
        if kind == "lateral":
            # the builders are looked up at call time (a test injects failures there)
            return lateral.lateral_model(self.consist(), self.options, progress=progress)
        if kind == "vertical":
            if progress is not None:
                raise ValueError("progress= applies to a lateral model only")
            return vertical.vertical_model(self.consist(), self.vertical_options)
        raise ValueError(f"kind must be one of {MODEL_KINDS}, got {kind!r}")
