// `slung sweep SWEEP.yaml [--jobs N] [--out DIR]`: the Monte-Carlo / grid evaluation of a sweep
// file (docs/sweep.md) on N worker threads, every run exactly what `slung sim` does with its
// scenario; writes DIR/runs.csv, DIR/summary.json, DIR/timing.csv, DIR/scenarios/ and plots, and
// prints the pass rate per criterion. Ctrl-C stops after the runs in progress and keeps what
// finished (a second Ctrl-C: at once).
#include "command.hpp"

#include "slung/sweep/sweep_cases.hpp"
#include "slung/sweep/sweep_file.hpp"
#include "slung/sweep/sweep_report.hpp"
#include "slung/sweep/sweep_runner.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

namespace {

struct SweepOptions {
  std::string file;
  std::string out;
  int jobs = 0;
  int worst = 5;
  bool plots = true;
  bool list = false;
};

// Signal handlers may only touch lock-free atomics.
std::atomic<int> g_interrupts{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void onInterrupt(int) { g_interrupts.fetch_add(1); }

void listCases(const slung::sweep::SweepPlan& plan) {
  for (const auto& c : plan.cases) {
    std::cout << "  " << slung::sweep::caseName(plan.sweep, c.id) << "  " << plan.sweep.groups[c.group].name;
    for (const auto& [k, v] : c.values) std::cout << "  " << k << " = " << v;
    std::cout << "\n";
  }
}

int runSweepCommand(const SweepOptions& opt) {
  using namespace slung::sweep;
  const SweepFile sweep = loadSweep(opt.file);
  const SweepPlan plan = planSweep(sweep);
  const std::string out = opt.out.empty() ? (std::filesystem::path("out") / ("sweep_" + sweep.name)).string() : opt.out;
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::cout << "slung sweep: " << sweep.name << " (" << opt.file << "): " << plan.cases.size() << " cases in "
            << sweep.groups.size() << (sweep.groups.size() == 1 ? " group" : " groups") << " x "
            << sweep.controllers.size() << " controllers = " << plan.runs.size() << " runs on " << jobs
            << (jobs == 1 ? " thread" : " threads") << " -> " << out << "\n";
  if (opt.list) {
    listCases(plan);
    return 0;
  }

  const bool tty = isatty(fileno(stderr)) != 0;
  int decile = -1;
  bool said_stopping = false;
  SweepRunOptions run;
  run.jobs = jobs;
  run.interrupts = &g_interrupts;
  run.on_progress = [&](const SweepProgress& p) {
    if (tty) {
      std::cerr << "\r" << progressLine(p) << "\x1b[K" << std::flush;
      return;
    }
    const int d = p.total ? static_cast<int>(10 * p.done / p.total) : 10;
    if (d > decile || (p.stopping && !said_stopping)) {
      decile = d;
      said_stopping = p.stopping;
      std::cerr << progressLine(p) << "\n";
    }
  };
  g_interrupts = 0;
  const auto old_int = std::signal(SIGINT, onInterrupt);
  const auto old_term = std::signal(SIGTERM, onInterrupt);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RunRecord> records = runSweep(plan, run);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  if (tty) std::cerr << "\n";

  judgeSettling(plan, records);
  SweepSummary summary = summarize(plan, records, static_cast<std::size_t>(opt.worst));
  summary.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.jobs = jobs;
  const std::string command = "slung sweep " + opt.file + " --jobs " + std::to_string(jobs) + " --out " + out;
  writeSweepFiles(out, plan, records, summary, command);
  std::string plot_note;
  if (opt.plots && summary.finished > 0) {
    const std::string why = makeSweepPlots(out, slung::app::executablePath());
    if (!why.empty()) std::cerr << "slung sweep: warning: no plots: " << why << "\n";
    else plot_note = ", plots";
  }
  std::cout << summary.finished << " of " << summary.runs << " runs in " << formatDuration(summary.elapsed) << "\n";
  printSummary(std::cout, plan, records, summary, out);
  std::cout << "wrote " << out << "/runs.csv, summary.json, timing.csv, " << summary.written.size()
            << " scenario files" << plot_note << "\n";
  if (summary.interrupted) {
    std::cout << "interrupted: the " << summary.finished << " finished runs are kept\n";
    return 130;
  }
  for (const auto& rec : records) {
    if (at(rec.verdicts, Criterion::NoNanNoCrash).outcome == Outcome::Fail) return 2;
  }
  return 0;
}

const bool registered = slung::app::registerCommand(
    {"sweep", "Monte-Carlo / grid evaluation of the controllers over a sweep file (docs/sweep.md)",
     [](CLI::App& sub) -> slung::app::RunFn {
       auto opt = std::make_shared<SweepOptions>();
       sub.add_option("sweep", opt->file, "sweep file, e.g. sweeps/envelope.yaml")->required();
       sub.add_option("--jobs,-j", opt->jobs, "worker threads (default: every core)")->check(CLI::Range(1, 1024));
       sub.add_option("--out", opt->out, "output folder (default: out/sweep_<name>)");
       sub.add_option("--worst", opt->worst, "worst runs listed per criterion (default 5)")->check(CLI::Range(0, 1000));
       sub.add_flag("!--no-plots", opt->plots, "skip the plots");
       sub.add_flag("--list", opt->list, "list the cases and stop (checks the whole sweep file)");
       return [opt] { return runSweepCommand(*opt); };
     }});

}  // namespace
