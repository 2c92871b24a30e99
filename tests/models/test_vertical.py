"""Tests of the vertical model (articss.models.vertical): assembly, exports, modes, dropouts."""

import inspect

import control
import matplotlib
import numpy as np
import pytest

import articss
from articss.models import delays, vertical
from articss.models.vertical import VerticalModel, vertical_model
from articss.plotting import ride as plotting_ride
from articss.plotting import stability as plotting_stability
from articss.ride.dropouts import detected_dropouts, dropout_frequencies, find_dropouts
from articss.ride.track import track_spectrum

matplotlib.use("Agg")

V300 = 300 / 3.6


@pytest.fixture(scope="module")
def model10():
    return vertical_model(articss.articulated(10))


# ------------------------------------------------------------------ structure
@pytest.mark.parametrize("n", [1, 2, 5, 10], ids=lambda n: f"{n}cars")
def test_dof_count_and_order(n):
    m = vertical_model(articss.articulated(n))
    assert m.n_dof == 3 * (n + 1)
    assert m.dof_labels[: n + 1] == tuple(f"joint{k}.z" for k in range(1, n + 2))
    assert m.dof_labels[n + 1] == "truck1.z"
    assert m.dof_labels[-1] == f"truck{n + 1}.pitch"
    assert m.input_names == tuple(f"ws{k}.z" for k in range(1, 2 * (n + 1) + 1))


CONSISTS = {
    "II-10": lambda: articss.articulated(10),
    "I-4": lambda: articss.articulated(4, model="I"),
    "mixed": lambda: articss.mixed(["conventional", 3, "conventional"],
                                   params=articss.load_parameters(
                                       overrides={"coupler.k_z": 1e6, "coupler.c_z": 1e4})),
}


@pytest.mark.parametrize("build", CONSISTS.values(), ids=CONSISTS.keys())
def test_matrices_symmetric_and_definite(build):
    m = vertical_model(build())
    M, C, K = m.matrices()
    np.testing.assert_allclose(M, M.T, atol=1e-9)
    np.testing.assert_allclose(C, C.T, atol=1e-9)
    np.testing.assert_allclose(K, K.T, atol=1e-6)
    assert np.linalg.eigvalsh(M).min() > 0
    assert np.linalg.eigvalsh(K).min() > 0  # the primary springs ground every body
    assert np.linalg.eigvalsh(C).min() > -1e-6


def test_mixed_labels_and_coupler():
    c = CONSISTS["mixed"]()
    m = vertical_model(c)
    assert m.n_dof == 4 + 2 * 2 + 2 * 8
    assert "conv1.z" in m.dof_labels and "conv2.pitch" in m.dof_labels
    # The coupler (k_z = 1e6) links conv1 to the front end point of the articulated block.
    assert m.K[m.dof_index("conv1.z"), m.dof_index("joint1.z")] != 0.0
    assert m.K[m.dof_index("conv1.z"), m.dof_index("joint4.z")] == 0.0


def test_hand_formulas_inner_entries():
    """Entries of eq. 3-9/3-12 after the errata: +I/L^2 pitch inertia, one sign per geometry."""
    p = articss.load_parameters(a_tf=1.0, a_tr=1.4)
    m = vertical_model(articss.articulated(10, params=p))
    L, mc, icy, mj = 21.6, p.m_c, p.i_cy, p.m_j
    kpz, cpz, ksz = p.k_pz, p.c_pz, p.k_sz
    j5, j6 = m.dof_index("joint5.z"), m.dof_index("joint6.z")
    assert m.M[j5, j5] == pytest.approx(mj + 2 * (mc / 4 + icy / L**2))
    assert m.M[j5, j6] == pytest.approx(mc / 4 - icy / L**2)
    tz, tp = m.dof_index("truck5.z"), m.dof_index("truck5.pitch")
    assert m.K[tz, tz] == pytest.approx(4 * kpz + 4 * ksz)
    assert m.K[tp, tp] == pytest.approx(2 * kpz * (2 * 1.25**2) + 2 * ksz * (1.0**2 + 1.4**2))
    assert m.K[tz, tp] == pytest.approx(2 * ksz * (1.0 - 1.4))
    # joint 5 rides on truck 5: car 5 at a_tr behind, car 4 at a_tf ahead of the centre.
    assert m.K[j5, tz] == pytest.approx(-2 * ksz * ((1 - 1.4 / L) + (1 - 1.0 / L)))
    assert m.K[j5, tp] == pytest.approx(2 * ksz * ((1 - 1.4 / L) * 1.4 - (1 - 1.0 / L) * 1.0))
    # wheelsets 9, 10 are truck 5's front and rear
    D, E = m.input_matrices()
    assert E[tz, 8] == pytest.approx(2 * kpz) and D[tz, 9] == pytest.approx(2 * cpz)
    assert E[tp, 8] == pytest.approx(2 * kpz * 1.25) and E[tp, 9] == pytest.approx(-2 * kpz * 1.25)
    assert np.count_nonzero(E[: 11]) == 0  # wheelsets act on trucks only


