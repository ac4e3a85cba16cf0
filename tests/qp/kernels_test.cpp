// The solver's register-blocked stage kernels (src/qp/ipm_kernels.hpp) against Eigen's products,
// on the sizes the cores use and on others that exercise the block edges (a last column block
// narrower than the others, an odd inner dimension), with ill-conditioned symmetric operands.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"
#include "ipm_lanes.hpp"
#include "random_problem.hpp"
#include "slung/io/qp_problem_json.hpp"

#include <Eigen/Core>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace slung::qp::detail {
namespace {

template <int R, int C>
Eigen::Matrix<double, R, C> randn(std::mt19937& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix<double, R, C> m;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) m(i, j) = n01(rng);
  return m;
}

/// Symmetric positive definite with condition number 10^decades (P of a Riccati recursion whose
/// bound rows are active spans many decades).
template <int M>
Eigen::Matrix<double, M, M> illConditioned(std::mt19937& rng, double decades) {
  const Eigen::Matrix<double, M, M> Qm = randn<M, M>(rng).householderQr().householderQ();
  Eigen::Matrix<double, M, 1> d;
  for (int i = 0; i < M; ++i) d[i] = std::pow(10.0, decades * i / (M - 1));
  return Qm * d.asDiagonal() * Qm.transpose();
}

/// Relative error ‖x − ref‖∞ / (‖|a|·|b|‖∞): the bound of a product's round-off (a cancelling
/// product may be far smaller than its terms).
template <class X, class Y>
double relErr(const X& x, const Y& ref, double scale) {
  return (x - ref).template lpNorm<Eigen::Infinity>() / scale;
}

/// The kernels under test: the portable ones (the build's packets) or the AVX2 ones.
struct PortableKernels {
  template <int M, int K, int N>
  static void gemm(const double* a, const double* b, double* c) {
    detail::gemm<M, K, N>(a, b, c);
  }
  template <int M, int K, int N>
  static void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
    detail::gemmAdd<M, K, N>(a, b, c0, c);
  }
  template <int M, int K, bool Init>
  static void gemv(const double* m, const double* x, const double* y0, double* y) {
    detail::gemv<M, K, Init>(m, x, y0, y);
  }
  template <int K, int M, bool Init>
  static void gemvT(const double* m, const double* x, const double* y0, double* y) {
    detail::gemvT<K, M, Init>(m, x, y0, y);
  }
  template <int M, int K, int KG>
  static void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                              double* c) {
    detail::symmLowerUpdate<M, K, KG>(a, b, g, c0, c);
  }
  template <int M>
  static void transposeSquare(const double* a, double* at) {
    detail::transposeSquare<M>(a, at);
  }
};
#ifdef SLUNG_QP_AVX2_KERNELS
struct Avx2Kernels {
  template <int M, int K, int N>
  static void gemm(const double* a, const double* b, double* c) {
    avx2::gemm<M, K, N>(a, b, c);
  }
  template <int M, int K, int N>
  static void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
    avx2::gemmAdd<M, K, N>(a, b, c0, c);
  }
  template <int M, int K, bool Init>
  static void gemv(const double* m, const double* x, const double* y0, double* y) {
    avx2::gemv<M, K, Init>(m, x, y0, y);
  }
  template <int K, int M, bool Init>
  static void gemvT(const double* m, const double* x, const double* y0, double* y) {
    avx2::gemvT<K, M, Init>(m, x, y0, y);
  }
  template <int M, int K, int KG>
  static void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                              double* c) {
    avx2::symmLowerUpdate<M, K, KG>(a, b, g, c0, c);
  }
  template <int M>
  static void transposeSquare(const double* a, double* at) { avx2::transposeSquare<M>(a, at); }
};
#endif

