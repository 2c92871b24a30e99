"""Tests of articss.ride.weighting: PSD/RMS helpers, third octaves, ISO weightings, comfort
indices."""

import inspect
import math

import control
import numpy as np
import pytest
from scipy import integrate

from articss.ride import weighting as ride
from articss.ride.weighting import (
    iso2631_reduced_comfort,
    iso_weighting,
    iso_weighting_tf,
    psd_from_transfer,
    rms_from_psd,
    sperling,
    third_octave_bands,
    third_octave_rms,
    weighted_rms,
    weighting_magnitude,
)

# ---------------------------------------------------------------------------------------------
# rms_from_psd / psd_from_transfer
# ---------------------------------------------------------------------------------------------
F = np.linspace(0.0, 60.0, 241)  # 0.25 Hz grid


@pytest.mark.parametrize("band", [(0.0, 50.0), (1.1, 7.37), (2.0, 3.0), (0.1, 0.2)],
                         ids=["default", "off-grid", "on-grid", "inside-one-interval"])
def test_rms_constant_psd(band):
    c = 3.0e-3
    assert rms_from_psd(F, np.full_like(F, c), band) == pytest.approx(
        math.sqrt(c * (band[1] - band[0])), rel=1e-12)


@pytest.mark.parametrize("band", [(0.0, 50.0), (1.13, 33.3)], ids=["default", "off-grid"])
def test_rms_linear_psd_exact(band):
    """Trapezoid with interpolated edges integrates piecewise-linear PSDs exactly."""
    psd = 2.0 + 0.5 * F
    lo, hi = band
    expected = 2.0 * (hi - lo) + 0.25 * (hi**2 - lo**2)
    assert rms_from_psd(F, psd, band) ** 2 == pytest.approx(expected, rel=1e-12)


def test_rms_vectorised_over_leading_axes():
    psd = np.stack([np.full_like(F, 1.0), np.full_like(F, 4.0)])
    np.testing.assert_allclose(rms_from_psd(F, psd, (0, 10)), [math.sqrt(10), math.sqrt(40)])


def test_rms_band_outside_grid():
    f = np.linspace(0.5, 40.0, 80)
    with pytest.raises(ValueError, match="beyond the frequency grid"):
        rms_from_psd(f, np.ones_like(f))
    assert rms_from_psd(f, np.ones_like(f), outside="zero") == pytest.approx(math.sqrt(39.5))


def test_psd_from_transfer():
    f = np.linspace(0.1, 10, 50)
    sys = control.tf([1.0], [1.0, 2.0])
    h = sys(2j * np.pi * f)
    s_in = np.full_like(f, 0.3)
    np.testing.assert_allclose(psd_from_transfer(h, s_in), 0.3 / ((2 * np.pi * f) ** 2 + 4))


@pytest.mark.parametrize("call, match", [
    (lambda: rms_from_psd([0, 1, 2], [1, 1, 1], (2, 1)), "must be <"),
    (lambda: rms_from_psd([0, 1, 2], [1, 1, 1], (1, 1)), "must be <"),
    (lambda: rms_from_psd([0, 1, 2], [1, 1, 1], (-1, 1)), ">= 0"),
    (lambda: rms_from_psd([0, 1, 2], [1, 1, 1], (np.nan, 1)), "NaN"),
    (lambda: rms_from_psd([-1, 1, 2], [1, 1, 1], (0, 1)), ">= 0"),
    (lambda: rms_from_psd([0, 2, 1], [1, 1, 1], (0, 1)), "increasing"),
    (lambda: rms_from_psd([0, np.nan, 2], [1, 1, 1], (0, 1)), "NaN"),
    (lambda: rms_from_psd([0, 1, 2], [1, np.nan, 1], (0, 1)), "NaN"),
    (lambda: rms_from_psd([0, 1, 2], [1, -1, 1], (0, 1)), ">= 0"),
    (lambda: rms_from_psd([0, 1, 2], [1, 1], (0, 1)), "match"),
    (lambda: rms_from_psd([0, 1, 2], [1, 1, 1], (0, 1), outside="clip"), "outside"),
    (lambda: psd_from_transfer([1, 1j], [1, -1]), ">= 0"),
    (lambda: psd_from_transfer([1, 1j], [1, 1, 1]), "match"),
], ids=["band-reversed", "band-empty", "band-negative", "band-nan", "f-negative",
        "f-not-increasing", "f-nan", "psd-nan", "psd-negative", "shape", "outside-mode",
        "input-psd-negative", "transfer-shape"])
def test_psd_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ---------------------------------------------------------------------------------------------
# one-third octaves
# ---------------------------------------------------------------------------------------------
def test_third_octave_bands_iso_range():
    b = third_octave_bands(0.5, 80)
    np.testing.assert_array_equal(b.nominal, [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5,
                                              6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80])
    np.testing.assert_allclose(b.centre, 10.0 ** (np.arange(-3, 20) / 10))
    np.testing.assert_allclose(b.upper[:-1], b.lower[1:], rtol=1e-14)  # contiguous
    np.testing.assert_allclose(b.upper / b.lower, 10 ** 0.1)
    np.testing.assert_allclose(np.sqrt(b.upper * b.lower), b.centre)
    # nominal within 2 % of exact (R10 rounding)
    assert np.max(np.abs(b.nominal / b.centre - 1)) < 0.02


