"""mt.simulate: time convention and exactness against a plain numpy loop, zero steady-state
error, bounded ramp error, the runtime controller, plant models, signals and metrics."""

import numpy as np
import pytest

from minimax_track import _core
from minimax_track import errors as mt_errors
from minimax_track.controller import Controller, gains_for
from minimax_track.metrics import tracking_metrics
from minimax_track.simulation import simulate
from minimax_track.signals import (EarthFrame, GaussianNoise, UniformNoise, constant, ramp,
                                   sinusoid, step)
from support.designs import augmented, real_design, stand_in
from support.plants import small_plant


def numpy_loop(plant, des, r, d, w, v, x0, xhat0):
    """Equation (1) with the filter and law (17) written out step by step (the reference)."""
    n, nd = plant.n, plant.nd
    Aa, Ca = augmented(plant)
    Ba = np.vstack([plant.B, np.zeros((nd, plant.m))])
    N = r.shape[0] - 1
    x, zp = x0.copy(), xhat0.copy()
    X, Z, U = [x0.copy()], [], []
    for k in range(N):
        dw = d[k] + w[k]
        y = plant.C @ x + plant.H @ dw + plant.V @ v[k]
        z = zp + des.L @ (y - Ca @ zp)
        ut = (-des.Kx @ z[:n] - des.KS2 @ (r[k + 1] - r[k]) + des.Kr @ r[k + 1]
              + des.Kd @ z[n:])
        zp = Aa @ z + Ba @ ut
        x = plant.A @ x + plant.B @ ut + plant.G @ dw
        X.append(x)
        Z.append(z)
        U.append(ut)
    return np.array(X), np.array(Z), np.array(U)


@pytest.fixture
def setup():
    plant = small_plant(dt=0.01)
    return plant, stand_in(plant)


def random_signals(plant, N, seed=3):
    rng = np.random.default_rng(seed)
    return dict(r=rng.standard_normal((N + 1, plant.r)), d=rng.standard_normal((N, plant.nd)),
                w=0.1 * rng.standard_normal((N, plant.nd)), v=0.1 * rng.standard_normal((N, plant.nv)),
                x0=rng.standard_normal(plant.n), xhat0=rng.standard_normal(plant.n + plant.nd))


def test_shapes_and_time_axis(setup):
    plant, des = setup
    N = 37
    res = simulate(plant, des, np.zeros((N + 1, plant.r)))
    assert res.t.shape == (N + 1,) and res.t[-1] == pytest.approx(N * 0.01)
    assert res.x.shape == (N + 1, plant.n)
    assert res.xhat.shape == (N, plant.n) and res.dhat.shape == (N, plant.nd)
    assert res.u.shape == (N, plant.m)
    assert res.yr.shape == (N + 1, plant.r) and res.e.shape == (N + 1, plant.r)
    assert res.y is None and res.v is None  # only recorded on request
    full = simulate(plant, des, np.zeros((N + 1, plant.r)), record_signals=True)
    assert full.y.shape == (N, plant.p) and full.v.shape == (N, plant.nv)
    assert full.d.shape == (N, plant.nd) and full.w.shape == (N, plant.nd)
    np.testing.assert_array_equal(full.x, res.x)
    assert res.N == N


