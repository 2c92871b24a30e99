"""Lateral model as an input/output plant: track inputs, named outputs, delays."""

import control
import numpy as np
import pytest

import articss
from articss.models.delays import pade_phase_limit
from articss.models.vertical import vertical_model
from articss.ride.response import discrete_response, h2_rms, response_psd
from articss.ride.track import DiscreteIrregularity, track_spectrum

V250 = 250 / 3.6


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(10))


def _columns(model, label):
    return model.track_inputs().names.index(label)


# ---------------------------------------------------------------------- stability plant kept
def test_stability_plant_unchanged(lat):
    sys = lat.state_space(V250)
    assert sys.name == "lateral_250kmh"
    assert list(sys.input_labels) == [f"truck{k}_yaw_actuator" for k in range(1, 12)]
    assert sys.noutputs == sys.nstates == 2 * lat.n_dof
    np.testing.assert_array_equal(sys.A, lat.state_matrix(V250))
    np.testing.assert_array_equal(sys.C, np.eye(2 * lat.n_dof))


def test_track_plant_signals(lat):
    sys = lat.state_space(V250, delay="pade", order=4, outputs=["car5.floor_y_acc"])
    assert list(sys.input_labels)[:2] == ["track_alignment", "track_crosslevel"]
    assert list(sys.input_labels)[2] == "truck1_yaw_actuator"
    n_gaps = np.count_nonzero(np.diff(lat.track_inputs().positions))
    assert sys.nstates == 2 * lat.n_dof + 2 * 4 * n_gaps
    per_ws = lat.state_space(V250, delay="none", outputs=["car5.floor_y"], forces=False)
    assert per_ws.ninputs == 2 * 22
    assert per_ws.input_labels[0] == "ws1_y_track" and per_ws.input_labels[22] == "ws1_crosslevel"


# ---------------------------------------------------------------------- low-frequency limits
def test_low_frequency_limit_alignment(lat):
    f = np.array([1e-4, 1e-3])
    outs = ["car1.floor_y", "car5.floor_y", "car10.floor_rear_y", "truck6.y", "truck6.ws2.y",
            "truck6.ws2.y_rel", "car5.floor_y_acc", "truck6.y_acc", "truck6.ws2.creep_y"]
    H = np.abs(lat.frequency_response(V250, frequencies_hz=f, outputs=outs,
                                      inputs="track_alignment").frdata[:, 0])
    np.testing.assert_allclose(H[:5, 0], 1.0, atol=1e-5)  # a long wave is followed exactly
    assert np.all(H[5, :] < 1e-6)  # relative displacement -> 0
    assert np.all(H[6:8, 0] < 1e-6) and np.all(H[6:8, 1] < 1e-4)  # accelerations ~ f^2 -> 0
    assert H[8, 0] < 1e-1  # the creep force vanishes too (N per m)
    assert H[5, 1] / H[5, 0] == pytest.approx(100.0, rel=1e-2)  # y_rel ~ f^2


def test_low_frequency_limit_crosslevel(lat):
    """A long cross-level wave rolls the train rigidly about the rail centreline.

    The model's car-body reference (joint level) is r0 + h4 + h3 above rail, so the floor
    moves by -(r0 + h4 + h3 + h_floor) per rad, plus the small drift the weight component
    along the inclined track causes (resisted by the creep forces).
    """
    v = lat.consist.trucks[5].values
    h_floor = lat.consist.cars[4].values["h_floor"]
    f = np.array([1e-4])
    outs = ["car5.floor_y", "truck6.ws1.y", "truck6.ws1.y_rel", "truck6.roll", "car5.roll"]
    H = lat.frequency_response(V250, frequencies_hz=f, outputs=outs,
                               inputs="track_crosslevel").frdata[:, 0, 0]
    rigid = -(v["r0"] + v["h4"] + v["h3"] + h_floor)
    assert H[0].real == pytest.approx(rigid, rel=0.05)
    assert H[1].real == pytest.approx(-v["r0"], rel=0.05)
    assert abs(H[2]) < 0.02 * v["r0"]  # the weight component shifts it only a little
    np.testing.assert_allclose(H[3:].real, 1.0, rtol=1e-3)  # trucks and bodies roll with it


