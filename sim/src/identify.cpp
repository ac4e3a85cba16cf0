#include "slung/sim/identify.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace slung::sim {

AxisFit fitFirstOrder(std::span<const double> t, std::span<const double> command,
                      std::span<const double> response) {
  const std::size_t n = t.size();
  if (command.size() != n || response.size() != n) {
    throw std::invalid_argument("identify: time, command and response differ in length");
  }
  if (n < 20) throw std::invalid_argument("identify: " + std::to_string(n) + " samples, need at least 20");
  const double h = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    if (!(std::abs(t[k] - t[k - 1] - h) < 1e-3 * h)) {
      std::ostringstream msg;
      msg << "identify: time is not uniformly sampled at row " << k << " (dt = " << t[k] - t[k - 1]
          << " s, mean " << h << " s)";
      throw std::invalid_argument(msg.str());
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(command[k]) || !std::isfinite(response[k])) {
      throw std::invalid_argument("identify: the log holds NaN or infinite values at row " + std::to_string(k));
    }
  }
  double mean_u = 0.0, mean_y = 0.0;
  for (std::size_t k = 0; k < n; ++k) { mean_u += command[k]; mean_y += response[k]; }
  mean_u /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double var_u = 0.0, ss_tot = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    var_u += (command[k] - mean_u) * (command[k] - mean_u);
    ss_tot += (response[k] - mean_y) * (response[k] - mean_y);
  }
  const double std_u = std::sqrt(var_u / static_cast<double>(n));
  if (std_u < 0.005) {
    std::ostringstream msg;
    msg << "identify: too little excitation (command standard deviation " << std_u
        << " rad, need >= 0.005 rad): fly a manoeuvre, e.g. scenarios/identify.yaml";
    throw std::invalid_argument(msg.str());
  }
  // Output error for a given T: the response simulated from the command alone, linear in
  // (K, c): θ̂_k = K·s_k + c·a^k with s the unit-gain response from rest and c·a^k the free
  // response from the initial angle. K and c by linear least squares, T by a 1-D search.
  struct Eval { double sse, gain; };
  auto evaluate = [&](double T) {
    const double a = std::exp(-h / T);
    double s = 0.0, free = 1.0;
    Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    double yy = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d phi(s, free);
      N += phi * phi.transpose();
      r += phi * response[k];
      yy += response[k] * response[k];
      s = a * s + (1.0 - a) * command[k];
      free *= a;
    }
    const Eigen::Vector2d theta = N.ldlt().solve(r);
    // SSE = yᵀy − 2θᵀr + θᵀNθ, without a second pass.
    return Eval{std::max(0.0, yy - 2.0 * theta.dot(r) + theta.dot(N * theta)), theta(0)};
  };
  // Coarse log-spaced grid over [2h, 5 s], then golden-section refinement around the best.
  const double t_lo = 2.0 * h, t_hi = 5.0;
  const int grid = 120;
  int best = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  auto at = [&](int i) { return t_lo * std::pow(t_hi / t_lo, static_cast<double>(i) / grid); };
  for (int i = 0; i <= grid; ++i) {
    const double e = evaluate(at(i)).sse;
    if (e < best_sse) { best_sse = e; best = i; }
  }
  if (best == 0 || best == grid) {
    std::ostringstream msg;
    msg << "identify: the best time constant lies at the edge of [" << t_lo << ", " << t_hi
        << "] s: the response is not a first-order lag of the command";
    throw std::invalid_argument(msg.str());
  }
  double lo = std::log(at(best - 1)), hi = std::log(at(best + 1));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (evaluate(std::exp(x1)).sse < evaluate(std::exp(x2)).sse) hi = x2; else lo = x1;
  }
  const double T = std::exp(0.5 * (lo + hi));
  const Eval e = evaluate(T);
  AxisFit fit;
  fit.time_constant = T;
  fit.gain = e.gain;
  fit.samples = n;
  fit.rms_residual = std::sqrt(e.sse / static_cast<double>(n));
  fit.r_squared = ss_tot > 0.0 ? 1.0 - e.sse / ss_tot : 0.0;
  return fit;
}

InnerLoopFit identifyInnerLoop(const CsvTable& log, bool measured) {
  InnerLoopFit out;
  const auto& t = log.column("t");
  out.pitch = fitFirstOrder(t, log.column("cmd_pitch"), log.column(measured ? "meas_pitch" : "pitch"));
  out.roll = fitFirstOrder(t, log.column("cmd_roll"), log.column(measured ? "meas_roll" : "roll"));
  out.sample_time = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  return out;
}

}  // namespace slung::sim
