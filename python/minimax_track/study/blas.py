"""BLAS and OpenMP thread limits of the local workers (threadpoolctl): without them each
worker's numpy starts a BLAS thread per core."""

import contextlib
import os
import warnings

from .._convert import is_integer
from .._extras import install_hint, require
from ..errors import InputError


def blas_threads_per_worker(blas_threads, nworkers):
    """BLAS threads per worker, or None to leave the libraries alone."""
    if blas_threads is None or blas_threads == "none":
        return None
    if blas_threads == "auto":
        # Each worker's numpy would otherwise start a BLAS thread per core: workers x cores
        # threads on small products (measured: 2 thread workers 1.17x a plain loop instead
        # of 1.58x on 2 cores).
        return max(1, (os.cpu_count() or 1) // nworkers) if nworkers > 1 else None
    if not is_integer(blas_threads) or blas_threads < 1:
        raise InputError(f'blas_threads must be "auto", "none", None or an integer >= 1, '
                         f'got {blas_threads!r}')
    return blas_threads


def limit_blas(threads, required=True):
    """Limit of the process's BLAS/OpenMP pools (threadpoolctl); a context manager.

    Without threadpoolctl: ImportError when the limit was asked for (``required``), else
    a RuntimeWarning and no limit (the default "auto" must not stop a study)."""
    if threads is None:
        return contextlib.nullcontext()
    try:
        threadpoolctl = require("threadpoolctl", "study", "blas_threads",
                                otherwise="pass blas_threads=None")
    except ImportError:
        if required:
            raise
        warnings.warn("threadpoolctl is not installed: local workers keep numpy's default "
                      f"BLAS threads ({install_hint('threadpoolctl')})", RuntimeWarning,
                      stacklevel=4)  # the caller of run_study
        return contextlib.nullcontext()
    return threadpoolctl.threadpool_limits(limits=threads)
