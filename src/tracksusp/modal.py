"""Modes of the exact hull models.

Kept for compatibility; the code lives in :mod:`tracksusp.linear.modes`.
"""

from tracksusp.linear.modes import Mode, modes, undamped_modes

__all__ = ["Mode", "modes", "undamped_modes"]
