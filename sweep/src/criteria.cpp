#include "slung/sweep/criteria.hpp"

#include "slung/io/mpc_yaml.hpp"
#include "slung/sim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace slung::sweep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSamePoint = 1e-9;  // [m]: waypoints closer than this are the same point

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

Eigen::Vector3d startOf(const sim::Scenario& s) {
  return s.initial_position.value_or(s.reference.initialPosition());
}

Eigen::Vector3d positionOf(const sim::LogRow& r) { return {r.x, r.y, r.z}; }

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

/// Rest-to-rest time of a trapezoidal (bang-coast-bang) profile over distance d [m] with
/// acceleration a [m/s²] and speed v [m/s].
double restToRest(double d, double a, double v) {
  if (d <= 0.0) return 0.0;
  return d <= v * v / a ? 2.0 * std::sqrt(d / a) : d / v + v / a;
}

/// One leg of a Waypoints reference, from where the vehicle is at t0 to waypoint `index`.
struct Segment {
  enum class Kind { Hold, Jump, Move };
  Kind kind = Kind::Hold;
  double t0 = 0.0, t1 = 0.0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
  double yaw_change = 0.0;  // [rad], wrapped
  int index = 0;            // waypoint it ends at
  bool feasible = true;
  std::string why;
};

/// The legs of a Waypoints reference: from the start to the first waypoint (when they differ),
/// then waypoint to waypoint. A leg shorter in time than a step's rise is a jump.
std::vector<Segment> segmentsOf(const sim::Scenario& s) {
  std::vector<Segment> out;
  const auto& wps = s.reference.waypoints();
  const Eigen::Vector3d start = startOf(s);
  const auto leg = [&](double t0, const Eigen::Vector3d& p0, double yaw0, const control::Waypoint& b, int index) {
    Segment g;
    g.t0 = t0;
    g.t1 = b.t;
    g.p0 = p0;
    g.p1 = b.position;
    g.yaw_change = wrapAngle(b.yaw - yaw0);
    g.index = index;
    const bool moves = (b.position - p0).norm() > kSamePoint;
    const bool jump = b.t - t0 <= sim::Reference::kStepRise * (1.0 + 1e-6);
    g.kind = !moves ? Segment::Kind::Hold : (jump ? Segment::Kind::Jump : Segment::Kind::Move);
    out.push_back(g);
  };
  if ((wps.front().position - start).norm() > kSamePoint) leg(0.0, start, wps.front().yaw, wps.front(), 0);
  for (std::size_t i = 1; i < wps.size(); ++i) {
    leg(wps[i - 1].t, wps[i - 1].position, wps[i - 1].yaw, wps[i], static_cast<int>(i));
  }
  return out;
}

/// Marks each leg feasible or not at the limits (docs/sweep.md, "Feasible").
void judgeSegments(std::vector<Segment>& legs, const sim::Scenario& s, const Limits& L, bool tilt_ok,
                   const std::string& tilt_why) {
  const double g = s.plant.gravity;
  const double a_max = g * std::tan(L.tilt_max);
  const double T_l = s.plant.payload_mass > 0.0 ? 2.0 * M_PI * std::sqrt(s.plant.cable_length / g) : 0.0;
  for (std::size_t j = 0; j < legs.size(); ++j) {
    Segment& e = legs[j];
    const double dt = e.t1 - e.t0;
    const double t_yaw = std::abs(e.yaw_change) / L.yaw_rate_max;
    if (e.kind == Segment::Kind::Hold) {
      e.feasible = dt + 1e-9 >= t_yaw;
      if (!e.feasible) e.why = fmt("a %.2f rad heading change in %.2f s", std::abs(e.yaw_change), dt);
      continue;
    }
    if (!tilt_ok) {
      e.feasible = false;
      e.why = tilt_why;
      continue;
    }
    if (e.kind == Segment::Kind::Jump) continue;  // the controller picks the timing
    const Eigen::Vector3d d = e.p1 - e.p0;
    const double d_h = std::hypot(d.x(), d.y()), d_z = std::abs(d.z());
    const bool rest_before = j == 0 || legs[j - 1].kind != Segment::Kind::Move;
    const bool rest_after = j + 1 == legs.size() || legs[j + 1].kind == Segment::Kind::Hold;
    double need;
    if (rest_before || rest_after) {
      need = std::max(restToRest(d_h, a_max, L.speed_max), restToRest(d_z, a_max, L.vz_nominal)) + T_l;
    } else {
      need = std::max(d_h / L.speed_max, d_z / L.vz_nominal);
    }
    need = std::max(need, t_yaw);
    e.feasible = dt + 1e-9 >= need;
    if (!e.feasible) e.why = fmt("waypoint %.0f needs %.2f s", e.index, need) + fmt(" at the limits, has %.2f s", dt);
  }
}

}  // namespace

