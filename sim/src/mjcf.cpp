#include "slung/sim/mjcf.hpp"

#include <cstdio>
#include <ostream>
#include <sstream>

namespace slung::sim {
namespace {

using namespace mjcf_names;

// Full round-trip precision: the XML is the model, not a picture of it.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Name of the site at the top of cable segment k (the attachment below the UAV, then the rope
/// nodes) and at its bottom (rope node k + 1, the payload for the last of n segments).
std::string segmentTopSite(int k) {
  return k == 0 ? kAttachSite : std::string(kRopeNodePrefix) + std::to_string(k) + "_site";
}
std::string segmentBottomSite(int k, int n) {
  return k == n - 1 ? kPayloadSite : std::string(kRopeNodePrefix) + std::to_string(k + 1) + "_site";
}

/// The opening of the model: compiler, the physics options (time step [s], gravity [m/s²] along
/// −z, no contacts, no medium: the plant applies its own drag in the wind's airspeed), the
/// renderer's settings, and the drawn ground grid; opens <worldbody>.
void writeWorld(std::ostream& x, const PlantParams& p) {
  x << "<mujoco model=\"slung\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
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
}

/// The UAV body on a free joint at the origin: mass [kg] and diagonal inertia [kg·m²] given
/// explicitly (the geoms only draw it), a rotor site per rotor at its arm position [m, body
/// frame], and the cable's attachment site cable_attach_offset [m] below the centre of mass.
void writeUav(std::ostream& x, const PlantParams& p) {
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
}

/// The n − 1 inner nodes of an n-segment rope, hanging straight down from the attachment at
/// equal spacing l/n [m]: point masses sharing rope_mass [kg] on three slide joints (no rotation
/// to resolve). None for a single-segment cable.
void writeRopeNodes(std::ostream& x, const PlantParams& p) {
  const int n = p.cable_segments;
  const double seg = p.cable_length / n;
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
}

/// The payload: a solid sphere (inertia 0.4·m·r² [kg·m²]) on a free joint, hanging the cable's
/// length l [m] below the attachment, with a site at its centre for the cable's end.
void writePayload(std::ostream& x, const PlantParams& p) {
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

/// The cable: one spatial tendon per segment with a one-sided length limit of l/n [m] (no force
/// while slack, a stiff constraint at full length; solreflimit = the cable's time constant [s]
/// and damping ratio). Impedance 0.99 (MuJoCo's default 0.9–0.95) keeps the stretch of a light
/// rope's joints small.
void writeCable(std::ostream& x, const PlantParams& p) {
  const int n = p.cable_segments;
  const double seg = p.cable_length / n;
  x << "  <tendon>\n";
  for (int k = 0; k < n; ++k) {
    x << "    <spatial name=\"" << kCablePrefix << k << "\" limited=\"true\" range=\"0 " << num(seg)
      << "\" solreflimit=\"" << num(p.cable_time_constant) << " " << num(p.cable_damping_ratio)
      << "\" solimplimit=\"0.99 0.99 0.001\" width=\"0.004\" rgba=\".1 .1 .1 1\">\n"
      << "      <site site=\"" << segmentTopSite(k) << "\"/><site site=\"" << segmentBottomSite(k, n) << "\"/>\n"
      << "    </spatial>\n";
  }
  x << "  </tendon>\n";
}

/// One thrust actuator per rotor: ctrl = rotor thrust [N] along the site's z; the rotational
/// part of the gear is the rotor's reaction torque −spin·k_m/k_f [m] per newton of thrust.
void writeActuators(std::ostream& x, const PlantParams& p) {
  const double kappa = p.rotor_torque_coeff / p.rotor_thrust_coeff;  // drag torque per thrust [m]
  const auto rotors = p.rotors();
  x << "  <actuator>\n";
  for (int i = 0; i < 4; ++i) {
    const auto& r = rotors[static_cast<std::size_t>(i)];
    x << "    <general name=\"motor" << i << "\" site=\"" << kRotorSitePrefix << i
      << "\" gear=\"0 0 1 0 0 " << num(-r.spin * kappa) << "\"/>\n";
  }
  x << "  </actuator>\n";
}

}  // namespace

std::string buildMjcf(const PlantParams& p) {
  std::ostringstream x;
  const bool has_payload = p.payload_mass > 0.0;
  writeWorld(x, p);
  writeUav(x, p);
  if (has_payload) {
    writeRopeNodes(x, p);
    writePayload(x, p);
  }
  x << "  </worldbody>\n";
  if (has_payload) writeCable(x, p);
  writeActuators(x, p);
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace slung::sim
