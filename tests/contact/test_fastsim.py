"""FASTSIM: its linear limit and grid error, saturation, symmetry, vectorisation; the laws
against it over a creepage range (the numbers are in docs/creep.md)."""

import numpy as np
import pytest

from articss.contact import creep_coefficients, creep_forces, fastsim

N, MU = 80e3, 0.3
ELLIPSES = {"circle": (6.0, 6.0), "a/b=0.5": (4.5, 9.0), "a/b=2": (9.0, 4.5),
            "a/b=0.1": (2.0, 20.0)}
PURE = {"xi": ((1e-8, 0.0, 0.0), 0), "eta": ((0.0, 1e-8, 0.0), 1), "phi": ((0.0, 0.0, 1e-6), 1)}


def _linear(a, b, creep):
    return creep_forces(*creep, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law="linear")


@pytest.mark.parametrize("ellipse", ELLIPSES)
@pytest.mark.parametrize("case", PURE)
def test_linear_limit_is_kalker_up_to_the_strip_quadrature(ellipse, case):
    # L1, L2, L3 make the limits exact but for the midpoint rule across the strips: for xi and
    # eta the force integrand is a(y)^2, a parabola, whose midpoint-rule error is exactly
    # +1/(2 ny^2) whatever nx (the traction is linear along x: exact at the centres); for
    # spin the traction is quadratic along x and a(y)^3 across: second order in both, measured
    a, b = ELLIPSES[ellipse]
    creep, comp = PURE[case]
    ref = list(_linear(a, b, creep))[comp]
    errors = {}
    for ny in (20, 40, 80):
        nx = 40 if case in ("xi", "eta") else ny
        out = list(fastsim(a, b, N, *creep, mu=MU, grid=(nx, ny)))[comp]
        errors[ny] = out / ref - 1
    if case in ("xi", "eta"):
        for ny, err in errors.items():
            assert err == pytest.approx(1 / (2 * ny**2), rel=1e-6)
    else:
        assert 0 < errors[40] < 1 / (2 * 40**2) * 1.25  # 3.6e-4 at the default grid
        assert errors[20] / errors[40] == pytest.approx(4, rel=0.1)
        assert errors[40] / errors[80] == pytest.approx(4, rel=0.1)


def test_linear_limit_does_not_depend_on_the_elements_along_a_strip():
    a, b = ELLIPSES["a/b=0.5"]
    ref = fastsim(a, b, N, 1e-8, 0.0, 0.0, mu=MU, grid=(40, 40)).fx_n
    for nx in (5, 17, 80):
        assert fastsim(a, b, N, 1e-8, 0.0, 0.0, mu=MU, grid=(nx, 40)).fx_n == pytest.approx(
            ref, rel=1e-12)


@pytest.mark.parametrize("ellipse", ELLIPSES)
def test_spin_moments_are_not_kalkers(ellipse):
    # FASTSIM's moments are not Kalker's: the simplified theory is not reciprocal (the moment
    # from lateral creepage is not C23); recorded here, quoted in docs/creep.md
    a, b = ELLIPSES[ellipse]
    r_eta = fastsim(a, b, N, 0.0, 1e-8, 0.0, mu=MU).mz_nm / _linear(a, b, (0, 1e-8, 0)).mz_nm
    r_phi = fastsim(a, b, N, 0.0, 0.0, 1e-6, mu=MU).mz_nm / _linear(a, b, (0, 0, 1e-6)).mz_nm
    # measured Mz(eta) / Mz(phi) ratios: 0.73 / 0.86 (circle), 0.67 / 0.92 (a/b = 0.5),
    # 0.78 / 0.80 (a/b = 2), 0.47 / 1.24 (a/b = 0.1)
    assert 0.4 < r_eta < 0.8
    assert 0.75 < r_phi < 1.3
    assert abs(r_eta - 1) > 0.2 or abs(r_phi - 1) > 0.1


@pytest.mark.parametrize("pressure", ["parabolic", "elliptic"])
@pytest.mark.parametrize("flexibility", ["separate", "weighted"])
@pytest.mark.parametrize("ellipse", ELLIPSES)
def test_full_sliding_gives_mu_n(pressure, flexibility, ellipse):
    a, b = ELLIPSES[ellipse]
    for xi, eta in ((0.5, 0.0), (0.0, -0.5), (0.3, 0.4)):
        out = fastsim(a, b, N, xi, eta, 0.0, mu=MU, pressure=pressure, flexibility=flexibility)
        assert np.hypot(out.fx_n, out.fy_n) == pytest.approx(MU * N, rel=1e-9)


