"""Builds the C++ core on its own (no Python in it) and runs its unit tests with ctest."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
def test_cpp_unit_tests(tmp_path):
    if not (ROOT / "CMakeLists.txt").exists():
        pytest.skip("source tree not available")
    build = tmp_path / "build"
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    cfg = subprocess.run(
        ["cmake", "-S", str(ROOT), "-B", str(build), *gen, "-DMT_BUILD_PYTHON=OFF",
         "-DMT_BUILD_TESTS=ON", f"-DPython_EXECUTABLE={sys.executable}"],
        capture_output=True, text=True)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    jobs = str(max(1, min(2, os.cpu_count() or 1)))
    bld = subprocess.run(["cmake", "--build", str(build), "-j", jobs], capture_output=True, text=True)
    assert bld.returncode == 0, bld.stdout[-4000:] + bld.stderr[-4000:]
    test = subprocess.run(["ctest", "--output-on-failure"], cwd=build, capture_output=True, text=True)
    assert test.returncode == 0, test.stdout[-4000:] + test.stderr[-4000:]
    assert "tests passed" in test.stdout
    assert "example_design_and_simulate" in test.stdout  # the C++ example ran too
