"""Progress of long model builds and of the tracked critical speed (issue 11, item 6)."""

from __future__ import annotations

import numpy as np

from articss.consist import articulated
from articss.models.lateral import lateral_model
from articss.stability.search import critical_speed


def _check(seen):
    assert len(seen) >= 5
    assert all(0.0 <= f <= 1.0 for f in seen)
    assert seen == sorted(seen)  # never goes backwards
    assert seen[-1] == 1.0


def test_build_reports_progress_and_builds_the_same_model():
    consist = articulated(40)
    seen: list[float] = []
    model = lateral_model(consist, progress=seen.append)
    _check(seen)
    plain = lateral_model(consist)
    for key in ("M", "K0", "C0", "C1", "C2"):
        a, b = model.sparse_matrices()[key], plain.sparse_matrices()[key]
        assert (a != b).nnz == 0
    assert model.output_names == plain.output_names


def test_named_outputs_are_made_on_first_use_and_equal_the_eager_ones():
    consist = articulated(3)
    eager = lateral_model(consist, progress=lambda f: None)  # a progress build makes them
    assert not eager._outputs_pending
    lazy = lateral_model(consist)
    assert lazy._outputs_pending  # a stability search never reads them
    critical_speed(lazy, vmin_kmh=200.0, vmax_kmh=400.0, first_crossing_only=True)
    assert lazy._outputs_pending
    assert lazy.output_names == eager.output_names  # made now
    assert not lazy._outputs_pending
    name = "car2_floor_y_acc"
    a = eager.frequency_response(300 / 3.6, frequencies_hz=[0.5, 2.0], outputs=[name])
    b = lazy.frequency_response(300 / 3.6, frequencies_hz=[0.5, 2.0], outputs=[name])
    assert np.array_equal(a.frdata, b.frdata)


def test_tracked_critical_speed_reports_progress():
    model = lateral_model(articulated(60))
    seen: list[float] = []
    res = critical_speed(model, method="track", progress=seen.append)
    assert res.method == "track"
    _check(seen)
    assert np.isfinite(res.speed_kmh)
