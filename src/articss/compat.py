"""Old import paths kept for one release, as python-control does: a ``FutureWarning`` names
the new place.

Two kinds of move, one mechanism (a name resolved from a ``"module:name"`` string on first
use, with a warning):

* a module whose names moved ends with::

      __getattr__ = moved_names(__name__, {"OldName": "articss.new_module:NewName"})

* a method whose job moved to an analysis function forwards to it through
  :func:`deprecated_method` (the target is a ``"module:name"`` string too, so that a model
  module need not import the analysis layer); a deprecated attribute is a
  :class:`DeprecatedAttribute`;
* a whole module that moved (the flat modules of articss 0.1 went into subpackages) is listed
  in :data:`MOVED_MODULES`; :func:`install_module_moves` (run by ``import articss``) makes
  ``import articss.old`` and ``from articss.old import x`` give the new module's names, with a
  ``FutureWarning`` naming the new module.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types
import warnings
from collections.abc import Callable, Mapping, Sequence
from types import MappingProxyType

__all__ = ["moved_names", "legacy_positional", "MOVED_MODULES", "install_module_moves",
           "deprecated_method", "DeprecatedAttribute"]


def moved_names(module: str, moves: Mapping[str, str]) -> Callable[[str], object]:
    """A module ``__getattr__`` that resolves moved names with a ``FutureWarning``.

    Parameters
    ----------
    module : str
        The old module's ``__name__``.
    moves : mapping
        ``{old name: "new.module:new_name"}``.

    Returns
    -------
    callable
        ``__getattr__(name)`` for the old module (PEP 562).
    """
    def __getattr__(name: str):
        if name not in moves:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        target, new = moves[name].split(":")
        warnings.warn(f"{module}.{name} moved to {target}.{new}; the old path will be removed "
                      "in the next release", FutureWarning, stacklevel=2)
        return getattr(importlib.import_module(target), new)

    return __getattr__


def legacy_positional(where: str, args: Sequence, names: Sequence[str], given: Mapping,
                      advice: str) -> dict:
    """Keyword values of arguments passed positionally in an old signature, with a warning.

    Parameters
    ----------
    where : str
        The function, for the message (``"VerticalModel.state_space"``).
    args : sequence
        The positional values beyond the new signature's positional ones.
    names : sequence of str
        The old signature's names of those positions, in order.
    given : mapping
        Keyword values the caller passed explicitly (name -> value, None when not passed).
    advice : str
        How to call it now, for the message.

    Returns
    -------
    dict
        ``{name: value}`` of the positional arguments in their old meaning.

    Raises
    ------
    TypeError
        More positional values than the old signature had, or a value given both
        positionally and by keyword.
    """
    if len(args) > len(names):
        raise TypeError(f"{where}: too many positional arguments ({len(args)} after the "
                        f"new positional ones; {advice})")
    out = dict(zip(names, args, strict=False))
    both = [k for k in out if given.get(k) is not None]
    if both:
        raise TypeError(f"{where}: {both} given both positionally and by keyword")
    warnings.warn(f"{where}: positional {', '.join(out)} keep their old meaning for one "
                  f"release and will then be an error; {advice}", FutureWarning, stacklevel=3)
    return out


def deprecated_method(where: str, target: str, instead: str) -> Callable:
    """The function a deprecated method forwards to, after a ``FutureWarning`` naming it.

    Parameters
    ----------
    where : str
        The deprecated method, for the message (``"VerticalModel.modes()"``).
    target : str
        ``"module:name"`` of the function to call, resolved on use.
    instead : str
        The call to write instead, for the message (``"articss.modes(model)"``).

    Returns
    -------
    callable
        The target function.
    """
    warnings.warn(f"{where} is deprecated and will be removed in the next release; call "
                  f"{instead}", FutureWarning, stacklevel=3)
    module, name = target.split(":")
    return getattr(importlib.import_module(module), name)


class DeprecatedAttribute:
    """A class attribute kept for one release: reading it on an instance warns.

    Parameters
    ----------
    value : object
        What it still returns.
    advice : str
        What to do instead, for the ``FutureWarning``.
    """

    def __init__(self, value, advice: str):
        self.value = value
        self.advice = advice
        self.name = "attribute"

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:  # the class itself (introspection, documentation): no warning
            return self
        warnings.warn(f"{type(obj).__name__}.{self.name} is deprecated and will be removed in "
                      f"the next release; {self.advice}", FutureWarning, stacklevel=2)
        return self.value


#: Modules that moved in the layout by purpose (CHANGELOG.md, docs/architecture.md): old
#: dotted name -> new one. Importing an old name gives the new module's names for one release.
MOVED_MODULES: Mapping[str, str] = MappingProxyType({
    "articss.model": "articss.models.base",
    "articss.assembly": "articss.models.assembly",
    "articss.channels": "articss.models.channels",
    "articss.plant": "articss.models.track_input",
    "articss.delays": "articss.models.delays",
    "articss.frequency": "articss.models.frequency",
    "articss.descriptor": "articss.models.descriptor",
    "articss.lateral": "articss.models.lateral",
    "articss.lateral_outputs": "articss.models.lateral_outputs",
    "articss.vertical": "articss.models.vertical",
    "articss.closedloop": "articss.models.feedback",
    "articss.family": "articss.models.speed_families",
    "articss.kinematics": "articss.models.kinematics",
    "articss.engines": "articss.stability.engines",
    "articss.speed_results": "articss.stability.results",
    "articss.tracking": "articss.stability.newton",
    "articss.longtrain": "articss.stability.long_train",
    "articss.skin": "articss.stability.scaling",
    "articss.modal": "articss.stability.modal",
    "articss.locus": "articss.stability.locus",
    "articss.sensitivity": "articss.stability.sensitivity",
    "articss.track": "articss.ride.track",
    "articss.track_spectra": "articss.ride.track_spectra",
    "articss.response": "articss.ride.response",
    "articss.comfort": "articss.ride.comfort",
    "articss.norms": "articss.ride.norms",
    "articss.dropouts": "articss.ride.dropouts",
    "articss.bode": "articss.ride.dropouts",
    "articss.ride.bode": "articss.ride.dropouts",
    "articss.continuation": "articss.studies.continuation",
    "articss.arrangement": "articss.studies.arrangement",
    "articss.curving_results": "articss.curving.results",
    "articss.curving_studies": "articss.curving.studies",
    "articss.figures": "articss.plotting.figures",
    "articss.plotting_vertical": "articss.plotting.vertical",
    "articss.report.values": "articss.calibration.report_values",
    "articss.cli_vertical": "articss.cli.vertical",
})


class _MovedModule(types.ModuleType):
    """Stand-in for a moved module: every attribute is the new module's."""

    def __init__(self, name: str, target: types.ModuleType):
        super().__init__(name, target.__doc__)
        self.__dict__["_target"] = target

    def __getattr__(self, attr):
        return getattr(self.__dict__["_target"], attr)

    def __dir__(self):
        return dir(self.__dict__["_target"])


class _MovedModuleFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds the old dotted names of :data:`MOVED_MODULES` (PEP 451 finder and loader)."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname in MOVED_MODULES:
            return importlib.util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec):
        new = MOVED_MODULES[spec.name]
        # stacklevel 2 is the importing line: the warnings module skips the import system
        warnings.warn(f"{spec.name} moved to {new}; the old path will be removed in the next "
                      "release", FutureWarning, stacklevel=2)
        return _MovedModule(spec.name, importlib.import_module(new))

    def exec_module(self, module):
        return None


def install_module_moves() -> None:
    """Make the old module paths of :data:`MOVED_MODULES` importable (idempotent)."""
    if not any(isinstance(f, _MovedModuleFinder) for f in sys.meta_path):
        sys.meta_path.append(_MovedModuleFinder())
