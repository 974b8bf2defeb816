"""Shared fixtures: the bundled M113 and a layout symmetric about the CG."""

from __future__ import annotations

import dataclasses

import pytest

from tracksusp.design import m113
from tracksusp.vehicle import Damper, Station, Vehicle


@pytest.fixture(scope="session")
def vehicle() -> Vehicle:
    """The bundled M113."""
    return m113()


def symmetric_vehicle(damped=(1, 2, 4, 5), mu=15.85e3, n=5, spacing=0.667) -> Vehicle:
    """An M113-like vehicle with stations symmetric about the CG and symmetric dampers.

    ``damped`` must itself be symmetric (station i and n+1-i together) for b = 0 in damping.
    """
    base = m113()
    xs = (
        [spacing * (n // 2 - k) for k in range(n)]
        if n % 2
        else [spacing * ((n - 1) / 2 - k) for k in range(n)]
    )
    st = tuple(
        dataclasses.replace(
            base.stations[0], x=x, damper=Damper(mu, mu) if (k + 1) in damped else None
        )
        for k, x in enumerate(xs)
    )
    return dataclasses.replace(base, stations=st, name="symmetric")


@pytest.fixture(scope="session")
def sym_vehicle() -> Vehicle:
    """Symmetric layout, symmetric dampers at stations 1, 2, 4, 5."""
    return symmetric_vehicle()


__all__ = ["symmetric_vehicle", "Station"]
