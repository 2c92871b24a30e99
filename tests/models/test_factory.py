"""The one factory from a parameter point to a model (``articss.models.factory``), and the
derived quantities every output prints following per-element overrides (issue 21)."""

import dataclasses
import json
import math

import numpy as np
import pytest

import articss
from articss.cli import main
from articss.consist import ConsistError
from articss.models.factory import ModelPoint

# Baseline values (articss/data/baseline.toml) the hand computations below use.
A, R0, D, F11, F33 = 0.7175, 0.45, 1.25, 6.55e6, 8.15e6
W_INNER, W_END = 1.5e5, 8.75e4


def _wheelset_hz(v, lam):
    """eq. 2-28 by hand: f = V / (2 pi) sqrt(lambda / (a r0))."""
    return v / (2 * math.pi) * math.sqrt(lam / (A * R0))


def _truck_hz(v, lam, d=D, ratio=1.0):
    """eq. 2-29 (ratio 1) and its creep-ratio form: f_w / sqrt(1 + ratio (d / a)^2)."""
    return _wheelset_hz(v, lam) / math.sqrt(1 + ratio * (d / A) ** 2)


MATRICES = ("M", "K", "C0", "C1", "C2")


# ---------------------------------------------------------------- the factory
def test_default_point_is_the_baseline_model():
    model = ModelPoint().model()
    ref = articss.lateral_model(articss.articulated(10))
    assert model.consist.describe() == ref.consist.describe()
    for name in MATRICES:
        assert np.array_equal(getattr(model, name), getattr(ref, name)), name


def test_replace_takes_scalar_and_per_element_keys():
    point = ModelPoint(n_cars=3).replace({"truck.first.conicity": 0.05}, m_c=3.0e4)
    trucks = point.consist().trucks
    assert [t.values["conicity"] for t in trucks] == [0.05, 0.025, 0.025, 0.025]
    assert all(c.values["m_c"] == 3.0e4 for c in point.consist().cars)
    ref = articss.lateral_model(articss.articulated(3, params=articss.load_parameters(
        overrides={"truck.first.conicity": 0.05, "m_c": 3.0e4})))
    for name in MATRICES:
        assert np.array_equal(getattr(point.model(), name), getattr(ref, name)), name
    assert point.replace() is point


def test_vertical_and_mixed_points():
    point = ModelPoint(blocks=["conventional", 3, "conventional"]).replace(
        {"car.2.m_c": 2.0e4})
    vm = point.model("vertical")
    ref = articss.vertical_model(articss.mixed(
        ["conventional", 3, "conventional"],
        articss.load_parameters(overrides={"car.2.m_c": 2.0e4})))
    assert vm.consist.describe() == "mixed consist, 3 articulated cars, 2 conventional " \
        "vehicles, 8 trucks"
    for name in ("M", "K", "C0"):
        assert np.array_equal(getattr(vm, name), getattr(ref, name)), name


def test_point_of_a_consist_reuses_it_until_changed():
    consist = articss.articulated(4, "I")
    point = ModelPoint.of(consist)
    assert (point.n_cars, point.consist_model, point.blocks) == (4, "I", None)
    assert point.consist() is consist and point.model().consist is consist
    assert point.replace(conicity=0.03).consist() is not consist
    # dataclasses.replace of the layout does not keep the old consist
    assert dataclasses.replace(point, n_cars=2).consist().n_cars == 2
    mixed = articss.mixed(["conventional", 2, 2])
    assert ModelPoint.of(mixed).blocks == ("conventional", 2, 2)


def test_point_of_a_model_keeps_its_options():
    model = articss.lateral_model(articss.articulated(2), gyroscopic="report")
    point = ModelPoint.of(model)
    assert point.options.gyroscopic == "report"
    assert point.replace(conicity=0.03).model().options.gyroscopic == "report"
    assert ModelPoint(options={"gyroscopic": "none"}).options == articss.LateralOptions(
        gyroscopic="none")


@pytest.mark.parametrize("make, error, text", [
    (lambda: ModelPoint.of(articss.vertical_model(articss.articulated(2))), TypeError,
     "needs a Consist or a LateralModel, got VerticalModel"),
    (lambda: ModelPoint(options=3), TypeError, "options must be a LateralOptions"),
    (lambda: ModelPoint(params={"conicity": 0.1}), TypeError, "params must be a Parameters"),
    (lambda: ModelPoint(n_cars=0).consist(), ConsistError, "integer >= 1"),
    (lambda: ModelPoint(consist_model="III").model(), ConsistError, "'I' or 'II'"),
    (lambda: ModelPoint(blocks="C,3"), ConsistError, "blocks must be a list"),
    (lambda: ModelPoint(n_cars=3).replace({"truck.7.conicity": 0.03}).consist(), ConsistError,
     "has no truck 7"),
    (lambda: ModelPoint().model("roll"), ValueError, "kind must be one of"),
    (lambda: ModelPoint().model("vertical", progress=print), ValueError, "lateral model only"),
], ids=["of-vertical", "options", "params", "cars", "ends", "blocks", "element", "kind",
        "progress"])
