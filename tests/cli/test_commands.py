"""Command line: JSON contracts and one-line errors with exit status 2."""

import json
import subprocess
import sys

import pytest

import articss
from articss.cli import main

STABILITY_KEYS = {"critical_speed_kmh", "frequency_hz", "damping_ratio", "largest_element", "dof",
                  "kinematic_frequency_wheelset_hz", "kinematic_frequency_truck_hz"}


def run(capsys, *args):
    rc = main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_stability_json(capsys, baseline_critical):
    rc, out, _ = run(capsys, "stability", "--cars", "5", "--json")
    assert rc == 0
    obj = json.loads(out)
    assert STABILITY_KEYS <= set(obj)
    assert obj["dof"] == 9 * 5 + 8
    assert obj["critical_speed_kmh"] == pytest.approx(311, rel=0.1)
    fw = obj["kinematic_frequency_wheelset_hz"]
    assert fw == pytest.approx(3.83 * obj["critical_speed_kmh"] / 311, rel=0.01)


def test_gyroscopic_option_selects_the_form(capsys):
    """--gyroscopic: the same model as lateral_model(..., gyroscopic=...) (1 car: complete
    295.69, report 295.30, none 286.50 km/h, measured)."""
    consist = articss.articulated(1)
    speeds = {}
    for form in ("complete", "report", "none", None):
        rc, out, _ = run(capsys, "stability", "--cars", "1", "--json",
                         *(["--gyroscopic", form] if form else []))
        obj = json.loads(out)
        assert rc == 0 and obj["gyroscopic"] == (form or "complete")
        speeds[form] = obj["critical_speed_kmh"]
        if form:
            ref = articss.critical_speed(articss.lateral_model(consist, gyroscopic=form))
            assert speeds[form] == pytest.approx(ref.speed_kmh, abs=1e-9)
    assert speeds[None] == speeds["complete"]
    assert speeds["none"] < speeds["report"] < speeds["complete"]
    rc, out, _ = run(capsys, "modes", "--cars", "1", "--gyroscopic", "report", "--json",
                     "--max", "1")
    assert rc == 0 and len(json.loads(out)) == 1
    rc, _, err = run(capsys, "stability", "--cars", "1", "--gyroscopic", "yes")
    assert rc == 2 and "--gyroscopic" in err and len(err.strip().splitlines()) == 1


def test_stability_stable_throughout_is_null(capsys):
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--vmax", "150", "--json")
    obj = json.loads(out)
    assert rc == 0 and obj["critical_speed_kmh"] is None and obj["frequency_hz"] is None
    assert obj["kinematic_frequency_wheelset_hz"] is None


