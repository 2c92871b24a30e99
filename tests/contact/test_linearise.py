"""Linear parameters from the contact (articss.contact.linearise): exact cone cases, symmetry,
loads from a hand count of the masses, the round trip through the parameter set, errors."""

import math

import numpy as np
import pytest

import articss
from articss.contact import (
    conical_wheel,
    contact_geometry,
    creep_coefficients,
    en15302_case,
    hertz_contact,
    linearise,
    linearise_amplitudes,
    max_amplitude_mm,
    parse_contact,
    standard_profile,
)
from articss.contact.linearise import SAMPLES
from articss.contact.loads import STANDARD_GRAVITY as G
from articss.models.factory import ModelPoint

LAMBDA = 0.05
A_BASE = 0.7175  # the baseline's semi-gauge a, m


@pytest.fixture(scope="module")
def cone_knife(knife_rail):
    return contact_geometry(conical_wheel(LAMBDA), knife_rail, inclination=0.0)


@pytest.fixture(scope="module")
def s1002():
    return parse_contact("S1002/60E1/40").table()


# ------------------------------------------------------------------ the cone: exact values
@pytest.mark.parametrize("method", ["en15302", "harmonic", "regression"])
def test_cone_on_knife_edge_gives_the_cone_back(cone_knife, method):
    """A cone of slope lambda on knife-edge rails, no roll (EN 15302's geometry):
    delta_r = 2 lambda y, phi = delta_r / (2 e), contact angles atan(lambda) on both wheels,
    so lambda_eq = lambda, Gamma = lambda a / e, Delta = 0, delta0 = atan(lambda)."""
    e_m = 1e-3 * cone_knife.e_mm
    for lin in linearise_amplitudes(cone_knife, None, [0.5, 3.0, 8.0], method=method,
                                    creep=False, loads=False):
        assert lin.conicity == pytest.approx(LAMBDA, rel=1e-9)
        # the table's roll is one Newton step of the rigid seat: delta_r/(2e) to 1e-4
        assert lin.gamma == pytest.approx(LAMBDA * A_BASE / e_m, rel=2e-4)
        assert np.all(np.abs(lin.delta) < 1e-9)
        assert lin.delta0 == pytest.approx(math.atan(LAMBDA), abs=1e-9)
        # r0: the cone's radius under the contact, 460 mm - lambda * (wheel contact point)
        assert lin.r0_m == pytest.approx(1e-3 * float(cone_knife.r_l_mm[1500]), rel=1e-9)
        assert set(lin.keys) == {"conicity", "gamma", "delta", "delta0", "r0"}


def test_cone_gives_the_reports_linear_model_with_the_geometrys_gamma_delta(cone_knife):
    """The model from the linearised keys is the report's model with lambda, the cone's
    Gamma = lambda a/e, Delta = 0 and delta0 = atan(lambda) typed: every matrix equal."""
    point = ModelPoint(n_cars=2)
    lin = linearise(cone_knife, point, creep=False, loads=False)
    assert lin.gamma[0] == pytest.approx(LAMBDA * A_BASE / (1e-3 * cone_knife.e_mm), rel=2e-4)
    typed = point.replace(conicity=LAMBDA, gamma=float(lin.gamma[0]), delta=0.0,
                          delta0=math.atan(LAMBDA), r0=lin.r0_m).model()
    got = point.replace(lin.keys).model()
    for name in ("M", "K", "C0", "C1", "C2"):
        assert np.allclose(getattr(got, name), getattr(typed, name), rtol=1e-6, atol=1e-9), name
    # creep coefficients and loads of the point are kept (creep=False, loads=False)
    assert point.replace(lin.keys).params["f11"] == 6.55e6
    assert point.replace(lin.keys).params["w_app"] == 1.5e5


