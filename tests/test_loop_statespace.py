"""The closed loop as a control.StateSpace: control.forced_response gives the trajectories
of mt.simulate to rounding, and the closed-loop spectrum separates (ERRATA E8)."""

import numpy as np
import pytest

control = pytest.importorskip("control")

from minimax_track.loop_statespace import closed_loop_matrices, closed_loop_statespace  # noqa: E402
from minimax_track.simulation import simulate  # noqa: E402
from support.designs import augmented, real_design, stand_in  # noqa: E402
from support.loop import forced_response_trajectories  # noqa: E402
from support.plants import small_plant  # noqa: E402


def check_same(plant, des, N=300, seed=0):
    rng = np.random.default_rng(seed)
    s = dict(r=rng.standard_normal((N + 1, plant.r)), d=rng.standard_normal((N, plant.nd)),
             w=0.1 * rng.standard_normal((N, plant.nd)), v=0.1 * rng.standard_normal((N, plant.nv)),
             x0=rng.standard_normal(plant.n), xhat0=rng.standard_normal(plant.n + plant.nd))
    sim = simulate(plant, des, record_signals=True, **s)
    ref = forced_response_trajectories(plant, des, **s)
    # Different summation order (fused closed-loop matrices): rounding only. The loop is
    # stable, so errors do not grow; measured ~1e-15 relative, 1e-12 leaves a margin of 1000.
    for key in ("x", "xhat", "dhat", "u", "yr", "y"):
        got = getattr(sim, key)
        assert got.shape == ref[key].shape, key
        scale = 1 + np.abs(ref[key]).max()
        np.testing.assert_allclose(got, ref[key], rtol=0, atol=1e-12 * scale, err_msg=key)


def test_forced_response_matches_simulate_stand_in():
    plant = small_plant(seed=4, n=5, m=2, nd=2, r=2, p=5, nv=6)  # V V' > 0
    check_same(plant, stand_in(plant))


def test_forced_response_matches_simulate_real_design():
    plant = small_plant()
    check_same(plant, real_design(plant))


def test_statespace_signals():
    plant = small_plant()
    sys = closed_loop_statespace(plant, stand_in(plant))
    n, nd = plant.n, plant.nd
    assert sys.nstates == 2 * n + nd
    assert sys.ninputs == 2 * plant.r + 2 * nd + plant.nv
    assert sys.input_labels[:2] == ["r_next[0]", "r_next[1]"]
    assert "dhat[1]" in sys.output_labels
    assert sys.isdtime()


def test_closed_loop_spectrum_separates():
    # eig = eig(A - B Kx) U eig(Aa (I - L Ca)): the estimator error runs on A (ERRATA E8).
    plant = small_plant()
    des = stand_in(plant)
    Acl = closed_loop_matrices(plant, des)[0]
    Aa, Ca = augmented(plant)
    expect = np.concatenate([np.linalg.eigvals(plant.A - plant.B @ des.Kx),
                             np.linalg.eigvals(Aa @ (np.eye(plant.n + plant.nd) - des.L @ Ca))])
    got = np.linalg.eigvals(Acl)
    assert np.abs(np.sort_complex(got) - np.sort_complex(expect)).max() < 1e-8


def test_loop_channels_match_simulate():
    # Level/increment inputs and error outputs: the same signals as mt.simulate, to rounding
    # (1e-11 of the signal scale: the recursion is the same loop summed in another order).
    from minimax_track.loop_statespace import loop_channels
    plant = small_plant()
    des = real_design(plant)
    A, B, C, D = loop_channels(plant, des, outputs=("e", "xe", "de", "u"))
    N, rng = 200, np.random.default_rng(1)
    r = np.cumsum(rng.standard_normal((N + 1, plant.r)), axis=0)
    d, w = rng.standard_normal((N, plant.nd)), 0.1 * rng.standard_normal((N, plant.nd))
    v = 0.1 * rng.standard_normal((N, plant.nv))
    sim = simulate(plant, des, r=r, d=d, w=w, v=v, record_signals=True)
    s, out = np.zeros(A.shape[0]), []
    for k in range(N):
        q = np.concatenate([r[k], r[k + 1] - r[k], d[k], w[k], v[k]])
        out.append(C @ s + D @ q)
        s = A @ s + B @ q
    got = np.array(out)
    want = np.hstack([sim.yr[:N] - r[:N], sim.xhat - sim.x[:N], sim.dhat - (d + w), sim.u])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * (1 + np.abs(want).max()))


def test_loop_channels_refuses_unknown_groups():
    from minimax_track.errors import InputError
    from minimax_track.loop_statespace import loop_channels
    plant = small_plant()
    with pytest.raises(InputError, match="inputs must be"):
        loop_channels(plant, stand_in(plant), inputs=("q",))
    with pytest.raises(InputError, match="outputs must be"):
        loop_channels(plant, stand_in(plant), outputs="e")
