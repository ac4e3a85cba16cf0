// The MPC stack's quiet start, closed loop on the MuJoCo plant: from hover at rest, the payload
// swings no more than the quiet_start_hold criterion's 0.05 rad before the target first moves
// (docs/sweep.md), on cases drawn like the envelope's — cables 0.8-3 m, payloads 0.2-1 kg, the
// true plant off by ±20 %, wind up to 4 m/s with light gusts, RTK- and mocap-grade position,
// attitude offsets up to 3° — for figure-8s and timed moves announced 2 s ahead and hovers.
// Each run is flown only until the target moves (a hover: 5 s).
#include "slung/sim/controller_factory.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sweep/criteria.hpp"
#include "slung/sweep/sweep_cases.hpp"
#include "slung/sweep/sweep_file.hpp"
#include "sweep_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace slung::sweep {
namespace {

using testing::kSweeps;

constexpr const char* kCases = R"(
name: quiet_start
base: envelope_base.yaml
controllers: [mpc]
criteria: {settling: {enabled: false}}
seed: 11
vary:
  cable_length: {uniform: [0.8, 3.0]}
  payload_mass: {uniform: [0.2, 1.0]}
  plant.cable_length_scale: {uniform: [0.8, 1.2]}
  plant.payload_mass_scale: {uniform: [0.8, 1.2]}
  disturbances.wind.speed: {uniform: [0, 4]}
  disturbances.wind.direction: {uniform: [-3.14159, 3.14159]}
  gusts: {uniform: [0, 0.2], keys: {disturbances.wind.gust_std.0: {}, disturbances.wind.gust_std.1: {}}}
  position_grade:
    pick:
      rtk: {sensors.position: {rate: 10, noise_std: 0.01, latency: 0.05},
            estimator.position_std: [0.01, 0.01, 0.01], estimator.position_latency: 0.05}
      mocap: {sensors.position: {rate: 100, noise_std: 0.001, latency: 0},
              estimator.position_std: [0.001, 0.001, 0.001], estimator.position_latency: 0}
  sensors.attitude.offset.0: {uniform: [-0.0524, 0.0524]}
  sensors.attitude.offset.1: {uniform: [-0.0524, 0.0524]}
  seed: {integers: [1, 1000000]}
groups:
  - name: figure8
    samples: 6
    set:
      duration: 3
      reference: {type: figure8, centre: [0, 0, 5], amplitude: [10, 5], laps: 2, ramp: 3, start: 2, period: 20}
  - name: timed_move
    samples: 3
    set:
      duration: 3
      reference:
        type: waypoints
        points:
          - {t: 0, position: [0, 0, 5], yaw: 0}
          - {t: 2, position: [0, 0, 5], yaw: 0}
          - {t: 8, position: [8, 0, 5], yaw: 1}
  - name: hover
    samples: 3
    set: {duration: 5.1}
)";

TEST(QuietStart, NoSwingBeforeTheTargetMovesFromRest) {
  const SweepPlan plan = planSweep(parseSweep(kCases, "quiet_start.yaml", kSweeps));
  ASSERT_EQ(plan.runs.size(), 12u);
  for (const PlannedRun& run : plan.runs) {
    const sim::Scenario& s = run.file.scenario;
    auto controller = sim::makeController(s.controller, sim::contextFor(run.file));
    const sim::Result r = sim::runScenario(s, *controller);
    const Verdicts v = evaluateRun(s, r, run.limits, plan.sweep.criteria);
    const Verdict& q = at(v, Criterion::QuietStartHold);
    std::printf("case %2d (%s): %.3f rad before the target moves\n", run.case_id,
                plan.sweep.groups[plan.cases[static_cast<std::size_t>(run.case_id)].group].name.c_str(), q.value);
    EXPECT_EQ(q.outcome, Outcome::Pass) << "case " << run.case_id << ": " << q.note;
    EXPECT_EQ(at(v, Criterion::NoNanNoCrash).outcome, Outcome::Pass) << at(v, Criterion::NoNanNoCrash).note;
  }
}

}  // namespace
}  // namespace slung::sweep
