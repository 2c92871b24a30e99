"""One signal-naming rule for every exported system (articss.signals), Padé safety
(articss.models.track_input) and the keyword forms of state_space / frequency_response."""

from __future__ import annotations

import warnings

import control
import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.models import feedback as closedloop
from articss.models import track_input as plant
from articss.models.base import SecondOrderModel
from articss.models.delays import pade_frequency_response
from articss.signals import resolve_label, signal_name, signal_names, state_names

V = 250 * KMH


@pytest.fixture(scope="module")
def models():
    c = articss.articulated(3)
    lat = articss.lateral_model(c)
    K = np.zeros((len(lat.input_names), 2 * lat.n_dof))
    K[0, lat.dof_index("truck1.yaw") + lat.n_dof] = 1e4
    hand = SecondOrderModel(("a.y", "b.y"), np.eye(2), np.diag([1.0, 2.0]), np.diag([0.1, 0.2]),
                            input_names=("a.force",), B=np.array([[1.0], [0.0]]))
    mixed = articss.lateral_model(articss.mixed(["conventional", 2, "conventional"]))
    return {"lateral": lat, "vertical": articss.vertical_model(c),
            "closed_loop": closedloop.closed_loop(lat, K), "hand_made": hand, "mixed": mixed}


def _exports(models):
    lat, vm = models["lateral"], models["vertical"]
    filt = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs="w",
                      outputs="z_track", states="filter.x")
    return {
        "lateral": lat.state_space(V),
        "lateral_pade": lat.state_space(V, delay="pade", order=2, outputs=["car2.floor_y_acc"]),
        "lateral_none": lat.state_space(V, delay="none", outputs=["truck1.ws1.y_rel"]),
        "mixed": models["mixed"].state_space(V),
        "vertical_none": vm.state_space(delay="none"),
        "vertical_pade": vm.state_space(V, delay="pade", order=2, prefilter=filt,
                                        outputs=["truck2.z_acc", "car1.z"], forces=True),
        "closed_loop": models["closed_loop"].state_space(V),
        "hand_made": models["hand_made"].state_space(outputs=["a.y_acc"]),
        "descriptor": lat.descriptor(V, outputs=["car2.floor_y_acc"]).to_statespace(),
    }


def test_every_export_follows_the_rule(models):
    for what, sys in _exports(models).items():
        for kind in ("state", "input", "output"):
            names = list(getattr(sys, f"{kind}_labels"))
            assert all(n.isidentifier() for n in names), (what, kind, names[:5])
            assert len(set(names)) == len(names), (what, kind)
        assert sys.name.isidentifier(), sys.name
    assert "filter_x" in _exports(models)["vertical_pade"].state_labels  # a prefilter's too


@pytest.mark.parametrize("kind", ["lateral", "vertical", "closed_loop", "hand_made", "mixed"])
def test_state_names_are_the_labels_in_signal_form(models, kind):
    m = models[kind]
    sys = m.state_space(V, delay="none") if kind == "vertical" else m.state_space(V)
    n = m.n_dof
    states = list(sys.state_labels)[-2 * n:]
    # a track export's second state is the velocity where the track's velocity term does not
    # reach the coordinate, and q' - M^-1 D u, named for it, where it does (the trucks)
    velocity = ["_dot_less_track" if kind == "vertical" and s.startswith("truck") else "_dot"
                for s in m.dof_labels]
    assert states == [s.replace(".", "_") for s in m.dof_labels] \
        + [s.replace(".", "_") + v for s, v in zip(m.dof_labels, velocity, strict=True)]
    d = m.descriptor(V, outputs=[m.dof_labels[0] + "_acc"])
    assert list(d.states) == state_names(m.dof_labels, 2)


def test_rule_functions():
    assert signal_name("truck1.ws1.y") == "truck1_ws1_y" == signal_name("truck1_ws1_y")
    assert state_names(["a.y"]) == ["a_y", "a_y_dot"]
    with pytest.raises(ValueError, match="not distinct"):
        signal_names(["a.b", "a_b"])
    labels = ("truck1.ws1.y", "truck1.yaw")
    assert resolve_label("truck1_ws1_y", labels) == resolve_label("truck1.ws1.y", labels)
    with pytest.raises(ValueError, match="close"):
        resolve_label("truck1_ws1_x", labels)


def test_index_by_names_equals_index_by_position(models):
    lat = models["lateral"]
    sys = lat.state_space(V, delay="pade", order=2, outputs=["car2.floor_y_acc", "truck1.y"])
    sub = sys["car2_floor_y_acc", "track_alignment"]
    i, j = list(sys.output_labels).index("car2_floor_y_acc"), 0
    # the same (jw I - A)^-1 solved for one input column or for all of them: equal up to the
    # rounding of a solve with cond(jw I - A) ~ 1e6..1e8, hence 1e-9 rather than eps
    for w in (1.0, 7.0):
        assert complex(sub(1j * w)) == pytest.approx(complex(sys(1j * w)[i, j]), rel=1e-9)
    sub2 = sys[["truck1_y"], ["truck2_yaw_actuator", "track_crosslevel"]]
    assert list(sub2.input_labels) == ["truck2_yaw_actuator", "track_crosslevel"]


