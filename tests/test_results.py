"""The one serialisation (:mod:`articss.results`): JSON-ready values (NaN, infinity, complex,
numpy, nested results), ``to_dict`` from declared keys, the CSV writer; and that every result
class of the package serialises through it to strict JSON."""

import ast
import csv
import dataclasses
import importlib
import inspect
import io
import json
import math
import pathlib
import pkgutil
import warnings
from types import MappingProxyType

import numpy as np
import pytest

import articss
from articss.results import (
    csv_text,
    field_keys,
    jsonable,
    nonfinite_as_none,
    result_dict,
    strict_json,
)

SRC = pathlib.Path(articss.__file__).parent


def _json_types_only(value, path="$"):
    """The paths of values that are not plain JSON types (numpy, tuple, complex ...)."""
    if value is None or type(value) in (bool, int, str):
        return []
    if type(value) is float:
        return []
    if type(value) is dict:
        return [p for k, v in value.items() for p in
                ([f"{path}: key {k!r}"] if type(k) is not str else [])
                + _json_types_only(v, f"{path}.{k}")]
    if type(value) is list:
        return [p for i, v in enumerate(value) for p in _json_types_only(v, f"{path}[{i}]")]
    return [f"{path}: {type(value).__name__}"]


# ------------------------------------------------------------------------- conversions
@pytest.mark.parametrize("value, expected", [
    (np.float64(1.5), 1.5), (np.float32(0.25), 0.25), (np.int64(7), 7), (np.bool_(True), True),
    (np.str_("truck1.y"), "truck1.y"), (None, None), (True, True), (3, 3),
    ((1, (2.0, None)), [1, [2.0, None]]), (np.array([[1.0, 2.0]]), [[1.0, 2.0]]),
    (np.array(4.0), 4.0), (np.array([True, False]), [True, False]),
    (MappingProxyType({"a": (1,)}), {"a": [1]}), ({1: "x"}, {"1": "x"}),
], ids=["f64", "f32", "i64", "bool_", "str_", "none", "bool", "int", "tuple", "array",
        "0d", "bool-array", "proxy", "int-key"])
def test_jsonable_gives_plain_json_types(value, expected):
    got = jsonable(value)
    assert got == expected and not _json_types_only(got)


def test_nan_and_infinity_are_kept_unless_they_mean_no_value():
    got = jsonable([np.nan, np.inf, -np.inf, np.float64(np.nan)])
    assert math.isnan(got[0]) and got[1] == math.inf and got[2] == -math.inf
    assert all(type(x) is float for x in got) and math.isnan(got[3])
    assert jsonable([np.nan, np.inf, 1.0], nonfinite="none") == [None, None, 1.0]
    with pytest.raises(ValueError, match="nonfinite"):
        jsonable(1.0, nonfinite="drop")


def test_complex_numbers_are_real_and_imaginary_parts():
    assert jsonable(1 - 2j) == {"real": 1.0, "imag": -2.0}
    assert jsonable(np.complex128(0.5j)) == {"real": 0.0, "imag": 0.5}
    assert jsonable(np.array([1j, 2])) == [{"real": 0.0, "imag": 1.0}, {"real": 2.0, "imag": 0.0}]
    assert jsonable(complex(np.nan, 1), nonfinite="none") == {"real": None, "imag": 1.0}


@dataclasses.dataclass(frozen=True)
class _Inner:
    x: float
    z: complex


@dataclasses.dataclass(frozen=True)
class _Outer:
    inner: _Inner
    items: tuple
    table: dict
    shape: np.ndarray = dataclasses.field(repr=False)

    @property
    def twice(self) -> float:
        return 2 * self.inner.x

    def total(self) -> float:
        return float(np.nansum(self.shape))

    def to_dict(self) -> dict:
        return result_dict(self, ("inner", ("items_n", lambda r: len(r.items)), "items",
                                  ("x2", "twice"), ("x", "inner.x"), ("total", "total"),
                                  ("shape", nonfinite_as_none("shape"))))


