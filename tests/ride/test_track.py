"""Tests of articss.ride.track: spectra, shaping filters, discrete irregularities, random
profiles."""

import dataclasses
import inspect
import math
import warnings

import control
import numpy as np
import pytest
from scipy import integrate

from articss.ride import track, track_spectra
from articss.ride import weighting as ride
from articss.ride.track import (
    ChineseSpectrum,
    DiscreteIrregularity,
    ERRICrossLevelSpectrum,
    ERRISpectrum,
    FRACrossLevelSpectrum,
    FRASpectrum,
    ReportSpectrum,
    random_profile,
    track_spectrum,
)

TWO_POLE = [ReportSpectrum(4), ReportSpectrum(5), ReportSpectrum(6), ReportSpectrum(6, True),
            FRASpectrum(1), FRASpectrum(4), FRASpectrum(6, "alignment"),
            ERRISpectrum("low"), ERRISpectrum("high"), ERRISpectrum("high", "alignment"),
            FRACrossLevelSpectrum(1), FRACrossLevelSpectrum(6, "angle")]
STATIONARY = [s for s in TWO_POLE if s.coefficients[2] > 0]  # finite total variance
THREE_POLE = [ERRICrossLevelSpectrum("low"), ERRICrossLevelSpectrum("high", "angle")]
RATIONAL = [*TWO_POLE, *THREE_POLE]
ALL = [*RATIONAL, ChineseSpectrum(), ChineseSpectrum("alignment")]


def ids(specs):
    return [s.name for s in specs]


def closed_form_variance(spec, lam_min, lam_max):
    """int_a^b A Oc^2 / ((O^2+Or^2)(O^2+Oc^2)) dO by partial fractions."""
    a, oc, orr = spec.coefficients
    lo, hi = 2 * np.pi / lam_max, 2 * np.pi / lam_min
    if orr == 0.0:
        prim = lambda o: (-1 / o - np.arctan(o / oc) / oc) / oc**2  # noqa: E731
    else:
        prim = lambda o: (np.arctan(o / orr) / orr - np.arctan(o / oc) / oc) / (oc**2 - orr**2)  # noqa: E731
    return a * oc**2 * (prim(hi) - prim(lo))


def total_variance(spec):
    """int_0^inf of the two-pole spectrum: A Oc pi / (2 Or (Or + Oc))."""
    a, oc, orr = spec.coefficients
    return a * oc * np.pi / (2 * orr * (orr + oc))


# ---------------------------------------------------------------------------------------------
# spectra values and check values
# ---------------------------------------------------------------------------------------------
def test_report_class6_corrected_and_printed():
    assert ReportSpectrum(6).coefficients[0] == pytest.approx(1.50e-6)
    assert ReportSpectrum(6, printed=True).coefficients[0] == pytest.approx(1.50e-5)
    assert ReportSpectrum(5, printed=True).coefficients == ReportSpectrum(5).coefficients
    assert ReportSpectrum(6).name == "seed6" and ReportSpectrum(6, True).name == "seed6-printed"
    # class ordering restored: better class, smaller roughness
    a = [ReportSpectrum(c).coefficients[0] for c in (4, 5, 6)]
    assert a[0] > a[1] > a[2]


@pytest.mark.parametrize("cls", [4, 5, 6], ids=["class4", "class5", "class6"])
def test_report_is_0445_times_fra(cls):
    """Table 3-1 (class 6 corrected) = 0.445 x FRA A_v (m^2) within the 3-digit printing."""
    fra_av = track_spectra._FRA_A["profile"][cls - 1] * 1e-4
    assert ReportSpectrum(cls).coefficients[0] / fra_av == pytest.approx(0.445, rel=0.01)


def test_report_temporal_is_eq_3_23():
    s, v = ReportSpectrum(5), 83.0
    a, oc, orr = s.coefficients
    w = np.array([0.1, 1.0, 10.0, 100.0])
    c1 = math.sqrt(a * v)
    expected = (c1 * oc * v) ** 2 / ((w**2 + (orr * v) ** 2) * (w**2 + (oc * v) ** 2))
    np.testing.assert_allclose(s.temporal(w, v), expected, rtol=1e-12)


@pytest.mark.parametrize("level, expected_mm", [("low", 2.07), ("high", 3.39)],
                         ids=["low", "high"])
def test_erri_check_rms(level, expected_mm):
    rms = ERRISpectrum(level).rms(1.0, 80.0) * 1e3
    assert rms == pytest.approx(expected_mm, abs=0.005)  # published to 3 digits
    # the two-sided reading (half the variance) is clearly excluded
    assert abs(rms / math.sqrt(2) - expected_mm) > 0.5


@pytest.mark.parametrize("kind, expected_mm", [("vertical", 1.220), ("alignment", 0.668)],
                         ids=["vertical", "alignment"])
def test_chinese_check_rms(kind, expected_mm):
    spec = ChineseSpectrum(kind)
    assert spec.rms() * 1e3 == pytest.approx(expected_mm, abs=0.0005)
    assert spec.rms(2.0, 200.0) == spec.rms()


@pytest.mark.parametrize("kind", ["vertical", "alignment"])
def test_chinese_piecewise_nearly_continuous(kind):
    spec = ChineseSpectrum(kind)
    for b in spec.breakpoints:
        left, right = spec.spatial(b * (1 - 1e-9)), spec.spatial(b * (1 + 1e-9))
        assert right == pytest.approx(left, rel=5e-3)  # coefficients rounded to 5 digits


