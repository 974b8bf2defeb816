"""Which hull model and which road case a frequency-domain analysis uses.

A :class:`Model` names the linear model (degrees of freedom, wheel model) and how the sine road
lies under the two tracks; :func:`linear_case` turns the ``(vehicle or LinearModel, model=)``
arguments every frequency-domain function takes into the one cached
:class:`~tracksusp.linear.model.LinearModel` and the road case.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_choice
from tracksusp.geometry import DOF_SETS
from tracksusp.linear.model import LinearModel, linear_model

__all__ = ["Model", "as_model", "linear_case", "TRACK_CASES", "WHEELS"]

#: Road cases by name: multipliers of the sine road under the left and right tracks.
TRACK_CASES = ("same", "anti", "left", "right")
#: Wheel models of :func:`tracksusp.lti.hull_model`.
WHEELS = ("rigid", "unsprung")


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
        check_choice("model.wheels", self.wheels, WHEELS)
        tracks = self.tracks
        if isinstance(tracks, str):
            check_choice("model.tracks", tracks, TRACK_CASES)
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
            if w in WHEELS:
                key, value = "wheels", w
            elif w in ("roll", "3dof"):
                key, value = "dofs", ("bounce", "pitch", "roll")
            elif w in ("pitch", "bounce-pitch", "2dof"):
                key, value = "dofs", ("bounce", "pitch")
            elif w in TRACK_CASES:
                key, value = "tracks", w
            else:
                raise DesignError(
                    "model",
                    spec,
                    "words from rigid, unsprung, roll, same, anti, left, right joined by '+'",
                )
            if key in kw:  # "rigid+roll+roll", "rigid+unsprung": said twice, or contradicting
                raise DesignError(
                    "model", spec, f"at most one word for the {key} ('{w}' is a second)"
                )
            kw[key] = value
        return Model(**kw)
    raise DesignError("model", spec, "None, a Model, a dict or a string such as 'roll+unsprung'")


def linear_case(system, model=None) -> tuple[LinearModel, Model]:
    """The cached linear model and the road case of a frequency-domain call.

    Parameters
    ----------
    system : Vehicle or LinearModel
        A vehicle (its model is :func:`~tracksusp.linear.model.linear_model` with the
        ``model``'s degrees of freedom and wheels) or a linear model itself.
    model : None, Model, dict or str
        See :func:`as_model`. With a :class:`LinearModel`, ``None`` means its own degrees of
        freedom and wheels with the road under both tracks; a given model must name the same
        degrees of freedom and wheels.

    Returns
    -------
    (LinearModel, Model)
    """
    if isinstance(system, LinearModel):
        if model is None:
            return system, Model(system.dofs, system.wheels)
        case = as_model(model)
        if (case.dofs, case.wheels) != (system.dofs, system.wheels):
            raise DesignError(
                "model",
                model,
                f"None or a road case of the given linear model (dofs {system.dofs}, "
                f"{system.wheels} wheels)",
            )
        return system, case
    case = as_model(model)
    return linear_model(system, case.dofs, case.wheels), case
