"""One track profile under every wheelset at its exact delay."""

import numpy as np
import pytest

import articss
from articss.nonlinear import nonlinear_model, track_excitation
from articss.ride.track import DiscreteIrregularity, random_profile, track_spectrum


@pytest.fixture(scope="module")
def model():
    return nonlinear_model(articss.articulated(2))


def test_every_wheelset_sees_the_profile_at_its_own_delay(model):
    x = np.arange(0.0, 400.0, 0.05)
    z = 1e-3 * np.sin(2 * np.pi * x / 25.0)
    ex = track_excitation(model, alignment=(x, z))
    V = 70.0
    t = np.linspace(0.5, 3.0, 7)
    u = ex.inputs(t, V)
    nws = len(ex.positions)
    s = V * t[None, :] - ex.positions[:, None]
    exact = 1e-3 * np.sin(2 * np.pi * s / 25.0) * (s >= 0)
    rate = V * 1e-3 * 2 * np.pi / 25.0 * np.cos(2 * np.pi * s / 25.0) * (s >= 0)
    # cubic spline of 0.05 m samples of a 25 m wave: error ~ (2 pi h / L)^4 / 384 of it
    assert np.abs(u[:nws] - exact).max() < 1e-9
    assert np.abs(u[3 * nws:4 * nws] - rate).max() < 1e-6 * np.abs(rate).max()
    assert not np.any(u[nws:3 * nws]) and not np.any(u[4 * nws:])


def test_ramp_distance_and_fade_in(model):
    x, z = random_profile(track_spectrum("erri-low", "alignment"), 300.0, 0.25, seed=2,
                          wavelength_min=3.0, wavelength_max=70.0)
    ex = track_excitation(model, alignment=(x, z), fade_in_m=20.0)
    w0, _ = ex.at_distance(np.array([0.0]), np.array([50.0]))
    assert w0[0, 0, 0] == 0.0                  # faded in: no initial kick
    ramp = ex.inputs(np.array([0.0, 1.0, 2.0]), lambda t: 40.0 + 10.0 * t)
    const = ex.inputs(np.array([0.0, 45.0 / 40.0, 2.0]), 40.0)   # 45 m after 1 s of the ramp
    nws = len(ex.positions)
    assert ramp[0, 1] == pytest.approx(const[0, 1], abs=1e-12)
    # the rate carries the speed of the moment (50 m/s after 1 s)
    assert ramp[3 * nws, 1] == pytest.approx(const[3 * nws, 1] * 50.0 / 40.0, rel=1e-9)


def test_discrete_irregularity_and_errors(model):
    bump = DiscreteIrregularity("cosine-bump", 0.01, 10.0, start=5.0)
    ex = track_excitation(model, crosslevel=bump)
    w, _ = ex.at_distance(np.array([10.0]), np.array([30.0]))
    assert w[1, 0, 0] == pytest.approx(float(bump.profile(10.0)), abs=1e-8)
    with pytest.raises(ValueError, match="at least one"):
        track_excitation(model)
    with pytest.raises(ValueError, match="uniformly spaced"):
        track_excitation(model, alignment=(np.array([0.0, 1.0, 3.0, 4.0]), np.zeros(4)))
    with pytest.raises(ValueError, match="same x grid"):
        track_excitation(model, alignment=(np.arange(10.0), np.zeros(10)),
                         gauge=(np.arange(11.0), np.zeros(11)))
