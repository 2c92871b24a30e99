"""The plotting chain (articss.plotting): one ``x_plot`` function per result type, each
returning a control.ControlPlot with labelled axes and units; every ``result.plot()`` draws
exactly what its function draws; results draw nothing while they are built; the report and the
result modules draw only through articss.plotting."""

import re
from pathlib import Path

import control
import matplotlib.pyplot as plt
import numpy as np
import pytest

import articss
from articss import plotting
from articss.checks import KMH

SRC = Path(__file__).resolve().parents[2] / "src" / "articss"
V300 = 300 * KMH


def _labelled(ax):
    return bool(ax.get_xlabel() and ax.get_ylabel()
                and "(" in ax.get_xlabel() + ax.get_ylabel())


def _check(cplt, rows=slice(None)):
    """A ControlPlot whose axes (of the given rows: those with an x label) are labelled with
    units."""
    assert isinstance(cplt, control.ControlPlot)
    for ax in cplt.axes[rows].flat:
        assert _labelled(ax), (ax.get_xlabel(), ax.get_ylabel())
    return cplt


@pytest.fixture(scope="module")
def locus3(lateral3):
    from articss.stability.locus import speed_locus

    return speed_locus(lateral3, np.linspace(250, 420, 35) * KMH)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ---------------------------------------------------------------------------- stability
def test_speed_locus_plot_is_the_locus_plot(locus3, same_figure):
    cplt = _check(plotting.speed_locus_plot(locus3, k=4))
    assert "(1/s)" in cplt.axes[0, 0].get_xlabel() and len(cplt.lines[0, 2]) == 4
    assert same_figure(locus3.plot(k=4, title="T"), plotting.speed_locus_plot(locus3, 4,
                                                                              title="T"))


def test_damping_plot_is_the_locus_plot_damping(locus3, same_figure):
    cplt = _check(plotting.damping_plot(locus3, k=2), rows=slice(-1, None))
    assert cplt.axes.shape == (2, 1) and "%" in cplt.axes[0, 0].get_ylabel()
    assert "(km/h)" in cplt.axes[1, 0].get_xlabel()
    assert same_figure(locus3.plot_damping(k=2), plotting.damping_plot(locus3, k=2))


def test_lateral_mode_shape(baseline_critical, baseline_consist, same_figure):
    mode = baseline_critical.mode
    cplt = _check(mode.plot(consist=baseline_consist))
    ax = cplt.axes[0, 0]
    assert "(m)" in ax.get_xlabel()
    ys = np.concatenate([line.get_ydata() for line in ax.get_lines()])
    assert ys.max() == pytest.approx(1.0)  # the largest element sits at y = 1 (Figure 2-12)
    assert same_figure(mode.plot(consist=baseline_consist, title="T"),
                       plotting.mode_shape_plot(mode, consist=baseline_consist, title="T"))


def test_vertical_mode_shapes(vertical3, same_figure):
    mt = articss.modes(vertical3)
    m = mt.body_modes()[0]
    cplt = _check(plotting.vertical_mode_plot(vertical3, m))
    assert len(cplt.axes[0, 0].lines) == 3 + 2 + 1  # bodies, joints, trucks, zero line
    assert same_figure(m.plot(model=vertical3), plotting.vertical_mode_plot(vertical3, m))
    assert same_figure(mt.plot(0, model=vertical3),
                       plotting.mode_shape_plot(mt[0], model=vertical3))
    # several modes, one axes each, with their own titles (report Figures 3-3..3-5)
    two = _check(plotting.vertical_mode_plot(vertical3, mt.body_modes()[:2], title=["a", "b"]))
    assert two.axes.shape == (2, 1) and [a.get_title() for a in two.axes[:, 0]] == ["a", "b"]
    with pytest.raises(ValueError, match="model"):
        plotting.mode_shape_plot(m)
    with pytest.raises(ValueError, match="titles"):
        plotting.vertical_mode_plot(vertical3, mt.body_modes()[:2], title=["a"])