# ---------------------------------------------------------------------- exact vs Padé
def test_exact_frd_matches_pade_state_space_in_validity_band(lat):
    order = 6
    gap = np.max(np.diff(lat.track_inputs().positions)) / V250
    f_max = pade_phase_limit(order, 1e-3) / gap / (2 * np.pi)
    f = np.linspace(0.05, f_max, 40)
    outs = ["car5.floor_y_acc", "truck3.ws1.y_rel", "truck6.y_acc", "car10.floor_rear_y",
            "truck4.lateral_stroke", "truck4.yaw_rear"]
    sys = lat.state_space(V250, delay="pade", order=order, outputs=outs)
    H = sys.frequency_response(2 * np.pi * f).complex[:, :2]
    ex = lat.frequency_response(V250, frequencies_hz=f, outputs=outs).frdata
    err = np.abs(H - ex) / np.abs(ex).max(axis=2, keepdims=True)
    assert err.max() < 5e-3
    # the frequency-domain Padé cascade is the state space itself
    pd = lat.frequency_response(V250, frequencies_hz=f, outputs=outs, delay="pade",
                                order=order).frdata
    assert np.max(np.abs(H - pd) / np.abs(pd).max(axis=2, keepdims=True)) < 1e-7
    # and beyond the band the exact delays differ from Padé order 2
    f_hi = np.linspace(3.0, 6.0, 7)
    coarse = lat.frequency_response(V250, frequencies_hz=f_hi, outputs=outs[:1], delay="pade",
                                    order=2).frdata
    exact = lat.frequency_response(V250, frequencies_hz=f_hi, outputs=outs[:1]).frdata
    assert np.max(np.abs(coarse - exact)) > 0.1 * np.max(np.abs(exact))


def test_delay_free_state_space_matches_frd_per_wheelset(lat):
    outs = ["car3.floor_y", "truck2.ws1.y_rel", "truck2.y_acc"]
    sys = lat.state_space(V250, delay="none", outputs=outs, forces=False)
    f = np.array([0.3, 1.2, 4.0])
    H = sys.frequency_response(2 * np.pi * f).complex
    track = lat.track_inputs()
    # drive every wheelset with the exact delayed alignment: the sum equals the FRD
    ph = np.exp(-1j * np.outer(track.positions / V250, 2 * np.pi * f))
    n_ws = track.n_wheelsets
    summed = np.einsum("okf,kf->of", H[:, :n_ws], ph)
    ex = lat.frequency_response(V250, frequencies_hz=f, outputs=outs,
                                inputs="track_alignment").frdata[:, 0]
    np.testing.assert_allclose(summed, ex, rtol=1e-8, atol=1e-12 * np.abs(ex).max())


def test_improper_outputs_need_a_prefilter(lat):
    with pytest.raises(ValueError, match="improper"):
        lat.state_space(V250, delay="pade", outputs=["truck3.ws1.y_acc"])
    with pytest.raises(ValueError, match="improper"):
        lat.state_space(V250, delay="none", outputs=["truck3.ws1.creep_y"])
    # a strictly proper (second-order) prefilter on both signals makes them proper
    w0 = 2 * np.pi * 2.0
    filt = control.ss([[0, 1], [-w0**2, -w0]], [[0], [1]], [[w0**2, 0], [0.01 * w0**2, 0]],
                      [[0], [0]], inputs=["w"], outputs=["track_alignment", "track_crosslevel"])
    outs = ["truck3.ws1.y_acc", "truck3.ws1.creep_y", "truck3.ws1.y_rel_acc"]
    sys = lat.state_space(V250, delay="pade", order=6, outputs=outs, prefilter=filt)
    f = np.array([0.5, 1.5])
    ex = lat.frequency_response(V250, frequencies_hz=f, outputs=outs).frdata  # (out, 2 inputs, f)
    g = filt(2j * np.pi * f)  # (2, 1, f)
    ref = ex[:, 0] * g[0, 0] + ex[:, 1] * g[1, 0]
    np.testing.assert_allclose(sys.frequency_response(2 * np.pi * f).complex[:, 0], ref,
                               rtol=1e-3)


