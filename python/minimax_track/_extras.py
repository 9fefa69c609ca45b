"""Optional dependencies: imported when first needed, and when missing, one line that names
the extra to install instead of a traceback.

Every lazy import of an optional package goes through :func:`require`; :func:`friendly_missing`
turns such an error (or a bare ``ModuleNotFoundError`` of a known optional package) into the
line a command-line tool prints.
"""

import importlib

#: The extra of ``pyproject.toml`` that installs each optional top-level package (one place).
EXTRAS = {
    "matplotlib": "plot",
    "pandas": "pandas",
    "control": "control",
    "pyarrow": "study",
    "tqdm": "study",
    "dask": "study",
    "distributed": "study",
    "threadpoolctl": "study",
    "tomli": "study",
}


class MissingExtraError(ImportError):
    """An optional dependency is not installed (or does not import).

    Attributes
    ----------
    module : str
        Top-level package that is missing, e.g. ``"matplotlib"``.
    extra : str
        The extra that installs it, e.g. ``"plot"``.
    """

    def __init__(self, line, module, extra):
        super().__init__(line, name=module)
        self.module = module
        self.extra = extra


def install_hint(module, extra=None):
    """``pip install "minimax_track[<extra>]"`` for ``module`` (extra from :data:`EXTRAS`)."""
    top = module.split(".")[0]
    return f'pip install "minimax_track[{extra or EXTRAS.get(top, "all")}]"'


def require(module, extra=None, what="minimax_track", otherwise=None):
    """Import an optional dependency.

    Parameters
    ----------
    module : str
        Module to import, possibly dotted (``"matplotlib.figure"``).
    extra : str, optional
        The extra that installs it (default: :data:`EXTRAS` of the top-level package).
    what : str
        What needs it, the start of the message (``"SimulationResult.plot"``).
    otherwise : str, optional
        An alternative to installing, appended as ``(or ...)``.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtraError
        An ImportError whose message is one line,
        ``<what> needs <package>: pip install "minimax_track[<extra>]"``, raised without
        a chained traceback (the original error stays in ``__context__`` for debugging).
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        top = module.split(".")[0]
        extra = extra or EXTRAS.get(top, "all")
        line = f"{what} needs {top}: {install_hint(module, extra)}"
        if otherwise:
            line += f" (or {otherwise})"
        raise MissingExtraError(line, top, extra) from None


def friendly_missing(exc):
    """The one line to print for a missing optional dependency, else None.

    For a command's ``main``::

        except ImportError as exc:
            line = friendly_missing(exc)
            if line is None:
                raise
            print(f"minimax-track: {line}", file=sys.stderr)
            return 2

    Parameters
    ----------
    exc : BaseException

    Returns
    -------
    str or None
        The message of a :class:`MissingExtraError`; for a ``ModuleNotFoundError`` of a
        package in :data:`EXTRAS` (an import that bypassed :func:`require`),
        ``<package> is not installed: pip install ...``; None for anything else (a bug to
        show with its traceback).
    """
    if isinstance(exc, MissingExtraError):
        return str(exc)
    if isinstance(exc, ModuleNotFoundError) and exc.name:
        top = exc.name.split(".")[0]
        if top in EXTRAS:
            return f"{top} is not installed: {install_hint(top)}"
    return None