template <class Kn, int M, int K, int N>
void checkGemm(unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Matrix<double, M, K> a = randn<M, K>(rng);
  const Eigen::Matrix<double, K, N> b = randn<K, N>(rng);
  const Eigen::Matrix<double, M, N> c0 = randn<M, N>(rng);
  const double scale = (a.cwiseAbs() * b.cwiseAbs()).template lpNorm<Eigen::Infinity>();
  Eigen::Matrix<double, M, N> c;
  Kn::template gemm<M, K, N>(a.data(), b.data(), c.data());
  EXPECT_LT(relErr(c, (a * b).eval(), scale), 1e-14) << M << "×" << K << "×" << N;
  Kn::template gemmAdd<M, K, N>(a.data(), b.data(), c0.data(), c.data());
  EXPECT_LT(relErr(c, (c0 + a * b).eval(), scale + 1.0), 1e-14) << M << "×" << K << "×" << N;
  c = c0;  // in place: c0 = c
  Kn::template gemmAdd<M, K, N>(a.data(), b.data(), c.data(), c.data());
  EXPECT_LT(relErr(c, (c0 + a * b).eval(), scale + 1.0), 1e-14) << M << "×" << K << "×" << N;
}

/// The step length by the plain rule, one component after the other (boundaryStep's definition).
double boundaryStepOneByOne(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, int n,
                            double amax) {
  for (int i = 0; i < n; ++i)
    if (dv[i] < 0.0 && v[i] + amax * dv[i] < 0.0) amax = -v[i] / dv[i];
  return amax;
}

TEST(Kernels, BoundaryStepEqualsTheOneByOneRule) {
  // Groups of four tested at once must give exactly the sequential answer: lengths that are no
  // multiple of four, no blocking component, one, several in one group (in either order) and
  // components that block only at the initial amax, with open sides (v = dv = 0) between.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int blocked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + static_cast<int>(u01(rng) * 23);
    Eigen::VectorXd v(n), dv(n);
    const double pblock = u01(rng) < 0.2 ? 0.0 : u01(rng);
    for (int i = 0; i < n; ++i) {
      v[i] = std::pow(10.0, -8.0 + 10.0 * u01(rng));
      dv[i] = (u01(rng) - 0.5) * v[i] * (u01(rng) < pblock ? 1e3 : 1.0);
      if (u01(rng) < 0.1) v[i] = dv[i] = 0.0;
    }
    const double amax = u01(rng) < 0.5 ? 1.0 : 1e3;
    const double ref = boundaryStepOneByOne(v, dv, n, amax);
    EXPECT_EQ(boundaryStep(v, dv, n, amax), ref) << "trial " << trial << ", n = " << n;
    blocked += ref < amax;
  }
  EXPECT_GT(blocked, 500);  // the blocking path was taken, often
}

TEST(Kernels, RowPairsInLanesEqualTheRowsOneByOne) {
  // The bound rows' loops take two rows at a time in SIMD lanes (forLanePairs) and an odd last
  // one alone: every element must come out as the double code gives it, the tighter-side
  // selection included (ties, NaN, ±0, ∞), for even and odd lengths.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double specials[] = {0.0, -0.0, kInf, -kInf, std::nan(""), 1e-300, 1e300};
  for (int n = 0; n <= 9; ++n) {
    std::vector<double> a(n), b(n), c(n), d(n), out(n, 7.0), ref(n, 7.0);
    std::vector<double*> at(n);
    for (int i = 0; i < n; ++i) {
      const auto pick = [&] { return u01(rng) < 0.3 ? specials[static_cast<int>(u01(rng) * 7)]
                                                    : (u01(rng) - 0.5) * 10.0; };
      a[i] = pick();
      b[i] = pick();
      c[i] = u01(rng) < 0.2 ? d[i] = pick() : pick();  // some ties c == d
      if (u01(rng) >= 0.2) d[i] = pick();
      at[i] = &b[n - 1 - i];
    }
    const auto f = [&](auto z, int i) {
      using T = decltype(z);
      const T x = loadLanes<T>(a.data() + i), y = gatherLanes<T>(at.data() + i);
      const T one(1.0);
      const T p = -(x * y + one) / (x - y);
      storeLanes(out.data() + i, selectGe(loadLanes<T>(c.data() + i), loadLanes<T>(d.data() + i),
                                          p, x + y));
    };
    forLanePairs(n, f);
    for (int i = 0; i < n; ++i) {
      const double x = a[i], y = *at[i];
      ref[i] = c[i] >= d[i] ? -(x * y + 1.0) / (x - y) : x + y;
    }
    for (int i = 0; i < n; ++i) {
      if (std::isnan(ref[i])) {
        EXPECT_TRUE(std::isnan(out[i])) << "n = " << n << ", i = " << i;
        continue;
      }
      EXPECT_EQ(out[i], ref[i]) << "n = " << n << ", i = " << i;
      EXPECT_EQ(std::signbit(out[i]), std::signbit(ref[i])) << "n = " << n << ", i = " << i;
    }
  }
}

