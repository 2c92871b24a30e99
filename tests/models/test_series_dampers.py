"""Dampers with a series stiffness (issue 25, item 3): the element option of the linear
lateral model, one internal state per damper; off by default (k_series_yaw = k_series_pz = 0).
With it on the primary dampers a track displacement no longer reaches a body acceleration
directly (D = 0, a finite H2 norm); k_s -> inf is the viscous model, k_s -> 0 the model
without those dampers."""

from __future__ import annotations

import warnings

import control as ct
import numpy as np
import pytest

import articss
from articss.models.series_dampers import SeriesDamperLateral, series_damper_model

V = 250 / 3.6


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(3))


def test_states_and_the_stiff_limit(lat):
    ser = series_damper_model(lat, 1.5e7)
    assert isinstance(ser, SeriesDamperLateral) and isinstance(ser, articss.FirstOrderModel)
    assert not isinstance(ser, articss.SecondOrderModel)
    # every car-to-truck yaw damper: two on each shared truck, one on each end truck
    assert len(ser.dampers) == sum(len(r["yaw"]) for r in lat.suspension_rows().values())
    assert all(".yaw_" in d for d in ser.dampers)
    assert ser.n_states == 2 * lat.n_dof + len(ser.dampers)
    assert ser.state_labels[-1] == ser.dampers[-1].replace(".", "_") + "_damper_stroke"
    sys = ser.state_space(V, outputs=["car2.floor_y_acc", "truck2.yaw_vel"])
    assert list(sys.state_labels) == list(ser.state_labels)
    # k_s -> inf: the pure damper's eigenvalues, and fast real ones at -k_s / c
    # (the perturbation is ~ omega c / k_s: 2e-4 at 80 1/s for k_s = 1e11)
    stiff = series_damper_model(lat, 1e11)
    lam = np.linalg.eigvals(stiff.state_matrix(V))
    slow = np.sort_complex(lam[np.abs(lam) < 1e4])
    ref = np.sort_complex(np.linalg.eigvals(lat.state_matrix(V)))
    assert slow.size == ref.size
    assert max(np.min(np.abs(ref - x)) for x in slow) < 1e-3 * np.abs(ref).max()
    fast = lam[np.abs(lam) >= 1e4]
    np.testing.assert_allclose(np.sort(fast.real), np.sort(-1e11 / stiff.c_damper), rtol=1e-3)
    vc = articss.critical_speed(lat).speed_kmh
    assert articss.critical_speed(stiff).speed_kmh == pytest.approx(vc, abs=0.05)


def test_a_finite_series_stiffness_moves_the_critical_speed(lat):
    vc = articss.critical_speed(lat).speed_kmh
    soft = articss.critical_speed(series_damper_model(lat, 1.5e7)).speed_kmh
    assert abs(soft - vc) > 5.0  # the damper's force lags its stroke rate at hunting
    # the force-input frequency response: the same physics as the time-domain states
    w = 2 * np.pi * np.array([0.5, 2.0])
    frd = series_damper_model(lat, 1e11).frequency_response(
        V, omega=w, outputs=["car2.floor_y_acc"], inputs="truck2.yaw_actuator")
    ref = lat.frequency_response(V, omega=w, outputs=["car2.floor_y_acc"],
                                 inputs="truck2.yaw_actuator")
    np.testing.assert_allclose(frd.frdata, ref.frdata, rtol=1e-3)


def test_the_parameter_and_the_default(lat):
    c = articss.articulated(3, params=articss.load_parameters(k_series_yaw=1.5e7))
    with pytest.warns(UserWarning, match="series_damper_model"):
        articss.lateral_model(c)  # pure dampers: said, not silently dropped
    from_params = series_damper_model(c)
    np.testing.assert_allclose(from_params.state_matrix(V),
                               series_damper_model(lat, 1.5e7).state_matrix(V))
    assert articss.load_parameters()["k_series_yaw"] == 0.0  # off: numbers do not change
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        articss.lateral_model(articss.articulated(3))
    with pytest.raises(ValueError, match="no damper"):
        series_damper_model(lat)
    with pytest.raises(ValueError, match="unknown dampers"):
        series_damper_model(lat, {"truck9.yaw_front": 1e7})
    one = series_damper_model(lat, {"truck2.yaw_front": 1e7})
    assert one.dampers == ("truck2.yaw_front",)


