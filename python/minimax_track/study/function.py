"""Point functions named by text, ``"package.module:function"`` or ``"path/file.py:function"``,
as picklable callables that work in threads, worker processes and on Dask workers.

A module name is imported where the function runs (the module must be installed there). A
file is read ONCE, where the reference is made, and its source travels with the reference:
a worker on another machine compiles it into a private module on first use, so the file
needs to exist only on the machine that starts the study (its own imports must be
importable on the workers).
"""

import importlib
import os
import sys
import types

from ..errors import InputError

_LOADED = {}  # (spec, source hash) -> function, per process


class FunctionRef:
    """A callable standing for the function named by ``spec``.

    Parameters
    ----------
    spec : str
        ``"module:function"`` (dotted names allowed on both sides, e.g. ``"pkg.mod:Cls.method"``)
        or ``"file.py:function"``.
    base_dir : str, optional
        Directory a relative file path is taken from (default the working directory); a
        TOML configuration passes its own directory.
    """

    def __init__(self, spec, base_dir=None):
        if not isinstance(spec, str) or spec.count(":") < 1:
            raise InputError(f"a point function is named 'module:function' or 'file.py:function', "
                             f"got {spec!r}")
        target, _, attr = spec.rpartition(":")
        if not target or not attr:
            raise InputError(f"bad point function name {spec!r}")
        self.spec, self.attr = spec, attr
        self.path = self.source = None
        self.module = None
        if target.endswith(".py") or os.sep in target or "/" in target:
            path = target if os.path.isabs(target) else os.path.join(base_dir or os.getcwd(), target)
            try:
                with open(path) as fh:
                    self.source = fh.read()
            except OSError as exc:
                raise InputError(f"cannot read point function file {path!r}: {exc}") from None
            self.path = os.path.abspath(path)
        else:
            self.module = target
        self._fn = None
        self.resolve()  # fail now, on the driver, not in every worker

    @property
    def name(self):
        return self.spec

    def resolve(self):
        """The function itself (imported / compiled once per process)."""
        if self._fn is None:
            key = (self.spec, self.path, hash(self.source))
            fn = _LOADED.get(key)
            if fn is None:
                fn = _load(self)
                _LOADED[key] = fn
            self._fn = fn
        return self._fn

    def __call__(self, **params):
        return self.resolve()(**params)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_fn"] = None
        return state

    def __repr__(self):
        return f"FunctionRef({self.spec!r})"


def _load(ref):
    if ref.module is not None:
        try:
            obj = importlib.import_module(ref.module)
        except ImportError as exc:
            raise InputError(f"cannot import {ref.module!r} for point function {ref.spec!r}: {exc}") from None
    else:
        # a private module name per file, registered so that pickle and dataclasses work
        modname = "_mt_study_" + format(abs(hash((ref.path, ref.source))), "x")
        obj = sys.modules.get(modname)
        if obj is None:
            obj = types.ModuleType(modname)
            obj.__file__ = ref.path
            sys.modules[modname] = obj
            dirname = os.path.dirname(ref.path)
            if os.path.isdir(dirname) and dirname not in sys.path:
                # sibling modules of the file are importable (when the file is here); appended,
                # so the file's directory never shadows an installed package
                sys.path.append(dirname)
            try:
                exec(compile(ref.source, ref.path, "exec"), obj.__dict__)
            except BaseException:
                del sys.modules[modname]
                raise
    for part in ref.attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise InputError(f"point function {ref.spec!r}: no attribute {part!r}") from None
    if not callable(obj):
        raise InputError(f"point function {ref.spec!r} is not callable")
    return obj


def function_name(fn):
    """A readable name for a point function (recorded in ``study.json``)."""
    if isinstance(fn, FunctionRef):  # a file by its base name: the same from anywhere
        return fn.spec if fn.path is None else f"{os.path.basename(fn.path)}:{fn.attr}"
    mod = getattr(fn, "__module__", None) or "?"
    return f"{mod}:{getattr(fn, '__qualname__', repr(fn))}"
