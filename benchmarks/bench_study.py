"""Points per second of a quadrotor-sized design-and-simulate study.

    MINIMAX_TRACK_CORE_DIR=build/<dir> PYTHONPATH=python python benchmarks/bench_study.py \
        [--points 96] [--repeats 5] [--duration 60]

Each point designs the quadrotor controller (14 states, 4 inputs, 3 disturbances; Rd
scaled per point, no caching) and simulates the 60 s spiral (4800 steps, wind and sensor
noise). Compared on the same points, medians over repeats:

* loop          plain Python ``for`` loop, no study machinery (the reference, ratio 1)
* study serial  run_study(workers=1): the machinery (row building, Parquet parts,
                progress) without parallelism
* threads x2    run_study(workers=2, executor="threads")
* processes x2  run_study(workers=2, executor="processes") (pool start-up included)
* dask x2       run_study(client=...) on a LocalCluster of 2 worker processes with 1 thread
                each (cluster start-up excluded: a cluster outlives many studies)

Uses minimax_track.scenarios.quadrotor_spiral when present, else an equivalent point
built here from the quadrotor model and the paper's weights.

    python benchmarks/bench_study.py --resume-parts 800 [--repeats 5]

times instead the start of a resumed study (issue 9): a result directory holding that many
Parquet parts of two rows each (what the writer used to leave), 50 points still to run.
Reported: seconds from ``run_study`` to its first point over the many parts, and again on
the directory that first resume left when it was stopped at its first point (as a kill
would stop it), with the number of parts each one found.
"""

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
import warnings

import numpy as np

from minimax_track.study import FunctionRef, Grid, point_id, run_study

HERE = os.path.abspath(__file__)
_CACHE = {}


def _fallback_point(rd_scale, seed, duration):
    import minimax_track as mt
    from minimax_track.models import quadrotor
    from minimax_track.signals import EarthFrame, GaussianNoise, UniformNoise
    from minimax_track.simulation import simulate
    if "plant" not in _CACHE:
        _CACHE["plant"] = quadrotor()
    plant = _CACHE["plant"]
    w = mt.Weights(10 * np.eye(4), 1e3 * rd_scale * np.eye(6), np.diag([1e5, 1e4, 1e4, 1e6]),
                   (0.02 / 3) ** 2 * np.eye(3), np.eye(14))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        design = mt.design(plant, w, marginal="allow")
    N = int(round(duration / plant.dt))
    t = np.arange(N + 1) * plant.dt
    r = np.column_stack([np.full(N + 1, 0.5), np.zeros(N + 1), 0.2 * t, -0.1 * t])
    res = simulate(plant, design, r, d=[0.15, 0.05, -0.05], w=UniformNoise([0.02] * 3),
                   v=GaussianNoise(np.eye(14)), d_frame=EarthFrame(psi=12, theta=11, phi=10),
                   seed=seed)
    m = res.metrics()
    return {"gamma": design.gamma, **{f"rms_{i}": float(v) for i, v in enumerate(m.rms)}}


def point(rd_scale, seed, duration=60.0):
    """Design (Rd scaled) and simulate the spiral; gamma and the scenario's metrics."""
    try:
        from minimax_track.scenarios.quadrotor_spiral import (design_quadrotor, paper_weights,
                                                              run, scenario_metrics)
    except ImportError:
        return _fallback_point(rd_scale, seed, duration)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        design = design_quadrotor(paper_weights(rd_scale=rd_scale))
    res = run(design, duration=duration, wind=True, seed=seed)
    return {"gamma": design.gamma, **scenario_metrics(res)}


class _Stopped(BaseException):
    """Raised by the first point of a resume benchmark run: the study stops there."""


_FIRST_CALL = []


def _first_point(i):
    """A point function that records when it is called, then stops the study."""
    _FIRST_CALL.append(time.perf_counter())
    raise _Stopped


def _row_values(i):
    # a row about as wide as a design-and-metrics row (gamma, checks, rms/max/ss)
    return {**{f"check_{k}": float(i + k) for k in range(8)},
            **{f"ok_{k}": True for k in range(8)},
            **{f"rms_{k}": 0.1 * i + k for k in range(12)}}