def test_stability_params_file_and_set(capsys, tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("conicity = 0.055\n")
    rc, out, _ = run(capsys, "stability", "--cars", "3", "--params", str(f), "--set",
                     "m_w=1500", "--json")
    assert rc == 0
    assert json.loads(out)["critical_speed_kmh"] is not None


def test_modes_json(capsys):
    rc, out, _ = run(capsys, "modes", "--speed-kmh", "250", "--cars", "3", "--json")
    items = json.loads(out)
    assert rc == 0 and items
    assert set(items[0]) >= {"frequency_hz", "damping_ratio", "real", "imag", "largest_element"}
    z = [m["damping_ratio"] for m in items]
    assert z == sorted(z)


def test_sweep_json(capsys):
    rc, out, _ = run(capsys, "sweep", "conicity", "--values", "0.02,0.04", "--cars", "3",
                     "--json", "--jobs", "1")
    rows = json.loads(out)
    assert rc == 0 and [r["value"] for r in rows] == [0.02, 0.04]
    # The contract keys, kept; the outcome flags are added beside them.
    assert set(rows[0]) >= {"value", "critical_speed_kmh", "frequency_hz", "largest_element",
                            "unstable_at_vmin", "stable_throughout", "outcome"}


@pytest.mark.parametrize(
    "args, needle",
    [
        (["stability", "--set", "conicty=0.1"], "conicty"),
        (["stability", "--set", "m_c=-1"], "m_c"),
        (["stability", "--set", "m_c=nan"], "m_c"),
        (["stability", "--set", "m_c"], "KEY=VALUE"),
        (["stability", "--cars", "0"], "--cars"),
        (["stability", "--vmin", "-3"], "--vmin"),
        (["stability", "--vmin", "300", "--vmax", "200"], "vmax"),
        (["stability", "--model", "III"], "--model"),
        (["stability", "--params", "/no/such.toml"], "/no/such.toml"),
        (["modes", "--speed-kmh", "0"], "--speed-kmh"),
        (["sweep", "conicty", "--values", "0.1"], "conicty"),
        (["sweep", "conicity", "--values", "a,b"], "--values"),
        (["nosuchcommand"], "nosuchcommand"),
    ],
    ids=["typo", "neg-mass", "nan", "no-equals", "cars0", "vmin-neg", "empty-range", "model",
         "no-file", "speed0", "sweep-typo", "sweep-values", "command"],
)
def test_bad_input_exit_2_one_line(capsys, args, needle):
    rc, out, err = run(capsys, *args)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in err


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "articss.cli", "stability", "--set", "foo=1"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "foo" in proc.stderr and "Traceback" not in proc.stderr


def test_dropouts_json_table_3_4(capsys):
    rc, out, _ = run(capsys, "dropouts", "--speed-kmh", "300", "--json")
    obj = json.loads(out)
    assert rc == 0 and set(obj) == {str(k) for k in range(1, 11)}
    # Table 3-4 (report rounded V/(2L) to 0.01 Hz first: agreement to 0.2 %)
    assert obj["1"]["bounce_hz"][:2] == pytest.approx([16.66, 2.13], rel=2e-3)
    assert obj["10"]["bounce_hz"][1] == pytest.approx(2.13, rel=2e-3)
    assert obj["6"]["bounce_hz"][1:4] == pytest.approx([1.93, 49.98, 5.79], rel=2e-3)
    assert obj["6"]["pitch_hz"][1] == pytest.approx(3.86, rel=2e-3)


def test_ride_json(capsys):
    rc, out, _ = run(capsys, "ride", "--speed-kmh", "300", "--track", "erri-low", "--cars", "3",
                     "--json")
    obj = json.loads(out)
    assert rc == 0
    assert set(obj["bounce_rms_m_s2"]) == {"car1", "car2", "car3"}
    assert set(obj["joint_rms_m_s2"]) == {"joint1", "joint2", "joint3", "joint4"}
    assert all(v > 0 for v in obj["iso_wk_rms_m_s2"].values())
    # Wk attenuates below 4 Hz where body modes sit: weighted below unweighted (0.5-80 Hz vs 0-50)
    assert obj["iso_wk_rms_m_s2"]["car2"] < obj["bounce_rms_m_s2"]["car2"]


def test_modes_vertical_json(capsys):
    rc, out, _ = run(capsys, "modes", "--vertical", "--json")
    items = json.loads(out)
    body = [m for m in items if 1.0 <= m["frequency_hz"] <= 2.4 and m["largest_element"]
            .startswith("joint")]
    assert rc == 0 and len(body) >= 10


@pytest.mark.parametrize("args, needle", [
    (["ride", "--track", "fra9"], "fra9"),
    (["ride", "--band", "50,10"], "--band"),
    (["dropouts", "--speed-kmh", "-1"], "--speed-kmh"),
], ids=["track", "band", "speed"])
def test_vertical_bad_input(capsys, args, needle):
    rc, _, err = run(capsys, *args)
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


COMMANDS = ["stability", "modes", "sweep", "dropouts", "ride", "comfort", "curve",
            "contact", "hunting", "simulate", "bifurcation", "calibrate", "report"]


def test_explicit_command_modules():
    import articss.cli as cli

    assert [m.__name__ for m in cli.COMMAND_MODULES] == [
        "articss.cli.lateral", "articss.cli.vertical", "articss.cli.comfort",
        "articss.cli.curve", "articss.cli.contact", "articss.cli.nonlinear",
        "articss.cli.calibrate", "articss.cli.report"]
    assert "{" + ",".join(COMMANDS) + "}" in cli.build_parser().format_usage()


def test_python_m_lists_every_command():
    # ``python -m articss.cli`` runs the same parser as the console script (no command is
    # registered at import time, so none can be missing when the package runs as __main__).
    proc = subprocess.run([sys.executable, "-m", "articss.cli", "--help"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0
    assert all(c in proc.stdout for c in COMMANDS)


def test_cli_vertical_shim_warns(monkeypatch):
    import importlib

    from articss.cli import vertical

    monkeypatch.delitem(sys.modules, "articss.cli_vertical", raising=False)
    with pytest.warns(FutureWarning, match="articss.cli_vertical moved to "
                                           "articss.cli.vertical"):
        shim = importlib.import_module("articss.cli_vertical")
    for name in ("cmd_dropouts", "cmd_ride"):
        assert getattr(shim, name) is getattr(vertical, name)
    modes = articss.modes(articss.vertical_model(articss.articulated(2)))
    assert shim.vertical_mode_rows(modes) == modes.to_list()


def test_no_private_names_across_modules():
    """The command line and the report use only public names of other modules."""
    import ast
    import pathlib

    import articss

    root = pathlib.Path(articss.__file__).parent
    bad = []
    for path in sorted([*(root / "cli").glob("*.py"), *(root / "report").glob("*.py")]):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        modules = set()  # names bound to imported modules
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module != "__future__":
                bad += [f"{path.name}: from {node.module or '.'} import {a.name}"
                        for a in node.names
                        if a.name.startswith("_") and not a.name.startswith("__")]
                modules.update(a.asname or a.name for a in node.names)
            elif isinstance(node, ast.Import):
                modules.update((a.asname or a.name).split(".")[0] for a in node.names)
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in modules and node.attr.startswith("_")
                    and not node.attr.startswith("__")):
                bad.append(f"{path.name}: {node.value.id}.{node.attr}")
    assert not bad, bad


# ------------------------------------------------ issue 25 item 4: trusted at every seam
def test_ride_lateral_defaults_to_a_track_with_lateral_spectra(capsys):
    rc, out, err = run(capsys, "ride", "--lateral", "--cars", "2", "--json")
    assert rc == 0, err
    obj = json.loads(out)
    assert obj["track"] == "erri-low" and set(obj["y_acc_rms_m_s2"]) == {"car1", "car2"}
    rc, out, _ = run(capsys, "ride", "--cars", "2", "--json")  # vertical: seed6 as before
    assert rc == 0 and json.loads(out)["track"] == "seed6"
    rc, _, err = run(capsys, "ride", "--lateral", "--track", "seed6", "--cars", "2")
    assert rc == 2 and "erri-low" in err and len(err.strip().splitlines()) == 1


def test_stability_verify_option(capsys):
    """--verify checks the tracker's answer (56 cars); the dense search needs none, said."""
    rc, out, _ = run(capsys, "stability", "--cars", "56", "--verify", "window", "--json")
    obj = json.loads(out)
    assert rc == 0 and obj["method"] == "track" and obj["verify"] == "window"
    assert obj["verified"].startswith("confirmed")
    rc, out, _ = run(capsys, "stability", "--cars", "56", "--verify", "window")
    assert "verification: confirmed" in out and "not verified" not in out
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--verify", "full", "--json")
    obj = json.loads(out)
    assert rc == 0 and obj["method"] == "dense" and any("not needed" in n for n in obj["notes"])
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--verify", "full")
    assert "not needed" in out


def test_dropouts_name_cars_as_every_output_does(capsys):
    """A mixed consist's conventional vehicles are conv1/conv2 in dropouts as elsewhere."""
    rc, out, _ = run(capsys, "dropouts", "--mixed", "C,2,C")
    assert rc == 0 and "conv1:" in out and "conv2:" in out and "car1-car2:" in out
    assert "car 1" not in out and "car 4" not in out
    rc, out, _ = run(capsys, "dropouts", "--mixed", "C,2,C", "--json")
    obj = json.loads(out)
    assert [obj[k]["name"] for k in ("1", "2", "3", "4")] == ["conv1", "car1", "car2", "conv2"]
    rc, out, _ = run(capsys, "modes", "--vertical", "--mixed", "C,2,C", "--json")
    assert any(m["largest_element"].startswith("conv") for m in json.loads(out))


def test_unstable_ranges_have_one_list_form_in_stability_and_sweep(capsys):
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--json")
    stab = json.loads(out)
    rc, out, _ = run(capsys, "sweep", "conicity", "--values", "0.025", "--cars", "2", "--jobs",
                     "1", "--json")
    row = json.loads(out)[0]
    assert stab["unstable_ranges_kmh_list"] == stab["unstable_ranges_kmh"]
    assert row["unstable_ranges_kmh_list"] == stab["unstable_ranges_kmh_list"]
    assert row["unstable_ranges_kmh_list"][0][1] is None
    assert row["unstable_ranges_kmh_list"][0][0] == row["critical_speed_kmh"]  # unrounded
    assert isinstance(row["unstable_ranges_kmh"], str)  # the 0.1 key keeps its type
    assert {"obtained", "verified", "notes"} <= set(row)  # the CSV's columns, in the JSON


@pytest.mark.parametrize("setting", ["conicity=0", "truck.2.conicity=0", "f11=0,f12=0,f22=0,f33=0"])
def test_degenerate_model_flag_in_every_output(capsys, setting):
    """conicity 0 (or creep removed) has no kinematic hunting: text, JSON and CSV say so."""
    sets = [a for s in setting.split(",") for a in ("--set", s)]
    rc, out, _ = run(capsys, "stability", "--cars", "2", *sets)
    assert rc == 0 and "degenerate model" in out and "not hunting" in out
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--json", *sets)
    obj = json.loads(out)
    assert obj["degenerate"] is True and any("degenerate" in n for n in obj["notes"])
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--json")
    assert json.loads(out)["degenerate"] is False
    if "f11" in setting:  # a sweep over conicity of a set without creep: every row
        key, values, extra, flags = "conicity", "0.03", sets, [True]
    else:  # a sweep through the degenerate value
        key, values, extra, flags = setting.split("=")[0], "0,0.03", [], [True, False]
    rc, out, _ = run(capsys, "sweep", key, "--values", values, "--cars", "2", "--jobs", "1",
                     "--json", *extra)
    rows = json.loads(out)
    assert [r["degenerate"] for r in rows] == flags and "degenerate" in rows[0]["notes"]
    rc, out, _ = run(capsys, "sweep", key, "--values", values, "--cars", "2", "--jobs", "1",
                     "--csv", *extra)
    head, first = out.splitlines()[:2]
    assert "degenerate" in head.split(",") and first.endswith(",true")
    rc, out, _ = run(capsys, "sweep", key, "--values", values, "--cars", "2", "--jobs", "1",
                     *extra)
    assert "degenerate model" in out


def test_calibrate_meeting_no_target_exits_1_writes_nothing(capsys, tmp_path):
    """A target given in m/s (86.4 for 311 km/h) is met by no fit: exit 1, one line that
    names the unit, no parameter file."""
    f = tmp_path / "t.toml"
    f.write_text('[[target]]\nkind = "critical_speed"\nn_cars = 2\nvalue = 86.4\n'
                 'tolerance = 3\n')
    out = tmp_path / "fit.toml"
    rc, text, err = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", str(out),
                        "--starts", "0", "--jobs", "1", "--max-nfev", "5")
    assert rc == 1 and not out.exists()
    line = err.strip().splitlines()[-1]
    assert "none of the 1 targets" in line and "m/s" in line and "km/h" in line
    assert "0/1 targets" in text and "no file written" in text
    rc, text, _ = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", str(out),
                      "--starts", "0", "--jobs", "1", "--max-nfev", "5", "--json")
    obj = json.loads(text)
    assert rc == 1 and obj["written"] is False and obj["out"] is None and obj["met"] == 0
    f.write_text('[[target]]\nkind = "critical_speed"\nunit = "m/s"\nvalue = 86.4\n'
                 'tolerance = 3\n')
    rc, _, err = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", str(out))
    assert rc == 2 and "km/h" in err and "m/s" in err


