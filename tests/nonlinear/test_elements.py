"""Suspension characteristics: parsing from the parameter file, one-line errors, forces."""

import numpy as np
import pytest

import articss
from articss.nonlinear import characteristics, nonlinear_model
from articss.nonlinear.elements import Suspension


def _suspension(chars, n_cars=1):
    lat = articss.lateral_model(articss.articulated(n_cars))
    n, nws = lat.n_dof, len(lat.wheelset_positions)
    return lat, Suspension(lat.elements(), n, n + 2 * nws, chars)


def test_every_spring_of_the_linear_model_is_recorded():
    """The recorded spring-dampers rebuild the linear model's suspension stiffness exactly."""
    lat, susp = _suspension({}, n_cars=3)
    n = lat.n_dof
    K = (susp.F.T @ (susp.k[:, None] * susp.D.toarray()))[:n, :n]
    wr = [e for e in lat.elements() if e.kind == "wheel_rail"]
    assert len(wr) == len(lat.wheelset_positions)
    # the linear model without creep and gravitational terms: K of f = 0, w_app = 0
    params = articss.load_parameters(f11=0.0, f12=0.0, f22=0.0, f33=0.0, w_app=0.0,
                                     w_app_end=0.0)
    bare = articss.lateral_model(articss.articulated(3, params=params))
    assert np.abs(K - np.asarray(bare.K)).max() <= 1e-12 * np.abs(bare.K).max()
    keys = {e.kind: dict(e.keys) for e in lat.elements() if e.kind != "wheel_rail"}
    assert keys["primary_lateral"] == {"k": "k_py", "c": "c_py"}
    ends = [e for e in lat.elements() if e.kind == "secondary_lateral" and e.name == "truck1"]
    assert dict(ends[0].keys) == {"k": "k_sy_end", "c": "c_sy_end"}


def test_parameter_file_section(tmp_path):
    path = tmp_path / "nl.toml"
    path.write_text("[nonlinear.secondary_lateral]\nclearance = 0.03\nbump_stiffness = 2e6\n"
                    "[nonlinear.secondary_yaw]\ndamper_curve = [[0, 0], [0.01, 2400], "
                    "[0.1, 6000]]\nseries_stiffness = 1.5e7\n")
    params = articss.load_parameters(path)
    chars = characteristics(params)
    assert chars["secondary_lateral"].clearance == 0.03
    curve = chars["secondary_yaw"].damper_curve
    assert curve[:, 0].min() < -0.1 and np.interp(-0.01, curve[:, 0], curve[:, 1]) == -2400
    nl = nonlinear_model(articss.articulated(2, params=params))
    assert "truck2_yaw_front_damper_stroke" in nl.state_labels
    assert any("secondary_lateral has a nonlinear" in n for n in nl.notes)
    # the linear models ignore the section
    assert params.replace(k_sy=3e5)["k_sy"] == 3e5
    assert "nonlinear" in params.to_dict()


@pytest.mark.parametrize("spec, message", [
    ({"secondary_lateal": {"clearance": 0.01}}, "did you mean 'secondary_lateral'"),
    ({"secondary_lateral": {"clearence": 0.01}}, "did you mean 'clearance'"),
    ({"secondary_lateral": {"clearance": -0.01}}, "must be finite and >= 0"),
    ({"secondary_lateral": {"stiffness_curve": [[0, 0], [0.01, 100], [0.005, 200]]}},
     "x must increase strictly"),
    ({"secondary_lateral": {"stiffness_curve": [[0, 10], [0.01, 100]]}}, "no preload"),
    ({"secondary_lateral": {"stiffness_curve": [[0, 0], [0.01, 100], [0.02, 50]]}},
     "must not decrease"),
    ({"secondary_lateral": {"stiffness_curve": [[0, 0]]}}, "at least two"),
    ({"secondary_lateral": {"stiffness_curve": [[0, 0], [0.01, 1]], "clearance": 0.01}},
     "not both"),
    ({"secondary_yaw": {"blow_off_velocity": 0.05}}, "go together"),
    ({"secondary_yaw": {"series_stiffness": 0.0}}, "must be finite and > 0"),
    ({"secondary_yaw": {"damper_curve": [[0, 0], [0.01, 10], [0.02, 10]],
                        "series_stiffness": 1e6}}, "increase strictly"),
])
def test_bad_characteristics_are_one_line_errors(spec, message):
    with pytest.raises(articss.ParameterError) as info:
        characteristics(articss.load_parameters(), spec)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_bad_curve_in_a_file_names_the_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[nonlinear.secondary_lateral]\nstiffness_curve = [[0, 0], [0.01]]\n")
    with pytest.raises(articss.ParameterError, match=r"stiffness_curve\[2\]|not an \[x, F\]"):
        articss.load_parameters(path)


