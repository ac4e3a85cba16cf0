// Sweep files: the format is read as documented (docs/sweep.md), and bad files get errors naming
// the file, line, key, value and what is allowed — also when the bad value is only found once the
// sweep's scenarios are built (sweep_cases).
#include "slung/io/yaml_reader.hpp"
#include "slung/sweep/sweep_cases.hpp"
#include "slung/sweep/sweep_file.hpp"
#include "sweep_test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

namespace slung::sweep {
namespace {

using ::testing::HasSubstr;
using testing::kSweeps;

SweepFile parse(const std::string& text) { return parseSweep(text, "bad.yaml", kSweeps); }

/// The error the file gives, parsed and planned; "(accepted)" if none.
std::string errorOf(const std::string& text) {
  try {
    planSweep(parse(text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::string kHead = "base: envelope_base.yaml\nset: {duration: 3}\n";

TEST(SweepFile, ReadsEveryPart) {
  const SweepFile sw = parse(
      "name: demo\n"
      "description: every part\n"
      "base: envelope_base.yaml\n"
      "controllers: [se3, mpc]\n"
      "seed: 42\n"
      "samples: 3\n"
      "set: {duration: 12, initial.at_rest: true}\n"
      "vary:\n"
      "  cable_length: [0.5, 1.5]\n"
      "  payload_mass: {uniform: [0.1, 1.0]}\n"
      "  seed: {integers: [1, 1000]}\n"
      "groups:\n"
      "  - name: step\n"
      "    set: {reference: {type: step, from: [0, 0, 5], to: [5, 0, 5], time: 0}}\n"
      "    vary:\n"
      "      reference.to[0]: {log_uniform: [1, 30]}\n"
      "      gusts: {uniform: [0, 1], keys: [disturbances.wind.gust_std.0, \"disturbances.wind.gust_std[1]\"]}\n"
      "  - name: hover\n"
      "    samples: 2\n"
      "    vary:\n"
      "      sensor:\n"
      "        options:\n"
      "          rtk: {sensors.position.rate: 10}\n"
      "          mocap: {sensors.position.rate: 100, sensors.position.noise_std: 0.001}\n"
      "      offset: {normal: [0, 0.02], clip: [-0.05, 0.05], keys: {sensors.attitude.offset.0: {},\n"
      "               sensors.attitude.offset.1: {scale: -1, offset: 0.01}}}\n"
      "criteria:\n"
      "  peak_swing: {max: 0.3}\n"
      "  settling: {ratio: 0.6}\n"
      "  steady_error: {enabled: false}\n"
      "plots:\n"
      "  - {x: cable_length, y: payload_mass}\n");
  EXPECT_EQ(sw.name, "demo");
  EXPECT_EQ(sw.controllers, (std::vector<std::string>{"se3", "mpc"}));
  EXPECT_EQ(sw.seed, 42u);
  ASSERT_EQ(sw.groups.size(), 2u);
  const Group& step = sw.groups[0];
  EXPECT_EQ(step.name, "step");
  EXPECT_EQ(step.samples, 3);  // the sweep's
  EXPECT_EQ(step.set.size(), 3u);  // the sweep's two, then the group's
  ASSERT_EQ(step.vary.size(), 5u);
  EXPECT_EQ(step.vary[0].draw, Draw::Grid);
  EXPECT_EQ(step.vary[0].choices.size(), 2u);
  EXPECT_EQ(step.vary[1].draw, Draw::Uniform);
  EXPECT_EQ(step.vary[2].draw, Draw::Integers);
  EXPECT_EQ(step.vary[3].draw, Draw::LogUniform);
  EXPECT_EQ(step.vary[4].paths, (std::vector<std::string>{"disturbances.wind.gust_std[0]", "disturbances.wind.gust_std[1]"}));
  const Group& hover = sw.groups[1];
  EXPECT_EQ(hover.samples, 2);
  EXPECT_EQ(hover.vary[3].choices[1].set.size(), 2u);
  EXPECT_EQ(hover.vary[4].draw, Draw::Normal);
  EXPECT_EQ(hover.vary[4].scales[1], -1.0);
  EXPECT_EQ(hover.vary[4].offsets[1], 0.01);
  EXPECT_EQ(sw.criteria.swing_max, 0.3);
  EXPECT_EQ(sw.criteria.settle_ratio, 0.6);
  EXPECT_FALSE(sw.criteria.on(Criterion::SteadyError));
  ASSERT_EQ(sw.plots.size(), 1u);
  // Defaults.
  const SweepFile d = parse("base: envelope_base.yaml\n");
  EXPECT_EQ(d.name, "bad");
  EXPECT_EQ(d.controllers, (std::vector<std::string>{"mpc", "se3"}));
  EXPECT_EQ(d.baseline, "se3");
  EXPECT_EQ(d.groups.size(), 1u);
  EXPECT_EQ(d.groups[0].samples, 1);
}

TEST(SweepFile, StructuralErrorsNameTheLine) {
  EXPECT_EQ(errorOf("base: envelope_base.yaml\nvary:\n  cable_length: 2\n"),
            "bad.yaml:3: vary.cable_length: expected a list of values (a grid) or a mapping with one of values, "
            "uniform, log_uniform, normal, integers, pick, options");
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  cable_length: {uniform: [2, 1]}\n"),
              HasSubstr("bad.yaml:3: vary.cable_length.uniform: [2, 1]: lo must not exceed hi"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  cable_length: {uniform: [1, 2], pick: [1]}\n"),
              HasSubstr("give exactly one of"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  payload_mass: {log_uniform: [0, 1]}\n"),
              HasSubstr("lo = 0: must be > 0"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  seed: {integers: [1, 2.5]}\n"),
              HasSubstr("expected two integers"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  reference..to: [1]\n"), HasSubstr("is not a scenario key"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  cable_length: [1]\n  wind: {uniform: [0, 1], keys: [cable_length]}\n"),
              HasSubstr("bad.yaml:4: vary.wind: 'cable_length' is varied twice"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nset: {cable_length: 1}\nvary:\n  cable_length: [1, 2]\n"),
              HasSubstr("both set and varied"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  cable_length: [1, 2]\n"
                      "groups:\n  - name: a\n    set: {cable_length: 3}\n"),
              HasSubstr("bad.yaml:6: groups[0].set.cable_length: is varied for the whole sweep"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ncontrollers: [mpc, pid]\n"),
              HasSubstr("bad.yaml:2: controllers: 'pid' is not a controller"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ncontrollers: [mpc, mpc]\n"), HasSubstr("listed twice"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ncontrollers: [mpc]\n"),
              HasSubstr("the settling criterion needs the baseline 'se3' among the controllers"));
  EXPECT_EQ(errorOf(kHead + "controllers: [mpc]\ncriteria: {settling: {enabled: false}}\n"), "(accepted)");
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nsamples: 5\nvary:\n  cable_length: [1, 2]\n"),
              HasSubstr("without a random key would repeat the same cases"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ngroups:\n  - {name: a, samples: 2}\n"),
              HasSubstr("draws of a group with no random key"));
  EXPECT_THAT(errorOf("base: nowhere.yaml\n"), HasSubstr("bad.yaml:1: base: scenario file"));
  EXPECT_THAT(errorOf("groups:\n  - {name: a}\n"), HasSubstr("needs a base scenario"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ngroups:\n  - {name: a}\n  - {name: a}\n"), HasSubstr("names two groups"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary: {cable_length: [1]}\nplots:\n  - {x: cable_length, y: mass}\n"),
              HasSubstr("bad.yaml:4: plots[0].y: 'mass' is not a varied key"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ncriteria: {peak_swing: {max: 2}}\n"),
              HasSubstr("criteria.peak_swing.max: 2 is out of range: must be in [0, 1.5] rad"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\ncriteria: {swing: {}}\n"), HasSubstr("unknown key"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nspeed: 3\n"), HasSubstr("bad.yaml:2: speed: unknown key"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nset:\n  duration: 3\n  duration: 4\n"),
              HasSubstr("bad.yaml:3: set.duration: duplicate key"));
  EXPECT_THAT(errorOf("base: envelope_base.yaml\nvary:\n  x: {values: [a, b], keys: {cable_length: {scale: 2}}}\n"),
              HasSubstr("entry a is not a number"));
}

TEST(SweepFile, BadScenarioValuesNameTheSweepLine) {
  // A grid value out of the scenario's range: the sweep's line, the key and the scenario's message.
  EXPECT_EQ(errorOf(kHead + "vary:\n  cable_length: [1, 150]\n"),
            "bad.yaml:4: vary.cable_length: value 150 gives an invalid scenario: cable_length: 150 is out of range: "
            "must be in (0, 100] m");
  // A range whose end is invalid, even where no draw lands there.
  EXPECT_THAT(errorOf(kHead + "vary:\n  disturbances.wind.speed: {uniform: [0, 150]}\n"),
              HasSubstr("bad.yaml:4: vary.disturbances.wind.speed: value 150 (the range's upper end) gives an invalid "
                        "scenario: disturbances.wind.speed: 150 is out of range"));
  // A choice a random pick might skip.
  EXPECT_THAT(errorOf(kHead + "samples: 1\nvary:\n  cable_length: {uniform: [1, 2]}\n  s:\n    pick:\n"
                              "      good: {sensors.position.rate: 10}\n      bad: {sensors.position.rate: -1}\n"),
              HasSubstr("bad.yaml:9: vary.s.bad.sensors.position.rate: value -1 gives an invalid scenario"));
  // Keys that are not in the scenario format, or paths through the wrong kind of value.
  EXPECT_THAT(errorOf(kHead + "vary:\n  wind_speed: [1]\n"),
              HasSubstr("bad.yaml:4: vary.wind_speed: value 1 gives an invalid scenario: wind_speed: unknown key"));
  EXPECT_THAT(errorOf(kHead + "vary:\n  reference.points[3].t: [1]\n"),
              HasSubstr("index 3 is past the end of 'reference.points' (1 entries)"));
  EXPECT_THAT(errorOf(kHead + "vary:\n  duration.x: [1]\n"), HasSubstr("'duration' is the value '3', not a mapping"));
  // A keys: transform that lands out of range.
  EXPECT_THAT(errorOf(kHead + "vary:\n  l: {uniform: [1, 2], keys: {cable_length: {scale: -1}}}\n"),
              HasSubstr("bad.yaml:4: vary.l: value -1 (the range's lower end) gives an invalid scenario: cable_length"));
  // A bad base scenario: its own file and line.
  EXPECT_THAT(errorOf("base: ../scenarios/figure8.yaml\nset: {duration: -1}\n"),
              HasSubstr("bad.yaml:2: set.duration: value -1 gives an invalid scenario"));
}

TEST(SweepCases, GridTimesSamplesInOrder) {
  const SweepPlan plan = planSweep(parse(kHead +
                                         "samples: 2\nvary:\n  cable_length: [0.5, 1.5]\n  payload_mass: [0.2, 0.4, 0.6]\n"
                                         "  seed: {integers: [1, 1000000]}\n"));
  ASSERT_EQ(plan.cases.size(), 12u);  // 2 x 3 grid points x 2 samples
  ASSERT_EQ(plan.runs.size(), 24u);   // x mpc, se3
  EXPECT_EQ(plan.columns, (std::vector<std::string>{"cable_length", "payload_mass", "seed"}));
  // The first grid key varies slowest, samples fastest.
  EXPECT_EQ(plan.cases[0].values[0].second, "0.5");
  EXPECT_EQ(plan.cases[5].values[0].second, "0.5");
  EXPECT_EQ(plan.cases[6].values[0].second, "1.5");
  EXPECT_EQ(plan.cases[2].values[1].second, "0.4");
  EXPECT_NE(plan.cases[0].values[2].second, plan.cases[1].values[2].second);  // two draws
  const PlannedRun& r = plan.runs[13];  // case 6, se3
  EXPECT_EQ(r.case_id, 6);
  EXPECT_EQ(plan.sweep.controllers[r.controller], "se3");
  EXPECT_EQ(r.file.scenario.controller, "se3");
  EXPECT_EQ(r.file.scenario.name, "bad_0006");
  EXPECT_DOUBLE_EQ(r.file.scenario.vehicle.cable_length, 1.5);
  EXPECT_DOUBLE_EQ(r.file.scenario.plant.cable_length, 1.5);
  EXPECT_DOUBLE_EQ(r.file.scenario.vehicle.payload_mass, 0.2);
  EXPECT_EQ(std::to_string(r.file.scenario.seed), plan.cases[6].values[2].second);
  EXPECT_DOUBLE_EQ(r.file.scenario.duration, 3.0);
}

TEST(SweepCases, DrawsAreInRangeReproducibleAndSeeded) {
  const std::string text = kHead +
                           "controllers: [se3]\ncriteria: {settling: {enabled: false}}\n"
                           "samples: 100\nvary:\n  disturbances.wind.speed: {uniform: [1, 7]}\n"
                           "  payload_mass: {log_uniform: [0.1, 1]}\n"
                           "  cable_length: {normal: [1.5, 1], clip: [0.5, 3]}\n"
                           "  seed: {integers: [3, 5]}\n"
                           "  grade: {pick: {rtk: {sensors.position.rate: 10}, mocap: {sensors.position.rate: 100}}}\n";
  const SweepFile sw = parse(text);
  const SweepPlan a = planSweep(sw), b = planSweep(sw);
  SweepFile other = sw;
  other.seed = 2;
  const SweepPlan c = planSweep(other);
  std::set<std::uint64_t> seeds;
  std::set<double> rates;
  int clipped = 0, differ = 0;
  double log_below = 0;
  ASSERT_EQ(a.runs.size(), 100u);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].scenario_yaml, b.runs[i].scenario_yaml);
    differ += a.runs[i].scenario_yaml != c.runs[i].scenario_yaml ? 1 : 0;
    const sim::Scenario& s = a.runs[i].file.scenario;
    const double speed = s.wind.mean.norm();
    EXPECT_GE(speed, 1.0 - 1e-9);
    EXPECT_LE(speed, 7.0 + 1e-9);
    EXPECT_GE(s.vehicle.payload_mass, 0.1);
    EXPECT_LE(s.vehicle.payload_mass, 1.0);
    log_below += s.vehicle.payload_mass < std::sqrt(0.1) ? 1 : 0;  // half of a log-uniform draw
    EXPECT_GE(s.vehicle.cable_length, 0.5);
    EXPECT_LE(s.vehicle.cable_length, 3.0);
    clipped += s.vehicle.cable_length == 0.5 || s.vehicle.cable_length == 3.0 ? 1 : 0;
    seeds.insert(s.seed);
    rates.insert(s.sensors.position.rate_hz);
  }
  EXPECT_EQ(seeds, (std::set<std::uint64_t>{3, 4, 5}));
  EXPECT_EQ(rates, (std::set<double>{10.0, 100.0}));
  EXPECT_GT(clipped, 5);     // 1.5 ± 1 clipped to [0.5, 3]: 16 % land on 0.5, 7 % on 3
  EXPECT_GT(log_below, 30);  // of 100, about 50
  EXPECT_LT(log_below, 70);
  EXPECT_GT(differ, 95);     // another seed, other draws
}

TEST(SweepCases, KeysWithScaleAndOffsetAndOptions) {
  const SweepPlan plan = planSweep(parse(
      "base: envelope_base.yaml\n"
      "set:\n  reference: {type: waypoints, points: [{t: 0, position: [0, 0, 5]}, {t: 2, position: [0, 0, 5]},"
      " {t: 8, position: [10, 0, 5]}]}\n"
      "vary:\n"
      "  move_time: {values: [3, 6], keys: {reference.points.2.t: {offset: 2}, duration: {scale: 2, offset: 10}}}\n"
      "  gust: {values: [0.5], keys: [disturbances.wind.gust_std.0, disturbances.wind.gust_std.1]}\n"
      "  grade:\n    options:\n      rtk: {sensors.position: {rate: 10, noise_std: 0.01, latency: 0.05}}\n"
      "      mocap: {sensors.position: {rate: 100, noise_std: 0.001, latency: 0}, estimator.position_latency: 0}\n"));
  ASSERT_EQ(plan.cases.size(), 4u);
  const sim::Scenario& s = plan.runs[2 * 3].file.scenario;  // move_time 6, mocap
  EXPECT_EQ(plan.cases[3].values[0].second, "6");
  EXPECT_EQ(plan.cases[3].values[2].second, "mocap");
  EXPECT_DOUBLE_EQ(s.reference.waypoints()[2].t, 8.0);
  EXPECT_DOUBLE_EQ(s.duration, 22.0);
  EXPECT_DOUBLE_EQ(s.wind.gust_std.x(), 0.5);
  EXPECT_DOUBLE_EQ(s.wind.gust_std.y(), 0.5);
  EXPECT_DOUBLE_EQ(s.wind.gust_std.z(), 0.0);
  EXPECT_DOUBLE_EQ(s.sensors.position.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.estimator.position_latency, 0.0);
  EXPECT_DOUBLE_EQ(plan.runs[0].file.scenario.sensors.position.latency, 0.05);
}

TEST(SweepCases, ARunsScenarioTextIsTheScenario) {
  // The text written for a run parses, by the simulator's own loader, to the run's scenario.
  const SweepPlan plan = planSweep(parse(kHead + "vary:\n  cable_length: {uniform: [0.5, 3]}\n"
                                                 "  disturbances.wind.direction: {uniform: [-3, 3]}\n"));
  const PlannedRun& r = plan.runs[1];
  const sim::ScenarioFile again = sim::parseScenario(r.scenario_yaml, "again.yaml", "/");
  EXPECT_EQ(again.scenario.controller, "se3");
  EXPECT_EQ(again.scenario.vehicle.cable_length, r.file.scenario.vehicle.cable_length);
  EXPECT_EQ(again.scenario.wind.mean, r.file.scenario.wind.mean);
  EXPECT_EQ(again.scenario.initial_payload_angles, r.file.scenario.initial_payload_angles);
  EXPECT_EQ(again.vehicle_file, r.file.vehicle_file);
  EXPECT_THAT(r.scenario_yaml, HasSubstr("# cable_length = " + plan.cases[0].values[0].second));
}

}  // namespace
}  // namespace slung::sweep
