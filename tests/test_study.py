"""Parameter studies (minimax_track.study): spaces, TOML, local vs Dask, failures, resume."""

import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

pd = pytest.importorskip("pandas")
pq = pytest.importorskip("pyarrow.parquet")

import minimax_track as mt  # noqa: E402
from minimax_track.signals import GaussianNoise  # noqa: E402
from minimax_track.simulation import simulate  # noqa: E402
from minimax_track.study import (  # noqa: E402
    Choice, Fixed, FunctionRef, Grid, Integers, LogUniform, RandomSample, ResultStore, Uniform,
    design_row, metrics_row, point_id, run_study)
from minimax_track.study import config as study_config  # noqa: E402
from minimax_track.study.function import function_name  # noqa: E402
from minimax_track.study.rows import evaluate  # noqa: E402
from minimax_track.study.sink import FLUSH_ROWS, FLUSH_SECONDS  # noqa: E402
from minimax_track.study.cli import main as cli_main  # noqa: E402

from conftest import default_weights, random_plant  # noqa: E402

# columns that legitimately differ between two runs of the same points
_RUN_COLUMNS = ["elapsed_s", "host", "pid"]


def _same_table(a, b):
    pd.testing.assert_frame_equal(a.drop(columns=_RUN_COLUMNS), b.drop(columns=_RUN_COLUMNS))


# -- the point function of the design tests: a real design and simulation -----------------

_PLANT = random_plant(1)


def design_point(rd, seed, gamma_max=1e8):
    """Design on the random plant with Rd scaled, then a noisy step response."""
    d = mt.design(_PLANT, default_weights(_PLANT, rd=rd), gamma_max=gamma_max)
    res = simulate(_PLANT, d, np.ones(_PLANT.r), w=GaussianNoise(1e-2 * np.eye(_PLANT.nd)),
                   N=200, seed=seed)
    return {**design_row(d), **metrics_row(res)}


def blas_point(i):
    """The BLAS threads numpy would use inside a worker (threadpoolctl's view)."""
    from threadpoolctl import threadpool_info
    pools = [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]
    return {"blas": min(pools) if pools else -1}


# -- spaces ------------------------------------------------------------------------------

def test_grid_is_the_full_product_with_the_last_axis_fastest():
    pts = Grid(a=[1, 2], b=["x", "y", "z"]).points()
    assert pts == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"},
                   {"a": 2, "b": "x"}, {"a": 2, "b": "y"}, {"a": 2, "b": "z"}]
    assert len(Grid(a=[1, 2]) * Grid(c=np.arange(3)) * Fixed(k=0.5)) == 6


def test_point_id_is_stable_and_order_free():
    # a literal: ids must not change between versions, or stored studies stop resuming
    assert point_id({"a": 1, "b": 0.5}) == "2e76599baa1e42fd"
    assert point_id({"b": 0.5, "a": 1}) == point_id({"a": 1, "b": 0.5})
    assert point_id({"a": np.int64(1), "b": np.float64(0.5)}) == point_id({"a": 1, "b": 0.5})
    assert point_id({"a": 1.0}) != point_id({"a": 1})  # an int and a float are different points


def test_random_sample_is_seeded_and_in_range():
    dists = dict(x=Uniform(-1, 2), s=LogUniform(0.1, 10), k=Integers(1, 3), c=Choice(["p", "q"]))
    a = RandomSample(200, seed=7, **dists).points()
    assert a == RandomSample(200, seed=7, **dists).points()
    assert a != RandomSample(200, seed=8, **dists).points()
    x, s, k = (np.array([p[n] for p in a]) for n in "xsk")
    assert x.min() >= -1 and x.max() < 2 and s.min() >= 0.1 and s.max() < 10
    assert set(k) == {1, 2, 3} and {p["c"] for p in a} == {"p", "q"}  # 200 draws hit every value
    # log-uniform: about half the draws below the geometric mean 1 (binomial sd 7 of 200)
    assert 60 < np.sum(s < 1.0) < 140
    # a parameter added at the end leaves the earlier ones unchanged
    more = RandomSample(200, seed=7, **dists, extra=Uniform(0, 1)).points()
    assert [{n: p[n] for n in dists} for p in more] == a


