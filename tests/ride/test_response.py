"""Tests of articss.ride.response: PSD/RMS, H2 norms, discrete and random time responses."""

import numpy as np
import pytest

import articss
from articss.models.vertical import vertical_model
from articss.ride import response
from articss.ride.response import (
    consist_rms,
    discrete_response,
    h2_rms,
    random_response,
    response_psd,
    rms,
    third_octave_response,
)
from articss.ride.track import DiscreteIrregularity, track_spectrum

V300 = 300 / 3.6
BODY = ["car1.z_acc", "car6.z_acc", "car10.z_acc", "car6.pitch_acc", "joint11.z_acc"]


@pytest.fixture(scope="module")
def model10():
    return vertical_model(articss.articulated(10))


@pytest.fixture(scope="module")
def seed6():
    return track_spectrum("seed6")


def test_psd_is_h2_times_track(model10, seed6):
    f = np.linspace(0.0, 30.0, 301)
    r = response_psd(model10, V300, seed6, f, ["car6.z", "car6.z_acc"])
    H = model10.frequency_response(V300, frequencies_hz=f, outputs=["car6.z"]).frdata[0, 0]
    np.testing.assert_allclose(r.psd[0], np.abs(H) ** 2 * seed6.temporal_hz(f, V300))
    np.testing.assert_allclose(r.psd[1], (2 * np.pi * f) ** 4 * r.psd[0], rtol=1e-12)


def test_h2_rms_matches_exact_spectral_integral(model10, seed6):
    """Per-gap Padé, order 6: the H2 norm (all frequencies) vs the exact-delay PSD integral."""
    f = np.concatenate([np.linspace(0.0, 20.0, 10001), np.geomspace(20.002, 3000.0, 20000)])
    exact = response_psd(model10, V300, seed6, f, BODY).rms((0.0, 3000.0))
    h2 = h2_rms(model10, V300, seed6, BODY, order=6)
    for name in BODY:
        assert h2[name] == pytest.approx(exact[name], rel=5e-3), name
    # control.norm gives the same number (one output: it is slow on 200 states)
    one = h2_rms(model10, V300, seed6, ["car6.z_acc"], order=6, method="control")
    assert one["car6.z_acc"] == pytest.approx(h2["car6.z_acc"], rel=1e-6)
    # order 2 is visibly worse for the inner cars (the test can fail)
    h2_low = h2_rms(model10, V300, seed6, ["car6.z_acc"], order=2)
    assert abs(h2_low["car6.z_acc"] / exact["car6.z_acc"] - 1) > 0.01


def test_h2_weighted_is_finite_and_smaller(model10, seed6):
    plain = h2_rms(model10, V300, seed6, ["car6.z_acc"])["car6.z_acc"]
    wk = h2_rms(model10, V300, seed6, ["car6.z_acc"], weighting="Wk")["car6.z_acc"]
    assert np.isfinite(wk) and 0.3 * plain < wk < plain


def test_h2_infinite_is_an_error(model10):
    # FRA spectra have a pole at s = 0 (1/Omega^2): the displacement variance is infinite.
    fra = track_spectrum("fra6")
    with pytest.raises(ValueError):
        h2_rms(model10, V300, fra, ["car6.z"])


def test_consist_rms_rear_larger(model10, seed6):
    r = consist_rms(model10, V300, seed6, n_points=2001)
    assert r["bounce"]["car10"] > r["bounce"]["car6"]
    assert r["joint"]["joint11"] == max(r["joint"].values())
    assert set(r) == {"bounce", "pitch", "joint"} and len(r["joint"]) == 11


def test_third_octave_adds_up(model10, seed6):
    names = ["car1.z_acc"]
    to = third_octave_response(model10, V300, seed6, names, fmin=0.5, fmax=40.0)
    lo, hi = to.bands.lower[0], to.bands.upper[-1]
    total = rms(model10, V300, seed6, names, band=(lo, hi), n_points=20001)["car1.z_acc"]
    assert np.sqrt(np.sum(to.rms[0] ** 2)) == pytest.approx(total, rel=2e-3)


def test_discrete_bump_vs_frequency_domain(model10):
    """Time simulation (exact delays per wheelset) = inverse FFT of H(f) U(f)."""
    irr = DiscreteIrregularity("cosine-bump", 0.01, 10.0, start=5.0)
    dt = 0.002
    t = np.arange(0.0, 40.0, dt)  # long enough for the response to die out (no wrap-around)
    outs = ["car6.z", "car6.z_acc", "joint11.z", "truck6.pitch"]
    td = discrete_response(model10, V300, irr, t, outputs=outs)
    U = np.fft.rfft(irr.profile(V300 * t))
    f = np.fft.rfftfreq(t.size, dt)
    H = model10.frequency_response(V300, frequencies_hz=f, outputs=outs).frdata[:, 0, :]
    y = np.fft.irfft(H * U[None, :], n=t.size)
    for i, name in enumerate(outs):
        err = np.abs(td[name] - y[i]).max() / np.abs(y[i]).max()
        assert err < 2e-3, (name, err)
    # every wheelset saw the same bump, the last one 2.6 s later; all return to rest
    assert td.inputs[-1].min() == pytest.approx(-0.01, abs=1e-4)
    assert abs(td["car6.z"][-1]) < 1e-6


