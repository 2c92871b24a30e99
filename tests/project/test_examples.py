"""The example scripts run with --quick and print their key numbers."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

CASES = {
    "stability_custom_consist.py": (["critical speed", "rear truck truck11: w_app = 9e+04"],
                                    ["critical_mode.png"]),
    "parameter_study.py": (["c_jtm = c_jtf", "rows conicity"],
                           ["sweep_c_jtm.csv", "sweep_c_jtm.png", "map_conicity_c_jtm.png"]),
    "vertical_ride.py": (["bounce RMS (g)", "Wk-weighted RMS"], ["ride.png"]),
    "calibrate_report.py": (["calibrated 2 keys to 2 targets", "identifiability"],
                            ["report-calibrated-quick.toml", "calibration_pareto.png"]),
    "export_bode.py": (["lateral: 196 states", "Padé state space"],
                       ["bode_lateral.png", "bode_vertical.png"]),
    "curving_and_arrangement.py": (["smallest radius without flange contact", "Pareto front",
                                    "arrangements (critical speed"],
                                   ["curving.png", "curving_sweep.png", "curving_tradeoff.png",
                                    "arrangements.png"]),
    "nonlinear_yaw_control.py": (["passive: amplitude", "table LQR",
                                  "ct.interconnect + input_output_response"],
                                 ["nonlinear_yaw_control.png"]),
    "nonlinear_designs.py": (["linear km/h", "passive", "LQR", "not computed"],
                             ["nonlinear_designs.png"]),
}


@pytest.mark.parametrize("script", sorted(CASES), ids=lambda s: s[:-3])
def test_example_runs_quick(script, tmp_path):
    texts, files = CASES[script]
    # -W error::FutureWarning: an example is what a user copies, so it uses no old path
    proc = subprocess.run([sys.executable, "-W", "error::FutureWarning", str(EXAMPLES / script),
                           "--quick", "--out", str(tmp_path)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    for t in texts:
        assert t in proc.stdout
    for f in files:
        assert (tmp_path / f).stat().st_size > 0


def test_custom_consist_toml_loads():
    import articss

    p = articss.load_parameters(EXAMPLES / "my_consist.toml")
    c = articss.articulated(10, params=p)
    assert c.trucks[-1].values["w_app"] == 9.0e4
    assert c.cars[0].values["m_c"] == 28000.0
    assert c.cars[1].values["m_c"] == p.m_c
