"""The steady-state solver: response of the linear hull models to a sine road, in modal form.

This is the project's one steady-state (phasor) solver: transmissibility, speed bands and
response maps, station frequency responses, the sine-road ride amplitudes and the spectral ride
route all evaluate their phasors here, from the cached
:class:`~tracksusp.linear.model.LinearModel` (its eigen-decomposition and input split).

The road ``w(x) = A·sin(2πx/λ)`` lies under the tracks; station i is at road position
``x_CG + x_i`` with ``x_CG = V·t``, so it sees ``A·sin(ωt + k·x_i)`` with ``k = 2π/λ`` (rad/m) and
``ω = k·V`` (rad/s): the wheelbase filter is the exact phase ``e^{j·k·x_i}`` per station, with no
Padé approximation. Both wheel models also take the road velocity ``ẇ_i = jω·w_i`` (rigid
wheels: through the dampers; unsprung wheels: through the contact damping).

A *phasor* ``H`` of an output ``y`` is per unit road amplitude ``A`` with the phase referenced to
the road under the CG: ``y(t) = A·|H|·sin(ωt + ∠H) = A·Im(H·e^{jωt})``.

The evaluation uses the eigen-decomposition ``A = V Λ V⁻¹`` of the state matrix of
:func:`tracksusp.lti.hull_model` (:attr:`LinearModel.eigen`, made once per model), so that
``C (jωI − A)⁻¹ B u + D u = Σ_i r_i(k) / (jω − λ_i) + d(k, ω)`` costs a handful of complex
operations per (speed, wavelength) point and broadcasts like numpy arrays. If the eigenvector
matrix is ill-conditioned (condition number above :data:`MODAL_CONDITION_LIMIT`, a nearly
defective ``A``), batched linear solves of the stacked ``(jωI − A)`` are used instead
(``method="solve"`` forces them). Several outputs can be evaluated together
(:func:`road_phasors`), and any corner input pattern, e.g. one station's road alone
(:meth:`RoadPhasor.at_pattern`).

At an exact undamped resonance (``jω`` equal to a purely imaginary eigenvalue) the response is
unbounded: the value returned there is non-finite (``inf``/``nan``) or, after rounding, huge
(of the order of the response divided by machine epsilon) — never an exception. Modes
that the chosen output cannot see (or the road cannot excite) to rounding precision — e.g. an
exactly undamped wheel-hop combination of stations without damper and without contact damping
that leaves the hull still — are dropped, since their residue is rounding noise divided by a
rounding-noise damping rate.
"""

from __future__ import annotations

import numpy as np

from tracksusp.errors import DesignError, check_array, check_choice
from tracksusp.linear.cases import Model, as_model, linear_case
from tracksusp.linear.outputs import AMPLITUDE_OUTPUTS, output_names, output_rows, output_unit

__all__ = [
    "Model",
    "as_model",
    "output_names",
    "output_unit",
    "RoadPhasor",
    "road_phasor",
    "road_phasors",
    "AMPLITUDE_OUTPUTS",
    "MODAL_CONDITION_LIMIT",
]

#: Above this condition number of the eigenvector matrix the batched solves are used.
MODAL_CONDITION_LIMIT = 1e8
#: Wavenumber grids whose precomputed terms a phasor keeps (:meth:`RoadPhasor.on_grid`).
GRID_CACHE = 2
_TWO_PI = 2.0 * np.pi