def test_nested_dataclasses_and_declared_keys():
    inner = _Inner(np.float64(1.5), 1j)
    outer = _Outer(inner, (inner, np.int64(2)), {"k": inner}, np.array([3.0, np.nan]))
    d = outer.to_dict()
    assert list(d) == ["inner", "items_n", "items", "x2", "x", "total", "shape"]
    assert d["inner"] == {"x": 1.5, "z": {"real": 0.0, "imag": 1.0}}  # every field, no to_dict
    assert d["items"] == [d["inner"], 2] and d["items_n"] == 2
    assert d["x2"] == 3.0 and d["x"] == 1.5 and d["total"] == 3.0  # a method is called
    assert d["shape"] == [3.0, None]
    assert jsonable({"o": outer})["o"] == d  # a nested result: its own to_dict
    assert result_dict(outer, ("table",))["table"] == {"k": d["inner"]}
    assert not _json_types_only(d) and json.dumps(strict_json(d)[0], allow_nan=False)


def test_default_keys_are_the_fields_and_mistakes_are_refused():
    inner = _Inner(1.0, 2j)
    assert result_dict(inner) == {"x": 1.0, "z": {"real": 0.0, "imag": 2.0}}
    assert field_keys(_Outer, omit=("shape", "table")) == ("inner", "items")
    with pytest.raises(ValueError, match="no field 'nope'"):
        field_keys(inner, omit=("nope",))
    with pytest.raises(ValueError, match="'x' declared twice"):
        result_dict(inner, ("x", ("x", "z")))
    with pytest.raises(TypeError, match=r"\$\.s: a set has no JSON form"):
        result_dict({"s": {1, 2}}, ("s",))
    with pytest.raises(TypeError, match="key"):
        jsonable({(1, 2): 0})
    # a mapping is a result too (a row, another result's to_dict)
    assert result_dict({"a": 1, "b": {"c": 2}}, (("b_c", "b.c"), "a")) == {"b_c": 2, "a": 1}


def test_strict_json_replaces_non_finite_numbers_and_says_where():
    clean, bad = strict_json({"a": [1.0, np.nan], "b": {"c": np.inf}, "d": (np.float64(2),)})
    assert clean == {"a": [1.0, None], "b": {"c": None}, "d": [2.0]}
    assert bad == ["$.a[1]", "$.b.c"]
    json.dumps(clean, allow_nan=False)
    assert strict_json([1, "x"]) == ([1, "x"], [])


# ------------------------------------------------------------------------------- CSV
def test_csv_cells_and_round_trip(tmp_path):
    rows = [{"x": 0.1, "n": np.int64(3), "ok": np.bool_(True), "text": 'a, "b"\nc',
             "none": None, "nan": np.nan, "f": np.float64(1 / 3)},
            {"x": 1e-300, "n": 4, "ok": False, "text": "plain", "none": None, "nan": np.inf,
             "f": 2.0}]
    path = tmp_path / "t.csv"
    text = csv_text(rows, path=path)
    assert path.read_text(encoding="utf-8") == text and text.endswith("\n")
    lines = text.splitlines()
    assert lines[0] == "x,n,ok,text,none,nan,f"
    assert lines[1].startswith("0.1,3,true,\"a, \"\"b\"\"") and text.count("\n") == 4
    back = list(csv.DictReader(io.StringIO(text)))
    assert back[0]["text"] == 'a, "b"\nc' and back[0]["none"] == back[0]["nan"] == ""
    assert float(back[0]["f"]) == 1 / 3 and float(back[1]["x"]) == 1e-300  # repr: exact
    assert back[1]["nan"] == "inf" and back[1]["ok"] == "false"


def test_csv_columns_and_formats():
    rows = [{"a": 1.23456789, "b": 2.0, "c": "x"}]
    assert csv_text(rows, ["c", "a"], formats={"a": ".3f"}) == "c,a\nx,1.235\n"
    assert csv_text([], ["key"]) == "key\n" and csv_text([]) == ""
    with pytest.raises(KeyError):
        csv_text(rows, ["a", "missing"])
    with pytest.raises(TypeError, match="CSV cell"):
        csv_text([{"a": [1, 2]}])
    with pytest.raises(TypeError, match="CSV cell"):
        csv_text([{"a": 1j}])


# ------------------------------------------------- every result class of the package
def _modules():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        for m in pkgutil.walk_packages(articss.__path__, "articss."):
            if m.name.rsplit(".", 1)[-1].startswith("_") or m.name == "articss.cli_vertical":
                continue
            yield importlib.import_module(m.name)


def _classes_with(method: str) -> dict[str, type]:
    out = {}
    for mod in _modules():
        for name, cls in vars(mod).items():
            if inspect.isclass(cls) and cls.__module__ == mod.__name__ and method in vars(cls):
                out[f"{cls.__module__}.{name}"] = cls
    return out


