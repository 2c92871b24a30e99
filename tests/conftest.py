"""Shared fixtures: the baseline consist and its lateral model are built once per session."""

import matplotlib
import pytest

matplotlib.use("Agg")

import articss  # noqa: E402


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
