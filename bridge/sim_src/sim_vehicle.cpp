#include "slung/bridge/sim_vehicle.hpp"

#include "slung/bridge/frames.hpp"
#include "slung/bridge/link.hpp"
#include "slung/control/se3_controller.hpp"
#include "slung/mavlink/frame.hpp"
#include "slung/model/attitude.hpp"
#include "slung/mavlink/parser.hpp"
#include "slung/sim/disturbances.hpp"
#include "slung/sim/inner_loop.hpp"
#include "slung/sim/plant.hpp"
#include "slung/sim/runner.hpp"
#include "slung/sim/sensors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>

namespace slung::bridge {
namespace mav = slung::mavlink;
namespace {

constexpr std::uint32_t kPosctl = 3u << 16;
constexpr std::uint32_t kOffboard = 6u << 16;
constexpr std::uint32_t kLoiter = (4u << 16) | (3u << 24);
// ArduCopter's mode numbers.
constexpr std::uint32_t kApAltHold = 2, kApGuided = 4, kApLoiter = 5, kApBrake = 17, kApGuidedNoGps = 20;
constexpr std::uint8_t kGcsSystem = 255, kGcsComponent = 190;

class Vehicle {
 public:
  Vehicle(const sim::Scenario& s, const SimVehicleOptions& o)
      : s_(s), o_(o), plant_(s.plant), inner_(s.inner_loop, s.plant), sensors_(s.sensors, s.seed),
        wind_(s.wind, s.seed * 0x9E3779B97F4A7C15ULL + 3),
        hold_(std::make_unique<control::Se3Controller>(s.vehicle)), enc_(1, 1),
        gcs_(kGcsSystem, kGcsComponent), ap_(o.autopilot == AutopilotType::ArduPilot), armed_(o.armed) {
    std::string url = o.url;
    if (url.rfind("udp://", 0) == 0) url = "udpin://" + url.substr(6);  // we serve: listen there
    if (url.rfind("udpin://", 0) != 0 && url != "pty://") {
      throw std::runtime_error("--serve-mavlink '" + o.url + "': use udp://127.0.0.1:PORT or pty://");
    }
    requireValid(o);
    link_ = openLink(url);
    f_max_ = 4.0 * s.plant.rotorMaxThrust();
    mode_ = ap_ ? kApLoiter : kPosctl;
  }

  SimVehicleResult run();

 private:
  template <class M>
  void send(const M& m) {
    std::array<std::uint8_t, mav::kMaxFrameLength> buf{};
    const std::size_t n = enc_.encode(m, buf);
    link_->send(std::span<const std::uint8_t>(buf.data(), n));
  }
  void ack(std::uint16_t cmd, std::uint8_t result, const mav::Frame& f) {
    mav::CommandAck a;
    a.command = cmd;
    a.result = result;
    a.target_system = f.sysid;
    a.target_component = f.compid;
    send(a);
  }
  void event(const std::string& line) {
    if (o_.out) *o_.out << line << "\n" << std::flush;
  }
  void text(const std::string& t) {
    mav::Statustext st;
    st.severity = mav::mav_severity::kWarning;
    mav::setText(st.text, t);
    send(st);
  }
  bool slungMode(std::uint32_t m) const { return ap_ ? (m == kApGuided || m == kApGuidedNoGps) : m == kOffboard; }
  bool inSlungMode() const { return slungMode(mode_); }
  std::string name(std::uint32_t m) const { return modeName(ap_ ? AutopilotType::ArduPilot : AutopilotType::Px4, m); }
  /// PX4's rule: set-points at > 2 Hz for ≥ 1 s before OFFBOARD.
  bool streaming(double t) const { return t - last_setpoint_ < 0.5 && last_setpoint_ - streak_start_ >= 1.0; }
  void setMode(std::uint32_t mode, double t, const sim::TruthState& truth) {
    if (!slungMode(mode) && inSlungMode()) {
      // A fresh position loop holding here: the old one's shaped reference still sits where the
      // vehicle was before the take-over.
      hold_ = std::make_unique<control::Se3Controller>(s_.vehicle);
      hold_->setWaypoints(std::vector<control::Waypoint>{{t, truth.uav_position, truth.uav_attitude.z()}});
    } else if (!slungMode(mode)) {
      hold_->setWaypoints(std::vector<control::Waypoint>{{t, truth.uav_position, truth.uav_attitude.z()}});
    }
    if (slungMode(mode) && !result_.offboard_at) result_.offboard_at = t;
    mode_ = mode;
    guided_holding_ = false;
    last_heartbeat_ = -1e9;  // announce the new mode at once
    char buf[96];
    std::snprintf(buf, sizeof buf, "mode %s at t=%.3f", name(mode).c_str(), t);
    event(buf);
  }
  void sendGcsTarget(double t);
  void onFrame(const mav::Frame& f, double t, const sim::TruthState& truth);
  std::uint64_t bootNs(double t) const { return static_cast<std::uint64_t>((o_.boot_time + t) * 1e9); }

