#include "slung/sweep/sweep_file.hpp"

#include "slung/io/yaml_reader.hpp"
#include "slung/sim/controller_factory.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace slung::sweep {
namespace {

using io::YamlMap;
namespace fs = std::filesystem;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string formatNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string emit(const YAML::Node& n) {
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

/// A scenario key path: names joined by '.', each optionally followed by [i] indices.
bool validPath(const std::string& p) {
  if (p.empty()) return false;
  std::size_t i = 0;
  while (i < p.size()) {
    const std::size_t name_start = i;
    while (i < p.size() && (std::isalnum(static_cast<unsigned char>(p[i])) || p[i] == '_')) ++i;
    if (i == name_start) return false;
    while (i < p.size() && p[i] == '[') {
      const std::size_t digits = ++i;
      while (i < p.size() && std::isdigit(static_cast<unsigned char>(p[i]))) ++i;
      if (i == digits || i >= p.size() || p[i] != ']') return false;
      ++i;
    }
    if (i == p.size()) return true;
    if (p[i] != '.') return false;
    ++i;
    if (i == p.size()) return false;
  }
  return true;
}

/// The path with every all-digit name written as an index: "a.0.b" -> "a[0].b" (a list index
/// without brackets, which YAML's flow style does not allow in plain text).
std::string canonicalPath(const std::string& p) {
  std::string out;
  std::size_t i = 0;
  while (i <= p.size()) {
    const std::size_t j = std::min(p.find('.', i), p.size());
    const std::string seg = p.substr(i, j - i);
    const bool index = !seg.empty() && std::all_of(seg.begin(), seg.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c));
    });
    if (index && !out.empty()) {
      out += "[" + seg + "]";
    } else {
      if (!out.empty()) out += '.';
      out += seg;
    }
    i = j + 1;
  }
  return out;
}

/// Checks a key path and returns it in canonical form.
std::string requirePath(const YamlMap& m, const std::string& key, const std::string& path) {
  const std::string p = canonicalPath(path);
  if (!validPath(p)) {
    m.fail(key, "'" + path + "' is not a scenario key: names joined by '.', with [i] (or .i) into lists, "
                "e.g. reference.points[1].t");
  }
  return p;
}

/// Rejects a key given twice in a mapping whose keys are free (scenario paths, labels).
void noDuplicates(const YamlMap& m) {
  std::set<std::string> seen;
  for (const std::string& k : m.keys()) {
    if (!seen.insert(k).second) m.fail(k, "duplicate key");
  }
}

/// [lo, hi] from a two-number list, finite, lo <= hi.
std::pair<double, double> range(const YamlMap& m, const std::string& key) {
  const auto v = m.get<std::vector<double>>(key);
  if (v.size() != 2) m.fail(key, "expected [lo, hi], got " + std::to_string(v.size()) + " numbers");
  if (!std::isfinite(v[0]) || !std::isfinite(v[1])) m.fail(key, "both ends must be finite");
  if (v[0] > v[1]) m.fail(key, "[" + fmt(v[0]) + ", " + fmt(v[1]) + "]: lo must not exceed hi");
  return {v[0], v[1]};
}

/// Labelled option sets: {label: {key: value, ...}, ...}.
std::vector<Choice> readOptions(const YamlMap& parent, const std::string& key, const std::string& where) {
  const YamlMap opts = parent.map(key);
  noDuplicates(opts);
  std::vector<Choice> out;
  for (const std::string& label : opts.keys()) {
    const YamlMap keys = opts.map(label);
    noDuplicates(keys);
    Choice c;
    c.label = label;
    for (const std::string& p : keys.keys()) {
      c.set.push_back({requirePath(keys, p, p), keys.yaml(p), keys.line(p), where + "." + label + "." + p});
    }
    if (c.set.empty()) opts.fail(label, "sets no key: give {key: value, ...}");
    out.push_back(std::move(c));
  }
  if (out.empty()) parent.fail(key, "needs at least one option");
  return out;
}

bool identity(const Variable& v) {
  for (std::size_t i = 0; i < v.paths.size(); ++i) {
    if (v.scales[i] != 1.0 || v.offsets[i] != 0.0) return false;
  }
  return true;
}