# ---------------------------------------------------------------------- symmetry
def test_mirror_and_translation_symmetry(lat):
    """Identical inner trucks see the track through identical (shifted) columns, and a
    left-mirrored track (-y) mirrors the whole time response."""
    track = lat.track_inputs()
    i3, i4 = lat.dof_index("truck3.ws1.y"), lat.dof_index("truck4.ws1.y")
    for X in (track.E, track.D1, track.D2):
        for sig in track.signals:
            c3 = track.columns(sig).start + 4  # truck3 ws1 is the 5th wheelset
            np.testing.assert_array_equal(X[i3:i3 + 7, c3], X[i4:i4 + 7, c3 + 2])
    t = np.linspace(0, 2.0, 401)
    bump = DiscreteIrregularity("cosine-bump", 0.005, 10.0, 5.0)
    dip = DiscreteIrregularity("cosine-bump", -0.005, 10.0, 5.0)
    outs = ["car1.floor_y_acc", "truck1.ws1.y_rel", "truck1.ws1.creep_y"]
    up = discrete_response(lat, V250, bump, t, outs, signal="track_alignment")
    down = discrete_response(lat, V250, dip, t, outs, signal="track_alignment")
    np.testing.assert_allclose(up.y, -down.y, atol=1e-12 * np.abs(up.y).max())
    assert np.abs(up["truck1.ws1.y_rel"]).max() > 1e-4  # the bump is felt


# ---------------------------------------------------------------------- approaching hunting
def test_response_grows_towards_the_critical_speed(lat, baseline_critical):
    vc = baseline_critical.speed
    f = np.linspace(1.2, 1.8, 601)
    peaks = []
    for fac in (0.8, 0.99):
        H = lat.frequency_response(fac * vc, frequencies_hz=f, outputs=["truck10.y"],
                                   inputs="track_alignment")
        peaks.append((np.abs(H.frdata[0, 0]).max(), f[np.abs(H.frdata[0, 0]).argmax()]))
    assert peaks[1][0] > 10 * peaks[0][0]
    assert peaks[1][1] == pytest.approx(baseline_critical.frequency_hz, abs=0.05)


# ---------------------------------------------------------------------- hand derivation
def test_track_matrices_against_hand_derivation():
    """One wheelset of a one-car consist: D, E columns from the creep and gravity terms."""
    m = articss.lateral_model(articss.articulated(1))
    v = m.consist.trucks[0].values
    f11, f12, f22, f33 = v["f11"], v["f12"], v["f22"], v["f33"]
    a, r0, lam, dlt, gam, w = (v[k] for k in ("a", "r0", "conicity", "delta", "gamma",
                                                "w_app"))
    kpz_b2 = 2 * v["k_pz"] * v["b"] ** 2
    cpz_b2 = 2 * v["c_pz"] * v["b"] ** 2
    tr = m.track_inputs()
    iy, ip = m.dof_index("truck1.ws1.y"), m.dof_index("truck1.ws1.yaw")
    ir = m.dof_index("truck1.roll")
    ya, cl = _columns(m, "ws1.y_track"), _columns(m, "ws1.crosslevel")
    g = gam / a
    k_long = 2 * a * f33 * lam / r0
    # Alignment: the geometric terms see y_w - y_t.
    assert tr.E[iy, ya] == pytest.approx(-2 * f12 * dlt / (a * r0) + w * (dlt + gam) / a
                                         + kpz_b2 * g * g)
    assert tr.E[ip, ya] == pytest.approx(k_long - 2 * f22 * dlt / (a * r0))
    assert tr.E[ir, ya] == pytest.approx(-kpz_b2 * g)
    assert tr.D1[iy, ya] == pytest.approx(2 * f11 * r0 * g)  # r0 Gamma/a roll velocity
    assert tr.D1[ip, ya] == pytest.approx(-2 * f12 * r0 * g)
    assert tr.D2[ip, ya] == pytest.approx(v["i_wy"] / r0 * g)  # gyroscopic, relative roll
    assert tr.D[iy, ya] == pytest.approx(cpz_b2 * g * g)
    # Cross-level c: roll phi_w = Gamma/a (y_w - y_t + r0 c) + c; weight W c down the slope.
    s = 1 + g * r0  # d(phi_w)/dc
    assert tr.E[iy, cl] == pytest.approx(2 * f12 * dlt / a - w * (dlt * r0 / a + s)
                                         - kpz_b2 * g * s)
    assert tr.E[ip, cl] == pytest.approx(-(k_long - 2 * f22 * dlt / (a * r0)) * r0)
    assert tr.E[ir, cl] == pytest.approx(kpz_b2 * s)
    assert tr.D1[iy, cl] == pytest.approx(-2 * f11 * r0 * s)
    assert tr.D2[ip, cl] == pytest.approx(-v["i_wy"] / r0 * s)
    # Nothing else of the truck or car sees the track directly.
    others = [i for i in range(m.n_dof) if i not in (iy, ip, ir)]
    assert not np.any(tr.E[others, ya]) and not np.any(tr.D1[others, ya])
    # The whole-model identity: a uniform alignment shift (rigid translation) is an
    # equilibrium, i.e. sum over wheelsets of E == K @ (rigid lateral translation).
    rigid = np.zeros(m.n_dof)
    for lab in m.dof_labels:
        if lab.endswith(".y"):
            rigid[m.dof_index(lab)] = 1.0
    np.testing.assert_allclose(tr.E[:, tr.columns("track_alignment")].sum(axis=1), m.K @ rigid,
                               atol=1e-6 * np.abs(m.K).max())


