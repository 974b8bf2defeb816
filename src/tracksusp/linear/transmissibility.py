"""Exact steady-state response to a sine road: phasors, transmissibility and Bode data.

The road is the paper's ``w(x) = (h/2)·sin(2πx/λ)`` under both tracks (other road cases for the
roll model: see :class:`~tracksusp.linear.cases.Model`). Station i, at ``x_CG + x_i`` with
``x_CG = V·t``, sees ``A·sin(ωt + 2πx_i/λ)``, ``ω = 2πV/λ``: each station's phase is exact (the
wheelbase filter), with no Padé approximation. All responses are *per unit road amplitude*
``A = h/2`` with the phase referenced to the road under the CG::

    y(t) = A·|H|·sin(ωt + ∠H)        (H = road_response(...))

Every function takes a vehicle or a :class:`~tracksusp.linear.model.LinearModel` and evaluates
the one steady-state solver, :mod:`tracksusp.linear.phasor` (modal, vectorised), on the cached
linear model. Resonance speeds, critical speed bands and avoidance-chart maps live in
:mod:`tracksusp.linear.bands`.

Outputs are named as in :func:`tracksusp.lti.hull_model` (``z``, ``phi``, ``z_acc``,
``phi_acc``, ``acc_driver``, ``defl[3]``; ``deflL[3]``/``deflR[3]`` with roll) or by the friendly
names of :mod:`tracksusp.signals` (``bounce`` (m/m), ``pitch`` (rad/m), ``roll``, ``bounce_acc``
(m/s² per m), ``pitch_acc``, ``roll_acc``, ``bounce_vel``, ``pitch_rate``...); ``travel[i]`` is
``defl[i]`` divided by the station's available travel ``min(jounce_travel, rebound_travel)``
(the nearer stop binds for a sine swinging about static equilibrium), so ``|travel[i]|·A = 1``
means the wheel just reaches a stop. ``travel`` alone (amplitude functions only) is the worst
station.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from tracksusp.errors import DesignError, check_array, check_choice, check_positive
from tracksusp.linear.cases import Model, linear_case
from tracksusp.linear.outputs import AMPLITUDE_OUTPUTS, output_unit
from tracksusp.linear.phasor import road_phasor

__all__ = [
    "road_response",
    "road_amplitude",
    "Transmissibility",
    "transmissibility",
    "speed_sweep",
    "station_system",
    "station_frequency_response",
    "response_table",
]

_TWO_PI = 2.0 * np.pi


def _speed_wavelength(speed, wavelength):
    V = check_array("speed", speed, "m/s", positive=True)
    lam = check_array("wavelength", wavelength, "m", positive=True)
    try:
        np.broadcast_shapes(V.shape, lam.shape)
    except ValueError:
        raise DesignError(
            "speed/wavelength", (V.shape, lam.shape), "array shapes that broadcast together"
        ) from None
    return V, lam


def road_response(
    system, speed, wavelength, output: str = "pitch", model=None, method: str = "auto"
):
    """Complex steady-state phasor of ``output`` per unit road amplitude on a sine road.

    Parameters
    ----------
    system : Vehicle or LinearModel
    speed : array_like
        Vehicle speed V (m/s), > 0.
    wavelength : array_like
        Road wavelength λ (m), > 0; broadcasts with ``speed`` (scalars, 1-D, or e.g.
        ``speed[:, None]`` with ``wavelength[None, :]`` for a speed × wavelength grid).
    output : str
        Output name (module notes): ``"pitch"`` (rad/m), ``"bounce"`` (m/m), ``"bounce_acc"``,
        ``"pitch_acc"``, ``"acc_driver"``, ``"defl[3]"``, ``"travel[3]"``...
    model : None, Model, dict or str
        Hull model and road case (default: coupled bounce–pitch, rigid wheels, both tracks);
        e.g. ``"roll+unsprung+anti"``. See :func:`~tracksusp.linear.cases.as_model`.
    method : {"auto", "modal", "solve"}
        Evaluation method (modal unless the eigenvectors are ill-conditioned).

    Returns
    -------
    complex or ndarray of complex, shape ``broadcast(speed, wavelength)``
        ``H`` with ``y(t) = A·|H|·sin(ωt + ∠H)``, ``ω = 2πV/λ``, in the output's SI unit per m
        of road amplitude. At an exact undamped resonance: non-finite or huge (~1/eps).
    """
    V, lam = _speed_wavelength(speed, wavelength)
    if output in AMPLITUDE_OUTPUTS:
        raise DesignError(
            "output", output, "a single-phasor output (use road_amplitude for the worst station)"
        )
    ph = road_phasor(system, output, model, method)
    k = _TWO_PI / lam
    out = ph(k * V, k)[..., 0]
    return out[()]


def road_amplitude(
    system, speed, wavelength, height, output: str = "pitch", model=None
) -> np.ndarray:
    """Steady-state amplitude of ``output`` on the road of full height ``height``.

    ``|H|·h/2`` in the output's SI unit (rad for pitch, m/s² for accelerations, a fraction of
    the available travel for ``travel[i]``); for ``output="travel"`` the largest over the
    stations (and sides).

    Parameters
    ----------
    system : Vehicle or LinearModel
    speed, wavelength : array_like
        As in :func:`road_response` (m/s, m).
    height : float
        The paper's full (peak-to-peak) road height h (m), > 0.

    Returns
    -------
    float or ndarray, shape ``broadcast(speed, wavelength)``
    """
    V, lam = _speed_wavelength(speed, wavelength)
    h = check_positive("height", height, "m")
    ph = road_phasor(system, output, model)
    k = _TWO_PI / lam
    amp = np.max(np.abs(ph(k * V, k)), axis=-1) * (0.5 * h)
    return amp[()]


@dataclass(frozen=True)
class Transmissibility:
    """Road transmissibility of one output along a line of (speed, wavelength) points.

    Either at a fixed speed (against frequency, wavelength or spatial frequency, from
    :func:`transmissibility`) or at a fixed wavelength against speed (:func:`speed_sweep`).

    Attributes
    ----------
    output : str
    unit : str
        Unit of :attr:`response` (output unit per metre of road amplitude, e.g. ``"rad/m"``).
    axis : str
        The abscissa it was requested on: ``"frequency"``, ``"wavelength"``,
        ``"spatial_frequency"`` or ``"speed"``.
    fixed : str
        ``"speed"`` or ``"wavelength"``: what is constant along the curve.
    speed : ndarray, shape (n,)
        V (m/s).
    frequency : ndarray, shape (n,)
        Excitation frequency f = V/λ (Hz).
    wavelength : ndarray, shape (n,)
        λ (m).
    spatial_frequency : ndarray, shape (n,)
        n = 1/λ (cycles/m).
    response : ndarray of complex, shape (n,)
        Phasor per unit road amplitude (see :func:`road_response`).
    model : Model
    """

    output: str
    unit: str
    axis: str
    fixed: str
    speed: np.ndarray
    frequency: np.ndarray
    wavelength: np.ndarray
    spatial_frequency: np.ndarray
    response: np.ndarray
    model: Model

    @property
    def magnitude(self) -> np.ndarray:
        """|H| (output unit per m of road amplitude)."""
        return np.abs(self.response)

    @property
    def phase(self) -> np.ndarray:
        """∠H (rad), relative to the road under the CG, unwrapped along the abscissa."""
        return np.unwrap(np.angle(self.response))

    @property
    def abscissa(self) -> np.ndarray:
        """The values of :attr:`axis`."""
        return getattr(self, self.axis)

    @property
    def fixed_value(self) -> float:
        """The constant speed (m/s) or wavelength (m)."""
        return float(getattr(self, self.fixed)[0])

    def frd(self) -> control.FrequencyResponseData:
        """The whole-vehicle response as a python-control ``FrequencyResponseData``.

        Frequencies ω = 2πf (rad/s), ascending; input ``"w"`` (road under the CG, the station
        delays inside), output :attr:`output`. Use ``.plot()`` or ``control.bode_plot`` on it.
        """
        order = np.argsort(self.frequency)
        what = "m/s" if self.fixed == "speed" else "m"
        return control.FrequencyResponseData(
            self.response[order][None, None, :],
            _TWO_PI * self.frequency[order],
            inputs=["w"],
            outputs=[self.output],
            name=f"road, {self.fixed} {self.fixed_value:g} {what}".replace(".", "_"),
        )


def _curve(system, V, lam, axis, fixed, output, model) -> Transmissibility:
    lm, model = linear_case(system, model)
    H = np.atleast_1d(road_response(lm, V, lam, output, model))
    V, lam = np.broadcast_arrays(np.asarray(V, float), np.asarray(lam, float))
    return Transmissibility(
        output=output,
        unit=f"{output_unit(output)}/m",
        axis=axis,
        fixed=fixed,
        speed=np.array(V, dtype=float),
        frequency=V / lam,
        wavelength=np.array(lam, dtype=float),
        spatial_frequency=1.0 / lam,
        response=H,
        model=model,
    )


def transmissibility(
    system,
    speed: float,
    *,
    frequency=None,
    wavelength=None,
    spatial_frequency=None,
    output: str = "pitch",
    model=None,
) -> Transmissibility:
    """Transmissibility at a fixed speed against frequency, wavelength or spatial frequency.

    Give exactly one of ``frequency`` (Hz; λ = V/f), ``wavelength`` (m) or
    ``spatial_frequency`` (cycles/m; λ = 1/n), each a 1-D array of positive values.

    Parameters
    ----------
    system : Vehicle or LinearModel
    speed : float
        V (m/s), > 0.
    output, model
        As in :func:`road_response`.

    Returns
    -------
    Transmissibility
    """
    V = check_positive("speed", speed, "m/s")
    given = {
        k: v
        for k, v in (
            ("frequency", frequency),
            ("wavelength", wavelength),
            ("spatial_frequency", spatial_frequency),
        )
        if v is not None
    }
    if len(given) != 1:
        raise DesignError(
            "frequency/wavelength/spatial_frequency",
            tuple(given),
            "exactly one of the three abscissae",
        )
    ((axis, values),) = given.items()
    values = np.atleast_1d(check_array(axis, values, positive=True))
    if values.ndim != 1:
        raise DesignError(axis, values, "a 1-D array of positive values")
    lam = {"frequency": V / values, "wavelength": values, "spatial_frequency": 1.0 / values}[axis]
    return _curve(system, np.full(lam.shape, V), lam, axis, "speed", output, model)


def speed_sweep(
    system, wavelength: float, speeds, output: str = "pitch", model=None
) -> Transmissibility:
    """Transmissibility on one wavelength against speed (the wheelbase filter is fixed).

    Parameters
    ----------
    system : Vehicle or LinearModel
    wavelength : float
        λ (m), > 0.
    speeds : array_like, shape (n,)
        V (m/s), > 0.
    output, model
        As in :func:`road_response`.
    """
    lam = check_positive("wavelength", wavelength, "m")
    V = np.atleast_1d(check_array("speeds", speeds, "m/s", positive=True))
    if V.ndim != 1:
        raise DesignError("speeds", speeds, "a 1-D array of positive speeds (m/s)")
    return _curve(system, V, np.full(V.shape, lam), "speed", "wavelength", output, model)


def _station_input(vehicle, station, side: str, model: Model, ph) -> np.ndarray:
    if isinstance(station, bool) or not isinstance(station, (int, np.integer)):
        raise DesignError("station", station, f"a station number from 1 to {vehicle.n_stations}")
    if not 1 <= station <= vehicle.n_stations:
        raise DesignError("station", station, f"a station number from 1 to {vehicle.n_stations}")
    check_choice("side", side, ("both", "left", "right"))
    if not model.roll and side != "both":
        raise DesignError("side", side, "'both' for the bounce-pitch model")
    n = vehicle.n_stations
    u = np.zeros(len(ph.x))
    if not model.roll:
        u[station - 1] = 1.0
    else:
        if side in ("both", "left"):
            u[station - 1] = 1.0
        if side in ("both", "right"):
            u[n + station - 1] = 1.0
    return u


def station_system(
    system, station: int, output: str = "pitch", model=None, side: str = "both"
) -> control.StateSpace:
    """SISO ``control.StateSpace`` from the road height at one station to ``output``.

    The station's road velocity is tied to its height (``ẇ = s·w``) and folded into the input
    and feedthrough matrices: ``H(s) = C(sI − A)⁻¹(B_w + A·B_ẇ) + (D_w + C·B_ẇ) + s·D_ẇ``, which
    is proper only when ``D_ẇ = 0`` (displacements and velocities; with unsprung wheels also
    the hull accelerations, but not ``contact[i]`` when the station has contact damping).

    Parameters
    ----------
    system : Vehicle or LinearModel
    station : int
        1-based station number.
    output : str
        As in :func:`road_response`.
    model : None, Model, dict or str
        Hull model; its ``tracks`` are ignored here.
    side : {"both", "left", "right"}
        Which track's wheel is excited (``"both"`` only for the bounce–pitch model).

    Raises
    ------
    DesignError
        If the transfer function is improper (an acceleration output with rigid wheels and a
        damper): use :func:`station_frequency_response`, which handles it exactly.
    """
    ph, u = _station_phasor(system, station, output, model, side)
    bw, bwd = ph.Bw @ u, ph.Bwd @ u
    dw, dwd = ph.Dw @ u, ph.Dwd @ u
    if np.any(dwd != 0.0):
        raise DesignError(
            "output",
            output,
            "an output proper in the road height (displacement or velocity, or unsprung wheels); "
            "use station_frequency_response for accelerations",
        )
    return control.ss(
        ph.A,
        (bw + ph.A @ bwd)[:, None],
        ph.C,
        (dw + ph.C @ bwd)[:, None],
        inputs=[f"w[{station}]"],
        outputs=[output],
        name=f"{ph.linear.vehicle.name}_station{station}_{output}",
    )


def _station_phasor(system, station, output, model, side):
    lm, model = linear_case(system, model)
    model = Model(model.dofs, model.wheels, "same")
    if output in AMPLITUDE_OUTPUTS:
        raise DesignError("output", output, "a single-phasor output")
    ph = road_phasor(lm, output, model)
    return ph, _station_input(lm.vehicle, station, side, model, ph)


def station_frequency_response(
    system, station: int, omega, output: str = "pitch", model=None, side: str = "both"
) -> control.FrequencyResponseData:
    """Bode data from the road height at one station to ``output``.

    The exact ``C(jωI − A)⁻¹(B_w + jωB_ẇ) + D_w + jωD_ẇ`` of the station's road input (its
    velocity tied to its height), from the one steady-state solver
    (:meth:`tracksusp.linear.phasor.RoadPhasor.at_pattern`); proper or not (accelerations of a
    damped rigid-wheel model), so it is the frequency response of :func:`station_system`
    wherever that exists.

    Parameters
    ----------
    system : Vehicle or LinearModel
    station : int
        1-based station number.
    omega : array_like
        Angular frequencies (rad/s), > 0, 1-D.
    output, model, side
        As in :func:`station_system`.

    Returns
    -------
    control.FrequencyResponseData
        Input ``w[station]`` (m), output ``output``; ``.plot()`` draws the Bode plot.
    """
    omega = np.sort(np.atleast_1d(check_array("omega", omega, "rad/s", positive=True)))
    ph, u = _station_phasor(system, station, output, model, side)
    H = ph.at_pattern(u)(omega)[:, 0]
    return control.FrequencyResponseData(
        H[None, None, :],
        omega,
        inputs=[f"w[{station}]"],
        outputs=[output],
        name=f"{ph.linear.vehicle.name}_station{station}_{output}",
    )


def response_table(system, speeds_kmh, wavelengths, output, model=None, height=None) -> dict:
    """The steady-state response on a speed × wavelength grid, one row per point.

    The numbers ``tracksusp response`` prints (and writes as JSON or CSV).

    Parameters
    ----------
    system : Vehicle or LinearModel
    speeds_kmh : array_like, shape (n_speeds,)
        Speeds (km/h, as people give them), > 0.
    wavelengths : array_like, shape (n_wavelengths,)
        λ (m), > 0.
    output : str
        As in :func:`road_response`.
    model : None, Model, dict or str
    height : float, optional
        Full road height h (m): each row also gets the amplitude ``|H|·h/2`` (and in degrees
        for angles).

    Returns
    -------
    dict
        ``design``, ``output``, ``unit`` (per m of road amplitude), ``amplitude_unit``,
        ``model`` (label), ``height_m``, ``phase_reference`` and ``rows``: per (speed,
        wavelength) ``speed_kmh``, ``wavelength_m``, ``frequency_hz``, ``magnitude``,
        ``phase_deg``, ``real``, ``imag`` (and ``amplitude``, ``amplitude_deg``).
    """
    lm, model = linear_case(system, model)
    V = np.asarray(speeds_kmh, float) / 3.6
    lam = np.asarray(wavelengths, float)
    H = road_response(lm, V[:, None], lam[None, :], output, model)
    unit = output_unit(output)
    rows = []
    for i, v in enumerate(V):
        for j, lj in enumerate(lam):
            h = complex(H[i, j])
            row = {
                "speed_kmh": float(speeds_kmh[i]),
                "wavelength_m": float(lj),
                "frequency_hz": float(v / lj),
                "magnitude": abs(h),
                "phase_deg": math.degrees(math.atan2(h.imag, h.real)),
                "real": h.real,
                "imag": h.imag,
            }
            if height is not None:
                row["amplitude"] = abs(h) * height / 2
                if unit == "rad":
                    row["amplitude_deg"] = math.degrees(abs(h) * height / 2)
            rows.append(row)
    return {
        "design": lm.vehicle.name,
        "output": output,
        "unit": f"{unit}/m",
        "amplitude_unit": unit,
        "model": model.label,
        "height_m": height,
        "phase_reference": "road height under the CG; y(t) = A|H| sin(wt + phase)",
        "rows": rows,
    }
