"""Active and semi-active suspension: actuators, the controller interface, controllers.

Every controller implements :class:`~tracksusp.controller.Controller`, so passive, skyhook,
LQR and MPC are interchangeable in :func:`tracksusp.simulate` and in studies. The controller's
model is the LTI ``hull_model(..., actuators=...)``; the simulated plant is the nonlinear model.

=================================  ==========================================================
module                             contents
=================================  ==========================================================
:mod:`~tracksusp.controller`       ``ActuatorSpec``, ``Measurement``, ``Controller``,
                                   ``Passive`` (below the simulator and the controllers)
:mod:`~tracksusp.active.skyhook`   ``Skyhook`` (semi-active)
:mod:`~tracksusp.active.model`     ``design_model``: LTI hull + actuator lag, sampled
:mod:`~tracksusp.active.preview`   ``road_preview``: the road known ahead, as a linear model
:mod:`~tracksusp.active.cost`      ``CostWeights``: Bryson's-rule ride cost
:mod:`~tracksusp.active.lqr`       ``LQR`` (feedback + preview feed-forward), gain helpers
:mod:`~tracksusp.active.lqg`       ``LQG`` (Kalman filter on realistic sensors)
:mod:`~tracksusp.active.mpc`       ``MPC`` (CasADi QP solvers or the dual active-set solver)
:mod:`~tracksusp.active.spec`      design-file sections ``[active]``, ``[controllers]``
:mod:`~tracksusp.active.systems`   the linear controllers as python-control systems
:mod:`~tracksusp.active.margins`   ``closed_loop_stability``, ``loop_margins`` (any vehicle)
=================================  ==========================================================

The comparison of these controllers (:func:`tracksusp.compare`) and the ride-limited speed with
active suspension are studies: :mod:`tracksusp.study.compare`, :mod:`tracksusp.study.active_speed`.
"""

from tracksusp.active.cost import CostWeights
from tracksusp.active.lqg import LQG
from tracksusp.active.lqr import LQR
from tracksusp.active.margins import closed_loop_stability, loop_margins
from tracksusp.active.mpc import MPC
from tracksusp.active.skyhook import Skyhook
from tracksusp.active.spec import build_controller, controllers_for
from tracksusp.active.systems import controller_system, plant_system
from tracksusp.controller import ActuatorSpec, Controller, Measurement, Passive

__all__ = [
    "ActuatorSpec",
    "Controller",
    "Measurement",
    "Passive",
    "Skyhook",
    "LQR",
    "LQG",
    "MPC",
    "CostWeights",
    "build_controller",
    "controllers_for",
    "controller_system",
    "plant_system",
    "closed_loop_stability",
    "loop_margins",
]
