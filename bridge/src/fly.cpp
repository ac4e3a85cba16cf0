#include "slung/bridge/fly.hpp"

#include "slung/bridge/fly_settings.hpp"
#include "slung/bridge/frames.hpp"
#include "slung/bridge/link.hpp"
#include "slung/bridge/thrust_model.hpp"
#include "slung/bridge/time_sync.hpp"
#include "slung/control/slung_controller.hpp"
#include "slung/io/estimator_yaml.hpp"
#include "slung/io/flight_log.hpp"
#include "slung/io/mpc_yaml.hpp"
#include "slung/io/vehicle_yaml.hpp"
#include "slung/io/yaml_reader.hpp"
#include "slung/mavlink/frame.hpp"
#include "slung/mavlink/parser.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace slung::bridge {
namespace mav = slung::mavlink;
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The fly log: io::logColumns() (sim's log.csv), then the link's.
const char* const kLinkColumns[] = {
    "phase", "in_control", "custom_mode", "armed", "thrust_norm", "hover_throttle", "position_age",
    "attitude_age", "imu_age", "link_silence", "loop_latency_ms", "rx_frames", "rx_malformed", "rx_foreign",
    "rx_out_of_order", "tx_frames", "time_offset"};

using Phase = FlyPhase;

struct Sample {
  double local = -1.0;    // [s] on slung's clock: the stamp mapped by the time sync
  double received = -1.0; // [s] on slung's clock
  double stamp = -1.0;    // [s] autopilot clock
  bool fresh = false;
};

/// True when `stamp` is newer than the stream's last sample (else it is out of order), or more
/// than 1 s older (the autopilot rebooted).
bool newer(const Sample& s, double stamp) noexcept { return stamp > s.stamp || stamp < s.stamp - 1.0; }

/// The autopilot's side of the conversation: what it told us last.
struct Telemetry {
  Sample pos, att, imu;
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // q_ENU←FLU
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();                // FLU [rad/s]
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();       // FLU [m/s²]
  double remote_latest = -1.0;  // [s] autopilot clock: the newest stamp of any stream
  double last_telemetry = -1.0; // [s] slung's clock: arrival of the last stamped telemetry
  double heartbeat = -1.0;  // local time of the last HEARTBEAT
  std::uint32_t custom_mode = 0;
  bool armed = false;
  bool have_heartbeat = false;
  unsigned long foreign = 0, out_of_order = 0;
};

void write(std::ostream& f, double v) {
  if (std::isnan(v)) { f << "nan"; return; }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  f << buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

class FlySession::Impl {
 public:
  Impl(const FlyOptions& o, std::unique_ptr<Link> link, std::function<double()> clock)
      : opt_(requireValid(o)),
        vehicle_(io::loadVehicleParams(o.vehicle_file)),
        bridge_(loadBridgeSettings(o.vehicle_file)),
        ap_(bridge_.autopilot),
        thrust_(bridge_.thrust, vehicle_.hoverThrust()),
        hover_(thrust_),
        enc_(ap_.own_system_id, ap_.own_component_id) {
    control::SlungControllerSettings s;  // the vehicle file's MPC stack, the planner as asked
    s = io::loadMpcStackSettings(o.vehicle_file, s);
    const io::YamlFile file = io::openVehicleFile(o.vehicle_file);
    if (const auto e = file.root().optionalMap("estimator")) s.estimator = io::readEstimatorSettings(*e);
    s.planner.mode = o.planner;
    controller_ = std::make_unique<control::SlungController>(vehicle_, s);
    if (!o.mission_file.empty()) mission_ = loadMission(o.mission_file);
    period_ = 1.0 / o.rate_hz;
    link_ = std::move(link);
    clock_ = std::move(clock);
    log_.open(o.log_path);
    if (!log_) throw std::runtime_error("cannot write the fly log '" + o.log_path + "'");
    io::writeLogHeader(log_);
    for (const char* c : kLinkColumns) log_ << "," << c;
    log_ << "\n";
    latencies_.reserve(1 << 20);
    active_.reserve(mission_.size() + 1);
    live_.reserve(1);
    if (ap_.type == AutopilotType::Px4) guid_ok_ = true;  // only ArduPilot needs GUID_OPTIONS
    say("connecting to " + link_->describe() + " (" + (ap_.type == AutopilotType::Px4 ? "PX4" : "ArduPilot") +
        ", system " + std::to_string(ap_.system_id) + ")");
  }

  void drain();
  bool tick();
  FlySummary finish();
  Phase phase() const { return phase_; }
  bool waitReadable(double timeout_s) { return link_->waitReadable(timeout_s); }
  double period() const { return period_; }

 private:
  double now() const { return clock_(); }
  template <class M>
  void send(const M& msg) {
    std::array<std::uint8_t, mav::kMaxFrameLength> buf{};
    const std::size_t n = enc_.encode(msg, buf);
    if (link_->send(std::span<const std::uint8_t>(buf.data(), n))) ++tx_;
  }
  void command(std::uint16_t cmd, float p1 = 0, float p2 = 0, float p3 = 0, float p7 = 0) {
    mav::CommandLong c;
    c.command = cmd;
    c.param1 = p1; c.param2 = p2; c.param3 = p3; c.param7 = p7;
    c.target_system = ap_.system_id;
    c.target_component = ap_.component_id;
    send(c);
  }
  void onFrame(const mav::Frame& f);
  /// [s] by which the autopilot's newest telemetry is newer than this stream's last sample.
  double streamAge(const Sample& x) const { return x.stamp >= 0 ? tel_.remote_latest - x.stamp : kNaN; }
  void telemetry(Sample& sample, double stamp, double t);
  /// A message's stamp [s, autopilot clock]; 0 means "not stamped" (MAVLink's convention), and
  /// such a sample is stamped on arrival, `t` mapped onto the autopilot's clock — once the clocks
  /// are synchronised (TIMESYNC or a stamped stream); before that it is NaN and the sample waits.
  double stampOf(double stamp, double t) const noexcept {
    if (stamp > 0.0) return stamp;
    return sync_.valid() ? t - sync_.offset() : kNaN;
  }
  void takeOver(double t);
  void housekeeping(double t);
  void requestMode(std::uint32_t custom_mode);
  void sendSetpoint(const control::Command& c, double t);
  void logRow(double t, const control::Measurement& m, const control::Output& out, const control::Command& sent,
              double latency_ms);
  void handBack();
  void say(const std::string& line) {
    if (opt_.out) *opt_.out << "slung fly: " << line << "\n" << std::flush;
  }
  void statustext(std::uint8_t severity, const std::string& text) {
    mav::Statustext st;
    st.severity = severity;
    mav::setText(st.text, "slung: " + text);
    send(st);
  }

  FlyOptions opt_;
  model::VehicleParams vehicle_;
  VehicleFileBridge bridge_;
  AutopilotSettings ap_;
  ThrustModel thrust_;
  HoverThrottleEstimator hover_;
  mav::Encoder enc_;
  mav::Parser parser_;
  std::unique_ptr<Link> link_;
  std::unique_ptr<control::SlungController> controller_;
  std::vector<control::Waypoint> mission_;
  std::vector<control::Waypoint> active_;  // the reference flown: mission or live target [slung's clock]
  std::ofstream log_;
  std::function<double()> clock_;
  double period_ = 0.01;
  FlySummary s_;
  control::Command sent_{};
  double last_tick_ = -1.0;
  double last_disarmed_note_ = -10.0;
  TimeSync sync_;
  Telemetry tel_;
  Phase phase_ = Phase::Waiting;
  double stream_start_ = -1.0, takeover_t_ = -1.0, fallback_start_ = -1.0;
  double last_heartbeat_sent_ = -10.0, last_timesync_ = -10.0, last_mode_request_ = -10.0,
         last_arm_request_ = -10.0, last_param_request_ = -10.0, last_interval_request_ = -10.0;
  int interval_requests_ = 0;
  bool intervals_acked_[3] = {false, false, false};
  bool guid_ok_ = false, guid_reported_ = false;
  bool had_mode_ = false;
  std::uint32_t previous_mode_ = 0;
  bool have_previous_mode_ = false;
  double thrust_norm_ = 0.0;
  unsigned long tx_ = 0;
  std::vector<double> latencies_;
  std::vector<control::Waypoint> live_;  // reused for live set-points
  bool live_pending_ = false;
};

void FlySession::Impl::drain() {
  std::array<std::uint8_t, 2048> buf{};
  for (int i = 0; i < 256; ++i) {  // bounded: a flood cannot starve the control tick
    bool datagram = false;
    const std::size_t n = link_->receive(buf, datagram);
    if (n == 0) return;
    parser_.parse(std::span<const std::uint8_t>(buf.data(), n), [this](const mav::Frame& f) { onFrame(f); },
                  datagram);
  }
}

void FlySession::Impl::onFrame(const mav::Frame& f) {
  const double t = now();
  // Live set-points come from anyone (a ground station, another companion process) addressed to us.
  if (f.msgid == mav::SetPositionTargetLocalNed::kId) {
    mav::SetPositionTargetLocalNed sp;
    mav::decode(f, sp);
    if (sp.target_system != ap_.own_system_id || (sp.target_component != 0 && sp.target_component != ap_.own_component_id)) return;
    using namespace mav::position_target_mask;
    if ((sp.type_mask & (kIgnoreX | kIgnoreY | kIgnoreZ)) != 0 || sp.coordinate_frame != mav::mav_frame::kLocalNed) {
      statustext(mav::mav_severity::kWarning, "position target ignored: needs x, y, z in LOCAL_NED");
      return;
    }
    const Eigen::Vector3d p = enuFromNed(Eigen::Vector3d(sp.x, sp.y, sp.z));
    if (!p.allFinite()) return;
    live_.clear();
    const double yaw = (sp.type_mask & kIgnoreYaw) || !std::isfinite(sp.yaw) ? eulerFromQuaternion(tel_.attitude).z()
                                                                              : yawEnuFromNed(sp.yaw);
    // Reached in 1 s at the earliest: the generator plans the sway-free way there.
    live_.push_back({t + 1.0, p, yaw});
    live_pending_ = true;
    return;
  }
  if (f.sysid != ap_.system_id || f.compid != ap_.component_id) {
    ++tel_.foreign;
    return;
  }
  switch (f.msgid) {
    case mav::Heartbeat::kId: {
      mav::Heartbeat hb;
      mav::decode(f, hb);
      tel_.heartbeat = t;
      tel_.custom_mode = hb.custom_mode;
      tel_.armed = (hb.base_mode & mav::mav_mode_flag::kSafetyArmed) != 0;
      tel_.have_heartbeat = true;
      if (!had_mode_ && !isMode(ap_.type, ap_.mode, hb.custom_mode)) {
        previous_mode_ = hb.custom_mode;  // the mode to hand back to
        have_previous_mode_ = true;
      }
      break;
    }
    case mav::LocalPositionNed::kId: {
      if (ap_.position_source != PositionSource::LocalPositionNed) break;
      mav::LocalPositionNed lp;
      mav::decode(f, lp);
      const double stamp = stampOf(lp.time_boot_ms * 1e-3, t);
      if (std::isnan(stamp)) break;
      if (!newer(tel_.pos, stamp)) { ++tel_.out_of_order; break; }
      const Eigen::Vector3d p = enuFromNed(Eigen::Vector3d(lp.x, lp.y, lp.z));
      if (!p.allFinite()) break;
      tel_.position = p;
      tel_.velocity = enuFromNed(Eigen::Vector3d(lp.vx, lp.vy, lp.vz));
      telemetry(tel_.pos, stamp, t);
      break;
    }
    case mav::Odometry::kId: {
      if (ap_.position_source != PositionSource::Odometry) break;
      mav::Odometry od;
      mav::decode(f, od);
      // The pose must be in a north-east-down frame: LOCAL_NED, or the older ESTIM_NED (18).
      if (od.frame_id != mav::mav_frame::kLocalNed && od.frame_id != 18) break;
      const double stamp = stampOf(static_cast<double>(od.time_usec) * 1e-6, t);
      if (std::isnan(stamp)) break;
      if (!newer(tel_.pos, stamp)) { ++tel_.out_of_order; break; }
      const Eigen::Vector3d p = enuFromNed(Eigen::Vector3d(od.x, od.y, od.z));
      if (!p.allFinite()) break;
      tel_.position = p;
      // ODOMETRY's velocity is in its child frame: body FRD (PX4's default) or the local frame.
      const Eigen::Vector3d v(od.vx, od.vy, od.vz);
      if (od.child_frame_id == mav::mav_frame::kLocalNed) {
        tel_.velocity = enuFromNed(v);
      } else {
        const Eigen::Quaterniond q(od.q[0], od.q[1], od.q[2], od.q[3]);
        tel_.velocity = q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 0.01
                            ? enuFromNed(q.normalized() * v)
                            : Eigen::Vector3d(kNaN, kNaN, kNaN);
      }
      if (!tel_.velocity.allFinite()) tel_.velocity.setZero();
      telemetry(tel_.pos, stamp, t);
      break;
    }
    case mav::AttitudeQuaternion::kId: {
      mav::AttitudeQuaternion aq;
      mav::decode(f, aq);
      const double stamp = stampOf(aq.time_boot_ms * 1e-3, t);
      if (std::isnan(stamp)) break;
      if (!newer(tel_.att, stamp)) { ++tel_.out_of_order; break; }
      Eigen::Quaterniond q(aq.q1, aq.q2, aq.q3, aq.q4);
      if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 0.01) break;
      tel_.attitude = enuFluFromNedFrd(q.normalized());
      tel_.rates = fluFromFrd(Eigen::Vector3d(aq.rollspeed, aq.pitchspeed, aq.yawspeed));
      if (!tel_.rates.allFinite()) tel_.rates.setZero();
      telemetry(tel_.att, stamp, t);
      break;
    }
    case mav::HighresImu::kId: {
      mav::HighresImu imu;
      mav::decode(f, imu);
      const double stamp = stampOf(static_cast<double>(imu.time_usec) * 1e-6, t);
      if (std::isnan(stamp)) break;
      if (!newer(tel_.imu, stamp)) { ++tel_.out_of_order; break; }
      const Eigen::Vector3d a = fluFromFrd(Eigen::Vector3d(imu.xacc, imu.yacc, imu.zacc));
      if (!a.allFinite() || (imu.fields_updated & 7) == 0) break;
      tel_.specific_force = a;
      telemetry(tel_.imu, stamp, t);
      break;
    }
    case mav::Timesync::kId: {
      mav::Timesync ts;
      mav::decode(f, ts);
      if (ts.tc1 != 0) sync_.addTimesync(ts.tc1, ts.ts1, t);
      break;
    }
    case mav::CommandAck::kId: {
      mav::CommandAck ack;
      mav::decode(f, ack);
      if (ack.command == mav::mav_cmd::kSetMessageInterval && ack.result == mav::mav_result::kAccepted) {
        for (bool& b : intervals_acked_) {
          if (!b) { b = true; break; }
        }
      }
      if (ack.command == mav::mav_cmd::kDoSetMode && ack.result != mav::mav_result::kAccepted &&
          ack.result != mav::mav_result::kInProgress) {
        say("the autopilot refused the mode change (MAV_RESULT " + std::to_string(ack.result) + ")");
      }
      if (ack.command == mav::mav_cmd::kComponentArmDisarm && ack.result != mav::mav_result::kAccepted) {
        say("the autopilot refused to arm (MAV_RESULT " + std::to_string(ack.result) + ")");
      }
      break;
    }
    case mav::ParamValue::kId: {
      mav::ParamValue pv;
      mav::decode(f, pv);
      if (mav::getText(pv.param_id) == "GUID_OPTIONS" && !guid_reported_) {
        guid_reported_ = true;
        const int v = static_cast<int>(std::lround(pv.param_value));  // ArduPilot sends integers as floats
        guid_ok_ = (v & 8) != 0;
        say(guid_ok_ ? "GUID_OPTIONS = " + std::to_string(v) + ": bit 3 set, thrust is read as thrust"
                     : "GUID_OPTIONS = " + std::to_string(v) +
                           ": bit 3 (value 8) is not set, so ArduPilot would read slung's thrust as a climb "
                           "rate; slung will not take over (set GUID_OPTIONS to " + std::to_string(v | 8) + ")");
      }
      break;
    }
    case mav::Statustext::kId: {
      mav::Statustext st;
      mav::decode(f, st);
      say("autopilot: " + std::string(mav::getText(st.text)));
      break;
    }
    default: break;
  }
}

void FlySession::Impl::telemetry(Sample& sample, double stamp, double t) {
  if (stamp < tel_.remote_latest - 1.0) tel_.remote_latest = -1.0;  // the autopilot rebooted
  sync_.addStamp(stamp, t);  // a stamp stampOf made on arrival leaves the offset as it is
  sample = {sync_.toLocal(stamp), t, stamp, true};
  tel_.remote_latest = std::max(tel_.remote_latest, stamp);
  tel_.last_telemetry = t;
}

void FlySession::Impl::housekeeping(double t) {
  if (t - last_heartbeat_sent_ >= 1.0) {
    last_heartbeat_sent_ = t;
    mav::Heartbeat hb;
    hb.type = mav::mav_type::kOnboardController;
    hb.autopilot = mav::mav_autopilot::kInvalid;
    hb.system_status = mav::mav_state::kActive;
    send(hb);
  }
  if (t - last_timesync_ >= 1.0) {
    last_timesync_ = t;
    mav::Timesync ts;
    ts.tc1 = 0;
    ts.ts1 = static_cast<std::int64_t>(t * 1e9);
    ts.target_system = ap_.system_id;
    ts.target_component = ap_.component_id;
    send(ts);
  }
  // Ask for the streams (retried every second until acknowledged, five times at most).
  if (tel_.have_heartbeat && interval_requests_ < 5 && t - last_interval_request_ >= 1.0 &&
      !(intervals_acked_[0] && intervals_acked_[1] && intervals_acked_[2])) {
    last_interval_request_ = t;
    ++interval_requests_;
    const auto interval = [](double hz) { return hz > 0.0 ? static_cast<float>(1e6 / hz) : -1.0f; };
    const float pos_id = ap_.position_source == PositionSource::Odometry ? 331.0f : 32.0f;
    command(mav::mav_cmd::kSetMessageInterval, pos_id, interval(ap_.position_rate_hz));
    command(mav::mav_cmd::kSetMessageInterval, 31.0f, interval(ap_.attitude_rate_hz));
    if (ap_.imu_rate_hz > 0.0) {
      command(mav::mav_cmd::kSetMessageInterval, 105.0f, interval(ap_.imu_rate_hz));
    } else {
      intervals_acked_[2] = true;
    }
  }
  if (!guid_reported_ && ap_.type == AutopilotType::ArduPilot && tel_.have_heartbeat && t - last_param_request_ >= 1.0) {
    last_param_request_ = t;
    mav::ParamRequestRead r;
    r.target_system = ap_.system_id;
    r.target_component = ap_.component_id;
    r.param_index = -1;
    mav::setText(r.param_id, "GUID_OPTIONS");
    send(r);
  }
}

void FlySession::Impl::requestMode(std::uint32_t custom_mode) {
  if (ap_.type == AutopilotType::Px4) {
    command(mav::mav_cmd::kDoSetMode, 1.0f, static_cast<float>((custom_mode >> 16) & 0xFF),
            static_cast<float>((custom_mode >> 24) & 0xFF));
  } else {
    command(mav::mav_cmd::kDoSetMode, 1.0f, static_cast<float>(custom_mode));
  }
}

void FlySession::Impl::sendSetpoint(const control::Command& c, double t) {
  const Eigen::Quaterniond q_enu = quaternionFromEuler(Eigen::Vector3d(c.roll, c.pitch, c.yaw));
  const Eigen::Quaterniond q = nedFrdFromEnuFlu(q_enu);
  double u = thrust_.normalised(c.thrust);
  if (ap_.type == AutopilotType::ArduPilot && ap_.angle_boost_compensation) {
    u = angleBoostCompensated(u, c.roll, c.pitch, bridge_.thrust.min, bridge_.thrust.max);
  }
  thrust_norm_ = u;
  mav::SetAttitudeTarget sp;
  sp.time_boot_ms = static_cast<std::uint32_t>(t * 1e3);
  sp.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  sp.thrust = static_cast<float>(u);
  sp.target_system = ap_.system_id;
  sp.target_component = ap_.component_id;
  using namespace mav::attitude_target_mask;
  sp.type_mask = kIgnoreRollRate | kIgnorePitchRate | kIgnoreYawRate;  // attitude + thrust only
  send(sp);
}

/// The active reference interpolated at t (holding the ends); the controller's own when none.
Eigen::Vector3d targetAt(const std::vector<control::Waypoint>& wps, double t, const Eigen::Vector3d& fallback) {
  if (wps.empty()) return fallback;
  if (t <= wps.front().t) return wps.front().position;
  for (std::size_t i = 1; i < wps.size(); ++i) {
    if (t <= wps[i].t) {
      const double a = (t - wps[i - 1].t) / (wps[i].t - wps[i - 1].t);
      return (1 - a) * wps[i - 1].position + a * wps[i].position;
    }
  }
  return wps.back().position;
}

void FlySession::Impl::logRow(double t, const control::Measurement& m, const control::Output& out,
                              const control::Command& sent, double latency_ms) {
  // sim's columns: the autopilot's estimate where the simulator logs the truth; what no
  // autopilot measures (payload, cable, wind, rotors) is NaN.
  io::LogRow r;
  const Eigen::Vector3d rpy = eulerFromQuaternion(tel_.attitude);
  r.t = t;
  r.x = tel_.position.x(); r.y = tel_.position.y(); r.z = tel_.position.z();
  r.vx = tel_.velocity.x(); r.vy = tel_.velocity.y(); r.vz = tel_.velocity.z();
  r.roll = rpy.x(); r.pitch = rpy.y(); r.yaw = rpy.z();
  r.p = tel_.rates.x(); r.q = tel_.rates.y(); r.r = tel_.rates.z();
  r.payload_x = r.payload_y = r.payload_z = r.payload_vx = r.payload_vy = r.payload_vz = kNaN;
  r.phi_l = r.theta_l = r.dphi_l = r.dtheta_l = r.cable_tension = r.cable_taut = kNaN;
  r.meas_x = m.position.x(); r.meas_y = m.position.y(); r.meas_z = m.position.z();
  r.meas_roll = m.attitude.x(); r.meas_pitch = m.attitude.y(); r.meas_yaw = m.attitude.z();
  r.meas_position_valid = m.position_valid ? 1.0 : 0.0;
  r.meas_attitude_valid = m.attitude_valid ? 1.0 : 0.0;
  r.est_phi_l = out.payload_angles_estimate.x(); r.est_theta_l = out.payload_angles_estimate.y();
  const Eigen::Vector3d target = targetAt(active_, t, out.reference_position);
  r.target_x = target.x(); r.target_y = target.y(); r.target_z = target.z();
  r.ref_x = out.reference_position.x(); r.ref_y = out.reference_position.y(); r.ref_z = out.reference_position.z();
  r.cmd_roll = sent.roll; r.cmd_pitch = sent.pitch; r.cmd_yaw = sent.yaw; r.cmd_thrust = sent.thrust;
  const control::Status status = phase_ == Phase::Fallback ? control::Status::HoverFallback : out.status;
  r.status = static_cast<double>(static_cast<int>(status));
  r.solve_time_us = out.solve_time_us;
  r.plan_solve_time_ms = out.plan_solve_time_ms;
  r.wind_x = r.wind_y = r.wind_z = kNaN;
  r.rotor0 = r.rotor1 = r.rotor2 = r.rotor3 = kNaN;
  io::writeLogRow(log_, r);
  log_ << ',' << toString(phase_) << ',' << (phase_ == Phase::InControl ? 1 : 0) << ',' << tel_.custom_mode << ','
       << (tel_.armed ? 1 : 0);
  const double tail[] = {thrust_norm_,
                         thrust_.hoverThrottle(),
                         streamAge(tel_.pos),
                         streamAge(tel_.att),
                         streamAge(tel_.imu),
                         tel_.last_telemetry >= 0 ? t - tel_.last_telemetry : kNaN,
                         latency_ms,
                         static_cast<double>(parser_.stats().frames),
                         static_cast<double>(parser_.stats().malformed()),
                         static_cast<double>(tel_.foreign),
                         static_cast<double>(tel_.out_of_order),
                         static_cast<double>(tx_),
                         sync_.valid() ? sync_.offset() : kNaN};
  for (const double v : tail) {
    log_ << ',';
    write(log_, v);
  }
  log_ << '\n';
}

void FlySession::Impl::handBack() {
  if (!s_.took_over || !have_previous_mode_) return;
  // Streaming has stopped; ask for the mode the vehicle flew in before, every 0.5 s for up to
  // 1.5 s (and at most 10000 reads, so a clock that stands still cannot hold it up).
  const double start = now();
  double last = -1.0;
  for (int i = 0; i < 10000 && now() - start < 1.5; ++i) {
    if (last < 0.0 || now() - last >= 0.5) {
      last = now();
      requestMode(previous_mode_);
    }
    link_->waitReadable(0.05);
    drain();
    if (tel_.custom_mode == previous_mode_) {
      say("handed back: the vehicle is in " + modeName(ap_.type, previous_mode_));
      return;
    }
  }
  say("the vehicle did not confirm " + modeName(ap_.type, previous_mode_) + " within 1.5 s; it is in " +
      modeName(ap_.type, tel_.custom_mode) + " (its offboard-loss failsafe acts without set-points)");
}

void FlySession::Impl::takeOver(double t) {
  phase_ = Phase::InControl;
  had_mode_ = true;
  takeover_t_ = t;
  s_.took_over = true;
  say("in control (" + modeName(ap_.type, tel_.custom_mode) + ")");
  statustext(mav::mav_severity::kNotice, "in control");
  if (!mission_.empty()) {
    std::vector<control::Waypoint> wps = mission_;
    for (auto& w : wps) w.t += t + period_;  // from the next tick on
    if (controller_->setWaypoints(wps)) {
      active_ = wps;
    } else {
      say("mission rejected: " + controller_->lastError());
    }
  }
}

bool FlySession::Impl::tick() {
  if (phase_ == Phase::Done) return false;
  drain();
  const double t = now();
  const double period = period_;
  FlySummary& s = s_;
  ++s.ticks;
  if (last_tick_ >= 0.0 && t - last_tick_ > 2.0 * period) ++s.overruns;  // a tick or more skipped
  last_tick_ = t;
  if (opt_.stop != nullptr && opt_.stop->load()) {
    s.end = FlyEnd::Stopped;
    s.reason = "stopped by a signal";
    phase_ = Phase::Done;
    return false;
  }
  housekeeping(t);

  control::Measurement m;
  m.t = t;
  m.position = tel_.position;
  m.position_valid = tel_.pos.fresh;
  m.attitude = eulerFromQuaternion(tel_.attitude);
  m.attitude_valid = tel_.att.fresh;
  m.specific_force = tel_.specific_force;
  m.specific_force_valid = tel_.imu.fresh;
  const bool att_fresh = tel_.att.fresh;
  const bool imu_fresh = tel_.imu.fresh;
  tel_.pos.fresh = tel_.att.fresh = tel_.imu.fresh = false;
  if (live_pending_ && phase_ == Phase::InControl) {
    live_pending_ = false;
    live_.front().t = std::max(live_.front().t, t + 1.0);  // one sent before the take-over waited
    if (controller_->setWaypoints(live_)) {
      active_ = live_;
      say("live position target: x " + std::to_string(live_.front().position.x()) + ", y " +
          std::to_string(live_.front().position.y()) + ", z " + std::to_string(live_.front().position.z()) +
          " m (ENU)");
    } else {
      say("live position target rejected: " + controller_->lastError());
    }
  }
  const control::Output out = controller_->update(m);
  ++s.status_counts[static_cast<int>(out.status)];

  // Ages on the autopilot's clock (a stream that stopped while others went on), and the link's
  // silence on ours (nothing at all arrives).
  const double pos_age = tel_.pos.stamp >= 0 ? streamAge(tel_.pos) : 1e9;
  const double att_age = tel_.att.stamp >= 0 ? streamAge(tel_.att) : 1e9;
  const double silence = tel_.last_telemetry >= 0 ? t - tel_.last_telemetry : 1e9;
  const bool silent = silence > ap_.link_timeout;
  const bool stale = pos_age > ap_.position_timeout || att_age > ap_.attitude_timeout || silent;
  const char* what = silent ? "telemetry (the link went silent)" : pos_age > ap_.position_timeout ? "position" : "attitude";
  const bool in_mode = tel_.have_heartbeat && isMode(ap_.type, ap_.mode, tel_.custom_mode);

  switch (phase_) {
    case Phase::Waiting:
      if (guid_reported_ && !guid_ok_) {
        // ArduPilot would read the thrust as a climb rate: never stream, never take over.
        s.end = FlyEnd::Refused;
        s.reason = "ArduPilot's GUID_OPTIONS lacks bit 3 (8): slung does not fly without it";
      } else if (tel_.have_heartbeat && !stale && guid_ok_ && out.status != control::Status::NotInitialised) {
        phase_ = Phase::Streaming;
        stream_start_ = t;
        say("telemetry up (time from " +
            std::string(sync_.source() == TimeSync::Source::Timesync ? "TIMESYNC" : "message stamps") +
            "); streaming set-points, vehicle in " + modeName(ap_.type, tel_.custom_mode) +
            (tel_.armed ? ", armed" : ", disarmed"));
        if (ap_.takeover == Takeover::Wait) {
          say("waiting for the pilot to select " + modeName(ap_.type, customModeOf(ap_.type, ap_.mode)));
        }
      } else if (t > opt_.connect_timeout) {
        s.end = FlyEnd::NoAutopilot;
        s.reason = tel_.have_heartbeat ? "no position and attitude from the autopilot within " +
                                             std::to_string(static_cast<int>(opt_.connect_timeout)) + " s"
                                       : "no HEARTBEAT from system " + std::to_string(ap_.system_id) +
                                             " within " + std::to_string(static_cast<int>(opt_.connect_timeout)) + " s";
      }
      break;
    case Phase::Streaming:
      if (stale) {
        phase_ = Phase::Fallback;
        fallback_start_ = t;
        say(std::string("stale ") + what + " before the take-over: hover fallback");
        break;
      }
      if (in_mode && tel_.armed) {
        takeOver(t);
        break;
      }
      if (in_mode && opt_.arm && t - last_arm_request_ >= 1.0) {
        // In the mode, disarmed, and told to arm: arm (PX4 and ArduPilot take the mode first).
        last_arm_request_ = t;
        say("arming (--arm)");
        command(mav::mav_cmd::kComponentArmDisarm, 1.0f);
      }
      if (!in_mode && t - stream_start_ >= ap_.setpoint_warmup && ap_.takeover == Takeover::Request && guid_ok_ &&
          (tel_.armed || opt_.arm) && t - last_mode_request_ >= 1.0) {
        last_mode_request_ = t;
        requestMode(customModeOf(ap_.type, ap_.mode));
      }
      if (!tel_.armed && !opt_.arm && t - last_disarmed_note_ >= 5.0) {
        last_disarmed_note_ = t;
        say("the vehicle is disarmed: slung waits (arm it, or give --arm)");
      }
      break;
    case Phase::InControl:
      if (!in_mode || !tel_.armed) {
        s.end = FlyEnd::ModeChanged;
        s.reason = !in_mode ? "the vehicle left " + modeName(ap_.type, customModeOf(ap_.type, ap_.mode)) + " for " +
                                  modeName(ap_.type, tel_.custom_mode) + " (pilot or failsafe): slung stopped"
                            : std::string("the vehicle disarmed: slung stopped");
        have_previous_mode_ = false;  // the pilot chose the mode: leave it
      } else if (stale) {
        phase_ = Phase::Fallback;
        fallback_start_ = t;
        say(std::string("stale ") + what + ": hover fallback");
        statustext(mav::mav_severity::kWarning, "stale measurements: hover fallback");
      } else if (opt_.duration > 0.0 && t - takeover_t_ >= opt_.duration) {
        s.end = FlyEnd::Duration;
        char buf[64];
        std::snprintf(buf, sizeof buf, "flew the requested %.1f s", opt_.duration);
        s.reason = buf;
      }
      break;
    case Phase::Fallback:
      if (t - fallback_start_ >= ap_.fallback_time) {
        s.end = FlyEnd::StaleMeasurements;
        s.reason = std::string("the ") + what +
                   " went stale: hover fallback, then streaming stopped so the autopilot's failsafe acts";
      }
      break;
    case Phase::Done: break;
  }
  if (!s.reason.empty()) {
    phase_ = Phase::Done;
    return false;
  }

  double latency_ms = kNaN;
  if (phase_ == Phase::Streaming || phase_ == Phase::InControl || phase_ == Phase::Fallback) {
    if (phase_ == Phase::Fallback) {
      // Level, at the last heading, holding the weight: the safe command while data is missing.
      sent_ = control::Command{0.0, 0.0, m.attitude.z(), vehicle_.hoverThrust()};
    } else {
      sent_ = out.command;
    }
    sendSetpoint(sent_, t);
    if (att_fresh) {
      latency_ms = 1e3 * (now() - tel_.att.received);
      if (latencies_.size() < latencies_.capacity()) latencies_.push_back(latency_ms);
    }
  }
  if (phase_ == Phase::InControl) {
    ++s.ticks_in_control;
    if (imu_fresh) {
      const Eigen::Vector3d f_world = tel_.attitude * tel_.specific_force;
      const Eigen::Matrix3d R = tel_.attitude.toRotationMatrix();
      hover_.update(thrust_norm_, R(2, 2), f_world.z() - vehicle_.gravity, vehicle_.gravity, period);
    }
  }
  logRow(t, m, out, sent_, latency_ms);
  return true;
}

FlySummary FlySession::Impl::finish() {
  FlySummary& s = s_;
  if (phase_ != Phase::Done) {
    s.end = FlyEnd::Stopped;
    s.reason = "stopped";
  }
  phase_ = Phase::Done;
  if (s.took_over) s.flown = now() - takeover_t_;
  say(s.reason);
  // Stale measurements: no mode request, the autopilot's offboard-loss failsafe is the hand-back.
  if (s.end == FlyEnd::Stopped || s.end == FlyEnd::Duration) handBack();
  log_.flush();
  s.latency_samples = static_cast<long>(latencies_.size());
  if (!latencies_.empty()) {
    s.latency_max_ms = *std::max_element(latencies_.begin(), latencies_.end());
    s.latency_median_ms = median(latencies_);
  }
  s.rx_frames = parser_.stats().frames;
  s.rx_malformed = parser_.stats().malformed();
  s.rx_foreign = tel_.foreign;
  s.rx_out_of_order = tel_.out_of_order;
  s.tx_frames = tx_;
  s.hover_throttle = thrust_.hoverThrottle();
  s.time_source = sync_.source() == TimeSync::Source::Timesync ? "timesync"
                  : sync_.source() == TimeSync::Source::Stamps ? "stamps" : "none";
  return s;
}

const char* toString(FlyPhase p) noexcept {
  switch (p) {
    case FlyPhase::Waiting: return "waiting";
    case FlyPhase::Streaming: return "streaming";
    case FlyPhase::InControl: return "in_control";
    case FlyPhase::Fallback: return "fallback";
    case FlyPhase::Done: return "done";
  }
  return "?";
}

FieldErrors validate(const FlyOptions& o) {
  FieldChecker c;
  if (o.vehicle_file.empty()) c.fail("vehicle_file", 0.0, "vehicle_file: a vehicle file is required");
  if (o.log_path.empty()) c.fail("log_path", 0.0, "log_path: a file name is required");
  c.inRange("duration", o.duration, 0.0, 86400.0, "s");
  c.inRange("rate_hz", o.rate_hz, 10.0, 1000.0, "Hz");
  c.check("connect_timeout", o.connect_timeout, o.connect_timeout > 0.0 && o.connect_timeout <= 3600.0,
          "in (0, 3600]", "s");
  return c.take();
}

const FlyOptions& requireValid(const FlyOptions& o) {
  throwIfInvalid("FlyOptions", validate(o));
  return o;
}

FlySession::FlySession(const FlyOptions& options, std::unique_ptr<Link> link, std::function<double()> clock)
    : impl_(std::make_unique<Impl>(options, std::move(link), std::move(clock))) {}
FlySession::~FlySession() = default;
void FlySession::receive() noexcept { impl_->drain(); }
bool FlySession::waitReadable(double timeout_s) noexcept { return impl_->waitReadable(timeout_s); }
bool FlySession::tick() noexcept { return impl_->tick(); }
FlySummary FlySession::finish() { return impl_->finish(); }
FlyPhase FlySession::phase() const noexcept { return impl_->phase(); }
double FlySession::period() const noexcept { return impl_->period(); }

const std::vector<std::string>& flyLinkColumns() {
  static const std::vector<std::string> names(std::begin(kLinkColumns), std::end(kLinkColumns));
  return names;
}

const std::vector<std::string>& flyLogColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = io::logColumns();
    n.insert(n.end(), flyLinkColumns().begin(), flyLinkColumns().end());
    return n;
  }();
  return names;
}