TEST(Kernels, GemmEqualsEigenProduct) {
  checkGemm<PortableKernels, 12, 12, 12>(1);  // P·A
  checkGemm<PortableKernels, 12, 12, 3>(2);   // P·B, Aᵀ(PB)
  checkGemm<PortableKernels, 12, 3, 12>(3);   // B·K
  checkGemm<PortableKernels, 8, 5, 7>(4);     // odd inner size, last block narrower
  checkGemm<PortableKernels, 16, 9, 1>(5);
  checkGemm<PortableKernels, 4, 2, 13>(6);
  checkGemm<PortableKernels, 2, 7, 3>(7);
}

template <class Kn, int M, int K>
void checkGemv(unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Matrix<double, M, K> m = randn<M, K>(rng);
  const Eigen::Matrix<double, K, 1> x = randn<K, 1>(rng);
  const Eigen::Matrix<double, M, 1> y0 = randn<M, 1>(rng);
  const double scale = (m.cwiseAbs() * x.cwiseAbs()).template lpNorm<Eigen::Infinity>();
  Eigen::Matrix<double, M, 1> y;
  Kn::template gemv<M, K, false>(m.data(), x.data(), nullptr, y.data());
  EXPECT_LT(relErr(y, (m * x).eval(), scale), 1e-14) << M << "×" << K;
  y = y0;  // in place, as the solve's p_k = gx + Aᵀw, then += Kᵀrb
  Kn::template gemv<M, K, true>(m.data(), x.data(), y.data(), y.data());
  EXPECT_LT(relErr(y, (y0 + m * x).eval(), scale + 1.0), 1e-14) << M << "×" << K;
}

template <class Kn, int K, int M>
void checkGemvT(unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Matrix<double, K, M> m = randn<K, M>(rng);
  const Eigen::Matrix<double, K, 1> x = randn<K, 1>(rng);
  const Eigen::Matrix<double, M, 1> y0 = randn<M, 1>(rng);
  const double scale = (m.cwiseAbs().transpose() * x.cwiseAbs()).template lpNorm<Eigen::Infinity>();
  Eigen::Matrix<double, M, 1> y;
  Kn::template gemvT<K, M, false>(m.data(), x.data(), nullptr, y.data());
  EXPECT_LT(relErr(y, (m.transpose() * x).eval(), scale), 1e-14) << K << "×" << M;
  y = y0;
  Kn::template gemvT<K, M, true>(m.data(), x.data(), y.data(), y.data());
  EXPECT_LT(relErr(y, (y0 + m.transpose() * x).eval(), scale + 1.0), 1e-14) << K << "×" << M;
}

TEST(Kernels, TransposedGemvEqualsEigenProduct) {
  checkGemvT<PortableKernels, 12, 12>(16);  // Aᵀπ
  checkGemvT<PortableKernels, 12, 3>(17);   // Bᵀw, Kᵀ… with outputs left over after the packet groups
  checkGemvT<PortableKernels, 8, 5>(18);
  checkGemvT<PortableKernels, 16, 1>(19);
  checkGemvT<PortableKernels, 2, 7>(20);
}

