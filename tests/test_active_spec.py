"""Design-file sections [active] and [controllers]: parsing, defaults, errors naming key paths;
and the comparison table and CLI (physics: what a dissipative damper and an actuator do)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tracksusp.active.cost import CostWeights, cost_matrices, default_allowed
from tracksusp.active.model import design_model
from tracksusp.active.spec import controllers_for, default_actuator
from tracksusp.controller import ActuatorSpec
from tracksusp.design import design_path, load_design, loads_design
from tracksusp.errors import DesignError
from tracksusp.road import SineRoad
from tracksusp.study.compare import run_comparison


@pytest.fixture(scope="module")
def base_text():
    text = design_path("m113").read_text(encoding="utf-8")
    return text


def _with(base_text, extra):
    return loads_design(base_text + "\n" + extra)


def test_bundled_active_design_parses():
    v = load_design("m113_active")
    act = v.actuators
    assert act == ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, True)
    specs = v.controllers
    assert {"skyhook", "lqr", "lqg", "mpc"} <= set(specs)
    assert specs["lqr"].options["preview"] == 3.0
    assert specs["lqr"].options["weights"].allowed["stroke"] == 0.10
    ctrls = controllers_for(v, ["passive", "skyhook", "lqr", "mpc"])
    assert [c.name for c in ctrls.values()] == ["passive", "skyhook", "lqr", "mpc"]


@pytest.mark.parametrize(
    "extra, field",
    [
        ("[active]\nforce_limit = -1.0", "active.force_limit"),
        ("[active]\nstations = [1, 9]\nforce_limit = 1e4", "active.stations[1]"),
        ("[active]\nforce_limit = 1e4\nbandwidth = 3", "active.bandwidth"),
        ("[active]\nstations = [1]", "active.force_limit"),
        ("[controllers.lqr.weights]\nstroke = -1.0", "controllers.lqr.weights.stroke"),
        ("[controllers.lqr.weights]\nforce = 0.0", "controllers.lqr.weights.force"),
        ("[controllers.lqr.allowed]\nstroke = 0.0", "controllers.lqr.allowed.stroke"),
        ("[controllers.lqr.weights]\nspeed = 1.0", "controllers.lqr.weights.speed"),
        ("[controllers.lqr]\npreview = 'far'", "controllers.lqr.preview"),
        ("[controllers.mpc]\nhorizon = 0", "controllers.mpc.horizon"),
        ("[controllers.mpc]\nsolver = 'cplex9'", "controllers.mpc.solver"),
        ("[controllers.x]\ntype = 'pid'", "controllers.x.type"),
        ("[controllers.skyhook]\nc_min = 5e4\nc_max = 1e4", "controllers.skyhook.c_min"),
        ("[controllers.lqg.noise]\nacc = 0", "controllers.lqg.noise.acc"),
    ],
)
def test_bad_sections_name_the_key_path(base_text, extra, field):
    with pytest.raises(DesignError) as err:
        _with(base_text, extra)
    assert err.value.field == field


def test_bryson_defaults_follow_the_vehicle(vehicle):
    act = default_actuator(vehicle)
    allowed = default_allowed(vehicle, act)
    assert allowed["stroke"] == min(
        min(s.jounce_travel, s.rebound_travel) for s in vehicle.stations
    )
    assert allowed["force"] == act.force_limit
    # the pitch acceleration that gives the allowed acceleration at the driver
    assert allowed["pitch_acc"] * abs(vehicle.driver.x) == pytest.approx(allowed["bounce_acc"])
    # a term at its allowed value costs its relative weight (Bryson's rule)
    m = design_model(vehicle, act)
    cm = cost_matrices(m, CostWeights({"stroke": 2.0}))
    i = cm.names.index("defl[3]")
    assert cm.W[i, i] * allowed["stroke"] ** 2 == pytest.approx(2.0)
    assert cm.R[0, 0] * act.force_limit**2 == pytest.approx(1.0)


@pytest.fixture(scope="module")
def short_runs():
    v = load_design("m113_active")
    return run_comparison(
        v,
        roads={"sine": SineRoad(0.1, 8.0)},
        speeds=[8.0],
        controllers=["skyhook", "lqr"],
        model="linear",
        wheels="rigid",
        duration=6.0,
        settle=3.0,
    )


@pytest.fixture(scope="module")
def short_table(short_runs):
    return short_runs.table()


def test_comparison_plot_draws_the_reductions(short_runs):
    """``runs.plot()`` draws, per active controller, 100·(1 − pitch acc. / passive), the
    reduction recomputed here from the runs' own metrics."""
    passive = next(r for r in short_runs if r.controller == "passive").metrics["pitch_acc_rms"]
    want = {
        r.controller: 100.0 * (1.0 - r.metrics["pitch_acc_rms"] / passive)
        for r in short_runs
        if r.controller != "passive"
    }
    ax = short_runs.plot().axes[0]
    got = {c.get_label(): c.patches[0].get_height() for c in ax.containers}
    assert got == pytest.approx(want, rel=1e-12)
    assert 0 < want["lqr"] < 100  # the LQR reduces the pitch acceleration, not to zero