std::vector<control::Waypoint> loadMission(const std::string& path) {
  const io::YamlFile file = io::YamlFile::load(path);
  io::YamlMap root = file.root();
  if (root.has("reference")) {
    // A scenario file: its waypoints (the scenario's times become times after the take-over).
    root = root.map("reference");
    if (root.get<std::string>("type") != "waypoints") root.fail("type", "a mission needs reference type: waypoints");
  } else {
    root.allowOnly({"points"});
  }
  std::vector<control::Waypoint> wps;
  for (const io::YamlMap& w : root.maps("points")) {
    w.allowOnly({"t", "position", "yaw"});
    control::Waypoint p;
    p.t = w.get<double>("t");
    if (!(std::isfinite(p.t) && p.t >= 0.0 && p.t <= 36000.0)) w.fail("t", "must be in [0, 36000] s after the take-over");
    const auto pos = w.get<std::vector<double>>("position");
    if (pos.size() != 3 || !std::isfinite(pos[0]) || !std::isfinite(pos[1]) || !std::isfinite(pos[2])) {
      w.fail("position", "expected 3 finite numbers [x, y, z] in m (ENU of the autopilot's local origin)");
    }
    p.position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    p.yaw = w.get<double>("yaw", 0.0);
    if (!(std::isfinite(p.yaw) && std::abs(p.yaw) <= M_PI)) w.fail("yaw", "must be in [-pi, pi] rad (ENU: 0 = east)");
    if (!wps.empty() && !(p.t > wps.back().t)) w.fail("t", "times must increase strictly");
    wps.push_back(p);
  }
  if (wps.empty()) root.fail("points", "needs at least one waypoint");
  return wps;
}

