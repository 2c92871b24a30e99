"""The model protocol (articss.models.base): every analysis runs on every model kind.

A new model kind is one subclass of :class:`articss.FirstOrderModel` (known by its first-order
form) or of its extension :class:`articss.SecondOrderModel` (``M, C(V), K``); this file is the
check that the analyses need nothing else, and that no kind switches off what it inherits.
Kinds: the lateral model, the vertical model, a lateral model under state feedback, a minimal
hand-made model (a user's own matrices), a lateral model under a dynamic output-feedback
controller and a speed family (a loop closed with python-control, as a callable).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import textwrap
import warnings

import control as ct
import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.compat import DeprecatedAttribute
from articss.models import feedback as closedloop
from articss.models.base import FirstOrder, FirstOrderForm, FirstOrderModel, SecondOrderModel
from articss.stability import locus, modal
from articss.stability import search as stability


def _hand_made():
    # Two masses; the first has speed-dependent damping c(V) = (V - V1)(V - V2)/V: unstable
    # between 101 and 105 km/h, with one force input on the first mass.
    v1, v2 = 101 * KMH, 105 * KMH
    return SecondOrderModel(("a.y", "b.y"), np.eye(2), np.array([[1.0, -0.2], [-0.2, 4.0]]),
                            np.diag([-(v1 + v2), 0.3]), np.diag([v1 * v2, 0.0]),
                            np.diag([1.0, 0.0]), input_names=("a.force",),
                            B=np.array([[1.0], [0.0]]), name="hand-made")


YAW = [f"truck{k}.yaw_vel" for k in (1, 2, 3)]


@pytest.fixture(scope="module")
def kinds():
    c = articss.articulated(2)
    lat = articss.lateral_model(c)
    K = np.zeros((len(lat.input_names), 2 * lat.n_dof))
    yaw = [lat.dof_index(f"truck{k}.yaw") + lat.n_dof for k in (1, 2, 3)]
    for i, j in enumerate(yaw):
        K[i, j] = 2e4  # yaw-rate feedback, N m per rad/s
    # a first-order roll-off (10 rad/s) of a yaw-rate gain, 2e4 N m s/rad static (positive
    # feedback convention of OutputFeedbackLoop: u = Ck xc)
    ctrl = ct.ss(-10 * np.eye(3), np.eye(3), -2e5 * np.eye(3), np.zeros((3, 3)), name="ctrl")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # ct.feedback: generic signal names
        family = articss.speed_family(
            lambda V: ct.feedback(lat.state_space(V, outputs=YAW), 2e4 * np.eye(3)),
            name="yaw-rate loop", labels=lat.dof_labels)
    return {"lateral": lat, "vertical": articss.vertical_model(c),
            "closed_loop": closedloop.closed_loop(lat, K), "hand_made": _hand_made(),
            "output_feedback": closedloop.OutputFeedbackLoop(lat, ctrl, YAW),
            "speed_family": family}


SECOND = ["lateral", "vertical", "closed_loop", "hand_made"]
FIRST = ["output_feedback", "speed_family"]
KINDS = SECOND + FIRST


@pytest.mark.parametrize("kind", KINDS)
def test_is_a_model_of_the_protocol(kinds, kind):
    m = kinds[kind]
    assert isinstance(m, FirstOrderModel)
    assert isinstance(m.first_order(), FirstOrderForm)
    assert len(m.dof_labels) == m.n_dof
    assert len(m.state_labels) == m.n_states >= 2 * m.n_dof
    if kind in FIRST:  # known by the first-order form only: nothing second-order to disable
        assert not isinstance(m, SecondOrderModel)
        assert not hasattr(m, "M") and not hasattr(m, "sparse_matrices")
        return
    assert isinstance(m, SecondOrderModel)
    assert m.n_dof == m.M.shape[0] and m.n_states == 2 * m.n_dof
    sp = m.sparse_matrices()
    assert set(sp) == {"M", "K0", "C0", "C1", "C2"}
    np.testing.assert_array_equal(sp["M"].toarray(), m.M)


@pytest.mark.parametrize("kind", KINDS)
def test_first_order_equals_state_matrix(kinds, kind):
    m = kinds[kind]
    fo = m.first_order()
    if kind != "speed_family":
        assert isinstance(fo, FirstOrder)
    for v in (50 * KMH, 250 * KMH):
        np.testing.assert_allclose(fo.A(v), m.state_matrix(v), rtol=1e-12, atol=1e-9)
    # dA/dV against a central difference
    v, h = 200 * KMH, 1e-3
    fd = (fo.A(v + h) - fo.A(v - h)) / (2 * h)
    np.testing.assert_allclose(fo.dA(v), fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("kind", KINDS)
def test_state_space_is_the_protocol_s(kinds, kind):
    """The export has the model's states, inputs and state matrix, named by the one rule."""
    m = kinds[kind]
    v = 200 * KMH
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # ct.feedback inside the family
        sys = m.state_space(v if m.speed_dependent else None)
    assert tuple(sys.state_labels) == m.state_labels
    assert list(sys.input_labels) == [articss.signal_name(s) for s in m.input_names]
    np.testing.assert_allclose(np.asarray(sys.A), m.state_matrix(v), rtol=1e-12, atol=1e-9)
    assert set(m.output_names)  # every kind names what it can export


