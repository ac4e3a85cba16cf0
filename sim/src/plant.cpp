#include "slung/sim/plant.hpp"

#include "slung/model/attitude.hpp"
#include "slung/model/helpers.hpp"
#include "slung/sim/mjcf.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

namespace slung::sim {

namespace {
/// Payload drag coefficient c of f = c·|v_a|·v_a [N/(m/s)²] (v_a: the air's velocity relative
/// to the payload).
double payloadDragFactor(const PlantParams& p) {
  const double area = M_PI * p.payload_radius * p.payload_radius;
  return 0.5 * p.air_density * p.payload_drag_coeff * area;
}

/// MuJoCo 2.2 keeps the last model it loaded in a process-wide global (for mj_saveLastXML):
/// models built on several threads at once (slung sweep) are loaded one at a time.
std::mutex& xmlLoadMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

RestingState restingState(const PlantParams& params, const Eigen::Vector3d& wind, double yaw) {
  RestingState rest;
  // At rest the air moves past at -wind: drag c·|w|·w on each body.
  const Eigen::Vector3d drag_payload =
      params.payload_mass > 0.0 ? Eigen::Vector3d(payloadDragFactor(params) * wind.norm() * wind)
                                : Eigen::Vector3d::Zero();
  if (params.payload_mass > 0.0) {
    // Attachment → payload direction ∝ drag + gravity; angles as in TruthState::payload_angles.
    const Eigen::Vector3d r = drag_payload + Eigen::Vector3d(0.0, 0.0, -params.payload_mass * params.gravity);
    rest.payload_angles = model::cableAngles(r);
  }
  // The thrust holds the whole weight and both drags; its axis in the heading frame is
  // Ry(θ)·Rx(φ)·e_z = (sin θ cos φ, −sin φ, cos θ cos φ).
  const Eigen::Vector3d thrust = Eigen::Vector3d(0.0, 0.0, params.hoverThrust()) -
                                 params.uav_drag_coeff * wind.norm() * wind - drag_payload;
  rest.uav_tilt = model::attitudeFromThrustVector(thrust, yaw).head<2>();
  return rest;
}

Plant::Plant(const PlantParams& params) : params_(requireValid(params)) {
  const std::string xml = buildMjcf(params_);
  // Load from memory through MuJoCo's virtual file system (mjVFS is ~2 MB: heap, not stack).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "slung_plant.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: could not create the in-memory model file");
  }
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char error[1000] = "";
  {
    const std::lock_guard<std::mutex> lock(xmlLoadMutex());
    model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!model_) throw std::runtime_error(std::string("MuJoCo rejected the plant model: ") + error);
  data_ = mj_makeData(model_);