def test_compare_table_shape_and_physics(short_table):
    df = short_table
    for col in (
        "road",
        "speed",
        "controller",
        "pitch_acc_rms",
        "driver_acc_rms",
        "absorbed_power",
        "force_rms",
    ):
        assert col in df.columns
    assert list(df["controller"]) == ["passive", "skyhook", "lqr"]
    assert (df["speed"] == 8.0).all()
    row = df.set_index("controller")
    assert row.loc["passive", "force_rms"] == 0.0
    assert row.loc["passive", "pitch_acc_reduction"] == 0.0
    # a semi-active damper only dissipates: the mean power it delivers is negative
    assert row.loc["skyhook", "power_mean"] < 0.0
    assert row.loc["skyhook", "power_abs_mean"] == pytest.approx(-row.loc["skyhook", "power_mean"])
    # the active suspension at the pitch resonance: less pitch acceleration than passive
    assert row.loc["lqr", "pitch_acc_rms"] < 0.5 * row.loc["passive", "pitch_acc_rms"]
    assert 0 < row.loc["lqr", "force_peak"] <= 10e3 * (1 + 1e-9)
    assert math.isclose(
        row.loc["lqr", "pitch_acc_reduction"],
        1 - row.loc["lqr", "pitch_acc_rms"] / row.loc["passive", "pitch_acc_rms"],
    )


def test_cli_compare_json(capsys):
    from tracksusp.cli import main

    rc = main(
        [
            "compare",
            "m113_active",
            "--json",
            "--road",
            "bump",
            "--speed-kmh",
            "10",
            "--controllers",
            "lqr",
            "--model",
            "linear",
            "--wheels",
            "rigid",
            "--duration",
            "4",
        ]
    )
    assert rc == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert [r["controller"] for r in rows] == ["passive", "lqr"]
    assert all(np.isfinite(r["absorbed_power_w"]) for r in rows)


def test_cli_compare_bad_road(capsys):
    from tracksusp.cli import main

    assert main(["compare", "--road", "nosuch", "--quick"]) == 2
    assert "--road" in capsys.readouterr().err


def test_default_actuator_scales_with_the_vehicle():
    """Without [active], the force limit is 1.3 x the largest static station load per side,
    an independent sum: the hull weight shared by the stations by statics (the loads add up to
    m·g per side pair)."""
    from tracksusp.active.spec import DEFAULT_FORCE_FACTOR, default_actuator
    from tracksusp.design import load_design
    from tracksusp.vehicle import GRAVITY

    for name in ("m113", "marder"):
        v = load_design(name).vehicle
        act = default_actuator(v)
        n = v.n_stations
        # the largest station load lies between the mean share and twice it
        share = v.sprung_mass * GRAVITY / (2 * n)
        assert share < act.force_limit / DEFAULT_FORCE_FACTOR < 2 * share
        assert act.stations == tuple(range(1, n + 1))
    heavy, light = (default_actuator(load_design(n).vehicle) for n in ("marder", "m113"))
    assert heavy.force_limit > 2.5 * light.force_limit  # 25 t against 7.8 t