def test_chinese_units():
    """S(Omega) [m^2/(rad/m)] = 1e-6 * S_f(Omega/2pi) [mm^2/(1/m)] / 2pi."""
    ns = 0.03  # cycles/m, second vertical segment (0.0187-0.0474)
    s_mm = 3.5588e-3 / ns**1.9271
    assert ChineseSpectrum().spatial(2 * np.pi * ns) == pytest.approx(1e-6 * s_mm / (2 * np.pi))


def test_fra_formula_and_units():
    s = FRASpectrum(4)
    om = 0.5
    a_m2 = 0.5376e-4
    expected = 0.25 * a_m2 * 0.8245**2 / (om**2 * (om**2 + 0.8245**2))
    assert s.spatial(om) == pytest.approx(expected, rel=1e-14)
    assert s.wavelength_range == (1.524, 304.8)
    assert np.isinf(s.spatial(0.0))


@pytest.mark.parametrize("spec", TWO_POLE, ids=ids(TWO_POLE))
@pytest.mark.parametrize("band", [(1.0, 80.0), (2.0, 200.0), (0.5, 3.0)],
                         ids=["1-80m", "2-200m", "0.5-3m"])
def test_rms_matches_closed_form(spec, band):
    assert spec.variance(*band) == pytest.approx(closed_form_variance(spec, *band), rel=1e-9)


@pytest.mark.parametrize("spec", ALL, ids=ids(ALL))
def test_temporal_preserves_variance(spec):
    v, band = 70.0, (2.0, 150.0)
    lo, hi = 2 * np.pi / band[1] * v, 2 * np.pi / band[0] * v
    var_t, _ = integrate.quad(lambda w: spec.temporal(w, v), lo, hi, limit=200,
                              points=[b * v for b in spec.breakpoints], epsrel=1e-10)
    assert var_t == pytest.approx(spec.variance(*band), rel=1e-7)
    f = np.array([0.5, 3.0, 20.0])
    np.testing.assert_allclose(spec.temporal_hz(f, v), 2 * np.pi * spec.temporal(2 * np.pi * f, v))
    np.testing.assert_allclose(spec.temporal(2.0, v), spec.spatial(2.0 / v) / v)


# ---------------------------------------------------------------------------------------------
# shaping filters
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("spec", RATIONAL, ids=ids(RATIONAL))
@pytest.mark.parametrize("speed", [30.0, 83.3], ids=["30mps", "83mps"])
def test_shaping_filter_psd(spec, speed):
    """Unit-intensity white noise: one-sided output PSD per rad/s is |G|^2/pi."""
    g = spec.shaping_filter(speed)
    w = np.array([0.05, 0.7, 3.0, 25.0, 300.0])
    mag2 = np.abs(g(1j * w)).ravel() ** 2
    np.testing.assert_allclose(mag2 / np.pi, spec.temporal(w, speed), rtol=1e-10)
    assert g.input_labels == ["w"] and g.output_labels == [spec.signal]
    assert np.all(g.D == 0)


@pytest.mark.parametrize("spec", STATIONARY, ids=ids(STATIONARY))
def test_shaping_filter_h2_norm_is_total_variance(spec):
    g = spec.shaping_filter(55.0)
    assert control.norm(g, 2) ** 2 == pytest.approx(total_variance(spec), rel=1e-9)
    # and by a Lyapunov solve: A P + P A' + B B' = 0, var = C P C'
    p = control.lyap(g.A, g.B @ g.B.T)
    assert (g.C @ p @ g.C.T).item() == pytest.approx(total_variance(spec), rel=1e-9)


def test_shaping_filter_band_limited_h2():
    """||HP * G||^2 = int |HP|^2 S_t domega: exactly comparable band-limited statistic."""
    spec, v, wh = ERRISpectrum("high"), 80.0, 5.0
    hp = control.ss(control.tf([1.0, 0.0], [1.0, wh]))
    sys = control.series(spec.shaping_filter(v), hp)
    expected, _ = integrate.quad(lambda w: w**2 / (w**2 + wh**2) * spec.temporal(w, v),
                                 0, np.inf, limit=400, epsrel=1e-11)
    assert control.norm(sys, 2) ** 2 == pytest.approx(expected, rel=1e-7)


def test_shaping_filter_derivatives_and_weighting_interconnect():
    """Wk-weighted track acceleration: H2 norm via names == weighted_rms of the PSD."""
    spec, v = ReportSpectrum(6), 83.3
    g = spec.shaping_filter(v, derivatives=2)
    assert g.output_labels == ["z_track", "zdot_track", "zddot_track"]
    wk = ride.iso_weighting("Wk", inputs="zddot_track", outputs="a_w")
    sys = control.interconnect([g, wk], inputs=["w"], outputs=["a_w"],
                             ignore_outputs=["z_track", "zdot_track"])
    assert sys.input_labels == ["w"] and sys.output_labels == ["a_w"]
    f = np.geomspace(1e-3, 3e3, 40001)
    psd_acc = (2 * np.pi * f) ** 4 * spec.temporal_hz(f, v)
    a_w = ride.weighted_rms(f, psd_acc, "Wk", band=(f[0], f[-1]))
    assert control.norm(sys, 2) == pytest.approx(a_w, rel=1e-4)
    # rate output is the derivative of the elevation output
    w = 2.0
    resp = g(1j * w)
    assert resp[1, 0] == pytest.approx(1j * w * resp[0, 0])
    assert resp[2, 0] == pytest.approx(-(w**2) * resp[0, 0])


