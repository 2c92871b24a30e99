"""The frequency-response solvers (articss.models.frequency) agree with each other on both
models."""

import numpy as np
import pytest

import articss


@pytest.mark.parametrize("n", [3, 12])
def test_banded_equals_direct_vertical(n):
    vm = articss.vertical_model(articss.articulated(n))
    f = np.linspace(0.1, 50, 120)
    outs = list(vm.outputs.base_names) + ["car1.z_acc", "joint2.z_vel"]
    ref = vm.frequency_response(300 / 3.6, frequencies_hz=f, outputs=outs, method="direct").frdata
    for method in ("banded", "sparse", "modal"):
        got = vm.frequency_response(300 / 3.6, frequencies_hz=f, outputs=outs, method=method).frdata
        assert np.abs(got - ref).max() <= 1e-10 * np.abs(ref).max(), method


def test_banded_equals_direct_lateral_track_and_forces():
    lat = articss.lateral_model(articss.articulated(4))
    f = np.linspace(0.1, 20, 60)
    outs = ["car2.floor_y", "truck2.y", "truck3.ws1.y_rel"]
    for inputs in (None, list(lat.force_inputs()[0][:2])):
        ref = lat.frequency_response(250 / 3.6, frequencies_hz=f, outputs=outs, inputs=inputs,
                                     method="direct").frdata
        got = lat.frequency_response(250 / 3.6, frequencies_hz=f, outputs=outs, inputs=inputs,
                                     method="banded").frdata
        assert np.abs(got - ref).max() <= 1e-10 * np.abs(ref).max()


def test_auto_uses_banded_above_the_modal_limit():
    from articss.models import base as model

    vm = articss.vertical_model(articss.articulated(130))  # 393 coordinates
    assert vm.n_dof > model._AUTO_MODAL_MAX_DOF
    f = np.array([0.5, 2.0, 10.0])
    a = vm.frequency_response(300 / 3.6, frequencies_hz=f, outputs=["car60.z"]).frdata
    b = vm.frequency_response(300 / 3.6, frequencies_hz=f, outputs=["car60.z"],
                              method="direct").frdata
    assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()


# ---------------------------------------------------------------------- loops on an FRD
def test_feedback_frd_closes_the_loop_on_exact_delays():
    import control as ct

    from articss.models.frequency import feedback_frd

    lat = articss.lateral_model(articss.articulated(3))
    V = 250 / 3.6
    K = ct.tf([-4e4], [1], inputs="truck2_yaw_vel", outputs="truck2_yaw_actuator", name="K")
    outs, ins = ["car2_floor_y_acc", "truck2_yaw_vel"], ["track_alignment",
                                                         "truck2_yaw_actuator"]
    G = lat.state_space(V, delay="pade", outputs=outs)
    w = 2 * np.pi * np.linspace(0.1, 0.9 * G.pade_band.band_hz, 60)
    with pytest.raises(TypeError, match="no state"):  # python-control 0.10.2 refuses an FRD
        ct.interconnect([lat.frequency_response(V, omega=w, outputs=outs, inputs=ins), K],
                        inputs=["track_alignment"], outputs=["car2_floor_y_acc"])
    loop = ct.interconnect([G, K], inputs=["track_alignment"],
                           outputs=["car2_floor_y_acc", "truck2_yaw_actuator"],
                           check_unused=False)
    H_ss = ct.frequency_response(loop, w).complex
    pade = lat.frequency_response(V, omega=w, outputs=outs, inputs=ins, delay="pade")
    cl = feedback_frd(pade, K, outputs=["car2_floor_y_acc", "truck2_yaw_actuator"])
    assert cl.input_labels == ["track_alignment"]
    assert cl.output_labels == ["car2_floor_y_acc", "truck2_yaw_actuator"]
    # the same algebra as interconnect on the Padé export: round-off
    np.testing.assert_allclose(cl.complex, H_ss, rtol=1e-7, atol=1e-9 * np.abs(H_ss).max())
    # exact delays, inside the band: the Padé loop within its phase tolerance
    exact = feedback_frd(lat.frequency_response(V, omega=w, outputs=outs, inputs=ins), K,
                         outputs=["car2_floor_y_acc", "truck2_yaw_actuator"])
    rel = np.abs(exact.complex - H_ss).max(axis=-1) / np.abs(H_ss).max(axis=-1)
    assert rel.max() < 0.01
    open_loop = lat.frequency_response(V, omega=w, outputs=outs[:1], inputs=ins[:1]).complex
    assert np.abs(exact.complex[0] - open_loop).max() > 0.05 * np.abs(open_loop).max()
    # a controller as an FRD on the same grid, and the refusals
    Kf = ct.frequency_response(K, w)
    np.testing.assert_allclose(feedback_frd(pade, Kf).complex[0], cl.complex[0], rtol=1e-12)
    with pytest.raises(ValueError, match="frequencies"):
        feedback_frd(pade, ct.frequency_response(K, w[:10]))
    with pytest.raises(ValueError, match="not plant outputs"):
        feedback_frd(pade, ct.tf([1], [1], inputs="car9_y", outputs="truck2_yaw_actuator"))
    with pytest.raises(ValueError, match="must be plant inputs"):
        feedback_frd(pade, K, inputs=["w"])
