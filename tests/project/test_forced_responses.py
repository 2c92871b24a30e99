"""No forced response of an unstable plant (issue 25 item 1).

Every public function of :mod:`articss.ride` and :mod:`articss.design` is listed here as a
forced response (called above the critical speed: it must refuse with UnstablePlantError, or
flag the point), a transfer function (it must warn and mark), or not a forced response (with
the reason). A new public function fails :func:`test_every_public_function_is_classified`
until it joins a list, python-control's kwargs-test style.
"""

import inspect
import warnings

import numpy as np
import pytest

import articss
import articss.design as design
import articss.ride as ride
from articss.checks import KMH
from articss.models.frequency import UnstablePlantWarning
from articss.ride.track import DiscreteIrregularity, track_spectrum
from articss.stability import UnstablePlantError

V = 400 * KMH  # the 3-car consist's critical speed is 329.1 km/h
OUT = ["car1.floor_y_acc"]
ALIGN = track_spectrum("erri-low", "alignment")
SIG = "track_alignment"


@pytest.fixture(scope="module")
def crit3(lateral3):
    return articss.critical_speed(lateral3).speed_kmh


# name -> call(lateral3, vertical3, consist3): must raise UnstablePlantError at V
REFUSES = {
    "response_psd": lambda lat, vm, c: ride.response_psd(lat, V, ALIGN, np.linspace(0, 5, 11),
                                                         OUT, SIG),
    "rms": lambda lat, vm, c: ride.rms(lat, V, ALIGN, OUT, signal=SIG),
    "consist_rms": lambda lat, vm, c: ride.consist_rms(lat, V, ALIGN),
    "third_octave_response": lambda lat, vm, c: ride.third_octave_response(
        lat, V, ALIGN, OUT, signal=SIG),
    "h2_rms": lambda lat, vm, c: ride.h2_rms(lat, V, ALIGN, OUT, weighting="Wd", signal=SIG),
    "discrete_response": lambda lat, vm, c: ride.discrete_response(
        lat, V, DiscreteIrregularity("cosine-bump", 0.001, 10.0), np.linspace(0, 1, 51), OUT, SIG),
    "random_response": lambda lat, vm, c: ride.random_response(lat, V, ALIGN, 2.0, 1,
                                                               outputs=OUT, signal=SIG),
    "mean_comfort": lambda lat, vm, c: ride.mean_comfort(lat, vm, V, duration=5.0),
    "ride_plant": lambda lat, vm, c: ride.ride_plant(lat, V, ALIGN, OUT, signal=SIG),
    "lateral_ride_plant": lambda lat, vm, c: design.lateral_ride_plant(lat, V),
    "lateral_ride_rms": lambda lat, vm, c: design.lateral_ride_rms(lat, V),
    "ride_system": lambda lat, vm, c: design.ride_system(lat, V, ALIGN, OUT, "Wd"),
    "ride_h2": lambda lat, vm, c: design.ride_h2(lat, V, ALIGN, OUT, "Wd"),
    "passive_suspension": lambda lat, vm, c: design.passive_suspension(lat, V, ALIGN, OUT,
                                                                       "Wd"),
}

# name -> why it returns a flagged result instead of refusing (checked below)
FLAGS = {
    "lateral_ride_tradeoff": "a grid point above its critical speed has rms = nan",
    "h2_yaw_control": "the passive reference above its critical speed is nan; the closed "
                      "loop is checked by its poles (DesignError)",
    "compare_yaw_controllers": "the passive row above its critical speed is nan",
    "nonlinear_designs": "a linearised loop unstable at the ride speed has ride_linear_rms = "
                         "nan (None in JSON; tests/design/test_nonlinear_plant.py); the "
                         "nonlinear runs end with their events",
}

# name -> a transfer function: computed for an unstable model, with a warning and a mark
WARNS = {
    "detected_dropouts": lambda lat: ride.detected_dropouts(lat, V, OUT[0], 0.5, 5.0, 200,
                                                            refine=False),
    "dropout_response": lambda lat: ride.dropout_response(lat, V, OUT, np.linspace(0.5, 5, 50),
                                                          pade=False),
}

# name -> why it is not a forced response of a model at a speed
NOT_FORCED = {
    # ride: spectra, weightings, signal processing, track helpers, analytic dropouts
    **dict.fromkeys(
        ["track_spectrum", "random_profile", "rms_from_psd", "psd_from_transfer",
         "third_octave_bands", "third_octave_rms", "weighting_magnitude",
         "weighting_response", "iso_weighting", "iso_weighting_tf", "weighted_rms",
         "iso2631_reduced_comfort", "sperling", "weighted_time_history", "window_rms",
         "window_rms_percentile", "gaussian_window_rms", "mean_comfort_index",
         "comfort_rating", "sperling_rating", "lateral_spectra", "find_dropouts",
         "dropout_frequencies"], "no model: arrays, spectra or formulas"),
    **dict.fromkeys(["track_drives", "model_track", "track_signal", "shaping_prefilter",
                     "weighting_blocks"], "builds inputs or filters, no response"),
    **dict.fromkeys(["output_variances", "h2_norm"],
                    "a system, not a model over speed: refuses a pole on or right of the "
                    "axis itself (NormError, tested below)"),
    # design: stability designs and helpers
    **dict.fromkeys(["optimal_yaw_damping", "yaw_damping_sweep", "lqr_yaw_control",
                     "closed_loop", "default_lqr_weights", "sy_end_ratio"],
                    "critical speeds or gains only, no forced response"),
    "actuated_plant": "a generalised plant for a controller design (forces=True): may be "
                      "open-loop unstable; its closed loops are checked where evaluated",
    **dict.fromkeys(["optimal_secondary_damping", "skyhook_suspension", "h2_suspension"],
                    "vertical consists only (positive M, C, K: no unstable plant exists); "
                    "their ride plants go through ride_plant, closed loops through their "
                    "poles (DesignError)"),
}


