"""Forced response and ride: track geometry, responses, weightings, comfort, H2 norms, dropouts.

* :mod:`~articss.ride.track` and :mod:`~articss.ride.track_spectra`: track irregularity
  spectra, shaping filters, discrete irregularities and random profiles (the railway track);
* :mod:`~articss.ride.response`: PSD, RMS, one-third octaves, H2 and time histories of any
  model with track inputs; :mod:`~articss.ride.plant`: the one ride-plant builder (white
  noise, track shaping filter, Padé consist, ISO weighting); :mod:`~articss.ride.norms`: the
  one H2 path;
* :mod:`~articss.ride.weighting`: PSD integrals, one-third octaves, ISO 2631 weightings and
  boundaries, Sperling and EN 12299 indices;
* :mod:`~articss.ride.comfort`: EN 12299 mean comfort of every car;
* :mod:`~articss.ride.dropouts`: wheelbase-filtering dropouts, analytic and in computed
  responses (:func:`dropout_response`; its ``.plot()`` is the Bode plot).
"""

from ..compat import moved_names
from .comfort import (
    ComfortResult,
    lateral_spectra,
    mean_comfort,
)
from .dropouts import (
    Dropout,
    DropoutResponse,
    detected_dropouts,
    dropout_frequencies,
    dropout_response,
    find_dropouts,
)
from .norms import (
    NormError,
    h2_norm,
    output_variances,
)
from .plant import (
    model_track,
    ride_plant,
    shaping_prefilter,
    track_drives,
    track_signal,
    weighting_blocks,
)
from .response import (
    ResponsePSD,
    TimeResponse,
    consist_rms,
    discrete_response,
    h2_rms,
    random_response,
    response_psd,
    rms,
    third_octave_response,
)
from .track import (
    COMPONENTS,
    SPECTRUM_COMPONENTS,
    SPECTRUM_NAMES,
    DiscreteIrregularity,
    random_profile,
    track_spectrum,
)
from .track_spectra import (
    CONTACT_HALF_SPACING,
    ChineseSpectrum,
    ERRICrossLevelSpectrum,
    ERRISpectrum,
    FRACrossLevelSpectrum,
    FRASpectrum,
    ReportSpectrum,
    TrackSpectrum,
)
from .weighting import (
    NMV_SCALE,
    WEIGHTINGS,
    GaussianWindowRMS,
    ThirdOctaveBands,
    ThirdOctaveRMS,
    comfort_rating,
    gaussian_window_rms,
    iso2631_reduced_comfort,
    iso_weighting,
    iso_weighting_tf,
    mean_comfort_index,
    psd_from_transfer,
    rms_from_psd,
    sperling,
    sperling_rating,
    third_octave_bands,
    third_octave_rms,
    weighted_rms,
    weighted_time_history,
    weighting_magnitude,
    weighting_response,
    window_rms,
    window_rms_percentile,
)

__all__ = [
    "TrackSpectrum",
    "ReportSpectrum",
    "FRASpectrum",
    "FRACrossLevelSpectrum",
    "ERRISpectrum",
    "ERRICrossLevelSpectrum",
    "ChineseSpectrum",
    "CONTACT_HALF_SPACING",
    "track_spectrum",
    "SPECTRUM_NAMES",
    "COMPONENTS",
    "SPECTRUM_COMPONENTS",
    "DiscreteIrregularity",
    "random_profile",
    "rms_from_psd",
    "psd_from_transfer",
    "ThirdOctaveBands",
    "third_octave_bands",
    "ThirdOctaveRMS",
    "third_octave_rms",
    "WEIGHTINGS",
    "weighting_magnitude",
    "weighting_response",
    "iso_weighting",
    "iso_weighting_tf",
    "weighted_rms",
    "iso2631_reduced_comfort",
    "sperling",
    "weighted_time_history",
    "window_rms",
    "window_rms_percentile",
    "gaussian_window_rms",
    "GaussianWindowRMS",
    "mean_comfort_index",
    "NMV_SCALE",
    "comfort_rating",
    "sperling_rating",
    "NormError",
    "output_variances",
    "h2_norm",
    "track_drives",
    "model_track",
    "track_signal",
    "shaping_prefilter",
    "weighting_blocks",
    "ride_plant",
    "ResponsePSD",
    "response_psd",
    "rms",
    "consist_rms",
    "third_octave_response",
    "h2_rms",
    "TimeResponse",
    "discrete_response",
    "random_response",
    "lateral_spectra",
    "ComfortResult",
    "mean_comfort",
    "Dropout",
    "dropout_frequencies",
    "find_dropouts",
    "detected_dropouts",
    "DropoutResponse",
    "dropout_response",
]

__getattr__ = moved_names(__name__, {
    "BodeDropouts": "articss.ride.dropouts:DropoutResponse",
    "bode_dropouts": "articss.ride.dropouts:dropout_response",
})