def test_options_change_the_assembly():
    base = vertical_model(articss.articulated(3))
    tz = base.dof_index("truck2.z")
    w = vertical_model(articss.articulated(3), primary="wheelset")
    assert w.K[tz, tz] == pytest.approx(base.K[tz, tz] - 2 * base.consist.params.k_pz)
    one = vertical_model(articss.articulated(3), secondary_per_end=1)
    assert one.K[tz, tz] == pytest.approx(base.K[tz, tz] - 2 * base.consist.params.k_sz)
    with pytest.raises(ValueError):
        vertical_model(articss.articulated(3), end_truck="middle")


def test_quarter_car_reduction():
    """One car, Model II centre end trucks, in-phase input: an exact 2-DOF quarter car."""
    p = articss.load_parameters()
    m = vertical_model(articss.articulated(1, params=p))
    f = np.array([0.5, 1.3, 3.0, 8.0])
    R = m.receptance(f).sum(axis=1)  # all wheelsets in phase
    w = 2 * np.pi * f
    ks, kp = 2 * (p.k_sz + 1j * w * p.c_sz), 4 * (p.k_pz + 1j * w * p.c_pz)
    for i, wi in enumerate(w):
        A = np.array([[-wi**2 * p.m_c + 2 * ks[i], -2 * ks[i]],
                      [-ks[i], -wi**2 * p.m_t + ks[i] + kp[i]]])
        zb, zt = np.linalg.solve(A, [0.0, kp[i]])
        assert m.outputs.row("car1.z") @ R[:, i] == pytest.approx(zb, rel=1e-10)
        assert R[m.dof_index("truck1.z"), i] == pytest.approx(zt, rel=1e-10)
        assert abs(m.outputs.row("car1.pitch") @ R[:, i]) < 1e-12


# ------------------------------------------------------------------ modes
def test_body_modes(model10):
    modes = articss.modes(model10)
    body = [md for md in modes if 1.0 <= md.frequency_hz <= 2.4
            and 0.1 <= md.damping_ratio <= 0.35]
    assert len(body) >= 10
    assert all(md.largest.startswith("joint") for md in body)
    zetas = [md.damping_ratio for md in modes]
    assert zetas == sorted(zetas)
    for md in modes.modes[:5]:
        k = model10.dof_labels.index(md.largest)
        assert md.shape[k] == pytest.approx(1.0)
        assert np.abs(md.shape).max() == pytest.approx(1.0)


def test_mode_plot(model10):
    modes = articss.modes(model10)
    cplt = modes.plot(0, model=model10)
    assert len(cplt.axes[0, 0].lines) >= 10 + 3
    cplt2 = plotting_ride.transfer_function_plot(
        model10.frequency_response(V300, frequencies_hz=np.linspace(0.5, 5, 50),
                                   outputs=["car1.z", "car6.z"]))
    assert len(cplt2.axes[0, 0].lines) == 2 and len(cplt2.lines[0, 0]) == 2
    matplotlib.pyplot.close("all")


# ------------------------------------------------------------------ dropouts
TABLE_3_4 = {
    1: {"bounce_hz": [16.66, 2.13, 49.98, 6.39, 10.65],
        "pitch_hz": [16.66, 4.26, 49.98, 8.52, 12.78]},
    6: {"bounce_hz": [16.66, 1.93, 49.98, 5.79, 9.65],
        "pitch_hz": [16.66, 3.86, 49.98, 7.72, 11.58]},
}
TABLE_3_4[10] = TABLE_3_4[1]


