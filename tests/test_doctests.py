"""The numpydoc Examples of every module of the package, and the getting-started page, run
as doctests (so that the README's test command checks them; the docs build shows them)."""

import doctest
import importlib
import os
import pkgutil

import pytest

import minimax_track

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _modules():
    for info in pkgutil.walk_packages(minimax_track.__path__, "minimax_track."):
        if info.name.rsplit(".", 1)[-1] in ("_core", "__main__"):
            continue
        yield info.name


@pytest.mark.parametrize("name", sorted(set(_modules())))
def test_module_examples(name):
    try:
        module = importlib.import_module(name)
    except ImportError as exc:  # an optional extra that is not installed
        pytest.skip(f"{name}: {exc}")
    result = doctest.testmod(module, optionflags=FLAGS, report=True)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"


def test_getting_started_page():
    path = os.path.join(ROOT, "docs", "getting_started.rst")
    if not os.path.exists(path):
        pytest.skip("docs/ not available (installed package only)")
    result = doctest.testfile(path, module_relative=False, optionflags=FLAGS)
    assert result.failed == 0 and result.attempted > 0
