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
    H = d.frequency_response(w).frdata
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


def _same_poles(p, q):
    p, q = np.asarray(p), np.asarray(q)
    assert p.size == q.size
    gap = max(np.min(np.abs(q - x)) for x in p)
    return gap <= 1e-7 * np.abs(q).max()


@pytest.mark.parametrize("kind", ["lateral", "vertical"])
def test_descriptor_is_a_python_control_lti(kind):
    c = articss.articulated(3)
    m = articss.lateral_model(c) if kind == "lateral" else articss.vertical_model(c)
    V = 250 / 3.6
    out = ["car2.floor_y_acc", "truck2.y_vel"] if kind == "lateral" else ["car2.z_acc",
                                                                          "joint2.z_vel"]
    d = m.descriptor(V, outputs=out)
    ss = d.to_statespace()
    assert isinstance(d, control.LTI) and not isinstance(d, control.StateSpace)
    w = 2 * np.pi * np.array([0.3, 1.2, 5.0])
    frd = control.frequency_response(d, w)  # python-control's own call
    assert isinstance(frd, control.FrequencyResponseData)
    assert frd.output_labels == list(ss.output_labels) and frd.input_labels == list(
        ss.input_labels)
    ref = control.frequency_response(ss, w).frdata
    np.testing.assert_allclose(frd.frdata, ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())
    # generalised eigenvalues of (A, E): the eigenvalues of the state space, no M^-1
    assert _same_poles(d.poles(), ss.poles()) and d.poles().size == ss.nstates
    disp = m.descriptor(V, outputs=[out[0].replace("_acc", "")])  # a displacement: finite
    ref_dc = disp.to_statespace().dcgain()
    assert np.abs(ref_dc).max() > 0
    np.testing.assert_allclose(disp.dcgain(), ref_dc, rtol=1e-7,
                               atol=1e-9 * np.abs(ref_dc).max())
    siso = m.descriptor(V, outputs=out[:1], inputs=[m.force_inputs()[0][1]])
    assert (siso.ninputs, siso.noutputs) == (1, 1)
    assert np.isscalar(siso(1j * w[0])) or np.ndim(siso(1j * w[0])) == 0
    # python-control's default range (from poles() and zeros()); control 0.10.2's bode_plot
    # turns only StateSpace and TransferFunction systems into data, so it takes the FRD
    cplt = control.bode_plot(control.frequency_response(siso))
    assert isinstance(cplt, control.ControlPlot)
    import matplotlib.pyplot as plt

    plt.close("all")
    # the former array return, for one release
    with pytest.warns(FutureWarning, match="frdata"):
        H = d.frequency_response(w)[:, :, 0]
    np.testing.assert_allclose(H, ref[:, :, 0], rtol=1e-8, atol=1e-10 * np.abs(ref).max())


@pytest.mark.parametrize("delay", ["none", "pade"])
def test_descriptor_with_track_inputs_equals_the_track_export(delay):
    lat = articss.lateral_model(articss.articulated(3))
    V = 250 / 3.6
    out = ["car2.floor_y_acc", "car2.floor_y", "truck2.y"]
    d = lat.descriptor(V, outputs=out, delay=delay)
    G = lat.state_space(V, outputs=out, delay=delay)
    assert list(d.input_labels) == list(G.input_labels)
    n = lat.n_dof
    # velocities are algebraic states named as velocities; p = M q' - D u is dynamic
    assert "truck1_ws1_y_dot" in d.state_labels and "truck1_ws1_y_mom" in d.state_labels
    assert not np.any(d.E[d.n_dynamic:]) and d.n_dynamic == G.nstates
    s = d.to_statespace()
    assert list(s.state_labels) == list(G.state_labels)
    for X in "ABCD":
        ref = np.asarray(getattr(G, X))
        np.testing.assert_allclose(np.asarray(getattr(s, X)), ref, rtol=1e-9,
                                   atol=1e-12 * max(1.0, np.abs(ref).max()))
    w = 2 * np.pi * np.array([0.4, 2.0])
    np.testing.assert_allclose(control.frequency_response(d, w).frdata,
                               control.frequency_response(G, w).frdata, rtol=1e-8, atol=1e-12)
    if delay == "none":  # (the Padé blocks' poles repeat gap by gap: too sensitive to compare)
        assert _same_poles(d.poles(), G.poles())
    if delay == "pade":
        assert d.pade_band == G.pade_band
    one = lat.descriptor(V, outputs=out[:1], delay=delay, inputs=[G.input_labels[0]])
    assert one.input_labels == [G.input_labels[0]] and one.ninputs == 1
    with pytest.raises(ValueError, match="improper"):
        lat.descriptor(V, outputs=["truck2.ws1.y_acc"], delay=delay)
    with pytest.raises(ValueError, match="unknown input"):
        lat.descriptor(V, inputs=["nonsense"], delay=delay)
    assert 2 * n + (0 if delay == "none" else len(G.state_labels) - 2 * n) == d.n_dynamic