  const sim::Scenario& s_;
  SimVehicleOptions o_;
  sim::Plant plant_;
  sim::InnerLoop inner_;
  sim::Sensors sensors_;
  sim::Wind wind_;
  std::unique_ptr<control::Se3Controller> hold_;
  mav::Encoder enc_;
  mav::Encoder gcs_;  // the ground station's frames, relayed on the vehicle's link
  mav::Parser parser_;
  std::unique_ptr<Link> link_;
  double f_max_ = 0.0;
  bool ap_ = false;
  bool armed_ = true;
  bool odometry_ = false;        // asked for with SET_MESSAGE_INTERVAL 331
  bool guided_holding_ = false;  // ArduCopter after GUID_TIMEOUT
  bool pilot_done_ = false, gcs_done_ = false;
  std::uint32_t mode_ = kPosctl;
  double last_setpoint_ = -1e9, streak_start_ = -1e9, last_heartbeat_ = -1e9;
  control::Command offboard_cmd_{};
  double offboard_u_ = 0.0;  // normalised thrust of the last set-point
  SimVehicleResult result_;
};

void Vehicle::onFrame(const mav::Frame& f, double t, const sim::TruthState& truth) {
  switch (f.msgid) {
    case mav::SetAttitudeTarget::kId: {
      mav::SetAttitudeTarget sp;
      mav::decode(f, sp);
      if ((sp.target_system != 0 && sp.target_system != 1) || (sp.target_component != 0 && sp.target_component != 1)) return;
      const Eigen::Quaterniond q(sp.q[0], sp.q[1], sp.q[2], sp.q[3]);
      using namespace mav::attitude_target_mask;
      if (!q.coeffs().allFinite() || q.norm() < 0.001 || !std::isfinite(sp.thrust) ||
          (sp.type_mask & (kIgnoreAttitude | kIgnoreThrottle | kThrustBodySet)) != 0) {
        ++result_.ignored_setpoints;
        return;  // not a set-point PX4 would fly, nor a live signal
      }
      if (ap_ && (o_.guid_options & 8) == 0) {
        ++result_.ignored_setpoints;  // a climb rate, which this vehicle does not fly
        return;
      }
      ++result_.setpoints;
      if (t - last_setpoint_ > 0.5) streak_start_ = t;  // below 2 Hz: the streak starts over
      last_setpoint_ = t;
      if (guided_holding_) {
        guided_holding_ = false;
        event("set-points again: flying them");
      }
      const Eigen::Vector3d rpy = eulerFromQuaternion(enuFluFromNedFrd(q.normalized()));
      offboard_u_ = std::clamp(static_cast<double>(sp.thrust), 0.0, 1.0);
      offboard_cmd_ = {rpy.x(), rpy.y(), rpy.z(), offboard_u_ * f_max_};
      return;
    }
    case mav::CommandLong::kId: {
      mav::CommandLong c;
      mav::decode(f, c);
      if (c.target_system != 0 && c.target_system != 1) return;
      if (c.command == mav::mav_cmd::kDoSetMode) {
        ++result_.mode_requests;
        if (ap_) {
          const auto m = static_cast<std::uint32_t>(std::lround(c.param2));
          if (m == kApGuided || m == kApGuidedNoGps || m == kApLoiter || m == kApBrake || m == kApAltHold) {
            if (m != mode_) setMode(m, t, truth);
            ack(c.command, mav::mav_result::kAccepted, f);
          } else {
            ack(c.command, mav::mav_result::kUnsupported, f);
          }
          return;
        }
        const int main = static_cast<int>(std::lround(c.param2)), sub = static_cast<int>(std::lround(c.param3));
        if (main == 6) {
          if (streaming(t)) {
            if (mode_ != kOffboard) setMode(kOffboard, t, truth);
            ack(c.command, mav::mav_result::kAccepted, f);
          } else {
            ack(c.command, mav::mav_result::kTemporarilyRejected, f);
          }
        } else if (main == 3 || (main == 4 && sub == 3)) {
          setMode(main == 3 ? kPosctl : kLoiter, t, truth);
          ack(c.command, mav::mav_result::kAccepted, f);
        } else {
          ack(c.command, mav::mav_result::kUnsupported, f);
        }
      } else if (c.command == mav::mav_cmd::kComponentArmDisarm) {
        ++result_.arm_requests;
        if (c.param1 >= 0.5f && !armed_) {
          armed_ = true;
          last_heartbeat_ = -1e9;
          char buf[64];
          std::snprintf(buf, sizeof buf, "armed at t=%.3f", t);
          event(buf);
        }
        // Armed: arming again is a no-op; disarming in the air is refused.
        ack(c.command, c.param1 >= 0.5f || !armed_ ? mav::mav_result::kAccepted : mav::mav_result::kDenied, f);
      } else if (c.command == mav::mav_cmd::kSetMessageInterval) {
        if (std::lround(c.param1) == mav::Odometry::kId && c.param2 > 0.0f) odometry_ = true;
        ack(c.command, mav::mav_result::kAccepted, f);
      } else {
        ack(c.command, mav::mav_result::kUnsupported, f);
      }
      return;
    }
    case mav::ParamRequestRead::kId: {
      if (!ap_) return;
      mav::ParamRequestRead r;
      mav::decode(f, r);
      if ((r.target_system != 0 && r.target_system != 1) || mav::getText(r.param_id) != "GUID_OPTIONS") return;
      mav::ParamValue v;
      mav::setText(v.param_id, "GUID_OPTIONS");
      v.param_value = static_cast<float>(o_.guid_options);  // ArduPilot: the integer as a float
      v.param_count = 1;
      v.param_type = 6;  // MAV_PARAM_TYPE_INT32
      send(v);
      return;
    }
    case mav::Timesync::kId: {
      mav::Timesync ts;
      mav::decode(f, ts);
      if (ts.tc1 != 0) return;
      mav::Timesync reply;
      reply.tc1 = static_cast<std::int64_t>(bootNs(t));
      reply.ts1 = ts.ts1;
      reply.target_system = f.sysid;
      reply.target_component = f.compid;
      send(reply);
      return;
    }
    default: return;
  }
}

void Vehicle::sendGcsTarget(double t) {
  // A ground station's position target for slung (its ids 1/191), relayed on this link.
  mav::SetPositionTargetLocalNed sp;
  sp.time_boot_ms = static_cast<std::uint32_t>(std::lround((o_.boot_time + t) * 1e3));
  const Eigen::Vector3d p = nedFromEnu(o_.gcs_target->position);
  sp.x = static_cast<float>(p.x()); sp.y = static_cast<float>(p.y()); sp.z = static_cast<float>(p.z());
  using namespace mav::position_target_mask;
  sp.type_mask = kIgnoreVx | kIgnoreVy | kIgnoreVz | kIgnoreAx | kIgnoreAy | kIgnoreAz | kIgnoreYaw | kIgnoreYawRate;
  sp.target_system = 1;
  sp.target_component = mav::mav_comp::kOnboardComputer;
  sp.coordinate_frame = mav::mav_frame::kLocalNed;
  std::array<std::uint8_t, mav::kMaxFrameLength> buf{};
  const std::size_t n = gcs_.encode(sp, buf);
  link_->send(std::span<const std::uint8_t>(buf.data(), n));
  char msg[128];
  std::snprintf(msg, sizeof msg, "ground station: position target (%.2f, %.2f, %.2f) m ENU at t=%.3f",
                o_.gcs_target->position.x(), o_.gcs_target->position.y(), o_.gcs_target->position.z(), t);
  event(msg);
}

SimVehicleResult Vehicle::run() {
  requireValid(s_);
  const Eigen::Vector3d start = s_.initial_position.value_or(s_.reference.initialPosition());
  plant_.reset(start, s_.reference.yaw(0.0), s_.initial_payload_angles);
  hold_->setWaypoints(std::vector<control::Waypoint>{{0.0, start, s_.reference.yaw(0.0)}});
  char line[160];
  if (link_->localPort() > 0) {
    std::snprintf(line, sizeof line, "listening on udp://127.0.0.1:%d", link_->localPort());
  } else {
    std::snprintf(line, sizeof line, "listening on %s", link_->describe().c_str());
  }
  event(line);
  if (!armed_) event("disarmed: the vehicle stands still until armed");

  const double dt = s_.plant.timestep;
  const int inner_every = s_.physicsStepsPerInnerTick();
  const int ctrl_every = s_.physicsStepsPerControllerTick();
  const auto steps = static_cast<long>(std::llround(s_.duration / dt));
  const Eigen::Matrix3d offset = model::rotationFromEuler(s_.sensors.attitude_offset);
  control::Command command{0.0, 0.0, s_.reference.yaw(0.0), s_.plant.uav_mass * s_.plant.gravity};
  Eigen::Vector3d f_uav, f_payload;
  const auto start_wall = std::chrono::steady_clock::now();
  auto wall0 = start_wall;  // the wall-clock time of t = 0, moved on by stalls
  result_.log.reserve(static_cast<std::size_t>(steps / ctrl_every + 2));
  std::array<std::uint8_t, 2048> buf{};

  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const sim::TruthState truth = plant_.truth();
    const Eigen::Quaterniond fc_attitude(truth.uav_orientation.toRotationMatrix() * offset);
    const Eigen::Matrix3d fc_rotation = fc_attitude.toRotationMatrix();
    sensors_.sample(t, truth.uav_position, truth.uav_velocity, model::eulerFromRotation(fc_rotation), fc_rotation,
                    s_.plant.gravity);

    if (k % ctrl_every == 0) {
      // Real time: wait for the wall clock. A tick late by more than two periods means the
      // machine stalled the simulator; the simulated world pauses for the stall (its clock and
      // the vehicle's stamps slip) rather than catch up by flying the last set-point open loop
      // at full speed, which no real vehicle would do while its link merely stalled.
      const auto due = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(t));
      const auto now = std::chrono::steady_clock::now();
      const double late = std::chrono::duration<double>(now - due).count();
      ++result_.ticks;
      if (late > 2.0 / s_.controller_rate_hz) {
        ++result_.stalls;
        result_.stalled += late;
        result_.max_stall = std::max(result_.max_stall, late);
        wall0 += now - due;
      }
      std::this_thread::sleep_until(due);
      if (o_.stop != nullptr && o_.stop->load()) break;
      for (int i = 0; i < 64; ++i) {
        bool datagram = false;
        const std::size_t n = link_->receive(buf, datagram);
        if (n == 0) break;
        parser_.parse(std::span<const std::uint8_t>(buf.data(), n),
                      [&](const mav::Frame& f) { onFrame(f, t, truth); }, datagram);
      }
      if (o_.pilot_mode_at && !pilot_done_ && t >= *o_.pilot_mode_at && (ap_ || streaming(t))) {
        // The pilot flips the mode switch (PX4 takes it only while set-points stream).
        pilot_done_ = true;
        event("pilot selects " + name(ap_ ? kApGuidedNoGps : kOffboard));
        setMode(ap_ ? kApGuidedNoGps : kOffboard, t, truth);
      }
      if (o_.gcs_target && !gcs_done_ && result_.offboard_at && t - *result_.offboard_at >= o_.gcs_target->after_takeover) {
        gcs_done_ = true;
        sendGcsTarget(t);
      }
      if (ap_ && inSlungMode() && !guided_holding_ && t - last_setpoint_ > o_.guided_timeout) {
        guided_holding_ = true;
        hold_ = std::make_unique<control::Se3Controller>(s_.vehicle);
        hold_->setWaypoints(std::vector<control::Waypoint>{{t, truth.uav_position, truth.uav_attitude.z()}});
        char msg[96];
        std::snprintf(msg, sizeof msg, "guided timeout after %.3f s without set-points: level and hold", t - last_setpoint_);
        event(msg);
      }
      if (!ap_ && mode_ == kOffboard && t - last_setpoint_ > o_.offboard_loss_timeout) {
        if (!result_.offboard_lost) {
          result_.offboard_lost = t;
          result_.offboard_gap = t - last_setpoint_;
        }
        char msg[96];
        std::snprintf(msg, sizeof msg, "offboard lost after %.3f s without set-points", t - last_setpoint_);
        event(msg);
        text("Offboard lost: holding (AUTO.LOITER)");
        setMode(kLoiter, t, truth);
      }
      const control::Measurement m = sensors_.measure(t);
      if (t - last_heartbeat_ >= 1.0) {
        last_heartbeat_ = t;
        mav::Heartbeat hb;
        hb.custom_mode = mode_;
        hb.type = mav::mav_type::kQuadrotor;
        hb.autopilot = ap_ ? mav::mav_autopilot::kArduPilotMega : mav::mav_autopilot::kPx4;
        hb.base_mode = mav::mav_mode_flag::kCustomModeEnabled | (armed_ ? mav::mav_mode_flag::kSafetyArmed : 0);
        hb.system_status = armed_ ? mav::mav_state::kActive : mav::mav_state::kStandby;
        send(hb);
      }
      const double boot = o_.boot_time + t;
      if (m.position_valid) {
        mav::LocalPositionNed lp;
        lp.time_boot_ms = static_cast<std::uint32_t>(std::lround((boot - s_.sensors.position.latency) * 1e3));
        const Eigen::Vector3d p = nedFromEnu(m.position), v = nedFromEnu(truth.uav_velocity);
        lp.x = static_cast<float>(p.x()); lp.y = static_cast<float>(p.y()); lp.z = static_cast<float>(p.z());
        lp.vx = static_cast<float>(v.x()); lp.vy = static_cast<float>(v.y()); lp.vz = static_cast<float>(v.z());
        send(lp);
        if (odometry_) {
          // PX4's ODOMETRY: pose in LOCAL_NED, velocity in the body frame FRD.
          mav::Odometry od;
          od.time_usec = static_cast<std::uint64_t>(lp.time_boot_ms) * 1000u;
          od.frame_id = mav::mav_frame::kLocalNed;
          od.child_frame_id = 12;  // MAV_FRAME_BODY_FRD
          od.x = lp.x; od.y = lp.y; od.z = lp.z;
          const Eigen::Quaterniond q = nedFrdFromEnuFlu(quaternionFromEuler(m.attitude));
          od.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
          const Eigen::Vector3d vb = q.conjugate() * v;
          od.vx = static_cast<float>(vb.x()); od.vy = static_cast<float>(vb.y()); od.vz = static_cast<float>(vb.z());
          od.pose_covariance[0] = od.velocity_covariance[0] = std::numeric_limits<float>::quiet_NaN();
          send(od);
        }
      }
      if (m.attitude_valid) {
        mav::AttitudeQuaternion aq;
        aq.time_boot_ms = static_cast<std::uint32_t>(std::lround((boot - s_.sensors.attitude.latency) * 1e3));
        const Eigen::Quaterniond q = nedFrdFromEnuFlu(quaternionFromEuler(m.attitude));
        aq.q1 = static_cast<float>(q.w()); aq.q2 = static_cast<float>(q.x());
        aq.q3 = static_cast<float>(q.y()); aq.q4 = static_cast<float>(q.z());
        const Eigen::Vector3d w = frdFromFlu(truth.uav_body_rates);
        aq.rollspeed = static_cast<float>(w.x()); aq.pitchspeed = static_cast<float>(w.y());
        aq.yawspeed = static_cast<float>(w.z());
        send(aq);
      }
      if (m.specific_force_valid) {
        mav::HighresImu imu;
        imu.time_usec = static_cast<std::uint64_t>(std::llround((boot - s_.sensors.accelerometer.latency) * 1e6));
        const Eigen::Vector3d a = frdFromFlu(m.specific_force), w = frdFromFlu(truth.uav_body_rates);
        imu.xacc = static_cast<float>(a.x()); imu.yacc = static_cast<float>(a.y()); imu.zacc = static_cast<float>(a.z());
        imu.xgyro = static_cast<float>(w.x()); imu.ygyro = static_cast<float>(w.y()); imu.zgyro = static_cast<float>(w.z());
        imu.fields_updated = 0x3F;
        send(imu);
      }
      // The vehicle's own position loop flies outside OFFBOARD, on its (true) estimate.
      control::Measurement own;
      own.t = t;
      own.position = truth.uav_position;
      own.attitude = truth.uav_attitude;
      const control::Output hold = hold_->update(own);
      command = inSlungMode() && !guided_holding_ ? offboard_cmd_ : hold.command;
      if (ap_ && inSlungMode() && !guided_holding_) {
        // ArduCopter's angle boost: the throttle divided by the tilt cosine (at most 2×, at most full).
        const double cos_tilt = std::max(std::cos(truth.uav_attitude.x()) * std::cos(truth.uav_attitude.y()), 0.5);
        command.thrust = std::min(offboard_u_ / cos_tilt, 1.0) * f_max_;
      }

      sim::LogRow row;
      row.t = t;
      row.x = truth.uav_position.x(); row.y = truth.uav_position.y(); row.z = truth.uav_position.z();
      row.vx = truth.uav_velocity.x(); row.vy = truth.uav_velocity.y(); row.vz = truth.uav_velocity.z();
      row.roll = truth.uav_attitude.x(); row.pitch = truth.uav_attitude.y(); row.yaw = truth.uav_attitude.z();
      row.p = truth.uav_body_rates.x(); row.q = truth.uav_body_rates.y(); row.r = truth.uav_body_rates.z();
      row.payload_x = truth.payload_position.x(); row.payload_y = truth.payload_position.y();
      row.payload_z = truth.payload_position.z();
      row.payload_vx = truth.payload_velocity.x(); row.payload_vy = truth.payload_velocity.y();
      row.payload_vz = truth.payload_velocity.z();
      row.phi_l = truth.payload_angles.x(); row.theta_l = truth.payload_angles.y();
      row.dphi_l = truth.payload_angle_rates.x(); row.dtheta_l = truth.payload_angle_rates.y();
      row.cable_tension = truth.cable_tension; row.cable_taut = truth.cable_taut ? 1.0 : 0.0;
      row.meas_x = m.position.x(); row.meas_y = m.position.y(); row.meas_z = m.position.z();
      row.meas_roll = m.attitude.x(); row.meas_pitch = m.attitude.y(); row.meas_yaw = m.attitude.z();
      row.meas_position_valid = m.position_valid; row.meas_attitude_valid = m.attitude_valid;
      row.est_phi_l = row.est_theta_l = std::numeric_limits<double>::quiet_NaN();
      const double tr = result_.offboard_at ? t - *result_.offboard_at : 0.0;
      const Eigen::Vector3d target = result_.offboard_at ? s_.reference.target(tr) : start;
      row.target_x = target.x(); row.target_y = target.y(); row.target_z = target.z();
      row.ref_x = target.x(); row.ref_y = target.y(); row.ref_z = target.z();
      row.cmd_roll = command.roll; row.cmd_pitch = command.pitch; row.cmd_yaw = command.yaw;
      row.cmd_thrust = command.thrust;
      row.status = 0;
      row.wind_x = wind_.velocity().x(); row.wind_y = wind_.velocity().y(); row.wind_z = wind_.velocity().z();
      row.rotor0 = truth.rotor_thrust[0]; row.rotor1 = truth.rotor_thrust[1];
      row.rotor2 = truth.rotor_thrust[2]; row.rotor3 = truth.rotor_thrust[3];
      result_.log.push_back(row);
    }
    if (k == steps) break;
    if (!armed_) continue;  // disarmed: the plant stands still, as on the ground
    if (k % inner_every == 0) plant_.setRotorCommands(inner_.update(command, fc_attitude, truth.uav_body_rates));
    const Eigen::Vector3d& w = wind_.step(dt);
    plant_.setWind(w, w);
    sim::scriptedForces(s_.forces, t, dt, f_uav, f_payload);
    plant_.setExternalForces(f_uav, f_payload);
    plant_.step();
  }
  result_.physics_warnings = plant_.warningCount();
  if (result_.offboard_at && !result_.log.empty()) {
    // The scenario's reference started at the take-over, measured from there on.
    std::vector<sim::LogRow> flown;
    for (const auto& r : result_.log) {
      if (r.t >= *result_.offboard_at) {
        flown.push_back(r);
        flown.back().t -= *result_.offboard_at;
      }
    }
    sim::MetricsContext context = sim::metricsContext(s_, start);
    // Scripted forces run on the simulator's clock; a knock before the take-over is not flown.
    if (context.payload_impulse_time) {
      *context.payload_impulse_time -= *result_.offboard_at;
      if (*context.payload_impulse_time < 0.0) context.payload_impulse_time.reset();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall).count();
    if (!flown.empty()) result_.metrics = sim::computeMetrics(flown, s_.reference, context, wall);
  }
  return result_;
}

}  // namespace

