#include "minimax_track/linalg/isa.hpp"

#include <cstdlib>
#include <cstring>

namespace mt {

namespace {

// The environment variable that forces the baseline kernels (isa.hpp).
constexpr const char* kIsaVariable = "MINIMAX_TRACK_ISA";

KernelIsa choose_isa() {
  const char* forced = std::getenv(kIsaVariable);
  if (forced && std::strcmp(forced, "baseline") == 0) return KernelIsa::kBaseline;
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return KernelIsa::kAvx2Fma;
#endif
  return KernelIsa::kBaseline;
}

}  // namespace

KernelIsa kernel_isa() {
  static const KernelIsa chosen = choose_isa();  // thread-safe, once
  return chosen;
}

const char* kernel_isa_name(KernelIsa isa) {
  return isa == KernelIsa::kAvx2Fma ? "avx2+fma" : "baseline";
}

}  // namespace mt
