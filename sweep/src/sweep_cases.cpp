#include "slung/sweep/sweep_cases.hpp"

#include "slung/io/yaml_reader.hpp"
#include "slung/sweep/sampling.hpp"
#include "yaml_edit.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace slung::sweep {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kMaxRuns = 100000;

std::string number(double v, bool integer) {
  char buf[40];
  std::snprintf(buf, sizeof buf, integer ? "%.0f" : "%.6g", v);
  return buf;
}

/// A random variable's next value; rounded as it is printed, so the text is the value.
double drawNumber(const Variable& v, Rng& rng) {
  double x = 0.0;
  switch (v.draw) {
    case Draw::Uniform: x = v.lo + (v.hi - v.lo) * rng.uniform(); break;
    case Draw::LogUniform: x = std::exp(std::log(v.lo) + (std::log(v.hi) - std::log(v.lo)) * rng.uniform()); break;
    case Draw::Normal: x = std::clamp(v.lo + v.hi * rng.normal(), v.clip_lo, v.clip_hi); break;
    case Draw::Integers:
      return static_cast<double>(rng.integer(static_cast<std::int64_t>(v.lo), static_cast<std::int64_t>(v.hi)));
    default: return 0.0;
  }
  return std::stod(number(x, false));
}

/// What a drawn `x` sets each of the variable's keys to.
std::vector<Assignment> assignmentsOf(const Variable& v, double x) {
  std::vector<Assignment> out;
  for (std::size_t k = 0; k < v.paths.size(); ++k) {
    const double y = v.scales[k] * x + v.offsets[k];
    const bool integer = v.draw == Draw::Integers && y == std::floor(y);
    out.push_back({v.paths[k], number(y, integer), v.line, v.where});
  }
  return out;
}

/// What one case applies: the assignments in order, and the values for runs.csv.
struct Applied {
  std::vector<Assignment> set;
  std::vector<std::pair<std::string, std::string>> values;
};

[[noreturn]] void failAt(const SweepFile& sw, int line, const std::string& where, const std::string& message) {
  throw io::YamlError(sw.path, line, where, message);
}

/// The assignment a scenario loader's error is about: the last one whose path contains the
/// error's key or is contained in it.
const Assignment* culprit(const std::vector<Assignment>& set, const std::string& key) {
  const auto within = [](const std::string& inner, const std::string& outer) {
    return inner == outer || (inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
                              (inner[outer.size()] == '.' || inner[outer.size()] == '['));
  };
  if (key.empty()) return nullptr;
  for (auto it = set.rbegin(); it != set.rend(); ++it) {
    if (within(key, it->path) || within(it->path, key)) return &*it;
  }
  return nullptr;
}

std::string valuesText(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string s;
  for (const auto& [k, v] : values) {
    if (!s.empty()) s += ", ";
    s += k;
    s += " = ";
    s += v;
  }
  return s;
}

/// Builds the case's tree from the group's base (after its `set`) and the applied values.
YAML::Node buildTree(const SweepFile& sw, const Group& g, const YAML::Node& base, const Applied& a) {
  YAML::Node tree = YAML::Clone(base);
  for (const Assignment& s : a.set) {
    try {
      detail::setPath(tree, s.path, detail::parseValue(s.yaml));
    } catch (const detail::PathError& e) {
      failAt(sw, s.line, s.where, std::string(e.what()) + " in the base scenario " + g.base);
    }
  }
  return tree;
}

/// The scenario file of a case flown by `controller`.
std::string scenarioText(const SweepFile& sw, const Group& g, const Case& c, YAML::Node tree,
                         const std::string& controller) {
  tree["name"] = caseName(sw, c.id);
  std::string head = "# Case " + std::to_string(c.id) + " of sweep " + sw.path + " (group " + g.name + ", sample " +
                     std::to_string(c.sample) + "), written by slung sweep.\n";
  if (!c.values.empty()) head += "# " + valuesText(c.values) + "\n";
  head += "# Re-run: slung sim THIS_FILE (slung compare THIS_FILE flies mpc and se3 on it).\n";
  return head + "controller: " + controller + "\n" + detail::emitYaml(tree);
}

/// Parses a run's scenario text, turning the loader's error into one at the sweep's line.
sim::ScenarioFile parseRun(const SweepFile& sw, const Group& g, std::size_t group_index, const std::string& text,
                           const Applied& a, const std::string& context) {
  try {
    return sim::parseScenario(text, caseName(sw, 0) + ".yaml", fs::path(g.base).parent_path().string());
  } catch (const io::YamlError& e) {
    const std::string what = (e.key().empty() ? "" : e.key() + ": ") + e.message();
    if (const Assignment* s = culprit(a.set, e.key())) {
      failAt(sw, s->line, s->where, "value " + s->yaml + context + " gives an invalid scenario: " + what);
    }
    failAt(sw, g.line, sw.groups.size() > 1 ? "groups[" + std::to_string(group_index) + "]" : "",
           (a.values.empty() ? std::string("the base scenario") : "the case " + valuesText(a.values)) + context +
               " gives an invalid scenario: " + what);
  } catch (const std::exception& e) {
    failAt(sw, g.line, "", "the case " + valuesText(a.values) + context + " gives an invalid scenario: " + e.what());
  }
}

}  // namespace

std::string caseName(const SweepFile& sweep, int case_id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d", case_id);
  return sweep.name + "_" + buf;
}

