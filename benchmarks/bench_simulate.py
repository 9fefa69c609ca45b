"""Benchmark of issue 3: closed-loop simulation on the quadrotor-sized loop
(14 states, 4 inputs, 3 disturbances, 14 measured outputs, 4 tracking outputs).

Side by side in one run: steps per second of mt.simulate, of a plain numpy loop doing the
same operations, and of control.forced_response on the same closed loop (built once); and
Monte Carlo throughput on 1 and 2 threads. Medians over repeats.

Targets (issue 3): >= 50x the numpy loop, >= 10x forced_response, >= 1e6 steps/s on one
core, >= 1.8x from the second thread. Issue 12: the real quadrotor design on the spiral
with a preview of Np = 160 steps costs at most 2x the plain law (Np = 0).

The second thread can only give what the machine gives: the same rounds also time a
compute-bound peer (numpy matrix products on one BLAS thread, the GIL released) on 1 and 2
Python threads, so that Monte Carlo's scaling can be read against the machine's own.
(Virtual CPUs that share a physical core, or a busy host, give that peer 1.3-1.7x.)

    python benchmarks/bench_simulate.py [--quick]         # after pip install .
    MINIMAX_TRACK_CORE_DIR=build/<dir> PYTHONPATH=python python benchmarks/bench_simulate.py
"""

import argparse
import os
import statistics
import sys
import threading
import time
import types

import _timing

if __name__ == "__main__":  # BLAS threads are fixed when numpy is imported
    _PARSER = _timing.add_common_args(argparse.ArgumentParser(description=__doc__.splitlines()[0]))
    _PARSER.add_argument("--lanes", action="store_true",
                         help="only the Monte Carlo lanes table (issue 14: GFLOP/s by size)")
    _ARGS = _PARSER.parse_args()
    _timing.pin_blas_threads(_ARGS.blas_threads)

import numpy as np  # noqa: E402

from minimax_track import Plant, dlqe_filter, dlqr  # noqa: E402
from minimax_track.loop_statespace import closed_loop_statespace  # noqa: E402
from minimax_track.montecarlo import monte_carlo  # noqa: E402
from minimax_track.preview import extend_reference  # noqa: E402
from minimax_track.scenarios.quadrotor_spiral import TS, design_quadrotor, spiral_reference  # noqa: E402
from minimax_track.signals import GaussianNoise  # noqa: E402
from minimax_track.simulation import simulate  # noqa: E402

N_X, N_U, N_D, N_Y, N_R = 14, 4, 3, 14, 4
#: Steps of preview of the issue-12 case.
PREVIEW = 160


def quad_sized(seed=0):
    """A random stable plant of the quadrotor's size and a stabilising stand-in design."""
    return loop_of_size(N_X, N_U, N_D, N_Y, N_R, seed)