def test_fra_shaping_filter_has_integrator():
    g = FRASpectrum(5).shaping_filter(60.0)
    assert np.min(np.abs(g.poles())) == pytest.approx(0.0, abs=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isinf(control.norm(g, 2))


@pytest.mark.parametrize("spec", [ChineseSpectrum(), ChineseSpectrum("alignment")],
                         ids=["vertical", "alignment"])
def test_chinese_has_no_shaping_filter(spec):
    with pytest.raises(NotImplementedError, match="not rational"):
        spec.shaping_filter(50.0)


# ---------------------------------------------------------------------------------------------
# factory and errors
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name, cls", [
    ("seed4", ReportSpectrum), ("seed5", ReportSpectrum), ("seed6", ReportSpectrum),
    *[(f"fra{i}", FRASpectrum) for i in range(1, 7)],
    ("erri-low", ERRISpectrum), ("erri-high", ERRISpectrum), ("chinese", ChineseSpectrum),
], ids=lambda p: p if isinstance(p, str) else "")
def test_factory_names(name, cls):
    spec = track_spectrum(name)
    assert isinstance(spec, cls) and spec.name == name


def test_factory_exact_name_set_and_lateral():
    assert set(track.SPECTRUM_NAMES) == {"seed4", "seed5", "seed6", "fra1", "fra2", "fra3",
                                         "fra4", "fra5", "fra6", "erri-low", "erri-high",
                                         "chinese"}
    assert track_spectrum("seed6").coefficients[0] == pytest.approx(1.5e-6)
    assert track_spectrum("fra3", "alignment") == FRASpectrum(3, "alignment")
    assert track_spectrum("erri-low", "alignment") == ERRISpectrum("low", "alignment")
    assert track_spectrum("chinese", "alignment") == ChineseSpectrum("alignment")
    assert track_spectrum("fra3", "crosslevel") == FRACrossLevelSpectrum(3)
    assert track_spectrum("erri-high", component="crosslevel") == ERRICrossLevelSpectrum("high")
    for comp in ("alignment", "crosslevel"):
        with pytest.raises(ValueError, match="vertical profile spectrum only.*components for "
                                             "seed5: vertical$"):
            track_spectrum("seed5", comp)


def test_factory_unknown_name_lists_valid():
    with pytest.raises(ValueError, match="seed4.*fra1.*erri-high.*chinese"):
        track_spectrum("class6")


@pytest.mark.parametrize("make", [
    lambda: ReportSpectrum(3), lambda: FRASpectrum(7), lambda: FRASpectrum(2, "gauge"),
    lambda: ERRISpectrum("medium"), lambda: ERRISpectrum("low", "cross-level"),
    lambda: ChineseSpectrum("gauge"),
], ids=["report3", "fra7", "fra-gauge", "erri-medium", "erri-cross", "chinese-gauge"])
def test_bad_spectrum_parameters(make):
    with pytest.raises(ValueError):
        make()


@pytest.mark.parametrize("call, match", [
    (lambda s: s.spatial(-0.1), ">= 0"),
    (lambda s: s.spatial([0.1, np.nan]), "NaN"),
    (lambda s: s.temporal(1.0, 0.0), "speed"),
    (lambda s: s.temporal(1.0, -5.0), "speed"),
    (lambda s: s.temporal_hz(1.0, np.nan), "speed"),
    (lambda s: s.shaping_filter(0.0), "speed"),
    (lambda s: s.shaping_filter(10.0, derivatives=3), "derivatives"),
    (lambda s: s.rms(10.0, 5.0), "must be <"),
    (lambda s: s.rms(), "no validity band"),
], ids=["negative", "nan", "zero-speed", "negative-speed", "nan-speed", "filter-speed",
        "derivatives", "band-order", "no-band"])
def test_bad_calls(call, match):
    with pytest.raises(ValueError, match=match):
        call(ReportSpectrum(6))


def test_spectra_are_frozen():
    with pytest.raises(AttributeError):
        ReportSpectrum(6).track_class = 5


# ---------------------------------------------------------------------------------------------
# lateral components: alignment and cross-level (standards-notes, "Track irregularity spectra")
# ---------------------------------------------------------------------------------------------
# The notes' numbers typed again here, so that the module's tables are checked against them.
NOTES_FRA_AV = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)  # cm^2 rad/m
NOTES_FRA_AA = (3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339)  # cm^2 rad/m
NOTES_FRA_OS = (0.6046, 0.9308, 0.8520, 1.1312, 0.8209, 0.4380)  # rad/m
NOTES_FRA_K, NOTES_FRA_OC = 0.25, 0.8245
NOTES_ERRI = {"low": (4.032e-7, 2.119e-7), "high": (1.080e-6, 6.125e-7)}  # (A_v, A_a), m^2 rad/m
ERRI_OC, ERRI_OR, ERRI_OS, ERRI_B = 0.8246, 0.0206, 0.4380, 0.75
OMEGAS = np.geomspace(2 * np.pi / 304.8, 2 * np.pi / 0.5, 41)  # rad/m


def other_level(level):
    return "high" if level == "low" else "low"


def erri_two_pole(a, oc, orr):
    """Notes: S = A Oc^2 / ((O^2 + Or^2)(O^2 + Oc^2)), m^2/(rad/m)."""
    return lambda om: a * oc**2 / ((om**2 + orr**2) * (om**2 + oc**2))


def erri_crosslevel_as_printed(a_v, oc=ERRI_OC, orr=ERRI_OR, oss=ERRI_OS, b=ERRI_B):
    """Notes: S_c = (A_v/b^2) Oc^2 O^2 / ((O^2 + Or^2)(O^2 + Oc^2)(O^2 + Os^2))."""
    return lambda om: ((a_v / b**2) * oc**2 * om**2
                       / ((om**2 + orr**2) * (om**2 + oc**2) * (om**2 + oss**2)))


