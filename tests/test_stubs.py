"""The committed type stub of the compiled module matches the module (tools/check_stubs.py)."""

import ast
import importlib.util
import os

import pytest

pytest.importorskip("pybind11_stubgen", reason="pybind11-stubgen not installed (docs extra)")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("check_stubs",
                                               os.path.join(ROOT, "tools", "check_stubs.py"))
check_stubs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_stubs)


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    return check_stubs.generate(str(tmp_path_factory.mktemp("stubs")))


def test_stub_matches_module(generated):
    text, _ = generated
    with open(check_stubs.STUB, encoding="utf-8") as f:
        committed = f.read()
    assert committed == text, ("python/minimax_track/_core.pyi is stale; run "
                               "`python tools/check_stubs.py --write`:\n"
                               + check_stubs.stub_diff(committed, text))


def test_stub_is_python_and_names_every_export(generated):
    import minimax_track._core as core

    tree = ast.parse(generated[0])
    defined = {node.name for node in tree.body
               if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    defined |= {t.id for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))
                for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
                if isinstance(t, ast.Name)}
    public = {name for name in dir(core) if not name.startswith("_")}
    assert public <= defined, f"not in the stub: {sorted(public - defined)}"


def test_every_signature_is_expressible(generated):
    _, invalid = generated
    assert invalid == [], f"signatures with C++ types or unprintable defaults: {invalid}"
