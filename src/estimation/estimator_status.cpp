#include "slung/estimation/estimator_status.hpp"

namespace slung::estimation {

std::string_view toString(EstimatorStatus s) noexcept {
  switch (s) {
    case EstimatorStatus::Ok: return "ok";
    case EstimatorStatus::Initialised: return "initialised";
    case EstimatorStatus::RejectedNonFinite: return "rejected_non_finite";
    case EstimatorStatus::RejectedTimeBackwards: return "rejected_time_backwards";
    case EstimatorStatus::RepeatedTimestamp: return "repeated_timestamp";
    case EstimatorStatus::GapReset: return "gap_reset";
    case EstimatorStatus::CovarianceReset: return "covariance_reset";
  }
  return "unknown";
}

}  // namespace slung::estimation
