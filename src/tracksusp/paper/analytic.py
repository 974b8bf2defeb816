"""The seed paper's analytic model, kept as printed.

"Modeling and Simulation of Tracked Vehicles Suspension" (the seed paper), §2–§3: hull bounce z
and pitch φ from Lagrange's equation with linear springs C_i, rigid wheels and, for the damped
cases, linear dampers μ on the stations that carry them. Symbols are the paper's: l_i is the
station's distance from the CG (our ``Station.x``, + ahead), k the stations per side, k_d the
dampers per side, h the full road height, a the wavelength, V the speed.

Where the paper simplifies (its E and D keep only the terms that survive for a layout symmetric
about the CG; its pitch equation ignores bounce), these functions keep the simplification: the
exact models in :mod:`tracksusp.lti` and :mod:`tracksusp.frequency` show the difference. Where
the paper assumes one value for all stations (C_w, μ) these functions use each station's own
value inside the sums, which is identical when the values are equal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_array, check_finite, check_positive
from tracksusp.vehicle import Vehicle

__all__ = [
    "PaperCoefficients",
    "coefficients",
    "pitch_natural_frequency",
    "bounce_natural_frequency",
    "coupled_natural_frequencies",
    "pitch_damping_rate",
    "pitch_damped_frequency",
    "damping_from_decrement",
    "decrement_from_damping",
    "free_pitch_response",
    "ForcedPitchSolution",
    "forced_pitch_solution",
    "forced_pitch_response",
    "forced_pitch_amplitude",
]


@dataclass(frozen=True)
class PaperCoefficients:
    """The constructional coefficients of the paper's §3.

    Attributes
    ----------
    a : float
        ``(1/m_s)·Σ 2C_i`` (1/s²): the bounce stiffness per unit mass.
    b : float
        ``(1/m_s)·Σ 2C_i·l_i`` (m/s²): the bounce–pitch coupling; 0 for a symmetric layout.
    e : float
        ``(1/m_s)·Σ 2C_i·l_i²`` (m²/s²).
    rho_y2 : float
        ``ρ_y² = J_y/m_s`` (m²): the squared pitch radius of gyration.
    """

    a: float
    b: float
    e: float
    rho_y2: float

    @property
    def e_over_rho2(self) -> float:
        """``e/ρ_y²`` (1/s²), the squared pitch natural frequency ω_φ²."""
        return self.e / self.rho_y2

    @property
    def b_over_rho2(self) -> float:
        """``b/ρ_y²`` (1/(m·s²)), the coupling term in the pitch equation."""
        return self.b / self.rho_y2


def coefficients(vehicle: Vehicle) -> PaperCoefficients:
    """The paper's a, b, e and ρ_y² (§3): ``z̈ + a z + b φ = 0``, ``φ̈ + (e/ρ_y²) φ + (b/ρ_y²) z = 0``."""
    C, l, m = vehicle.stiffness, vehicle.x, vehicle.sprung_mass
    return PaperCoefficients(
        a=float(np.sum(2 * C)) / m,
        b=float(np.sum(2 * C * l)) / m,
        e=float(np.sum(2 * C * l**2)) / m,
        rho_y2=vehicle.pitch_inertia / m,
    )


def pitch_natural_frequency(vehicle: Vehicle) -> float:
    """The paper's ω_φ = √(e/ρ_y²) = √(Σ 2C_i l_i² / J_y) (rad/s), coupling ignored."""
    return math.sqrt(coefficients(vehicle).e_over_rho2)


def bounce_natural_frequency(vehicle: Vehicle) -> float:
    """The paper's bounce frequency √a = √(Σ 2C_i / m_s) (rad/s), coupling ignored."""
    return math.sqrt(coefficients(vehicle).a)


def coupled_natural_frequencies(vehicle: Vehicle) -> tuple[float, float]:
    """Undamped natural frequencies of the paper's coupled equations (rad/s), low then high.

    The characteristic equation of ``z̈ + a z + b φ = 0``, ``φ̈ + (e/ρ²) φ + (b/ρ²) z = 0`` is
    ``(a − ω²)(e/ρ² − ω²) − b²/ρ² = 0``, so
    ``ω² = ½(a + e/ρ²) ∓ √(¼(a − e/ρ²)² + b²/ρ²)``.
    """
    k = coefficients(vehicle)
    s = 0.5 * (k.a + k.e_over_rho2)
    r = math.sqrt(0.25 * (k.a - k.e_over_rho2) ** 2 + k.b**2 / k.rho_y2)
    return math.sqrt(s - r), math.sqrt(s + r)


