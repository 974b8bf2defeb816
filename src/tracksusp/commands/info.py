"""``tracksusp info``: natural frequencies, damping and static deflection of a design."""

from __future__ import annotations

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    json_document,
    load_vehicle,
    print_json,
)
from tracksusp.linear.summary import natural_frequencies_summary

EXAMPLES = """  tracksusp info
  tracksusp info designs/m113_soft.toml --decrement 4
  tracksusp info --json
"""


def register(sub) -> None:
    p = add_command(
        sub, "info", "natural frequencies, damping ratios and static deflection", EXAMPLES, run
    )
    add_design_argument(p)
    p.add_argument(
        "--decrement",
        type=float,
        default=None,
        metavar="DELTA",
        help="amplitude ratio φ1/φ2 per period: print the damper μ the paper's formula gives",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")


def run(args) -> int:
    vehicle = load_vehicle(args)
    data = natural_frequencies_summary(vehicle, args.decrement)
    if args.json:
        extra = {k: v for k, v in data.items() if k not in ("design", "coupled_modes")}
        print_json(json_document("info", vehicle.name, data["coupled_modes"], **extra))
        return 0
    p = data["paper"]
    print(
        f"design: {vehicle.name}  ({vehicle.n_stations} stations per side, dampers at "
        f"{', '.join(map(str, vehicle.damper_stations)) or 'none'})"
    )
    print(f"static deflection: {1e3 * data['static_deflection_m']:.1f} mm")
    print("paper formulas (decoupled):")
    print(
        f"  pitch  ω_φ = {p['pitch_natural_frequency_hz']:.4f} Hz, n = {p['pitch_damping_rate_per_s']:.4f} 1/s, "
        f"ζ = n/ω_φ = {p['pitch_damping_ratio']:.4f}"
    )
    print(
        f"  bounce √a  = {p['bounce_natural_frequency_hz']:.4f} Hz   (coupling b = {p['coefficients']['b']:.4g} m/s²)"
    )
    lo, hi = data["coupled_undamped_hz"]
    print(f"coupled bounce-pitch, undamped: {lo:.4f} Hz, {hi:.4f} Hz")
    print("coupled bounce-pitch, damped modes:")
    for m in data["coupled_modes"]:
        print(
            f"  {m['mode']:<7} f_n = {m['natural_frequency_hz']:.4f} Hz, f_d = {m['damped_frequency_hz']:.4f} Hz, "
            f"ζ = {m['damping_ratio']:.4f}"
        )
    if "decrement" in data:
        d = data["decrement"]
        print(
            f"damper coefficient for decrement δ = {d['delta']:g}: μ = {d['damper_coefficient_Ns_per_m'] / 1e3:.3f} kN·s/m"
        )
    return 0