std::string_view criterionName(Criterion c) {
  switch (c) {
    case Criterion::NoNanNoCrash: return "no_nan_no_crash";
    case Criterion::NeverMovesAway: return "never_moves_away";
    case Criterion::QuietStartHold: return "quiet_start_hold";
    case Criterion::QuietStartEntry: return "quiet_start_entry";
    case Criterion::PeakSwing: return "peak_swing";
    case Criterion::Settling: return "settling";
    case Criterion::OnTime: return "on_time";
    case Criterion::SteadyError: return "steady_error";
    case Criterion::Thrust: return "thrust";
  }
  return "?";
}

std::string_view criterionValueName(Criterion c) {
  switch (c) {
    case Criterion::NoNanNoCrash: return "NaN commands";
    case Criterion::NeverMovesAway: return "farthest beyond the initial distance [m]";
    case Criterion::QuietStartHold: return "swing before the target moves [rad]";
    case Criterion::QuietStartEntry: return "first seconds' peak swing minus steady flight's [rad]";
    case Criterion::PeakSwing: return "peak swing [rad]";
    case Criterion::Settling: return "settle time / baseline's [-]";
    case Criterion::OnTime: return "worst lateness, arrival - waypoint time [s]";
    case Criterion::SteadyError: return "mean |p - target| over the final window [m]";
    case Criterion::Thrust: return "peak commanded thrust [N]";
  }
  return "?";
}

std::string_view outcomeName(Outcome o) {
  switch (o) {
    case Outcome::NotApplicable: return "n/a";
    case Outcome::Pass: return "pass";
    case Outcome::Fail: return "fail";
  }
  return "?";
}

Limits limitsFor(const sim::Scenario& scenario, const std::string& vehicle_file, const CriteriaSettings& settings) {
  Limits L;
  control::SlungControllerSettings stack;
  if (!vehicle_file.empty()) stack = io::loadMpcStackSettings(vehicle_file, stack);
  L.tilt_max = stack.generator.tilt_max;
  L.speed_max = stack.generator.speed_max;
  L.vz_nominal = stack.generator.vz_nominal;
  L.yaw_rate_max = stack.generator.yaw_rate_max;
  // The rotors of the true plant, as its mixer saturates them.
  L.thrust_capacity = settings.thrust_capacity > 0.0
                          ? settings.thrust_capacity
                          : static_cast<double>(scenario.plant.rotors().size()) * scenario.plant.rotorMaxThrust();
  return L;
}