TEST(Kernels, GemvEqualsEigenProduct) {
  checkGemv<PortableKernels, 12, 12>(11);
  checkGemv<PortableKernels, 12, 3>(12);  // even and odd inner sizes: the odd one's last column goes alone
  checkGemv<PortableKernels, 12, 1>(13);
  checkGemv<PortableKernels, 8, 5>(14);
  checkGemv<PortableKernels, 2, 2>(15);
}

template <class Kn, int M, int K, int KG>
void checkSymmLower(unsigned seed, double decades) {
  // The Riccati update P = Q̄ + Aᵀ(PA) − LsᵀLs with an ill-conditioned P: the lower triangle of
  // the kernel's result against Eigen's (upper triangle not written by contract).
  std::mt19937 rng(seed);
  const Eigen::Matrix<double, M, M> P = illConditioned<M>(rng, decades);
  const Eigen::Matrix<double, M, M> Q = illConditioned<M>(rng, 2.0);
  const Eigen::Matrix<double, K, M> A = randn<K, M>(rng);
  const Eigen::Matrix<double, M, KG> g = randn<M, KG>(rng);
  const Eigen::Matrix<double, K, M> PA = P.topLeftCorner(K, K) * A;  // K = M here
  const Eigen::Matrix<double, M, K> At = A.transpose();
  Eigen::Matrix<double, M, M> c = Eigen::Matrix<double, M, M>::Constant(1e300);
  Kn::template symmLowerUpdate<M, K, KG>(At.data(), PA.data(), g.data(), Q.data(), c.data());
  const Eigen::Matrix<double, M, M> ref = Q + At * PA - g * g.transpose();
  const double scale =
      (Q.cwiseAbs() + At.cwiseAbs() * PA.cwiseAbs() + g.cwiseAbs() * g.cwiseAbs().transpose())
          .template lpNorm<Eigen::Infinity>();
  for (int j = 0; j < M; ++j)
    for (int i = j; i < M; ++i)
      EXPECT_LT(std::abs(c(i, j) - ref(i, j)) / scale, 1e-14) << i << "," << j;
}

TEST(Kernels, SymmetricLowerUpdateEqualsEigen) {
  checkSymmLower<PortableKernels, 12, 12, 3>(21, 1.0);
  checkSymmLower<PortableKernels, 12, 12, 3>(22, 12.0);  // cond(P) = 1e12
  checkSymmLower<PortableKernels, 8, 8, 1>(23, 8.0);
  checkSymmLower<PortableKernels, 16, 16, 5>(24, 10.0);
  checkSymmLower<PortableKernels, 6, 6, 2>(25, 3.0);
}

template <class Kn, int M>
void checkTranspose(unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Matrix<double, M, M> a = randn<M, M>(rng);
  Eigen::Matrix<double, M, M> at;
  Kn::template transposeSquare<M>(a.data(), at.data());
  EXPECT_EQ(at, a.transpose()) << M;
}

TEST(Kernels, TransposeIsExact) {
  checkTranspose<PortableKernels, 12>(31);
  checkTranspose<PortableKernels, 8>(32);
  checkTranspose<PortableKernels, 2>(33);
}

TEST(Kernels, Avx2KernelsEqualEigenProducts) {
  // The same kernels on AVX2 with fused multiply-adds (taken at run time by the 12×3 core where
  // the CPU has them), on the core's sizes and on block edges.
#ifdef SLUNG_QP_AVX2_KERNELS
  if (!avx2Available()) GTEST_SKIP() << "this CPU has no AVX2 and FMA";
  checkGemm<Avx2Kernels, 12, 12, 12>(41);
  checkGemm<Avx2Kernels, 12, 12, 3>(42);
  checkGemm<Avx2Kernels, 12, 5, 7>(43);
  checkGemv<Avx2Kernels, 12, 12>(44);
  checkGemv<Avx2Kernels, 12, 3>(45);
  checkGemv<Avx2Kernels, 12, 5>(46);
  checkGemvT<Avx2Kernels, 12, 12>(47);
  checkGemvT<Avx2Kernels, 12, 3>(48);
  checkGemvT<Avx2Kernels, 12, 5>(49);
  checkSymmLower<Avx2Kernels, 12, 12, 3>(50, 1.0);
  checkSymmLower<Avx2Kernels, 12, 12, 3>(51, 12.0);
  checkSymmLower<Avx2Kernels, 12, 7, 2>(52, 4.0);
  checkTranspose<Avx2Kernels, 12>(53);
#else
  GTEST_SKIP() << "no AVX2 kernels in this build (not x86-64)";
#endif
}