def test_tornado_plot_is_the_sensitivity_plot(consist3, same_figure):
    from articss.stability.sensitivity import sensitivities

    sens = sensitivities(consist3, keys=["k_px", "c_jtm", "m_w"])
    cplt = plotting.tornado_plot(sens)
    ax = cplt.axes[0, 0]
    assert isinstance(cplt, control.ControlPlot) and "(-)" in ax.get_xlabel()
    assert len(ax.patches) == len([s for s in sens.items if s.elasticity != 0])
    assert same_figure(sens.plot(top=2), plotting.tornado_plot(sens, top=2))


def test_critical_speed_study_plot_marks_every_outcome():
    x = [0.0, 1e3, 1e4, 1e5]
    v = [300.0, 250.0, np.nan, 310.0]
    cplt = _check(plotting.critical_speed_study_plot(
        x, v, "k (N/m)", reference=([1e4], [305.0]), logx=True, title="T",
        marks={"nominal": 1e4, "optimum": 1e3}, unstable_at_vmin=[False, True, False, False],
        stable_throughout=[False, False, True, False], search_range_kmh=(50.0, 500.0)))
    ax = cplt.axes[0, 0]
    assert ax.get_xscale() == "symlog" and ax.xaxis.get_transform().linthresh == 100.0
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels == ["articss", "report", "nominal", "optimum",
                      "unstable at 50 km/h (V_c below)", "stable up to 500 km/h"]
    curve = ax.get_lines()[0].get_ydata()
    assert np.isnan(curve[1]) and curve[3] == 310.0  # unstable at vmin: off the curve
    assert ax.get_lines()[4].get_ydata().tolist() == [50.0]
    assert ax.get_lines()[5].get_ydata().tolist() == [500.0]
    with pytest.raises(ValueError, match="search_range_kmh"):
        plotting.critical_speed_study_plot(x, v, "k (N/m)", stable_throughout=[True] * 4)


def test_critical_speed_study_plot_adds_curves_to_existing_axes():
    fig0, ax0 = plt.subplots()
    plotting.critical_speed_study_plot([1, 2, 3], [300, np.nan, 310], "k (N/m)", ax=ax0,
                                       label="10 cars")
    cplt = plotting.critical_speed_study_plot([1, 2, 3], [290, 295, 300], "k (N/m)", ax=ax0,
                                              label="5 cars", fmt="s--")
    ax = cplt.axes[0, 0]
    assert ax is ax0 and cplt.figure is fig0 and ax.get_ylabel() == "critical speed (km/h)"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["10 cars", "5 cars"]
    assert ax.get_lines()[1].get_linestyle() == "--"


@pytest.mark.parametrize("kind", ["wheelset", "truck"])
def test_kinematic_frequency_plot(baseline_params, kind):
    from articss.models.kinematics import kinematic_curves

    curves = kinematic_curves(baseline_params, kind=kind)
    cplt = _check(plotting.kinematic_frequency_plot(curves))
    ax = cplt.axes[0, 0]
    assert "(Hz)" in ax.get_ylabel()
    assert len(ax.get_lines()) == 5
    v, f = ax.get_lines()[1].get_data()  # conicity 0.025
    i = np.argmin(abs(v - 311))
    if kind == "wheelset":
        assert f[i] == pytest.approx(3.83 * v[i] / 311, rel=0.01)
    marked = curves.plot(reference=([311.0], [3.83]), marks={"V_c": 320.0}).axes[0, 0]
    assert [ln.get_label() for ln in marked.get_lines()[5:]] == ["report", "V_c"]
    drawn = [ln.get_ydata().tolist() for ln in marked.get_lines()[:5]]
    assert drawn == curves.frequencies_hz.tolist()


def test_kinematic_bad_kind(baseline_params):
    from articss.models.kinematics import kinematic_curves

    with pytest.raises(ValueError, match="kind must be"):
        kinematic_curves(baseline_params, kind="car")


def test_the_old_kinematic_figure_still_draws(baseline_params):
    import articss.plotting

    with pytest.warns(FutureWarning, match="kinematic_frequencies_figure"):
        old = articss.plotting.kinematic_frequencies
    cplt = _check(old(baseline_params, kind="truck"))
    assert len(cplt.axes[0, 0].get_lines()) == 5


