"""The paper's Figs. 7, 10 and 12 as data.

Kept for compatibility; the code lives in :mod:`tracksusp.paper.figures` (``tests/test_simulate.py``
still imports this path; the lead removes this module after the merge).
"""

from tracksusp.paper.figures import *  # noqa: F403
from tracksusp.paper.figures import __all__  # noqa: F401
