"""Running a study: :func:`run_study` turns the points of a space into rows, one per point.

The pieces: :mod:`.executors` (serial, thread or process pool, Dask), :mod:`.sink` (the
writer thread feeding the :class:`~minimax_track.study.store.ResultStore`), :mod:`.blas`
(thread limits of the local workers), :mod:`.progress` (the bar).

Rows are stored as they arrive (see :mod:`.sink`), so a study killed at any moment resumes
with only the points that have no stored row; a resume compacts the parts into one first.
A point that cannot be run gets ``status="lost"`` in the returned table and is NOT stored,
so the next run retries it.
"""

import os
import warnings

from .._extras import require
from ..errors import InputError
from .blas import blas_threads_per_worker
from .executors import EXECUTORS, execute
from .function import function_name
from .progress import Progress
from .rows import tidy
from .sink import FLUSH_SECONDS, Sink, flush_interval_seconds
from .space import as_space, unique_points
from .store import ResultStore

pd = require("pandas", "study", "minimax_track.study")
pa = require("pyarrow", "study", "minimax_track.study")


def _check_run(fn, executor, workers):
    """The number of local workers, after checking the engine and the point function."""
    if executor not in EXECUTORS:
        raise InputError(f"executor must be one of {EXECUTORS}, got {executor!r}")
    nworkers = (os.cpu_count() or 1) if workers is None else int(workers)
    if nworkers < 1:
        raise InputError(f"workers must be >= 1, got {workers!r}")
    if not callable(fn):
        raise InputError(f"the point function must be callable, got {type(fn).__name__}")
    return nworkers


def _open_store(store, fn, names, points, resume, compact, retry_errors):
    """Record the study in ``store``'s metadata; the stored rows of ``points`` to keep
    (point id -> row) when resuming, else none."""
    meta = store.read_meta()
    name = function_name(fn)
    if meta and meta.get("function") not in (None, name):
        warnings.warn(f"{store.path}: stored results come from {meta.get('function')!r}, "
                      f"now running {name!r}; stored points are reused", RuntimeWarning,
                      stacklevel=3)  # the caller of run_study
    store.write_meta({"function": name, "parameters": names, "points": len(points)})
    rows = {}
    if resume:
        if compact:
            # one part first: this resume reads it once, and a resume after a kill of
            # this one starts from one part instead of all of them again
            store.compact()
        stored = store.read()
        if len(stored):
            keep = stored if not retry_errors else stored[stored["status"] == "ok"]
            wanted = {pid for pid, _ in points}
            for rec in keep.to_dict("records"):
                if rec["point_id"] in wanted:
                    rows[rec["point_id"]] = rec
    return rows


def _table(rows, ids, names):
    """The result DataFrame: one row per id, in ``ids`` order, through Arrow so that fresh
    rows and rows read back from Parquet have the same dtypes."""
    present = [rows[i] for i in ids if i in rows]
    if not present:
        return pd.DataFrame(columns=list(names) + ["status", "point_id"])
    table = pa.Table.from_pandas(pd.DataFrame(present), preserve_index=False)
    return tidy(table.to_pandas(), names)


