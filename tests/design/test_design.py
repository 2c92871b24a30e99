"""Tests of articss.stability.locus, articss.ride.dropouts and articss.design, and of the design
examples."""

from __future__ import annotations

import inspect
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
from articss.models import feedback as closedloop  # noqa: E402
from articss.ride import (
    dropouts,  # noqa: E402
    norms,  # noqa: E402
)
from articss.stability import locus  # noqa: E402
from articss.stability.search import critical_speed, first_order  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
V300 = 300 / 3.6


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ---------------------------------------------------------------------------- docstrings
@pytest.mark.parametrize("module", [locus, dropouts, design], ids=lambda m: m.__name__)
def test_public_functions_have_numpydoc_sections(module):
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isfunction(obj):
            doc = inspect.getdoc(obj) or ""
            assert "Parameters" in doc and "Returns" in doc, f"{module.__name__}.{name}"


# ---------------------------------------------------------------------------- locus
def test_track_branches_follows_crossing_lines():
    # Two straight branches that cross: sorting by real part would swap them at the crossing.
    t = np.linspace(-1, 1, 21)
    a = t + 1j * (1.0 + 0.1 * t)
    b = -t + 1j * (1.0 - 0.1 * t)
    lam = np.column_stack([a, b])
    scrambled = np.where((t > 0)[:, None], lam[:, ::-1], lam)
    perm = locus.track_branches(scrambled)
    tracked = np.take_along_axis(scrambled, perm, axis=1)
    np.testing.assert_allclose(tracked, lam)


def test_speed_locus_marks_the_critical_crossing(lateral3):
    ref = critical_speed(lateral3, vmin_kmh=100, vmax_kmh=500)
    loc = locus.speed_locus(lateral3, np.linspace(250, 400, 61) / 3.6)
    crit = loc.critical
    assert crit is not None and crit.destabilising
    assert crit.speed_kmh == pytest.approx(ref.speed_kmh, abs=0.5)
    assert crit.frequency_hz == pytest.approx(ref.frequency_hz, abs=0.02)
    # continuity: no branch jumps more than its neighbours' spacing between speeds
    steps = np.abs(np.diff(loc.eigenvalues, axis=0))
    assert steps.max() < 1.0
    ld = loc.least_damped(2, 0.1)
    assert ld.damping_ratio.shape == (61, 2)
    assert ld.damping_ratio[:, 0].min() < 0 < ld.damping_ratio[0, 0]


def test_speed_locus_plots(lateral3):
    loc = locus.speed_locus(lateral3, np.linspace(250, 400, 31) / 3.6)
    cplt = loc.plot(k=4)
    assert isinstance(cplt, control.ControlPlot)
    assert len(cplt.lines[0, 2]) == 4
    cplt = loc.plot_damping(k=2)
    axes = cplt.axes[:, 0]
    assert "km/h" in axes[1].get_xlabel() and "%" in axes[0].get_ylabel()


def test_speed_locus_vertical_is_speed_independent(vertical3):
    loc = locus.speed_locus(vertical3, [50.0, 80.0])
    np.testing.assert_allclose(loc.eigenvalues[0], loc.eigenvalues[1])
    assert loc.critical is None


# ---------------------------------------------------------------------------- bode
def test_bode_dropouts_match_eq_3_28():
    # A middle car of the 10-car consist: its neighbours on both sides are alike, so the
    # dropouts sit at the eq. 3-28/3-29 frequencies (end cars of short consists shift them).
    from articss.models.vertical import vertical_model

    vm = vertical_model(articss.articulated(10))
    res = dropouts.dropout_response(vm, V300, ["car6.z", "car6.pitch"],
                                    np.linspace(0.5, 12, 2500))
    assert isinstance(res.plot(), control.ControlPlot)
    pairs = res.matches(tol_hz=0.05)
    hits = [r for rows in pairs.values() for r in rows if r[1] is not None]
    assert len(hits) >= 4
    assert all(r[2] > 10 for r in hits)  # deep notches (dB)


# ---------------------------------------------------------------------------- lateral design
def test_optimal_yaw_damping_beats_nominal(consist3):
    opt = design.optimal_yaw_damping(consist3, bounds=(5e4, 1.5e6))
    assert opt.objective > opt.nominal_objective + 5.0
    sweep = design.yaw_damping_sweep(consist3, [opt.value * 0.5, opt.value, opt.value * 2])
    assert sweep[1] >= sweep[0] - 0.5 and sweep[1] >= sweep[2] - 0.5
    assert sweep[1] == pytest.approx(opt.objective, abs=0.5)


def test_lateral_state_space_is_the_lqr_plant(lateral3):
    sys_ = lateral3.state_space(V300)
    assert "truck1_yaw_actuator" in sys_.input_labels
    np.testing.assert_allclose(sys_.A, first_order(lateral3).A(V300))
    np.testing.assert_allclose(sys_.B, closedloop.actuator_input_matrix(lateral3))