def test_table_3_4_exact():
    c = articss.articulated(10)
    # The report used V = 83.3 m/s and base frequencies rounded to 0.01 Hz, times n.
    got = dropout_frequencies(c, 83.3, decimals=2)
    for car, ref in TABLE_3_4.items():
        assert got[car] == ref
    exact = dropout_frequencies(c, V300)
    for car, ref in TABLE_3_4.items():
        for kind in ref:
            np.testing.assert_allclose(exact[car][kind], ref[kind], rtol=1.5e-3)


@pytest.mark.parametrize("car", [3, 4, 5, 6, 7, 8], ids=lambda c: f"car{c}")
def test_detected_inner_dropouts(model10, car):
    ref = dropout_frequencies(model10.consist, V300)[car]
    for kind, out in (("bounce_hz", f"car{car}.z"), ("pitch_hz", f"car{car}.pitch")):
        expected = [f for f in ref[kind] if f < 12.0]  # spacing terms (wheelbase: 16.7 Hz)
        found = [d.frequency_hz for d in detected_dropouts(model10, V300, out, 0.5, 12.5)]
        for fe in expected:
            assert min(abs(np.array(found) / fe - 1)) < 0.01, (kind, fe, found)


def test_find_dropouts_synthetic():
    f = np.linspace(0, 10, 1001)
    H = (1 + np.exp(-2j * np.pi * f / 4.0)) / (1 + 0.1j * f)  # zeros at 2, 6, 10 Hz
    d = find_dropouts(f, H, 10.0)
    np.testing.assert_allclose([x.frequency_hz for x in d], [2.0, 6.0], atol=2e-3)
    assert all(x.depth_db > 20 for x in d)


# ------------------------------------------------------------------ exports
def test_delays_from_geometry(model10):
    tau = model10.delays(V300)
    assert tau[0] == 0.0 and tau.size == 22
    np.testing.assert_allclose(np.diff(tau)[:3], np.array([2.5, 19.55 - 2.5, 2.5]) / V300)
    assert tau.max() == pytest.approx((19.55 * 2 + 21.6 * 8 + 2.5) / V300)
    assert np.diff(tau).max() <= 0.25  # each gap <= 0.25 s at 300 km/h


def test_delay_free_state_space_matches_receptance(model10):
    """The D s + E realisation: displacement, velocity and acceleration outputs per wheelset."""
    outs = ["car6.z", "car6.z_vel", "car6.z_acc", "truck6.z", "truck6.z_vel", "joint3.z_acc"]
    sys = model10.state_space(outputs=outs)
    assert sys.ninputs == 22 and sys.nstates == 66
    f = np.array([0.3, 1.5, 7.0, 30.0])
    R = model10.receptance(f)
    rows = np.array([model10.outputs.row(o.rsplit("_", 1)[0] if o.endswith(("_vel", "_acc"))
                                          else o) for o in outs])
    order = np.array([1 if o.endswith("_vel") else 2 if o.endswith("_acc") else 0 for o in outs])
    for i, fi in enumerate(f):
        s = 2j * np.pi * fi
        ref = (rows @ R[:, :, i]) * (s ** order)[:, None]
        scale = np.abs(ref).max(axis=1, keepdims=True)  # per output: a 66-state evaluation
        assert np.all(np.abs(sys(s) - ref) <= 1e-6 * scale)
    # acceleration outputs of the car bodies have a feedthrough, displacements none
    assert np.all(sys.D[0] == 0) and np.any(sys.D[2] != 0)


def test_truck_acceleration_improper_without_prefilter(model10):
    with pytest.raises(ValueError, match="improper"):
        model10.state_space(outputs=["truck3.z_acc"])
    with pytest.raises(ValueError, match="improper"):
        model10.state_space(V300, delay="pade", outputs=["truck3.z_acc"])
    filt = track_spectrum("seed6").shaping_filter(V300)
    sys = model10.state_space(V300, delay="pade", outputs=["truck3.z_acc"], prefilter=filt)
    f = np.array([0.5, 2.0])
    ref = (model10.frequency_response(V300, frequencies_hz=f, outputs=["truck3.z_acc"]).frdata[0, 0]
           * filt(2j * np.pi * f))
    np.testing.assert_allclose(sys.frequency_response(2 * np.pi * f).complex, ref, rtol=1e-3)


