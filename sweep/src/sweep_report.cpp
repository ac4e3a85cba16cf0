#include "slung/sweep/sweep_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>

namespace slung::sweep {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string num(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string opt(const std::optional<double>& v) { return v ? num(*v) : ""; }

Json jnum(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string valueOf(const Case& c, const std::string& column) {
  for (const auto& [k, v] : c.values) {
    if (k == column) return v;
  }
  return "";
}

std::string shellQuote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=") == std::string::npos) {
    return s;
  }
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The metrics of runs.csv: every Metrics field except the wall-clock ones (timing.csv).
const std::vector<std::string>& metricColumns() {
  static const std::vector<std::string> cols = {
      "pos_err_mean", "pos_err_std", "pos_err_max", "swing_mean", "swing_std", "swing_max", "settle_time",
      "overshoot_uav", "overshoot_payload", "est_err_mean", "est_err_std", "est_err_max", "est_converge_time",
      "tg_err_mean", "pos_err_ref_mean", "pos_err_ref_std", "thrust_rate_mean", "nan_commands", "min_altitude",
      "sim_time"};
  return cols;
}

std::vector<std::string> metricValues(const sim::Metrics& m) {
  return {num(m.pos_err_mean), num(m.pos_err_std), num(m.pos_err_max), num(m.swing_mean), num(m.swing_std),
          num(m.swing_max), opt(m.settle_time), num(m.overshoot_uav), num(m.overshoot_payload),
          opt(m.est_err_mean), opt(m.est_err_std), opt(m.est_err_max), opt(m.est_converge_time),
          opt(m.tg_err_mean), opt(m.pos_err_ref_mean), opt(m.pos_err_ref_std), num(m.thrust_rate_mean),
          std::to_string(m.nan_commands),
          num(m.min_altitude), num(m.sim_time)};
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

/// Orders runs worst first for one criterion: failing before passing, larger value first.
bool worse(const RunRecord& a, int ia, const RunRecord& b, int ib, Criterion c) {
  const Verdict& x = at(a.verdicts, c);
  const Verdict& y = at(b.verdicts, c);
  if ((x.outcome == Outcome::Fail) != (y.outcome == Outcome::Fail)) return x.outcome == Outcome::Fail;
  const double vx = std::isnan(x.value) ? -INFINITY : x.value, vy = std::isnan(y.value) ? -INFINITY : y.value;
  if (vx != vy) return vx > vy;
  return ia < ib;
}

Json runJson(const SweepPlan& plan, const std::vector<RunRecord>& records, int id, Criterion c, const std::string& dir) {
  const PlannedRun& run = plan.runs[static_cast<std::size_t>(id)];
  const Case& cs = plan.cases[static_cast<std::size_t>(run.case_id)];
  const Verdict& v = at(records[static_cast<std::size_t>(id)].verdicts, c);
  Json j;
  j["run"] = id;
  j["case"] = run.case_id;
  j["group"] = plan.sweep.groups[cs.group].name;
  j["outcome"] = std::string(outcomeName(v.outcome));
  j["value"] = jnum(v.value);
  if (std::isinf(v.value)) j["value_text"] = "never";
  j["limit"] = jnum(v.limit);
  j["note"] = v.note;
  Json params = Json::object();
  for (const auto& [k, val] : cs.values) params[k] = val;
  j["params"] = params;
  const std::string file = scenarioPath(plan, run);
  j["scenario"] = file;
  j["command"] = "slung sim " + shellQuote((fs::path(dir) / file).string());
  if (c == Criterion::Settling) j["compare"] = "slung compare " + shellQuote((fs::path(dir) / file).string());
  return j;
}

Json settingsJson(const CriteriaSettings& s) {
  Json j;
  const auto put = [&](Criterion c, Json extra) {
    extra["enabled"] = s.on(c);
    extra["value"] = std::string(criterionValueName(c));
    j[std::string(criterionName(c))] = extra;
  };
  put(Criterion::NoNanNoCrash, {{"limit", 0}});
  put(Criterion::NeverMovesAway, {{"margin", s.away_margin}});
  put(Criterion::QuietStartHold, {{"max", s.hold_swing}, {"window", s.hold_window}});
  put(Criterion::QuietStartEntry, {{"window", s.entry_window}, {"margin", s.entry_margin}});
  put(Criterion::PeakSwing, {{"max", s.swing_max}});
  put(Criterion::Settling, {{"ratio", s.settle_ratio}});
  put(Criterion::OnTime, {{"lateness", s.lateness}, {"tolerance", s.reach_tolerance}});
  put(Criterion::SteadyError,
      {{"max", s.steady_max}, {"window", s.steady_window}, {"still", s.steady_still}, {"wind_max", s.wind_max}});
  put(Criterion::Thrust, {{"capacity", s.thrust_capacity > 0 ? Json(s.thrust_capacity) : Json("rotors")}});
  return j;
}

std::string rate(std::size_t passed, std::size_t applies) {
  if (applies == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * static_cast<double>(passed) / static_cast<double>(applies));
  return buf;
}

}  // namespace

std::string scenarioPath(const SweepPlan& plan, const PlannedRun& run) {
  return "scenarios/" + caseName(plan.sweep, run.case_id) + "_" + plan.sweep.controllers[run.controller] + ".yaml";
}

SweepSummary summarize(const SweepPlan& plan, const std::vector<RunRecord>& records, std::size_t worst_count) {
  SweepSummary s;
  s.runs = records.size();
  std::set<int> written;
  for (std::size_t k = 0; k < plan.sweep.controllers.size(); ++k) {
    ControllerTally t;
    t.name = plan.sweep.controllers[k];
    std::vector<int> ids;
    for (const PlannedRun& run : plan.runs) {
      if (run.controller != k) continue;
      ++t.runs;
      const RunRecord& rec = records[static_cast<std::size_t>(run.id)];
      if (!rec.finished) continue;
      ++t.finished;
      ids.push_back(run.id);
      bool failed = false;
      for (Criterion c : kCriteria) {
        const Verdict& v = at(rec.verdicts, c);
        CriterionTally& ct = t.criteria[static_cast<std::size_t>(c)];
        if (v.outcome == Outcome::NotApplicable) continue;
        ++ct.applies;
        if (v.outcome == Outcome::Pass) ++ct.passed;
        else { ++ct.failed; failed = true; }
      }
      if (!failed) ++t.all_passed;
      else written.insert(run.id);
    }
    for (Criterion c : kCriteria) {
      std::vector<int> applies;
      for (int id : ids) {
        if (at(records[static_cast<std::size_t>(id)].verdicts, c).outcome != Outcome::NotApplicable) applies.push_back(id);
      }
      std::sort(applies.begin(), applies.end(), [&](int a, int b) {
        return worse(records[static_cast<std::size_t>(a)], a, records[static_cast<std::size_t>(b)], b, c);
      });
      if (applies.size() > worst_count) applies.resize(worst_count);
      for (int id : applies) written.insert(id);
      t.criteria[static_cast<std::size_t>(c)].worst = applies;
    }
    s.finished += t.finished;
    s.controllers.push_back(std::move(t));
  }
  s.written.assign(written.begin(), written.end());
  s.interrupted = s.finished < s.runs;
  return s;
}

void writeSweepFiles(const std::string& dir, const SweepPlan& plan, const std::vector<RunRecord>& records,
                     const SweepSummary& summary, const std::string& command) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "scenarios", ec);
  if (ec) throw std::runtime_error("cannot create the output folder '" + dir + "': " + ec.message());
  const std::set<int> written(summary.written.begin(), summary.written.end());