def test_report_option_drops_the_roll_reaction():
    m = articss.lateral_model(articss.articulated(1), wheelset_roll="report")
    tr = m.track_inputs()
    iy, ir = m.dof_index("truck1.ws1.y"), m.dof_index("truck1.roll")
    v = m.consist.trucks[0].values
    ya = _columns(m, "ws1.y_track")
    g = v["gamma"] / v["a"]
    assert tr.E[iy, ya] == pytest.approx(-2 * v["f12"] * v["delta"] / (v["a"] * v["r0"])
                                         + v["w_app"] * (v["delta"] + v["gamma"]) / v["a"])
    assert tr.E[ir, ya] == pytest.approx(-2 * v["k_pz"] * v["b"] ** 2 * g)


# ---------------------------------------------------------------------- output definitions
def test_output_definitions(lat):
    f = np.array([0.4, 1.3, 3.0])
    jw = 2j * np.pi * f
    outs = ["truck4.ws1.y", "truck4.ws1.y_rel", "truck4.lateral_stroke",
            "truck4.lateral_damper_force", "truck4.lateral_force", "joint4.lateral_force",
            "truck4.yaw_rear", "truck4.yaw_rear_damper", "truck4.ws1.creep_y",
            "truck4.ws1.rail_y", "car3.floor_y", "car3.y", "car3.roll", "car3.floor_front_y",
            "joint3.y", "car3.floor_y_acc"]
    H = lat.frequency_response(V250, frequencies_hz=f, outputs=outs,
                               inputs="track_alignment").frdata[:, 0]
    h = dict(zip(outs, H, strict=True))
    tau = lat.track_inputs().positions[6] / V250  # truck4 ws1 is the 7th wheelset
    np.testing.assert_allclose(h["truck4.ws1.y_rel"], h["truck4.ws1.y"] - np.exp(-jw * tau))
    v = lat.consist.trucks[3].values
    np.testing.assert_allclose(h["truck4.lateral_damper_force"],
                               v["c_sy"] * jw * h["truck4.lateral_stroke"])
    np.testing.assert_allclose(h["truck4.lateral_force"],
                               (v["k_sy"] + v["c_sy"] * jw) * h["truck4.lateral_stroke"])
    np.testing.assert_allclose(h["joint4.lateral_force"], h["truck4.lateral_force"])
    np.testing.assert_allclose(h["truck4.yaw_rear_damper"],
                               v["c_jtm"] * jw * h["truck4.yaw_rear"])
    hf = lat.consist.cars[2].values["h_floor"]
    np.testing.assert_allclose(h["car3.floor_y"], h["car3.y"] - hf * h["car3.roll"])
    np.testing.assert_allclose(h["car3.floor_front_y"], h["joint3.y"] - hf * h["car3.roll"],
                               rtol=1e-9)
    np.testing.assert_allclose(h["car3.floor_y_acc"], jw**2 * h["car3.floor_y"], rtol=1e-9)
    # creep force is the rail force minus the normal-force resultant (a gravitational term)
    assert np.all(np.abs(h["truck4.ws1.rail_y"] - h["truck4.ws1.creep_y"]) > 0)
    assert lat.outputs.unit("car3.floor_y_acc") == "m/s^2"
    assert lat.outputs.unit("truck4.ws1.creep_y") == "N"