def _public_functions():
    out = set()
    for mod in (ride, design):
        for name in mod.__all__:
            if inspect.isfunction(getattr(mod, name)):
                out.add(name)
    return out


def test_every_public_function_is_classified():
    known = set(REFUSES) | set(FLAGS) | set(WARNS) | set(NOT_FORCED)
    missing = _public_functions() - known
    assert not missing, (f"classify {sorted(missing)}: a forced response (REFUSES/FLAGS), a "
                         "transfer function (WARNS) or not a forced response (NOT_FORCED)")
    assert not known - _public_functions(), "stale names in the lists"
    assert not set(REFUSES) & set(NOT_FORCED)


@pytest.mark.parametrize("name", sorted(REFUSES))
def test_forced_response_above_the_critical_speed_refuses(name, lateral3, vertical3,
                                                          consist3, crit3):
    with pytest.raises(UnstablePlantError) as info:
        REFUSES[name](lateral3, vertical3, consist3)
    msg = str(info.value)
    assert "unstable at 400 km/h" in msg and f"critical speed {crit3:.1f} km/h" in msg
    assert " Hz" in msg


def test_forced_responses_below_the_critical_speed_carry_the_margin(lateral3):
    v = 320 * KMH
    with pytest.warns(articss.stability.LowDampingWarning):
        psd = ride.response_psd(lateral3, v, ALIGN, np.linspace(0, 5, 11), OUT, SIG)
    assert psd.stability.speed_kmh == pytest.approx(320.0)
    assert psd.stability.low_damping and psd.stability.largest_element == "truck1.y"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", articss.stability.LowDampingWarning)
        tr = ride.random_response(lateral3, v, ALIGN, 2.0, 1, outputs=OUT, signal=SIG)
        tr2 = ride.discrete_response(lateral3, v, DiscreteIrregularity("cosine-bump", 0.001, 10.0),
                                     np.linspace(0, 1, 51), OUT, SIG)
        h2 = design.ride_h2(lateral3, v, ALIGN, OUT, "Wd")
    assert tr.stability is psd.stability and tr2.stability is psd.stability
    assert h2.stability is psd.stability
    with pytest.warns(articss.stability.LowDampingWarning, match="h2_rms"):
        ride.h2_rms(lateral3, v, ALIGN, OUT, weighting="Wd", signal=SIG)


def test_ride_plant_for_a_design_may_be_unstable(lateral3):
    sys = ride.ride_plant(lateral3, V, ALIGN, OUT, signal=SIG, forces=True,
                          measurements=["truck1.yaw_vel"])
    assert np.linalg.eigvals(np.asarray(sys.A)).real.max() > 0


def test_tradeoff_flags_points_above_their_critical_speed(consist3):
    tr = design.lateral_ride_tradeoff(consist3, [6e4, 2.4e5], [7.845e4], speed=V, n_jobs=1)
    above = tr.critical_kmh <= 400.0
    assert above.any()
    assert np.all(np.isnan(tr.rms[above])) and np.all(tr.damping_ratio[above] < 0)
    assert np.isnan(tr.nominal["rms"]) and tr.nominal["damping_ratio"] < 0
    assert all(r is None for row in np.asarray(tr.to_dict()["rms"], dtype=object)[above]
               for r in np.atleast_1d(row))


@pytest.mark.slow
def test_yaw_control_flags_the_unstable_passive_reference(lateral3):
    h2 = design.h2_yaw_control(lateral3, V, evaluate_speed=False)
    assert all(np.isnan(x) for x in h2.passive_rms.values())
    assert np.isfinite(h2.max_rms)  # the H2 loop is stable at 400 km/h: a number
    cmp = design.compare_yaw_controllers(lateral3, V, vmax_kmh=500.0, step_kmh=25.0)
    passive = cmp.row("passive")
    assert np.isnan(passive.max_rms) and passive.damping_ratio < 0
    assert passive.critical_kmh == pytest.approx(329.1, abs=0.1)


@pytest.mark.parametrize("name", sorted(WARNS))
def test_transfer_functions_of_an_unstable_model_warn_and_mark(name, lateral3):
    with pytest.warns(UnstablePlantWarning, match="unstable"):
        res = WARNS[name](lateral3)
    if name == "dropout_response":
        assert res.stable is False


def test_frequency_response_of_an_unstable_model_warns_and_marks(lateral3):
    f = np.linspace(0.5, 5.0, 20)
    for method in ("modal", "direct", "banded"):
        with pytest.warns(UnstablePlantWarning, match="transfer function"):
            frd = lateral3.frequency_response(V, frequencies_hz=f, method=method)
        assert frd.stable is False and frd.spectral_abscissa > 0
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnstablePlantWarning)
        ok = lateral3.frequency_response(300 * KMH, frequencies_hz=f)
    assert ok.stable is True and ok.spectral_abscissa < 0
    fam = articss.speed_family(lambda v: lateral3.state_space(v))
    with pytest.warns(UnstablePlantWarning):
        frd = fam.frequency_response(V, frequencies_hz=f)
    assert frd.stable is False


def test_system_norms_refuse_unstable_systems():
    import control

    for fn in (ride.output_variances, ride.h2_norm):
        with pytest.raises(ride.NormError, match="unstable"):
            fn(control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]]))