def _damper_sum_l2(vehicle: Vehicle) -> float:
    """Σ_kd μ_i l_i² over the stations with dampers, one side (N·s·m)."""
    return float(np.sum(vehicle.damping * vehicle.x**2))


def _damper_l2(vehicle: Vehicle) -> float:
    """Σ_kd l_i² over the stations with dampers, one side (m²)."""
    idx = [i - 1 for i in vehicle.damper_stations]
    if not idx:
        raise DesignError("vehicle.dampers", None, "at least one station with a damper")
    return float(np.sum(vehicle.x[idx] ** 2))


def pitch_damping_rate(vehicle: Vehicle) -> float:
    """The paper's n (1/s), from ``M_d = 2μ φ̇ Σ_kd l_i²`` and ``φ̈ + 2n φ̇ + ω_φ² φ = 0``.

    ``n = μ Σ_kd l_i² / J_y``, with μ each damper's average coefficient (N·s/m).
    """
    return _damper_sum_l2(vehicle) / vehicle.pitch_inertia


def pitch_damped_frequency(vehicle: Vehicle) -> float:
    """The paper's ω_d = √(ω_φ² − n²) (rad/s); raises if the pitch mode is not underdamped."""
    w, n = pitch_natural_frequency(vehicle), pitch_damping_rate(vehicle)
    if n >= w:
        raise DesignError(
            "vehicle.dampers",
            n,
            f"an underdamped pitch mode (n < ω_φ = {w:.4g} 1/s) for the paper's solution",
        )
    return math.sqrt(w * w - n * n)


def damping_from_decrement(vehicle: Vehicle, delta: float) -> float:
    """The paper's damper coefficient for a decrement δ = φ1/φ2 over one damped period (§2).

    ``μ = ln δ / Σ_kd l_i² · J_y ω_φ / √(4π² + (ln δ)²)``, using the stations of ``vehicle`` that
    carry dampers (k_d per side) and the paper's ω_φ.

    Parameters
    ----------
    vehicle : Vehicle
    delta : float
        Degree of decrease of successive amplitudes, > 1.

    Returns
    -------
    float
        μ for each damper (N·s/m).
    """
    delta = check_finite("delta", delta)
    if delta <= 1.0:
        raise DesignError("delta", delta, "a decrement φ1/φ2 > 1")
    ln_d = math.log(delta)
    w = pitch_natural_frequency(vehicle)
    return (
        ln_d / _damper_l2(vehicle) * vehicle.pitch_inertia * w / math.sqrt(4 * math.pi**2 + ln_d**2)
    )


def decrement_from_damping(vehicle: Vehicle, mu: float) -> float:
    """Inverse of :func:`damping_from_decrement`: δ = exp(2π n/ω_d) for a damper coefficient μ.

    Parameters
    ----------
    mu : float
        Damping coefficient of each damper (N·s/m), ≥ 0.
    """
    mu = check_finite("mu", mu)
    if mu < 0:
        raise DesignError("mu", mu, "a damping coefficient >= 0 (N·s/m)")
    n = mu * _damper_l2(vehicle) / vehicle.pitch_inertia
    w = pitch_natural_frequency(vehicle)
    if n >= w:
        raise DesignError(
            "mu", mu, f"a coefficient giving an underdamped pitch mode (n < {w:.4g} 1/s)"
        )
    return math.exp(2 * math.pi * n / math.sqrt(w * w - n * n))


def free_pitch_response(vehicle: Vehicle, t, phi0: float, phidot0: float = 0.0) -> np.ndarray:
    """The paper's damped free pitch: ``φ = φ_o/cos α_o · e^(−nt) · cos(ω_d t + α_o)``.

    α_o follows from the initial conditions: ``tan α_o = −(φ̇_o + n φ_o)/(ω_d φ_o)``
    (for φ̇_o = 0 the paper's case ``tan α_o = −n/ω_d``).

    Parameters
    ----------
    t : array_like
        Time (s), any shape.
    phi0 : float
        Initial pitch φ_o (rad).
    phidot0 : float
        Initial pitch rate (rad/s).

    Returns
    -------
    ndarray
        φ(t) (rad), shape of ``t``.
    """
    t = check_array("t", t, "s")
    phi0 = check_finite("phi0", phi0, "rad")
    phidot0 = check_finite("phidot0", phidot0, "rad/s")
    n, wd = pitch_damping_rate(vehicle), pitch_damped_frequency(vehicle)
    c1, c2 = phi0, (phidot0 + n * phi0) / wd
    alpha = math.atan2(-c2, c1)
    amp = math.hypot(c1, c2)  # = φ_o / cos α_o when φ_o ≠ 0
    return amp * np.exp(-n * t) * np.cos(wd * t + alpha)