/// List items as choices setting every path of `v` (scaled and offset when `keys:` says so).
std::vector<Choice> readList(const YamlMap& parent, const std::string& key, const Variable& v) {
  const YAML::Node list = YAML::Load(parent.yaml(key));
  std::vector<Choice> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Choice c;
    c.label = emit(list[i]);
    double x = 0.0;
    if (!identity(v) && !(list[i].IsScalar() && YAML::convert<double>::decode(list[i], x) && std::isfinite(x))) {
      parent.fail(key, "entry " + c.label + " is not a number: keys with scale or offset need numbers");
    }
    for (std::size_t k = 0; k < v.paths.size(); ++k) {
      c.set.push_back({v.paths[k], identity(v) ? c.label : formatNumber(v.scales[k] * x + v.offsets[k]),
                       parent.line(key), v.where});
    }
    out.push_back(std::move(c));
  }
  if (out.empty()) parent.fail(key, "an empty list: give at least one value");
  return out;
}

/// `keys:` — a list of scenario keys (each gets the value), or {key: {scale, offset}, ...}.
void readKeys(const YamlMap& m, Variable& v) {
  if (m.kind("keys") == YamlMap::Kind::Map) {
    const YamlMap keys = m.map("keys");
    noDuplicates(keys);
    for (const std::string& p : keys.keys()) {
      const std::string path = requirePath(keys, p, p);
      double scale = 1.0, offset = 0.0;
      if (keys.kind(p) == YamlMap::Kind::Map) {
        const YamlMap t = keys.map(p);
        t.allowOnly({"scale", "offset"});
        scale = t.get<double>("scale", 1.0);
        offset = t.get<double>("offset", 0.0);
        if (!std::isfinite(scale) || !std::isfinite(offset)) t.failHere("scale and offset must be finite");
      } else if (keys.kind(p) != YamlMap::Kind::Null) {
        keys.fail(p, "expected {scale: a, offset: b} (the key gets a·value + b) or nothing");
      }
      v.paths.push_back(path);
      v.scales.push_back(scale);
      v.offsets.push_back(offset);
    }
  } else {
    v.paths = m.get<std::vector<std::string>>("keys");
    for (auto& p : v.paths) p = requirePath(m, "keys", p);
    v.scales.assign(v.paths.size(), 1.0);
    v.offsets.assign(v.paths.size(), 0.0);
  }
  if (v.paths.empty()) m.fail("keys", "needs at least one scenario key");
}