def fra_notes(a_cm2, oc=NOTES_FRA_OC):
    """Notes: S = k A Oc^2 / (O^2 (O^2 + Oc^2)), A in cm^2 rad/m -> m^2."""
    return lambda om: NOTES_FRA_K * a_cm2 * 1e-4 * oc**2 / (om**2 * (om**2 + oc**2))


def fra_crosslevel_notes(a_v_cm2, oss, oc=NOTES_FRA_OC):
    """Notes: S_c = 4 k A_v Oc^2 / ((O^2 + Oc^2)(O^2 + Os^2)), rail-height difference."""
    a = 4 * NOTES_FRA_K * a_v_cm2 * 1e-4
    return lambda om: a * oc**2 / ((om**2 + oc**2) * (om**2 + oss**2))


def notes_psd(name, component):
    """The notes' spatial PSD for a CLI name and component (cross-level: height difference)."""
    if name.startswith("fra"):
        i = int(name[3:]) - 1
        if component == "alignment":
            return fra_notes(NOTES_FRA_AA[i])
        return fra_crosslevel_notes(NOTES_FRA_AV[i], NOTES_FRA_OS[i])
    a_v, a_a = NOTES_ERRI[name[5:]]
    if component == "alignment":
        return erri_two_pole(a_a, ERRI_OC, ERRI_OR)
    angle = erri_crosslevel_as_printed(a_v)
    return lambda om: (2 * ERRI_B) ** 2 * angle(om)  # angle = difference / (2 b)


def rms_by_quad(psd, lam_min, lam_max):
    """sqrt(int S dOmega) over a wavelength band, by plain adaptive quadrature in Omega."""
    var, _ = integrate.quad(psd, 2 * np.pi / lam_max, 2 * np.pi / lam_min, epsabs=0.0,
                            epsrel=1e-12, limit=400)
    return math.sqrt(var)


def test_lateral_tables_are_the_notes():
    for c in range(1, 7):
        a_v, oc, oss = FRACrossLevelSpectrum(c).coefficients
        assert a_v == pytest.approx(4 * NOTES_FRA_K * NOTES_FRA_AV[c - 1] * 1e-4, rel=1e-15)
        assert (oc, oss) == (NOTES_FRA_OC, NOTES_FRA_OS[c - 1])
        assert FRASpectrum(c, "alignment").coefficients == pytest.approx(
            (NOTES_FRA_K * NOTES_FRA_AA[c - 1] * 1e-4, NOTES_FRA_OC, 0.0), rel=1e-15)
    for level, (a_v, a_a) in NOTES_ERRI.items():
        assert ERRISpectrum(level, "alignment").coefficients == (a_a, ERRI_OC, ERRI_OR)
        assert ERRICrossLevelSpectrum(level).coefficients == pytest.approx(
            (4 * a_v, ERRI_OC, ERRI_OR, ERRI_OS), rel=1e-15)
    # the low/high labels: low disturbance has the smaller coefficients
    assert ERRISpectrum("low", "alignment").coefficients[0] < ERRISpectrum(
        "high", "alignment").coefficients[0]


@pytest.mark.parametrize("level, expected_mm", [("low", 2.07), ("high", 3.39)],
                         ids=["low", "high"])
def test_erri_check_values_catch_the_notes_warnings(level, expected_mm):
    """The vertical check RMS (1-80 m) pins the coefficients: both warned-of mistakes fail it."""
    a_v = NOTES_ERRI[level][0]
    right = rms_by_quad(erri_two_pole(a_v, ERRI_OC, ERRI_OR), 1.0, 80.0) * 1e3
    assert right == pytest.approx(expected_mm, abs=0.005)
    swapped = rms_by_quad(erri_two_pole(NOTES_ERRI[other_level(level)][0], ERRI_OC, ERRI_OR),
                          1.0, 80.0) * 1e3
    os_for_oc = rms_by_quad(erri_two_pole(a_v, ERRI_OS, ERRI_OR), 1.0, 80.0) * 1e3
    for wrong in (swapped, os_for_oc):
        assert abs(wrong - expected_mm) > 0.1  # far outside the 3-digit rounding
    assert ERRISpectrum(level).rms(1.0, 80.0) * 1e3 == pytest.approx(right, rel=1e-9)


@pytest.mark.parametrize("level, documented_mm", [("low", 1.504), ("high", 2.556)],
                         ids=["low", "high"])
def test_erri_alignment_rms_by_direct_integration(level, documented_mm):
    a_a = NOTES_ERRI[level][1]
    expected = rms_by_quad(erri_two_pole(a_a, ERRI_OC, ERRI_OR), 1.0, 80.0)
    spec = track_spectrum(f"erri-{level}", "alignment")
    assert isinstance(spec, ERRISpectrum) and spec.component == "alignment"
    assert spec.rms(1.0, 80.0) == pytest.approx(expected, rel=1e-9)
    assert expected * 1e3 == pytest.approx(documented_mm, abs=5e-4)  # the value in the docs
    np.testing.assert_allclose(spec.spatial(OMEGAS),
                               erri_two_pole(a_a, ERRI_OC, ERRI_OR)(OMEGAS), rtol=1e-13)
    # swapping low/high moves the RMS by > 25 %; Omega_s for Omega_c by > 5 % (the RMS is set
    # by long wavelengths) and the PSD at 1 m wavelength by more than 2x
    swapped = rms_by_quad(erri_two_pole(NOTES_ERRI[other_level(level)][1], ERRI_OC, ERRI_OR),
                          1.0, 80.0)
    assert abs(swapped / spec.rms(1.0, 80.0) - 1) > 0.25
    os_for_oc = erri_two_pole(a_a, ERRI_OS, ERRI_OR)
    assert abs(rms_by_quad(os_for_oc, 1.0, 80.0) / spec.rms(1.0, 80.0) - 1) > 0.05
    assert spec.spatial(2 * np.pi) / os_for_oc(2 * np.pi) > 2.0


