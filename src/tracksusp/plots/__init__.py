"""Plot functions: each takes computed results and returns a ``matplotlib.figure.Figure``.

Nothing is computed here and nothing is shown: callers save or display the figures. One module
per area (``layout``, ``frequency``, ``time``, ``study``, ``active``, ``nrmm``); ``legend``
places legends off the data. Pitch angles are drawn in degrees everywhere (deg/m per unit road
height), phases are unwrapped from the lowest frequency
(:func:`tracksusp.plots.frequency.phase_from_low_end`).
"""