def test_interconnect_by_signal_names(models):
    # negative yaw-rate feedback u = -k r on truck 1, by names, against A - B k e_r
    lat = models["lateral"]
    P = lat.state_space(V)
    k = 3e4
    Kc = control.tf([k], [1], inputs="truck1_yaw_dot", outputs="u1", name="yaw_rate_gain")
    cl = control.interconnect(
        [P, Kc], connections=[["lateral_250kmh.truck1_yaw_actuator", "-yaw_rate_gain.u1"],
                              ["yaw_rate_gain.truck1_yaw_dot", "lateral_250kmh.truck1_yaw_dot"]],
        inplist=["lateral_250kmh.truck2_yaw_actuator"], outlist=["lateral_250kmh.truck1_yaw"],
        name="loop", check_unused=False)
    names = list(cl.state_labels)
    assert "lateral_250kmh_truck1_ws1_y" in names and "lateral_250kmh_truck1_yaw_dot" in names
    r = list(P.state_labels).index("truck1_yaw_dot")
    u = list(P.input_labels).index("truck1_yaw_actuator")
    A_ref = np.asarray(P.A) - k * np.outer(np.asarray(P.B)[:, u], np.eye(P.nstates)[r])
    np.testing.assert_allclose(np.asarray(cl.A)[:P.nstates, :P.nstates], A_ref, rtol=1e-12,
                               atol=1e-9 * np.abs(A_ref).max())
    # and the same by automatic name matching of interconnect
    Kn = control.tf([-k], [1], inputs="truck1_yaw_dot", outputs="truck1_yaw_actuator",
                    name="k")
    auto = control.interconnect([P, Kn], inputs=["truck2_yaw_actuator"], outputs=["truck1_yaw"],
                                check_unused=False)
    np.testing.assert_allclose(np.asarray(auto.A)[:P.nstates, :P.nstates], A_ref, rtol=1e-12,
                               atol=1e-9 * np.abs(A_ref).max())


def test_dotted_labels_still_accepted(models):
    lat = models["lateral"]
    assert lat.dof_index("truck2.ws1.yaw") == lat.dof_index("truck2_ws1_yaw")
    f = [0.5, 2.0]
    a = lat.frequency_response(V, frequencies_hz=f, outputs=["car2.floor_y_acc"],
                               inputs=["truck2.yaw_actuator"])
    b = lat.frequency_response(V, frequencies_hz=f, outputs=["car2_floor_y_acc"],
                               inputs=["truck2_yaw_actuator"])
    np.testing.assert_array_equal(a.frdata, b.frdata)
    s1 = lat.state_space(V, outputs=["truck1.ws1.y", "car2.floor_y_acc"])
    s2 = lat.state_space(V, outputs=["truck1_ws1_y", "car2_floor_y_acc"])
    np.testing.assert_array_equal(s1.C, s2.C)
    assert list(s1.output_labels) == ["truck1_ws1_y", "car2_floor_y_acc"]


# ---------------------------------------------------------------------- Padé safety
def _phase_error(tau, order, w):
    num, den = control.pade(tau, order)  # python-control's polynomial form, independent
    P = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    return np.abs(np.angle(P * np.exp(1j * w * tau)))


@pytest.mark.parametrize("tau, f_max", [(0.2292, 6.0), (0.0344, 40.0), (0.1, 15.0)])
def test_pade_order_is_the_smallest_covering_order(tau, f_max):
    m = plant.pade_order(tau, f_max, phase_tol=0.1)
    w = 2 * np.pi * np.linspace(0.01, f_max, 400)
    assert _phase_error(tau, m, w).max() < 0.1
    if m > 1:
        assert _phase_error(tau, m - 1, w).max() > 0.1
    band = plant.pade_band_hz(tau, m, 0.1)
    assert band >= f_max
    wb = 2 * np.pi * band
    assert _phase_error(tau, m, np.array([0.99 * wb]))[0] <= 0.1 + 1e-3
    assert _phase_error(tau, m, np.array([1.02 * wb]))[0] > 0.1