def test_acceleration_is_minus_omega2_displacement(model10):
    f = np.linspace(0.1, 40, 300)
    frd = model10.frequency_response(V300, frequencies_hz=f,
                                     outputs=["car6.z", "car6.z_acc", "truck2.pitch",
                                              "truck2.pitch_acc", "joint1.z_vel"])
    H = frd.complex[:, 0, :]
    w = 2 * np.pi * f
    np.testing.assert_allclose(H[1], -(w**2) * H[0], rtol=1e-12)
    np.testing.assert_allclose(H[3], -(w**2) * H[2], rtol=1e-12)
    # and the state space (Padé, low frequency) has the same acceleration response
    sys = model10.state_space(V300, delay="pade", outputs=["car6.z_acc"])
    exact = model10.frequency_response(V300, frequencies_hz=[1.5], outputs="car6.z_acc").complex
    np.testing.assert_allclose(sys(2j * np.pi * 1.5), exact, rtol=1e-3)


def test_modal_and_direct_frd_agree(model10):
    f = np.linspace(0, 50, 400)
    a = model10.frequency_response(V300, frequencies_hz=f, method="modal").complex
    b = model10.frequency_response(V300, frequencies_hz=f, method="direct").complex
    np.testing.assert_allclose(a, b, atol=1e-10 * np.abs(b).max())


def test_pade_frd_vs_exact(model10):
    """Order-6 per-gap Padé: accurate below ~3 Hz, fails above ~6 Hz (10 cars, 300 km/h)."""
    outs = ["car1.z", "car6.z", "car10.z", "joint11.z", "car6.z_acc"]
    sys = model10.state_space(V300, delay="pade", order=6, outputs=outs)
    f = np.linspace(0.05, 15, 300)
    ex = model10.frequency_response(V300, frequencies_hz=f, outputs=outs).complex[:, 0, :]
    pa = sys.frequency_response(2 * np.pi * f).complex[:, 0, :]
    rel = np.abs(pa - ex) / np.abs(ex).max(axis=1, keepdims=True)
    assert rel[:, f <= 3.0].max() < 1e-3
    assert rel[:, f >= 6.0].max(axis=1).min() > 0.02
    # the FRD of the Padé form from the model agrees with python-control on the state space
    pf = model10.frequency_response(V300, frequencies_hz=f, outputs=outs, delay="pade",
                                    order=6).complex[:, 0, :]
    np.testing.assert_allclose(pf, pa, atol=1e-8 * np.abs(pa).max())


def test_names_survive(model10):
    sys = model10.state_space(V300, delay="pade", outputs=["car6.z_acc", "joint11_z"])
    assert list(sys.output_labels) == ["car6_z_acc", "joint11_z"]
    assert list(sys.input_labels) == ["z_track"]
    assert "truck6_pitch" in sys.state_labels
    frd = model10.frequency_response(V300, frequencies_hz=[1.0, 2.0], outputs=["car6.z_acc"])
    assert list(frd.output_labels) == ["car6_z_acc"] and list(frd.input_labels) == ["z_track"]
    ss0 = model10.state_space(outputs=["car1.z"])
    assert ss0.input_labels[0] == "ws1_z" and ss0.input_labels[-1] == "ws22_z"


def test_point_output(model10):
    m = vertical_model(articss.articulated(10), extra_points={"car1.front_seat": (1, 8.0)})
    car = m.consist.car(1)
    H = m.frequency_response(V300, frequencies_hz=[1.2],
                             outputs=["car1.front_seat", "car1.z", "car1.pitch",
                                      "joint1.z"]).complex[:, 0, 0]
    assert H[0] == pytest.approx(H[1] + 8.0 * H[2])
    assert H[1] + car.s_f * H[2] == pytest.approx(H[3])  # the front end is joint 1
    assert model10.point_output("car3", -2.0) == "car3.x-2"


BAD = {
    "speed-zero": lambda m: m.frequency_response(0.0, frequencies_hz=[1.0]),
    "speed-neg": lambda m: m.delays(-5.0),
    "speed-nan": lambda m: m.state_space(float("nan"), delay="pade"),
    "freq-nan": lambda m: m.frequency_response(V300, frequencies_hz=[1.0, float("nan")]),
    "freq-neg": lambda m: m.frequency_response(V300, frequencies_hz=[-1.0]),
    "unknown-output": lambda m: m.frequency_response(V300, frequencies_hz=[1.0],
                                                     outputs=["car99.z"]),
    "unknown-suffix": lambda m: m.state_space(outputs=["car1.z_jerk"]),
    "order-0": lambda m: m.state_space(V300, delay="pade", order=0),
    "bad-delay": lambda m: m.state_space(V300, delay="exact"),
    "bad-method": lambda m: m.frequency_response(V300, frequencies_hz=[1.0], method="fast"),
    "bad-point": lambda m: m.point_output(1, float("nan")),
    "bad-car": lambda m: m.point_output(42, 1.0),
    "dropout-speed": lambda m: dropout_frequencies(m.consist, float("nan")),
}


