"""Old import paths keep working for one release with a FutureWarning naming the new place."""

import importlib
import importlib.util

import pytest

MOVED = [
    ("articss.stability", "kinematic_frequency_truck", "articss.models.kinematics",
     "kinematic_frequency_truck"),
    ("articss.stability", "FirstOrder", "articss.models.base", "FirstOrder"),
    ("articss.models.vertical", "Mode", "articss.stability.modal", "Mode"),
    ("articss.models.vertical", "ModalTable", "articss.stability.modal", "ModalResult"),
    ("articss.models.vertical", "dropout_frequencies", "articss.ride.dropouts",
     "dropout_frequencies"),
    ("articss.models.vertical", "detected_dropouts", "articss.ride.dropouts", "detected_dropouts"),
    ("articss.stability.sensitivity", "rebuild", "articss.consist", "rebuild"),
    ("articss.report", "cmd_report", "articss.cli.report", "cmd_report"),
    ("articss.ride", "BodeDropouts", "articss.ride.dropouts", "DropoutResponse"),
    ("articss.ride", "bode_dropouts", "articss.ride.dropouts", "dropout_response"),
    ("articss.ride.dropouts", "bode_dropouts", "articss.ride.dropouts", "dropout_response"),
    ("articss.design", "pareto_mask", "articss.studies.tradeoff", "pareto_mask"),
    ("articss.design.lateral_ride", "pareto_mask", "articss.studies.tradeoff", "pareto_mask"),
    ("articss.design.lateral_ride", "grid_indices", "articss.studies.tradeoff",
     "grid_indices"),
]


@pytest.mark.parametrize("old, name, new, new_name", MOVED, ids=[f"{o}.{n}" for o, n, _, _ in
                                                                 MOVED])
def test_moved_name_warns_and_is_the_same_object(old, name, new, new_name):
    mod = importlib.import_module(old)
    with pytest.warns(FutureWarning, match=f"{new}.{new_name}"):
        obj = getattr(mod, name)
    assert obj is getattr(importlib.import_module(new), new_name)


def test_unknown_names_still_raise_attribute_error():
    import articss.stability

    with pytest.raises(AttributeError):
        articss.stability.no_such_name  # noqa: B018


def test_the_flat_modules_resolve_to_their_new_homes():
    """Every module of the flat layout imports, with a FutureWarning naming its new home, and
    gives the new module's objects (so isinstance checks and identities hold)."""
    import sys

    from articss.compat import MOVED_MODULES

    flat = ("arrangement assembly bode channels checks closedloop comfort compat consist "
            "continuation curving curving_results curving_studies delays descriptor dropouts "
            "engines family figures frequency kinematics lateral lateral_outputs locus "
            "longtrain modal model norms parallel parameters plant plotting plotting_vertical "
            "response ride sensitivity signals skin speed_results stability studies track "
            "track_spectra tracking vertical cli_vertical").split()
    for name in flat:  # the 0.1 layout: each module is still there, a package, or moved
        spec = importlib.util.find_spec(f"articss.{name}")
        assert spec is not None and (f"articss.{name}" in MOVED_MODULES
                                     or spec.origin.endswith(("__init__.py", f"{name}.py")))
    for old, new in MOVED_MODULES.items():
        sys.modules.pop(old, None)
        with pytest.warns(FutureWarning, match=f"{old} moved to {new}"):
            shim = importlib.import_module(old)
        target = importlib.import_module(new)
        public = getattr(target, "__all__", [])
        assert all(getattr(shim, name) is getattr(target, name) for name in public), old


def test_old_attribute_paths_of_the_package_still_work(monkeypatch):
    import sys

    import articss

    monkeypatch.delitem(sys.modules, "articss.longtrain", raising=False)
    monkeypatch.delattr(articss, "longtrain", raising=False)

    with pytest.warns(FutureWarning, match="articss.longtrain moved to "
                                           "articss.stability.long_train"):
        mod = articss.longtrain
    assert mod.long_train_limit is articss.long_train_limit


def test_the_bode_module_is_the_dropouts_module():
    import sys

    from articss.ride import dropouts

    for old in ("articss.ride.bode", "articss.bode"):
        sys.modules.pop(old, None)
        with pytest.warns(FutureWarning, match=f"{old} moved to articss.ride.dropouts"):
            shim = importlib.import_module(old)
        with pytest.warns(FutureWarning, match="articss.ride.dropouts.dropout_response"):
            assert shim.bode_dropouts is dropouts.dropout_response


def test_deprecated_method_and_attribute_warn_at_the_caller():
    import warnings

    from articss.compat import DeprecatedAttribute, deprecated_method

    class Old:
        flag = DeprecatedAttribute(True, "ask something else")

        def old(self, x):
            """Forwards to math.sqrt."""
            return deprecated_method("Old.old()", "math:sqrt", "math.sqrt(x)")(x)

    assert isinstance(Old.flag, DeprecatedAttribute)  # the class itself: no warning
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        assert Old().old(4.0) == 2.0
        assert Old().flag is True
    assert [w.category for w in got] == [FutureWarning, FutureWarning]
    assert "math.sqrt(x)" in str(got[0].message) and "ask something else" in str(got[1].message)
    assert {w.filename for w in got} == {__file__}  # the warnings name the calling line