def test_third_octave_bands_errors():
    with pytest.raises(ValueError):
        third_octave_bands(10, 5)
    with pytest.raises(ValueError):
        third_octave_bands(0, 5)
    with pytest.raises(ValueError, match="no one-third octave"):
        third_octave_bands(1.05, 1.15)


def test_third_octave_parseval():
    """Band powers sum to the power over the union of the bands."""
    f = np.linspace(0.0, 100.0, 3001)
    psd = 1e-3 / (1 + ((f - 1.5) / 0.3) ** 2) + 1e-7 * f
    res = third_octave_rms(f, psd, 0.5, 80)
    b = res.bands
    total = rms_from_psd(f, psd, (b.lower[0], b.upper[-1])) ** 2
    assert np.sum(res.rms**2) == pytest.approx(total, rel=1e-12)
    # the peak sits in the 1.6 Hz band
    assert b.nominal[np.argmax(res.rms)] == 1.6


def test_third_octave_constant_psd():
    f = np.linspace(0.0, 100.0, 11)
    res = third_octave_rms(f, np.full_like(f, 2.0), 1, 10)
    np.testing.assert_allclose(res.rms**2, 2.0 * (res.bands.upper - res.bands.lower), rtol=1e-12)


def test_third_octave_outside():
    f = np.linspace(1.0, 20.0, 200)
    with pytest.raises(ValueError, match="beyond"):
        third_octave_rms(f, np.ones_like(f), 0.5, 80)
    res = third_octave_rms(f, np.ones_like(f), 0.5, 80, outside="zero")
    assert res.rms[0] == 0.0 and res.rms[-1] == 0.0 and np.all(res.rms[4:10] > 0)


# ---------------------------------------------------------------------------------------------
# ISO 2631 weightings
# ---------------------------------------------------------------------------------------------
CHECK = [("Wk", 0.5, 0.418), ("Wk", 1, 0.482), ("Wk", 2, 0.531), ("Wk", 4, 0.967),
         ("Wk", 6.3, 1.054), ("Wk", 8, 1.036), ("Wk", 16, 0.769), ("Wk", 20, 0.636),
         ("Wk", 63, 0.186), ("Wd", 1, 1.011), ("Wd", 2, 0.890), ("Wd", 4, 0.512),
         ("Wd", 8, 0.253)]


@pytest.mark.parametrize("name, f, expected", CHECK, ids=[f"{n}-{f}Hz" for n, f, _ in CHECK])
def test_weighting_check_values(name, f, expected):
    # Tabulated to 3 decimals: +-0.0005 rounding, evaluated at the nominal frequency. The
    # measured deviation is <= 0.00048; allow one unit in the last place.
    assert weighting_magnitude(name, f) == pytest.approx(expected, abs=1e-3)


@pytest.mark.parametrize("name", list(ride.WEIGHTINGS))
def test_weighting_tf_ss_numpy_agree(name):
    f = np.geomspace(0.1, 400, 25)
    s = 2j * np.pi * f
    w_np = weighting_magnitude(name, f)
    w_tf = np.abs(iso_weighting_tf(name)(s))
    w_ss = np.abs(iso_weighting(name)(s)).ravel()
    np.testing.assert_allclose(w_tf, w_np, rtol=1e-9)
    np.testing.assert_allclose(w_ss, w_np, rtol=1e-9)
    np.testing.assert_allclose(ride.weighting_response(name, f), iso_weighting(name)(s).ravel(),
                               rtol=1e-9)
    assert weighting_magnitude(name, 0.0) == 0.0


@pytest.mark.parametrize("name, nstates", [("Wk", 8), ("Wd", 6), ("Wc", 6), ("Wb", 8)])
def test_weighting_ss_named_and_strictly_proper(name, nstates):
    w = iso_weighting(name, inputs="a_z", outputs="a_z_w", sysname="seat")
    assert w.input_labels == ["a_z"] and w.output_labels == ["a_z_w"] and w.name == "seat"
    assert w.nstates == nstates and np.all(w.D == 0)
    assert np.all(w.poles().real < 0)


@pytest.mark.parametrize("name", list(ride.WEIGHTINGS))
def test_weighting_h2_norm_matches_weighted_rms(name):
    """Unit-intensity white noise (one-sided PSD 2 per Hz) through W: variance ||W||_2^2."""
    f = np.geomspace(1e-4, 1e5, 20001)
    a_w = weighted_rms(f, np.full_like(f, 2.0), name, band=(f[0], f[-1]))
    assert control.norm(iso_weighting(name), 2) == pytest.approx(a_w, rel=1e-4)