def test_product_of_spaces_sharing_a_name_is_refused():
    with pytest.raises(ValueError, match="sharing"):
        Grid(a=[1]) * Grid(a=[2])


def test_toml_ranges_and_errors(tmp_path):
    mod = tmp_path / "pf.py"
    mod.write_text("def f(**kw):\n    return {'n': len(kw)}\n")
    cfg = study_config.loads(textwrap.dedent("""
        [study]
        function = "pf.py:f"
        out = "res"
        workers = 1
        [fixed]
        duration = 2.0
        [grid]
        s = { start = 0.1, stop = 10.0, num = 3, log = true }
        seed = { start = 0, stop = 2, step = 1 }
        [random]
        n = 2
        seed = 3
        [random.params]
        q = { uniform = [0.0, 1.0] }
        """), base_dir=str(tmp_path))
    pts = cfg.space.points()
    assert len(pts) == 3 * 2 * 2
    assert sorted({p["s"] for p in pts}) == pytest.approx([0.1, 1.0, 10.0], rel=1e-12)
    assert {p["seed"] for p in pts} == {0, 1} and {p["duration"] for p in pts} == {2.0}
    assert cfg.options["out"] == os.path.join(str(tmp_path), "res")
    assert cfg.function(a=1, b=2) == {"n": 2}
    with pytest.raises(ValueError, match="unknown key"):
        study_config.loads('[study]\nfunction = "pf.py:f"\nworkrs = 2\n[grid]\na = [1]\n',
                           base_dir=str(tmp_path))
    with pytest.raises(ValueError, match="integers"):
        study_config.axis_values("x", {"start": 0.0, "stop": 1.0, "step": 0.1})


# -- running -----------------------------------------------------------------------------

def test_local_threads_processes_serial_and_dask_give_the_same_table(tmp_path):
    distributed = pytest.importorskip("distributed")
    space = Grid(rd=[0.5, 1.0, 2.0], seed=[0, 1])
    serial = run_study(design_point, space, executor="serial", progress=False)
    assert (serial["status"] == "ok").all() and len(serial) == 6
    assert {"gamma", "estimator_radius_ok", "rms_0", "max_1", "ss_0"} <= set(serial.columns)
    threads = run_study(design_point, space, workers=2, out=tmp_path / "t", progress=False)
    _same_table(serial, threads)
    assert threads["pid"].nunique() == 1
    procs = run_study(design_point, space, workers=2, executor="processes", progress=False)
    _same_table(serial, procs)
    assert os.getpid() not in set(procs["pid"])  # really ran in other processes
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_dask = run_study(design_point, space, client=client, out=tmp_path / "d", progress=False)
        # a scheduler address instead of a client: run_study connects and disconnects
        by_address = run_study(design_point, space, client=cluster.scheduler_address,
                               progress=False)
    _same_table(serial, on_dask)
    _same_table(serial, by_address)
    # the stored tables equal the returned ones
    _same_table(ResultStore(tmp_path / "d").read().set_index("point_id").loc[
        on_dask["point_id"]].reset_index()[on_dask.columns], on_dask)


