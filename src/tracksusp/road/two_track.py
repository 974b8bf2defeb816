"""Two-track roads: the same profile, independent profiles or an ISO 8608 correlated pair (for roll).

Part of :mod:`tracksusp.road` (see its docstring for the conventions).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import special as _special

from tracksusp.errors import (
    DesignError,
    check_array,
    check_finite,
)
from tracksusp.road.iso8608 import ISO8608_BAND, ISO8608_WAVINESS, Iso8608Road
from tracksusp.road.profile import Profile

# ---------------------------------------------------------------------------------------------
# two tracks
# ---------------------------------------------------------------------------------------------
_VM_KAPPA = np.concatenate([[0.0], np.logspace(-6.0, 6.0, 6001)])
_VM_R = _special.i1e(_VM_KAPPA) / _special.i0e(_VM_KAPPA)


def _vonmises_kappa(r: np.ndarray) -> np.ndarray:
    """κ with I1(κ)/I0(κ) = r for 0 <= r < 1 (the von Mises mean resultant length)."""
    kappa = np.interp(r, _VM_R, _VM_KAPPA)
    big = r > _VM_R[-1]
    kappa[big] = 0.5 / (1.0 - r[big])
    for _ in range(2):  # Newton polish: dA/dκ = 1 − A/κ − A²
        ok = (kappa > 1e-8) & ~big
        a = _special.i1e(kappa[ok]) / _special.i0e(kappa[ok])
        da = 1.0 - a / kappa[ok] - a * a
        kappa[ok] = np.maximum(kappa[ok] - (a - r[ok]) / np.maximum(da, 1e-300), 0.0)
    return kappa


@dataclass(frozen=True)
class TwoTrackRoad:
    """The road under the left and the right track.

    Parameters
    ----------
    left, right : Profile
        Road profiles under the left and right track (same x, same conventions).
    """

    left: Profile
    right: Profile

    def __post_init__(self) -> None:
        for name in ("left", "right"):
            if not isinstance(getattr(self, name), Profile):
                raise DesignError(name, getattr(self, name), "a Profile")

    @classmethod
    def same(cls, profile: Profile) -> TwoTrackRoad:
        """Both tracks on the same profile (pure bounce/pitch excitation, no roll)."""
        return cls(profile, profile)

    @classmethod
    def independent(cls, left: Profile, right: Profile) -> TwoTrackRoad:
        """Two given profiles, one per track."""
        return cls(left, right)

    @classmethod
    def correlated(
        cls,
        road_class: str | None,
        length: float,
        correlation: float | Callable[[np.ndarray], Any],
        seed: int | None = None,
        *,
        gd_n0: float | None = None,
        band: tuple[float, float] = ISO8608_BAND,
        dx: float | None = None,
        waviness: float = ISO8608_WAVINESS,
        outside: str = "error",
    ) -> TwoTrackRoad:
        """A left/right pair of ISO 8608 roads with a given left/right correlation.

        Parameters
        ----------
        road_class, length, seed, gd_n0, band, dx, waviness, outside
            As for :class:`Iso8608Road`. The left track is exactly
            ``Iso8608Road(road_class, length, seed, ...)``.
        correlation : float or callable
            ``ρ`` in [−1, 1], the correlation coefficient of the two tracks' heights; or a
            vectorised function ``ρ(n)`` of spatial frequency (cycles/m) giving a
            frequency-dependent correlation (the co-spectrum ratio ``Co_LR(n)/G_d(n)``;
            e.g. high for long waves, low for short ones).

        Notes
        -----
        Model: both tracks have the same lines ``n_i`` and amplitudes ``A_i``, so each has the
        class PSD exactly, line by line. The right track's phases are
        ``θ_i^R = θ_i^L + δ_i`` with ``δ_i`` drawn from a von Mises distribution centred on 0
        (π for ρ < 0) whose mean resultant length is ``E[cos δ_i] = |ρ(n_i)|``. Then the
        co-spectrum is ``ρ(n)·G_d(n)`` in expectation, the quad-spectrum 0, the expected
        correlation coefficient is ``ρ`` (for constant ρ; ``∫ρG/∫G`` in general), and over
        one period the realised coefficient is exactly ``Σ A_i²·cos δ_i / Σ A_i²`` (spread
        ``sqrt(Var(cos δ)·Σ A_i⁴)/Σ A_i²``, dominated by the long waves). ρ = 1 gives
        identical tracks, ρ = 0 independent ones (uniform δ), ρ = −1 mirrored ones.
        """
        left = Iso8608Road(
            road_class,
            length,
            seed,
            gd_n0=gd_n0,
            band=band,
            dx=dx,
            waviness=waviness,
            outside=outside,
        )
        n, _, theta = left.components()
        if callable(correlation):
            rho = check_array("correlation", np.broadcast_to(correlation(n), n.shape), ndim=1)
        else:
            rho = np.full(n.shape, check_finite("correlation", correlation))
        if np.any(np.abs(rho) > 1.0):
            raise DesignError("correlation", correlation, "a correlation in [-1, 1]")
        r = np.abs(rho)
        rng = np.random.default_rng(np.random.SeedSequence(left.seed_used, spawn_key=(1,)))
        kappa = _vonmises_kappa(np.where(r < 1.0, r, 0.0))
        delta = rng.vonmises(0.0, np.maximum(kappa, 0.0))
        delta = np.where(r >= 1.0, 0.0, delta) + np.where(rho < 0.0, math.pi, 0.0)
        right = Iso8608Road(
            None if gd_n0 is not None else left.road_class,
            length,
            None,
            gd_n0=gd_n0,
            band=band,
            dx=dx,
            waviness=waviness,
            outside=outside,
            phases=theta + delta,
        )
        return cls(left, right)

    @property
    def domain(self) -> tuple[float, float]:
        """Overlap of the two tracks' domains (m)."""
        a, b = self.left.domain, self.right.domain
        return (max(a[0], b[0]), min(a[1], b[1]))

    @property
    def extent(self) -> tuple[float, float] | None:
        """Overlap of the two tracks' extents (m), ``None`` if both are infinite."""
        exts = [p.extent for p in (self.left, self.right) if p.extent is not None]
        if not exts:
            return None
        return (max(e[0] for e in exts), min(e[1] for e in exts))

    @property
    def road_kind(self) -> str | None:
        """The tracks' :attr:`Profile.road_kind` when both agree, else ``"composite"``."""
        kl, kr = self.left.road_kind, self.right.road_kind
        if kl is None or kr is None:
            return None
        return kl if kl == kr else "composite"