@pytest.mark.parametrize("cls", range(1, 7), ids=[f"class{c}" for c in range(1, 7)])
def test_fra_alignment_over_profile_is_aa_over_av(cls):
    align, prof = track_spectrum(f"fra{cls}", "alignment"), track_spectrum(f"fra{cls}")
    ratio = align.spatial(OMEGAS) / prof.spatial(OMEGAS)
    np.testing.assert_allclose(ratio, NOTES_FRA_AA[cls - 1] / NOTES_FRA_AV[cls - 1], rtol=1e-13)
    np.testing.assert_allclose(align.spatial(OMEGAS), fra_notes(NOTES_FRA_AA[cls - 1])(OMEGAS),
                               rtol=1e-13)
    assert align.rms() / prof.rms() == pytest.approx(
        math.sqrt(NOTES_FRA_AA[cls - 1] / NOTES_FRA_AV[cls - 1]), rel=1e-9)
    assert align.wavelength_range == prof.wavelength_range == (1.524, 304.8)


@pytest.mark.parametrize("name", ["fra1", "fra4", "fra6", "erri-low", "erri-high"])
@pytest.mark.parametrize("component", ["alignment", "crosslevel"])
def test_lateral_shaping_filter_is_the_notes_psd(name, component):
    """|G(j omega)|^2 / pi equals the notes' formula seen at speed V: S(omega/V)/V."""
    v = 83.3
    spec = track_spectrum(name, component)
    g = spec.shaping_filter(v)
    w = np.geomspace(0.01, 500.0, 31)
    np.testing.assert_allclose(np.abs(g(1j * w)).ravel() ** 2 / np.pi,
                               notes_psd(name, component)(w / v) / v, rtol=1e-10)
    assert g.output_labels == [{"alignment": "y_track", "crosslevel": "dz_track"}[component]]
    assert g.input_labels == ["w"] and np.all(g.D == 0)


