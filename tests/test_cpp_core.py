"""Builds the C++ core on its own (no Python in it) with its unit tests and runs them (ctest).

The build (tests/support/cpp_build.py) runs in ``build/ctest``, a fixed folder: a second run
rebuilds only what changed, nothing when nothing did. conftest.py starts it in the background
when the session begins and runs this test last, so that the compiler works while the Python
tests run; here the test waits for it, showing its progress (pytest would otherwise show
nothing for minutes), then runs ctest.
"""

import subprocess
import sys
import time

import pytest

from support import cpp_build

PROGRESS_SECONDS = 5.0  # at most one progress line per 5 s: enough to see it move


def _run(cmd, say, **kw):
    """Run ``cmd``, streaming its output; a line to ``say`` every PROGRESS_SECONDS (and the
    last one). Returns (returncode, the whole output)."""
    lines, last, shown = [], 0.0, None
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          **kw) as proc:  # closes the pipe
        for line in proc.stdout:
            lines.append(line)
            now = time.monotonic()
            if now - last >= PROGRESS_SECONDS:
                say(line.rstrip()[:150])
                last, shown = now, line
    if lines and shown is not lines[-1]:
        say(lines[-1].rstrip()[:150])
    return proc.returncode, "".join(lines)


@pytest.mark.skipif(not cpp_build.available(), reason="no source tree or no cmake")
def test_cpp_unit_tests(capfd):
    def say(line):
        with capfd.disabled():  # past pytest's capture, to the terminal
            sys.stderr.write(f"\n[C++ tests] {line}")
            sys.stderr.flush()

    build = cpp_build.start()  # conftest.py started it already, unless run alone
    waited = time.monotonic()
    say(f"waiting for the build in {cpp_build.BUILD} (started "
        f"{waited - build.started:.0f} s ago, while the Python tests ran)")
    rc, out = build.wait(say, PROGRESS_SECONDS)
    assert rc == 0, out[-8000:]
    say(f"running ctest (waited {time.monotonic() - waited:.0f} s for the build)")
    rc, out = _run(["ctest", "--output-on-failure", "-j", cpp_build.JOBS], say,
                   cwd=cpp_build.BUILD)
    say(f"done, {time.monotonic() - build.started:.0f} s after the build started\n")
    assert rc == 0, out[-8000:]
    assert "tests passed" in out
    assert "example_design_and_simulate" in out  # the C++ example ran too
