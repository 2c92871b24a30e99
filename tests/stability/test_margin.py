"""The one stability check of every forced response: require_stable and its margin."""

import json
import warnings

import numpy as np
import pytest

import articss
from articss.checks import KMH
from articss.stability import (
    LOW_DAMPING,
    LowDampingWarning,
    StabilityMargin,
    UnstablePlantError,
    require_stable,
    stability_margin,
)


def test_margin_matches_the_modes(lateral3):
    m = stability_margin(lateral3, 300 * KMH)
    ld = articss.modes(lateral3, 300 * KMH).least_damped
    assert isinstance(m, StabilityMargin) and m.stable
    assert m.damping_ratio == pytest.approx(ld.damping_ratio)
    assert m.frequency_hz == pytest.approx(ld.frequency_hz)
    assert m.largest_element == ld.largest_element
    lam = np.linalg.eigvals(lateral3.state_matrix(300 * KMH))
    assert m.spectral_abscissa == pytest.approx(lam.real.max(), abs=1e-9)
    assert m.speed_kmh == pytest.approx(300.0)


def test_unstable_plant_is_refused_naming_the_critical_speed(lateral3):
    crit = articss.critical_speed(lateral3)
    with pytest.raises(UnstablePlantError) as info:
        require_stable(lateral3, 400 * KMH, "my response")
    err = info.value
    assert isinstance(err, ValueError)
    msg = str(err)
    assert msg.startswith("my response: the model is unstable at 400 km/h")
    assert f"critical speed {crit.speed_kmh:.1f} km/h" in msg
    assert f"{err.margin.frequency_hz:.3g} Hz" in msg and "\n" not in msg
    assert err.critical_kmh == pytest.approx(crit.speed_kmh, abs=0.05)
    assert err.speed_kmh == pytest.approx(400.0)
    assert not err.margin.stable and err.margin.damping_ratio < 0


def test_low_damping_warns_and_notes(lateral3):
    with pytest.warns(LowDampingWarning, match="zeta = 0.00457"):
        m = require_stable(lateral3, 320 * KMH, "x")
    assert m.low_damping and m.damping_ratio < LOW_DAMPING
    assert "below 0.05" in m.note and "truck1.y" in m.note
    d = m.to_dict()
    assert d["low_damping"] is True and d["note"] == m.note
    json.dumps(d)
    # a higher margin asked of the same mode: no warning, no note
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hi = require_stable(lateral3, 320 * KMH, "x", threshold=0.001)
    assert not hi.low_damping and hi.note == ""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        require_stable(lateral3, 320 * KMH, "x", warn=False)


def test_speed_independent_model(vertical3):
    m = require_stable(vertical3, 300 * KMH)
    assert m.speed is None and m.stable and not m.low_damping
    assert stability_margin(vertical3) is m  # one modal table per model and speed (cached)


def test_margin_is_cached_per_model_and_speed(lateral3, monkeypatch):
    from articss.stability import margin as mod

    first = stability_margin(lateral3, 287 * KMH)
    calls = []
    monkeypatch.setattr("articss.stability.modal.modes",
                        lambda *a, **k: calls.append(a) or pytest.fail("not cached"))
    assert stability_margin(lateral3, 287 * KMH) is first
    assert not calls
    assert mod._CACHE.get(lateral3)  # weak: the model can still be collected
