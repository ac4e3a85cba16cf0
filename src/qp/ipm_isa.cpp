// The choice of the stage kernels' instruction set at run time (ipm_kernels_avx2.hpp). Compiled
// with the build's own flags: the CPU is asked before any AVX2 instruction runs.
#include "ipm_kernels_avx2.hpp"

#include <atomic>

namespace slung::qp::detail {

bool avx2Available() noexcept {
#if defined(SLUNG_QP_AVX2_KERNELS)
  // GCC's and Clang's CPU model also checks that the OS saves the YMM registers (XGETBV).
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
#else
  return false;
#endif
}

namespace {
std::atomic<Isa>& choice() noexcept {
  static std::atomic<Isa> c{avx2Available() ? Isa::Avx2Fma : Isa::Portable};
  return c;
}
}  // namespace

Isa kernelIsa() noexcept { return choice().load(std::memory_order_relaxed); }

Isa setKernelIsa(Isa isa) noexcept {
  if (isa == Isa::Avx2Fma && !avx2Available()) isa = Isa::Portable;
  return choice().exchange(isa, std::memory_order_relaxed);
}

}  // namespace slung::qp::detail
