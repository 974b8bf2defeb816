"""``tracksusp export-controller``: an LQR or MPC of a design as dependency-free C99."""

from __future__ import annotations

from pathlib import Path

from tracksusp.active.spec import controllers_for
from tracksusp.commands._common import add_command, add_design_argument, load_design_arg, print_json
from tracksusp.errors import DesignError, check_positive
from tracksusp.export import write_controller
from tracksusp.fileio import check_output_folder

EXAMPLES = """  tracksusp export-controller --controller lqr -o out/lqr
  tracksusp export-controller m113_active --controller mpc --speed-kmh 40 -o out/mpc
  cc -std=c99 -O2 -c out/mpc/controller.c       # no other file, no library needed
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "export-controller",
        "write an LQR (gains) or MPC (QP data and solver) of the design as C99 controller.h/.c",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "--controller",
        required=True,
        metavar="NAME",
        help="a controller of the design of type lqr or mpc (default designs: lqr, mpc)",
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="DIR",
        help="folder for controller.h and controller.c; an existing folder is replaced only if "
        "it is a previous tracksusp output (or with --force); a file never",
    )
    p.add_argument(
        "--speed-kmh",
        type=float,
        default=30.0,
        metavar="V",
        help="speed the road-preview model is built for, km/h (default 30)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="replace --output even if it is a non-empty folder that tracksusp did not write",
    )
    p.add_argument("--json", action="store_true", help="print the interface as JSON")


def run(args) -> int:
    if not str(args.output).strip():
        raise DesignError("--output", args.output, "a folder name")
    out = check_output_folder(Path(args.output), force=args.force, field="--output")
    speed = check_positive("--speed-kmh", args.speed_kmh, "km/h") / 3.6
    design = load_design_arg(args)
    controller = controllers_for(design, [args.controller])[args.controller]
    if controller.name != args.controller or type(controller).__name__ not in ("LQR", "MPC"):
        raise DesignError(
            "--controller", args.controller, "a controller of type lqr or mpc (this one is not)"
        )
    itf = write_controller(controller, speed, out, force=args.force)
    if args.json:
        print_json(
            {
                "output": str(out),
                "files": ["controller.h", "controller.c"],
                "kind": itf.kind,
                "controller": itf.name,
                "design": itf.design,
                "states": list(itf.states),
                "n_x": itf.n_x,
                "n_u": itf.n_u,
                "n_xi": itf.n_xi,
                "stations": [int(s) for s in itf.stations],
                "dt_s": itf.dt,
                "speed_m_per_s": itf.speed,
                "force_limit_n": itf.force_limit,
                "preview_x_m": [float(x) for x in itf.preview_x],
            }
        )
        return 0
    print(
        f"wrote {out / 'controller.h'} and {out / 'controller.c'}: {itf.kind} {itf.name!r} of "
        f"{itf.design}, {itf.n_x} states, {itf.n_u} actuator inputs, {itf.n_xi} preview "
        f"heights, dt {itf.dt:g} s, {itf.speed * 3.6:g} km/h"
    )
    return 0
