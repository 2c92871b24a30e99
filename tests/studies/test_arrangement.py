"""Arrangement study (issue 15): arrangements of mixed consists with named coupler models.

The checks compare against independent computations: the critical speed of the same consist
searched directly, the decoupled limit (a free coupler makes the critical speed that of the
least stable block alone), the rigid-pin limit the pinned model claims, and the buffer
formula its data file states.
"""

import csv
import io
import json

import numpy as np
import pytest

import articss
from articss.consist import ConsistError
from articss.parameters import ParameterError
from articss.plotting import arrangement_plot, coupler_sweep_plot
from articss.stability.search import critical_speed
from articss.studies import arrangement as arr

#: Every critical speed is bisected to 0.01 km/h (critical_speed's tol_kmh), so two searches
#: of one model agree to about twice that.
TOL_KMH = 0.03


def _direct(blocks, **coupler):
    p = articss.load_parameters().replace(**{f"coupler.{k}": v for k, v in coupler.items()})
    consist = articss.mixed(blocks, p)
    return critical_speed(articss.lateral_model(consist), 20.0, 600.0)


def test_single_block_equals_critical_speed_of_articulated():
    tab = arr.arrangement_study(["3"], couplers=["baseline", "pinned"], n_jobs=1)
    assert len(tab) == 1 and tab["coupler"][0] == "none"  # one block: no coupler, once
    ref = critical_speed(articss.lateral_model(articss.articulated(3)), 20.0, 600.0)
    assert tab["critical_speed_kmh"][0] == pytest.approx(ref.speed_kmh, abs=TOL_KMH)
    assert tab["frequency_hz"][0] == pytest.approx(ref.frequency_hz, rel=1e-3)
    assert tab["largest_element"][0] == ref.largest_element
    assert tab["critical_block"][0] == 1 and tab["critical_block_share"][0] == 1.0


def test_mixed_arrangement_equals_direct_search():
    tab = arr.arrangement_study(["2+C"], couplers=["baseline"], n_jobs=1)
    ref = _direct([2, "conventional"])
    assert tab["critical_speed_kmh"][0] == pytest.approx(ref.speed_kmh, abs=TOL_KMH)
    assert tab["largest_element"][0] == ref.largest_element


def test_report_mode_is_at_the_rear_end_of_the_ten_car_set():
    # Report Table 2-3 at conicity 0.025: "Lateral of 10th Truck Frame" (of 11 trucks).
    rec = arr.arrangement_study(["10"], n_jobs=1).records()[0]
    assert rec["largest_element"] == "truck10.y"
    assert rec["critical_part"] == "articulated rear end"


# No two identical articulated sets: decoupled identical blocks share one eigenvalue, and its
# modes mix them freely (the amplitude share of either is then arbitrary).
@pytest.mark.parametrize("spec", ["C+2", "2+C", "C+2+C", "1+C+C+2"])
def test_free_coupler_decouples_the_blocks(spec):
    """A free drawbar transmits nothing: the consist's critical speed is the lowest of its
    blocks run alone, the critical mode lives in that block only, and the order of the
    blocks no longer matters."""
    a = arr.parse_arrangement(spec)
    alone = {}
    for b in set(a.blocks):
        alone[b] = _direct([b]).speed_kmh
    worst = min(alone, key=alone.get)
    rec = arr.arrangement_study([spec], couplers=["free"], n_jobs=1).records()[0]
    assert rec["critical_speed_kmh"] == pytest.approx(alone[worst], abs=TOL_KMH)
    kind = "conventional" if worst == "conventional" else "articulated"
    assert rec["critical_block_kind"] == kind
    assert a.blocks[rec["critical_block"] - 1] == worst
    # Decoupled: the mode has no amplitude outside its block (up to round-off).
    assert rec["critical_block_share"] == pytest.approx(1.0, abs=1e-8)


def test_power_car_coupling_is_not_symmetric_in_the_direction_of_travel():
    """Not a symmetry: running direction matters (creep and wheelset spin act one way), so a
    power car leading and trailing give different critical speeds with a real coupler;
    only the free coupler, which decouples them, makes the two equal."""
    tab = arr.arrangement_study(["C+2", "2+C"], couplers=["baseline", "free"], n_jobs=1)
    v = {(a, c): x for a, c, x in zip(tab["arrangement"], tab["coupler"],
                                      tab["critical_speed_kmh"], strict=True)}
    assert v[("C+2", "free")] == pytest.approx(v[("2+C", "free")], abs=TOL_KMH)
    assert abs(v[("C+2", "baseline")] - v[("2+C", "baseline")]) > 1.0


