"""mt.monte_carlo: reproducibility by seed and across thread counts, agreement with
simulate, several designs, metrics-only mode, bad input."""

import numpy as np
import pytest

from minimax_track import _core
from minimax_track.errors import InputError
from minimax_track.metrics import tracking_metrics
from minimax_track.montecarlo import monte_carlo
from minimax_track.signals import GaussianNoise, UniformNoise, realisation_seed
from minimax_track.simulation import simulate
from support.designs import real_design, stand_in
from support.plants import small_plant


@pytest.fixture
def setup():
    plant = small_plant()
    des = stand_in(plant)
    N = 120
    rng = np.random.default_rng(2)
    kw = dict(r=rng.standard_normal((N + 1, plant.r)), d=rng.standard_normal((N, plant.nd)),
              w=GaussianNoise(0.05 * np.eye(plant.nd)), v=UniformNoise(0.1 * np.ones(plant.nv)),
              x0=rng.standard_normal(plant.n))
    return plant, des, kw


def test_identical_for_any_thread_count(setup):
    plant, des, kw = setup
    runs = [monte_carlo(plant, des, realisations=13, seed=9, threads=t, trajectories=True, **kw)
            for t in (1, 2, 3, 8)]
    for other in runs[1:]:
        np.testing.assert_array_equal(other.x, runs[0].x)
        np.testing.assert_array_equal(other.u, runs[0].u)
        np.testing.assert_array_equal(other.rms, runs[0].rms)
        np.testing.assert_array_equal(other.steady_state, runs[0].steady_state)


def test_zero_steps_keep_trajectory_shapes(setup):
    """N = 0: x and yr hold x_0 and yr_0, the per-step arrays are empty."""
    plant, des, kw = setup
    r0 = kw["r"][:1]
    mc = monte_carlo(plant, des, r0, w=kw["w"], v=kw["v"], x0=kw["x0"], realisations=3,
                     threads=2, trajectories=True)
    assert mc.x.shape == (3, 1, plant.n) and mc.u.shape == (3, 0, plant.m)
    np.testing.assert_array_equal(mc.x[:, 0], np.broadcast_to(kw["x0"], (3, plant.n)))
    assert mc.xhat.shape == (3, 0, plant.n) and mc.dhat.shape == (3, 0, plant.nd)
    assert mc.e.shape == (3, 1, plant.r)
    np.testing.assert_array_equal(mc.e[:, 0], mc.yr[:, 0] - r0[0])


def test_realisation_equals_simulate(setup):
    plant, des, kw = setup
    mc = monte_carlo(plant, des, realisations=5, seed=4, threads=2, trajectories=True, **kw)
    assert mc.x.shape == (5, 121, plant.n) and mc.xhat.shape == (5, 120, plant.n)
    assert mc.dhat.shape == (5, 120, plant.nd) and mc.u.shape == (5, 120, plant.m)
    assert mc.e.shape == (5, 121, plant.r) and mc.rms.shape == (5, plant.r)
    for i in (0, 3):
        assert mc.seeds[i] == realisation_seed(4, i)
        sim = simulate(plant, des, seed=realisation_seed(4, i), **kw)
        np.testing.assert_array_equal(mc.x[i], sim.x)
        np.testing.assert_array_equal(mc.xhat[i], sim.xhat)
        np.testing.assert_array_equal(mc.u[i], sim.u)
        np.testing.assert_array_equal(mc.e[i], sim.e)
    # Realisations differ from each other (the noise is drawn anew).
    assert np.abs(mc.x[0] - mc.x[1]).max() > 1e-3


def test_metrics_match_trajectories(setup):
    plant, des, kw = setup
    win, steady = (10, 100), (-30, None)
    full = monte_carlo(plant, des, realisations=4, trajectories=True, window=win,
                       steady_window=steady, **kw)
    lean = monte_carlo(plant, des, realisations=4, window=win, steady_window=steady, **kw)
    assert lean.x is None and lean.e is None
    np.testing.assert_array_equal(lean.rms, full.rms)
    for i in range(4):
        m = tracking_metrics(full.e[i], win, steady)
        np.testing.assert_allclose(full.rms[i], m.rms, rtol=1e-14)
        np.testing.assert_allclose(full.max[i], m.max, rtol=0)
        np.testing.assert_allclose(full.steady_state[i], m.steady_state, rtol=1e-13, atol=1e-15)
    assert lean.metrics.window == (10, 100) and lean.metrics.steady_window == (91, 121)


def test_several_designs_share_the_noise(setup):
    plant, des, kw = setup
    other = stand_in(plant, seed=7, qw=1.0)
    both = monte_carlo(plant, [des, other], realisations=3, trajectories=True, **kw)
    assert both.rms.shape == (2, 3, plant.r) and both.x.shape == (2, 3, 121, plant.n)
    alone = monte_carlo(plant, other, realisations=3, trajectories=True, **kw)
    np.testing.assert_array_equal(both.x[1], alone.x)
    assert np.abs(both.x[0] - both.x[1]).max() > 1e-6