class RoadPhasor:
    """Modal form of one or more output rows of a hull model under the sine road.

    Build it with :func:`road_phasor` (cached per linear model, outputs, road case and method).
    Calling it with angular frequency ``omega`` (rad/s) and wavenumber ``k = 2π/λ`` (rad/m),
    arrays broadcasting together, returns the phasors per unit road amplitude, shape
    ``broadcast(omega, k) + (n_rows,)``. ``omega = 0`` gives the static response (the hull
    resting on the road).

    Attributes
    ----------
    model : Model
        The road case (degrees of freedom, wheels, tracks).
    linear : LinearModel
        The linear model evaluated.
    output : str or tuple of str
        As requested.
    outputs : tuple of str
        The requested outputs, one by one.
    slices : dict of str to slice
        The rows of each output in the evaluated phasors.
    rows : tuple of str
        ``hull_model`` output labels evaluated.
    scale : ndarray, shape (n_rows,)
        Factor applied to each row (1, or 1/travel for ``travel`` outputs).
    poles : ndarray, shape (n_states,)
        Eigenvalues λ_i of the state matrix (rad/s).
    method : str
        ``"modal"`` or ``"solve"``.
    A : ndarray, shape (n, n)
        State matrix of the hull model.
    Bw, Bwd : ndarray, shape (n, n_corners)
        Road height and road velocity input columns (for unsprung wheels ``Bwd`` is the
        contact damping).
    C, Dw, Dwd : ndarray
        Output rows (scaled), shapes (n_rows, n) and (n_rows, n_corners).
    x, tau : ndarray, shape (n_corners,)
        Corner positions from the CG (m) and road multipliers of their tracks.
    """

    def __init__(self, system, output="pitch", model=None, method="auto"):
        lm, model = linear_case(system, model)
        check_choice("method", method, ("auto", "modal", "solve"))
        self.model = model
        self.linear = lm
        self.output = output
        outputs = (output,) if isinstance(output, str) else tuple(output)
        if not outputs:
            raise DesignError("output", output, "an output name or a non-empty list of them")
        self.outputs = outputs
        rows, scales, self.slices = [], [], {}
        for out in outputs:
            r, sc = output_rows(lm, model, out)
            self.slices[out] = slice(len(rows), len(rows) + len(r))
            rows += r
            scales.append(sc)
        scale = np.concatenate(scales)
        self.rows = tuple(rows)
        self.scale = scale
        labels = lm.output_labels
        idx = [labels.index(r) for r in rows]
        split = lm.input_split
        A = lm.A
        C = np.asarray(lm.system.C, dtype=float)[idx] * scale[:, None]
        Dw = split["Dw"][idx] * scale[:, None]
        Dwd = split["Dwd"][idx] * scale[:, None]
        Bw, Bwd = split["Bw"], split["Bwd"]
        geo = lm.geometry
        tl, tr = model.track_factors
        tau = np.array(
            [tl if s == "left" else tr if s == "right" else 1.0 for s in geo.side], dtype=complex
        )
        self.x = geo.per_corner(lm.vehicle.x)  # corner positions from the CG (m)
        self.tau = tau
        self.rigid = lm.rigid
        self.A, self.Bw, self.Bwd, self.C, self.Dw, self.Dwd = A, Bw, Bwd, C, Dw, Dwd
        eig = lm.eigen
        lam, V = eig.values, eig.vectors
        self.poles = lam
        modal = method == "modal" or (
            method == "auto" and not eig.condition > MODAL_CONDITION_LIMIT
        )
        self.method = "modal" if modal else "solve"
        self._grids: dict = {}
        if self.method == "modal":
            Vinv = eig.inverse
            q = C @ V  # (p, n)
            Pw = Vinv @ Bw  # (n, nc)
            Pwd = Vinv @ Bwd
            # drop modes this output cannot see / the road cannot excite (to rounding)
            eps = 1e-11
            vis = np.abs(q) > eps * np.linalg.norm(C, axis=1, keepdims=True) * np.linalg.norm(
                V, axis=0
            )
            drive = np.linalg.norm(Pw, axis=1) + np.abs(lam) * np.linalg.norm(Pwd, axis=1)
            ref = np.linalg.norm(Vinv, axis=1) * (
                np.linalg.norm(Bw) + np.abs(lam) * np.linalg.norm(Bwd)
            )
            ctrl = drive > eps * ref
            keep = vis & ctrl[None, :]  # (p, n)
            q = np.where(keep, q, 0.0)
            # jω/(jω − λ) = 1 + λ/(jω − λ): fold the road-velocity term into the residues
            self._Rw = q[:, :, None] * (Pw + lam[:, None] * Pwd)[None]  # (p, n, nc)
            self._Rc = np.einsum("pn,nc->pc", q, Pwd) + Dw  # (p, nc) constant part
            self._lam = lam
            self._active = np.flatnonzero(np.any(keep, axis=0))

    # -- the road input pattern ----------------------------------------------------------
    def road_pattern(self, k) -> np.ndarray:
        """Corner road phasors ``τ_c·e^{j·k·x_c}``, shape ``k.shape + (n_corners,)``."""
        k = np.asarray(k, dtype=float)
        return self.tau * np.exp(1j * k[..., None] * self.x)

    def at_wavenumber(self, k):
        """Precompute the wavelength-dependent terms for wavenumbers ``k`` (rad/m).

        Returns a function of ``omega`` (rad/s) broadcasting with ``k``, giving phasors of
        shape ``broadcast(omega, k) + (n_rows,)``.
        """
        return self.at_pattern(self.road_pattern(k))

    def at_pattern(self, e):
        """Precompute the terms of a corner input pattern ``e`` (road height phasor per corner).

        Parameters
        ----------
        e : array_like of complex, shape ``S + (n_corners,)``
            Road height under each corner per unit input (``road_pattern(k)`` for the sine road
            under the tracks; a unit vector for one station), its velocity ``jω·e``.

        Returns
        -------
        callable
            ``evaluate(omega)`` (rad/s, broadcasting with ``S``) giving phasors of shape
            ``broadcast(omega, S) + (n_rows,)``.
        """
        e = np.asarray(e, dtype=complex)
        if self.method == "solve":
            return lambda omega: self._solve(np.asarray(omega, dtype=float), e)
        lam = self._lam[self._active]
        # residues of the active modes, mode first so that each mode's block is contiguous
        h = np.einsum("...c,pnc->n...p", e, self._Rw[:, self._active, :])  # (m, *Sk, p)
        const = np.einsum("...c,pc->...p", e, self._Rc)  # (*Sk, p)
        dvel = np.einsum("...c,pc->...p", e, self.Dwd)  # (*Sk, p)

        def evaluate(omega):
            jw = 1j * np.asarray(omega, dtype=float)[..., None]  # (*S, 1)
            out = const + jw * dvel
            with np.errstate(divide="ignore", invalid="ignore"):
                for i in range(len(lam)):
                    out = out + h[i] / (jw - lam[i])
            return out

        return evaluate

    def on_grid(self, k):
        """:meth:`at_wavenumber` for a 1-D grid of wavenumbers, kept for the grid's next use.

        The spectral ride route evaluates one grid of wavenumbers (the road's band) at many
        speeds; the wavelength-dependent terms are computed once per grid and phasor (the last
        :data:`GRID_CACHE` grids are kept).
        """
        k = np.ascontiguousarray(k, dtype=float)
        key = k.tobytes()
        grids = self._grids
        if key not in grids:
            if len(grids) >= GRID_CACHE:
                grids.pop(next(iter(grids)))
            grids[key] = self.at_wavenumber(k)
        return grids[key]

    def __call__(self, omega, k) -> np.ndarray:
        """Phasors per unit road amplitude, shape ``broadcast(omega, k) + (n_rows,)``."""
        return self.at_wavenumber(k)(omega)

    def split(self, H) -> dict[str, np.ndarray]:
        """The rows of each output in phasors ``H`` (shape ``S + (n_rows,)``), by output name.

        Returns
        -------
        dict of str to ndarray
            Shape ``S`` for a single-row output, ``S + (n_rows_of_output,)`` for ``travel``.
        """
        out = {}
        for name, sl in self.slices.items():
            part = H[..., sl]
            out[name] = part[..., 0] if part.shape[-1] == 1 and name != "travel" else part
        return out

    def _solve(self, omega, e, chunk: int = 20000) -> np.ndarray:
        """Batched ``np.linalg.solve`` of ``(jωI − A) x = B u`` (the robust fallback)."""
        shape = np.broadcast_shapes(omega.shape, e.shape[:-1])
        om = np.broadcast_to(omega, shape).reshape(-1)
        ee = np.broadcast_to(e, shape + e.shape[-1:]).reshape(-1, e.shape[-1])
        n = self.A.shape[0]
        out = np.empty((om.size, self.C.shape[0]), dtype=complex)
        eye = np.eye(n)
        for s in range(0, om.size, chunk):
            jw = 1j * om[s : s + chunk, None, None]
            u = ee[s : s + chunk]
            rhs = u @ self.Bw.T + jw[:, :, 0] * (u @ self.Bwd.T)  # (N, n)
            with np.errstate(divide="ignore", invalid="ignore"):
                try:
                    x = np.linalg.solve(jw * eye - self.A, rhs[..., None])[..., 0]
                except np.linalg.LinAlgError:
                    x = np.stack(
                        [_solve_or_inf(jw[j, 0, 0] * eye - self.A, rhs[j]) for j in range(len(u))]
                    )
            out[s : s + chunk] = x @ self.C.T + u @ self.Dw.T + jw[:, :, 0] * (u @ self.Dwd.T)
        return out.reshape(shape + (self.C.shape[0],))


