// The instruction set of the core's own hand-written kernels (the simulator's packed
// products, the small dense products and solves of linalg/small_kernels.hpp), chosen once per
// process.
//
// The core is compiled for baseline x86-64 so that one binary runs on every x86-64 CPU; the
// kernels that matter most at small sizes are compiled a second time for AVX2 + FMA (GCC and
// Clang target attributes) and used when the CPU has both. MINIMAX_TRACK_ISA=baseline in the
// environment, read at the first use (any other value: the CPU decides), forces the baseline
// kernels, for debugging and to compare the variants: their results agree to rounding (FMA
// rounds once per multiply-add).
#pragma once

namespace mt {

enum class KernelIsa { kBaseline, kAvx2Fma };

/// The kernels' instruction set: kAvx2Fma when the CPU supports AVX2 and FMA and the
/// environment does not ask for the baseline; never changes after the first call.
KernelIsa kernel_isa();

/// "avx2+fma" or "baseline".
const char* kernel_isa_name(KernelIsa isa);

}  // namespace mt
