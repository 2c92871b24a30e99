"""The Padé band of a whole export (issue 25, item 3): accumulated delays, warnings, indexing."""

from __future__ import annotations

import warnings

import control as ct
import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.models import track_input as ti


def _poly_phase_error(tau, order, w):
    # python-control's polynomial Padé form: independent of articss's section cascade
    num, den = ct.pade(tau, order)
    return np.angle(np.polyval(num, 1j * w) / np.polyval(den, 1j * w) * np.exp(1j * w * tau))


@pytest.fixture(scope="module")
def lat10():
    return articss.lateral_model(articss.articulated(10))


def test_band_of_the_whole_export_is_the_rear_wheelsets(lat10):
    V = 300 * KMH
    band = ti.pade_band(lat10.track_inputs(), V, 12)
    gaps = np.diff(lat10.track_inputs().positions) / V
    assert band.gap_band_hz == pytest.approx(ti.pade_band_hz(gaps.max(), 12))
    assert band.gap_band_hz == pytest.approx(14.04, abs=0.01)  # the former "band14hz"
    # the rear wheelset sees every gap's block: their phase errors add (issue 25: 46 deg at
    # 14 Hz, 3.8 deg at 12 Hz)
    for f, deg in ((14.0, 45.9), (12.0, 3.77)):
        rear = sum(_poly_phase_error(g, 12, 2 * np.pi * f) for g in gaps)
        assert np.degrees(rear) == pytest.approx(deg, abs=0.05)
        assert band.phase_error_rad(f) == pytest.approx(rear, rel=1e-6)
    per_ws = band.phase_errors_rad([12.0])
    assert per_ws.shape == (len(gaps) + 1, 1) and per_ws[0, 0] == 0.0
    assert np.all(np.diff(per_ws[:, 0]) > 0)  # every gap adds
    assert 12.0 < band.band_hz < band.gap_band_hz
    assert band.phase_error_rad(band.band_hz) == pytest.approx(0.1, rel=1e-6)
    assert band.order_for(band.gap_band_hz) > 12
    sys = lat10.state_space(V, delay="pade", outputs=["car2_floor_y_acc"])
    assert sys.pade_band == band and "_band12p3hz_" in sys.name


def test_band_survives_indexing_and_warns_past_it(lat10):
    V = 250 * KMH
    G = lat10.state_space(V, delay="pade", outputs=["car2_floor_y_acc", "truck2_yaw_vel"])
    siso = G["car2_floor_y_acc", "track_alignment"]
    assert isinstance(siso, ct.StateSpace) and siso.pade_band == G.pade_band
    assert list(siso.state_labels) == list(G.state_labels)  # python-control drops them
    top = G.pade_band.band_hz
    with warnings.catch_warnings():
        warnings.simplefilter("error", ti.PadeBandWarning)
        ct.frequency_response(siso, 2 * np.pi * np.linspace(0.1, 0.99 * top, 20))
    with pytest.warns(ti.PadeBandWarning, match="accumulated phase error") as rec:
        ct.frequency_response(siso, 2 * np.pi * np.array([1.0, 1.2 * top]))
    assert rec[0].filename == __file__  # at the user's line, through python-control
    with pytest.warns(ti.PadeBandWarning):
        lat10.frequency_response(V, frequencies_hz=[1.0, 1.2 * top], outputs=["car2.y"],
                                 delay="pade")
    # python-control's arithmetic returns plain systems: check with the kept band
    K = ct.tf([-4e4], [1], inputs="truck2_yaw_vel", outputs="truck2_yaw_actuator")
    with articss.parallel.blas_limits():  # 12.9 s with two BLAS threads, 0.4 s with one
        loop = ct.interconnect([G, K], inputs=["track_alignment"],
                               outputs=["car2_floor_y_acc"], check_unused=False)
    assert not hasattr(loop, "pade_band")
    with pytest.warns(ti.PadeBandWarning):
        assert not ti.check_pade_band(G.pade_band, 1.2 * top)
    assert ti.check_pade_band(G.pade_band, 0.9 * top)


def test_band_hz_chooses_the_order_of_the_whole_cascade(lat10):
    V = 300 * KMH
    gaps = np.diff(lat10.track_inputs().positions) / V
    sys = lat10.state_space(V, delay="pade", band_hz=14.0, outputs=["car2_floor_y_acc"])
    assert sys.pade_band.band_hz >= 14.0
    assert ti.pade_band(lat10.track_inputs(), V, sys.pade_band.order - 1).band_hz < 14.0
    assert sys.pade_band.order == ti.export_pade_order(gaps, 14.0) > ti.pade_order(gaps.max(),
                                                                                   14.0) - 1