def loop_of_size(n, m, nd, p, r, seed=0):
    """A random stable plant (n states, m inputs, nd disturbances, p measurements, r tracked
    outputs, V = I) and a stabilising stand-in design; also Aa, Ca of the filter."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 0.95 / max(abs(np.linalg.eigvals(A)))
    B, G = rng.standard_normal((n, m)), rng.standard_normal((n, nd))
    Cr, C, H = (rng.standard_normal((r, n)), rng.standard_normal((p, n)),
                rng.standard_normal((p, nd)))
    plant = Plant(A, B, G, Cr, C, H, np.eye(p), dt=0.01)
    Kx = dlqr(A, B, np.eye(n), np.eye(m))[0]
    Aa = np.block([[A, G], [np.zeros((nd, n)), np.eye(nd)]])
    Ca = np.hstack([C, H])
    L = dlqe_filter(Aa, np.vstack([np.zeros((n, nd)), np.eye(nd)]), Ca,
                    0.1 * np.eye(nd), np.eye(p))[0]
    Iphi = np.linalg.inv(np.eye(n) - (A - B @ Kx))
    Finv = np.linalg.pinv(Cr @ Iphi @ B)
    des = types.SimpleNamespace(Kx=Kx, KS2=0.1 * rng.standard_normal((m, r)), Kr=Finv,
                                Kd=-Finv @ Cr @ Iphi @ G, L=L)
    return plant, des, Aa, Ca


def loop_flops(n, m, nd, p, r):
    """Floating-point operations of one closed-loop step: the simulator's six products
    ([B A G], [C H V], Cr; the filter's update, the law, the time update), 2 per entry."""
    na = n + nd
    entries = n * (m + n + nd) + p * (n + nd + p) + r * n + na * (na + p) + m * (2 * r + na) \
        + na * (na + m)
    return 2 * entries


def lanes_table(args):
    """Monte Carlo on one thread by lanes (realisations in lockstep), at several sizes, in
    GFLOP/s against numpy's one-thread matrix product (the machine's GEMM peak here)."""
    from minimax_track._core import monte_carlo_lanes
    rounds = _timing.repeats_of(args)
    sizes = (14, 30, 50, 100)
    lanes = (1, 2, 4, 8)
    R, N = 32, (250 if args.quick else 1000)
    a = np.random.default_rng(0).standard_normal((1000, 1000))
    cases = {"numpy 1000 x 1000 product": (2e9, lambda: a @ a)}
    for n in sizes:
        m, nd, p, r = max(2, n // 5), 3, n, 4
        plant, des, _, _ = loop_of_size(n, m, nd, p, r)
        rng = np.random.default_rng(1)
        kw = dict(r=rng.standard_normal((N + 1, r)), d=rng.standard_normal((N, nd)),
                  w=GaussianNoise(0.01 * np.eye(nd)), v=GaussianNoise(0.01 * np.eye(p)),
                  realisations=R, threads=1)
        ref = monte_carlo(plant, des, lanes=1, **kw).rms
        for L in lanes:
            # same bits by construction (ClosedLoop::run_lanes); checked, never assumed
            assert np.array_equal(monte_carlo(plant, des, lanes=L, **kw).rms, ref)
            cases[f"n = {n:3d}, lanes = {L}"] = (
                R * N * loop_flops(n, m, nd, p, r),
                lambda plant=plant, des=des, kw=kw, L=L: monte_carlo(plant, des, lanes=L, **kw))
    t = {k: [] for k in cases}
    for _ in range(rounds):
        for name, (_, fn) in cases.items():
            t[name].append(timed(fn)[0])
    print(f"Monte Carlo by lanes, 1 thread, R = {R}, N = {N}; medians of {rounds} interleaved "
          f"rounds; {_timing.machine_line()}")
    peak = cases["numpy 1000 x 1000 product"][0] / statistics.median(t["numpy 1000 x 1000 product"])
    print(f"GEMM peak (numpy, 1 thread): {peak / 1e9:.1f} GFLOP/s; mt.monte_carlo's default: "
          f"{monte_carlo_lanes(R, 1)} lanes")
    print(f"{'case':<22} {'GFLOP/s':>8} {'of peak':>8} {'vs lanes = 1':>13}")
    for n in sizes:
        base = statistics.median(t[f"n = {n:3d}, lanes = 1"])
        for L in lanes:
            name = f"n = {n:3d}, lanes = {L}"
            med = statistics.median(t[name])
            rate = cases[name][0] / med
            print(f"{name:<22} {rate / 1e9:8.2f} {rate / peak:8.0%} {base / med:12.2f}x")


def signals(N, seed=1):
    rng = np.random.default_rng(seed)
    return dict(r=rng.standard_normal((N + 1, N_R)), d=rng.standard_normal((N, N_D)),
                w=0.1 * rng.standard_normal((N, N_D)), v=0.1 * rng.standard_normal((N, N_Y)))


def numpy_loop(plant, des, Aa, Ca, r, d, w, v, out=None):
    """The same loop in plain numpy (matrices fetched once, one @ per product); ``out``
    (X, Z, U, YR) reuses the output arrays, like mt.simulate's ``out=``."""
    A, B, G, C, H, V, Cr = plant.A, plant.B, plant.G, plant.C, plant.H, plant.V, plant.Cr
    L, Kx, KS2, Kr, Kd = des.L, des.Kx, des.KS2, des.Kr, des.Kd
    Ba = np.vstack([B, np.zeros((N_D, N_U))])
    N = r.shape[0] - 1
    x, zp = np.zeros(N_X), np.zeros(N_X + N_D)
    if out is None:
        out = (np.empty((N + 1, N_X)), np.empty((N, N_X + N_D)), np.empty((N, N_U)),
               np.empty((N + 1, N_R)))
    X, Z, U, YR = out
    for k in range(N):
        dw = d[k] + w[k]
        y = C @ x + H @ dw + V @ v[k]
        z = zp + L @ (y - Ca @ zp)
        ut = -Kx @ z[:N_X] - KS2 @ (r[k + 1] - r[k]) + Kr @ r[k + 1] + Kd @ z[N_X:]
        zp = Aa @ z + Ba @ ut
        X[k], Z[k], U[k], YR[k] = x, z, ut, Cr @ x
        x = A @ x + B @ ut + G @ dw
    X[N], YR[N] = x, Cr @ x
    return X, Z, U, YR


def timed(fn):
    """(wall seconds, process CPU seconds) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w0, time.process_time() - c0


def blas_work(a, count):
    """The compute-bound peer: count products of a with itself (numpy releases the GIL)."""
    for _ in range(count):
        a @ a


def on_threads(fn, threads):
    """Runs fn on `threads` Python threads at once and waits for all."""
    pool = [threading.Thread(target=fn) for _ in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()


def main(args):
    if args.lanes:
        return lanes_table(args)
    q = args.quick
    rounds = _timing.repeats_of(args)
    plant, des, Aa, Ca = quad_sized()

    import control
    sys = closed_loop_statespace(plant, des, dt=1)

    N_mt, N_np, N_fr = (20_000, 1_000, 5_000) if q else (200_000, 5_000, 50_000)
    s_mt, s_np, s_fr = signals(N_mt), signals(N_np), signals(N_fr)
    # forced_response inputs [r_{k+1}; r_k; d; w; v] over N+1 samples (the last one only
    # feeds outputs that are not compared).
    parts = [np.vstack([s_fr["r"][1:], s_fr["r"][-1:]]), s_fr["r"]]
    parts += [np.vstack([s_fr[k], np.zeros((1, s_fr[k].shape[1]))]) for k in ("d", "w", "v")]
    U = np.hstack(parts).T
    T = np.arange(N_fr + 1)

    N_mc, R = (5_000, 8) if q else (20_000, 32)
    s_mc = signals(N_mc)
    mc_kw = dict(r=s_mc["r"], d=s_mc["d"], w=GaussianNoise(0.01 * np.eye(N_D)),
                 v=GaussianNoise(0.01 * np.eye(N_Y)), realisations=R)

    # Issue 12: the quadrotor's own design (a preview needs a Design) on the spiral, the
    # reference extended as a ramp beforehand (the loop is timed, not the extension).
    quad = design_quadrotor()
    r_quad = spiral_reference(duration=N_mt * TS)
    r_quad_pv = extend_reference(r_quad, PREVIEW, "ramp")

    reuse = simulate(plant, des, **s_mt)
    np_out = numpy_loop(plant, des, Aa, Ca, **s_np)
    cases = {
        "mt.simulate": (N_mt, lambda: simulate(plant, des, **s_mt)),
        "numpy loop": (N_np, lambda: numpy_loop(plant, des, Aa, Ca, **s_np)),
        "mt.simulate, out= reused": (N_mt, lambda: simulate(plant, des, **s_mt, out=reuse)),
        "numpy loop, out reused": (N_np, lambda: numpy_loop(plant, des, Aa, Ca, **s_np, out=np_out)),
        "control.forced_response": (N_fr, lambda: control.forced_response(sys, T=T, U=U)),
        "quadrotor, Np = 0": (N_mt, lambda: simulate(quad.plant, quad, r_quad)),
        f"quadrotor, Np = {PREVIEW}": (N_mt, lambda: simulate(quad.plant, quad, r_quad_pv,
                                                                preview=PREVIEW)),
        "mt.monte_carlo, 1 thread": (R * N_mc, lambda: monte_carlo(plant, des, threads=1, **mc_kw)),
        "mt.monte_carlo, 2 threads": (R * N_mc, lambda: monte_carlo(plant, des, threads=2, **mc_kw)),
    }
    # The machine's own scaling: the same work per thread on 1 and on 2 threads ("steps" are
    # products of 256 x 256 matrices).
    a, count = np.random.default_rng(0).standard_normal((256, 256)), 40 if q else 150
    cases["numpy products, 1 thread"] = (count, lambda: on_threads(lambda: blas_work(a, count), 1))
    cases["numpy products, 2 threads"] = (2 * count,
                                          lambda: on_threads(lambda: blas_work(a, count), 2))
    for _, fn in cases.values():  # warm-up
        fn()
    # Interleaved rounds, so that a change of machine load hits every case alike.
    wall = {k: [] for k in cases}
    cpu = {k: [] for k in cases}
    for _ in range(rounds):
        for name, (_, fn) in cases.items():
            w, c = timed(fn)
            wall[name].append(w)
            cpu[name].append(c)

    print(f"closed loop: n={N_X}, m={N_U}, nd={N_D}, p={N_Y}, r={N_R}; medians of {rounds} "
          f"interleaved rounds; {_timing.machine_line()}; "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', '(default)')}")
    print(f"{'what':<28} {'steps':>8} {'wall s':>9} {'steps/s':>10} {'cpu s':>9} {'steps/cpu-s':>12}")
    rate, cpu_rate = {}, {}
    for name, (steps, _) in cases.items():
        w, c = statistics.median(wall[name]), statistics.median(cpu[name])
        rate[name], cpu_rate[name] = steps / w, steps / c
        print(f"{name:<28} {steps:>8} {w:>9.4f} {rate[name]:>10.3e} {c:>9.4f} {cpu_rate[name]:>12.3e}")
    sim = "mt.simulate"
    print()
    print("ratios (wall clock; in parentheses: CPU time)")
    print(f"  mt.simulate / numpy loop       {rate[sim] / rate['numpy loop']:7.1f}x "
          f"({cpu_rate[sim] / cpu_rate['numpy loop']:.1f}x)   target >= 50x")
    reu, npr = "mt.simulate, out= reused", "numpy loop, out reused"
    print(f"  same, both reusing outputs     {rate[reu] / rate[npr]:7.1f}x "
          f"({cpu_rate[reu] / cpu_rate[npr]:.1f}x)   (fresh arrays pay first-touch page faults)")
    print(f"  mt.simulate / forced_response  {rate[sim] / rate['control.forced_response']:7.1f}x "
          f"({cpu_rate[sim] / cpu_rate['control.forced_response']:.1f}x)   target >= 10x")
    print(f"  mt.simulate steps/s            {rate[sim]:9.3e} ({cpu_rate[sim]:.3e})   target >= 1e6")
    pv = statistics.median(cpu[f"quadrotor, Np = {PREVIEW}"]) / statistics.median(
        cpu["quadrotor, Np = 0"])
    pv_wall = rate["quadrotor, Np = 0"] / rate[f"quadrotor, Np = {PREVIEW}"]
    print(f"  preview Np = {PREVIEW} / Np = 0       {pv_wall:7.2f}x ({pv:.2f}x)   target <= 2x "
          f"(quadrotor design, spiral)")
    two, one = rate["mt.monte_carlo, 2 threads"], rate["mt.monte_carlo, 1 thread"]
    busy = statistics.median(cpu["mt.monte_carlo, 2 threads"]) / statistics.median(
        wall["mt.monte_carlo, 2 threads"])
    peer = rate["numpy products, 2 threads"] / rate["numpy products, 1 thread"]
    print(f"  Monte Carlo 2 / 1 threads      {two / one:7.2f}x   target >= 1.8x "
          f"(2-thread run used {busy:.2f} CPUs on average)")
    print(f"  the machine: numpy 2 / 1 thr.  {peer:7.2f}x   (compute-bound peer; Monte Carlo "
          f"reaches {two / one / peer:.0%} of it)")


if __name__ == "__main__":
    main(_ARGS)