  uav_body_ = mj_name2id(model_, mjOBJ_BODY, mjcf_names::kUav);
  uav_qpos_ = model_->jnt_qposadr[model_->body_jntadr[uav_body_]];
  uav_qvel_ = model_->jnt_dofadr[model_->body_jntadr[uav_body_]];
  attach_site_ = mj_name2id(model_, mjOBJ_SITE, mjcf_names::kAttachSite);
  if (params_.payload_mass > 0.0) {
    payload_body_ = mj_name2id(model_, mjOBJ_BODY, mjcf_names::kPayload);
    payload_qpos_ = model_->jnt_qposadr[model_->body_jntadr[payload_body_]];
    payload_qvel_ = model_->jnt_dofadr[model_->body_jntadr[payload_body_]];
    payload_site_ = mj_name2id(model_, mjOBJ_SITE, mjcf_names::kPayloadSite);
    cable0_ = mj_name2id(model_, mjOBJ_TENDON, (std::string(mjcf_names::kCablePrefix) + "0").c_str());
  }
  reset(Eigen::Vector3d(0.0, 0.0, 2.0));
}

Plant::~Plant() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void Plant::reset(const Eigen::Vector3d& position, double yaw, const Eigen::Vector2d& payload_angles,
                  const Eigen::Vector2d& tilt) {
  mj_resetData(model_, data_);
  const bool level = tilt.x() == 0.0 && tilt.y() == 0.0;
  const Eigen::Quaterniond q = level ? Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
                                     : Eigen::Quaterniond(model::rotationFromEuler(Eigen::Vector3d(tilt.x(), tilt.y(), yaw)));
  double* qp = data_->qpos + uav_qpos_;
  qp[0] = position.x(); qp[1] = position.y(); qp[2] = position.z();
  qp[3] = q.w(); qp[4] = q.x(); qp[5] = q.y(); qp[6] = q.z();
  if (hasPayload()) {
    const int n = params_.cable_segments;
    const double seg = params_.cable_length / n;
    const Eigen::Vector3d top = position + q * Eigen::Vector3d(0.0, 0.0, -params_.cable_attach_offset);
    const Eigen::Vector3d dir = model::cableDirection(payload_angles.x(), payload_angles.y());
    // Rope joints on the straight cable (three slide joints each, relative to their body origin).
    for (int k = 1; k < n; ++k) {
      const int b = mj_name2id(model_, mjOBJ_BODY, (std::string(mjcf_names::kRopeNodePrefix) + std::to_string(k)).c_str());
      const int a = model_->jnt_qposadr[model_->body_jntadr[b]];
      const Eigen::Vector3d node = top + k * seg * dir - Eigen::Map<const Eigen::Vector3d>(model_->body_pos + 3 * b);
      for (int i = 0; i < 3; ++i) data_->qpos[a + i] = node[i];
    }
    const Eigen::Vector3d pl = top + params_.cable_length * dir;
    double* pp = data_->qpos + payload_qpos_;
    pp[0] = pl.x(); pp[1] = pl.y(); pp[2] = pl.z();
    pp[3] = 1.0; pp[4] = pp[5] = pp[6] = 0.0;
  }
  // Each rotor's share of the thrust whose vertical part carries the weight at this tilt.
  const double hover = params_.hoverThrust() / 4.0 /
                       (std::cos(tilt.x()) * std::cos(tilt.y()));
  const double w = std::sqrt(hover / params_.rotor_thrust_coeff);
  rotor_speed_.fill(std::clamp(w, params_.rotor_min_speed, params_.rotor_max_speed));
  rotor_speed_cmd_ = rotor_speed_;
  for (int i = 0; i < 4; ++i) data_->ctrl[i] = params_.rotor_thrust_coeff * rotor_speed_[i] * rotor_speed_[i];
  wind_uav_.setZero(); wind_payload_.setZero(); force_uav_.setZero(); force_payload_.setZero();
  mj_forward(model_, data_);
}

void Plant::setRotorCommands(const std::array<double, 4>& thrust) {
  for (std::size_t i = 0; i < 4; ++i) {
    // A non-finite command (controller bug) idles the rotor rather than poisoning the physics.
    const double f = std::isfinite(thrust[i]) ? std::max(thrust[i], 0.0) : 0.0;
    rotor_speed_cmd_[i] = std::clamp(std::sqrt(f / params_.rotor_thrust_coeff),
                                     params_.rotor_min_speed, params_.rotor_max_speed);
  }
}

void Plant::setWind(const Eigen::Vector3d& at_uav, const Eigen::Vector3d& at_payload) {
  wind_uav_ = at_uav;
  wind_payload_ = at_payload;
}

void Plant::setExternalForces(const Eigen::Vector3d& on_uav, const Eigen::Vector3d& on_payload) {
  force_uav_ = on_uav;
  force_payload_ = on_payload;
}

void Plant::applyAerodynamics() {
  // xfrc_applied is a world-frame wrench at the body's centre of mass.
  const Eigen::Map<const Eigen::Vector3d> v_uav(data_->qvel + uav_qvel_);
  const Eigen::Vector3d air_uav = v_uav - wind_uav_;
  const Eigen::Vector3d f_uav = -params_.uav_drag_coeff * air_uav.norm() * air_uav + force_uav_;
  Eigen::Map<Eigen::Vector3d>(data_->xfrc_applied + 6 * uav_body_) = f_uav;
  if (hasPayload()) {
    const Eigen::Map<const Eigen::Vector3d> v_l(data_->qvel + payload_qvel_);
    const Eigen::Vector3d air = v_l - wind_payload_;
    const double c = payloadDragFactor(params_);
    Eigen::Map<Eigen::Vector3d>(data_->xfrc_applied + 6 * payload_body_) =
        -c * air.norm() * air + force_payload_;
  }
}

void Plant::step() {
  // Exact discretisation of the first-order rotor speed response over one step.
  const double a = std::exp(-params_.timestep / params_.motor_time_constant);
  for (std::size_t i = 0; i < 4; ++i) {
    rotor_speed_[i] = a * rotor_speed_[i] + (1.0 - a) * rotor_speed_cmd_[i];
    data_->ctrl[i] = params_.rotor_thrust_coeff * rotor_speed_[i] * rotor_speed_[i];
  }
  applyAerodynamics();
  mj_step(model_, data_);
}

double Plant::time() const { return data_->time; }

Eigen::Quaterniond Plant::orientation() const {
  const double* q = data_->qpos + uav_qpos_ + 3;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

Eigen::Vector3d Plant::bodyRates() const {
  // Free joint: the angular part of qvel is in the body frame.
  return Eigen::Map<const Eigen::Vector3d>(data_->qvel + uav_qvel_ + 3);
}

int Plant::warningCount() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data_->warning[i].number;
  return n;
}

TruthState Plant::truth() const {
  TruthState s;
  s.t = data_->time;
  s.uav_position = Eigen::Map<const Eigen::Vector3d>(data_->qpos + uav_qpos_);
  s.uav_velocity = Eigen::Map<const Eigen::Vector3d>(data_->qvel + uav_qvel_);
  s.uav_orientation = orientation();
  s.uav_attitude = model::eulerFromRotation(s.uav_orientation.toRotationMatrix());
  s.uav_body_rates = bodyRates();
  for (std::size_t i = 0; i < 4; ++i) s.rotor_thrust[i] = data_->ctrl[i];
  if (!hasPayload()) return s;
  s.payload_position = Eigen::Map<const Eigen::Vector3d>(data_->qpos + payload_qpos_);
  s.payload_velocity = Eigen::Map<const Eigen::Vector3d>(data_->qvel + payload_qvel_);
  // Attachment point and its velocity: v_a = v + ω × (R·r_a), ω in W.
  const Eigen::Vector3d attach = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * attach_site_);
  const Eigen::Matrix3d R = s.uav_orientation.toRotationMatrix();
  const Eigen::Vector3d omega_w = R * s.uav_body_rates;
  const Eigen::Vector3d v_attach = s.uav_velocity + omega_w.cross(attach - s.uav_position);
  const Eigen::Vector3d r = s.payload_position - attach;
  const Eigen::Vector3d rd = s.payload_velocity - v_attach;
  s.cable_distance = r.norm();
  const double rho2 = r.y() * r.y() + r.z() * r.z();
  const double rho = std::sqrt(rho2);
  s.payload_angles = model::cableAngles(r);
  if (rho2 > 1e-12 && s.cable_distance > 1e-9) {
    const double rho_dot = (r.y() * rd.y() + r.z() * rd.z()) / rho;
    s.payload_angle_rates = {(r.y() * rd.z() - r.z() * rd.y()) / rho2,
                             (-rd.x() * rho + r.x() * rho_dot) / (s.cable_distance * s.cable_distance)};
  }
  for (int i = 0; i < data_->nefc; ++i) {
    if (data_->efc_type[i] == mjCNSTR_LIMIT_TENDON && data_->efc_id[i] == cable0_) {
      s.cable_taut = true;
      s.cable_tension += std::abs(data_->efc_force[i]);
    }
  }
  return s;
}

}  // namespace slung::sim