FlySummary runFly(const FlyOptions& options) {
  const Clock::time_point t0 = Clock::now();
  FlySession session(options, openLink(options.connect),
                     [t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); });
  const Clock::duration period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(session.period()));
  Clock::time_point next = Clock::now();
  while (true) {
    // Receive until the tick is due (every frame is stamped on arrival).
    while (Clock::now() < next) {
      session.receive();
      const double left = std::chrono::duration<double>(next - Clock::now()).count();
      if (left > 0.0) session.waitReadable(left);
    }
    if (!session.tick()) break;
    next += period;
    if (Clock::now() > next + period) next = Clock::now();  // late: start afresh (tick() counts it)
  }
  return session.finish();
}

void printFlySummary(std::ostream& out, const FlySummary& s) {
  char buf[256];
  out << "summary:\n  end: " << s.reason << "\n";
  std::snprintf(buf, sizeof buf, "  in control: %s, %.1f s (%ld of %ld ticks), %ld overruns\n",
                s.took_over ? "yes" : "no", s.flown, s.ticks_in_control, s.ticks, s.overruns);
  out << buf;
  out << "  status:";
  for (int i = 0; i < 5; ++i) {
    if (s.status_counts[i] > 0) out << " " << control::toString(static_cast<control::Status>(i)) << " " << s.status_counts[i];
  }
  out << "\n";
  std::snprintf(buf, sizeof buf, "  loop latency (attitude received -> set-point sent): median %.2f ms, max %.2f ms over %ld ticks\n",
                s.latency_median_ms, s.latency_max_ms, s.latency_samples);
  out << buf;
  std::snprintf(buf, sizeof buf, "  link: %lu frames in, %lu malformed, %lu from other ids, %lu out of order; %lu frames out; time from %s\n",
                s.rx_frames, s.rx_malformed, s.rx_foreign, s.rx_out_of_order, s.tx_frames, s.time_source.c_str());
  out << buf;
  std::snprintf(buf, sizeof buf, "  hover throttle: %.3f\n", s.hover_throttle);
  out << buf;
}

}  // namespace slung::bridge
