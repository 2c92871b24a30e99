"""Fixtures shared by the contact tests."""

import math

import numpy as np
import pytest

from articss.contact import Profile


@pytest.fixture(scope="session")
def knife_rail():
    """A rail with a 1 mm crown radius and 64-degree sides: contact stays on the crown."""
    a = np.linspace(-0.9, 0.9, 91)
    cap = np.sqrt(1 - a ** 2) - 1
    s = 0.9 / math.sqrt(1 - 0.81)
    side = np.linspace(0.9 + 0.2, 0.9 + 20 / s, 60)
    zs = cap[-1] - s * (side - 0.9)
    y = np.r_[-side[::-1], a, side]
    z = np.r_[zs[::-1], cap, zs]
    return Profile(y, z, "rail", "knife")
