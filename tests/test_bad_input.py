"""Bad input gets one line and exit 2 (3 for a numerical failure), never a traceback, and a
request too large for memory is refused from an estimate before anything is allocated.

Each test failed on the code before (issue 12): ``--duration 1e9`` and a design of 20,000
stations died of MemoryError, ``--speed-kmh 10:60:100000000`` ran out of memory,
``sweep --metrics nosuch`` wrote no metric columns with exit 0, a 400-digit integer in a
design file raised OverflowError, ``load_design(123 | None | bytes)`` and ``loads_design(bytes)``
raised TypeError/AttributeError, and a vehicle that jumped clear of the road printed numbers.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import tracksusp
from tracksusp.cli import main
from tracksusp.design import design_path, load_design, loads_design
from tracksusp.errors import MEMORY_CAP_BYTES, DesignError, LiftOffError, NumericalError
from tracksusp.road import HalfRound
from tracksusp.sim.simulate import MAX_AIRBORNE_S, check_ground_contact

G = 9.80665  # m/s², standard gravity


def _m113_text() -> str:
    return design_path("m113").read_text()


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    return err[0]


# ---------------------------------------------------------------------------------------------
# huge requests: refused from an estimate, naming the flag or field
# ---------------------------------------------------------------------------------------------
HUGE = [
    (["simulate", "--duration", "1e9"], "--duration"),
    (["simulate", "--duration", "1e6", "--dt", "1e-6"], "--duration"),
    (["response", "--speed-kmh", "10:60:100000000", "--wavelength", "8"], "--speed-kmh"),
    (["response", "--speed-kmh", "1:100:50000", "--wavelength", "1:100:50000"], "--wavelength"),
    (
        [
            "sweep",
            "--road",
            "C",
            "--speed-kmh",
            "20",
            "--domain",
            "time",
            "--duration",
            "1e9",
            "-o",
            "{tmp}/s.csv",
        ],
        "--duration",
    ),  # fmt: skip
    (
        [
            "sweep",
            "--param",
            "stiffness_scale=0.5:1.5:100000",
            "--param",
            "damping=1e3:4e4:100000",
            "--road",
            "C",
            "--speed-kmh",
            "20",
            "-o",
            "{tmp}/s.csv",
        ],
        "--param",
    ),  # fmt: skip
    (["compare", "--duration", "1e9"], "--duration"),
]


@pytest.mark.parametrize(
    "argv, flag", HUGE, ids=lambda a: " ".join(a[:3]) if isinstance(a, list) else a
)
def test_a_huge_request_is_refused_before_allocating(argv, flag, tmp_path):
    """Run under an address-space limit below the cap's own size: a refusal that came after
    allocating would die of MemoryError instead of printing the one line."""
    args = [a.format(tmp=tmp_path) for a in argv]
    code = (
        "import resource, sys\n"
        f"resource.setrlimit(resource.RLIMIT_AS, ({6 * 1024**3}, {6 * 1024**3}))\n"
        "from tracksusp.cli import main\n"
        f"sys.exit(main({args!r}))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    err = run.stderr.strip().splitlines()
    assert run.returncode == 2, run.stderr[-2000:]
    assert len(err) == 1 and "Traceback" not in run.stderr
    assert flag in err[0] and ("GiB" in err[0] or "at most" in err[0]), err[0]
    assert not (tmp_path / "s.csv").exists()


def test_the_run_estimate_is_samples_times_signals_times_8_bytes():
    """Samples = T/dt + 1: the refusal sits at the stated cap (:data:`MEMORY_CAP_BYTES`), and a
    step half as long halves the longest drive."""
    from tracksusp.commands._common import check_run_memory, run_signals

    v = tracksusp.m113()
    n = run_signals(v)
    dt = 1e-3
    t_cap = (MEMORY_CAP_BYTES / (n * 8.0) - 1) * dt  # longest drive at this step, s
    check_run_memory("--duration", 0.99 * t_cap, dt, v)  # below the cap: accepted
    with pytest.raises(DesignError, match=f"--duration.*{n} signals"):
        check_run_memory("--duration", 1.01 * t_cap, dt, v)
    check_run_memory("--duration", 0.49 * t_cap, dt / 2, v)  # 0.98 of the cap
    with pytest.raises(DesignError):
        check_run_memory("--duration", 0.51 * t_cap, dt / 2, v)  # 1.02 of the cap


def test_a_design_with_20000_stations_is_refused_naming_the_stations():
    text = _m113_text()
    start, end = text.index("[[vehicle.stations]]"), text.index("[vehicle.dampers]")
    n = 20_000
    rows = "".join(f"[[vehicle.stations]]\nx = {1.4 - 2.8 * i / (n - 1):.6f}\n" for i in range(n))
    with pytest.raises(DesignError, match=r"vehicle\.stations.*GiB"):
        loads_design(text[:start] + rows + text[end:])


# ---------------------------------------------------------------------------------------------
# crashes of the design entry points
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("field", ["sprung_mass = 7819.24", "x = 1.3085", "stiffness = 133.0e3"])
def test_a_400_digit_integer_in_a_design_names_its_field(field):
    key = field.split(" = ")[0]
    text = _m113_text().replace(field, f"{key} = {'9' * 400}", 1)
    with pytest.raises(DesignError, match=key) as info:
        loads_design(text)
    assert "float can hold" in str(info.value)


def test_an_integer_beyond_the_digit_limit_is_a_design_error():
    text = _m113_text().replace("sprung_mass = 7819.24", f"sprung_mass = {'9' * 5000}", 1)
    with pytest.raises(DesignError, match="float can hold"):
        loads_design(text)


def test_a_400_digit_integer_on_the_command_line_design(tmp_path, capsys):
    path = tmp_path / "big.toml"
    path.write_text(_m113_text().replace("sprung_mass = 7819.24", f"sprung_mass = {'9' * 400}"))
    assert main(["info", str(path)]) == 2
    assert "vehicle.sprung_mass" in _one_line(capsys)


@pytest.mark.parametrize("arg", [123, None, 1.5, b"m113", bytearray(b"x")])
def test_load_design_of_something_that_is_not_a_path(arg):
    with pytest.raises(DesignError, match="design file"):
        load_design(arg)


def test_loads_design_accepts_utf8_bytes_and_refuses_the_rest():
    text = _m113_text()
    from_bytes = loads_design(text.encode("utf-8"))
    from_text = loads_design(text)
    assert from_bytes.vehicle.sprung_mass == from_text.vehicle.sprung_mass
    np.testing.assert_array_equal(from_bytes.vehicle.x, from_text.vehicle.x)
    for bad in (b"\xff\xfe\x00", 123, None, ["a"]):
        with pytest.raises(DesignError, match="design text"):
            loads_design(bad)


# ---------------------------------------------------------------------------------------------
# garbage accepted with exit 0: sweep metrics, whole-vehicle lift-off
# ---------------------------------------------------------------------------------------------
def test_sweep_metrics_that_match_nothing_are_refused_listing_the_valid_ones(tmp_path, capsys):
    out = tmp_path / "s.csv"
    argv = ["sweep", "--road", "C", "--speed-kmh", "20", "--workers", "1", "-o", str(out)]
    assert main([*argv, "--metrics", "nosuch,aw_*"]) == 2
    line = _one_line(capsys)
    assert "--metrics = 'nosuch'" in line and "aw_driver" in line and "pitch_rms" in line
    assert not out.exists(), "refused before the sweep writes anything"
    assert main([*argv, "--metrics", "aw_*,pitch_rms"]) == 0  # globs that match are fine
    assert "aw_driver" in capsys.readouterr().out


def test_a_vehicle_that_jumps_clear_of_the_road_is_a_numerical_failure(capsys):
    """A 0.3 m half-round at 60 km/h throws the M113 (unsprung wheels) clear of the road.
    Over the reported airborne stretch no wheel touches (zero contact force) and the whole
    vehicle is in free fall: the mass-weighted acceleration of hull and wheels is -g
    (Newton's second law with gravity the only external force), so the stretch found is
    ballistic flight, not a numerical artefact."""
    v = tracksusp.m113()
    road = HalfRound(0.3, 10.0, wheel_radius=0.305)
    traj = tracksusp.simulate(v, road, 60 / 3.6, 4.0, "nonlinear", wheels="unsprung")
    with pytest.raises(LiftOffError) as info:
        check_ground_contact(traj)
    exc = info.value
    assert isinstance(exc, NumericalError) and exc.airborne > MAX_AIRBORNE_S
    k0 = int(np.searchsorted(traj.t, exc.time))
    k1 = k0 + int(round(exc.airborne / traj.dt))
    inner = slice(k0 + 5, k1 - 5)  # np.gradient's one-sided ends at the stretch's edges
    assert np.all(traj.stack("contact_total")[k0:k1] == 0.0)
    mu = np.array([s.unsprung_mass for s in v.stations])
    y_acc = np.gradient(traj.stack("y_dot"), traj.t, axis=0)
    total = v.sprung_mass * traj["z_acc"] + 2.0 * (y_acc * mu).sum(axis=1)
    mass = v.sprung_mass + 2.0 * mu.sum()
    # central differences of a 1 ms signal: error ~ dt²/6·|y'''| << 1 % of g
    assert np.mean(total[inner]) / mass == pytest.approx(-G, rel=1e-2)
    rc = main(["simulate", "--road", "bump:h=0.3", "--speed-kmh", "60", "--duration", "4",
               "--model", "nonlinear", "--wheels", "unsprung"])  # fmt: skip
    assert rc == 3
    line = _one_line(capsys)
    assert "left the ground" in line and f"{exc.airborne:.3g} s" in line


def test_a_short_hop_is_not_a_jump():
    """A wheel off the ground now and then (class D at 30 km/h) is a ride: no error."""
    v = tracksusp.m113()
    case = tracksusp.road.parse_road("iso:D,seed=1", speed=30 / 3.6, duration=4.0, vehicle=v)
    traj = tracksusp.simulate(v, case.road, 30 / 3.6, 4.0, "nonlinear")
    assert check_ground_contact(traj) is traj


def test_a_linear_run_has_no_lift_off_to_check():
    traj = tracksusp.simulate(tracksusp.m113(), HalfRound(0.3, 10.0, wheel_radius=0.305),
                              60 / 3.6, 2.0, "linear")  # fmt: skip
    assert check_ground_contact(traj) is traj


# ---------------------------------------------------------------------------------------------
# everything else a new user tried: one line, exit 2, nothing written
# ---------------------------------------------------------------------------------------------
BAD = [
    ["simulate", "--speed-kmh", "20,30"],  # one run, one speed
    ["compare", "--speed-kmh", "0"],
    ["ride-speed", "--road", "sine:h=0.1,a=8"],  # the frequency route needs a PSD
    ["ride-speed", "--road", "iso:C,seed=2"],
    ["sweep", "--road", "bump:h=0.1", "--speed-kmh", "20", "-o", "{tmp}/s.csv"],  # frequency
]


@pytest.mark.parametrize("argv", BAD, ids=lambda a: " ".join(a))
def test_bad_input_is_one_line_and_exit_2(argv, tmp_path, capsys):
    before = sorted(tmp_path.iterdir())
    assert main([a.format(tmp=tmp_path) for a in argv]) == 2
    _one_line(capsys)
    assert sorted(tmp_path.iterdir()) == before


@pytest.mark.parametrize("spec", ["rigid+roll+roll", "rigid+unsprung", "roll+2dof", "same+anti"])
def test_a_model_word_given_twice_or_contradicting_is_refused(spec):
    from tracksusp.linear.cases import as_model

    with pytest.raises(DesignError, match="at most one word"):
        as_model(spec)
    assert as_model("roll+unsprung+anti").dofs == ("bounce", "pitch", "roll")


def test_a_comparison_that_jumps_warns_instead_of_printing_a_ride():
    """The same 0.3 m half-round at 60 km/h in a comparison: the passive run's longest
    all-wheels-off stretch (the ballistic flight checked above) is recorded, and the
    comparison's warnings name that run; a 0.05 m bump at 10 km/h gives no such warning."""
    from tracksusp.road import RoadCase
    from tracksusp.study.compare import run_comparison

    v = tracksusp.m113()
    jump = RoadCase("jump", HalfRound(0.3, 10.0, wheel_radius=0.305), speeds=(60 / 3.6,))
    runs = run_comparison(v, [jump], controllers=["passive"], duration=4.0, wheels="unsprung")
    traj = tracksusp.simulate(v, jump.road, 60 / 3.6, 4.0, "nonlinear", wheels="unsprung", dt=2e-3)
    with pytest.raises(LiftOffError) as info:
        check_ground_contact(traj)
    (run,) = runs
    assert run.stats["airborne_s"] == pytest.approx(info.value.airborne, abs=2 * traj.dt)
    (w,) = [w for w in runs.warnings if "left the ground" in w]
    assert "passive on jump at 60 km/h" in w
    small = RoadCase("small", HalfRound(0.05, 10.0, wheel_radius=0.305), speeds=(10 / 3.6,))
    calm = run_comparison(v, [small], controllers=["passive"], duration=4.0, wheels="unsprung")
    assert not [w for w in calm.warnings if "left the ground" in w]
