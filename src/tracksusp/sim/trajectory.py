"""The result of a time simulation: time, named signals (SI) and run metadata.

Signal names follow :mod:`tracksusp.lti` (``z``, ``phi``, ``psi``, ``z_dot``, ``z_acc``,
``defl[i]``, ``force[i]``, ``acc_driver``, ...; the roll model writes ``deflL[1]``/``deflR[1]``)
and the one signal vocabulary of :mod:`tracksusp.signals`: its aliases (``bounce`` → ``z``,
``pitch`` → ``phi``, ``pitch_rate`` → ``phi_dot``...) are accepted wherever a signal is named,
and its units label :meth:`Trajectory.to_pandas`. Hull coordinates, deflections and forces
named like the LTI outputs are deviations from static equilibrium; the ``*_total`` signals are
absolute. See :func:`tracksusp.sim.simulate` for the full list.

In python-control's manner (``TimeResponseData``) a trajectory is data with views:
:meth:`Trajectory.to_pandas` (time index, units in ``attrs``) and :meth:`Trajectory.plot`
(a :class:`matplotlib.figure.Figure` drawn by :func:`tracksusp.plots.time.plot_trajectory`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.fileio import atomic_path
from tracksusp.plots.time import plot_trajectory
from tracksusp.signals import canonical, unit

__all__ = ["Trajectory"]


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
    >>> traj.to_pandas().attrs["units"]["phi"]   # 'rad', doctest: +SKIP
    >>> fig = traj.plot(signals=("pitch", "defl"))  # doctest: +SKIP
    """

    def __init__(self, t, names: Iterable[str], data, meta: Mapping[str, Any] | None = None):
        self.t = np.asarray(t, dtype=float)
        self._names = tuple(names)
        # kept in the order given (the compiled outputs are Fortran-ordered: no full copy);
        # each signal is made contiguous on first access
        self._data = np.asarray(data, dtype=float)
        self._rows: dict[int, np.ndarray] = {}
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
        alias = canonical(name)
        if alias in self._index:
            return alias
        raise KeyError(
            f"no signal {name!r}; available: {', '.join(self._names[:12])}"
            + (", ..." if len(self._names) > 12 else "")
        )

    def __getitem__(self, name: str) -> np.ndarray:
        """The signal ``name`` (or an alias such as ``"pitch"``), shape (n_t,), read-only."""
        i = self._index[self._resolve(name)]
        row = self._rows.get(i)
        if row is None:
            row = np.ascontiguousarray(self._data[i]).view()
            row.flags.writeable = False
            self._rows[i] = row
        return row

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

    def units(self, signals: Iterable[str] | None = None) -> dict[str, str | None]:
        """SI unit of each signal (:func:`tracksusp.signals.unit`; ``None`` for a signal the
        vocabulary does not know), keyed by canonical name."""
        names = self._names if signals is None else tuple(self._resolve(s) for s in signals)
        return {n: _unit_or_none(n) for n in names}

    # -- export -----------------------------------------------------------------------------
    def to_pandas(self, signals: Iterable[str] | None = None):
        """The signals as a :class:`pandas.DataFrame` indexed by time.

        Parameters
        ----------
        signals : iterable of str, optional
            Signal names or aliases (default: every signal, in storage order).

        Returns
        -------
        pandas.DataFrame, shape (n_t, n_signals)
            Index ``t`` (s); one column per signal, named canonically (SI). ``attrs["units"]``
            maps each column (and ``"t"``) to its unit (:func:`tracksusp.signals.unit`, e.g.
            ``"rad"`` for ``phi``, ``"m/s²"`` for ``z_acc``, ``"N"`` for ``u[2]``);
            ``attrs["meta"]`` is a copy of :attr:`meta`.
        """
        import pandas as pd  # pandas is only needed for the export

        names = self._names if signals is None else tuple(self._resolve(s) for s in signals)
        names = tuple(dict.fromkeys(names))  # an alias and its signal name one column
        frame = pd.DataFrame(
            {n: self._data[self._index[n]] for n in names},
            index=pd.Index(self.t, name="t"),
            columns=list(names),
        )
        frame.attrs["units"] = {"t": "s", **self.units(names)}
        frame.attrs["meta"] = dict(self.meta)
        return frame

    def to_frame(self, signals: Iterable[str] | None = None):
        """A :class:`pandas.DataFrame` with a ``t`` column and one column per signal (the
        layout of :meth:`to_csv`; :meth:`to_pandas` indexes by time instead)."""
        frame = self.to_pandas(signals).reset_index()
        frame.attrs = {}
        return frame

    def plot(self, signals=("pitch", "bounce", "acc_driver"), title: str | None = None):
        """Stacked time histories of ``signals`` (:func:`tracksusp.plots.time.plot_trajectory`).

        Parameters
        ----------
        signals : sequence of str
            Signal names or aliases; a base name such as ``"defl"`` draws every corner's signal
            on one axis.
        title : str, optional
            Figure title (default: model, speed and road from :attr:`meta`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        return plot_trajectory(self, signals, title=title)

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


def _unit_or_none(name: str) -> str | None:
    try:
        return unit(name)
    except DesignError:
        return None