TEST(Kernels, KernelChoiceFollowsTheCpu) {
  // kernelIsa() takes AVX2 exactly where it runs, and never where it does not.
  const Isa before = kernelIsa();
  EXPECT_EQ(before, avx2Available() ? Isa::Avx2Fma : Isa::Portable);
  EXPECT_EQ(setKernelIsa(Isa::Portable), before);
  EXPECT_EQ(kernelIsa(), Isa::Portable);
  setKernelIsa(Isa::Avx2Fma);
  EXPECT_EQ(kernelIsa(), avx2Available() ? Isa::Avx2Fma : Isa::Portable);
  setKernelIsa(before);
}

TEST(Kernels, BlockedStagesAreTheFixedSizesWithWholePackets) {
  // The 12×3 coupled core takes the blocked path; the 5×1 and 2×1 chains and the dynamic
  // fallback keep the general one.
  EXPECT_TRUE((kBlockedStage<12, 3>));
  EXPECT_FALSE((kBlockedStage<5, 1>));
  EXPECT_FALSE((kBlockedStage<2, 1>));
  EXPECT_FALSE((kBlockedStage<Eigen::Dynamic, Eigen::Dynamic>));
}

/// The full problem solved cold by one core type: status, iterations, objective and solution.
template <int NX, int NU>
std::pair<SolveInfo, OcpQpSolution> solveWith(const OcpQp& qp, const OcpQpSettings& set) {
  Core<NX, NU> core(qp.dims);
  OcpQpSolution sol(qp.dims);
  SolveInfo info;
  if (core.load(qp, true) == Load::Ok) info = core.iterate(qp, sol, false, set);
  return {info, sol};
}

/// qp with stage k's state costs scaled by 10^(lo … hi) along the state: P spans as many decades.
void scaleStateCosts(OcpQp& qp, double lo, double hi) {
  const int nx = qp.dims.nx;
  Eigen::VectorXd d(nx);
  for (int i = 0; i < nx; ++i) d[i] = std::pow(10.0, lo + (hi - lo) * i / (nx - 1));
  for (auto& st : qp.stage) {
    st.Q = d.asDiagonal() * st.Q * d.asDiagonal();
    st.q = d.asDiagonal() * st.q;
    st.S = st.S * d.asDiagonal();
  }
}