Variable readVariable(const YamlMap& vary, const std::string& key) {
  Variable v;
  v.name = key;
  v.line = vary.line(key);
  v.where = vary.path(key);
  const YamlMap::Kind kind = vary.kind(key);
  if (kind == YamlMap::Kind::Sequence) {
    v.paths = {requirePath(vary, key, key)};
    v.scales = {1.0};
    v.offsets = {0.0};
    v.draw = Draw::Grid;
    v.choices = readList(vary, key, v);
    return v;
  }
  if (kind != YamlMap::Kind::Map) {
    vary.fail(key, "expected a list of values (a grid) or a mapping with one of values, uniform, log_uniform, "
                   "normal, integers, pick, options");
  }
  const YamlMap m = vary.map(key);
  m.allowOnly({"values", "uniform", "log_uniform", "normal", "clip", "integers", "pick", "options", "keys"});
  const char* kinds[] = {"values", "uniform", "log_uniform", "normal", "integers", "pick", "options"};
  int given = 0;
  std::string which;
  for (const char* k : kinds) {
    if (m.has(k)) { ++given; which = k; }
  }
  if (given != 1) {
    m.failHere("give exactly one of values, uniform, log_uniform, normal, integers, pick, options (got " +
               std::to_string(given) + ")");
  }
  if (m.has("clip") && which != "normal") m.fail("clip", "only for normal");
  const bool sets_numbers = which != "options" && !(which == "pick" && m.kind("pick") == YamlMap::Kind::Map);
  if (m.has("keys")) {
    if (!sets_numbers) m.fail("keys", "only for values, not for labelled options (they name their keys)");
    readKeys(m, v);
  } else if (sets_numbers) {
    v.paths = {requirePath(vary, key, key)};
    v.scales = {1.0};
    v.offsets = {0.0};
  }
  if (which == "values") {
    if (m.kind("values") != YamlMap::Kind::Sequence) m.fail("values", "expected a list");
    v.draw = Draw::Grid;
    v.choices = readList(m, "values", v);
  } else if (which == "options") {
    if (m.kind("options") != YamlMap::Kind::Map) m.fail("options", "expected {label: {key: value, ...}, ...}");
    v.draw = Draw::Grid;
    v.choices = readOptions(m, "options", v.where);
  } else if (which == "pick") {
    v.draw = Draw::Pick;
    v.choices = m.kind("pick") == YamlMap::Kind::Map ? readOptions(m, "pick", v.where) : readList(m, "pick", v);
  } else if (which == "uniform") {
    v.draw = Draw::Uniform;
    std::tie(v.lo, v.hi) = range(m, "uniform");
  } else if (which == "log_uniform") {
    v.draw = Draw::LogUniform;
    std::tie(v.lo, v.hi) = range(m, "log_uniform");
    if (!(v.lo > 0.0)) m.fail("log_uniform", "lo = " + fmt(v.lo) + ": must be > 0");
  } else if (which == "normal") {
    v.draw = Draw::Normal;
    const auto p = m.get<std::vector<double>>("normal");
    if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1]) || p[1] < 0.0) {
      m.fail("normal", "expected [mean, std] with std >= 0");
    }
    v.lo = p[0];
    v.hi = p[1];
    if (m.has("clip")) std::tie(v.clip_lo, v.clip_hi) = range(m, "clip");
  } else {
    v.draw = Draw::Integers;
    std::tie(v.lo, v.hi) = range(m, "integers");
    const double big = 9007199254740992.0;  // 2^53: every integer below is exact
    if (v.lo != std::floor(v.lo) || v.hi != std::floor(v.hi) || std::abs(v.lo) > big || std::abs(v.hi) > big) {
      m.fail("integers", "expected two integers [lo, hi]");
    }
  }
  return v;
}

/// Reads `set:` and `vary:` of one scope (the sweep's or a group's) into `g`, rejecting a key
/// varied twice, or set and varied in the same scope.
void readScope(const YamlMap& m, Group& g, std::set<std::string>& varied) {
  std::set<std::string> set_here;
  if (auto s = m.optionalMap("set")) {
    noDuplicates(*s);
    for (const std::string& key : s->keys()) {
      const std::string p = requirePath(*s, key, key);
      // Every `set` is applied before every `vary`: setting a key varied above would do nothing.
      if (varied.count(p)) s->fail(key, "is varied for the whole sweep: a group cannot set it");
      g.set.push_back({p, s->yaml(key), s->line(key), s->path(key)});
      set_here.insert(p);
    }
  }
  if (auto v = m.optionalMap("vary")) {
    noDuplicates(*v);
    for (const std::string& k : v->keys()) {
      Variable var = readVariable(*v, k);
      for (const auto& g_var : g.vary) {
        if (g_var.name == var.name) v->fail(k, "is varied twice (also at line " + std::to_string(g_var.line) + ")");
      }
      for (const auto& p : var.paths) {
        if (!varied.insert(p).second) v->fail(k, "'" + p + "' is varied twice");
        if (set_here.count(p)) v->fail(k, "'" + p + "' is both set and varied here");
      }
      g.vary.push_back(std::move(var));
    }
  }
}

int readSamples(const YamlMap& m, int fallback) {
  const int n = m.get<int>("samples", fallback);
  if (n < 1 || n > 100000) m.fail("samples", std::to_string(n) + " is out of range: must be in [1, 100000]");
  return n;
}

std::string readBase(const YamlMap& m, const std::string& base_dir) {
  const fs::path p(m.get<std::string>("base"));
  const std::string path = (p.is_absolute() ? p : fs::path(base_dir) / p).lexically_normal().string();
  if (!fs::exists(path)) m.fail("base", "scenario file '" + path + "' does not exist");
  return path;
}