  // runs.csv
  std::string csv = "run,case,group,sample,controller";
  const auto field = [&csv](const std::string& f) {
    csv += ',';
    csv += f;
  };
  for (const auto& col : plan.columns) field(csvField(col));
  csv += ",finished,error,waypoints_accepted,physics_warnings";
  for (const auto& m : metricColumns()) csv += "," + m;
  for (Criterion c : kCriteria) {
    field(std::string(criterionName(c)));
    field(std::string(criterionName(c)) + "_value");
  }
  csv += ",failed,notes,scenario\n";
  for (const PlannedRun& run : plan.runs) {
    const RunRecord& rec = records[static_cast<std::size_t>(run.id)];
    const Case& cs = plan.cases[static_cast<std::size_t>(run.case_id)];
    csv += std::to_string(run.id) + "," + std::to_string(run.case_id) + "," + plan.sweep.groups[cs.group].name + "," +
           std::to_string(cs.sample) + "," + plan.sweep.controllers[run.controller];
    for (const auto& col : plan.columns) field(csvField(valueOf(cs, col)));
    csv += std::string(",") + (rec.finished ? "1" : "0") + "," + csvField(rec.error) + "," +
           (rec.waypoints_accepted ? "1" : "0") + "," + std::to_string(rec.physics_warnings);
    const std::vector<std::string> mv = rec.finished && rec.error.empty() ? metricValues(rec.metrics)
                                                                          : std::vector<std::string>(metricColumns().size());
    for (const auto& v : mv) field(v);
    std::string failed, notes;
    for (Criterion c : kCriteria) {
      const Verdict& v = at(rec.verdicts, c);
      field(std::string(rec.finished ? outcomeName(v.outcome) : ""));
      field(num(v.value));
      if (v.outcome == Outcome::Fail) {
        if (!failed.empty()) failed += ' ';
        failed += criterionName(c);
        if (!notes.empty()) notes += "; ";
        notes += criterionName(c);
        notes += ": ";
        notes += v.note;
      }
    }
    csv += "," + failed + "," + csvField(notes) + "," + (written.count(run.id) ? scenarioPath(plan, run) : "") + "\n";
  }
  writeFile(fs::path(dir) / "runs.csv", csv);

