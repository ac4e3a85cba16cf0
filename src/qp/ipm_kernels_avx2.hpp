#pragma once
// Private: the stage kernels of 12-row operands (the coupled 12×3 core) compiled for AVX2 with
// fused multiply-adds (ipm_kernels_avx2.cpp, the only file built with -mavx2 -mfma), and the
// choice at run time between them and the portable ones (ipm_isa.cpp). The portable build's
// packets are SSE2's two doubles; on a CPU with AVX2 and FMA the same kernels take four doubles
// a packet and one instruction per multiply-add, and the binary still runs on any x86-64.
// Their results differ from the portable kernels' by round-off (a fused multiply-add rounds once).

namespace slung::qp::detail {

/// The instruction set of the stage kernels a core takes.
enum class Isa : unsigned char { Portable, Avx2Fma };

/// Whether this build has the AVX2 kernels and this CPU (and its OS) runs AVX2 and FMA.
bool avx2Available() noexcept;
/// The kernels a core constructed now takes: Avx2Fma where avx2Available(), else Portable.
Isa kernelIsa() noexcept;
/// Makes kernelIsa() return isa from now on (Avx2Fma only where avx2Available(); tests compare
/// the two); returns the previous choice.
Isa setKernelIsa(Isa isa) noexcept;

namespace avx2 {
#if (defined(__x86_64__) || defined(_M_X64)) && defined(__GNUC__)
#define SLUNG_QP_AVX2_KERNELS 1
/// The operand heights whose kernels ipm_kernels_avx2.cpp instantiates.
template <int M>
inline constexpr bool kCompiled = M == 12;
#else
template <int M>
inline constexpr bool kCompiled = false;
#endif

// simd::'s kernels on AVX2 (ipm_kernels_simd.hpp documents each); only the sizes the 12×3 core
// and the tests use are instantiated. Call only where avx2Available().
template <int M, int K, int N>
void gemm(const double* a, const double* b, double* c);
template <int M, int K, int N>
void gemmAdd(const double* a, const double* b, const double* c0, double* c);
template <int M, int K, int KG>
void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                     double* c);
template <int K, int M, bool Init>
void gemvT(const double* m, const double* x, const double* y0, double* y);
template <int M>
void transposeSquare(const double* a, double* at);
template <int M, int K, bool Init>
void gemv(const double* m, const double* x, const double* y0, double* y);
}  // namespace avx2

}  // namespace slung::qp::detail