def _solve_or_inf(M, b):
    try:
        return np.linalg.solve(M, b)
    except np.linalg.LinAlgError:
        return np.full(b.shape, complex(np.inf, np.nan))


def road_phasor(system, output="pitch", model=None, method="auto") -> RoadPhasor:
    """The :class:`RoadPhasor` of ``output`` (see the module notes), cached per linear model.

    Parameters
    ----------
    system : Vehicle or LinearModel
        The vehicle (its cached :func:`~tracksusp.linear.model.linear_model`) or the model.
    output : str or sequence of str
        A name from :func:`output_names`, or ``"travel"`` (every station's ``travel[i]`` row,
        for amplitude maxima); a sequence evaluates several outputs at once (their rows in
        :attr:`RoadPhasor.slices`).
    model : None, Model, dict or str
        See :func:`as_model` and :func:`~tracksusp.linear.cases.linear_case`.
    method : {"auto", "modal", "solve"}
        Modal evaluation (default when the eigenvectors are well conditioned) or batched solves.
    """
    lm, case = linear_case(system, model)
    key = output if isinstance(output, str) else tuple(output)
    if not isinstance(key, str):
        for name in key:
            if not isinstance(name, str):
                raise DesignError("output", name, "an output name such as 'pitch'")
    try:
        hash(key)
    except TypeError:
        raise DesignError("output", output, "an output name such as 'pitch'") from None
    return lm.memo(("phasor", key, case, method), lambda: RoadPhasor(lm, key, case, method))


