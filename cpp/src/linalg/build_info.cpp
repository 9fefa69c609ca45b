#include "minimax_track/linalg/build_info.hpp"

#include <Eigen/Core>

#include "minimax_track/linalg/isa.hpp"

namespace mt {

BuildInfo build_info() {
  BuildInfo info;
#if defined(__clang__)
  info.compiler = std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  info.compiler = std::string("GCC ") + __VERSION__;
#else
  info.compiler = "unknown";
#endif
  info.eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
               "." + std::to_string(EIGEN_MINOR_VERSION);
  info.simd = Eigen::SimdInstructionSetsInUse();
  info.kernels = kernel_isa_name(kernel_isa());
  info.blas = blas_info();
  return info;
}

}  // namespace mt
