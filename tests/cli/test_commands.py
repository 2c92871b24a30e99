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
            "simulate", "bifurcation", "calibrate", "report"]


def test_explicit_command_modules():
    import articss.cli as cli

    assert [m.__name__ for m in cli.COMMAND_MODULES] == [
        "articss.cli.lateral", "articss.cli.vertical", "articss.cli.comfort",
        "articss.cli.curve", "articss.cli.nonlinear", "articss.cli.calibrate",
        "articss.cli.report"]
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
