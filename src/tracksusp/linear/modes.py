"""Modes of the exact (coupled) hull models: natural frequencies, damping ratios, shapes.

A mode is named after the generalised coordinate that carries most of its kinetic energy
(``bounce``, ``pitch``, ``roll`` or ``wheel_hop``), so users can read "the pitch mode of the
coupled model" without assuming the decoupled approximation.

Both functions take a vehicle or a :class:`~tracksusp.linear.model.LinearModel`; the damped
modes come from the model's one eigen-decomposition (:attr:`LinearModel.eigen`) and are kept
with the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from tracksusp.errors import DesignError
from tracksusp.linear.model import LinearModel, linear_model

__all__ = ["Mode", "modes", "undamped_modes"]

_COORD_MODE = {"z": "bounce", "phi": "pitch", "psi": "roll"}


@dataclass(frozen=True)
class Mode:
    """One vibration mode.

    Attributes
    ----------
    name : str
        ``"bounce"``, ``"pitch"``, ``"roll"`` or ``"wheel_hop"`` (dominant kinetic energy).
    natural_frequency : float
        Undamped natural frequency |λ| (rad/s) of the damped system's eigenvalue λ.
    damped_frequency : float
        Im λ (rad/s).
    damping_ratio : float
        ζ = −Re λ / |λ|.
    shape : ndarray, shape (n_p,)
        Displacement mode shape (complex), normalised to unit largest component.
    energy_fraction : float
        Share of the mode's kinetic energy in the coordinate it is named after.
    """

    name: str
    natural_frequency: float
    damped_frequency: float
    damping_ratio: float
    shape: np.ndarray
    energy_fraction: float

    @property
    def frequency_hz(self) -> float:
        """Undamped natural frequency (Hz)."""
        return self.natural_frequency / (2 * np.pi)

    @property
    def damped_frequency_hz(self) -> float:
        """Damped natural frequency (Hz)."""
        return self.damped_frequency / (2 * np.pi)


def _label(coords, M, shape) -> tuple[str, float]:
    energy = np.real(np.conj(shape) * (M @ shape))
    energy = np.abs(energy) / max(np.abs(energy).sum(), 1e-300)
    hull = [k for k, c in enumerate(coords) if c in _COORD_MODE]
    wheel = [k for k, c in enumerate(coords) if c not in _COORD_MODE]
    if wheel and energy[wheel].sum() > energy[hull].sum():
        return "wheel_hop", float(energy[wheel].sum())
    k = max(hull, key=lambda j: energy[j])
    return _COORD_MODE[coords[k]], float(energy[k])


def _linear(system, dofs, wheels) -> LinearModel:
    """The linear model of ``system`` (a Vehicle or a LinearModel) with these options."""
    if isinstance(system, LinearModel):
        if (dofs is not None and tuple(dofs) != system.dofs) or (
            wheels is not None and wheels != system.wheels
        ):
            raise DesignError(
                "dofs/wheels",
                (dofs, wheels),
                f"None or the linear model's own ({system.dofs}, {system.wheels!r})",
            )
        return system
    return linear_model(system, ("bounce", "pitch") if dofs is None else dofs, wheels or "rigid")


def modes(system, dofs=None, wheels: str | None = None) -> tuple[Mode, ...]:
    """Damped modes of the coupled hull model, sorted by natural frequency.

    Overdamped (real) eigenvalue pairs are reported with damping ratio ≥ 1 and damped
    frequency 0.

    Parameters
    ----------
    system : Vehicle or LinearModel
    dofs, wheels
        As in :func:`tracksusp.lti.hull_model` (default ``("bounce", "pitch")``, ``"rigid"``);
        for a LinearModel, None or its own.
    """
    lm = _linear(system, dofs, wheels)
    return lm.memo(("modes",), lambda: _modes(lm))


def _modes(lm: LinearModel) -> tuple[Mode, ...]:
    hm = lm.matrices
    n = hm.M.shape[0]
    eig = lm.eigen
    lam, vec = eig.values, eig.vectors
    out = []
    used = np.zeros(len(lam), bool)
    for k in np.argsort(np.abs(lam)):
        if used[k] or lam[k].imag < -1e-12:
            continue
        used[k] = True
        if abs(lam[k].imag) <= 1e-12:  # real root: pair it with the nearest other real root
            others = [
                j for j in np.argsort(np.abs(lam)) if not used[j] and abs(lam[j].imag) <= 1e-12
            ]
            if others:
                used[others[0]] = True
            wn = (
                float(np.sqrt(abs(lam[k].real * lam[others[0]].real)))
                if others
                else abs(lam[k].real)
            )
            zeta = float(
                -(lam[k].real + (lam[others[0]].real if others else lam[k].real)) / (2 * wn)
            )
            wd = 0.0
        else:
            wn = float(abs(lam[k]))
            zeta = float(-lam[k].real / wn)
            wd = float(lam[k].imag)
            # mark the conjugate
            conj = np.argmin(np.abs(lam - np.conj(lam[k])) + used * 1e300)
            used[conj] = True
        shape = vec[:n, k]
        shape = shape / shape[np.argmax(np.abs(shape))]
        name, frac = _label(hm.coords, hm.M, shape)
        out.append(Mode(name, wn, wd, zeta, shape, frac))
    return tuple(sorted(out, key=lambda m: m.natural_frequency))


def undamped_modes(system, dofs=None, wheels: str | None = None):
    """Undamped natural frequencies (rad/s) and mode shapes from ``K φ = ω² M φ``.

    Parameters
    ----------
    system : Vehicle or LinearModel
    dofs, wheels
        As in :func:`modes`.

    Returns
    -------
    omega : ndarray, shape (n_p,)
        Ascending natural frequencies (rad/s).
    shapes : ndarray, shape (n_p, n_p)
        Mass-normalised mode shapes as columns.
    names : tuple of str
        Mode names by dominant kinetic energy.
    """
    hm = _linear(system, dofs, wheels).matrices
    w2, vec = scipy.linalg.eigh(hm.K, hm.M)
    names = tuple(_label(hm.coords, hm.M, vec[:, k])[0] for k in range(len(w2)))
    return np.sqrt(np.clip(w2, 0.0, None)), vec, names