def test_fra_alignment_keeps_the_integrator_crosslevel_has_none():
    v = 60.0
    ga = track_spectrum("fra3", "alignment").shaping_filter(v)
    assert np.min(np.abs(ga.poles())) == pytest.approx(0.0, abs=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isinf(control.norm(ga, 2))
    spec = track_spectrum("fra3", "crosslevel")
    gc = spec.shaping_filter(v)
    np.testing.assert_allclose(np.sort(gc.poles().real), np.sort([-NOTES_FRA_OC * v, -0.8520 * v]))
    assert np.allclose(gc.poles().imag, 0.0)
    a_v = 0.6816e-4
    total = 2 * np.pi * NOTES_FRA_K * a_v * NOTES_FRA_OC / (0.8520 * (0.8520 + NOTES_FRA_OC))
    assert control.norm(gc, 2) ** 2 == pytest.approx(total, rel=1e-9)
    assert total_variance(spec) == pytest.approx(total, rel=1e-12)


@pytest.mark.parametrize("cls", range(1, 7), ids=[f"class{c}" for c in range(1, 7)])
def test_fra_crosslevel_asymptotes(cls):
    spec = FRACrossLevelSpectrum(cls)
    a_v, oc, oss = NOTES_FRA_AV[cls - 1] * 1e-4, NOTES_FRA_OC, NOTES_FRA_OS[cls - 1]
    np.testing.assert_allclose(spec.spatial(OMEGAS),
                               fra_crosslevel_notes(NOTES_FRA_AV[cls - 1], oss)(OMEGAS),
                               rtol=1e-13)
    # long wavelengths: finite plateau 4 k A_v / Omega_s^2 (no pole at 0)
    plateau = 4 * NOTES_FRA_K * a_v / oss**2
    assert spec.spatial(0.0) == pytest.approx(plateau, rel=1e-14)
    assert spec.spatial(1e-4) == pytest.approx(plateau, rel=1e-7)
    # short wavelengths: 4 k A_v Oc^2 / Omega^4, i.e. 4x the profile spectrum
    om = 1e4
    assert spec.spatial(om) * om**4 == pytest.approx(4 * NOTES_FRA_K * a_v * oc**2, rel=1e-7)
    assert spec.spatial(om) / FRASpectrum(cls).spatial(om) == pytest.approx(4.0, rel=1e-7)
    # Omega_s in place of Omega_c in the numerator would scale it by (Os/Oc)^2, != 1 in every class
    wrong = 4 * NOTES_FRA_K * a_v * oss**2 / ((om**2 + oc**2) * (om**2 + oss**2))
    assert spec.spatial(om) / wrong == pytest.approx((oc / oss) ** 2, rel=1e-9)
    assert abs((oc / oss) ** 2 - 1) > 5e-3


@pytest.mark.parametrize("level", ["low", "high"])
def test_erri_crosslevel_formula_and_asymptotes(level):
    a_v = NOTES_ERRI[level][0]
    printed = erri_crosslevel_as_printed(a_v)
    angle = ERRICrossLevelSpectrum(level, "angle")
    np.testing.assert_allclose(angle.spatial(OMEGAS), printed(OMEGAS), rtol=1e-13)
    diff = track_spectrum(f"erri-{level}", "crosslevel")
    np.testing.assert_allclose(diff.spatial(OMEGAS), (2 * ERRI_B) ** 2 * printed(OMEGAS),
                               rtol=1e-13)
    # long wavelengths: S ~ 4 A_v Omega^2 / (Or^2 Os^2) -> 0 (no pole at Omega = 0)
    assert diff.spatial(0.0) == 0.0
    om = 1e-5
    assert diff.spatial(om) / om**2 == pytest.approx(4 * a_v / (ERRI_OR**2 * ERRI_OS**2),
                                                     rel=1e-6)
    # short wavelengths: 4 A_v Oc^2 / Omega^4, 4x the vertical spectrum (as FRA)
    om = 1e4
    assert diff.spatial(om) * om**4 == pytest.approx(4 * a_v * ERRI_OC**2, rel=1e-7)
    assert diff.spatial(om) / ERRISpectrum(level).spatial(om) == pytest.approx(4.0, rel=1e-7)
    # Omega_s for Omega_c in the numerator would lower the short-wavelength level 3.5x
    assert diff.spatial(om) * om**4 / (4 * a_v * ERRI_OS**2) == pytest.approx(
        (ERRI_OC / ERRI_OS) ** 2, rel=1e-7)
    # swapping low/high is visible in the RMS of the printed formula
    assert angle.rms(1.0, 80.0) == pytest.approx(rms_by_quad(printed, 1.0, 80.0), rel=1e-9)
    wrong = rms_by_quad(erri_crosslevel_as_printed(NOTES_ERRI[other_level(level)][0]), 1.0, 80.0)
    assert abs(wrong / angle.rms(1.0, 80.0) - 1) > 0.25


@pytest.mark.parametrize("level", ["low", "high"])
def test_erri_crosslevel_filter_structure_and_total_variance(level):
    spec, v = ERRICrossLevelSpectrum(level), 70.0
    a, oc, orr, oss = spec.coefficients
    closed = a * oc**2 * np.pi / (2 * (orr + oc) * (oc + oss) * (oss + orr))
    numeric, _ = integrate.quad(spec.spatial, 0.0, np.inf, limit=400, epsrel=1e-11)
    assert numeric == pytest.approx(closed, rel=1e-8)
    g0 = spec.shaping_filter(v)
    assert control.norm(g0, 2) ** 2 == pytest.approx(closed, rel=1e-9)
    np.testing.assert_allclose(np.sort(g0.poles().real), np.sort([-oc * v, -orr * v, -oss * v]))
    assert abs(g0(0.0)) == 0.0 and abs(g0(1e-3j)) > 0  # the zero at s = 0
    g = spec.shaping_filter(v, derivatives=2)
    assert g.output_labels == ["dz_track", "dzdot_track", "dzddot_track"]
    assert g.state_labels == ["dz_track_integral", "dz_track", "dzdot_track"]
    assert np.all(g.D[:2] == 0) and g.D[2, 0] > 0
    w = 3.0
    resp = g(1j * w)
    assert resp[1, 0] == pytest.approx(1j * w * resp[0, 0])
    assert resp[2, 0] == pytest.approx(-(w**2) * resp[0, 0])


@pytest.mark.parametrize("make", [lambda **kw: FRACrossLevelSpectrum(4, **kw),
                                  lambda **kw: ERRICrossLevelSpectrum("high", **kw)],
                         ids=["fra4", "erri-high"])
@pytest.mark.parametrize("b0", [0.75, 0.7175])
def test_crosslevel_angle_is_difference_over_contact_spacing(make, b0):
    diff, ang = make(half_spacing=b0), make(quantity="angle", half_spacing=b0)
    np.testing.assert_allclose(ang.spatial(OMEGAS), diff.spatial(OMEGAS) / (2 * b0) ** 2,
                               rtol=1e-14)
    assert ang.rms(2.0, 200.0) == pytest.approx(diff.rms(2.0, 200.0) / (2 * b0), rel=1e-10)
    assert (diff.unit, diff.signal, ang.unit, ang.signal) == ("m", "dz_track", "rad",
                                                              "phi_track")
    assert diff.component == ang.component == "crosslevel"
    assert ang.name == diff.name + "-angle" and diff.name.endswith("-crosslevel")
    # the height difference does not depend on b0; only the angle does
    np.testing.assert_array_equal(diff.spatial(OMEGAS), make().spatial(OMEGAS))
    assert dataclasses.replace(diff, quantity="angle") == ang
    g = ang.shaping_filter(50.0, derivatives=1)
    assert g.output_labels == ["phi_track", "phidot_track"]
    w = np.array([0.3, 4.0, 40.0])
    np.testing.assert_allclose(np.abs(g(1j * w))[0, 0] ** 2 / np.pi, ang.temporal(w, 50.0),
                               rtol=1e-10)


def test_chinese_alignment_check_and_no_crosslevel():
    spec = track_spectrum("chinese", "alignment")
    assert spec.component == "alignment" and spec.signal == "y_track"
    assert spec.rms(2.0, 200.0) * 1e3 == pytest.approx(0.668, abs=5e-4)
    with pytest.raises(ValueError, match=r"no TB/T 3352 cross-level coefficients.*"
                                         r"valid components for chinese: vertical, alignment"):
        track_spectrum("chinese", "crosslevel")
    with pytest.raises(ValueError, match="no TB/T 3352 cross-level coefficients"):
        ChineseSpectrum("crosslevel")


def test_factory_components_contract():
    assert track.COMPONENTS == ("vertical", "alignment", "crosslevel")
    assert inspect.signature(track_spectrum).parameters["component"].default == "vertical"
    every = ("vertical", "alignment", "crosslevel")
    assert dict(track.SPECTRUM_COMPONENTS) == {
        "seed4": ("vertical",), "seed5": ("vertical",), "seed6": ("vertical",),
        **{f"fra{c}": every for c in range(1, 7)}, "erri-low": every, "erri-high": every,
        "chinese": ("vertical", "alignment")}
    signals = {"vertical": "z_track", "alignment": "y_track", "crosslevel": "dz_track"}
    for name, comps in track.SPECTRUM_COMPONENTS.items():
        assert track_spectrum(name) == track_spectrum(name, "vertical")
        assert track_spectrum(name).name == name  # vertical: unchanged names
        for comp in comps:
            spec = track_spectrum(name, comp)
            assert spec.component == comp and spec.unit == "m" and spec.signal == signals[comp]
    with pytest.raises(TypeError):
        track.SPECTRUM_COMPONENTS["fra1"] = ()


@pytest.mark.parametrize("component", ["lateral", "cross-level", "gauge", "Vertical", None])
def test_unknown_component_lists_valid_choices(component):
    with pytest.raises(ValueError, match="valid components: vertical, alignment, crosslevel"):
        track_spectrum("fra4", component)


def test_lateral_component_was_split():
    with pytest.raises(ValueError, match="'lateral' was split into 'alignment' and 'crosslevel'"):
        track_spectrum("erri-low", "lateral")


@pytest.mark.parametrize("make, match", [
    (lambda: FRACrossLevelSpectrum(0), "1..6"),
    (lambda: FRACrossLevelSpectrum(4, "slope"), "difference.*angle"),
    (lambda: FRACrossLevelSpectrum(4, half_spacing=0.0), "half_spacing"),
    (lambda: ERRICrossLevelSpectrum("medium"), "low.*high"),
    (lambda: ERRICrossLevelSpectrum("low", "rad"), "difference.*angle"),
    (lambda: ERRICrossLevelSpectrum("low", half_spacing=-0.75), "half_spacing"),
    (lambda: FRASpectrum(2, "crosslevel"), "FRACrossLevelSpectrum"),
    (lambda: ERRISpectrum("low", "crosslevel"), "ERRICrossLevelSpectrum"),
], ids=["fra-class", "fra-quantity", "fra-b0", "erri-level", "erri-quantity", "erri-b0",
        "fra-kind", "erri-kind"])
def test_bad_crosslevel_parameters(make, match):
    with pytest.raises(ValueError, match=match):
        make()


# ---------------------------------------------------------------------------------------------
# discrete irregularities
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind, x_ext, z_ext", [
    ("rectified-sine", 0.5, -1.0), ("cosine-bump", 0.5, -1.0), ("sine-section", 1.0, 1.0),
], ids=["rectified-sine", "cosine-bump", "sine-section"])
def test_discrete_shapes(kind, x_ext, z_ext):
    h, length, x0 = 0.02, 12.0, 100.0
    irr = DiscreteIrregularity(kind, h, length, start=x0)
    x = np.linspace(x0 - 5, x0 + length + 5, 24001)
    z = irr.profile(x)
    outside = (x <= x0) | (x > x0 + length)
    assert np.all(z[outside] == 0.0)
    i = np.argmax(np.abs(z))
    assert z[i] == pytest.approx(z_ext * h, rel=1e-6)
    assert x[i] == pytest.approx(x0 + x_ext * length, abs=2 * (x[1] - x[0]))
    assert irr.profile(x0 + x_ext * length) == pytest.approx(z_ext * h)
    # time form: same curve, pulse width L/V
    v = 50.0
    t = x / v
    np.testing.assert_array_equal(irr.at_time(t, v), irr.profile(v * t))
    assert irr.pulse_width(v) == pytest.approx(length / v)


