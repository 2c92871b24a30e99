"""Fixtures of the command-line tests."""

import pytest


@pytest.fixture
def tty(monkeypatch):
    """Progress drawn on the captured stderr, as on a terminal (ARTICSS_PROGRESS=1)."""
    monkeypatch.setenv("ARTICSS_PROGRESS", "1")