def test_matches_numpy_loop(setup):
    # Same operations in a different order of summation: agreement to rounding.
    plant, des = setup
    N = 200
    s = random_signals(plant, N)
    res = simulate(plant, des, record_signals=True, **s)
    X, Z, U = numpy_loop(plant, des, **s)
    scale = 1 + np.abs(X).max()
    np.testing.assert_allclose(res.x, X, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(res.xhat, Z[:, :plant.n], rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(res.dhat, Z[:, plant.n:], rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(res.u, U, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(res.yr, X @ plant.Cr.T, rtol=0, atol=1e-11 * scale)
    np.testing.assert_allclose(res.e, res.yr - s["r"], rtol=0, atol=0)
    # The recorded inputs are the ones given.
    np.testing.assert_array_equal(res.d, s["d"])
    np.testing.assert_array_equal(res.w, s["w"])
    np.testing.assert_array_equal(res.v, s["v"])
    # Time convention: y_k uses x_k and d_k + w_k.
    y0 = plant.C @ s["x0"] + plant.H @ (s["d"][0] + s["w"][0]) + plant.V @ s["v"][0]
    np.testing.assert_allclose(res.y[0], y0, atol=1e-13 * (1 + abs(y0).max()))


def test_zero_steady_state_error_stand_in(setup):
    # Stand-in gains solve the steady-state equations; the filter designed on A gives
    # dhat -> d, so e -> 0 to rounding (loop contraction ~0.9 per step: 1500 steps are
    # 1e-60 of the initial error).
    plant, des = setup
    N = 1500
    r0, d0 = np.array([1.0, -0.5]), np.array([0.3, 0.7])
    res = simulate(plant, des, r0, d=d0, N=N, x0=np.ones(plant.n))
    assert np.abs(res.e[-1]).max() < 1e-10
    np.testing.assert_allclose(res.dhat[-1], d0, atol=1e-10)
    np.testing.assert_allclose(res.xhat[-1], res.x[-2], atol=1e-10)


def test_zero_steady_state_error_real_design():
    plant = small_plant()
    des = real_design(plant)
    N = 2000
    r0, d0 = np.array([1.0, -0.5]), np.array([0.3, 0.7])
    res = simulate(plant, des, r0, d=d0, N=N)
    assert np.abs(res.e[-1]).max() < 1e-9
    np.testing.assert_allclose(res.dhat[-1], d0, atol=1e-9)
    # And something did happen: the error was not zero to begin with.
    assert np.abs(res.e[0]).max() > 0.1


def test_ramp_error_bounded_and_settles_real_design():
    # Theorem 2: for a ramp the tracking error stays bounded and settles to a constant.
    plant = small_plant()
    des = real_design(plant)
    N = 3000
    r = ramp([0.01, -0.02], N + 1)
    res = simulate(plant, des, r)
    tail = res.e[-500:]
    # Bounded: the second half never exceeds the first (a growing error would).
    assert np.abs(res.e[N // 2:]).max() <= np.abs(res.e[:N // 2]).max() + 1e-9
    np.testing.assert_allclose(tail, np.broadcast_to(tail[-1], tail.shape), atol=1e-9)
    assert np.abs(tail[-1]).max() < 1.0


def test_ramp_error_constant_stand_in(setup):
    # The simulator side of the same property: with any stable loop, a ramp gives an error
    # that settles to a constant (here with the stand-in gains).
    plant, des = setup
    N = 2000
    res = simulate(plant, des, ramp([0.01, -0.02], N + 1))
    tail = res.e[-200:]
    np.testing.assert_allclose(tail, np.broadcast_to(tail[-1], tail.shape), atol=1e-9)


def test_design_gains_are_shared_per_plant_but_never_handed_out():
    """simulate reuses a Design's C++ gains for its plant, rebuilds them for another plant
    (its A, G, C, H enter the estimator), and gains_for always returns a fresh object."""
    import types
    plant = small_plant(seed=4, dt=0.01)
    des = real_design(plant)
    other = small_plant(seed=5, dt=0.01)  # same sizes, other matrices
    r = np.ones((41, plant.r))
    plain = types.SimpleNamespace(**{k: getattr(des, k) for k in ("Kx", "KS2", "Kr", "Kd", "L")})
    for p in (plant, other, plant):
        np.testing.assert_array_equal(simulate(p, des, r).x, simulate(p, plain, r).x)
    assert np.abs(simulate(other, des, r).x - simulate(plant, des, r).x).max() > 1e-6
    g1, g2 = gains_for(plant, des), gains_for(plant, des)
    assert g1 is not g2
    g1.Kx = np.zeros_like(des.Kx)  # changing a handed-out object changes nothing shared
    np.testing.assert_array_equal(simulate(plant, des, r).x, simulate(plant, plain, r).x)


def test_controller_object_reproduces_simulation(setup):
    plant, des = setup
    N = 50
    s = random_signals(plant, N)
    res = simulate(plant, des, record_signals=True, **s)
    ctl = Controller(plant, des)
    assert isinstance(ctl, Controller)
    ctl.state = s["xhat0"]
    for k in range(N):
        u = ctl.step(res.y[k], s["r"][k], s["r"][k + 1])
        np.testing.assert_array_equal(u, res.u[k])
        np.testing.assert_array_equal(ctl.xhat, res.xhat[k])
        np.testing.assert_array_equal(ctl.dhat, res.dhat[k])
    saved = ctl.state
    u1 = ctl.step(res.y[0], s["r"][0], s["r"][1])
    ctl.state = saved
    np.testing.assert_array_equal(ctl.step(res.y[0], s["r"][0], s["r"][1]), u1)
    ctl.reset()
    np.testing.assert_array_equal(ctl.state, np.zeros(plant.n + plant.nd))


def test_linear_plant_model_same_as_default(setup):
    plant, des = setup
    s = random_signals(plant, 80)
    model = _core.LinearPlant(plant._core)
    assert isinstance(model, _core.PlantModel)
    a = simulate(plant, des, **s)
    b = simulate(plant, des, model=model, **s)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)
    # The bound interface itself: one step equals equation (1).
    x, ut, dw = s["x0"], np.ones(plant.m), np.ones(plant.nd)
    np.testing.assert_allclose(model.step(x, ut, dw), plant.A @ x + plant.B @ ut + plant.G @ dw,
                               atol=1e-13)
    np.testing.assert_allclose(model.measure(x, dw), plant.C @ x + plant.H @ dw, atol=1e-13)


def rotation_zyx(phi, theta, psi):
    cz, sz, cy, sy, cx, sx = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return Rz @ Ry @ Rx


def test_earth_frame_rotation():
    x = np.array([0.3, -0.2, 1.1, 5.0])
    dE = np.array([1.0, 2.0, -0.5, 9.0])
    full = EarthFrame(psi=2, theta=1, phi=0)
    np.testing.assert_allclose(full.rotate(x, dE)[:3], rotation_zyx(0.3, -0.2, 1.1).T @ dE[:3], atol=1e-15)
    assert full.rotate(x, dE)[3] == 9.0  # outside the rotated block: unchanged
    yaw = EarthFrame(psi=2, offset=1)
    np.testing.assert_allclose(yaw.rotate(x, dE)[1:], rotation_zyx(0, 0, 1.1).T @ dE[1:], atol=1e-15)


def test_earth_frame_disturbance_in_loop():
    # The wind is rotated by the current yaw state x_k[psi] inside the loop.
    plant = small_plant(nd=3, p=5)
    des = stand_in(plant)
    N = 60
    dE = constant([1.0, -2.0, 0.5], N)
    frame = EarthFrame(psi=1)
    res = simulate(plant, des, np.zeros(plant.r), d=dE, N=N, x0=np.arange(1.0, plant.n + 1),
                   d_frame=frame, record_signals=True)
    for k in (0, 1, 30, N - 1):
        np.testing.assert_allclose(res.d[k], rotation_zyx(0, 0, res.x[k, 1]).T @ dE[k], atol=1e-14)
    # Not a no-op: the yaw state moves, so the body-frame disturbance changes.
    assert np.abs(res.d[0] - res.d[30]).max() > 1e-3


def test_seeded_noise_reproducible(setup):
    plant, des = setup
    N = 300
    wn = GaussianNoise(0.01 * np.eye(plant.nd))
    vn = UniformNoise(0.2 * np.ones(plant.nv))
    a = simulate(plant, des, np.zeros(plant.r), w=wn, v=vn, N=N, seed=11, record_signals=True)
    b = simulate(plant, des, np.zeros(plant.r), w=wn, v=vn, N=N, seed=11)
    c = simulate(plant, des, np.zeros(plant.r), w=wn, v=vn, N=N, seed=12)
    np.testing.assert_array_equal(a.x, b.x)
    assert np.abs(a.x - c.x).max() > 1e-3
    # The applied noise equals the generator's streams (w: 0, v: 1).
    np.testing.assert_array_equal(a.w, wn.samples(N, seed=11, stream=0))
    np.testing.assert_array_equal(a.v, vn.samples(N, seed=11, stream=1))
    assert np.abs(a.v).max() <= 0.2


def test_noise_statistics():
    # Sample covariance of 200000 draws: standard error of an entry ~ sqrt(2/n) * scale,
    # ~0.003 here; 0.02 is > 6 standard errors.
    cov = np.array([[1.0, 0.6, 0.0], [0.6, 2.0, 0.0], [0.0, 0.0, 0.0]])  # singular allowed
    s = GaussianNoise(cov).samples(200_000, seed=5)
    np.testing.assert_allclose(np.cov(s.T), cov, atol=0.02)
    assert np.all(s[:, 2] == 0)
    # Shape of the standard normal behind it (ziggurat, including its tail beyond 3.44):
    z = GaussianNoise(np.eye(1)).samples(400_000, seed=8)[:, 0]
    assert abs(z.mean()) < 0.01  # standard error 0.0016
    assert abs(np.mean(z**4) - 3) < 0.05  # kurtosis, standard error ~0.008
    # P(|z| > 3) = 0.0026998 and P(|z| > 3.5) = 4.65e-4: counts ~1080 and ~186 (Poisson).
    assert abs(np.sum(np.abs(z) > 3) - 1080) < 5 * np.sqrt(1080)
    assert abs(np.sum(np.abs(z) > 3.5) - 186) < 5 * np.sqrt(186)
    u = UniformNoise([1.0, 3.0]).samples(200_000, seed=5)
    assert np.all(np.abs(u) <= [1.0, 3.0])
    np.testing.assert_allclose(u.var(axis=0), [1 / 3, 9 / 3], rtol=0.02)


def test_generators():
    t = np.arange(5) * 0.5
    np.testing.assert_allclose(ramp([1.0, 2.0], 5, offset=[0, 1], start=1.0, dt=0.5)[:, 1],
                               1 + 2 * np.maximum(t - 1, 0))
    np.testing.assert_allclose(sinusoid(2.0, 5, period=2.0, dt=0.5)[:, 0], 2 * np.sin(np.pi * t),
                               atol=1e-15)
    np.testing.assert_array_equal(step([1, 2], 5, at=1.0, dt=0.5), [[0, 0]] * 2 + [[1, 2]] * 3)
    assert constant([1, 2, 3], 4).shape == (4, 3)


def test_metrics():
    rng = np.random.default_rng(0)
    e = rng.standard_normal((101, 2))
    m = tracking_metrics(e, window=(10, 60), steady_window=slice(-20, None))
    np.testing.assert_allclose(m.rms, np.sqrt((e[10:60] ** 2).mean(axis=0)), rtol=1e-14)
    np.testing.assert_allclose(m.max, np.abs(e[10:60]).max(axis=0), rtol=0)
    np.testing.assert_allclose(m.steady_state, e[-20:].mean(axis=0), rtol=1e-13)
    default = tracking_metrics(e)
    assert default.window == (0, 101) and default.steady_window == (91, 101)


# ---- bad input -------------------------------------------------------------------------

from minimax_track.errors import InputError  # noqa: E402


def bad_calls(plant, des):
    N = 10
    r = np.zeros((N + 1, plant.r))
    nan_d = np.zeros((N, plant.nd))
    nan_d[3, 1] = np.nan
    short_L = type(des)(**{**vars(des), "L": des.L[:, :-1]})
    no_kd = type(des)(**{k: v for k, v in vars(des).items() if k != "Kd"})
    nan_kx = type(des)(**{**vars(des), "Kx": des.Kx * np.nan})
    return {
        "r wrong columns": lambda: simulate(plant, des, np.zeros((N + 1, plant.r + 1))),
        "r empty": lambda: simulate(plant, des, np.zeros((0, plant.r))),
        "r NaN": lambda: simulate(plant, des, r * np.nan),
        "d wrong rows": lambda: simulate(plant, des, r, d=np.zeros((N + 1, plant.nd))),
        "d NaN": lambda: simulate(plant, des, r, d=nan_d),
        "w wrong dim noise": lambda: simulate(plant, des, r, w=GaussianNoise(np.eye(plant.nd + 1))),
        "v wrong cols": lambda: simulate(plant, des, r, v=np.zeros((N, plant.nv + 2))),
        "x0 size": lambda: simulate(plant, des, r, x0=np.zeros(plant.n + 1)),
        "x0 inf": lambda: simulate(plant, des, r, x0=np.full(plant.n, np.inf)),
        "xhat0 size": lambda: simulate(plant, des, r, xhat0=np.zeros(plant.n)),
        "negative N": lambda: simulate(plant, des, np.zeros(plant.r), N=-1),
        "constant r without N": lambda: simulate(plant, des, np.zeros(plant.r)),
        "L shape": lambda: simulate(plant, short_L, r),
        "missing Kd": lambda: simulate(plant, no_kd, r),
        "NaN gain": lambda: simulate(plant, nan_kx, r),
        "model type": lambda: simulate(plant, des, r, model="quadrotor"),
        "model sizes": lambda: simulate(plant, des, r, model=_core.LinearPlant(small_plant(m=3)._core)),
        "frame index": lambda: simulate(plant, des, r, d=np.ones(plant.nd), d_frame=EarthFrame(psi=99)),
        "frame too few d": lambda: simulate(plant, des, r, d=np.ones(plant.nd), d_frame=EarthFrame(psi=0, offset=1)),
        "seed negative": lambda: simulate(plant, des, r, seed=-1),
        "indefinite covariance": lambda: GaussianNoise(-np.eye(2)),
        "negative bound": lambda: UniformNoise([-1.0]),
        "controller y size": lambda: Controller(plant, des).step(np.zeros(plant.p + 1), r[0], r[1]),
        "controller NaN y": lambda: Controller(plant, des).step(np.full(plant.p, np.nan), r[0], r[1]),
        "controller state size": lambda: setattr(Controller(plant, des), "state", np.zeros(1)),
        "metrics empty window": lambda: tracking_metrics(np.zeros((5, 2)), window=(3, 3)),
        "linear plant step sizes": lambda: _core.LinearPlant(plant._core).step(
            np.zeros(plant.n + 1), np.zeros(plant.m), np.zeros(plant.nd)),
    }


@pytest.mark.parametrize("case", list(bad_calls(small_plant(), stand_in(small_plant()))))
def test_bad_input_raises_input_error(case):
    plant = small_plant()
    call = bad_calls(plant, stand_in(plant))[case]
    with pytest.raises(InputError) as info:
        call()
    assert str(info.value)  # a message, naming the problem


def test_gains_for_builds_augmented_model(setup):
    # Aa, Ba, Ca are built from A (ERRATA E8), not from phi.
    plant, des = setup
    g = gains_for(plant, des)
    Aa, Ca = augmented(plant)
    np.testing.assert_array_equal(g.Aa, Aa)
    np.testing.assert_array_equal(g.Ca, Ca)
    np.testing.assert_array_equal(g.Ba[:plant.n], plant.B)
    assert not np.any(g.Ba[plant.n:])


def test_long_runs_record_like_short_runs(setup):
    """Trajectories larger than 8 MiB are written with non-temporal stores (C++); their
    values must be exactly those of a short run with the same inputs and noise."""
    plant, design = setup
    per_step = 8 * (plant.n + plant.n + plant.nd + plant.m)  # bytes of x, [xhat; dhat], u
    N = 2 * (8 << 20) // per_step
    rng = np.random.default_rng(5)
    r = rng.standard_normal((N + 1, plant.r))
    noise = dict(w=GaussianNoise(1e-4 * np.eye(plant.nd)), v=GaussianNoise(np.eye(plant.nv)))
    long = simulate(plant, design, r, seed=3, **noise)
    short = simulate(plant, design, r[:501], seed=3, **noise)
    assert np.all(np.isfinite(long.x))
    for name in ("x", "xhat", "dhat", "u", "yr", "e"):
        np.testing.assert_array_equal(getattr(long, name)[:getattr(short, name).shape[0]],
                                      getattr(short, name))


def test_out_reuses_buffers_and_equals_a_fresh_run(setup):
    """simulate(..., out=previous) overwrites the previous result's arrays in place and gives
    exactly the trajectories of a fresh run (same C++ loop, same seed)."""
    from minimax_track.signals import GaussianNoise
    plant, design = setup
    N = 300
    r = np.ones((N + 1, plant.r))
    first = simulate(plant, design, r, w=GaussianNoise(1e-4 * np.eye(plant.nd)), seed=1)
    x_buf = first.x
    again = simulate(plant, design, 2 * r, w=GaussianNoise(1e-4 * np.eye(plant.nd)), seed=2,
                     out=first)
    fresh = simulate(plant, design, 2 * r, w=GaussianNoise(1e-4 * np.eye(plant.nd)), seed=2)
    assert again is first and again.x is x_buf
    for name in ("x", "xhat", "dhat", "u", "yr", "e"):
        np.testing.assert_array_equal(getattr(again, name), getattr(fresh, name))
    with pytest.raises(mt_errors.InputError, match="out.x must be 11 x"):
        simulate(plant, design, r[:11], out=first)
    with pytest.raises(mt_errors.InputError, match="record_signals"):
        simulate(plant, design, r, out=first, record_signals=True)
    # A result whose arrays were replaced cannot be written into.
    first.e = first.e[:, ::-1]
    with pytest.raises(mt_errors.InputError, match="out.e must be the result's own"):
        simulate(plant, design, r, out=first)
    first.e = np.zeros(first.yr.shape, dtype=np.float32)
    with pytest.raises(mt_errors.InputError, match="out.e"):
        simulate(plant, design, r, out=first)


def test_pooled_result_buffers_are_never_shared(setup):
    """Results live in pooled buffers that come back only when numpy frees them: a result
    that is kept is never overwritten by later runs, and a dropped one is reused safely."""
    plant, design = setup
    N = 2000
    r1, r2 = np.ones((N + 1, plant.r)), -np.ones((N + 1, plant.r))
    kept = simulate(plant, design, r1)
    snapshot = {k: getattr(kept, k).copy() for k in ("x", "xhat", "u", "yr")}
    for _ in range(3):
        other = simulate(plant, design, r2)  # dropped each time: its buffers are reused
        del other
    again = simulate(plant, design, r2)
    for k, v in snapshot.items():
        np.testing.assert_array_equal(getattr(kept, k), v)
    fresh = simulate(plant, design, r2)
    np.testing.assert_array_equal(again.x, fresh.x)
    assert not np.shares_memory(kept.x, again.x) and not np.shares_memory(again.x, fresh.x)
