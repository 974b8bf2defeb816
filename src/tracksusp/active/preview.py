"""Road preview: what a controller knows of the road ahead, as a linear model.

The road known to a controller at sample ``k`` is a vector ``ξ_k`` with a linear model::

    ξ_{k+1} = S ξ_k           w_k = L0 ξ_k          w_{k+1} = L1 ξ_k   (= L0 S ξ_k)

where ``w_k`` are the road heights under the corners (m). Two kinds:

``"none"`` (no preview)
    ``ξ = w_k``, the heights under the corners now (known from hull state and deflections);
    the future road is predicted to stay where it is (``S = I``).
``"chain"`` (wheelbase and look-ahead preview)
    ``ξ`` holds the road height at points fixed to the hull, ``p_j = x_rear + j·Δx``
    (``j = 0..M``, ``Δx = V·dt``), from the rear corner to just past the sensor's reach
    ``X_s = x_front + lookahead``. As the vehicle advances by ``Δx`` per sample, each point
    takes the height of the one ahead of it (a shift register in space), and the front point
    keeps its value (the best prediction of an ISO 8608 road, whose height is a random walk
    in x, beyond what the sensor saw). ``lookahead = 0`` is the wheelbase preview: the road
    the front station has run over is known ahead of the rear ones. Heights between points
    are interpolated linearly; points beyond ``X_s`` carry the height at ``X_s``.

The preview-LQR (:mod:`tracksusp.active.lqr`) and the MPC (:mod:`tracksusp.active.mpc`) use
the same model, so with no constraint active they give the same move.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive

__all__ = ["RoadPreview", "road_preview", "preview_kind"]

_MAX_POINTS = 5000


def preview_kind(preview) -> tuple[str, float]:
    """Normalise a ``preview`` argument: ``None``/``"none"`` → ``("none", 0)``;
    ``"wheelbase"`` → ``("chain", 0)``; a number ≥ 0 → ``("chain", lookahead in m)``."""
    if preview is None or (isinstance(preview, str) and preview == "none"):
        return "none", 0.0
    if isinstance(preview, str) and preview == "wheelbase":
        return "chain", 0.0
    if isinstance(preview, bool) or not isinstance(preview, (int, float, np.floating)):
        raise DesignError(
            "preview", preview, "'none', 'wheelbase' or a look-ahead distance in m (>= 0)"
        )
    return "chain", check_nonnegative("preview", preview, "m")


@dataclass(frozen=True, eq=False)
class RoadPreview:
    """Linear model of the road a controller knows (see the module docstring).

    Attributes
    ----------
    kind : str
        ``"none"`` or ``"chain"``.
    speed : float
        Vehicle speed the model is built for (m/s).
    dt : float
        Sample time (s).
    lookahead : float
        Sensor reach ahead of the front corner (m); 0 for wheelbase preview.
    S, L0, L1 : ndarray
        Shapes (n_xi, n_xi), (n_w, n_xi), (n_w, n_xi).
    points : ndarray, shape (n_xi,)
        Longitudinal position of each element of ξ from the CG (m); for ``"none"`` the
        corner positions.
    track : ndarray of int, shape (n_xi,)
        Track of each element (0, or 0/1 = left/right in the roll model).
    source_corner : ndarray of int, shape (n_xi,)
        Corner whose look-ahead gives the element (``"chain"``).
    source_tau : ndarray, shape (n_xi,)
        Look-ahead time of the element at that corner (s, ≥ 0).
    reach : float
        Front-most road point the controller knows (m from the CG).
    """

    kind: str
    speed: float
    dt: float
    lookahead: float
    S: np.ndarray
    L0: np.ndarray
    L1: np.ndarray
    points: np.ndarray
    track: np.ndarray
    source_corner: np.ndarray
    source_tau: np.ndarray
    reach: float

    @property
    def n_xi(self) -> int:
        """Length of ξ."""
        return self.S.shape[0]

    def heights(self, n_steps: int) -> np.ndarray:
        """Matrices mapping ξ_k to the heights ``w_{k+j}``, ``j = 0..n_steps``.

        Returns
        -------
        ndarray, shape (n_steps + 1, n_w, n_xi)
        """
        out = np.empty((n_steps + 1,) + self.L0.shape)
        Sj = np.eye(self.n_xi)
        for j in range(n_steps + 1):
            out[j] = self.L0 @ Sj
            Sj = self.S @ Sj
        return out

    def from_measurement(self, m) -> np.ndarray:
        """ξ_k from a :class:`~tracksusp.controller.Measurement` (its road now and preview)."""
        if self.kind == "none":
            return np.asarray(m.w, dtype=float).copy()
        w_ahead, _ = m.preview(self.source_tau)
        w_ahead = np.asarray(w_ahead, dtype=float)
        return w_ahead[np.arange(self.n_xi), self.source_corner]

    def from_profile(self, height, x_cg: float) -> np.ndarray:
        """ξ from a road height function ``height(x)`` (one track) with the CG at ``x_cg`` (m)."""
        pos = x_cg + np.minimum(self.points, self.reach)
        return np.asarray(height(pos), dtype=float)


def _interp_matrix(points: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Linear-interpolation weights of ``x`` on the increasing grid ``points`` (clamped)."""
    n = points.size
    W = np.zeros((x.size, n))
    for r, xi in enumerate(x):
        if xi <= points[0]:
            W[r, 0] = 1.0
        elif xi >= points[-1]:
            W[r, -1] = 1.0
        else:
            j = int(np.searchsorted(points, xi, side="right") - 1)
            j = min(j, n - 2)
            a = (xi - points[j]) / (points[j + 1] - points[j])
            W[r, j] = 1.0 - a
            W[r, j + 1] = a
    return W


