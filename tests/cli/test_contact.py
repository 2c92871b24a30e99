"""``articss contact``, ``articss hunting`` and ``--contact``: JSON contracts, the loads of
a hand count of the masses, and one-line errors (exit 2)."""

import json
import os

import numpy as np
import pytest

from articss.cli import main
from articss.contact import hertz_contact, linearise, parse_contact
from articss.contact.loads import STANDARD_GRAVITY as G
from articss.models.factory import ModelPoint

DATA = os.path.join(os.path.dirname(__file__), "..", "contact", "data")


def run(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def _hand_wheel_loads_3_cars():
    """Static wheel loads of a 3-car Model II consist, counted by hand (Table 2-2 masses)."""
    end = 5000 + 25000 * 10.8 / (10.8 + 8.75)               # frame + the end car's share
    inner = 5000 + 250 + 25000 * 8.75 / 19.55 + 25000 / 2   # + joint, end car, middle car
    return G * (np.array([end, inner]) / 2 + 2000) / 2


def test_contact_json_contract_and_values(capsys):
    rc, out, _ = run(capsys, "contact", "--wheel", "S1002", "--rail", "60E1", "--inclination",
                     "40", "--gauge-mm", "1435", "--cars", "3", "--json")
    assert rc == 0
    obj = json.loads(out)
    assert tuple(obj)[:6] == ("equivalent_conicity", "conicity_3mm", "flange_contact_mm",
                              "jumps_mm", "hertz", "creep_coefficients")
    cone = obj["equivalent_conicity"]
    assert cone["amplitude_mm"][0] == 0.5 and cone["amplitude_mm"][-1] <= 6.611
    assert len(cone["tan_gamma_e"]) == len(cone["amplitude_mm"])
    assert obj["conicity_3mm"] == pytest.approx(0.1741, abs=5e-4)      # docs/contact.md
    assert obj["flange_contact_mm"] == pytest.approx(6.611, abs=1e-3)
    assert 0.235 in obj["jumps_mm"] and obj["two_point_at_centre"] is True
    # Hertz and Kalker at the static wheel loads of a hand count of the masses
    q = _hand_wheel_loads_3_cars()
    hz, cr = obj["hertz"], obj["creep_coefficients"]
    assert hz["wheel_load_n"] == pytest.approx(sorted(q), rel=1e-9)
    assert hz["trucks"] == [["truck1", "truck4"], ["truck2", "truck3"]]
    table = parse_contact("S1002/60E1/40").table()
    for i, load in enumerate(sorted(q)):
        h = hertz_contact(table, load, young_pa=2 * 8.1e10 * 1.28, poisson=0.28)
        assert hz["a_mm"][i] == pytest.approx(float(h.a_mm[1500]), rel=1e-12)
        assert hz["p0_pa"][i] == pytest.approx(float(h.p0_pa[1500]), rel=1e-12)
    lin = linearise("S1002/60E1/40", ModelPoint(n_cars=3))
    assert cr["f11_n"] == pytest.approx([lin.f11_n[0], lin.f11_n[1]], rel=1e-12)
    assert cr["f33_n"] == pytest.approx([lin.f33_n[0], lin.f33_n[1]], rel=1e-12)
    assert cr["report_table_2_2"]["f11_n"] == 6.55e6
    assert obj["linearised"]["delta"] == pytest.approx(float(lin.delta[0]), rel=1e-12)


def test_contact_text_and_a_given_load(capsys):
    rc, out, _ = run(capsys, "contact", "--wheel-load-kn", "84")
    assert rc == 0 and "Q 84.0 kN: a" in out and "flange contact at 6.611 mm" in out
    rc, out, _ = run(capsys, "contact", "--rail", os.path.join(DATA, "MBench_UIC60_v3.ban"),
                     "--inclination", "0", "--json")
    assert rc == 0 and json.loads(out)["flange_contact_mm"] == pytest.approx(6.61, abs=0.01)


def test_contact_with_a_measured_wheel_reduces_the_amplitude(capsys):
    rc, out, _ = run(capsys, "contact", "--wheel", os.path.join(DATA,
                     "left-wheel-v1-pre-dry.whl"), "--json")
    obj = json.loads(out)
    assert rc == 0 and obj["conicity_3mm"] is None
    assert obj["linearised"]["amplitude_mm"] == obj["max_amplitude_mm"] < 3.0
    assert any("3 mm is beyond flange contact" in n for n in obj["notes"])


def test_stability_with_contact_carries_the_linearisation(capsys):
    rc, out, _ = run(capsys, "stability", "--cars", "3", "--contact", "S1002/60E1/40",
                     "--json")
    obj = json.loads(out)
    assert rc == 0 and obj["contact"]["contact"] == "S1002/60E1/40"
    assert obj["contact"]["keys"]["conicity"] == pytest.approx(0.1741, abs=5e-4)
    assert obj["kinematic_frequencies_by_truck"][0]["conicity"] == obj["contact"]["conicity"]
    assert obj["critical_speed_kmh"] == pytest.approx(193.5, abs=1.0)
    rc, out, _ = run(capsys, "stability", "--cars", "3", "--json")
    assert json.loads(out)["contact"] is None


def test_hunting_json_contract(capsys):
    rc, out, _ = run(capsys, "hunting", "--contact", "S1002/60E1/40", "--cars", "3",
                     "--amplitudes-mm", "0.1,1,3", "--jobs", "1", "--json")
    assert rc == 0
    obj = json.loads(out)
    assert tuple(obj)[:4] == ("amplitude_mm", "tan_gamma_e", "critical_speed_kmh",
                              "lowest_critical_speed_kmh")
    assert obj["amplitude_mm"] == [0.1, 1.0, 3.0]
    assert obj["lowest_critical_speed_kmh"] == min(obj["critical_speed_kmh"])
    assert obj["bifurcation"] in ("subcritical", "supercritical", "undetermined")
    for flag in ("unstable_at_vmin", "stable_throughout", "lowest_is_upper_bound"):
        assert obj[flag] is False
    rc, out, _ = run(capsys, "hunting", "--contact", "S1002/60E1/40", "--cars", "3",
                     "--amplitudes-mm", "1,3", "--vmin", "300", "--vmax", "400", "--jobs", "1")
    assert rc == 0 and "< 300" in out and "unstable already at --vmin" in out
    rc, out, _ = run(capsys, "hunting", "--contact", "S1002/60E1/40", "--cars", "3",
                     "--amplitudes-mm", "1,3", "--vmax", "60", "--jobs", "1", "--json")
    obj = json.loads(out)
    assert obj["stable_throughout"] and obj["critical_speed_kmh"] == [None, None]


@pytest.fixture(scope="module")
def profile_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("profiles")
    y = np.linspace(-0.07, 0.06, 200)
    np.savetxt(d / "metres.csv", np.c_[y, 0 * y], delimiter=",")
    (d / "nan.csv").write_text("0,0\n1,nan\n" + "".join(f"{i},0\n" for i in range(2, 20)))
    return d


@pytest.mark.parametrize("args, needle", [
    (["contact", "--wheel", "S1003"], "neither a standard profile"),
    (["contact", "--rail", "60E2"], "60E2"),
    (["contact", "--wheel", "60E1"], "is a rail profile"),
    (["contact", "--wheel", "{d}/metres.csv"], "metres"),
    (["contact", "--rail", "{d}/nan.csv"], "NaN"),
    (["contact", "--wheel", "{d}/missing.whl"], "nor an existing file"),
    (["contact", "--gauge-mm", "1400"], "rides on its flange"),
    (["contact", "--amplitudes-mm", "1,7"], "beyond flange contact"),
    (["contact", "--amplitude-mm", "7"], "largest amplitude on the tread is 6.61"),
    (["contact", "--amplitudes-mm", "1,x"], "--amplitudes-mm"),
    (["contact", "--inclination", "7"], "1:10 .. 1:100"),
    (["stability", "--contact", "S1002/60E1"], "three fields"),
    (["stability", "--contact", "S1002/60E1/40", "--amplitude-mm", "6.8"],
     "largest amplitude on the tread"),
    (["stability", "--contact", "S1002/60E1/40", "--set", "f11=1e6"], "conflicts"),
    (["stability", "--gauge-mm", "1437"], "applies to --contact"),
    (["modes", "--contact", "x.whl,60E1,40"], "nor an existing file"),
    (["sweep", "m_c", "--values", "2e4", "--contact", "S1002/60E1/40"], "sweep m_c with"),
    (["sweep", "conicity", "--values", "0.1", "--contact", "S1002/60E1/40"], "conicity"),
    (["hunting", "--cars", "2"], "required: --contact"),
    (["hunting", "--contact", "S1002/60E1/40", "--amplitudes-mm", "1,6.9"],
     "largest amplitude on the tread is 6.61"),
    (["hunting", "--contact", "S1002/60E1/40", "--set", "truck.1.w_app=1e5"], "conflicts"),
], ids=lambda v: v if isinstance(v, str) else None)
def test_bad_contact_inputs_exit_2_one_line(capsys, profile_files, args, needle):
    args = [a.format(d=profile_files) for a in args]
    rc, out, err = run(capsys, *args)
    lines = err.strip().splitlines()
    assert rc == 2 and out == "" and len(lines) == 1, err
    assert needle in lines[0] and "Traceback" not in err
