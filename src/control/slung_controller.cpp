#include "slung/control/slung_controller.hpp"

#include "slung/control/measurement_fusion.hpp"

#include "slung/estimation/heading.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/validation.hpp"

#include <algorithm>
#include <cmath>

namespace slung::control {
namespace {

namespace ix = model::ix;

}  // namespace

FieldErrors validate(const SlungControllerSettings& s) {
  FieldChecker c;
  c.nested("mpc", validate(s.mpc));
  c.nested("generator", validate(s.generator));
  c.nested("planner", validate(s.planner));
  c.nested("estimator", estimation::validate(s.estimator));
  c.positive("swing_std_trusted", s.swing_std_trusted, "rad");
  c.positive("swing_std_untrusted", s.swing_std_untrusted, "rad");
  c.positive("velocity_std_trusted", s.velocity_std_trusted, "m/s");
  c.positive("velocity_std_untrusted", s.velocity_std_untrusted, "m/s");
  return c.take();
}

const SlungControllerSettings& requireValid(const SlungControllerSettings& s) {
  throwIfInvalid("SlungControllerSettings", validate(s));
  return s;
}

SlungController::SlungController(const model::VehicleParams& vehicle,
                                 const SlungControllerSettings& settings)
    : vehicle_(model::requireValid(vehicle)),
      settings_(requireValid(settings)),
      estimator_(vehicle, settings.estimator),
      planner_(vehicle, settings.generator, settings.planner),
      mpc_(vehicle, settings.mpc) {
  hold_.reserve(2);
  hold_.dt = 1.0;
}

bool SlungController::setWaypoints(std::span<const Waypoint> waypoints) {
  return planner_.setWaypoints(waypoints, t_last_);
}

void SlungController::setGroundTruth(double t, const model::StateYaw& x) noexcept {
  (void)t;
  truth_ = x.head<ix::N>();
  truth_yaw_ = x(ix::PSI);
  const Eigen::Vector2d tw = estimation::worldTiltFromBody(x(ix::PHI), x(ix::THETA), truth_yaw_);
  truth_(ix::THETA) = tw(0);
  truth_(ix::PHI) = tw(1);
  truth_fresh_ = truth_.allFinite() && std::isfinite(truth_yaw_);
}

double SlungController::trust(double std, double trusted, double untrusted) noexcept {
  if (!(untrusted > trusted)) return std <= trusted ? 1.0 : 0.0;
  return std::isfinite(std) ? std::clamp((untrusted - std) / (untrusted - trusted), 0.0, 1.0) : 0.0;
}

void SlungController::trustEstimate(MpcInput& in) noexcept {
  // While the filter converges its swing and velocity estimates are mostly the noise of the first
  // samples (measured: ±0.2 rad of swing and tenths of m/s on a vehicle hovering still),
  // and a controller acting on them swings the payload itself. Each is shrunk towards its prior
  // mean (hanging at rest) by how far its standard deviation still is from trusted. The force
  // estimate starts from the force the first tilt holds (the filter's prior) and is used as is.
  const auto& P = estimator_.covariance();
  const double s_swing = std::sqrt(std::max(P(ix::PHI_L, ix::PHI_L), P(ix::THETA_L, ix::THETA_L)));
  const double w_swing = trust(s_swing, settings_.swing_std_trusted, settings_.swing_std_untrusted);
  in.x.segment<2>(ix::PHI_L) *= w_swing;
  in.x.segment<2>(ix::DPHI_L) *= w_swing;
  const double s_vel = std::sqrt(std::max({P(ix::VX, ix::VX), P(ix::VY, ix::VY), P(ix::VZ, ix::VZ)}));
  in.x.segment<3>(ix::VX) *= trust(s_vel, settings_.velocity_std_trusted, settings_.velocity_std_untrusted);
  info_.trust_swing = w_swing;
}

double SlungController::fuse(const Measurement& m) noexcept {
  info_.measurement_rejected = fuseMeasurement(estimator_, m).anyRejected();
  const double t = std::isfinite(m.t) && m.t >= t_last_ ? m.t : t_last_;
  estimator_.predict(t);  // brings x̂ to now when this tick carried no sample
  t_last_ = t;
  return t;
}

Output SlungController::levelHover(const Measurement& m) const noexcept {
  Output out;
  out.command.thrust = vehicle_.hoverThrust();
  out.command.yaw = m.attitude_valid && std::isfinite(m.attitude(2)) ? m.attitude(2) : 0.0;
  out.status = Status::NotInitialised;
  return out;
}

MpcInput SlungController::mpcInput(double t, bool truth) noexcept {
  MpcInput in;
  in.t = t;
  in.x = truth ? truth_ : estimator_.state();
  in.yaw = truth ? truth_yaw_ : estimator_.yaw();
  in.disturbance = estimator_.ready() ? estimator_.disturbanceTerm() : model::State::Zero();
  if (!truth) trustEstimate(in);
  return in;
}

model::State SlungController::planStartFromEstimate(const model::State& x) const noexcept {
  // The generator plans on the hover model without the disturbance: its tilt is the tilt that
  // accelerates the vehicle. The tilt that holds the estimated force (wind, an attitude offset
  // flown on) accelerates nothing; the MPC adds it back from d̂. Handed the whole tilt, the
  // first plan from a vehicle leaning into 5 m/s of wind steered against an acceleration of
  // g·0.05 that was not there, and the MPC followed it before the target moved.
  model::State x0 = x;
  if (!settings_.mpc.use_disturbance || !estimator_.ready()) return x0;
  const Eigen::Vector3d f = estimator_.totalForce();
  if (!f.allFinite()) return x0;
  const double w = vehicle_.hoverThrust();
  x0(ix::THETA) += f.x() / w;  // the force prior's f = M_t·g·(−θ, φ), undone
  x0(ix::PHI) -= f.y() / w;
  return x0;
}

model::State SlungController::replanStart(double t, const model::State& x) const noexcept {
  if (planner_.current().empty() || !(settings_.replan_from_plan_radius > 0.0)) return planStartFromEstimate(x);
  model::State xs = model::State::Zero();
  model::Input us = model::Input::Zero();
  double ys = 0.0;
  planner_.current().sample(t, xs, us, ys);
  const bool close = (xs.head<3>() - x.head<3>()).norm() < settings_.replan_from_plan_radius &&
                     std::hypot(xs(ix::PHI_L) - x(ix::PHI_L), xs(ix::THETA_L) - x(ix::THETA_L)) <
                         settings_.replan_from_plan_swing;
  return close && xs.allFinite() ? xs : planStartFromEstimate(x);
}

const ReferenceTrajectory& SlungController::holdReference(double t, const model::State& x, double yaw) noexcept {
  if (!hold_set_ && x.allFinite() && std::isfinite(yaw)) {
    hold_.count = 2;
    hold_.t0 = t;
    for (int k = 0; k < 2; ++k) {
      hold_.x[k].setZero();
      hold_.x[k].head<3>() = x.head<3>();
      hold_.u[k] = model::hoverInput(vehicle_);
      hold_.yaw[k] = yaw;
    }
    hold_set_ = true;
  }
  return hold_;
}

const ReferenceTrajectory& SlungController::trackedReference(double t, const MpcInput& in, Output& out) noexcept {
  const ReferenceTrajectory& plan = planner_.update(t, replanStart(t, in.x));
  info_.has_plan = !plan.empty();
  // The planner's triple buffer hands a new plan over by swapping slots: a new address.
  if (info_.has_plan && &plan != adopted_) out.plan_solve_time_ms = planner_.currentInfo().plan_time * 1e3;
  adopted_ = info_.has_plan ? &plan : adopted_;
  return info_.has_plan ? plan : holdReference(t, in.x, in.yaw);
}

void SlungController::fillOutput(const MpcOutput& r, Output& out) const noexcept {
  out.command = r.command;
  out.status = r.status;
  if (out.status == Status::Ok && info_.measurement_rejected) out.status = Status::BadMeasurement;
  out.reference_position = r.x_ref.head<3>();
  out.solve_time_us = r.solve_time_us;
  if (estimator_.ready()) out.payload_angles_estimate = estimator_.payloadAngles();
}

void SlungController::feedCommandToFilter(double t, const Command& c) noexcept {
  // The command is what the flight controller holds from t on: world-aligned tilt for the filter.
  estimator_.predict(t, estimation::inputFromCommand(c.roll, c.pitch, c.yaw, c.thrust));
}

Output SlungController::update(const Measurement& m) noexcept {
  const double t = fuse(m);
  const bool truth = settings_.use_ground_truth && truth_fresh_;
  truth_fresh_ = false;
  if (!truth && !estimator_.ready()) return levelHover(m);
  Output out;
  MpcInput in = mpcInput(t, truth);
  in.reference = &trackedReference(t, in, out);
  info_.x_used = in.x;
  info_.disturbance = in.disturbance;
  info_.mpc = mpc_.update(in);
  fillOutput(info_.mpc, out);
  feedCommandToFilter(t, out.command);
  return out;
}

}  // namespace slung::control
