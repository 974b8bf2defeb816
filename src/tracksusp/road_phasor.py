"""Steady-state response of the hull models to a sine road, evaluated in modal form.

The road ``w(x) = A·sin(2πx/λ)`` lies under the tracks; station i is at road position
``x_CG + x_i`` with ``x_CG = V·t``, so it sees ``A·sin(ωt + k·x_i)`` with ``k = 2π/λ`` (rad/m) and
``ω = k·V`` (rad/s): the wheelbase filter is the exact phase ``e^{j·k·x_i}`` per station, with no
Padé approximation. Rigid-wheel models also take the road velocity ``ẇ_i = jω·w_i``.

A *phasor* ``H`` of an output ``y`` is per unit road amplitude ``A`` with the phase referenced to
the road under the CG: ``y(t) = A·|H|·sin(ωt + ∠H) = A·Im(H·e^{jωt})``.

The evaluation diagonalises the state matrix of :func:`tracksusp.lti.hull_model` once,
``A = V Λ V⁻¹``, so that ``C (jωI − A)⁻¹ B u + D u = Σ_i r_i(k) / (jω − λ_i) + d(k, ω)`` costs a
handful of complex operations per (speed, wavelength) point and broadcasts like numpy arrays.
If the eigenvector matrix is ill-conditioned (a nearly defective ``A``), batched linear solves
of the stacked ``(jωI − A)`` are used instead (``method="solve"`` forces them).

At an exact undamped resonance (``jω`` equal to a purely imaginary eigenvalue) the response is
unbounded: the value returned there is non-finite (``inf``/``nan``) or, after rounding, huge
(of the order of the response divided by machine epsilon) — never an exception. Modes
that the chosen output cannot see (or the road cannot excite) to rounding precision — e.g. the
exactly undamped wheel-hop combination of the M113's undamped stations 3 and 4 that leaves the
hull still — are dropped, since their residue is rounding noise divided by a rounding-noise
damping rate.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_choice
from tracksusp.geometry import DOF_SETS, hull_geometry
from tracksusp.lti import hull_model
from tracksusp.vehicle import Vehicle

__all__ = [
    "Model",
    "as_model",
    "output_names",
    "output_unit",
    "RoadPhasor",
    "road_phasor",
    "AMPLITUDE_OUTPUTS",
]

_TRACK_CASES = ("same", "anti", "left", "right")
_WHEELS = ("rigid", "unsprung")

#: Friendly output names and the ``hull_model`` labels they stand for.
ALIASES = {
    "bounce": "z",
    "pitch": "phi",
    "roll": "psi",
    "bounce_vel": "z_dot",
    "pitch_rate": "phi_dot",
    "roll_rate": "psi_dot",
    "bounce_acc": "z_acc",
    "pitch_acc": "phi_acc",
    "roll_acc": "psi_acc",
}

#: Outputs that only have an amplitude (a maximum over several phasors), not a phasor.
AMPLITUDE_OUTPUTS = ("travel",)

_UNITS = [
    (r"^(z|y[LR]?\[\d+\])$", "m"),
    (r"^(phi|psi)$", "rad"),
    (r"^(z_dot|y[LR]?_dot\[\d+\])$", "m/s"),
    (r"^(phi|psi)_dot$", "rad/s"),
    (r"^z_acc$", "m/s²"),
    (r"^(phi|psi)_acc$", "rad/s²"),
    (r"^defl[LR]?\[\d+\]$", "m"),
    (r"^defl_dot[LR]?\[\d+\]$", "m/s"),
    (r"^(force|contact)[LR]?\[\d+\]$", "N"),
    (r"^acc_.+$", "m/s²"),
    (r"^travel[LR]?(\[\d+\])?$", "1"),
]


@dataclass(frozen=True)
class Model:
    """Which hull model and which road case a frequency response uses.

    Parameters
    ----------
    dofs : tuple of str
        ``("bounce", "pitch")`` (default: the paper's coupled model) or
        ``("bounce", "pitch", "roll")``.
    wheels : {"rigid", "unsprung"}
        As in :func:`tracksusp.lti.hull_model`.
    tracks : str or (complex, complex)
        The road under the two tracks, as multipliers of the sine road ``A·sin(2πx/λ)``:
        ``"same"`` (both tracks, the only case of the bounce–pitch model), ``"anti"`` (left
        ``+1``, right ``−1``: pure roll excitation), ``"left"`` (left track only), ``"right"``,
        or a pair ``(τ_L, τ_R)`` of complex factors, e.g. ``(1, np.exp(1j*θ))`` for a right road
        shifted by the phase θ. The phase reference stays the unit road under the CG.
    """

    dofs: tuple[str, ...] = ("bounce", "pitch")
    wheels: str = "rigid"
    tracks: str | tuple[complex, complex] = "same"

    def __post_init__(self):
        dofs = tuple(self.dofs)
        if dofs not in DOF_SETS:
            raise DesignError(
                "model.dofs", self.dofs, "('bounce', 'pitch') or ('bounce', 'pitch', 'roll')"
            )
        object.__setattr__(self, "dofs", dofs)
        check_choice("model.wheels", self.wheels, _WHEELS)
        tracks = self.tracks
        if isinstance(tracks, str):
            check_choice("model.tracks", tracks, _TRACK_CASES)
        else:
            try:
                pair = tuple(complex(t) for t in tracks)
            except (TypeError, ValueError):
                pair = ()
            if len(pair) != 2 or not all(
                np.isfinite([p.real for p in pair] + [p.imag for p in pair])
            ):
                raise DesignError(
                    "model.tracks", tracks, "'same', 'anti', 'left', 'right' or (τ_L, τ_R)"
                )
            object.__setattr__(self, "tracks", pair)
            tracks = pair
        if len(dofs) == 2 and tracks != "same":
            raise DesignError(
                "model.tracks",
                tracks,
                "'same' for the bounce-pitch model (add 'roll' to dofs for other road cases)",
            )

    @property
    def roll(self) -> bool:
        """True for the model with roll (left and right corners)."""
        return len(self.dofs) == 3

    @property
    def track_factors(self) -> tuple[complex, complex]:
        """``(τ_L, τ_R)``: the road multipliers under the left and right tracks."""
        t = self.tracks
        if isinstance(t, tuple):
            return t
        return {"same": (1, 1), "anti": (1, -1), "left": (1, 0), "right": (0, 1)}[t]

    @property
    def label(self) -> str:
        """Short text such as ``"bounce-pitch, rigid wheels"`` or ``"roll, unsprung, anti"``."""
        text = ("bounce-pitch-roll" if self.roll else "bounce-pitch") + f", {self.wheels} wheels"
        if self.roll:
            t = self.tracks
            text += f", tracks {t}" if isinstance(t, str) else f", tracks τ={t}"
        return text


def as_model(spec=None) -> Model:
    """Normalise a ``model=`` argument to a :class:`Model`.

    Parameters
    ----------
    spec : None, Model, dict or str
        ``None`` → the default coupled bounce–pitch model with rigid wheels; a dict of
        :class:`Model` fields; or a string of ``+``-joined words: ``"rigid"``/``"unsprung"``,
        ``"roll"``, and a road case ``"same"``/``"anti"``/``"left"``/``"right"``
        (e.g. ``"roll+unsprung+anti"``).
    """
    if spec is None:
        return Model()
    if isinstance(spec, Model):
        return spec
    if isinstance(spec, dict):
        unknown = set(spec) - {"dofs", "wheels", "tracks"}
        if unknown:
            raise DesignError("model", spec, "a dict with keys dofs, wheels, tracks")
        return Model(**spec)
    if isinstance(spec, str):
        words = [w.strip() for w in spec.lower().replace(",", "+").split("+") if w.strip()]
        kw: dict = {}
        for w in words:
            if w in _WHEELS:
                kw["wheels"] = w
            elif w in ("roll", "3dof"):
                kw["dofs"] = ("bounce", "pitch", "roll")
            elif w in ("pitch", "bounce-pitch", "2dof"):
                kw["dofs"] = ("bounce", "pitch")
            elif w in _TRACK_CASES:
                kw["tracks"] = w
            else:
                raise DesignError(
                    "model",
                    spec,
                    "words from rigid, unsprung, roll, same, anti, left, right joined by '+'",
                )
        return Model(**kw)
    raise DesignError("model", spec, "None, a Model, a dict or a string such as 'roll+unsprung'")


def _base_labels(vehicle: Vehicle, model: Model) -> tuple[str, ...]:
    return tuple(hull_model(vehicle, model.dofs, model.wheels).output_labels)


def output_names(vehicle: Vehicle, model=None) -> tuple[str, ...]:
    """Every output name :func:`road_phasor` accepts for ``vehicle`` and ``model``.

    The ``hull_model`` output labels (``z``, ``phi``, ``z_acc``, ``defl[3]``, ``acc_driver``...),
    the friendly aliases (``bounce``, ``pitch``, ``bounce_acc``, ``pitch_acc``...; ``roll``...
    with roll), and ``travel[i]`` (``travelL[i]``/``travelR[i]`` with roll): the suspension
    deflection as a fraction of the station's available travel (see :func:`road_phasor`).
    """
    model = as_model(model)
    labels = _base_labels(vehicle, model)
    aliases = tuple(a for a, lab in ALIASES.items() if lab in labels)
    travel = tuple("travel" + lab[4:] for lab in labels if re.match(r"^defl[LR]?\[\d+\]$", lab))
    return aliases + labels + travel


def output_unit(output: str) -> str:
    """SI unit of an output (``"rad"``, ``"m/s²"``, ``"1"`` for travel fractions...)."""
    name = ALIASES.get(output, output)
    for pattern, unit in _UNITS:
        if re.match(pattern, name):
            return unit
    raise DesignError("output", output, "a known output name")


def _resolve(vehicle: Vehicle, model: Model, output: str, labels):
    """(label rows, scale per row) for an output; ``travel`` gives several rows."""
    if not isinstance(output, str):
        raise DesignError("output", output, "an output name such as 'pitch'")
    name = ALIASES.get(output, output)
    m = re.match(r"^travel([LR]?)(\[(\d+)\])?$", name)
    if m and (m.group(2) is not None or output == "travel"):
        side, idx = m.group(1), m.group(3)
        if output == "travel":
            rows = [lab for lab in labels if re.match(r"^defl[LR]?\[\d+\]$", lab)]
        else:
            rows = [f"defl{side}[{idx}]"]
            if rows[0] not in labels:
                _unknown(vehicle, model, output)
        scales = []
        for lab in rows:
            i = int(re.search(r"\[(\d+)\]", lab).group(1))
            st = vehicle.stations[i - 1]
            travel = min(st.jounce_travel, st.rebound_travel)
            if not np.isfinite(travel) or travel <= 0:
                raise DesignError(
                    f"vehicle.stations[{i}].jounce_travel/rebound_travel",
                    (st.jounce_travel, st.rebound_travel),
                    f"finite positive wheel travels for output {output!r}",
                )
            scales.append(1.0 / travel)
        return rows, np.array(scales)
    if name not in labels:
        _unknown(vehicle, model, output)
    return [name], np.ones(1)


def _unknown(vehicle, model, output):
    names = output_names(vehicle, model)
    hint = ""
    if model.roll and re.match(r"^(defl|defl_dot|force|contact|y|travel)\[\d+\]$", str(output)):
        hint = " (the roll model names sides: e.g. deflL[3], deflR[3])"
    shown = ", ".join(names[:12]) + ", ..."
    raise DesignError("output", output, f"one of {shown} or 'travel'{hint}")


class RoadPhasor:
    """Modal form of one or more output rows of a hull model under the sine road.

    Build it with :func:`road_phasor`. Calling it with angular frequency ``omega`` (rad/s) and
    wavenumber ``k = 2π/λ`` (rad/m), arrays broadcasting together, returns the phasors per unit
    road amplitude, shape ``broadcast(omega, k) + (n_rows,)``. ``omega = 0`` gives the static
    response (the hull resting on the road).

    Attributes
    ----------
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
        Road height and road velocity input columns (``Bwd`` zero for unsprung wheels).
    C, Dw, Dwd : ndarray
        Output rows (scaled), shapes (n_rows, n) and (n_rows, n_corners).
    x, tau : ndarray, shape (n_corners,)
        Corner positions from the CG (m) and road multipliers of their tracks.
    """

    def __init__(self, vehicle: Vehicle, output: str = "pitch", model=None, method="auto"):
        model = as_model(model)
        check_choice("method", method, ("auto", "modal", "solve"))
        self.model = model
        self.output = output
        sys = hull_model(vehicle, model.dofs, model.wheels)
        labels = list(sys.output_labels)
        rows, scale = _resolve(vehicle, model, output, labels)
        self.rows = tuple(rows)
        self.scale = scale
        idx = [labels.index(r) for r in rows]
        A = np.asarray(sys.A, dtype=float)
        B = np.asarray(sys.B, dtype=float)
        C = np.asarray(sys.C, dtype=float)[idx] * scale[:, None]
        D = np.asarray(sys.D, dtype=float)[idx] * scale[:, None]
        geo = hull_geometry(vehicle, model.dofs)
        nc = geo.n_corners
        tl, tr = model.track_factors
        tau = np.array(
            [tl if s == "left" else tr if s == "right" else 1.0 for s in geo.side], dtype=complex
        )
        self.x = geo.per_corner(vehicle.x)  # corner positions from the CG (m)
        self.tau = tau
        self.rigid = model.wheels == "rigid"
        Bw = B[:, :nc]
        Bwd = B[:, nc : 2 * nc] if self.rigid else np.zeros_like(Bw)
        Dw = D[:, :nc]
        Dwd = D[:, nc : 2 * nc] if self.rigid else np.zeros_like(Dw)
        self.A, self.Bw, self.Bwd, self.C, self.Dw, self.Dwd = A, Bw, Bwd, C, Dw, Dwd
        lam, V = np.linalg.eig(A)
        self.poles = lam
        cond = np.linalg.cond(V)
        self.method = "solve" if method == "solve" or (method == "auto" and cond > 1e8) else "modal"
        if self.method == "modal":
            Vinv = np.linalg.inv(V)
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
        e = self.road_pattern(k)  # (*Sk, nc)
        if self.method == "solve":
            return lambda omega: self._solve(np.asarray(omega, dtype=float), e)
        h = np.einsum("...c,pnc->...pn", e, self._Rw)  # (*Sk, p, n)
        const = np.einsum("...c,pc->...p", e, self._Rc)  # (*Sk, p)
        dvel = np.einsum("...c,pc->...p", e, self.Dwd)  # (*Sk, p)
        lam = self._lam
        active = self._active

        def evaluate(omega):
            jw = 1j * np.asarray(omega, dtype=float)[..., None]  # (*S, 1)
            out = const + jw * dvel
            with np.errstate(divide="ignore", invalid="ignore"):
                for i in active:
                    out = out + h[..., i] / (jw - lam[i])
            return out

        return evaluate

    def __call__(self, omega, k) -> np.ndarray:
        """Phasors per unit road amplitude, shape ``broadcast(omega, k) + (n_rows,)``."""
        return self.at_wavenumber(k)(omega)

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


def road_phasor(vehicle: Vehicle, output: str = "pitch", model=None, method="auto") -> RoadPhasor:
    """Build the :class:`RoadPhasor` of ``output`` for ``vehicle`` (see the module notes).

    Parameters
    ----------
    vehicle : Vehicle
    output : str
        A name from :func:`output_names`, or ``"travel"`` (every station's ``travel[i]`` row,
        for amplitude maxima).
    model : None, Model, dict or str
        See :func:`as_model`.
    method : {"auto", "modal", "solve"}
        Modal evaluation (default when the eigenvectors are well conditioned) or batched solves.
    """
    return RoadPhasor(vehicle, output, model, method)
