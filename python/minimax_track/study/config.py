"""Studies described in TOML, for ``minimax-track study study.toml``.

The format is :data:`minimax_track.study.toml_format.TEXT` (also printed by
``minimax-track study --help``).
"""

import os
import sys

import numpy as np

from .._convert import is_integer
from .._extras import require
from ..errors import InputError
from .function import FunctionRef
from .executors import EXECUTORS
from .runner import Study
from .space import Choice, Fixed, Grid, Integers, LogUniform, Normal, RandomSample, Uniform

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    try:
        import tomli as tomllib
    except ImportError:
        tomllib = None

_STUDY_KEYS = {"function", "out", "workers", "executor", "scheduler", "flush_interval",
               "retry_errors", "retries", "progress", "blas_threads"}
_TABLES = {"study", "fixed", "grid", "random"}
_DISTS = {"uniform": Uniform, "loguniform": LogUniform, "normal": Normal, "integers": Integers}


def _check_keys(table, allowed, where):
    extra = set(table) - set(allowed)
    if extra:
        raise InputError(f"{where}: unknown key(s) {sorted(extra)}; allowed: {sorted(allowed)}")


def axis_values(name, spec):
    """Values of a grid axis: a list, ``{start, stop, num[, log]}`` (ends included) or
    ``{start, stop, step}`` (integers, Python's range)."""
    if isinstance(spec, list):
        return spec
    if not isinstance(spec, dict):
        return [spec]  # a single value is an axis of one
    if "num" in spec:
        _check_keys(spec, {"start", "stop", "num", "log"}, f"[grid] {name}")
        try:
            start, stop, num = float(spec["start"]), float(spec["stop"]), int(spec["num"])
        except KeyError as exc:
            raise InputError(f"[grid] {name}: missing {exc.args[0]!r}") from None
        if num < 1:
            raise InputError(f"[grid] {name}: num must be >= 1, got {num}")
        if spec.get("log", False):
            if not (start > 0 and stop > 0):
                raise InputError(f"[grid] {name}: log spacing needs start, stop > 0")
            return np.geomspace(start, stop, num).tolist()
        return np.linspace(start, stop, num).tolist()
    if "step" in spec:
        _check_keys(spec, {"start", "stop", "step"}, f"[grid] {name}")
        vals = (spec.get("start", 0), spec.get("stop"), spec["step"])
        if not all(is_integer(v) for v in vals):
            raise InputError(f"[grid] {name}: start/stop/step ranges take integers "
                             f"(use num= for floats), got {vals}")
        return list(range(*vals))
    raise InputError(f"[grid] {name}: give a list, {{start, stop, num}} or {{start, stop, step}}")


def distribution(name, spec):
    """A :class:`~minimax_track.study.space.Distribution` from ``{kind = [...]}``."""
    if not isinstance(spec, dict) or len(spec) != 1:
        raise InputError(f"[random.params] {name}: give one of {{uniform, loguniform, normal, "
                         f"integers, choice}} = [...], got {spec!r}")
    (kind, args), = spec.items()
    if kind == "choice":
        return Choice(args)
    if kind not in _DISTS:
        raise InputError(f"[random.params] {name}: unknown distribution {kind!r}")
    if not isinstance(args, list) or len(args) != 2:
        raise InputError(f"[random.params] {name}: {kind} takes two numbers, got {args!r}")
    return _DISTS[kind](*args)


class StudyConfig:
    """A parsed TOML study: ``space``, ``function`` (a FunctionRef), ``options`` (run_study
    keywords) and ``scheduler`` (address or None)."""

    def __init__(self, data, base_dir):
        if not isinstance(data, dict):
            raise InputError("a study configuration is a TOML table")
        _check_keys(data, _TABLES, "study file")
        study = data.get("study")
        if not isinstance(study, dict) or "function" not in study:
            raise InputError("[study] function = 'module:function' is required")
        _check_keys(study, _STUDY_KEYS, "[study]")
        self.base_dir = base_dir
        self.function = FunctionRef(study["function"], base_dir=base_dir)
        self.scheduler = study.get("scheduler")
        opts = {}
        if "out" in study:
            out = study["out"]
            opts["out"] = out if os.path.isabs(out) else os.path.join(base_dir, out)
        if "workers" in study:
            opts["workers"] = int(study["workers"])
        if "executor" in study:
            if study["executor"] not in EXECUTORS:
                raise InputError(f"[study] executor must be one of {EXECUTORS}")
            opts["executor"] = study["executor"]
        for key in ("flush_interval", "retry_errors", "retries", "progress", "blas_threads"):
            if key in study:
                opts[key] = study[key]
        self.options = opts
        self.space = self._space(data)

    @staticmethod
    def _space(data):
        parts = []
        if data.get("fixed"):
            parts.append(Fixed(**data["fixed"]))
        if data.get("grid"):
            parts.append(Grid(**{k: axis_values(k, v) for k, v in data["grid"].items()}))
        if "random" in data:
            rnd = data["random"]
            _check_keys(rnd, {"n", "seed", "params"}, "[random]")
            if "n" not in rnd or not rnd.get("params"):
                raise InputError("[random] needs n = ... and a [random.params] table")
            dists = {k: distribution(k, v) for k, v in rnd["params"].items()}
            parts.append(RandomSample(rnd["n"], seed=rnd.get("seed", 0), **dists))
        if not parts:
            raise InputError("the study has no parameters: add [fixed], [grid] or [random]")
        space = parts[0]
        for p in parts[1:]:
            space = space * p
        return space

    def study(self, **overrides):
        """The :class:`~minimax_track.study.runner.Study` (options overridden by keywords)."""
        opts = dict(self.options)
        if self.scheduler:
            opts["client"] = self.scheduler
        opts.update({k: v for k, v in overrides.items() if v is not None})
        return Study(self.function, self.space, **opts)


def loads(text, base_dir=None):
    """Parse a TOML study from a string."""
    if tomllib is None:  # pragma: no cover
        require("tomli", "study", "reading TOML on Python 3.10")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"invalid TOML: {exc}") from None
    return StudyConfig(data, base_dir or os.getcwd())


def load(path):
    """Parse a TOML study file (relative paths inside it are from its directory)."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise InputError(f"cannot read study file {path!r}: {exc}") from None
    return loads(text, base_dir=os.path.dirname(os.path.abspath(path)))