TEST(Kernels, BlockedStagesEqualTheGeneralPath) {
  // The 12×3 core (blocked factorisation and solve) and the dynamic-size core (the general
  // recursion with A + BK) solve the same problems to the same optimum. Without bounds the
  // gain K0 is the LQR gain of the data alone and must agree too, also when the state costs
  // span 8 or 10 decades (an ill-conditioned P); with active bounds it depends on lam/t of the
  // last iterate, which round-off moves, so only the solution is compared there. (Bounded
  // problems with badly scaled costs at tol_comp = 1e-13 can end in StepFailure on either path,
  // depending on round-off alone: not a comparison of the two.)
  // Both kernel sets of the 12×3 core (the portable and, where the CPU has it, AVX2).
  OcpQpSettings set;
  set.tol_comp = 1e-13;
  const Isa before = kernelIsa();
  struct Case {
    test::Bounds bounds;
    unsigned seed;
    double decades;
  };
  const Case cases[] = {{test::Bounds::None, 3, 0.0},  {test::Bounds::None, 4, 8.0},
                        {test::Bounds::Mixed, 3, 0.0}, {test::Bounds::Mixed, 4, 0.0},
                        {test::Bounds::Hard, 6, 0.0},  {test::Bounds::None, 5, 10.0}};
  for (const Isa isa : {Isa::Portable, Isa::Avx2Fma}) {
    for (const Case& c : cases) {
      OcpQp qp = test::randomProblem(20, 12, 3, c.bounds, c.seed);
      if (c.decades > 0) scaleStateCosts(qp, -c.decades / 2, c.decades / 2);
      setKernelIsa(isa);
      const auto [fi, fs] = solveWith<12, 3>(qp, set);
      setKernelIsa(before);
      const auto [gi, gs] = solveWith<Eigen::Dynamic, Eigen::Dynamic>(qp, set);
      const std::string what = "isa " + std::to_string(static_cast<int>(isa)) +
                               " seed " + std::to_string(c.seed) + " decades " +
                               std::to_string(c.decades);
      ASSERT_EQ(fi.status, SolveStatus::Solved) << what;
      ASSERT_EQ(gi.status, SolveStatus::Solved) << what;
      EXPECT_NEAR(fi.objective, gi.objective, 1e-9 * std::abs(gi.objective)) << what;
      for (int k = 0; k < qp.dims.N; ++k) {
        EXPECT_LT((fs.u[k] - gs.u[k]).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + gs.u[k].norm()))
            << what << " k " << k;
        EXPECT_LT((fs.x[k + 1] - gs.x[k + 1]).lpNorm<Eigen::Infinity>(),
                  1e-6 * (1.0 + gs.x[k + 1].norm()))
            << what << " k " << k;
      }
      if (c.bounds == test::Bounds::None) {
        EXPECT_LT((fs.K0 - gs.K0).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + gs.K0.norm())) << what;
      }
    }
  }
}

TEST(Kernels, Avx2CoupledPathReachesThePortableOptimum) {
  // The shipped N = 100 problem on the coupled path with the AVX2 kernels and with the portable
  // ones, cold and over receding warm steps: the same optimum to round-off (a fused multiply-add
  // rounds once where the portable kernels round twice).
  if (!avx2Available()) GTEST_SKIP() << "this CPU has no AVX2 and FMA";
  OcpQp qp = io::loadQpProblem(std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json");
  OcpQpSettings set;
  set.decompose = false;
  const Isa before = kernelIsa();
  setKernelIsa(Isa::Portable);
  OcpQpSolver portable(qp.dims, set);
  setKernelIsa(Isa::Avx2Fma);
  OcpQpSolver fast(qp.dims, set);
  setKernelIsa(before);
  portable.prepare(qp);
  fast.prepare(qp);
  OcpQpSolution ps(qp.dims), fs(qp.dims);
  SolveInfo pi = portable.solve(qp, ps), fi = fast.solve(qp, fs);
  for (int step = 0; step <= 20; ++step) {
    ASSERT_EQ(pi.status, SolveStatus::Solved) << step;
    ASSERT_EQ(fi.status, SolveStatus::Solved) << step;
    EXPECT_NEAR(fi.objective, pi.objective, 1e-10 * std::abs(pi.objective)) << step;
    for (int k = 0; k < qp.dims.N; ++k)
      EXPECT_LT((fs.u[k] - ps.u[k]).lpNorm<Eigen::Infinity>(), 1e-7) << step << " u_" << k;
    for (int k = 0; k <= qp.dims.N; ++k)
      EXPECT_LT((fs.x[k] - ps.x[k]).lpNorm<Eigen::Infinity>(), 1e-7) << step << " x_" << k;
    EXPECT_LT((fs.K0 - ps.K0).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + ps.K0.norm())) << step;
    // The next tick of a receding horizon on the nominal model, both from the portable plan.
    const Eigen::VectorXd x1 = ps.x[1];
    qp.x0 = x1;
    shiftSolution(ps);
    shiftSolution(fs);
    pi = portable.solveWarm(qp, ps, DataChange::VectorsOnly);
    fi = fast.solveWarm(qp, fs, DataChange::VectorsOnly);
  }
}

}  // namespace
}  // namespace slung::qp::detail