@pytest.mark.parametrize("kind", ["lateral", "vertical"])
def test_track_export_states_are_named_for_what_they_are(kind):
    c = articss.articulated(3)
    m = articss.lateral_model(c) if kind == "lateral" else articss.vertical_model(c)
    V = 250 * KMH
    sys = m.state_space(V, delay="none", outputs="states")  # refused before issue 25
    assert list(sys.output_labels) == list(sys.state_labels)
    np.testing.assert_array_equal(np.asarray(sys.C), np.eye(sys.nstates))
    n = m.n_dof
    track = m.track_inputs()
    MiD = np.linalg.solve(m.M, track.velocity_matrix(V))
    reached = np.abs(MiD).max(axis=1) > 0
    assert reached.any() and not reached.all()
    for i, label in enumerate(m.dof_labels):
        name = sys.state_labels[n + i]
        base = articss.signal_name(label)
        assert name == base + ("_dot_less_track" if reached[i] else "_dot")
    # a "_dot" state is the velocity: with the track at rest and a unit track velocity the
    # state equation x1' = x2 + M^-1 D u gives q' = x2 exactly where M^-1 D is zero
    B = np.asarray(sys.B)[:n, :MiD.shape[1]]  # (the force inputs follow the track's)
    np.testing.assert_allclose(B, MiD, atol=1e-12 * np.abs(MiD).max())
    assert not np.any(B[~reached])


def _lateral3(**values):
    return articss.lateral_model(articss.articulated(
        3, params=articss.load_parameters(**values)))


def test_track_displacement_reaches_body_acceleration_through_the_primary_dampers():
    # docs/python-control.md, "Direct feedthrough": two viscous dampers in a row (c_pz, then
    # the secondary ones) pass a track displacement into a body acceleration at every
    # frequency, so the unweighted H2 norm is infinite; a track filter makes it finite
    V, out = 300 * KMH, "car2_floor_y_acc"
    spec = articss.ride.track.track_spectrum("erri-low", "alignment")
    feed = {}
    for c_pz in (None, 0.0):
        lat = _lateral3() if c_pz is None else _lateral3(c_pz=0.0)
        free = lat.state_space(V, delay="none", outputs=[out])  # one input per wheelset
        ws = [i for i, s in enumerate(free.input_labels) if s.endswith("_y_track")]
        d = free.D[0, ws]
        feed[c_pz] = d
        # independent: the exact-delay frequency response far above the modes is the sum of
        # the wheelsets' feedthroughs, each delayed: its mean square over a wide band is
        # sum |D_k|^2 (the cross terms oscillate with the delays and average out)
        w = 2 * np.pi * np.linspace(300.0, 600.0, 601)
        H = lat.frequency_response(V, omega=w, outputs=[out], inputs="track_alignment")
        ms = float(np.mean(np.abs(H.frdata[0, 0]) ** 2))
        G = lat.state_space(V, delay="pade", order=6, outputs=[out])[out, "track_alignment"]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # python-control warns on the infinite norm
            n2 = ct.norm(G, 2)
        if c_pz is None:
            assert len(d) == 8 and np.all(np.abs(d) > 0.1)  # (m/s^2)/m per wheelset
            # an even-order Padé block tends to +1: the export's D is the sum
            assert G.D[0, 0] == pytest.approx(np.sum(d), rel=1e-9)
            assert ms == pytest.approx(np.sum(d**2), rel=0.1)
            assert G.D[0, 0] == pytest.approx(3.54, abs=0.01) and np.isinf(n2)
        else:
            assert len(d) == 8
            np.testing.assert_array_equal(d, 0.0)
            assert ms < 1e-3 * np.sum(feed[None] ** 2)  # decays: no feedthrough
            assert G.D[0, 0] == 0.0 and np.isfinite(n2)
        P = lat.state_space(V, delay="pade", order=6, outputs=[out], forces=False,
                            prefilter=spec.shaping_filter(V))
        assert P.D[0, 0] == 0.0 and np.isfinite(articss.ride.norms.h2_norm(P))


def test_vertical_body_acceleration_has_the_same_feedthrough():
    # c_pz then c_sz: the vertical export's car-body acceleration follows z_track directly
    V, out = 300 * KMH, "car2_z_acc"
    vm = articss.vertical_model(articss.articulated(3))
    G = vm.state_space(V, delay="pade", order=6, outputs=[out])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isinf(ct.norm(G, 2))
    assert G.D[0, 0] == pytest.approx(201.0, rel=0.01)  # (m/s^2)/m
    w = 2 * np.pi * np.linspace(300.0, 600.0, 601)
    H = vm.frequency_response(V, omega=w, outputs=[out])
    free = vm.state_space(V, delay="none", outputs=[out])
    assert np.mean(np.abs(H.frdata[0, 0]) ** 2) == pytest.approx(np.sum(free.D**2), rel=0.1)
    spec = articss.ride.track.track_spectrum("erri-low", "vertical")
    P = vm.state_space(V, delay="pade", order=6, outputs=[out], prefilter=spec.shaping_filter(V))
    assert P.D[0, 0] == 0.0
    assert articss.ride.norms.h2_norm(P) == pytest.approx(0.208, abs=0.001)  # m/s^2
