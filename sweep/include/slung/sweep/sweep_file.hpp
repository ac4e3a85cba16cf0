#pragma once
// Sweep files (sweeps/*.yaml): a base scenario, the scenario keys to vary — each a list (grid) or
// a range with a distribution (Monte-Carlo) — the controllers to fly every case with, and the
// criteria's thresholds. Read strictly, like every slung file: unknown keys, wrong types, bad
// ranges and values that make an invalid scenario are errors naming the sweep file, its line
// and the key, e.g.
//   sweeps/bad.yaml:7: vary.cable_length: value 150 gives an invalid scenario: cable_length:
//   150 is out of range: must be in (0, 100] m
// The format: docs/sweep.md.
#include "slung/sweep/criteria.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace slung::sweep {

/// One scenario key set to one value: `path` is dotted, with [i] into sequences
/// ("reference.points[1].t"); `yaml` is the value as YAML text.
struct Assignment {
  std::string path;
  std::string yaml;
  int line = 0;       ///< in the sweep file
  std::string where;  ///< the sweep file's key, e.g. "vary.cable_length" (for messages)
};

/// One value of a variable: its label in runs.csv and the keys it sets.
struct Choice {
  std::string label;
  std::vector<Assignment> set;
};

enum class Draw {
  Grid,        ///< every choice, in a cartesian product with the other grid variables
  Pick,        ///< one choice at random per sample
  Uniform,     ///< uniform in [lo, hi]
  LogUniform,  ///< log-uniform in [lo, hi], 0 < lo
  Normal,      ///< mean lo, standard deviation hi, clipped to [clip_lo, clip_hi]
  Integers,    ///< an integer uniform in [lo, hi]
};

struct Variable {
  std::string name;                ///< runs.csv column: the key, or the name of an option set
  std::vector<std::string> paths;  ///< keys a value sets (the variable's own, or `keys:`); empty for options
  /// Per path: the key gets scale·value + offset (`keys: {path: {scale, offset}}`; default 1, 0).
  std::vector<double> scales, offsets;
  Draw draw = Draw::Grid;
  std::vector<Choice> choices;     ///< Grid and Pick
  double lo = 0.0, hi = 0.0;       ///< range (Normal: mean, std)
  double clip_lo = -1e300, clip_hi = 1e300;  ///< Normal only
  int line = 0;
  std::string where;
  bool random() const { return draw != Draw::Grid; }
};

/// A family of cases on one base scenario (the sweep's `groups:`, or the whole sweep).
struct Group {
  std::string name = "all";
  std::string base;                ///< base scenario file (resolved path)
  int samples = 1;                 ///< Monte-Carlo draws per grid point
  std::vector<Assignment> set;     ///< fixed keys: the sweep's, then the group's
  std::vector<Variable> vary;      ///< the sweep's, then the group's
  int line = 1;
};

/// A plot of the sweep's results over two varied keys (scripts/plot_sweep.py).
struct PlotSpec {
  std::string x, y;
};

struct SweepFile {
  std::string path;                 ///< the sweep file
  std::string name;                 ///< default: the file's stem
  std::string description;
  std::vector<std::string> controllers = {"mpc", "se3"};
  std::string baseline = "se3";     ///< the settling criterion's reference controller
  std::uint64_t seed = 1;           ///< Monte-Carlo seed
  std::vector<Group> groups;
  CriteriaSettings criteria;
  std::vector<PlotSpec> plots;
};

/// Reads a sweep file (its structure only: sweep_cases.hpp builds and checks the scenarios).
/// Throws io::YamlError.
SweepFile loadSweep(const std::string& path);
/// The same from text; `name` stands for the file in messages, `base_dir` resolves `base:`.
SweepFile parseSweep(const std::string& text, const std::string& name, const std::string& base_dir);

}  // namespace slung::sweep
