"""``articss comfort`` and ``articss ride``: refusal above the critical speed (exit 1, one
line naming it) and the least-damped mode in the text and the JSON (issue 25 items 1-2)."""

import json

import pytest

from articss.cli import main


def run(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("args", [
    ("comfort", "--speed-kmh", "400", "--cars", "3", "--duration", "5"),
    ("ride", "--lateral", "--track", "erri-low", "--speed-kmh", "400", "--cars", "3"),
    ("ride", "--lateral", "--track", "erri-low", "--speed-kmh", "400", "--cars", "3", "--json"),
])
def test_forced_response_above_the_critical_speed_exits_1(capsys, args):
    rc, out, err = run(capsys, *args)
    assert rc == 1
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "unstable at 400 km/h" in lines[0] and "critical speed 329.1 km/h" in lines[0]


def test_lateral_ride_near_the_critical_speed_says_so(capsys):
    rc, out, err = run(capsys, "ride", "--lateral", "--track", "erri-low", "--speed-kmh",
                       "320", "--cars", "3", "--json")
    assert rc == 0
    st = json.loads(out)["stability"]
    assert st["stable"] and st["low_damping"]
    assert st["damping_ratio"] == pytest.approx(0.00457, abs=5e-5)
    assert st["frequency_hz"] == pytest.approx(1.61, abs=0.01)
    assert st["largest_element"] == "truck1.y" and "below 0.05" in st["note"]
    assert "warning" not in err  # the note is in the output, not repeated on stderr
    rc, out, _ = run(capsys, "ride", "--lateral", "--track", "erri-low", "--speed-kmh", "320",
                     "--cars", "3")
    assert "least-damped mode: 1.61 Hz, zeta = 0.00457 (truck1.y)" in out
    assert "note (lateral): least-damped mode at 320 km/h" in out


def test_comfort_carries_both_margins(capsys):
    rc, out, _ = run(capsys, "comfort", "--speed-kmh", "320", "--cars", "3", "--duration", "5",
                     "--json")
    assert rc == 0
    obj = json.loads(out)
    assert set(obj["stability"]) == {"lateral", "vertical"}
    assert obj["stability"]["lateral"]["low_damping"]
    assert not obj["stability"]["vertical"]["low_damping"]
    assert any(n.startswith("lateral model: least-damped mode") for n in obj["notes"])


def test_vertical_ride_carries_the_margin(capsys):
    rc, out, _ = run(capsys, "ride", "--cars", "3", "--json")
    assert rc == 0
    st = json.loads(out)["stability"]
    assert st["stable"] and not st["low_damping"] and st["speed_kmh"] is None
    assert st["damping_ratio"] > 0.1