def test_pade_export_carries_its_band(models):
    vm = models["vertical"]
    sys = vm.state_space(V, delay="pade", order=6, outputs=["car2.z"])
    band = sys.pade_band
    gaps = np.diff(vm.track_inputs().positions) / V
    assert band.order == 6 and band.longest_delay_s == pytest.approx(gaps.max())
    assert band.gap_band_hz == pytest.approx(plant.pade_band_hz(gaps.max(), 6))
    # the gap band is where the longest block's phase error reaches the tolerance
    wb = 2 * np.pi * band.gap_band_hz
    err = np.abs(np.angle(pade_frequency_response(gaps.max(), 6, [0.98 * wb, 1.03 * wb])
                          * np.exp(1j * np.array([0.98, 1.03]) * wb * gaps.max())))
    assert err[0] < 0.1 < err[1]
    # the export's band is where the rear wheelset's accumulated error (every gap's block,
    # python-control's polynomial Padé form: independent) reaches it (issue 25)
    assert band.band_hz < band.gap_band_hz
    acc = sum(_phase_error(g, 6, 2 * np.pi * band.band_hz * np.array([0.99, 1.0, 1.01]))
              for g in gaps)
    assert acc[0] < 0.1 < acc[2] and acc[1] == pytest.approx(0.1, abs=1e-3)
    assert "pade6_band" in sys.name and f"{band.band_hz:.3g}".replace(".", "p") in sys.name
    auto = vm.state_space(V, delay="pade", band_hz=20.0, outputs=["car2.z"])
    assert auto.pade_band.band_hz >= 20.0 and auto.pade_band.order == plant.export_pade_order(
        gaps, 20.0)
    assert auto.pade_band.order >= plant.pade_order(gaps.max(), 20.0)
    assert vm.state_space(V, delay="pade", outputs=["car2.z"]).pade_band.order == \
        plant.DEFAULT_PADE_ORDER


def test_pade_band_warnings(models):
    vm = models["vertical"]
    with pytest.warns(plant.PadeBandWarning, match="covers only"):
        sys = vm.state_space(V, delay="pade", order=4, band_hz=20.0, outputs=["car2.z"])
    with pytest.warns(plant.PadeBandWarning):
        assert not plant.check_pade_band(sys, 25.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert plant.check_pade_band(sys, 0.5 * sys.pade_band.band_hz)
        assert plant.check_pade_band(vm.state_space(delay="none"), 100.0)  # no Padé: passes


@pytest.mark.slow
def test_default_order_time_domain_error():
    # The default order against the exact-delay simulation on a 10 m cosine dip at 300 km/h:
    # the peak error of car 6's acceleration is below 5 % at the default order (3.2 % measured,
    # docs/vertical.md), and order 6 (the former default) is far off (80 % measured).
    from articss.ride.response import discrete_response
    from articss.ride.track import DiscreteIrregularity

    vm = articss.vertical_model(articss.articulated(10))
    v = 300 * KMH
    t = np.arange(0.0, 7.0, 0.002)
    bump = DiscreteIrregularity("cosine-bump", 0.01, 10.0, start=5.0)
    exact = discrete_response(vm, v, bump, t, ["car6.z_acc"]).y[0]
    u = bump.profile(v * t)

    def peak_error(order):
        sys = vm.state_space(v, delay="pade", order=order, outputs=["car6.z_acc"])
        y = np.asarray(control.forced_response(sys, t, u).outputs).ravel()
        return np.max(np.abs(y - exact)) / np.max(np.abs(exact))

    assert peak_error(plant.DEFAULT_PADE_ORDER) < 0.05
    assert peak_error(6) > 0.3


# ---------------------------------------------------------------------- no silent arguments
def test_state_space_never_ignores_arguments(models):
    lat, vm = models["lateral"], models["vertical"]
    with pytest.warns(UserWarning, match="does not depend on speed"):
        vm.state_space(V)
    with pytest.raises(ValueError, match="delay='pade' only"):
        vm.state_space(delay="none", order=8)
    with pytest.raises(ValueError, match="track export only"):
        lat.state_space(V, order=8)
    with pytest.raises(ValueError, match="track export only"):
        lat.state_space(V, forces=False)
    filt = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], outputs="track_alignment")
    with pytest.raises(ValueError, match="track export only"):
        lat.state_space(V, prefilter=filt)


def test_old_positional_orders_keep_their_meaning(models):
    lat, vm = models["lateral"], models["vertical"]
    new = vm.state_space(V, ["car1.z"], delay="pade", order=3)
    with pytest.warns(FutureWarning, match="old meaning"):
        old = vm.state_space(V, "pade", 3, ["car1.z"])
    np.testing.assert_array_equal(old.A, new.A)
    assert old.output_labels == new.output_labels
    with pytest.warns(FutureWarning):
        old = lat.state_space(V, ["car2.floor_y"], "pade", 2)
    new = lat.state_space(V, ["car2.floor_y"], delay="pade", order=2)
    np.testing.assert_array_equal(old.A, new.A)
    with pytest.raises(TypeError, match="both"):
        lat.state_space(V, None, "pade", delay="pade")


