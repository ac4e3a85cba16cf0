// Google Benchmark of the OCP-QP solver on the shipped UAV + payload problem (data/qp):
// cold solve for N = 25..250, one interior-point iteration (load + init + one factorisation and
// two Riccati solves: the per-iteration kernel cost), a warm-started receding-horizon step, the
// generic dynamic-size kernels on the same problem (nx = 12 padded to 13 with a decoupled
// state), and the data check. Second argument of the solves: 1 = independent sub-problems solved
// apart (OcpQpSettings::decompose, default), 0 = the coupled problem. Reports median/min/max
// via --benchmark_repetitions.
#include "slung/io/qp_problem_json.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <string>

namespace {

using namespace slung::qp;

const std::string kProblem = std::string(SLUNG_SOURCE_DIR) + "/data/qp/uav_payload_N100.json";

const OcpQp& problem(int N) {
  static std::map<int, OcpQp> cache;
  auto it = cache.find(N);
  if (it == cache.end()) it = cache.emplace(N, slung::io::loadQpProblem(kProblem, N)).first;
  return it->second;
}

OcpQpSettings settingsFor(const benchmark::State& st) {
  OcpQpSettings set;
  set.decompose = st.range(1) != 0;
  return set;
}

void BM_ColdSolve(benchmark::State& st) {
  const OcpQp& qp = problem(static_cast<int>(st.range(0)));
  OcpQpSolver solver(qp.dims, settingsFor(st));
  OcpQpSolution sol(qp.dims);
  solver.prepare(qp);
  SolveInfo info;
  for (auto _ : st) {
    info = solver.solve(qp, sol);
    benchmark::DoNotOptimize(sol.u[0].data());
  }
  st.counters["iterations"] = info.iterations;
  st.counters["solved"] = info.status == SolveStatus::Solved;
}
BENCHMARK(BM_ColdSolve)
    ->ArgsProduct({{25, 50, 100, 250}, {1, 0}})
    ->Unit(benchmark::kMicrosecond);

void BM_OneIteration(benchmark::State& st) {
  const OcpQp& qp = problem(static_cast<int>(st.range(0)));
  OcpQpSettings set = settingsFor(st);
  set.max_iterations = 1;
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  solver.prepare(qp);
  for (auto _ : st) {
    solver.solve(qp, sol);
    benchmark::DoNotOptimize(sol.u[0].data());
  }
}
BENCHMARK(BM_OneIteration)->ArgsProduct({{100, 250}, {1, 0}})->Unit(benchmark::kMicrosecond);

void BM_RecedingStep(benchmark::State& st) {
  OcpQp qp = problem(100);
  OcpQpSolver solver(qp.dims, settingsFor(st));
  OcpQpSolution sol(qp.dims);
  solver.prepare(qp);
  solver.solve(qp, sol);
  double iters = 0;
  std::int64_t n = 0;
  for (auto _ : st) {
    st.PauseTiming();
    qp.x0 = qp.stage[0].A * qp.x0 + qp.stage[0].B * sol.u[0];
    shiftSolution(sol);
    st.ResumeTiming();
    iters += solver.solveWarm(qp, sol, DataChange::VectorsOnly).iterations;  // only x0 moved
    ++n;
  }
  st.counters["iterations"] = n ? iters / static_cast<double>(n) : 0.0;
}
BENCHMARK(BM_RecedingStep)->Args({100, 1})->Args({100, 0})->Unit(benchmark::kMicrosecond);

void BM_ColdSolveDynamicKernels(benchmark::State& st) {
  // Same problem with one extra decoupled, uncosted state: nx = 13 takes the dynamic-size path.
  const OcpQp& base = problem(100);
  OcpQpDims d = base.dims;
  d.nx = 13;
  OcpQp qp(d);
  qp.x0 = Eigen::VectorXd::Zero(13);
  qp.x0.head(12) = base.x0;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = base.stage[k];
    auto& t = qp.stage[k];
    t.Q.topLeftCorner(12, 12) = s.Q;
    t.q.head(12) = s.q;
    t.R = s.R;
    t.r = s.r;
    t.S.leftCols(12) = s.S;
    if (k < d.N) {
      t.A.topLeftCorner(12, 12) = s.A;
      t.A(12, 12) = 0.5;
      t.B.topRows(12) = s.B;
      t.b.head(12) = s.b;
    }
    t.bu = s.bu;
    t.sx = s.sx;
  }
  qp.constant = base.constant;
  OcpQpSettings set;
  set.decompose = false;  // the coupled 13×3 problem (split, the 13th state joins a chain)
  OcpQpSolver solver(qp.dims, set);
  OcpQpSolution sol(qp.dims);
  SolveInfo info;
  for (auto _ : st) {
    info = solver.solve(qp, sol);
    benchmark::DoNotOptimize(sol.u[0].data());
  }
  st.counters["iterations"] = info.iterations;
}
BENCHMARK(BM_ColdSolveDynamicKernels)->Unit(benchmark::kMicrosecond);

void BM_CheckData(benchmark::State& st) {
  const OcpQp& qp = problem(100);
  for (auto _ : st) benchmark::DoNotOptimize(checkData(qp).ok());
}
BENCHMARK(BM_CheckData)->Unit(benchmark::kMicrosecond);

void BM_Setup(benchmark::State& st) {
  const OcpQp& qp = problem(100);
  for (auto _ : st) {
    OcpQpSolver solver(qp.dims);
    benchmark::DoNotOptimize(&solver);
  }
}
BENCHMARK(BM_Setup)->Unit(benchmark::kMicrosecond);

}  // namespace