def test_weighted_rms_unweighted_and_vs_quad():
    f = np.linspace(0.0, 100.0, 20001)
    psd = np.exp(-f / 5)
    assert weighted_rms(f, psd, None, (0.5, 80)) == pytest.approx(rms_from_psd(f, psd, (0.5, 80)))
    expected, _ = integrate.quad(lambda x: weighting_magnitude("Wd", x) ** 2 * np.exp(-x / 5),
                                 0.5, 80, limit=200)
    assert weighted_rms(f, psd, "Wd") == pytest.approx(math.sqrt(expected), rel=1e-5)


def test_unknown_weighting():
    for call in (lambda: weighting_magnitude("Wz", 1.0), lambda: iso_weighting("wk"),
                 lambda: iso_weighting_tf("A"), lambda: weighted_rms(F, np.ones_like(F), "Wx")):
        with pytest.raises(ValueError, match="unknown weighting"):
            call()
    with pytest.raises(ValueError):
        weighting_magnitude("Wk", -1.0)


# ---------------------------------------------------------------------------------------------
# reduced comfort boundary
# ---------------------------------------------------------------------------------------------
def test_reduced_comfort_vertical():
    a0 = 1.06 / 3.15
    np.testing.assert_allclose(iso2631_reduced_comfort([4, 5, 6.3, 8]), a0)
    assert iso2631_reduced_comfort(1.0) == pytest.approx(2 * a0)      # f^-1/2 below 4 Hz
    assert iso2631_reduced_comfort(16.0) == pytest.approx(2 * a0)     # f above 8 Hz
    assert iso2631_reduced_comfort(80.0) == pytest.approx(10 * a0)
    f = np.array([1.0, 2.0, 3.99, 4.01, 7.99, 8.01, 40.0])
    a = iso2631_reduced_comfort(f)
    assert np.all(np.diff(a[:3]) < 0) and np.all(np.diff(a[4:]) > 0)
    assert a[2] == pytest.approx(a[3], rel=1e-2) and a[4] == pytest.approx(a[5], rel=1e-2)


def test_reduced_comfort_horizontal():
    a0 = 0.71 / 3.15
    np.testing.assert_allclose(iso2631_reduced_comfort([1, 1.6, 2], "lateral"), a0)
    assert iso2631_reduced_comfort(8.0, "horizontal") == pytest.approx(4 * a0)
    assert iso2631_reduced_comfort(8.0, "longitudinal") == iso2631_reduced_comfort(8.0, "lateral")
    # horizontal is the more sensitive axis at low frequency
    assert iso2631_reduced_comfort(1.0, "lateral") < iso2631_reduced_comfort(1.0)


def test_reduced_comfort_errors_and_nan():
    with pytest.raises(ValueError, match="exposure"):
        iso2631_reduced_comfort(4.0, exposure_h=8.0)
    with pytest.raises(ValueError, match="1-80 Hz"):
        iso2631_reduced_comfort([0.5, 4.0])
    with pytest.raises(ValueError, match="axis"):
        iso2631_reduced_comfort(4.0, axis="roll")
    with pytest.raises(ValueError, match="NaN"):
        iso2631_reduced_comfort([np.nan])
    a = iso2631_reduced_comfort([0.5, 4.0, 100.0], out_of_range="nan")
    assert np.isnan(a[0]) and np.isnan(a[2]) and a[1] == pytest.approx(1.06 / 3.15)


# ---------------------------------------------------------------------------------------------
# Sperling
# ---------------------------------------------------------------------------------------------
def test_sperling_value_and_scaling():
    f = np.linspace(0.0, 40.0, 4001)
    psd = np.where((f > 1) & (f < 3), 0.01, 0.0)  # (m/s^2)^2/Hz
    b = 0.588 * np.sqrt((1.911 * f**2 + (0.25 * f**2) ** 2)
                        / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2))
    y = b**2 * psd * 1e4
    expected = (0.5 * np.sum((y[1:] + y[:-1]) * np.diff(f))) ** 0.15  # support inside 0.5-30
    assert sperling(f, psd) == pytest.approx(expected, rel=1e-6)
    assert sperling(f, 4 * psd) == pytest.approx(4**0.15 * sperling(f, psd))
    assert sperling(f, psd, "lateral") == pytest.approx(1.25**0.3 * sperling(f, psd))


def test_sperling_errors():
    with pytest.raises(ValueError, match="axis"):
        sperling(F, np.ones_like(F), axis="roll")
    with pytest.raises(ValueError, match="must be <"):
        sperling(F, np.ones_like(F), band=(30, 0.5))


# ---------------------------------------------------------------------------------------------
# docstrings
# ---------------------------------------------------------------------------------------------
_FUNCS = [n for n in ride.__all__ if inspect.isfunction(getattr(ride, n))]
_CLASSES = [n for n in ride.__all__ if inspect.isclass(getattr(ride, n))]


@pytest.mark.parametrize("name", _FUNCS)
def test_function_docstrings(name):
    doc = inspect.getdoc(getattr(ride, name))
    assert "Parameters\n" in doc and "Returns\n" in doc


@pytest.mark.parametrize("name", _CLASSES)
def test_class_docstrings(name):
    assert "Attributes\n" in inspect.getdoc(getattr(ride, name))