def test_forces_of_the_characteristics():
    chars = characteristics(articss.load_parameters(), {
        "secondary_lateral": {"clearance": 0.03, "bump_stiffness": 2e6,
                              "blow_off_velocity": 0.1, "blow_off_damping": 1e4},
        "primary_lateral": {"stiffness_curve": [[0, 0], [0.005, 1e4], [0.01, 5e4]]},
        "secondary_roll": {"friction_force": 1e3}})
    lat, susp = _suspension(chars)
    i = susp.index("truck1")                  # end truck: k_sy_end = k_sy, c_sy_end
    k, c = susp.k[i], susp.c[i]
    d = np.zeros((len(susp.names), 4))
    v = np.zeros_like(d)
    d[i] = [0.01, 0.04, -0.05, 0.0]
    v[i] = [0.05, 0.0, 0.0, -0.3]
    f, fd, _ = susp.forces(d, v, np.zeros((0, 4)))
    expect = k * d[i] + np.array([0.0, 2e6 * 0.01, -2e6 * 0.02, 0.0])
    expect += np.array([c * 0.05, 0.0, 0.0, -(c * 0.1 + 1e4 * 0.2)])
    assert np.allclose(f[i], expect, rtol=1e-12)
    j = susp.index("truck1.ws1")               # primary lateral, odd curve, end slope kept
    d[j] = [0.0025, -0.0075, 0.02, 0.0]
    f, _, _ = susp.forces(d, np.zeros_like(d), np.zeros((0, 4)))
    assert np.allclose(f[j], [5e3, -3e4, 5e4 + 8e6 * 0.01, 0.0], rtol=1e-12)
    r = susp.index("truck1.roll_rear")
    v[r] = [0.01, -1.0, 0.0, 0.0]
    f, _, _ = susp.forces(np.zeros_like(d), v, np.zeros((0, 4)))
    expect = susp.c[r] * v[r] + 1e3 * np.tanh(v[r] / 0.01)
    assert np.allclose(f[r], expect, rtol=1e-12)


def test_series_stiffness_relaxes_as_a_maxwell_element():
    """A yaw damper with a series stiffness: the damper stroke follows the deflection with the
    time constant c/k_s (exact solution of z' = k_s (d - z)/c for a held deflection)."""
    ks = 4.8e6
    chars = characteristics(articss.load_parameters(),
                            {"secondary_yaw": {"series_stiffness": ks}})
    lat, susp = _suspension(chars)
    assert susp.n_series == 2
    i = susp.series[0]
    c = susp.c[i]
    d = np.zeros((len(susp.names), 1))
    d[i] = 1e-3
    z, dt = np.zeros((2, 1)), 1e-6
    for _ in range(2000):                      # explicit Euler, 1e-6 s << c/ks = 0.05 s
        zdot = susp.forces(d, np.zeros_like(d), z)[2]
        z = z + dt * zdot
    tau = c / ks
    assert z[0, 0] == pytest.approx(1e-3 * (1 - np.exp(-2000 * dt / tau)), rel=1e-3)
    f, fd, _ = susp.forces(d, np.zeros_like(d), z)
    assert fd[i, 0] == pytest.approx(ks * (1e-3 - z[0, 0]))