def test_discrete_formulas_match_report():
    """Eq. 3-25..3-27 in time with t_p = L/V."""
    v, length, h = 40.0, 8.0, 0.01
    tp = length / v
    t = np.linspace(1e-6, tp, 7)
    cases = {
        "rectified-sine": h * (np.abs(np.cos(np.pi * t / tp)) - 1),
        "cosine-bump": 0.5 * h * (np.cos(2 * np.pi * t / tp) - 1),
        "sine-section": h * np.sin(np.pi * t / (2 * tp)),
    }
    for kind, expected in cases.items():
        np.testing.assert_allclose(DiscreteIrregularity(kind, h, length).at_time(t, v), expected,
                                   atol=1e-15)


def test_discrete_ends():
    length = 4.0
    for kind in ("rectified-sine", "cosine-bump"):
        irr = DiscreteIrregularity(kind, 0.01, length)
        assert irr.profile(1e-9) == pytest.approx(0.0, abs=1e-10)     # continuous at start
        assert irr.profile(length) == pytest.approx(0.0, abs=1e-15)   # and at end
    step = DiscreteIrregularity("sine-section", 0.01, length)
    assert step.profile(length) == pytest.approx(0.01)                # h at xi = L ...
    assert step.profile(length + 1e-9) == 0.0                         # ... then zero (report)


@pytest.mark.parametrize("args", [("bump", 0.01, 1.0), ("cosine-bump", 0.01, 0.0),
                                  ("cosine-bump", 0.01, -1.0), ("cosine-bump", np.nan, 1.0)],
                         ids=["kind", "zero-length", "negative-length", "nan-amplitude"])
def test_discrete_errors(args):
    with pytest.raises(ValueError):
        DiscreteIrregularity(*args)


