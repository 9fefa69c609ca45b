"""The package's shape: no submodule is shadowed by a function or class of the same name
(``minimax_track.design`` would otherwise be the function and the module at once), and the
version and metadata agree."""

import importlib
import os
import pkgutil
import types

import pytest

import minimax_track

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _packages():
    yield minimax_track
    for info in pkgutil.walk_packages(minimax_track.__path__, "minimax_track."):
        if info.ispkg:
            try:
                yield importlib.import_module(info.name)
            except ImportError:  # an optional extra that is not installed
                continue


@pytest.mark.parametrize("package", list(_packages()), ids=lambda p: p.__name__)
def test_no_submodule_is_shadowed(package):
    for info in pkgutil.iter_modules(package.__path__):
        if info.name == "__main__":  # importing it runs the command
            continue
        try:
            module = importlib.import_module(f"{package.__name__}.{info.name}")
        except ImportError:
            continue
        attr = getattr(package, info.name, None)
        assert attr is None or attr is module, (
            f"{package.__name__}.{info.name} is a {type(attr).__name__}, not the submodule")
        assert isinstance(module, types.ModuleType)


def test_version_matches_metadata():
    path = os.path.join(ROOT, "pyproject.toml")
    if not os.path.exists(path):
        pytest.skip("source tree not available")
    import tomllib
    with open(path, "rb") as fh:
        project = tomllib.load(fh)["project"]
    assert project["version"] == minimax_track.__version__