FieldErrors validate(const SimVehicleOptions& o) {
  FieldChecker c;
  c.inRange("guid_options", o.guid_options, 0.0, 65535.0);
  if (o.pilot_mode_at) c.inRange("pilot_mode_at", *o.pilot_mode_at, 0.0, 86400.0, "s");
  if (o.gcs_target) {
    c.inRange("gcs_target.after_takeover", o.gcs_target->after_takeover, 0.0, 86400.0, "s");
    c.eachFinite("gcs_target.position", o.gcs_target->position, "m");
  }
  c.check("offboard_loss_timeout", o.offboard_loss_timeout,
          o.offboard_loss_timeout > 0.0 && o.offboard_loss_timeout <= 60.0, "in (0, 60]", "s");
  c.check("guided_timeout", o.guided_timeout, o.guided_timeout > 0.0 && o.guided_timeout <= 60.0, "in (0, 60]", "s");
  c.inRange("boot_time", o.boot_time, 0.0, 1e6, "s");
  return c.take();
}

const SimVehicleOptions& requireValid(const SimVehicleOptions& o) {
  throwIfInvalid("SimVehicleOptions", validate(o));
  return o;
}

SimVehicleResult serveMavlink(const sim::Scenario& scenario, const SimVehicleOptions& options) {
  Vehicle v(scenario, options);
  return v.run();
}

}  // namespace slung::bridge
