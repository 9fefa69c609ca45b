"""Builds the C++ core on its own (no Python in it) with its unit tests and runs them (ctest).

The build folder is fixed, ``build/ctest`` in the repository (git-ignored): a second run
rebuilds only what changed, nothing when nothing did. Through ccache (CMakeLists.txt) a first
run also reuses the core's objects compiled by ``pip install .``. While CMake builds, its
progress goes to the terminal (pytest would otherwise show nothing for minutes).
"""

import os
import shlex
import shutil
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "ctest"
JOBS = str(max(1, min(2, os.cpu_count() or 1)))  # the machines have 2 cores, shared
PROGRESS_SECONDS = 5.0  # at most one progress line per 5 s: enough to see it move


def _run(cmd, say, **kw):
    """Run ``cmd``, streaming its output; a line to ``say`` every PROGRESS_SECONDS (and the
    last one). Returns (returncode, the whole output)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            **kw)
    lines, last, shown = [], 0.0, None
    for line in proc.stdout:
        lines.append(line)
        now = time.monotonic()
        if now - last >= PROGRESS_SECONDS:
            say(line.rstrip()[:150])
            last, shown = now, line
    proc.wait()
    if lines and shown is not lines[-1]:
        say(lines[-1].rstrip()[:150])
    return proc.returncode, "".join(lines)


def _configure(gen):
    cmd = ["cmake", "-S", str(ROOT), "-B", str(BUILD), *gen, "-DCMAKE_BUILD_TYPE=Release",
           "-DMT_BUILD_PYTHON=OFF", "-DMT_BUILD_TESTS=ON", f"-DPython_EXECUTABLE={sys.executable}"]
    env = dict(os.environ)
    cxx = sysconfig.get_config_var("CXX")
    if "CXX" not in env and cxx:
        # the compiler of the wheel: scikit-build-core takes Python's; under another name
        # (c++ for g++) ccache would not reuse the wheel's objects
        env["CXX"] = shlex.split(cxx)[0]
    return subprocess.run(cmd, capture_output=True, text=True, env=env)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
def test_cpp_unit_tests(capfd):
    if not (ROOT / "CMakeLists.txt").exists():
        pytest.skip("source tree not available")

    def say(line):
        with capfd.disabled():  # past pytest's capture, to the terminal
            sys.stderr.write(f"\n[C++ tests] {line}")
            sys.stderr.flush()

    t0 = time.monotonic()
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    say(f"configuring {BUILD}")
    cfg = _configure(gen)
    if cfg.returncode != 0 and (BUILD / "CMakeCache.txt").exists():
        # e.g. a cache from another generator or a removed environment: start afresh
        shutil.rmtree(BUILD)
        cfg = _configure(gen)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    say(f"building the core and the C++ unit tests (-j{JOBS}; minutes the first time)")
    rc, out = _run(["cmake", "--build", str(BUILD), "-j", JOBS], say)
    assert rc == 0, out[-8000:]
    say(f"running ctest ({time.monotonic() - t0:.0f} s so far)")
    rc, out = _run(["ctest", "--output-on-failure", "-j", JOBS], say, cwd=BUILD)
    say(f"done in {time.monotonic() - t0:.0f} s\n")
    assert rc == 0, out[-8000:]
    assert "tests passed" in out
    assert "example_design_and_simulate" in out  # the C++ example ran too
