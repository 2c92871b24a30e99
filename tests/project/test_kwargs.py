"""Keyword arguments, in python-control's manner (its ``kwargs_test.py``).

* every parameter a public docstring documents exists in the signature (no stale docs);
* every public callable that takes ``**kwargs`` is listed below with a call that passes an
  unknown keyword, and that call fails with an error naming it: nothing is silently
  swallowed. A new ``**kwargs`` without an entry here fails :func:`test_every_kwargs_is_tested`.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import warnings

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import articss  # noqa: E402


def _public_callables():
    seen = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        for info in pkgutil.walk_packages(articss.__path__, "articss."):
            if info.name.rsplit(".", 1)[-1].startswith("_"):
                continue
            mod = importlib.import_module(info.name)
            for attr in getattr(mod, "__all__", []):
                obj = getattr(mod, attr)
                if getattr(obj, "__module__", None) != mod.__name__:
                    continue
                if inspect.isfunction(obj):
                    seen.setdefault(f"{info.name}.{attr}", obj)
                elif inspect.isclass(obj):
                    for k, v in vars(obj).items():
                        if inspect.isfunction(v) and (not k.startswith("_") or k == "__init__"):
                            seen.setdefault(f"{info.name}.{attr}.{k}", v)
    return seen


CALLABLES = _public_callables()


def _var_keyword(func):
    return [p.name for p in inspect.signature(func).parameters.values()
            if p.kind is inspect.Parameter.VAR_KEYWORD]


def _documented(doc: str) -> list[str]:
    m = re.search(r"Parameters\n-+\n(.*?)(?=\n[A-Z][A-Za-z ]+\n-{3,}\n|\Z)", doc or "", re.S)
    names = []
    for line in (m.group(1).splitlines() if m else []):
        if line and not line.startswith(" "):
            names += [p.strip() for p in line.split(" : ")[0].split(",")]
    return [n for n in names if n]


@pytest.mark.parametrize("name", sorted(CALLABLES))
def test_documented_parameters_exist(name):
    func = CALLABLES[name]
    params = inspect.signature(func).parameters
    star = {f"*{p.name}" for p in params.values() if p.kind is p.VAR_POSITIONAL}
    star |= {f"**{p.name}" for p in params.values() if p.kind is p.VAR_KEYWORD}
    stale = [n for n in _documented(inspect.getdoc(func))
             if n not in params and n not in star and n.lstrip("*") not in params]
    assert stale == [], f"{name} documents parameters it does not take: {stale}"


# -- every **kwargs, with a call that passes an unknown keyword --------------------------------
def _lateral():
    return articss.lateral_model(articss.articulated(1))


def _locus():
    return articss.stability.speed_locus(_lateral(), [50.0, 80.0])


def _dropouts():
    vert = articss.vertical_model(articss.articulated(2))
    import numpy as np

    return articss.ride.dropout_response(vert, 80.0, "car1.z", np.linspace(0.5, 5.0, 40))


def _parser():
    from articss.cli.common import Parser

    return Parser(prog="x", no_such_option=1)


def _nonlinear():
    return articss.nonlinear_model(articss.articulated(1))


def _run():
    return articss.nonlinear.simulate(_nonlinear(), 0.05, V=50.0)


KWARG_CALLS = {
    "articss.cli.common.Parser.__init__": _parser,
    "articss.contact.spec.ContactSpec.table": lambda: articss.contact.parse_contact(
        "S1002/60E1/40").table(no_such_option=1),
    "articss.contact.wheelset.wheelset_forces": lambda: articss.contact.wheelset_forces(
        articss.contact.parse_contact("S1002/60E1/40").table(), 0.0, 0.0, axle_load_n=1.6e5,
        no_such_option=1),
    "articss.models.factory.ModelPoint.replace": lambda: articss.ModelPoint(n_cars=1).replace(
        no_such_key=1.0),
    "articss.models.lateral.lateral_model": lambda: articss.lateral_model(
        articss.articulated(1), no_such_option=1),
    "articss.models.vertical.vertical_model": lambda: articss.vertical_model(
        articss.articulated(1), no_such_option=1),
    # python-control's StateSpace keywords (states=, name= ...) pass through; it refuses others
    "articss.models.track_input.PadeStateSpace.__init__":
        lambda: articss.models.track_input.PadeStateSpace(*([[0.0]],) * 4, no_such_option=1),
    "articss.parameters.Parameters.replace": lambda: articss.load_parameters().replace(
        no_such_key=1.0),
    "articss.parameters.load_parameters": lambda: articss.load_parameters(no_such_key=1.0),
    "articss.plotting.figures.new_axes": lambda: articss.plotting.new_axes(
        None, no_such_option=1),
    "articss.plotting.figures.axes_grid": lambda: articss.plotting.axes_grid(
        1, 1, no_such_option=1),
    "articss.plotting.ride.dropout_bode_plot": lambda: articss.plotting.dropout_bode_plot(
        _dropouts(), no_such_option=1),
    "articss.plotting.stability.speed_locus_plot": lambda: articss.plotting.speed_locus_plot(
        _locus(), no_such_option=1),
    "articss.ride.dropouts.DropoutResponse.plot": lambda: _dropouts().plot(no_such_option=1),
    "articss.stability.locus.SpeedLocus.plot": lambda: _locus().plot(no_such_option=1),
    "articss.stability.modal.Mode.plot": lambda: articss.modes(_lateral(), 50.0)[0].plot(
        no_such_option=1),
    "articss.stability.modal.ModalResult.plot": lambda: articss.modes(_lateral(), 50.0).plot(
        no_such_option=1),
    "articss.nonlinear.model.NonlinearConsist.linearize": lambda: _nonlinear().linearize(
        _nonlinear().centred_state(), 0, params={"V": 50.0}, no_such_option=1),
    "articss.nonlinear.results.NonlinearResponse.plot": lambda: _run().plot(no_such_option=1),
    "articss.plotting.nonlinear.plot_response": lambda: articss.plotting.nonlinear.plot_response(
        _run(), no_such_option=1),
    "articss.nonlinear.batch.batch_grid": lambda: articss.nonlinear.batch_grid(
        [50.0], no_such_option=1),
    "articss.stability.sensitivity.critical_speed_derivative":
        lambda: articss.stability.critical_speed_derivative(
            articss.articulated(1), "conicity", no_such_option=1),
}


def test_every_kwargs_is_tested():
    takes = sorted(n for n, f in CALLABLES.items() if _var_keyword(f))
    assert takes == sorted(KWARG_CALLS)


@pytest.mark.parametrize("name", sorted(KWARG_CALLS))
def test_unknown_keywords_are_refused(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises((TypeError, ValueError, AttributeError),
                           match=r"no_such_(option|key)"):
            KWARG_CALLS[name]()
    plt.close("all")
