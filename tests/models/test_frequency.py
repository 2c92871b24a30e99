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
