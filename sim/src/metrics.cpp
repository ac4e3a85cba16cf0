#include "slung/sim/metrics.hpp"

#include "slung/model/helpers.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>

namespace slung::sim {
namespace {

struct Stats {
  double mean = 0, std = 0, max = 0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) { sum += x; s.max = std::max(s.max, x); }
  s.mean = sum / static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / static_cast<double>(v.size()));
  return s;
}

/// est_converge_time (see Metrics): in units of T_l, empty when undefined.
std::optional<double> estimatorConvergeTime(const std::vector<LogRow>& log, const MetricsContext& ctx) {
  if (!ctx.payload_impulse_time) return std::nullopt;
  const double t0 = *ctx.payload_impulse_time;
  double peak = 0.0;
  bool any_estimate = false;
  for (const auto& r : log) {
    if (r.t + 1e-9 < t0) continue;
    peak = std::max(peak, std::hypot(r.phi_l, r.theta_l));
    any_estimate = any_estimate || (std::isfinite(r.est_phi_l) && std::isfinite(r.est_theta_l));
  }
  if (!any_estimate || peak <= 0.0) return std::nullopt;
  const double band = 0.1 * peak;
  double last_outside = t0;
  bool ends_outside = false;
  for (const auto& r : log) {
    if (r.t + 1e-9 < t0) continue;
    const bool finite = std::isfinite(r.est_phi_l) && std::isfinite(r.est_theta_l);
    const bool outside = !finite || std::hypot(r.est_phi_l - r.phi_l, r.est_theta_l - r.theta_l) >= band;
    if (outside) last_outside = r.t;
    ends_outside = outside;
  }
  if (ends_outside) return std::nullopt;
  const double period = 2.0 * M_PI * std::sqrt(ctx.cable_length / ctx.gravity);
  return (last_outside - t0) / period;
}

/// Median of v (sorts it; upper middle for an even count, as the solve-time tables use).
double median(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// tg_err_*, pos_err_ref_*, mpc_solve_us_*, tg_solve_ms_max (see Metrics).
void mpcMetrics(const std::vector<LogRow>& log, Metrics& m) {
  std::vector<double> solve, tg_err, ref_err;
  double plan_max = 0.0;
  bool planned = false;
  for (const auto& r : log) {
    if (r.solve_time_us > 0.0) solve.push_back(r.solve_time_us);
    if (r.plan_solve_time_ms > 0.0) {
      planned = true;
      plan_max = std::max(plan_max, r.plan_solve_time_ms);
    }
    if (!planned) continue;
    const Eigen::Vector3d p(r.x, r.y, r.z), target(r.target_x, r.target_y, r.target_z);
    const Eigen::Vector3d ref(r.ref_x, r.ref_y, r.ref_z);
    tg_err.push_back((ref - target).norm());
    ref_err.push_back((p - ref).norm());
  }
  if (!solve.empty()) {
    m.mpc_solve_us_max = *std::max_element(solve.begin(), solve.end());
    m.mpc_solve_us_median = median(solve);
  }
  if (planned) {
    m.tg_solve_ms_max = plan_max;
    m.tg_err_mean = stats(tg_err).mean;
    const Stats e = stats(ref_err);
    m.pos_err_ref_mean = e.mean;
    m.pos_err_ref_std = e.std;
  }
}

}  // namespace

