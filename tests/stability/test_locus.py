"""SpeedLocus as python-control's PoleZeroData; plots that keyword-forward and share axes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import control as ct  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import articss  # noqa: E402
from articss.models import feedback as closedloop  # noqa: E402
from articss.stability import locus  # noqa: E402

KMH = 1 / 3.6
SPEEDS = np.linspace(250, 400, 31) * KMH


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(3))


@pytest.fixture(scope="module")
def loci(lat):
    yaw = lat.state_space(80.0, outputs=[f"truck{k}.yaw_vel" for k in range(1, 5)])
    damped = closedloop.closed_loop(lat, 2e5 * np.asarray(yaw.C))
    return (locus.speed_locus(lat, SPEEDS, name="passive"),
            locus.speed_locus(damped, SPEEDS, name="yaw feedback"))


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_speed_locus_is_pole_zero_data(loci):
    sl = loci[0]
    assert isinstance(sl, ct.PoleZeroData)
    np.testing.assert_array_equal(sl.gains, sl.speeds)
    np.testing.assert_array_equal(sl.loci, sl.eigenvalues)
    np.testing.assert_array_equal(sl.poles, sl.eigenvalues[0])
    assert sl.zeros.size == 0 and sl.sysname == "passive" and sl.dt is None


def test_python_control_plots_a_speed_locus(loci):
    sl = loci[0]
    cplt = ct.pole_zero_plot(sl)
    assert isinstance(cplt, ct.ControlPlot)
    lines = cplt.lines[0, 2]
    assert len(lines) == sl.eigenvalues.shape[1]  # every branch, as tracked (not re-sorted)
    for j in (0, 7, len(lines) - 1):
        np.testing.assert_array_equal(lines[j].get_xdata(), sl.eigenvalues[:, j].real)
        np.testing.assert_array_equal(lines[j].get_ydata(), sl.eigenvalues[:, j].imag)
    plt.close("all")
    assert ct.pole_zero_plot(list(loci)).lines.shape[0] == 2
    plt.close("all")
    assert isinstance(ct.root_locus_plot(sl), ct.ControlPlot)


def test_pole_zero_data_round_trip_is_lossless(loci):
    sl = loci[0]
    pzd = sl.to_pole_zero_data()
    assert type(pzd) is ct.PoleZeroData
    np.testing.assert_array_equal(pzd.gains, sl.speeds)
    np.testing.assert_array_equal(pzd.loci, sl.eigenvalues)
    back = locus.SpeedLocus.from_pole_zero_data(pzd)
    np.testing.assert_array_equal(back.speeds, sl.speeds)
    np.testing.assert_array_equal(back.eigenvalues, sl.eigenvalues)
    assert back.crossings == sl.crossings and back.name == sl.name
    assert back.critical is not None
    with pytest.raises(ValueError, match="increasing speeds"):
        locus.SpeedLocus.from_pole_zero_data(ct.PoleZeroData(sl.poles, [], gains=sl.speeds[::-1],
                                                             loci=sl.eigenvalues))


def test_plot_forwards_python_control_keywords(loci):
    sl = loci[0]
    cplt = sl.plot(k=4, color="C3", marker_size=11, label="mine", legend_loc="lower right",
                   title="T")
    branches = cplt.lines[0, 2]
    assert len(branches) == 4
    assert all(matplotlib.colors.same_color(b.get_color(), "C3") for b in branches)
    assert cplt.lines[0, 0][0].get_markersize() == 11
    texts = [t.get_text() for t in cplt.legend.get_texts()]
    assert texts[0] == "mine" and cplt.legend._loc == 4  # "lower right"
    assert cplt.axes[0, 0].get_title() == "T"
    assert sl.plot(legend_loc=False).axes[0, 0].get_legend() is None
    grid = sl.plot(grid=True)  # python-control's own s-plane grid axes
    assert isinstance(grid, ct.ControlPlot)


def test_two_loci_share_axes_and_legend(loci):
    a, b = loci
    _, ax = plt.subplots()
    a.plot(ax=ax)
    cplt = b.plot(ax=ax)
    texts = [t.get_text() for t in cplt.legend.get_texts()]
    assert any(t.startswith("passive:") for t in texts)
    assert any(t.startswith("yaw feedback:") for t in texts)
    assert len(texts) == 4  # branches + critical marker of each
    assert len(ax.get_legend_handles_labels()[0]) == 4
    # the limits hold both loci's drawn branches
    lo, hi = ax.get_xlim()
    for sl in loci:
        drawn = sl.eigenvalues[:, list(sl.least_damped(8).branches)]
        assert lo <= drawn.real.min() and drawn.real.max() <= hi
    # the branch colours differ (python-control's colour cycle continues)
    first = [ln for ln in ax.get_lines() if ln.get_label() == texts[0]][0]
    second = [ln for ln in ax.get_lines() if ln.get_label() == texts[2]][0]
    assert not matplotlib.colors.same_color(first.get_color(), second.get_color())


def test_damping_plots_and_mode_plots_are_control_plots(loci, lat):
    a, b = loci
    fig, axes = plt.subplots(2, 1)
    a.plot_damping(k=1, axes=axes)
    cplt = b.plot_damping(k=1, axes=axes)
    assert isinstance(cplt, ct.ControlPlot) and cplt.axes.shape == (2, 1)
    texts = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert texts[0].startswith("passive") and texts[1].startswith("yaw feedback")
    mode = articss.modes(lat, 300 * KMH)[0]
    assert isinstance(mode.plot(model=lat), ct.ControlPlot)
    assert isinstance(articss.modes(lat, 300 * KMH).plot(0, model=lat), ct.ControlPlot)
    vm = articss.vertical_model(articss.articulated(3))
    assert isinstance(articss.modes(vm).plot(0, model=vm), ct.ControlPlot)
