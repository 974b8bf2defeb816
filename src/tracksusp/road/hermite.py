"""The one cubic Hermite interpolant of the project.

A road height known with its slope (or its time rate) at the ends of an interval is
interpolated by the cubic through both values and both derivatives. Three places use it: the
ISO 8608 road between its grid points (:mod:`tracksusp.road.iso8608`), the road under each
station between output samples in the compiled nonlinear integrator (:mod:`tracksusp.rk4`),
and the exact discretisation of the linear model for that road (:mod:`tracksusp.simulate`),
so the linear and nonlinear models see the same road between samples.

On an interval of length ``h`` with local coordinate ``s`` in ``[0, h]``::

    y(s) = a0 + a1·s + a2·s² + a3·s³,
    a0 = y0,  a1 = m0,  a2 = (3(y1 − y0)/h − 2m0 − m1)/h,  a3 = (2(y0 − y1)/h + m0 + m1)/h²

where ``y0, y1`` are the end values and ``m0, m1`` the end derivatives dy/ds. Every function
uses only arithmetic, so it works on numpy arrays and on CasADi symbols alike.
"""

from __future__ import annotations

import numpy as np

__all__ = ["hermite_coefficients", "hermite", "hermite_fractions"]


def hermite_coefficients(y0, m0, y1, m1, h):
    """Power-basis coefficients ``(a0, a1, a2, a3)`` of the cubic Hermite interpolant.

    Parameters
    ----------
    y0, m0, y1, m1 : array_like or CasADi symbol
        Values and derivatives (per unit of ``s``) at ``s = 0`` and ``s = h``; broadcast together.
    h : float or array_like
        Interval length (> 0), in the unit of ``s`` (m along a road, s in time).

    Returns
    -------
    tuple of 4
        ``a0, a1, a2, a3`` with ``y(s) = a0 + a1·s + a2·s² + a3·s³``.
    """
    a2 = (3.0 * (y1 - y0) / h - 2.0 * m0 - m1) / h
    a3 = (2.0 * (y0 - y1) / h + m0 + m1) / (h * h)
    return y0, m0, a2, a3


def hermite(y0, m0, y1, m1, h, s):
    """Value and derivative of the cubic Hermite interpolant at local coordinates ``s``.

    Parameters
    ----------
    y0, m0, y1, m1, h
        As in :func:`hermite_coefficients`.
    s : array_like or CasADi symbol
        Local coordinate(s) in ``[0, h]``, broadcasting with the end values.

    Returns
    -------
    y, dy : same broadcast shape
        ``y(s)`` and ``dy/ds``.
    """
    a0, a1, a2, a3 = hermite_coefficients(y0, m0, y1, m1, h)
    y = a0 + s * (a1 + s * (a2 + s * a3))
    dy = a1 + s * (2.0 * a2 + s * (3.0 * a3))
    return y, dy


def hermite_fractions(y0, m0, y1, m1, h: float, theta):
    """:func:`hermite` at fractions ``theta`` of each of ``n`` intervals, for batches of signals.

    Parameters
    ----------
    y0, m0, y1, m1 : ndarray, shape (n, m)
        Values and derivatives at the starts and ends of ``n`` intervals, ``m`` signals each.
    h : float
        Interval length.
    theta : ndarray, shape (k,)
        Fractions of the interval (0 = start, 1 = end).

    Returns
    -------
    y, dy : ndarray, shape (n, k, m)
    """
    s = h * np.asarray(theta, dtype=float)[None, :, None]
    ends = (np.asarray(v, dtype=float)[:, None, :] for v in (y0, m0, y1, m1))
    return hermite(*ends, h, s)