Feasibility feasibility(const sim::Scenario& s, const Limits& L) {
  Feasibility f;
  const double g = s.plant.gravity;
  const double hover = (s.plant.uav_mass + s.plant.suspendedMass()) * g;
  const auto& wps = s.reference.waypoints();
  f.waypoints.assign(wps.size(), true);
  if (hover > L.thrust_capacity) {
    f.why = fmt("hover needs %.1f N, the rotors give %.1f N", hover, L.thrust_capacity);
    f.waypoints.assign(wps.size(), false);
    return f;
  }
  const bool tilt_ok = hover / std::cos(L.tilt_max) <= L.thrust_capacity;
  const std::string tilt_why =
      tilt_ok ? "" : fmt("holding tilt_max at hover needs %.1f N, the rotors give %.1f N", hover / std::cos(L.tilt_max),
                         L.thrust_capacity);
  if (s.reference.kind() == sim::Reference::Kind::Figure8) {
    const sim::Figure8& f8 = s.reference.figure8();
    if ((f8.centre - startOf(s)).norm() > kSamePoint) {
      f.why = "the vehicle starts away from the figure's centre";
      return f;
    }
    if (!tilt_ok) {
      f.why = tilt_why;
      return f;
    }
    // The target's own speed and acceleration, by central differences.
    const double h = 0.01, a_max = g * std::tan(L.tilt_max);
    double v_peak = 0.0, a_peak = 0.0;
    for (double t = 0.0; t <= s.reference.lastChangeTime() + 1.0; t += h) {
      const Eigen::Vector3d p0 = s.reference.target(t - h), p1 = s.reference.target(t), p2 = s.reference.target(t + h);
      const Eigen::Vector3d v = (p2 - p0) / (2.0 * h), a = (p2 - 2.0 * p1 + p0) / (h * h);
      v_peak = std::max(v_peak, std::hypot(v.x(), v.y()));
      a_peak = std::max(a_peak, std::hypot(a.x(), a.y()));
    }
    if (v_peak > L.speed_max * (1.0 + 1e-6)) {
      f.why = fmt("the figure reaches %.2f m/s, speed_max is %.2f m/s", v_peak, L.speed_max);
    } else if (a_peak > a_max) {
      f.why = fmt("the figure accelerates at %.2f m/s^2, g*tan(tilt_max) is %.2f m/s^2", a_peak, a_max);
    } else {
      f.reference = true;
    }
    return f;
  }
  std::vector<Segment> legs = segmentsOf(s);
  judgeSegments(legs, s, L, tilt_ok, tilt_why);
  f.reference = true;
  for (const Segment& e : legs) {
    f.waypoints[static_cast<std::size_t>(e.index)] = e.feasible;
    if (!e.feasible && f.reference) {
      f.reference = false;
      f.why = e.why;
    }
  }
  return f;
}

double firstMoveTime(const sim::Scenario& s) {
  const Eigen::Vector3d start = startOf(s);
  if ((s.reference.target(0.0) - start).norm() > kSamePoint) return 0.0;
  if (s.reference.kind() == sim::Reference::Kind::Figure8) {
    const sim::Figure8& f = s.reference.figure8();
    const bool still = f.amplitude_x == 0.0 && f.amplitude_y == 0.0;
    return still ? kInf : f.start;
  }
  const auto& wps = s.reference.waypoints();
  for (std::size_t i = 1; i < wps.size(); ++i) {
    if ((wps[i].position - wps[i - 1].position).norm() > kSamePoint) return wps[i - 1].t;
  }
  return kInf;
}

bool isStep(const sim::Scenario& s) {
  if (s.reference.kind() != sim::Reference::Kind::Waypoints) return false;
  for (const Segment& e : segmentsOf(s)) {
    if (e.kind == Segment::Kind::Jump) return true;
  }
  return false;
}

bool isMove(const sim::Scenario& s) {
  if (s.reference.kind() != sim::Reference::Kind::Waypoints) return false;
  const Eigen::Vector3d start = startOf(s), goal = s.reference.finalTarget();
  if ((goal - start).norm() <= kSamePoint) return false;
  for (const auto& w : s.reference.waypoints()) {
    if ((w.position - start).norm() > kSamePoint && (w.position - goal).norm() > kSamePoint) return false;
  }
  return true;
}

Verdicts evaluateCrash(const std::string& error) {
  Verdicts v;
  Verdict& c = at(v, Criterion::NoNanNoCrash);
  c.outcome = Outcome::Fail;
  c.limit = 0.0;
  c.note = "the run failed: " + error;
  for (Criterion k : kCriteria) {
    if (k != Criterion::NoNanNoCrash) at(v, k).note = "the run did not finish";
  }
  return v;
}

