"""The executors of a study: each runs ``evaluate(fn, params, point_id)`` for the points to
do and hands every row to the sink. Serial (the calling thread), a bounded window of futures
on a thread or process pool, or a Dask cluster.

On Dask, a worker that dies has its points rescheduled by the scheduler
(``distributed.scheduler.allowed-failures``); a point that cannot be run (e.g.
``KilledWorker``) gets a ``status="lost"`` row, which is not stored.
"""

import concurrent.futures as cf
import multiprocessing
import os

from .._extras import require
from ..errors import InputError
from .blas import limit_blas
from .rows import evaluate
from .worker import exit_with_parent

EXECUTORS = ("threads", "processes", "serial")


def lost_row(pid, params, exc):
    """The row of a point that could not be run (its worker broke or died)."""
    row = {"status": "lost", "error_type": type(exc).__name__, "error_message": str(exc)}
    row.update(params)
    row["point_id"] = pid
    return row


def _window(n):
    # Futures in flight per worker: enough to keep it busy, few enough to stop quickly.
    return max(4, 4 * n)


def _init_process_worker(threads, required, study_pid, start_method):
    """ProcessPoolExecutor initializer: the worker ends with the study process (first, so
    that a kill during start-up is noticed), and the BLAS limit holds for its lifetime."""
    exit_with_parent(study_pid, start_method)
    limit_blas(threads, required).__enter__()


def process_pool(nworkers, threads, required):
    """A ProcessPoolExecutor whose workers do not outlive this process."""
    ctx = multiprocessing.get_context()  # the default, named so that workers know it
    return cf.ProcessPoolExecutor(nworkers, mp_context=ctx, initializer=_init_process_worker,
                                  initargs=(threads, required, os.getpid(),
                                            ctx.get_start_method()))


def run_serial(fn, todo, sink):
    """The points one after the other in the calling thread."""
    for pid, params in todo:
        sink.add(evaluate(fn, params, pid))


def run_pool(make_pool, workers, fn, todo, sink, retries):
    """A bounded sliding window of futures on a concurrent.futures pool. A broken process
    pool (a worker killed) is replaced and its points resubmitted up to ``retries`` times."""
    queue = list(reversed(todo))
    attempts = {}
    pool = make_pool()
    pending = {}
    try:
        while queue or pending:
            while queue and len(pending) < _window(workers):
                pid, params = queue.pop()
                try:
                    pending[pool.submit(evaluate, fn, params, pid)] = (pid, params)
                except cf.BrokenExecutor:
                    queue.append((pid, params))
                    break
            if not pending:  # the pool broke before anything was accepted
                pool.shutdown(wait=False, cancel_futures=True)
                pool = make_pool()
                continue
            done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
            broken = False
            for fut in done:
                pid, params = pending.pop(fut)
                try:
                    sink.add(fut.result())
                except cf.BrokenExecutor as exc:
                    broken = True
                    attempts[pid] = attempts.get(pid, 0) + 1
                    if attempts[pid] > retries:
                        sink.add(lost_row(pid, params, exc))
                    else:
                        queue.append((pid, params))
            if broken:
                for fut, item in pending.items():
                    fut.cancel()
                    queue.append(item)
                pending.clear()
                pool.shutdown(wait=False, cancel_futures=True)
                pool = make_pool()
    finally:
        for fut in pending:
            fut.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


def run_dask(client, fn, todo, sink, retries):
    """The points on a Dask cluster, a bounded window of tasks at a time."""
    as_completed = require("distributed", "study", "the dask executor").as_completed

    nthreads = sum(client.nthreads().values()) or 1
    queue = list(reversed(todo))
    outstanding = {}  # key -> (future, point id, params)

    def submit():
        pid, params = queue.pop()
        # pure=False and a random key: two studies never share a result; retries re-run a
        # task whose worker raised outside the point function
        fut = client.submit(evaluate, fn, params, pid, pure=False, retries=retries,
                            key=f"mt-point-{pid}-{os.urandom(4).hex()}")
        outstanding[fut.key] = (fut, pid, params)
        return fut

    ac = as_completed([submit() for _ in range(min(len(queue), _window(nthreads)))])
    try:
        for fut in ac:
            _, pid, params = outstanding.pop(fut.key)
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 -- KilledWorker, cancelled, ...
                row = lost_row(pid, params, exc)
            fut.release()
            sink.add(row)
            if queue:
                ac.add(submit())
    finally:
        if outstanding:  # interrupted: do not leave the cluster computing for nobody
            client.cancel([f for f, _, _ in outstanding.values()])


def dask_client(client):
    """(client, owned) for a Client or a scheduler address."""
    if isinstance(client, str):
        Client = require("distributed", "study", "the dask executor").Client
        return Client(client), True
    if not hasattr(client, "submit") or not hasattr(client, "nthreads"):
        raise InputError(f"client must be a distributed.Client or a scheduler address, "
                         f"got {type(client).__name__}")
    return client, False


def execute(fn, todo, sink, *, client, executor, workers, blas, blas_required, retries):
    """Run the points ``todo`` (``[(point_id, params), ...]``) on the chosen engine.

    Parameters
    ----------
    fn : callable
        The point function.
    todo : list of (str, dict)
    sink : Sink
        Receives every row.
    client : distributed.Client, str or None
        A Dask cluster (takes precedence over the local engines).
    executor : {"threads", "processes", "serial"}
    workers : int
        Local workers; "threads" with one worker runs serially.
    blas : int or None
        BLAS threads per local worker (None: no limit).
    blas_required : bool
        Raise, rather than warn, when threadpoolctl is missing for ``blas``.
    retries : int
        Re-runs of a point whose worker broke.
    """
    if client is not None:
        cluster, owned = dask_client(client)
        try:
            run_dask(cluster, fn, todo, sink, retries)
        finally:
            if owned:
                cluster.close()
    elif executor == "serial" or workers == 1 and executor == "threads":
        run_serial(fn, todo, sink)
    elif executor == "threads":
        with limit_blas(blas, blas_required):  # the pools are the process's: limit here
            run_pool(lambda: cf.ThreadPoolExecutor(workers, thread_name_prefix="mt-study"),
                     workers, fn, todo, sink, retries)
    else:
        run_pool(lambda: process_pool(workers, blas, blas_required), workers, fn, todo, sink,
                 retries)