def _many_parts(path, parts, rows_per_part=2):
    from minimax_track.study import ResultStore
    from minimax_track.study.function import function_name
    from minimax_track.study.rows import evaluate
    store = ResultStore(path)
    store.write_meta({"function": function_name(_first_point), "parameters": ["i"],
                      "points": 0})
    for k in range(parts):
        store.write([evaluate(_row_values, {"i": i}, point_id({"i": i}))
                     for i in range(k * rows_per_part, (k + 1) * rows_per_part)])
    return parts * rows_per_part


def _time_to_first_point(out, space):
    from minimax_track.study import ResultStore
    found = len(ResultStore(out).parts())
    _FIRST_CALL.clear()
    t0 = time.perf_counter()
    try:
        run_study(_first_point, space, out=out, executor="serial", progress=False)
    except _Stopped:
        pass
    return _FIRST_CALL[0] - t0, found


def resume_benchmark(parts, repeats):
    """Seconds from run_study to its first point on a directory of ``parts`` parts, and on
    the directory left by that resume stopped at its first point."""
    tmp = tempfile.mkdtemp(prefix="bench_study_resume_")
    try:
        template = os.path.join(tmp, "template")
        stored = _many_parts(template, parts)
        space = Grid(i=range(stored + 50))
        first, second = [], []
        for k in range(repeats):
            out = os.path.join(tmp, f"r{k}")
            shutil.copytree(template, out)
            first.append(_time_to_first_point(out, space))
            second.append(_time_to_first_point(out, space))
            shutil.rmtree(out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"resume with {stored} stored rows, 50 to run, {repeats} repeats (median, min..max):")
    for label, runs in (("first resume", first), ("resume after it", second)):
        secs = [s for s, _ in runs]
        print(f"  {label:<16} {runs[0][1]:5d} parts  {statistics.median(secs):7.3f} s to the "
              f"first point  ({min(secs):.3f}..{max(secs):.3f})")
    return first, second


def _timed(run, n):
    t0 = time.perf_counter()
    run()
    return n / (time.perf_counter() - t0)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=96)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--resume-parts", type=int, default=0,
                    help="time a resume over this many parts instead (see the docstring)")
    args = ap.parse_args(argv)
    if args.resume_parts:
        return resume_benchmark(args.resume_parts, args.repeats)

    fn = FunctionRef(HERE + ":point")
    space = Grid(rd_scale=np.geomspace(0.3, 3, args.points // 4 or 1), seed=range(4),
                 duration=[args.duration])
    pts = space.points()
    n = len(pts)
    fn(**pts[0])  # warm up imports and caches in this process
    t0 = time.perf_counter()
    fn(**pts[0])
    try:
        import minimax_track.scenarios.quadrotor_spiral  # noqa: F401
        which = "scenarios.quadrotor_spiral"
    except ImportError:
        which = "fallback (no scenarios.quadrotor_spiral)"
    print(f"{n} points, one point ~{1e3 * (time.perf_counter() - t0):.1f} ms; point: {which}; "
          f"{os.cpu_count()} cores; {args.repeats} repeats")

    tmp = tempfile.mkdtemp(prefix="bench_study_")
    counter = iter(range(10 ** 9))

    def study(**kw):
        out = os.path.join(tmp, f"s{next(counter)}")
        df = run_study(fn, space, out=out, progress=False, **kw)
        assert (df["status"] == "ok").all(), df["error_message"].dropna().head()
        shutil.rmtree(out)

    cases = {
        "loop": lambda: [fn(**p) for p in pts],
        "study serial": lambda: study(workers=1),
        "threads x2": lambda: study(workers=2, executor="threads"),
        "processes x2": lambda: study(workers=2, executor="processes"),
    }
    try:
        import distributed
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=50)
        client = distributed.Client(cluster)
        client.run(lambda: fn(**pts[0]))  # warm the workers (imports)
        cases["dask x2"] = lambda: study(client=client)
    except ImportError:
        client = cluster = None
    rates = {k: [] for k in cases}
    try:
        for _ in range(args.repeats):  # interleaved, so load changes hit every case alike
            for name, run in cases.items():
                rates[name].append(_timed(run, n))
    finally:
        if client is not None:
            client.close()
            cluster.close()
        shutil.rmtree(tmp, ignore_errors=True)

    base = statistics.median(rates["loop"])
    print(f"{'engine':<14} {'points/s':>9} {'ratio':>7}   (min..max points/s)")
    for name, r in rates.items():
        med = statistics.median(r)
        print(f"{name:<14} {med:9.1f} {med / base:7.2f}   ({min(r):.1f}..{max(r):.1f})")
    return rates


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
