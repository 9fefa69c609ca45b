"""The run-time BLAS for the large dense kernels, and what the core was built with.

The compiled core targets baseline x86-64, so Eigen's own products use SSE2 only. When
PyPI's ``scipy-openblas32`` is installed (a dependency on Linux x86_64), its OpenBLAS, built
with DYNAMIC_ARCH, is loaded at import and takes the large products and LU factorizations of
the Riccati doubling: OpenBLAS picks AVX2 + FMA or AVX-512 kernels for the CPU it runs on,
and baseline ones on an older CPU (never an illegal instruction). Below ``min_size`` rows
Eigen's kernels stay faster (calls cost more than they save) and are kept; products and LU
solves up to 64 rows go to the core's own AVX2 + FMA kernels when the CPU has them (they beat
the BLAS's calls there; ``build_info()["kernels"]``, ``MINIMAX_TRACK_ISA=baseline`` to force
the baseline ones).

Results differ from Eigen's kernels at the rounding level only (another summation order), and
between CPUs for the same reason; every solution is verified as before (residual, stability
certificate). Set ``MINIMAX_TRACK_BLAS=eigen`` before the import to keep Eigen's kernels (for
debugging, or bit-for-bit comparisons across machines), or to a library's path to load that
one; :func:`use_blas` switches at run time.
"""

import importlib.util
import os
import warnings

from . import _core
from .errors import InputError

#: The environment variable read at import: "eigen" (or "off", "0"), "auto", or a path.
ENV = "MINIMAX_TRACK_BLAS"
#: Smallest dimension of a kernel sent to the BLAS (benchmarks/README.md, 2026-12-17 fourth
#: session: LAPACK's Schur forms and QZ already beat Eigen's from about 16 rows, while the
#: products are about even from 16 to 40; 16 made designs 1.01-1.08x faster at n = 14-30 and
#: changed nothing at n = 60).
MIN_SIZE = 16

_OFF = ("eigen", "off", "0", "none", "")


def _scipy_openblas():
    """Path of scipy-openblas32's library, or None when it is not installed.

    Found without importing the package: its import reads its own metadata, 34 ms, a quarter
    of this package's import (measured with -X importtime). The file is the one its
    ``get_library(fullname=True)`` names: in its ``lib/``, starting with libscipy_openblas.
    """
    spec = importlib.util.find_spec("scipy_openblas32")
    if spec is None or not spec.submodule_search_locations:
        return None
    lib_dir = os.path.join(spec.submodule_search_locations[0], "lib")
    try:
        names = sorted(f for f in os.listdir(lib_dir) if f.startswith("libscipy_openblas"))
    except OSError:
        return None
    return os.path.join(lib_dir, names[0]) if names else None


def use_blas(library="auto", *, prefix=None, min_size=MIN_SIZE):
    """Choose the kernels of the large dense products.

    Parameters
    ----------
    library : {"auto", "eigen"} or str
        "auto": scipy-openblas32's OpenBLAS when installed, else Eigen's kernels. "eigen"
        (or None): Eigen's kernels for everything. Otherwise the path of a BLAS + LAPACK
        shared library (Fortran interface, 32-bit integers).
    prefix : str, optional
        Prefix of the library's symbol names: ``"scipy_"`` for scipy-openblas (the default
        when the file name starts with ``libscipy_openblas``), ``""`` otherwise.
    min_size : int
        Kernels whose smallest dimension is below this stay with Eigen.

    Returns
    -------
    dict
        ``build_info()["blas"]`` after the change.

    Raises
    ------
    InputError
        "auto" without scipy-openblas32 is not an error (Eigen's kernels are kept); a path
        that cannot be loaded, or lacks a symbol, is, and names it.
    """
    if library is None or str(library).lower() in _OFF:
        _core.unload_blas()
        return build_info()["blas"]
    if library == "auto":
        library = _scipy_openblas()
        if library is None:
            _core.unload_blas()
            return build_info()["blas"]
    library = os.fspath(library)
    if prefix is None:
        prefix = "scipy_" if os.path.basename(library).startswith("libscipy_openblas") else ""
    if isinstance(min_size, bool) or not isinstance(min_size, int):
        raise InputError(f"min_size must be an int, got {min_size!r}")
    _core.load_blas(library, prefix, min_size)
    return build_info()["blas"]


def build_info():
    """What the compiled core was built with and which kernels it runs.

    Returns
    -------
    dict
        ``compiler``, ``eigen`` (version), ``simd`` (the instruction sets Eigen's kernels were
        compiled for), ``kernels`` (the instruction set of the core's own kernels, chosen at
        their first use from the CPU: ``"avx2+fma"`` or ``"baseline"``;
        ``MINIMAX_TRACK_ISA=baseline`` in the environment before the import forces the
        baseline) and ``blas``: ``{"loaded", "library", "core", "min_size"}``, ``core`` being
        OpenBLAS's kernel family for this CPU (e.g. "Haswell", "SkylakeX").

    Examples
    --------
    >>> import minimax_track as mt
    >>> sorted(mt.build_info())
    ['blas', 'compiler', 'eigen', 'kernels', 'simd']
    """
    info = _core.build_info()
    b = info.blas
    return {"compiler": info.compiler, "eigen": info.eigen, "simd": info.simd,
            "kernels": info.kernels,
            "blas": {"loaded": b.loaded, "library": b.library, "core": b.core,
                     "min_size": b.min_size}}


def _load_at_import():
    """The choice of MINIMAX_TRACK_BLAS (default "auto"); a failure warns, as the package
    must still import."""
    choice = os.environ.get(ENV, "auto")
    try:
        use_blas(choice)
    except Exception as exc:  # noqa: BLE001 - any failure here must not break the import
        warnings.warn(f"{ENV}={choice!r}: {exc}; using Eigen's kernels", RuntimeWarning,
                      stacklevel=2)
        _core.unload_blas()
