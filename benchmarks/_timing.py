"""Shared timing helpers of the benchmarks (no numpy at import time).

``pin_blas_threads`` must run before numpy is imported: it sets the thread count of
OpenBLAS / MKL / OpenMP. The C++ core is single-threaded, so the peers run on one BLAS
thread too by default. On the shared 2-core development machine an oversubscribed
OpenBLAS made scipy's DARE 10-17x slower than on one thread, which would flatter the
ratios dishonestly.

``measure`` times several callables side by side: every repeat runs each of them in turn
(interleaved rounds), so a change of machine load hits all of them alike. Each sample runs
a callable ``number`` times (calibrated so that a sample lasts at least ``min_sample``
seconds) and the per-call median over the repeats is reported.
"""

import os
import statistics
import time

_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pin_blas_threads(threads):
    """Set the BLAS thread count (0: leave the library default). Call before importing numpy."""
    if threads and threads > 0:
        for var in _BLAS_VARS:
            os.environ[var] = str(int(threads))
    return {var: os.environ.get(var, "(default)") for var in _BLAS_VARS[:1]}


def add_common_args(parser):
    """--quick, --repeats, --blas-threads, shared by the benchmark scripts."""
    parser.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="timed repeats per case (default 15, 5 with --quick)")
    parser.add_argument("--blas-threads", type=int, default=1,
                        help="BLAS threads of numpy/scipy (default 1, like the C++ core; "
                             "0 keeps the library default)")
    return parser


def repeats_of(args):
    if args.repeats is not None:
        return max(1, args.repeats)
    return 5 if args.quick else 15


def _calibrate(fn, min_sample):
    """Calls per sample: run fn until min_sample seconds have passed (like timeit's autorange)."""
    count, t0 = 0, time.perf_counter()
    while True:
        fn()
        count += 1
        if time.perf_counter() - t0 >= min_sample:
            return count


def measure(fns, repeats, min_sample=0.02, warmup=1):
    """Median seconds per call of each callable in ``fns`` (name -> callable).

    Returns name -> dict(median, min, max, number, repeats).
    """
    for fn in fns.values():
        for _ in range(warmup):
            fn()
    number = {name: _calibrate(fn, min_sample) for name, fn in fns.items()}
    samples = {name: [] for name in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            k = number[name]
            t0 = time.perf_counter()
            for _ in range(k):
                fn()
            samples[name].append((time.perf_counter() - t0) / k)
    return {name: dict(median=statistics.median(s), min=min(s), max=max(s),
                       number=number[name], repeats=repeats) for name, s in samples.items()}


def fmt_time(seconds):
    if seconds < 1e-3:
        return f"{seconds * 1e6:8.1f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:8.2f} ms"
    return f"{seconds:8.3f} s "


def machine_line():
    """Cores and load average, printed so that a reader can judge the noise."""
    try:
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        load = "n/a"
    line = f"cores: {os.cpu_count()}, load average (1, 5, 15 min): {load}"
    try:  # which kernels mt runs on this machine (imported by the caller already)
        import minimax_track as mt
        info = mt.build_info()
        blas = (f"{info['blas']['core'] or 'a BLAS'} from {info['blas']['min_size']} rows"
                if info["blas"]["loaded"] else "none")
        line += f"; mt kernels: {info['kernels']}, run-time BLAS: {blas}"
    except ImportError:
        pass
    return line
