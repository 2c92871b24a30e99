"""The descriptor export (articss.models.descriptor): no inverse of M, equal to the state space."""

import control
import numpy as np
import pytest

import articss


@pytest.mark.parametrize("kind", ["lateral", "vertical"])
def test_descriptor_frequency_response_equals_state_space(kind):
    c = articss.articulated(3)
    m = articss.lateral_model(c) if kind == "lateral" else articss.vertical_model(c)
    V = 250 / 3.6
    out = ["car2.floor_y", "car2.floor_y_acc", "truck2.y_vel"] if kind == "lateral" else [
        "car2.z", "car2.z_acc", "joint2.z_vel"]
    d = m.descriptor(V, outputs=out)
    assert d.E.shape == (3 * m.n_dof,) * 2  # accelerations as algebraic states
    np.testing.assert_array_equal(d.E[m.n_dof:2 * m.n_dof, m.n_dof:2 * m.n_dof], m.M)
    assert not np.any(d.E[2 * m.n_dof:])  # the algebraic block
    w = 2 * np.pi * np.array([0.3, 1.2, 5.0])
    H = d.frequency_response(w)
    ss = d.to_statespace()
    assert isinstance(ss, control.StateSpace) and list(ss.output_labels) == list(d.outputs)
    for k, wk in enumerate(w):
        ref = ss(1j * wk, squeeze=False)
        np.testing.assert_allclose(H[:, :, k], ref, rtol=1e-10, atol=1e-10 * np.abs(ref).max())
    # and the force-input frequency response of the model itself
    frd = m.frequency_response(V, omega=w, outputs=out,
                               inputs=list(m.force_inputs()[0]))
    np.testing.assert_allclose(H, frd.frdata, rtol=1e-8, atol=1e-10 * np.abs(H).max())


def test_descriptor_of_the_states_is_the_state_space():
    m = articss.lateral_model(articss.articulated(2))
    V = 300 / 3.6
    d = m.descriptor(V)
    ss = m.state_space(V)
    s = d.to_statespace()
    np.testing.assert_allclose(np.asarray(s.A), np.asarray(ss.A), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(np.asarray(s.B), np.asarray(ss.B), rtol=1e-9, atol=1e-12)
    assert list(s.state_labels) == list(ss.state_labels)