@pytest.mark.parametrize("call", BAD.values(), ids=BAD.keys())
def test_bad_input_raises_value_error(model10, call):
    with pytest.raises(ValueError):
        call(model10)


def test_not_a_consist():
    with pytest.raises(TypeError):
        vertical_model("ten cars")


def test_frequency_response_speed(model10):
    """Vectorised: 53 outputs x 5000 frequencies well under python-control's state-space FR."""
    import time

    f = np.linspace(0, 50, 5000)
    t0 = time.perf_counter()
    model10.frequency_response(V300, frequencies_hz=f)
    t_frd = time.perf_counter() - t0
    sys = model10.state_space(V300, delay="pade", outputs=["car6.z"])
    t0 = time.perf_counter()
    sys.frequency_response(2 * np.pi * f)
    t_ss = time.perf_counter() - t0
    assert t_frd < t_ss


# ------------------------------------------------------------------ docstrings
def _public(module):
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj):
            for mname, meth in vars(obj).items():
                if not mname.startswith("_") and inspect.isfunction(meth):
                    yield f"{name}.{mname}", meth


@pytest.mark.parametrize("module", [vertical, delays, plotting_ride, plotting_stability],
                         ids=["vertical", "delays", "plotting_ride", "plotting_stability"])
def test_docstrings_have_sections(module):
    for name, fn in _public(module):
        doc = inspect.getdoc(fn) or ""
        params = [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]
        if params:
            assert "Parameters\n----------" in doc, name
        assert "Returns\n-------" in doc, name


def test_model_repr(model10):
    assert isinstance(model10, VerticalModel)
    assert "33 DOF" in repr(model10)
    assert isinstance(model10.state_space(outputs="car1.z"), control.StateSpace)


@pytest.mark.parametrize("n", [2, 12], ids=["2cars", "12cars"])
def test_sparse_frequency_response_matches_modal(n):
    """The linear-cost sparse path equals the modal path (the banded default above ~120 cars:
    tests/models/test_frequency.py)."""
    vm = articss.vertical_model(articss.articulated(n))
    f = np.linspace(0.0, 40.0, 41)
    outs = ["car1.z_acc", f"joint{n + 1}.z", "truck1.pitch"]
    a = vm.frequency_response(83.3, frequencies_hz=f, outputs=outs, method="sparse").frdata
    b = vm.frequency_response(83.3, frequencies_hz=f, outputs=outs, method="modal").frdata
    assert np.abs(a - b).max() <= 1e-10 * np.abs(b).max()
    with pytest.raises(ValueError, match="method"):
        vm.frequency_response(83.3, frequencies_hz=f, outputs=outs, method="nope")


def test_force_inputs_match_dynamic_stiffness():
    """Actuator forces (joint <-> truck) in the exported state space equal the second-order
    solve (K - w^2 M + j w C)^-1 F, displacement and acceleration outputs alike."""
    vm = articss.vertical_model(articss.articulated(3))
    names, F = vm.force_inputs()
    assert names == ("truck1.z_force", "truck2.z_force", "truck3.z_force", "truck4.z_force")
    outs = ["joint2.z", "car1.z_acc"]
    sys = vm.state_space(delay=None, outputs=outs, forces=True)
    assert sys.input_labels[-4:] == ["truck1_z_force", "truck2_z_force", "truck3_z_force",
                                    "truck4_z_force"]
    names_o, rows, _ = vm.resolve_outputs(outs)
    M, C, K = vm.matrices()
    for f in (0.5, 1.5, 6.0):
        w = 2 * np.pi * f
        Hq = np.linalg.solve(K - w**2 * M + 1j * w * C, F)
        expect = np.vstack([rows[0] @ Hq, -(w**2) * (rows[1] @ Hq)])
        got = np.asarray(sys(1j * w))[:, -4:]
        assert np.allclose(got, expect, rtol=1e-9, atol=1e-12 * np.abs(expect).max())