def test_pinned_model_is_the_rigid_limit():
    """couplers.toml: the pinned value stands for a rigid pin (< 1 km/h from 10x stiffer)."""
    pinned = arr.coupler_models()["pinned"]
    stiffer = arr.CouplerModel("stiffer", {**pinned.values, "k_y": 10 * pinned.values["k_y"]})
    specs = arr.standard_arrangements(4) + [arr.parse_arrangement("C+8+C")]
    tab = arr.arrangement_study(specs, couplers=[pinned, stiffer], n_jobs=1)
    with_c = tab["coupler"] != "none"
    a = tab["critical_speed_kmh"][with_c & (tab["coupler"] == "pinned")]
    b = tab["critical_speed_kmh"][with_c & (tab["coupler"] == "stiffer")]
    assert len(a) == len(specs) - 1
    assert np.max(np.abs(a - b)) < 1.0


def test_buffered_yaw_stiffness_follows_its_stated_formula():
    # k_yaw = k_b e^2, k_b = 2 E / s^2 (EN 15551 category A: 30 kJ, 105 mm), e = 1.75 m / 2.
    k_b = 2 * 30e3 / 0.105**2
    model = arr.coupler_models()["buffered"]
    assert model.values["k_yaw"] == pytest.approx(k_b * 0.875**2, rel=1e-3)
    assert model.values["k_y"] == 0.0


def test_every_coupler_model_has_provenance():
    models = arr.coupler_models()
    assert list(models) == ["baseline", "free", "pinned", "buffered"]
    for m in models.values():
        assert m.description and m.source and m.range
        assert m.source.startswith(("[assumed]", "[limit]"))


def test_block_map_follows_the_couplers():
    consist = articss.mixed(["conventional", 2, 1, "conventional"])
    blocks = arr.block_map(consist)
    assert blocks["conv1"] == 0 and blocks["truck1"] == 0 and blocks["truck2"] == 0
    assert [blocks[f"truck{k}"] for k in (3, 4, 5)] == [1, 1, 1]
    assert [blocks[f"joint{k}"] for k in (1, 2, 3)] == [1, 1, 1]
    assert blocks["car1"] == 1 and blocks["car2"] == 1
    assert blocks["truck6"] == 2 and blocks["truck7"] == 2 and blocks["car3"] == 2
    assert blocks["conv2"] == 3 and blocks["truck9"] == 3
    assert set(blocks.values()) == {0, 1, 2, 3}


def test_parallel_equals_serial():
    specs = ["C+2", "2+2"]
    serial = arr.arrangement_study(specs, couplers=["baseline", "pinned"], n_jobs=1)
    par = arr.arrangement_study(specs, couplers=["baseline", "pinned"], n_jobs=2,
                                backend="loky")
    for name, col in serial.columns.items():
        if col.dtype.kind == "f":
            assert np.array_equal(col, par[name], equal_nan=True), name
        else:
            assert list(col) == list(par[name]), name


def test_outcome_flags_survive_to_csv_and_json():
    crit = arr.arrangement_study(["C+2"], n_jobs=1)["critical_speed_kmh"][0]
    stable = arr.arrangement_study(["C+2"], vmax_kmh=crit - 20, n_jobs=1)
    early = arr.arrangement_study(["C+2"], vmin_kmh=crit + 20, vmax_kmh=crit + 40, n_jobs=1)
    for tab, outcome in ((stable, "stable"), (early, "unstable_at_vmin")):
        rec = json.loads(json.dumps(tab.records()))[0]
        assert rec["outcome"] == outcome
        assert rec["stable_throughout"] is (outcome == "stable")
        assert rec["unstable_at_vmin"] is (outcome == "unstable_at_vmin")
        assert rec["arrangement"] == "C+2" and rec["coupler"] == "baseline"
        row = next(csv.DictReader(io.StringIO(tab.to_csv())))
        assert row["outcome"] == outcome
        assert row["stable_throughout"] == str(outcome == "stable").lower()
    assert stable.records()[0]["critical_speed_kmh"] is None
    assert stable.records()[0]["critical_block"] == 0  # no mode located
    # Already unstable at vmin: the least stable mode there is still located.
    assert early.records()[0]["critical_block"] >= 1


