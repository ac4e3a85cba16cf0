// MPC stack timings (thesis 5.3.2: the tick must fit its 10 ms period; the generator has no hard
// deadline). Google Benchmark prints per-call wall (real) and CPU time; run with
//   build-mpc/bin/mpc_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// for median/min/max… (mean, median, stddev) over the repetitions.
//
//  - MpcTick/cold: one MpcController::update at N = 100 right after reset(), 2 m from the start of
//    a step plan (large error, no stored plan: the worst regular tick).
//  - MpcTick/receding: consecutive 10 ms ticks along the generator's plan, the state on the plan
//    plus a small offset (the steady receding-horizon case).
//  - SlungControllerTick: the full tick (filter update + planner poll + MPC) with the synchronous
//    planner between re-plans (replan_period = 0, the plan computed before timing starts).
//  - GeneratorPlan/cold, /warm: one TrajectoryGenerator::plan at N = 250 on a 30 m step, cold (new
//    waypoints each time) and warm (re-plan from the previous plan, shifted).
#include "slung/control/mpc_controller.hpp"
#include "slung/control/slung_controller.hpp"
#include "slung/control/trajectory_generator.hpp"
#include "slung/model/helpers.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using slung::control::MpcController;
using slung::control::MpcInput;
using slung::control::TrajectoryGenerator;
using slung::control::Waypoint;
namespace model = slung::model;

/// A generator plan of a 2 m step along x at 2 m height, from rest at the origin.
TrajectoryGenerator stepPlan(const model::VehicleParams& v) {
  TrajectoryGenerator tg(v);
  const std::vector<Waypoint> wps = {{0.0, {2.0, 0.0, 2.0}, 0.0}};
  if (!tg.setWaypoints(wps, 0.0)) throw std::runtime_error(tg.lastError());
  model::State x0 = model::State::Zero();
  x0(model::ix::Z) = 2.0;
  if (!tg.plan(0.0, x0).ok()) throw std::runtime_error("stepPlan: plan failed");
  return tg;
}

void BM_MpcTickCold(benchmark::State& state) {
  const model::VehicleParams v;
  const TrajectoryGenerator tg = stepPlan(v);
  MpcController mpc(v);
  MpcInput in;
  in.x.setZero();
  in.x(model::ix::Z) = 2.0;
  in.x(model::ix::X) = -2.0;  // 2 m behind the plan's start: a large first error
  in.reference = &tg.trajectory();
  for (auto _ : state) {
    mpc.reset();
    const auto out = mpc.update(in);
    benchmark::DoNotOptimize(out.command.thrust);
  }
}
BENCHMARK(BM_MpcTickCold)->Name("MpcTick/cold")->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_MpcTickReceding(benchmark::State& state) {
  const model::VehicleParams v;
  const TrajectoryGenerator tg = stepPlan(v);
  const auto& ref = tg.trajectory();
  MpcController mpc(v);
  MpcInput in;
  in.reference = &ref;
  model::Input u;
  double yaw = 0.0;
  int k = 0;
  for (auto _ : state) {
    // Ticks along the first 10 s of the plan (the move and its settling), then around again.
    in.t = 0.01 * (k++ % 1000);
    ref.sample(in.t, in.x, u, yaw);
    in.x(model::ix::X) += 0.02;  // a small tracking error
    const auto out = mpc.update(in);
    benchmark::DoNotOptimize(out.command.thrust);
  }
}
BENCHMARK(BM_MpcTickReceding)->Name("MpcTick/receding")->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_SlungControllerTick(benchmark::State& state) {
  const model::VehicleParams v;
  slung::control::SlungControllerSettings s;
  s.planner.mode = slung::control::PlannerMode::Synchronous;
  s.planner.replan_period = 0.0;  // one plan on the waypoints, none while timing
  slung::control::SlungController c(v, s);
  slung::control::Measurement m;
  m.position = Eigen::Vector3d(0.0, 0.0, 2.0);
  const std::vector<Waypoint> wps = {{1.0, {2.0, 0.0, 2.0}, 0.0}};
  if (!c.setWaypoints(wps)) throw std::runtime_error(c.lastError());
  int k = 0;
  for (; k < 50; ++k) {  // filter ready, first plan adopted before timing starts
    m.t = 0.01 * k;
    c.update(m);
  }
  if (!c.lastTick().has_plan) throw std::runtime_error("SlungControllerTick: no plan");
  for (auto _ : state) {
    m.t = 0.01 * k++;
    m.position.x() = 2.0 * std::min(1.0, m.t / 5.0);  // the vehicle moves along: a live filter
    const auto out = c.update(m);
    benchmark::DoNotOptimize(out.command.thrust);
  }
}
BENCHMARK(BM_SlungControllerTick)->Name("SlungControllerTick")->Unit(benchmark::kMicrosecond)->UseRealTime();

/// 30 m step along x (the velocity limit active, thesis 6.4.1).
const std::vector<Waypoint> kStep30 = {{0.0, {30.0, 0.0, 2.0}, 0.0}};

void BM_GeneratorPlanCold(benchmark::State& state) {
  const model::VehicleParams v;
  TrajectoryGenerator tg(v);  // N = 250
  model::State x0 = model::State::Zero();
  x0(model::ix::Z) = 2.0;
  for (auto _ : state) {
    state.PauseTiming();
    tg.setWaypoints(kStep30, 0.0);  // new waypoints: the next plan starts cold
    state.ResumeTiming();
    const auto info = tg.plan(0.0, x0);
    if (!info.ok()) state.SkipWithError("plan failed");
    benchmark::DoNotOptimize(info.iterations);
  }
}
BENCHMARK(BM_GeneratorPlanCold)->Name("GeneratorPlan/cold")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GeneratorPlanWarm(benchmark::State& state) {
  const model::VehicleParams v;
  TrajectoryGenerator tg(v);
  model::State x0 = model::State::Zero();
  x0(model::ix::Z) = 2.0;
  tg.setWaypoints(kStep30, 0.0);
  tg.plan(0.0, x0);
  model::Input u;
  double yaw = 0.0;
  int k = 0;
  for (auto _ : state) {
    // Receding re-plan every 1 s from the previous plan's state (the simulator's replan_period).
    const double t = 1.0 + (k++ % 20);
    model::State x;
    tg.trajectory().sample(t, x, u, yaw);
    const auto info = tg.plan(t, x);
    if (!info.ok()) state.SkipWithError("plan failed");
    benchmark::DoNotOptimize(info.iterations);
  }
}
BENCHMARK(BM_GeneratorPlanWarm)->Name("GeneratorPlan/warm")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