def test_local_workers_limit_blas_threads_and_restore_them():
    """Two local workers: numpy's BLAS gets cpu_count // 2 threads ("auto") or the given
    number inside the workers, and the calling process gets its own setting back."""
    threadpoolctl = pytest.importorskip("threadpoolctl")
    before = blas_point(0)["blas"]
    if before < 0:
        pytest.skip("numpy has no BLAS thread pool that threadpoolctl can see")
    space = Grid(i=list(range(4)))
    auto = max(1, (os.cpu_count() or 1) // 2)
    for executor in ("threads", "processes"):
        for option, expected in (("auto", auto), (1, 1), (2, 2)):
            table = run_study(blas_point, space, workers=2, executor=executor,
                              blas_threads=option, progress=False)
            assert list(table["status"]) == ["ok"] * 4, table
            assert list(table["blas"]) == [expected] * 4, (executor, option)
    assert blas_point(0)["blas"] == before
    assert threadpoolctl.threadpool_info()  # still loaded and usable
    none = run_study(blas_point, space, workers=2, blas_threads="none", progress=False)
    assert list(none["blas"]) == [before] * 4
    with pytest.raises(mt.InputError, match="blas_threads"):
        run_study(blas_point, space, workers=2, blas_threads=0, progress=False)


def test_blas_limit_without_threadpoolctl(monkeypatch):
    """"auto" without threadpoolctl warns and runs; an explicit count fails loudly."""
    monkeypatch.setitem(sys.modules, "threadpoolctl", None)  # import fails: not installed
    space = Grid(i=[0, 1])
    with pytest.warns(RuntimeWarning, match="threadpoolctl is not installed"):
        table = run_study(lambda i: {"v": i}, space, workers=2, progress=False)
    assert list(table["v"]) == [0, 1]
    with pytest.raises(ImportError, match="blas_threads needs threadpoolctl"):
        run_study(lambda i: {"v": i}, space, workers=2, blas_threads=1, progress=False)


def test_infeasible_points_are_recorded_and_not_rerun(tmp_path):
    ok = design_point(1.0, 0)
    # gamma_max below the optimal gamma: the core's search has no feasible gamma
    space = Grid(rd=[1.0], seed=[0], gamma_max=[1e8, 0.5 * ok["gamma"]])
    df = run_study(design_point, space, out=tmp_path / "s", workers=2, progress=False)
    good, bad = df.iloc[0], df.iloc[1]
    assert good["status"] == "ok" and good["gamma"] == ok["gamma"]
    assert bad["status"] == "error" and bad["error_type"] == "InfeasibleError"
    assert bad["error_code"] == "infeasible" and len(bad["error_message"]) > 10
    assert np.isnan(bad["gamma"])
    stored = ResultStore(tmp_path / "s").read()
    assert set(stored["status"]) == {"ok", "error"}
    calls = []

    def counting(**p):
        calls.append(p)
        return design_point(**p)

    with pytest.warns(RuntimeWarning, match="stored results come from"):
        run_study(counting, space, out=tmp_path / "s", progress=False)
    assert calls == []  # both points stored: nothing runs
    run_study(counting, space, out=tmp_path / "s", retry_errors=True, progress=False)
    assert [c["gamma_max"] for c in calls] == [0.5 * ok["gamma"]]


# -- the store: parts of many rows, compaction on resume -----------------------------------

def _rows_of(path):
    return [pq.ParquetFile(p).metadata.num_rows for p in ResultStore(path).parts()]


def test_many_quick_points_make_few_parts(tmp_path):
    """Parts of FLUSH_ROWS rows, or FLUSH_SECONDS apart: a run of n rows over T seconds
    leaves at most n // FLUSH_ROWS + T / FLUSH_SECONDS + 2 parts (not one per write)."""
    n = 3000
    start = time.monotonic()
    df = run_study(lambda i: {"sq": i * i}, Grid(i=range(n)), out=tmp_path / "s", workers=2,
                   compact=False, progress=False)
    elapsed = time.monotonic() - start
    assert (df["status"] == "ok").all()
    rows = _rows_of(tmp_path / "s")
    assert sum(rows) == n
    assert len(rows) <= n // FLUSH_ROWS + elapsed / FLUSH_SECONDS + 2, (rows, elapsed)
    with pytest.raises(mt.InputError, match="flush_interval"):
        run_study(lambda i: {}, Grid(i=[0]), out=tmp_path / "t", flush_interval=-1)


class _Stop(BaseException):
    """Raised by a point function to stop run_study there (as a kill or Ctrl-C would)."""


def test_rows_are_written_when_the_run_stops_and_after_the_flush_interval(tmp_path):
    """Fewer than FLUSH_ROWS rows: on disk once the run is stopped (by an exception that
    is not the point's failure, as Ctrl-C), and within FLUSH_SECONDS while the run goes
    on (the next point blocks)."""
    def stop_at_5(i):
        if i == 5:
            raise _Stop
        return {"v": i}

    with pytest.raises(_Stop):
        run_study(stop_at_5, Grid(i=range(10)), out=tmp_path / "a", executor="serial",
                  progress=False)
    assert sorted(ResultStore(tmp_path / "a").read()["i"]) == [0, 1, 2, 3, 4]

    release = threading.Event()

    def blocks_at_1(i):
        if i == 1:
            release.wait(60)
        return {"v": i}

    out = tmp_path / "b"
    thread = threading.Thread(target=run_study, args=(blocks_at_1, Grid(i=[0, 1])),
                              kwargs=dict(out=out, executor="serial", progress=False))
    thread.start()
    try:
        deadline = time.monotonic() + FLUSH_SECONDS + 10
        done = set()
        while time.monotonic() < deadline and not done:
            time.sleep(0.05)
            done = ResultStore(out).done_ids() if os.path.isdir(out) else set()
    finally:
        release.set()
        thread.join()
    assert done == {point_id({"i": 0})}  # point 1 was still running: only 0 is stored


def _small_parts(path, parts, function="test"):
    """``parts`` parts of two rows each, as the old writer left them, with a column that is
    an integer in ok rows and missing in error rows, and a last part repeating point 0."""
    store = ResultStore(path)
    store.write_meta({"function": function, "parameters": ["i"], "points": 2 * parts})

    def value(i):
        if i % 7 == 3:
            raise ValueError(f"bad point {i}")
        return {"n": i, "x": 0.5 * i}

    for k in range(parts):
        store.write([evaluate(value, {"i": i}, point_id({"i": i})) for i in (2 * k, 2 * k + 1)])
    store.write([evaluate(value, {"i": 0}, point_id({"i": 0}))])
    return 2 * parts


def test_a_resume_compacts_hundreds_of_parts_into_one_and_loses_no_row(tmp_path):
    calls = []

    def first_new_point(i):
        calls.append(i)
        raise _Stop  # stop the resume at its first point, as a kill would

    out = tmp_path / "s"
    stored = _small_parts(out, 300, function=function_name(first_new_point))
    before = ResultStore(out).read()
    assert len(ResultStore(out).parts()) == 301 and len(before) == stored

    with pytest.raises(_Stop):
        run_study(first_new_point, Grid(i=range(stored + 10)), out=out, executor="serial",
                  progress=False)
    assert calls == [stored]  # the stored points were not run again
    parts = ResultStore(out).parts()
    assert len(parts) == 1  # compacted before any point ran
    after = ResultStore(out).read()
    pd.testing.assert_frame_equal(after, before)  # every row, one per point, same dtypes
    errors = sum(i % 7 == 3 for i in range(stored))
    assert after["point_id"].is_unique and (after["status"] == "error").sum() == errors
    assert pq.read_schema(parts[0]).field("n").type == "int64"  # not through pandas' float


def test_a_compaction_killed_before_it_removes_the_old_parts_loses_nothing(tmp_path,
                                                                          monkeypatch):
    out = tmp_path / "s"
    _small_parts(out, 50)
    before = ResultStore(out).read()

    def killed(path):
        raise _Stop

    with monkeypatch.context() as m:
        m.setattr(os, "remove", killed)  # the merged part is written, then the kill
        with pytest.raises(_Stop):
            ResultStore(out).compact()
    assert len(ResultStore(out).parts()) == 52  # the old parts and the merged one overlap
    pd.testing.assert_frame_equal(ResultStore(out).read(), before)
    assert ResultStore(out).compact() == 52
    assert len(ResultStore(out).parts()) == 1
    pd.testing.assert_frame_equal(ResultStore(out).read(), before)


_SLOW_POINT = """
import os, time
def point(i):
    with open(os.environ["MT_STUDY_CALLS"], "a") as fh:
        fh.write(f"{i}\\n")
    time.sleep(0.01)
    return {"sq": i * i}
"""


def _calls(path):
    return [int(s) for s in path.read_text().split()] if path.exists() else []


def _stored_points(out):
    df = ResultStore(out).read() if os.path.isdir(out) else {}
    return {int(i) for i in df["i"]} if "i" in df else set()


def test_a_study_killed_early_twice_resumes_with_every_point_exactly_once(tmp_path,
                                                                          monkeypatch):
    """SIGKILL a study as soon as it has stored something, twice in a row (the second time
    during its resume), then resume it to the end: each kill leaves more points stored,
    the last run computes only the missing points, once each, and the directory ends
    with one row per point."""
    (tmp_path / "slow.py").write_text(_SLOW_POINT)
    out, calls = tmp_path / "out", tmp_path / "calls.txt"
    n = 700  # 3.5 s of points; a kill comes at the first part (256 rows or 2 s)
    script = (f"from minimax_track.study import FunctionRef, Grid, run_study\n"
              f"run_study(FunctionRef('slow.py:point', base_dir={str(tmp_path)!r}), "
              f"Grid(i=range({n})), out={str(out)!r}, workers=2, progress=False)\n")
    env = dict(os.environ, MT_STUDY_CALLS=str(calls),
               PYTHONPATH=os.pathsep.join([os.path.dirname(mt.__path__[-1])] + sys.path))
    stored = set()
    for _ in range(2):
        before = stored
        proc = subprocess.Popen([sys.executable, "-c", script], env=env)
        try:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and proc.poll() is None:
                if len(_stored_points(out)) > len(before):
                    break
                time.sleep(0.02)
            assert proc.poll() is None, "the study finished (or died) before it was killed"
            os.kill(proc.pid, signal.SIGKILL)
        finally:
            proc.wait()
        assert proc.returncode == -signal.SIGKILL
        stored = _stored_points(out)
        assert before < stored and len(stored) < n  # progress, and killed early
    assert stored <= set(_calls(calls))  # every stored point was really run before a kill

    calls.unlink()
    monkeypatch.setenv("MT_STUDY_CALLS", str(calls))
    df = run_study(FunctionRef("slow.py:point", base_dir=str(tmp_path)), Grid(i=range(n)),
                   out=out, workers=2, progress=False)
    rerun = _calls(calls)
    assert sorted(rerun) == sorted(set(range(n)) - stored)  # only the missing, each once
    assert list(df["i"]) == list(range(n)) and (df["sq"] == df["i"] ** 2).all()
    assert len(ResultStore(out).parts()) == 1  # compacted after completion
    on_disk = pd.read_parquet(ResultStore(out).parts()[0])
    assert len(on_disk) == n and on_disk["point_id"].is_unique


_DYING_POINT = """
import multiprocessing
import os
def point(i, marker):
    # the first time point 3 runs, its worker process dies (a crash, an OOM kill)
    if i == 3 and not os.path.exists(marker):
        open(marker, "w").close()
        os._exit(1)
    return {"twice": 2 * i, "worker_pid": os.getpid()}
"""


_RECORDING_POINT = """
import ctypes, os, sys, time
def pdeathsig():
    # the signal prctl(PR_GET_PDEATHSIG) reports in this process, -1 off Linux
    if not sys.platform.startswith("linux"):
        return -1
    sig = ctypes.c_int(-1)
    ctypes.CDLL(None).prctl(2, ctypes.byref(sig), 0, 0, 0)
    return sig.value
def point(i):
    with open(os.environ["MT_STUDY_WORKERS"], "a") as fh:
        fh.write(f"{os.getpid()} {pdeathsig()}\\n")
    time.sleep(0.05)
    return {"sq": i * i}
"""

_ORPHAN_WAIT_S = 10.0  # bound of the wait for orphaned workers to end (they take <= 0.5 s)


def _running(pid):
    """True while ``pid`` is a live process; a zombie (dead, not yet reaped) is not."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[0] != "Z"
    except FileNotFoundError:  # reaped meanwhile, or a system without /proc
        return not os.path.isdir("/proc/self")


def _workers(path):
    """{worker pid: the PDEATHSIG it reported} from the recording point's file."""
    if not path.exists():
        return {}
    return {int(a): int(b) for a, b in (ln.split() for ln in path.read_text().splitlines())}


@pytest.mark.parametrize("guard", ["both", "watchdog only"])
def test_process_workers_end_when_the_study_process_is_killed(tmp_path, guard):
    """SIGKILL the process running a study on a process pool: its workers end too, by
    prctl(PR_SET_PDEATHSIG) on Linux and by the getppid watchdog (tested alone too,
    with prctl disabled in the study process and inherited by fork)."""
    if guard == "watchdog only" and "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("needs the fork start method to disable prctl in the workers")
    (tmp_path / "rec.py").write_text(_RECORDING_POINT)
    record = tmp_path / "workers.txt"
    script = ("import multiprocessing, sys\n"
              "from minimax_track.study import FunctionRef, Grid, run_study, worker\n"
              "if sys.argv[1] == 'watchdog only':\n"
              "    multiprocessing.set_start_method('fork')\n"
              "    worker.set_pdeathsig = lambda: False\n"
              f"run_study(FunctionRef('rec.py:point', base_dir={str(tmp_path)!r}), "
              f"Grid(i=range(100000)), workers=2, executor='processes', progress=False)\n")
    env = dict(os.environ, MT_STUDY_WORKERS=str(record),
               PYTHONPATH=os.pathsep.join([os.path.dirname(mt.__path__[-1])] + sys.path))
    proc = subprocess.Popen([sys.executable, "-c", script, guard], env=env)
    workers = {}
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None and len(workers) < 2:
            time.sleep(0.02)
            workers = _workers(record)
        assert proc.poll() is None and len(workers) == 2, "the study did not start 2 workers"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + _ORPHAN_WAIT_S
        while time.monotonic() < deadline and any(_running(p) for p in workers):
            time.sleep(0.05)
        assert not [p for p in workers if _running(p)], "workers outlived the study"
    finally:
        proc.kill()
        proc.wait()
        for pid in workers:  # do not leak them when the test fails
            if _running(pid):
                os.kill(pid, signal.SIGKILL)
    linux = sys.platform.startswith("linux")
    expected = (signal.SIGKILL if linux else -1) if guard == "both" else (0 if linux else -1)
    assert set(workers.values()) == {expected}  # which guard was armed in the workers


def test_points_of_a_dead_dask_worker_are_run_again(tmp_path):
    distributed = pytest.importorskip("distributed")
    (tmp_path / "dying.py").write_text(_DYING_POINT)
    fn = FunctionRef("dying.py:point", base_dir=str(tmp_path))
    marker = str(tmp_path / "died")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=50) as cluster, \
            distributed.Client(cluster) as client:
        df = run_study(fn, Grid(i=range(8), marker=[marker]), client=client,
                       out=tmp_path / "out", progress=False)
    assert os.path.exists(marker)  # a worker really died
    assert (df["status"] == "ok").all() and list(df["twice"]) == [2 * i for i in range(8)]