def road_phasors(system, outputs, speed, wavelength, model=None, method="auto") -> dict:
    """Phasors of several outputs per unit road amplitude, in one modal evaluation.

    Parameters
    ----------
    system : Vehicle or LinearModel
    outputs : sequence of str
        Single-phasor outputs (not ``"travel"``), e.g. ``["pitch", "acc_driver", "defl[1]"]``.
    speed : float or array_like
        V (m/s), > 0.
    wavelength : float or array_like
        λ (m), > 0, broadcasting with ``speed``.
    model, method
        As in :func:`road_phasor`.

    Returns
    -------
    dict of str to ndarray of complex, shape ``broadcast(speed, wavelength)``
        ``H`` with ``y(t) = A·|H|·sin(ωt + ∠H)`` per output, ``ω = 2πV/λ``.
    """
    outputs = (outputs,) if isinstance(outputs, str) else tuple(outputs)
    for name in outputs:
        if name in AMPLITUDE_OUTPUTS:
            raise DesignError(
                "output", name, "a single-phasor output (use road_amplitude for the worst station)"
            )
    V = check_array("speed", speed, "m/s", positive=True)
    lam = check_array("wavelength", wavelength, "m", positive=True)
    ph = road_phasor(system, outputs, model, method)
    k = _TWO_PI / lam
    if V.ndim == 0 and k.ndim == 1:  # one speed over a grid (the spectral route): reuse the grid
        return ph.split(ph.on_grid(k)(k * V))
    return ph.split(ph(k * V, k))
