"""Every input answered (issue 14): one test per class of bad or extreme input, each over many
inputs of its class, through the command line and the Python API, plus a property test that
valid parameter sets never give NaN, a traceback or a NumPy warning.

Classes: (1) overrides that would silently do nothing, (2) outcome flags lost on the way out,
(3) tracebacks instead of one line, (4) out-of-range numeric options, (5) extreme physics,
(6) misleading output.
"""

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

import articss
from articss.cli import main
from articss.consist import ConsistError, articulated, mixed
from articss.parameters import load_parameters, scale_problems
from articss.stability.search import CriticalSpeedResult
from articss.studies import sweeps as studies


def run(capsys, *args):
    rc = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err


def one_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


# ---------------------------------------------------------------- 1. overrides doing nothing
BAD_ELEMENTS = [
    # (command-line arguments, element named in the message)
    (["stability", "--set", "car.99.m_c=30000"], "car 99"),
    (["stability", "--set", "car.11.m_c=30000"], "car 11"),
    (["stability", "--cars", "2", "--set", "car.3.m_c=30000"], "car 3"),
    (["stability", "--set", "truck.12.k_py=1e6"], "truck 12"),
    (["stability", "--cars", "2", "--set", "truck.4.m_t=4000"], "truck 4"),
    (["stability", "--set", "joint.12.m_j=300"], "joint 12"),
    (["stability", "--cars", "1", "--set", "joint.3.m_j=300"], "joint 3"),
    (["stability", "--model", "I", "--cars", "3", "--set", "car.4.i_cz=6e5"], "car 4"),
    (["stability", "--mixed", "C", "--set", "truck.first.m_t=4000"], "no articulated trucks"),
    (["stability", "--mixed", "C,C", "--set", "car.last.m_c=30000"], "no articulated cars"),
    (["stability", "--mixed", "C,2,C", "--set", "car.3.m_c=30000"], "car 3"),
    (["modes", "--cars", "2", "--set", "car.5.m_c=30000"], "car 5"),
    (["dropouts", "--cars", "2", "--set", "car.9.s_f=10"], "car 9"),
    (["ride", "--cars", "2", "--set", "joint.4.m_j=100"], "joint 4"),
    (["sweep", "car.99.m_c", "--values", "30000", "--jobs", "1"], "car 99"),
    (["sweep", "conicity", "--values", "0.03", "--cars", "2", "--set", "truck.7.m_t=1",
      "--jobs", "1"], "truck 7"),
]


@pytest.mark.parametrize("args, element", BAD_ELEMENTS, ids=[" ".join(a) for a, _ in BAD_ELEMENTS])
def test_override_of_a_missing_element_is_an_error_naming_it(capsys, args, element):
    rc, out, err = run(capsys, *args)
    line = one_line(err)
    assert rc == 2 and out == ""
    assert element in line
    assert "valid" in line or "no articulated" in line


@pytest.mark.parametrize("section, key, value, n", [
    ("car.99", "m_c", 30000.0, 10), ("truck.12", "k_py", 1e6, 10), ("joint.12", "m_j", 1.0, 10),
    ("car.3", "m_c", 30000.0, 2), ("truck.first", "m_t", 4000.0, 0), ("joint.last", "m_j", 1.0, 0),
])
def test_missing_element_api_toml_and_studies(tmp_path, section, key, value, n):
    kind, idx = section.split(".")
    toml = tmp_path / "p.toml"
    toml.write_text(f"[{kind}.{idx}]\n{key} = {value}\n")
    for params in (load_parameters(overrides={f"{section}.{key}": value}),
                   load_parameters(toml)):
        with pytest.raises(ConsistError, match=f"{kind}"):
            if n:
                articulated(n, "II", params)
            else:
                mixed(["conventional"], params)
    if n:
        with pytest.raises(ConsistError, match="valid"):
            studies.sweep(f"{section}.{key}", [value], n_cars=n, n_jobs=1)
    # An element that exists is accepted (and so are first/last of a consist that has them).
    articulated(3, "II", load_parameters(overrides={f"{kind}.first.{key}": value}))


def test_missing_element_report_leaves_no_folder(tmp_path):
    toml = tmp_path / "bad.toml"
    toml.write_text("[car.99]\nm_c = 30000\n")
    out = tmp_path / "rep"
    with pytest.raises(ConsistError, match="car 99"):
        articss.report.write_report(out, params=toml, quick=True)
    assert not out.exists()