def run_study(fn, space, *, out=None, workers=None, executor="threads", client=None,
              resume=True, retry_errors=False, progress=None, flush_interval=FLUSH_SECONDS,
              retries=2, compact=True, desc="study", blas_threads="auto"):
    """Evaluate ``fn(**point)`` at every point of ``space``; one row per point.

    Parameters
    ----------
    fn : callable
        Point function ``fn(**params) -> dict`` of numbers, strings, booleans, small arrays
        (flattened to ``name[i]``) or nested dicts (``outer.inner``). It must be
        deterministic in its parameters (a point may run twice after a worker dies) and
        picklable for ``executor="processes"`` and Dask (module-level, or a
        :class:`~minimax_track.study.function.FunctionRef`). An exception it raises is
        recorded in the point's row (``status="error"``, ``error_type``,
        ``error_message``), never stops the study.
    space : Space, list of dicts or dict
        The points (see :mod:`minimax_track.study.space`); duplicates run once.
    out : str or os.PathLike, optional
        Result directory (Parquet parts, see :mod:`~minimax_track.study.store`). Without
        it the results live only in the returned table.
    workers : int, optional
        Local workers (default ``os.cpu_count()``); ignored with ``client``.
    executor : {"threads", "processes", "serial"}
        Local engine. Threads suffice for the C++ design and simulation (they release the
        GIL); "processes" (multiprocessing's default start method) for point functions
        that spend their time in Python; its workers end when the study process dies,
        even by SIGKILL (see :mod:`~minimax_track.study.worker`). "serial", and "threads"
        with one worker, run the points in the calling thread.
        Point functions calling ``monte_carlo`` should pass ``threads=1`` to avoid
        ``workers x cpu_count`` threads.
    client : distributed.Client or str, optional
        Run on this Dask cluster (a client or a scheduler address such as
        ``"tcp://host:8786"``) instead of locally.
    resume : bool
        Skip points already stored in ``out`` (default True); with ``compact``, the
        stored parts are first merged into one
        (:meth:`~minimax_track.study.store.ResultStore.compact`).
    retry_errors : bool
        On resume, run again the points stored with ``status="error"``.
    progress : bool, optional
        tqdm bar: None (default) on a terminal only, True always, False never.
    flush_interval : float
        Most seconds a finished point's row waits in memory before a writer thread stores
        it in ``out`` (default :data:`FLUSH_SECONDS`, 2 s). A part is also written as soon
        as :data:`FLUSH_ROWS` (256) rows wait, and at the end, also when the run stops on
        an error or an interrupt; a SIGKILL loses the rows still waiting, whose points run
        again on resume. 0 writes rows as soon as the writer is free (many small parts,
        slower resumes).
    retries : int
        Re-runs of a point whose worker broke (local process pool) or raised outside the
        point function (Dask ``retries``). Dead Dask workers are handled by the scheduler.
    compact : bool
        Merge the Parquet parts into one at the start of a resume and when the study
        completes (default True).
    desc : str
        Label of the progress bar.
    blas_threads : "auto", int, "none" or None
        Threads of numpy's BLAS (and OpenMP) in each local worker, set with threadpoolctl
        for the study's duration: "auto" (default) gives ``cpu_count // workers`` when
        there are several workers (no limit with one; a warning and no limit when
        threadpoolctl is missing), None or "none" leaves them alone. Dask workers are
        limited to 1 by Dask's own configuration.

    Returns
    -------
    pandas.DataFrame
        One row per point, in the order of ``space``: the parameters, ``status`` ("ok",
        "error", or "lost" when it could not be run), the point function's values (e.g.
        ``gamma``, checks, metrics), ``error_type``, ``error_message`` (``error_code``),
        ``warnings``, and ``point_id``, ``elapsed_s``, ``host``, ``pid``.
    """
    space = as_space(space)
    points = unique_points(space.points())
    names = list(dict.fromkeys(k for _, p in points for k in p))
    ids = [pid for pid, _ in points]
    nworkers = _check_run(fn, executor, workers)
    blas = blas_threads_per_worker(blas_threads, nworkers)
    interval = flush_interval_seconds(flush_interval)

    store = None if out is None else ResultStore(out)
    rows = {} if store is None else _open_store(store, fn, names, points, resume, compact,
                                                retry_errors)
    todo = [(pid, p) for pid, p in points if pid not in rows]

    bar = Progress(len(points), len(points) - len(todo), progress, desc)
    sink = Sink(store, interval, bar)
    sink.rows.update(rows)
    finished = False
    try:
        if todo:
            execute(fn, todo, sink, client=client, executor=executor, workers=nworkers,
                    blas=blas, blas_required=blas_threads != "auto", retries=int(retries))
        finished = True
    finally:
        sink.close()  # also on KeyboardInterrupt: what has arrived is kept
        bar.close()
    if store is not None and compact and finished:
        store.compact()
    return _table(sink.rows, ids, names)


class Study:
    """A point function and a parameter space, with run options (see :func:`run_study`).

    ``Study(fn, space, out="s.parquet").run()`` -> DataFrame; ``.pending()`` lists the
    points without a stored row; ``.results()`` reads what is stored.
    """

    def __init__(self, fn, space, **options):
        self.fn = fn
        self.space = as_space(space)
        self.options = options

    def run(self, **overrides):
        return run_study(self.fn, self.space, **{**self.options, **overrides})

    def points(self):
        return self.space.points()

    def pending(self):
        """``[(point_id, point), ...]`` not yet stored in ``out`` (all without ``out``)."""
        points = unique_points(self.space.points())
        out = self.options.get("out")
        if out is None or not os.path.isdir(out):
            return points
        done = ResultStore(out).done_ids(include_errors=not self.options.get("retry_errors", False))
        return [(pid, p) for pid, p in points if pid not in done]

    def results(self):
        """The stored rows (all of them, also of points no longer in the space)."""
        out = self.options.get("out")
        if out is None:
            raise InputError("this study has no out= directory")
        return ResultStore(out).read()

    def __repr__(self):
        return f"Study({function_name(self.fn)}, {len(self.space)} points)"
