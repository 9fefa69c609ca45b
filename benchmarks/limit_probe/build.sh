#!/bin/sh
# Builds the limit probe (_dare_probe) into OUT_DIR (default: this directory) with the
# core's Release flags (-O3 -DNDEBUG, baseline x86-64) plus $EXTRA_FLAGS, e.g.
#     EXTRA_FLAGS="-mavx2 -mfma" benchmarks/limit_probe/build.sh /tmp/probe_avx2
# Eigen's headers come from the cmeel-eigen build requirement (as in CMakeLists.txt).
set -e
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here}
python=${PYTHON:-python}
mkdir -p "$out"
eigen=$("$python" -m cmeel cmake)/include/eigen3
flags="-O3 -DNDEBUG ${EXTRA_FLAGS:-}"
suffix=$("$python" -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))")
${CXX:-c++} -std=c++17 $flags -DMT_PROBE_FLAGS="\"$flags\"" -shared -fPIC \
  $("$python" -m pybind11 --includes) -I"$eigen" "$here/dare_probe.cpp" -o "$out/_dare_probe$suffix"
echo "built $out/_dare_probe$suffix ($flags)"
