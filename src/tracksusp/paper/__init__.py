"""The seed paper, reproduced: its closed forms, its figures and its parametric study.

"Modeling and Simulation of Tracked Vehicles Suspension" (the seed paper) is kept as printed and
set beside the exact models, never silently "fixed":

* :mod:`tracksusp.paper.analytic` -- the paper's closed forms (§2–§3) verbatim: constructional
  coefficients, natural frequencies, the damper formula from a decrement, free and forced pitch.
  Also public as :mod:`tracksusp.analytic`.
* :mod:`tracksusp.paper.figures` -- Figs. 7, 10 and 12 as data (analytic against the linear and
  nonlinear simulations), the Fig. 12 characteristics effect and the paper-against-exact
  amplitudes.
* :mod:`tracksusp.paper.study` -- the parametric study of Figs. 13–16 as data.

Layering: ``paper`` sits above the models, the simulation and the study machinery it uses, and
below the report. This ``__init__`` imports nothing, so ``tracksusp.analytic`` stays light.
"""
