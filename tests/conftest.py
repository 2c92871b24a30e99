"""Shared fixtures: the baseline consist and its lateral model are built once per session."""

import io

import matplotlib
import pytest

matplotlib.use("Agg")

import articss  # noqa: E402


def svg_of(cplt) -> str:
    """The figure of a ``control.ControlPlot`` as SVG text (no date, fixed ids), then closed:
    two figures drawn alike give the same text."""
    import matplotlib.pyplot as plt

    buf = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": "articss-test", "svg.fonttype": "none"}):
        cplt.figure.savefig(buf, format="svg", metadata={"Date": None})
    plt.close(cplt.figure)
    return buf.getvalue()


@pytest.fixture
def same_figure():
    """``same_figure(a, b)``: the two ``ControlPlot``s draw the same figure (SVG text)."""
    return lambda a, b: svg_of(a) == svg_of(b)


@pytest.fixture(scope="session")
def baseline_params():
    return articss.load_parameters()


@pytest.fixture(scope="session")
def baseline_consist(baseline_params):
    return articss.articulated(10, params=baseline_params)


@pytest.fixture(scope="session")
def baseline_lateral(baseline_consist):
    return articss.lateral_model(baseline_consist)


@pytest.fixture(scope="session")
def baseline_critical(baseline_lateral):
    return articss.critical_speed(baseline_lateral)


@pytest.fixture(scope="session")
def consist3():
    """A 3-car Model II consist (fast tests)."""
    return articss.articulated(3)


@pytest.fixture(scope="session")
def lateral3(consist3):
    return articss.lateral_model(consist3)


@pytest.fixture(scope="session")
def vertical3(consist3):
    return articss.vertical_model(consist3)
