"""The result of a time simulation: time, named signals (SI) and run metadata.

Signal names follow :mod:`tracksusp.lti` (``z``, ``phi``, ``psi``, ``z_dot``, ``z_acc``,
``defl[i]``, ``force[i]``, ``acc_driver``, ...; the roll model writes ``deflL[1]``/``deflR[1]``)
with the aliases ``bounce`` → ``z``, ``pitch`` → ``phi``, ``roll`` → ``psi``. Hull coordinates,
deflections and forces named like the LTI outputs are deviations from static equilibrium; the
``*_total`` signals are absolute. See :func:`tracksusp.simulate.simulate` for the full list.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.fileio import atomic_path

__all__ = ["Trajectory", "ALIASES"]

#: Alternative names accepted by :meth:`Trajectory.__getitem__`.
ALIASES = {
    "bounce": "z",
    "pitch": "phi",
    "roll": "psi",
    "bounce_dot": "z_dot",
    "pitch_dot": "phi_dot",
    "roll_dot": "psi_dot",
    "bounce_acc": "z_acc",
    "pitch_acc": "phi_acc",
    "roll_acc": "psi_acc",
}


class Trajectory:
    """Time history of a simulation.

    Parameters
    ----------
    t : ndarray, shape (n_t,)
        Time (s).
    names : sequence of str
        Signal names.
    data : ndarray, shape (n_signals, n_t)
        One row per signal, SI units.
    meta : dict, optional
        Run description (model, speed, road, integration step, controller statistics...).

    Examples
    --------
    >>> traj["pitch"]            # doctest: +SKIP
    >>> traj.stack("defl")       # (n_t, n_corners) deflections, doctest: +SKIP
    """

    def __init__(self, t, names: Iterable[str], data, meta: Mapping[str, Any] | None = None):
        self.t = np.asarray(t, dtype=float)
        self._names = tuple(names)
        self._data = np.ascontiguousarray(data, dtype=float)
        if self._data.shape != (len(self._names), self.t.size):
            raise DesignError(
                "data", self._data.shape, f"shape ({len(self._names)}, {self.t.size})"
            )
        self._index = {n: i for i, n in enumerate(self._names)}
        self.meta: dict[str, Any] = dict(meta or {})

    # -- access -----------------------------------------------------------------------------
    @property
    def signals(self) -> tuple[str, ...]:
        """Signal names, in storage order."""
        return self._names

    def _resolve(self, name: str) -> str:
        if name in self._index:
            return name
        alias = ALIASES.get(name)
        if alias is not None and alias in self._index:
            return alias
        raise KeyError(
            f"no signal {name!r}; available: {', '.join(self._names[:12])}"
            + (", ..." if len(self._names) > 12 else "")
        )

    def __getitem__(self, name: str) -> np.ndarray:
        """The signal ``name`` (or an alias such as ``"pitch"``), shape (n_t,), read-only."""
        row = self._data[self._index[self._resolve(name)]]
        view = row.view()
        view.flags.writeable = False
        return view

    def __contains__(self, name: object) -> bool:
        try:
            self._resolve(name)  # type: ignore[arg-type]
        except (KeyError, TypeError):
            return False
        return True

    def __len__(self) -> int:
        return self.t.size

    def __repr__(self) -> str:
        model = self.meta.get("model", "?")
        return (
            f"Trajectory({self.t.size} samples, {self.t[-1] if self.t.size else 0:.4g} s, "
            f"{len(self._names)} signals, model={model!r})"
        )

    def names_like(self, base: str) -> tuple[str, ...]:
        """Per-corner signal names of ``base`` (``"defl"`` → ``defl[1]``..., or
        ``deflL[1]``... ``deflR[5]`` for the roll model), in corner order."""
        out = []
        for n in self._names:
            if n.startswith(base) and len(n) > len(base):
                rest = n[len(base) :]
                if rest[0] == "[" or (rest[0] in "LR" and rest[1:2] == "["):
                    out.append(n)
        return tuple(out)

    def stack(self, base: str) -> np.ndarray:
        """Per-corner signals of ``base`` as an array of shape (n_t, n_corners)."""
        names = self.names_like(base)
        if not names:
            raise KeyError(f"no per-corner signals named {base}[...]")
        return np.stack([self[n] for n in names], axis=1)

    @property
    def dt(self) -> float:
        """Output step (s)."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0

    # -- export -----------------------------------------------------------------------------
    def to_frame(self, signals: Iterable[str] | None = None):
        """A :class:`pandas.DataFrame` with a ``t`` column and one column per signal."""
        import pandas as pd

        names = self._names if signals is None else tuple(self._resolve(s) for s in signals)
        cols = {"t": self.t}
        for n in names:
            cols[n] = self._data[self._index[n]]
        return pd.DataFrame(cols)

    def to_csv(self, path, signals: Iterable[str] | None = None) -> None:
        """Write ``t`` and the signals (all by default) as CSV, atomically.

        The header row holds the names; units are SI (s, m, rad, m/s, N, m/s²).
        """
        frame = self.to_frame(signals)
        with atomic_path(path) as tmp:
            frame.to_csv(tmp, index=False, float_format="%.9g")

    def summary(self, signals: Iterable[str] | None = None) -> dict[str, dict[str, float]]:
        """r.m.s., peak |value|, min and max of the chosen signals (default: hull signals and
        crew accelerations)."""
        if signals is None:
            signals = [
                n
                for n in self._names
                if n in ("z", "phi", "psi", "z_acc", "phi_acc", "psi_acc") or n.startswith("acc_")
            ]
        out = {}
        for n in signals:
            v = self[n]
            out[n] = {
                "rms": float(np.sqrt(np.mean(v**2))),
                "peak": float(np.max(np.abs(v))),
                "min": float(np.min(v)),
                "max": float(np.max(v)),
            }
        return out
