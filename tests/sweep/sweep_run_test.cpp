// The sweep end to end: the shipped smoke sweep runs, writes its files, and every run is the run
// `slung sim` makes of the scenario file it writes; the same file and seed give the same
// runs.csv on one thread or two; a stopped sweep keeps what finished.
#include "slung/sim/scenario_run.hpp"
#include "slung/sweep/sweep_cases.hpp"
#include "slung/sweep/sweep_file.hpp"
#include "slung/sweep/sweep_report.hpp"
#include "slung/sweep/sweep_runner.hpp"
#include "sweep_test_support.hpp"

#include <nlohmann/json.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace slung::sweep {
namespace {

using ::testing::HasSubstr;
using testing::kSweeps;
using testing::tempDir;
namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Done {
  SweepPlan plan;
  std::vector<RunRecord> records;
  SweepSummary summary;
};

Done runAndWrite(const SweepFile& sw, int jobs, const std::string& dir, const std::atomic<int>* interrupts = nullptr) {
  Done d{planSweep(sw), {}, {}};
  SweepRunOptions o;
  o.jobs = jobs;
  o.interrupts = interrupts;
  d.records = runSweep(d.plan, o);
  judgeSettling(d.plan, d.records);
  d.summary = summarize(d.plan, d.records);
  writeSweepFiles(dir, d.plan, d.records, d.summary, "test");
  return d;
}

TEST(SweepRun, SmokeSweepEndToEnd) {
  const std::string dir = tempDir("smoke");
  const Done d = runAndWrite(loadSweep(kSweeps + "/smoke.yaml"), 2, dir);
  ASSERT_EQ(d.plan.runs.size(), 8u);  // 4 cases x mpc, se3
  for (const RunRecord& r : d.records) {
    EXPECT_TRUE(r.finished);
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(at(r.verdicts, Criterion::NoNanNoCrash).outcome, Outcome::Pass);
    EXPECT_EQ(at(r.verdicts, Criterion::Thrust).outcome, Outcome::Pass);  // 2 m steps and hovers
  }
  // What applies where: the steps are moves and steps, the hovers start at rest in their wind.
  for (const PlannedRun& run : d.plan.runs) {
    const Verdicts& v = d.records[static_cast<std::size_t>(run.id)].verdicts;
    const bool step = d.plan.sweep.groups[d.plan.cases[static_cast<std::size_t>(run.case_id)].group].name == "step";
    EXPECT_EQ(at(v, Criterion::NeverMovesAway).outcome != Outcome::NotApplicable, step);
    EXPECT_EQ(at(v, Criterion::QuietStartHold).outcome != Outcome::NotApplicable, !step);
    EXPECT_NE(at(v, Criterion::PeakSwing).outcome, Outcome::NotApplicable);
    EXPECT_NE(at(v, Criterion::SteadyError).outcome, Outcome::NotApplicable);
    EXPECT_EQ(at(v, Criterion::OnTime).outcome, Outcome::NotApplicable);
    EXPECT_EQ(at(v, Criterion::QuietStartEntry).outcome, Outcome::NotApplicable);
    if (run.controller == 1) {
      EXPECT_EQ(at(v, Criterion::Settling).outcome, Outcome::NotApplicable);  // se3 itself
    }
  }
  // The files.
  const std::string csv = readText(fs::path(dir) / "runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_THAT(csv, HasSubstr("run,case,group,sample,controller,cable_length,disturbances.wind.speed,"));
  const auto summary = nlohmann::json::parse(readText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(summary["runs"], 8);
  EXPECT_EQ(summary["finished"], 8);
  EXPECT_EQ(summary["interrupted"], false);
  EXPECT_EQ(summary["pass_rates"]["mpc"]["no_nan_no_crash"]["rate"], 1.0);
  EXPECT_EQ(summary["pass_rates"]["se3"]["thrust"]["applies"], 4);
  // A listed run's scenario file re-runs it: the same metrics as the sweep's (the two of the
  // largest swing, to keep the suite short).
  int checked = 0;
  for (const auto& item : summary["worst"]["mpc"]["peak_swing"]) {
    if (checked == 2) break;
    const int id = item["run"];
    const fs::path file = fs::path(dir) / item["scenario"].get<std::string>();
    ASSERT_TRUE(fs::exists(file)) << file;
    const sim::Result again = sim::runScenarioFile(sim::loadScenario(file.string()));
    const sim::Metrics& m = d.records[static_cast<std::size_t>(id)].metrics;
    EXPECT_EQ(again.metrics.swing_max, m.swing_max);
    EXPECT_EQ(again.metrics.pos_err_mean, m.pos_err_mean);
    EXPECT_EQ(again.metrics.settle_time, m.settle_time);
    EXPECT_EQ(item["value"].get<double>(), m.swing_max);
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  fs::remove_all(dir);
}

const char* kTiny =
    "name: tiny\nbase: envelope_base.yaml\nseed: 9\nsamples: 2\n"
    "set: {duration: 2, reference: {type: step, from: [0, 0, 5], to: [1, 0, 5], time: 0}}\n"
    "vary:\n  cable_length: {uniform: [0.5, 2]}\n  disturbances.wind.speed: {uniform: [0, 6]}\n"
    "  seed: {integers: [1, 100000]}\n";

TEST(SweepRun, SameFileAndSeedSameRunsOnOneThreadOrTwo) {
  const SweepFile sw = parseSweep(kTiny, "tiny.yaml", kSweeps);
  const std::string a = tempDir("det_a"), b = tempDir("det_b");
  runAndWrite(sw, 1, a);
  runAndWrite(sw, 2, b);
  const std::string csv = readText(fs::path(a) / "runs.csv");
  EXPECT_EQ(csv, readText(fs::path(b) / "runs.csv"));
  EXPECT_THAT(csv, HasSubstr("\n3,1,all,1,se3,"));  // case 1 is the group's second sample
  // Another seed draws other cases.
  SweepFile other = sw;
  other.seed = 10;
  EXPECT_NE(planSweep(other).runs[0].scenario_yaml, planSweep(sw).runs[0].scenario_yaml);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SweepRun, StoppedBeforeTheStartKeepsTheEmptyRecord) {
  const SweepFile sw = parseSweep(kTiny, "tiny.yaml", kSweeps);
  const std::string dir = tempDir("stopped");
  const std::atomic<int> stop{1};
  const Done d = runAndWrite(sw, 2, dir, &stop);
  EXPECT_EQ(d.summary.finished, 0u);
  EXPECT_TRUE(d.summary.interrupted);
  const auto summary = nlohmann::json::parse(readText(fs::path(dir) / "summary.json"));
  EXPECT_EQ(summary["interrupted"], true);
  EXPECT_EQ(summary["finished"], 0);
  EXPECT_THAT(readText(fs::path(dir) / "runs.csv"), HasSubstr(",mpc,"));
  fs::remove_all(dir);
}

TEST(SweepRun, PartialResultsCountOnlyWhatFinished) {
  // Case 0 finished with both controllers, case 1 only with mpc: its settling cannot be judged.
  const SweepPlan plan = planSweep(parseSweep(kTiny, "tiny.yaml", kSweeps));
  std::vector<RunRecord> records(plan.runs.size());
  for (int id : {0, 1, 2}) {
    records[static_cast<std::size_t>(id)].finished = true;
    records[static_cast<std::size_t>(id)].verdicts = evaluateCrash("x");
    at(records[static_cast<std::size_t>(id)].verdicts, Criterion::NoNanNoCrash) = {Outcome::Pass, 0, 0, ""};
    records[static_cast<std::size_t>(id)].error = "";
    records[static_cast<std::size_t>(id)].metrics.settle_time = id == 1 ? 4.0 : 1.0;
  }
  judgeSettling(plan, records);
  EXPECT_EQ(at(records[0].verdicts, Criterion::Settling).outcome, Outcome::Pass);  // 1 s against 4 s
  EXPECT_EQ(at(records[2].verdicts, Criterion::Settling).outcome, Outcome::NotApplicable);
  const SweepSummary s = summarize(plan, records);
  EXPECT_EQ(s.finished, 3u);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.controllers[0].criteria[static_cast<std::size_t>(Criterion::Settling)].applies, 1u);
  EXPECT_EQ(s.controllers[0].criteria[static_cast<std::size_t>(Criterion::NoNanNoCrash)].applies, 2u);
}

TEST(SweepRun, RemainingTimeAndProgressLine) {
  // Two controllers: 0 takes 1 s per simulated second, 1 takes 0.1 s. Done: one of each (10 s
  // each) in 11 s of wall time on one thread; left: one of each, 11 s more.
  const std::vector<double> durations = {10, 10, 10, 10};
  const std::vector<std::size_t> ctrl = {0, 1, 0, 1};
  EXPECT_NEAR(estimateRemaining(durations, ctrl, {true, true, false, false}, {10, 1, 0, 0}, 11.0), 11.0, 1e-9);
  // The same on two threads: half the wall time.
  EXPECT_NEAR(estimateRemaining(durations, ctrl, {true, true, false, false}, {10, 1, 0, 0}, 5.5), 5.5, 1e-9);
  // A controller that has not finished a run yet is costed at the mean rate.
  EXPECT_NEAR(estimateRemaining(durations, ctrl, {true, false, true, false}, {10, 0, 10, 0}, 20.0), 20.0, 1e-9);
  EXPECT_LT(estimateRemaining(durations, ctrl, {false, false, false, false}, {0, 0, 0, 0}, 3.0), 0.0);
  EXPECT_EQ(formatDuration(42.4), "42s");
  EXPECT_EQ(formatDuration(187), "3m07s");
  EXPECT_EQ(formatDuration(3720), "1h02m");
  EXPECT_EQ(formatDuration(-1), "--");
  SweepProgress p;
  p.done = 3;
  p.total = 12;
  p.failing = 1;
  p.elapsed = 30;
  p.eta = 90;
  EXPECT_EQ(progressLine(p, 8), "[##------] 3/12 runs  25 %  30s elapsed, ETA 1m30s, 1 failing");
}

}  // namespace
}  // namespace slung::sweep
