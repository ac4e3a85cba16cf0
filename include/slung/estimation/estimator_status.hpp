#pragma once
// Outcome of one call into the swing estimator. Every call returns one; none throws.
#include <cstdint>
#include <string_view>

namespace slung::estimation {

enum class EstimatorStatus : std::uint8_t {
  Ok,                     ///< input used
  Initialised,            ///< first sample of this sensor: its states were set from it directly
  RejectedNonFinite,      ///< NaN/inf in the time stamp or the values: ignored, nothing changed
  RejectedTimeBackwards,  ///< time stamp before the filter's time: ignored, nothing changed
  RepeatedTimestamp,      ///< same time stamp as this sensor's previous sample: ignored (a duplicate
                          ///< fused twice would overstate the filter's confidence)
  GapReset,               ///< the step exceeded max_gap: swing and velocities reset to "unknown"
                          ///< (covariance back to its initial value), then the input was used
  CovarianceReset,        ///< the covariance lost positive definiteness (non-finite or a
                          ///< non-positive variance): reset to its initial value
};

/// Readable name, e.g. "rejected_time_backwards".
std::string_view toString(EstimatorStatus s) noexcept;

/// True when the input was used (Ok, Initialised, GapReset, CovarianceReset).
constexpr bool accepted(EstimatorStatus s) noexcept {
  return s == EstimatorStatus::Ok || s == EstimatorStatus::Initialised ||
         s == EstimatorStatus::GapReset || s == EstimatorStatus::CovarianceReset;
}

}  // namespace slung::estimation
