"""How long the C++ build takes (issue 13: ``pip install .`` under 3 minutes on 2 cores).

Configures a new build folder with the compiler cache off (what a first ``pip install .`` on
a new machine compiles), builds the module, and prints the wall and CPU time and each
object's compile time from Ninja's log, longest first, with when it started: which unity
batch is on the critical path, and whether a core sat idle at the end.

    python benchmarks/bench_build.py [--jobs N] [--tests] [--keep DIR]

``--tests`` builds the C++ unit tests as well (as the test command does, in build/ctest).
Needs cmake, ninja, pybind11 and cmeel-eigen (the build requirements) in this environment.
"""

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 180.0  # seconds for pip install . (issue 13)


def objects(build):
    """(seconds, start, name) of each step in Ninja's log, longest first."""
    rows = []
    for line in (build / ".ninja_log").read_text().splitlines()[1:]:
        start, end, _, name, _ = line.split("\t")
        rows.append(((int(end) - int(start)) / 1000, int(start) / 1000, name))
    return sorted(rows, reverse=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2,
                        help="parallel jobs (default: the number of cores)")
    parser.add_argument("--tests", action="store_true", help="also the C++ unit tests")
    parser.add_argument("--keep", type=Path, default=None,
                        help="build in this folder and keep it (default: a temporary one)")
    args = parser.parse_args()

    build = args.keep or Path(tempfile.mkdtemp(prefix="mt_bench_build_"))
    if build.exists():
        shutil.rmtree(build)
    import pybind11

    cfg = ["cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja", "-DMT_CCACHE=OFF",
           f"-Dpybind11_DIR={pybind11.get_cmake_dir()}",
           f"-DMT_BUILD_TESTS={'ON' if args.tests else 'OFF'}"]
    subprocess.run(cfg, check=True, stdout=subprocess.DEVNULL)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(["cmake", "--build", str(build), "-j", str(args.jobs)], check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)

    print(f"bench_build: clean build, no compiler cache, -j{args.jobs}, "
          f"load {os.getloadavg()[0]:.1f}")
    print(f"{'seconds':>8} {'start':>7}  step")
    for sec, start, name in objects(build):
        if sec >= 0.5:
            print(f"{sec:8.1f} {start:7.1f}  {name}")
    print(f"\nwall {wall:.0f} s, CPU {cpu:.0f} s ({cpu / wall:.2f} cores busy on average)")
    if not args.tests:
        # pip adds its isolated environment and the wheel (~15-20 s measured) to this.
        verdict = (f"{TARGET - wall:.0f} s left for pip's own work" if wall < TARGET
                   else "target NOT MET by the build alone")
        print(f"target: pip install . under {TARGET:.0f} s; this build {wall:.0f} s: {verdict}")
    if args.keep is None:
        shutil.rmtree(build)
    return 0


if __name__ == "__main__":
    sys.exit(main())