def test_point_refusals(make, error, text):
    with pytest.raises(error, match=text):
        make()


def test_studies_build_their_points_through_it():
    from articss.studies import critical_point, point_model

    over = {"truck.last.conicity": 0.04}
    m = point_model(over, n_cars=3)
    ref = ModelPoint(n_cars=3).replace(over).model()
    for name in MATRICES:
        assert np.array_equal(getattr(m, name), getattr(ref, name)), name
    row = critical_point(over, n_cars=3)
    assert row["critical_speed_kmh"] == articss.critical_speed(
        ref, first_crossing_only=True).speed_kmh


# ---------------------------------------------------------------- derived quantities
def test_truck_kinematics_reads_each_trucks_own_values():
    from articss.models.kinematics import truck_kinematics
    from articss.stability.engines import truck_kinematic_factor

    over = {"truck.first.conicity": 0.05, "truck.2.d_f": 1.5, "truck.2.d_r": 1.5}
    model = ModelPoint(n_cars=3).replace(over).model()
    v = 80.0
    kin = truck_kinematics(model.consist, v)
    lam = [0.05, 0.025, 0.025, 0.025]
    d = [D, 1.5, D, D]
    assert [k.name for k in kin] == ["truck1", "truck2", "truck3", "truck4"]
    for k, lam_k, d_k in zip(kin, lam, d, strict=True):
        assert k.conicity == lam_k
        assert k.wheelset_hz == pytest.approx(_wheelset_hz(v, lam_k), rel=1e-12)
        assert k.truck_hz == pytest.approx(_truck_hz(v, lam_k, d_k), rel=1e-12)
        assert k.truck_creep_hz == pytest.approx(_truck_hz(v, lam_k, d_k, F11 / F33),
                                                 rel=1e-12)
    # the engines' frequency window: the largest creep-ratio truck frequency per unit speed
    best = max(2 * math.pi * _truck_hz(1.0, lam_k, d_k, F11 / F33)
               for lam_k, d_k in zip(lam, d, strict=True))
    assert truck_kinematic_factor(model) == pytest.approx(best, rel=1e-12)


