"""Time simulation: plant, runners, the closed loop and the trajectory they produce.

=====================================  ===========================================================
module                                 idea
=====================================  ===========================================================
:mod:`~tracksusp.sim.simulate`         :func:`simulate` (one run), :func:`closed_loop` (your loop)
:mod:`~tracksusp.sim.runners`          exact linear recursion, compiled nonlinear RK4, step rules
:mod:`~tracksusp.sim.loop`             :class:`ClosedLoop` (``make_step``), the controller's view
:mod:`~tracksusp.sim.excitation`       road height and velocity under every corner
:mod:`~tracksusp.sim.plant`            the nonlinear hull model in CasADi, static equilibrium
:mod:`~tracksusp.sim.characteristics`  spring, damper and stop laws (numpy and CasADi)
:mod:`~tracksusp.sim.rk4`              fixed-step RK4 blocks over sampled road input
:mod:`~tracksusp.sim.jit`              compile CasADi functions to C once, cached on disk
:mod:`~tracksusp.sim.trajectory`       :class:`Trajectory`: named signals, ``to_pandas``, ``plot``
=====================================  ===========================================================

The controller interface (:class:`~tracksusp.controller.Controller`,
:class:`~tracksusp.controller.Measurement`, :class:`~tracksusp.controller.ActuatorSpec`) lives
in :mod:`tracksusp.controller`, below this package; nothing here imports
:mod:`tracksusp.active`.

Note that ``tracksusp.sim.simulate`` is the function (as ``tracksusp.simulate`` is); its
module is ``sys.modules["tracksusp.sim.simulate"]``.
"""

from tracksusp.sim.loop import ClosedLoop, ControllerView
from tracksusp.sim.plant import NonlinearPlant, StaticEquilibrium, build_plant, effective_vehicle
from tracksusp.sim.rk4 import DEFAULT_BLOCK, BlockIntegrator
from tracksusp.sim.runners import (
    RIGID_STEP,
    STABILITY_LIMIT,
    UNSPRUNG_STEP,
    LinearRunner,
    NonlinearRunner,
    cubic_hold_matrices,
)
from tracksusp.sim.simulate import MODELS, closed_loop, simulate
from tracksusp.sim.trajectory import Trajectory

__all__ = [
    "simulate",
    "closed_loop",
    "ClosedLoop",
    "ControllerView",
    "Trajectory",
    "NonlinearPlant",
    "StaticEquilibrium",
    "build_plant",
    "effective_vehicle",
    "BlockIntegrator",
    "LinearRunner",
    "NonlinearRunner",
    "cubic_hold_matrices",
    "MODELS",
    "RIGID_STEP",
    "UNSPRUNG_STEP",
    "STABILITY_LIMIT",
    "DEFAULT_BLOCK",
]
