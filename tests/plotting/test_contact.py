"""Contact figures (articss.plotting.contact): they draw, return a control.ControlPlot, and
label every axis with its unit; the results' .plot() is the plotting function."""

import control
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from articss.contact import (  # noqa: E402
    contact_geometry,
    en15302_case,
    equivalent_conicity,
    standard_profile,
)
from articss.plotting import conicity_plot, contact_table_plot  # noqa: E402


@pytest.fixture(scope="module")
def table():
    return contact_geometry(standard_profile("S1002"), standard_profile("60E1"), y_max_mm=8.0)


def test_contact_table_plot(table):
    cplt = table.plot()
    assert isinstance(cplt, control.ControlPlot)
    axes = cplt.axes.ravel()
    assert len(axes) == 2
    for ax in axes:
        assert "(mm)" in ax.get_xlabel() and "(mm)" in ax.get_ylabel()
    assert len(axes[0].lines) >= 1 + 2 * 3          # rail, then a wheel and its point per y
    plt.close(cplt.figure)


def test_conicity_plot_with_reference():
    c = en15302_case("E1")
    r = equivalent_conicity((c.y_mm, c.delta_r_mm), np.linspace(1, 6, 20))
    cplt = r.plot(reference=c)
    ax = cplt.axes[0, 0]
    assert "(mm)" in ax.get_xlabel() and "tan(gamma_e)" in ax.get_ylabel()
    assert len(ax.collections) == 1                  # the tolerance band
    plt.close(cplt.figure)


def test_plot_into_given_axes_and_method_is_function(table):
    fig, axes = plt.subplots(1, 2)
    cplt = table.plot(y_show_mm=[0.0, 2.0], ax=axes)
    assert cplt.figure is fig and cplt.axes.ravel()[0] is axes[0]
    other = contact_table_plot(table, y_show_mm=[0.0, 2.0])
    assert [len(a.lines) for a in other.axes.ravel()] == [len(a.lines) for a in axes]
    fig2, ax2 = plt.subplots()
    r = equivalent_conicity(table, np.linspace(1, 4, 5))
    assert conicity_plot(r, ax=ax2).axes[0, 0] is ax2
    plt.close("all")