Verdicts evaluateRun(const sim::Scenario& s, const sim::Result& result, const Limits& L,
                     const CriteriaSettings& cs) {
  Verdicts v;
  const auto& log = result.log;
  const sim::Metrics& m = result.metrics;
  const auto judge = [](Verdict& x, double value, double limit, bool strict = false) {
    x.value = value;
    x.limit = limit;
    x.outcome = (strict ? value < limit : value <= limit) ? Outcome::Pass : Outcome::Fail;
  };
  const auto maxOver = [&](double from, double to, auto&& f) {
    double peak = -kInf;
    for (const auto& r : log) {
      if (r.t + 1e-9 >= from && r.t < to - 1e-9) peak = std::max(peak, f(r));
    }
    return peak;
  };
  const auto swing = [](const sim::LogRow& r) { return std::hypot(r.phi_l, r.theta_l); };
  if (log.empty()) return evaluateCrash("empty log");
  const double t_end = log.back().t;

  {  // NoNanNoCrash
    Verdict& x = at(v, Criterion::NoNanNoCrash);
    judge(x, m.nan_commands, 0.0);
    if (m.nan_commands > 0) x.note = std::to_string(m.nan_commands) + " ticks with a non-finite command";
    if (result.physics_warnings > 0) {
      x.outcome = Outcome::Fail;
      x.note = "MuJoCo warned " + std::to_string(result.physics_warnings) + " times (the physics diverged)";
    }
    if (!(m.min_altitude > 0.0)) {
      x.outcome = Outcome::Fail;
      x.note = fmt("the UAV went below the ground (z = %.2f m)", m.min_altitude);
    }
  }
  {  // Thrust
    Verdict& x = at(v, Criterion::Thrust);
    double peak = 0.0;
    for (const auto& r : log) {
      if (std::isfinite(r.cmd_thrust)) peak = std::max(peak, r.cmd_thrust);
    }
    // The capacity comes back from the rotors' k_f·ω_max², which may round a last bit below the
    // vehicle file's figure that the controller holds exactly.
    judge(x, peak, L.thrust_capacity * (1.0 + 1e-12));
    if (x.outcome == Outcome::Fail) x.note = fmt("commands %.1f N, the rotors give %.1f N", peak, L.thrust_capacity);
  }
  {  // NeverMovesAway
    Verdict& x = at(v, Criterion::NeverMovesAway);
    if (isMove(s)) {
      const Eigen::Vector3d goal = s.reference.finalTarget();
      const double d0 = (positionOf(log.front()) - goal).norm();
      double far = 0.0;
      double t_far = 0.0;
      for (const auto& r : log) {
        const double d = (positionOf(r) - goal).norm();
        if (d > far) { far = d; t_far = r.t; }
      }
      judge(x, far - d0, cs.away_margin);
      if (x.outcome == Outcome::Fail) x.note = fmt("%.2f m from the target at t = %.1f s", far, t_far) + fmt(", started %.2f m from it", d0);
    } else {
      x.note = "not a move (the waypoints are not just the start and one target)";
    }
  }
  const double t_move = firstMoveTime(s);
  {  // QuietStartHold
    Verdict& x = at(v, Criterion::QuietStartHold);
    const sim::RestingState resting = sim::restingState(s.plant, s.wind.mean, s.reference.yaw(0.0));
    const Eigen::Vector2d rest = resting.payload_angles;
    const double until = std::isfinite(t_move) ? t_move : std::min(cs.hold_window, t_end);
    bool forced = false;
    for (const auto& f : s.forces) forced = forced || f.start < until;
    if (!((s.initial_payload_angles - rest).cwiseAbs().maxCoeff() < 1e-6 &&
          (s.initial_tilt - resting.uav_tilt).cwiseAbs().maxCoeff() < 1e-6)) {
      x.note = "the vehicle does not start at rest in its wind (initial.at_rest)";
    } else if (!(until > 0.0)) {
      x.note = "the target moves at once";
    } else if (forced) {
      x.note = "a scripted force acts before the target moves";
    } else {
      const double peak = maxOver(0.0, until, [&](const sim::LogRow& r) {
        return std::hypot(r.phi_l - rest.x(), r.theta_l - rest.y());
      });
      judge(x, std::max(peak, 0.0), cs.hold_swing);
      if (x.outcome == Outcome::Fail) x.note = fmt("%.3f rad in the first %.1f s", peak, until);
    }
  }
  {  // QuietStartEntry
    Verdict& x = at(v, Criterion::QuietStartEntry);
    const double t_last = s.reference.lastChangeTime();
    if (s.reference.kind() != sim::Reference::Kind::Figure8) {
      x.note = "not a periodic reference (figure8)";
    } else if (!(t_last - t_move >= 2.0 * cs.entry_window) || t_end + 1e-9 < t_last) {
      x.note = "the figure is too short for a steady part, or the run ends before it does";
    } else {
      const double early = maxOver(t_move, t_move + cs.entry_window, swing);
      const double steady = maxOver(t_move + cs.entry_window, t_last + 1e-6, swing);
      judge(x, early - steady, cs.entry_margin);
      if (x.outcome == Outcome::Fail) x.note = fmt("%.3f rad in the first seconds, %.3f rad later", early, steady);
    }
  }
  const Feasibility feas = feasibility(s, L);
  {  // PeakSwing
    Verdict& x = at(v, Criterion::PeakSwing);
    if (feas.reference) {
      judge(x, m.swing_max, cs.swing_max);
    } else {
      x.note = "infeasible at the limits: " + feas.why;
    }
  }
  {  // OnTime
    Verdict& x = at(v, Criterion::OnTime);
    if (s.reference.kind() == sim::Reference::Kind::Waypoints) {
      std::vector<Segment> legs = segmentsOf(s);
      double worst = -kInf;
      int worst_index = -1, timed = 0;
      for (const Segment& e : legs) {
        if (e.kind != Segment::Kind::Move) continue;
        ++timed;
        if (!feas.waypoints[static_cast<std::size_t>(e.index)]) continue;
        double reached = kInf;
        for (const auto& r : log) {
          if (r.t + 1e-9 >= e.t0 && (positionOf(r) - e.p1).norm() <= cs.reach_tolerance) {
            reached = r.t;
            break;
          }
        }
        // Lateness only: a smooth rest-to-rest approach enters the band before t_i (its last
        // 0.1 m at a gentle deceleration take longer than the limit), which is not early.
        const double late = reached - e.t1;
        if (late > worst) { worst = late; worst_index = e.index; }
      }
      if (worst_index >= 0) {
        judge(x, worst, cs.lateness);
        if (x.outcome == Outcome::Fail) {
          x.note = std::isfinite(worst) ? fmt("waypoint %.0f reached %.2f s late", worst_index, worst)
                                        : fmt("waypoint %.0f never reached", worst_index);
        }
      } else {
        x.note = timed == 0 ? "no timed waypoint (holds and steps only)" : "no timed waypoint is feasible: " + feas.why;
      }
    } else {
      x.note = "not a waypoint reference";
    }
  }
  {  // SteadyError
    Verdict& x = at(v, Criterion::SteadyError);
    const double wind = s.wind.mean.norm();
    const double still = t_end - s.reference.lastChangeTime();
    if (wind > cs.wind_max + 1e-9) {
      x.note = fmt("wind %.1f m/s is beyond the wind range (%.1f m/s)", wind, cs.wind_max);
    } else if (still + 1e-9 < cs.steady_still + cs.steady_window) {
      x.note = fmt("the run ends %.1f s after the last target change, needs %.1f s", still,
                   cs.steady_still + cs.steady_window);
    } else {
      double sum = 0.0;
      int n = 0;
      for (const auto& r : log) {
        if (r.t + 1e-9 < t_end - cs.steady_window) continue;
        sum += (positionOf(r) - Eigen::Vector3d(r.target_x, r.target_y, r.target_z)).norm();
        ++n;
      }
      judge(x, sum / std::max(n, 1), cs.steady_max, true);
    }
  }
  for (Criterion c : kCriteria) {
    Verdict& x = at(v, c);
    if (!cs.on(c)) x = Verdict{Outcome::NotApplicable, x.value, x.limit, "disabled in this sweep"};
    if (x.outcome == Outcome::Fail && x.note.empty()) {
      x.note = std::string(criterionValueName(c)) + fmt(" %.3g, limit %.3g", x.value, x.limit);
    }
  }
  return v;
}

Verdict judgeSettling(const sim::Scenario& s, const std::optional<double>& settle,
                      const std::optional<double>& baseline_settle, bool baseline_ran, bool is_baseline,
                      const CriteriaSettings& cs) {
  Verdict x;
  if (!cs.on(Criterion::Settling)) {
    x.note = "disabled in this sweep";
  } else if (!isStep(s)) {
    x.note = "not a step";
  } else if (is_baseline) {
    x.note = "the baseline itself";
  } else if (!baseline_ran) {
    x.note = "the baseline did not finish on this case";
  } else if (!baseline_settle || !(*baseline_settle > 0.0)) {
    x.note = "the baseline does not settle";
  } else {
    x.limit = cs.settle_ratio;
    x.value = settle ? *settle / *baseline_settle : kInf;
    x.outcome = x.value <= x.limit ? Outcome::Pass : Outcome::Fail;
    if (x.outcome == Outcome::Fail) {
      x.note = settle ? fmt("settles in %.2f s, the baseline in %.2f s", *settle, *baseline_settle)
                      : fmt("never settles, the baseline in %.2f s", *baseline_settle);
    }
  }
  return x;
}

}  // namespace slung::sweep
