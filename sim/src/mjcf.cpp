#include "slung/sim/mjcf.hpp"

#include <cstdio>
#include <sstream>

namespace slung::sim {
namespace {

// Full round-trip precision: the XML is the model, not a picture of it.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string buildMjcf(const PlantParams& p) {
  using namespace mjcf_names;
  std::ostringstream x;
  const double kappa = p.rotor_torque_coeff / p.rotor_thrust_coeff;  // drag torque per thrust [m]
  x << "<mujoco model=\"slung\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    // Density and viscosity 0: the plant applies its own quadratic drag with the wind's airspeed.
    << "  <option timestep=\"" << num(p.timestep) << "\" gravity=\"0 0 " << num(-p.gravity)
    << "\" density=\"0\" viscosity=\"0\" integrator=\"Euler\">\n"
    << "    <flag contact=\"disable\"/>\n"
    << "  </option>\n"
    << "  <visual><global offwidth=\"1280\" offheight=\"720\"/><quality shadowsize=\"2048\"/></visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\".25 .3 .35\" rgb2=\".35 .4 .45\" width=\"512\" height=\"512\"/>\n"
    << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"40 40\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light pos=\"0 0 30\" dir=\"0 0 -1\" directional=\"true\"/>\n"
    << "    <geom name=\"ground\" type=\"plane\" size=\"100 100 0.1\" material=\"grid\" contype=\"0\" conaffinity=\"0\"/>\n";
  // UAV: explicit inertia (the geoms only draw it).
  x << "    <body name=\"" << kUav << "\" pos=\"0 0 0\">\n"
    << "      <freejoint name=\"uav_free\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << num(p.uav_mass) << "\" diaginertia=\""
    << num(p.uav_inertia.x()) << " " << num(p.uav_inertia.y()) << " " << num(p.uav_inertia.z())
    << "\"/>\n"
    << "      <geom type=\"box\" size=\"0.06 0.06 0.025\" rgba=\".2 .2 .2 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  const auto rotors = p.rotors();
  for (int i = 0; i < 4; ++i) {
    const auto& r = rotors[static_cast<std::size_t>(i)];
    x << "      <geom type=\"capsule\" fromto=\"0 0 0 " << num(r.position.x()) << " "
      << num(r.position.y()) << " 0\" size=\"0.01\" rgba=\".3 .3 .3 1\" contype=\"0\" conaffinity=\"0\"/>\n"
      << "      <site name=\"" << kRotorSitePrefix << i << "\" pos=\"" << num(r.position.x()) << " "
      << num(r.position.y()) << " 0.02\" type=\"cylinder\" size=\"0.11 0.003\" rgba=\""
      << (i < 2 ? ".9 .3 .2 .5" : ".2 .5 .9 .5") << "\"/>\n";
  }
  x << "      <site name=\"" << kAttachSite << "\" pos=\"0 0 " << num(-p.cable_attach_offset)
    << "\" size=\"0.01\"/>\n"
    << "    </body>\n";
  const bool has_payload = p.payload_mass > 0.0;
  const int n = p.cable_segments;
  const double seg = p.cable_length / n;
  if (has_payload) {
    // Rope joints: point masses on three slide joints (no rotation to resolve).
    const double node_mass = n > 1 ? p.rope_mass / (n - 1) : 0.0;
    for (int k = 1; k < n; ++k) {
      x << "    <body name=\"" << kRopeNodePrefix << k << "\" pos=\"0 0 "
        << num(-p.cable_attach_offset - k * seg) << "\">\n"
        << "      <joint type=\"slide\" axis=\"1 0 0\"/><joint type=\"slide\" axis=\"0 1 0\"/>"
        << "<joint type=\"slide\" axis=\"0 0 1\"/>\n"
        << "      <inertial pos=\"0 0 0\" mass=\"" << num(node_mass) << "\" diaginertia=\"1e-6 1e-6 1e-6\"/>\n"
        << "      <site name=\"" << kRopeNodePrefix << k << "_site\" size=\"0.008\"/>\n"
        << "    </body>\n";
    }
    const double ip = 0.4 * p.payload_mass * p.payload_radius * p.payload_radius;
    x << "    <body name=\"" << kPayload << "\" pos=\"0 0 " << num(-p.cable_attach_offset - p.cable_length)
      << "\">\n"
      << "      <freejoint name=\"payload_free\"/>\n"
      << "      <inertial pos=\"0 0 0\" mass=\"" << num(p.payload_mass) << "\" diaginertia=\""
      << num(ip) << " " << num(ip) << " " << num(ip) << "\"/>\n"
      << "      <geom type=\"sphere\" size=\"" << num(p.payload_radius)
      << "\" rgba=\".9 .7 .1 1\" contype=\"0\" conaffinity=\"0\"/>\n"
      << "      <site name=\"" << kPayloadSite << "\" size=\"0.005\"/>\n"
      << "    </body>\n";
  }
  x << "  </worldbody>\n";
  if (has_payload) {
    // One-sided length limit: no force while slack, a stiff constraint once at full length.
    // Impedance 0.99 (MuJoCo's default 0.9–0.95) keeps the stretch of a light rope's joints small.
    x << "  <tendon>\n";
    for (int k = 0; k < n; ++k) {
      const std::string from = k == 0 ? kAttachSite : std::string(kRopeNodePrefix) + std::to_string(k) + "_site";
      const std::string to = k == n - 1 ? kPayloadSite : std::string(kRopeNodePrefix) + std::to_string(k + 1) + "_site";
      x << "    <spatial name=\"" << kCablePrefix << k << "\" limited=\"true\" range=\"0 " << num(seg)
        << "\" solreflimit=\"" << num(p.cable_time_constant) << " " << num(p.cable_damping_ratio)
        << "\" solimplimit=\"0.99 0.99 0.001\" width=\"0.004\" rgba=\".1 .1 .1 1\">\n"
        << "      <site site=\"" << from << "\"/><site site=\"" << to << "\"/>\n"
        << "    </spatial>\n";
    }
    x << "  </tendon>\n";
  }
  // Thrust actuators: ctrl = rotor thrust [N] along the site's z; the rotational part of the gear
  // is the rotor's reaction torque −spin·k_m/k_f per newton of thrust.
  x << "  <actuator>\n";
  for (int i = 0; i < 4; ++i) {
    const auto& r = rotors[static_cast<std::size_t>(i)];
    x << "    <general name=\"motor" << i << "\" site=\"" << kRotorSitePrefix << i
      << "\" gear=\"0 0 1 0 0 " << num(-r.spin * kappa) << "\"/>\n";
  }
  x << "  </actuator>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace slung::sim