Metrics computeMetrics(const std::vector<LogRow>& log, const Reference& reference,
                       const MetricsContext& context, double wall_time,
                       const SettleCriterion& c) {
  const Eigen::Vector3d& start = context.start;
  const double cable_length = context.cable_length;
  Metrics m;
  m.wall_time = wall_time;
  if (log.empty()) return m;
  std::vector<double> err, swing, est_err;
  err.reserve(log.size());
  swing.reserve(log.size());
  m.min_altitude = std::numeric_limits<double>::infinity();
  const double t_change = reference.lastChangeTime();
  const Eigen::Vector3d p1 = reference.finalTarget();
  const bool single = reference.kind() == Reference::Kind::Waypoints && reference.waypoints().size() == 1;
  const Eigen::Vector3d move = p1 - (single ? start : reference.previousTarget());
  const bool has_move = move.norm() > 1e-9;
  const Eigen::Vector3d u = has_move ? Eigen::Vector3d(move.normalized()) : Eigen::Vector3d::Zero();
  const Eigen::Vector2d& rest = context.rest_payload_angles;
  const Eigen::Vector3d to_rest = cable_length * model::cableDirection(rest.x(), rest.y());
  std::optional<double> settled_since;
  double thrust_change = 0.0, thrust_time = 0.0;
  const LogRow* previous = nullptr;
  for (const auto& r : log) {
    if (std::isfinite(r.cmd_thrust)) {
      if (previous && r.t > previous->t) {
        thrust_change += std::abs(r.cmd_thrust - previous->cmd_thrust);
        thrust_time += r.t - previous->t;
      }
      previous = &r;
    }
    const Eigen::Vector3d p(r.x, r.y, r.z), target(r.target_x, r.target_y, r.target_z);
    const Eigen::Vector3d hang = Eigen::Vector3d(r.payload_x, r.payload_y, r.payload_z) - to_rest;
    err.push_back((p - target).norm());
    const double sw = std::hypot(r.phi_l, r.theta_l);
    swing.push_back(sw);
    if (std::isfinite(r.est_phi_l) && std::isfinite(r.est_theta_l))
      est_err.push_back(std::hypot(r.est_phi_l - r.phi_l, r.est_theta_l - r.theta_l));
    if (!(std::isfinite(r.cmd_roll) && std::isfinite(r.cmd_pitch) && std::isfinite(r.cmd_yaw) &&
          std::isfinite(r.cmd_thrust))) {
      ++m.nan_commands;
    }
    m.min_altitude = std::min(m.min_altitude, r.z);
    if (r.t + 1e-9 >= t_change) {
      const bool ok = (p - target).norm() < c.position_tolerance &&
                      (hang - target).norm() < c.position_tolerance &&
                      std::hypot(r.phi_l - rest.x(), r.theta_l - rest.y()) < c.swing_tolerance;
      if (!ok) settled_since.reset();
      else if (!settled_since) settled_since = r.t;
      if (has_move) {
        m.overshoot_uav = std::max(m.overshoot_uav, (p - p1).dot(u));
        m.overshoot_payload = std::max(m.overshoot_payload, (hang - p1).dot(u));
      }
    }
  }
  // "For good" needs a little time at the end to mean something: a run ending in the band
  // right after entering it counts (the log ends there), an empty tail does not.
  if (settled_since) m.settle_time = std::max(0.0, *settled_since - t_change);
  const Stats e = stats(err), s = stats(swing);
  m.pos_err_mean = e.mean; m.pos_err_std = e.std; m.pos_err_max = e.max;
  m.swing_mean = s.mean; m.swing_std = s.std; m.swing_max = s.max;
  if (!est_err.empty()) {
    const Stats ee = stats(est_err);
    m.est_err_mean = ee.mean; m.est_err_std = ee.std; m.est_err_max = ee.max;
  }
  m.thrust_rate_mean = thrust_time > 0.0 ? thrust_change / thrust_time : 0.0;
  m.est_converge_time = estimatorConvergeTime(log, context);
  mpcMetrics(log, m);
  m.sim_time = log.back().t;
  m.real_time_factor = wall_time > 0 ? m.sim_time / wall_time : 0.0;
  return m;
}

