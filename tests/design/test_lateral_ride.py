"""Design on the lateral plant (issue 10): the yaw-damper Pareto trade-off and H2 yaw control."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import control  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import articss  # noqa: E402
from articss import design  # noqa: E402
from articss.ride.response import h2_rms  # noqa: E402
from articss.ride.track import track_spectrum  # noqa: E402
from articss.studies.tradeoff import pareto_mask  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
V300 = 300 / 3.6
ALIGNMENT = track_spectrum("erri-low", component="alignment")


@pytest.fixture(scope="module")
def tradeoff3(consist3):
    return design.lateral_ride_tradeoff(consist3, np.geomspace(6e4, 1.2e6, 4),
                                        np.geomspace(1e4, 1.6e5, 3), n_jobs=2)


@pytest.fixture(scope="module")
def comparison3(lateral3):
    return design.compare_yaw_controllers(lateral3, V300)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _plain_rms(model):
    outs = [f"{c.name}.floor_y_acc" for c in model.consist.cars]
    return h2_rms(model, V300, ALIGNMENT, outs, weighting="Wd", signal="track_alignment")


def test_ride_rms_is_response_h2_rms(lateral3):
    ours = design.lateral_ride_rms(lateral3, V300)
    ref = _plain_rms(lateral3)
    assert list(ours) == list(ref)
    for k in ref:
        assert ours[k] == pytest.approx(ref[k], rel=1e-6)


def test_ride_plant_drops_only_unreached_states(lateral3):
    f = ALIGNMENT.shaping_filter(V300)
    f = control.ss(f.A, f.B, f.C, f.D, inputs=["w"], outputs=["track_alignment"])
    full = lateral3.state_space(V300, delay="pade", order=6, outputs=["car2.floor_y_acc"],
                                prefilter=f, forces=False)
    plant = design.lateral_ride_plant(lateral3, V300, outputs=["car2.floor_y_acc"],
                                      weighting=None)
    assert plant.nstates < full.nstates  # the cross-level Padé cascade is unreached
    w = np.array([2 * np.pi * 1.3])
    h_full = complex(np.asarray(full(1j * w[0])).ravel()[0])
    h_ours = complex(np.asarray(plant(1j * w[0])).ravel()[0])
    assert h_ours == pytest.approx(h_full, rel=1e-9)


def test_pareto_mask_small_case():
    f = np.array([[1, 5], [2, 2], [3, 3], [5, 1], [np.nan, 0]])
    assert pareto_mask(f).tolist() == [True, True, False, True, False]


def test_pareto_set_is_non_dominated_and_has_the_best_points(tradeoff3):
    tr = tradeoff3
    vc, rms = tr.critical_kmh, tr.rms
    ok = np.isfinite(rms)
    front = set(tr.pareto)
    assert front
    for i, j in front:
        assert ok[i, j]
        dominated = ((vc >= vc[i, j]) & (rms <= rms[i, j])
                     & ((vc > vc[i, j]) | (rms < rms[i, j])) & ok)
        assert not dominated.any()
    # every other (finite) point is dominated by some point of the front
    for i, j in zip(*np.nonzero(ok), strict=True):
        if (i, j) in front:
            continue
        assert any(vc[a, b] >= vc[i, j] and rms[a, b] <= rms[i, j] for a, b in front)
    best_v = max(vc[ij] for ij in zip(*np.nonzero(ok), strict=True))
    best_r = np.nanmin(rms)
    assert any(vc[ij] == best_v for ij in front)
    assert any(rms[ij] == best_r for ij in front)
    ext = tr.extremes()
    assert ext["stability"]["critical_kmh"] == best_v
    assert ext["ride"]["rms"] == best_r
    # the unstable-at-300 km/h points have no ride value
    assert np.all(vc[~ok] <= 300.0)


def test_tradeoff_passive_point_is_the_plain_model(tradeoff3, consist3, lateral3):
    nom = tradeoff3.nominal
    assert nom["c_yaw"] == consist3.params["c_jtm"]
    assert nom["c_sy"] == consist3.params["c_sy"]
    assert tradeoff3.sy_end_ratio == pytest.approx(0.5, rel=1e-3)
    assert nom["critical_kmh"] == pytest.approx(
        articss.critical_speed(lateral3, 100, 600).speed_kmh, rel=1e-9)
    assert nom["rms"] == pytest.approx(max(_plain_rms(lateral3).values()), rel=1e-6)


def test_tradeoff_plot_and_dict(tradeoff3, same_figure):
    from articss.plotting import tradeoff_plot

    cp = tradeoff3.plot()
    assert isinstance(cp, control.ControlPlot)
    assert same_figure(tradeoff3.plot(), tradeoff_plot(tradeoff3))
    d = tradeoff3.to_dict()
    assert len(d["critical_kmh"]) == 4 and len(d["critical_kmh"][0]) == 3
    assert set(d) == {"c_yaw", "c_sy", "critical_kmh", "rms", "pareto", "sy_end_ratio",
                      "speed_kmh", "track", "weighting", "nominal", "n_cars"}
    assert len(tradeoff3.points("all")) == 12
    assert set(tradeoff3.points("all")[0]) == {"c_yaw", "c_sy", "critical_kmh", "rms"}


def test_tradeoff_is_the_one_tradeoff_type(tradeoff3):
    from articss.studies.tradeoff import Tradeoff, pareto_front

    tr = tradeoff3
    assert isinstance(tr, Tradeoff)
    assert tr.parameters == ("c_yaw", "c_sy") and tr.criteria == ("critical_kmh", "rms")
    assert tr.c_yaw is tr.values[0] and tr.c_sy is tr.values[1]
    assert tr.critical_kmh is tr.data["critical_kmh"] and tr.rms is tr.data["rms"]
    assert tr.pareto == pareto_front(tr.critical_kmh, tr.rms)
    assert tr.speed_kmh == pytest.approx(300.0) and tr.n_cars == 3
    assert tr.vmin_kmh == 100.0 and tr.vmax_kmh == 600.0 and tr.include_end
    assert tr.track == "erri-low-alignment" and tr.weighting == "Wd"
    np.testing.assert_array_equal(tr.valid, np.isfinite(tr.rms))


def test_h2_loop_stable_and_below_passive(comparison3):
    h2 = comparison3.h2
    assert np.max(h2.poles.real) < 0
    assert articss.stability.search.spectral_abscissa(h2.loop, V300) < 0
    assert h2.max_rms < h2.passive_max_rms
    for k, v in h2.rms.items():
        assert v < h2.passive_rms[k]
    assert h2.torque_rms > 0


def test_comparison_passive_row_is_the_plain_model(comparison3, lateral3):
    row = comparison3.row("passive")
    assert row.critical_kmh == pytest.approx(
        articss.critical_speed(lateral3, 100, 600).speed_kmh, rel=1e-9)
    ref = _plain_rms(lateral3)
    assert row.max_rms == pytest.approx(max(ref.values()), rel=1e-6)
    lqr = comparison3.row("LQR")
    assert lqr.critical_kmh == comparison3.lqr.active_critical_kmh
    assert isinstance(comparison3.plot(), control.ControlPlot)


def test_comparison_plot_is_the_yaw_control_plot(comparison3, same_figure):
    from articss.plotting import yaw_control_plot

    cplt = yaw_control_plot(comparison3, title="T")
    assert cplt.axes.shape == (2, 1)
    assert [ax.get_ylabel() for ax in cplt.axes[:, 0]] == [
        "critical speed (km/h)", "worst-car Wd RMS at 300 km/h (m/s²)"]
    assert [len(ax.patches) for ax in cplt.axes[:, 0]] == [3, 3]
    assert same_figure(comparison3.plot(title="T"), yaw_control_plot(comparison3, title="T"))


def test_output_feedback_loop_with_a_null_controller_is_the_plant(lateral3):
    meas = ["truck2.yaw_vel", "car2.y_acc"]
    nu = len(lateral3.input_names)
    null = control.ss(-np.eye(2), np.zeros((2, 2)), np.zeros((nu, 2)), np.zeros((nu, 2)))
    loop = design.OutputFeedbackLoop(lateral3, null, meas)
    # a first-order model of the protocol: no second-order matrices that would silently be
    # the open-loop plant's
    assert isinstance(loop, articss.FirstOrderModel)
    assert not isinstance(loop, articss.SecondOrderModel)
    with pytest.raises(AttributeError):
        _ = loop.M
    res = articss.critical_speed(loop, 100, 600, step_kmh=10, method="scan")
    ref = articss.critical_speed(lateral3, 100, 600)
    assert res.method == "scan"
    assert res.speed_kmh == pytest.approx(ref.speed_kmh, abs=0.05)


def test_output_feedback_loop_matrix_is_the_interconnection(comparison3, lateral3):
    h2 = comparison3.h2
    for kmh in (250.0, 380.0):
        v = kmh / 3.6
        plant = lateral3.state_space(v, outputs=list(h2.measurements))
        ctrl = h2.controller
        n2 = 2 * lateral3.n_dof
        A = np.block([[np.asarray(plant.A), np.asarray(plant.B) @ np.asarray(ctrl.C)],
                      [np.asarray(ctrl.B) @ np.asarray(plant.C), np.asarray(ctrl.A)]])
        got = h2.loop.state_matrix(v)
        assert got.shape == (n2 + ctrl.nstates,) * 2
        assert np.allclose(got, A, rtol=1e-9, atol=1e-9 * np.abs(A).max())


def test_example_runs_quick(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "lateral_tradeoff.py"),
                           "--quick", "--out", str(tmp_path)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Pareto front" in proc.stdout and "H2" in proc.stdout
    assert (tmp_path / "lateral_pareto.png").stat().st_size > 0
    assert (tmp_path / "yaw_controllers.png").stat().st_size > 0


def test_report_beyond_items(tmp_path):
    from articss.report.beyond import add_beyond_items
    from articss.report.page import render_page
    from articss.report.runner import Report

    r = Report(tmp_path, None, 10, True, None, None)
    add_beyond_items(r)
    r.run()
    assert [it.error for it in r.items] == [None, None]
    page = render_page(r, 0.0)
    assert "Beyond the report: lateral ride" in page
    for fid in ("beyond-pareto", "beyond-yaw-control"):
        assert (tmp_path / f"{fid}.svg").stat().st_size > 1000
        assert f'src="{fid}.svg"' in page and (tmp_path / f"{fid}.csv").exists()
    h2 = r.headline["beyond_h2_rms"].value
    assert h2 < r.headline["beyond_ride_rms"].value