def test_frequency_response_in_rad_per_s(models):
    vm = models["vertical"]
    f = np.array([0.4, 1.5, 6.0])
    by_hz = vm.frequency_response(V, frequencies_hz=f, outputs=["car2.z_acc"])
    by_w = vm.frequency_response(V, omega=2 * np.pi * f, outputs=["car2.z_acc"])
    np.testing.assert_array_equal(by_hz.frdata, by_w.frdata)
    np.testing.assert_allclose(by_w.omega, 2 * np.pi * f)
    # the former positional Hz form keeps its meaning, with a FutureWarning
    with pytest.warns(FutureWarning, match="frequencies_hz"):
        old = vm.frequency_response(V, f, ["car2.z_acc"])
    np.testing.assert_array_equal(old.frdata, by_hz.frdata)
    with pytest.raises(ValueError, match="exactly one"):
        vm.frequency_response(V, omega=f, frequencies_hz=f)
    with pytest.raises(ValueError, match="exactly one"):
        vm.frequency_response(V, outputs=["car2.z"])
    with pytest.raises(ValueError, match="omega"):
        vm.frequency_response(V, omega=[-1.0])


def test_mode_component_accepts_both_label_forms():
    import articss

    lat = articss.lateral_model(articss.articulated(2))
    mode = articss.modes(lat, 200 / 3.6)[0]
    assert mode.component("truck1_ws1_y") == mode.component("truck1.ws1.y")
    with pytest.raises(ValueError, match="unknown coordinate"):
        mode.component("truck1.ws9.y")


# ---------------------------------------------------------------------- results by signal name
def test_results_by_output_are_keyed_by_signal_name(models):
    from articss.design import lateral_ride_rms
    from articss.ride.response import discrete_response, h2_rms, rms
    from articss.ride.track import DiscreteIrregularity, track_spectrum
    from articss.signals import SignalDict

    lat, vm = models["lateral"], models["vertical"]
    spec = track_spectrum("erri-low", "vertical")
    outs = ["car1.z_acc", "car2.z_acc"]
    got = {
        "h2_rms": h2_rms(vm, V, spec, outs),
        "rms": rms(vm, V, spec, outs, n_points=501),
        "TimeResponse.rms": discrete_response(
            vm, V, DiscreteIrregularity("cosine-bump", 0.01, 10.0, start=5.0),
            np.arange(0.0, 2.0, 0.01), outs).rms(),
        "lateral_ride_rms": lateral_ride_rms(lat, V, outputs=["car1.floor_y_acc"]),
    }
    for what, res in got.items():
        assert isinstance(res, SignalDict), what
        assert all(k.isidentifier() and "." not in k for k in res), (what, list(res))
    assert list(got["h2_rms"]) == ["car1_z_acc", "car2_z_acc"]
    # the exported system names its outputs the same way: results index it directly
    G = vm.state_space(V, delay="pade", outputs=outs)
    assert set(got["h2_rms"]) == set(G.output_labels)
    # the former dotted keys read for one release
    with pytest.warns(FutureWarning, match="signal name"):
        assert got["h2_rms"]["car1.z_acc"] == got["h2_rms"]["car1_z_acc"]
    with pytest.warns(FutureWarning):
        assert "car2.z_acc" in got["rms"]
    with pytest.warns(FutureWarning):
        assert got["lateral_ride_rms"].get("car1.floor_y_acc") > 0
    assert got["rms"].get("car9_z_acc") is None and "car9.z_acc" not in got["rms"]
    with pytest.raises(KeyError):
        got["rms"]["car9.z_acc"]


def test_shaping_filters_connect_to_the_consist_by_name(models):
    from articss.ride import norms
    from articss.ride.track import track_spectrum

    lat = models["lateral"]
    align = track_spectrum("erri-low", "alignment")
    import dataclasses

    cross = dataclasses.replace(track_spectrum("erri-low", "crosslevel"), quantity="angle")
    filt = align.shaping_filter(V)
    assert filt.output_labels == ["track_alignment"]
    assert cross.shaping_filter(V).output_labels == ["track_crosslevel"]
    assert align.shaping_filter(V, derivatives=2).output_labels == [
        "track_alignment", "track_alignment_vel", "track_alignment_acc"]
    cons = lat.state_space(V, delay="pade", order=6, outputs=["car2_floor_y_acc"],
                           forces=False)
    # python-control connects the filter's output to the consist's input of the same name
    chain = control.interconnect([filt, cons], inputs=["w"], outputs=["car2_floor_y_acc"],
                                 check_unused=False)
    built = lat.state_space(V, delay="pade", order=6, outputs=["car2_floor_y_acc"],
                            prefilter=filt, forces=False)
    assert norms.h2_norm(chain) == pytest.approx(norms.h2_norm(built), rel=1e-8)