void readCriteria(const YamlMap& c, CriteriaSettings& s) {
  std::vector<std::string_view> names;
  for (Criterion k : kCriteria) names.push_back(criterionName(k));
  c.allowOnly(names);
  const auto number = [](const YamlMap& m, const char* key, double& out, double lo, double hi, const char* unit) {
    out = m.get<double>(key, out);
    if (!(std::isfinite(out) && out >= lo && out <= hi)) {
      m.fail(key, fmt(out) + " is out of range: must be in [" + fmt(lo) + ", " + fmt(hi) + "] " + unit);
    }
  };
  for (Criterion k : kCriteria) {
    const std::string name(criterionName(k));
    const auto m = c.optionalMap(name);
    if (!m) continue;
    bool& on = s.enabled[static_cast<std::size_t>(k)];
    on = m->get<bool>("enabled", on);
    switch (k) {
      case Criterion::NoNanNoCrash:
        m->allowOnly({"enabled"});
        break;
      case Criterion::NeverMovesAway:
        m->allowOnly({"enabled", "margin"});
        number(*m, "margin", s.away_margin, 0.0, 100.0, "m");
        break;
      case Criterion::QuietStartHold:
        m->allowOnly({"enabled", "max", "window"});
        number(*m, "max", s.hold_swing, 0.0, 1.5, "rad");
        number(*m, "window", s.hold_window, 0.01, 3600.0, "s");
        break;
      case Criterion::QuietStartEntry:
        m->allowOnly({"enabled", "window", "margin"});
        number(*m, "window", s.entry_window, 0.01, 3600.0, "s");
        number(*m, "margin", s.entry_margin, 0.0, 1.5, "rad");
        break;
      case Criterion::PeakSwing:
        m->allowOnly({"enabled", "max"});
        number(*m, "max", s.swing_max, 0.0, 1.5, "rad");
        break;
      case Criterion::Settling:
        m->allowOnly({"enabled", "ratio"});
        number(*m, "ratio", s.settle_ratio, 0.0, 100.0, "");
        break;
      case Criterion::OnTime:
        m->allowOnly({"enabled", "lateness", "tolerance"});
        number(*m, "lateness", s.lateness, 0.0, 3600.0, "s");
        number(*m, "tolerance", s.reach_tolerance, 0.001, 100.0, "m");
        break;
      case Criterion::SteadyError:
        m->allowOnly({"enabled", "max", "window", "still", "wind_max"});
        number(*m, "max", s.steady_max, 0.0, 100.0, "m");
        number(*m, "window", s.steady_window, 0.01, 3600.0, "s");
        number(*m, "still", s.steady_still, 0.0, 3600.0, "s");
        number(*m, "wind_max", s.wind_max, 0.0, 100.0, "m/s");
        break;
      case Criterion::Thrust:
        m->allowOnly({"enabled", "capacity"});
        number(*m, "capacity", s.thrust_capacity, 0.0, 1e5, "N (0: the plant's rotors)");
        break;
    }
  }
}

