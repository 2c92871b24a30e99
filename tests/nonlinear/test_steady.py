"""Steady states: the nonlinear curving of the constant-conicity consist is the linear one."""

import numpy as np
import pytest

import articss
from articss.curving.steady import curving_basis
from articss.nonlinear import equilibrium, nonlinear_model


@pytest.fixture(scope="module")
def ten_cars():
    lat = articss.lateral_model(articss.articulated(10))
    return lat, nonlinear_model(lat)


@pytest.mark.parametrize("radius, cant", [(4000.0, 0.0), (4000.0, 0.1), (2500.0, 0.15)])
def test_curving_equals_the_linear_curving(ten_cars, radius, cant):
    """Newton from the centred state on the nonlinear elements (each evaluated in the tangent
    frame at its own coordinate, the wheelsets' yaw rate in the creepages, the in-plane
    acceleration on the masses) reaches the linear curving solution of articss.curve: the
    same coordinates to 1e-9 of the largest, the same wheel-rail forces."""
    lat, nl = ten_cars
    V = 80.0
    eq = equilibrium(nl, V=V, curvature=1.0 / radius, cant=cant,
                     x0=np.zeros(nl.nstates))
    assert eq.converged and eq.iterations >= 1 and eq.residual < 1e-10
    q_lin = curving_basis(lat).q(1.0 / radius, V * V / radius - 9.81 * cant / 1.5, V)
    q = eq.state[:lat.n_dof]
    assert np.abs(q - q_lin).max() <= 1e-9 * np.abs(q_lin).max()
    lin = articss.curve(lat, radius, speed=V, cant_m=cant)
    for k, ws in enumerate(lin.wheelsets[:4]):
        name = nl.core.wr.names[k]
        assert eq.outputs[f"{name.replace('.', '_')}_y_rel"] == pytest.approx(ws.y_rel,
                                                                                rel=1e-9)
    # the track-shifting force sum Y of every wheelset is the linear curving's
    for k, ws in enumerate(lin.wheelsets):
        name = nl.core.wr.names[k].replace(".", "_")
        assert eq.outputs[f"{name}_sum_y_force"] == pytest.approx(
            ws.track_shift_force, rel=1e-8, abs=1e-8 * abs(lin.wheelsets[0].track_shift_force))


def test_no_equilibrium_is_a_result_not_a_number():
    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="she")
    eq = equilibrium(nl, V=60.0, curvature=1.0 / 60.0, cant=0.0)
    assert not eq.converged
    assert "no equilibrium" in eq.message or "did not converge" in eq.message
    assert eq.outputs == {}


def test_tangent_track_equilibrium_is_centred():
    nl = nonlinear_model(articss.articulated(2), "S1002/60E1/40", creep_law="polach")
    eq = equilibrium(nl, V=60.0)
    assert eq.converged and eq.iterations == 0
    assert np.abs(eq.state).max() == 0.0
