"""Linear hull models and everything computed from them in the frequency domain.

:func:`linear_model` gives the one cached :class:`LinearModel` per vehicle and options
(:mod:`~tracksusp.linear.model`, matrices from :mod:`~tracksusp.linear.hull`); on it:

* :mod:`~tracksusp.linear.modes` -- damped and undamped modes;
* :mod:`~tracksusp.linear.phasor` -- the one steady-state (sine-road) solver, modal with a
  batched-solve fallback; :mod:`~tracksusp.linear.cases` (model and road case) and
  :mod:`~tracksusp.linear.outputs` (output names) describe what it evaluates;
* :mod:`~tracksusp.linear.transmissibility` -- phasors, transmissibility, Bode data, tables;
* :mod:`~tracksusp.linear.bands` -- resonance speeds, critical speed bands, response maps;
* :mod:`~tracksusp.linear.charts` and :mod:`~tracksusp.linear.summary` -- the data of the
  avoidance chart and of the natural-frequency summary.

Every analysis takes a :class:`~tracksusp.vehicle.Vehicle` or a :class:`LinearModel`.
``tracksusp.frequency`` and ``tracksusp.lti`` are the public modules re-exporting these.
"""

from tracksusp.linear.model import (
    Eigen,
    LinearModel,
    StaticEquilibrium,
    eigen_decompositions,
    linear_model,
)

__all__ = ["Eigen", "LinearModel", "StaticEquilibrium", "eigen_decompositions", "linear_model"]
