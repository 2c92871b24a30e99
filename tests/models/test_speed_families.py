"""Speed families: callables V -> control.StateSpace in the speed tools
(articss.models.speed_families)."""

from __future__ import annotations

import warnings

import control as ct
import numpy as np
import pytest

import articss
from articss import design
from articss.checks import SpeedUnitWarning
from articss.models import feedback as closedloop
from articss.models import speed_families as family
from articss.stability import locus

KMH = 1 / 3.6
# critical_speed reports every crossing to tol_kmh = 0.01 km/h: two searches of the same
# eigenvalues agree to twice that.
TOL = 0.02
YAW = [f"truck{k}.yaw_vel" for k in range(1, 5)]
GAIN = 2e5  # N m per rad/s: ordinary negative yaw-rate feedback


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(3))


@pytest.fixture(scope="module")
def loop_fn(lat):
    return lambda V: ct.feedback(lat.state_space(V, outputs=YAW), GAIN * np.eye(len(YAW)))


@pytest.fixture(scope="module")
def state_feedback(lat):
    # u = -k * yaw rate, as a state-feedback gain on [q, q'] (the yaw-rate rows of C, D = 0)
    sys = lat.state_space(80.0, outputs=YAW)
    assert np.all(np.asarray(sys.D) == 0)
    return closedloop.closed_loop(lat, GAIN * np.asarray(sys.C))


def test_callable_plant_has_the_model_critical_speed(lat):
    ref = articss.critical_speed(lat)
    got = articss.critical_speed(lambda V: lat.state_space(V))
    assert ref.speed_kmh is not None
    assert got.speed_kmh == pytest.approx(ref.speed_kmh, abs=TOL)
    assert got.frequency_hz == pytest.approx(ref.frequency_hz, rel=1e-4)
    # a bare StateSpace carries only the exported (signal-form) names
    assert got.largest_element == articss.signal_name(ref.largest_element)
    assert got.method == "dense"
    assert any("central differences" in n for n in got.notes)


def test_scan_method_on_a_family(lat):
    ref = articss.critical_speed(lat, 250, 400, method="scan")
    got = articss.critical_speed(lambda V: lat.state_space(V), 250, 400, method="scan")
    assert got.speed_kmh == pytest.approx(ref.speed_kmh, abs=TOL)
    assert got.notes and "central differences" in got.notes[0]


def test_second_order_matrices_callable(lat):
    ref = articss.critical_speed(lat)
    got = articss.critical_speed(family.speed_family(lat.matrices, labels=None))
    assert got.speed_kmh == pytest.approx(ref.speed_kmh, abs=TOL)


def test_feedback_loop_equals_closed_loop_lateral(lat, loop_fn, state_feedback):
    ref = articss.critical_speed(state_feedback)
    fam = articss.speed_family(loop_fn, name="yaw-rate feedback", labels=lat.dof_labels)
    got = articss.critical_speed(fam)
    assert got.speed_kmh == pytest.approx(ref.speed_kmh, abs=TOL)
    assert got.largest_element == ref.largest_element
    # negative yaw-rate feedback adds damping: the loop is faster than the passive train
    assert got.speed_kmh > articss.critical_speed(lat).speed_kmh + 10
    # a bare lambda is wrapped on the fly, with the same answer
    assert articss.critical_speed(loop_fn).speed_kmh == pytest.approx(got.speed_kmh, abs=TOL)


def test_modes_and_locus_of_a_family(lat, loop_fn, state_feedback):
    fam = articss.speed_family(loop_fn, name="yaw fb", labels=lat.dof_labels)
    V = 300 * KMH
    a, b = articss.modes(fam, V), articss.modes(state_feedback, V)
    assert len(a) == len(b)
    la = np.sort_complex(np.array([m.eigenvalue for m in a]))
    lb = np.sort_complex(np.array([m.eigenvalue for m in b]))
    np.testing.assert_allclose(la, lb, rtol=1e-8, atol=1e-8)
    assert a.labels == lat.dof_labels
    speeds = np.linspace(250, 450, 41) * KMH
    sl = locus.speed_locus(fam, speeds)
    ref = locus.speed_locus(state_feedback, speeds)
    assert sl.name == "yaw fb"
    np.testing.assert_allclose(np.sort(sl.spectral_abscissa()), np.sort(ref.spectral_abscissa()),
                               atol=1e-8)
    assert sl.critical.speed_kmh == pytest.approx(ref.critical.speed_kmh, abs=1e-6)


def test_labels_from_state_names(lat):
    fam = family.speed_family(lambda V: lat.state_space(V))
    assert fam.dof_labels == tuple(articss.signal_name(s) for s in lat.dof_labels)
    named = family.speed_family(lambda V: lat.state_space(V), labels=lat.dof_labels)
    assert named.dof_labels == lat.dof_labels  # dotted labels match the exported names
    assert fam.n_states == 2 * lat.n_dof
    with pytest.raises(family.FamilyError, match="not states"):
        family.speed_family(lambda V: lat.state_space(V), labels=["nope"])