def test_cone_on_a_real_rail_head_has_hertz_creep(s1002, cone_knife):
    """On the 60E1 crown a cone keeps lambda, Delta = 0 and gets a Hertz ellipse (knife edges
    have none: refused in one line)."""
    t = contact_geometry(conical_wheel(0.025), standard_profile("60E1"), inclination=1 / 40)
    lin = linearise(t)
    assert lin.conicity == pytest.approx(0.025, rel=1e-9)
    assert np.all(np.abs(lin.delta) < 1e-9) and lin.delta0 == pytest.approx(math.atan(0.025))
    assert np.all(np.isfinite(lin.f11_n)) and np.all(lin.a_over_b > 0.1)
    with pytest.raises(ValueError, match="outside Kalker's table") as exc:
        linearise(cone_knife)
    assert "\n" not in str(exc.value)


# ------------------------------------------------------------------ symmetry, methods
def test_mirror_symmetry_of_a_dissimilar_pair():
    """Exchanging left and right (E9: wheels A and B) mirrors the table: the same gains."""
    kw = en15302_case("E9").geometry_kwargs()
    t1 = contact_geometry(**kw, y_max_mm=8.0)
    kw["wheel"], kw["wheel_right"] = kw["wheel_right"], kw["wheel"]
    t2 = contact_geometry(**kw, y_max_mm=8.0)
    for method in ("en15302", "harmonic"):
        a, b = (linearise(t, amplitude_mm=3.0, method=method, creep=False) for t in (t1, t2))
        assert b.centre_mm == pytest.approx(-a.centre_mm, abs=1e-6)
        for name in ("conicity", "delta0", "r0_m", "roll_gain_per_m", "angle_gain_per_m"):
            assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-6, abs=1e-12), \
                name


def test_symmetric_pair_is_centred_and_the_scale_is_the_two_conicities(s1002):
    en = linearise(s1002, amplitude_mm=3.0)
    h = linearise(s1002, amplitude_mm=3.0, method="harmonic")
    assert en.centre_mm == pytest.approx(0.0, abs=1e-9)
    # harmonic: gamma is a times the describing function of the roll, no scale
    y = np.sin(2 * np.pi * np.arange(SAMPLES) / SAMPLES)
    gain = 2 * np.mean(np.interp(3.0 * y, s1002.y_mm, s1002.roll_rad) * y) / 3.0
    assert h.gamma[0] == pytest.approx(A_BASE * 1e3 * gain, rel=1e-12)
    # EN 15302: the same gain scaled by tan_gamma_e / lambda_h on the same oscillation
    assert en.gamma[0] == pytest.approx(h.gamma[0] * en.conicity / en.harmonic_conicity,
                                        rel=1e-9)
    assert en.harmonic_conicity == pytest.approx(h.conicity, rel=1e-6)
    assert en.conicity == pytest.approx(0.1741, abs=5e-4)     # docs/contact.md: 0.174


# ------------------------------------------------------------------ loads, Hertz, Kalker
def _hand_wheel_loads():
    """Static wheel loads of the baseline 10-car Model II consist counted by hand."""
    end = 5000 + 25000 * 10.8 / (10.8 + 8.75)
    next_to_end = 5000 + 250 + 25000 * 8.75 / 19.55 + 12500
    inner = 5000 + 250 + 2 * 12500
    kg = np.array([end, next_to_end] + [inner] * 7 + [next_to_end, end])
    return G * (kg / 2 + 2000) / 2


def test_creep_coefficients_and_w_app_are_their_formulas_at_the_hand_counted_loads(s1002):
    lin = linearise(s1002, articss.articulated(10), amplitude_mm=2.0)
    q = _hand_wheel_loads()
    assert lin.wheel_load_n == pytest.approx(q, rel=1e-12)
    assert lin.axle_load_n == pytest.approx(2 * q, rel=1e-12)
    y = 2.0 * np.sin(2 * np.pi * np.arange(SAMPLES) / SAMPLES)
    young = 2 * 8.1e10 * 1.28
    for i in (0, 1, 5):
        f = np.zeros(4)
        for side in ("left", "right"):
            h = hertz_contact(s1002, q[i], side=side, young_pa=young, poisson=0.28)
            a = np.interp(y, s1002.y_mm, h.a_mm)
            b = np.interp(y, s1002.y_mm, h.b_mm)
            cc = creep_coefficients(a, b, poisson=0.28, shear_modulus_pa=8.1e10)
            f += [cc.f11_n.mean(), cc.f12_nm.mean(), cc.f22_nm2.mean(), cc.f33_n.mean()]
        got = [lin.f11_n[i], lin.f12_nm[i], lin.f22_nm2[i], lin.f33_n[i]]
        assert got == pytest.approx(f / 2, rel=1e-12)
        assert lin.truck(f"truck{i + 1}")["w_app"] == pytest.approx(2 * q[i], rel=1e-12)
    # Hertz at fixed curvatures: a, b ~ N^(1/3), so f11, f33 ~ N^(2/3), f12 ~ N, f22 ~ N^(4/3)
    r = q[0] / q[5]
    assert lin.f11_n[0] / lin.f11_n[5] == pytest.approx(r ** (2 / 3), rel=1e-9)
    assert lin.f33_n[0] / lin.f33_n[5] == pytest.approx(r ** (2 / 3), rel=1e-9)
    assert lin.f12_nm[0] / lin.f12_nm[5] == pytest.approx(r, rel=1e-9)
    assert lin.f22_nm2[0] / lin.f22_nm2[5] == pytest.approx(r ** (4 / 3), rel=1e-9)


