"""Lateral ride and comfort (issue 10): combined track signals, H2 and time-domain checks,
EN 12299 N_MV, the ``ride --lateral`` and ``comfort`` commands."""

import dataclasses
import json

import numpy as np
import pytest

import articss
from articss import cli
from articss.models.vertical import vertical_model
from articss.ride import weighting as ride
from articss.ride.comfort import lateral_spectra, mean_comfort
from articss.ride.response import h2_rms, random_response, response_psd, rms, third_octave_response
from articss.ride.track import ERRICrossLevelSpectrum, track_spectrum

V250 = 250 / 3.6
V300 = 300 / 3.6
OUTS = ["car1.floor_y_acc", "car2.floor_y_acc", "car3.floor_front_y_acc"]


@pytest.fixture(scope="module")
def lat3():
    return articss.lateral_model(articss.articulated(3))


@pytest.fixture(scope="module")
def erri():
    return lateral_spectra("erri-low")


# ---------------------------------------------------------------------- combined signals
def test_combination_is_the_sum_of_single_signal_psds(lat3, erri):
    f = np.linspace(0.0, 30.0, 601)
    both = response_psd(lat3, V250, erri, f, OUTS)
    a = response_psd(lat3, V250, erri["track_alignment"], f, OUTS, signal="track_alignment")
    c = response_psd(lat3, V250, erri["track_crosslevel"], f, OUTS, signal="track_crosslevel")
    np.testing.assert_allclose(both.psd, a.psd + c.psd, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(both.contributions[0], a.psd)
    np.testing.assert_array_equal(both.contributions[1], c.psd)
    assert both.signals == ("track_alignment", "track_crosslevel")
    # and the mean squares add (uncorrelated signals): RMS, Wd RMS, third octaves
    r, ra, rc = (x.rms((0.0, 30.0)) for x in (both, a, c))
    for o in OUTS:
        assert r[o] ** 2 == pytest.approx(ra[o] ** 2 + rc[o] ** 2, rel=1e-12)
    t = third_octave_response(lat3, V250, erri, OUTS, 1.0, 20.0, n_points=2001)
    ta = third_octave_response(lat3, V250, erri["track_alignment"], OUTS, 1.0, 20.0,
                               n_points=2001, signal="track_alignment")
    tc = third_octave_response(lat3, V250, erri["track_crosslevel"], OUTS, 1.0, 20.0,
                               n_points=2001, signal="track_crosslevel")
    np.testing.assert_allclose(t.rms ** 2, ta.rms ** 2 + tc.rms ** 2, rtol=1e-12)
    assert rms(lat3, V250, erri, OUTS, (0.0, 30.0), 601) == pytest.approx(r, rel=1e-12)


def test_crosslevel_height_difference_is_converted_with_the_semi_gauge(lat3):
    """A rail-height-difference spectrum (m) drives the angle input through 1/(2a)."""
    f = np.linspace(0.1, 20.0, 200)
    a = lat3.consist.trucks[0].values["a"]
    dz = ERRICrossLevelSpectrum("low")
    phi = ERRICrossLevelSpectrum("low", quantity="angle", half_spacing=a)
    r_dz = response_psd(lat3, V250, dz, f, OUTS, signal="track_crosslevel")
    r_phi = response_psd(lat3, V250, phi, f, OUTS, signal="track_crosslevel")
    np.testing.assert_allclose(r_dz.psd, r_phi.psd, rtol=1e-12)
    h_dz = h2_rms(lat3, V250, dz, OUTS[:1], order=4, weighting="Wd",
                  signal="track_crosslevel")
    h_phi = h2_rms(lat3, V250, phi, OUTS[:1], order=4, weighting="Wd",
                   signal="track_crosslevel")
    assert h_dz[OUTS[0]] == pytest.approx(h_phi[OUTS[0]], rel=1e-10)
    # an angle spectrum is used as given: b0 = 0.75 m instead of a differs by (a/b0)^2
    b0 = dataclasses.replace(dz, quantity="angle")
    r_b0 = response_psd(lat3, V250, b0, f, OUTS, signal="track_crosslevel")
    np.testing.assert_allclose(r_b0.psd, r_phi.psd * (a / 0.75) ** 2, rtol=1e-12)


def test_vertical_calls_unchanged():
    """The single-spectrum calls give the numbers they gave before the mappings (recorded)."""
    vm = vertical_model(articss.articulated(3))
    spec = track_spectrum("erri-low")
    r = rms(vm, V300, spec, ["car2.z_acc", "joint2.z_acc"])
    assert r["car2.z_acc"] == pytest.approx(0.2080224838416076, rel=1e-12)
    assert r["joint2.z_acc"] == pytest.approx(0.4281325020354144, rel=1e-12)
    f = np.linspace(0.0, 50.0, 501)
    one = response_psd(vm, V300, spec, f, ["car2.z_acc"])
    mapped = response_psd(vm, V300, {"z_track": spec}, f, ["car2.z_acc"])
    np.testing.assert_array_equal(one.psd, mapped.psd)


@pytest.mark.parametrize("call, match", [
    (lambda m, s: response_psd(m, V250, s, [0, 1], OUTS, signal="track_alignment"), "not both"),
    (lambda m, s: response_psd(m, V250, {}, [0, 1], OUTS), "empty"),
    (lambda m, s: response_psd(m, V250, {"z_track": s["track_alignment"]}, [0, 1], OUTS),
     "unknown track signal"),
], ids=["both", "empty", "signal"])
def test_bad_mappings(lat3, erri, call, match):
    with pytest.raises(ValueError, match=match):
        call(lat3, erri)


# ---------------------------------------------------------------------- H2 = PSD integral
def test_h2_norm_equals_psd_integral_lateral_wd(lat3, erri):
    """Padé (order 6 per gap) H2 norm of the Wd-weighted lateral floor acceleration on ERRI
    alignment + cross-level (rational, finite H2) equals the exact-delay PSD integral.

    Measured agreement at order 6: 3e-5 (4e-4 allowed; order 4 gives 1.5e-4, order 8 3e-6).
    """
    f = np.linspace(0.0, 150.0, 30001)
    psd = response_psd(lat3, V250, erri, f, OUTS)
    integral = psd.weighted_rms("Wd", (0.0, 150.0))
    h2 = h2_rms(lat3, V250, erri, OUTS, order=6, weighting="Wd")
    for o in OUTS:
        assert h2[o] == pytest.approx(integral[o], rel=4e-4)
    # the variances of the single-signal filters add up to the combined one
    ha = h2_rms(lat3, V250, erri["track_alignment"], OUTS[:1], weighting="Wd")
    hc = h2_rms(lat3, V250, erri["track_crosslevel"], OUTS[:1], weighting="Wd",
                signal="track_crosslevel")
    assert h2[OUTS[0]] ** 2 == pytest.approx(ha[OUTS[0]] ** 2 + hc[OUTS[0]] ** 2, rel=1e-9)


# ---------------------------------------------------------------------- time = spectrum
def test_time_domain_rms_matches_spectral_rms(lat3, erri):
    """RMS of a simulated random track (Rayleigh amplitudes, 100 s) against the spectral RMS
    over the profile's band.

    Bound: 3 standard deviations of the RMS over the record of a stationary Gaussian signal,
    ``ride.gaussian_window_rms(..., window=100).relative_sd`` (about 7 % here, from the
    autocorrelation of the weighted PSD), so a failure has < 0.3 % probability per output
    for a correct model.
    """
    T, dt = 100.0, 0.005
    f = np.linspace(0.0, 100.0, 20001)
    sim = random_response(lat3, V250, erri, T, 3, dt=dt, outputs=OUTS, amplitudes="rayleigh")
    aw = ride.weighted_time_history(sim.t, sim.y, "Wd")
    t_rms = np.sqrt(np.mean(aw ** 2, axis=1))
    psd = response_psd(lat3, V250, erri, f, OUTS)
    wpsd = psd.psd * ride.weighting_magnitude("Wd", f) ** 2
    est = ride.gaussian_window_rms(f, wpsd, T, band=(1.0 / T, 0.5 / dt))
    assert np.all(est.relative_sd < 0.1)
    assert np.all(np.abs(t_rms / est.rms - 1.0) < 3.0 * est.relative_sd)


def test_time_domain_single_signal_deterministic_is_tight(lat3, erri):
    """With deterministic amplitudes and one signal, the record's mean square is the band
    integral up to the time step (1 % allowed)."""
    T, dt = 40.0, 0.005
    spec = erri["track_alignment"]
    sim = random_response(lat3, V250, spec, T, 5, dt=dt, outputs=OUTS[:2],
                          amplitudes="deterministic")
    f = np.linspace(1.0 / T, 0.5 / dt, 20001)
    spectral = response_psd(lat3, V250, spec, f, OUTS[:2]).rms((1.0 / T, 0.5 / dt))
    t_rms = sim.rms()
    for o in OUTS[:2]:
        assert t_rms[o] == pytest.approx(spectral[o], rel=0.01)


def test_gaussian_window_rms_against_monte_carlo():
    """Spread and P95 of 5-s RMS values of a synthetic Gaussian signal (band 0.5-3 Hz)."""
    rng = np.random.default_rng(7)
    dt, n = 0.01, 400_000  # 4000 s: 800 windows
    fk = np.fft.rfftfreq(n, dt)
    G = np.where((fk > 0.5) & (fk < 3.0), 0.04, 0.0)  # (m/s^2)^2/Hz
    df = fk[1]
    X = (rng.normal(size=fk.size) + 1j * rng.normal(size=fk.size)) * np.sqrt(G * df / 4)
    x = np.fft.irfft(X, n=n) * n
    t = np.arange(n) * dt
    w = ride.window_rms(t, x, 5.0)
    f = np.linspace(0.0, 5.0, 5001)
    est = ride.gaussian_window_rms(f, np.where((f > 0.5) & (f < 3.0), 0.04, 0.0), 5.0)
    assert est.rms == pytest.approx(np.sqrt(0.04 * 2.5), rel=2e-3)
    assert est.dof == pytest.approx(2 * 2.5 * 5.0, rel=0.05)  # 2 B T for a flat band
    assert np.std(w) / np.mean(w) == pytest.approx(est.relative_sd, rel=0.15)
    assert np.percentile(w, 95) == pytest.approx(est.percentile, rel=0.03)


def test_wd_check_values():
    """ISO 2631-1 Wd check values of the standards notes (3-decimal tables)."""
    f = [1.0, 2.0, 4.0, 8.0]
    np.testing.assert_allclose(ride.weighting_magnitude("Wd", f), [1.011, 0.890, 0.512, 0.253],
                               atol=1e-3)


def test_comfort_index_and_scale():
    assert ride.mean_comfort_index(0.0, 0.1, 0.1) == pytest.approx(6 * np.sqrt(0.02))
    assert ride.mean_comfort_index(0.03, 0.04, 0.0) == pytest.approx(0.3)
    assert [ride.comfort_rating(x) for x in (0.5, 1.5, 3.0, 4.5, 6.0)] == [
        "very comfortable", "comfortable", "medium", "uncomfortable", "very uncomfortable"]
    assert ride.sperling_rating(2.4) == "more pronounced but not unpleasant"
    with pytest.raises(ValueError):
        ride.mean_comfort_index(-1.0, 0.0, 0.0)


def test_weighted_time_history_is_parseval_consistent():
    t = np.arange(20000) * 0.005
    rng = np.random.default_rng(2)
    a = rng.normal(size=t.size)
    aw = ride.weighted_time_history(t, a, "Wd")
    X = np.fft.rfft(a)
    f = np.fft.rfftfreq(t.size, 0.005)
    expect = np.sum(np.abs(X * ride.weighting_magnitude("Wd", f)) ** 2 * np.where(
        (f == 0) | (f == f[-1]), 1, 2)) / t.size ** 2
    assert np.mean(aw ** 2) == pytest.approx(expect, rel=1e-10)
    w = ride.window_rms(t, aw, 5.0)
    assert w.shape == (20,)


def test_mean_comfort_short(lat3):
    vm = vertical_model(articss.articulated(3))
    res = mean_comfort(lat3, vm, V250, "erri-low", duration=30.0, seed=4)
    d = res.to_dict()
    assert set(d["nmv"]) == {"car1", "car2", "car3"}
    assert "lower bound" in d["longitudinal"]
    for c in res.cars:
        ay, az = d["a_yp95_m_s2"][c], d["a_zp95_m_s2"][c]
        assert d["nmv"][c] == pytest.approx(6 * np.hypot(ay, az))
        assert d["nmv_spectral_rms"][c] == pytest.approx(
            6 * np.hypot(d["y_wd_rms_m_s2"][c], d["z_wb_rms_m_s2"][c]))
        # the P95 of the 5-s RMS lies above the long-run RMS
        assert d["a_yp95_spectral_m_s2"][c] > d["y_wd_rms_m_s2"][c]
        assert d["nmv_spectral_p95"][c] > d["nmv_spectral_rms"][c]
    with pytest.raises(ValueError, match="window"):
        mean_comfort(lat3, vm, V250, "erri-low", duration=2.0)


# ---------------------------------------------------------------------- CLI
def run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_ride_lateral_json(capsys):
    rc, out, _ = run(capsys, "ride", "--lateral", "--track", "erri-low", "--speed-kmh", "300",
                     "--cars", "3", "--json")
    obj = json.loads(out)
    assert rc == 0
    assert {"speed_kmh", "track", "y_acc_rms_m_s2", "y_acc_wd_rms_m_s2"} <= set(obj)
    assert obj["speed_kmh"] == 300 and obj["track"] == "erri-low"
    assert set(obj["y_acc_wd_rms_m_s2"]) == {"car1", "car2", "car3"}
    for c in ("car1", "car2", "car3"):
        parts = obj["y_acc_wd_rms_by_signal_m_s2"]
        assert obj["y_acc_wd_rms_m_s2"][c] ** 2 == pytest.approx(
            parts["track_alignment"][c] ** 2 + parts["track_crosslevel"][c] ** 2, rel=1e-9)
    assert len(obj["third_octave"]["centre_hz"]) == len(
        obj["third_octave"]["iso_reduced_comfort_1h_m_s2"])


def test_documented_number_wd_300(capsys):
    """docs/lateral-ride.md: `articss ride --lateral --track erri-low --speed-kmh 300 --json`,
    car1 Wd RMS 0.267 m/s², car10 1.012 m/s² (10-car baseline)."""
    rc, out, _ = run(capsys, "ride", "--lateral", "--track", "erri-low", "--speed-kmh", "300",
                     "--json")
    obj = json.loads(out)
    assert rc == 0
    assert obj["y_acc_wd_rms_m_s2"]["car1"] == pytest.approx(0.267, abs=5e-4)
    assert obj["y_acc_wd_rms_m_s2"]["car10"] == pytest.approx(1.012, abs=5e-4)


def test_comfort_json(capsys):
    rc, out, _ = run(capsys, "comfort", "--track", "erri-low", "--speed-kmh", "250",
                     "--cars", "3", "--duration", "20", "--json")
    obj = json.loads(out)
    assert rc == 0
    assert set(obj["nmv"]) == {"car1", "car2", "car3"}
    assert {"a_yp95_m_s2", "a_zp95_m_s2", "sperling_lateral", "ratings", "longitudinal",
            "nmv_spectral_p95"} <= set(obj)
    assert obj["settings"]["n_windows"] == 4


@pytest.mark.parametrize("argv, needle", [
    (["--track", "fra9"], "fra9"),
    (["--band", "50,10"], "--band"),
    (["--band", "x"], "--band"),
    (["--speed-kmh", "-1"], "--speed-kmh"),
    (["--track", "seed5"], "erri-low"),
    (["--track", "chinese"], "crosslevel"),
], ids=["track", "band", "band-text", "speed", "vertical-only", "no-crosslevel"])
@pytest.mark.parametrize("command", [["ride", "--lateral"], ["comfort"]])
def test_bad_input_one_line(capsys, command, argv, needle):
    rc, _, err = run(capsys, *command, *argv)
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv", [["--band", "50,10"], ["--band", "a,b"], ["--track", "fra9"],
                                  ["--speed-kmh", "0"]])
def test_errors_identical_to_ride(capsys, argv):
    errs = [run(capsys, *cmd, *argv)[2] for cmd in (["ride"], ["ride", "--lateral"],
                                                     ["comfort"])]
    assert errs[0] == errs[1] == errs[2]


def test_documented_number_nmv_200(capsys):
    """docs/lateral-ride.md: `articss comfort --track erri-low --speed-kmh 200 --json`
    (seed 1, 300 s), car1 N_MV 1.11 (spectral 1.17), car10 1.38, a lower bound."""
    rc, out, _ = run(capsys, "comfort", "--track", "erri-low", "--speed-kmh", "200", "--json")
    obj = json.loads(out)
    assert rc == 0
    assert obj["nmv"]["car1"] == pytest.approx(1.11, abs=5e-3)
    assert obj["nmv"]["car10"] == pytest.approx(1.38, abs=5e-3)
    assert obj["nmv_spectral_p95"]["car1"] == pytest.approx(1.17, abs=5e-3)
    assert "lower bound" in obj["longitudinal"]
