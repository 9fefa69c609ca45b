"""Issue 12, "Show it": the figure-eight with climb-rate steps (its reference), and what
preview buys on the quadrotor (the comparison, its table and figure)."""

import numpy as np
import pytest

import minimax_track as mt
from minimax_track.scenarios.quadrotor_preview import (CASES, CLIMB_RATES, FIGURE_EIGHT,
                                                       METRIC_KEYS, compare_preview,
                                                       error_metrics, figure_eight_reference,
                                                       fly, preview_table)
from minimax_track.scenarios.quadrotor_spiral import TS, design_quadrotor, run


def test_reference_shape_start_and_prefix():
    r = figure_eight_reference(20.0)
    assert r.shape == (1601, 4)
    longer = figure_eight_reference(20.0, extra_steps=160)
    assert longer.shape == (1761, 4)
    np.testing.assert_array_equal(longer[:1601], r)  # the planned path does not depend on Np
    hover = int(FIGURE_EIGHT["start"] / TS)
    assert np.all(r[:hover + 1, :3] == 0.0)  # hover first: no reference step at the start
    assert np.all(r[:, 1] == 0.0)  # nose first: no sideways velocity


def test_reference_is_smooth_and_bends():
    r = figure_eight_reference(60.0)
    # The speed eases in: its increments stay small (the largest acceleration of the path
    # is 0.3 m/s^2; a step of 0.74 m/s would show as 0.74 here).
    assert np.max(np.abs(np.diff(r[:, 0]))) < 0.3 * TS * 1.01
    # The heading is continuous (unwrapped) and swings by 270 degrees: not a ramp.
    assert np.max(np.abs(np.diff(r[:, 2]))) < 0.7 * TS
    assert np.ptp(r[:, 2]) == pytest.approx(1.5 * np.pi, rel=1e-3)
    second = np.diff(r[:, 2], 2)
    assert np.max(np.abs(second)) > 1e-5  # it bends: a ramp has zero second differences


def test_reference_altitude_follows_the_climb_schedule():
    r = figure_eight_reference(60.0)
    t = np.arange(r.shape[0]) * TS
    rate = np.diff(r[:, 3]) / TS
    start = 0.0
    for end, expected in CLIMB_RATES:
        inside = (t[:-1] >= start + TS) & (t[1:] <= min(end, 60.0) - TS)
        np.testing.assert_allclose(rate[inside], expected, atol=1e-12)
        start = end
    assert r[0, 3] == 0.0 and r[-1, 3] == pytest.approx(0.0, abs=1e-12)  # back to the start


@pytest.mark.parametrize("bad", [dict(duration=0.0), dict(duration=np.nan), dict(extra_steps=-1),
                                 dict(extra_steps=1.5), dict(a=-1.0), dict(period=0.0),
                                 dict(ease=-1.0), dict(dt=np.inf)])
def test_reference_bad_arguments(bad):
    with pytest.raises(mt.InputError):
        figure_eight_reference(**{"duration": 10.0, **bad})


@pytest.fixture(scope="module")
def comparison():
    # 20 s hold three corners of the climb schedule (7, 12, 17 s) and half a figure.
    return compare_preview(duration=20.0, cases=("linear, no noise", "linear+w"))


def test_comparison_rows(comparison):
    c = comparison
    assert set(c.designs) == {"minimax", "2 gamma"}
    for key, d in c.designs.items():
        assert c.reach[key] == d.preview_reach > 160
        assert c.lengths(key) == [0, 10, 40, 160, c.reach[key]]
    assert len(c.rows) == 2 * 2 * 5
    for row in c.rows:
        assert not row["error"] and all(np.isfinite(row[k]) for k in METRIC_KEYS)


@pytest.mark.parametrize("design", ["minimax", "2 gamma"])
def test_preview_lowers_the_cost_the_law_minimises(comparison, design):
    # The law is optimal for the incremental cost of ERRATA E4; on the noise-free linear
    # plant more preview must not raise it (slack 1e-9: rounding in the sums), and the
    # longest useful preview cuts it by more than 100x (measured: 1.2e5 x for the minimax
    # design, whose large KS2 kicks at every corner of the climb schedule; 300 x at 2 gamma).
    rows = [r for r in comparison.rows if r["design"] == design and r["case"] == "linear, no noise"]
    cost = [r["cost"] for r in rows]
    assert all(b <= a * (1 + 1e-9) for a, b in zip(cost, cost[1:])), cost
    assert cost[-1] < cost[0] / 100


def test_np_zero_is_the_paper_law(comparison):
    d = comparison.designs["minimax"]
    r = figure_eight_reference(20.0)
    plain = run(d, reference=r, wind=True, sensor_noise=True)
    np.testing.assert_array_equal(comparison.results[("minimax", "linear+w", 0)].e, plain.e)


def test_fly_matches_simulate_with_preview():
    d = design_quadrotor()
    res = fly(d, "linear, no noise", 40, duration=5.0)
    r = figure_eight_reference(5.0, extra_steps=40)
    ref = mt.simulate(d.plant, d, r, d=np.array([0.15, 0.05, -0.05]), preview=40,
                      d_frame=mt.EarthFrame(psi=12))
    np.testing.assert_array_equal(res.e, ref.e)
    assert set(error_metrics(res, d.weights)) == set(METRIC_KEYS)


def test_table_and_figure(comparison, tmp_path):
    text = preview_table(comparison)
    assert "(reach)" in text and "linear, no noise:" in text and "cost" in text
    assert text.count("\n  minimax ") == 2 * 5
    pytest.importorskip("matplotlib")
    from minimax_track.scenarios.plots import plot_preview
    path = plot_preview(comparison, str(tmp_path / "preview.png"), cases=tuple(CASES))
    with open(path, "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"


def test_study_point_and_toml():
    # Preview as a study axis (issue 12): the TOML's point function, one point each way.
    import os

    from minimax_track.scenarios.quadrotor_preview.study import point
    row0 = point(0, gamma_margin=2.0, duration=5.0)
    row40 = point(40, gamma_margin=2.0, duration=5.0)
    assert row0["gamma"] == row40["gamma"] and row0["preview_reach"] > 160
    assert set(METRIC_KEYS) <= set(row40)
    assert row40["cost"] != row0["cost"]  # the axis changes the flight
    with pytest.raises(ValueError, match="case must be one of"):
        point(0, case="spiral")
    pytest.importorskip("pandas")
    from minimax_track.study import config
    toml = os.path.join(os.path.dirname(__file__), "..", "examples", "quadrotor_preview_study.toml")
    if not os.path.exists(toml):
        pytest.skip("examples/ not available (installed package only)")
    cfg = config.load(toml)
    assert cfg.function.attr == "point"
    points = list(cfg.space)
    assert {p["preview"] for p in points} >= {0, 10, 40, 160, 1280}