# ---------------------------------------------------------------- 2. outcome flags kept
def _fake_result(kind):
    common = dict(mode=None, vmin_kmh=100.0, vmax_kmh=600.0, method="dense")
    if kind == "restabilises":
        return CriticalSpeedResult(300.0, 1.5, 0.0, "truck1.y", unstable_ranges_kmh=(
            (300.0, 350.0), (450.0, None)), **common)
    if kind == "unstable_at_vmin":
        return CriticalSpeedResult(100.0, 1.0, -0.1, "truck1.y", unstable_at_vmin=True,
                                   unstable_ranges_kmh=((100.0, None),), **common)
    if kind == "stable":
        return CriticalSpeedResult(None, None, None, None, **common)
    return CriticalSpeedResult(320.0, 1.5, 0.0, "truck1.y", unstable_ranges_kmh=(
        (320.0, None),), **common)


OUTCOME_WORDS = {"restabilises": "re-stabilises", "unstable_at_vmin": "already unstable",
                 "stable": "stable throughout", "critical": "critical speed"}


@pytest.mark.parametrize("kind", list(OUTCOME_WORDS))
def test_every_outcome_survives_into_text_json_and_tables(capsys, monkeypatch, kind):
    import articss.stability.search

    monkeypatch.setattr(articss.stability.search, "critical_speed",
                        lambda *a, **k: _fake_result(kind))
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--vmin", "100")
    assert rc == 0 and OUTCOME_WORDS[kind] in out
    if kind == "unstable_at_vmin":
        assert "damping ratio at critical speed" not in out and "kinematic" not in out
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--vmin", "100", "--json")
    obj = json.loads(out)
    assert obj["outcome"] == kind
    assert obj["unstable_at_vmin"] is (kind == "unstable_at_vmin")
    assert obj["stable_throughout"] is (kind == "stable")
    assert obj["restabilises"] is (kind == "restabilises")
    # Studies: table columns, records, CSV and the sweep command's text and JSON.
    tab = studies.sweep("conicity", [0.02], n_cars=2, n_jobs=1)
    rec = tab.records()[0]
    assert rec["outcome"] == kind and rec["unstable_at_vmin"] is (kind == "unstable_at_vmin")
    assert rec["stable_throughout"] is (kind == "stable")
    assert rec["restabilises"] is (kind == "restabilises")
    csv = tab.to_csv().splitlines()
    assert "outcome" in csv[0].split(",") and kind in csv[1]
    rc, out, _ = run(capsys, "sweep", "conicity", "--values", "0.02", "--cars", "2", "--jobs",
                     "1", "--json")
    assert json.loads(out)[0]["outcome"] == kind
    rc, out, _ = run(capsys, "sweep", "conicity", "--values", "0.02", "--cars", "2", "--jobs",
                     "1")
    assert {"critical": "in range", "unstable_at_vmin": "already unstable",
            "stable": "stable throughout", "restabilises": "re-stabilises"}[kind] in out


@pytest.mark.parametrize("args, outcome", [
    (["--vmin", "400", "--vmax", "500"], "unstable_at_vmin"),
    (["--vmax", "150"], "stable"),
    (["--set", "conicity=0"], "unstable_at_vmin"),
    ([], "critical"),
])
def test_real_outcomes_through_cli_and_sweep(capsys, args, outcome):
    rc, out, _ = run(capsys, "stability", "--cars", "2", "--json", *args)
    obj = json.loads(out)
    assert rc == 0 and obj["outcome"] == outcome
    assert obj["critical_speed_is_upper_bound"] is (outcome == "unstable_at_vmin")
    rc, out, _ = run(capsys, "stability", "--cars", "2", *args)
    if "conicity=0" in args:
        assert "0.000 Hz" not in out and "damping ratio at critical speed" not in out
    vr = [a for a in args if a.startswith("--v")]
    rng = args if vr else []
    key_args = ["conicity", "--values", "0.0" if "conicity=0" in args else "0.025"]
    rc, out, _ = run(capsys, "sweep", *key_args, "--cars", "2", "--jobs", "1", "--json", *rng)
    row = json.loads(out)[0]
    assert row["outcome"] == outcome


# ---------------------------------------------------------------- 3. no tracebacks
def _array_memory_error():
    """NumPy's own allocation error (what a too-large dense matrix raises)."""
    import importlib

    for mod in ("numpy._core._exceptions", "numpy.core._exceptions"):
        try:
            cls = importlib.import_module(mod)._ArrayMemoryError
        except (ImportError, AttributeError):
            continue
        return cls((10**6, 10**6), np.dtype(float))
    return MemoryError()