OUT = "car2_floor_y_acc"
V300 = 300 / 3.6


def _track_export(model, **kw):
    return model.state_space(V300, delay="pade", order=6, outputs=[OUT], forces=False, **kw)


def test_primary_series_stiffness_removes_the_feedthrough(lat):
    viscous = _track_export(lat)
    assert abs(viscous.D[0, 0]) > 1.0  # docs/python-control.md: 3.54 (m/s^2)/m
    ser = series_damper_model(lat, k_series_pz=5e6)
    assert len(ser.dampers) == 2 * len(lat.consist.trucks)  # every wheelset
    assert all(d.endswith(".primary_roll") for d in ser.dampers)
    G = _track_export(ser)
    assert list(G.state_labels[-len(ser.dampers):]) == list(
        ser.state_labels[-len(ser.dampers):])
    np.testing.assert_array_equal(G.D, 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isinf(ct.norm(viscous[OUT, "track_alignment"], 2))
        assert np.isfinite(ct.norm(G[OUT, "track_alignment"], 2))
    assert articss.ride.norms.h2_norm(G[OUT, "track_alignment"]) > 0


def test_primary_series_stiffness_limits(lat):
    # k_s -> inf: the viscous export, the error falling like c omega / k_s
    w = 2 * np.pi * np.array([0.5, 2.0, 8.0, 20.0])
    H0 = _track_export(lat)(1j * w)
    errs = []
    for ks in (1e8, 1e10):
        H = _track_export(series_damper_model(lat, k_series_pz=ks))(1j * w)
        errs.append(float(np.max(np.abs(H - H0) / np.abs(H0))))
    assert errs[0] < 0.1 and errs[1] < 1e-3
    assert errs[0] / errs[1] == pytest.approx(100.0, rel=0.1)
    spec = articss.ride.track.track_spectrum("erri-low", "alignment")
    h2 = [articss.ride.norms.h2_norm(_track_export(m, prefilter=spec.shaping_filter(V300)))
          for m in (lat, series_damper_model(lat, k_series_pz=1e10))]
    assert h2[1] == pytest.approx(h2[0], rel=1e-5)
    vc = articss.critical_speed(lat).speed_kmh
    assert articss.critical_speed(series_damper_model(lat, k_series_pz=1e10)).speed_kmh == \
        pytest.approx(vc, abs=0.01)
    # k_s -> 0: the damper disconnected, the model built with c_pz = 0 (an independent
    # assembly: checks the signs of the damper taken out of C and of the track term D)
    soft = _track_export(series_damper_model(lat, k_series_pz=1e-3))(1j * w)
    no_damper = articss.lateral_model(articss.articulated(
        3, params=articss.load_parameters(c_pz=0.0)))
    np.testing.assert_allclose(soft, _track_export(no_damper)(1j * w), rtol=1e-6)


def test_primary_series_stiffness_from_the_parameters(lat):
    c = articss.articulated(3, params=articss.load_parameters(k_series_pz=5e6))
    with pytest.warns(UserWarning, match="series_damper_model"):
        articss.lateral_model(c)
    with pytest.warns(UserWarning, match="lateral only"):
        articss.vertical_model(c)
    np.testing.assert_allclose(series_damper_model(c).state_matrix(V),
                               series_damper_model(lat, k_series_pz=5e6).state_matrix(V))
    assert articss.load_parameters()["k_series_pz"] == 0.0
    both = series_damper_model(lat, 1.5e7, 5e6)
    assert len(both.dampers) == len(series_damper_model(lat, 1.5e7).dampers) + 8
    with pytest.raises(ValueError, match=">= 0"):
        series_damper_model(lat, k_series_pz=-1.0)
