"""Tests of articss.models.delays: state-space Padé blocks, per-gap cascades, exact delay
responses."""

import control
import numpy as np
import pytest

from articss.models.delays import (
    delay_cascade,
    delay_frequency_response,
    pade_frequency_response,
    pade_phase_limit,
    pade_poles,
    pade_ss,
)


@pytest.mark.parametrize("order", [1, 2, 4, 6, 10, 20, 30], ids=lambda m: f"order{m}")
def test_pade_ss_allpass_and_phase(order):
    tau = 0.23
    sys = pade_ss(tau, order)
    assert sys.nstates == order
    assert np.all(np.real(np.linalg.eigvals(sys.A)) < 0)
    x = np.linspace(0.01, 3 * order + 5, 400)  # omega*tau
    H = sys(1j * x / tau)
    # Exact all-pass by construction (sections are lossless), whatever the order.
    np.testing.assert_allclose(np.abs(H), 1.0, atol=1e-9)
    lim = pade_phase_limit(order, 0.1)
    ok = x < lim
    err = np.abs(np.angle(H[ok] * np.exp(1j * x[ok])))
    assert err.max() < 0.1 + 1e-9
    # ... and it does fail beyond the limit (the test can discriminate).
    assert np.abs(np.angle(H[x > 1.3 * lim] * np.exp(1j * x[x > 1.3 * lim]))).max() > 0.1


@pytest.mark.parametrize("order", [1, 3, 5], ids=lambda m: f"order{m}")
def test_pade_ss_equals_control_pade(order):
    tau = 0.2
    num, den = control.pade(tau, order)
    w = np.logspace(-1, 2.5, 60)
    ref = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    np.testing.assert_allclose(pade_ss(tau, order)(1j * w), ref, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(pade_frequency_response(tau, order, w), ref, rtol=1e-9,
                               atol=1e-12)


def test_pade_poles_unit_delay_low_order():
    # [1/1]: (1 - s/2)/(1 + s/2): pole -2; [2/2]: poles -3 +- j sqrt(3).
    np.testing.assert_allclose(pade_poles(1), [-2.0])
    np.testing.assert_allclose(np.sort_complex(pade_poles(2)), [-3 - 1j * np.sqrt(3),
                                                                -3 + 1j * np.sqrt(3)])


def test_delay_cascade_outputs():
    gaps = [0.03, 0.229, 0.03]
    sys = delay_cascade(gaps, 6, input_name="z", output_names=["a", "b", "c", "d"])
    assert sys.nstates == 18
    assert list(sys.input_labels) == ["z"] and list(sys.output_labels) == ["a", "b", "c", "d"]
    w = np.linspace(0.1, 20.0, 50)  # omega * sum(gaps) < 6: well inside the per-gap limits
    H = sys.frequency_response(w).complex[:, 0, :]
    ref = delay_frequency_response(np.cumsum([0.0, *gaps]), w)
    np.testing.assert_allclose(H[0], 1.0)
    np.testing.assert_allclose(H, ref, atol=2e-4)


def test_zero_gap_is_unit_gain():
    sys = delay_cascade([0.0, 0.1], 4)
    assert sys.nstates == 4
    np.testing.assert_allclose(sys(1j * 3.0)[1, 0], 1.0)


def test_per_gap_beats_per_absolute_delay():
    """A 10-car set: 22 wheelsets, last delay 2.6 s at 300 km/h. At 3 Hz a per-gap order-6
    cascade is accurate, a single order-20 block for the absolute delay is not."""
    v = 300 / 3.6
    x = np.cumsum([0.0] + [2.5, 19.1] * 10 + [2.5])[:22]
    gaps = np.diff(x) / v
    w = np.array([2 * np.pi * 3.0])
    exact = np.exp(-1j * w * x[-1] / v)
    casc = delay_cascade(gaps, 6)(1j * w[0])[-1, 0]
    single = pade_frequency_response(x[-1] / v, 20, w)[0]
    assert abs(casc - exact) < 0.01
    assert abs(single - exact) > 0.3


def test_delay_frequency_response_values():
    H = delay_frequency_response([0.0, 0.5], [0.0, np.pi])
    np.testing.assert_allclose(H, [[1, 1], [1, -1j]], atol=1e-15)


@pytest.mark.parametrize(
    "args",
    [(0.1, 0), (0.1, -2), (0.1, 2.5), (-0.1, 3), (float("nan"), 3), (float("inf"), 3)],
    ids=["order0", "order-neg", "order-float", "tau-neg", "tau-nan", "tau-inf"],
)
def test_bad_arguments(args):
    with pytest.raises(ValueError):
        pade_ss(*args)


def test_bad_cascade_names():
    with pytest.raises(ValueError, match="output names"):
        delay_cascade([0.1], 2, output_names=["only_one"])