@pytest.mark.parametrize("pressure", ["parabolic", "elliptic"])
@pytest.mark.parametrize("flexibility", ["separate", "weighted"])
def test_traction_bound_caps_the_resultant_at_mu_n_and_spin_lowers_it(pressure, flexibility):
    # the docstring's bound: |traction| <= mu p everywhere and the discrete p sums to N, so
    # |(Fx, Fy)| <= mu N for any creepage; with spin the sliding directions vary over the
    # ellipse and full sliding stays below mu N
    a, b = ELLIPSES["a/b=0.5"]
    xi, eta, phi = np.meshgrid(np.linspace(-0.02, 0.02, 7), np.linspace(-0.02, 0.02, 7),
                               np.linspace(-20.0, 20.0, 7))
    out = fastsim(a, b, N, xi, eta, phi, mu=MU, pressure=pressure, flexibility=flexibility)
    assert np.max(np.hypot(out.fx_n, out.fy_n)) <= MU * N * (1 + 1e-12)
    spin = fastsim(a, b, N, 0.0, 0.0, 50.0, mu=MU, pressure=pressure, flexibility=flexibility)
    assert abs(spin.fy_n) < 0.9 * MU * N


@pytest.mark.parametrize("ellipse", ["circle", "a/b=0.5", "a/b=2"])
@pytest.mark.parametrize("kind", ["xi", "eta"])
def test_small_creepage_relative_to_the_force_itself(ellipse, kind):
    # relative errors where the mu N-normalised bounds above would hide them: creepages from
    # 0.1 % to 10 % of the one at which the linear force reaches mu N (u = F_lin / mu N)
    a, b = ELLIPSES[ellipse]
    f = creep_coefficients(a, b)
    comp = 0 if kind == "xi" else 1
    u = np.array([0.001, 0.003, 0.01, 0.03, 0.1])
    s = u * MU * N / (f.f33_n if kind == "xi" else f.f11_n)
    creep = (s, 0 * s, 0 * s) if kind == "xi" else (0 * s, s, 0 * s)
    kw = dict(normal_force_n=N, a_mm=a, b_mm=b, mu=MU)

    def force(out):
        return np.asarray(list(out)[comp])

    lin = force(creep_forces(*creep, law="linear", **kw))
    fs_p = force(fastsim(a, b, N, *creep, mu=MU))
    fs_e = force(fastsim(a, b, N, *creep, mu=MU, pressure="elliptic"))
    she = force(creep_forces(*creep, law="she", **kw))
    pol = force(creep_forces(*creep, law="polach", **kw))
    small = u <= 0.01
    # Kalker linear: FASTSIM to its strip quadrature (+1/(2 ny^2) = 3.1e-4), SHE exactly by
    # its cubic u - u^2/3 + u^3/27, Polach (k_A = k_S = 1: 2/pi (e/(1+e^2) + atan e),
    # e = pi u/4 to first order) by -(2/3) e^2 = -0.411 u^2 up to O(u^4)
    assert np.all(np.abs(fs_p[small] / lin[small] - 1) < 4e-4)
    assert np.all(np.abs(fs_e / lin - 1) < 4e-4)  # the Hertz bound is not reached by u = 0.1
    assert np.allclose(she / lin - 1, -u / 3 + u**2 / 27, rtol=1e-9, atol=1e-12)
    assert np.allclose(pol / lin - 1, -(2 / 3) * (np.pi * u / 4) ** 2, rtol=0, atol=5e-5)
    # each law against its FASTSIM variant (SHE: parabolic bound, Polach: elliptic), relative:
    # measured at most 0.92 % (SHE, u = 0.03: the discrete strips start sliding later than the
    # continuous theory) and 0.44 % (Polach, u = 0.1); bounds 1.2 % and 0.6 %
    assert np.max(np.abs(she / fs_p - 1)) < 0.012
    assert np.max(np.abs(pol / fs_e - 1)) < 0.006
    # FASTSIM itself has left Kalker's line by u = 0.1 as SHE has (-3.25 % and -3.30 %)
    assert fs_p[-1] / lin[-1] - 1 < -0.02