def _calls(func, names) -> bool:
    src = inspect.getsource(func)
    tree = ast.parse(inspect.cleandoc("\n" + src) if src.startswith(" ") else src)
    called = {n.func.id if isinstance(n.func, ast.Name) else getattr(n.func, "attr", None)
              for n in ast.walk(tree) if isinstance(n, ast.Call)}
    return bool(called & set(names))


def test_every_to_dict_and_to_csv_goes_through_the_one_mechanism():
    dicts = _classes_with("to_dict")
    assert len(dicts) >= 20
    bad = [n for n, cls in dicts.items() if not _calls(cls.to_dict, ("result_dict", "jsonable"))]
    assert bad == []
    csvs = _classes_with("to_csv")
    assert set(csvs) == {"articss.studies.sweeps.StudyTable",
                         "articss.stability.sensitivity.SensitivityResult"}
    assert all(_calls(cls.to_csv, ("csv_text",)) for cls in csvs.values())


@pytest.fixture(scope="module")
def results():
    """One instance of every result class with a ``to_dict`` (small cases, ~6 s)."""
    from articss import design
    from articss.calibration import FreeParameter, Target, calibrate
    from articss.curving.steady import curve
    from articss.curving.studies import compare_conventional, curving_sweep, curving_tradeoff
    from articss.ride.comfort import lateral_spectra, mean_comfort
    from articss.ride.track import track_spectrum
    from articss.stability.locus import speed_locus
    from articss.stability.long_train import long_train_limit
    from articss.stability.margin import stability_margin
    from articss.stability.newton import track_critical_speed
    from articss.stability.sensitivity import sensitivities

    c3 = articss.articulated(3)
    lat = articss.lateral_model(c3)
    crit = articss.critical_speed(lat)
    locus = speed_locus(lat, np.array([300.0, 340.0]) / 3.6)
    cr = curve(lat, 3000.0, cant_deficiency_m=0.1)
    sens = sensitivities(c3, keys=["conicity", "c_sy"])
    vert = articss.vertical_model(c3)
    target = Target("critical_speed", 320.0, 10.0, n_cars=3, name="v")
    free = FreeParameter("c_sy_end", 2e4, 8e4, "test")
    cal = calibrate([target], [free], starts=0, max_nfev=2, n_jobs=1)
    out = {
        "articss.stability.results.CriticalSpeedResult": crit,
        "articss.stability.modal.Mode": crit.mode,
        "articss.stability.locus.SpeedLocus": locus,
        "articss.stability.locus.Crossing": locus.crossings[0],
        "articss.stability.newton.TrackingResult": track_critical_speed(
            lat, crit.speed_kmh - 3, crit.frequency_hz),
        "articss.stability.long_train.LongTrainLimit": long_train_limit(),
        "articss.stability.sensitivity.Sensitivity": sens.items[0],
        "articss.stability.margin.StabilityMargin": stability_margin(lat, 300 / 3.6),
        "articss.ride.comfort.ComfortResult": mean_comfort(
            lat, vert, 250 / 3.6, {"vertical": track_spectrum("erri-low"),
                                   "lateral": lateral_spectra("erri-low")}, duration=10.0),
        "articss.curving.results.WheelsetCurving": cr.wheelsets[0],
        "articss.curving.results.ElementCurving": cr.elements[0],
        "articss.curving.results.CurvingResult": cr,
        "articss.curving.studies.CurvingSweep": curving_sweep(lat, [300.0, 12000.0], [0.0]),
        "articss.curving.studies.ConsistComparison": compare_conventional(
            c3, radius_m=9000.0, cant_deficiency_m=0.0, vmax_kmh=500.0),
        "articss.curving.studies.CurvingTradeoff": curving_tradeoff(
            c3, [3e5, 1e6], [0.0, 1e6], n_jobs=1),
        "articss.design.base.DampingOptimum": design.DampingOptimum(
            "c_sz", np.float64(3e4), np.float64(0.2), 2e4, 0.25, (5e3, 2e5), 12, False,
            "N s/m", "m/s2"),
        "articss.design.lateral_ride.LateralTradeoff": design.lateral_ride_tradeoff(
            c3, [1e5, 2e5], [1e4, 4e4], n_jobs=1),
        "articss.parameters.Parameters": articss.load_parameters("report-calibrated"),
        "articss.calibration.targets.Target": target,
        "articss.calibration.targets.FreeParameter": free,
        "articss.calibration.fit.Identifiability": cal.identifiability,
        "articss.calibration.fit.CalibrationResult": cal,
    }
    from articss.contact import (
        contact_geometry,
        equivalent_conicity,
        hertz_contact,
        linearise,
        parse_contact,
        standard_profile,
        static_loads,
    )

    wheel = standard_profile("S1002")
    table = contact_geometry(wheel, standard_profile("60E1"))
    out.update({
        "articss.contact.profiles.Profile": wheel,
        "articss.contact.geometry.ContactTable": table,
        "articss.contact.conicity.ConicityResult": equivalent_conicity(table, [1.0, 3.0]),
        "articss.contact.hertz.HertzResult": hertz_contact(table, 75e3),
        "articss.contact.loads.StaticLoads": static_loads(c3),
        "articss.contact.spec.ContactSpec": parse_contact("S1002/60E1/40"),
        "articss.contact.linearise.LinearisedContact": linearise(table, c3),
        "articss.studies.hunting.HuntingResult": articss.studies.quasi_linear_hunting(
            table, articss.ModelPoint(n_cars=2), [1.0, 3.0], n_jobs=1),
    })
    wc = articss.contact.wheelset_contact(parse_contact("S1002/60E1/40").table(roll=True))
    ccr = articss.curving.curve_contact(c3, 4000.0, "S1002/60E1/40", cant_deficiency_m=0.0)
    out.update({
        "articss.contact.wheelset.WheelsetContact": wc,
        "articss.contact.wheelset.WheelsetForces": articss.contact.wheelset_forces(
            wc, 0.002, 0.0, axle_load_n=1.6e5),
        "articss.curving.results.ContactCurvingResult": ccr,
        "articss.curving.results.ContactWheelsetCurving": ccr.wheelsets[0],
        "articss.curving.results.WheelCurving": ccr.wheelsets[0].wheels[0],
    })
    from articss.nonlinear import nonlinear_model, simulate

    run = simulate(nonlinear_model(articss.articulated(1)), 0.3, V=60.0, method="RK45",
                   x0={"truck1_ws1_y": 1e-3}, max_evaluations=30)  # ends with an event
    out.update({
        "articss.nonlinear.results.NonlinearResponse": run,
        "articss.nonlinear.results.RunEvent": run.events[-1],
        "articss.nonlinear.results.SolverStats": run.stats,
    })
    from articss.nonlinear import (
        BifurcationResult,
        BranchPoint,
        PeriodicOrbit,
        RunSpec,
        linear_critical_speed,
        ramp_down,
        run_one,
        running_safety,
    )

    nl = nonlinear_model(articss.articulated(1))
    safety = running_safety(simulate(nl, 2.0, V=60.0, x0={"truck1_ws1_y": 1e-3}), nl)
    lin = linear_critical_speed(nl, vmin=70.0, vmax=90.0, n=3)
    ramp = ramp_down(nl, 30.0, 29.0, decel=1.0, hold_s=0.2, perturb_m=1e-5)  # no hunting
    point = BranchPoint(30.0, 5e-4, 4.5, True, True, 0.01, "completed")
    out.update({
        "articss.nonlinear.safety.SafetyResult": safety,
        "articss.nonlinear.safety.AxleSafety": safety.axles[0],
        "articss.nonlinear.batch.BatchRow": run_one(RunSpec(speed=60.0, duration=0.2,
                                                            track=None)),
        "articss.nonlinear.bifurcation.LinearCritical": lin,
        "articss.nonlinear.bifurcation.BranchPoint": point,
        "articss.nonlinear.bifurcation.RampDown": ramp,
        "articss.nonlinear.bifurcation.BifurcationResult": BifurcationResult(
            lin, ramp, (point,), ("a note",)),
        "articss.nonlinear.shooting.PeriodicOrbit": PeriodicOrbit(
            30.0, 0.22, np.zeros(3), 0.01, 5e-4, np.array([0.9 + 0.1j]), 1.0 + 0j, True, 3,
            1e-8),
    })
    from articss.design.nonlinear_plant import NonlinearDesignRow, NonlinearDesigns
    from articss.nonlinear import SpeedRamp

    row = NonlinearDesignRow("LQR", 390.8, None, "not computed", 0.08, 0.07, "completed",
                             1800.0, False, "simulate")
    out.update({
        "articss.design.nonlinear_plant.NonlinearDesignRow": row,
        "articss.design.nonlinear_plant.NonlinearDesigns": NonlinearDesigns(
            (row,), "1 car", "S1002/60E1/40", "linear", 5e3, 83.3, 27.8, 4.0, "erri-low", 1,
            SpeedRamp(41.7, 16.7, 1.0, 2.0), 2e6, ("a note",)),
    })
    return out


