"""Shared command-line machinery (articss.cli.common): progress, given options, lists,
output paths, and a light ``--help``."""

import subprocess
import sys

import pytest

from articss.cli import common, main, progress


def run(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("args, label", [
    (["modes", "--cars", "2", "--max", "1"], "modes: eigenvalues"),
    (["modes", "--vertical", "--cars", "2", "--max", "1"], "modes: eigenvalues"),
    # one car hunts from 295.7 km/h: 250 km/h (the default 300 is refused, no steady state)
    (["comfort", "--cars", "1", "--duration", "5", "--speed-kmh", "250"],
     "comfort: 5 s of simulated track"),
    (["ride", "--cars", "1"], "ride: response spectra"),
    (["ride", "--lateral", "--cars", "1", "--speed-kmh", "250"],
     "ride: lateral response spectra"),
    (["sweep", "conicity", "--values", "0.02,0.03", "--cars", "1"], "sweep conicity ["),
    (["stability", "--cars", "1"], "critical speed ["),
], ids=["modes", "modes-vertical", "comfort", "ride", "ride-lateral", "sweep", "stability"])
def test_long_commands_show_progress(capsys, tty, args, label):
    rc, _, err = run(capsys, *args)
    assert rc == 0 and label in err, err
    assert err.endswith("\n") and progress._LIVE == []


def test_calibrate_shows_progress(capsys, tty, tmp_path):
    f = tmp_path / "t.toml"
    f.write_text('[[target]]\nkind = "critical_speed"\nn_cars = 1\nvalue = 300\n'
                 'tolerance = 30\n')
    rc, _, err = run(capsys, "calibrate", f, "--free", "c_sy_end", "--out",
                     tmp_path / "o.toml", "--starts", "1", "--jobs", "1", "--max-nfev", "3")
    assert rc == 0 and "articss calibrate [" in err and "100.0%" in err


def test_a_failing_command_closes_its_progress(capsys, tty, monkeypatch):
    import articss.stability.search

    def boom(*a, **k):
        raise RuntimeError("eigensolver did not converge")

    monkeypatch.setattr(articss.stability.search, "critical_speed", boom)
    rc, _, err = run(capsys, "stability", "--cars", "1")
    assert rc == 1 and progress._LIVE == []
    assert err.splitlines()[-1].startswith("articss: analysis failed")


def test_split_items_refuses_empty_items():
    assert common.split_items(" a, b ", "--x") == ["a", "b"]
    for text in ("", "a,,b", "a,", ",a", " , "):
        with pytest.raises(common.UsageError, match="--x"):
            common.split_items(text, "--x")


def test_check_out_file(tmp_path):
    common.check_out_file(tmp_path / "new.toml")
    (tmp_path / "d").mkdir()
    f = tmp_path / "f"
    f.write_text("x")
    for bad, needle in (("", "empty"), (tmp_path / "d", "is a directory"),
                        (tmp_path / "none" / "x.toml", "does not exist"),
                        (f / "x.toml", "is not a directory"),
                        ("/proc/x.toml", "cannot write")):
        with pytest.raises(common.UsageError, match=needle):
            common.check_out_file(bad)
    assert not (tmp_path / "new.toml").exists()  # the check leaves nothing behind


def test_cli_constants_equal_the_library_ones():
    """The command line keeps a few constants of its own, so that ``--help`` imports no
    model; they equal the library's."""
    from articss.checks import MAX_SPEED_KMH
    from articss.models.lateral import GYROSCOPIC

    assert common.GYROSCOPIC == GYROSCOPIC
    from articss.contact.conicity import METHODS

    assert common.CONICITY_METHODS == METHODS
    from articss.contact.creep import LAWS

    assert common.CREEP_LAWS == LAWS
    assert common.MAX_SPEED_KMH == MAX_SPEED_KMH
    from articss.cli.comfort import DEFAULT_LATERAL_TRACK, LATERAL_TRACKS

    assert DEFAULT_LATERAL_TRACK in LATERAL_TRACKS


def test_help_loads_no_numerical_library():
    """``articss --help`` (and every COMMAND --help) builds the parser without NumPy, SciPy,
    python-control or matplotlib: measured 1.7 s idle before (``import articss`` loaded them
    all), 0.1-0.2 s now."""
    code = ("import sys, articss.cli as c; p = c.build_parser(); p.format_help(); "
            "heavy = [m for m in ('numpy', 'scipy', 'control', 'matplotlib') "
            "if m in sys.modules]; print(heavy)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0 and proc.stdout.strip() == "[]", proc.stdout + proc.stderr
    proc = subprocess.run([sys.executable, "-c", "import articss; print(articss.modes)"],
                          capture_output=True, text=True, timeout=120)
    assert "function modes" in proc.stdout  # the root's names resolve on first use


def test_package_root_names_resolve():
    import articss

    for name in articss.__all__:
        assert getattr(articss, name) is not None
        assert name in dir(articss)
