"""Names and units of the plant's signals, and the results as pandas tables and matplotlib
figures: columns named by the plant, the time index, the alignment of N- and (N+1)-sample
signals, the labels on the axes, and the errors for bad requests."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.models import quadrotor
from support.designs import stand_in
from support.plants import small_plant

pd = pytest.importorskip("pandas")
pytest.importorskip("matplotlib")

MATS = ("A", "B", "G", "Cr", "C", "H", "V")


def named_plant(dt=0.1, **names):
    """small_plant (n=4, m=2, nd=2, r=2, p=4, nv=4) with names and units."""
    base = small_plant()
    kw = dict(state_names=["pos", "vel", "a", "b"], state_units=["m", "m/s", "", "rad"],
              input_names=["F", "T"], input_units=["N", "N m"],
              output_names=["pos_out", "angle"], output_units=["m", "rad"],
              measurement_names=["y_a", "y_b", "y_c", "y_d"],
              disturbance_names=["wind", "load"], disturbance_units=["N", "N m"])
    kw.update(names)
    return mt.Plant(*(getattr(base, k) for k in MATS), dt=dt, **kw)


def run(plant, N=20, **kw):
    r = np.tile([1.0, -0.5], (N + 1, 1))
    return mt.simulate(plant, stand_in(plant), r, d=[0.2, -0.1], **kw)


# -- the plant's names and units --------------------------------------------------------------

def test_default_names_and_units():
    p = small_plant()
    assert p.state_names == ["x0", "x1", "x2", "x3"]  # the C++ core's "x<i>" (messages)
    assert p.input_names == ["u0", "u1"] and p.output_names == ["yr0", "yr1"]
    assert p.measurement_names == ["y0", "y1", "y2", "y3"]
    assert p.disturbance_names == ["d0", "d1"]
    assert p.state_units == [""] * 4 and p.output_units == [""] * 2


@pytest.mark.parametrize("arg, value, match", [
    ("input_names", ["a"], r"input_names must have 2 entries, got 1"),
    ("output_units", ["m", "m", "m"], r"output_units must have 2 entries, got 3"),
    ("measurement_names", ["a", "b", "c"], r"measurement_names must have 4 entries, got 3"),
    ("state_names", ["a", "b"], r"state_names must have 4 entries, got 2"),
    ("disturbance_units", ["N"], r"disturbance_units must have 2 entries, got 1"),
    ("state_units", ["m"] * 5, r"state_units must have 4 entries, got 5"),
    ("measurement_units", ["m"] * 3, r"measurement_units must have 4 entries, got 3"),
    ("input_units", ["N"], r"input_units must have 2 entries, got 1"),
    ("output_names", "ab", r"output_names must be a sequence of 2 strings, got the single string 'ab'"),
    ("input_names", 3, r"input_names must be a sequence of 2 strings, got int"),
    ("input_names", ["F", "F"], r"input_names has 'F' twice \(entries 0 and 1\)"),
    ("disturbance_names", ["wind", ""], r"disturbance_names\[1\] is empty"),
])
def test_bad_names_and_units(arg, value, match):
    with pytest.raises(mt.InputError, match=match):
        named_plant(**{arg: value})


def test_state_names_reach_the_core_messages():
    p = named_plant()
    assert list(p._core.state_names) == ["pos", "vel", "a", "b"]


def test_quadrotor_names_and_si_units():
    p = quadrotor()
    assert p.output_names == ["u", "v", "psi", "Z"] == p.track_names
    assert p.output_units == ["m/s", "m/s", "rad", "m"]
    assert p.input_names == ["d_pitch", "d_roll", "d_yaw", "d_asc"]
    assert p.input_units == ["rad/s"] * 4
    assert p.disturbance_units == ["m/s^2"] * 3
    assert dict(zip(p.state_names, p.state_units)) == {
        "n1": "rad/s", "n2": "rad/s", "n3": "rad/s", "n4": "rad/s", "u": "m/s", "v": "m/s",
        "w": "m/s", "P": "rad/s", "Q": "rad/s", "R": "rad/s", "phi": "rad", "theta": "rad",
        "psi": "rad", "Z": "m"}
    assert p.measurement_names[4:7] == ["u_dot", "v_dot", "w_dot"]
    assert p.measurement_units[4:7] == ["m/s^2"] * 3 and p.measurement_units[-1] == "m"
    # the measurement matrix agrees with the names: h = -Z, the angles read the angles
    C = p.C
    assert C[-1, p.state_names.index("Z")] == -1.0
    for name in ("phi", "theta", "psi", "P"):
        assert C[p.measurement_names.index(name), p.state_names.index(name)] == 1.0


# -- to_pandas ------------------------------------------------------------------------------

def test_to_pandas_columns_index_and_alignment():
    res = run(named_plant(dt=0.1), N=20)
    df = res.to_pandas()
    assert df.shape == (21, 4 + 4 + 2 + 2 + 2 + 2 + 2)  # x xhat dhat u yr r e
    assert df.index.name == "t" and df.attrs["time_unit"] == "s"
    np.testing.assert_allclose(df.index.to_numpy(), 0.1 * np.arange(21))
    assert list(df.columns[:4]) == ["x:pos", "x:vel", "x:a", "x:b"]
    assert ["e:pos_out", "e:angle"] == [c for c in df.columns if c.startswith("e:")]
    assert "dhat:wind" in df.columns and "u:T" in df.columns and "r:angle" in df.columns
    np.testing.assert_array_equal(df["x:vel"].to_numpy(), res.x[:, 1])
    np.testing.assert_array_equal(df["e:angle"].to_numpy(), res.e[:, 1])
    # u_k is applied at k = 0..N-1: row N has none
    np.testing.assert_array_equal(df["u:F"].to_numpy()[:20], res.u[:, 0])
    assert np.isnan(df["u:F"].iloc[-1]) and np.isnan(df["xhat:b"].iloc[-1])
    assert not df.filter(regex="^(x|yr|r|e):").isna().any().any()
    assert df.attrs["units"]["x:vel"] == "m/s" and df.attrs["units"]["e:angle"] == "rad"
    assert df.attrs["units"]["u:T"] == "N m" and df.attrs["units"]["xhat:a"] == ""


def test_to_pandas_chosen_signals_and_recorded_ones():
    res = run(named_plant(), N=5, record_signals=True)
    df = res.to_pandas(["e", "y", "v"])
    assert list(df.columns) == (["e:pos_out", "e:angle"] + ["y:y_a", "y:y_b", "y:y_c", "y:y_d"]
                                + ["v:v0", "v:v1", "v:v2", "v:v3"])
    np.testing.assert_array_equal(df.filter(regex="^y:").to_numpy()[:5], res.y)
    assert list(res.to_pandas("d").columns) == ["d:wind", "d:load"]
    assert "w:load" in res.to_pandas().columns  # the default holds every recorded signal


def test_to_pandas_without_dt_indexes_steps():
    res = run(small_plant(dt=None), N=4)
    df = res.to_pandas("x")
    assert df.index.name == "k" and list(df.index) == [0, 1, 2, 3, 4]
    assert df.attrs["time_unit"] == "step" and list(df.columns) == ["x:x0", "x:x1", "x:x2", "x:x3"]


def test_to_pandas_names_follow_out_reuse():
    a, b = named_plant(), small_plant()
    res = run(a, N=4)
    again = run(b, N=4, out=res)
    assert again is res and "e:yr0" in res.to_pandas("e").columns


@pytest.mark.parametrize("signals, match", [
    ("z", r"unknown signal 'z'; valid: x, xhat, dhat, u, yr, r, e, y, d, w, v"),
    (["e", "e"], "a signal is repeated"),
    ([], "signals is empty"),
    ([3], "unknown signal 3"),
    ("y", r"signal 'y' was not recorded by this run \(simulate\(..., record_signals=True\)"),
])
def test_to_pandas_bad_signals(signals, match):
    res = run(named_plant(), N=3)
    with pytest.raises(mt.InputError, match=match):
        res.to_pandas(signals)


def test_monte_carlo_to_pandas():
    p = named_plant(dt=0.5)
    des = stand_in(p)
    r = np.tile([1.0, -0.5], (7, 1))
    mc = mt.monte_carlo(p, [des, des], r, w=mt.GaussianNoise(0.01 * np.eye(2)),
                        realisations=3, trajectories=True, threads=1)
    df = mc.to_pandas(["e", "u"])
    assert df.index.names == ["design", "realisation", "t"] and df.shape == (2 * 3 * 7, 4)
    np.testing.assert_array_equal(df.loc[(1, 2)]["e:angle"].to_numpy(), mc.e[1, 2, :, 1])
    np.testing.assert_array_equal(df.loc[(0, 1)]["u:T"].to_numpy()[:6], mc.u[0, 1, :, 1])
    assert np.isnan(df.loc[(0, 1)]["u:T"].iloc[-1])
    np.testing.assert_allclose(df.loc[(0, 0)].index.to_numpy(), 0.5 * np.arange(7))
    one = mt.monte_carlo(p, des, r, realisations=2, trajectories=True, threads=1).to_pandas()
    assert one.index.names == ["realisation", "t"] and "dhat:load" in one.columns
    with pytest.raises(mt.InputError, match=r"trajectories=True"):
        mt.monte_carlo(p, des, r, realisations=2, threads=1).to_pandas()


# -- plot -----------------------------------------------------------------------------------

def test_plot_one_axes_per_channel_with_names_and_units(tmp_path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    res = run(named_plant(dt=0.1), N=10)
    fig = res.plot(("e", "u"))
    axes = fig.get_axes()
    assert [a.get_ylabel() for a in axes] == ["e:pos_out [m]", "e:angle [rad]", "u:F [N]",
                                              "u:T [N m]"]
    assert axes[-1].get_xlabel() == "t [s]"
    line = axes[3].get_lines()[0]
    np.testing.assert_allclose(line.get_xdata(), 0.1 * np.arange(10))  # u: k = 0..N-1
    np.testing.assert_array_equal(line.get_ydata(), res.u[:, 1])
    assert isinstance(fig.canvas, FigureCanvasAgg)  # no pyplot, no window
    fig.savefig(tmp_path / "e.png")
    assert (tmp_path / "e.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_overlays_signals_of_the_same_channels():
    res = run(named_plant(), N=10)
    axes = res.plot(["yr", "r"]).get_axes()
    assert [a.get_ylabel() for a in axes] == ["pos_out [m]", "angle [rad]"]
    lines = axes[1].get_lines()
    assert [ln.get_label() for ln in lines] == ["yr (tracked output)", "r (reference)"]
    np.testing.assert_array_equal(lines[1].get_ydata(), res.r[:, 1])


def test_plot_into_given_axes():
    from matplotlib.figure import Figure
    res = run(small_plant(dt=None), N=5)
    fig = Figure()
    ax = fig.add_subplot()
    assert res.plot(("e", "x"), ax=ax) is fig
    assert len(ax.get_lines()) == 2 + 4 and ax.get_xlabel() == "step k"
    assert [ln.get_label() for ln in ax.get_lines()][:2] == ["e:yr0", "e:yr1"]
    two = Figure().subplots(2, 1)
    res.plot("e", ax=two)
    assert two[1].get_ylabel() == "e:yr1"
    with pytest.raises(mt.InputError, match=r"ax must be one Axes or 4 Axes \(one per channel\), got 2"):
        res.plot("x", ax=two)
