import math

import pytest

import articss
from articss.parameters import BASE_KEYS, UNITS, ParameterError, baseline_path, load_parameters


def test_baseline_has_every_key_with_unit():
    p = load_parameters()
    for key in BASE_KEYS:
        assert math.isfinite(p[key])
        assert key in UNITS
    # the report's Table 2-2 as printed
    assert p.m_c == 25000 and p.m_w == 2000 and p.k_py == 3.92e6 and p.f11 == 6.55e6
    assert p.s_end == 8.75 and p.w_app_end == 8.75e4


def test_baseline_file_documents_every_value():
    text = baseline_path().read_text()
    for line in text.splitlines():
        if "=" in line and not line.lstrip().startswith(("#", "[")):
            assert "#" in line, f"value without unit/source comment: {line}"


def test_inherited_end_keys_follow_inner_value():
    p = load_parameters(k_sy=1.0e5)
    assert p.k_sy_end == 1.0e5
    assert p.k_yaw_end == p.k_jtm
    p2 = load_parameters(k_sy=1.0e5, k_sy_end=2.0e5)
    assert p2.k_sy_end == 2.0e5


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"conicty": 0.03}, "did you mean 'conicity'"),
        ({"m_c": float("nan")}, "m_c.*not finite"),
        ({"k_py": float("inf")}, "k_py.*not finite"),
        ({"m_w": 0.0}, "m_w.*> 0"),
        ({"i_cz": -1.0}, "i_cz.*> 0"),
        ({"s_f": 0.0}, "s_f.*> 0"),
        ({"c_jtm": -5.0}, "c_jtm.*>= 0"),
        ({"r0": "big"}, "r0.*not a number"),
        ({"car.3.f11": 1.0}, "unknown parameter 'f11' in section \\[car.3\\]"),
        ({"car.0.m_c": 1.0}, "index must be a positive integer"),
        ({"conventional.m_cc": 1.0}, "did you mean 'm_c'"),
        ({"bogie.3.m_t": 1.0}, "unknown section 'bogie.3'"),
    ],
    ids=["misspelt", "nan", "inf", "zero-mass", "neg-inertia", "zero-length", "neg-damping",
         "string", "wrong-element-key", "bad-index", "section-typo", "unknown-kind"],
)
def test_bad_values_are_named(kw, match):
    with pytest.raises(ParameterError, match=match):
        load_parameters(overrides=kw)


def test_bool_is_not_a_number():
    with pytest.raises(ParameterError, match="not a number"):
        load_parameters(m_c=True)


def test_file_overrides_and_elements(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text(
        "conicity = 0.035\n[car.3]\nm_c = 30000.0\n[truck.last]\nw_app = 9.0e4\n"
        "[coupler]\nk_y = 1.0e6\n"
    )
    p = load_parameters(f)
    assert p.conicity == 0.035 and p.m_c == 25000
    assert p.car(3, 10)["m_c"] == 30000 and p.car(4, 10)["m_c"] == 25000
    assert p.truck(11, 11)["w_app"] == 9.0e4
    assert p.section("coupler")["k_y"] == 1.0e6
    c = articss.articulated(10, params=p)
    assert c.car(3).values["m_c"] == 30000
    # an explicit element override beats the Model II end value
    assert c.truck(11).values["w_app"] == 9.0e4 and c.truck(1).values["w_app"] == 8.75e4


@pytest.mark.parametrize(
    "text, match",
    [("conicty = 0.1\n", "conicty"), ("m_c = \n", "not valid TOML"),
     ("[cars]\nm_c = 1.0\n", "unknown parameter 'cars'"), ("[car.x]\nm_c = 1.0\n", "index")],
    ids=["typo", "syntax", "bad-section", "bad-index"],
)
def test_bad_files(tmp_path, text, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        load_parameters(f)


def test_missing_file():
    with pytest.raises(ParameterError, match="cannot read"):
        load_parameters("/nonexistent/params.toml")


def test_replace_is_validated_and_copies():
    p = load_parameters()
    q = p.replace(**{"truck.first.k_py": 1.0e6})
    assert p.elements == {} and q.truck(1, 11)["k_py"] == 1.0e6
    with pytest.raises(ParameterError):
        p.replace(k_py=-1.0)


# ---------------------------------------------------------------- property tests (hypothesis)
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from articss.parameters import SPEC  # noqa: E402

_POSITIVE = sorted(k for k, (_, _, rule) in SPEC.items() if rule == "pos")
_NONNEG = sorted(k for k, (_, _, rule) in SPEC.items() if rule == "nonneg")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=st.sampled_from(_POSITIVE), factor=st.floats(0.01, 100.0))
def test_positive_keys_accept_positive_values_and_refuse_others(key, factor):
    base = load_parameters()
    value = float(base[key]) * factor if base[key] > 0 else factor
    p = load_parameters(overrides={key: value})
    assert p[key] == pytest.approx(value)
    # replace() is the same operation, and a second replace of the same value is a no-op
    assert base.replace(**{key: value})[key] == p[key]
    assert p.replace(**{key: value}).to_dict() == p.to_dict()
    for bad in (0.0, -value, float("nan"), float("inf")):
        with pytest.raises(ParameterError, match=key):
            load_parameters(overrides={key: bad})


@settings(max_examples=40, deadline=None)
@given(key=st.sampled_from(_NONNEG), value=st.floats(0.0, 1e8))
def test_nonnegative_keys(key, value):
    if key in ("f11", "f33") and value == 0.0:
        # one of Kalker's coefficients alone at 0 is no contact (they vanish together)
        with pytest.raises(ParameterError, match="vanish together"):
            load_parameters(overrides={key: value})
        return
    assert load_parameters(overrides={key: value})[key] == pytest.approx(value)
    if value > 0:
        with pytest.raises(ParameterError, match=key):
            load_parameters(overrides={key: -value})


@settings(max_examples=30, deadline=None)
@given(index=st.integers(1, 10), value=st.floats(1e3, 1e5))
def test_element_overrides_touch_one_element_only(index, value):
    p = load_parameters(overrides={f"car.{index}.m_c": value})
    for k in range(1, 11):
        expected = value if k == index else load_parameters().m_c
        assert p.car(k, 10)["m_c"] == pytest.approx(expected)