@pytest.mark.parametrize("kind", KINDS)
def test_modes_and_locus(kinds, kind):
    m = kinds[kind]
    res = modal.modes(m, 200 * KMH)
    assert isinstance(res, modal.ModalResult) and len(res) >= m.n_dof // 2
    lam = np.linalg.eigvals(m.state_matrix(200 * KMH))
    assert max(md.eigenvalue.real for md in res) == pytest.approx(lam.real.max(), abs=1e-9)
    zetas = [md.damping_ratio for md in res]
    assert zetas == sorted(zetas)
    assert res.labels == tuple(m.dof_labels)
    loc = locus.speed_locus(m, np.linspace(60, 300, 5) * KMH)
    assert loc.eigenvalues.shape == (5, m.n_states)


@pytest.mark.parametrize("kind", KINDS)
def test_critical_speed(kinds, kind):
    m = kinds[kind]
    r = articss.critical_speed(m, vmin_kmh=60, vmax_kmh=600)
    alpha = [stability.spectral_abscissa(m, v * KMH) for v in (60, 600)]
    if r.stable:  # the vertical model does not depend on speed: stable throughout
        assert kind == "vertical" and max(alpha) < 0
    else:
        # the spectral abscissa changes sign at the reported speed
        assert stability.spectral_abscissa(m, (r.speed_kmh - 0.05) * KMH) < 1e-6
        assert stability.spectral_abscissa(m, (r.speed_kmh + 0.05) * KMH) > -1e-6
    if kind == "hand_made":  # the coupling narrows the uncoupled 101-105 km/h window
        ((lo, hi),) = r.unstable_ranges_kmh
        assert 101.0 < lo < hi < 105.0
    if kind in FIRST:  # the first-order engine, which says what its derivatives are
        assert r.method == "dense" and "without second-order matrices" in r.notes[0]
        with pytest.raises(ValueError, match="second-order"):
            articss.critical_speed(m, method="sparse")