def _stability(capsys, *sets):
    args = ["stability", "--cars", "3"] + [x for s in sets for x in ("--set", s)]
    assert main(args + ["--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert main(args) == 0
    return obj, capsys.readouterr().out


def test_stability_prints_each_trucks_kinematic_frequencies(capsys):
    """The issue's case: trucks 1 and 4 at conicity 0.05 on 3 cars (critical speed 329 ->
    288 km/h); every printed kinematic frequency is its truck's own."""
    obj, text = _stability(capsys, "truck.first.conicity=0.05", "truck.last.conicity=0.05")
    vc = obj["critical_speed_kmh"]
    assert vc == pytest.approx(288.4, abs=0.1)
    v = vc / 3.6
    by = obj["kinematic_frequencies_by_truck"]
    assert [k["truck"] for k in by] == ["truck1", "truck2", "truck3", "truck4"]
    for k, lam in zip(by, [0.05, 0.025, 0.025, 0.05], strict=True):
        assert k["conicity"] == lam
        assert k["wheelset_hz"] == pytest.approx(_wheelset_hz(v, lam), rel=1e-12)
        assert k["truck_hz"] == pytest.approx(_truck_hz(v, lam), rel=1e-12)
        assert k["truck_creep_hz"] == pytest.approx(_truck_hz(v, lam, ratio=F11 / F33),
                                                    rel=1e-12)
    # the scalar keys keep their names and mean the leading truck
    assert obj["kinematic_frequency_wheelset_hz"] == by[0]["wheelset_hz"]
    assert obj["kinematic_frequency_truck_hz"] == by[0]["truck_hz"]
    assert obj["kinematic_frequency_truck_creep_hz"] == by[0]["truck_creep_hz"]
    assert "differ by truck" in text
    for trucks, lam in (("trucks 1, 4", 0.05), ("trucks 2-3", 0.025)):
        line = (f"    {trucks} (conicity {lam:g}): wheelset {_wheelset_hz(v, lam):.3f} Hz, "
                f"truck {_truck_hz(v, lam):.3f} Hz (eq. 2-29), "
                f"{_truck_hz(v, lam, ratio=F11 / F33):.3f} Hz (creep ratio f11/f33)")
        assert line in text.splitlines()
    # before the fix the text and the scalars gave truck 1.766 Hz (the base conicity) for
    # trucks 1 and 4; 1.766 Hz is now the inner trucks' only
    assert f"truck {_truck_hz(v, 0.05):.3f} Hz" in text and _truck_hz(v, 0.05) > 2.4


def test_stability_follows_a_per_truck_wheelbase(capsys):
    obj, text = _stability(capsys, "truck.2.d_f=1.5", "truck.2.d_r=1.5")
    v = obj["critical_speed_kmh"] / 3.6
    by = obj["kinematic_frequencies_by_truck"]
    for k, d in zip(by, [D, 1.5, D, D], strict=True):
        assert k["wheelset_hz"] == pytest.approx(_wheelset_hz(v, 0.025), rel=1e-12)
        assert k["truck_hz"] == pytest.approx(_truck_hz(v, 0.025, d), rel=1e-12)
    assert f"truck {_truck_hz(v, 0.025, 1.5):.3f} Hz (eq. 2-29)" in text
    assert "    truck 2 (conicity 0.025, d 1.5 m): " in text
    assert "    trucks 1, 3-4 (conicity 0.025, d 1.25 m): " in text


def test_stability_uniform_trucks_print_one_line(capsys):
    obj, text = _stability(capsys)
    v = obj["critical_speed_kmh"] / 3.6
    assert obj["kinematic_frequency_truck_hz"] == pytest.approx(_truck_hz(v, 0.025), rel=1e-12)
    assert len({k["truck_hz"] for k in obj["kinematic_frequencies_by_truck"]}) == 1
    assert f"  kinematic frequency at {obj['critical_speed_kmh']:.1f} km/h: wheelset " \
        f"{_wheelset_hz(v, 0.025):.3f} Hz" in text


def test_curve_loads_follow_per_truck_wheel_loads(capsys):
    args = ["curve", "--cars", "3", "--radius-m", "8000", "--cant-deficiency-mm", "50",
            "--set", "truck.first.w_app=9e4"]
    assert main(args + ["--json"]) == 0
    wheelsets = json.loads(capsys.readouterr().out)["wheelsets"]
    # Model II: trucks 1 and 4 are end trucks (w_app_end), truck 1 overridden
    load = {"truck1": 9e4, "truck2": W_INNER, "truck3": W_INNER, "truck4": W_END}
    for w in wheelsets:
        axle = 2 * load[w["name"].split(".")[0]]
        assert w["axle_load_kn"] == pytest.approx(axle / 1e3, rel=1e-12)
        assert w["prudhomme_limit_kn"] == pytest.approx(10 + axle / 3e3, rel=1e-12)
    assert main(args) == 0
    text = capsys.readouterr().out
    row = next(x for x in text.splitlines() if x.strip().startswith("truck1.ws1"))
    assert row.split()[6] == f"{10 + 2 * 9e4 / 3e3:.1f}"
    row = next(x for x in text.splitlines() if x.strip().startswith("truck4.ws2"))
    assert row.split()[6] == f"{10 + 2 * W_END / 3e3:.1f}"


def test_report_kinematic_frequencies_follow_per_truck_values(tmp_path, monkeypatch):
    """The report's critical item (headline, table, CSV) with a per-truck conicity file."""
    import articss.report as report
    from articss.report.lateral import add_lateral_items

    def lateral(r):
        add = r.add
        r.add = lambda section, id_, title, fn: add(section, id_, title, fn) \
            if id_ == "critical" else None
        add_lateral_items(r)

    for name in ("add_vertical_items", "add_beyond_items", "add_curving_arrangement_items"):
        monkeypatch.setattr(report, name, lambda r: None)
    monkeypatch.setattr(report, "add_lateral_items", lateral)
    params = tmp_path / "p.toml"
    params.write_text("[truck.first]\nconicity = 0.05\n")
    res = report.write_report(tmp_path / "out", params=params, n_cars=3, quick=True)
    head = res.headline
    v = head["critical_speed_kmh"] / 3.6
    assert head["kinematic_wheelset_hz"] == pytest.approx(_wheelset_hz(v, 0.05), rel=1e-12)
    assert head["kinematic_truck_hz"] == pytest.approx(_truck_hz(v, 0.05), rel=1e-12)
    csv = dict(line.split(",") for line in
               (tmp_path / "out" / "critical.csv").read_text().splitlines()[1:])
    assert float(csv["kinematic_truck_hz"]) == pytest.approx(_truck_hz(v, 0.05), rel=1e-9)
    html = res.index.read_text()
    assert "kinematic frequencies by truck" in html
    assert f"truck2 {_wheelset_hz(v, 0.025):.2f} / {_truck_hz(v, 0.025):.2f}" in html
