"""Model updating (articss.calibration): analytic Jacobian, synthetic recovery, identifiability,
the parameter file and the ``calibrate`` command. Small consists (3 cars) keep it fast."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

import articss
from articss.calibration import (
    FreeParameter,
    Target,
    calibrate,
    evaluate,
    identifiability,
    load_targets,
    report_targets,
)
from articss.calibration.targets import parameter_value, target_from_dict
from articss.cli import main

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

CARS = 3


@pytest.fixture(scope="module")
def base():
    return articss.load_parameters()


def _fd(targets, params, key, rel=1e-4):
    v0 = parameter_value(params, key)
    h = rel * v0
    hi = evaluate(targets, params.replace(**{key: v0 + h})).values
    lo = evaluate(targets, params.replace(**{key: v0 - h})).values
    return (hi - lo) / (2 * h)


def test_jacobian_matches_finite_differences(base):
    ov = {"conicity": 0.035}
    targets = [
        Target("critical_speed", 300, 5, n_cars=CARS, overrides=ov),
        Target("critical_frequency", 2, 0.1, n_cars=CARS, overrides=ov),
        Target("critical_location", 0, 0.1, n_cars=CARS, overrides=ov, element=("truck4.y",)),
        Target("lateral_damping", 0.05, 0.01, n_cars=CARS, speed_kmh=250),
        Target("lateral_frequency", 1, 0.1, n_cars=CARS, speed_kmh=250),
        Target("vertical_frequency", 1.3, 0.1, n_cars=CARS, select="min"),
        Target("vertical_damping", 0.3, 0.05, n_cars=CARS, select="max"),
    ]
    free = [FreeParameter("c_sy_end", 2e4, 8e4), FreeParameter("truck.last.k_py", 1e6, 8e6),
            FreeParameter("c_pz", 2e4, 4e4)]
    ev = evaluate(targets, base, free, jacobian=True)
    assert ev.values[2] > 0  # truck4.y is not the largest element: a shortfall to fit
    for j, fp in enumerate(free):
        fd = _fd(targets, base, fp.key)
        v0 = parameter_value(base, fp.key)
        np.testing.assert_allclose(ev.jacobian[:, j] * v0, fd * v0, rtol=2e-3, atol=2e-5)


def test_overridden_free_key_has_no_effect(base):
    t = Target("critical_speed", 300, 5, n_cars=CARS, overrides={"c_sy_end": 5e4})
    ev = evaluate([t], base, [FreeParameter("c_sy_end", 2e4, 8e4)], jacobian=True)
    assert ev.jacobian[0, 0] == 0.0


@pytest.fixture(scope="module")
def synthetic(base):
    """Targets from a hidden set; fitted from a distant start, with one key (i_ty, vertical
    only) that no lateral target can see."""
    hidden = base.replace(c_sy_end=5.5e4, k_yaw_end=4.0e5)
    proto = [Target(kind, 1.0, 1.0, n_cars=CARS, overrides={"conicity": lam})
             for lam in (0.02, 0.03, 0.045) for kind in ("critical_speed", "critical_frequency")]
    true = evaluate(proto, hidden).values
    targets = [Target(t.kind, float(v), 0.002 * float(v), n_cars=CARS,
                      overrides=dict(t.overrides), name=f"{t.kind} {t.overrides['conicity']}")
               for t, v in zip(proto, true, strict=True)]
    free = [FreeParameter("c_sy_end", 2e4, 8e4, "test range"),
            FreeParameter("k_yaw_end", 8e4, 1e6, "test range"),
            FreeParameter("i_ty", 2e3, 4e3, "test range")]
    start = base.replace(c_sy_end=2.2e4, k_yaw_end=9.0e5)
    res = calibrate(targets, free, params=start, starts=0, n_jobs=1, max_nfev=30)
    return res, hidden


def test_synthetic_recovers_hidden_parameters(synthetic):
    res, hidden = synthetic
    assert res.values["c_sy_end"] == pytest.approx(hidden.c_sy_end, rel=0.01)
    assert res.values["k_yaw_end"] == pytest.approx(hidden.k_yaw_end, rel=0.01)
    assert res.met.all()
    rows = res.table()
    assert max(abs(r["fitted_rel"]) for r in rows) < 1e-3
    assert max(abs(r["base_rel"]) for r in rows) > 0.05  # the start was far away


def test_synthetic_identifiability(synthetic):
    res, _ = synthetic
    ident = res.identifiability
    assert ident.irrelevant == ("i_ty",)
    combos = ident.combinations()
    assert [c["determined"] for c in combos] == [True, True, False]
    assert ident.undetermined == ["+1.00 i_ty"]
    # the determined combinations involve only the two lateral keys
    for c in combos[:2]:
        assert abs(c["coefficients"]["i_ty"]) < 1e-9
    assert "NOT determined" in ident.text()


def test_identifiability_of_a_pure_combination():
    # two columns that only ever appear as their sum: one direction is null
    J = np.array([[1.0, 1.0], [2.0, 2.0], [0.5, 0.5]]) * 10
    ident = identifiability(J, ["a", "b"])
    assert ident.singular_values[1] == pytest.approx(0.0, abs=1e-12)
    c = ident.combinations()
    assert c[0]["determined"] and not c[1]["determined"]
    assert c[1]["text"] in ("+0.71 a -0.71 b", "+0.71 b -0.71 a")


def test_parameter_file_holds_only_fitted_differences(synthetic, tmp_path):
    res, _ = synthetic
    path = tmp_path / "fit.toml"
    text = res.write(path, "synthetic targets")
    data = tomllib.loads(text)
    assert set(data) == {"c_sy_end", "k_yaw_end"}  # i_ty did not move
    for line in text.splitlines():
        if "=" in line and not line.startswith("#"):
            assert "[fitted " in line and "range" in line
    assert "synthetic targets" in text and "i_ty" in text.splitlines()[5]
    p = articss.load_parameters(path)
    assert p.c_sy_end == pytest.approx(res.values["c_sy_end"], rel=1e-4)


def test_minimax_per_element_key(base):
    # a per-element key: only the rear end truck's lateral damping, minimax
    hidden = base.replace(**{"truck.last.c_sy": 6.0e4})
    proto = [Target("critical_speed", 1.0, 1.0, n_cars=CARS, overrides={"conicity": lam})
             for lam in (0.025, 0.045)]
    true = evaluate(proto, hidden).values
    targets = [Target("critical_speed", float(v), 0.5, n_cars=CARS,
                      overrides=dict(t.overrides)) for t, v in zip(proto, true, strict=True)]
    free = [FreeParameter("truck.last.c_sy", 2e4, 8e4)]
    res = calibrate(targets, free, params=base, method="minimax", starts=0, n_jobs=1,
                    max_nfev=15)
    assert res.met.all()
    assert res.values["truck.last.c_sy"] == pytest.approx(6.0e4, rel=0.05)
    assert "[truck.last]" in res.write(None)


def test_targets_file_and_errors(tmp_path):
    f = tmp_path / "t.toml"
    f.write_text('[defaults]\nn_cars = 3\n[[target]]\nkind = "critical_speed"\nvalue = 300\n'
                 'rel_tolerance = 0.03\n[[target]]\nkind = "critical_location"\n'
                 'element = "truck4.ws1.y"\n[free.c_sy_end]\nlower = 2e4\nupper = 8e4\n'
                 'source = "catalogue"\n')
    targets, free = load_targets(f)
    assert targets[0].tolerance == pytest.approx(9.0) and targets[0].n_cars == 3
    assert targets[1].element == ("truck4.ws1.y",) and targets[1].tolerance == 0.1
    assert free[0].key == "c_sy_end" and free[0].source == "catalogue"
    with pytest.raises(ValueError, match="unknown field"):
        target_from_dict({"kind": "critical_speed", "value": 1, "tolerance": 1, "speed": 3})
    with pytest.raises(ValueError, match="tolerance"):
        Target("critical_speed", 300.0, 0.0)
    with pytest.raises(ValueError, match="kind"):
        Target("hunting", 300.0, 1.0)
    with pytest.raises(ValueError, match="upper"):
        FreeParameter("c_sy_end", 2.0, 1.0)


def test_report_targets_cover_every_reported_lateral_number():
    ts = report_targets()
    kinds = [t.kind for t in ts]
    assert kinds.count("critical_speed") == 10
    assert kinds.count("critical_frequency") == 5
    assert kinds.count("critical_location") == 5
    assert sum(k.startswith("vertical_") for k in kinds) == 4


def test_shipped_sets_by_name():
    b = articss.load_parameters("baseline")
    assert b.to_dict() == articss.load_parameters().to_dict()
    rc = articss.load_parameters("report-calibrated")
    assert rc.source.endswith("report-calibrated.toml")
    with pytest.raises(articss.ParameterError, match="report-calibrated"):
        articss.parameters.named_set_path("report-calibrate")


def test_cli_calibrate(tmp_path, capsys):
    f = tmp_path / "t.toml"
    f.write_text('[[target]]\nkind = "critical_speed"\nn_cars = 3\nvalue = 300\n'
                 'tolerance = 3\noverrides = {conicity = 0.045}\n')
    out = tmp_path / "fit.toml"
    rc = main(["calibrate", str(f), "--free", "c_sy_end", "--bounds", "c_sy_end=2e4:8e4",
               "--out", str(out), "--starts", "0", "--jobs", "1", "--max-nfev", "10",
               "--json"])
    assert rc == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["met"] == 1 and obj["out"] == str(out)
    assert obj["free"][0]["source"] == "--bounds on the command line"
    assert "c_sy_end" in tomllib.loads(out.read_text())
    assert main(["calibrate", str(f), "--free", "c_sy_endd", "--out", str(out)]) == 2
    assert main(["calibrate", str(f), "--free", "c_sy_end", "--bounds", "c_sy_end=2",
                 "--out", str(out)]) == 2


def test_report_calibrated_set_within_ranges_with_provenance():
    from articss.calibration import PLAUSIBLE_RANGES
    from articss.parameters import named_set_path

    text = named_set_path("report-calibrated").read_text()
    data = tomllib.loads(text)
    assert data, "the shipped set fits at least one key"
    for key, value in data.items():
        lo, hi, _ = PLAUSIBLE_RANGES[key]
        assert lo <= value <= hi, key
    for line in text.splitlines():
        if "=" in line and not line.startswith("#"):
            assert "[fitted " in line and "range" in line, line


def test_report_calibrated_set_meets_the_acceptance():
    # every reported lateral critical speed within 3 %, the baseline frequency within 5 %
    p = articss.load_parameters("report-calibrated")
    targets = [t for t in report_targets(include_vertical=False)
               if t.kind == "critical_speed"
               or (t.kind == "critical_frequency" and t.overrides["conicity"] == 0.025)]
    ev = evaluate(targets, p)
    for t, v in zip(targets, ev.values, strict=True):
        assert abs(v - t.value) <= t.tolerance, (t.name, v)
