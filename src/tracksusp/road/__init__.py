"""Road profiles and the road excitation seen by the road-wheel stations.

A road is a :class:`Profile`: a function of the longitudinal road position ``x`` (m) with a
vectorised :meth:`~Profile.height` (m) and :meth:`~Profile.slope` (m/m). Both accept a scalar or
an array of any shape and return the same shape. Profiles add (``road + bump`` is a
:class:`SumProfile`), scale (``0.5 * road``) and chain along x (:class:`Sequence`).

Conventions (``/work/shared/REFERENCE.md``): SI inside (m, s), x forward. The CG is at
``x_CG = x0 + V·t`` and station ``i`` (longitudinal offset ``x_i`` from the CG, positive ahead) is
at road position ``x_CG + x_i``; it sees the height ``w_i(t) = w(x0 + V·t + x_i)`` and the
road velocity ``ẇ_i(t) = V·slope(x0 + V·t + x_i)`` (:func:`station_excitation`). The paper's
sine road is ``w(x) = (h/2)·sin(2πx/a)`` with ``h`` the FULL (peak-to-peak) height (:class:`SineRoad`).

Profiles
--------
=========================  ==========================================================  ========
class                      what                                                        extent
=========================  ==========================================================  ========
:class:`Flat`              zero everywhere                                             infinite
:class:`SineRoad`          ``(h/2)·sin(2πx/a + phase)``                                infinite
:class:`Iso8608Road`       ISO 8608 random road by class A..H (sum of sinusoids)       [0, L]
:class:`HalfRound`         semicircular bump, height = radius                          infinite
:class:`TrapezoidalBump`   ramp up, flat top, ramp down                                infinite
:class:`Step`              step up/down (cosine rise over ``rise_length``)             infinite
:class:`Ramp`              linear ramp to a new level                                  infinite
:class:`Pothole`           cosine-shaped dip                                           infinite
:class:`MeasuredProfile`   measured (x, height) table, e.g. from CSV                   [x0, xN]
:class:`SumProfile`        sum of profiles (``a + b``)                                 overlap
:class:`Sequence`          profiles placed one after another                           finite
=========================  ==========================================================  ========

Infinite profiles (obstacles are flat, height 0, away from the obstacle) have ``extent = None``
and ``domain = (-inf, inf)``. Finite ones have ``extent = (x_start, x_end)`` and raise
:class:`~tracksusp.errors.DesignError` when evaluated outside it, unless built with
``outside="flat"`` (hold the end heights, slope 0). ``length`` is ``x_end - x_start`` for finite
profiles and ``None`` for infinite ones -- except :class:`Ramp`, whose ``length`` field is the
ramp's own length (its signature is ``Ramp(height, length, position)``): generic code should use
``extent``. Constructor arguments called ``height`` are stored as the attribute ``h``
(``SineRoad(0.1, 8.0).h == 0.1``), since ``height(x)`` is the evaluation method.

Two tracks
----------
:class:`TwoTrackRoad` holds a left and a right profile (``same``, ``independent`` or an ISO 8608
``correlated`` pair); :func:`station_excitation` then returns both tracks.

Road cases, specs, design files
-------------------------------
A :class:`RoadCase` (:mod:`tracksusp.road.case`) is the one road case of every study: ``name``,
``road``, ``speeds`` (m/s), ``kind`` (declared by the profile class's ``road_kind``, one of
:data:`ROAD_KINDS`), its extent and obstacle end, and the one drive rule
(:meth:`RoadCase.duration`, :meth:`RoadCase.settle` with a :class:`DriveRule`,
:func:`drive_length`). :func:`parse_road` (:mod:`tracksusp.road.spec`) is the one ``--road``
grammar (:data:`ROAD_SPEC_HELP`). :func:`road_from_table` parses one ``[roads.NAME]`` TOML
table into a :class:`RoadCase`; :func:`parse_roads_section` parses the whole ``[roads]``
section. The format is described in :func:`road_from_table`.

To add a road type: a :class:`Profile` subclass with its ``road_kind`` (one module here), and,
for design files and the CLI, a row in :mod:`tracksusp.road.tables` and
:mod:`tracksusp.road.spec`.
"""

from tracksusp.road.case import (
    COMPARISON_DRIVE,
    REPORT_DRIVE,
    DriveRule,
    RoadCase,
    drive_length,
    obstacle_end,
    road_kind,
)
from tracksusp.road.crg import CrgData, CrgRoad, read_crg
from tracksusp.road.envelope import envelope_heights, wheel_envelope
from tracksusp.road.excitation import (
    Excitation,
    TwoTrackExcitation,
    corner_excitation,
    station_excitation,
)
from tracksusp.road.hermite import hermite, hermite_coefficients, hermite_fractions
from tracksusp.road.iso8608 import (
    ISO8608_BAND,
    ISO8608_CLASS_LIMITS,
    ISO8608_CLASSES,
    ISO8608_N0,
    ISO8608_WAVINESS,
    Iso8608Road,
    iso8608_gd,
    iso8608_psd,
)
from tracksusp.road.measured import MeasuredProfile
from tracksusp.road.obstacles import HalfRound, Pothole, Ramp, Step, TrapezoidalBump
from tracksusp.road.profile import (
    ROAD_KINDS,
    Flat,
    Profile,
    Scaled,
    Sequence,
    SineRoad,
    SumProfile,
)
from tracksusp.road.spec import ROAD_SPEC_HELP, parse_road
from tracksusp.road.tables import parse_roads_section, road_from_table
from tracksusp.road.two_track import TwoTrackRoad

__all__ = [
    "Profile",
    "SumProfile",
    "Scaled",
    "Sequence",
    "Flat",
    "SineRoad",
    "Iso8608Road",
    "HalfRound",
    "TrapezoidalBump",
    "Step",
    "Ramp",
    "Pothole",
    "MeasuredProfile",
    "CrgRoad",
    "CrgData",
    "read_crg",
    "wheel_envelope",
    "envelope_heights",
    "TwoTrackRoad",
    "Excitation",
    "TwoTrackExcitation",
    "station_excitation",
    "corner_excitation",
    "RoadCase",
    "DriveRule",
    "COMPARISON_DRIVE",
    "REPORT_DRIVE",
    "drive_length",
    "obstacle_end",
    "road_kind",
    "ROAD_KINDS",
    "parse_road",
    "ROAD_SPEC_HELP",
    "hermite",
    "hermite_coefficients",
    "hermite_fractions",
    "road_from_table",
    "parse_roads_section",
    "iso8608_gd",
    "iso8608_psd",
    "ISO8608_CLASSES",
    "ISO8608_CLASS_LIMITS",
    "ISO8608_N0",
    "ISO8608_WAVINESS",
    "ISO8608_BAND",
]
