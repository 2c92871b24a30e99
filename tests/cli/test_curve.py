"""``articss curve``: the JSON contract, the flange-contact flag in every format, and
one-line errors with exit status 2."""

import json

import pytest

import articss
from articss.cli import main
from articss.curving.steady import curve, min_radius_no_flange

WHEELSET_KEYS = {"name", "y_rel_mm", "attack_mrad", "flange_contact", "wear_number_n",
                 "lateral_force_kn"}


def run(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_json_contract_cant_deficiency(capsys):
    rc, out, err = run(capsys, "curve", "--radius-m", "2000", "--cant-deficiency-mm", "100",
                       "--cars", "3", "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert {"radius_m", "wheelsets", "min_radius_no_flange_m"} <= set(obj)
    assert obj["radius_m"] == 2000.0
    assert len(obj["wheelsets"]) == 2 * 4
    for w in obj["wheelsets"]:
        assert WHEELSET_KEYS <= set(w)
        assert isinstance(w["name"], str) and isinstance(w["flange_contact"], bool)
        for k in WHEELSET_KEYS - {"name", "flange_contact"}:
            assert isinstance(w[k], float)
    # the same numbers as the library
    res = curve(articss.articulated(3), 2000, cant_deficiency_m=0.1)
    assert obj["wheelsets"][0]["y_rel_mm"] == pytest.approx(1e3 * res.wheelsets[0].y_rel)
    assert obj["wheelsets"][3]["attack_mrad"] == pytest.approx(
        1e3 * res.wheelsets[3].attack_angle)
    lim = min_radius_no_flange(articss.articulated(3), cant_deficiency_m=0.1)
    assert obj["min_radius_no_flange_m"] == pytest.approx(lim.radius_m)
    # R = 2000 m with the baseline conicity: flange contact, flagged as invalid
    assert obj["linear_valid"] is False and obj["flange_contact"] is True
    assert any(w["flange_contact"] for w in obj["wheelsets"])
    # the element forces, with the library's values; dampers carry none
    els = {e["name"]: e for e in obj["elements"]}
    assert len(els) == len(res.elements)
    for e in res.elements:
        assert els[e.name]["force"] == pytest.approx(e.force, rel=1e-12, abs=1e-9)
        assert els[e.name]["unit"] == e.unit


def test_json_speed_and_cant(capsys):
    rc, out, err = run(capsys, "curve", "--radius-m", "9000", "--speed-kmh", "300",
                       "--cant-mm", "100", "--cars", "3", "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["speed_kmh"] == 300.0 and obj["cant_mm"] == 100.0
    assert obj["cant_deficiency_mm"] == pytest.approx(1500 * (300 / 3.6) ** 2 / (9.81 * 9000)
                                                      - 100)
    assert obj["linear_valid"] is True
    assert not any(w["flange_contact"] for w in obj["wheelsets"])
    assert isinstance(obj["min_radius_no_flange_m"], float)
    for w in obj["wheelsets"]:
        assert w["prudhomme_limit_kn"] > 0 and isinstance(w["prudhomme_ok"], bool)


def test_text_output_shows_flange_contact(capsys):
    rc, out, _ = run(capsys, "curve", "--radius-m", "2000", "--cant-deficiency-mm", "100",
                     "--cars", "2")
    assert rc == 0
    assert "FLANGE CONTACT" in out and "INVALID" in out
    assert "CONTACT" in out.splitlines()[3]
    rc, out, _ = run(capsys, "curve", "--radius-m", "20000", "--cant-deficiency-mm", "0",
                     "--cars", "2")
    assert rc == 0 and "FLANGE CONTACT" not in out and "min radius" in out


def test_mixed_and_right_hand(capsys):
    rc, out, err = run(capsys, "curve", "--radius-m", "5000", "--cant-deficiency-mm", "30",
                       "--mixed", "conventional,2,conventional", "--direction", "right",
                       "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["direction"] == "right"
    assert len(obj["wheelsets"]) == 2 * (2 + 3 + 2)


@pytest.mark.parametrize("args, msg", [
    (["--radius-m", "0", "--cant-deficiency-mm", "0"], "radius"),
    (["--radius-m", "-100", "--cant-deficiency-mm", "0"], "radius"),
    (["--radius-m", "nan", "--cant-deficiency-mm", "0"], "radius"),
    (["--radius-m", "inf", "--cant-deficiency-mm", "0"], "radius"),
    (["--radius-m", "abc", "--cant-deficiency-mm", "0"], "not a number"),
    (["--radius-m", "20", "--cant-deficiency-mm", "0"], "below 50 m"),
    (["--cant-deficiency-mm", "0"], "radius-m"),
    (["--radius-m", "2000"], "give --cant-deficiency-mm"),
    (["--radius-m", "2000", "--speed-kmh", "200"], "give --cant-deficiency-mm"),
    (["--radius-m", "2000", "--cant-mm", "100"], "give --cant-deficiency-mm"),
    (["--radius-m", "2000", "--cant-deficiency-mm", "50", "--speed-kmh", "200", "--cant-mm",
      "100"], "not both"),
    (["--radius-m", "2000", "--cant-deficiency-mm", "400"], "beyond"),
    (["--radius-m", "2000", "--cant-deficiency-mm", "nan"], "not finite"),
    (["--radius-m", "2000", "--speed-kmh", "300", "--cant-mm", "0"], "beyond"),
    (["--radius-m", "2000", "--speed-kmh", "100", "--cant-mm", "250"], "cant must be"),
    (["--radius-m", "2000", "--speed-kmh", "-100", "--cant-mm", "100"], "speed"),
], ids=lambda a: " ".join(a) if isinstance(a, list) else None)
def test_bad_input_one_line_exit_2(capsys, args, msg):
    rc, out, err = run(capsys, "curve", "--cars", "2", *args)
    assert rc == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("articss: error")
    assert msg in lines[0]


def test_listed_in_help(capsys):
    from articss.cli import COMMAND_MODULES
    from articss.cli import curve as curve_cli

    assert curve_cli in COMMAND_MODULES
    rc = main(["--help"])
    out, _ = capsys.readouterr()
    assert rc == 0 and "curve" in out
