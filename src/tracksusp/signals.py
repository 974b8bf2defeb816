"""The one signal vocabulary: names of hull-model outputs and trajectory signals, their aliases
and their SI units.

Canonical names are the output labels of :func:`tracksusp.lti.hull_model` (``z``, ``phi``,
``psi``, ``z_dot``, ``phi_acc``, ``defl[3]``, ``deflL[3]``, ``acc_driver``...) and the extra
signals of a time simulation (``force_total[i]``, ``lift_off[i]``, ``u[i]``...). People may
use the friendly names of :data:`ALIASES` anywhere a signal is named (frequency response,
trajectories, metrics): ``pitch`` for ``phi``, ``pitch_rate`` (or ``pitch_dot``) for
``phi_dot``, ``bounce_acc`` for ``z_acc``...

============================ ======================================================= =========
name                         meaning                                                 unit
============================ ======================================================= =========
``z``, ``phi``, ``psi``      bounce (up), pitch (nose up), roll (right side down)    m, rad
``y[i]``                     road-wheel displacement (unsprung wheels)               m
``*_dot``                    rates of the above                                      m/s, rad/s
``z_acc``, ``phi_acc``...    accelerations                                           m/s², rad/s²
``w[i]``, ``wdot[i]``        road height and its time rate under station i           m, m/s
``u[i]``, ``u_cmd[i]``       actuator force per side (+ pushes the hull up), command N
``defl[i]``, ``defl_dot[i]`` suspension deflection (extension +) and its rate       m, m/s
``force[i]``                 dynamic suspension force on the hull per side           N
``c_damper[i]``              semi-active damper coefficient (``c_cmd[i]``: command)  N·s/m
``damper_power[i]``          semi-active damper's mechanical power F·ḋ (≤ 0)         W
``contact[i]``               dynamic track-ground contact force per side             N
                             (unsprung: ``k_t·(w − y) + c_t·(ẇ − ẏ)``)
``s_spring[i]``              spring compression of a rigid wheel that may hang        m
                             (nonlinear plant, from unloaded)
``force_total[i]``...        absolute forces (``contact_total[i]`` likewise)         N
``lift_off[i]``              1 while the wheel is off the ground                     1
``bump_stop[i]``             +1 on the bump stop, -1 on the rebound stop             1
``acc_NAME``                 vertical acceleration at crew point NAME                m/s²
``travel[i]``                deflection as a fraction of the travel to the stop     1
============================ ======================================================= =========

The roll model names sides after the base name: ``deflL[3]``, ``wR[1]``, ``yL_dot[2]``.
"""

from __future__ import annotations

import re

from tracksusp.errors import DesignError

__all__ = ["ALIASES", "canonical", "unit", "is_angle"]

#: Friendly name -> canonical signal name. Both ``_rate`` and ``_dot`` spellings are accepted.
ALIASES: dict[str, str] = {
    "bounce": "z",
    "pitch": "phi",
    "roll": "psi",
    "bounce_vel": "z_dot",
    "bounce_dot": "z_dot",
    "bounce_rate": "z_dot",
    "pitch_rate": "phi_dot",
    "pitch_dot": "phi_dot",
    "roll_rate": "psi_dot",
    "roll_dot": "psi_dot",
    "bounce_acc": "z_acc",
    "pitch_acc": "phi_acc",
    "roll_acc": "psi_acc",
}

_SIDE = r"[LR]?"
_IDX = r"\[\d+\]"
_UNITS: list[tuple[re.Pattern, str]] = [
    (re.compile(p), u)
    for p, u in [
        (rf"^(z|y{_SIDE}{_IDX})$", "m"),
        (r"^(phi|psi)$", "rad"),
        (rf"^(z_dot|y{_SIDE}_dot{_IDX})$", "m/s"),
        (r"^(phi|psi)_dot$", "rad/s"),
        (rf"^(z_acc|y{_SIDE}_acc{_IDX})$", "m/s²"),
        (r"^(phi|psi)_acc$", "rad/s²"),
        (rf"^w{_SIDE}{_IDX}$", "m"),
        (rf"^wdot{_SIDE}{_IDX}$", "m/s"),
        (rf"^defl{_SIDE}{_IDX}$", "m"),
        (rf"^defl_dot{_SIDE}{_IDX}$", "m/s"),
        (
            rf"^(force|contact|force_total|contact_total|u|u_cmd|spring_force|damper_force"
            rf"|stop_force|f_act){_SIDE}{_IDX}$",
            "N",
        ),
        (rf"^s_spring{_SIDE}{_IDX}$", "m"),
        (rf"^(c_damper|c_cmd){_SIDE}{_IDX}$", "N·s/m"),
        (rf"^damper_power{_SIDE}{_IDX}$", "W"),
        (rf"^(lift_off|bump_stop){_SIDE}{_IDX}$", "1"),
        (r"^acc_.+$", "m/s²"),
        (rf"^travel{_SIDE}({_IDX})?$", "1"),
    ]
]


def canonical(name: str) -> str:
    """The canonical signal name of ``name`` (an alias is resolved, anything else returned)."""
    return ALIASES.get(name, name)


def unit(name: str) -> str:
    """SI unit of a signal or output (``"rad"``, ``"m/s²"``, ``"1"`` for fractions...).

    Raises
    ------
    DesignError
        ``name`` is not a signal of the vocabulary.
    """
    if not isinstance(name, str):
        raise DesignError("output", name, "a signal name such as 'pitch'")
    c = canonical(name)
    for pattern, u in _UNITS:
        if pattern.match(c):
            return u
    raise DesignError("output", name, "a known signal name (see tracksusp.signals)")


def is_angle(name: str) -> bool:
    """True for the signals measured in radians (pitch, roll): shown in degrees to people."""
    try:
        return unit(name) == "rad"
    except DesignError:
        return False