@dataclass(frozen=True)
class ForcedPitchSolution:
    """Constants of the paper's forced damped pitch solution (§3, sine road).

    ``φ = e^(−nt)(C1 cos ω_d t + C2 sin ω_d t) + M cos qt + N sin qt``.

    Attributes
    ----------
    q : float
        Excitation frequency 2πV/a (rad/s).
    E, D : float
        Forcing amplitudes of ``cos qt`` and ``sin qt`` (rad/s²), as printed: the terms that
        vanish for a layout symmetric about the CG are dropped.
    M, N, C1, C2 : float
        The paper's constants (rad).
    n, omega, omega_d : float
        Damping rate (1/s), ω_φ and ω_d (rad/s).
    """

    q: float
    E: float
    D: float
    M: float
    N: float
    C1: float
    C2: float
    n: float
    omega: float
    omega_d: float

    @property
    def amplitude(self) -> float:
        """Steady-state pitch amplitude √(M² + N²) (rad)."""
        return math.hypot(self.M, self.N)

    def __call__(self, t) -> np.ndarray:
        """φ(t) (rad) for an array of times (s)."""
        t = np.asarray(t, dtype=float)
        wd, q = self.omega_d, self.q
        return (
            np.exp(-self.n * t) * (self.C1 * np.cos(wd * t) + self.C2 * np.sin(wd * t))
            + self.M * np.cos(q * t)
            + self.N * np.sin(q * t)
        )


def forced_pitch_solution(
    vehicle: Vehicle,
    speed: float,
    wavelength: float,
    height: float,
    phi0: float = 0.0,
    phidot0: float = 0.0,
) -> ForcedPitchSolution:
    """The paper's forced damped pitch solution on the sine road, constants as printed.

    ``q = 2πV/a``, ``E = h C_w Σ l_i sin(2π l_i/a) / J_y``,
    ``D = −μ h q Σ_kd l_i sin(2π l_i/a) / J_y``,
    ``M = [E(ω_φ² − q²) − 2nqD] / [(ω_φ² − q²)² + 4n²q²]``,
    ``N = [D(ω_φ² − q²) + 2nqE] / [(ω_φ² − q²)² + 4n²q²]``,
    ``C1 = φ_o − M``, ``C2 = (φ̇_o + nφ_o − nM − qN)/ω_d``.

    Parameters
    ----------
    speed : float
        V (m/s), > 0.
    wavelength : float
        a (m), > 0.
    height : float
        h, the full (peak-to-peak) road height (m), ≥ 0.
    phi0, phidot0 : float
        Initial pitch (rad) and pitch rate (rad/s).
    """
    V = check_positive("speed", speed, "m/s")
    a = check_positive("wavelength", wavelength, "m")
    h = check_finite("height", height, "m")
    if h < 0:
        raise DesignError("height", height, "a full road height >= 0 (m)")
    phi0 = check_finite("phi0", phi0, "rad")
    phidot0 = check_finite("phidot0", phidot0, "rad/s")
    J = vehicle.pitch_inertia
    l, C, mu = vehicle.x, vehicle.stiffness, vehicle.damping
    s = np.sin(2 * np.pi * l / a)
    q = 2 * np.pi * V / a
    E = h * float(np.sum(C * l * s)) / J
    D = -h * q * float(np.sum(mu * l * s)) / J
    w = pitch_natural_frequency(vehicle)
    n = pitch_damping_rate(vehicle)
    wd = pitch_damped_frequency(vehicle)
    den = (w**2 - q**2) ** 2 + 4 * n**2 * q**2
    M = (E * (w**2 - q**2) - 2 * n * q * D) / den
    N = (D * (w**2 - q**2) + 2 * n * q * E) / den
    C1 = phi0 - M
    C2 = (phidot0 + n * phi0 - n * M - q * N) / wd
    return ForcedPitchSolution(q, E, D, M, N, C1, C2, n, w, wd)


def forced_pitch_response(
    vehicle: Vehicle,
    t,
    speed: float,
    wavelength: float,
    height: float,
    phi0: float = 0.0,
    phidot0: float = 0.0,
) -> np.ndarray:
    """φ(t) (rad) of the paper's forced damped solution; ``t`` (s) any shape. See
    :func:`forced_pitch_solution` for the constants."""
    t = check_array("t", t, "s")
    return forced_pitch_solution(vehicle, speed, wavelength, height, phi0, phidot0)(t)


def forced_pitch_amplitude(
    vehicle: Vehicle, speed: float, wavelength: float, height: float
) -> float:
    """The paper's steady-state pitch amplitude √(M² + N²) (rad)."""
    return forced_pitch_solution(vehicle, speed, wavelength, height).amplitude