@pytest.mark.parametrize("spec", ["C+x", "", "C++2", "2+D", [], [0], ["C", -1], [True], 2.5,
                                  [1.5], b"C+2"])
def test_bad_arrangements_give_one_line_errors(spec):
    with pytest.raises(arr.ArrangementError) as exc:
        arr.arrangement_study([spec], n_jobs=1)
    msg = str(exc.value)
    assert "\n" not in msg and "arrangement" in msg


def test_bad_couplers_and_lists_give_one_line_errors():
    with pytest.raises(arr.ArrangementError, match="did you mean 'pinned'"):
        arr.arrangement_study(["C+2"], couplers=["pined"], n_jobs=1)
    with pytest.raises(arr.ArrangementError, match="unknown \\[coupler\\] key 'k_x'"):
        arr.arrangement_study(["C+2"], couplers=[arr.CouplerModel("x", {"k_x": 1.0})])
    with pytest.raises(ParameterError, match="must be >= 0"):
        arr.arrangement_study(["C+2"], couplers=[arr.CouplerModel("x", {"k_y": -1.0})])
    with pytest.raises(arr.ArrangementError, match="no arrangements"):
        arr.arrangement_study([], n_jobs=1)
    with pytest.raises(arr.ArrangementError, match="no coupler models"):
        arr.arrangement_study(["C+2"], couplers=[], n_jobs=1)
    with pytest.raises(arr.ArrangementError, match="n_bodies >= 4"):
        arr.standard_arrangements(3)
    # A per-element override the arrangement does not have: named, before any work.
    p = articss.load_parameters(overrides={"car.5.m_c": 3e4})
    with pytest.raises(ConsistError, match="arrangement C\\+2: override car.5.m_c"):
        arr.arrangement_study(["C+2"], params=p, n_jobs=1)


def test_parse_forms_agree():
    a = arr.parse_arrangement("c + 8 + Conventional")
    b = arr.parse_arrangement(["conventional", 8, "C"])
    assert a == b and a.name == "C+8+C" and a.n_bodies == 10 and a.n_couplers == 2


def test_plots_are_control_plots_with_units():
    import control

    tab = arr.arrangement_study(["3", "C+1+C"], couplers=["baseline", "free"],
                                vmax_kmh=400.0, n_jobs=1)
    cp = arrangement_plot(tab, reference=tab["critical_speed_kmh"][0])
    assert isinstance(cp, control.ControlPlot)
    ax = cp.axes[0, 0]
    assert "km/h" in ax.get_xlabel()
    assert [t.get_text() for t in ax.get_yticklabels()] == ["3", "C+1+C"]
    assert len(cp.lines[0, 0]) == len(tab) + 1  # one marker per row, the reference line
    from articss.studies.sweeps import sweep

    sw = sweep("coupler.k_y", [0.0, 1e5, 1e7], n_cars=1, blocks=["conventional", 1],
               n_jobs=1)
    cp2 = coupler_sweep_plot(sw, marks={"baseline": 5e5})
    assert isinstance(cp2, control.ControlPlot)
    assert cp2.axes[0, 0].get_xlabel() == "coupler.k_y (N/m)"
    assert "km/h" in cp2.axes[0, 0].get_ylabel()
    import matplotlib.pyplot as plt

    plt.close("all")


def test_report_items_write_their_files(tmp_path):
    from articss.report.beyond import CURVING_SECTION, add_curving_arrangement_items
    from articss.report.page import render_page
    from articss.report.runner import Report

    r = Report(tmp_path, None, 10, True, 1, None)
    add_curving_arrangement_items(r)
    r.run()
    assert [it.error for it in r.items] == [None] * len(r.items)
    assert {it.section for it in r.items} == {CURVING_SECTION}
    for name in ("beyond-arrangement", "beyond-coupler-sweep", "beyond-curving-tradeoff"):
        assert (tmp_path / f"{name}.svg").stat().st_size > 1000
        assert len((tmp_path / f"{name}.csv").read_text().splitlines()) >= 3
    page = render_page(r, 1.0)
    assert "Beyond the report: curving and arrangement" in page
    lowest = r.headline["beyond_arrangement_lowest_kmh"].value
    tab = r.results["beyond-arrangement"]
    assert lowest == np.nanmin(tab["critical_speed_kmh"])