@pytest.mark.parametrize("kind", KINDS)
def test_frequency_response_equals_state_space(kinds, kind):
    m = kinds[kind]
    v = 200 * KMH
    f = np.array([0.3, 1.1])
    if kind in FIRST:
        # the protocol's response: the export's C (jwI - A)^-1 B + D, named inputs selectable
        out = m.output_names[0]
        names = list(m.input_names[:2])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            frd = m.frequency_response(v, frequencies_hz=f, outputs=[out], inputs=names)
            ss = m.state_space(v, [out])
        assert list(frd.input_labels) == [articss.signal_name(s) for s in names]
        for k, x in enumerate(f):
            np.testing.assert_allclose(frd.frdata[:, :, k], ss(2j * np.pi * x)[:, :2],
                                       rtol=1e-9, atol=1e-15)
        return
    track = m.track_inputs()
    if track is not None:
        # exact-delay FRD against the Padé state space, well inside the Padé band
        out = "car1.z" if kind == "vertical" else "car1.floor_y"
        sig = track.signals[0] if hasattr(track, "signals") else "z_track"
        frd = m.frequency_response(v, frequencies_hz=f, outputs=[out], inputs=[sig])
        ss = m.state_space(v, delay="pade", order=10, outputs=[out])
        j = list(ss.input_labels).index(sig)
        for k, x in enumerate(f):
            np.testing.assert_allclose(frd.frdata[0, 0, k], ss(2j * np.pi * x, squeeze=False)[0, j],
                                       rtol=1e-4)
    names = m.force_inputs()[0]
    if not names:
        return
    out = m.dof_labels[0]
    frd = m.frequency_response(v, frequencies_hz=f, outputs=[out, out + "_acc"], inputs=list(names))
    kw = {"forces": True} if track is not None else {}  # track models: forces are optional
    if kind == "vertical":
        kw["delay"] = "none"  # its delay-free export does not depend on speed: say so
    ss = m.state_space(v, outputs=[out, out + "_acc"], **kw)
    cols = [list(ss.input_labels).index(n.replace(".", "_")) for n in names]
    for k, x in enumerate(f):
        np.testing.assert_allclose(frd.frdata[:, :, k], ss(2j * np.pi * x)[:, cols], rtol=1e-9,
                                   atol=1e-15)


def test_closed_loop_is_feedback_of_the_state_space(kinds):
    lat, cl = kinds["lateral"], kinds["closed_loop"]
    v = 250 * KMH
    P = lat.state_space(v)
    A_cl = np.asarray(P.A) - np.asarray(P.B) @ cl.gain
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(cl.state_matrix(v))),
                               np.sort_complex(np.linalg.eigvals(A_cl)), rtol=1e-9)


def test_output_feedback_loop_export_is_the_interconnection(kinds):
    """The loop's state space equals python-control's interconnection of plant and controller,
    torques added at the actuators and a plant output measured."""
    lat, loop = kinds["lateral"], kinds["output_feedback"]
    v = 250 * KMH
    outs = ["car1.y_acc"]
    P = lat.state_space(v, outputs=YAW + outs)
    ctrl = ct.ss(loop.controller.A, loop.controller.B, loop.controller.C, loop.controller.D,
                 inputs=[articss.signal_name(s) for s in YAW],
                 outputs=[f"{s}_c" for s in P.input_labels], name="ctrl")
    sums = [ct.summing_junction([f"{s}_c", f"{s}_w"], s, name=f"sum_{s}")
            for s in P.input_labels]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = ct.interconnect([P, ctrl, *sums], inplist=[f"{s}_w" for s in P.input_labels],
                              outlist=["car1_y_acc"])
    got = loop.state_space(v, outs)
    for x in (0.4, 1.7):
        np.testing.assert_allclose(got(2j * np.pi * x), ref(2j * np.pi * x), rtol=1e-8,
                                   atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(np.asarray(got.A))),
                               np.sort_complex(np.linalg.eigvals(np.asarray(ref.A))),
                               rtol=1e-9)


# ---------------------------------------------------------------- no kind disables the protocol
def _protocol_names() -> set[str]:
    """The public members of the protocol (the base and its second-order extension)."""
    return {n for base in (FirstOrderModel, SecondOrderModel) for n in vars(base)
            if not n.startswith("_")}