def test_calibrate_targets_with_dotted_override_keys(capsys, tmp_path):
    """TOML's dotted keys (``{ car.3.m_c = 3e4 }``) are the element overrides they spell."""
    f = tmp_path / "t.toml"
    f.write_text('[[target]]\nkind = "critical_speed"\nn_cars = 3\nvalue = 300\n'
                 'tolerance = 30\noverrides = { car.3.m_c = 3e4, conicity = 0.03 }\n')
    out = tmp_path / "fit.toml"
    rc, text, err = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", str(out),
                        "--starts", "0", "--jobs", "1", "--max-nfev", "3", "--json")
    assert rc == 0, err
    assert json.loads(text)["met"] == 1
    targets, _ = articss.calibration.load_targets(f)
    assert dict(targets[0].overrides) == {"car.3.m_c": 3e4, "conicity": 0.03}
    f.write_text('[[target]]\nkind = "critical_speed"\nn_cars = 3\nvalue = 300\n'
                 'tolerance = 30\noverrides = { car.4.m_c = 3e4 }\n')
    rc, _, err = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", str(out))
    assert rc == 2 and "car 4" in err and "defect" not in err


def test_calibrate_checks_its_output_before_the_fit(capsys, tmp_path, monkeypatch):
    import articss.calibration

    def never(*a, **k):
        raise AssertionError("the fit ran before the output was checked")

    monkeypatch.setattr(articss.calibration, "calibrate", never)
    f = tmp_path / "t.toml"
    f.write_text('[[target]]\nkind = "critical_speed"\nvalue = 300\ntolerance = 3\n')
    for bad in ("/nonexistentdir/x.toml", str(tmp_path), ""):
        rc, _, err = run(capsys, "calibrate", str(f), "--free", "c_sy_end", "--out", bad)
        assert rc == 2 and "--out" in err and len(err.strip().splitlines()) == 1


def test_report_out_empty_writes_nothing(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(capsys, "report", "--quick", "--out", "")
    assert rc == 2 and "--out" in err and list(tmp_path.iterdir()) == []


def test_sweep_default_jobs_follow_the_work(capsys, monkeypatch):
    """Five 1-car points take well under PARALLEL_MIN_S: the default runs them in this
    process (a pool of workers would cost more than the work)."""
    import os

    import articss.parallel as par

    pids = []
    real = par.run

    def spy(fn, items, *a, **k):
        def tagged(item):
            pids.append(os.getpid())
            return fn(item)
        return real(tagged, items, *a, **k)

    monkeypatch.setattr("articss.studies.sweeps.run", spy)
    rc, _, _ = run(capsys, "sweep", "conicity", "--values", "0.02,0.03,0.04,0.05,0.06",
                   "--cars", "1")
    assert rc == 0 and pids == [os.getpid()] * 5
