"""One km/h-slip check behind every export (issue 25, item 3): ``checks.check_speed``."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import articss
from articss.checks import KMH, SpeedUnitWarning, intended_speeds, warn_if_ms_as_kmh
from articss.design import lateral_ride_rms
from articss.ride.response import h2_rms, response_psd
from articss.ride.track import track_spectrum


@pytest.fixture(scope="module")
def lat():
    return articss.lateral_model(articss.articulated(3))


@pytest.fixture(scope="module")
def vert():
    return articss.vertical_model(articss.articulated(3))


def _exports(lat, vert):
    spec = track_spectrum("erri-low", "vertical")
    return {
        "state_space": lambda V: lat.state_space(V),
        "state_space(delay='pade')": lambda V: lat.state_space(V, delay="pade"),
        "state_space(delay='none')": lambda V: lat.state_space(V, delay="none"),
        "descriptor": lambda V: lat.descriptor(V),
        "frequency_response": lambda V: lat.frequency_response(V, omega=[1.0]),
        "matrices": lambda V: lat.matrices(V),
        "damping": lambda V: lat.damping(V),
        "state_matrix": lambda V: lat.state_matrix(V),
        "vertical state_space": lambda V: vert.state_space(V, delay="pade"),
        "vertical frequency_response": lambda V: vert.frequency_response(
            V, frequencies_hz=[1.0]),
        "vertical descriptor": lambda V: vert.descriptor(V),
        "response_psd": lambda V: response_psd(vert, V, spec, [0.5, 1.0], ["car1.z_acc"]),
        "h2_rms": lambda V: h2_rms(vert, V, spec, ["car1.z_acc"]),
        "lateral_ride_rms": lambda V: lateral_ride_rms(lat, V),
    }


@pytest.mark.parametrize("name", list(_exports(None, None)))
def test_every_export_warns_once_for_300_m_per_s(lat, vert, name):
    fn = _exports(lat, vert)[name]
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            fn(300.0)
        except Exception:  # noqa: BLE001 - an unstable plant may refuse; the warning came first
            pass
    hits = [w for w in rec if issubclass(w.category, SpeedUnitWarning)]
    assert len(hits) == 1, [str(w.message) for w in hits]
    assert "1080 km/h" in str(hits[0].message)
    assert hits[0].filename == __file__  # at the user's line, not inside articss
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpeedUnitWarning)
        fn(250 * KMH)


def test_search_in_kmh_beyond_the_record_is_quiet(lat):
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpeedUnitWarning)
        articss.critical_speed(lambda V: lat.state_space(V), 500, 800, method="scan",
                               step_kmh=100)
        with intended_speeds():
            lat.state_space(800 * KMH)
    with pytest.warns(SpeedUnitWarning):
        lat.state_space(800 * KMH)  # outside the context again


def test_kmh_argument_given_in_m_per_s_warns(lat):
    with pytest.warns(SpeedUnitWarning, match=r"100 / 3.6.*600 / 3.6"):
        articss.critical_speed(lat, vmin_kmh=100 / 3.6, vmax_kmh=600 / 3.6, method="scan",
                               step_kmh=20)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpeedUnitWarning)
        warn_if_ms_as_kmh((27.8, 166.0, 20.0, 600.0, 83.3), "x")  # typed values: quiet
        warn_if_ms_as_kmh(np.array([50.0, 300.0]), "x")
