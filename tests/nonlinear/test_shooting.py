"""Periodic orbits by shooting: the long runs' cycle, Floquet multipliers, the fold and the
unstable branch towards the Hopf point."""

import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.nonlinear import linear_critical_speed, nonlinear_model, periodic_orbit, simulate
from articss.nonlinear.bifurcation import amplitude_frequency
from articss.nonlinear.shooting import orbit_branch, section_state


@pytest.fixture(scope="module")
def table_car():
    return nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="linear")


@pytest.mark.slow
def test_shooting_finds_the_long_run_cycle_and_both_branches(table_car):
    """At 100 km/h a long run settles on a 0.53 mm, 4.6 Hz cycle; Newton on the period map
    from its section state converges to the same cycle (amplitude and frequency within 1 %
    of the long run's last 2 s, measured 0.6 % and 0.1 %) with every non-trivial Floquet
    multiplier inside the unit circle (0.97). Continued to smaller crossing rates, the speed
    falls to a fold between the long runs' 90 km/h (alive) and 80 km/h (decays), then rises
    on the unstable branch (a multiplier outside the circle) to the linear critical speed of
    the centred state (116.4 km/h), where the vanishing cycle must end (Hopf)."""
    nl = table_car
    V = 100 * KMH
    x0 = nl.centred_state()
    x0[nl.state_position("truck1.ws1.y")] = 0.005
    run = simulate(nl, 5.0, V=V, x0=x0)
    t = np.asarray(run.time)
    w = t >= 3.0
    amp, freq = amplitude_frequency(t[w], run.signal("truck1_ws1_y_rel")[w])
    xs, T = section_state(nl, np.asarray(run.states)[:, -1], V)
    orb = periodic_orbit(nl, xs, T, V)
    assert orb.converged and orb.residual < 1e-7
    assert orb.amplitude == pytest.approx(amp, rel=1e-2)
    assert orb.frequency == pytest.approx(freq, rel=1e-2)
    assert orb.stable is True and orb.accuracy < 0.05
    br = orbit_branch(nl, orb, [0.014, 0.012, 0.010, 0.008, 0.006, 0.003, 0.0015])
    assert all(o.converged for o in br)
    speeds = [o.speed / KMH for o in (orb, *br)]
    fold = min(speeds)
    assert 80.0 < fold < 90.0
    assert speeds.index(fold) not in (0, len(speeds) - 1)       # a turning point
    assert br[-1].stable is False and br[-1].amplitude < 1e-4
    lin = linear_critical_speed(nl, vmin=100 * KMH, vmax=130 * KMH, n=4)
    # the vanishing cycle (0.04 mm) ends at the centred state's Hopf point within 1 % (measured
    # 0.7 %: the table is piecewise linear on 0.01 mm, the linearisation takes the slope of
    # the interval at the centre, a 0.04 mm cycle averages over eight intervals)
    assert speeds[-1] == pytest.approx(lin.speed / KMH, rel=1e-2)
    assert br[-1].frequency == pytest.approx(lin.frequency, rel=0.02)