# ------------------------------------------------------------------ the round trip
@pytest.mark.parametrize("make", [lambda: ModelPoint(n_cars=10),
                                  lambda: ModelPoint(n_cars=4, consist_model="I"),
                                  lambda: ModelPoint(blocks=("conventional", 3,
                                                             "conventional")),
                                  lambda: ModelPoint(n_cars=3).replace(
                                      **{"truck.2.f11": 1e6, "car.2.m_c": 30000.0})],
                         ids=["II-10", "I-4", "mixed", "overrides"])
def test_the_keys_round_trip_to_every_truck(make, s1002):
    point = make()
    lin = linearise(s1002, point)
    params = articss.load_parameters(**lin.keys)          # builds from the baseline
    assert params["conicity"] == lin.conicity
    consist = point.replace(lin.keys).consist()
    assert tuple(t.name for t in consist.trucks) == lin.trucks
    for t in consist.trucks:
        want = lin.truck(t.name)
        for k in ("conicity", "gamma", "delta", "delta0", "r0", "f11", "f12", "f22", "f33",
                  "w_app"):
            assert t.values[k] == pytest.approx(want[k], rel=1e-9), (t.name, k)
    # the loads follow the point's own masses (car 2 heavier in the last case)
    assert lin.axle_load_n.sum() * 2 == pytest.approx(G * sum(
        [c.values["m_c"] for c in consist.cars] + [j.mass for j in consist.joints]
        + [t.values["m_t"] + 2 * t.values["m_w"] for t in consist.trucks]), rel=1e-12)
    assert set(lin.provenance) == set(lin.keys)
    # one path: with_contact is replace(keys), and the source names the contact
    wc = point.with_contact(s1002)
    assert dict(wc.params.values) == dict(point.replace(lin.keys).params.values)
    assert "contact S1002/60E1/40 at 3 mm" in wc.params.source


def test_the_parameter_file_round_trips(tmp_path, s1002):
    lin = linearise(s1002, ModelPoint(n_cars=10))
    path = tmp_path / "contact.toml"
    text = lin.to_toml(path)
    assert "[truck.1]" in text and "[contact]" in text
    back = articss.load_parameters(path)
    direct = articss.load_parameters(**lin.keys)
    for k, v in direct.values.items():
        assert back[k] == pytest.approx(v, rel=1e-8), k
    assert {k: dict(v) for k, v in back.elements.items()}.keys() == direct.elements.keys()


def test_the_critical_speed_follows_the_contact(s1002):
    """Measured on the 10-car baseline (docs/validation.md): the pair at 1:40 and 3 mm gives
    193.4 km/h; the report's typed wheel-rail values 320.9."""
    res = articss.critical_speed(ModelPoint().with_contact(s1002).model())
    assert res.speed_kmh == pytest.approx(193.4, abs=0.5)
    assert res.frequency_hz == pytest.approx(4.31, abs=0.05)


