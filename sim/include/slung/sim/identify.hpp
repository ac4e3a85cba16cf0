#pragma once
// Identification of the closed inner attitude loop from a logged flight (thesis 5.1): fits the
// first-order model θ̇ = (K·θ_d − θ)/T to commanded vs flown pitch (and roll) by least squares
// on the output error: the response simulated from the command with the exact zero-order-hold
// discretisation θ̂[k+1] = a·θ̂[k] + K·(1 − a)·θ_d[k], a = exp(−h/T) (h: the log's sample time;
// the command is held between controller ticks). For each T, K and the initial angle follow by
// linear least squares; T by a 1-D search. Output error rather than the one-step (ARX) form
// because the real loop has extra lag (rate loop, motors): ARX then fits the high-frequency
// jitter of the command and biases K and T, while the output error fits the response's shape.
#include "slung/sim/log.hpp"

#include <span>

namespace slung::sim {

struct AxisFit {
  double gain = 0.0;           ///< K [-]
  double time_constant = 0.0;  ///< T [s]
  double rms_residual = 0.0;   ///< rms of flown − simulated response [rad]
  double r_squared = 0.0;      ///< 1 − SS_res/SS_tot of the simulated response
  std::size_t samples = 0;
};

struct InnerLoopFit {
  AxisFit pitch, roll;
  double sample_time = 0.0;  ///< h [s]
};

/// Fits one axis. t [s] uniformly sampled, command θ_d and response θ [rad], same length.
/// Throws std::invalid_argument: fewer than 20 samples, non-uniform t, too little excitation
/// (command standard deviation below 0.005 rad), or a best T at the edge of [2h, 5 s].
AxisFit fitFirstOrder(std::span<const double> t, std::span<const double> command,
                      std::span<const double> response);

/// Fits pitch (cmd_pitch → pitch) and roll (cmd_roll → roll) from a `slung sim` log.
/// `measured`: use the flight controller's estimate (meas_pitch/meas_roll) instead of the
/// ground truth — what a real flight log holds.
InnerLoopFit identifyInnerLoop(const CsvTable& log, bool measured = false);

}  // namespace slung::sim
