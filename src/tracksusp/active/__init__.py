"""Active and semi-active suspension: actuators, the controller interface, controllers.

Every controller implements :class:`~tracksusp.active.base.Controller`, so passive, skyhook,
LQR and MPC are interchangeable in :func:`tracksusp.simulate` and in studies. The controller's
model is the LTI ``hull_model(..., actuators=...)``; the simulated plant is the nonlinear model.
"""

from tracksusp.active.base import ActuatorSpec, Controller, Measurement, Passive

__all__ = ["ActuatorSpec", "Controller", "Measurement", "Passive"]