def test_output_feedback_loop_uses_the_first_order_engine(lat):
    nu = len(lat.input_names)
    null = ct.ss(-np.eye(2), np.zeros((2, 2)), np.zeros((nu, 2)), np.zeros((nu, 2)))
    loop = design.OutputFeedbackLoop(lat, null, ["truck2.yaw_vel", "car2.y_acc"])
    got = articss.critical_speed(loop)  # auto: dense eigen-solves of the 2n + 2 state A(V)
    assert got.method == "dense"
    assert got.speed_kmh == pytest.approx(articss.critical_speed(lat).speed_kmh, abs=TOL)
    assert "exact" in got.notes[0]
    with pytest.raises(ValueError, match="second-order"):
        articss.critical_speed(loop, method="sparse")


BAD = {
    "not-a-system": (lambda lat: (lambda V: "plant"), "returned str"),
    "size-changes": (lambda lat: (lambda V: lat.state_space(V) if V < 60 else
                                  ct.rss(3, 1, 1)), "size must not change"),
    "raises": (lambda lat: (lambda V: 1 / 0), "raised ZeroDivisionError"),
    "discrete": (lambda lat: (lambda V: ct.ss(-0.5, 1, 1, 0, dt=0.1)), "discrete-time"),
    "non-finite": (lambda lat: (lambda V: ct.ss(np.nan if V > 60 else -1.0, 1, 1, 0)),
                   "non-finite"),
}


@pytest.mark.parametrize("case", list(BAD), ids=list(BAD))
def test_bad_callables_give_one_line_errors(lat, case):
    make, msg = BAD[case]
    with pytest.raises(family.FamilyError, match=msg) as err:
        articss.critical_speed(make(lat), 100, 400)
    assert "\n" not in str(err.value)
    assert isinstance(err.value, ValueError)


def test_non_families_are_refused(lat):
    with pytest.raises(TypeError, match="one speed"):
        articss.critical_speed(lat.state_space(80.0))
    with pytest.raises(TypeError, match="callable"):
        articss.modes(42, 80.0)
    with pytest.raises(ValueError, match="second-order"):
        articss.critical_speed(lambda V: lat.state_space(V), method="track")


def test_kmh_given_as_m_per_s_warns(lat):
    with pytest.warns(SpeedUnitWarning, match="1080 km/h"):
        articss.modes(lat, 300.0)
    with pytest.warns(SpeedUnitWarning, match="speed_locus"):
        locus.speed_locus(lat, np.linspace(200.0, 400.0, 5))
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpeedUnitWarning)
        articss.modes(lat, 300 * KMH)
        locus.speed_locus(lat, np.linspace(50.0, 600.0, 5) * KMH)  # the default range: quiet
        # a search beyond the record finds its modes without a warning
        articss.critical_speed(lat, 100, 800, method="scan", step_kmh=50)


def _yaw_loop(model):
    """plant= of a study: the point's lateral model under yaw-rate feedback (picklable)."""
    yaw = [f"truck{t.number}.yaw_vel" for t in model.consist.trucks]
    return lambda V: ct.feedback(model.state_space(V, outputs=yaw), GAIN * np.eye(len(yaw)))


def test_study_of_a_loop(lat):
    from articss.studies import sweeps as studies

    table = studies.sweep("conicity", [0.025, 0.035], n_cars=3, vmin_kmh=100, vmax_kmh=600,
                          n_jobs=1, plant=_yaw_loop)
    for lam, got in zip(table["conicity"], table["critical_speed_kmh"], strict=True):
        m = articss.lateral_model(articss.articulated(
            3, params=articss.load_parameters().replace(conicity=float(lam))))
        sys = m.state_space(80.0, outputs=[f"truck{k}.yaw_vel" for k in range(1, 5)])
        ref = articss.critical_speed(closedloop.closed_loop(m, GAIN * np.asarray(sys.C)), 100,
                                     600)
        assert got == pytest.approx(ref.speed_kmh, abs=TOL)


def test_interconnect_loop_with_controller_states(lat):
    """A dynamic controller closed with ct.interconnect: states prefixed by subsystem name."""
    ys = [f"truck{k}.yaw_vel" for k in range(1, 5)]

    def loop(V):
        P = lat.state_space(V, outputs=ys)
        # a first-order roll-off of the yaw-rate gain, 10 rad/s corner (2e5 N m s/rad static)
        K = ct.ss(-10 * np.eye(4), np.eye(4), -2e6 * np.eye(4), np.zeros((4, 4)),
                  inputs=P.output_labels, outputs=P.input_labels, name="ctrl")
        return ct.interconnect([P, K], inplist=[], outlist=P.output_labels, name="loop")

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # interconnect: the loop has no external inputs
        fam = articss.speed_family(loop, labels=lat.dof_labels)
        assert fam.dof_labels == lat.dof_labels and fam.n_states == 2 * lat.n_dof + 4
        res = articss.critical_speed(fam)
        # the same loop as one first-order model: plant and controller states, A(V) exact
        ref = design.OutputFeedbackLoop(lat, ct.ss(-10 * np.eye(4), np.eye(4),
                                                   -2e6 * np.eye(4), np.zeros((4, 4))), ys)
        assert res.speed_kmh == pytest.approx(articss.critical_speed(ref).speed_kmh, abs=TOL)
    assert res.largest_element in lat.dof_labels
