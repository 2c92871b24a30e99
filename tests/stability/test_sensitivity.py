"""Critical-speed sensitivities from eigenvalue derivatives (articss.stability.sensitivity)."""

import numpy as np
import pytest

import articss
from articss.plotting import tornado_plot
from articss.stability.sensitivity import critical_speed_derivative, sensitivities

KEYS = ["c_jtf", "k_px", "conicity", "m_w", "c_sy"]


@pytest.fixture(scope="module")
def sens(baseline_consist):
    return sensitivities(baseline_consist, keys=KEYS + ["i_cy"])


def _fd(consist, key, h):
    """Central finite difference of the bisected critical speed, km/h per unit."""
    p0 = consist.params
    v = p0[key]
    out = []
    for s in (1 + h, 1 - h):
        c = articss.articulated(10, params=p0.replace(**{key: v * s}))
        out.append(articss.critical_speed(c, vmin_kmh=250, vmax_kmh=400, tol_kmh=1e-6).speed_kmh)
    return (out[0] - out[1]) / (2 * h * v)


@pytest.mark.parametrize("key", KEYS)
def test_derivative_matches_finite_differences(sens, baseline_consist, key):
    # Tolerance: the central difference with h = 0.5 % has a truncation error O(h^2 V''') that
    # measured 1e-4 relative at h = 1 % and 5e-6 at h = 0.2 % for these keys (so ~3e-5 at
    # 0.5 %); the bisection tolerance 1e-6 km/h over a speed change of ~0.1-2 km/h adds < 2e-5.
    # The eigen-derivative side is exact up to the O(1e-8) matrix difference. 1e-3 leaves a
    # 30x margin yet would catch a wrong sign, a missing factor or a wrong mode.
    fd = _fd(baseline_consist, key, 0.005)
    assert sens[key].derivative_kmh == pytest.approx(fd, rel=1e-3)


def test_elasticity_definition(sens):
    for s in sens:
        assert s.elasticity == pytest.approx(s.value / sens.critical_speed_kmh * s.derivative_kmh)


def test_sorted_and_irrelevant(sens):
    e = [abs(s.elasticity) for s in sens]
    assert e == sorted(e, reverse=True)
    assert "i_cy" in sens.irrelevant  # a vertical-only key does not enter the lateral model
    assert sens.dlambda_dv.real > 0
    assert abs(sens.eigenvalue.real) < 1e-4
    assert sens.frequency_hz == pytest.approx(1.557, abs=0.02)


def test_all_keys_default(baseline_consist, baseline_critical):
    res = sensitivities(baseline_consist, critical=baseline_critical)
    keys = {s.key for s in res}
    assert {"k_py", "c_py", "k_px", "c_px", "k_sy", "c_sy", "c_jtm", "conicity", "m_w"} <= keys
    assert not keys & set(res.irrelevant)
    # Zero-valued keys (k_cx, c_cz, ...) have a derivative but zero elasticity.
    assert res["c_cz"].elasticity == 0.0
    assert np.isfinite(res["c_cz"].derivative_kmh)
    text = res.to_csv()
    assert text.splitlines()[0].startswith("key,value,unit,derivative_kmh,elasticity")


def test_single_key_helper(baseline_consist, sens):
    d = critical_speed_derivative(baseline_consist, "m_w")
    assert d == pytest.approx(sens["m_w"].derivative_kmh, rel=1e-3)


def test_no_critical_speed_raises(baseline_consist):
    with pytest.raises(ValueError, match="no critical speed"):
        sensitivities(baseline_consist, keys=["m_w"], vmin_kmh=50, vmax_kmh=200)


def test_tornado_returns_axes(sens):
    import matplotlib.pyplot as plt

    cplt = tornado_plot(sens, top=3)
    fig, ax = cplt.figure, cplt.axes[0, 0]
    assert len(ax.patches) == 3
    assert [t.get_text() for t in ax.get_yticklabels()][-1] == sens.items[0].key
    plt.close(fig)