def test_progress_bar_only_on_a_terminal_unless_forced(capfd):
    run_study(lambda a: {"b": a}, Grid(a=[1, 2]), workers=1)  # stderr is captured: no TTY
    assert capfd.readouterr().err == ""
    run_study(lambda a: {"b": a}, Grid(a=[1, 2]), workers=1, progress=True)
    assert "2/2" in capfd.readouterr().err


def test_cli_runs_and_resumes_a_toml_study(tmp_path, capsys):
    (tmp_path / "pf.py").write_text("def f(a, b):\n    return {'s': a + b}\n")
    toml = tmp_path / "s.toml"
    toml.write_text('[study]\nfunction = "pf.py:f"\nworkers = 2\n'
                    '[grid]\na = [1, 2]\nb = { start = 0.0, stop = 1.0, num = 3 }\n')
    out = str(tmp_path / "r.parquet")
    assert cli_main([str(toml), "--out", out, "--no-progress"]) == 0
    assert "6 points: 6 ok, 0 error" in capsys.readouterr().out
    df = pd.read_parquet(out)  # compacted: a plain Parquet directory
    assert sorted(df["s"]) == pytest.approx([1, 1.5, 2, 2, 2.5, 3])
    assert cli_main([str(toml), "--out", out, "--list"]) == 0
    assert capsys.readouterr().out.startswith("0 of 6 points to run")
    assert cli_main([str(tmp_path / "missing.toml")]) == 2


def test_minimax_track_study_command(tmp_path):
    """The console entry point forwards `study` to the study CLI (end to end, subprocess)."""
    import subprocess
    import sys
    (tmp_path / "pf.py").write_text("def f(a):\n    return {'sq': a * a}\n")
    toml = tmp_path / "s.toml"
    toml.write_text('[study]\nfunction = "pf.py:f"\n[grid]\na = [1, 2, 3]\n')
    out = tmp_path / "r.parquet"
    proc = subprocess.run([sys.executable, "-m", "minimax_track", "study", str(toml), "--out",
                           str(out), "--no-progress"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert sorted(pd.read_parquet(out)["sq"]) == [1, 4, 9]
