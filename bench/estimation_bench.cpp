// Swing estimator timings: one predict + attitude update (the 100 Hz tick), the same with a
// position fix (the 10 Hz tick), and predict alone with a new step every call (no reuse of the
// discretisation: jittered ticks) vs a repeated step; the 100 Hz tick with and without the
// accelerometer and the kick detector (accel:0/1, kicks:0/1). Google Benchmark prints per-call time;
// --benchmark_repetitions=N gives median/min/max over N runs.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/helpers.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace slung;

estimation::SwingEstimator readyFilter(bool detect_kicks = true) {
  estimation::EstimatorSettings settings;
  settings.detect_kicks = detect_kicks;
  estimation::SwingEstimator kf{model::VehicleParams{}, settings};
  kf.updatePosition(0.0, Eigen::Vector3d(0, 0, 1));
  kf.updateAttitude(0.0, 0.0, 0.0, 0.0);
  return kf;
}

// The 100 Hz tick: attitude (and, with accel:1, the accelerometer's specific force) every tick.
void BM_PredictAttitudeUpdate(benchmark::State& state) {
  auto kf = readyFilter(state.range(0) != 0);
  const bool accel = state.range(1) != 0;
  const model::Input u = model::hoverInput(kf.params());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    kf.updateAttitude(t, 0.001, -0.001, 0.0);
    if (accel) kf.updateSpecificForce(t, Eigen::Vector3d(0.01, -0.01, 9.81), 0.001, -0.001, 0.0);
    kf.predict(t, u);
    benchmark::DoNotOptimize(kf.augmentedState().data());
  }
}
BENCHMARK(BM_PredictAttitudeUpdate)->ArgNames({"kicks", "accel"})->ArgsProduct({{1, 0}, {0, 1}});

void BM_PredictAttitudePositionUpdate(benchmark::State& state) {
  auto kf = readyFilter();
  const model::Input u = model::hoverInput(kf.params());
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    kf.updateAttitude(t, 0.001, -0.001, 0.0);
    kf.updatePosition(t, Eigen::Vector3d(0.001, 0, 1));
    kf.predict(t, u);
    benchmark::DoNotOptimize(kf.augmentedState().data());
  }
}
BENCHMARK(BM_PredictAttitudePositionUpdate);

void BM_PredictNewStepEveryCall(benchmark::State& state) {
  auto kf = readyFilter();
  const model::Input u = model::hoverInput(kf.params());
  double t = 0.0;
  int k = 0;
  for (auto _ : state) {
    t += 0.009 + 1e-4 * (k++ % 20);  // jitter: the step changes every call → ZOH recomputed
    kf.predict(t, u);
    benchmark::DoNotOptimize(kf.augmentedState().data());
  }
}
BENCHMARK(BM_PredictNewStepEveryCall);

void BM_PredictNewStepEveryCallAttitudeUpdate(benchmark::State& state) {
  auto kf = readyFilter();
  const model::Input u = model::hoverInput(kf.params());
  double t = 0.0;
  int k = 0;
  for (auto _ : state) {
    t += 0.009 + 1e-4 * (k++ % 20);
    kf.updateAttitude(t, 0.001, -0.001, 0.0);
    kf.predict(t, u);
    benchmark::DoNotOptimize(kf.augmentedState().data());
  }
}
BENCHMARK(BM_PredictNewStepEveryCallAttitudeUpdate);

void BM_Setup(benchmark::State& state) {
  for (auto _ : state) {
    estimation::SwingEstimator kf{model::VehicleParams{}};
    benchmark::DoNotOptimize(&kf);
  }
}
BENCHMARK(BM_Setup);

}  // namespace