SweepPlan planSweep(const SweepFile& sw) {
  SweepPlan plan;
  plan.sweep = sw;
  std::map<std::string, Limits> vehicle_limits;  // the generator's limits per vehicle file
  std::size_t total = 0;
  for (std::size_t gi = 0; gi < sw.groups.size(); ++gi) {
    const Group& g = sw.groups[gi];
    // The base on its own first: its errors are its own file's.
    const sim::ScenarioFile base_file = sim::loadScenario(g.base);
    YAML::Node base = YAML::LoadFile(g.base);
    base["vehicle"] = fs::absolute(base_file.vehicle_file).lexically_normal().string();
    base.remove("controller");

    std::size_t grid = 1;
    std::vector<std::size_t> radix;
    for (const Variable& v : g.vary) {
      if (v.random()) continue;
      radix.push_back(v.choices.size());
      grid *= v.choices.size();
      if (grid > kMaxRuns) failAt(sw, v.line, v.where, "the grid has more than " + std::to_string(kMaxRuns) + " points");
    }
    total += grid * static_cast<std::size_t>(g.samples) * sw.controllers.size();
    if (total > kMaxRuns) {
      failAt(sw, g.line, "", "the sweep has more than " + std::to_string(kMaxRuns) + " runs");
    }
    for (const Variable& v : g.vary) {
      if (std::find(plan.columns.begin(), plan.columns.end(), v.name) == plan.columns.end()) plan.columns.push_back(v.name);
    }

    // The values of one case; `force` replaces one variable's value (range ends checked below).
    const auto applied = [&](std::size_t point, int sample, const Variable* force, const Choice* force_choice,
                             const double* force_value) {
      Applied a;
      a.set = g.set;
      Rng rng(caseSeed(sw.seed, g.name, point, static_cast<std::uint64_t>(sample)));
      std::size_t rest = point, digit = 0;
      std::vector<std::size_t> digits(radix.size());
      for (std::size_t k = radix.size(); k-- > 0;) {  // first grid variable varies slowest
        digits[k] = rest % radix[k];
        rest /= radix[k];
      }
      for (const Variable& v : g.vary) {
        const Choice* choice = nullptr;
        double value = 0.0;
        if (!v.random()) {
          choice = &v.choices[digits[digit++]];
        } else if (v.draw == Draw::Pick) {
          choice = &v.choices[static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(v.choices.size()) - 1))];
        } else {
          value = drawNumber(v, rng);
        }
        if (&v == force) {
          choice = force_choice;
          if (force_value) value = *force_value;
        }
        if (choice) {
          for (const Assignment& s : choice->set) a.set.push_back(s);
          a.values.emplace_back(v.name, choice->label);
        } else {
          for (Assignment& s : assignmentsOf(v, value)) a.set.push_back(std::move(s));
          a.values.emplace_back(v.name, number(value, v.draw == Draw::Integers));
        }
      }
      return a;
    };

    // The ends of every range and every choice a draw might skip, on the group's first case.
    for (const Variable& v : g.vary) {
      if (v.draw == Draw::Pick) {
        for (const Choice& c : v.choices) {
          const Applied a = applied(0, 0, &v, &c, nullptr);
          Case probe;
          probe.values = a.values;
          parseRun(sw, g, gi, scenarioText(sw, g, probe, buildTree(sw, g, base, a), sw.controllers[0]), a, "");
        }
      } else if (v.random()) {
        const bool integer = v.draw == Draw::Integers;
        std::vector<std::pair<double, const char*>> ends;
        if (v.draw == Draw::Normal) {
          if (v.clip_lo > -1e300) ends = {{v.clip_lo, " (the lower clip)"}, {v.clip_hi, " (the upper clip)"}};
        } else {
          ends = {{v.lo, " (the range's lower end)"}, {v.hi, " (the range's upper end)"}};
        }
        for (const auto& [x, label] : ends) {
          const double end = std::stod(number(x, integer));
          const Applied a = applied(0, 0, &v, nullptr, &end);
          Case probe;
          probe.values = a.values;
          parseRun(sw, g, gi, scenarioText(sw, g, probe, buildTree(sw, g, base, a), sw.controllers[0]), a, label);
        }
      }
    }

    for (std::size_t point = 0; point < grid; ++point) {
      for (int sample = 0; sample < g.samples; ++sample) {
        Case c;
        c.id = static_cast<int>(plan.cases.size());
        c.group = gi;
        c.sample = static_cast<int>(point) * g.samples + sample;
        const Applied a = applied(point, sample, nullptr, nullptr, nullptr);
        c.values = a.values;
        const YAML::Node tree = buildTree(sw, g, base, a);
        for (std::size_t k = 0; k < sw.controllers.size(); ++k) {
          PlannedRun r;
          r.id = c.id * static_cast<int>(sw.controllers.size()) + static_cast<int>(k);
          r.case_id = c.id;
          r.controller = k;
          r.scenario_yaml = scenarioText(sw, g, c, tree, sw.controllers[k]);
          r.file = parseRun(sw, g, gi, r.scenario_yaml, a, "");
          auto it = vehicle_limits.find(r.file.vehicle_file);
          if (it == vehicle_limits.end()) {
            it = vehicle_limits.emplace(r.file.vehicle_file, limitsFor(r.file.scenario, r.file.vehicle_file, sw.criteria)).first;
          }
          r.limits = it->second;
          // The thrust capacity is the plant's, which a case may change.
          r.limits.thrust_capacity = limitsFor(r.file.scenario, "", sw.criteria).thrust_capacity;
          plan.runs.push_back(std::move(r));
        }
        plan.cases.push_back(std::move(c));
      }
    }
  }
  return plan;
}

}  // namespace slung::sweep
