// What the core was compiled with and which kernels it runs: for bug reports and for the
// benchmarks' notes (the SIMD set decides Eigen's speed, isa.hpp's the small products' and
// the simulator's, blas.hpp's library the large products').
#pragma once

#include <string>

#include "minimax_track/linalg/blas.hpp"

namespace mt {

struct BuildInfo {
  std::string compiler;  ///< e.g. "GCC 12.2.0"
  std::string eigen;     ///< Eigen's version, e.g. "3.4.0"
  std::string simd;      ///< the instruction sets Eigen's kernels were compiled for, e.g. "SSE, SSE2"
  std::string kernels;   ///< the hand-written kernels' instruction set (isa.hpp): "avx2+fma" or "baseline"
  BlasInfo blas;         ///< the run-time BLAS, if one is loaded
};

BuildInfo build_info();

}  // namespace mt