def test_discrete_at_time_speed_error():
    with pytest.raises(ValueError, match="speed"):
        DiscreteIrregularity("cosine-bump", 0.01, 1.0).at_time(0.1, 0.0)


# ---------------------------------------------------------------------------------------------
# random profiles
# ---------------------------------------------------------------------------------------------
RANDOM = [ReportSpectrum(6), FRASpectrum(4), ERRISpectrum("high"), ChineseSpectrum(),
          FRASpectrum(2, "alignment"), FRACrossLevelSpectrum(5), ERRICrossLevelSpectrum("high"),
          ERRICrossLevelSpectrum("low", "angle"), ChineseSpectrum("alignment")]


@pytest.mark.parametrize("spec", RANDOM, ids=ids(RANDOM))
def test_random_profile_deterministic_rms_exact(spec):
    x, z = random_profile(spec, 3000.0, 0.25, seed=3, wavelength_min=2.0, wavelength_max=150.0)
    assert x.size == z.size == 12000 and x[1] - x[0] == pytest.approx(0.25)
    assert np.sqrt(np.mean(z**2)) == pytest.approx(spec.rms(2.0, 150.0), rel=1e-5)


def test_random_profile_spectral_shape():
    """Per-component power equals S(Omega_k) dOmega (not just the total)."""
    spec, length, dx = ERRISpectrum("low"), 2048.0, 0.5
    x, z = random_profile(spec, length, dx, seed=0, wavelength_min=2.0, wavelength_max=200.0)
    n = z.size
    amp = 2 * np.abs(np.fft.rfft(z)) / n
    om = 2 * np.pi * np.arange(amp.size) / length
    inside = (om > 2 * np.pi / 200 + 2 * np.pi / length) & (om < 2 * np.pi / 2 - 2 * np.pi / length)
    est = amp[inside] ** 2 / 2 / (2 * np.pi / length)
    np.testing.assert_allclose(est, spec.spatial(om[inside]), rtol=1e-3)
    assert np.all(amp[om < 2 * np.pi / 200 - 2 * np.pi / length] < 1e-15)


def test_random_profile_rayleigh_within_statistical_error():
    spec = ReportSpectrum(6)
    target = spec.variance(1.0, 200.0)
    # std of the sample mean square: each component's power is exponential (chi^2, 2 dof)
    length, dx = 4000.0, 0.25
    x, z = random_profile(spec, length, dx, seed=11, amplitudes="rayleigh",
                          wavelength_min=1.0, wavelength_max=200.0)
    k = np.arange(1, z.size // 2)
    om = 2 * np.pi * k / length
    band = (om >= 2 * np.pi / 200) & (om <= 2 * np.pi)
    p = spec.spatial(om[band]) * 2 * np.pi / length
    sigma = np.sqrt(np.sum(p**2)) / target
    assert abs(np.mean(z**2) / target - 1) < 4 * sigma
    assert sigma < 0.2  # the test must be able to fail
    # Gaussian: kurtosis close to 3
    assert np.mean(z**4) / np.mean(z**2) ** 2 == pytest.approx(3.0, abs=0.5)


def test_random_profile_seed_reproducible():
    a = random_profile(ERRISpectrum("low"), 500.0, 0.5, seed=7, wavelength_max=100.0)[1]
    b = random_profile(ERRISpectrum("low"), 500.0, 0.5, seed=7, wavelength_max=100.0)[1]
    c = random_profile(ERRISpectrum("low"), 500.0, 0.5, seed=8, wavelength_max=100.0)[1]
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_random_profile_default_band_uses_validity():
    spec = FRASpectrum(6)
    x, z = random_profile(spec, 1000.0, 0.25, seed=1)
    assert np.sqrt(np.mean(z**2)) == pytest.approx(spec.rms(1.524, 304.8), rel=1e-5)


@pytest.mark.parametrize("kwargs, match", [
    ({"wavelength_min": 0.3}, "Nyquist"),
    ({"wavelength_max": 2000.0}, "exceeds"),
    ({"amplitudes": "gaussian"}, "amplitudes"),
    ({"dx": 0.0}, "dx"),
    ({"length": 1.0}, "fewer than 8"),
], ids=["nyquist", "too-long", "amplitudes", "dx", "short"])
def test_random_profile_errors(kwargs, match):
    args = {"length": 1000.0, "dx": 0.25, **kwargs}
    with pytest.raises(ValueError, match=match):
        random_profile(ReportSpectrum(6), args.pop("length"), args.pop("dx"),
                       wavelength_max=args.pop("wavelength_max", 100.0), **args)


def test_random_profile_needs_spectrum():
    with pytest.raises(TypeError):
        random_profile(lambda om: om, 100.0, 0.5)


# ---------------------------------------------------------------------------------------------
# docstrings
# ---------------------------------------------------------------------------------------------
def _public_callables(module):
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isclass(obj):
            yield name, obj
            for meth_name, meth in vars(obj).items():
                if not meth_name.startswith("_") and inspect.isfunction(meth):
                    yield f"{name}.{meth_name}", meth
        elif callable(obj):
            yield name, obj


@pytest.mark.parametrize("name, obj", list(_public_callables(track)),
                         ids=[n for n, _ in _public_callables(track)])
def test_numpydoc_sections(name, obj):
    doc = inspect.getdoc(obj) or ""
    if inspect.isclass(obj):
        assert "Parameters\n" in doc or "Attributes\n" in doc or obj is track.TrackSpectrum
    else:
        assert "Parameters\n" in doc and "Returns\n" in doc, name