# ------------------------------------------------------------------ errors
@pytest.mark.parametrize("call, match", [
    (lambda t: linearise(t, amplitude_mm=7.0), "largest amplitude on the tread is 6.61"),
    (lambda t: linearise(t, amplitude_mm=0.0), "amplitude_mm must be finite and > 0"),
    (lambda t: linearise(t, amplitude_mm=float("nan")), "amplitude_mm must be finite"),
    (lambda t: linearise(t, amplitude_mm="three"), "amplitude_mm must be a number"),
    (lambda t: linearise(t, amplitude_mm=[1, 2]), "linearise_amplitudes takes several"),
    (lambda t: linearise(t, method="exact"), "unknown method 'exact'"),
    (lambda t: linearise(t, poisson=0.6), "poisson must be in"),
    (lambda t: linearise(t, shear_modulus_pa=81.0), "not a metal's"),
    (lambda t: linearise(t, gauge_mm=1440), "belong to a spec"),
    (lambda t: linearise("S1003/60E1/40"), "neither a standard profile"),
    (lambda t: linearise("S1002/60E1/40", gauge_mm=1600), "gauge_mm must be within"),
])
def test_bad_inputs_are_one_line_errors(call, match, s1002):
    with pytest.raises(ValueError, match=match) as exc:
        call(s1002)
    assert "\n" not in str(exc.value)


def test_wrong_kinds_are_type_errors(s1002):
    with pytest.raises(TypeError, match="contact must be"):
        linearise(42)
    with pytest.raises(TypeError, match="consist must be"):
        linearise(s1002, "ten cars")


def test_max_amplitude_is_the_flange_limit(s1002):
    a = max_amplitude_mm(s1002)
    assert a == pytest.approx(s1002.flange_contact_mm, abs=2e-3)
    linearise(s1002, amplitude_mm=a, creep=False)
    with pytest.raises(ValueError, match="flange contact"):
        linearise(s1002, amplitude_mm=a + 0.01)


def test_the_contact_angle_coefficient_has_its_own_scale_bound():
    """Real contacts have delta of tens (S1002/60E1 1:40: 10 at 3 mm): the scale rule bounds
    it at 1000; conicity and gamma stay bounded at 1."""
    from articss.parameters import scale_problems

    assert scale_problems(articss.load_parameters(delta=38.0)) == []
    assert "exceeds 1000" in scale_problems(articss.load_parameters(delta=2000.0))[0]
    assert "exceeds 1 " in scale_problems(articss.load_parameters(conicity=2.0))[0]
    assert "exceeds 1 " in scale_problems(articss.load_parameters(gamma=-2.0))[0]


def test_the_documented_numbers():
    """docs/modelling.md and docs/validation.md: S1002/60E1 at 1:40 and 3 mm, the W_app
    readings, and Table 2-3's lambda = 0.025 as a cone on 60E1 with Hertz creep."""
    point = ModelPoint()
    lin = linearise("S1002/60E1/40", point)
    assert lin.conicity == pytest.approx(0.1741, abs=5e-5)
    assert lin.gamma[0] == pytest.approx(0.0403, abs=5e-5)
    assert lin.delta[0] == pytest.approx(10.43, abs=5e-3)
    assert lin.f11_n[5] == pytest.approx(11.88e6, rel=5e-4)
    assert lin.f33_n[5] == pytest.approx(13.18e6, rel=5e-4)
    assert lin.axle_load_n[[0, 1, 5]] == pytest.approx([111.8e3, 161.5e3, 167.9e3], abs=60)
    base = point.with_contact(lin)
    typed = base.replace(**{f"truck.{i}.w_app": (8.75e4 if i in (1, 11) else 1.5e5)
                            for i in range(1, 12)})
    assert articss.critical_speed(typed.model()).speed_kmh == pytest.approx(186.5, abs=0.06)
    rails = articss.critical_speed(point.replace(**{
        f"truck.{i}.w_app": float(w) for i, w in enumerate(lin.axle_load_n, 1)}).model())
    assert rails.speed_kmh == pytest.approx(321.5, abs=0.06)
    cone = contact_geometry(conical_wheel(0.025), standard_profile("60E1"), inclination=1 / 40)
    res = articss.critical_speed(point.with_contact(cone).model())
    assert res.speed_kmh == pytest.approx(412.2, abs=0.06)