def test_report_out_paths_are_one_line_errors(capsys, tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    for out in (f, f / "sub", f / "a" / "b", "/proc/articss-report"):
        rc, _, err = run(capsys, "report", "--quick", "--out", out)
        line = one_line(err)
        assert rc == 2 and "--out" in line


@pytest.mark.parametrize("exc, code, needle", [
    (MemoryError(), 2, "memory"),
    (_array_memory_error(), 2, "memory"),
    (RuntimeError("eigensolver did not converge"), 1, "analysis failed"),
    (np.linalg.LinAlgError("Singular matrix"), 1, "linear algebra"),
    (ZeroDivisionError("float division by zero"), 1, "analysis failed"),
    (OSError(28, "No space left on device", "out.json"), 2, "No space left"),
])
@pytest.mark.parametrize("command", ["stability", "modes", "ride"])
def test_failures_deep_inside_are_one_line(capsys, monkeypatch, exc, code, needle, command):
    import articss.models.lateral
    import articss.models.vertical

    def boom(*a, **k):
        raise exc

    monkeypatch.setattr(articss.models.lateral, "lateral_model", boom)
    monkeypatch.setattr(articss.models.vertical, "vertical_model", boom)
    rc, _, err = run(capsys, command, "--cars", "2")
    assert rc == code and needle in one_line(err)


def test_console_script_never_shows_a_traceback(tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    cases = [["report", "--out", str(f)], ["stability", "--set", "car.99.m_c=3e4"],
             ["modes", "--max", "-1"], ["stability", "--cars", "100000"],
             ["ride", "--band", "-5,10"], ["stability", "--params", str(tmp_path / "none")]]
    for args in cases:
        proc = subprocess.run([sys.executable, "-m", "articss.cli", *args],
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, (args, proc.stderr)
        assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


# ---------------------------------------------------------------- 4. numeric option domains
BAD_OPTIONS = [
    (["modes", "--max", "-1"], "--max"),
    (["modes", "--max", "2.5"], "--max"),
    (["modes", "--speed-kmh", "0"], "--speed-kmh"),
    (["modes", "--speed-kmh", "-300"], "--speed-kmh"),
    (["modes", "--speed-kmh", "nan"], "--speed-kmh"),
    (["modes", "--speed-kmh", "inf"], "--speed-kmh"),
    (["modes", "--speed-kmh", "5000"], "--speed-kmh"),
    (["modes", "--cars", "201"], "--cars"),
    (["dropouts", "--fmax", "-5"], "--fmax"),
    (["dropouts", "--fmax", "0"], "--fmax"),
    (["dropouts", "--fmax", "nan"], "--fmax"),
    (["dropouts", "--n-max", "0"], "--n-max"),
    (["dropouts", "--n-max", "-2"], "--n-max"),
    (["ride", "--band", "-5,10"], "--band"),
    (["ride", "--band", "10,5"], "--band"),
    (["ride", "--band", "5,5"], "--band"),
    (["ride", "--band", "0,1000"], "--band"),
    (["ride", "--band", "abc"], "--band"),
    (["ride", "--band", "0,10,20"], "--band"),
    (["ride", "--band", "nan,10"], "--band"),
    (["ride", "--track", "seed9"], "--track"),
    (["stability", "--vmin", "500", "--vmax", "400"], "--vmin"),
    (["stability", "--vmin", "300", "--vmax", "300"], "--vmin"),
    (["stability", "--vmax", "5000"], "--vmax"),
    (["stability", "--vmin", "-20"], "--vmin"),
    (["stability", "--cars", "0"], "--cars"),
    (["stability", "--cars", "-3"], "--cars"),
    (["stability", "--cars", "1.5"], "--cars"),
    (["stability", "--cars", "100000"], "--cars"),
    (["stability", "--mixed", ""], "--mixed"),
    (["stability", "--mixed", "x"], "--mixed"),
    (["stability", "--mixed", "C,0,C"], "--mixed"),
    (["stability", "--mixed", "C,,C"], "--mixed"),
    (["sweep", "conicity", "--values", ""], "--values"),
    (["sweep", "conicity", "--values", "a,b"], "--values"),
    (["sweep", "conicity", "--values", "0.02,nan"], "--values"),
    (["sweep", "conicity", "--values", "0.02", "--jobs", "0"], "--jobs"),
    (["sweep", "conicity", "--values", "0.02", "--jobs", "-1"], "--jobs"),
    (["sweep", "conicity", "--values", "-0.02"], "conicity"),
    (["report", "--cars", "0"], "--cars"),
    (["report", "--jobs", "0"], "--jobs"),
]


@pytest.mark.parametrize("args, option", BAD_OPTIONS, ids=[" ".join(a) for a, _ in BAD_OPTIONS])
def test_out_of_range_numeric_options_are_refused(capsys, args, option):
    rc, out, err = run(capsys, *args)
    assert rc == 2 and out == ""
    assert option in one_line(err)


def test_help_states_every_default_and_unit():
    from articss.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.choices and "stability" in a.choices)
    for name, p in sub.choices.items():
        text = p.format_help()
        for action in p._actions:
            if not action.option_strings or action.dest == "help":
                continue
            if action.default not in (None, False):
                assert "default" in (p._get_formatter()._get_help_string(action)), (name, action)
        if name in ("stability", "sweep"):
            assert "20.0" in text and "600.0" in text and "km/h" in text
        if name in ("modes", "ride", "dropouts"):
            assert "300.0" in text and "km/h" in text
        if name == "ride":
            assert "seed6" in text and "Hz" in text


def test_version(capsys):
    rc, out, _ = run(capsys, "--version")
    assert rc == 0 and out.strip() == f"articss {articss.__version__}"


# ---------------------------------------------------------------- 5. extreme physics
EXTREME = [
    ("k_sz=1e-30", "k_sz"), ("k_sz=1e20", "k_sz"), ("k_py=1e25", "k_py"), ("k_px=1e30", "k_px"),
    ("c_jtm=1e25", "c_jtm"), ("c_sy=1e-20", "c_sy"), ("f11=1e20", "f11"), ("m_c=1e-3", "m_c"),
    ("i_cz=1e15", "i_cz"), ("k_cz=1e20", "k_cz"), ("truck.3.k_py=1e25", "truck.3.k_py"),
    ("car.2.m_c=1e12", "car.2.m_c"), ("k_sy_end=1e22", "k_sy_end"),
    ("conicity=100", "conicity"), ("delta0=-3", "delta0"), ("r0=1e-9", "r0"), ("a=1e5", "a"),
    ("s_f=1e6", "s_f"), ("h3=1e9", "h3"),
]


@pytest.mark.parametrize("setting, key", EXTREME, ids=[s for s, _ in EXTREME])
@pytest.mark.parametrize("command", ["stability", "ride"])
def test_extreme_values_refused_naming_the_parameter(capsys, setting, key, command):
    rc, out, err = run(capsys, command, "--cars", "3", "--set", setting)
    line = one_line(err)
    assert rc == 2 and out == "" and repr(key) in line
    assert "baseline" in line or "exceeds 1" in line
    assert scale_problems(load_parameters(overrides={key: float(setting.split("=")[1])}))


@pytest.mark.parametrize("setting", ["conventional.k_sy=1e30", "coupler.k_yaw=1e30"])
def test_extreme_section_values_refused(capsys, setting):
    rc, _, err = run(capsys, "stability", "--mixed", "C,2,C", "--set", setting)
    assert rc == 2 and setting.split("=")[0] in one_line(err)


def test_values_within_scale_and_zero_pass():
    p = load_parameters(k_sz=2.936e6 * 1e5, c_cz=1e5, k_cx=0.0, m_j=0.0)
    assert scale_problems(p) == []


def test_numpy_warnings_are_explained_not_leaked(capsys, monkeypatch):
    import articss.cli.lateral as cl

    original = cl.cmd_modes

    def noisy(args):
        with np.errstate(all="warn"):
            np.array([1.0]) / np.array([0.0])
        return original(args)

    monkeypatch.setattr(cl, "cmd_modes", noisy)
    from articss.cli import build_parser

    parser = build_parser()
    args = parser.parse_args(["modes", "--cars", "2", "--max", "1"])
    args.func = noisy
    monkeypatch.setattr("articss.cli.build_parser", lambda: _FixedParser(args))
    rc, _, err = run(capsys, "modes")
    assert rc == 0
    assert "articss: warning: numerical trouble" in err and "RuntimeWarning" not in err


class _FixedParser:
    def __init__(self, args):
        self.args = args

    def parse_args(self, argv):
        return self.args


def test_hints_name_options_that_exist(capsys, monkeypatch):
    import articss.ride.response

    def boom(*a, **k):
        raise ValueError("eigenvectors are ill-conditioned (near-defective system); "
                         "use method='direct'")

    monkeypatch.setattr(articss.ride.response, "response_psd", boom)
    rc, _, err = run(capsys, "ride", "--cars", "2")
    line = one_line(err)
    assert rc == 2 and "method=" not in line and "--set" in line


# ---------------------------------------------------------------- 6. misleading output
@pytest.mark.parametrize("band", ["0,10", "0.5,80", "2,4", "0,50"])
def test_ride_numbers_carry_the_band_of_their_header(capsys, band):
    rc, out, _ = run(capsys, "ride", "--cars", "2", "--band", band, "--json")
    obj = json.loads(out)
    lo, hi = (float(x) for x in band.split(","))
    assert obj["band_hz"] == [lo, hi] and obj["iso_wk_band_hz"] == [0.5, 80.0]
    rc, text, _ = run(capsys, "ride", "--cars", "2", "--band", band)
    assert f"{lo:g}-{hi:g} Hz" in text and "Wk 0.5-80 Hz" in text


def test_ride_band_changes_band_rms_only(capsys):
    res = {}
    for band in ("0,10", "0,50"):
        _, out, _ = run(capsys, "ride", "--cars", "2", "--band", band, "--json")
        res[band] = json.loads(out)
    assert res["0,10"]["bounce_rms_m_s2"]["car1"] < res["0,50"]["bounce_rms_m_s2"]["car1"]
    assert res["0,10"]["iso_wk_rms_m_s2"] == res["0,50"]["iso_wk_rms_m_s2"]


def test_text_tables_name_consist_speed_and_units(capsys):
    _, out, _ = run(capsys, "modes", "--cars", "1", "--max", "2", "--speed-kmh", "250")
    assert "1 articulated car," in out and "250 km/h" in out and "(Hz)" in out
    assert "2 of" in out
    _, out, _ = run(capsys, "dropouts", "--cars", "3")
    for line in out.splitlines()[1:]:
        nums = [float(x) for x in line.split(":", 1)[-1].replace("bounce", "").replace(
            "pitch", "").replace("Hz", "").split(",") if x.strip()]
        assert nums == sorted(nums) and line.rstrip().endswith("Hz")
    _, out, _ = run(capsys, "sweep", "conicity", "--values", "0.03", "--cars", "2", "--jobs", "1")
    assert "conicity (-)" in out and "v_crit (km/h)" in out and "2 articulated cars" in out


# ---------------------------------------------------------------- property test
try:
    import hypothesis
    import hypothesis.strategies as st
except ImportError:  # pragma: no cover - hypothesis is a test dependency
    hypothesis = None

needs_hypothesis = pytest.mark.skipif(hypothesis is None, reason="needs hypothesis")

# Physical ranges: a factor 1/3..3 around the baseline for the keys that matter most.
_KEYS = ("k_py", "k_px", "c_py", "k_sy", "c_sy", "k_jtm", "c_jtm", "m_w", "m_t", "m_c",
         "f11", "f33", "k_sz", "c_sz")


def _property(factors, conicity):
    base = load_parameters()
    p = base.replace(conicity=conicity, **{k: base[k] * f for k, f in
                                           zip(_KEYS, factors, strict=True)})
    assert scale_problems(p) == []
    consist = articulated(2, "II", p)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise"):
            res = articss.critical_speed(articss.lateral_model(consist), vmin_kmh=20,
                                         vmax_kmh=800)
            modes = articss.modes(articss.lateral_model(consist), 200 / 3.6)
            vm = articss.vertical_model(consist)
            frd = vm.frequency_response(200 / 3.6, frequencies_hz=[0.5, 2.0, 10.0],
                                        outputs=["car1.z_acc"])
    for v in (res.speed_kmh, res.frequency_hz, res.damping_ratio):
        assert v is None or np.isfinite(v)
    assert all(np.isfinite(m.frequency_hz) and np.isfinite(m.damping_ratio) for m in modes)
    assert np.all(np.isfinite(np.asarray(frd.frdata)))


if hypothesis is not None:
    test_valid_parameters_never_give_nan_traceback_or_warning = needs_hypothesis(
        hypothesis.settings(max_examples=6, deadline=None, derandomize=True)(
            hypothesis.given(
                factors=st.lists(st.floats(1 / 3, 3.0), min_size=len(_KEYS),
                                 max_size=len(_KEYS)),
                conicity=st.floats(0.01, 0.3))(_property)))


@pytest.mark.parametrize("key, value", [("k_sz", 1e-30), ("k_py", 1e25), ("m_c", 1e-3),
                                        ("conicity", 100.0), ("truck.2.k_px", 1e30)])
def test_api_warns_naming_the_out_of_scale_parameter(key, value):
    from articss.parameters import ParameterScaleWarning

    p = load_parameters(overrides={key: value})
    with pytest.warns(ParameterScaleWarning, match=key.replace(".", r"\.")):
        articulated(3, "II", p)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        articulated(3, "II", load_parameters())  # the baseline: silent
