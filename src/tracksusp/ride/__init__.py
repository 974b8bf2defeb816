"""Ride: ISO 2631-1 weightings and measures, absorbed power, and the ride metrics of a drive.

Signal level (plain arrays in, numbers out):

* :mod:`~tracksusp.ride.iso2631` -- the ISO 2631-1 frequency weightings (Wk, Wd, Wf, Wc, We,
  Wj) as transfer functions and discrete filters, a_w, VDV, MTVV, running r.m.s., statistics;
* :mod:`~tracksusp.ride.absorbed_power` -- the US Army WES / NRMM absorbed power (6 W limit);
* :mod:`~tracksusp.ride.spectra` -- r.m.s. from a PSD, spatial to temporal PSD;
* :mod:`~tracksusp.ride.filters` -- the pre-warped Tustin sections both filters run on.

Whole drive (one set of metric names, units in :data:`~tracksusp.ride.units.METRIC_UNITS`):

* :mod:`~tracksusp.ride.drive` -- :func:`ride_metrics` of a simulated trajectory;
* :mod:`~tracksusp.ride.spectral` -- :func:`spectral_ride_metrics` on a random road by the
  PSD route, through the one steady-state solver of :mod:`tracksusp.linear`;
* :mod:`~tracksusp.ride.sine` -- :func:`sine_steady_state` amplitudes on a sine road.

Signal names and aliases are those of :mod:`tracksusp.signals`. ``tracksusp.metrics``
re-exports the signal-level names.
"""

from tracksusp.ride.absorbed_power import (
    ABSORBED_POWER_LIMIT_W,
    FT_PER_M,
    absorbed_power,
    absorbed_power_filter,
    absorbed_power_from_psd,
    discrete_absorbed_power_filter,
)
from tracksusp.ride.drive import (
    _signal,  # noqa: F401  (read by tracksusp.study.cases)
    ride_metrics,
    static_station_loads,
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
from tracksusp.ride.sine import sine_steady_state
from tracksusp.ride.spectra import spectral_rms, time_psd_from_spatial
from tracksusp.ride.spectral import (
    PHASOR_METHODS,
    SPECTRAL_OUTPUTS,
    output_psd,
    phasors,
    road_psd,
    spectral_ride_metrics,
)
from tracksusp.ride.units import METRIC_UNITS

__all__ = [
    # whole drive
    "METRIC_UNITS",
    "ride_metrics",
    "static_station_loads",
    "spectral_ride_metrics",
    "output_psd",
    "road_psd",
    "phasors",
    "sine_steady_state",
    "SPECTRAL_OUTPUTS",
    "PHASOR_METHODS",
    # ISO 2631-1
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "iso2631_weighting",
    "iso2631_sections",
    "weighting_factor",
    "discrete_weighting",
    "rms",
    "peak",
    "crest_factor",
    "weighted_signal",
    "weighted_rms",
    "running_rms",
    "mtvv",
    "vdv",
    "weighted_rms_from_psd",
    # absorbed power
    "FT_PER_M",
    "ABSORBED_POWER_LIMIT_W",
    "absorbed_power_filter",
    "discrete_absorbed_power_filter",
    "absorbed_power",
    "absorbed_power_from_psd",
    # spectra
    "spectral_rms",
    "time_psd_from_spatial",
]
