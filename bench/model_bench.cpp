// Model benchmarks: evaluation, RK4 step, exact linearisation, and re-discretisation for a new T
// (Euler and ZOH), the per-tick costs of the filter and the QP problem builders.
// Each case reports median, min and max over 20 repetitions.
#include "slung/model/discretization.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace {

using namespace slung::model;

State swinging() {
  State x = State::Zero();
  x << 0.1, -0.2, 1.0, 0.2, -0.3, 0.5, 0.1, 0.0, 0.4, -0.6, 0.05, -0.02;
  return x;
}

void stats(benchmark::internal::Benchmark* b) {
  b->Repetitions(20)->ReportAggregatesOnly(true)
      ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
      ->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
}

void BM_Derivative(benchmark::State& st) {
  const Dynamics model(VehicleParams{});
  const State x = swinging();
  const Input u = hoverInput(model.params());
  State xdot;
  for (auto _ : st) {
    benchmark::DoNotOptimize(model.derivative(x, u, xdot));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Derivative)->Apply(stats);

void BM_Rk4Step(benchmark::State& st) {
  const Dynamics model(VehicleParams{});
  State x = swinging();
  const Input u = hoverInput(model.params());
  for (auto _ : st) {
    benchmark::DoNotOptimize(model.step(x, u, 1e-3));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Rk4Step)->Apply(stats);

void BM_Linearize(benchmark::State& st) {
  const Dynamics model(VehicleParams{});
  const State x = swinging();
  const Input u = hoverInput(model.params());
  LinearModel lin;
  for (auto _ : st) {
    benchmark::DoNotOptimize(linearize(model, x, u, lin));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Linearize)->Apply(stats);

// One re-discretisation per call, T swept over the thesis's range 20–150 ms.
void BM_Discretize(benchmark::State& st) {
  ModelDiscretizer disc(hoverLinearization(VehicleParams{}), static_cast<Discretization>(st.range(0)));
  DiscreteModel d;
  double T = 0.02;
  for (auto _ : st) {
    disc.discretize(T, d);
    benchmark::DoNotOptimize(d.A.data());
    benchmark::ClobberMemory();
    T = T >= 0.15 ? 0.02 : T + 0.001;
  }
  st.SetLabel(std::string(toString(disc.method())));
}
BENCHMARK(BM_Discretize)->Arg(static_cast<int>(Discretization::Euler))
    ->Arg(static_cast<int>(Discretization::ZeroOrderHold))->Apply(stats);

}  // namespace