def _only_raises(func) -> bool:
    """True if a function's body (its docstring aside) is a single ``raise``."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    body = tree.body[0].body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]
    return len(body) == 1 and isinstance(body[0], ast.Raise)


def _disabling_overrides(cls) -> list[str]:
    """Protocol members that ``cls`` overrides only to raise (or with a raising descriptor)."""
    bad = []
    for name, obj in vars(cls).items():
        if name not in _protocol_names() or not any(name in vars(b) for b in cls.__mro__[1:]):
            continue
        if isinstance(obj, property):
            funcs = [f for f in (obj.fget, obj.fset) if f is not None]
        elif isinstance(obj, (staticmethod, classmethod)):
            funcs = [obj.__func__]
        elif inspect.isfunction(obj):
            funcs = [obj]
        elif isinstance(obj, (str, bool, int, float, tuple, type(None), DeprecatedAttribute)):
            continue  # a value (kind = "vertical"), not a switch
        else:
            bad.append(f"{cls.__name__}.{name}: a {type(obj).__name__} descriptor")
            continue
        if any(_only_raises(f) for f in funcs):
            bad.append(f"{cls.__name__}.{name} only raises")
    return bad


def _model_classes():
    out = set()
    for pkg in (articss.models, articss.design):
        for info in pkgutil.iter_modules(pkg.__path__, pkg.__name__ + "."):
            mod = importlib.import_module(info.name)
            for obj in vars(mod).values():
                if (inspect.isclass(obj) and issubclass(obj, FirstOrderModel)
                        and obj.__module__ == mod.__name__):
                    out.add(obj)
    return sorted(out, key=lambda c: c.__qualname__)


def test_no_model_class_overrides_the_protocol_just_to_raise():
    classes = _model_classes()
    names = {c.__name__ for c in classes}
    assert {"SecondOrderModel", "LateralModel", "VerticalModel", "ClosedLoopLateral",
            "OutputFeedbackLoop", "SpeedFamily"} <= names
    assert [b for c in classes for b in _disabling_overrides(c)] == []


def test_the_check_catches_a_planted_disabling_override():
    class _Raise:
        def __get__(self, obj, owner=None):
            raise AttributeError("no second-order form")

    class Planted(SecondOrderModel):
        M = _Raise()

        def sparse_matrices(self):
            """Disabled."""
            raise NotImplementedError

        @property
        def speed_dependent(self):
            raise TypeError

    assert sorted(_disabling_overrides(Planted)) == [
        "Planted.M: a _Raise descriptor", "Planted.sparse_matrices only raises",
        "Planted.speed_dependent only raises"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_protocol_member_answers(kinds, kind):
    """Every public member a kind has from the protocol answers (no disabled inheritance)."""
    m = kinds[kind]
    for name in sorted(_protocol_names()):
        if name == "second_order" or not hasattr(type(m), name):
            continue
        attr = getattr(type(m), name)
        if isinstance(attr, property):
            getattr(m, name)


def test_second_order_flag_is_deprecated(kinds):
    for kind in KINDS:
        with pytest.warns(FutureWarning, match="isinstance"):
            flag = kinds[kind].second_order
        assert flag is (kind in SECOND)


def test_protocol_errors_are_clear():
    m = _hand_made()
    with pytest.raises(ValueError, match="depends on speed"):
        m.matrices()
    with pytest.raises(ValueError, match="unknown input"):
        m.frequency_response(1.0, frequencies_hz=[1.0], inputs=["nope"])
    with pytest.raises(ValueError, match="must be 2 x 2"):
        SecondOrderModel(("a", "b"), np.eye(3), np.eye(2), np.eye(2))
    with pytest.raises(TypeError, match="SecondOrderModel"):
        articss.critical_speed(object())
    with pytest.raises(ValueError, match="depends on speed"):
        articss.modes(m)
    # a second-order model's first-order form describes [q, q'] and nothing else
    fo = m.first_order()
    big = FirstOrder(np.eye(5), np.zeros((5, 5)), np.zeros((5, 5)), fo.labels)
    with pytest.raises(ValueError, match="FirstOrderModel"):
        SecondOrderModel(m.dof_labels, m.M, m.K, m.C0, first_order=big)


# ---------------------------------------------------------------- modes and critical_speed once
def _vertical_table_before(A, labels):
    """VerticalModel.modes() as it was computed before modes() became one function."""
    lam, vec = np.linalg.eig(A)
    n, out = len(labels), []
    for k in np.argsort(lam.imag):
        lk = lam[k]
        if lk.imag <= 0 or 0 < lk.imag < 1e-9 * abs(lk):
            continue
        shape = vec[:n, k]
        i = int(np.argmax(np.abs(shape)))
        out.append((complex(lk), abs(lk) / (2 * np.pi), float(min(-lk.real / abs(lk), 1.0)),
                    shape / shape[i], labels[i]))
    out.sort(key=lambda m: (m[2], m[1]))
    return out


@pytest.mark.parametrize("n_cars", [2, 10])
def test_modes_of_the_vertical_model_are_its_former_table(n_cars):
    vm = articss.vertical_model(articss.articulated(n_cars))
    ref = _vertical_table_before(vm.state_matrix(), vm.dof_labels)
    for res in (articss.modes(vm), articss.modes(vm, 300 * KMH)):
        assert res.speed is None  # speed-independent: the same modes at every speed
        assert len(res) == len(ref)
        for md, (lam, f, zeta, shape, largest) in zip(res, ref, strict=True):
            assert (md.eigenvalue, md.frequency_hz, md.damping_ratio, md.largest_element) == \
                (lam, f, zeta, largest)
            np.testing.assert_array_equal(md.shape, shape)
            assert md.kind == "vertical"
    with pytest.warns(FutureWarning, match=r"articss\.modes\(model\)"):
        old = vm.modes()
    assert old.to_list() == articss.modes(vm).to_list()
    with pytest.warns(FutureWarning):
        assert len(vm.modes(include_overdamped=True)) == len(
            articss.modes(vm, include_overdamped=True)) > len(ref)


def test_overdamped_modes_follow_speed_dependence_and_never_hide_a_divergence(kinds):
    lat = kinds["lateral"]
    # at 50 km/h creep overdamps 18 wheelset motions (real eigenvalues)
    real = [m for m in articss.modes(lat, 50 * KMH) if m.eigenvalue.imag == 0]
    assert len(real) == 18  # a stability question: every eigenvalue
    assert not [m for m in articss.modes(lat, 50 * KMH, include_overdamped=False)
                if m.eigenvalue.imag == 0]
    # a speed-independent model with a negative stiffness: its divergence is always listed
    m = SecondOrderModel(("a", "b"), np.eye(2), np.diag([-1.0, 4.0]), np.diag([0.5, 0.2]))
    res = articss.modes(m)
    assert [md.eigenvalue.real > 0 for md in res if md.eigenvalue.imag == 0] == [True]
    assert res[0].damping_ratio == -1.0  # unstable, least damped first


def test_output_feedback_loop_shims_warn_and_forward(kinds):
    loop = kinds["output_feedback"]
    with pytest.warns(FutureWarning, match=r"articss\.critical_speed\(loop"):
        old = loop.critical_speed(100, 400)
    new = articss.critical_speed(loop, vmin_kmh=100, vmax_kmh=400, step_kmh=10, method="scan")
    assert old.speed_kmh == new.speed_kmh and old.method == "scan"
    with pytest.warns(FutureWarning, match="spectral_abscissa"):
        a = loop.spectral_abscissa(300 * KMH)
    assert a == stability.spectral_abscissa(loop, 300 * KMH)
    # the design's result type, importable where it was
    from articss.design import yaw_control

    assert articss.design.OutputFeedbackLoop is yaw_control.OutputFeedbackLoop \
        is closedloop.OutputFeedbackLoop
