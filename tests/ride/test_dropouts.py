"""Units in names (issue 25, item 3): dropout_frequencies(f_max_hz=), the old f_max= warns."""

from __future__ import annotations

import warnings

import pytest

import articss
from articss.ride.dropouts import dropout_frequencies


def test_f_max_says_its_unit():
    c = articss.articulated(3)
    V = 300 / 3.6
    ref = dropout_frequencies(c, V, f_max_hz=20.0)
    assert all(f <= 20.0 for car in ref.values() for f in car["bounce_hz"] + car["pitch_hz"])
    assert dropout_frequencies(c, V, 6, 20.0) == ref  # positional: the same place
    with pytest.warns(FutureWarning, match="f_max_hz"):
        assert dropout_frequencies(c, V, f_max=20.0) == ref
    with pytest.raises(TypeError, match="both"):
        dropout_frequencies(c, V, f_max=20.0, f_max_hz=30.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        dropout_frequencies(c, V)
