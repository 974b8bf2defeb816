"""Linear hull models and everything computed from them in the frequency domain.

:func:`linear_model` gives the one cached :class:`LinearModel` per vehicle and options.
"""

from tracksusp.linear.model import (
    Eigen,
    LinearModel,
    StaticEquilibrium,
    eigen_decompositions,
    linear_model,
)

__all__ = ["Eigen", "LinearModel", "StaticEquilibrium", "eigen_decompositions", "linear_model"]
