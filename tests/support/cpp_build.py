"""The C++ unit tests' build (``build/ctest``), run in the background while pytest runs the
Python tests.

The build is CPU work that the Python tests (one core, mostly) leave free, so conftest.py
starts it when the session's tests include tests/test_cpp_core.py and puts that test last;
the test then waits for the build, showing its progress, and runs ctest. The folder is fixed:
a second run rebuilds only what changed, and through ccache (CMakeLists.txt) a first run
reuses the core's objects compiled by ``pip install .``. The compiler runs at a lower CPU
priority (nice), so that the Python tests keep the cores they need.
"""

import os
import shlex
import shutil
import signal
import subprocess
import sys
import sysconfig
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build" / "ctest"
JOBS = str(max(1, min(2, os.cpu_count() or 1)))  # the machines have 2 cores, shared
NICE = 10  # below the Python tests, which are the critical path while both run


def available():
    """Whether the source tree and cmake are there (an installed package alone has none)."""
    return (ROOT / "CMakeLists.txt").exists() and shutil.which("cmake") is not None


def _generator():
    return ["-G", "Ninja"] if shutil.which("ninja") else []


def _env():
    env = dict(os.environ)
    cxx = sysconfig.get_config_var("CXX")
    if "CXX" not in env and cxx:
        # the compiler of the wheel: scikit-build-core takes Python's; under another name
        # (c++ for g++) ccache would not reuse the wheel's objects
        env["CXX"] = shlex.split(cxx)[0]
    return env


def _configure_command():
    return ["cmake", "-S", str(ROOT), "-B", str(BUILD), *_generator(),
            "-DCMAKE_BUILD_TYPE=Release", "-DMT_BUILD_PYTHON=OFF", "-DMT_BUILD_TESTS=ON",
            f"-DPython_EXECUTABLE={sys.executable}"]


def _lower_priority():
    os.nice(NICE)


class Build:
    """Configure and build ``build/ctest`` in a thread; ``lines`` collects the output."""

    def __init__(self):
        self.lines = []
        self.returncode = None
        self._proc = None  # the running command, for stop()
        self._stopped = False
        self.started = time.monotonic()
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._work, name="cpp-build", daemon=True)
        self._thread.start()

    def _stream(self, cmd):
        if self._stopped:
            return -1
        with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env=_env(), preexec_fn=_lower_priority,
                              start_new_session=True) as proc:  # closes the pipe
            self._proc = proc
            for line in proc.stdout:
                self.lines.append(line)
        return proc.returncode

    def _work(self):
        try:
            self.lines.append(f"configuring {BUILD}\n")
            rc = self._stream(_configure_command())
            if rc != 0 and not self._stopped and (BUILD / "CMakeCache.txt").exists():
                # e.g. a cache from another generator or a removed environment: start afresh
                shutil.rmtree(BUILD)
                rc = self._stream(_configure_command())
            if rc == 0:
                self.lines.append(f"building the core and the C++ unit tests (-j{JOBS})\n")
                rc = self._stream(["cmake", "--build", str(BUILD), "-j", JOBS])
            self.returncode = rc
        except Exception as exc:  # reported by wait(), which the test asserts on
            self.lines.append(f"the build could not run: {exc!r}\n")
            self.returncode = -1
        finally:
            self._done.set()

    def wait(self, say, every):
        """Block until the build ends, passing its newest line to ``say`` every ``every``
        seconds; returns (returncode, the whole output)."""
        shown = None
        while not self._done.wait(every):
            if self.lines and self.lines[-1] is not shown:
                shown = self.lines[-1]
                say(shown.rstrip()[:150])
        if self.lines and self.lines[-1] is not shown:
            say(self.lines[-1].rstrip()[:150])
        return self.returncode, "".join(self.lines)


    def stop(self):
        """Ends the build (the command's whole process group: cmake, ninja, the compilers)
        if it is still running, and waits for the thread."""
        self._stopped = True
        proc = self._proc
        if proc is not None and proc.poll() is None:
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        self._done.wait(30)


_build = None


def stop():
    """Stop the session's background build, if one was started and is still running."""
    if _build is not None and not _build._done.is_set():
        _build.stop()


def start():
    """Start the background build once per session (later calls return the same one)."""
    global _build
    if _build is None:
        _build = Build()
    return _build