std::string metricsJson(const Metrics& m) {
  nlohmann::ordered_json j;
  j["pos_err_mean"] = m.pos_err_mean;
  j["pos_err_std"] = m.pos_err_std;
  j["pos_err_max"] = m.pos_err_max;
  j["swing_mean"] = m.swing_mean;
  j["swing_std"] = m.swing_std;
  j["swing_max"] = m.swing_max;
  j["settle_time"] = m.settle_time ? nlohmann::ordered_json(*m.settle_time) : nlohmann::ordered_json(nullptr);
  j["overshoot_uav"] = m.overshoot_uav;
  j["overshoot_payload"] = m.overshoot_payload;
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  j["est_err_mean"] = opt(m.est_err_mean);
  j["est_err_std"] = opt(m.est_err_std);
  j["est_err_max"] = opt(m.est_err_max);
  j["est_converge_time"] = opt(m.est_converge_time);
  j["tg_err_mean"] = opt(m.tg_err_mean);
  j["pos_err_ref_mean"] = opt(m.pos_err_ref_mean);
  j["pos_err_ref_std"] = opt(m.pos_err_ref_std);
  j["mpc_solve_us_median"] = opt(m.mpc_solve_us_median);
  j["mpc_solve_us_max"] = opt(m.mpc_solve_us_max);
  j["tg_solve_ms_max"] = opt(m.tg_solve_ms_max);
  j["thrust_rate_mean"] = m.thrust_rate_mean;
  j["nan_commands"] = m.nan_commands;
  j["min_altitude"] = m.min_altitude;
  j["sim_time"] = m.sim_time;
  j["wall_time"] = m.wall_time;
  j["real_time_factor"] = m.real_time_factor;
  return j.dump(2) + "\n";
}

void printMetricsTable(std::ostream& out, const Metrics& m, const std::string& title) {
  char buf[160];
  out << title << "\n";
  auto line = [&](const char* name, const char* fmt, double a, double b, double c) {
    std::snprintf(buf, sizeof buf, fmt, name, a, b, c);
    out << buf;
  };
  out << "  metric                       mean      std      max\n";
  line("position error [m]", "  %-24s %8.3f %8.3f %8.3f\n", m.pos_err_mean, m.pos_err_std, m.pos_err_max);
  line("payload swing [rad]", "  %-24s %8.3f %8.3f %8.3f\n", m.swing_mean, m.swing_std, m.swing_max);
  if (m.settle_time) {
    std::snprintf(buf, sizeof buf, "  %-24s %8.2f\n", "settle time [s]", *m.settle_time);
  } else {
    std::snprintf(buf, sizeof buf, "  %-24s %8s\n", "settle time [s]", "never");
  }
  out << buf;
  std::snprintf(buf, sizeof buf, "  %-24s %8.3f (UAV)  %.3f (payload)\n", "overshoot [m]", m.overshoot_uav, m.overshoot_payload);
  out << buf;
  if (m.est_err_mean) {
    line("estimate error [rad]", "  %-24s %8.3f %8.3f %8.3f\n", *m.est_err_mean, *m.est_err_std, *m.est_err_max);
  }
  if (m.est_converge_time) {
    std::snprintf(buf, sizeof buf, "  %-24s %8.2f T_l after the impulse\n", "estimate converged", *m.est_converge_time);
    out << buf;
  }
  if (m.tg_err_mean) {
    std::snprintf(buf, sizeof buf, "  %-24s %8.3f\n", "generator vs target [m]", *m.tg_err_mean);
    out << buf;
    std::snprintf(buf, sizeof buf, "  %-24s %8.3f %8.3f\n", "UAV vs generator [m]", *m.pos_err_ref_mean,
                  *m.pos_err_ref_std);
    out << buf;
  }
  if (m.mpc_solve_us_median) {
    std::snprintf(buf, sizeof buf, "  %-24s %8.0f (median)  %.0f (max)\n", "MPC solve [us]",
                  *m.mpc_solve_us_median, *m.mpc_solve_us_max);
    out << buf;
  }
  if (m.tg_solve_ms_max) {
    std::snprintf(buf, sizeof buf, "  %-24s %8.1f (max)\n", "generator plan [ms]", *m.tg_solve_ms_max);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-24s %8.3f\n", "min altitude [m]", m.min_altitude);
  out << buf;
  std::snprintf(buf, sizeof buf, "  %-24s %8d\n", "NaN commands", m.nan_commands);
  out << buf;
  std::snprintf(buf, sizeof buf, "  %-24s %8.1f s in %.2f s wall (%.0fx real time)\n", "simulated",
                m.sim_time, m.wall_time, m.real_time_factor);
  out << buf;
}

}  // namespace slung::sim