  // timing.csv: what depends on the machine.
  std::string timing = "run,controller,wall_time,real_time_factor,mpc_solve_us_median,mpc_solve_us_max,tg_solve_ms_max\n";
  for (const PlannedRun& run : plan.runs) {
    const RunRecord& rec = records[static_cast<std::size_t>(run.id)];
    if (!rec.finished) continue;
    const sim::Metrics& m = rec.metrics;
    timing += std::to_string(run.id) + "," + plan.sweep.controllers[run.controller] + "," + num(rec.wall_time) + "," +
              num(m.real_time_factor) + "," + opt(m.mpc_solve_us_median) + "," + opt(m.mpc_solve_us_max) + "," +
              opt(m.tg_solve_ms_max) + "\n";
  }
  writeFile(fs::path(dir) / "timing.csv", timing);

  // The scenario files.
  for (int id : summary.written) {
    const PlannedRun& run = plan.runs[static_cast<std::size_t>(id)];
    writeFile(fs::path(dir) / scenarioPath(plan, run), run.scenario_yaml);
  }

  // summary.json
  Json j;
  j["sweep"] = plan.sweep.path;
  j["name"] = plan.sweep.name;
  j["description"] = plan.sweep.description;
  j["command"] = command;
  j["seed"] = plan.sweep.seed;
  j["cases"] = plan.cases.size();
  j["runs"] = summary.runs;
  j["finished"] = summary.finished;
  j["interrupted"] = summary.interrupted;
  j["jobs"] = summary.jobs;
  j["elapsed_s"] = summary.elapsed;
  j["controllers"] = plan.sweep.controllers;
  j["baseline"] = plan.sweep.baseline;
  Json groups = Json::array();
  for (const Group& g : plan.sweep.groups) {
    std::size_t n = 0;
    for (const Case& c : plan.cases) n += plan.sweep.groups[c.group].name == g.name ? 1 : 0;
    groups.push_back({{"name", g.name}, {"base", g.base}, {"cases", n}});
  }
  j["groups"] = groups;
  j["criteria"] = settingsJson(plan.sweep.criteria);
  Json rates, worst;
  for (const ControllerTally& t : summary.controllers) {
    Json r, w;
    for (Criterion c : kCriteria) {
      const CriterionTally& ct = t.criteria[static_cast<std::size_t>(c)];
      r[std::string(criterionName(c))] = {
          {"applies", ct.applies}, {"passed", ct.passed}, {"failed", ct.failed},
          {"rate", ct.applies ? Json(static_cast<double>(ct.passed) / static_cast<double>(ct.applies)) : Json(nullptr)}};
      Json list = Json::array();
      for (int id : ct.worst) list.push_back(runJson(plan, records, id, c, dir));
      w[std::string(criterionName(c))] = list;
    }
    r["all"] = {{"applies", t.finished},
                {"passed", t.all_passed},
                {"failed", t.finished - t.all_passed},
                {"rate", t.finished ? Json(static_cast<double>(t.all_passed) / static_cast<double>(t.finished)) : Json(nullptr)}};
    rates[t.name] = r;
    worst[t.name] = w;
  }
  j["pass_rates"] = rates;
  j["worst"] = worst;
  Json plots = Json::array();
  for (const PlotSpec& p : plan.sweep.plots) plots.push_back({{"x", p.x}, {"y", p.y}});
  j["plots"] = plots;
  writeFile(fs::path(dir) / "summary.json", j.dump(2) + "\n");
}

