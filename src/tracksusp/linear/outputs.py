"""Output names of the frequency-domain analyses: hull-model labels, aliases and travel fractions.

Outputs are the labels of :func:`tracksusp.lti.hull_model` (``z``, ``phi``, ``z_acc``,
``acc_driver``, ``defl[3]``; ``deflL[3]``/``deflR[3]`` with roll), the friendly aliases of
:data:`tracksusp.signals.ALIASES` (``pitch``, ``bounce_acc``, ``pitch_rate``...), and
``travel[i]``: ``defl[i]`` divided by the station's available travel
``min(jounce_travel, rebound_travel)``. ``travel`` alone (amplitude functions only) stands for
every station's row, of which the worst is taken. Units come from :func:`tracksusp.signals.unit`.
"""

from __future__ import annotations

import re

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.linear.cases import Model, linear_case
from tracksusp.linear.model import LinearModel
from tracksusp.signals import ALIASES, canonical, unit

__all__ = ["output_names", "output_unit", "output_rows", "AMPLITUDE_OUTPUTS"]

#: Outputs that only have an amplitude (a maximum over several phasors), not a phasor.
AMPLITUDE_OUTPUTS = ("travel",)

_DEFL = re.compile(r"^defl[LR]?\[\d+\]$")
_TRAVEL = re.compile(r"^travel([LR]?)(\[(\d+)\])?$")


def output_names(system, model=None) -> tuple[str, ...]:
    """Every output name :func:`tracksusp.linear.phasor.road_phasor` accepts.

    Parameters
    ----------
    system : Vehicle or LinearModel
    model : None, Model, dict or str
        See :func:`tracksusp.linear.cases.as_model`.

    Returns
    -------
    tuple of str
        The aliases that name an output of the model, the ``hull_model`` output labels and
        ``travel[i]`` (``travelL[i]``/``travelR[i]`` with roll).
    """
    lm, _ = linear_case(system, model)
    labels = lm.output_labels
    aliases = tuple(a for a, lab in ALIASES.items() if lab in labels)
    travel = tuple("travel" + lab[4:] for lab in labels if _DEFL.match(lab))
    return aliases + labels + travel


def output_unit(output: str) -> str:
    """SI unit of an output (``"rad"``, ``"m/s²"``, ``"1"`` for travel fractions...)."""
    return unit(output)


def output_rows(lm: LinearModel, case: Model, output: str) -> tuple[list[str], np.ndarray]:
    """The ``hull_model`` output rows an output stands for, and a scale per row.

    Returns
    -------
    rows : list of str
        One label, or several for ``"travel"`` (every deflection row).
    scale : ndarray, shape (n_rows,)
        1, or 1/travel (1/m) for the ``travel`` outputs.

    Raises
    ------
    DesignError
        An unknown output, or a ``travel`` output of a station without finite travels.
    """
    if not isinstance(output, str):
        raise DesignError("output", output, "an output name such as 'pitch'")
    labels = lm.output_labels
    vehicle = lm.vehicle
    name = canonical(output)
    m = _TRAVEL.match(name)
    if m and (m.group(2) is not None or output == "travel"):
        side, idx = m.group(1), m.group(3)
        if output == "travel":
            rows = [lab for lab in labels if _DEFL.match(lab)]
        else:
            rows = [f"defl{side}[{idx}]"]
            if rows[0] not in labels:
                _unknown(lm, case, output)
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
        _unknown(lm, case, output)
    return [name], np.ones(1)


def _unknown(lm, case, output):
    names = output_names(lm, case)
    hint = ""
    if case.roll and re.match(r"^(defl|defl_dot|force|contact|y|travel)\[\d+\]$", str(output)):
        hint = " (the roll model names sides: e.g. deflL[3], deflR[3])"
    shown = ", ".join(names[:12]) + ", ..."
    raise DesignError("output", output, f"one of {shown} or 'travel'{hint}")