# ---------------------------------------------------------------------------- ride
def test_dropout_response_computes_only_and_plot_draws(vertical3, same_figure):
    from articss.ride.dropouts import dropout_response

    plt.close("all")
    res = dropout_response(vertical3, V300, ["car2.z", "car2.pitch"], np.linspace(0.5, 12, 800))
    assert plt.get_fignums() == []  # nothing drawn while the result is built
    assert isinstance(res.exact, control.FrequencyResponseData)
    assert isinstance(res.pade, control.FrequencyResponseData)
    assert res.pade.frdata.shape == res.exact.frdata.shape
    # the Padé state space's response: equal to the exact one at low frequencies, where
    # order 6 per gap holds (it departs near the dropouts above ~5 Hz at 300 km/h)
    low = res.frequencies_hz <= 3.0
    np.testing.assert_allclose(res.pade.frdata[..., low], res.exact.frdata[..., low], rtol=1e-3)
    cplt = res.plot()
    assert isinstance(cplt, control.ControlPlot) and cplt.axes.shape == (4, 1)
    assert any(line.get_marker() == "v" for line in cplt.axes[0, 0].get_lines())
    assert same_figure(res.plot(), plotting.dropout_bode_plot(res))
    plt.close("all")
    with pytest.warns(FutureWarning, match="plot"):
        old = res.control_plot  # kept for one release: drawn on first access
    assert isinstance(old, control.ControlPlot) and res.control_plot is old
    with pytest.warns(FutureWarning, match="plot"):
        assert res.figure is old.figure
    nopade = dropout_response(vertical3, V300, "car2.z", np.linspace(0.5, 12, 200), pade=False)
    assert nopade.pade is None and len(nopade.plot().lines[0, 0]) == 1


def test_transfer_function_plot_several_speeds(vertical3):
    f = np.linspace(0.5, 5, 50)
    frds = [vertical3.frequency_response(v, frequencies_hz=f, outputs=["car1.z", "car2.z"])
            for v in (280 * KMH, 300 * KMH)]
    labels = ["car1.z, 280", "car2.z, 280", "car1.z, 300", "car2.z, 300"]
    cplt = _check(plotting.transfer_function_plot(frds, labels=labels, ylabel="|z/z_t| (m/m)",
                                                  title="T"))
    ax = cplt.axes[0, 0]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == labels
    assert ax.get_title() == "T" and ax.get_ylabel() == "|z/z_t| (m/m)"
    with pytest.raises(ValueError, match="labels"):
        plotting.transfer_function_plot(frds, labels=labels[:1])


def test_track_psd_plot():
    from articss.ride.track import track_spectrum

    sp = track_spectrum("seed6")
    f = np.geomspace(0.1, 50, 50)
    cplt = _check(plotting.track_psd_plot(sp, V300, f))
    assert cplt.axes[0, 0].get_ylabel() == "PSD (m²/Hz)"
    np.testing.assert_allclose(cplt.lines[0, 0][0].get_ydata(), sp.temporal_hz(f, V300))


def test_response_psd_plot_units_and_g(vertical3):
    from articss.ride.response import response_psd
    from articss.ride.track import track_spectrum

    f = np.linspace(0.5, 20, 100)
    res = response_psd(vertical3, V300, track_spectrum("seed6"), f, ["car1.z_acc"])
    g = 9.80665
    ax = _check(plotting.response_psd_plot(res, g=g)).axes[0, 0]
    assert ax.get_ylabel() == "PSD (g²/Hz)"
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), res.psd[0] / g ** 2)
    assert plotting.response_psd_plot(res).axes[0, 0].get_ylabel() == "PSD ((m/s²)²/Hz)"
    pitch = response_psd(vertical3, V300, track_spectrum("seed6"), f, ["car1.pitch_acc"])
    assert (plotting.response_psd_plot(pitch, g=g).axes[0, 0].get_ylabel()
            == "PSD ((rad/s²)²/Hz)")