def test_every_result_class_is_covered(results):
    assert set(_classes_with("to_dict")) == set(results)


@pytest.mark.parametrize("name", sorted(_classes_with("to_dict")))
def test_to_dict_is_strict_json(name, results):
    d = results[name].to_dict()
    assert type(d) is dict and _json_types_only(d) == []
    clean, bad = strict_json(d)
    assert clean == d and bad == [], bad  # finite results: nothing to replace
    assert json.loads(json.dumps(d, allow_nan=False)) == d


def test_lists_and_tables_of_results(results):
    lat = articss.lateral_model(articss.articulated(3))
    for rows in (articss.modes(lat, 300 / 3.6).to_list(),
                 articss.modes(articss.vertical_model(articss.articulated(3))).to_list(),
                 results["articss.stability.results.CriticalSpeedResult"].row()):
        assert not _json_types_only(rows)
        json.dumps(rows, allow_nan=False)


def test_study_records_are_json_and_nan_means_no_value():
    from articss.studies import StudyTable

    tab = StudyTable({"k": np.array([1.0, 2.0]), "critical_speed_kmh": np.array([300.0, np.nan]),
                      "n": np.array([1, 2]), "flag": np.array([True, False]),
                      "largest_element": np.array(["truck1.y", ""])}, ("k",))
    rec = tab.records()
    assert rec[1] == {"k": 2.0, "critical_speed_kmh": None, "n": 2, "flag": False,
                      "largest_element": None, "value": 2.0}
    assert not _json_types_only(rec)
    assert tab.to_csv() == ("k,critical_speed_kmh,n,flag,largest_element\n"
                            "1.0,300.0,1,true,truck1.y\n2.0,,2,false,\n")