def test_weighted_slides_in_the_creepage_direction_separate_does_not():
    a, b = ELLIPSES["a/b=0.5"]
    xi = eta = 0.05
    sep = fastsim(a, b, N, xi, eta, 0.0, mu=MU)
    wgt = fastsim(a, b, N, xi, eta, 0.0, mu=MU, flexibility="weighted")
    assert np.degrees(np.arctan2(wgt.fy_n, wgt.fx_n)) == pytest.approx(-135.0, abs=1e-6)
    # separate flexibilities slide along (C11 xi, C22 eta): 6 degrees off here
    assert abs(np.degrees(np.arctan2(sep.fy_n, sep.fx_n)) + 135.0) > 5.0


def test_weighted_equals_separate_for_one_creepage():
    a, b = ELLIPSES["circle"]
    for creep in ((0.002, 0.0, 0.0), (0.0, 0.002, 0.0), (0.0, 0.0, 0.5)):
        sep = fastsim(a, b, N, *creep, mu=MU)
        wgt = fastsim(a, b, N, *creep, mu=MU, flexibility="weighted")
        for s, w in zip(sep, wgt, strict=True):
            assert w == pytest.approx(s, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("ellipse", ELLIPSES)
def test_monotone_in_creepage(ellipse):
    a, b = ELLIPSES[ellipse]
    s = np.linspace(0.0, 0.01, 401)
    for xi, eta in ((s, 0 * s), (0 * s, s), (0.6 * s, -0.8 * s)):
        out = fastsim(a, b, N, xi, eta, 0.0, mu=MU)
        assert np.all(np.diff(np.hypot(out.fx_n, out.fy_n)) >= -1e-9 * MU * N)


def test_odd_symmetry_and_pure_spin():
    a, b = ELLIPSES["a/b=0.5"]
    rng = np.random.default_rng(3)
    xi, eta = rng.uniform(-0.005, 0.005, (2, 200))
    phi = rng.uniform(-2.0, 2.0, 200)
    plus = fastsim(a, b, N, xi, eta, phi, mu=MU)
    minus = fastsim(a, b, N, -xi, -eta, -phi, mu=MU)
    for p, m in zip(plus, minus, strict=True):
        assert np.allclose(m, -p, rtol=1e-12, atol=1e-9)
    spin = fastsim(a, b, N, 0.0, 0.0, np.array([1e-3, 0.5, 2.0, 10.0]), mu=MU)
    assert np.all(np.abs(spin.fx_n) < 1e-9 * MU * N)  # zero up to rounding
    assert np.all(spin.fy_n < 0) and np.all(spin.mz_nm < 0)  # the signs of eq. 2-3


def test_vectorised_equals_a_per_contact_loop():
    rng = np.random.default_rng(11)
    n = 25
    a = rng.uniform(3.0, 9.0, n)
    b = rng.uniform(3.0, 9.0, n)
    load = rng.uniform(40e3, 120e3, n)
    xi, eta = rng.uniform(-0.004, 0.004, (2, n))
    phi = rng.uniform(-1.0, 1.0, n)
    mu = rng.uniform(0.1, 0.5, n)
    out = fastsim(a, b, load, xi, eta, phi, mu=mu)
    for i in range(n):
        one = fastsim(a[i], b[i], load[i], xi[i], eta[i], phi[i], mu=mu[i])
        for v, w in zip(out, one, strict=True):
            assert v[i] == pytest.approx(w, rel=1e-12, abs=1e-9)
    # broadcasting over leading dimensions
    grid = fastsim(6.0, 6.0, N, np.linspace(-0.003, 0.003, 4)[:, None, None],
                   np.linspace(-0.003, 0.003, 3)[None, :, None], np.zeros((1, 1, 2)), mu=MU)
    assert grid.fx_n.shape == (4, 3, 2)


def test_scalar_inputs_give_floats():
    out = fastsim(6.0, 6.0, N, 0.001, 0.0, 0.0, mu=MU)
    assert all(isinstance(v, float) for v in out) and out.law == "fastsim"


# --- the saturation laws against FASTSIM -----------------------------------------------------

def _range(a, b, kind, n=201, top=5.0):
    """Creepages from 0 to ``top`` times the one that saturates the linear force."""
    f = creep_coefficients(a, b)
    if kind == "spin":
        ph = np.linspace(0.0, top * MU * N / f.f12_nm, n)
        return 0 * ph, 0 * ph, ph
    s = np.linspace(0.0, top * MU * N / f.f33_n, n)
    return {"xi": (s, 0 * s, 0 * s), "eta": (0 * s, s, 0 * s),
            "xi=eta": (s / np.sqrt(2), s / np.sqrt(2), 0 * s)}[kind]


# Measured maxima of |F_law - F_fastsim| / (mu N) over 0 to 5 saturation creepages, a/b = 1
# and 0.5 (docs/creep.md): pure creepage (vector) SHE 0.011, Polach 0.044; combined xi = eta
# (resultant magnitude) SHE 0.013, Polach 0.046. Bounds: the maxima rounded up to the next
# percent plus one: they pin today's agreement, a law or FASTSIM change beyond it fails.
BOUNDS = {"she": 0.02, "polach": 0.06}


@pytest.mark.parametrize("law", ["she", "polach"])
@pytest.mark.parametrize("ellipse", ["circle", "a/b=0.5"])
@pytest.mark.parametrize("kind", ["xi", "eta"])
def test_laws_against_fastsim_pure_creepage(law, ellipse, kind):
    a, b = ELLIPSES[ellipse]
    xi, eta, phi = _range(a, b, kind)
    ref = fastsim(a, b, N, xi, eta, phi, mu=MU)
    out = creep_forces(xi, eta, phi, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law=law)
    diff = np.hypot(out.fx_n - ref.fx_n, out.fy_n - ref.fy_n) / (MU * N)
    assert diff.max() < BOUNDS[law]
    assert diff.max() > 0.005  # and they are different methods: not a tautology


@pytest.mark.parametrize("law", ["she", "polach"])
@pytest.mark.parametrize("ellipse", ["circle", "a/b=0.5"])
@pytest.mark.parametrize("flexibility", ["separate", "weighted"])
def test_laws_against_fastsim_combined_creepage_magnitude(law, ellipse, flexibility):
    # combined: the resultant's magnitude (its direction differs by method: see the next test)
    a, b = ELLIPSES[ellipse]
    xi, eta, phi = _range(a, b, "xi=eta")
    ref = fastsim(a, b, N, xi, eta, phi, mu=MU, flexibility=flexibility)
    out = creep_forces(xi, eta, phi, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law=law)
    diff = np.abs(np.hypot(out.fx_n, out.fy_n) - np.hypot(ref.fx_n, ref.fy_n)) / (MU * N)
    assert diff.max() < BOUNDS[law]


@pytest.mark.parametrize("ellipse", ["circle", "a/b=0.5", "a/b=0.1"])
@pytest.mark.parametrize("kind", ["xi", "eta", "xi=eta"])
def test_each_law_is_a_fastsim_variant_for_translational_creepage(ellipse, kind):
    # Polach's method (k_A = k_S = 1) is FASTSIM with the elliptic (Hertz) traction bound and
    # one weighted flexibility (measured <= 0.0044 mu N, a/b = 0.1 combined); SHE is FASTSIM
    # with the parabolic bound and separate flexibilities (0.011 mu N): docs/creep.md
    a, b = ELLIPSES[ellipse]
    xi, eta, phi = _range(a, b, kind)
    law_kw = dict(normal_force_n=N, a_mm=a, b_mm=b, mu=MU)
    pairs = (("polach", dict(pressure="elliptic", flexibility="weighted"), 0.006),
             ("she", dict(pressure="parabolic", flexibility="separate"), 0.015))
    for law, variant, bound in pairs:
        ref = fastsim(a, b, N, xi, eta, phi, mu=MU, **variant)
        out = creep_forces(xi, eta, phi, law=law, **law_kw)
        assert np.hypot(out.fx_n - ref.fx_n, out.fy_n - ref.fy_n).max() / (MU * N) < bound, law


def test_sliding_direction_of_the_laws_under_combined_creepage():
    # Polach slides in the creepage's direction (as the weighted FASTSIM); SHE keeps the
    # linear force's, (C11 xi, C22 eta) (as the separate FASTSIM)
    a, b = ELLIPSES["a/b=0.5"]
    xi = eta = 0.05
    she = creep_forces(xi, eta, 0, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law="she")
    pol = creep_forces(xi, eta, 0, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law="polach")
    sep = fastsim(a, b, N, xi, eta, 0.0, mu=MU)
    assert np.degrees(np.arctan2(pol.fy_n, pol.fx_n)) == pytest.approx(-135.0, abs=1e-9)
    assert np.arctan2(she.fy_n, she.fx_n) == pytest.approx(np.arctan2(sep.fy_n, sep.fx_n),
                                                           abs=1e-3)


@pytest.mark.parametrize("ellipse", ["circle", "a/b=0.5"])
def test_laws_against_fastsim_pure_spin(ellipse):
    # up to half the saturating spin the laws follow FASTSIM (measured: SHE 0.036, Polach
    # 0.021 of mu N); beyond, FASTSIM's lateral force peaks (0.67 mu N for the circle) and
    # falls, Polach's too, SHE's rises to mu N: SHE is wrong under large spin
    a, b = ELLIPSES[ellipse]
    xi, eta, phi = _range(a, b, "spin", top=0.5)
    ref = fastsim(a, b, N, xi, eta, phi, mu=MU)
    for law, bound in (("she", 0.05), ("polach", 0.03)):
        out = creep_forces(xi, eta, phi, normal_force_n=N, a_mm=a, b_mm=b, mu=MU, law=law)
        assert np.abs(out.fy_n - ref.fy_n).max() / (MU * N) < bound, law
    xi, eta, phi = _range(a, b, "spin", top=5.0)
    fs = -fastsim(a, b, N, xi, eta, phi, mu=MU).fy_n / (MU * N)
    pol = -creep_forces(xi, eta, phi, normal_force_n=N, a_mm=a, b_mm=b, mu=MU,
                        law="polach").fy_n / (MU * N)
    she = -creep_forces(xi, eta, phi, normal_force_n=N, a_mm=a, b_mm=b, mu=MU,
                        law="she").fy_n / (MU * N)
    assert fs.max() < 0.75 and fs[-1] < 0.8 * fs.max()
    assert pol[-1] < 0.8 * pol.max()
    assert she[-1] > 0.99


@pytest.mark.parametrize("ellipse, bounds", [("circle", ((0.35, 0.55), (0.55, 0.75))),
                                            ("a/b=0.5", ((0.2, 0.35), (0.65, 0.85)))])
def test_laws_depart_from_fastsim_under_combined_lateral_creepage_and_spin(ellipse, bounds):
    # recorded, not a target: the agreement above (pure creepage, combined translation,
    # pure spin) does not extend to lateral creepage with spin, the state of a tread near
    # the flange root in a sharp curve. Over |eta| <= 3 and phi <= 3 saturation creepages,
    # max |Fy_law - Fy_fastsim| / (mu N), measured: Polach against the elliptic-weighted
    # variant 0.471 (circle) and 0.272 (a/b = 0.5), SHE against the parabolic-separate one
    # 0.656 and 0.776 (SHE's lateral force saturates at mu N under spin). Its effect on
    # curving (Y/Q at 600 m) is in docs/modelling.md.
    a, b = ELLIPSES[ellipse]
    f = creep_coefficients(a, b)
    ue, up = np.meshgrid(np.linspace(-3, 3, 25), np.linspace(0, 3, 13))
    eta, phi = ue * MU * N / f.f11_n, up * MU * N / f.f12_nm
    kw = dict(normal_force_n=N, a_mm=a, b_mm=b, mu=MU)
    ref_p = fastsim(a, b, N, 0 * eta, eta, phi, mu=MU)
    ref_e = fastsim(a, b, N, 0 * eta, eta, phi, mu=MU, flexibility="weighted",
                    pressure="elliptic")
    pol = creep_forces(0 * eta, eta, phi, law="polach", **kw)
    she = creep_forces(0 * eta, eta, phi, law="she", **kw)
    d_pol = np.max(np.abs(pol.fy_n - ref_e.fy_n)) / (MU * N)
    d_she = np.max(np.abs(she.fy_n - ref_p.fy_n)) / (MU * N)
    assert bounds[0][0] < d_pol < bounds[0][1]
    assert bounds[1][0] < d_she < bounds[1][1]


@pytest.mark.parametrize("call, match", [
    (lambda: fastsim(6, 6, -1.0, 0.001, 0, 0, mu=MU), "normal_force_n must be > 0"),
    (lambda: fastsim(6, 6, N, float("nan"), 0, 0, mu=MU), "xi contains NaN"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=0.0), "mu must be > 0"),
    (lambda: fastsim(6, 0.5, N, 0.001, 0, 0, mu=MU), "a_over_b = 12 is outside"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, grid=(1, 40)), "grid must be"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, grid=(40.5, 40)), "grid must be"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, grid=40), "grid must be"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, flexibility="kalker"), "flexibility must"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, pressure="hertz"), "pressure must"),
    (lambda: fastsim(6, 6, N, 0.001, 0, 0, mu=MU, shear_modulus_pa=-1.0),
     "shear_modulus_pa must be > 0"),
])
def test_bad_input_one_line_error(call, match):
    with pytest.raises(ValueError, match=match) as info:
        call()
    assert "\n" not in str(info.value)