def test_lqr_raises_critical_speed(lateral3):
    d = design.lqr_yaw_control(lateral3, 350 / 3.6)
    assert d.passive_critical_kmh == pytest.approx(
        critical_speed(lateral3, vmin_kmh=100, vmax_kmh=800).speed_kmh)
    assert d.active_critical_kmh is None or d.active_critical_kmh > 350.0
    assert d.gain_kmh > 30.0
    assert np.isfinite(d.effort) and d.effort > 0
    # The closed-loop second-order form and the first-order form agree.
    cl = d.closed_loop
    n = cl.n_dof
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -np.linalg.solve(cl.M, cl.K)
    A[n:, n:] = -np.linalg.solve(cl.M, cl.damping(V300))
    np.testing.assert_allclose(A, cl.state_matrix(V300), atol=1e-8 * np.abs(A).max())
    assert np.linalg.eigvals(cl.state_matrix(350 / 3.6)).real.max() < 0


# ---------------------------------------------------------------------------- vertical design
def test_ride_h2_names_and_agreement(vertical3):
    from articss.ride.response import h2_rms, rms
    from articss.ride.track import track_spectrum

    spec = track_spectrum("seed6")
    sys_ = design.ride_system(vertical3, V300, spec, ["car2.z_acc"], weighting="Wk")
    assert sys_.input_labels == ["w"] and sys_.output_labels == ["car2_z_acc_w"]
    r = design.ride_h2(vertical3, V300, spec, ["car1.z_acc", "car2.z_acc"], weighting="Wk")
    ref = h2_rms(vertical3, V300, spec, ["car1.z_acc", "car2.z_acc"], weighting="Wk")
    for k in ref:
        assert r.rms[k] == pytest.approx(ref[k], rel=1e-6)
    # Unweighted: the exact-delay PSD integral agrees within the Padé accuracy.
    u = design.ride_h2(vertical3, V300, spec, ["car2.z_acc"]).rms["car2.z_acc"]
    exact = rms(vertical3, V300, spec, ["car2.z_acc"], band=(0, 200), n_points=40001)
    assert u == pytest.approx(exact["car2.z_acc"], rel=0.01)


def test_ride_h2_raises_instead_of_inf(vertical3):
    with pytest.raises(design.DesignError):
        design.ride_h2(vertical3, V300, "fra6", ["car2.z_acc"], weighting="Wk")
    with pytest.raises(design.DesignError):
        design.h2_norm(control.ss([[-1.0]], [[1.0]], [[1.0]], [[1.0]]))


def test_active_suspensions_beat_passive(consist3):
    passive = design.passive_suspension(consist3, V300, "erri-low")
    opt = design.optimal_secondary_damping(consist3, V300, "erri-low", bounds=(5e3, 4e5))
    assert opt.objective < opt.nominal_objective
    assert opt.nominal_objective == pytest.approx(passive.mean_rms, rel=1e-6)
    # the one H2 path (a Gramian) agrees with control.norm
    sys_ = design.ride_system(design.vertical.vertical_plant(consist3), V300, "erri-low", None,
                              "Wk")
    total = float(control.norm(sys_, 2))
    assert design.h2_norm(sys_) == pytest.approx(total, rel=1e-7)
    assert np.sqrt(norms.output_variances(sys_, "x").sum()) == pytest.approx(total, rel=1e-7)
    sky = design.skyhook_suspension(consist3, V300, "erri-low", c_sky=1e5)
    assert sky.mean_rms < passive.mean_rms and sky.force_rms > 0
    h2 = design.h2_suspension(consist3, V300, "erri-low", rho=1e-5)
    assert h2.mean_rms < passive.mean_rms
    # At no more force than skyhook with c_sky = 3e5, H2 gives a clearly better ride.
    sky3 = design.skyhook_suspension(consist3, V300, "erri-low", c_sky=3e5)
    assert h2.force_rms < sky3.force_rms and h2.mean_rms < 0.8 * sky3.mean_rms


def test_actuated_plant_force_feedthrough(vertical3):
    P = design.actuated_plant(vertical3, V300, "erri-low", ["car2.z_acc"])
    assert P.input_labels[0] == "w" and "truck2_z_force" in P.input_labels
    assert "joint2_z_vel" in P.output_labels
    # A static force pushes the joint up: the car acceleration responds at once (D > 0),
    # the velocity measurement does not (D = 0, needed by h2syn).
    j = P.input_labels.index("truck2_z_force")
    assert P.D[0, j] > 0
    assert P.D[P.output_labels.index("joint2_z_vel"), j] == 0


# ---------------------------------------------------------------------------- examples
@pytest.mark.parametrize("script", ["yaw_damper_sizing.py", "active_yaw_lqr.py",
                                    "h2_suspension.py"])
def test_example_runs_quick(script, tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / script), "--quick", "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "figures in" in proc.stdout
    assert list(tmp_path.glob("*.png"))
