#include "slung/sweep/sweep_runner.hpp"

#include "slung/sim/scenario_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

namespace slung::sweep {
namespace {

using Clock = std::chrono::steady_clock;

bool anyFailed(const Verdicts& v) {
  return std::any_of(v.begin(), v.end(), [](const Verdict& x) { return x.outcome == Outcome::Fail; });
}

RunRecord runOne(const SweepPlan& plan, const PlannedRun& run) {
  RunRecord rec;
  const auto t0 = Clock::now();
  try {
    const sim::Result result = sim::runScenarioFile(run.file);
    rec.metrics = result.metrics;
    rec.physics_warnings = result.physics_warnings;
    rec.waypoints_accepted = result.waypoints_accepted;
    rec.verdicts = evaluateRun(run.file.scenario, result, run.limits, plan.sweep.criteria);
  } catch (const std::exception& e) {
    rec.error = e.what();
    rec.verdicts = evaluateCrash(rec.error);
  } catch (...) {
    rec.error = "unknown exception";
    rec.verdicts = evaluateCrash(rec.error);
  }
  rec.finished = true;
  rec.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return rec;
}

/// What the workers and the calling thread share; kept alive by the workers when abandoned.
struct Shared {
  explicit Shared(const SweepPlan& p) : plan(p), records(p.runs.size()) {}
  const SweepPlan plan;  // a copy: abandoned workers may outlive the caller's plan
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<RunRecord> records;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::size_t done = 0, failing = 0;
  int active = 0;
};

void work(const std::shared_ptr<Shared>& s) {
  for (;;) {
    if (s->stop) break;
    const std::size_t i = s->next++;
    if (i >= s->plan.runs.size()) break;
    RunRecord rec = runOne(s->plan, s->plan.runs[i]);
    const std::lock_guard<std::mutex> lock(s->mutex);
    s->failing += anyFailed(rec.verdicts) ? 1 : 0;
    s->records[i] = std::move(rec);
    ++s->done;
    s->changed.notify_all();
  }
  const std::lock_guard<std::mutex> lock(s->mutex);
  --s->active;
  s->changed.notify_all();
}

}  // namespace

double estimateRemaining(const std::vector<double>& durations, const std::vector<std::size_t>& controller_of,
                         const std::vector<bool>& finished, const std::vector<double>& wall, double elapsed) {
  std::vector<double> wall_sum, sim_sum;
  double done_wall = 0.0, all_wall = 0.0, all_sim = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i) {
    if (!finished[i]) continue;
    const std::size_t k = controller_of[i];
    if (k >= wall_sum.size()) { wall_sum.resize(k + 1, 0.0); sim_sum.resize(k + 1, 0.0); }
    wall_sum[k] += wall[i];
    sim_sum[k] += durations[i];
    done_wall += wall[i];
    all_wall += wall[i];
    all_sim += durations[i];
  }
  if (!(done_wall > 0.0) || !(all_sim > 0.0) || !(elapsed > 0.0)) return -1.0;
  double remaining = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i) {
    if (finished[i]) continue;
    const std::size_t k = controller_of[i];
    const double rate = k < sim_sum.size() && sim_sum[k] > 0.0 ? wall_sum[k] / sim_sum[k] : all_wall / all_sim;
    remaining += durations[i] * rate;
  }
  return remaining / (done_wall / elapsed);
}

std::vector<RunRecord> runSweep(const SweepPlan& plan, const SweepRunOptions& options) {
  auto s = std::make_shared<Shared>(plan);
  int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::clamp(jobs, 1, std::max(1, static_cast<int>(plan.runs.size())));
  const auto t0 = Clock::now();
  std::vector<std::thread> workers;
  s->active = jobs;
  if (options.interrupts && options.interrupts->load() >= 1) s->stop = true;  // stopped before the start
  for (int j = 0; j < jobs; ++j) workers.emplace_back(work, s);

  std::vector<double> durations;
  std::vector<std::size_t> controller_of;
  for (const PlannedRun& r : plan.runs) {
    durations.push_back(r.file.scenario.duration);
    controller_of.push_back(r.controller);
  }
  bool abandoned = false;
  for (;;) {
    SweepProgress p;
    bool finished_all;
    {
      std::unique_lock<std::mutex> lock(s->mutex);
      s->changed.wait_for(lock, std::chrono::duration<double>(options.progress_interval), [&] { return s->active == 0; });
      finished_all = s->active == 0;
      p.done = s->done;
      p.failing = s->failing;
      std::vector<bool> finished(s->records.size());
      std::vector<double> wall(s->records.size());
      for (std::size_t i = 0; i < s->records.size(); ++i) {
        finished[i] = s->records[i].finished;
        wall[i] = s->records[i].wall_time;
      }
      p.elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      p.eta = estimateRemaining(durations, controller_of, finished, wall, p.elapsed);
    }
    p.total = plan.runs.size();
    const int interrupts = options.interrupts ? options.interrupts->load() : 0;
    if (interrupts >= 1) s->stop = true;
    p.stopping = s->stop;
    if (options.on_progress) options.on_progress(p);
    if (finished_all) break;
    if (interrupts >= 2) {
      abandoned = true;
      break;
    }
  }
  for (auto& w : workers) {
    if (abandoned) w.detach();
    else w.join();
  }
  const std::lock_guard<std::mutex> lock(s->mutex);
  return s->records;
}

void judgeSettling(const SweepPlan& plan, std::vector<RunRecord>& records) {
  const auto& ctrl = plan.sweep.controllers;
  const std::size_t n = ctrl.size();
  const std::size_t b = static_cast<std::size_t>(std::find(ctrl.begin(), ctrl.end(), plan.sweep.baseline) - ctrl.begin());
  for (const PlannedRun& run : plan.runs) {
    RunRecord& rec = records[static_cast<std::size_t>(run.id)];
    if (!rec.finished || !rec.error.empty()) continue;
    const std::size_t case_first = static_cast<std::size_t>(run.case_id) * n;
    const RunRecord* base = b < n ? &records[case_first + b] : nullptr;
    const bool base_ok = base && base->finished && base->error.empty();
    at(rec.verdicts, Criterion::Settling) =
        sweep::judgeSettling(run.file.scenario, rec.metrics.settle_time,
                             base_ok ? base->metrics.settle_time : std::nullopt, base_ok, run.controller == b,
                             plan.sweep.criteria);
  }
}

std::string formatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

std::string progressLine(const SweepProgress& p, int bar_width) {
  const double frac = p.total > 0 ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
  const int filled = static_cast<int>(std::floor(frac * bar_width + 1e-9));
  std::string bar(1, '[');
  bar.append(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(bar_width - filled), '-');
  bar += ']';
  char buf[200];
  std::snprintf(buf, sizeof buf, " %zu/%zu runs %3.0f %%  %s elapsed, ETA %s, %zu failing%s", p.done, p.total,
                100.0 * frac, formatDuration(p.elapsed).c_str(),
                p.done == p.total ? "0s" : formatDuration(p.eta).c_str(), p.failing,
                p.stopping ? "  (stopping: finishing the runs in progress; Ctrl-C again to quit now)" : "");
  return bar + buf;
}

}  // namespace slung::sweep