def test_consist_rms_plot(vertical3):
    from articss.ride.response import consist_rms
    from articss.ride.track import track_spectrum

    sp = track_spectrum("seed6")
    rms = {s: consist_rms(vertical3, s * KMH, sp, n_points=501) for s in (280.0, 300.0)}
    cplt = _check(plotting.consist_rms_plot(rms, "joint", g=9.80665))
    ax = cplt.axes[0, 0]
    assert ax.get_ylabel() == "RMS joint acceleration (g)"
    assert [t.get_text() for t in ax.get_xticklabels()] == ["J1", "J2", "J3", "J4"]
    assert [ln.get_label() for ln in ax.get_lines()] == ["280 km/h", "300 km/h"]
    pitch = plotting.consist_rms_plot(rms, "pitch", g=9.80665).axes[0, 0]
    assert pitch.get_ylabel() == "RMS pitch acceleration (rad/s²)"
    with pytest.raises(ValueError, match="kind"):
        plotting.consist_rms_plot(rms, "roll")


def test_third_octave_plot_against_a_boundary(vertical3):
    from articss.ride.response import third_octave_response
    from articss.ride.track import track_spectrum
    from articss.ride.weighting import iso2631_reduced_comfort

    outs = ["car1.z_acc", "joint1.z_acc"]
    res = third_octave_response(vertical3, V300, track_spectrum("seed6"), outs, n_points=2001)
    iso = iso2631_reduced_comfort(res.bands.nominal, "vertical", 1.0, out_of_range="nan")
    cplt = _check(plotting.third_octave_plot(res, outs, boundary=iso, boundary_label="ISO",
                                             g=9.80665))
    ax = cplt.axes[0, 0]
    assert ax.get_ylabel() == "RMS acceleration (g)"
    assert [ln.get_label() for ln in ax.get_lines()] == outs + ["ISO"]


def test_discrete_response_plot(vertical3):
    from articss.ride.response import discrete_response
    from articss.ride.track import DiscreteIrregularity

    t = np.arange(0.0, 2.0, 0.01)
    trs = [discrete_response(vertical3, V300, DiscreteIrregularity(k, 0.01, 10.0, start=5.0), t,
                             ["car1.z", "joint4.z"]) for k in ("cosine-bump", "sine-section")]
    cplt = _check(plotting.discrete_response_plot(trs, ["a", "b"]), rows=slice(-1, None))
    assert cplt.axes.shape == (2, 1)
    assert all(a.get_ylabel() == "displacement (mm)" for a in cplt.axes[:, 0])
    assert cplt.axes[-1, 0].get_xlabel() == "time (s)"
    np.testing.assert_allclose(cplt.lines[0, 0][1].get_ydata(), trs[0]["joint4.z"] * 1e3)


# ---------------------------------------------------------------------------- curving
def test_curving_plots_are_the_result_plots(lateral3, consist3, same_figure):
    from articss.curving.studies import curving_sweep

    res = articss.curve(lateral3, 8000.0, cant_deficiency_m=0.05)
    cplt = _check(plotting.curving_plot(res), rows=slice(-1, None))
    assert cplt.axes.shape == (3, 1) and "(mm)" in cplt.axes[0, 0].get_ylabel()
    assert same_figure(res.plot(), plotting.curving_plot(res))
    sw = curving_sweep(consist3, [4000.0, 8000.0], [0.0, 0.05])
    cs = _check(plotting.curving_sweep_plot(sw), rows=slice(-1, None))
    assert cs.axes.shape == (2, 2)
    assert same_figure(sw.plot(title="T"), plotting.curving_sweep_plot(sw, title="T"))


# ---------------------------------------------------------------------------- studies
def _tradeoff():
    from articss.studies.tradeoff import Tradeoff, pareto_front

    x0, x1 = np.array([1.0, 2.0, 3.0]), np.array([10.0, 20.0])
    hi = np.array([[300.0, 310.0], [320.0, 305.0], [330.0, 340.0]])
    lo = np.array([[0.5, 0.4], [0.6, 0.9], [0.8, np.nan]])
    valid = np.array([[True, True], [True, True], [False, True]])
    return Tradeoff(("a", "b"), ("N/m", "N s/m"), (x0, x1), ("vc", "rms"), ("stability", "ride"),
                    {"vc": hi, "rms": lo}, valid, pareto_front(hi, lo, valid),
                    {"a": 2.0, "b": 10.0, "vc": 320.0, "rms": 0.6},
                    {"vc": ("critical speed (km/h)", 1.0), "rms": ("RMS (mm/s²)", 1e3)}, "T")


