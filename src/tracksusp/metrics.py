"""Ride metrics at signal level: ISO 2631-1 weightings and measures, absorbed power, PSD helpers.

Kept as the public module of these names; the code lives in :mod:`tracksusp.ride`
(:mod:`~tracksusp.ride.iso2631`, :mod:`~tracksusp.ride.absorbed_power`,
:mod:`~tracksusp.ride.spectra`).
"""

from tracksusp.ride.absorbed_power import (
    ABSORBED_POWER_LIMIT_W,
    FT_PER_M,
    absorbed_power,
    absorbed_power_filter,
    absorbed_power_from_psd,
    discrete_absorbed_power_filter,
)
from tracksusp.ride.iso2631 import (
    ISO2631_WEIGHTINGS,
    WeightingParameters,
    crest_factor,
    discrete_weighting,
    iso2631_sections,
    iso2631_weighting,
    mtvv,
    peak,
    rms,
    running_rms,
    vdv,
    weighted_rms,
    weighted_rms_from_psd,
    weighted_signal,
    weighting_factor,
)
from tracksusp.ride.spectra import spectral_rms, time_psd_from_spatial

__all__ = [
    # ISO 2631-1 frequency weightings
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "iso2631_weighting",
    "iso2631_sections",
    "weighting_factor",
    "discrete_weighting",
    # signal statistics
    "rms",
    "peak",
    "crest_factor",
    # ISO 2631-1 time-domain measures
    "weighted_signal",
    "weighted_rms",
    "running_rms",
    "mtvv",
    "vdv",
    # absorbed power
    "FT_PER_M",
    "ABSORBED_POWER_LIMIT_W",
    "absorbed_power_filter",
    "discrete_absorbed_power_filter",
    "absorbed_power",
    "absorbed_power_from_psd",
    # frequency-domain route
    "spectral_rms",
    "weighted_rms_from_psd",
    "time_psd_from_spatial",
]