def test_crosslevel_conversion_and_psd(lat):
    a = lat.consist.trucks[0].values["a"]
    assert lat.crosslevel_per_height == pytest.approx(1 / (2 * a))
    spec = track_spectrum("seed5")
    f = np.linspace(0.2, 5.0, 50)
    r = response_psd(lat, V250, spec, f, ["car5.floor_y_acc"], signal="track_alignment")
    frd = lat.frequency_response(V250, frequencies_hz=f, outputs=["car5.floor_y_acc"],
                                 inputs="track_alignment")
    np.testing.assert_allclose(r.psd[0], np.abs(frd.frdata[0, 0])**2 * spec.temporal_hz(f, V250))
    with pytest.raises(ValueError, match="signal"):
        response_psd(lat, V250, spec, f, ["car5.floor_y_acc"], signal="z_track")
    rms = h2_rms(lat, V250, spec, ["car5.floor_y_acc"], signal="track_alignment")
    assert 0 < rms["car5.floor_y_acc"] < np.inf


# ---------------------------------------------------------------------- vertical unchanged
def test_vertical_frf_solvers_still_agree():
    vm = vertical_model(articss.articulated(10))
    f = np.linspace(0.1, 30, 120)
    outs = ["car6.z_acc", "car2.pitch", "truck3.z"]
    frds = [vm.frequency_response(300 / 3.6, frequencies_hz=f, outputs=outs, method=m).frdata
            for m in ("modal", "direct", "sparse")]
    scale = np.abs(frds[1]).max(axis=2, keepdims=True)
    assert np.max(np.abs(frds[0] - frds[1]) / scale) < 1e-9
    assert np.max(np.abs(frds[2] - frds[1]) / scale) < 1e-9
    sys = vm.state_space(300 / 3.6, delay="pade", order=6, outputs=["car6.z"])
    band = f"{sys.pade_band.band_hz:.3g}".replace(".", "p")
    assert list(sys.input_labels) == ["z_track"]
    assert sys.name == f"vertical_pade6_band{band}hz_300kmh"
    assert vm.track_inputs().signals == ("z_track",)


def test_actuator_plant_force_outputs(lat):
    """The stability plant with named force outputs equals the FRD from the yaw actuator."""
    outs = ["truck4.yaw_front_damper", "truck4.lateral_force", "car3.floor_y_acc"]
    sys = lat.state_space(V250, outs)
    f = np.array([0.5, 2.0])
    j = list(sys.input_labels).index("truck4_yaw_actuator")
    H = sys.frequency_response(2 * np.pi * f).complex[:, j]
    ex = lat.frequency_response(V250, frequencies_hz=f, outputs=outs,
                                inputs="truck4.yaw_actuator").frdata[:, 0]
    np.testing.assert_allclose(H, ex, rtol=1e-8)


def test_lateral_solvers_agree(lat):
    f = np.linspace(0.1, 12.0, 30)
    outs = ["car5.floor_y_acc", "truck3.ws1.y_rel", "truck3.ws1.creep_y", "truck6.lateral_force"]
    frds = [lat.frequency_response(V250, frequencies_hz=f, outputs=outs, method=m).frdata
            for m in ("modal", "direct", "sparse")]
    scale = np.abs(frds[1]).max(axis=2, keepdims=True)
    assert np.max(np.abs(frds[0] - frds[1]) / scale) < 1e-8
    assert np.max(np.abs(frds[2] - frds[1]) / scale) < 1e-8
