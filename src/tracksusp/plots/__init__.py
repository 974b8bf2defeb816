"""Plot functions: each takes computed results and returns a ``matplotlib.figure.Figure``.

Nothing is computed here and nothing is shown: callers save or display the figures. One module
per area (``layout``, ``frequency``, ``time``, ``study``, ``active``).
"""
