"""Parameter maps by continuation (articss.studies.continuation): the same map as the ordinary
search.

The reference is always the ordinary (dense default) search of the same point, computed
independently here; the continued answer must agree to the search tolerance (0.01 km/h),
with the same outcome class and the same critical-mode location.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from articss.parameters import load_parameters
from articss.stability.newton import track_critical_speed
from articss.studies import continuation as cont
from articss.studies import sweeps as studies

C_JTM = load_parameters()["c_jtm"]


def _same_map(a, b):
    assert list(a["outcome"]) == list(b["outcome"])
    va, vb = a["critical_speed_kmh"], b["critical_speed_kmh"]
    assert np.array_equal(np.isnan(va), np.isnan(vb))
    ok = ~np.isnan(va)
    # 0.01 km/h: the tolerance both searches locate a crossing to.
    assert np.max(np.abs(va[ok] - vb[ok]), initial=0.0) <= 0.01
    crit = a["outcome"] == "critical"
    assert list(a["largest_element"][crit]) == list(b["largest_element"][crit])
    assert np.allclose(a["frequency_hz"][crit], b["frequency_hz"][crit], rtol=1e-4)


@pytest.fixture(scope="module")
def maps():
    # 7 cars, low conicity: the critical mode moves between the end joints and the trucks
    # from point to point (joint8.y, joint2.y, joint1.y, truck1.ws1.y, truck8.ws1.y), and
    # vmin 190 and vmax 330 put points of every outcome class in it (unstable at vmin: the
    # joint mode at 0.015 / 2x yaw damping, 184 km/h; stable throughout: above 330 km/h).
    axes = {"conicity": np.linspace(0.015, 0.03, 4), "c_jtm": np.linspace(1.0, 2.0, 4) * C_JTM}
    kw = dict(n_cars=7, linked={"c_jtf": "c_jtm"}, vmin_kmh=190.0, vmax_kmh=330.0, n_jobs=1)
    dense = studies.grid(axes, continuation=False, **kw)
    cont_map = studies.grid(axes, continuation=True, **kw)
    return dense, cont_map


def test_continued_map_equals_the_dense_map(maps):
    dense, cont_map = maps
    assert {"critical", "stable", "unstable_at_vmin"} <= set(dense["outcome"])
    _same_map(dense, cont_map)
    obtained = list(cont_map["obtained"])
    assert set(obtained) <= set(cont.OBTAINED)
    assert obtained.count("continued") >= 2  # it did continue ...
    assert obtained.count("fallback") >= 1   # ... and refused some continuations


def test_continuation_off_is_the_old_path(maps):
    dense, _ = maps
    assert set(dense["obtained"]) == {"direct"}
    assert set(dense["verified"]) == {""}
    axes = {"conicity": [0.02, 0.021], "c_jtm": [C_JTM]}
    rows = [studies.critical_point({"conicity": v, "c_jtm": C_JTM}, n_cars=3)
            for v in (0.02, 0.021)]
    off = studies.grid(axes, n_cars=3, n_jobs=1, continuation=False)
    assert set(off["obtained"]) == {"direct"}
    assert list(off["critical_speed_kmh"]) == [r["critical_speed_kmh"] for r in rows]
    # the default of a map and of a sweep is off
    assert set(studies.grid(axes, n_cars=3, n_jobs=1)["obtained"]) == {"direct"}
    assert set(studies.sweep("conicity", [0.02, 0.021], n_cars=3, n_jobs=1)["obtained"]) \
        == {"direct"}
    # on: the first point by the ordinary search, the second continued, equal to its
    # ordinary search to the tolerance
    on = studies.grid(axes, n_cars=3, n_jobs=1, continuation=True)
    assert list(on["obtained"]) == ["direct", "continued"]
    assert on["critical_speed_kmh"][0] == rows[0]["critical_speed_kmh"]
    assert abs(on["critical_speed_kmh"][1] - rows[1]["critical_speed_kmh"]) <= 0.01
    assert on["verified"][1].startswith("continued: Newton from the neighbour's")
    assert "not excluded: an instability window wholly below" in on["verified"][1]


def test_the_window_verification_cannot_see_a_window_born_between_neighbours():
    # Why continuation is off by default (module docstring, "Guarantee"). Low secondary
    # lateral damping (5 cars, conicity 0.0233): at c_sy = 0.0667 of the baseline the
    # model has no instability below the hunting crossing (339.8 km/h); at 0.05 a car-body
    # mode is unstable from 114.7 km/h. Continued from the first, the window verification
    # (stable 0.005 km/h below ~339.9) accepts the hunting crossing; the dense certificate
    # (verify="scan") and the dense default find the window.
    c_sy = load_parameters()["c_sy"]
    calls = [{"conicity": np.linspace(0.015, 0.04, 10)[3], "c_sy": f * c_sy}
             for f in np.linspace(0.0, 0.15, 10)[[4, 3]]]
    ref = [studies.critical_point(c, n_cars=5) for c in calls]
    assert ref[0]["critical_speed_kmh"] > 330.0 and ref[1]["critical_speed_kmh"] < 120.0

    def strip(**opts):
        return cont.run_strip(calls, lambda c: studies.critical_point(c, n_cars=5),
                              lambda c: cont.point_model(c, n_cars=5), vmin_kmh=20.0,
                              vmax_kmh=600.0, method="auto",
                              opts=cont.ContinuationOptions(**opts))
    window = strip()
    assert window[1]["obtained"] == "continued"
    assert window[1]["critical_speed_kmh"] > 330.0  # the blind spot, as documented
    assert "not excluded: an instability window wholly below" in window[1]["verified"]
    scan = strip(verify="scan")
    assert scan[1]["obtained"] == "fallback"
    assert scan[1]["critical_speed_kmh"] == ref[1]["critical_speed_kmh"]


# Two neighbours of the goal-4 map (10 cars) across a mode switch: truck11.ws1.y
# (286.29 km/h) and truck8.y (284.71 km/h). Newton from the first follows the truck11
# branch (from its null vectors) to a later crossing at the second, 285.189 km/h, where
# truck8.y is unstable.
_SWITCH = [{"conicity": np.linspace(0.02, 0.06, 50)[25], "c_jtm": c, "c_jtf": c}
           for c in np.linspace(0.25, 2.0, 50)[[9, 8]] * C_JTM]


def _strip(calls, **opts):
    return cont.run_strip(calls, studies.critical_point, cont.point_model, vmin_kmh=20.0,
                          vmax_kmh=600.0, method="auto", opts=cont.ContinuationOptions(**opts))


def test_a_mode_switch_is_caught_and_the_earlier_crossing_continued():
    rows = _strip(_SWITCH)
    ref = studies.critical_point(_SWITCH[1])
    assert rows[0]["obtained"] == "direct"
    assert rows[1]["obtained"] == "continued"
    # the window verification refused the followed branch and continued the unstable one
    assert "285.189 km/h refused" in rows[1]["verified"]
    assert "(2 full solves;" in rows[1]["verified"]
    assert abs(rows[1]["critical_speed_kmh"] - ref["critical_speed_kmh"]) <= 0.01
    assert rows[1]["largest_element"] == ref["largest_element"] == "truck8.y"
    assert rows[0]["largest_element"] != "truck8.y"


def test_a_refused_crossing_without_retries_falls_back():
    rows = _strip(_SWITCH, retries=0)
    ref = studies.critical_point(_SWITCH[1])
    assert rows[1]["obtained"] == "fallback"
    assert "window verification refused the continued crossing 285.189" in rows[1]["notes"][-1]
    assert rows[1]["notes"][-1] in rows[1]["verified"]
    assert rows[1]["critical_speed_kmh"] == ref["critical_speed_kmh"]
    assert rows[1]["largest_element"] == ref["largest_element"]


def test_the_scan_certificate_refuses_a_wrong_branch():
    rows = _strip(_SWITCH, verify="scan", span_kmh=240.0)
    ref = studies.critical_point(_SWITCH[1])
    assert rows[1]["obtained"] == "fallback"
    assert "certificate refused" in rows[1]["notes"][-1]
    assert rows[1]["critical_speed_kmh"] == ref["critical_speed_kmh"]


@pytest.mark.parametrize("verify", ["window", "scan"])
def test_a_good_seed_is_continued_and_verified(verify):
    con = np.linspace(0.02, 0.06, 50)[25]
    cj = np.linspace(0.25, 2.0, 50)[[10, 9]] * C_JTM
    calls = [{"conicity": con, "c_jtm": c, "c_jtf": c} for c in cj]
    rows = _strip(calls, verify=verify)
    ref = studies.critical_point(calls[1])
    assert rows[1]["obtained"] == "continued"
    assert rows[1]["method"] == "track"
    assert rows[1]["verified"] == rows[1]["notes"][-1]
    expected = ("window-verified: all 196 eigenvalues stable 0.005 km/h below the crossing "
                "(1 full solve)" if verify == "window"
                else "certified stable on 20-")
    assert expected in rows[1]["verified"]
    assert abs(rows[1]["critical_speed_kmh"] - ref["critical_speed_kmh"]) <= 0.01
    assert rows[1]["largest_element"] == ref["largest_element"]
    assert rows[1]["outcome"] == ref["outcome"] == "critical"


def test_the_neighbours_null_vectors_keep_newton_on_its_branch():
    # Goal-4 map, conicity 0.0282, c_jtm steps 10 -> 11: ~10 band members within 0.1 Hz.
    # From a random vector Newton goes to a later member (305.70 km/h) whether seeded at the
    # neighbour's point or 3 km/h below it; from the neighbour's vectors to the first
    # crossing, the dense search's 302.334 km/h.
    con = np.linspace(0.02, 0.06, 50)[10]
    calls = [{"conicity": con, "c_jtm": c, "c_jtf": c}
             for c in np.linspace(0.25, 2.0, 50)[[10, 11]] * C_JTM]
    ref = [studies.critical_point(c) for c in calls]
    m0, m1 = (cont.point_model(c) for c in calls)
    t0 = track_critical_speed(m0, ref[0]["critical_speed_kmh"], ref[0]["frequency_hz"])
    assert abs(t0.speed_kmh - ref[0]["critical_speed_kmh"]) <= 1e-3
    warm = track_critical_speed(m1, t0.speed_kmh, t0.frequency_hz, start=t0)
    cold = track_critical_speed(m1, t0.speed_kmh, t0.frequency_hz)
    assert abs(warm.speed_kmh - ref[1]["critical_speed_kmh"]) <= 1e-3
    assert cold.speed_kmh > ref[1]["critical_speed_kmh"] + 3.0
    assert warm.iterations <= 4
    with pytest.raises(TypeError, match="start must be a TrackingResult"):
        track_critical_speed(m1, t0.speed_kmh, t0.frequency_hz, start=t0.null_vectors)
    # a result without vectors (not converged) is a cold start
    unconverged = dataclasses.replace(t0, null_vectors=None)
    assert track_critical_speed(m1, t0.speed_kmh, t0.frequency_hz,
                                start=unconverged).speed_kmh == cold.speed_kmh
    # vectors of another size (another consist) are not used: a cold start, which converges
    other = track_critical_speed(cont.point_model(calls[1], n_cars=3), 320.0, 1.6, start=t0)
    assert other.converged


def test_the_map_table_says_how_each_point_was_verified(maps):
    _, cont_map = maps
    for got, verified in zip(cont_map["obtained"], cont_map["verified"], strict=True):
        if got == "continued":
            assert verified.startswith("continued: ") and "window-verified" in verified
        elif got == "fallback":
            assert verified.startswith("not continued (continuation: ")
        else:
            assert verified == ""


def test_serpentine_steps_are_grid_neighbours():
    for shape in [(4,), (3, 4), (2, 3, 4)]:
        order = cont.serpentine(shape)
        assert sorted(order) == list(range(int(np.prod(shape))))
        idx = np.array(np.unravel_index(order, shape)).T
        assert np.all(np.abs(np.diff(idx, axis=0)).sum(axis=1) == 1)


def test_strips_cover_the_order():
    order = list(range(103))
    pieces = cont.strips(order)
    assert [i for s in pieces for i in s] == order
    assert cont.MIN_STRIP <= max(map(len, pieces)) <= cont.MAX_STRIP
    assert len(pieces) == cont.STRIPS
    big = cont.strips(range(10000))
    assert max(map(len, big)) == cont.MAX_STRIP and len(big) == 40
    assert len(cont.strips(order, strip=10)) == 11


@pytest.mark.parametrize("value, match", [
    ("yes", "continuation must be"),
    ({"span": 60}, "unknown continuation option"),
    ({"span_kmh": -1.0}, "span_kmh must be a finite number > 0"),
    ({"verify": "full"}, "continuation verify must be one of"),
    ({"retries": -1}, "retries must be an integer >= 0"),
    ({"retries": 1.5}, "retries must be an integer >= 0"),
    ({"warm": "yes"}, "warm must be True or False"),
    ({"radius_kmh": float("nan")}, "radius_kmh must be"),
    ({"seed_below_kmh": -2.0}, "seed_below_kmh must be a finite number >= 0"),
    ({"strip": 0}, "strip must be an integer"),
])
def test_bad_options_give_one_line_errors(value, match):
    with pytest.raises(ValueError, match=match) as err:
        studies.grid({"conicity": [0.02]}, n_cars=2, n_jobs=1, continuation=value)
    assert "\n" not in str(err.value)


def test_continuation_where_it_cannot_apply_is_refused():
    for kw in ({"method": "scan"}, {"full_search": True}, {"method": "sparse"}):
        with pytest.raises(ValueError, match="continuation applies to the dense"):
            studies.grid({"conicity": [0.02]}, n_cars=2, n_jobs=1, continuation=True, **kw)
    # "where it applies" (None) leaves such studies to their ordinary search
    table = studies.sweep("conicity", [0.02], n_cars=2, n_jobs=1, method="scan",
                          continuation=None)
    assert list(table["obtained"]) == ["direct"]


def test_sweep_continues_in_parallel_like_serially():
    values = np.linspace(0.02, 0.03, 6)
    ser = studies.sweep("conicity", values, n_cars=3, n_jobs=1, continuation=True)
    par = studies.sweep("conicity", values, n_cars=3, n_jobs=2, continuation={"strip": 3})
    off = studies.sweep("conicity", values, n_cars=3, n_jobs=1)
    _same_map(off, ser)
    _same_map(off, par)
    assert "continued" in set(ser["obtained"])


def test_continuation_refuses_a_users_plant():
    from articss.studies import sweeps as studies

    with pytest.raises(ValueError, match="plant"):
        studies.sweep("conicity", [0.02, 0.03], n_cars=2, plant=lambda m: m,
                      continuation=True, n_jobs=1)
