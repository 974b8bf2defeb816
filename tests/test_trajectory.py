"""Trajectory as a result object in python-control's manner: to_pandas with units, plot."""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from tracksusp.controller import ActuatorSpec, Controller
from tracksusp.road import SineRoad
from tracksusp.sim import Trajectory, simulate

matplotlib.use("Agg")


class _Hold(Controller):
    """A constant force at stations 1 and 2 (so the run has u[i] signals)."""

    name = "hold"
    dt = 0.01

    def __init__(self):
        self.actuator = ActuatorSpec((1, 2), 5e3)

    def step(self, m):
        return np.full(2, 1e3)


@pytest.fixture(scope="module")
def run(vehicle):
    return simulate(vehicle, SineRoad(0.05, 8.0), 10.0, 0.5, "linear", controller=_Hold())


def test_to_pandas_indexes_time_and_carries_units_and_meta(run):
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "t" and df.shape == (len(run), len(run.signals))
    np.testing.assert_array_equal(df.index.to_numpy(), run.t)
    assert list(df.columns) == list(run.signals)
    units = df.attrs["units"]
    assert units["t"] == "s"
    assert units["phi"] == "rad"
    assert units["z_acc"] == "m/s²"
    assert units["defl[1]"] == "m"
    assert units["u[2]"] == "N"
    assert units["u_cmd[1]"] == "N" and units["w[3]"] == "m" and units["acc_driver"] == "m/s²"
    assert df.attrs["meta"]["model"] == "linear" and df.attrs["meta"]["controller"] == "hold"
    np.testing.assert_array_equal(df["u[2]"].to_numpy(), run["u[2]"])


def test_to_pandas_selects_signals_by_alias(run):
    df = run.to_pandas(["pitch", "bounce_acc", "phi"])
    assert list(df.columns) == ["phi", "z_acc"]  # canonical names, one column each
    assert df.attrs["units"] == {"t": "s", "phi": "rad", "z_acc": "m/s²"}
    np.testing.assert_array_equal(df["phi"].to_numpy(), run["pitch"])


def test_aliases_come_from_the_one_vocabulary(run):
    """pitch_rate and pitch_dot both name phi_dot (tracksusp.signals.ALIASES)."""
    np.testing.assert_array_equal(run["pitch_rate"], run["phi_dot"])
    np.testing.assert_array_equal(run["pitch_dot"], run["phi_dot"])
    assert "bounce_vel" in run and "nope" not in run


def test_to_frame_and_to_csv_keep_their_layout(run, tmp_path):
    frame = run.to_frame(["pitch", "u[1]"])
    assert list(frame.columns) == ["t", "phi", "u[1]"]
    np.testing.assert_array_equal(frame["t"].to_numpy(), run.t)
    path = tmp_path / "run.csv"
    run.to_csv(path, ["pitch", "u[1]"])
    back = pd.read_csv(path)
    assert list(back.columns) == ["t", "phi", "u[1]"]
    np.testing.assert_allclose(back["phi"], run["phi"], rtol=1e-8, atol=1e-15)


def test_plot_returns_a_figure_with_one_axis_per_signal(run):
    fig = run.plot(signals=("pitch", "defl", "u"))
    assert isinstance(fig, Figure)
    axes = fig.get_axes()
    assert len(axes) == 3
    assert "deg" in axes[0].get_ylabel()  # angles drawn in degrees
    assert len(axes[1].get_lines()) == 5  # every station's deflection on one axis
    assert len(axes[2].get_lines()) == 2


def test_units_of_an_unknown_signal_are_none():
    tr = Trajectory([0.0, 1.0], ["phi", "mystery"], np.zeros((2, 2)))
    assert tr.units() == {"phi": "rad", "mystery": None}
    assert tr.to_pandas().attrs["units"]["mystery"] is None