void printSummary(std::ostream& out, const SweepPlan& plan, const std::vector<RunRecord>& records,
                  const SweepSummary& summary, const std::string& dir) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-20s", "criterion");
  out << buf;
  for (const ControllerTally& t : summary.controllers) {
    std::snprintf(buf, sizeof buf, " %22s", (t.name + " pass/applies").c_str());
    out << buf;
  }
  out << "\n";
  const auto row = [&](const std::string& name, auto&& cell) {
    std::snprintf(buf, sizeof buf, "%-20s", name.c_str());
    out << buf;
    for (const ControllerTally& t : summary.controllers) {
      const auto [p, a] = cell(t);
      std::snprintf(buf, sizeof buf, " %13s %8s", (std::to_string(p) + "/" + std::to_string(a)).c_str(), rate(p, a).c_str());
      out << buf;
    }
    out << "\n";
  };
  for (Criterion c : kCriteria) {
    row(std::string(criterionName(c)), [&](const ControllerTally& t) {
      const CriterionTally& ct = t.criteria[static_cast<std::size_t>(c)];
      return std::pair<std::size_t, std::size_t>(ct.passed, ct.applies);
    });
  }
  row("all criteria", [](const ControllerTally& t) { return std::pair<std::size_t, std::size_t>(t.all_passed, t.finished); });
  for (const ControllerTally& t : summary.controllers) {
    bool header = false;
    for (Criterion c : kCriteria) {
      const CriterionTally& ct = t.criteria[static_cast<std::size_t>(c)];
      if (ct.failed == 0 || ct.worst.empty()) continue;
      if (!header) {
        out << "worst " << t.name << " runs (re-run one with `slung sim FILE`):\n";
        header = true;
      }
      const int id = ct.worst.front();
      const PlannedRun& run = plan.runs[static_cast<std::size_t>(id)];
      const Verdict& v = at(records[static_cast<std::size_t>(id)].verdicts, c);
      std::snprintf(buf, sizeof buf, "  %-18s %3zu failing; worst: %s", std::string(criterionName(c)).c_str(), ct.failed,
                    v.note.empty() ? num(v.value).c_str() : v.note.c_str());
      out << buf << "\n    " << (fs::path(dir) / scenarioPath(plan, run)).string() << "\n";
    }
  }
}

std::string makeSweepPlots(const std::string& dir, const std::string& executable) {
  std::vector<fs::path> candidates = {fs::path(SLUNG_SOURCE_DIR) / "scripts/plot_sweep.py"};
  if (!executable.empty()) {
    const fs::path d = fs::path(executable).parent_path();
    candidates.push_back(d / "../../scripts/plot_sweep.py");
    candidates.push_back(d / "../share/slung/scripts/plot_sweep.py");
  }
  std::string script;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) { script = c.lexically_normal().string(); break; }
  }
  if (script.empty()) return "scripts/plot_sweep.py not found";
  const char* python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = std::string(python) + " " + shellQuote(script) + " " + shellQuote(dir) + " >/dev/null";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return "the plot script failed (exit status " + std::to_string(rc) + "): " + cmd;
  return "";
}

}  // namespace slung::sweep