def test_tradeoff_plot_is_the_tradeoff_plot(same_figure):
    tr = _tradeoff()
    cplt = _check(plotting.tradeoff_plot(tr))
    ax = cplt.axes[0, 0]
    assert ax.get_xlabel() == "RMS (mm/s²)" and ax.get_title() == "T"
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert [lab for lab in labels if lab.startswith("b =")] == ["b = 10 N s/m", "b = 20 N s/m"]
    front = ax.get_lines()[labels.index(f"Pareto front ({len(tr.pareto)} of 6)")]
    np.testing.assert_allclose(front.get_xdata(), [1e3 * tr.data["rms"][ij] for ij in tr.pareto])
    # the invalid point with a value is crossed
    crossed = [ln for ln in ax.get_lines() if ln.get_marker() == "x"]
    assert len(crossed) == 1 and crossed[0].get_xdata().tolist() == [800.0]
    assert same_figure(tr.plot(title="U"), plotting.tradeoff_plot(tr, title="U"))


# ---------------------------------------------------------------------------- structure
def test_no_figure_leak():
    plt.close("all")
    articss.modes(articss.lateral_model(articss.articulated(1)), 50.0)[0].plot()
    assert len(plt.get_fignums()) == 1


# contact sits below plotting in the layer order, so its results cannot call plotting
# functions; its figures (returning matplotlib figure and axes) are the one known exception.
_KNOWN_DRAWING = {"contact/figures.py"}


def test_drawing_lives_in_plotting_only():
    """Outside articss.plotting nothing makes axes or draws on them: the result modules and
    the report call the plotting functions (the report only saves the figures)."""
    draw = re.compile(r"\bplt\.|\bax\.(plot|semilogy|loglog|semilogx|bar|barh|axvline|"
                      r"axhline|set_xlabel|set_ylabel|legend|grid)\(|\.subplots\(")
    offenders = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel.startswith("plotting/") or rel in _KNOWN_DRAWING:
            continue
        for k, line in enumerate(path.read_text().splitlines(), 1):
            if draw.search(line) and not (rel == "report/runner.py" and "plt.close" in line):
                offenders.append(f"{rel}:{k}: {line.strip()}")
    assert offenders == []


OLD_NAMES = [
    ("articss.plotting", "mode_shape", "mode_shape_plot"),
    ("articss.plotting", "critical_speed_study", "critical_speed_study_plot"),
    ("articss.plotting", "plot_vertical_mode", "vertical_mode_plot"),
    ("articss.plotting", "plot_transfer_functions", "transfer_function_plot"),
    ("articss.plotting.lateral", "mode_shape", "mode_shape_plot"),
    ("articss.plotting.lateral", "critical_speed_study", "critical_speed_study_plot"),
    ("articss.plotting.vertical", "plot_vertical_mode", "vertical_mode_plot"),
    ("articss.plotting.vertical", "plot_transfer_functions", "transfer_function_plot"),
    ("articss.stability", "plot_tornado", "tornado_plot"),
    ("articss.stability.sensitivity", "plot_tornado", "tornado_plot"),
    ("articss.studies", "plot_arrangements", "arrangement_plot"),
    ("articss.studies", "plot_coupler_sweep", "coupler_sweep_plot"),
    ("articss.studies.arrangement", "plot_arrangements", "arrangement_plot"),
    ("articss.studies.arrangement", "plot_coupler_sweep", "coupler_sweep_plot"),
]


@pytest.mark.parametrize("module, old, new", OLD_NAMES, ids=[f"{m}.{o}" for m, o, _ in OLD_NAMES])
def test_old_plot_names_warn_and_are_the_new_functions(module, old, new):
    import importlib

    mod = importlib.import_module(module)
    with pytest.warns(FutureWarning, match=f"articss.plotting.[a-z]+.{new}"):
        fn = getattr(mod, old)
    assert fn is getattr(plotting, new)
