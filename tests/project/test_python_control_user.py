"""A control engineer's script: articss exports used through python-control calls only.

Build a consist, export it, index by signal names, close a loop with a ``control.tf``
controller through ``interconnect``, then run ``bode_plot``, ``frequency_response``,
``forced_response`` and the H2 norm on the exports, and check each against articss's own
computation of the same quantity (a second, independent path; no stored numbers).
"""

from __future__ import annotations

import control as ct
import matplotlib
import numpy as np
import pytest

import articss
from articss.models import feedback as closedloop
from articss.ride import norms
from articss.ride.response import discrete_response
from articss.ride.track import DiscreteIrregularity

matplotlib.use("Agg")

V = 250 / 3.6  # m/s
K_YAW = 4e4    # N m per rad/s of truck yaw rate


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(3))


@pytest.fixture(scope="module")
def plant(lat):
    # track alignment (m) and cross-level (rad) at the leading wheelset, then the yaw
    # actuators (N m); Padé delays (articss.models.track_input), outputs by their exported names
    return lat.state_space(V, delay="pade", outputs=["car2_floor_y_acc", "truck2_yaw_vel"])


def test_names_and_indexing(plant):
    assert plant.input_labels[:2] == ["track_alignment", "track_crosslevel"]
    assert "truck2_yaw_actuator" in plant.input_labels
    assert all(s.isidentifier() for s in plant.state_labels)
    siso = plant["car2_floor_y_acc", "track_alignment"]
    assert (siso.ninputs, siso.noutputs) == (1, 1)
    assert plant.pade_band.band_hz > 5.0  # the band this export is valid in (Hz)


def test_frequency_response_matches_articss(lat, plant):
    omega = np.logspace(-1, np.log10(2 * np.pi * 0.5 * plant.pade_band.band_hz), 60)
    siso = plant["car2_floor_y_acc", "track_alignment"]
    H_ct = ct.frequency_response(siso, omega).complex.ravel()
    # articss's second-order solve with the same Padé phases: equal to round-off
    H_pade = lat.frequency_response(V, omega=omega, outputs=["car2.floor_y_acc"],
                                    inputs="track_alignment", delay="pade",
                                    order=plant.pade_band.order).complex.ravel()
    np.testing.assert_allclose(H_ct, H_pade, rtol=1e-7, atol=1e-9 * np.abs(H_pade).max())
    # and with the exact delays, within the band (phase error < 0.1 rad per block, many
    # blocks in a chain: a few per cent at half the band)
    H_exact = lat.frequency_response(V, omega=omega, outputs=["car2.floor_y_acc"],
                                     inputs="track_alignment").complex.ravel()
    assert np.max(np.abs(H_ct - H_exact)) < 0.05 * np.abs(H_exact).max()
    cplt = ct.bode_plot(ct.frequency_response(siso, omega), Hz=True)
    assert isinstance(cplt, ct.ControlPlot)
    matplotlib.pyplot.close("all")


def test_yaw_rate_loop_by_interconnect_equals_articss_closed_loop(lat):
    # u2 = -k r2 on truck 2 by names, against articss's state-feedback model u = -K x
    P = lat.state_space(V)  # stability plant: yaw actuators in, states out
    ctrl = ct.tf([-K_YAW], [1], inputs="truck2_yaw_dot", outputs="truck2_yaw_actuator",
                 name="yaw_damper")
    loop = ct.interconnect([P, ctrl], inputs=["truck1_yaw_actuator"], outputs=["truck2_yaw"],
                           check_unused=False)
    K = np.zeros((len(lat.input_names), 2 * lat.n_dof))
    K[lat.input_names.index("truck2.yaw_actuator"), lat.n_dof + lat.dof_index("truck2.yaw")] \
        = K_YAW
    ref = closedloop.closed_loop(lat, K).state_space(V)
    p_ct = np.sort_complex(ct.poles(loop))
    p_ref = np.sort_complex(ct.poles(ref))
    np.testing.assert_allclose(p_ct, p_ref, rtol=1e-8, atol=1e-8)
    # negative yaw-rate feedback adds damping (right-handed actuator: the sum of the poles,
    # the trace of A, falls by k times the actuator's yaw acceleration per N m)
    assert ct.poles(loop).real.sum() < ct.poles(P).real.sum() - 1e-3


def test_forced_response_matches_exact_delay_simulation(lat, plant):
    # a long (60 m) alignment dip: its spectrum lies well inside the Padé band
    bump = DiscreteIrregularity("cosine-bump", 0.005, 60.0, start=5.0)
    t = np.arange(0.0, 8.0, 0.004)
    u = np.zeros((plant.ninputs, t.size))
    u[0] = bump.profile(V * t)
    res = ct.forced_response(plant, t, u)
    y = res.outputs[list(plant.output_labels).index("car2_floor_y_acc")]
    exact = discrete_response(lat, V, bump, t, ["car2.floor_y_acc"],
                              signal="track_alignment")["car2_floor_y_acc"]
    assert np.max(np.abs(y - exact)) < 0.02 * np.max(np.abs(exact))


def test_h2_norm_matches_articss_norms(lat):
    # white noise -> first-order alignment filter -> consist -> floor acceleration
    filt = ct.ss(ct.tf([1e-3], [1 / (2 * np.pi * 1.0), 1]), inputs="w",
                 outputs="track_alignment", name="filter")
    cons = lat.state_space(V, delay="pade", outputs=["car2_floor_y_acc"], forces=False)
    chain = ct.interconnect([filt, cons], inputs=["w"], outputs=["car2_floor_y_acc"],
                            check_unused=False)
    built = lat.state_space(V, delay="pade", outputs=["car2_floor_y_acc"], prefilter=filt,
                            forces=False)
    h2_articss = norms.h2_norm(built)
    assert norms.h2_norm(chain) == pytest.approx(h2_articss, rel=1e-8)
    pytest.importorskip("slycot")
    assert ct.norm(chain, 2) == pytest.approx(h2_articss, rel=1e-6)