SweepFile read(const io::YamlFile& file, const std::string& base_dir) {
  const YamlMap root = file.root();
  root.allowOnly({"name", "description", "base", "controllers", "baseline", "seed", "samples", "set", "vary",
                  "groups", "criteria", "plots"});
  SweepFile sw;
  sw.path = file.file();
  sw.name = root.get<std::string>("name", fs::path(file.file()).stem().string());
  sw.description = root.get<std::string>("description", "");
  if (sw.name.empty() || !std::all_of(sw.name.begin(), sw.name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
      })) {
    root.fail("name", "'" + sw.name + "': letters, digits, '_' and '-' only (it names files)");
  }

  sw.controllers = root.get<std::vector<std::string>>("controllers", sw.controllers);
  if (sw.controllers.empty()) root.fail("controllers", "needs at least one controller");
  const auto known = sim::controllerNames();
  for (std::size_t i = 0; i < sw.controllers.size(); ++i) {
    const std::string& c = sw.controllers[i];
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      root.fail("controllers", "'" + c + "' is not a controller: allowed are " + sim::controllerNameList());
    }
    if (std::find(sw.controllers.begin(), sw.controllers.begin() + static_cast<long>(i), c) !=
        sw.controllers.begin() + static_cast<long>(i)) {
      root.fail("controllers", "'" + c + "' is listed twice");
    }
  }
  sw.baseline = root.get<std::string>("baseline", sw.baseline);
  const int seed = root.get<int>("seed", 1);
  if (seed < 0) root.fail("seed", std::to_string(seed) + " is out of range: must be >= 0");
  sw.seed = static_cast<std::uint64_t>(seed);
  if (auto c = root.optionalMap("criteria")) readCriteria(*c, sw.criteria);
  if (sw.criteria.on(Criterion::Settling) &&
      std::find(sw.controllers.begin(), sw.controllers.end(), sw.baseline) == sw.controllers.end()) {
    root.fail(root.has("baseline") ? "baseline" : "controllers",
              "the settling criterion needs the baseline '" + sw.baseline +
                  "' among the controllers (or criteria: {settling: {enabled: false}})");
  }

  const int top_samples = readSamples(root, 1);
  Group top;
  top.line = 1;
  std::set<std::string> top_varied;
  readScope(root, top, top_varied);
  const bool top_random = std::any_of(top.vary.begin(), top.vary.end(), [](const Variable& v) { return v.random(); });
  std::string top_base;
  if (root.has("base")) top_base = readBase(root, base_dir);

  if (root.has("groups")) {
    std::set<std::string> names;
    for (const YamlMap& gm : root.maps("groups")) {
      gm.allowOnly({"name", "description", "base", "samples", "set", "vary"});
      Group g = top;
      g.line = gm.line();
      g.name = gm.get<std::string>("name");
      if (g.name.empty() || !std::all_of(g.name.begin(), g.name.end(), [](char ch) {
            return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
          })) {
        gm.fail("name", "'" + g.name + "': letters, digits, '_' and '-' only");
      }
      if (!names.insert(g.name).second) gm.fail("name", "'" + g.name + "' names two groups");
      g.base = gm.has("base") ? readBase(gm, base_dir) : top_base;
      if (g.base.empty()) gm.failHere("needs a base scenario (base: here or at the top of the file)");
      std::set<std::string> varied = top_varied;
      readScope(gm, g, varied);
      const bool random = std::any_of(g.vary.begin(), g.vary.end(), [](const Variable& v) { return v.random(); });
      if (gm.has("samples")) {
        g.samples = readSamples(gm, 1);
        if (g.samples > 1 && !random) {
          gm.fail("samples", std::to_string(g.samples) + " draws of a group with no random key would be the same case " +
                                 std::to_string(g.samples) + " times");
        }
      } else {
        g.samples = random ? top_samples : 1;
      }
      sw.groups.push_back(std::move(g));
    }
    if (sw.groups.empty()) root.fail("groups", "needs at least one group");
  } else {
    if (top_base.empty()) root.fail("base", "missing required key");
    top.base = top_base;
    top.samples = top_samples;
    sw.groups.push_back(std::move(top));
  }
  if (top_samples > 1 && !top_random &&
      std::none_of(sw.groups.begin(), sw.groups.end(), [](const Group& g) {
        return std::any_of(g.vary.begin(), g.vary.end(), [](const Variable& v) { return v.random(); });
      })) {
    root.fail("samples", std::to_string(top_samples) + " draws without a random key would repeat the same cases");
  }

  if (root.has("plots")) {
    for (const YamlMap& p : root.maps("plots")) {
      p.allowOnly({"x", "y"});
      PlotSpec spec{p.get<std::string>("x"), p.get<std::string>("y")};
      for (const std::string* axis : {&spec.x, &spec.y}) {
        bool found = false;
        for (const auto& g : sw.groups) {
          for (const auto& v : g.vary) found = found || v.name == *axis;
        }
        if (!found) p.fail(axis == &spec.x ? "x" : "y", "'" + *axis + "' is not a varied key of this sweep");
      }
      sw.plots.push_back(spec);
    }
  }
  return sw;
}

}  // namespace

SweepFile loadSweep(const std::string& path) {
  return read(io::YamlFile::load(path), fs::path(path).parent_path().string());
}

SweepFile parseSweep(const std::string& text, const std::string& name, const std::string& base_dir) {
  return read(io::YamlFile::parse(text, name), base_dir);
}

}  // namespace slung::sweep