def road_preview(
    corner_x: np.ndarray,
    speed: float,
    dt: float,
    preview=None,
    corner_track: np.ndarray | None = None,
) -> RoadPreview:
    """Build the road model a controller with ``preview`` uses at ``speed``.

    Parameters
    ----------
    corner_x : array_like, shape (n_w,)
        Position of each road corner from the CG (m, + ahead).
    speed : float
        Vehicle speed (m/s), > 0.
    dt : float
        Sample time (s).
    preview : None, "none", "wheelbase" or float
        No preview, wheelbase preview, or a look-ahead sensor reaching this far ahead of the
        front corner (m).
    corner_track : array_like of int, optional
        Track (0/1) of each corner in the roll model; default all 0.

    Returns
    -------
    RoadPreview
    """
    kind, ahead = preview_kind(preview)
    x = np.asarray(corner_x, dtype=float)
    n_w = x.size
    track = np.zeros(n_w, dtype=int) if corner_track is None else np.asarray(corner_track, int)
    v = check_positive("speed", speed, "m/s")
    dt = check_positive("dt", dt, "s")
    if kind == "none":
        eye = np.eye(n_w)
        return RoadPreview(
            "none",
            v,
            dt,
            0.0,
            eye,
            eye.copy(),
            eye.copy(),
            x.copy(),
            track.copy(),
            np.arange(n_w),
            np.zeros(n_w),
            float(x.max()),
        )
    dx = v * dt
    blocks = []
    for tr in np.unique(track):
        idx = np.flatnonzero(track == tr)
        xr, xf = x[idx].min(), x[idx].max()
        reach = xf + ahead
        m = int(np.ceil((reach - xr) / dx - 1e-9)) + 1  # the point past the front, for L1
        if m + 1 > _MAX_POINTS:
            raise DesignError(
                "speed",
                speed,
                f"a speed giving at most {_MAX_POINTS} preview points (V·dt ≥ "
                f"{(reach - xr) / _MAX_POINTS:.3g} m)",
            )
        pts = xr + dx * np.arange(m + 1)
        # the corner (on this track) at or behind each point, and the look-ahead time from it
        seen = np.minimum(pts, reach)
        src = np.empty(pts.size, dtype=int)
        tau = np.empty(pts.size)
        order = idx[np.argsort(x[idx])]
        for j, p in enumerate(seen):
            behind = order[x[order] <= p + 1e-12]
            c = behind[-1] if behind.size else order[0]
            src[j] = c
            tau[j] = max(0.0, (p - x[c]) / v)
        blocks.append((tr, idx, pts, src, tau, reach))
    n_xi = sum(b[2].size for b in blocks)
    S = np.zeros((n_xi, n_xi))
    L0 = np.zeros((n_w, n_xi))
    points = np.zeros(n_xi)
    tracks = np.zeros(n_xi, dtype=int)
    sources = np.zeros(n_xi, dtype=int)
    taus = np.zeros(n_xi)
    off = 0
    for tr, idx, pts, src, tau, _ in blocks:
        n = pts.size
        sl = slice(off, off + n)
        Sb = np.zeros((n, n))
        Sb[np.arange(n - 1), np.arange(1, n)] = 1.0  # point j takes the height of point j+1
        Sb[n - 1, n - 1] = 1.0  # the front point holds
        S[sl, sl] = Sb
        L0[np.ix_(idx, range(off, off + n))] = _interp_matrix(pts, x[idx])
        points[sl] = pts
        tracks[sl] = tr
        sources[sl] = src
        taus[sl] = tau
        off += n
    L1 = L0 @ S
    reach = float(max(b[5] for b in blocks))
    return RoadPreview("chain", v, dt, ahead, S, L0, L1, points, tracks, sources, taus, reach)
