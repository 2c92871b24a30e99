"""``articss simulate``: the JSON contract, limits beside the values in every format, the
events, the figure, one-line errors."""

import json

import pytest

import articss
from articss.checks import KMH
from articss.cli import main
from articss.nonlinear import nonlinear_model, random_track, running_safety, simulate

CONTRACT = {"max_y_mm", "y_over_q_max", "delta_q_over_q_max", "sigma_y_max_kn",
            "sigma_y_limit_kn", "sigma_y_rms_100m_max_kn", "stable", "events"}


def run(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_simulate_json_contract_with_a_table_above_its_critical_speed(capsys, tmp_path):
    """One car on S1002/60E1/40 with Polach at 300 km/h (above the table's linearised critical
    speed): it hunts in flange contact, the 100 m RMS of ΣY exceeds half Prud'homme, and the
    flange contacts are events of the JSON."""
    fig = tmp_path / "run.png"
    rc, out, err = run(capsys, "simulate", "--speed-kmh", "300", "--duration-s", "2",
                       "--cars", "1", "--track", "erri-low", "--contact", "S1002/60E1/40",
                       "--plot", str(fig), "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert CONTRACT <= set(obj)
    assert obj["stable"] is False and obj["criterion_met"] is False
    assert obj["sigma_y_rms_100m_max_kn"] > obj["sigma_y_rms_limit_kn"]
    # limits: Prud'homme of the static axle load (105.4 kN: 10 + 35.1 kN), never 2 w_app
    assert obj["sigma_y_limit_kn"] == pytest.approx(10 + 105.4214875 / 3, rel=1e-6)
    assert obj["sigma_y_rms_limit_kn"] == pytest.approx(obj["sigma_y_limit_kn"] / 2)
    assert obj["nadal_limit"] == pytest.approx(1.351, abs=2e-3)
    assert any(e["name"] == "flange_contact" for e in obj["events"])
    assert all({"name", "time_s", "where", "message"} <= set(e) for e in obj["events"])
    assert len(obj["axles"]) == 4 and obj["contact"] == "S1002/60E1/40"
    assert obj["creep_law"] == "polach" and fig.stat().st_size > 10_000
    # the same numbers as the library on the same track
    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="polach")
    V = 300 * KMH
    track = random_track(nl, "erri-low", V * 2 + nl.lateral.wheelset_positions[-1] + 50, seed=1)
    res = running_safety(simulate(nl, 2.0, V=V, track=track), nl)
    assert obj["sigma_y_max_kn"] == pytest.approx(res.to_dict()["sigma_y_max_kn"], rel=1e-12)


def test_simulate_text_prints_values_with_limits(capsys):
    rc, out, err = run(capsys, "simulate", "--speed-kmh", "200", "--duration-s", "0.6",
                       "--cars", "1", "--discrete", "kink", "--amplitude-mm", "2")
    assert rc == 0, err
    assert "Nadal" in out and "Prud'homme" in out and "limit" in out
    assert "no verdict (run shorter than 100 m)" in out
    assert "45.1" in out                       # Prud'homme of 105.4 kN
    assert "22.6" in out                       # half of it


@pytest.mark.parametrize("args, needle", [
    (["--creep-law", "polach"], "--contact"),
    (["--discrete", "kink"], "--amplitude-mm"),
    (["--discrete", "kink", "--amplitude-mm", "2", "--track", "erri-low"], "not both"),
    (["--track", "seed6"], "--track"),
    (["--duration-s", "0"], "--duration-s"),
    (["--contact", "S1002/XX/40"], "rail"),
], ids=["law", "amplitude", "both", "track", "duration", "contact"])
def test_simulate_bad_input(capsys, args, needle):
    rc, _, err = run(capsys, "simulate", "--speed-kmh", "100", "--cars", "1", *args)
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_bifurcation_json_contract_and_a_ramp_that_does_not_end(capsys, tmp_path):
    """A ramp from 100 to 90 km/h ends where the cycle still lives: no nonlinear critical
    speed (null, with the reason), the branch of two stable points, the linear critical
    speed of the table's linearisation (116.4 km/h), the figure."""
    fig = tmp_path / "bif.png"
    rc, out, err = run(capsys, "bifurcation", "--vmin", "90", "--vmax", "100", "--decel", "1",
                       "--hold-s", "1", "--shooting", "1", "--plot", str(fig), "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert {"linear_critical_speed_kmh", "nonlinear_critical_speed_kmh", "branch"} <= set(obj)
    assert obj["linear_critical_speed_kmh"] == pytest.approx(116.4, abs=0.1)
    assert obj["nonlinear_critical_speed_kmh"] is None
    # the quasi-linear estimate of the same consist and pair, computed directly
    from articss.nonlinear import quasi_linear_estimate

    nl = nonlinear_model(articss.articulated(1), "S1002/60E1/40", creep_law="linear")
    q = quasi_linear_estimate(nl)
    assert obj["quasi_linear_critical_speed_kmh"] == pytest.approx(
        q.lowest_critical_speed_kmh, rel=1e-12)
    assert obj["quasi_linear"]["lowest_is_upper_bound"] is False
    assert obj["quasi_linear_critical_speed_kmh"] < obj["linear_critical_speed_kmh"]
    assert "did not die" in obj["ramp"]["message"]
    assert any("extend the grid" in n for n in obj["notes"])
    assert [p["speed_kmh"] for p in obj["branch"]] == pytest.approx([100.0, 90.0])
    assert all(p["stable"] is True and {"amplitude_mm", "frequency_hz"} <= set(p)
               for p in obj["branch"])
    assert obj["consist"].startswith("Model II, 1 articulated car") and fig.exists()
    # shooting from the 90 km/h cycle: that orbit and one continued, with their multipliers
    shot = obj["shooting_branch"]
    assert len(shot) == 2 and all(o["converged"] for o in shot)
    assert shot[0]["speed_kmh"] == pytest.approx(90.0, abs=0.5)
    assert shot[0]["amplitude_mm"] == pytest.approx(obj["branch"][1]["amplitude_mm"], rel=0.02)
    assert {"stable", "largest_multiplier", "trivial_multiplier_error"} <= set(shot[0])
    assert obj["fold_speed_kmh"] <= 90.5 and obj["unstable_branch"].startswith("by shooting")


def test_bifurcation_bad_input(capsys):
    rc, _, err = run(capsys, "bifurcation", "--vmin", "120", "--vmax", "100")
    assert rc == 2 and "--vmin" in err and len(err.strip().splitlines()) == 1