def test_the_cli_and_studies_use_the_results_own_dict():
    """No copy of CriticalSpeedResult.to_dict by hand: the study row and the CLI's JSON are its
    keys (the CLI adds its own)."""
    from articss.cli.lateral import STABILITY_KEYS, SWEEP_KEYS
    from articss.stability.results import ROW_KEYS

    crit = articss.critical_speed(articss.lateral_model(articss.articulated(3)), vmax_kmh=200)
    d = crit.to_dict()
    assert set(ROW_KEYS) <= set(d) and set(d) <= set(STABILITY_KEYS)
    assert crit.row() == {k: d[k] for k in ROW_KEYS}
    row = articss.studies.critical_point({}, n_cars=3, vmax_kmh=200)
    assert row == {**crit.row(), "full_search": False}
    sweep_keys = [k if isinstance(k, str) else k[0] for k in SWEEP_KEYS]
    assert {"obtained", "verified", "notes"} <= set(sweep_keys)
    for mod in ("studies/sweeps.py", "studies/continuation.py", "studies/arrangement.py",
                "cli/lateral.py"):
        text = (SRC / mod).read_text(encoding="utf-8")
        assert "res.unstable_at_vmin" not in text and '"damping_ratio": res.' not in text, mod


def test_cli_json_keys_are_the_declared_contract(capsys):
    """``stability --json`` and ``sweep --json`` hold exactly the declared keys, in order (the
    order of the 0.1 outputs; sweep rows gained obtained, verified and notes)."""
    from articss.cli import main
    from articss.cli.lateral import STABILITY_KEYS, SWEEP_KEYS

    assert main(["stability", "--cars", "3", "--vmax", "200", "--json"]) in (0, None)
    obj = json.loads(capsys.readouterr().out)
    assert tuple(obj) == STABILITY_KEYS and obj["unstable_ranges_kmh"] == []
    assert main(["sweep", "conicity", "--values", "0.03", "--cars", "3", "--vmax", "200",
                 "--jobs", "1", "--json"]) in (0, None)
    rows = json.loads(capsys.readouterr().out)
    assert tuple(rows[0]) == tuple(k if isinstance(k, str) else k[0] for k in SWEEP_KEYS)
    assert rows[0]["outcome"] == "stable" and rows[0]["obtained"] == "direct"
    assert rows[0]["verified"] is None and rows[0]["critical_speed_kmh"] is None