@pytest.mark.parametrize("kind", ["rectified-sine", "sine-section"], ids=["rect", "step"])
def test_discrete_linearity(model10, kind):
    t = np.arange(0.0, 5.0, 0.005)
    a = discrete_response(model10, V300, DiscreteIrregularity(kind, 0.01, 5.0), t, ["car1.z"])
    b = discrete_response(model10, V300, DiscreteIrregularity(kind, -0.03, 5.0), t, ["car1.z"])
    np.testing.assert_allclose(b["car1.z"], -3 * a["car1.z"], atol=1e-12)


def test_random_track_deterministic_amplitudes(model10, seed6):
    """Periodic profile, deterministic amplitudes: the steady-state mean square over one period
    is the spectral integral over the profile's band (no statistical error)."""
    dt, T = 0.005, 60.0
    outs = ["car6.z_acc", "car10.z_acc", "joint11.z_acc"]
    r = random_response(model10, V300, seed6, T, seed=3, dt=dt, outputs=outs,
                        amplitudes="deterministic")
    band = (V300 / (V300 * T), V300 / (2 * V300 * dt))
    ref = rms(model10, V300, seed6, outs, band=band, n_points=20001)
    got = r.rms()
    for name in outs:
        assert got[name] == pytest.approx(ref[name], rel=0.01), name


def test_random_track_rayleigh_within_statistical_error(model10, seed6):
    """Gaussian profile: each Fourier component's power is exponential (variance = mean^2), so
    the relative standard deviation of the mean square is sqrt(sum w_k^2)/sum w_k."""
    dt, T, name = 0.005, 60.0, "car10.z_acc"
    r = random_response(model10, V300, seed6, T, seed=11, dt=dt, outputs=[name])
    f_k = np.arange(1, int(T / (2 * dt))) / T
    w_k = response_psd(model10, V300, seed6, f_k, [name]).psd[0] / T
    ms_ref, rel_sd = w_k.sum(), np.sqrt((w_k**2).sum()) / w_k.sum()
    ms = r.rms()[name] ** 2
    assert abs(ms / ms_ref - 1) < 4 * rel_sd
    assert rel_sd < 0.15  # the test has teeth: a 30 % error would fail


BAD = {
    "speed": lambda m, s: rms(m, -1.0, s, ["car1.z"]),
    "band": lambda m, s: rms(m, V300, s, ["car1.z"], band=(10.0, 5.0)),
    "grid": lambda m, s: response_psd(m, V300, s, [1.0, 0.5], ["car1.z"]),
    "output": lambda m, s: rms(m, V300, s, ["car1.zz"]),
    "order": lambda m, s: h2_rms(m, V300, s, ["car1.z"], order=0),
    "time-grid": lambda m, s: discrete_response(
        m, V300, DiscreteIrregularity("cosine-bump", 0.01, 5.0), [0.0, 0.1, 0.3]),
    "duration": lambda m, s: random_response(m, V300, s, -1.0),
}


@pytest.mark.parametrize("call", BAD.values(), ids=BAD.keys())
def test_bad_input(model10, seed6, call):
    with pytest.raises(ValueError):
        call(model10, seed6)


def test_docstrings():
    import inspect

    for name in response.__all__:
        obj = getattr(response, name)
        fns = [obj] if inspect.isfunction(obj) else [
            m for k, m in vars(obj).items() if inspect.isfunction(m) and not k.startswith("_")]
        for fn in fns:
            doc = inspect.getdoc(fn) or ""
            assert "Returns\n-------" in doc, name
            if [p for p in inspect.signature(fn).parameters if p != "self"]:
                assert "Parameters\n----------" in doc, name


# ---------------------------------------------------------------------- python-control data
def test_time_response_is_python_control_data(model10, seed6):
    import control

    t = np.arange(0.0, 3.0, 0.005)
    outs = ["car6.z", "car6.z_acc"]
    irr = DiscreteIrregularity("cosine-bump", 0.01, 10.0, start=5.0)
    td = discrete_response(model10, V300, irr, t, outputs=outs)
    assert isinstance(td, control.TimeResponseData)
    assert list(td.output_labels) == ["car6_z", "car6_z_acc"]
    track = model10.track_inputs()
    assert list(td.input_labels) == [articss.signal_name(n) for n in track.names]
    assert "cosine-bump" in td.title and td.sysname == model10.system_name(V300)
    # python-control's names index the data; articss's dotted names still do
    np.testing.assert_array_equal(td.outputs["car6_z_acc"], td.y[1])
    np.testing.assert_array_equal(td["car6.z_acc"], td.y[1])
    np.testing.assert_array_equal(td["car6_z"], td.y[0])
    assert td.output_names == tuple(outs)
    assert td.u.shape == (len(track.names), t.size) and td.inputs.shape == td.u.shape
    tt, yy = td  # python-control's legacy unpacking
    np.testing.assert_array_equal(tt, t)
    np.testing.assert_array_equal(yy, td.y)
    cplt = control.time_response_plot(td)
    assert isinstance(cplt, control.ControlPlot) and cplt.axes.shape == (2, 1)  # outputs only
    np.testing.assert_array_equal(cplt.lines[1, 0][0].get_ydata(), td.y[1])
    assert cplt.axes[0, 0].get_ylabel() == "car6_z"
    with pytest.raises(KeyError, match="no output"):
        td["car7.z"]
    r = random_response(model10, V300, seed6, 4.0, seed=1, dt=0.01, warmup=1.0,
                        outputs=["car1.z_acc"])
    assert isinstance(r, control.TimeResponseData) and r.t[0] == 0.0
    assert r.y.shape == (1, 400) and r.u.shape == (len(track.names), 400)
    assert "random track" in r.title
    assert set(r.rms()) == {"car1.z_acc"}