def test_seed_changes_results(setup):
    plant, des, kw = setup
    a = monte_carlo(plant, des, realisations=3, seed=1, **kw)
    b = monte_carlo(plant, des, realisations=3, seed=1, **kw)
    c = monte_carlo(plant, des, realisations=3, seed=2, **kw)
    np.testing.assert_array_equal(a.rms, b.rms)
    assert np.abs(a.rms - c.rms).max() > 1e-6


@pytest.mark.parametrize("bad", [
    dict(realisations=0), dict(realisations=2.5), dict(threads=0), dict(seed=-3),
    dict(window=(50, 40)), dict(steady_window=(200, None)), dict(design=[]),
    dict(N=-1), dict(x0=np.zeros(2)),
])
def test_bad_input(setup, bad):
    plant, des, kw = setup
    kw = dict(kw)
    design = bad.pop("design", des)
    if "N" in bad:
        kw["r"] = np.zeros(plant.r)
    kw.update(bad)
    with pytest.raises(InputError):
        monte_carlo(plant, design, **kw)


@pytest.mark.parametrize("case", ["small", "large", "preview"])
def test_lanes_give_the_same_bits(case):
    """Realisations stepped in lockstep (lanes) are each the run simulate gives, bit for bit:
    the products share the loads of their matrices but keep each lane's sums. Sizes cover
    one and several 32-row panels of the packed products and lane groups of 4, 2 and 1."""
    n = {"small": 4, "large": 37, "preview": 6}[case]
    plant = small_plant(seed=3, n=n, m=3, nd=2, r=2, p=n)
    des = real_design(plant) if case == "preview" else stand_in(plant)
    N = 140 if case == "preview" else 40  # preview: across the simulator's 64-step blocks
    rng = np.random.default_rng(5)
    kw = dict(r=rng.standard_normal((N + 1, plant.r)), d=rng.standard_normal((N, plant.nd)),
              w=GaussianNoise(0.05 * np.eye(plant.nd)), v=UniformNoise(0.1 * np.ones(plant.nv)),
              x0=rng.standard_normal(plant.n))
    if case == "preview":
        kw.update(preview=7, extend="hold")
    runs = {lanes: monte_carlo(plant, des, realisations=11, seed=2, threads=2, lanes=lanes,
                               trajectories=True, **kw)
            for lanes in (1, 2, 3, 4, 8, None)}
    for lanes, mc in runs.items():
        for name in ("x", "xhat", "dhat", "u", "e"):
            np.testing.assert_array_equal(getattr(mc, name), getattr(runs[1], name),
                                          err_msg=f"lanes={lanes}: {name}")
        np.testing.assert_array_equal(mc.rms, runs[1].rms)
    sim = simulate(plant, des, seed=realisation_seed(2, 9), **kw)
    np.testing.assert_array_equal(runs[4].x[9], sim.x)
    np.testing.assert_array_equal(runs[4].u[9], sim.u)


def test_default_lanes_and_several_designs(setup):
    """32 realisations take the default 4 lanes; with two designs each design's blocks are its
    own (common random numbers): the same bits as one lane."""
    plant, des, kw = setup
    assert _core.monte_carlo_lanes(32, 2) == 4
    designs = [des, stand_in(plant, seed=2, qw=0.3)]
    auto = monte_carlo(plant, designs, realisations=32, seed=1, threads=2, trajectories=True, **kw)
    one = monte_carlo(plant, designs, realisations=32, seed=1, threads=2, lanes=1,
                      trajectories=True, **kw)
    np.testing.assert_array_equal(auto.x, one.x)
    np.testing.assert_array_equal(auto.u, one.u)
    np.testing.assert_array_equal(auto.rms, one.rms)


def test_lanes_with_a_nonlinear_model():
    """The quadrotor's nonlinear model: the model steps lane by lane, the controller's
    products are shared; each realisation is still the single run's."""
    from minimax_track.models import quadrotor_nonlinear
    from minimax_track.scenarios.quadrotor_spiral import design_quadrotor, paper_weights
    from minimax_track.scenarios.quadrotor_spiral.problem import (D_EARTH, IDX, TS,
                                                                  spiral_reference)
    from minimax_track.signals import EarthFrame
    design = design_quadrotor(paper_weights())
    plant = design.plant
    kw = dict(r=spiral_reference(0.5, TS), d=np.asarray(D_EARTH),
              w=UniformNoise(np.full(3, 0.02)), v=GaussianNoise(np.eye(plant.nv)),
              model=quadrotor_nonlinear(TS),
              d_frame=EarthFrame(psi=IDX["psi"], theta=IDX["theta"], phi=IDX["phi"]))
    a = monte_carlo(plant, design, realisations=5, lanes=3, trajectories=True, **kw)
    b = monte_carlo(plant, design, realisations=5, lanes=1, trajectories=True, **kw)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)
    assert np.abs(a.x[0] - a.x[1]).max() > 0  # the realisations differ


@pytest.mark.parametrize("lanes", [0, 9, 2.5])
def test_bad_lanes(setup, lanes):
    plant, des, kw = setup
    with pytest.raises(InputError, match="lanes"):
        monte_carlo(plant, des, lanes=lanes, **kw)
