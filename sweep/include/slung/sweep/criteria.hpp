#pragma once
// The envelope's pass/fail criteria, judged on one finished run (its scenario, log and metrics).
// Every criterion, its window and why its threshold is what it is: docs/sweep.md. Each verdict is
// "not applicable" where the criterion says nothing about the run (e.g. settling on a figure-8),
// so a pass rate is over the runs it applies to.
#include "slung/sim/runner.hpp"
#include "slung/sim/scenario.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace slung::sweep {

enum class Criterion {
  NoNanNoCrash,     ///< the run completes, finite commands, sane physics, UAV above the ground
  NeverMovesAway,   ///< on a move: distance to the final target ≤ initial distance + margin
  QuietStartHold,   ///< from hover at rest: swing ≤ hold_swing before the target first moves
  QuietStartEntry,  ///< periodic reference: the first seconds swing no more than steady flight
  PeakSwing,        ///< swing ≤ max when the reference is feasible at the generator's limits
  Settling,         ///< on a step: settle time ≤ ratio × the baseline's on the same case
  OnTime,           ///< a feasible timed waypoint is reached within `lateness` of its time
  SteadyError,      ///< mean |p − target| over the final window < max, in the wind range
  Thrust,           ///< commanded thrust never above the rotors' capacity
};
inline constexpr std::size_t kCriterionCount = 9;
inline constexpr std::array<Criterion, kCriterionCount> kCriteria = {
    Criterion::NoNanNoCrash, Criterion::NeverMovesAway, Criterion::QuietStartHold,
    Criterion::QuietStartEntry, Criterion::PeakSwing, Criterion::Settling,
    Criterion::OnTime, Criterion::SteadyError, Criterion::Thrust};

/// Key of a criterion in sweep files, runs.csv and summary.json, e.g. "peak_swing".
std::string_view criterionName(Criterion c);
/// What its value is, with the unit, e.g. "peak swing [rad]".
std::string_view criterionValueName(Criterion c);

/// Thresholds and windows, configurable per sweep (`criteria:`); defaults from issue 11.
struct CriteriaSettings {
  std::array<bool, kCriterionCount> enabled = {true, true, true, true, true, true, true, true, true};
  double away_margin = 0.2;       ///< NeverMovesAway [m]
  double hold_swing = 0.05;       ///< QuietStartHold [rad]
  double hold_window = 5.0;       ///< QuietStartHold window when the target never moves [s]
  double entry_window = 2.5;      ///< QuietStartEntry: "the first seconds" [s]
  double entry_margin = 0.02;     ///< QuietStartEntry: allowed excess over steady flight [rad]
  double swing_max = 0.35;        ///< PeakSwing [rad]
  double settle_ratio = 0.5;      ///< Settling [-]
  double lateness = 0.5;          ///< OnTime [s]
  double reach_tolerance = 0.1;   ///< OnTime: "reached" = UAV within this of the waypoint [m]
  double steady_max = 0.05;       ///< SteadyError [m]
  double steady_window = 10.0;    ///< SteadyError: the final window [s]
  double steady_still = 5.0;      ///< SteadyError: target still this long before the window [s]
  double wind_max = 7.0;          ///< SteadyError: the wind range's upper end [m/s]
  double thrust_capacity = 0.0;   ///< Thrust [N]; 0: the plant's rotors (count × max thrust)
  bool on(Criterion c) const { return enabled[static_cast<std::size_t>(c)]; }
};

/// The limits "feasible" is judged against: the trajectory generator's (vehicle file
/// `generator:` section) and the true plant's thrust.
struct Limits {
  double tilt_max = 0.3;          ///< [rad]
  double speed_max = 4.0;         ///< horizontal [m/s]
  double vz_nominal = 1.5;        ///< vertical [m/s]
  double yaw_rate_max = 1.0;      ///< [rad/s]
  double thrust_capacity = 38.0;  ///< rotors × max rotor thrust of the true plant [N]
};
/// The generator's limits from `vehicle_file` (defaults without one) and the thrust capacity of
/// `scenario.plant` (or `settings.thrust_capacity` when set).
Limits limitsFor(const sim::Scenario& scenario, const std::string& vehicle_file,
                 const CriteriaSettings& settings);

/// Whether the reference can be flown within the limits (docs/sweep.md, "Feasible").
struct Feasibility {
  bool reference = false;        ///< the whole reference
  std::vector<bool> waypoints;   ///< per waypoint (Waypoints references): its time is feasible
  std::string why;               ///< the first reason it is not
};
Feasibility feasibility(const sim::Scenario& scenario, const Limits& limits);

enum class Outcome { NotApplicable, Pass, Fail };
std::string_view outcomeName(Outcome o);  ///< "n/a", "pass", "fail"

struct Verdict {
  Outcome outcome = Outcome::NotApplicable;
  /// The measured value (criterionValueName), +inf for "never" (never settles, never reached),
  /// NaN when not measured. Pass iff value ≤ limit (< for SteadyError).
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
  std::string note;  ///< why it failed or does not apply, for people
};
using Verdicts = std::array<Verdict, kCriterionCount>;
inline Verdict& at(Verdicts& v, Criterion c) { return v[static_cast<std::size_t>(c)]; }
inline const Verdict& at(const Verdicts& v, Criterion c) { return v[static_cast<std::size_t>(c)]; }

/// Every criterion but Settling (which needs the baseline's run: judgeSettling).
Verdicts evaluateRun(const sim::Scenario& scenario, const sim::Result& result, const Limits& limits,
                     const CriteriaSettings& settings);
/// A run that raised `error` instead of finishing: NoNanNoCrash fails, the rest do not apply.
Verdicts evaluateCrash(const std::string& error);
/// Settling of a run with settle time `settle` against the baseline's `baseline_settle` on the
/// same case; `is_baseline`: the run is the baseline itself (not applicable).
Verdict judgeSettling(const sim::Scenario& scenario, const std::optional<double>& settle,
                      const std::optional<double>& baseline_settle, bool baseline_ran,
                      bool is_baseline, const CriteriaSettings& settings);

/// Reference shapes the criteria tell apart (docs/sweep.md).
/// Time the target first moves away from where the vehicle starts [s]; +inf if it never does.
double firstMoveTime(const sim::Scenario& scenario);
/// A step: the target jumps (no preview, or a step's rise) and the timing is the controller's.
bool isStep(const sim::Scenario& scenario);
/// A move: every waypoint is at the start or at the final target, and they differ.
bool isMove(const sim::Scenario& scenario);

}  // namespace slung::sweep
